//! Divergence-free SPH (`simulation.scheme = "dfsph"`): Bender & Koschier 2015 (SCA,
//! "Divergence-free smoothed particle hydrodynamics") and 2017 (IEEE TVCG 23(3), "Divergence-free
//! SPH for incompressible and viscous fluids"), Algorithm 1, with the defaults of SPlisHSPlasH.
//!
//! A step n → n+1 (the neighbourhood, density and factor of step n were computed at the end of
//! the previous step, or by `initialise`):
//! 1. divergence-free solve (Alg. 2 of BK17, warm-started): κᵛ with Dρ̂/Dt ≈ 0 after vⁿ += dt a(κᵛ);
//! 2. non-pressure accelerations a^np: gravity and the registry's viscous terms (laminar,
//!    artificial), without the pressure core term;
//! 3. predicted velocity v* = vⁿ + dt a^np (with the optional initial damping);
//! 4. constant-density solve (Alg. 3, warm-started): κ with ρ̂* + dt Σ V_j (Δv_i − Δv_j)·∇W_ij ≈ 1,
//!    then vⁿ⁺¹ = v* + dt a(κ);
//!    bodies: predicted before it, responding inside both solves; then the reaction of both solves
//!    and the non-pressure terms, kick and move ([`bodies`]);
//! 5. xⁿ⁺¹ = xⁿ + dt vⁿ⁺¹ (symplectic Euler); guard (positions, before a grid is sized to them);
//!    then particle shifting if the scene names it ([`confined`]);
//! 6. neighbours, summation density ρ̂ⁿ⁺¹ and factor αⁿ⁺¹ for the next step; guard.
//!
//! The time step comes from the particle speed, not a sound speed (SPlisHSPlasH's CFL):
//! dt = min(cfl · dx / (|v|max + |g| dt_last), `simulation.dfsph.max_dt`, viscous limit), with
//! dx = 2r the particle diameter; `simulation.dfsph.cfl` = 0.2 (the default) equals SPlisHSPlasH's
//! cflFactor 0.5 × 0.4.
//!
//! Output: density ρ = ρ₀ max(ρ̂, 1) (the free-surface deficiency of the summation is not
//! compression, and the guard's density error then measures compression only); pressure
//! p = c ρ₀ (κ + κᵛ) (ρ/ρ₀)², the pressure whose gradient is the step's whole pressure impulse:
//! for a linear κ, a = −Σ V_j (κ_i + κ_j) ∇W_ij = −c ∇κ with c = −(1/d) Σ_j V_j r_ij·∇W_ij, the
//! normalisation of the SPH gradient, measured once on the initial lattice (1 in the continuum;
//! 0.964 for Wendland C2 at h = 1.3 dx in 2D, square lattice), so a = −∇p/ρ₀. Wall particles keep p = 0.
//!
//! Rest volumes: V = dxᵈ/S with S = Σ_j dxᵈ W_ij of a particle with a full support on the
//! initial lattice (the median over such particles), so resting fluid has ρ̂ = 1 exactly; masses
//! m = ρ₀ V (the fill's hydrostatic initial density is discarded: the fluid is incompressible).

mod bodies;
mod confined;
mod snapshot;
mod solvers;

use super::pass::{self, Pass};
use super::{stages, Scheme, Stage};
pub use crate::diagnostics::{RunStats, StepStats};
use crate::dim::Dim;
use crate::error::StepError;
use crate::particles::SetKind;
use crate::terms::registry::force_terms;
use crate::terms::{ForceCore, State};
use crate::with_kernel;
use crate::world::{DtLimit, World};
use rayon::prelude::*;
use solvers::{Hood, Solve, System};

/// Solver settings (`[simulation.dfsph]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Constant-density tolerance on the mean compression (fraction of ρ₀).
    pub max_density_error: f64,
    /// Divergence tolerance on the mean (Dρ̂/Dt)⁺ dt (fraction of ρ₀ per step).
    pub max_divergence_error: f64,
    /// Iteration cap of each solve.
    pub max_iterations: usize,
    /// Fewest iterations of the constant-density solve.
    pub min_iterations: usize,
    /// Largest time step [s].
    pub max_dt: f64,
    /// Particle-speed CFL factor (`simulation.dfsph.cfl`).
    pub cfl: f64,
    /// Run the divergence-free solve.
    pub divergence_solver: bool,
    /// Write the pressure reaction onto the fixed wall particles' accelerations (a force gauge reads
    /// m·a of its wall particles); only when the scene has a force gauge.
    pub wall_forces: bool,
    /// Signed stiffness and sources, for flows without a free surface (see [`confined`]).
    pub negative_pressure: bool,
}

/// Warm start: this fraction of the last step's κ, only where the prediction compresses
/// (SPlisHSPlasH's 0.5). Measured on the hydrostatic tank (t ≤ 1 s): with the full value the
/// pressure jumped from step to step (75% low at the bottom at t = 1 s); with the full value
/// everywhere (κ kept as a pressure, not scaled by dt²) the density solve needed 33 iterations
/// instead of 100 but the tank sloshed at a median 0.2 m/s. With 0.5 the deep tank's solve needs
/// ~600 Jacobi iterations to reach 0.01% (mean 603 with a cap of 1000, t ≤ 0.5 s), so it stops
/// at the cap of 100 at 0.08% (tests/dfsph.rs).
const WARM: f64 = 0.5;

/// Warnings kept about unconverged solves (the first few, then a count).
const MAX_WARNINGS: usize = 5;

/// The divergence-free scheme with its assembled non-pressure pass and solver state.
#[derive(Clone, Debug)]
pub struct Dfsph<D: Dim> {
    settings: Settings,
    forces: Pass<D, D::Vector, ForceCore>,
    wall_velocity: bool,
    /// Sets the fluid sees as walls in the pressure solves.
    walls: Vec<usize>,
    /// Rest volume m/ρ₀ and rest density of each particle.
    vol: Vec<f64>,
    rho0: Vec<f64>,
    hood: Hood<D::Vector>,
    /// κ·dt² and κᵛ·dt of the last step (storage-wide), for the warm starts.
    kappa: Vec<f64>,
    kappa_v: Vec<f64>,
    v_wall: Vec<D::Vector>,
    initialised: bool,
    /// Σ_j dxᵈ W_ij of a particle with a full support on the initial lattice.
    lattice_sum: f64,
    /// −(1/d) Σ_j V_j r_ij·∇W_ij on the initial lattice: a linear κ gives a = −this · ∇κ.
    gradient_norm: f64,
    last: StepStats,
    totals: RunStats,
    sums: [f64; 4],
    warnings: Vec<String>,
    unconverged: u64,
}

impl<D: Dim> Dfsph<D> {
    /// Assemble from the world's physics and sets.
    pub fn new(w: &World<D>, settings: Settings) -> Self {
        // The non-pressure forces: the registry's terms without the core (pressure) term.
        let forces = Pass::build(&w.sets, |d, s| {
            let (core, terms) = force_terms(&w.physics, &w.sets, d, s);
            if w.sets[d].is_fluid() { (None, terms) } else if bodies::is_solid_body(w.sets[d].kind) { bodies::reaction_terms((core, terms)) } else { (None, Vec::new()) }
        });
        let walls: Vec<usize> = (0..w.sets.len()).filter(|&s| matches!(w.sets[s].kind, SetKind::Wall { .. } | SetKind::SolidWall { .. }) || bodies::is_solid_body(w.sets[s].kind)).collect();
        Dfsph {
            settings,
            forces,
            wall_velocity: w.physics.viscosity.is_some() && !walls.is_empty(),
            walls,
            vol: Vec::new(),
            rho0: Vec::new(),
            hood: Hood::default(),
            kappa: Vec::new(),
            kappa_v: Vec::new(),
            v_wall: Vec::new(),
            initialised: false,
            lattice_sum: 1.0,
            gradient_norm: 1.0,
            last: StepStats::default(),
            totals: RunStats::default(),
            sums: [0.0; 4],
            warnings: Vec::new(),
            unconverged: 0,
        }
    }

    /// Wrap and sort the particles into cells at the current positions; the warm-start values
    /// follow the particle ids.
    fn sort(&mut self, w: &mut World<D>) {
        let n = w.len();
        let max_id = w.particles.id.iter().copied().max().unwrap_or(0) as usize;
        let mut by_id = vec![(0.0, 0.0); max_id + 1];
        if self.kappa.len() == n {
            for i in 0..n {
                by_id[w.particles.id[i] as usize] = (self.kappa[i], self.kappa_v[i]);
            }
        }
        w.wrap_periodic();
        w.sort();
        self.kappa.resize(n, 0.0);
        self.kappa_v.resize(n, 0.0);
        for i in 0..n {
            (self.kappa[i], self.kappa_v[i]) = by_id[w.particles.id[i] as usize];
        }
    }

    /// Neighbourhood, summation density and factor at the current positions; writes ρ.
    fn neighbourhood(&mut self, w: &mut World<D>) {
        // Sorting permutes the fluid sets: the warm-start values follow the particle ids.
        self.sort(w);
        let n = w.len();
        if self.rho0.len() != n {
            self.rho0 = vec![w.physics.materials[0].eos.rho0; n];
            for s in &w.sets {
                if let SetKind::Fluid { fluid } | SetKind::Wall { fluid } | SetKind::SolidWall { fluid, .. } = s.kind {
                    self.rho0[s.range.clone()].fill(w.physics.materials[fluid].eos.rho0);
                }
            }
        }
        let ps = &w.particles;
        self.vol.clear();
        self.vol.extend(ps.m.iter().zip(&self.rho0).map(|(m, r)| m / r));
        let (kind, h, per) = (w.physics.kernel, w.physics.h, w.periodic.any);
        // The last step's neighbourhood goes before the new one is built: the two never coexist.
        self.hood = solvers::Hood::default();
        self.hood = with_kernel!(kind, h, D::N, |k| if per {
            solvers::build::<D, _, true>(&k, w, &self.walls, &self.vol, &self.rho0)
        } else {
            solvers::build::<D, _, false>(&k, w, &self.walls, &self.vol, &self.rho0)
        });
        let ps = &mut w.particles;
        for (k, &i) in self.hood.idx.iter().enumerate() {
            ps.rho[i] = self.rho0[i] * self.hood.rho_hat[k].max(1.0);
        }
    }
}

impl<D: Dim> Dfsph<D> {
    /// Non-pressure accelerations of the fluid (gravity and the viscous terms) into `a`.
    fn non_pressure(&mut self, w: &mut World<D>) {
        let (kind, h, per) = (w.physics.kernel, w.physics.h, w.periodic.any);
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
            let state = State { x: &ps.x, v: &ps.v, rho: &ps.rho, m: &ps.m, pr2: &[], vol: &[], v_wall: &self.v_wall, wet: &[], rho0: &[] };
            let walk = w.walk();
            let hood = &self.hood;
            for t in &self.forces.targets {
                // A fluid target whose sources the neighbourhood holds reads its pairs from there
                // (the positions have not moved since it was built); others walk the grids.
                let listed = w.sets[t.dst].is_fluid() && t.bindings.iter().all(|b| b.core.is_none() && (w.sets[b.src].is_fluid() || self.walls.contains(&b.src)));
                with_kernel!(kind, h, D::N, |k| match (listed, per) {
                    (true, true) => pass::run_listed(&walk, &state, t, &|dst, src, with_w, pairs| solvers::stored_pairs::<D, _, true>(hood, &k, w, dst, src, with_w, pairs), &mut a),
                    (true, false) => pass::run_listed(&walk, &state, t, &|dst, src, with_w, pairs| solvers::stored_pairs::<D, _, false>(hood, &k, w, dst, src, with_w, pairs), &mut a),
                    (false, true) => pass::run_target::<D, _, D::Vector, ForceCore, true>(&k, &walk, &state, t, &mut a),
                    (false, false) => pass::run_target::<D, _, D::Vector, ForceCore, false>(&k, &walk, &state, t, &mut a),
                });
            }
        }
        let g = w.physics.gravity.unwrap_or_default();
        for (k, set) in w.sets.iter().enumerate() {
            let r = set.range.clone();
            if !self.forces.writes(k) {
                a[r].fill(if set.is_fluid() { g } else { D::Vector::default() });
            } else if set.is_fluid() {
                a[r].par_iter_mut().with_min_len(1024).for_each(|a| *a += g);
            }
        }
        w.particles.a = a;
    }

    /// The divergence-free solve on the current velocities (Alg. 2 of BK17); adds dt a(κᵛ) to v.
    fn divergence_solve(&mut self, w: &mut World<D>, dt: f64) -> Solve {
        let hood = &self.hood;
        // Too few neighbours (SPlisHSPlasH: 7 in 2D, 20 in 3D): no divergence source there.
        let few = if D::N == 2 { 7 } else { 20 };
        let skip: Vec<bool> = (0..hood.len()).map(|k| hood.count(k) < few).collect();
        let rate = solvers::density_rate::<D>(hood, &w.particles.v);
        let signed = self.settings.negative_pressure;
        let mut source: Vec<f64> = rate.iter().zip(&skip).map(|(&d, &s)| if s { 0.0 } else if signed { -d } else { -d.max(0.0) }).collect();
        if self.singular() {
            confined::remove_mean(&mut source);
        }
        for (k, &i) in hood.idx.iter().enumerate() {
            // Warm start: half the last κᵛ (stored as κᵛ·dt) where the fluid compresses (signed: everywhere).
            self.kappa_v[i] = if signed || source[k] < 0.0 { WARM * self.kappa_v[i] / dt } else { 0.0 };
        }
        let sys = System {
            source: &source,
            delta: dt,
            tolerance: self.settings.max_divergence_error / dt,
            iterations: (1, self.settings.max_iterations),
            skip: Some(&skip),
            omega: solvers::omega(D::N),
            signed,
        };
        let mut out = bodies::solve::<D>(w, hood, &sys, &mut self.kappa_v);
        out.error *= dt;
        if self.singular() {
            confined::remove_mean_at(&hood.idx, &mut self.kappa_v);
        }
        let acc = solvers::pressure_accel::<D>(hood, &self.kappa_v);
        for (k, &i) in hood.idx.iter().enumerate() {
            w.particles.v[i] += acc[k] * dt;
        }
        out
    }

    /// The constant-density solve on the predicted velocities (Alg. 3 of BK17); adds dt a(κ) to v.
    fn density_solve(&mut self, w: &mut World<D>, dt: f64) -> Solve {
        let hood = &self.hood;
        let rate = solvers::density_rate::<D>(hood, &w.particles.v);
        let mut source: Vec<f64> = (0..hood.len()).map(|k| 1.0 - (hood.rho_hat[k] + dt * rate[k])).collect();
        if self.singular() {
            confined::remove_mean(&mut source);
        }
        let (dt2, signed) = (dt * dt, self.settings.negative_pressure);
        for (k, &i) in hood.idx.iter().enumerate() {
            // Warm start: half the last κ (stored as κ·dt²) where the prediction is compressed (signed: everywhere).
            self.kappa[i] = if signed || source[k] < 0.0 { WARM * self.kappa[i] / dt2 } else { 0.0 };
        }
        let sys = System {
            source: &source,
            delta: dt2,
            tolerance: self.settings.max_density_error,
            iterations: (self.settings.min_iterations, self.settings.max_iterations),
            skip: None,
            omega: solvers::omega(D::N),
            signed,
        };
        let out = bodies::solve::<D>(w, hood, &sys, &mut self.kappa);
        if self.singular() {
            confined::remove_mean_at(&hood.idx, &mut self.kappa);
        }
        let acc = solvers::pressure_accel::<D>(hood, &self.kappa);
        for (k, &i) in hood.idx.iter().enumerate() {
            w.particles.v[i] += acc[k] * dt;
            w.particles.a[i] += acc[k];
        }
        out
    }

    /// Fold one step's solves into the statistics; warn about a solve that hit the cap.
    fn record(&mut self, w: &World<D>, div: Solve, den: Solve) {
        self.last = StepStats { density_iterations: den.iterations, density_error: den.error, divergence_iterations: div.iterations, divergence_error: div.error };
        let t = &mut self.totals;
        t.steps += 1;
        self.sums[0] += den.iterations as f64;
        self.sums[1] += den.error;
        self.sums[2] += div.iterations as f64;
        self.sums[3] += div.error;
        let n = t.steps as f64;
        t.density_iterations_mean = self.sums[0] / n;
        t.density_error_mean = self.sums[1] / n;
        t.divergence_iterations_mean = self.sums[2] / n;
        t.divergence_error_mean = self.sums[3] / n;
        t.density_iterations_max = t.density_iterations_max.max(den.iterations);
        t.density_error_max = t.density_error_max.max(den.error);
        t.divergence_iterations_max = t.divergence_iterations_max.max(div.iterations);
        t.divergence_error_max = t.divergence_error_max.max(div.error);
        let step = w.steps + 1;
        for (name, s, tol, count) in [
            ("constant-density", den, self.settings.max_density_error, &mut t.density_not_converged),
            ("divergence-free", div, self.settings.max_divergence_error, &mut t.divergence_not_converged),
        ] {
            if s.iterations > 0 && !s.converged {
                *count += 1;
                self.unconverged += 1;
                if self.warnings.len() < MAX_WARNINGS {
                    self.warnings.push(format!(
                        "dfsph: the {name} solve did not converge at step {step} (t = {:.4e} s): mean error {:.3e} after {} iterations, tolerance {tol:.1e} (lower simulation.dfsph.cfl or simulation.dfsph.max_dt — a deep column starting from rest needs a smaller max_dt — or raise simulation.dfsph.max_iterations)",
                        w.time, s.error, s.iterations
                    ));
                }
            }
        }
    }

    /// Pressure for output: p = c ρ₀ (κ + κᵛ) (ρ/ρ₀)² (κ, κᵛ as applied in the step; c the
    /// gradient normalisation of the initial lattice).
    fn write_pressure(&mut self, w: &mut World<D>, dt: f64) {
        let ps = &mut w.particles;
        for &i in &self.hood.idx {
            let r = ps.rho[i] / self.rho0[i];
            ps.p[i] = self.gradient_norm * self.rho0[i] * (self.kappa[i] + self.kappa_v[i]) * r * r;
        }
        // Store κ·dt² and κᵛ·dt: values independent of the step size for the next warm start.
        for &i in &self.hood.idx {
            self.kappa[i] *= dt * dt;
            self.kappa_v[i] *= dt;
        }
    }
}

impl<D: Dim> Scheme<D> for Dfsph<D> {
    fn name(&self) -> &'static str {
        "dfsph"
    }

    fn stages(&self, w: &World<D>) -> Vec<Stage> {
        let st = |name: &str, lines: Vec<String>| Stage { name: name.into(), lines };
        let s = self.settings;
        let walls: Vec<String> = self.walls.iter().map(|&k| w.sets[k].name.clone()).collect();
        let mut forces = self.forces.describe(&w.sets);
        if self.wall_velocity {
            forces.insert(0, "walls: mirrored velocity 2 v_wall − ṽ for no-slip (Adami et al. 2012)".into());
        }
        if let Some(g) = w.physics.gravity {
            forces.push(format!("fluid: gravity {:?} m/s²", D::to_vec(g)));
        }
        let mut out = Vec::new();
        let clamp = if s.negative_pressure { "signed κ (negative_pressure)" } else { "κ ≥ 0" };
        if s.divergence_solver {
            out.push(st("divergence solve", vec![format!("fluid: Dρ/Dt → 0, relaxed Jacobi, {clamp}, warm-started; mean error ≤ {:.1e} per step, 1..{} iterations", s.max_divergence_error, s.max_iterations)]));
        }
        out.push(st("non-pressure forces", forces));
        out.push(st("predict", vec![match w.physics.damping {
            Some((until, tau)) => format!("fluid: v* = v + dt a, damped with time scale {tau} s until t = {until} s"),
            None => "fluid: v* = v + dt a".into(),
        }]));
        out.push(st("density solve", vec![format!("fluid: ρ* → ρ₀, relaxed Jacobi, {clamp}, warm-started; mean compression ≤ {:.1e}, {}..{} iterations", s.max_density_error, s.min_iterations, s.max_iterations)]));
        if s.wall_forces {
            out.push(st("wall forces", vec!["walls: pressure reaction F_b = Σ_i m_i (κ_i + κᵛ_i) V_b ∇W_ib for the force gauges (no viscous part)".into()]));
        }
        out.extend(bodies::stage(w));
        out.push(st("advect", vec!["fluid: x += dt v".into()]));
        if let Some(sh) = w.physics.shifting {
            out.push(st("shifting", vec![format!("fluid: Lind 2012 / Skillen 2013, A = {}, after the advection", sh.coefficient)]));
        }
        out.push(st("neighbours", vec![
            format!("cell lattice {:.4e} m (reach {}); fluid sets re-sorted each step", w.lattice.cell[0], w.lattice.reach),
            format!("fluid: summation density over fluid and walls [{}], rest volume dxᵈ/{:.5} (lattice sum), factor α; output p = {:.5} ρ₀ (κ + κᵛ)(ρ/ρ₀)²", walls.join(", "), self.lattice_sum, self.gradient_norm),
        ]));
        out.push(st("guard", vec![format!("non-finite state, particles leaving the domain, compression > {}", w.settings.max_density_error)]));
        out
    }

    fn initialise(&mut self, w: &mut World<D>) {
        // Body particles take their rigid velocity (seen by the density rate).
        w.place_bodies();
        if !self.initialised {
            // Incompressible: every fluid particle starts at rest density. The rest volume is
            // calibrated so that a particle with a full support on the initial lattice has ρ̂ = 1
            // exactly (a lattice sum Σ dxᵈ W is not 1: 1.05% off for Wendland C2 at h = 1.3 dx in
            // 2D), else the solve would see the resting fluid as compressed.
            let vol = w.physics.dx.powi(D::N as i32);
            for s in 0..w.sets.len() {
                let r = w.sets[s].range.clone();
                let rho0 = match w.sets[s].kind {
                    SetKind::Fluid { fluid } | SetKind::Wall { fluid } | SetKind::SolidWall { fluid, .. } => w.physics.materials[fluid].eos.rho0,
                    k if bodies::is_solid_body(k) => w.physics.materials[0].eos.rho0,
                    _ => continue,
                };
                for i in r {
                    w.particles.m[i] = rho0 * vol;
                    w.particles.rho[i] = rho0;
                }
            }
            self.neighbourhood(w);
            let full = (0..self.hood.len()).map(|k| self.hood.count(k)).max().unwrap_or(0);
            let mut sums: Vec<f64> = (0..self.hood.len()).filter(|&k| self.hood.count(k) == full).map(|k| self.hood.rho_hat[k]).collect();
            sums.sort_by(f64::total_cmp);
            self.lattice_sum = sums.get(sums.len() / 2).copied().unwrap_or(1.0);
            let mut moments: Vec<f64> = (0..self.hood.len()).filter(|&k| self.hood.count(k) == full).map(|k| self.hood.moment[k]).collect();
            moments.sort_by(f64::total_cmp);
            // After the volume calibration below the moment scales by 1/lattice_sum too.
            self.gradient_norm = moments.get(moments.len() / 2).copied().unwrap_or(1.0) / self.lattice_sum;
            for s in 0..w.sets.len() {
                if matches!(w.sets[s].kind, SetKind::Fluid { .. } | SetKind::Wall { .. } | SetKind::SolidWall { .. }) || bodies::is_solid_body(w.sets[s].kind) {
                    let r = w.sets[s].range.clone();
                    w.particles.m[r].iter_mut().for_each(|m| *m /= self.lattice_sum);
                }
            }
            self.initialised = true;
        }
        self.neighbourhood(w);
        self.non_pressure(w);
        w.extremes = w.measure();
    }

    fn max_dt(&self, w: &World<D>) -> (f64, DtLimit) {
        if let Some(dt) = w.settings.fixed_dt {
            return (dt, DtLimit::Fixed);
        }
        let g = w.physics.gravity.map(|g| D::norm2(g).sqrt()).unwrap_or(0.0);
        let v = w.extremes.v_max + g * w.dt.max(0.0);
        let mut dt = self.settings.max_dt;
        let mut limit = DtLimit::Speed;
        if v > 0.0 {
            dt = dt.min(self.settings.cfl * w.physics.dx / v);
        }
        let nu = w.physics.nu_max();
        let h = w.physics.h;
        let dt_visc = confined::VISCOUS_DT * h * h / (2.0 * (D::N as f64 + 2.0) * nu);
        if w.physics.viscosity.is_some() && nu > 0.0 && dt_visc < dt {
            dt = dt_visc;
            limit = DtLimit::Viscous;
        }
        w.spring_limit(dt, limit)
    }

    fn step(&mut self, w: &mut World<D>, dt: f64) -> Result<(), StepError> {
        let div = if self.settings.divergence_solver { self.divergence_solve(w, dt) } else { Solve { converged: true, ..Solve::default() } };
        self.non_pressure(w);
        let damp = match w.physics.damping {
            Some((until, tau)) if w.time < until => (-dt / tau).exp(),
            _ => 1.0,
        };
        for f in w.fluid_sets().collect::<Vec<_>>() {
            let r = w.sets[f].range.clone();
            let ps = &mut w.particles;
            ps.v[r.clone()].par_iter_mut().zip(ps.a[r].par_iter()).with_min_len(1024).for_each(|(v, a)| *v = (*v + *a * dt) * damp);
        }
        bodies::predict(w, dt, damp);
        let den = self.density_solve(w, dt);
        // The solves' pressure reaction on walls and bodies, once: the bodies' force and the gauges.
        if !w.bodies.is_empty() || self.settings.wall_forces {
            let reaction = bodies::pressure_reaction::<D>(&self.hood, &self.kappa, &self.kappa_v, &w.particles.m);
            bodies::advance(w, &reaction, dt, damp)?;
            if self.settings.wall_forces {
                bodies::wall_reaction(w, &reaction);
            }
        }
        self.record(w, div, den);
        self.write_pressure(w, dt);
        for f in w.fluid_sets().collect::<Vec<_>>() {
            let r = w.sets[f].range.clone();
            let ps = &mut w.particles;
            ps.x[r.clone()].par_iter_mut().zip(ps.v[r].par_iter()).with_min_len(1024).for_each(|(x, v)| *x += *v * dt);
        }
        w.time += dt;
        w.steps += 1;
        w.dt = dt;
        w.particle_steps += w.len() as u64;
        // Positions first: a particle the solves flung far away must stop the run here, before the
        // neighbour grid is sized to hold it (measured: an 84 GB allocation in a diverging run).
        w.guard()?;
        self.shift(w, dt);
        self.neighbourhood(w);
        w.guard()
    }

    fn solver_stats(&self) -> Option<(StepStats, RunStats)> {
        Some((self.last, self.totals))
    }

    fn warnings(&self) -> Vec<String> {
        let mut out = self.warnings.clone();
        if self.unconverged as usize > self.warnings.len() {
            out.push(format!("dfsph: {} solves in all stopped at simulation.dfsph.max_iterations without converging", self.unconverged));
        }
        out
    }

    fn save_state(&self, s: &mut crate::snapshot::Snapshot) {
        self.save(s);
    }

    fn restore_state(&mut self, w: &mut World<D>, s: &crate::snapshot::Snapshot) -> Result<(), String> {
        self.restore(w, s)
    }

    fn boxed(&self) -> Box<dyn Scheme<D>> {
        Box::new(self.clone())
    }
}
