//! The progress bar of `Simulation.run` (tqdm), updated between stepping chunks.

use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A tqdm progress bar over simulated time (tqdm.auto: a widget in notebooks, text in terminals).
pub struct Bar<'py> {
    bar: Bound<'py, PyAny>,
    shown: f64,
}

impl<'py> Bar<'py> {
    pub fn new(py: Python<'py>, from: f64, to: f64) -> PyResult<Self> {
        let kw = PyDict::new(py);
        kw.set_item("total", (to - from).max(0.0))?;
        kw.set_item("unit", "s")?;
        kw.set_item("desc", "sph")?;
        kw.set_item("disable", false)?;
        kw.set_item("dynamic_ncols", true)?;
        kw.set_item("bar_format", "{desc}: {percentage:3.0f}%|{bar}| t = {n:.4g}/{total:.4g} s [{elapsed}<{remaining}{postfix}]")?;
        // tqdm.auto picks the notebook widget inside Jupyter; without ipywidgets that fails, so
        // fall back to the plain text bar. Only an ordinary error falls back: a Ctrl-C that lands
        // while tqdm is imported (a KeyboardInterrupt) propagates, or it would be lost.
        let bar = match py
            .import("tqdm.auto")
            .and_then(|m| m.getattr("tqdm")?.call((), Some(&kw)))
        {
            Ok(b) => b,
            Err(e) if e.is_instance_of::<pyo3::exceptions::PyException>(py) => {
                py.import("tqdm")?.getattr("tqdm")?.call((), Some(&kw))?
            }
            Err(e) => return Err(e),
        };
        Ok(Self { bar, shown: from })
    }

    pub fn update(&mut self, p: &sph_core::Progress, rate: f64) -> PyResult<()> {
        let kw = PyDict::new(self.bar.py());
        kw.set_item("refresh", false)?;
        self.bar.call_method(
            "set_postfix_str",
            (format!(
                "step {}, dt {:.2e} s, {:.2} M particle-steps/s",
                p.steps,
                p.dt,
                rate / 1e6
            ),),
            Some(&kw),
        )?;
        let dt = p.time - self.shown;
        if dt > 0.0 {
            self.bar.call_method1("update", (dt,))?;
            self.shown = p.time;
        }
        Ok(())
    }

    pub fn close(&self) {
        let _ = self.bar.call_method0("close");
    }
}
