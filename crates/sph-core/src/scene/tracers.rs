//! `[[tracer]]` tables and the fills' initial tracer values (`tracers = { salinity = 0.035 }` in a
//! `[[fill]]`), validated, and the per-particle arrays they give ([`crate::tracer`]).

use super::validate::Ctx;
use super::Scene;
use crate::dim::Dim;
use crate::error::SceneError;
use crate::particles::Particles;
use crate::tracer::{density_factor, sets_density, Tracer};
use serde::{Deserialize, Serialize};

/// `[[tracer]]`: a scalar carried by the fluid particles.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TracerCfg {
    /// Name: letters, digits and `_`, starting with a letter; not a built-in output field.
    pub name: String,
    /// Diffusivity D [m²/s] (default 0: advected only).
    #[serde(default)]
    pub diffusivity: f64,
    /// β [1/unit of the tracer] in ρ₀ = ρ₀,fluid (1 + β C) (default 0: no effect on density).
    #[serde(default)]
    pub density_coefficient: f64,
}

/// The value of each tracer from a `tracers = { name = value }` table of the table `key` (a fill,
/// an inlet); 0 for the tracers it does not name. An unknown name or a value that is not finite is
/// an error naming `key.tracers.<name>`.
pub(super) fn values(tracers: &[Tracer], cx: &Ctx, key: &str, table: Option<&std::collections::BTreeMap<String, f64>>) -> Result<Vec<f64>, SceneError> {
    let mut vals = vec![0.0; tracers.len()];
    for (name, &v) in table.into_iter().flatten() {
        let tkey = format!("{key}.tracers.{name}");
        let Some(k) = tracers.iter().position(|t| &t.name == name) else {
            let known: Vec<&str> = tracers.iter().map(|t| t.name.as_str()).collect();
            return Err(cx.err(&tkey, format!("no [[tracer]] is named `{name}` (tracers: {})", if known.is_empty() { "none".into() } else { known.join(", ") })));
        };
        if !v.is_finite() {
            return Err(cx.err(&tkey, format!("must be a finite number, got {v}")));
        }
        vals[k] = v;
    }
    Ok(vals)
}

/// Output fields a tracer may not be named after.
const RESERVED: [&str; 8] = ["position", "velocity", "density", "pressure", "mass", "id", "kind", "material"];

/// The validated tracers with each fill's initial values.
pub(super) struct Setup {
    /// The tracers.
    pub tracers: Vec<Tracer>,
    /// Initial values per fill, one per tracer.
    pub fill_values: Vec<Vec<f64>>,
}

impl Setup {
    /// Validate `scene.tracer` and the fills' `tracers` tables.
    pub fn new(scene: &Scene, cx: &Ctx) -> Result<Self, SceneError> {
        let mut tracers = Vec::new();
        for (i, t) in scene.tracer.iter().enumerate() {
            let key = format!("tracer[{i}]");
            let ok = t.name.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) && t.name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !ok {
                return Err(cx.err(&format!("{key}.name"), format!("`{}` must be letters, digits and _, starting with a letter", t.name)));
            }
            if RESERVED.contains(&t.name.as_str()) || t.name.starts_with("body_") {
                return Err(cx.err(&format!("{key}.name"), format!("`{}` is a built-in output field: choose another name", t.name)));
            }
            if scene.tracer[..i].iter().any(|o| o.name == t.name) {
                return Err(cx.err(&format!("{key}.name"), format!("tracer `{}` is defined twice", t.name)));
            }
            if !(t.diffusivity >= 0.0 && t.diffusivity.is_finite()) {
                return Err(cx.err(&format!("{key}.diffusivity"), format!("must be ≥ 0 [m²/s], got {}", t.diffusivity)));
            }
            if !t.density_coefficient.is_finite() {
                return Err(cx.err(&format!("{key}.density_coefficient"), format!("must be a finite number, got {}", t.density_coefficient)));
            }
            if t.density_coefficient != 0.0 && scene.simulation.scheme != super::SchemeKind::Wcsph {
                return Err(cx.err(&format!("{key}.density_coefficient"), "a tracer that sets the rest density needs simulation.scheme = \"wcsph\""));
            }
            tracers.push(Tracer { name: t.name.clone(), diffusivity: t.diffusivity, density_coefficient: t.density_coefficient });
        }
        let mut fill_values = Vec::new();
        for (i, f) in scene.fill.iter().enumerate() {
            let vals = values(&tracers, cx, &format!("fill[{i}]"), f.tracers.as_ref())?;
            let factor = density_factor(&tracers, |k| vals[k]);
            if factor <= 0.0 {
                return Err(cx.err(&format!("fill[{i}].tracers"), format!("give a rest density factor 1 + Σ β C = {factor} ≤ 0")));
            }
            fill_values.push(vals);
        }
        Ok(Setup { tracers, fill_values })
    }

    /// True when a tracer changes the rest density.
    pub fn sets_density(&self) -> bool {
        sets_density(&self.tracers)
    }

    /// Rest-density factor 1 + Σ β C of fill `fill`'s particles.
    pub fn factor(&self, fill: usize) -> f64 {
        density_factor(&self.tracers, |k| self.fill_values[fill][k])
    }

    /// Give every particle its tracer values (the fill's for fluid particle k, whose fill is
    /// `fills[k]`, 0 for the rest) and, when a tracer sets the density, its rest density: the
    /// fluid's times the fill's factor for fluid particles (`rho0_fluid[k]` is particle k's
    /// fluid ρ₀), the particle's build density for the others.
    pub fn install<D: Dim>(&self, ps: &mut Particles<D>, fills: &[usize], rho0_fluid: &[f64]) {
        let n = ps.len();
        ps.tracers = (0..self.tracers.len()).map(|k| (0..n).map(|i| if i < fills.len() { self.fill_values[fills[i]][k] } else { 0.0 }).collect()).collect();
        if sets_density(&self.tracers) {
            ps.rho0 = (0..n).map(|i| if i < fills.len() { rho0_fluid[i] * self.factor(fills[i]) } else { ps.rho[i] }).collect();
        }
    }
}
