//! Continuity in the volume form for several fluids (Monaghan & Rafiee 2013; Colagrossi &
//! Landrini 2003, J. Comput. Phys. 191, 448): dρ_i/dt = ρ_i Σ_j (m_j/ρ_j) v_ij · ∇_i W_ij.
//!
//! The neighbour enters through its volume m_j/ρ_j only, so a heavy neighbour does not raise the
//! density rate of a light particle by the density ratio (the mass form Σ_j m_j v_ij·∇W does),
//! and a 1000:1 interface stays sharp.

use super::{FusedTerm, State};
use crate::dim::Dim;

/// The volume-form continuity sum.
#[derive(Clone, Copy, Debug, Default)]
pub struct VolumeContinuity;

impl<D: Dim> FusedTerm<D, f64> for VolumeContinuity {
    fn describe(&self) -> String {
        "continuity: dρ/dt = ρ_i Σ V_j v_ij·∇W (volume form, Monaghan & Rafiee 2013)".into()
    }
    #[inline(always)]
    fn pair(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, _r: f64, fac: f64, acc: &mut f64) {
        *acc += s.rho[i] * (s.m[j] / s.rho[j]) * fac * D::dot(s.v[i] - s.v[j], r_ij);
    }
}
