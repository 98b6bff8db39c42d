//! The state of a simulation: particles partitioned into sets with their cell grids, the assembled
//! physics, rigid bodies, time, and the checks every scheme shares (time-step limits, the
//! stability guard). How a step advances this state is a [`crate::scheme`]'s business.

use crate::body::{self, Body, Constraints, Skin, Unconstrained};
use crate::dim::Dim;
use crate::error::StepError;
use crate::neighbours::{Lattice, Periodic, SetGrid, Walk};
use crate::open_boundary::OpenBoundaries;
use crate::penetration::{self, Approach};
use crate::particles::{Kind, ParticleSet, Particles, SetKind};
use crate::physics::Physics;
use crate::reduce::Reduce;
use rayon::prelude::*;

/// Viscous step factor: dt ≤ VISCOUS_DT h²/(2(d+2) ν), i.e. 0.044 h²/ν in 2D, 0.035 h²/ν in 3D.
pub const VISCOUS_DT: f64 = 0.35;

/// Run settings that are not physics.
#[derive(Clone, Debug)]
pub struct Settings {
    /// Acoustic CFL factor: dt ≤ cfl · h/(c + |v|max).
    pub cfl: f64,
    /// Fixed time step (disables the adaptive limits), if given.
    pub fixed_dt: Option<f64>,
    /// The guard stops the run when max |ρ/ρ₀ - 1| exceeds this.
    pub max_density_error: f64,
    /// Periodic axes.
    pub periodic: [bool; 3],
}

/// Which limit set the last time step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DtLimit {
    /// Acoustic CFL condition.
    Acoustic,
    /// Viscous diffusion condition (see [`VISCOUS_DT`]).
    Viscous,
    /// Force condition 0.25 √(h/|a|).
    Force,
    /// Fixed by the scene.
    Fixed,
    /// Particle-speed CFL condition of an incompressible scheme (dt ≤ cfl · dx/|v|max), or its
    /// largest step.
    Speed,
    /// Tracer diffusion condition dt ≤ 0.1 h²/D (see [`crate::tracer::DIFFUSION_DT`]).
    Diffusion,
    /// Shortened to land on an output time or the end time.
    Output,
    /// Capillary condition 0.25 √(ρ̄ h³/(2π σ)) of surface tension.
    Capillary,
    /// An explicit spring between bodies or of a skin: dt ≤ ½/ω (ω² = k/m_eff) or ½ m_eff/c
    /// ([`crate::body::joints::SPRING_DT`]).
    Spring,
}

/// Maxima of the current state, used for the next dt and the guard.
#[derive(Clone, Copy, Debug, Default)]
pub struct Extremes {
    /// Largest fluid speed [m/s].
    pub v_max: f64,
    /// Largest fluid acceleration [m/s²].
    pub a_max: f64,
    /// Largest |ρ/ρ₀ - 1| over fluid particles.
    pub density_error: f64,
}

/// A simulation's state in D dimensions.
#[derive(Clone, Debug)]
pub struct World<D: Dim> {
    /// Particle state; each set occupies a contiguous range (fluid sets sorted by cell).
    pub particles: Particles<D>,
    /// The particle sets, in storage order.
    pub sets: Vec<ParticleSet>,
    /// One cell grid per set (rebuilt each step for moving sets).
    pub grids: Vec<SetGrid>,
    /// Cell geometry shared by the grids.
    pub lattice: Lattice,
    /// Assembled physics.
    pub physics: Physics<D>,
    /// Settings.
    pub settings: Settings,
    /// Domain box: particles outside it stop the run; periodic axes wrap at it.
    pub domain: (D::Vector, D::Vector),
    /// Minimum-image helper.
    pub periodic: Periodic<D>,
    /// Simulated time [s].
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Last time step [s].
    pub dt: f64,
    /// Which limit set it.
    pub dt_limit: DtLimit,
    /// Maxima of the current state.
    pub extremes: Extremes,
    /// Particle-steps of work done, for throughput reports.
    pub particle_steps: u64,
    /// Rigid bodies; body `k`'s particles are the set whose kind names it.
    pub bodies: Vec<Body>,
    /// How bodies are kicked (joints, or each alone).
    pub constraints: Box<dyn Constraints>,
    /// Reductions over particles.
    pub reduce: Reduce,
    /// Inlets and outlets ([`crate::open_boundary`]); `None` in a closed scene, which then runs
    /// none of their code.
    pub open: Option<OpenBoundaries<D>>,
    /// The skin between linked bodies ([`crate::body::skin`]); `None` without a `[[skin]]`.
    pub skin: Option<Skin>,
}

impl<D: Dim> World<D> {
    /// A world from particles laid out by `sets`; sorts the fixed sets by cell once and builds every
    /// grid. Forces are not evaluated: a scheme's `initialise` does that.
    pub fn new(particles: Particles<D>, sets: Vec<ParticleSet>, physics: Physics<D>, settings: Settings, domain: (D::Vector, D::Vector), bodies: Vec<Body>) -> Self {
        let mut period = D::Vector::default();
        for i in 0..D::N {
            if settings.periodic[i] {
                D::set(&mut period, i, D::get(domain.1, i) - D::get(domain.0, i));
            }
        }
        let periodic = Periodic { period, any: settings.periodic.iter().any(|&p| p) };
        let lattice = Lattice::new::<D>(physics.support(), settings.periodic, domain.0, domain.1);
        let mut w = World {
            particles,
            grids: vec![SetGrid::default(); sets.len()],
            sets,
            lattice,
            physics,
            settings,
            domain,
            periodic,
            time: 0.0,
            steps: 0,
            dt: 0.0,
            dt_limit: DtLimit::Acoustic,
            extremes: Extremes::default(),
            particle_steps: 0,
            bodies,
            constraints: Box::new(Unconstrained),
            reduce: Reduce::default(),
            open: None,
            skin: None,
        };
        for k in 0..w.sets.len() {
            if let SetKind::Body { body, .. } = w.sets[k].kind {
                w.bodies[body].particles = w.sets[k].range.clone();
            }
        }
        // Fixed sets are sorted into cells once; their grids never change.
        for k in 0..w.sets.len() {
            if matches!(w.sets[k].kind, SetKind::Wall { .. } | SetKind::SolidWall { .. } | SetKind::BoundaryForce { .. }) {
                w.sort_set(k);
            }
        }
        w.place_bodies();
        w.wrap_periodic();
        w.sort();
        w
    }

    /// Number of particles of every kind.
    pub fn len(&self) -> usize {
        self.particles.len()
    }

    /// True when the world has no particles.
    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }

    /// Number of particles of one output kind.
    pub fn count(&self, kind: Kind) -> usize {
        self.sets.iter().filter(|s| s.output_kind() == kind).map(|s| s.len()).sum()
    }

    /// The set each particle belongs to, per storage index.
    pub fn set_of_each(&self) -> Vec<usize> {
        let mut out = vec![0; self.len()];
        for (k, s) in self.sets.iter().enumerate() {
            out[s.range.clone()].fill(k);
        }
        out
    }

    /// Indices of the fluid sets.
    pub fn fluid_sets(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.sets.len()).filter(|&k| self.sets[k].is_fluid())
    }

    /// Sort set `k` into cells (its particles are re-ordered) and build its grid.
    fn sort_set(&mut self, k: usize) {
        let range = self.sets[k].range.clone();
        let (grid, order) = SetGrid::build::<D>(&self.lattice, &self.particles.x[range.clone()]);
        self.particles.permute(range, &order);
        self.grids[k] = grid;
    }

    /// Neighbour search for the current positions: fluid sets re-sorted into cells, body sets'
    /// grids rebuilt over their member order; fixed sets keep theirs.
    pub fn sort(&mut self) {
        for k in 0..self.sets.len() {
            match self.sets[k].kind {
                SetKind::Fluid { .. } => self.sort_set(k),
                SetKind::Body { .. } | SetKind::Skin { .. } => {
                    let range = self.sets[k].range.clone();
                    let (mut grid, order) = SetGrid::build::<D>(&self.lattice, &self.particles.x[range]);
                    grid.order = Some(order);
                    self.grids[k] = grid;
                }
                _ => {}
            }
        }
    }

    /// Open boundaries, after a force evaluation: buffer particles take no acceleration.
    pub fn hold_open_buffers(&mut self) {
        if let Some(ob) = &self.open {
            for f in &ob.fluids {
                ob.hold(&mut self.particles, self.sets[f.set].range.clone());
            }
        }
    }

    /// Open boundaries, before particle shifting moves the particles by `shift` (one entry per
    /// storage index): buffer particles keep their place and no fluid particle is shifted into a
    /// buffer ([`OpenBoundaries::hold_shift`]).
    pub fn hold_open_shift(&self, shift: &mut [D::Vector]) {
        if let Some(ob) = &self.open {
            for f in &ob.fluids {
                let r = self.sets[f.set].range.clone();
                ob.hold_shift(&self.particles, r.clone(), &mut shift[r]);
            }
        }
    }

    /// Open boundaries, at the end of a step (its end time `t`): buffer state imposed or
    /// extrapolated, inlet particles created, particles past an outlet removed; the set ranges
    /// after a fluid set shift and the fluid set is re-sorted when its count changed (each fluid
    /// set in turn).
    pub fn update_open_boundaries(&mut self, t: f64) {
        let Some(mut ob) = self.open.take() else { return };
        ob.set_time(t);
        for j in 0..ob.fluids.len() {
            self.update_open_set(&mut ob, j);
        }
        ob.commit();
        self.open = Some(ob);
    }

    /// [`World::update_open_boundaries`] on the fluid set `ob.fluids[j]`.
    fn update_open_set(&mut self, ob: &mut OpenBoundaries<D>, j: usize) {
        let k = ob.fluids[j].set;
        let range = self.sets[k].range.clone();
        let (kind, h) = (self.physics.kernel, self.physics.h);
        let changed = crate::with_kernel!(kind, h, D::N, |kern| ob.update(&kern, j, &mut self.particles, range.clone(), &self.grids[k], &self.lattice, &self.periodic));
        let delta = changed.created as isize - changed.removed as isize;
        if changed.created + changed.removed > 0 {
            let shift = |i: usize| (i as isize + delta) as usize;
            self.sets[k].range = range.start..shift(range.end);
            for s in &mut self.sets[k + 1..] {
                s.range = shift(s.range.start)..shift(s.range.end);
            }
            for b in &mut self.bodies {
                b.particles = shift(b.particles.start)..shift(b.particles.end);
            }
            // Re-sort the fluid set into cells for probes, gauges and the next step, carrying
            // p, a and dρ/dt (the next first drift reads them).
            let range = self.sets[k].range.clone();
            let (grid, order) = SetGrid::build::<D>(&self.lattice, &self.particles.x[range.clone()]);
            self.particles.permute_all(range, &order);
            self.grids[k] = grid;
        }
    }

    /// What a pass walks over.
    pub fn walk(&self) -> Walk<'_, D> {
        Walk { lattice: &self.lattice, periodic: &self.periodic, sets: &self.sets, grids: &self.grids, h: self.physics.h }
    }

    /// Move every body's particles to where its state puts them.
    pub fn place_bodies(&mut self) {
        for b in &self.bodies {
            b.place(&mut self.particles);
        }
        if let Some(skin) = &self.skin {
            skin.place(&mut self.particles);
        }
    }

    /// Force and torque on every body from the last force evaluation.
    pub fn gather_bodies(&mut self) {
        for b in &mut self.bodies {
            b.gather(&self.particles);
        }
    }

    /// Gravity as 3 components.
    pub fn gravity3(&self) -> glam::DVec3 {
        self.physics.gravity.map(body::to3::<D>).unwrap_or_default()
    }

    /// Maxima over the fluid (and the bodies' particles) of the current state.
    pub fn measure(&self) -> Extremes {
        let ps = &self.particles;
        let mut e = Extremes::default();
        for k in self.fluid_sets() {
            let SetKind::Fluid { fluid } = self.sets[k].kind else { continue };
            let rho0 = self.physics.materials[fluid].eos.rho0;
            let [v, a, d] = if ps.rho0.is_empty() {
                self.reduce.max_n(self.sets[k].range.clone(), |i| [D::norm2(ps.v[i]).sqrt(), D::norm2(ps.a[i]).sqrt(), (ps.rho[i] / rho0 - 1.0).abs()])
            } else {
                // Tracers set each particle's rest density.
                self.reduce.max_n(self.sets[k].range.clone(), |i| [D::norm2(ps.v[i]).sqrt(), D::norm2(ps.a[i]).sqrt(), (ps.rho[i] / ps.rho0[i] - 1.0).abs()])
            };
            e = Extremes { v_max: e.v_max.max(v), a_max: e.a_max.max(a), density_error: e.density_error.max(d) };
        }
        let g = self.gravity3();
        for b in &self.bodies {
            e.v_max = e.v_max.max(b.speed_bound());
            e.a_max = e.a_max.max(b.acceleration_bound(g));
        }
        if let Some(skin) = &self.skin {
            e.v_max = e.v_max.max(skin.max_speed(ps));
        }
        e
    }

    /// The explicit time-step limits of the current state (acoustic CFL, viscous, force).
    pub fn next_dt(&self) -> (f64, DtLimit) {
        if let Some(dt) = self.settings.fixed_dt {
            return (dt, DtLimit::Fixed);
        }
        let h = self.physics.h;
        let e = self.extremes;
        let c = self.physics.c0_max() * (1.0 + e.density_error).powi(3);
        let mut dt = self.settings.cfl * h / (c + e.v_max);
        let mut limit = DtLimit::Acoustic;
        let nu = self.physics.nu_max();
        // The r²+0.01h² laminar operator has the prefactor 2(d+2) on the projected velocity, so its
        // stiffest mode is ~4x that of Morris' operator: 0.125 h²/ν (Morris 1997) is unstable for it.
        // Measured on the Poiseuille case (2D): stable at 0.047 h²/ν, unstable at 0.0625 h²/ν.
        let dt_visc = VISCOUS_DT * h * h / (2.0 * (D::N as f64 + 2.0) * nu);
        if self.physics.viscosity.is_some() && nu > 0.0 && dt_visc < dt {
            dt = dt_visc;
            limit = DtLimit::Viscous;
        }
        if e.a_max > 0.0 && 0.25 * (h / e.a_max).sqrt() < dt {
            dt = 0.25 * (h / e.a_max).sqrt();
            limit = DtLimit::Force;
        }
        if let Some(dt_cap) = self.physics.capillary_dt().filter(|&c| c < dt) {
            dt = dt_cap;
            limit = DtLimit::Capillary;
        }
        self.spring_limit(dt, limit)
    }

    /// `(dt, limit)` shortened to the explicit springs' limit when that is smaller.
    pub fn spring_limit(&self, dt: f64, limit: DtLimit) -> (f64, DtLimit) {
        let springs = self.constraints.max_dt().map(|(d, _)| d);
        let skin = self.skin.as_ref().and_then(|s| s.max_dt());
        match springs.into_iter().chain(skin).reduce(f64::min) {
            Some(d) if d < dt => (d, DtLimit::Spring),
            _ => (dt, limit),
        }
    }

    /// Wrap positions into the period on periodic axes.
    pub fn wrap_periodic(&mut self) {
        if !self.periodic.any {
            return;
        }
        let (lo, hi) = self.domain;
        let periodic = self.settings.periodic;
        self.particles.x.par_iter_mut().for_each(|x| {
            for i in 0..D::N {
                if periodic[i] {
                    let (a, b) = (D::get(lo, i), D::get(hi, i));
                    let l = b - a;
                    let mut c = D::get(*x, i);
                    if c < a || c >= b {
                        c -= l * ((c - a) / l).floor();
                        D::set(x, i, c);
                    }
                }
            }
        });
    }

    /// The stability guard: non-finite state, particles outside the domain, density error.
    /// Refreshes [`World::extremes`].
    pub fn guard(&mut self) -> Result<(), StepError> {
        self.extremes = self.measure();
        if let Some(b) = self.bodies.iter().find(|b| !b.is_finite()) {
            let i = b.particles.start;
            return Err(self.fail(i, "body", format!("{} state {:?}", b.name, b.position.to_array())));
        }
        let dx = self.physics.dx;
        if let Some(a) = self.closest_contact(penetration::OVERLAP * dx) {
            let other = &self.sets[a.other_set].name;
            let body = self.sets.iter().find(|s| s.range.contains(&a.body_particle)).and_then(|s| match s.kind {
                SetKind::Body { body, .. } => Some(body),
                _ => None,
            });
            let value = format!("{:.4} dx from particle {} ({other}); raise body[{}].stiffness", a.distance / dx, self.particles.id[a.other_particle], body.unwrap_or(0));
            return Err(self.fail(a.body_particle, "overlap", value));
        }
        let (lo, hi) = self.domain;
        let ps = &self.particles;
        let limit = self.settings.max_density_error;
        let periodic = self.settings.periodic;
        let outside = |x: D::Vector| (0..D::N).any(|i| !periodic[i] && (D::get(x, i) < D::get(lo, i) || D::get(x, i) > D::get(hi, i)));
        for k in self.fluid_sets() {
            let SetKind::Fluid { fluid } = self.sets[k].kind else { continue };
            let rho0 = self.physics.materials[fluid].eos.rho0;
            let check = |i: usize| -> Option<(&'static str, String)> {
                let err = (ps.rho[i] / if ps.rho0.is_empty() { rho0 } else { ps.rho0[i] } - 1.0).abs();
                if !D::is_finite(ps.x[i]) {
                    Some(("position", format!("{:?}", D::to_vec(ps.x[i]))))
                } else if !D::is_finite(ps.v[i]) || !D::is_finite(ps.a[i]) {
                    Some(("velocity", format!("{:?}", D::to_vec(ps.v[i]))))
                } else if !ps.rho[i].is_finite() {
                    Some(("density", format!("{}", ps.rho[i])))
                } else if outside(ps.x[i]) {
                    Some(("outside_domain", format!("{:?}", D::to_vec(ps.x[i]))))
                } else if err > limit {
                    Some(("density_error", format!("{err:.4}")))
                } else {
                    None
                }
            };
            if let Some(i) = self.reduce.first(self.sets[k].range.clone(), |i| check(i).is_some()) {
                let (q, v) = check(i).unwrap_or(("unknown", String::new()));
                return Err(self.fail(i, q, v));
            }
        }
        Ok(())
    }

    /// The closest approach of a free body's particle to a wall, boundary or unjoined body
    /// particle, when it is closer than `limit` [m]; `None` otherwise (or without free bodies).
    pub fn closest_contact(&self, limit: f64) -> Option<Approach> {
        let mut best = None;
        for (b, set) in self.sets.iter().enumerate() {
            let SetKind::Body { body, .. } = set.kind else { continue };
            if !matches!(self.bodies[body].dynamics, body::Dynamics::Free { .. }) {
                continue;
            }
            for (o, other) in self.sets.iter().enumerate() {
                let checked = match other.kind {
                    SetKind::Wall { .. } | SetKind::SolidWall { .. } | SetKind::BoundaryForce { .. } => true,
                    SetKind::Body { body: ob, .. } => ob != body && !self.physics.linked_bodies.iter().any(|&(p, q)| (p, q) == (body, ob) || (q, p) == (body, ob)),
                    _ => false,
                };
                if o != b && checked {
                    penetration::closer(&self.lattice, &self.periodic, &self.particles.x, set.range.clone(), &self.grids[o], other.range.start, o, limit, &mut best);
                }
            }
        }
        best
    }

    /// The error for particle `i` (storage index) and a failed quantity.
    pub fn fail(&self, i: usize, quantity: &str, value: String) -> StepError {
        let set = self.sets.iter().find(|s| s.range.contains(&i)).map_or_else(String::new, |s| s.name.clone());
        StepError { step: self.steps, time: self.time, particle: self.particles.id[i], set, quantity: quantity.to_string(), value }
    }
}
