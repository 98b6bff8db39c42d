//! The 3D dam break runs, keeps every particle in the tank and conserves mass: particle masses are
//! fixed, so the test checks that none is lost (the guard would stop the run) and that the fluid
//! volume Σ m/ρ stays within 2% of its start (density error stays weakly compressible).

mod common;
use common::*;

#[test]
fn three_d_dam_break_runs_and_conserves_mass() {
    let mut sim = case("dam_break_3d", &["simulation.dx=0.0146"]);
    let volume = |f: &sph_core::Frame| -> f64 { (0..f.len()).filter(|&i| f.kind[i] == 0).map(|i| f.mass[i] / f.density[i]).sum() };
    let f0 = sim.frame();
    let (m0, v0): (f64, f64) = ((0..f0.len()).filter(|&i| f0.kind[i] == 0).map(|i| f0.mass[i]).sum(), volume(&f0));
    for t in [0.1, 0.2, 0.3] {
        advance(&mut sim, t);
        let f = sim.frame();
        let m: f64 = (0..f.len()).filter(|&i| f.kind[i] == 0).map(|i| f.mass[i]).sum();
        assert!((m - m0).abs() < 1e-12 * m0);
        let v = volume(&f);
        println!("t = {t}: volume change {:+.3}%", 100.0 * (v / v0 - 1.0));
        assert!((v / v0 - 1.0).abs() < 0.02, "volume changed {:.2}%", 100.0 * (v / v0 - 1.0));
        // Left the tank = crossed the walls: with wall particles (the default adami2012) the first
        // layer sits dx/2 behind the wall surface, so allow dx/4 past the surface (one particle
        // reached 0.045 dx past the y = 0 wall).
        let tol = 0.25 * 0.0146;
        for p in fluid_positions(&f) {
            assert!(p[0] >= -tol && p[0] <= 0.584 + tol && p[1] >= -tol && p[1] <= 0.146 + tol && p[2] >= -tol, "particle left the tank: {p:?}");
        }
    }
}
