//! What a scene may name with `simulation.scheme = "dfsph"` (see `docs/scenes.md`): the solver
//! settings of `[simulation.dfsph]`, the keys that do not apply (ignored with a warning), and the
//! combinations refused with an error naming the key.

use super::validate::{positive, Ctx};
use super::{BoundaryModel, Scene, SchemeKind};
use crate::error::SceneError;
use crate::scheme::dfsph::Settings;

/// Refuse `[simulation.dfsph]` under another scheme.
pub(super) fn check_other_scheme(scene: &Scene, cx: &Ctx) -> Result<(), SceneError> {
    if scene.simulation.dfsph.is_some() && scene.simulation.scheme != SchemeKind::Dfsph {
        return Err(cx.err("simulation.dfsph", "applies only with simulation.scheme = \"dfsph\""));
    }
    Ok(())
}

/// The DFSPH settings of a scene, after refusing what the scheme does not support and warning
/// about keys it ignores.
pub(super) fn settings(scene: &Scene, cx: &Ctx, warnings: &mut Vec<String>) -> Result<Settings, SceneError> {
    let s = &scene.simulation;
    let c = s.dfsph.clone().unwrap_or_default();
    positive(cx, "simulation.dfsph.max_density_error", c.max_density_error)?;
    positive(cx, "simulation.dfsph.max_divergence_error", c.max_divergence_error)?;
    positive(cx, "simulation.dfsph.max_dt", c.max_dt)?;
    if c.max_iterations == 0 {
        return Err(cx.err("simulation.dfsph.max_iterations", "must be at least 1"));
    }
    if c.min_iterations > c.max_iterations {
        return Err(cx.err("simulation.dfsph.min_iterations", format!("must not exceed max_iterations ({})", c.max_iterations)));
    }
    for (i, b) in scene.boundary.iter().enumerate() {
        if b.model == BoundaryModel::ForceParticles {
            return Err(cx.err(
                &format!("boundary[{i}].model"),
                "force_particles walls carry no pressure, so the DFSPH pressure solves cannot see them: \
                 use model = \"adami2012\" or \"dynamic_particles\" with simulation.scheme = \"dfsph\"",
            ));
        }
    }
    if !scene.body.is_empty() {
        return Err(cx.err("body", "rigid bodies are not coupled to the DFSPH pressure solves yet: use simulation.scheme = \"wcsph\""));
    }
    if s.shifting.is_some() {
        return Err(cx.err("simulation.shifting", "particle shifting is not supported with simulation.scheme = \"dfsph\""));
    }
    if s.density_diffusion.is_some() {
        warnings.push(
            "simulation.density_diffusion is ignored with simulation.scheme = \"dfsph\": the density is summed, not integrated".into(),
        );
    }
    for (i, f) in scene.fill.iter().enumerate() {
        if f.pressure.is_some() {
            warnings.push(format!("fill[{i}].pressure is ignored with simulation.scheme = \"dfsph\": the fluid starts at rest density"));
        }
    }
    Ok(Settings {
        max_density_error: c.max_density_error,
        max_divergence_error: c.max_divergence_error,
        max_iterations: c.max_iterations,
        min_iterations: c.min_iterations,
        max_dt: c.max_dt,
        divergence_solver: c.divergence_solver,
    })
}
