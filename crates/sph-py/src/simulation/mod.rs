//! `Simulation`: a built scene, stepped from Python. Stepping runs with the GIL released, in
//! chunks of about `CHUNK` wall time; between chunks the binding re-attaches to update the
//! progress bar and to check for signals (Ctrl-C), so an interrupt lands between two steps.

use crate::convert;
use crate::errors::{core_error, instability_error, scene_error, OutputError};
use crate::frame::PyFrame;
use crate::reports;
use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sph_core::{Error, Kind, Output, RunSummary, Simulation};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

mod run;

/// Wall time stepped without the GIL before the binding looks at the progress bar and signals.
const CHUNK: Duration = Duration::from_millis(100);

/// A scene built and ready to step (the engine of `sph run`, driven from Python).
///
/// Build one with `Simulation.from_toml(path)`, `Simulation.from_toml_str(text)` or
/// `Simulation.from_scene(scene)`. Particle arrays (`positions`, `velocities`, ...) are in id order
/// (row i is particle id i). They are read-only NumPy arrays taken from a snapshot of the state
/// that is made at most once per step, on first access, and shared by all attributes until the
/// state changes: reading them repeatedly does not copy. Arrays you hold stay valid (they are
/// snapshots) after the simulation moves on; take `.copy()` to get a writable array.
#[pyclass(name = "Simulation", module = "sph_rs")]
pub struct PySimulation {
    sim: Simulation,
    /// The state as arrays, made on first access after a change.
    cache: Option<Py<PyFrame>>,
    /// Open output directories (absolute path → writer), so that frames append.
    outputs: HashMap<PathBuf, Output>,
}

fn absolute(p: &Path) -> PyResult<PathBuf> {
    std::path::absolute(p).map_err(|e| OutputError::new_err(format!("{}: {e}", p.display())))
}

impl PySimulation {
    fn new(sim: Simulation) -> Self {
        Self {
            sim,
            cache: None,
            outputs: HashMap::new(),
        }
    }

    /// The cached frame of the current state, made if the state changed.
    fn snapshot(&mut self, py: Python<'_>) -> PyResult<Py<PyFrame>> {
        if let Some(f) = &self.cache {
            return Ok(f.clone_ref(py));
        }
        let frame = PyFrame::from_frame(py, self.sim.frame())?;
        let f = Py::new(py, frame)?;
        self.cache = Some(f.clone_ref(py));
        Ok(f)
    }

    /// The writer for `dir`, created (files overwritten) on first use.
    fn output_key(&mut self, py: Python<'_>, dir: &Path) -> PyResult<PathBuf> {
        let key = absolute(dir)?;
        if !self.outputs.contains_key(&key) {
            let o = Output::create(&key, &self.sim).map_err(|e| {
                OutputError::new_err(format!(
                    "cannot create output in {}: {}",
                    dir.display(),
                    core_error(py, &e).value(py)
                ))
            })?;
            self.outputs.insert(key.clone(), o);
        }
        Ok(key)
    }

    /// Validate and set fluid positions or velocities from any array-like.
    fn set_state(&mut self, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let py = value.py();
        let np = py.import("numpy")?;
        let kw = PyDict::new(py);
        kw.set_item("dtype", "float64")?;
        let arr = np
            .call_method("ascontiguousarray", (value,), Some(&kw))
            .map_err(|e| {
                PyValueError::new_err(format!(
                    "{name} must be an array of floats convertible to float64: {}",
                    e.value(py)
                ))
            })?;
        let arr = arr
            .cast_into::<PyArrayDyn<f64>>()
            .map_err(|_| PyValueError::new_err(format!("{name} must be a float64 array")))?;
        let (n, d) = (self.sim.n_particles(), self.sim.dimension());
        if arr.shape() != [n, d] {
            return Err(PyValueError::new_err(format!(
                "{name} must have shape ({n}, {d}), got {:?}",
                arr.shape()
            )));
        }
        let ro = arr.readonly();
        let data = ro
            .as_slice()
            .map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?;
        let r = if name == "positions" {
            self.sim.set_fluid_state(Some(data), None)
        } else {
            self.sim.set_fluid_state(None, Some(data))
        };
        self.cache = None;
        r.map_err(PyValueError::new_err)
    }

    fn summary_dict<'py>(py: Python<'py>, s: &RunSummary) -> PyResult<Bound<'py, PyAny>> {
        // Through JSON text, so that the keys keep the order of run.json.
        let text = serde_json::to_string(s).map_err(|e| OutputError::new_err(e.to_string()))?;
        py.import("json")?.call_method1("loads", (text,))
    }
}

#[pymethods]
impl PySimulation {
    /// Build a simulation from a scene file (TOML; see docs/scenes.md), as `sph run` does.
    ///
    /// `overrides` changes keys before the scene is built: a dict of dotted keys to Python
    /// values, e.g. `{"simulation.end_time": 0.5, "fluid[0].density": 900.0}`, or a list of
    /// `"KEY=VALUE"` strings with TOML values, as the CLI's `--set`. Raises `SceneError` (with
    /// `file`, `line` and `key`) for a scene that cannot be run.
    #[staticmethod]
    #[pyo3(signature = (path, overrides=None))]
    fn from_toml(
        py: Python<'_>,
        path: PathBuf,
        overrides: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let set = convert::overrides(overrides)?;
        let r = py.detach(|| Simulation::from_toml_file(&path, &set));
        // A rejected value that came from an override names it (as the CLI's `--set`).
        r.map(Self::new).map_err(|e| scene_error(py, &sph_core::scene::blame_override(e, &set)))
    }

    /// Build a simulation from scene TOML text. `file` names the scene in error messages and is
    /// the base for relative paths in it (mesh files). `overrides` as for `from_toml`.
    #[staticmethod]
    #[pyo3(signature = (text, overrides=None, file="<string>"))]
    fn from_toml_str(
        py: Python<'_>,
        text: &str,
        overrides: Option<&Bound<'_, PyAny>>,
        file: &str,
    ) -> PyResult<Self> {
        let set = convert::overrides(overrides)?;
        let r = py.detach(|| Simulation::from_toml_str(text, file, &set));
        // A rejected value that came from an override names it (as the CLI's `--set`).
        r.map(Self::new).map_err(|e| scene_error(py, &sph_core::scene::blame_override(e, &set)))
    }

    /// Build a simulation from a `sph_rs.Scene` made in Python (or any object with a `to_toml()`
    /// method). Same as `from_toml_str(scene.to_toml(), overrides, file)`.
    #[staticmethod]
    #[pyo3(signature = (scene, overrides=None, file="<scene>"))]
    fn from_scene(
        py: Python<'_>,
        scene: &Bound<'_, PyAny>,
        overrides: Option<&Bound<'_, PyAny>>,
        file: &str,
    ) -> PyResult<Self> {
        let text: String = scene.call_method0("to_toml")?.extract()?;
        Self::from_toml_str(py, &text, overrides, file)
    }

    /// Continue the run written to the output directory `out` from its checkpoint
    /// (`out/checkpoint.h5`, written when a run with `out=` stops, and every
    /// `simulation.checkpoint_interval`), as `sph run SCENE --resume DIR` does. The scene is the
    /// checkpoint's own (the TOML it ran), or the file `scene`; `overrides` as for `from_toml`,
    /// e.g. `{"simulation.end_time": 2.0}` to go on further (only `end_time`, `max_steps` and
    /// `checkpoint_interval` may differ). `out` is open for appending: `run(out=out)` continues
    /// its frames and CSV rows after the checkpoint's. Raises `SceneError` naming the file for a
    /// checkpoint of another scene or format version.
    #[staticmethod]
    #[pyo3(signature = (out, scene=None, overrides=None))]
    fn resume(
        py: Python<'_>,
        out: PathBuf,
        scene: Option<PathBuf>,
        overrides: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let set = convert::overrides(overrides)?;
        let key = absolute(&out)?;
        let r = py.detach(|| -> Result<(Simulation, Output), Error> {
            match &scene {
                Some(path) => {
                    let mut sim = Simulation::from_toml_file(path, &set)?;
                    let o = sim.resume(&key)?;
                    Ok((sim, o))
                }
                None => Simulation::resume_dir(&key, &set),
            }
        });
        let (sim, o) = r.map_err(|e| core_error(py, &e))?;
        let mut s = Self::new(sim);
        s.outputs.insert(key, o);
        Ok(s)
    }

    /// Take `n` steps of exactly `dt` seconds, with the GIL released. `dt` may be negative: without
    /// dissipation (no viscosity, density diffusion or shifting; boundary-force bodies;
    /// `simulation.joint_projection = false`) steps of −dt retrace the path. Raises `ValueError`
    /// for a zero or non-finite `dt` and `InstabilityError` if a step goes unstable.
    #[pyo3(signature = (dt, n=1))]
    fn step_by(&mut self, py: Python<'_>, dt: f64, n: u64) -> PyResult<()> {
        if !(dt.is_finite() && dt != 0.0) {
            return Err(pyo3::exceptions::PyValueError::new_err(format!("dt must be finite and non-zero, got {dt}")));
        }
        let sim = &mut self.sim;
        let r = py.detach(|| (0..n).try_for_each(|_| sim.step_by(dt)));
        self.cache = None;
        r.map_err(|e| instability_error(py, &e))
    }

    /// Take `n` time steps (adaptive dt, not clipped to output times), with the GIL released.
    /// Raises `InstabilityError` if a step goes unstable (the simulation stays at that step), and
    /// `KeyboardInterrupt` on Ctrl-C, between two steps, leaving the simulation usable.
    #[pyo3(signature = (n=1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        let mut left = n;
        while left > 0 {
            let sim = &mut self.sim;
            let (done, r) = py.detach(|| {
                let start = Instant::now();
                let mut k = 0;
                while k < left {
                    if let Err(e) = sim.step_toward(f64::INFINITY) {
                        return (k, Err(e));
                    }
                    k += 1;
                    if start.elapsed() > CHUNK {
                        break;
                    }
                }
                (k, Ok(()))
            });
            if done > 0 {
                self.cache = None;
            }
            left -= done;
            r.map_err(|e| instability_error(py, &e))?;
            py.check_signals()?;
        }
        Ok(())
    }

    /// Run until `until` (default: the scene's `simulation.end_time`), as `sph run` does, and
    /// return the run summary (the content of `run.json`: status, steps, time, wall_seconds,
    /// particle_steps_per_second, ...).
    ///
    /// Steps land on the scene's output times. With `out` (a directory), frames are written
    /// there at every `output_interval` in the CLI's format (particles.h5, particles.xdmf,
    /// diagnostics.csv, probes.csv, run.json); the directory stays open on this simulation, so a
    /// later `run` or `write_frame` to it appends. `progress=True` shows a tqdm bar. Stepping
    /// releases the GIL. Ctrl-C stops cleanly between two steps (run.json says "interrupted")
    /// and raises `KeyboardInterrupt`; the simulation stays usable. An unstable run raises
    /// `InstabilityError` after writing run.json ("unstable"); frames so far are kept.
    /// `threads` runs the steps on a thread pool of that many workers built for this call
    /// (default: the global pool, all cores); run.json's `threads` reports it.
    #[pyo3(signature = (until=None, progress=true, out=None, threads=None))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        until: Option<f64>,
        progress: bool,
        out: Option<PathBuf>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.run_until(py, until, progress, out, threads)
    }

    /// Append the current state as a frame to the output directory `out_dir` (particles.h5 and
    /// .xdmf, a diagnostics.csv row, a probes.csv row), in the CLI's format. The first call for a
    /// directory creates its files (overwriting a previous run there); later calls, and
    /// `run(out=...)` with the same directory, append. Returns the index of the frame written.
    fn write_frame(&mut self, py: Python<'_>, out_dir: PathBuf) -> PyResult<usize> {
        let key = self.output_key(py, &out_dir)?;
        let o = self.outputs.get_mut(&key).expect("just created");
        o.write_frame(&self.sim).map_err(|e| core_error(py, &e))?;
        Ok(o.frames() - 1)
    }

    /// Close the output directory `out_dir` (all open ones when None): its files are flushed and
    /// released, and a later write to it starts a new output there. Returns how many were closed.
    #[pyo3(signature = (out_dir=None))]
    fn close_output(&mut self, out_dir: Option<PathBuf>) -> PyResult<usize> {
        match out_dir {
            None => {
                let n = self.outputs.len();
                self.outputs.clear();
                Ok(n)
            }
            Some(d) => Ok(self.outputs.remove(&absolute(&d)?).map(|_| 1).unwrap_or(0)),
        }
    }

    /// Open output directories (absolute paths), in no particular order.
    #[getter]
    fn outputs(&self) -> Vec<PathBuf> {
        self.outputs.keys().cloned().collect()
    }

    /// Diagnostics of the current state as a dict with the columns of diagnostics.csv: step, time,
    /// dt, n_fluid, kinetic, potential, internal, total, momentum_x, momentum_y, momentum_z,
    /// max_speed, max_density_error (SI units; energies per metre in 2D).
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        reports::diagnostics(py, &self.sim)
    }

    /// The rigid bodies' state: a list (scene order) of dicts with keys name, motion ("free" or
    /// "prescribed"), mass [kg, per metre in 2D; inf when prescribed], position, velocity [3
    /// components; z = 0 in 2D], angle [rad about z], orientation (w, x, y, z), angular_velocity,
    /// force (from fluid and contacts, gravity excluded) and torque.
    #[getter]
    fn bodies<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        reports::bodies(py, &self.sim)
    }

    /// The fluids as assembled, in scene order: a list of dicts ("name", "density" [kg/m³],
    /// "sound_speed" [m/s, given or derived], "gamma", "background_pressure" [Pa, shared],
    /// "viscosity" [m²/s], "particles"); `materials[i]` indexes it.
    #[getter]
    fn fluids<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        reports::fluids(py, &self.sim)
    }

    /// Samples at the scene's gauges: a dict gauge name → list of values (force gauges: the fluid's
    /// force on the wall [N, per metre in 2D], one value per axis; elevation gauges: [elevation m]).
    fn sample_gauges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        reports::gauges(py, &self.sim)
    }

    /// The scene's joints and springs: a list of dicts, one per `[[joint]]` ("kind": "joint",
    /// "name", "angle" [rad, relative to t = 0], "angular_velocity" [rad/s], "force" [N, on the
    /// second body, (x, y); 3D: (x, y, z)], "torque" [N m, about the joint's axis; 3D adds
    /// "torque_vector" (x, y, z) and "axis"], "power" [W], "residual" [m or rad], "damper_torque"
    /// [N m] and "damper_power" [W] of a hinge's spring–damper, 0 without one) then one per
    /// `[[spring]]` ("kind": "spring", "name", "length", "extension" [m], "rate" [m/s],
    /// "tension" [N], "dissipated_power" [W]); empty without them.
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        reports::joints(py, &self.sim)
    }

    /// The skin (`[[skin]]`) now: a dict with "particles", "links", "anchors" (counts), "mass"
    /// [kg], "stiffness" [N/m], "kinetic_energy", "elastic_energy" [J] and "max_stretch"
    /// (largest |ℓ − ℓ₀|/ℓ₀ of a skin–skin spring); None without a skin.
    #[getter]
    fn skin<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        reports::skin(py, &self.sim)
    }

    /// What crossed each open boundary since the start: a list (inlets, then outlets, in scene
    /// order) of dicts with "name" ("inlet[0]", "outlet[0]", ...), "created" and "removed"
    /// (particles), "mass_created" and "mass_removed" [kg, per metre in 2D]; empty in a closed
    /// scene.
    #[getter]
    fn open_boundaries<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        reports::open_boundaries(py, &self.sim)
    }

    /// The assembled pipeline, one line per entry: the scheme, the particle sets, and each stage
    /// with its terms and the sets they act between (what `sph check` prints).
    fn pipeline(&self) -> Vec<String> {
        self.sim.pipeline()
    }

    /// Samples at the scene's probes: a dict probe name → {"pressure", "density", "velocity"}
    /// (Shepard-interpolated over fluid particles; None where no fluid particle is within reach).
    fn sample_probes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        reports::probes(py, &self.sim)
    }

    /// The current state as a `Frame` (the same read-only arrays as the attributes).
    fn frame(&mut self, py: Python<'_>) -> PyResult<Py<PyFrame>> {
        self.snapshot(py)
    }

    /// Positions [m]: read-only float64 array (N, D), id order, from the per-step snapshot (no copy
    /// per access). Assigning an (N, D) array moves fluid particles (other rows must be
    /// unchanged); it is validated (shape, float64, finite) and raises ValueError otherwise.
    #[getter]
    fn get_positions(&mut self, py: Python<'_>) -> PyResult<Py<PyArray2<f64>>> {
        Ok(self.snapshot(py)?.get().positions.clone_ref(py))
    }

    #[setter]
    fn set_positions(&mut self, value: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set_state("positions", value)
    }

    /// Velocities [m/s]: read-only float64 array (N, D), id order, from the per-step snapshot (no
    /// copy per access). Assigning an (N, D) array sets fluid velocities (other rows must be
    /// unchanged); it is validated (shape, float64, finite) and raises ValueError otherwise.
    #[getter]
    fn get_velocities(&mut self, py: Python<'_>) -> PyResult<Py<PyArray2<f64>>> {
        Ok(self.snapshot(py)?.get().velocities.clone_ref(py))
    }

    #[setter]
    fn set_velocities(&mut self, value: &Bound<'_, PyAny>) -> PyResult<()> {
        self.set_state("velocities", value)
    }

    /// Densities [kg/m³]: read-only float64 array (N,), id order, per-step snapshot.
    #[getter]
    fn densities(&mut self, py: Python<'_>) -> PyResult<Py<PyArray1<f64>>> {
        Ok(self.snapshot(py)?.get().densities.clone_ref(py))
    }

    /// Pressures [Pa]: read-only float64 array (N,), id order, per-step snapshot.
    #[getter]
    fn pressures(&mut self, py: Python<'_>) -> PyResult<Py<PyArray1<f64>>> {
        Ok(self.snapshot(py)?.get().pressures.clone_ref(py))
    }

    /// Masses [kg] (per metre in 2D): read-only float64 array (N,), id order, per-step snapshot.
    #[getter]
    fn masses(&mut self, py: Python<'_>) -> PyResult<Py<PyArray1<f64>>> {
        Ok(self.snapshot(py)?.get().masses.clone_ref(py))
    }

    /// Stable particle ids: read-only uint64 array (N,) (0..N: row i is id i).
    #[getter]
    fn ids(&mut self, py: Python<'_>) -> PyResult<Py<PyArray1<u64>>> {
        Ok(self.snapshot(py)?.get().ids.clone_ref(py))
    }

    /// Particle kinds: read-only uint8 array (N,): 0 fluid (`sph_rs.FLUID`), 1 boundary force
    /// particle (`sph_rs.BOUNDARY`), 2 wall particle (`sph_rs.WALL`), 3 body particle (`sph_rs.BODY`).
    #[getter]
    fn kinds(&mut self, py: Python<'_>) -> PyResult<Py<PyArray1<u8>>> {
        Ok(self.snapshot(py)?.get().kinds.clone_ref(py))
    }

    /// Materials: read-only uint16 array (N,): fluid index (fluid and wall particles, order of
    /// the scene's [[fluid]] tables) or boundary group (boundary force particles).
    #[getter]
    fn materials(&mut self, py: Python<'_>) -> PyResult<Py<PyArray1<u16>>> {
        Ok(self.snapshot(py)?.get().materials.clone_ref(py))
    }

    /// Tracers (`[[tracer]]`): dict of name → read-only float64 array (N,), id order, per-step
    /// snapshot (fluid particles carry the value; others 0).
    #[getter]
    fn tracers(&mut self, py: Python<'_>) -> PyResult<Py<PyDict>> {
        Ok(self.snapshot(py)?.get().tracers.clone_ref(py))
    }

    /// The values of tracer `name` (e.g. `sim.tracer("salinity")`): read-only float64 array (N,),
    /// id order, per-step snapshot. Raises KeyError naming the scene's tracers otherwise.
    fn tracer(&mut self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        self.snapshot(py)?.get().tracer(py, name)
    }

    /// Simulated time [s].
    #[getter]
    fn time(&self) -> f64 {
        self.sim.time()
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.sim.steps()
    }

    /// The time step the next step will take (before clipping to an output time) [s].
    #[getter]
    fn dt(&self) -> f64 {
        self.sim.dt()
    }

    /// Number of particles N (all kinds).
    #[getter]
    fn n_particles(&self) -> usize {
        self.sim.n_particles()
    }

    /// Number of fluid particles.
    #[getter]
    fn n_fluid(&self) -> usize {
        self.sim.count(Kind::Fluid)
    }

    /// Spatial dimension D (2 or 3).
    #[getter]
    fn dimension(&self) -> usize {
        self.sim.dimension()
    }

    /// The scene's `simulation.end_time` [s] (the default target of `run`).
    #[getter]
    fn end_time(&self) -> f64 {
        self.sim.end_time()
    }

    /// Time between output frames [s].
    #[getter]
    fn output_interval(&self) -> f64 {
        self.sim.output_interval
    }

    /// The scene TOML as run (overrides applied): save it to rerun the scene with `sph run`.
    #[getter]
    fn scene_toml(&self) -> String {
        self.sim.scene_text.clone()
    }

    /// Names of the scene's probes, in order.
    #[getter]
    fn probe_names<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(py, self.sim.probes.iter().map(|p| p.name.clone()))
    }

    /// An independent copy of the simulation state (no open outputs).
    fn copy(&self) -> Self {
        Self::new(self.sim.clone())
    }

    fn __copy__(&self) -> Self {
        self.copy()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.copy()
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulation(dimension={}, particles={} ({} fluid), time={:.6e} s, steps={}, end_time={} s)",
            self.sim.dimension(),
            self.sim.n_particles(),
            self.sim.count(Kind::Fluid),
            self.sim.time(),
            self.sim.steps(),
            self.sim.end_time()
        )
    }
}
