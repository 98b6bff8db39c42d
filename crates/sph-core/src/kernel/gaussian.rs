//! Gaussian kernel (Monaghan eq. 4 in d dimensions), truncated at 3h.
//!
//! W = σ exp(-q²). Truncation at q = 3 loses mass (1 - e⁻⁹ in 2D, erf 3 - 6e⁻⁹/√π in 3D,
//! computed by numerical integration), so σ is divided by that mass and ∫W = 1 holds exactly.

use super::Kernel;
use std::f64::consts::PI;

/// erf(3), to double precision.
const ERF_3: f64 = 0.999_977_909_503_001_4;

/// Truncated, renormalised Gaussian.
#[derive(Clone, Copy, Debug)]
pub struct Gaussian {
    inv_h: f64,
    sigma: f64,
    fac_scale: f64,
    support: f64,
}

impl Gaussian {
    /// Kernel of smoothing length `h` in `dim` dimensions (2 or 3).
    pub fn new(h: f64, dim: usize) -> Self {
        let e9 = (-9.0f64).exp();
        let sigma = if dim == 2 {
            1.0 / (PI * h * h * (1.0 - e9))
        } else {
            1.0 / (PI.powf(1.5) * h * h * h * (ERF_3 - 6.0 / PI.sqrt() * e9))
        };
        Self { inv_h: 1.0 / h, sigma, fac_scale: -2.0 * sigma / (h * h), support: 3.0 * h }
    }
}

impl Kernel for Gaussian {
    #[inline(always)]
    fn w(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q >= 3.0 {
            0.0
        } else {
            self.sigma * (-q * q).exp()
        }
    }
    #[inline(always)]
    fn fac(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q >= 3.0 {
            0.0
        } else {
            self.fac_scale * (-q * q).exp()
        }
    }
    #[inline(always)]
    fn support(&self) -> f64 {
        self.support
    }
}
