//! Viscous terms Π_ab for the momentum equation.
//!
//! * Laminar viscosity, several fluids (seed eq. 11, multi-viscosity form), in the variant with
//!   `r² + 0.01h²` in the denominator (Monaghan 2005, Rep. Prog. Phys. 68, §6.?; Cleary & Monaghan 1999):
//!   Π_ab = -2(d+2) · 2ν_aν_b/(ν_aρ_a + ν_bρ_b) · (v_ab·r_ab)/(r² + 0.01h²).
//!   A Taylor expansion of the sum gives ν(∇²v + 2∇(∇·v)) for any kernel, so this delivers the
//!   configured ν exactly in the continuum limit: it is the default (`laminar`).
//! * The seed's eq. 10/11 as printed, with `h|r_ab|` instead of `r²` (`laminar_seed`): its effective
//!   viscosity is ν (d+1)/d · ⟨|r|⟩_W / h, which depends on the kernel and is not ν in general.
//! * Artificial viscosity (Monaghan 1992): Π_ab = -α c̄ μ_ab/ρ̄, μ_ab = h v_ab·r_ab/(r² + 0.01h²),
//!   only for approaching pairs (v_ab·r_ab < 0).
//!
//! For equal fluids 2ν_aν_b/(ν_aρ_a + ν_bρ_b) = ν/ρ̄, the single-fluid eq. 10 coefficient.

use serde::{Deserialize, Serialize};

/// Which laminar viscosity formula (`simulation.viscosity_form`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LaminarForm {
    /// `r² + 0.01h²` denominator: exact ν in the continuum limit (default).
    #[default]
    Laminar,
    /// The seed paper's eq. 10/11 with `h|r|` in the denominator.
    LaminarSeed,
}

/// The mixed coefficient 2ν_aν_b/(ν_aρ_a + ν_bρ_b) of seed eq. 11 (= ν/ρ̄ for one fluid).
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
/// `k_dim` is 2(d+2); `nu_over_rho` from [`mixed_nu_over_rho`]; `vr = v_ab·r_ab`.
#[inline(always)]
pub fn laminar(form: LaminarForm, k_dim: f64, nu_over_rho: f64, vr: f64, r: f64, r2: f64, h: f64) -> f64 {
    match form {
        LaminarForm::Laminar => -k_dim * nu_over_rho * vr / (r2 + 0.01 * h * h),
        LaminarForm::LaminarSeed => -k_dim * nu_over_rho * vr / (h * r),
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
