//! `sph_rs.study(...)`: the speed-accuracy study of `sph study` (sph-core `study`) from Python.

use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sph_core::study::{metric::default_name, plot, Axis, Metric, Plan};
use std::path::PathBuf;

/// Run `scene` once per combination of `vary` (strings `"KEY=V1,V2,..."`, as `sph study --vary`),
/// measure cost and error, and return one dict per run (settings, dx, particles, steps,
/// wall_seconds, cpu_seconds, particle_steps_per_second, peak_rss_bytes, error, richardson_error,
/// status). With `out`, also write study.csv, study.md and study.png there. Bad arguments raise
/// ValueError before any run. `threads` runs each run's steps on a pool of that many workers
/// built for this call (with `jobs = 1` only: runs in parallel jobs use the global pool).
#[pyfunction]
#[pyo3(signature = (scene, vary, metric=None, reference=None, quantity=None, set=Vec::new(), out=None, jobs=1, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn study<'py>(
    py: Python<'py>,
    scene: PathBuf,
    vary: Vec<String>,
    metric: Option<String>,
    reference: Option<PathBuf>,
    quantity: Option<String>,
    set: Vec<String>,
    out: Option<PathBuf>,
    jobs: usize,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyList>> {
    let axes = vary.iter().map(|v| v.parse::<Axis>()).collect::<Result<Vec<_>, _>>().map_err(PyValueError::new_err)?;
    let name = metric.unwrap_or_else(|| default_name(&scene, reference.is_some()).to_string());
    let metric = Metric::parse(&name, reference.as_deref(), quantity.as_deref()).map_err(PyValueError::new_err)?;
    if jobs == 0 {
        return Err(PyValueError::new_err("jobs must be at least 1"));
    }
    if threads.is_some() && jobs > 1 {
        return Err(PyValueError::new_err("threads= needs jobs=1 (runs in parallel jobs use the global thread pool)"));
    }
    let pool = crate::convert::thread_pool(threads)?;
    let plan = Plan { scene, base: set, axes, metric, jobs };
    plan.check().map_err(PyValueError::new_err)?;
    let result = py.detach(|| crate::convert::install(pool.as_ref(), || plan.run(&|_| {})));
    if let Some(dir) = out {
        let write = || -> Result<(), String> {
            std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
            std::fs::write(dir.join("study.csv"), result.csv()).map_err(|e| e.to_string())?;
            std::fs::write(dir.join("study.md"), result.markdown("Study")).map_err(|e| e.to_string())?;
            plot::write(&result, &dir.join("study.png")).map_err(|e| e.to_string())
        };
        write().map_err(|e| PyOSError::new_err(format!("cannot write the study to {}: {e}", dir.display())))?;
    }
    let rows = PyList::empty(py);
    for r in &result.rows {
        let d = PyDict::new(py);
        let s = PyDict::new(py);
        for (k, v) in &r.settings {
            s.set_item(k, v)?;
        }
        d.set_item("settings", s)?;
        d.set_item("dx", r.dx)?;
        d.set_item("particles", r.particles)?;
        d.set_item("fluid_particles", r.fluid)?;
        d.set_item("steps", r.steps)?;
        d.set_item("wall_seconds", r.wall_seconds)?;
        d.set_item("cpu_seconds", r.cpu_seconds)?;
        d.set_item("particle_steps_per_second", r.particle_steps_per_second)?;
        d.set_item("peak_rss_bytes", r.peak_rss_bytes)?;
        d.set_item("error", r.error)?;
        d.set_item("richardson_error", r.richardson_error)?;
        d.set_item("status", &r.status)?;
        rows.append(d)?;
    }
    Ok(rows)
}
