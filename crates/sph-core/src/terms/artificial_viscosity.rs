//! Artificial viscosity (Monaghan 1992): dv_i/dt = −Σ_j m_j Π_ij ∇_i W_ij with
//! Π_ij = −α c̄ μ_ij/ρ̄, μ_ij = h v_ij·r_ij/(r² + 0.01h²), for approaching pairs only.

use super::{PairTerm, State};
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

impl<D: Dim> PairTerm<D, D::Vector> for ArtificialViscosity {
    fn describe(&self) -> String {
        format!("artificial_viscosity: Monaghan 1992, α = {}, c̄ = {:.4} m/s", self.alpha, self.c_mean)
    }
    fn add(&self, s: &State<'_, D>, dst: Range<usize>, pairs: &Pairs<D>, out: &mut [D::Vector]) {
        for (k, i) in dst.enumerate() {
            let (rho_i, v_i) = (s.rho[i], s.v[i]);
            let mut acc = D::Vector::default();
            for q in pairs.of(k) {
                let j = q.j as usize;
                let (r_ij, r) = (q.r_ij, q.r);
                let pi = viscosity::artificial(self.alpha, self.c_mean, 0.5 * (rho_i + s.rho[j]), D::dot(v_i - s.v[j], r_ij), r * r, self.h);
                acc -= r_ij * (q.fac * s.m[j] * pi);
            }
            out[k] += acc;
        }
    }
    fn boxed(&self) -> Box<dyn PairTerm<D, D::Vector>> {
        Box::new(*self)
    }
}
