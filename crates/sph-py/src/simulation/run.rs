//! `Simulation.run`: stepping to an end time in GIL-free chunks, with the progress bar, Ctrl-C,
//! the output directory and one run summary for the whole call.

use super::{PySimulation, CHUNK};
use crate::errors::core_error;
use crate::progress::Bar;
use pyo3::prelude::*;
use sph_core::Error;
use std::path::PathBuf;
use std::time::Instant;

impl PySimulation {
    /// The body of `Simulation.run` (its documentation is on the Python method).
    pub(super) fn run_until<'py>(
        &mut self,
        py: Python<'py>,
        until: Option<f64>,
        progress: bool,
        out: Option<PathBuf>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let pool = crate::convert::thread_pool(threads)?;
        let end = until.unwrap_or(self.sim.end_time());
        let key = match &out {
            Some(d) => Some(self.output_key(py, d)?),
            None => None,
        };
        let mut bar = if progress {
            Some(Bar::new(py, self.sim.time(), end)?)
        } else {
            None
        };
        let start = Instant::now();
        let steps0 = self.sim.steps();
        let work0 = sph_core::with_world!(&self.sim.world, |w| w.particle_steps);
        let outcome: Result<(), PyErr> = loop {
            let sim = &mut self.sim;
            let output = key.as_ref().and_then(|k| self.outputs.get_mut(k));
            let r = py.detach(|| {
                let t = Instant::now();
                crate::convert::run_in_pool(pool.as_ref(), || sim.run(Some(end), output, &mut |_| t.elapsed() < CHUNK))
            });
            self.cache = None;
            match r {
                Ok(_) => break Ok(()),
                Err(Error::Interrupted) => {
                    // A Ctrl-C that came during the chunk raises here, before the bar's Python
                    // code runs: raised inside tqdm's refresh, which takes its lock without a
                    // try/finally, it could leave that lock held. One that lands in the bar's
                    // own code (a short window) still raises from there.
                    let shown = py.check_signals().and_then(|_| match &mut bar {
                        Some(b) => show_progress(&self.sim, b, end, work0, start),
                        None => Ok(()),
                    });
                    if let Err(e) = shown {
                        if e.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py) {
                            // A real interrupt (not a pause between chunks): checkpoint it.
                            if let Some(o) = key.as_ref().and_then(|k| self.outputs.get(k)) {
                                let _ = self.sim.write_checkpoint(o, "interrupted");
                            }
                        }
                        break Err(e);
                    }
                }
                Err(e) => break Err(core_error(py, &e)),
            }
        };
        if let Some(b) = &mut bar {
            if outcome.is_ok() {
                let _ = show_progress(&self.sim, b, end, work0, start);
            }
            b.close();
        }
        // One summary for the whole call (the chunks each wrote their own run.json). The core
        // fills the fields it owns (particle counts, threads, memory, version) in a zero-step
        // run; the totals over the chunks replace the per-run ones.
        let wall = start.elapsed().as_secs_f64();
        let work = sph_core::with_world!(&self.sim.world, |w| w.particle_steps) - work0;
        let now = self.sim.time();
        let sim = &mut self.sim;
        let mut summary = crate::convert::run_in_pool(pool.as_ref(), || sim.run(Some(now), None, &mut |_| true))
            .map_err(|e| core_error(py, &e))?;
        summary.status = match &outcome {
            Ok(()) => "completed".into(),
            Err(e) if e.is_instance_of::<crate::errors::InstabilityError>(py) => "unstable".into(),
            Err(e) if e.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py) => {
                "interrupted".into()
            }
            Err(_) => "failed".into(),
        };
        summary.message = outcome.as_ref().err().map(|e| e.value(py).to_string());
        summary.steps = self.sim.steps() - steps0;
        summary.wall_seconds = wall;
        summary.particle_steps_per_second = if wall > 0.0 { work as f64 / wall } else { 0.0 };
        summary.frames = key
            .as_ref()
            .and_then(|k| self.outputs.get(k))
            .map(|o| o.frames())
            .unwrap_or(0);
        if let Some(o) = key.as_ref().and_then(|k| self.outputs.get_mut(k)) {
            let r = o.finish(&summary);
            if outcome.is_ok() {
                r.map_err(|e| core_error(py, &e))?;
            }
        }
        // Accuracy warnings (also in the summary's "warnings"): one RuntimeWarning each.
        for w in &summary.warnings {
            py.import("warnings")?
                .call_method1("warn", (w.as_str(), py.get_type::<pyo3::exceptions::PyRuntimeWarning>()))?;
        }
        outcome?;
        Self::summary_dict(py, &summary)
    }
}

/// Update the progress bar with the simulation's time and steps toward `end`, and the rate of
/// particle-steps since `start` (`work0` of them done before it).
fn show_progress(sim: &sph_core::Simulation, bar: &mut Bar<'_>, end: f64, work0: u64, start: Instant) -> PyResult<()> {
    let p = sph_core::Progress {
        time: sim.time(),
        end_time: end,
        steps: sim.steps(),
        dt: sph_core::with_world!(&sim.world, |w| w.dt),
        particles: sim.n_particles(),
    };
    let work = sph_core::with_world!(&sim.world, |w| w.particle_steps) - work0;
    bar.update(&p, work as f64 / start.elapsed().as_secs_f64().max(1e-9))
}
