//! The study machinery on start-up Poiseuille flow (Morris, Fox & Zhu 1997): with the channel
//! resolved by 12, 18 and 27 particles, the study's error (RMS of (u - u_exact)/v0 over the four
//! Morris times) must fall monotonically with dx, at a fitted order of at least 1.5.
//!
//! Expected order: 2 (the Morris viscous term is second order on a lattice, and fixed wall particles
//! on the fill lattice put the no-slip wall exactly at y = 0). Measured: errors 6.8e-3, 2.8e-3,
//! 1.7e-3, fitted order 1.73; the finest pair (1.3) already approaches the error floor of about
//! 1.6e-3 (not the sound speed: validation/studies/poiseuille_sound_speed). Tolerance 1.5: a first-order error, e.g. a wall displaced by a fraction of dx,
//! fails it. The periodic length is widened to 1 mm so that all three spacings fit three kernel
//! supports, and dx carries full precision so that every fill count is exact.

mod common;
use common::root;
use sph_core::study::{Axis, Metric, Plan};

#[test]
fn poiseuille_error_falls_with_dx_at_second_order() {
    let dx: Vec<String> = [12.0, 18.0, 27.0].iter().map(|n: &f64| format!("{:e}", 1.0e-3 / n)).collect();
    let plan = Plan {
        scene: root().join("cases/poiseuille_2d.toml"),
        base: ["simulation.domain.min=[0.0,-5.0e-4]", "simulation.domain.max=[1.0e-3,1.2e-3]", "fill[0].box.max=[1.0e-3,1.0e-3]", "boundary[0].box.max=[1.0e-3,1.0e-3]"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        axes: vec![Axis { key: "simulation.dx".into(), values: dx }],
        metric: Metric::Poiseuille,
        jobs: 1,
    };
    assert_eq!(plan.check().unwrap(), 3);
    let study = plan.run(&|_| {});
    let err: Vec<f64> = study.rows.iter().map(|r| r.error).collect();
    let fluid: Vec<usize> = study.rows.iter().map(|r| r.fluid).collect();
    println!("fluid particles {fluid:?}, errors {err:?}, orders {:?}", study.orders);
    for r in &study.rows {
        assert_eq!(r.status, "completed");
        assert!(r.steps > 0 && r.cpu_seconds > 0.0 && r.particle_steps_per_second > 0.0);
    }
    assert_eq!(fluid, vec![144, 324, 729], "the fills must tile the channel exactly");
    assert!(err[0] > err[1] && err[1] > err[2], "error must fall with dx: {err:?}");
    let p = study.orders[0].fitted.expect("a fitted order");
    assert!(p >= 1.5, "fitted order {p:.2} < 1.5 (expected 2)");
    assert!(study.markdown("t").contains("Convergence with dx"));
}
