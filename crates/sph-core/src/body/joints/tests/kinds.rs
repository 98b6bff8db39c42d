//! Joint kinds (weld, hinge on a prescribed carrier, gait torque, hold, slack line, three-link
//! swimmer, slider) and the solver's refusals of redundant or immovable joints.

use super::*;

#[test]
fn weld_makes_one_rigid_body() {
    // A T: rod 1 hinged to the world at its top end, rod 2 welded across its lower end. The
    // combined physical pendulum: I_p = I1 + m1 (L1/2)² + I2 + m2 L1², D = (m1 L1/2 + m2 L1)/(m1 + m2).
    let (m1, l1, m2, l2) = (1.0, 1.0, 0.5, 0.6);
    let (i1, i2) = (m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0);
    let eps = 1e-3;
    let mut b = vec![free("stem", m1, i1, down(eps) * 0.5 * l1, eps), free("bar", m2, i2, down(eps) * l1, eps)];
    let mut c = Constraints::new();
    c.hinge(&b, "pivot", None, Some(0), DVec3::ZERO).unwrap();
    c.weld(&b, "weld", Some(0), Some(1), down(eps) * l1).unwrap();
    c.project(&mut b, 0.0).unwrap();
    let ip = i1 + m1 * 0.25 * l1 * l1 + i2 + m2 * l1 * l1;
    let d = (m1 * 0.5 * l1 + m2 * l1) / (m1 + m2);
    let analytic = TAU * (ip / ((m1 + m2) * 9.81 * d)).sqrt();
    let dt = 1e-3;
    let (mut ts, mut xs, mut bend) = (vec![], vec![], 0.0_f64);
    for s in 0..(10.5 * analytic / dt) as usize {
        step(&mut b, &mut c, dt, G, s as f64 * dt, true);
        ts.push((s + 1) as f64 * dt);
        xs.push(b[0].angle());
        bend = bend.max((b[1].angle() - b[0].angle()).abs());
    }
    let (measured, n) = period(&ts, &xs);
    let err = measured / analytic - 1.0;
    println!("weld: combined physical pendulum T = {analytic:.6} s, measured {measured:.6} s over {n} periods, error {err:+.2e}; max relative rotation {bend:.2e} rad");
    assert!(err.abs() < 5e-3 && bend < 1e-12);
}

#[test]
fn pendulum_on_a_prescribed_carrier() {
    // A carriage moving at constant velocity (prescribed, infinite mass) carries a pendulum: in
    // its frame the period is the fixed pivot's (Galilean invariance); the carriage drives the hinge.
    let m = Motion::Ramp { velocity: [0.5, 0.0, 0.0], angular_velocity: 0.0, start: -1.0, end: 100.0 };
    let p = Dynamics::Prescribed { motion: m, pivot: DVec3::ZERO, axis: DVec3::Z };
    let carriage = Body::new("carriage".into(), p, 0, vec![], &[], DVec3::ZERO, true);
    let pivot = carriage.position;
    let (mass, l, ic, th) = (1.0, 1.0, 1.0 / 12.0, 1e-3);
    let mut rod = free("rod", mass, ic, pivot + down(th) * 0.5 * l, th);
    rod.set_velocity(DVec3::new(0.5, 0.0, 0.0), DVec3::ZERO);
    let mut b = vec![carriage, rod];
    let mut c = Constraints::new();
    c.hinge(&b, "axle", Some(0), Some(1), pivot).unwrap();
    c.project(&mut b, 0.0).unwrap();
    let analytic = TAU * ((ic + mass * 0.25 * l * l) / (mass * 9.81 * 0.5 * l)).sqrt();
    let dt = 1e-3;
    let (mut ts, mut xs, mut gap) = (vec![], vec![], 0.0_f64);
    for s in 0..(10.5 * analytic / dt) as usize {
        step(&mut b, &mut c, dt, G, s as f64 * dt, true);
        ts.push((s + 1) as f64 * dt);
        xs.push(b[1].angle());
        gap = gap.max(c.reports(&b, (s + 1) as f64 * dt)[0].residual_length);
    }
    let (measured, n) = period(&ts, &xs);
    let err = measured / analytic - 1.0;
    let r = &c.reports(&b, ts[ts.len() - 1])[0];
    println!("carrier: T = {analytic:.6} s, measured {measured:.6} s over {n} periods, error {err:+.2e}; max joint gap {gap:.2e} m; axle force on rod {:?} N (m g = 9.81)", r.force);
    assert!(err.abs() < 5e-3 && gap < 1e-12);
    assert!((r.force.y - 9.81).abs() < 1e-2);
}

#[test]
fn gait_torque_matches_the_driven_rotation() {
    for dt in [1e-3, 5e-4] {
        driven_arm(dt);
    }
}

fn driven_arm(dt: f64) {
    // A rod hinged at its end to the world, driven by φ = 0.3 t² (a closure), zero gravity: the
    // motor torque is I_pivot φ'' = (1/12 + 1/4) 0.6 = 0.2 N m, the hinge force the centripetal
    // plus tangential one m d (φ'², φ''), and the motor work equals the kinetic energy gained.
    let mut b = vec![free("arm", 1.0, 1.0 / 12.0, DVec3::new(0.5, 0.0, 0.0), 0.0)];
    let mut c = Constraints::new();
    let j = c.hinge(&b, "shoulder", None, Some(0), DVec3::ZERO).unwrap();
    c.set_gait(j, Gait::Custom(std::sync::Arc::new(|t| (0.3 * t * t, 0.6 * t, 0.6))));
    c.project(&mut b, 0.0).unwrap();
    let (mut worst_torque, mut worst_angle, mut work) = (0.0_f64, 0.0_f64, 0.0);
    for s in 0..(2.0 / dt).round() as usize {
        let t1 = (s + 1) as f64 * dt;
        step(&mut b, &mut c, dt, DVec3::ZERO, s as f64 * dt, true);
        let r = &c.reports(&b, t1)[0];
        worst_torque = worst_torque.max((r.torque.z - 0.2).abs());
        worst_angle = worst_angle.max((r.angle - 0.3 * t1 * t1).abs());
        work += r.power * dt + r.projection_work;
    }
    let r = &c.reports(&b, 2.0)[0];
    let ke = energy(&b, DVec3::ZERO);
    // Force on the rod (body b) = m (centripetal + tangential acceleration of its centre), at the
    // last kick's mid-step t = 2 − dt/2, where λ was found.
    let th_half = 2.0 - 0.5 * dt;
    let (th, w) = (0.3 * th_half * th_half, 0.6 * th_half);
    let expect = DVec3::new(-th.cos(), -th.sin(), 0.0) * 0.5 * w * w + DVec3::new(-th.sin(), th.cos(), 0.0) * 0.5 * 0.6;
    println!("driven arm, dt {dt}: max |torque - I_p φ''| = {worst_torque:.3e} N m, max |angle - φ| = {worst_angle:.3e} rad, motor work {work:.9} J vs kinetic energy {ke:.9} J (½ I_p φ'² = {:.9}); hinge force on the rod {:?} vs m a = {:?}", 0.5 / 3.0 * 1.44, r.force, expect);
    assert!(worst_torque < 1e-6 && worst_angle < 1e-10 && (work - ke).abs() < 1e-9 && (r.force - expect).length() < 1e-6);
}

#[test]
fn held_body_acts_as_fixed_until_released() {
    // A base held by `fixed_until` = 0.5 s carries a pendulum: it stays put (infinite mass) while
    // held, then the pair falls freely (centre of mass accelerates at g).
    let d = Dynamics::Free { mass: 3.0, inertia: [0.2; 3], fixed_until: 0.5 };
    let base = Body::new("base".into(), d, 0, vec![], &[], DVec3::ZERO, true);
    let rod = free("rod", 1.0, 1.0 / 12.0, down(0.3) * 0.5, 0.3);
    let mut b = vec![base, rod];
    let mut c = Constraints::new();
    c.hinge(&b, "pin", Some(0), Some(1), DVec3::ZERO).unwrap();
    c.project(&mut b, 0.0).unwrap();
    let dt = 1e-3;
    let mut moved_while_held = 0.0_f64;
    let com_v = |b: &[Body]| (b[0].velocity * 3.0 + b[1].velocity) / 4.0;
    let mut v_release = DVec3::ZERO;
    for s in 0..1000 {
        step(&mut b, &mut c, dt, G, s as f64 * dt, true);
        if s < 499 {
            // (the step ending at t = 0.5 already projects with the base released)
            moved_while_held = moved_while_held.max(b[0].position.length());
        }
        if s == 500 {
            v_release = com_v(&b);
        }
    }
    let a = (com_v(&b) - v_release) / (499.0 * dt);
    let gap = c.reports(&b, 1.0)[0].residual_length;
    println!("held base: moved {moved_while_held:.2e} m while held; after release the centre of mass accelerates at {a:?} (g = -9.81); joint gap {gap:.2e} m");
    assert!(moved_while_held == 0.0 && (a - G).length() < 1e-9 && gap < 1e-12);
}

#[test]
fn slack_line_pushes_nothing() {
    let mut b = vec![free("buoy", 1.0, 0.1, DVec3::new(0.5, 0.0, 0.0), 0.0)];
    let mut c = Constraints::new();
    let i = c.spring(&b, "mooring", None, DVec3::ZERO, Some(0), DVec3::new(0.5, 0.0, 0.0), Some(1.0), 100.0, 1.0).unwrap();
    c.springs[i].tension_only = true;
    let r = c.add_spring_forces(&mut b).remove(0);
    assert!(r.tension == 0.0 && r.extension == -0.5 && b[0].force == DVec3::ZERO);
    c.springs[i].tension_only = false;
    let r = c.add_spring_forces(&mut b).remove(0);
    assert!((r.tension + 50.0).abs() < 1e-12 && (b[0].force.x - 50.0).abs() < 1e-12, "a spring pushes: {r:?}");
}

#[test]
fn three_link_swimmer_keeps_momentum() {
    // A chain head–middle–tail (Kajtar & Monaghan's linked swimmer without fluid): two gaits a
    // quarter period apart, a table and a sinusoid; zero gravity, internal forces only.
    let mut b = vec![
        free("head", 1.5, 0.1, DVec3::new(0.0, 0.0, 0.0), 0.0),
        free("middle", 1.0, 0.06, DVec3::new(0.6, 0.0, 0.0), 0.0),
        free("tail", 0.5, 0.03, DVec3::new(1.1, 0.0, 0.0), 0.0),
    ];
    b[0].set_velocity(DVec3::new(-0.2, 0.05, 0.0), DVec3::ZERO);
    let mut c = Constraints::new();
    let j1 = c.hinge(&b, "neck", Some(0), Some(1), DVec3::new(0.3, 0.0, 0.0)).unwrap();
    let j2 = c.hinge(&b, "hip", Some(1), Some(2), DVec3::new(0.85, 0.0, 0.0)).unwrap();
    c.set_gait(j1, Gait::Sinusoid { amplitude: 0.3, omega: TAU, phase: 0.0, offset: 0.0 });
    let (ts, angles): (Vec<f64>, Vec<f64>) = (0..=40).map(|k| { let t = 0.125 * k as f64; (t, 0.4 * (TAU * t - PI / 2.0).sin() + 0.4) }).unzip();
    c.set_gait(j2, Gait::Table { time: ts, angle: angles });
    c.project(&mut b, 0.0).unwrap();
    let mom = |b: &[Body]| -> (DVec3, f64) {
        (b.iter().map(|x| x.velocity * x.mass()).sum(), b.iter().map(|x| x.mass() * x.position.cross(x.velocity).z + x.angular_momentum.z).sum())
    };
    let (p0, l0) = mom(&b);
    let dt = 1e-3;
    let (mut dp, mut dl, mut err) = (0.0_f64, 0.0_f64, 0.0_f64);
    for s in 0..5000 {
        let t1 = (s + 1) as f64 * dt;
        step(&mut b, &mut c, dt, DVec3::ZERO, s as f64 * dt, true);
        let (p, l) = mom(&b);
        dp = dp.max((p - p0).length());
        dl = dl.max((l - l0).abs());
        for (r, j) in c.reports(&b, t1).iter().zip(&c.joints) {
            err = err.max((r.angle - j.gait.as_ref().unwrap().eval(t1).0).abs());
        }
    }
    let cm = b.iter().map(|x| x.position * x.mass()).sum::<DVec3>() / 3.0;
    println!("three links, 5000 steps: max |ΔP| = {dp:.3e}, max |ΔL| = {dl:.3e}, max gait error {err:.3e} rad; centre of mass at {cm:?} (P/M t = {:?})", p0 / 3.0 * 5.0);
    assert!(dp < 1e-12 && dl < 1e-12 && err < 1e-10);
}

#[test]
fn slider_on_an_incline() {
    let a = PI / 6.0;
    let n = DVec3::new(a.cos(), a.sin(), 0.0);
    let mut b = vec![free("block", 1.0, 0.1, DVec3::ZERO, 0.0)];
    let mut c = Constraints::new();
    c.slider(&b, "rail", None, Some(0), DVec3::ZERO, n).unwrap();
    let dt = 1e-3;
    for s in 0..1000 {
        step(&mut b, &mut c, dt, G, s as f64 * dt, true);
    }
    let s_an = 0.5 * G.dot(n);
    let (along, off) = (b[0].position.dot(n), b[0].position.cross(n).z);
    println!("slider: along the rail {along:.12} m (½ g·n t² = {s_an:.12}), off it {off:.2e} m, angle {:.2e}", b[0].angle());
    assert!((along - s_an).abs() < 1e-9 && off.abs() < 1e-12 && b[0].angle().abs() < 1e-12);
}

#[test]
fn redundant_or_immovable_joints_are_reported_by_name() {
    let mut b = vec![free("a", 1.0, 0.1, DVec3::ZERO, 0.0), free("b", 1.0, 0.1, DVec3::X, 0.0), free("c", 1.0, 0.1, DVec3::Y, 0.0)];
    let mut c = Constraints::new();
    c.hinge(&b, "ok", Some(0), Some(2), DVec3::new(0.0, 0.5, 0.0)).unwrap();
    c.weld(&b, "weld1", Some(0), Some(1), DVec3::new(0.5, 0.0, 0.0)).unwrap();
    c.weld(&b, "weld2", Some(0), Some(1), DVec3::new(0.5, 0.0, 0.0)).unwrap();
    let e = c.solve_kick(&mut b, 1e-3, G, 1.0, 0.0).unwrap_err();
    println!("two welds: {e}");
    assert_eq!(e, JointError::Singular(vec!["weld1".into(), "weld2".into()]));

    let mut c = Constraints::new();
    c.hinge(&b, "ok", Some(0), Some(2), DVec3::new(0.0, 0.5, 0.0)).unwrap();
    c.weld(&b, "ground", None, Some(1), DVec3::X).unwrap();
    let j = c.hinge(&b, "motor", None, Some(1), DVec3::new(1.0, 0.2, 0.0)).unwrap();
    c.set_gait(j, Gait::Sinusoid { amplitude: 0.1, omega: 1.0, phase: 0.0, offset: 0.0 });
    let e = c.project(&mut b, 0.0).unwrap_err();
    println!("weld to world + gait: {e}");
    assert_eq!(e, JointError::Singular(vec!["ground".into(), "motor".into()]));

    // A prescribed body hinged to the world cannot move: the row has no mobility.
    let m = Motion::Ramp { velocity: [0.0; 3], angular_velocity: 0.0, start: 0.0, end: 1.0 };
    let p = Dynamics::Prescribed { motion: m, pivot: DVec3::ZERO, axis: DVec3::Z };
    let mut b2 = vec![Body::new("wall".into(), p, 0, vec![], &[], DVec3::ZERO, true)];
    let mut c = Constraints::new();
    c.hinge(&b2, "stuck", None, Some(0), DVec3::X).unwrap();
    let e = c.solve_kick(&mut b2, 1e-3, G, 1.0, 0.0).unwrap_err();
    println!("prescribed body hinged to the world: {e}");
    assert_eq!(e, JointError::Singular(vec!["stuck".into()]));

    let mut b3 = vec![Body::new("3d".into(), Dynamics::Free { mass: 1.0, inertia: [1.0; 3], fixed_until: 0.0 }, 0, vec![], &[], DVec3::ZERO, false)];
    assert_eq!(Constraints::new().hinge(&b3, "h", Some(0), Some(0), DVec3::X).unwrap_err(), JointError::BadBodies("h".into()));
    b3.clear();
}

#[test]
fn gaits_and_dense_solver() {
    let t = Gait::Table { time: vec![0.0, 1.0, 3.0], angle: vec![0.0, 1.0, 0.0] };
    assert_eq!(t.eval(2.0), (0.5, -0.5, 0.0));
    assert_eq!(t.eval(5.0), (0.0, 0.0, 0.0));
    let s = Gait::Sinusoid { amplitude: 2.0, omega: 3.0, phase: 0.5, offset: 0.1 };
    let (p, dp, ddp) = s.eval(0.7);
    let e = 1e-5;
    assert!((dp - (s.eval(0.7 + e).0 - s.eval(0.7 - e).0) / (2.0 * e)).abs() < 1e-8);
    assert!((ddp + 9.0 * (p - 0.1)).abs() < 1e-12);
    let cu = Gait::Custom(std::sync::Arc::new(|t| (t * t, 2.0 * t, 2.0)));
    assert_eq!(cu.eval(3.0), (9.0, 6.0, 2.0));
    let g = vec![vec![4.0, 2.0, 0.0], vec![2.0, 5.0, 1.0], vec![0.0, 1.0, 3.0]];
    let x = dense::cholesky_solve(&g, &[2.0, 1.0, 4.0]).unwrap();
    for i in 0..3 {
        let r: f64 = (0..3).map(|j| g[i][j] * x[j]).sum();
        assert!((r - [2.0, 1.0, 4.0][i]).abs() < 1e-13);
    }
    let sing = vec![vec![1.0, 0.0, 1.0], vec![0.0, 1.0, 0.0], vec![1.0, 0.0, 1.0]];
    assert_eq!(dense::cholesky_solve(&sing, &[0.0; 3]).unwrap_err(), vec![0, 2]);
}
