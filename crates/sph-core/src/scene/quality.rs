//! `simulation.quality = "draft" | "standard" | "fine"`: presets chosen from the measured studies in
//! `validation/studies/` (see docs/choosing-settings.md). A preset fills in the keys the scene
//! leaves out (dx as a fraction of the scene's length, kernel; the CFL factor is the scheme's
//! default in every preset); a key the scene or a
//! `--set` writes always wins. h/dx is left to the scene: the physics sets it (Poiseuille needs 2
//! for the viscous sum, Taylor-Green 1.5 with shifting), not the budget. The keys are written into the scene text before it is parsed, so
//! the scene as run (`run.json`, `scene_text`) shows the values used.

use serde::{Deserialize, Serialize};

/// A quality preset.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quality {
    /// Quick look: L/20.
    Draft,
    /// The validated resolution of the cases: L/40.
    Standard,
    /// L/60.
    Fine,
}

/// What a preset sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Preset {
    /// Particles across the scene length L: dx = L / across.
    pub across: f64,
    /// Kernel name.
    pub kernel: &'static str,
}

impl Quality {
    /// The preset table.
    pub fn preset(self) -> Preset {
        match self {
            // No CFL factor: the scheme's default (0.4 for wcsph) is the cheapest that keeps every
            // validation case's error (validation/studies/*_cfl); the presets used 0.4, 0.3, 0.2
            // until those studies showed 0.2 and 0.3 buy nothing.
            // No kernel wins everywhere; Wendland C2 is the cheapest, the best on Taylor-Green, and the
            // default the cases were validated with (docs/choosing-settings.md has the per-case choice).
            Quality::Draft => Preset { across: 20.0, kernel: "wendland_c2" },
            Quality::Standard => Preset { across: 40.0, kernel: "wendland_c2" },
            Quality::Fine => Preset { across: 60.0, kernel: "wendland_c2" },
        }
    }

    fn from_name(s: &str) -> Option<Self> {
        match s {
            "draft" => Some(Quality::Draft),
            "standard" => Some(Quality::Standard),
            "fine" => Some(Quality::Fine),
            _ => None,
        }
    }
}

/// The scene length L for a preset's dx: the smallest extent of the fill regions (boxes, discs,
/// balls, polygon bounding boxes) along the non-periodic axes (all axes when every axis is periodic).
fn scene_length(doc: &toml_edit::DocumentMut) -> Option<f64> {
    use toml_edit::Item;
    let num = |v: &toml_edit::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    let vec = |v: Option<&Item>| -> Option<Vec<f64>> { v?.as_array().map(|a| a.iter().filter_map(num).collect()) };
    let sim = doc.get("simulation")?;
    let periodic: Vec<bool> = sim.get("periodic").and_then(|p| p.as_array()).map(|a| a.iter().map(|v| v.as_bool().unwrap_or(false)).collect()).unwrap_or_default();
    let fills = doc.get("fill")?.as_array_of_tables()?;
    let mut extents: Vec<Vec<f64>> = Vec::new();
    for f in fills.iter() {
        if let Some(b) = f.get("box").and_then(|b| b.as_table_like()) {
            let (lo, hi) = (vec(b.get("min"))?, vec(b.get("max"))?);
            extents.push(lo.iter().zip(&hi).map(|(a, b)| (b - a).abs()).collect());
        } else if let Some(c) = f.get("circle").or_else(|| f.get("sphere")).and_then(|c| c.as_table_like()) {
            let r = c.get("radius").and_then(|r| r.as_value()).and_then(num)?;
            extents.push(vec![2.0 * r; 3]);
        } else if let Some(p) = f.get("polygon").and_then(|p| p.as_array()) {
            let pts: Vec<Vec<f64>> = p.iter().filter_map(|v| v.as_array().map(|a| a.iter().filter_map(num).collect())).collect();
            let ext = (0..2).map(|k| pts.iter().map(|q| q[k]).fold(f64::MIN, f64::max) - pts.iter().map(|q| q[k]).fold(f64::MAX, f64::min)).collect();
            extents.push(ext);
        }
    }
    let all_periodic = !periodic.is_empty() && periodic.iter().all(|&p| p);
    extents
        .iter()
        .flat_map(|e| e.iter().enumerate().filter(|(k, _)| all_periodic || !periodic.get(*k).copied().unwrap_or(false)).map(|(_, v)| *v))
        .filter(|v| *v > 0.0)
        .reduce(f64::min)
}

/// Write the preset's keys that `[simulation]` lacks into the scene text. An unknown quality name
/// is left for the parser to report (naming `simulation.quality`).
pub fn apply(text: &str) -> String {
    let Ok(mut doc) = text.parse::<toml_edit::DocumentMut>() else { return text.to_string() };
    let Some(q) = doc.get("simulation").and_then(|s| s.get("quality")).and_then(|q| q.as_str()).and_then(Quality::from_name) else {
        return text.to_string();
    };
    let p = q.preset();
    let length = scene_length(&doc);
    let Some(sim) = doc.get_mut("simulation").and_then(|s| s.as_table_like_mut()) else { return text.to_string() };
    let mut set = |k: &str, v: toml_edit::Value| {
        if sim.get(k).is_none() {
            sim.insert(k, toml_edit::Item::Value(v));
        }
    };
    if let Some(l) = length {
        set("dx", (l / p.across).into());
    }
    set("kernel", p.kernel.into());
    doc.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = r#"
[simulation]
dimension = 2
quality = "draft"
end_time = 1.0

[[fluid]]
name = "water"
density = 1000.0

[[fill]]
box = { min = [0.0, 0.0], max = [0.5, 1.0] }
"#;

    #[test]
    fn a_preset_fills_in_and_an_explicit_key_wins() {
        let (s, _) = crate::scene::load_str(SCENE, "t.toml", &[]).unwrap();
        let p = Quality::Draft.preset();
        assert_eq!(s.simulation.quality, Some(Quality::Draft));
        assert!((s.simulation.dx - 0.5 / p.across).abs() < 1e-15, "dx = L/across with L the smallest fill side");
        assert_eq!(s.simulation.cfl, None, "the preset leaves the CFL factor to the scheme");
        assert_eq!(s.simulation.kernel.name(), p.kernel);
        let written = SCENE.replace("end_time = 1.0", "end_time = 1.0\ndx = 0.01\nkernel = \"gaussian\"");
        let (s, _) = crate::scene::load_str(&written, "t.toml", &["simulation.cfl=0.05".into()]).unwrap();
        assert_eq!((s.simulation.dx, s.simulation.cfl, s.simulation.kernel.name()), (0.01, Some(0.05), "gaussian"), "written keys and --set win");
        let (d, _) = crate::scene::load_str(&written, "t.toml", &[]).unwrap();
        assert_eq!(d.simulation.kernel.name(), "gaussian", "written keys win without --set");
        let (s, _) = crate::scene::load_str(SCENE, "t.toml", &["simulation.quality=fine".into()]).unwrap();
        assert!((s.simulation.dx - 0.5 / Quality::Fine.preset().across).abs() < 1e-15, "--set quality applies");
        let e = crate::scene::load_str(&SCENE.replace("draft", "best"), "t.toml", &[]).unwrap_err();
        assert_eq!(e.key, "simulation.quality", "{e}");
    }

    #[test]
    fn scene_length_skips_periodic_axes() {
        let t = SCENE.replace("end_time = 1.0", "end_time = 1.0\nperiodic = [true, false]");
        let (s, _) = crate::scene::load_str(&t, "t.toml", &[]).unwrap();
        assert!((s.simulation.dx - 1.0 / Quality::Draft.preset().across).abs() < 1e-15);
    }
}
