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
//! With several fluids the same rule holds with Monaghan & Rafiee's (P_i + P_j)/(ρ_i ρ_j) form
//! ([`MultiFluidWallPressure`]): layers under a free surface meet dry wall particles above the top
//! fluid exactly as one fluid does (the 1.8:1 two-layer tank's corner particle reached 1.3% of
//! √(gH) with them in), while a wall beside air in a closed tank stays wet (the air around it is
//! not above the background pressure with the wall below it, or the wall's support is full).
//!
//! Not for bodies (`registry::wall_pressure`): with their dry solid particles left out the
//! floating box's and cylinder's drafts came nearer Archimedes' (−0.58%, −0.37% against −1.06%,
//! −0.82%), but a particle switched in or out of the term as the body moves through the surface
//! changes the energy: the raft released in still water (tests/joints.rs) lost 0.150 J to the
//! scheme instead of 0.114 J, too much to check its damper's 0.77 J.

use super::{FusedTerm, State};
use crate::dim::Dim;
use crate::equations::momentum::pressure_factor;
use super::multi_fluid_pressure::pressure_factor as multi_fluid_factor;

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

/// Monaghan & Rafiee's multi-fluid pressure term for fluid–wall pairs, zero for a dry wall particle.
#[derive(Clone, Copy, Debug, Default)]
pub struct MultiFluidWallPressure;

impl<D: Dim> FusedTerm<D, D::Vector> for MultiFluidWallPressure {
    fn describe(&self) -> String {
        "pressure: -Σ m_j (P_i + P_j)/(ρ_i ρ_j) ∇W (Monaghan & Rafiee 2013), dry wall particles (above the free surface) left out".into()
    }
    #[inline(always)]
    fn pair(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, _r: f64, fac: f64, acc: &mut D::Vector) {
        *acc -= r_ij * (fac * s.m[j] * s.wet[i] * s.wet[j] * multi_fluid_factor(s.pr2[i], s.rho[i], s.pr2[j], s.rho[j]));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::D2;
    use crate::terms::multi_fluid_pressure::MultiFluidPressure;
    use glam::DVec2;

    /// A wet wall particle gives Monaghan & Rafiee's term exactly; a dry one nothing.
    #[test]
    fn multi_fluid_wall_term_is_the_multi_fluid_term_for_a_wet_particle_and_zero_for_a_dry_one() {
        let (rho, m, p) = ([1000.0, 1.2], [0.4, 0.4], [3.0e3, 2.0e3]);
        let pr2 = [p[0] / (rho[0] * rho[0]), p[1] / (rho[1] * rho[1])];
        let x = [DVec2::ZERO, DVec2::new(0.01, 0.0)];
        let v = [DVec2::ZERO; 2];
        let r_ij = x[0] - x[1];
        for (wet, scale) in [([1.0, 1.0], 1.0), ([1.0, 0.0], 0.0)] {
            let s = State::<D2> { x: &x, v: &v, rho: &rho, m: &m, pr2: &pr2, vol: &[], v_wall: &[], wet: &wet, rho0: &[] };
            let (mut wall, mut plain) = (DVec2::ZERO, DVec2::ZERO);
            FusedTerm::<D2, DVec2>::pair(&MultiFluidWallPressure, &s, 0, 1, r_ij, 0.01, -3.0, &mut wall);
            FusedTerm::<D2, DVec2>::pair(&MultiFluidPressure, &s, 0, 1, r_ij, 0.01, -3.0, &mut plain);
            assert!((wall - plain * scale).length() <= 1e-14 * plain.length(), "wet {wet:?}: {wall} against {plain}");
        }
    }
}
