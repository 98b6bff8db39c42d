//! Pressure term for several fluids (Monaghan & Rafiee 2013, "A simple SPH algorithm for
//! multi-fluid flow with high density ratios", Int. J. Numer. Meth. Fluids 71, 537):
//! dv_i/dt = −Σ_j m_j (P_i + P_j)/(ρ_i ρ_j) ∇_i W_ij.
//!
//! Paired with the volume form of the continuity equation ([`super::volume_continuity`]) it is
//! the variationally consistent pair (Bonet & Lok 1999), and unlike P_i/ρ_i² + P_j/ρ_j² it does
//! not weight a light neighbour's pressure by 1/ρ_j² (a 10⁶ jump at 1000:1). Antisymmetric in
//! (i, j): linear momentum is conserved to round-off.

use super::{FusedTerm, State};
use crate::dim::Dim;

/// The multi-fluid pressure term.
#[derive(Clone, Copy, Debug, Default)]
pub struct MultiFluidPressure;

/// (P_i + P_j)/(ρ_i ρ_j) from P/ρ² and ρ of both particles.
#[inline(always)]
pub fn pressure_factor(pr2_i: f64, rho_i: f64, pr2_j: f64, rho_j: f64) -> f64 {
    (pr2_i * rho_i) / rho_j + (pr2_j * rho_j) / rho_i
}

impl<D: Dim> FusedTerm<D, D::Vector> for MultiFluidPressure {
    fn describe(&self) -> String {
        "pressure: -Σ m_j (P_i + P_j)/(ρ_i ρ_j) ∇W (Monaghan & Rafiee 2013)".into()
    }
    #[inline(always)]
    fn pair(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, _r: f64, fac: f64, acc: &mut D::Vector) {
        *acc -= r_ij * (fac * s.m[j] * pressure_factor(s.pr2[i], s.rho[i], s.pr2[j], s.rho[j]));
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn factor_is_the_sum_over_the_density_product() {
        let (p_i, rho_i, p_j, rho_j) = (3.0e4, 1000.0, 2.9e4, 1.2);
        let f = super::pressure_factor(p_i / (rho_i * rho_i), rho_i, p_j / (rho_j * rho_j), rho_j);
        assert!((f - (p_i + p_j) / (rho_i * rho_j)).abs() < 1e-12 * f);
    }
}
