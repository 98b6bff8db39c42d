//! A simulation of either dimension, as the CLI and the Python module see it: stepping toward
//! output times, frames in stable id order, diagnostics, probes, and the run loop with output.
//! This is the top of the engine: it sits above the model (world and scheme), the scene assembly
//! and the writers, and none of them imports it.

use crate::diagnostics::{self, Diagnostics};
use crate::dim::Dim;
use crate::error::{Error, StepError};
pub use crate::io::{Frame, RunSummary};
use crate::io::Output;
pub use crate::body::BodyState;
pub use crate::model::AnyWorld;
use crate::model::Model;
use crate::particles::Kind;
pub use crate::probe::Probe;
use crate::probe::{self, Sample};
use crate::scene::Scene;
use crate::with_world;

mod readout;
mod resume;

/// Progress of a run, passed to the callback after every step.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Simulated time [s].
    pub time: f64,
    /// Target time [s].
    pub end_time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Last dt [s].
    pub dt: f64,
    /// Particles.
    pub particles: usize,
}

/// Weak compressibility: a density error above this fraction (1%, Monaghan's design target for
/// c₀ = 10 × the flow speed) is reported as a warning in the run summary.
pub const DENSITY_WARNING: f64 = 0.01;

/// The largest density error seen so far, and where.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PeakDensityError {
    /// max |ρ/ρ₀ − 1| over the fluid.
    pub value: f64,
    /// Simulated time at which it was seen [s].
    pub time: f64,
    /// Step at which it was seen.
    pub step: u64,
    /// First time it exceeded [`DENSITY_WARNING`] [s], if it did.
    pub first_above_warning: Option<(f64, u64)>,
}

/// A built scene, ready to step.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// The world.
    pub world: AnyWorld,
    /// The scene as parsed.
    pub scene: Scene,
    /// The scene TOML as run (overrides applied).
    pub scene_text: String,
    /// Frame interval [s].
    pub output_interval: f64,
    /// Probes.
    pub probes: Vec<Probe>,
    /// Warnings of the scene assembly (also in [`Simulation::warnings`]).
    pub build_warnings: Vec<String>,
    /// Gauges (`gauges.csv`).
    pub gauges: Vec<crate::gauge::Gauge>,
    next_output: f64,
    /// Time of the next row of the time series (`simulation.sample_interval`).
    next_sample: f64,
    /// Time of the next periodic checkpoint [s] (`simulation.checkpoint_interval`).
    next_checkpoint: f64,
    peak_density: PeakDensityError,
}

/// One fluid as assembled ([`Simulation::fluids`]).
#[derive(Clone, Debug, serde::Serialize)]
pub struct FluidInfo {
    /// Scene name.
    pub name: String,
    /// Rest density ρ₀ [kg/m³].
    pub density: f64,
    /// Sound speed c₀ [m/s] (given or derived).
    pub sound_speed: f64,
    /// Tait exponent γ.
    pub gamma: f64,
    /// Background pressure [Pa] (shared by every fluid).
    pub background_pressure: f64,
    /// Kinematic viscosity ν [m²/s].
    pub viscosity: f64,
    /// Fluid particles of this fluid.
    pub particles: usize,
}

impl Simulation {
    /// Wrap a built world.
    pub fn new(world: AnyWorld, scene: Scene, scene_text: String, output_interval: f64, probes: Vec<Probe>) -> Self {
        let mut s = Self { world, scene, scene_text, output_interval, probes, build_warnings: Vec::new(), gauges: Vec::new(), next_output: 0.0, next_sample: 0.0, next_checkpoint: 0.0, peak_density: Default::default() };
        s.track_density_error();
        s
    }

    /// Fold the current max density error (measured by the guard) into the peak.
    fn track_density_error(&mut self) {
        let (err, time, step) = with_world!(&self.world, |w| (w.extremes.density_error, w.time, w.steps));
        let p = &mut self.peak_density;
        if err > p.value {
            *p = PeakDensityError { value: err, time, step, ..*p };
        }
        if err > DENSITY_WARNING && p.first_above_warning.is_none() {
            p.first_above_warning = Some((time, step));
        }
    }

    /// The largest density error seen since the simulation was built.
    pub fn peak_density_error(&self) -> PeakDensityError {
        self.peak_density
    }

    /// Accuracy warnings so far (empty when none): a density error above [`DENSITY_WARNING`]
    /// means the flow is not weakly compressible at this sound speed; pressure-coupled bodies with
    /// h < 2 dx are inaccurate.
    pub fn warnings(&self) -> Vec<String> {
        let p = self.peak_density;
        let mut w = self.build_warnings.clone();
        w.extend(with_world!(&self.world, |m| m.scheme.warnings()));
        if let Some((t0, s0)) = p.first_above_warning {
            let c0 = with_world!(&self.world, |w| w.physics.c0_max());
            w.push(format!(
                "density error {:.2}% exceeds {}% (first at step {s0}, t = {t0:.4e} s; peak at step {}, t = {:.4e} s): \
                 the flow is not weakly compressible at c0 = {c0:.4} m/s; raise fluid.sound_speed \
                 (or reference_speed) to ≥ 10 × the largest flow speed",
                100.0 * p.value,
                100.0 * DENSITY_WARNING,
                p.step,
                p.time
            ));
        }
        let h_over_dx = self.scene.simulation.h_over_dx;
        // The 2 dx advice is wcsph's (its solid pressure is extrapolated); dfsph's pressure solves see
        // body particles as boundary particles, and its walls blew up at h = 2 dx (docs/scenes.md).
        if h_over_dx < 2.0 && self.scene.simulation.scheme == crate::scene::SchemeKind::Wcsph && !self.scene.fill.is_empty() && self.scene.body.iter().any(|b| b.coupling == crate::scene::Coupling::Pressure) {
            w.push(format!(
                "simulation.h_over_dx = {h_over_dx} with pressure-coupled bodies: below 2 a held body's buoyancy was 3-6% \
                 off, a neutral one wandered 2-6% of its size and a piston's waves came out 14-20% low \
                 (validation/bodies.md); set h_over_dx = 2"
            ));
        }
        w
    }

    /// Iterations and errors of the pressure solves over the steps taken, means and maxima
    /// (iterative schemes only: `dfsph`).
    pub fn solver_stats(&self) -> Option<crate::diagnostics::RunStats> {
        with_world!(&self.world, |w| w.scheme.solver_stats().map(|s| s.1))
    }

    /// Build from TOML text.
    pub fn from_toml_str(text: &str, file: &str, overrides: &[String]) -> Result<Self, crate::SceneError> {
        let (scene, text) = crate::scene::load_str(text, file, overrides)?;
        Self::build(scene, text, file)
    }

    /// Build from a TOML file.
    pub fn from_toml_file(path: &std::path::Path, overrides: &[String]) -> Result<Self, crate::SceneError> {
        let (scene, text) = crate::scene::load_file(path, overrides)?;
        Self::build(scene, text, &path.display().to_string())
    }

    /// Assemble a parsed scene.
    pub fn build(scene: Scene, text: String, file: &str) -> Result<Self, crate::SceneError> {
        let b = crate::scene::build(&scene, &text, file)?;
        let mut sim = Self::new(b.world, scene, text, b.output_interval, b.probes);
        sim.build_warnings = b.warnings;
        sim.gauges = b.gauges;
        Ok(sim)
    }

    /// Time between rows of the time series [s]: `simulation.sample_interval`, else the output
    /// interval.
    pub fn sample_interval(&self) -> f64 {
        self.scene.simulation.sample_interval.unwrap_or(self.output_interval)
    }

    /// 2 or 3.
    pub fn dimension(&self) -> usize {
        match self.world {
            AnyWorld::D2(_) => 2,
            AnyWorld::D3(_) => 3,
        }
    }
    /// Simulated time [s].
    pub fn time(&self) -> f64 {
        with_world!(&self.world, |w| w.time)
    }
    /// Steps taken.
    pub fn steps(&self) -> u64 {
        with_world!(&self.world, |w| w.steps)
    }
    /// The time step the next step will take (before clipping to an output time) [s].
    pub fn dt(&self) -> f64 {
        with_world!(&self.world, |w| w.next_dt().0)
    }
    /// Number of particles (all kinds).
    pub fn n_particles(&self) -> usize {
        with_world!(&self.world, |w| w.len())
    }
    /// Per open boundary (scene key `inlet[i]`, `outlet[i]`): particles and mass created and
    /// removed there since the start; empty for a closed scene.
    pub fn open_boundary_totals(&self) -> Vec<(String, crate::open_boundary::Totals)> {
        with_world!(&self.world, |w| w.open.as_ref().map_or(Vec::new(), |ob| ob.zones.iter().map(|z| z.name.clone()).zip(ob.totals.iter().copied()).collect()))
    }
    /// Count of one kind.
    pub fn count(&self, kind: Kind) -> usize {
        with_world!(&self.world, |w| w.count(kind))
    }
    /// End time of the scene [s].
    pub fn end_time(&self) -> f64 {
        self.scene.simulation.end_time
    }
    /// Next output time [s].
    pub fn next_output(&self) -> f64 {
        self.next_output
    }

    /// Take one step, landing exactly on `t_stop` if it is within reach.
    pub fn step_toward(&mut self, t_stop: f64) -> Result<f64, StepError> {
        let r = with_world!(&mut self.world, |w| w.step(t_stop));
        self.track_density_error();
        r
    }

    /// One step of exactly `dt` [s] without output; `dt` may be negative (a time-reversibility
    /// check: [`crate::model::Model::step_by`]).
    pub fn step_by(&mut self, dt: f64) -> Result<(), StepError> {
        let r = with_world!(&mut self.world, |w| w.step_by(dt));
        self.track_density_error();
        r
    }

    /// The state of every rigid body, in scene order.
    pub fn bodies(&self) -> Vec<BodyState> {
        with_world!(&self.world, |w| w.bodies.iter().map(BodyState::from).collect())
    }

    /// The skin's state (`[[skin]]`), if the scene has one.
    pub fn skin(&self) -> Option<crate::body::skin::SkinReport> {
        with_world!(&self.world, |w| w.skin.as_ref().map(|s| s.report(&w.particles, &w.bodies)))
    }

    /// Each `[[fluid]]` as assembled, in scene order: the derived sound speed and the shared
    /// background pressure included (several fluids: `docs/scenes.md`).
    pub fn fluids(&self) -> Vec<FluidInfo> {
        with_world!(&self.world, |w| w
            .physics
            .materials
            .iter()
            .enumerate()
            .map(|(f, m)| FluidInfo {
                name: m.name.clone(),
                density: m.eos.rho0,
                sound_speed: m.eos.c0,
                gamma: m.eos.gamma,
                background_pressure: m.eos.background,
                viscosity: m.nu,
                particles: w.sets.iter().filter(|s| s.kind == crate::particles::SetKind::Fluid { fluid: f }).map(|s| s.len()).sum(),
            })
            .collect())
    }

    /// What every `[[joint]]` does now and what every `[[spring]]` did at the last kick (empty
    /// without them).
    pub fn joints(&self) -> (Vec<crate::body::joints::JointReport>, Vec<crate::body::joints::SpringReport>) {
        with_world!(&self.world, |w| (w.constraints.joint_reports(&w.bodies, w.time), w.constraints.spring_reports()))
    }

    /// The assembled pipeline (scheme and stages with their terms and particle sets), one line per
    /// entry, as `sph check` prints it.
    pub fn pipeline(&self) -> Vec<String> {
        fn lines<D: Dim>(m: &Model<D>) -> Vec<String> {
            let mut out = vec![format!("scheme: {}", m.scheme.name())];
            out.push("particle sets:".into());
            for s in &m.sets {
                out.push(format!("  {} ({:?}, {} particles)", s.name, s.output_kind(), s.len()));
            }
            for st in m.stages() {
                out.push(format!("stage {}:", st.name));
                out.extend(st.lines.iter().map(|l| format!("  {l}")));
            }
            out
        }
        with_world!(&self.world, |w| lines(w))
    }

    /// The gauges' values at the current state, in gauge order (see [`crate::gauge`]).
    pub fn sample_gauges(&self) -> Vec<Vec<f64>> {
        with_world!(&self.world, |w| self.gauges.iter().map(|g| crate::gauge::sample(&w.world, g)).collect())
    }

    /// Diagnostics of the current state.
    pub fn diagnostics(&self) -> Diagnostics {
        with_world!(&self.world, |w| {
            let mut d = diagnostics::measure(&w.world);
            d.solver = w.scheme.solver_stats().map(|s| s.0);
            d
        })
    }

    /// Samples at the probes.
    pub fn sample_probes(&self) -> Vec<Sample> {
        fn at<D: Dim>(w: &Model<D>, probes: &[Probe]) -> Vec<Sample> {
            probes.iter().map(|p| probe::sample(&w.world, D::from_slice(&p.position))).collect()
        }
        with_world!(&self.world, |w| at(w, &self.probes))
    }

    /// Overwrite positions or velocities of fluid particles (id order, N × D row-major); other
    /// kinds must keep their values. Validates shape and finiteness; re-evaluates forces.
    pub fn set_fluid_state(&mut self, position: Option<&[f64]>, velocity: Option<&[f64]>) -> Result<(), String> {
        fn set<D: Dim>(w: &mut Model<D>, position: Option<&[f64]>, velocity: Option<&[f64]>) -> Result<(), String> {
            let n = w.len();
            let slot = w.particles.id_order();
            let set_of = w.set_of_each();
            for (name, data) in [("positions", position), ("velocities", velocity)] {
                let Some(d) = data else { continue };
                if d.len() != n * D::N {
                    return Err(format!("{name} must have shape ({n}, {}), got {} values", D::N, d.len()));
                }
                if let Some(k) = d.iter().position(|v| !v.is_finite()) {
                    return Err(format!("{name} row {} is not finite", k / D::N));
                }
                for (id, &i) in slot.iter().enumerate() {
                    let row = D::from_slice(&d[id * D::N..(id + 1) * D::N]);
                    let cur = if name == "positions" { w.particles.x[i] } else { w.particles.v[i] };
                    if !w.sets[set_of[i]].is_fluid() && row != cur {
                        return Err(format!("{name}: particle {id} is not a fluid particle and cannot be changed"));
                    }
                }
            }
            for (id, &i) in slot.iter().enumerate() {
                if let Some(d) = position {
                    w.particles.x[i] = D::from_slice(&d[id * D::N..(id + 1) * D::N]);
                }
                if let Some(d) = velocity {
                    w.particles.v[i] = D::from_slice(&d[id * D::N..(id + 1) * D::N]);
                }
            }
            w.refresh();
            Ok(())
        }
        with_world!(&mut self.world, |w| set(w, position, velocity))
    }

    /// Run until `until` (default: the scene's end time), writing frames to `out` at every output
    /// interval. `on_step` is called after each step; returning `false` stops the run cleanly
    /// (between steps) with [`Error::Interrupted`].
    pub fn run(
        &mut self,
        until: Option<f64>,
        mut out: Option<&mut Output>,
        on_step: &mut dyn FnMut(&Progress) -> bool,
    ) -> Result<RunSummary, Error> {
        let end = until.unwrap_or(self.end_time());
        let max_steps = self.scene.simulation.max_steps;
        let start = std::time::Instant::now();
        let steps0 = self.steps();
        let work0 = with_world!(&self.world, |w| w.particle_steps);
        if let Some(o) = out.as_deref_mut() {
            if o.frames() == 0 {
                o.write_frame(self)?;
            }
        }
        while self.next_output <= self.time() + 1e-12 * self.output_interval.max(1.0) {
            self.next_output += self.output_interval;
        }
        let sample_interval = self.sample_interval();
        while self.next_sample <= self.time() + 1e-12 * sample_interval.max(1.0) {
            self.next_sample += sample_interval;
        }
        let checkpoint_interval = self.scene.simulation.checkpoint_interval;
        if let Some(iv) = checkpoint_interval {
            while self.next_checkpoint <= self.time() + 1e-12 * iv.max(1.0) {
                self.next_checkpoint += iv;
            }
        }
        let mut outcome: Result<(), Error> = Ok(());
        while self.time() < end * (1.0 - 1e-12) {
            if max_steps.is_some_and(|m| self.steps() >= m) {
                break;
            }
            let target = self.next_output.min(self.next_sample).min(end);
            if let Err(e) = self.step_toward(target) {
                outcome = Err(e.into());
                break;
            }
            if self.time() >= self.next_output * (1.0 - 1e-12) {
                if let Some(o) = out.as_deref_mut() {
                    o.write_fields(self)?;
                }
                self.next_output += self.output_interval;
            }
            if self.time() >= self.next_sample * (1.0 - 1e-12) {
                if let Some(o) = out.as_deref_mut() {
                    o.write_sample(self)?;
                }
                self.next_sample += sample_interval;
            }
            if let (Some(iv), Some(o)) = (checkpoint_interval, out.as_deref_mut()) {
                if self.time() >= self.next_checkpoint * (1.0 - 1e-12) {
                    self.next_checkpoint += iv;
                    self.write_checkpoint(o, "periodic")?;
                }
            }
            let p = Progress {
                time: self.time(),
                end_time: end,
                steps: self.steps(),
                dt: with_world!(&self.world, |w| w.dt),
                particles: self.n_particles(),
            };
            if !on_step(&p) {
                outcome = Err(Error::Interrupted);
                break;
            }
        }
        let wall = start.elapsed().as_secs_f64();
        let work = with_world!(&self.world, |w| w.particle_steps) - work0;
        let summary = RunSummary {
            status: match &outcome {
                Ok(()) => "completed".into(),
                Err(Error::Interrupted) => "interrupted".into(),
                Err(_) => "unstable".into(),
            },
            message: outcome.as_ref().err().map(|e| e.to_string()),
            n_fluid: self.count(Kind::Fluid),
            n_boundary: self.count(Kind::Boundary),
            n_wall: self.count(Kind::Wall),
            n_body: self.count(Kind::Body) + self.count(Kind::Solid),
            steps: self.steps() - steps0,
            time: self.time(),
            wall_seconds: wall,
            particle_steps_per_second: if wall > 0.0 { work as f64 / wall } else { 0.0 },
            threads: rayon::current_num_threads(),
            frames: out.as_ref().map(|o| o.frames()).unwrap_or(0),
            peak_rss_bytes: peak_rss_bytes(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            max_density_error: self.peak_density.value,
            warnings: self.warnings(),
            solver: self.solver_stats(),
        };
        if let Some(o) = out.as_deref_mut() {
            // A stop at the end or by the guard is final for every caller: checkpoint it. (An
            // interrupt may be a pause between chunks: the caller checkpoints a real one.)
            match &outcome {
                Ok(()) => {
                    self.write_checkpoint(o, "completed")?;
                }
                Err(Error::Unstable(_)) => {
                    // The guard's error is the one to report; a checkpoint that fails to write
                    // leaves the previous one.
                    let _ = self.write_checkpoint(o, "unstable");
                }
                Err(_) => {}
            }
            o.finish(&summary)?;
        }
        outcome.map(|_| summary)
    }
}

/// Peak resident set size of this process (VmHWM in /proc/self/status), or 0 where unavailable.
pub fn peak_rss_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1).and_then(|kb| kb.parse::<u64>().ok()))
        })
        .map(|kb| kb * 1024)
        .unwrap_or(0)
}
