//! Joints in 3D scenes (`[[joint]]` with an axis; issue 14): the 3D compound pendulum against the
//! 2D case, and a 3D hinged gate holding water by its motor against the hydrostatic moment and the
//! 2D gate. The solver's own 3D tests (turned double pendulum, tumbling pair, weld, slider) are in
//! `crates/sph-core/src/body/joints/tests/spatial.rs`.

mod common;
use common::*;

#[test]
fn three_d_compound_pendulum_swings_as_the_planar_one() {
    // cases/compound_pendulum_3d.toml is the 2D case turned into 3D with its hinge axes along
    // (1, 1, 0)/√2: the joint angles must follow the 2D run's, the bars must stay in the plane
    // normal to the axis, and the hinges must hold to round-off.
    let (mut flat, mut solid) = (case("compound_pendulum_2d", &[]), case("compound_pendulum_3d", &[]));
    let pipeline = solid.pipeline().join("\n");
    assert!(pipeline.contains("joint pivot: hinge upper at [0.0, 0.0, 0.0] axis [0.7071, 0.7071, 0.0000] (to the world)"), "{pipeline}");
    let (a, b) = (joint_history(&mut flat, 3000), joint_history(&mut solid, 3000));
    let off = a.iter().zip(&b).map(|(p, q)| (p.0 - q.0).abs().max((p.1 - q.1).abs())).fold(0.0, f64::max);
    let residual = b.iter().map(|q| q.2).fold(0.0, f64::max);
    let swing = a.iter().map(|p| p.0.abs()).fold(0.0, f64::max);
    let n = std::f64::consts::FRAC_1_SQRT_2;
    let out_of_plane = solid.bodies().iter().map(|s| (s.position[0] + s.position[1]).abs() * n).fold(0.0, f64::max);
    let j = &solid.joints().0[0];
    println!("3D compound pendulum against the 2D case, 3 s: joint angles within {off:.2e} rad (swing {swing:.3} rad), residual {residual:.1e}, bars {out_of_plane:.1e} m off their plane; pivot torque about the axis {:.2e} N m, axis {:?}", j.torque.dot(j.axis), j.axis);
    assert!(off < 1e-9 && swing > 0.2, "{off:e} {swing}");
    assert!(residual < 1e-10, "{residual:e}");
    assert!(out_of_plane < 1e-10, "{out_of_plane:e}");
    // A free hinge applies no torque about its axis.
    assert!(j.torque.dot(j.axis).abs() < 1e-9, "{:?}", j.torque);
}

/// A gate 0.1 m thick and 0.4 m tall standing on the floor of a tank, water H = 0.2 m deep on its
/// left, held upright by a hinge at its foot whose gait is φ = 0 (the motor holds it); 3D with
/// the width B = 0.24 m periodic (no side walls), or 2D. Returns the motor torque about the
/// axis, per metre of width, averaged over t = 0.2–0.5 s (after the start-up), and the largest
/// joint residual.
fn gate_torque(dim: usize) -> (f64, f64) {
    // (x, z, y) → a 3D point [x, y, z], or the 2D point [x, z].
    let v = |x: f64, z: f64, y: f64| if dim == 3 { format!("[{x:?}, {y:?}, {z:?}]") } else { format!("[{x:?}, {z:?}]") };
    let text = format!(
        r#"
[simulation]
dimension = {dim}
dx = 0.02
h_over_dx = 2.0
end_time = 0.5
output_interval = 0.05
gravity = {g}
artificial_viscosity = 0.02
density_diffusion = {{ model = "fourtakas2019", delta = 0.1 }}
{periodic}
[[fluid]]
name = "water"
density = 1000.0

[[fill]]
box = {{ min = {f0}, max = {f1} }}

[[boundary]]
model = "adami2012"
box = {{ min = {w0}, max = {w1} }}
open = {open}

[[body]]
name = "gate"
box = {{ min = {b0}, max = {b1} }}
density = 1000.0

[[joint]]
name = "foot"
type = "hinge"
bodies = ["gate"]
anchor = {anchor}
{axis}gait = {{ type = "sinusoid", amplitude = 0.0, period = 1.0 }}
"#,
        g = if dim == 3 { "[0.0, 0.0, -9.81]" } else { "[0.0, -9.81]" },
        periodic = if dim == 3 { "periodic = [false, true, false]\ndomain = { min = [-0.2, 0.0, -0.2], max = [0.8, 0.24, 0.7] }" } else { "" },
        f0 = v(0.0, 0.0, 0.0),
        f1 = v(0.3, 0.2, 0.24),
        w0 = v(0.0, 0.0, 0.0),
        w1 = v(0.6, 0.5, 0.24),
        open = if dim == 3 { r#"["z+", "y-", "y+"]"# } else { r#"["top"]"# },
        b0 = v(0.3, 0.0, 0.0),
        b1 = v(0.4, 0.4, 0.24),
        anchor = v(0.35, 0.0, 0.12),
        // −y: the 3D (x, z) plane seen as the 2D (x, y) one, so both torques have one sign.
        axis = if dim == 3 { "axis = [0.0, -1.0, 0.0]\n" } else { "" },
    );
    let mut sim = scene(&text, &[]);
    let (mut sum, mut n, mut residual) = (0.0, 0, 0.0_f64);
    while sim.time() < 0.5 - 1e-9 {
        let t = sim.time() + 0.01;
        advance(&mut sim, t);
        let j = &sim.joints().0[0];
        residual = residual.max(j.residual_length.max(j.residual_angle));
        if sim.time() > 0.2 - 1e-9 {
            sum += j.torque.dot(j.axis);
            n += 1;
        }
    }
    let width = if dim == 3 { 0.24 } else { 1.0 };
    (sum / n as f64 / width, residual)
}

#[test]
fn hinged_gate_in_3d_holds_the_hydrostatic_moment() {
    // The water's moment about the gate's foot is ρ g H³/6 per metre of width (13.08 N m/m); the
    // motor torque balances it. The 3D joint (axis y, periodic width) must give the 2D joint's
    // torque per width (the same particles in each slice), and both the hydrostatic moment
    // within 3% (the 2D run measured +1.4%: the extrapolated pressure of the gate's solid
    // particles; the hinge *force* is 6.8% below ρ g H²/2 in both, since near the floor corner
    // part of the water's push goes to the floor's wall particles under the gate).
    let moment = 1000.0 * 9.81 * 0.2_f64.powi(3) / 6.0;
    let (t3, r3) = gate_torque(3);
    let (t2, r2) = gate_torque(2);
    println!("gate held by its hinge: motor torque per width {t3:.4} N m/m in 3D, {t2:.4} in 2D, against ρgH³/6 = {moment:.4} ({:+.2}%, {:+.2}%); 3D/2D {:+.3}%; residuals {r3:.1e}, {r2:.1e}", (t3 / moment - 1.0) * 100.0, (t2 / moment - 1.0) * 100.0, (t3 / t2 - 1.0) * 100.0);
    assert!((t3 / t2 - 1.0).abs() < 0.01, "3D {t3} against 2D {t2}");
    assert!((t3 / moment - 1.0).abs() < 0.03 && (t2 / moment - 1.0).abs() < 0.03, "{t3} {t2} against {moment}");
    assert!(r3 < 1e-10 && r2 < 1e-10);
}
