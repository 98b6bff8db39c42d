//! `sph_rs._sph_rs`: the Python extension over sph-core. The engine does all the physics; this
//! crate converts arguments, arrays and errors, and drives the run loop with the GIL released.
//! The public package is `python/sph_rs` (which re-exports these classes and adds the scene builder).

mod convert;
mod errors;
mod frame;
mod progress;
mod reports;
mod simulation;
mod study;

use pyo3::prelude::*;

/// Weakly compressible SPH (Monaghan) from Python: the sph-core engine behind `sph run`.
#[pymodule]
fn _sph_rs(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<simulation::PySimulation>()?;
    m.add_class::<frame::PyFrame>()?;
    m.add_class::<frame::PyOutputReader>()?;
    m.add_class::<frame::FrameIter>()?;
    m.add_function(wrap_pyfunction!(frame::read_output, m)?)?;
    m.add_function(wrap_pyfunction!(study::study, m)?)?;
    m.add_function(wrap_pyfunction!(convert::py_toml_value, m)?)?;
    m.add_function(wrap_pyfunction!(convert::py_toml_key, m)?)?;
    m.add("SphError", py.get_type::<errors::SphError>())?;
    m.add("SceneError", py.get_type::<errors::SceneError>())?;
    m.add(
        "InstabilityError",
        py.get_type::<errors::InstabilityError>(),
    )?;
    m.add("OutputError", py.get_type::<errors::OutputError>())?;
    m.add("FLUID", sph_core::Kind::Fluid as u8)?;
    m.add("BOUNDARY", sph_core::Kind::Boundary as u8)?;
    m.add("WALL", sph_core::Kind::Wall as u8)?;
    m.add("BODY", sph_core::Kind::Body as u8)?;
    m.add("SOLID", sph_core::Kind::Solid as u8)?;
    m.add("SKIN", sph_core::Kind::Skin as u8)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
