//! Viscous terms Π_ab for the momentum equation.
//!
//! * Laminar viscosity, several fluids: Monaghan's eq. 10/11,
//!   Π_ab = -C · 2ν_aν_b/(ν_aρ_a + ν_bρ_b) · (v_ab·r_ab)/(h|r_ab|)  (`laminar`, the default).
//!   A Taylor expansion gives C (d+1)⟨q⟩/(2d(d+2)) · ν(∇²v + 2∇(∇·v)), ⟨q⟩ = ∫ (r/h) W dV, so the
//!   sum delivers the configured ν exactly when C = 2d(d+2)/((d+1)⟨q⟩). For Wendland C2 in 2D,
//!   ⟨q⟩ = 2/3 and C = 8: Monaghan's constant. C is computed per kernel and dimension.
//! * The common variant with `r² + 0.01h²` (Monaghan 2005; Cleary & Monaghan 1999, `laminar_r2`):
//!   Π_ab = -2(d+2) · 2ν_aν_b/(ν_aρ_a + ν_bρ_b) · (v_ab·r_ab)/(r² + 0.01h²), exact in the continuum
//!   for any kernel but less accurate on a particle lattice: for a shear flow on a square lattice
//!   (Wendland C2) it delivers 80% of ν at h/dx = 1.3 and 95% at 2.0, where Monaghan's form delivers
//!   92% and 99%. That is why Monaghan's form is the default (the Poiseuille test uses h/dx = 2).
//! * Artificial viscosity (Monaghan 1992): Π_ab = -α c̄ μ_ab/ρ̄, μ_ab = h v_ab·r_ab/(r² + 0.01h²),
//!   only for approaching pairs (v_ab·r_ab < 0).
//!
//! For equal fluids 2ν_aν_b/(ν_aρ_a + ν_bρ_b) = ν/ρ̄, the single-fluid eq. 10 coefficient.

use serde::{Deserialize, Serialize};

/// Which laminar viscosity formula (`simulation.viscosity_form`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LaminarForm {
    /// Monaghan's eq. 10/11 with `h|r|` in the denominator, constant calibrated (default).
    #[default]
    Laminar,
    /// The `r² + 0.01h²` variant.
    LaminarR2,
}

/// The mixed coefficient 2ν_aν_b/(ν_aρ_a + ν_bρ_b) of Monaghan eq. 11 (= ν/ρ̄ for one fluid).
#[inline(always)]
pub fn mixed_nu_over_rho(nu_a: f64, rho_a: f64, nu_b: f64, rho_b: f64) -> f64 {
    let den = nu_a * rho_a + nu_b * rho_b;
    if den > 0.0 {
        2.0 * nu_a * nu_b / den
    } else {
        0.0
    }
}

/// Laminar Π_ab (without the sign convention of the sum: acceleration is -m_b Π_ab ∇_a W_ab).
///
/// `c` is the form's constant ([`constant`]); `nu_over_rho` from [`mixed_nu_over_rho`]; `vr = v_ab·r_ab`.
#[inline(always)]
pub fn laminar(form: LaminarForm, c: f64, nu_over_rho: f64, vr: f64, r: f64, r2: f64, h: f64) -> f64 {
    match form {
        LaminarForm::Laminar => -c * nu_over_rho * vr / (h * r),
        LaminarForm::LaminarR2 => -c * nu_over_rho * vr / (r2 + 0.01 * h * h),
    }
}

/// The constant C of a laminar form for a kernel in `dim` dimensions (see the module docs).
pub fn constant(form: LaminarForm, kernel: crate::kernel::KernelKind, dim: usize) -> f64 {
    use crate::kernel::Kernel;
    let d = dim as f64;
    match form {
        LaminarForm::LaminarR2 => 2.0 * (d + 2.0),
        LaminarForm::Laminar => {
            // ⟨q⟩ = ∫ (r/h) W dV by the midpoint rule (h = 1).
            let k = kernel.build(1.0, dim);
            let n = 20_000;
            let dr = k.support() / n as f64;
            let mean_q: f64 = (0..n)
                .map(|i| {
                    let r = (i as f64 + 0.5) * dr;
                    let shell = if dim == 2 { 2.0 * std::f64::consts::PI * r } else { 4.0 * std::f64::consts::PI * r * r };
                    r * k.w(r) * shell * dr
                })
                .sum();
            2.0 * d * (d + 2.0) / ((d + 1.0) * mean_q)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::KernelKind;

    #[test]
    fn monaghan_constant_is_8_for_wendland_c2_in_2d() {
        // ⟨q⟩ = 2/3 for Wendland C2 in 2D, so the calibrated constant is Monaghan's 8.
        assert!((constant(LaminarForm::Laminar, KernelKind::WendlandC2, 2) - 8.0).abs() < 1e-6);
        assert_eq!(constant(LaminarForm::LaminarR2, KernelKind::CubicSpline, 3), 10.0);
    }
}

/// Artificial viscosity Π_ab (Monaghan 1992) for one pair.
#[inline(always)]
pub fn artificial(alpha: f64, c_mean: f64, rho_mean: f64, vr: f64, r2: f64, h: f64) -> f64 {
    if vr < 0.0 {
        let mu = h * vr / (r2 + 0.01 * h * h);
        -alpha * c_mean * mu / rho_mean
    } else {
        0.0
    }
}
