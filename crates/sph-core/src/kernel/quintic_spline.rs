//! Quintic spline M6, support 3h (Schoenberg 1946; Morris, Fox & Zhu 1997).
//!
//! w(q) = (3-q)⁵ - 6(2-q)⁵ + 15(1-q)⁵, dropping terms whose bracket is negative;
//! σ₂ = 7/(478πh²), σ₃ = 1/(120πh³) (checked by numerical integration: Liu & Liu's 3/(359π) is 0.28% high).

use super::Kernel;
use std::f64::consts::PI;

/// Quintic spline kernel.
#[derive(Clone, Copy, Debug)]
pub struct QuinticSpline {
    inv_h: f64,
    sigma: f64,
    fac_scale: f64,
    support: f64,
}

impl QuinticSpline {
    /// Kernel of smoothing length `h` in `dim` dimensions (2 or 3).
    pub fn new(h: f64, dim: usize) -> Self {
        let sigma = if dim == 2 { 7.0 / (478.0 * PI * h * h) } else { 1.0 / (120.0 * PI * h * h * h) };
        Self { inv_h: 1.0 / h, sigma, fac_scale: sigma / (h * h), support: 3.0 * h }
    }
}

#[inline(always)]
fn p4(x: f64) -> f64 {
    let x2 = x * x;
    x2 * x2
}

impl Kernel for QuinticSpline {
    #[inline(always)]
    fn w(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q >= 3.0 {
            return 0.0;
        }
        let (a, b, c) = (3.0 - q, 2.0 - q, 1.0 - q);
        let mut w = p4(a) * a;
        if b > 0.0 {
            w -= 6.0 * p4(b) * b;
        }
        if c > 0.0 {
            w += 15.0 * p4(c) * c;
        }
        self.sigma * w
    }
    #[inline(always)]
    fn fac(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q >= 3.0 {
            return 0.0;
        }
        let (a, b, c) = (3.0 - q, 2.0 - q, 1.0 - q);
        let mut d = p4(a);
        if b > 0.0 {
            d -= 6.0 * p4(b);
        }
        if c > 0.0 {
            d += 15.0 * p4(c);
        }
        // dw/dq = -5 d; near q = 0 the bracket vanishes like q, so d/q stays finite.
        -5.0 * d / q * self.fac_scale
    }
    #[inline(always)]
    fn support(&self) -> f64 {
        self.support
    }
}
