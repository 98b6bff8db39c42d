//! Laminar viscosity for one or several fluids (Monaghan, "Applications of SPH to engineering fluid
//! dynamics", eqs. 10-11; constants in [`crate::equations::viscosity`]):
//! dv_i/dt = −Σ_j m_j Π_ij ∇_i W_ij with Π_ij = −C · 2ν_iν_j/(ν_iρ_i + ν_jρ_j) · v_ij·r_ij/(h|r_ij|).
//!
//! Against wall or solid particles the partner's velocity is its mirrored velocity 2 v_wall − ṽ
//! (Adami, Hu & Adams 2012), so walls and pressure-coupled bodies are no-slip.

use super::{Inlinable, Mirror, PairTerm, State};
use crate::dim::Dim;
use crate::equations::viscosity::{self, LaminarForm};
use crate::neighbours::Pairs;
use std::ops::Range;

/// Laminar viscosity between two sets with kinematic viscosities `nu_i` (destination) and `nu_j`.
#[derive(Clone, Copy, Debug)]
pub struct LaminarViscosity {
    /// Which formula.
    pub form: LaminarForm,
    /// Its constant C.
    pub c: f64,
    /// Smoothing length [m].
    pub h: f64,
    /// ν of the destination set [m²/s].
    pub nu_i: f64,
    /// ν of the source set [m²/s].
    pub nu_j: f64,
    /// Which side carries a mirrored velocity.
    pub mirror: Mirror,
}

impl LaminarViscosity {
    /// The velocities of i and j the term sees (the mirrored one on a wall or solid side).
    #[inline(always)]
    pub fn velocities<D: Dim>(&self, s: &State<'_, D>, i: usize, j: usize) -> (D::Vector, D::Vector) {
        let v_i = if self.mirror == Mirror::Destination { s.v_wall[i] } else { s.v[i] };
        let v_j = if self.mirror == Mirror::Source { s.v_wall[j] } else { s.v[j] };
        (v_i, v_j)
    }

    /// The acceleration of i from the pair (i, j) (the walk inlines it when it stores no pairs).
    #[inline(always)]
    pub fn pair<D: Dim>(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, r: f64, fac: f64) -> D::Vector {
        let (v_i, v_j) = self.velocities(s, i, j);
        let nr = viscosity::mixed_nu_over_rho(self.nu_i, s.rho[i], self.nu_j, s.rho[j]);
        let pi = viscosity::laminar(self.form, self.c, nr, D::dot(v_i - v_j, r_ij), r, r * r, self.h);
        -(r_ij * (fac * s.m[j] * pi))
    }
}

impl<D: Dim> PairTerm<D, D::Vector> for LaminarViscosity {
    fn describe(&self) -> String {
        let form = match self.form {
            LaminarForm::Laminar => "laminar, h|r| form",
            LaminarForm::LaminarR2 => "laminar_r2, r²+0.01h² form",
        };
        let wall = match self.mirror {
            Mirror::None => "",
            _ => ", no-slip (mirrored wall velocity)",
        };
        format!("viscosity: {form} (Monaghan eq. 11, C = {:.4}, ν {:e}/{:e} m²/s{wall})", self.c, self.nu_i, self.nu_j)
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
        Some(Inlinable::LaminarViscosity(*self))
    }
    fn boxed(&self) -> Box<dyn PairTerm<D, D::Vector>> {
        Box::new(*self)
    }
}
