//! Pressure part of the momentum equation (Monaghan eq. 7):
//! dv_a/dt = -Σ_b m_b (P_a/ρ_a² + P_b/ρ_b² + Π_ab) ∇_a W_ab.
//!
//! The pair term is antisymmetric in (a, b), so total linear momentum is conserved to round-off.

/// The symmetric pressure factor P_a/ρ_a² + P_b/ρ_b², given both halves.
#[inline(always)]
pub fn pressure_factor(p_over_rho2_a: f64, p_over_rho2_b: f64) -> f64 {
    p_over_rho2_a + p_over_rho2_b
}
