//! Continuity equation (Monaghan, "Applications of SPH to engineering fluid dynamics", eq. 8):
//! dρ_i/dt = Σ_j m_j v_ij · ∇_i W_ij.

use super::{FusedTerm, State};
use crate::dim::Dim;
use crate::equations::continuity::continuity;

/// The continuity sum.
#[derive(Clone, Copy, Debug, Default)]
pub struct Continuity;

impl<D: Dim> FusedTerm<D, f64> for Continuity {
    fn describe(&self) -> String {
        "continuity: dρ/dt = Σ m_j v_ij·∇W (Monaghan eq. 8)".into()
    }
    #[inline(always)]
    fn pair(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, _r: f64, fac: f64, acc: &mut f64) {
        *acc += continuity::<D>(s.m[j], s.v[i] - s.v[j], r_ij * fac);
    }
}
