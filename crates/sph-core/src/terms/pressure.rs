//! Pressure term of the momentum equation (Monaghan 1992; Monaghan, "Applications of SPH to
//! engineering fluid dynamics", eq. 7): dv_i/dt = −Σ_j m_j (P_i/ρ_i² + P_j/ρ_j²) ∇_i W_ij.
//!
//! The pair term is antisymmetric in (i, j), so total linear momentum is conserved to round-off;
//! evaluated with i a body's solid particle and j fluid it is the exact reaction the body feels.

use super::{PairTerm, State};
use crate::dim::Dim;
use crate::equations::momentum::pressure_factor;
use crate::neighbours::Pairs;
use std::ops::Range;

/// The symmetric pressure term.
#[derive(Clone, Copy, Debug, Default)]
pub struct Pressure;

impl<D: Dim> PairTerm<D, D::Vector> for Pressure {
    fn describe(&self) -> String {
        "pressure: -Σ m_j (P_i/ρ_i² + P_j/ρ_j²) ∇W (Monaghan 1992)".into()
    }
    fn add(&self, s: &State<'_, D>, dst: Range<usize>, pairs: &Pairs<D>, out: &mut [D::Vector]) {
        for (k, i) in dst.enumerate() {
            let pr_i = s.pr2[i];
            let mut acc = D::Vector::default();
            for p in pairs.of(k) {
                let j = pairs.j[p] as usize;
                acc -= pairs.r_ij[p] * (pairs.fac[p] * s.m[j] * pressure_factor(pr_i, s.pr2[j]));
            }
            out[k] += acc;
        }
    }
    fn boxed(&self) -> Box<dyn PairTerm<D, D::Vector>> {
        Box::new(*self)
    }
}
