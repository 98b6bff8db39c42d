//! Pressure term between fluid and the particles of fixed `adami2012` walls: the symmetric term of
//! [`super::pressure`], −m_j (P_i/ρ_i² + P_j/ρ_j²) ∇W_ij, left out for a *dry* wall particle: one
//! beyond the free surface (below).
//!
//! Why. The wall particles of Adami, Hu & Adams (2012) stand for the fluid continued into the wall
//! (their pressure is the fluid's, extrapolated with the hydrostatic term). Below the free surface
//! that continuation is a mirror of the fluid. Above it, the mirror of the air beside the wall is
//! no particle at all, but the wall's particles are still there: the extrapolation gives them the
//! hydrostatic pressure continued up, negative (−ρg·height above the surface), and the term then
//! pulls the corner particle of the water into the wall and pushes the one below it out (in the
//! still tank, 0.028 g and 0.024 g sideways from the first step; the corner particle then reached
//! 1.38% of √(gH)). Clamping their pressure at zero is no mirror either: the P_i/ρ_i² half of the
//! term still pushes the fluid away from the wall (0.054 g; 2.5% of √(gH)). Leaving the dry
//! particles out of this term restores the mirror: at rest every fluid particle next to a wall
//! feels what the one in the middle of the tank at its height feels, to 3·10⁻⁴ g, in 2D and at the
//! vertical edges of a 3D tank (0.40% of √(gH) in the still tank; validation/walls.md). A particle
//! is dry when the hydrostatic term takes its extrapolated pressure to or below the background
//! pressure (zero by default, the free surface's) while the fluid around it is above it: the free
//! surface lies between the fluid and the particle. In hydrostatic water the wall particles below
//! the surface line are wet, those above it dry; a wall under suction in a confined flow (the fluid
//! around it below the background too) stays wet, and without gravity no wall particle is dry. Nor
//! is a particle whose kernel support fluid and walls fill, such as a lid's (its extrapolated
//! pressure is below the background too, but no free surface lies there; `stages::solid_pressure`).
//! Dry particles stay in the continuity equation and the viscous terms, so fluid thrown at a dry wall still
//! compresses against it, and its pressure (extrapolated onto the wall) then wets it.
//!
//! Not for bodies (`registry::wall_pressure`): with their dry solid particles left out the
//! floating box's and cylinder's drafts came nearer Archimedes' (−0.58%, −0.37% against −1.06%,
//! −0.82%), but a particle switched in or out of the term as the body moves through the surface
//! changes the energy: the raft released in still water (tests/joints.rs) lost 0.150 J to the
//! scheme instead of 0.114 J, too much to check its damper's 0.77 J.

use super::{FusedTerm, State};
use crate::dim::Dim;
use crate::equations::momentum::pressure_factor;

/// The symmetric pressure term for fluid–wall pairs, zero for a dry wall particle.
#[derive(Clone, Copy, Debug, Default)]
pub struct WallPressure;

impl<D: Dim> FusedTerm<D, D::Vector> for WallPressure {
    fn describe(&self) -> String {
        "pressure: -Σ m_j (P_i/ρ_i² + P_j/ρ_j²) ∇W, dry wall particles (above the free surface) left out".into()
    }
    #[inline(always)]
    fn pair(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, _r: f64, fac: f64, acc: &mut D::Vector) {
        *acc -= r_ij * (fac * s.m[j] * s.wet[i] * s.wet[j] * pressure_factor(s.pr2[i], s.pr2[j]));
    }
}
