//! Wendland C2 and C4 kernels, support 2h (Wendland 1995, Adv. Comput. Math. 4, 389).
//!
//! C2: w(q) = (1 - q/2)⁴ (2q + 1); σ₂ = 7/(4πh²), σ₃ = 21/(16πh³); fac = -5σ(1 - q/2)³/h².
//! C4: w(q) = (1 - q/2)⁶ (35q²/12 + 3q + 1); σ₂ = 9/(4πh²), σ₃ = 495/(256πh³);
//! fac = -(7/3)σ(2 + 5q)(1 - q/2)⁵/h².

use super::Kernel;
use std::f64::consts::PI;

/// Wendland C2 ("Wendland quintic"), the default kernel.
#[derive(Clone, Copy, Debug)]
pub struct WendlandC2 {
    inv_h: f64,
    sigma: f64,
    fac_scale: f64,
    support: f64,
}

impl WendlandC2 {
    /// Kernel of smoothing length `h` in `dim` dimensions (2 or 3).
    pub fn new(h: f64, dim: usize) -> Self {
        let sigma = if dim == 2 { 7.0 / (4.0 * PI * h * h) } else { 21.0 / (16.0 * PI * h * h * h) };
        Self { inv_h: 1.0 / h, sigma, fac_scale: -5.0 * sigma / (h * h), support: 2.0 * h }
    }
}

impl Kernel for WendlandC2 {
    #[inline(always)]
    fn w(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        let t2 = t * t;
        self.sigma * t2 * t2 * (2.0 * q + 1.0)
    }
    #[inline(always)]
    fn fac(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        self.fac_scale * t * t * t
    }
    #[inline(always)]
    fn support(&self) -> f64 {
        self.support
    }
}

/// Wendland C4.
#[derive(Clone, Copy, Debug)]
pub struct WendlandC4 {
    inv_h: f64,
    sigma: f64,
    fac_scale: f64,
    support: f64,
}

impl WendlandC4 {
    /// Kernel of smoothing length `h` in `dim` dimensions (2 or 3).
    pub fn new(h: f64, dim: usize) -> Self {
        let sigma = if dim == 2 { 9.0 / (4.0 * PI * h * h) } else { 495.0 / (256.0 * PI * h * h * h) };
        Self { inv_h: 1.0 / h, sigma, fac_scale: -(7.0 / 3.0) * sigma / (h * h), support: 2.0 * h }
    }
}

impl Kernel for WendlandC4 {
    #[inline(always)]
    fn w(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        let t3 = t * t * t;
        self.sigma * t3 * t3 * (35.0 / 12.0 * q * q + 3.0 * q + 1.0)
    }
    #[inline(always)]
    fn fac(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        let t2 = t * t;
        self.fac_scale * (2.0 + 5.0 * q) * t2 * t2 * t
    }
    #[inline(always)]
    fn support(&self) -> f64 {
        self.support
    }
}
