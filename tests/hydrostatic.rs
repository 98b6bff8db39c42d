//! Hydrostatic tank (`cases/hydrostatic_2d.toml`: 1 m of water between `dynamic_particles` walls,
//! h = 2 dx), built at rest and left alone, no damping: the pressure extrapolated to the bottom
//! from a least-squares fit of p(y) in the interior is ρ g H, and the water stays at rest from the
//! first step.
//!
//! Tolerances (the walls issue): the fastest particle below 1% of √(gH) and the rms speed below
//! 0.1% at every frame (0.1 s apart) over 3 s; p(0) within 1% of ρgH. Measured: max 0.22% (at
//! t = 0.1 s; 1.41% before the walls started in hydrostatic balance, scene/wall_start.rs), p(0)
//! below. At h = 1.3 dx the lattice rearranges (1.8-3.3% of √(gH), validation/walls.md).

mod common;
use common::*;

#[test]
fn bottom_pressure_is_rho_g_h_and_water_stays_at_rest() {
    let (rho, g, depth) = (1000.0, 9.81, 1.0);
    let scale = (g * depth as f64).sqrt();
    let mut sim = case("hydrostatic_2d", &[]);
    let (mut worst_max, mut worst_rms, mut worst_p) = (0.0f64, 0.0f64, 0.0f64);
    for k in 1..=30 {
        let t = 0.1 * k as f64;
        advance(&mut sim, t);
        let f = sim.frame();
        let (p0, slope, p99, max) = hydrostatic_fit(&f, (0.2, 0.8), (0.1, 0.8));
        let rms = speeds(&f).0;
        let p_err = p0 / (rho * g * depth) - 1.0;
        if k % 5 == 0 {
            println!(
                "t = {t:.1}: p(0)/ρgH = {:.4}, slope/ρg = {:.4}, |v| rms {:.3}% 99% {:.3}% max {:.3}% of √(gH)",
                1.0 + p_err,
                -slope / (rho * g),
                100.0 * rms / scale,
                100.0 * p99 / scale,
                100.0 * max / scale
            );
        }
        assert!(max < 0.01 * scale, "t = {t}: max speed {max} m/s ({:.3}% of √(gH))", 100.0 * max / scale);
        assert!(rms < 0.001 * scale, "t = {t}: rms speed {rms} m/s");
        assert!(p_err.abs() < 0.01, "t = {t}: bottom pressure {p0} Pa vs {}", rho * g * depth);
        worst_max = worst_max.max(max / scale);
        worst_rms = worst_rms.max(rms / scale);
        worst_p = worst_p.max(p_err.abs());
    }
    println!("worst: max {:.3}%, rms {:.4}%, p(0) {:.3}%", 100.0 * worst_max, 100.0 * worst_rms, 100.0 * worst_p);
}
