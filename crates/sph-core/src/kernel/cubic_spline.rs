//! Cubic B-spline M4, support 2h (Monaghan & Lattanzio 1985, A&A 149, 135).
//!
//! w(q) = 1 - 1.5q² + 0.75q³ (q ≤ 1), 0.25(2 - q)³ (1 < q ≤ 2); σ₂ = 10/(7πh²), σ₃ = 1/(πh³).

use super::Kernel;
use std::f64::consts::PI;

/// Cubic spline kernel.
#[derive(Clone, Copy, Debug)]
pub struct CubicSpline {
    inv_h: f64,
    sigma: f64,
    fac_scale: f64,
    support: f64,
}

impl CubicSpline {
    /// Kernel of smoothing length `h` in `dim` dimensions (2 or 3).
    pub fn new(h: f64, dim: usize) -> Self {
        let sigma = if dim == 2 { 10.0 / (7.0 * PI * h * h) } else { 1.0 / (PI * h * h * h) };
        Self { inv_h: 1.0 / h, sigma, fac_scale: sigma / (h * h), support: 2.0 * h }
    }
}

impl Kernel for CubicSpline {
    #[inline(always)]
    fn w(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q >= 2.0 {
            0.0
        } else if q > 1.0 {
            let t = 2.0 - q;
            self.sigma * 0.25 * t * t * t
        } else {
            self.sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        }
    }
    #[inline(always)]
    fn fac(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q >= 2.0 {
            0.0
        } else if q > 1.0 {
            let t = 2.0 - q;
            -0.75 * t * t / q * self.fac_scale
        } else {
            -3.0 * (1.0 - 0.75 * q) * self.fac_scale
        }
    }
    #[inline(always)]
    fn support(&self) -> f64 {
        self.support
    }
}
