//! Checks shared by the scene assembly: errors that name the TOML key and its line, positive
//! numbers, vectors of the scene's dimension, the memory a fill would take.

use crate::dim::Dim;
use crate::error::SceneError;

/// The scene text and file name, for error locations.
pub(super) struct Ctx<'a> {
    pub(super) text: &'a str,
    pub(super) file: &'a str,
}
impl Ctx<'_> {
    pub(super) fn err(&self, key: &str, message: impl Into<String>) -> SceneError {
        SceneError {
            file: self.file.to_string(),
            line: super::locate(self.text, key),
            key: key.to_string(),
            message: message.into(),
        }
    }
}
pub(super) fn positive(cx: &Ctx, key: &str, v: f64) -> Result<(), SceneError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(cx.err(key, format!("must be a positive number, got {v}")))
    }
}

pub(super) fn vector<D: Dim>(cx: &Ctx, key: &str, v: &[f64]) -> Result<D::Vector, SceneError> {
    if v.len() != D::N {
        return Err(cx.err(key, format!("needs {} components (simulation.dimension = {}), got {}", D::N, D::N, v.len())));
    }
    if v.iter().any(|c| !c.is_finite()) {
        return Err(cx.err(key, "components must be finite numbers"));
    }
    Ok(D::from_slice(v))
}

/// Region of one fill: an inside test and a bounding box.
/// How many particles fit in the available memory at ~400 B each (build transients included);
/// 1e9 when /proc/meminfo is unreadable.
pub(super) fn memory_budget_particles() -> f64 {
    let kb = std::fs::read_to_string("/proc/meminfo").ok().and_then(|s| {
        s.lines().find(|l| l.starts_with("MemAvailable:")).and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
    });
    kb.map(|kb| kb * 1024.0 / 400.0).unwrap_or(1e9)
}

