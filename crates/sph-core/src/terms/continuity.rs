//! Continuity equation (Monaghan, "Applications of SPH to engineering fluid dynamics", eq. 8):
//! dρ_i/dt = Σ_j m_j v_ij · ∇_i W_ij.

use super::{PairTerm, State};
use crate::dim::Dim;
use crate::equations::continuity::continuity;
use crate::neighbours::Pairs;
use std::ops::Range;

/// The continuity sum.
#[derive(Clone, Copy, Debug, Default)]
pub struct Continuity;

impl<D: Dim> PairTerm<D, f64> for Continuity {
    fn describe(&self) -> String {
        "continuity: dρ/dt = Σ m_j v_ij·∇W (Monaghan eq. 8)".into()
    }
    fn add(&self, s: &State<'_, D>, dst: Range<usize>, pairs: &Pairs<D>, out: &mut [f64]) {
        for (k, i) in dst.enumerate() {
            let v_i = s.v[i];
            let mut dr = 0.0;
            for p in pairs.of(k) {
                let j = pairs.j[p] as usize;
                dr += continuity::<D>(s.m[j], v_i - s.v[j], pairs.r_ij[p] * pairs.fac[p]);
            }
            out[k] += dr;
        }
    }
    fn boxed(&self) -> Box<dyn PairTerm<D, f64>> {
        Box::new(*self)
    }
}
