//! `[[surface_tension]]`: surface tension between two fluids, by the continuum surface force of
//! [`crate::scheme::surface_tension`]. `docs/scenes.md` (surface tension) is the user's copy.

use super::validate::Ctx;
use super::{Scene, SchemeKind};
use crate::error::SceneError;
use crate::physics::SurfaceTension;
use serde::{Deserialize, Serialize};

/// `[[surface_tension]]`: one pair of fluids and its coefficient.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SurfaceTensionCfg {
    /// The two `[[fluid]]` names the interface lies between (different, both used by fills).
    pub fluids: Vec<String>,
    /// σ [N/m] (≥ 0; 0 builds no term).
    pub coefficient: f64,
}

/// The surface-tension pairs of the scene; `used[f]` says whether fluid `f` has particles.
/// Refused, naming the key: a fluid name that no `[[fluid]]` has, the same fluid twice, a pair
/// given twice, σ < 0 or not finite, a fluid no fill uses, and the divergence-free scheme.
pub(super) fn assemble(scene: &Scene, cx: &Ctx, used: &[bool]) -> Result<Vec<SurfaceTension>, SceneError> {
    let mut out: Vec<SurfaceTension> = Vec::new();
    let mut seen: Vec<[usize; 2]> = Vec::new();
    for (i, st) in scene.surface_tension.iter().enumerate() {
        let key = |k: &str| format!("surface_tension[{i}].{k}");
        if st.fluids.len() != 2 {
            return Err(cx.err(&key("fluids"), format!("name exactly two fluids, got {}", st.fluids.len())));
        }
        let mut idx = [0usize; 2];
        for (a, name) in st.fluids.iter().enumerate() {
            idx[a] = scene.fluid.iter().position(|f| &f.name == name).ok_or_else(|| {
                let names: Vec<&str> = scene.fluid.iter().map(|f| f.name.as_str()).collect();
                cx.err(&key("fluids"), format!("no [[fluid]] is named \"{name}\" (fluids: {})", names.join(", ")))
            })?;
            if !used[idx[a]] {
                return Err(cx.err(&key("fluids"), format!("no fill uses fluid \"{name}\": surface tension needs both fluids of the pair")));
            }
        }
        if idx[0] == idx[1] {
            return Err(cx.err(&key("fluids"), format!("the same fluid \"{}\" twice: surface tension acts between two fluids", st.fluids[0])));
        }
        if !(st.coefficient >= 0.0 && st.coefficient.is_finite()) {
            return Err(cx.err(&key("coefficient"), format!("σ must be ≥ 0 N/m, got {}", st.coefficient)));
        }
        if scene.simulation.scheme == SchemeKind::Dfsph {
            return Err(cx.err("simulation.scheme", "surface tension is modelled by the weakly compressible scheme only: use scheme = \"wcsph\" (the default)"));
        }
        if seen.iter().any(|p| *p == idx || *p == [idx[1], idx[0]]) {
            return Err(cx.err(&key("fluids"), format!("the pair \"{}\" | \"{}\" is given twice", st.fluids[0], st.fluids[1])));
        }
        seen.push(idx);
        if st.coefficient > 0.0 {
            out.push(SurfaceTension { fluids: (idx[0], idx[1]), sigma: st.coefficient });
        }
    }
    Ok(out)
}
