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

/// How many particles fit in the available memory at ~400 B each (build transients included);
/// 1e9 when /proc/meminfo is unreadable.
pub(super) fn memory_budget_particles() -> f64 {
    let kb = std::fs::read_to_string("/proc/meminfo").ok().and_then(|s| {
        s.lines().find(|l| l.starts_with("MemAvailable:")).and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
    });
    kb.map(|kb| kb * 1024.0 / 400.0).unwrap_or(1e9)
}

/// The `[simulation]` numbers and the presence and values of the `[[fluid]]` and `[[fill]]`
/// tables (`no_fluid`: a scene of bodies alone, which needs a fixed dt and no walls).
pub(super) fn tables(scene: &super::Scene, cx: &Ctx, no_fluid: bool) -> Result<(), SceneError> {
    let s = &scene.simulation;
    positive(cx, "simulation.dx", s.dx)?;
    positive(cx, "simulation.end_time", s.end_time)?;
    if let Some(o) = s.output_interval {
        positive(cx, "simulation.output_interval", o)?;
    }
    if let Some(o) = s.sample_interval {
        positive(cx, "simulation.sample_interval", o)?;
    }
    if let Some(c) = s.checkpoint_interval {
        positive(cx, "simulation.checkpoint_interval", c)?;
    }
    if !(0.8..=3.0).contains(&s.h_over_dx) {
        return Err(cx.err("simulation.h_over_dx", format!("must lie in [0.8, 3.0], got {}", s.h_over_dx)));
    }
    if let Some(cfl) = s.cfl.filter(|c| !(*c > 0.0 && *c <= 1.0)) {
        return Err(cx.err("simulation.cfl", format!("must lie in (0, 1], got {cfl}")));
    }
    if let Some(dt) = s.dt {
        positive(cx, "simulation.dt", dt)?;
    }
    positive(cx, "simulation.max_density_error", s.max_density_error)?;
    if scene.fluid.is_empty() && !no_fluid {
        return Err(cx.err("fluid", "the scene has no [[fluid]]: add one with name and density"));
    }
    for (i, f) in scene.fluid.iter().enumerate() {
        positive(cx, &format!("fluid[{i}].density"), f.density)?;
        if !(f.viscosity >= 0.0 && f.viscosity.is_finite()) {
            return Err(cx.err(&format!("fluid[{i}].viscosity"), format!("must be ≥ 0, got {}", f.viscosity)));
        }
        positive(cx, &format!("fluid[{i}].gamma"), f.gamma)?;
        if scene.fluid[..i].iter().any(|o| o.name == f.name) {
            return Err(cx.err(&format!("fluid[{i}].name"), format!("fluid `{}` is defined twice", f.name)));
        }
    }
    if scene.fill.is_empty() && !no_fluid {
        return Err(cx.err("fill", "the scene has no [[fill]]: no fluid particles (and no [[body]])"));
    }
    if no_fluid {
        if !scene.boundary.is_empty() {
            return Err(cx.err("boundary", "a scene without fluid (no [[fill]]) takes no [[boundary]]: walls are built on the fluid's lattice"));
        }
        if s.dt.is_none() {
            return Err(cx.err("simulation.dt", "a scene without fluid (no [[fill]]) needs a fixed simulation.dt: no sound speed sets the step"));
        }
    }

    Ok(())
}
