//! Which terms act between which particle sets, built from the assembled [`Physics`]: the one
//! place a new term is registered. Each function returns the terms for one (destination, source)
//! pair of sets; an empty list means the pair does not interact in that pass.
//!
//! | destination ← source | forces | density rate |
//! |---|---|---|
//! | fluid ← fluid | pressure, viscosity, artificial viscosity, interface repulsion (unlike fluids) | continuity, density diffusion (same fluid) |
//! | fluid ← wall | pressure, viscosity (no-slip), artificial viscosity | continuity, density diffusion |
//! | fluid ← solid (pressure-coupled body, `adami2012` wall) | pressure (a wall's dry particles left out), viscosity (no-slip), artificial viscosity | continuity |
//! | fluid ← boundary force particles (fixed or on a body) | boundary force | — |
//! | solid ← fluid | the reaction: pressure, viscosity, artificial viscosity | — |
//! | fluid ← skin, skin ← fluid | as fluid ← solid and solid ← fluid | continuity (fluid) |
//! | body boundary force particle ← fluid | boundary force reaction | — |
//! | free body ← wall, boundary, other bodies | contact (boundary force) | — |
//! | measured wall ← fluid (force gauge) | the reaction (as for solids / boundary force particles) | — |
//! | free body ← wall, boundary, other bodies (not those joined to it) | contact (boundary force) | — |
//! | wall ← fluid, wall | — | continuity, density diffusion |
//! | wall ← solid | — | continuity |
//!
//! With several fluids the pressure term is Monaghan & Rafiee's (P_i + P_j)/(ρ_i ρ_j) form and the
//! continuity equation their volume form, in every binding (`docs/architecture.md`).

use super::artificial_viscosity::ArtificialViscosity;
use super::boundary_force::{BoundaryForce, Role};
use super::continuity::Continuity;
use super::density_diffusion::DensityDiffusion;
use super::laminar_viscosity::LaminarViscosity;
use super::interface_repulsion::InterfaceRepulsion;
use super::multi_fluid_pressure::MultiFluidPressure;
use super::pressure::Pressure;
use super::wall_pressure::{MultiFluidWallPressure, WallPressure};
use super::volume_continuity::VolumeContinuity;
use super::{ForceCore, Mirror, PairTerm, RateCore};
use crate::dim::Dim;
use crate::equations::density_diffusion::DiffusionModel;
use crate::particles::{ParticleSet, SetKind};
use crate::physics::Physics;

/// The fluid (material) whose constants a set uses, if it carries a pressure from an EOS.
fn fluid_of(set: &ParticleSet) -> Option<usize> {
    match set.kind {
        SetKind::Fluid { fluid } | SetKind::Wall { fluid } => Some(fluid),
        _ => None,
    }
}

/// Viscous terms of a pair whose destination fluid is `a` (ν, c of the pair) and `mirror` side.
fn viscous<D: Dim>(phys: &Physics<D>, nu: (f64, f64), c_mean: f64, mirror: Mirror, out: &mut Vec<Box<dyn PairTerm<D, D::Vector>>>) {
    if let Some(v) = phys.viscosity {
        out.push(Box::new(LaminarViscosity { form: v.form, c: v.c, h: phys.h, nu_i: nu.0, nu_j: nu.1, mirror }));
    }
    if let Some(a) = phys.artificial_viscosity {
        out.push(Box::new(ArtificialViscosity { alpha: a.alpha, c_mean, h: phys.h }));
    }
}

/// The pressure term of every pressure binding: Monaghan & Rafiee's (P_i + P_j)/(ρ_i ρ_j) form
/// when the scene has several fluids, else P_i/ρ_i² + P_j/ρ_j². One form for all bindings, so a
/// body's or a gauge's reaction is exact.
fn pressure<D: Dim>(phys: &Physics<D>) -> ForceCore {
    if phys.multi_fluid.is_some() {
        ForceCore::MultiFluidPressure(MultiFluidPressure)
    } else {
        ForceCore::Pressure(Pressure)
    }
}

/// The pressure term between fluid and `adami2012` wall particles, dry wall particles left out:
/// [`WallPressure`] with one fluid, [`MultiFluidWallPressure`] (Monaghan & Rafiee's form) with
/// several. Bodies keep the plain term: switching their solid
/// particles in and out of the term as they pierce the surface broke tests/joints.rs's energy
/// balance of the raft released in still water (validation/walls.md).
fn wall_pressure<D: Dim>(phys: &Physics<D>) -> ForceCore {
    if phys.multi_fluid.is_some() {
        ForceCore::MultiFluidWallPressure(MultiFluidWallPressure)
    } else {
        ForceCore::WallPressure(WallPressure)
    }
}

/// The terms of one binding: the core term fused into the walk, and the optional terms.
pub type Terms<D, O, C> = (Option<C>, Vec<Box<dyn PairTerm<D, O>>>);

/// Terms adding to the acceleration of set `dst` from set `src`.
pub fn force_terms<D: Dim>(phys: &Physics<D>, sets: &[ParticleSet], dst: usize, src: usize) -> Terms<D, D::Vector, ForceCore> {
    let (d, s) = (&sets[dst], &sets[src]);
    let mats = &phys.materials;
    let strength = |g: usize| phys.boundary_groups[g].strength;
    let inv_h = 1.0 / phys.h;
    let mut t: Vec<Box<dyn PairTerm<D, D::Vector>>> = Vec::new();
    let mut core = None;
    match (d.kind, s.kind) {
        (SetKind::Fluid { fluid: a }, _) => match s.kind {
            SetKind::Fluid { fluid: b } | SetKind::Wall { fluid: b } => {
                core = Some(pressure(phys));
                let (nu_j, mirror) = if s.is_fluid() { (mats[b].nu, Mirror::None) } else { (mats[a].nu, Mirror::Source) };
                viscous(phys, (mats[a].nu, nu_j), 0.5 * (mats[a].eos.c0 + mats[b].eos.c0), mirror, &mut t);
                let (r0a, r0b) = (mats[a].eos.rho0, mats[b].eos.rho0);
                if let (Some(mf), true) = (phys.multi_fluid, s.is_fluid() && r0a != r0b) {
                    if mf.repulsion > 0.0 {
                        t.push(Box::new(InterfaceRepulsion { epsilon: mf.repulsion, strength: mf.repulsion * (r0a - r0b).abs() / (r0a + r0b) }));
                    }
                }
            }
            SetKind::SolidWall { slip: true, .. } => core = Some(wall_pressure(phys)),
            SetKind::Body { solid: true, .. } | SetKind::SolidWall { .. } | SetKind::Skin { .. } => {
                core = Some(if s.is_fluid_facing_wall() { wall_pressure(phys) } else { pressure(phys) });
                viscous(phys, (mats[a].nu, mats[a].nu), mats[a].eos.c0, Mirror::Source, &mut t);
            }
            SetKind::BoundaryForce { group } | SetKind::Body { solid: false, group, .. } => {
                core = Some(ForceCore::BoundaryForce(BoundaryForce { strength: strength(group), inv_h, role: Role::Fluid }));
            }
        },
        (SetKind::Body { solid, group, body }, _) => {
            match s.kind {
                SetKind::Fluid { fluid: a } if solid => {
                    core = Some(pressure(phys));
                    viscous(phys, (mats[a].nu, mats[a].nu), mats[a].eos.c0, Mirror::Destination, &mut t);
                }
                SetKind::Fluid { .. } => core = Some(ForceCore::BoundaryForce(BoundaryForce { strength: strength(group), inv_h, role: Role::Reaction })),
                _ if !phys.boundary_groups[group].free_body => {}
                SetKind::Wall { .. } | SetKind::SolidWall { .. } => {
                    core = Some(ForceCore::BoundaryForce(BoundaryForce { strength: strength(group), inv_h, role: Role::Contact }))
                }
                SetKind::BoundaryForce { group: g2 } => {
                    core = Some(ForceCore::BoundaryForce(BoundaryForce { strength: 0.5 * (strength(group) + strength(g2)), inv_h, role: Role::Contact }))
                }
                SetKind::Body { body: other, group: g2, .. } if other != body && !phys.linked_bodies.iter().any(|&(a, b)| (a, b) == (body, other) || (b, a) == (body, other)) => {
                    core = Some(ForceCore::BoundaryForce(BoundaryForce { strength: 0.5 * (strength(group) + strength(g2)), inv_h, role: Role::Contact }))
                }
                // A body and the skin on it are held together by the skin's springs.
                SetKind::Body { .. } | SetKind::Skin { .. } => {}
            }
        }
        // Skin particles feel the fluid's reaction (their springs hold them to each other and to
        // the bodies; they touch nothing else).
        (SetKind::Skin { .. }, SetKind::Fluid { fluid: a }) => {
            core = Some(pressure(phys));
            viscous(phys, (mats[a].nu, mats[a].nu), mats[a].eos.c0, Mirror::Destination, &mut t);
        }
        (SetKind::Skin { .. }, _) => {}
        // A measured wall (a force gauge names it) feels the reaction of the fluid's pair terms.
        (SetKind::Wall { fluid: b } | SetKind::SolidWall { fluid: b, .. }, SetKind::Fluid { fluid: a }) if d.measured => {
            core = Some(if d.is_fluid_facing_wall() { wall_pressure(phys) } else { pressure(phys) });
            // The same Π as the fluid ← wall binding, so the reaction is exact.
            let c_mean = if matches!(d.kind, SetKind::SolidWall { .. }) { mats[a].eos.c0 } else { 0.5 * (mats[a].eos.c0 + mats[b].eos.c0) };
            if !matches!(d.kind, SetKind::SolidWall { slip: true, .. }) {
                viscous(phys, (mats[a].nu, mats[a].nu), c_mean, Mirror::Destination, &mut t);
            }
        }
        (SetKind::BoundaryForce { group }, SetKind::Fluid { .. }) if d.measured => {
            core = Some(ForceCore::BoundaryForce(BoundaryForce { strength: strength(group), inv_h, role: Role::Reaction }));
        }
        (SetKind::Wall { .. } | SetKind::SolidWall { .. } | SetKind::BoundaryForce { .. }, _) => {}
    }
    (core, t)
}

/// Terms adding to the density rate of set `dst` from set `src`.
pub fn rate_terms<D: Dim>(phys: &Physics<D>, sets: &[ParticleSet], dst: usize, src: usize) -> Terms<D, f64, RateCore> {
    let (d, s) = (&sets[dst], &sets[src]);
    let mut t: Vec<Box<dyn PairTerm<D, f64>>> = Vec::new();
    let Some(a) = fluid_of(d) else { return (None, t) };
    let solid_source = s.is_solid();
    if fluid_of(s).is_none() && !solid_source {
        return (None, t);
    }
    let core = Some(if phys.multi_fluid.is_some() { RateCore::VolumeContinuity(VolumeContinuity) } else { RateCore::Continuity(Continuity) });
    // Solid particles take no part in the diffusion: their density is the extrapolated one, and
    // diffusing the fluid towards it damped a piston's waves from +3.4% to -13.6% of Biesel's
    // height (tests/bodies.rs). Nor does another fluid: diffusing density across an interface
    // would smear it (a 1000:1 jump is no density error), nor a `dynamic_particles` wall that
    // takes another fluid's equation of state (its density is that fluid's: diffusing the light
    // fluid towards it blew a two-layer tank up at step 2).
    let other_fluid = matches!((fluid_of(d), fluid_of(s)), (Some(a), Some(b)) if a != b);
    if let (Some(dd), false, false) = (phys.density_diffusion, solid_source, other_fluid) {
        let eos = phys.materials[a].eos;
        let hydrostatic = match (dd.model, phys.gravity) {
            (DiffusionModel::Fourtakas2019, Some(g)) => Some(g * (eos.rho0 / (eos.c0 * eos.c0))),
            _ => None,
        };
        t.push(Box::new(DensityDiffusion::<D> { model: dd.model, delta: dd.delta, scale: dd.delta * phys.h * eos.c0, hydrostatic, eta2: 0.01 * phys.h * phys.h }));
    }
    (core, t)
}
