//! `Frame` (particle arrays of one instant) and `read_output` / `OutputReader` (frames of a run's
//! `particles.h5`, written by the CLI or by Python).

use crate::errors::core_error;
use numpy::ndarray::Array2;
use numpy::{Element, IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyIndexError, PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A read-only NumPy array that owns `v` (moved, not copied).
fn ro1<T: Element>(py: Python<'_>, v: Vec<T>) -> Py<PyArray1<T>> {
    let a = v.into_pyarray(py);
    a.readwrite().make_nonwriteable();
    a.unbind()
}

fn ro2(py: Python<'_>, v: Vec<f64>, d: usize) -> PyResult<Py<PyArray2<f64>>> {
    let n = v.len().checked_div(d).unwrap_or(0);
    let a = Array2::from_shape_vec((n, d), v)
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .into_pyarray(py);
    a.readwrite().make_nonwriteable();
    Ok(a.unbind())
}

/// Particle data of one instant, in id order (row i is particle id i). All arrays are read-only
/// NumPy arrays owned by the frame (take `.copy()` to modify one); reading an attribute twice
/// gives the same array object.
#[pyclass(name = "Frame", module = "sph_rs", frozen)]
pub struct PyFrame {
    /// Spatial dimension D (2 or 3).
    #[pyo3(get)]
    pub dimension: usize,
    /// Simulated time [s].
    #[pyo3(get)]
    pub time: f64,
    /// Steps taken when the frame was taken.
    #[pyo3(get)]
    pub step: u64,
    /// Positions [m], float64 array of shape (N, D).
    #[pyo3(get)]
    pub positions: Py<PyArray2<f64>>,
    /// Velocities [m/s], float64 array of shape (N, D).
    #[pyo3(get)]
    pub velocities: Py<PyArray2<f64>>,
    /// Densities [kg/m³], float64 array of shape (N,).
    #[pyo3(get)]
    pub densities: Py<PyArray1<f64>>,
    /// Pressures [Pa], float64 array of shape (N,).
    #[pyo3(get)]
    pub pressures: Py<PyArray1<f64>>,
    /// Masses [kg] (per metre in 2D), float64 array of shape (N,).
    #[pyo3(get)]
    pub masses: Py<PyArray1<f64>>,
    /// Stable particle ids, uint64 array of shape (N,) (0..N in id order).
    #[pyo3(get)]
    pub ids: Py<PyArray1<u64>>,
    /// Particle kinds, uint8 array of shape (N,): 0 fluid, 1 boundary force particle, 2 wall particle, 3 body particle.
    #[pyo3(get)]
    pub kinds: Py<PyArray1<u8>>,
    /// uint16 array of shape (N,): fluid index (fluid and wall particles) or boundary group.
    #[pyo3(get)]
    pub materials: Py<PyArray1<u16>>,
    /// Tracers (`[[tracer]]`): dict of name → float64 array of shape (N,) (fluid particles carry
    /// the value; others 0). Empty without tracers.
    #[pyo3(get)]
    pub tracers: Py<PyDict>,
}

impl PyFrame {
    /// Wrap a core frame, moving its vectors into NumPy arrays.
    pub fn from_frame(py: Python<'_>, f: sph_core::Frame) -> PyResult<Self> {
        let d = f.dimension;
        Ok(Self {
            dimension: d,
            time: f.time,
            step: f.step,
            positions: ro2(py, f.position, d)?,
            velocities: ro2(py, f.velocity, d)?,
            densities: ro1(py, f.density),
            pressures: ro1(py, f.pressure),
            masses: ro1(py, f.mass),
            ids: ro1(py, f.id),
            kinds: ro1(py, f.kind),
            materials: ro1(py, f.material),
            tracers: {
                let d = PyDict::new(py);
                for (name, v) in f.tracers {
                    d.set_item(name, ro1(py, v))?;
                }
                d.unbind()
            },
        })
    }
}

#[pymethods]
impl PyFrame {
    /// Number of particles N.
    #[getter]
    fn n_particles(&self, py: Python<'_>) -> usize {
        self.ids.bind(py).len()
    }

    /// The values of tracer `name`: read-only float64 array (N,), id order. Raises KeyError
    /// naming the scene's tracers when there is no such tracer.
    pub(crate) fn tracer(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        let d = self.tracers.bind(py);
        match d.get_item(name)? {
            Some(v) => Ok(v.unbind()),
            None => {
                let known: Vec<String> = d.keys().iter().map(|k| k.to_string()).collect();
                Err(PyKeyError::new_err(format!("no tracer `{name}` (tracers: {})", if known.is_empty() { "none".into() } else { known.join(", ") })))
            }
        }
    }

    /// Number of particles N.
    fn __len__(&self, py: Python<'_>) -> usize {
        self.n_particles(py)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Frame(time={}, step={}, particles={}, dimension={})",
            self.time,
            self.step,
            self.n_particles(py),
            self.dimension
        )
    }
}

/// Frames of a run's output directory (its `particles.h5`), as written by the CLI (`sph run`) or
/// by `Simulation.write_frame` / `Simulation.run(out=...)`. `len(reader)` frames; `reader[i]`
/// (negative indices count from the end) reads frame i from disk as a `Frame`; iterating yields
/// every frame in order.
#[pyclass(name = "OutputReader", module = "sph_rs")]
pub struct PyOutputReader {
    /// None once closed.
    inner: Option<sph_core::io::OutputReader>,
    dir: PathBuf,
    dimension: usize,
    scene: String,
    names: Vec<String>,
}

/// Open the output directory `dir` of a run (the folder holding `particles.h5`) for reading.
/// Raises `OutputError` when it holds no readable `particles.h5`.
#[pyfunction]
pub fn read_output(py: Python<'_>, dir: PathBuf) -> PyResult<PyOutputReader> {
    let r = py.detach(|| sph_core::io::read_output(&dir));
    r.map(|inner| PyOutputReader {
        dir: inner.dir.clone(),
        dimension: inner.dimension,
        scene: inner.scene.clone(),
        names: inner.names.clone(),
        inner: Some(inner),
    })
    .map_err(|e| core_error(py, &e))
}

impl PyOutputReader {
    fn index(&self, i: isize) -> PyResult<usize> {
        let n = self.names.len() as isize;
        let j = if i < 0 { i + n } else { i };
        if j < 0 || j >= n {
            return Err(PyIndexError::new_err(format!(
                "frame index {i} out of range (the output has {n} frames)"
            )));
        }
        Ok(j as usize)
    }
}

#[pymethods]
impl PyOutputReader {
    /// Number of frames.
    fn __len__(&self) -> usize {
        self.names.len()
    }

    /// Frame `i` read from disk (negative: from the end).
    fn __getitem__(&self, py: Python<'_>, i: isize) -> PyResult<PyFrame> {
        self.frame(py, i)
    }

    /// Iterate over all frames in order, reading each from disk.
    fn __iter__(slf: Bound<'_, Self>) -> FrameIter {
        FrameIter {
            reader: slf.unbind(),
            next: 0,
        }
    }

    /// Frame `i` read from disk (negative: from the end), as a `Frame`.
    fn frame(&self, py: Python<'_>, i: isize) -> PyResult<PyFrame> {
        let j = self.index(i)?;
        let r = self
            .inner
            .as_ref()
            .ok_or_else(|| PyValueError::new_err("the output reader is closed"))?;
        let f = r.frame(j).map_err(|e| core_error(py, &e))?;
        PyFrame::from_frame(py, f)
    }

    /// Release the file (so the directory can be written anew in this process); later reads
    /// raise ValueError. Also done by `with read_output(d) as out: ...` and when the reader is
    /// garbage collected.
    fn close(&mut self) -> PyResult<()> {
        self.inner = None;
        Ok(())
    }

    fn __enter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __exit__(
        &mut self,
        _exc_type: &Bound<'_, PyAny>,
        _exc: &Bound<'_, PyAny>,
        _tb: &Bound<'_, PyAny>,
    ) -> PyResult<bool> {
        self.close()?;
        Ok(false)
    }

    /// Spatial dimension D (2 or 3).
    #[getter]
    fn dimension(&self) -> usize {
        self.dimension
    }

    /// The scene TOML as run (overrides applied): `Simulation.from_toml_str(reader.scene)` rebuilds it.
    #[getter]
    fn scene(&self) -> String {
        self.scene.clone()
    }

    /// The output directory.
    #[getter]
    fn dir(&self) -> PathBuf {
        self.dir.clone()
    }

    /// Names of the frame groups in `particles.h5` (`/frames/NNNNNN`), in order.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.names.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "OutputReader({:?}, frames={}, dimension={})",
            self.dir.display().to_string(),
            self.names.len(),
            self.dimension
        )
    }
}

/// Iterator over the frames of an `OutputReader`.
#[pyclass(module = "sph_rs")]
pub struct FrameIter {
    reader: Py<PyOutputReader>,
    next: usize,
}

#[pymethods]
impl FrameIter {
    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __next__(&mut self, py: Python<'_>) -> PyResult<Option<PyFrame>> {
        let r = self.reader.borrow(py);
        if self.next >= r.names.len() {
            return Ok(None);
        }
        let f = r.frame(py, self.next as isize)?;
        self.next += 1;
        Ok(Some(f))
    }
}
