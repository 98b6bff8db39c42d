//! Boundary force particles (Monaghan & Kajtar 2009, CPC 180, 1811; formula in
//! [`crate::boundary::force_particles`]): a force of distance only between fluid and boundary
//! particles, and between bodies and other solids on contact.

use super::{FusedTerm, State};
use crate::boundary::force_particles::boundary_force;
use crate::dim::Dim;

/// How the force is applied to the destination.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// Fluid destination repelled by boundary force particles of strength `strength`.
    Fluid,
    /// A body's boundary force particle (strength `strength`), destination, feeling the reaction
    /// of the fluid source it repels: per unit mass of i, m_j f_ji with the sign reversed.
    Reaction,
    /// A free body's particle in contact with a wall, boundary or another body's particles.
    Contact,
}

/// The MK2009 force between two sets; `strength` = K/β^(d−1) of the pair.
#[derive(Clone, Copy, Debug)]
pub struct BoundaryForce {
    /// K/β^(d−1) [m²/s²].
    pub strength: f64,
    /// 1/h.
    pub inv_h: f64,
    /// How it acts.
    pub role: Role,
}

impl<D: Dim> FusedTerm<D, D::Vector> for BoundaryForce {
    fn describe(&self) -> String {
        let what = match self.role {
            Role::Fluid => "boundary_force",
            Role::Reaction => "boundary_force reaction",
            Role::Contact => "contact",
        };
        format!("{what}: Monaghan & Kajtar 2009, K/β^(d-1) = {:.4e} m²/s²", self.strength)
    }
    #[inline(always)]
    fn pair(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, r: f64, _fac: f64, acc: &mut D::Vector) {
        let r2 = r * r;
        let f = match self.role {
            Role::Fluid | Role::Contact => boundary_force(self.strength, r2, r, self.inv_h, s.m[i], s.m[j]),
            Role::Reaction => boundary_force(self.strength, r2, r, self.inv_h, s.m[j], s.m[i]) * (s.m[j] / s.m[i]),
        };
        *acc += r_ij * f;
    }
}
