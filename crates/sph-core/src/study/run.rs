//! Running a study: build each combination, step it to the metric's sample times, and collect the
//! cost and error rows; then the self-convergence errors and the orders per group of runs.

use super::convergence::{distance, fitted_order, Richardson};
use super::metric::{Metric, Observer};
use super::{combinations, Axis};
use crate::simulation::Simulation;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// A study to run.
#[derive(Clone, Debug)]
pub struct Plan {
    /// Scene file.
    pub scene: PathBuf,
    /// `--set` overrides applied to every run (before the varied keys).
    pub base: Vec<String>,
    /// Varied keys.
    pub axes: Vec<Axis>,
    /// Error measure.
    pub metric: Metric,
    /// Runs at the same time (1: sequential).
    pub jobs: usize,
}

/// One run of a study.
#[derive(Clone, Debug)]
pub struct RunRow {
    /// The varied keys and their values.
    pub settings: Vec<(String, String)>,
    /// Particle spacing of this run [m].
    pub dx: f64,
    /// Particles (all kinds) and fluid particles.
    pub particles: usize,
    /// Fluid particles.
    pub fluid: usize,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time reached [s].
    pub time: f64,
    /// Wall-clock seconds of the stepping.
    pub wall_seconds: f64,
    /// CPU seconds of the process during the stepping (all threads; meaningful with jobs = 1).
    pub cpu_seconds: f64,
    /// Particles × steps / wall seconds.
    pub particle_steps_per_second: f64,
    /// Peak resident memory [bytes] during the run (process-wide; reset before each run when the
    /// kernel allows and jobs = 1).
    pub peak_rss_bytes: u64,
    /// `completed`, or why not.
    pub status: String,
    /// The metric's error (NaN when the run failed).
    pub error: f64,
    /// Self-convergence: error against the Richardson-extrapolated solution (NaN when unknown).
    pub richardson_error: f64,
    /// The observed series (one value per sample time).
    pub series: Vec<f64>,
}

impl RunRow {
    /// The settings other than `simulation.dx`, as `k=v k=v` (the convergence group).
    pub fn group(&self) -> String {
        self.settings.iter().filter(|(k, _)| k != "simulation.dx").map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(" ")
    }
    /// The error of the plot and the Pareto front: the Richardson error where there is one (self
    /// metric: the finest run's error against itself is 0 by definition), else the error.
    pub fn score(&self) -> f64 {
        if self.richardson_error.is_finite() {
            self.richardson_error
        } else {
            self.error
        }
    }
    /// The cost measure of the plot and the Pareto front: CPU seconds.
    pub fn cost(&self) -> f64 {
        self.cpu_seconds
    }
}

/// Convergence of one group (runs that differ only in dx).
#[derive(Clone, Debug)]
pub struct GroupOrder {
    /// The other settings.
    pub group: String,
    /// dx values, coarse to fine.
    pub dx: Vec<f64>,
    /// Least-squares order of the error against dx (self metric: of the Richardson error).
    pub fitted: Option<f64>,
    /// Three-level observed order of the metric's series (Roache's p), from the three finest runs.
    pub observed: Option<f64>,
}

/// A finished study.
#[derive(Clone, Debug)]
pub struct Study {
    /// Scene file.
    pub scene: PathBuf,
    /// The metric.
    pub metric: Metric,
    /// `--set` overrides.
    pub base: Vec<String>,
    /// Varied keys.
    pub axes: Vec<Axis>,
    /// Rows in combination order.
    pub rows: Vec<RunRow>,
    /// Convergence per group.
    pub orders: Vec<GroupOrder>,
    /// Runs at the same time.
    pub jobs: usize,
}

/// Progress of a study (run index 0-based, of total runs).
#[allow(missing_docs)]
#[derive(Clone, Debug)]
pub enum Event<'a> {
    /// Run `index` (0-based) of `total` starts.
    Start { index: usize, total: usize, settings: &'a [(String, String)], particles: usize },
    /// Run `index` finished.
    Done { index: usize, total: usize, row: &'a RunRow },
}

/// CPU nanoseconds used so far by all threads of this process (Linux schedstat; 0 elsewhere).
fn cpu_ns() -> u64 {
    let Ok(dir) = std::fs::read_dir("/proc/self/task") else { return 0 };
    dir.flatten()
        .filter_map(|e| std::fs::read_to_string(e.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next().and_then(|v| v.parse::<u64>().ok()))
        .sum()
}

/// Scene text with the keys whose study value is `none` removed.
fn without(text: &str, keys: &[&str]) -> Result<String, String> {
    if keys.is_empty() {
        return Ok(text.to_string());
    }
    let mut doc: toml_edit::DocumentMut = text.parse().map_err(|e| format!("{e}"))?;
    for key in keys {
        let parts: Vec<&str> = key.split('.').collect();
        let mut t: &mut dyn toml_edit::TableLike = doc.as_table_mut();
        for p in &parts[..parts.len() - 1] {
            t = t.get_mut(p).and_then(|i| i.as_table_like_mut()).ok_or_else(|| format!("--vary {key}=none: no table `{p}`"))?;
        }
        t.remove(parts[parts.len() - 1]);
    }
    Ok(doc.to_string())
}

impl Plan {
    /// Overrides and removed keys of one combination.
    fn overrides(&self, combo: &[(String, String)]) -> (Vec<String>, Vec<String>) {
        let mut set = self.base.clone();
        let mut removed = Vec::new();
        for (k, v) in combo {
            if v == "none" {
                removed.push(k.clone());
            } else {
                set.push(format!("{k}={v}"));
            }
        }
        (set, removed)
    }

    /// Build the simulation of one combination.
    pub fn build(&self, combo: &[(String, String)]) -> Result<Simulation, String> {
        let (set, removed) = self.overrides(combo);
        let text = std::fs::read_to_string(&self.scene).map_err(|e| format!("{}: {e}", self.scene.display()))?;
        let keys: Vec<&str> = removed.iter().map(String::as_str).collect();
        let text = without(&text, &keys)?;
        Simulation::from_toml_str(&text, &self.scene.display().to_string(), &set).map_err(|e| e.to_string())
    }

    /// Check every combination parses as a scene (no particles are built), so that a bad `--vary`
    /// fails before any run.
    pub fn check(&self) -> Result<usize, String> {
        if self.axes.is_empty() {
            return Err("a study needs at least one --vary KEY=V1,V2,...".into());
        }
        let text = std::fs::read_to_string(&self.scene).map_err(|e| format!("{}: {e}", self.scene.display()))?;
        let combos = combinations(&self.axes);
        for c in &combos {
            let (set, removed) = self.overrides(c);
            let keys: Vec<&str> = removed.iter().map(String::as_str).collect();
            crate::scene::load_str(&without(&text, &keys)?, &self.scene.display().to_string(), &set).map_err(|e| e.to_string())?;
        }
        Ok(combos.len())
    }

    /// Run one combination to the metric's last sample time.
    fn run_one(&self, index: usize, total: usize, combo: &[(String, String)], on_event: &(dyn Fn(Event) + Sync)) -> RunRow {
        let mut row = RunRow {
            settings: combo.to_vec(),
            dx: f64::NAN,
            particles: 0,
            fluid: 0,
            steps: 0,
            time: 0.0,
            wall_seconds: 0.0,
            cpu_seconds: 0.0,
            particle_steps_per_second: 0.0,
            peak_rss_bytes: 0,
            status: "completed".into(),
            error: f64::NAN,
            richardson_error: f64::NAN,
            series: Vec::new(),
        };
        if self.jobs == 1 {
            // Reset the peak-RSS mark (Linux ≥ 4.0: "5" clears VmHWM) so it measures this run.
            let _ = std::fs::write("/proc/self/clear_refs", "5");
        }
        let (mut sim, mut obs) = match self.build(combo).and_then(|s| Observer::new(&self.metric, &s).map(|o| (s, o))) {
            Ok(x) => x,
            Err(e) => {
                row.status = format!("failed: {e}");
                on_event(Event::Done { index, total, row: &row });
                return row;
            }
        };
        row.dx = sim.scene.simulation.dx;
        row.particles = sim.n_particles();
        row.fluid = sim.count(crate::Kind::Fluid);
        on_event(Event::Start { index, total, settings: combo, particles: row.particles });
        let (wall0, cpu0, steps0) = (Instant::now(), cpu_ns(), sim.steps());
        let work0 = crate::with_world!(&sim.world, |w| w.particle_steps);
        let times = obs.times().to_vec();
        'outer: for &t in &times {
            while sim.time() < t * (1.0 - 1e-12) {
                if let Err(e) = sim.step_toward(t) {
                    row.status = format!("unstable: {e}");
                    break 'outer;
                }
            }
            obs.observe(&sim);
        }
        row.wall_seconds = wall0.elapsed().as_secs_f64();
        row.cpu_seconds = (cpu_ns().saturating_sub(cpu0)) as f64 * 1e-9;
        row.steps = sim.steps() - steps0;
        row.time = sim.time();
        let work = crate::with_world!(&sim.world, |w| w.particle_steps) - work0;
        row.particle_steps_per_second = work as f64 / row.wall_seconds.max(1e-9);
        row.peak_rss_bytes = crate::simulation::peak_rss_bytes();
        row.error = obs.error().unwrap_or(f64::NAN);
        row.series = std::mem::take(&mut obs.series);
        if row.series.iter().any(|v| !v.is_finite()) && row.status == "completed" {
            row.status = "failed: the metric is not finite".into();
            row.error = f64::NAN;
        }
        on_event(Event::Done { index, total, row: &row });
        row
    }

    /// Run every combination (`jobs` at a time) and evaluate the study.
    pub fn run(&self, on_event: &(dyn Fn(Event) + Sync)) -> Study {
        let combos = combinations(&self.axes);
        let total = combos.len();
        let rows: Vec<RunRow> = if self.jobs <= 1 {
            combos.iter().enumerate().map(|(i, c)| self.run_one(i, total, c, on_event)).collect()
        } else {
            let next = AtomicUsize::new(0);
            let slots: Mutex<Vec<Option<RunRow>>> = Mutex::new(vec![None; total]);
            std::thread::scope(|s| {
                for _ in 0..self.jobs.min(total) {
                    s.spawn(|| loop {
                        let i = next.fetch_add(1, Ordering::SeqCst);
                        if i >= total {
                            break;
                        }
                        let row = self.run_one(i, total, &combos[i], on_event);
                        slots.lock().expect("no panics while holding")[i] = Some(row);
                    });
                }
            });
            slots.into_inner().expect("no panics while holding").into_iter().map(|r| r.expect("every run ran")).collect()
        };
        let mut study = Study { scene: self.scene.clone(), metric: self.metric.clone(), base: self.base.clone(), axes: self.axes.clone(), rows, orders: Vec::new(), jobs: self.jobs };
        study.evaluate();
        study
    }
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

impl Study {
    /// Self-convergence errors and the orders of each group of runs differing only in dx.
    fn evaluate(&mut self) {
        let mut groups: Vec<String> = Vec::new();
        for r in &self.rows {
            if !groups.contains(&r.group()) {
                groups.push(r.group());
            }
        }
        for g in groups {
            let mut idx: Vec<usize> = (0..self.rows.len()).filter(|&i| self.rows[i].group() == g && self.rows[i].status == "completed").collect();
            idx.sort_by(|&a, &b| self.rows[b].dx.total_cmp(&self.rows[a].dx));
            idx.dedup_by(|a, b| self.rows[*a].dx == self.rows[*b].dx);
            let dx: Vec<f64> = idx.iter().map(|&i| self.rows[i].dx).collect();
            let n = idx.len();
            let rich = (n >= 3).then(|| {
                let q = [&self.rows[idx[n - 3]].series[..], &self.rows[idx[n - 2]].series[..], &self.rows[idx[n - 1]].series[..]];
                Richardson::estimate([dx[n - 3], dx[n - 2], dx[n - 1]], q)
            });
            let rich = rich.flatten();
            if self.metric.is_relative() && n >= 1 {
                let finest = self.rows[idx[n - 1]].series.clone();
                for &i in &idx {
                    let s = self.rows[i].series.clone();
                    self.rows[i].error = distance(&s, &finest) / (rms(&finest) * (finest.len() as f64).sqrt());
                    if let Some(r) = &rich {
                        let e = &r.extrapolated;
                        self.rows[i].richardson_error = distance(&s, e) / (rms(e) * (e.len() as f64).sqrt());
                    }
                }
            }
            // Self metric: the order of the error against the extrapolated solution where there is
            // one, else of the error against the finest run over the coarser runs.
            let fitted = if !self.metric.is_relative() {
                fitted_order(&dx, &idx.iter().map(|&i| self.rows[i].error).collect::<Vec<_>>())
            } else if rich.is_some() {
                fitted_order(&dx, &idx.iter().map(|&i| self.rows[i].richardson_error).collect::<Vec<_>>())
            } else {
                let m = n.saturating_sub(1);
                fitted_order(&dx[..m], &idx[..m].iter().map(|&i| self.rows[i].error).collect::<Vec<_>>())
            };
            self.orders.push(GroupOrder { group: g, dx: dx.clone(), fitted, observed: rich.map(|r| r.order) });
        }
    }
}
