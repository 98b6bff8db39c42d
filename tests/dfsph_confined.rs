//! The divergence-free scheme (`simulation.scheme = "dfsph"`) on confined flows (the periodic box
//! with `simulation.dfsph.negative_pressure = true`: signed stiffness and sources, see
//! docs/scenes.md; the channel clamped), against the analytic solutions the weakly compressible scheme is validated with
//! (tests/taylor_green.rs, tests/poiseuille.rs).

mod common;
use common::*;
use std::f64::consts::PI;

/// Taylor–Green vortex at Re = 100 (`cases/taylor_green_2d.toml`, 50², with its shifting at
/// A = 40 instead of the case's 20): the kinetic energy must decay at the exact rate −16π²/Re
/// (= −1.579) within 10% (WCSPH's tolerance) over t ∈ [0, 1] (least-squares fit of ln KE at 11
/// times, as tests/taylor_green.rs).
///
/// Measured: −1.554 (−1.6%). The rate depends on A: A = 20 (the WCSPH case's value) gives −1.867
/// (+18.2%, the energy lost mostly between t = 0.1 and 0.2), A = 30 −1.658 (+5.0%), A = 10 blew
/// up at t ≈ 0.1; A = 60 did not finish within 150 s (more shift sub-steps). Most
/// constant-density solves stop at the 100-iteration cap (345 of 360, mean error 1.7·10⁻⁴ against 10⁻⁴; with
/// a tolerance of 10⁻³ the solves converge in ~4 iterations and A = 20 gives +14.2%). Earlier
/// states, for the record: the clamped scheme decayed at −7.67; signed without the zero-mean
/// gauge, or without shifting, blew up before t = 0.13.
#[test]
fn taylor_green_kinetic_energy_decays_near_the_exact_rate() {
    let mut sim = case("taylor_green_2d", &["simulation.scheme=dfsph", "simulation.dfsph.negative_pressure=true", "simulation.shifting.coefficient=40"]);
    assert!(sim.warnings().iter().any(|w| w.contains("fill[0].pressure is ignored")), "{:?}", sim.warnings());
    let slope = kinetic_decay_rate(&mut sim);
    let exact = -16.0 * PI * PI / 100.0;
    let s = sim.solver_stats().unwrap();
    println!(
        "decay rate {slope:.4} (exact {exact:.4}): {:+.1}%; {} steps, density iterations mean {:.1} (at the cap: {}), error mean {:.2e}; divergence iterations mean {:.1}",
        100.0 * (slope / exact - 1.0),
        sim.steps(),
        s.density_iterations_mean,
        s.density_not_converged,
        s.density_error_mean,
        s.divergence_iterations_mean
    );
    assert!((slope / exact - 1.0).abs() < 0.10, "decay rate {slope} vs {exact}");
}

const L: f64 = POISEUILLE.0;
const NU: f64 = POISEUILLE.1;
const F: f64 = POISEUILLE.2;

/// Start-up Poiseuille flow (`cases/poiseuille_2d.toml`, 40 particles across, dynamic_particles
/// walls) with dfsph, clamped (the default: `negative_pressure` is refused with walls, where the
/// signed solves blew up): the profile within 3% of v0 (L∞ over the fluid, WCSPH's tolerance) at
/// Morris' four times, cross-channel speeds below 10⁻³ v0. Measured while tuning (viscous factor
/// 0.25): 0.10%, 0.08%, 0.24%, 0.51% of v0; at WCSPH's viscous factor 0.35 the run blew up within
/// ~130 steps (see `scheme/dfsph/confined.rs`).
#[test]
fn poiseuille_profile_matches_the_series_at_four_times() {
    let v0 = F * L * L / (8.0 * NU);
    let mut sim = case("poiseuille_2d", &["simulation.scheme=dfsph"]);
    let times = [0.0225, 0.045, 0.1125, 0.225];
    for (t, f) in times.iter().zip(frames_at(&mut sim, &times)) {
        let d = f.dimension;
        let (mut worst, mut cross): (f64, f64) = (0.0, 0.0);
        for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
            let y = f.position[i * d + 1];
            worst = worst.max((f.velocity[i * d] - poiseuille_series(y, *t)).abs() / v0);
            cross = cross.max(f.velocity[i * d + 1].abs() / v0);
        }
        println!("t = {t}: max |u - u_exact| = {:.3}% of v0, max |v| = {cross:.2e} v0", 100.0 * worst);
        assert!(cross < 1e-3, "t = {t}: cross-channel velocity {cross} v0");
        assert!(worst < 0.03, "t = {t}: profile error {:.2}% of v0", 100.0 * worst);
    }
    let s = sim.solver_stats().unwrap();
    println!("{} steps, density iterations mean {:.1}, divergence iterations mean {:.1}", sim.steps(), s.density_iterations_mean, s.divergence_iterations_mean);
}

/// `negative_pressure` is a `[simulation.dfsph]` key (refused under wcsph with the table, a
/// misspelling refused), and refused with walls.
#[test]
fn negative_pressure_is_a_dfsph_key() {
    let path = root().join("cases/taylor_green_2d.toml");
    let err = sph_core::Simulation::from_toml_file(&path, &["simulation.dfsph.negative_pressure=true".into()]).unwrap_err();
    assert_eq!(err.key, "simulation.dfsph", "{err}");
    let err = sph_core::Simulation::from_toml_file(&path, &["simulation.scheme=dfsph".into(), "simulation.dfsph.negative_presure=true".into()]).unwrap_err();
    assert!(err.to_string().contains("negative_presure"), "{err}");
    let err = sph_core::Simulation::from_toml_file(&root().join("cases/poiseuille_2d.toml"), &["simulation.scheme=dfsph".into(), "simulation.dfsph.negative_pressure=true".into()]).unwrap_err();
    assert_eq!(err.key, "simulation.dfsph.negative_pressure", "{err}");
}
