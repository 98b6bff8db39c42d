//! The three-link swimmer of `cases/swimmer_2d.toml` (and its skinned twin): how far it swims and
//! whether fluid + bodies + skin keep zero momentum.

use super::{advance, case};
use sph_core::{Kind, Simulation};

/// Run `cases/<name>.toml` with gait amplitude `a` [rad] and phase ψ = `psi` on the back hinge to
/// t = 2.25 s (a quarter-period ramp, then two gait periods). Returns the bodies' centre-of-mass x
/// displacement over the two full periods (t = 0.25 → 2.25 s), its y displacement, and the largest
/// |fluid + body + skin momentum| / Σ|m v| over the run (skin particles at their inertial mass).
pub fn swim(name: &str, a: f64, psi: f64) -> (f64, f64, f64) {
    swim_at(name, a, psi, 1.0, &[])
}

/// [`swim`] at gait frequency `f` [Hz]: the ramp and the two periods scale with 1/f; `extra`
/// are more overrides.
pub fn swim_at(name: &str, a: f64, psi: f64, f: f64, extra: &[&str]) -> (f64, f64, f64) {
    let mut o = vec![format!("joint[0].gait.amplitude={a}"), format!("joint[1].gait.amplitude={a}"), format!("joint[1].gait.phase={psi}")];
    o.extend(extra.iter().map(|s| s.to_string()));
    if f != 1.0 {
        for j in 0..2 {
            o.push(format!("joint[{j}].gait.frequency={f}"));
            o.push(format!("joint[{j}].gait.ramp={}", 0.25 / f));
        }
    }
    let o: Vec<&str> = o.iter().map(|s| s.as_str()).collect();
    let mut sim = case(name, &o);
    let (t_start, t_end, step) = (0.25 / f, 2.25 / f, 0.01 / f);
    let com = |sim: &Simulation| {
        let b = sim.bodies();
        let m: f64 = b.iter().map(|b| b.mass).sum();
        [0, 1].map(|k| b.iter().map(|b| b.mass * b.position[k]).sum::<f64>() / m)
    };
    // Uniform skin density: each skin particle carries the skin's mass over its count.
    let skin_mass = sim.skin().map_or(0.0, |s| s.mass / s.particles as f64);
    let mut worst = 0.0f64;
    let mut start = [0.0; 2];
    let mut k = 0;
    while sim.time() < t_end - 1e-9 {
        let t_next = (sim.time() + step).min(t_end);
        advance(&mut sim, t_next);
        k += 1;
        if (sim.time() - t_start).abs() < 1e-9 {
            start = com(&sim);
        }
        if k % 5 == 0 {
            // Total momentum: fluid (the diagnostics), skin and bodies; scale Σ|m v| over everything.
            let d = sim.diagnostics();
            let f = sim.frame();
            let (mut total, mut scale) = ([d.momentum[0], d.momentum[1]], 0.0);
            for (i, m) in f.mass.iter().enumerate() {
                let (vx, vy) = (f.velocity[2 * i], f.velocity[2 * i + 1]);
                if f.kind[i] == Kind::Fluid as u8 {
                    scale += m * vx.hypot(vy);
                } else if f.kind[i] == Kind::Skin as u8 {
                    total[0] += skin_mass * vx;
                    total[1] += skin_mass * vy;
                    scale += skin_mass * vx.hypot(vy);
                }
            }
            for b in sim.bodies() {
                total[0] += b.mass * b.velocity[0];
                total[1] += b.mass * b.velocity[1];
                scale += b.mass * (b.velocity[0].powi(2) + b.velocity[1].powi(2)).sqrt();
            }
            worst = worst.max(total[0].hypot(total[1]) / scale);
        }
    }
    let end = com(&sim);
    (end[0] - start[0], end[1] - start[1], worst)
}
