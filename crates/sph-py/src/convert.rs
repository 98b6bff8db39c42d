//! Conversions between Python values and the core's inputs and outputs: TOML literals for
//! overrides and the Python scene builder, and JSON-like summaries into Python objects.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString};

/// The TOML literal of a float: shortest round-trip form; `nan`, `inf`, `-inf`.
pub fn toml_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        }
    } else {
        // Debug prints the shortest text that reads back to the same f64, with a `.0` or an
        // exponent, so it is always a TOML float (`0.5`, `1.0`, `1e-6`).
        format!("{v:?}")
    }
}

/// A TOML basic string.
pub fn toml_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if (c as u32) < 0x20 || c as u32 == 0x7f => {
                out.push_str(&format!("\\u{:04X}", c as u32))
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A TOML key: bare when it can be, quoted otherwise.
pub fn toml_key(k: &str) -> String {
    if !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        k.to_string()
    } else {
        toml_string(k)
    }
}

/// The TOML literal of a Python value: bool, int, float, str, a sequence (list, tuple, NumPy
/// array) as an array, a dict as an inline table. `None` has no TOML form.
pub fn toml_value(v: &Bound<'_, PyAny>) -> PyResult<String> {
    if v.is_none() {
        return Err(PyTypeError::new_err(
            "None has no TOML form: leave the key out instead",
        ));
    }
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(if b.is_true() { "true" } else { "false" }.into());
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(v.str()?.to_string());
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(toml_string(s.to_str()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml_float(v.extract::<f64>()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut parts = Vec::with_capacity(d.len());
        for (k, x) in d.iter() {
            let k: String = k
                .extract()
                .map_err(|_| PyTypeError::new_err("TOML table keys must be strings"))?;
            parts.push(format!("{} = {}", toml_key(&k), toml_value(&x)?));
        }
        return Ok(if parts.is_empty() {
            "{}".into()
        } else {
            format!("{{ {} }}", parts.join(", "))
        });
    }
    // NumPy scalars and arrays: `tolist()` gives plain Python values.
    if v.hasattr("tolist")? && v.hasattr("dtype")? {
        return toml_value(&v.call_method0("tolist")?);
    }
    if v.hasattr("__index__")? {
        return Ok(v.call_method0("__index__")?.str()?.to_string());
    }
    if let Ok(f) = v.extract::<f64>() {
        return Ok(toml_float(f));
    }
    if let Ok(it) = v.try_iter() {
        let mut parts = Vec::new();
        for x in it {
            parts.push(toml_value(&x?)?);
        }
        return Ok(format!("[{}]", parts.join(", ")));
    }
    Err(PyTypeError::new_err(format!(
        "a value of type {} has no TOML form",
        v.get_type().name()?
    )))
}

/// Overrides as the core takes them (`KEY=VALUE` strings): from a dict `{"simulation.end_time":
/// 0.5}` (values as Python values) or a sequence of `"KEY=VALUE"` strings (values as TOML text,
/// as on the CLI's `--set`).
pub fn overrides(v: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let Some(v) = v else { return Ok(Vec::new()) };
    if v.is_none() {
        return Ok(Vec::new());
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut out = Vec::with_capacity(d.len());
        for (k, x) in d.iter() {
            let k: String = k.extract().map_err(|_| {
                PyTypeError::new_err("override keys must be strings such as 'simulation.end_time'")
            })?;
            out.push(format!("{k}={}", toml_value(&x)?));
        }
        return Ok(out);
    }
    if v.is_instance_of::<PyString>() {
        return Err(PyTypeError::new_err("overrides must be a dict {'simulation.end_time': 0.5} or a list of 'KEY=VALUE' strings"));
    }
    let mut out = Vec::new();
    for x in v.try_iter().map_err(|_| {
        PyTypeError::new_err("overrides must be a dict or a list of 'KEY=VALUE' strings")
    })? {
        let s: String = x?.extract().map_err(|_| {
            PyTypeError::new_err("each override in a list must be a 'KEY=VALUE' string")
        })?;
        if !s.contains('=') {
            return Err(PyValueError::new_err(format!(
                "override `{s}` must look like KEY=VALUE, e.g. simulation.end_time=0.5"
            )));
        }
        out.push(s);
    }
    Ok(out)
}

/// A serde value as a Python object. With `flatten_xyz`, 3-element number arrays become
/// `name_x`, `name_y`, `name_z` entries (as in `diagnostics.csv`), and `null` numbers (non-finite
/// floats, which JSON cannot hold) become `nan`.
pub fn json_to_py<'py>(
    py: Python<'py>,
    v: &serde_json::Value,
    flatten_xyz: bool,
) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value as J;
    Ok(match v {
        J::Null if flatten_xyz => PyFloat::new(py, f64::NAN).into_any(),
        J::Null => py.None().into_bound(py),
        J::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        J::Number(n) => {
            if let Some(i) = n.as_u64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else {
                PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN)).into_any()
            }
        }
        J::String(s) => PyString::new(py, s).into_any(),
        J::Array(a) => {
            let items = a
                .iter()
                .map(|x| json_to_py(py, x, flatten_xyz))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        J::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                match x {
                    J::Array(a)
                        if flatten_xyz
                            && a.len() == 3
                            && a.iter().all(|e| e.is_number() || e.is_null()) =>
                    {
                        for (axis, e) in ["x", "y", "z"].iter().zip(a) {
                            d.set_item(format!("{k}_{axis}"), json_to_py(py, e, true)?)?;
                        }
                    }
                    _ => d.set_item(k, json_to_py(py, x, flatten_xyz)?)?,
                }
            }
            d.into_any()
        }
    })
}

/// `toml_value` for Python: the TOML literal of a value (used by the scene builder).
#[pyfunction]
#[pyo3(name = "_toml_value")]
pub fn py_toml_value(value: &Bound<'_, PyAny>) -> PyResult<String> {
    toml_value(value)
}

/// `toml_key` for Python: a TOML key, bare or quoted.
#[pyfunction]
#[pyo3(name = "_toml_key")]
pub fn py_toml_key(key: &str) -> String {
    toml_key(key)
}

/// A rayon pool of `threads` workers for one call (`None`: use the global pool). Zero threads is
/// a ValueError.
pub fn thread_pool(threads: Option<usize>) -> PyResult<Option<rayon::ThreadPool>> {
    match threads {
        None => Ok(None),
        Some(0) => Err(pyo3::exceptions::PyValueError::new_err("threads must be at least 1")),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(Some)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("cannot start {n} threads: {e}"))),
    }
}

/// Run `f` on `pool` when there is one (its parallel loops use the pool's workers), else here.
pub fn install<R: Send>(pool: Option<&rayon::ThreadPool>, f: impl FnOnce() -> R + Send) -> R {
    match pool {
        Some(p) => p.install(f),
        None => f(),
    }
}

/// Run a stepping loop `f` inside a pool: `pool`, else the global one. Every parallel loop of a
/// step is then entered from a worker, not handed from this (Python's) thread to a worker and
/// waited for, once per loop: that hand-off made the Python path 11% slower than the CLI on one
/// thread (measured, examples/throughput_vs_cli.py), which runs its loop inside the pool too.
/// Not for work that waits on other threads submitting to the pool (study jobs): use [`install`].
pub fn run_in_pool<R: Send>(pool: Option<&rayon::ThreadPool>, f: impl FnOnce() -> R + Send) -> R {
    match pool {
        Some(p) => p.install(f),
        // From outside the pool, `join` runs both halves on the pool's workers.
        None => rayon::join(f, || ()).0,
    }
}
