//! What a scene may name with `simulation.scheme = "dfsph"` (see `docs/scenes.md`): the solver
//! settings of `[simulation.dfsph]`, the keys that do not apply (ignored with a warning), and the
//! combinations refused with an error naming the key.

use super::validate::{positive, Ctx};
use serde::{Deserialize, Serialize};
use super::{BoundaryModel, Coupling, Scene, SchemeKind};
use crate::error::SceneError;
use crate::scheme::dfsph::Settings;

fn d_df_density() -> f64 {
    1e-4
}
fn d_df_divergence() -> f64 {
    1e-3
}
fn d_df_max_iter() -> usize {
    100
}
fn d_df_min_iter() -> usize {
    2
}
fn d_df_max_dt() -> f64 {
    5e-3
}
fn d_df_cfl() -> f64 {
    0.2
}
fn d_true() -> bool {
    true
}

/// `[simulation.dfsph]`: tolerances of the two pressure solvers of DFSPH (Bender & Koschier 2017);
/// the defaults are SPlisHSPlasH's (0.01% density, 0.1% divergence per step, 2..100 iterations).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DfsphCfg {
    /// Constant-density solve: stop when the mean compression (ρ*/ρ₀ − 1)⁺ ≤ this (default 1e-4).
    #[serde(default = "d_df_density")]
    pub max_density_error: f64,
    /// Divergence solve: stop when the mean (Dρ/Dt)⁺ dt/ρ₀ ≤ this (default 1e-3).
    #[serde(default = "d_df_divergence")]
    pub max_divergence_error: f64,
    /// Iteration cap of each solve (default 100).
    #[serde(default = "d_df_max_iter")]
    pub max_iterations: usize,
    /// Fewest iterations of the constant-density solve (default 2).
    #[serde(default = "d_df_min_iter")]
    pub min_iterations: usize,
    /// Largest time step [s] (default 5e-3, SPlisHSPlasH's).
    #[serde(default = "d_df_max_dt")]
    pub max_dt: f64,
    /// Particle-speed CFL factor: dt ≤ cfl·dx/|v|max (default 0.2, SPlisHSPlasH's step). Its own
    /// key, apart from `simulation.cfl` (wcsph's acoustic factor): the two are different numbers,
    /// and a wcsph scene switched to dfsph would otherwise run at its acoustic factor (a dam break
    /// at 0.6 fails within 6 steps).
    #[serde(default = "d_df_cfl")]
    pub cfl: f64,
    /// Run the divergence-free solve (default true).
    #[serde(default = "d_true")]
    pub divergence_solver: bool,
    /// Let the stiffness go negative and use the whole (signed) sources: for confined flows with no
    /// free surface (default false: κ ≥ 0 and compression only, for free surfaces).
    #[serde(default)]
    pub negative_pressure: bool,
}

impl Default for DfsphCfg {
    fn default() -> Self {
        DfsphCfg {
            max_density_error: d_df_density(),
            max_divergence_error: d_df_divergence(),
            max_iterations: d_df_max_iter(),
            min_iterations: d_df_min_iter(),
            max_dt: d_df_max_dt(),
            cfl: d_df_cfl(),
            divergence_solver: true,
            negative_pressure: false,
        }
    }
}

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
    if !(c.cfl > 0.0 && c.cfl <= 1.0) {
        return Err(cx.err("simulation.dfsph.cfl", format!("must lie in (0, 1], got {}", c.cfl)));
    }
    if let Some(cfl) = s.cfl {
        warnings.push(format!(
            "simulation.cfl = {cfl} (the acoustic factor of wcsph) is ignored with simulation.scheme = \"dfsph\": \
             its particle-speed factor is simulation.dfsph.cfl = {}",
            c.cfl
        ));
    }
    if c.max_iterations == 0 {
        return Err(cx.err("simulation.dfsph.max_iterations", "must be at least 1"));
    }
    if c.min_iterations > c.max_iterations {
        return Err(cx.err("simulation.dfsph.min_iterations", format!("must not exceed max_iterations ({})", c.max_iterations)));
    }
    for (i, b) in scene.boundary.iter().enumerate() {
        if b.model() == BoundaryModel::ForceParticles {
            return Err(cx.err(
                &format!("boundary[{i}].model"),
                "force_particles walls carry no pressure, so the DFSPH pressure solves cannot see them: \
                 use model = \"adami2012\" or \"dynamic_particles\" with simulation.scheme = \"dfsph\"",
            ));
        }
    }
    if c.negative_pressure && !scene.boundary.is_empty() {
        // Measured on cases/poiseuille_2d.toml (dynamic_particles walls): the divergence error grew
        // ×4 a step from round-off and the run blew up within ~30 steps; clamped it matches the series.
        return Err(cx.err(
            "simulation.dfsph.negative_pressure",
            "is for wall-less (fully periodic) flows: with [[boundary]] walls the signed solves are unstable; leave it false (a channel flow runs clamped)",
        ));
    }
    for (i, b) in scene.body.iter().enumerate() {
        if b.coupling == Coupling::BoundaryForce {
            return Err(cx.err(
                &format!("body[{i}].coupling"),
                "boundary force particles carry no pressure and no volume, so the DFSPH pressure solves cannot see the body: \
                 use coupling = \"pressure\" (the default) with simulation.scheme = \"dfsph\"",
            ));
        }
    }
    // The joint solver's midpoint velocity rule is written for wcsph's drift-kick-drift step;
    // with dfsph's symplectic Euler it is not validated.
    if !scene.joint.is_empty() {
        return Err(cx.err("joint", "joints are not validated with simulation.scheme = \"dfsph\" (its bodies step with symplectic Euler): use simulation.scheme = \"wcsph\""));
    }
    if !scene.spring.is_empty() {
        return Err(cx.err("spring", "springs are not validated with simulation.scheme = \"dfsph\" (its bodies step with symplectic Euler): use simulation.scheme = \"wcsph\""));
    }
    if !scene.skin.is_empty() {
        return Err(cx.err("skin", "a skin is stepped by the wcsph scheme's drift–kick–drift only (the dfsph solves do not see its particles): use simulation.scheme = \"wcsph\""));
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
        cfl: c.cfl,
        divergence_solver: c.divergence_solver,
        negative_pressure: c.negative_pressure,
        wall_forces: scene.gauge.iter().any(|g| matches!(g, super::GaugeCfg::Force { .. })),
    })
}
