//! Helpers shared by the end-to-end tests: load a case from `cases/` with overrides, run it to given
//! times, read reference data from `../shared/reference` (or `validation/reference` as fallback).
#![allow(dead_code)]

pub mod guarded;
pub mod swimmer;

use sph_core::{Frame, Simulation};
use std::path::PathBuf;

/// Repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Build `cases/<name>.toml` with `--set`-style overrides.
pub fn case(name: &str, overrides: &[&str]) -> Simulation {
    let path = root().join("cases").join(format!("{name}.toml"));
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Simulation::from_toml_file(&path, &o).unwrap_or_else(|e| panic!("{e}"))
}

/// Build a scene from TOML text.
pub fn scene(text: &str, overrides: &[&str]) -> Simulation {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Simulation::from_toml_str(text, "<test>", &o).unwrap_or_else(|e| panic!("{e}"))
}

/// The error text of a scene that must be refused (`file` names it in the message).
pub fn scene_error(text: &str, file: &str) -> String {
    match Simulation::from_toml_str(text, file, &[]) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// Advance to time `t` exactly (landing on it), panicking on instability.
pub fn advance(sim: &mut Simulation, t: f64) {
    while sim.time() < t * (1.0 - 1e-12) {
        sim.step_toward(t).unwrap_or_else(|e| panic!("{e}"));
    }
}

/// Run to each time in `times` and return the frames there.
pub fn frames_at(sim: &mut Simulation, times: &[f64]) -> Vec<Frame> {
    times
        .iter()
        .map(|&t| {
            advance(sim, t);
            sim.frame()
        })
        .collect()
}

/// Rows of a reference CSV (comment lines start with '#', first non-comment line is the header).
pub fn reference_csv(name: &str) -> Vec<Vec<String>> {
    let candidates = [root().join("../shared/reference").join(name), root().join("validation/reference").join(name)];
    let path = candidates.iter().find(|p| p.exists()).unwrap_or_else(|| panic!("reference {name} not found"));
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
        .collect()
}

/// Fluid particle positions of a frame as (x, y[, z]) rows.
pub fn fluid_positions(f: &Frame) -> Vec<&[f64]> {
    let d = f.dimension;
    (0..f.len()).filter(|&i| f.kind[i] == 0).map(|i| &f.position[i * d..(i + 1) * d]).collect()
}

/// Linear interpolation in a sorted table.
pub fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if x <= xs[0] {
        return ys[0];
    }
    for k in 1..xs.len() {
        if x <= xs[k] {
            let t = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
            return ys[k - 1] + t * (ys[k] - ys[k - 1]);
        }
    }
    *ys.last().unwrap()
}

/// A still tank's state in a frame: the pressure fitted linearly in height over the fluid particles
/// inside `x_range` × `y_range` (height = last coordinate), as (p at height 0, dp/dy), and the 99th
/// percentile and maximum of the fluid speed.
pub fn hydrostatic_fit(f: &Frame, x_range: (f64, f64), y_range: (f64, f64)) -> (f64, f64, f64, f64) {
    let d = f.dimension;
    let (mut ys, mut ps, mut speeds) = (Vec::new(), Vec::new(), Vec::new());
    for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
        let (x, y) = (f.position[i * d], f.position[i * d + d - 1]);
        speeds.push((0..d).map(|a| f.velocity[i * d + a].powi(2)).sum::<f64>().sqrt());
        if x > x_range.0 && x < x_range.1 && y > y_range.0 && y < y_range.1 {
            ys.push(y);
            ps.push(f.pressure[i]);
        }
    }
    let n = ys.len() as f64;
    let (my, mp) = (ys.iter().sum::<f64>() / n, ps.iter().sum::<f64>() / n);
    let slope = sph_core::study::convergence::slope(&ys, &ps);
    speeds.sort_by(f64::total_cmp);
    (mp - slope * my, slope, speeds[(0.99 * speeds.len() as f64) as usize], *speeds.last().unwrap())
}

/// (rms, max) fluid speed of a frame.
pub fn speeds(f: &Frame) -> (f64, f64) {
    let d = f.dimension;
    let v: Vec<f64> = (0..f.len()).filter(|&i| f.kind[i] == 0).map(|i| (0..d).map(|a| f.velocity[i * d + a].powi(2)).sum::<f64>().sqrt()).collect();
    let rms = (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    (rms, v.iter().cloned().fold(0.0, f64::max))
}

/// Centroid y_c and rise velocity v_c of fluid 1 (a bubble's gas), volume-weighted over its
/// particles.
pub fn bubble(f: &Frame) -> (f64, f64) {
    let d = f.dimension;
    let (mut v, mut y, mut w) = (0.0, 0.0, 0.0);
    for i in (0..f.len()).filter(|&i| f.kind[i] == 0 && f.material[i] == 1) {
        let vol = f.mass[i] / f.density[i];
        y += f.position[i * d + 1] * vol;
        v += f.velocity[i * d + 1] * vol;
        w += vol;
    }
    (y / w, v / w)
}

/// Start-up Poiseuille flow of `cases/poiseuille_2d.toml`: channel width, viscosity, body force.
pub const POISEUILLE: (f64, f64, f64) = (1e-3, 1e-6, 2e-4);

/// The start-up Poiseuille series (Morris, Fox & Zhu 1997, eq. 21) for `POISEUILLE` at height y, time t.
pub fn poiseuille_series(y: f64, t: f64) -> f64 {
    use std::f64::consts::PI;
    let (l, nu, f) = POISEUILLE;
    let mut u = f / (2.0 * nu) * y * (l - y);
    for n in 0..200 {
        let k = (2 * n + 1) as f64;
        u -= 4.0 * f * l * l / (nu * PI.powi(3) * k.powi(3)) * (k * PI * y / l).sin() * (-k * k * PI * PI * nu * t / (l * l)).exp();
    }
    u
}

/// Least-squares slope of ln(kinetic energy) over t = 0, 0.1, …, 1 (the Taylor–Green decay rate).
pub fn kinetic_decay_rate(sim: &mut Simulation) -> f64 {
    let (mut ts, mut ls) = (Vec::new(), Vec::new());
    for k in 0..=10 {
        let t = 0.1 * k as f64;
        advance(sim, t);
        ts.push(t);
        ls.push(sim.diagnostics().kinetic.ln());
    }
    sph_core::study::convergence::slope(&ts, &ls)
}

/// (angle of the pivot, angle of the knee, residual) of a case's joints after each of `n` steps.
pub fn joint_history(sim: &mut Simulation, n: usize) -> Vec<(f64, f64, f64)> {
    (0..n)
        .map(|_| {
            let t = sim.time() + 1e-3;
            sim.step_toward(t).unwrap();
            let j = sim.joints().0;
            (j[0].angle, j[1].angle, j.iter().map(|x| x.residual_length.max(x.residual_angle)).fold(0.0, f64::max))
        })
        .collect()
}
