//! Smoothing kernels W(r, h) (Monaghan eq. 3-6).
//!
//! Every kernel is written `W = σ_d w(q)`, `q = r/h`, with σ_d holding the `h^-d` factor, and gives
//! `fac(r) = (dW/dr)/r` so that `∇_a W_ab = fac(r_ab) r_ab` needs no division by r (the
//! DualSPHysics "Fac" trick). Constants were checked by numerical integration (see `tests` below)
//! and against PySPH's and TrixiParticles' kernels.

mod cubic_spline;
mod gaussian;
mod quintic_spline;
mod wendland;

pub use cubic_spline::CubicSpline;
pub use gaussian::Gaussian;
pub use quintic_spline::QuinticSpline;
pub use wendland::{WendlandC2, WendlandC4};

use serde::{Deserialize, Serialize};

/// A radial smoothing kernel of compact support.
pub trait Kernel: Copy + Send + Sync + std::fmt::Debug {
    /// Kernel value W(r).
    fn w(&self, r: f64) -> f64;
    /// (dW/dr)/r, so that ∇W = fac · r_vec. Zero outside the support.
    fn fac(&self, r: f64) -> f64;
    /// Support radius (κ h): W = 0 beyond it.
    fn support(&self) -> f64;
}

/// The kernels a scene can choose (`simulation.kernel`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum KernelKind {
    /// Wendland C2, support 2h (Wendland 1995). The default.
    #[default]
    WendlandC2,
    /// Wendland C4, support 2h.
    WendlandC4,
    /// Cubic B-spline M4, support 2h (Monaghan & Lattanzio 1985).
    CubicSpline,
    /// Quintic spline M6, support 3h (Schoenberg).
    QuinticSpline,
    /// Gaussian (Monaghan eq. 4) truncated at 3h and renormalised to unit mass.
    Gaussian,
}

impl KernelKind {
    /// All kernels, for tests and studies.
    pub const ALL: [KernelKind; 5] = [
        KernelKind::WendlandC2,
        KernelKind::WendlandC4,
        KernelKind::CubicSpline,
        KernelKind::QuinticSpline,
        KernelKind::Gaussian,
    ];

    /// Support radius in units of h.
    pub fn support_over_h(self) -> f64 {
        match self {
            KernelKind::QuinticSpline | KernelKind::Gaussian => 3.0,
            _ => 2.0,
        }
    }

    /// The scene name of this kernel.
    pub fn name(self) -> &'static str {
        match self {
            KernelKind::WendlandC2 => "wendland_c2",
            KernelKind::WendlandC4 => "wendland_c4",
            KernelKind::CubicSpline => "cubic_spline",
            KernelKind::QuinticSpline => "quintic_spline",
            KernelKind::Gaussian => "gaussian",
        }
    }

    /// A type-erased kernel, for code off the hot path (probes, tests).
    pub fn build(self, h: f64, dim: usize) -> AnyKernel {
        match self {
            KernelKind::WendlandC2 => AnyKernel::WendlandC2(WendlandC2::new(h, dim)),
            KernelKind::WendlandC4 => AnyKernel::WendlandC4(WendlandC4::new(h, dim)),
            KernelKind::CubicSpline => AnyKernel::CubicSpline(CubicSpline::new(h, dim)),
            KernelKind::QuinticSpline => AnyKernel::QuinticSpline(QuinticSpline::new(h, dim)),
            KernelKind::Gaussian => AnyKernel::Gaussian(Gaussian::new(h, dim)),
        }
    }
}

/// Any of the kernels, chosen at run time. Hot loops are instead monomorphised through
/// [`with_kernel!`](crate::with_kernel).
#[derive(Clone, Copy, Debug)]
#[allow(missing_docs)]
pub enum AnyKernel {
    WendlandC2(WendlandC2),
    WendlandC4(WendlandC4),
    CubicSpline(CubicSpline),
    QuinticSpline(QuinticSpline),
    Gaussian(Gaussian),
}

impl Kernel for AnyKernel {
    fn w(&self, r: f64) -> f64 {
        match self {
            AnyKernel::WendlandC2(k) => k.w(r),
            AnyKernel::WendlandC4(k) => k.w(r),
            AnyKernel::CubicSpline(k) => k.w(r),
            AnyKernel::QuinticSpline(k) => k.w(r),
            AnyKernel::Gaussian(k) => k.w(r),
        }
    }
    fn fac(&self, r: f64) -> f64 {
        match self {
            AnyKernel::WendlandC2(k) => k.fac(r),
            AnyKernel::WendlandC4(k) => k.fac(r),
            AnyKernel::CubicSpline(k) => k.fac(r),
            AnyKernel::QuinticSpline(k) => k.fac(r),
            AnyKernel::Gaussian(k) => k.fac(r),
        }
    }
    fn support(&self) -> f64 {
        match self {
            AnyKernel::WendlandC2(k) => k.support(),
            AnyKernel::WendlandC4(k) => k.support(),
            AnyKernel::CubicSpline(k) => k.support(),
            AnyKernel::QuinticSpline(k) => k.support(),
            AnyKernel::Gaussian(k) => k.support(),
        }
    }
}

/// Run `$body` with `$k` bound to the concrete kernel of `$kind`, so the body is compiled once per
/// kernel type (no per-pair dispatch).
#[macro_export]
macro_rules! with_kernel {
    ($kind:expr, $h:expr, $dim:expr, |$k:ident| $body:expr) => {
        match $kind {
            $crate::kernel::KernelKind::WendlandC2 => {
                let $k = $crate::kernel::WendlandC2::new($h, $dim);
                $body
            }
            $crate::kernel::KernelKind::WendlandC4 => {
                let $k = $crate::kernel::WendlandC4::new($h, $dim);
                $body
            }
            $crate::kernel::KernelKind::CubicSpline => {
                let $k = $crate::kernel::CubicSpline::new($h, $dim);
                $body
            }
            $crate::kernel::KernelKind::QuinticSpline => {
                let $k = $crate::kernel::QuinticSpline::new($h, $dim);
                $body
            }
            $crate::kernel::KernelKind::Gaussian => {
                let $k = $crate::kernel::Gaussian::new($h, $dim);
                $body
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// ∫W dV by the midpoint rule on a fine radial grid (radial symmetry: dV = 2πr dr or 4πr² dr).
    fn integral(k: &AnyKernel, dim: usize) -> f64 {
        let n = 200_000;
        let dr = k.support() / n as f64;
        (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                let shell = if dim == 2 { 2.0 * PI * r } else { 4.0 * PI * r * r };
                k.w(r) * shell * dr
            })
            .sum()
    }

    #[test]
    fn every_kernel_has_unit_integral_in_2d_and_3d() {
        for kind in KernelKind::ALL {
            for dim in [2, 3] {
                for h in [0.013, 1.0, 7.5] {
                    let k = kind.build(h, dim);
                    let m = integral(&k, dim);
                    assert!((m - 1.0).abs() < 1e-4, "{kind:?} dim {dim} h {h}: ∫W = {m}");
                }
            }
        }
    }

    #[test]
    fn fac_matches_finite_difference_of_w_and_vanishes_outside() {
        for kind in KernelKind::ALL {
            for dim in [2, 3] {
                let h = 0.7;
                let k = kind.build(h, dim);
                let s = k.support();
                for i in 1..200 {
                    let r = s * i as f64 / 200.0;
                    let e = 1e-6 * h;
                    let dwdr = (k.w(r + e) - k.w(r - e)) / (2.0 * e);
                    let scale = k.w(0.0) / h;
                    assert!(
                        (k.fac(r) * r - dwdr).abs() < 1e-6 * scale,
                        "{kind:?} dim {dim} r {r}: fac·r {} vs dW/dr {dwdr}",
                        k.fac(r) * r
                    );
                    assert!(k.w(r) >= 0.0);
                }
                assert_eq!(k.w(s * 1.0001), 0.0);
                assert_eq!(k.fac(s * 1.0001), 0.0);
            }
        }
    }

    #[test]
    fn gradient_is_odd() {
        // ∇W(r) = fac(|r|) r, so ∇W(-r) = -∇W(r) exactly; check it numerically through W itself.
        for kind in KernelKind::ALL {
            let k = kind.build(1.0, 2);
            for &(x, y) in &[(0.3, 0.1), (-0.9, 0.4), (1.2, -1.1)] {
                let e = 1e-6;
                let g = |x: f64, y: f64| {
                    let w = |x: f64, y: f64| k.w((x * x + y * y).sqrt());
                    ((w(x + e, y) - w(x - e, y)) / (2.0 * e), (w(x, y + e) - w(x, y - e)) / (2.0 * e))
                };
                let (gx, gy) = g(x, y);
                let (mx, my) = g(-x, -y);
                assert!((gx + mx).abs() < 1e-8 && (gy + my).abs() < 1e-8, "{kind:?}");
                let r = (x * x + y * y).sqrt();
                assert!((k.fac(r) * x - gx).abs() < 1e-6, "{kind:?}: analytic ∇W");
            }
        }
    }
}
