//! The weakly compressible scheme (`simulation.scheme = "wcsph"`, the default): Tait equation of
//! state, continuity density, and drift–kick–drift time stepping (position Verlet; Kajtar &
//! Monaghan 2008, J. Comput. Phys. 227).
//!
//! Step n → n+1, with density drifting like a position (D = dρ/dt from the continuity equation):
//! x½ = xⁿ + ½dt vⁿ, ρ½ = ρⁿ + ½dt D(xⁿ, vⁿ); a½ = a(x½, ρ½, v*) with v* = vⁿ + ½dt aⁿ⁻½ for the
//! velocity-dependent terms; vⁿ⁺¹ = vⁿ + dt a½; xⁿ⁺¹ = x½ + ½dt vⁿ⁺¹, ρⁿ⁺¹ = ρ½ + ½dt D(xⁿ⁺¹, vⁿ⁺¹).
//! The (x, v) and (ρ, v) pairs are each Störmer-Verlet: second order and time reversible without
//! dissipation. (Kicking ρ and v together from one evaluation is Heun's method for the acoustic
//! oscillator, which amplifies every sound wave; this splitting does not.) Each step costs two
//! neighbour walks: the forces at the mid-step, the density rates at the end. Every pair force is
//! antisymmetric, so linear momentum is conserved to round-off.
//!
//! Stages: drift → neighbours → equation of state (+ solid pressure) → forces (pressure and
//! non-pressure pair terms in one walk, surface tension if named, gravity) → kick + drift → body dynamics (gather, constraint
//! hook and kick, drift; a skin's particles with them) → density (continuity walk) → shifting (if named) → guard.

use super::pass::{self, Pass};
use super::stages;
use super::{Scheme, Stage};
use crate::dim::Dim;
use crate::error::StepError;
use crate::particles::{Particles, SetKind};
use crate::terms::registry::{force_terms, rate_terms};
use crate::terms::{ForceCore, RateCore, State};
use crate::with_kernel;
use crate::world::World;
use rayon::prelude::*;

/// The weakly compressible scheme with its assembled passes.
#[derive(Clone, Debug)]
pub struct Wcsph<D: Dim> {
    forces: Pass<D, D::Vector, ForceCore>,
    rates: Pass<D, f64, RateCore>,
    /// Some term of the forces pass reads the mirrored wall velocity.
    wall_velocity: bool,
    /// Some term of the rates pass reads volumes.
    volumes: bool,
    solids: bool,
    pr2: Vec<f64>,
    vol: Vec<f64>,
    v_wall: Vec<D::Vector>,
    /// Per particle: 0 for a dry solid particle (left out of the fluid–solid pressure term), 1 else.
    wet: Vec<f64>,
    /// Per fixed-wall set: the walls' share of each particle's kernel support (stages::solid_pressure).
    wall_fill: Vec<Vec<f64>>,
}

impl<D: Dim> Wcsph<D> {
    /// Assemble the passes from the world's physics and sets.
    pub fn new(w: &World<D>) -> Self {
        let forces = Pass::build(&w.sets, |d, s| force_terms(&w.physics, &w.sets, d, s));
        let rates = Pass::build(&w.sets, |d, s| rate_terms(&w.physics, &w.sets, d, s));
        let has_wall = w.sets.iter().any(|s| matches!(s.kind, SetKind::Wall { .. }) || s.is_solid());
        Wcsph {
            forces,
            rates,
            wall_velocity: w.physics.viscosity.is_some() && has_wall,
            volumes: w.physics.density_diffusion.is_some(),
            // Solid pressure is extrapolated from the fluid: none without fluid (bodies in air).
            solids: w.sets.iter().any(|s| s.is_solid()) && w.fluid_sets().next().is_some(),
            pr2: Vec::new(),
            vol: Vec::new(),
            v_wall: Vec::new(),
            wet: Vec::new(),
            wall_fill: Vec::new(),
        }
    }

    /// Equation of state, solid pressure and every force on the particles at the current state
    /// (writes `p`, `a`; body particles get their reaction).
    fn evaluate_forces(&mut self, w: &mut World<D>) {
        stages::equation_of_state(w);
        let (kind, h, per) = (w.physics.kernel, w.physics.h, w.periodic.any);
        if self.solids {
            with_kernel!(kind, h, D::N, |k| if per { stages::solid_pressure::<D, _, true>(&k, w, &mut self.wet, &mut self.wall_fill) } else { stages::solid_pressure::<D, _, false>(&k, w, &mut self.wet, &mut self.wall_fill) });
        }
        let ps = &w.particles;
        self.pr2.clear();
        self.pr2.par_extend(ps.p.par_iter().zip(ps.rho.par_iter()).map(|(p, r)| p / (r * r)));
        if self.wall_velocity {
            with_kernel!(kind, h, D::N, |k| if per {
                stages::mirrored_velocity::<D, _, true>(&k, w, &mut self.v_wall)
            } else {
                stages::mirrored_velocity::<D, _, false>(&k, w, &mut self.v_wall)
            });
        }
        let mut a = std::mem::take(&mut w.particles.a);
        {
            let ps = &w.particles;
            let state = State { x: &ps.x, v: &ps.v, rho: &ps.rho, m: &ps.m, pr2: &self.pr2, vol: &[], v_wall: &self.v_wall, wet: &self.wet, rho0: &[] };
            let walk = w.walk();
            with_kernel!(kind, h, D::N, |k| if per {
                pass::run::<D, _, D::Vector, ForceCore, true>(&k, &walk, &state, &self.forces, &mut a)
            } else {
                pass::run::<D, _, D::Vector, ForceCore, false>(&k, &walk, &state, &self.forces, &mut a)
            });
        }
        if !w.physics.surface_tension.is_empty() {
            with_kernel!(kind, h, D::N, |k| if per {
                super::surface_tension::add_accelerations::<D, _, true>(&k, w, &mut a)
            } else {
                super::surface_tension::add_accelerations::<D, _, false>(&k, w, &mut a)
            });
        }
        let g = w.physics.gravity;
        for (k, set) in w.sets.iter().enumerate() {
            if !self.forces.writes(k) {
                a[set.range.clone()].fill(D::Vector::default());
            } else if let (true, Some(g)) = (set.is_fluid(), g) {
                a[set.range.clone()].par_iter_mut().with_min_len(1024).for_each(|a| *a += g);
            }
        }
        w.particles.a = a;
        w.hold_open_buffers();
    }

    /// dρ/dt of fluid and wall particles at the current state (writes `drho`).
    fn evaluate_rates(&mut self, w: &mut World<D>) {
        let (kind, h, per) = (w.physics.kernel, w.physics.h, w.periodic.any);
        if self.volumes {
            let ps = &w.particles;
            self.vol.clear();
            self.vol.par_extend(ps.m.par_iter().zip(ps.rho.par_iter()).map(|(m, r)| m / r));
        }
        let mut drho = std::mem::take(&mut w.particles.drho);
        {
            let ps = &w.particles;
            let state = State { x: &ps.x, v: &ps.v, rho: &ps.rho, m: &ps.m, pr2: &[], vol: &self.vol, v_wall: &[], wet: &[], rho0: &ps.rho0 };
            let walk = w.walk();
            with_kernel!(kind, h, D::N, |k| if per {
                pass::run::<D, _, f64, RateCore, true>(&k, &walk, &state, &self.rates, &mut drho)
            } else {
                pass::run::<D, _, f64, RateCore, false>(&k, &walk, &state, &self.rates, &mut drho)
            });
        }
        for (k, set) in w.sets.iter().enumerate() {
            if !self.rates.writes(k) {
                drho[set.range.clone()].fill(0.0);
            }
        }
        w.particles.drho = drho;
    }

    /// Add ½dt·drho to the density of fluid and wall sets.
    fn drift_density(w: &mut World<D>, half: f64) {
        for set in &w.sets {
            if matches!(set.kind, SetKind::Fluid { .. } | SetKind::Wall { .. }) {
                let r = set.range.clone();
                let (rho, drho) = (&mut w.particles.rho[r.clone()], &w.particles.drho[r]);
                rho.par_iter_mut().zip(drho.par_iter()).with_min_len(1024).for_each(|(rho, d)| *rho += d * half);
            }
        }
    }
}

impl<D: Dim> Scheme<D> for Wcsph<D> {
    fn name(&self) -> &'static str {
        "wcsph"
    }

    fn stages(&self, w: &World<D>) -> Vec<Stage> {
        let st = |name: &str, lines: Vec<String>| Stage { name: name.into(), lines };
        let mut eos: Vec<String> = w
            .sets
            .iter()
            .filter_map(|s| match s.kind {
                SetKind::Fluid { fluid } | SetKind::Wall { fluid } => {
                    let e = w.physics.materials[fluid].eos;
                    let bg = if e.background != 0.0 { format!(", background pressure {} Pa", e.background) } else { String::new() };
                    Some(format!("{}: Tait, ρ₀ {} kg/m³, c₀ {:.4} m/s, γ {}{bg}", s.name, e.rho0, e.c0, e.gamma))
                }
                _ => None,
            })
            .collect();
        if w.physics.materials.iter().any(|m| m.eos.background != 0.0) {
            eos.push("background pressure: it stiffens the particle lattice in proportion; give the least that keeps P > 0 (docs/choosing-settings.md)".into());
        }
        if self.solids {
            eos.push("solids: pressure extrapolated from the fluid (Adami, Hu & Adams 2012, eq. 27)".into());
        }
        let mut forces = self.forces.describe(&w.sets);
        if self.wall_velocity {
            forces.insert(0, "walls/solids: mirrored velocity 2 v_wall − ṽ for no-slip (Adami et al. 2012)".into());
        }
        forces.extend(super::surface_tension::describe(w));
        if let Some(g) = w.physics.gravity {
            forces.push(format!("fluid: gravity {:?} m/s²", D::to_vec(g)));
        }
        let mut out = vec![
            st("drift", vec!["fluid: x += ½dt v, ρ += ½dt dρ/dt, v predicted; walls: ρ += ½dt dρ/dt".into()]),
            st("neighbours", vec![format!("cell lattice {:.4e} m (reach {}); fluid sets re-sorted each step", w.lattice.cell[0], w.lattice.reach)]),
            st("equation of state", eos),
            st("forces", forces),
            st("kick", vec![match w.physics.damping {
                Some((until, tau)) => format!("fluid: v = vⁿ + dt a, damped with time scale {tau} s until t = {until} s; x += ½dt v"),
                None => "fluid: v = vⁿ + dt a; x += ½dt v".into(),
            }]),
        ];
        if !w.bodies.is_empty() {
            let d = w.constraints.describe();
            let mut lines = d.lines();
            let mut body = vec![format!("{} bodies: gather force and torque → {} → drift", w.bodies.len(), lines.next().unwrap_or_default())];
            body.extend(lines.map(|l| l.trim().to_string()));
            if let Some(sk) = &w.skin {
                body.push(format!(
                    "skin: {} particles drift and kick with the bodies: fluid reaction + {} springs between them + {} anchors (their reactions join the bodies' force before the kick)",
                    sk.mass.len(),
                    sk.links.len(),
                    sk.anchors.len()
                ));
            }
            out.push(st("body dynamics", body));
        }
        out.push(st("density", self.rates.describe(&w.sets)));
        if let Some(sh) = w.physics.shifting {
            out.push(st("shifting", vec![format!("fluid: Lind 2012 / Skillen 2013, A = {}", sh.coefficient)]));
        }
        if let Some(ob) = &w.open {
            out.push(st("open boundaries", ob.describe()));
        }
        out.push(st("guard", vec![format!("non-finite state, particles leaving the domain, density error > {}", w.settings.max_density_error)]));
        out
    }

    fn initialise(&mut self, w: &mut World<D>) {
        // Body particles take their rigid velocity and acceleration before the evaluation, whose
        // reactions `gather_bodies` then sums.
        w.place_bodies();
        w.wrap_periodic();
        w.sort();
        self.evaluate_forces(w);
        w.gather_bodies();
        self.evaluate_rates(w);
        w.extremes = w.measure();
    }

    fn step(&mut self, w: &mut World<D>, dt: f64) -> Result<(), StepError> {
        let half = 0.5 * dt;
        for k in 0..w.sets.len() {
            let (r, kind) = (w.sets[k].range.clone(), w.sets[k].kind);
            match kind {
                SetKind::Fluid { .. } => {
                    // First drift; keep vⁿ and predict v½ for the velocity-dependent terms.
                    let Particles { x, v, rho, a, drho, v_start, .. } = &mut w.particles;
                    x[r.clone()]
                        .par_iter_mut()
                        .zip(v[r.clone()].par_iter_mut())
                        .zip(v_start[r.clone()].par_iter_mut())
                        .zip(rho[r.clone()].par_iter_mut())
                        .zip(a[r.clone()].par_iter().zip(drho[r].par_iter()))
                        .with_min_len(1024)
                        .for_each(|((((x, v), v0), rho), (a, d))| {
                            *v0 = *v;
                            *x += *v * half;
                            *v += *a * half;
                            *rho += d * half;
                        });
                }
                SetKind::Wall { .. } => {
                    let (rho, drho) = (&mut w.particles.rho[r.clone()], &w.particles.drho[r]);
                    rho.par_iter_mut().zip(drho.par_iter()).with_min_len(1024).for_each(|(rho, d)| *rho += d * half);
                }
                _ => {}
            }
        }
        if !w.bodies.is_empty() {
            let t_half = w.time + half;
            for b in &mut w.bodies {
                b.drift(half, t_half);
            }
            if let Some(skin) = &w.skin {
                skin.drift(&mut w.particles, half);
            }
            w.place_bodies();
        }
        w.wrap_periodic();
        w.sort();
        self.evaluate_forces(w);
        // Kick (with the optional initial relaxation) and second drift of positions.
        let damp = match w.physics.damping {
            Some((until, tau)) if w.time < until => (-dt / tau).exp(),
            _ => 1.0,
        };
        for f in w.fluid_sets().collect::<Vec<_>>() {
            let r = w.sets[f].range.clone();
            let Particles { x, v, a, v_start, .. } = &mut w.particles;
            x[r.clone()]
                .par_iter_mut()
                .zip(v[r.clone()].par_iter_mut())
                .zip(a[r.clone()].par_iter().zip(v_start[r].par_iter()))
                .with_min_len(1024)
                .for_each(|((x, v), (a, v0))| {
                    *v = (*v0 + *a * dt) * damp;
                    *x += *v * half;
                });
        }
        if !w.bodies.is_empty() {
            // Bodies: the same kick with the mid-step force and torque (through the constraint
            // hook, which may couple them), then the second drift.
            w.gather_bodies();
            let (g, t0, t1) = (w.gravity3(), w.time, w.time + dt);
            if let Some(skin) = &mut w.skin {
                // Before the bodies' kick: the skin's anchors add to their force and torque.
                skin.kick(&mut w.particles, &mut w.bodies, dt, damp, g);
            }
            if let Err(msg) = w.constraints.kick(&mut w.bodies, dt, g, damp, t0) {
                return Err(w.fail(w.bodies[0].particles.start, "constraint", msg));
            }
            for b in &mut w.bodies {
                b.drift_back(half, t1);
            }
            if let Some(skin) = &w.skin {
                skin.drift(&mut w.particles, half);
            }
            if let Err(msg) = w.constraints.after_drift(&mut w.bodies, t1) {
                return Err(w.fail(w.bodies[0].particles.start, "constraint", msg));
            }
            w.place_bodies();
        }
        w.wrap_periodic();
        // Second drift of density with D(xⁿ⁺¹, vⁿ⁺¹).
        self.evaluate_rates(w);
        Self::drift_density(w, half);
        if let Some(sh) = w.physics.shifting {
            let (kind, h) = (w.physics.kernel, w.physics.h);
            let mut shift = with_kernel!(kind, h, D::N, |k| if w.periodic.any {
                stages::shifting::<D, _, true>(&k, w, sh.coefficient, dt)
            } else {
                stages::shifting::<D, _, false>(&k, w, sh.coefficient, dt)
            });
            w.hold_open_shift(&mut shift);
            w.particles.x.par_iter_mut().zip(shift.par_iter()).for_each(|(x, s)| *x += *s);
            w.wrap_periodic();
        }
        w.update_open_boundaries(w.time + dt);
        w.time += dt;
        w.steps += 1;
        w.dt = dt;
        w.particle_steps += w.len() as u64;
        w.guard()
    }

    fn save_state(&self, _s: &mut crate::snapshot::Snapshot) {
        // Nothing to save: the passes come from the scene and the rest is scratch that every
        // step rewrites before reading. Every field named, no `..`, so that a new field does not
        // compile until it is saved here or marked as such.
        let Wcsph { forces: _, rates: _, wall_velocity: _, volumes: _, solids: _, pr2: _, vol: _, v_wall: _, wet: _, wall_fill: _ } = self;
    }

    fn boxed(&self) -> Box<dyn Scheme<D>> {
        Box::new(self.clone())
    }
}
