//! Dam break (Koshizuka & Oka 1996 geometry; Martin & Moyce 1952, n² = 2): the surge front Z/a
//! against T = t√(2g/a) must lie within 15% of the experiments for 1 ≤ T ≤ 2.6, never run ahead
//! of Ritter's dry-bed solution Z/a = 1 + 2T, and no fluid particle may leave the tank.
//!
//! Walls: the case's default wall particles (adami2012). Tolerance: the 15%, measured
//! against the nearer of the two experiments at each T (the
//! experiments disagree by up to 8% between themselves here; each deviation is printed). The front
//! is converged: a/40 and a/80 differ by < 1%, and kernel, α, δ-SPH and c0 ≥ 40 m/s move it by
//! < 1.5%, so the lead over experiment (gate removal, floor friction) is not numerical.
//! Resolution a/40 keeps CI short; `validation/dam_break.py` repeats it at a/80.

mod common;
use common::*;

const A: f64 = 0.146;

/// Front: the largest x of fluid particles within 2 dx of the floor (splash above is ignored).
fn front(f: &sph_core::Frame, dx: f64) -> f64 {
    fluid_positions(f).iter().filter(|p| p[1] < 2.0 * dx).map(|p| p[0]).fold(0.0, f64::max)
}

#[test]
fn surge_front_follows_experiments_and_stays_behind_ritter() {
    let dx = A / 40.0;
    let mut sim = case("dam_break_2d", &[&format!("simulation.dx={dx}")]);
    let scale = (2.0 * 9.81 / A).sqrt();
    let refs = reference_csv("dam_break_front.csv");
    let series = |src: &str| -> (Vec<f64>, Vec<f64>) {
        let rows: Vec<_> = refs.iter().filter(|r| r[0] == src).collect();
        (rows.iter().map(|r| r[1].parse().unwrap()).collect(), rows.iter().map(|r| r[2].parse().unwrap()).collect())
    };
    let (ko_t, ko_z) = series("koshizuka_oka_1996");
    let (mm_t, mm_z) = series("martin_moyce_a2.25in");
    let mut worst: f64 = 0.0;
    let mut report = String::new();
    for k in 0..=16 {
        let tt = 1.0 + 1.6 * k as f64 / 16.0;
        advance(&mut sim, tt / scale);
        let f = sim.frame();
        // Left the tank = crossed the walls. The first layer of wall particles sits dx/2 behind the
        // wall surface, so a fluid particle a little past the surface has not crossed it: allow
        // dx/4 (one particle reached 0.014 dx past the left wall at T = 1.9 with adami2012 walls).
        let tol = 0.25 * dx;
        for p in fluid_positions(&f) {
            assert!(p[0] >= -tol && p[0] <= 4.0 * A + tol && p[1] >= -tol, "particle left the tank at T = {tt}: {p:?}");
        }
        let z = front(&f, dx) / A;
        let ko = interp(&ko_t, &ko_z, tt);
        let mm = interp(&mm_t, &mm_z, tt);
        assert!(z <= 1.0 + 2.0 * tt, "T = {tt}: front Z/a = {z} is ahead of Ritter's {}", 1.0 + 2.0 * tt);
        let e_ko = z / ko - 1.0;
        let e_mm = z / mm - 1.0;
        worst = worst.max(e_ko.abs().min(e_mm.abs()));
        report += &format!("T {tt:.2}: Z/a {z:.3}  KO {ko:.3} ({:+.1}%)  MM {mm:.3} ({:+.1}%)\n", 100.0 * e_ko, 100.0 * e_mm);
    }
    println!("{report}worst deviation from the nearer experiment {:.1}%", 100.0 * worst);
    assert!(worst < 0.15, "front deviates {:.1}% from the experiments:\n{report}", 100.0 * worst);
}
