//! Pressure term of the momentum equation (Monaghan 1992; Monaghan, "Applications of SPH to
//! engineering fluid dynamics", eq. 7): dv_i/dt = −Σ_j m_j (P_i/ρ_i² + P_j/ρ_j²) ∇_i W_ij.
//!
//! The pair term is antisymmetric in (i, j), so total linear momentum is conserved to round-off;
//! evaluated with i a body's solid particle and j fluid it is the exact reaction the body feels.

use super::{FusedTerm, State};
use crate::dim::Dim;
use crate::equations::momentum::pressure_factor;

/// The symmetric pressure term.
#[derive(Clone, Copy, Debug, Default)]
pub struct Pressure;

impl<D: Dim> FusedTerm<D, D::Vector> for Pressure {
    fn describe(&self) -> String {
        "pressure: -Σ m_j (P_i/ρ_i² + P_j/ρ_j²) ∇W (Monaghan 1992)".into()
    }
    #[inline(always)]
    fn pair(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, _r: f64, fac: f64, acc: &mut D::Vector) {
        *acc -= r_ij * (fac * s.m[j] * pressure_factor(s.pr2[i], s.pr2[j]));
    }
}
