//! Conservation in a periodic box with no walls, gravity or dissipation: total linear momentum is
//! conserved to round-off (relative 1e-10 over 1,000 steps), and the energy error of the
//! drift-kick-drift scheme is second order (halving dt shrinks it at least 3x; 4x expected).

mod common;
use common::*;

const SCENE: &str = r#"
[simulation]
dimension = 2
dx = 0.02
h_over_dx = 1.5
end_time = 1.0
periodic = [true, true]
domain = { min = [0.0, 0.0], max = [1.0, 1.0] }

[[fluid]]
name = "fluid"
density = 1.0
sound_speed = 10.0

[[fill]]
box = { min = [0.0, 0.0], max = [1.0, 1.0] }
velocity = ["0.3 - 0.2*cos(2*pi*x)*sin(2*pi*y)", "0.1 + 0.2*sin(2*pi*x)*cos(2*pi*y)"]
"#;

#[test]
fn momentum_is_conserved_to_round_off() {
    let mut sim = scene(SCENE, &["simulation.dt=5e-4"]);
    let p0 = sim.diagnostics().momentum;
    let scale: f64 = {
        let f = sim.frame();
        (0..f.len()).map(|i| f.mass[i] * (f.velocity[2 * i].powi(2) + f.velocity[2 * i + 1].powi(2)).sqrt()).sum()
    };
    for _ in 0..1000 {
        sim.step_toward(f64::INFINITY).unwrap();
    }
    let p = sim.diagnostics().momentum;
    let err = ((p[0] - p0[0]).powi(2) + (p[1] - p0[1]).powi(2)).sqrt() / scale;
    println!("relative momentum change after 1000 steps: {err:e}");
    assert!(err < 1e-10, "momentum drift {err}");
}

/// Largest |E(t) - E(0)| / E(0) over a run to t = 0.1 with a fixed step.
fn energy_error(dt: f64) -> f64 {
    let mut sim = scene(SCENE, &[&format!("simulation.dt={dt}")]);
    let e0 = sim.diagnostics().total;
    let mut worst: f64 = 0.0;
    while sim.time() < 0.1 - 1e-12 {
        sim.step_toward(0.1).unwrap();
        worst = worst.max((sim.diagnostics().total - e0).abs() / e0);
    }
    worst
}

#[test]
fn energy_error_is_second_order_in_dt() {
    let (e1, e2) = (energy_error(8e-4), energy_error(4e-4));
    println!("energy error: dt 8e-4 → {e1:e}, dt 4e-4 → {e2:e}, ratio {:.2}", e1 / e2);
    assert!(e1 > 1e-13, "energy error {e1} is at round-off: the test cannot discriminate");
    assert!(e1 / e2 > 3.0, "energy error shrank only {:.2}x when dt was halved", e1 / e2);
}
