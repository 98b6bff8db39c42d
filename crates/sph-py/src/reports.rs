//! The dict and list reports of `Simulation` (diagnostics, bodies, fluids, gauges, joints, skin,
//! probes), built from the engine's report types.

use crate::convert::json_to_py;
use crate::errors::OutputError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sph_core::Simulation;

/// Python's `Simulation.diagnostics`.
pub fn diagnostics<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Bound<'py, PyAny>> {
    let d = sim.diagnostics();
    let v = serde_json::to_value(&d).map_err(|e| OutputError::new_err(e.to_string()))?;
    let all = json_to_py(py, &v, true)?.cast_into::<PyDict>()?;
    // In the column order of diagnostics.csv, then anything the header lacks.
    let out = PyDict::new(py);
    for col in sph_core::diagnostics::Diagnostics::CSV_HEADER.split(',') {
        if let Some(x) = all.get_item(col)? {
            out.set_item(col, x)?;
        }
    }
    for (k, x) in all.iter() {
        if !out.contains(&k)? {
            out.set_item(k, x)?;
        }
    }
    Ok(out.into_any())
}

/// Python's `Simulation.bodies`.
pub fn bodies<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for b in sim.bodies() {
        let v = serde_json::to_value(&b).map_err(|e| OutputError::new_err(e.to_string()))?;
        let d = json_to_py(py, &v, false)?;
        if let Ok(dict) = d.cast::<PyDict>() {
            dict.set_item("mass", b.mass)?;
        }
        out.append(d)?;
    }
    Ok(out)
}

/// Python's `Simulation.fluids`.
pub fn fluids<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for f in sim.fluids() {
        let v = serde_json::to_value(&f).map_err(|e| OutputError::new_err(e.to_string()))?;
        out.append(json_to_py(py, &v, false)?)?;
    }
    Ok(out)
}

/// Python's `Simulation.sample_gauges`.
pub fn gauges<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (g, v) in sim.gauges.iter().zip(sim.sample_gauges()) {
        out.set_item(&g.name, v)?;
    }
    Ok(out)
}

/// Python's `Simulation.joints`.
pub fn joints<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    let (jr, sr) = sim.joints();
    for j in jr {
        let d = PyDict::new(py);
        d.set_item("kind", "joint")?;
        d.set_item("name", &j.name)?;
        d.set_item("angle", j.angle)?;
        d.set_item("angular_velocity", j.angular_velocity)?;
        if sim.dimension() == 3 {
            d.set_item("force", j.force.to_array())?;
            d.set_item("torque", j.torque.dot(j.axis))?;
            d.set_item("torque_vector", j.torque.to_array())?;
            d.set_item("axis", j.axis.to_array())?;
        } else {
            d.set_item("force", (j.force.x, j.force.y))?;
            d.set_item("torque", j.torque.z)?;
        }
        d.set_item("power", j.power)?;
        d.set_item("residual", j.residual_length.max(j.residual_angle))?;
        d.set_item("damper_torque", j.damper_torque)?;
        d.set_item("damper_power", j.damper_power)?;
        out.append(d)?;
    }
    for s in sr {
        let d = PyDict::new(py);
        d.set_item("kind", "spring")?;
        d.set_item("name", &s.name)?;
        d.set_item("length", s.length)?;
        d.set_item("extension", s.extension)?;
        d.set_item("rate", s.rate)?;
        d.set_item("tension", s.tension)?;
        d.set_item("dissipated_power", s.dissipated)?;
        out.append(d)?;
    }
    Ok(out)
}

/// Python's `Simulation.skin`.
pub fn skin<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Option<Bound<'py, PyDict>>> {
    let Some(s) = sim.skin() else { return Ok(None) };
    let d = PyDict::new(py);
    d.set_item("particles", s.particles)?;
    d.set_item("links", s.links)?;
    d.set_item("anchors", s.anchors)?;
    d.set_item("mass", s.mass)?;
    d.set_item("stiffness", s.stiffness)?;
    d.set_item("kinetic_energy", s.kinetic)?;
    d.set_item("elastic_energy", s.elastic)?;
    d.set_item("max_stretch", s.max_stretch)?;
    Ok(Some(d))
}

/// Python's `Simulation.sample_probes`.
pub fn probes<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (p, s) in sim.probes.iter().zip(sim.sample_probes()) {
        let d = PyDict::new(py);
        d.set_item("pressure", s.pressure)?;
        d.set_item("density", s.density)?;
        d.set_item("velocity", s.velocity)?;
        out.set_item(&p.name, d)?;
    }
    Ok(out)
}

/// Python's `Simulation.open_boundaries`.
pub fn open_boundaries<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for (name, t) in sim.open_boundary_totals() {
        let d = PyDict::new(py);
        d.set_item("name", name)?;
        d.set_item("created", t.created)?;
        d.set_item("removed", t.removed)?;
        d.set_item("mass_created", t.mass_created)?;
        d.set_item("mass_removed", t.mass_removed)?;
        out.append(d)?;
    }
    Ok(out)
}
