//! Artificial viscosity (Monaghan 1992): dv_i/dt = −Σ_j m_j Π_ij ∇_i W_ij with
//! Π_ij = −α c̄ μ_ij/ρ̄, μ_ij = h v_ij·r_ij/(r² + 0.01h²), for approaching pairs only.

use super::{Inlinable, PairTerm, State};
use crate::dim::Dim;
use crate::equations::viscosity;
use crate::neighbours::Pairs;
use std::ops::Range;

/// Artificial viscosity between two sets with mean sound speed `c_mean`.
#[derive(Clone, Copy, Debug)]
pub struct ArtificialViscosity {
    /// α.
    pub alpha: f64,
    /// ½(c_i + c_j) of the two sets [m/s].
    pub c_mean: f64,
    /// Smoothing length [m].
    pub h: f64,
}

impl ArtificialViscosity {
    /// The acceleration of i from the pair (i, j) (the walk inlines it when it stores no pairs).
    #[inline(always)]
    pub fn pair<D: Dim>(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, r: f64, fac: f64) -> D::Vector {
        let pi = viscosity::artificial(self.alpha, self.c_mean, 0.5 * (s.rho[i] + s.rho[j]), D::dot(s.v[i] - s.v[j], r_ij), r * r, self.h);
        -(r_ij * (fac * s.m[j] * pi))
    }
}

impl<D: Dim> PairTerm<D, D::Vector> for ArtificialViscosity {
    fn describe(&self) -> String {
        format!("artificial_viscosity: Monaghan 1992, α = {}, c̄ = {:.4} m/s", self.alpha, self.c_mean)
    }
    fn add(&self, s: &State<'_, D>, dst: Range<usize>, pairs: &Pairs<D>, out: &mut [D::Vector]) {
        for (k, i) in dst.enumerate() {
            let mut acc = D::Vector::default();
            for q in pairs.of(k) {
                acc += self.pair(s, i, q.j as usize, q.r_ij, q.r, q.fac);
            }
            out[k] += acc;
        }
    }
    fn inline(&self) -> Option<Inlinable<D>> {
        Some(Inlinable::ArtificialViscosity(*self))
    }
    fn boxed(&self) -> Box<dyn PairTerm<D, D::Vector>> {
        Box::new(*self)
    }
}
