//! Python exceptions: `SphError` and its subclasses `SceneError`, `InstabilityError`, `OutputError`.
//! Messages are the CLI's (the `Display` of the core's errors); the fields ride along as attributes.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    sph_rs,
    SphError,
    PyException,
    "Base class of the errors raised by sph_rs."
);
create_exception!(
    sph_rs,
    SceneError,
    SphError,
    "A scene that cannot be run. Attributes: file (str), line (int or None: the 1-based line of the \
     offending key), key (str: the dotted key path, e.g. 'fluid[0].density'), message (str)."
);
create_exception!(
    sph_rs,
    InstabilityError,
    SphError,
    "A run that went unstable: the guard stopped it between steps. Attributes: step (int), time \
     (float, s), particle (int: stable id), quantity (str: 'position', 'velocity', 'density', \
     'density_error' or 'outside_domain'), value (str). The simulation is left at the failed step."
);
create_exception!(
    sph_rs,
    OutputError,
    SphError,
    "Output could not be written or read (HDF5, CSV, JSON files of a run directory)."
);

/// A scene error as a Python `SceneError`.
pub fn scene_error(py: Python<'_>, e: &sph_core::SceneError) -> PyErr {
    let err = SceneError::new_err(e.to_string());
    let v = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail in practice; ignore if it does.
    let _ = v.setattr("file", &e.file);
    let _ = v.setattr("line", e.line);
    let _ = v.setattr("key", &e.key);
    let _ = v.setattr("message", &e.message);
    err
}

/// An unstable step as a Python `InstabilityError`.
pub fn instability_error(py: Python<'_>, e: &sph_core::StepError) -> PyErr {
    let err = InstabilityError::new_err(e.to_string());
    let v = err.value(py);
    let _ = v.setattr("step", e.step);
    let _ = v.setattr("time", e.time);
    let _ = v.setattr("particle", e.particle);
    let _ = v.setattr("set", &e.set);
    let _ = v.setattr("quantity", &e.quantity);
    let _ = v.setattr("value", &e.value);
    err
}

/// Any core error as the matching Python exception.
pub fn core_error(py: Python<'_>, e: &sph_core::Error) -> PyErr {
    match e {
        sph_core::Error::Scene(s) => scene_error(py, s),
        sph_core::Error::Unstable(s) => instability_error(py, s),
        sph_core::Error::Interrupted => {
            pyo3::exceptions::PyKeyboardInterrupt::new_err("interrupted")
        }
        other => OutputError::new_err(other.to_string()),
    }
}
