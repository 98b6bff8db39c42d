//! `[[gauge]]` tables → [`Gauge`]s; a force gauge marks its wall's particle set as measured.

use super::validate::{vector, Ctx};
use super::Scene;
use crate::dim::Dim;
use crate::error::SceneError;
use crate::gauge::{Gauge, GaugeKind};
use crate::particles::ParticleSet;

/// The scene's gauges, validated.
pub(super) fn build<D: Dim>(scene: &Scene, cx: &Ctx, sets: &mut [ParticleSet]) -> Result<Vec<Gauge>, SceneError> {
    let mut gauges = Vec::new();
    for (i, g) in scene.gauge.iter().enumerate() {
        let key = format!("gauge[{i}]");
        let (name, kind) = match g {
            super::GaugeCfg::Force { name, boundary, region } => {
                let set = sets.iter().position(|st| st.name == format!("boundary[{boundary}]")).ok_or_else(|| {
                    cx.err(&format!("{key}.boundary"), format!("there is no boundary[{boundary}] (the scene has {} [[boundary]] tables)", scene.boundary.len()))
                })?;
                sets[set].measured = true;
                let region = match region {
                    Some(b) => Some((D::to_vec(vector::<D>(cx, &format!("{key}.region.min"), &b.min)?), D::to_vec(vector::<D>(cx, &format!("{key}.region.max"), &b.max)?))),
                    None => None,
                };
                (name, GaugeKind::Force { set, region })
            }
            super::GaugeCfg::Elevation { name, position } => {
                if position.len() != D::N - 1 || position.iter().any(|c| !c.is_finite()) {
                    return Err(cx.err(&format!("{key}.position"), format!("needs {} finite horizontal component(s) (x{})", D::N - 1, if D::N == 3 { ", y" } else { "" })));
                }
                (name, GaugeKind::Elevation { at: position.clone() })
            }
        };
        gauges.push(Gauge { name: name.clone().unwrap_or_else(|| format!("gauge{i}")), kind });
    }
    Ok(gauges)
}
