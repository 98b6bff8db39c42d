//! Start-up plane Poiseuille flow (Morris, Fox & Zhu 1997): the velocity profile across the channel
//! must match the analytic series within 3% of v0 (L∞ over all fluid particles) at Morris' four
//! snapshot times, which shows the viscous term delivers the configured ν and the walls are no-slip.
//!
//! Tolerance: 3% of v0, the figure (PHYSICS_REFERENCE §6b suggests 2-3% at 40 particles
//! across). Measured: ≤ 0.3% of v0 (h/dx = 2).

mod common;
use common::*;

const L: f64 = POISEUILLE.0;
const NU: f64 = POISEUILLE.1;
const F: f64 = POISEUILLE.2;

#[test]
fn series_reference_matches_the_stored_centreline_values() {
    // ../shared/reference/poiseuille_centreline.csv was computed from the same series.
    for row in reference_csv("poiseuille_centreline.csv") {
        let (t, u): (f64, f64) = (row[0].parse().unwrap(), row[1].parse().unwrap());
        assert!((poiseuille_series(L / 2.0, t) / (F * L * L / (8.0 * NU)) - u).abs() < 1e-3, "t = {t}");
    }
}

#[test]
fn velocity_profile_matches_the_series_at_four_times() {
    let v0 = F * L * L / (8.0 * NU);
    let mut sim = case("poiseuille_2d", &[]);
    let times = [0.0225, 0.045, 0.1125, 0.225];
    for (t, f) in times.iter().zip(frames_at(&mut sim, &times)) {
        let d = f.dimension;
        let mut worst: f64 = 0.0;
        for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
            let y = f.position[i * d + 1];
            worst = worst.max((f.velocity[i * d] - poiseuille_series(y, *t)).abs() / v0);
            assert!(f.velocity[i * d + 1].abs() < 1e-3 * v0, "cross-channel velocity at t = {t}");
        }
        println!("t = {t}: max |u - u_exact| = {:.3}% of v0", 100.0 * worst);
        assert!(worst < 0.03, "t = {t}: profile error {:.2}% of v0", 100.0 * worst);
    }
}
