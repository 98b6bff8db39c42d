//! exploratory (to be replaced)
mod common;
use common::*;
use std::f64::consts::PI;

fn extra() -> Vec<String> {
    std::env::var("XO").map(|s| s.split_whitespace().map(String::from).collect()).unwrap_or_default()
}

#[test]
fn tg() {
    let mut o: Vec<String> = vec!["simulation.scheme=dfsph".into()];
    o.extend(extra());
    let o: Vec<&str> = o.iter().map(|s| s.as_str()).collect();
    let mut sim = case("taylor_green_2d", &o);
    let (mut ts, mut ls) = (Vec::new(), Vec::new());
    for k in 0..=10 {
        let t = 0.1 * k as f64;
        advance(&mut sim, t);
        ts.push(t);
        ls.push(sim.diagnostics().kinetic.ln());
        let s = sim.solver_stats().unwrap();
        println!("t {t:.1} lnKE {:.4} steps {} den it {:.1} err {:.2e} div it {:.1} unconv {} {}", ls[k], sim.steps(), s.density_iterations_mean, s.density_error_mean, s.divergence_iterations_mean, s.density_not_converged, s.divergence_not_converged);
    }
    let slope = sph_core::study::convergence::slope(&ts, &ls);
    let exact = -16.0 * PI * PI / 100.0;
    println!("decay rate {slope:.4} (exact {exact:.4}): {:+.1}%", 100.0 * (slope / exact - 1.0));
}

const L: f64 = 1e-3;
const NU: f64 = 1e-6;
const F: f64 = 2e-4;

fn exact(y: f64, t: f64) -> f64 {
    let mut u = F / (2.0 * NU) * y * (L - y);
    for n in 0..200 {
        let k = (2 * n + 1) as f64;
        u -= 4.0 * F * L * L / (NU * PI.powi(3) * k.powi(3)) * (k * PI * y / L).sin() * (-k * k * PI * PI * NU * t / (L * L)).exp();
    }
    u
}

#[test]
fn pois() {
    let v0 = F * L * L / (8.0 * NU);
    let mut o: Vec<String> = vec!["simulation.scheme=dfsph".into()];
    o.extend(extra());
    let o: Vec<&str> = o.iter().map(|s| s.as_str()).collect();
    let mut sim = case("poiseuille_2d", &o);
    let times = [0.0225, 0.045, 0.1125, 0.225];
    for (t, f) in times.iter().zip(frames_at(&mut sim, &times)) {
        let d = f.dimension;
        let mut worst: f64 = 0.0;
        let mut cross: f64 = 0.0;
        for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
            let y = f.position[i * d + 1];
            worst = worst.max((f.velocity[i * d] - exact(y, *t)).abs() / v0);
            cross = cross.max(f.velocity[i * d + 1].abs() / v0);
        }
        let s = sim.solver_stats().unwrap();
        println!("t = {t}: max |u - u_exact| = {:.3}% of v0, cross {:.2e} v0; steps {} den it {:.1} err {:.2e} div it {:.1}", 100.0 * worst, cross, sim.steps(), s.density_iterations_mean, s.density_error_mean, s.divergence_iterations_mean);
    }
}
