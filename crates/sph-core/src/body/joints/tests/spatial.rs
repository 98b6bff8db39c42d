//! 3D joints: the double pendulum built in a turned frame (hinge axes and gravity turned by the
//! same rotation) against the planar solver, its normal-mode period, energy order and residuals;
//! a gait between two tumbling free bodies (momentum); a weld of two spinning bodies; a slider.

use super::*;

/// A turn with no special axis, so that every 3D row is exercised.
fn turn() -> DQuat {
    DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 0.7)
}

/// A free 3D body with principal moments `inertia` whose body frame is `q`.
fn free3(name: &str, mass: f64, inertia: [f64; 3], center: DVec3, q: DQuat) -> Body {
    let d = Dynamics::Free { mass, inertia, fixed_until: 0.0 };
    let mut b = Body::new(name.into(), d, 0, vec![], &[], center, false);
    b.orientation = q;
    b
}

/// The planar double pendulum of [`double_pendulum`] built with 3D bodies turned by `r`: rod
/// centres, orientations, velocities and hinge axes (r ẑ) turned. Out-of-plane moments of
/// inertia are different from I_z so that the axis rows must hold the plane.
fn double_pendulum_3d(th: [f64; 2], w: [f64; 2], r: DQuat) -> (Vec<Body>, Constraints) {
    let (planar, _) = double_pendulum(th, w, VelocityRule::Midpoint);
    let p = &PEND;
    let mut b: Vec<Body> = planar
        .iter()
        .enumerate()
        .map(|(k, pb)| {
            let mut b = free3(&pb.name, p.m[k], [0.3 * p.i[k], 2.0 * p.i[k], p.i[k]], r * pb.position, r * pb.orientation);
            b.set_velocity(r * pb.velocity, r * pb.omega);
            b
        })
        .collect();
    let mut c = Constraints::new();
    let axis = r * DVec3::Z;
    c.revolute(&b, "pivot", None, Some(0), DVec3::ZERO, axis).unwrap();
    c.revolute(&b, "elbow", Some(0), Some(1), r * (down(th[0]) * p.l[0]), axis).unwrap();
    c.project(&mut b, 0.0).unwrap();
    (b, c)
}

/// Kinetic + potential energy of 3D bodies, ½ m v² + ½ ω·L − m g·x.
fn energy3(bodies: &[Body], g: DVec3) -> f64 {
    bodies.iter().map(|b| 0.5 * b.mass() * b.velocity.length_squared() + 0.5 * b.omega.dot(b.angular_momentum) - b.mass() * g.dot(b.position)).sum()
}

#[test]
fn turned_double_pendulum_follows_the_planar_solver() {
    let r = turn();
    let th = [0.4, -0.3];
    let (mut p, mut cp) = double_pendulum(th, [0.5, 0.0], VelocityRule::Midpoint);
    let (mut s, mut cs) = double_pendulum_3d(th, [0.5, 0.0], r);
    let dt = 1e-3;
    let mut worst = 0.0_f64;
    for k in 0..3000 {
        let t = k as f64 * dt;
        step(&mut p, &mut cp, dt, G, t, true);
        step(&mut s, &mut cs, dt, r * G, t, true);
        for (a, b) in p.iter().zip(&s) {
            worst = worst.max((r * a.position - b.position).length());
        }
    }
    let (rp, rs) = (cp.reports(&p, 3.0), cs.reports(&s, 3.0));
    println!("turned double pendulum: largest distance from the planar solver's bodies {worst:.2e} m over 3 s; knee angle {:.9} against {:.9} rad", rs[1].angle, rp[1].angle);
    assert!(worst < 1e-9, "{worst:e}");
    assert!((rs[1].angle - rp[1].angle).abs() < 1e-9 && (rs[1].angular_velocity - rp[1].angular_velocity).abs() < 1e-8);
    // The hinge forces turn with the frame.
    assert!((r * rp[0].force - rs[0].force).length() < 1e-6 * rp[0].force.length(), "{:?} {:?}", r * rp[0].force, rs[0].force);
}

#[test]
fn revolute_double_pendulum_period_energy_and_residual() {
    let r = turn();
    let g = r * G;
    let (w2, shape) = modes(9.81)[0];
    let analytic = TAU / w2.sqrt();
    let eps = 1e-3;
    let (mut b, mut c) = double_pendulum_3d([eps * shape[0], eps * shape[1]], [0.0; 2], r);
    let dt = 1e-3;
    let (mut ts, mut xs, mut res) = (vec![], vec![], 0.0_f64);
    for s in 0..(12.0 * analytic / dt) as usize {
        step(&mut b, &mut c, dt, g, s as f64 * dt, true);
        let t = (s + 1) as f64 * dt;
        let rep = c.reports(&b, t);
        ts.push(t);
        // The joint angle counts from the pose at creation (θ₁ = ε shape₁): add it back.
        xs.push((rep[0].angle + eps * shape[0]) * shape[0].signum());
        for x in &rep {
            res = res.max(x.residual_length / PEND.l[0]).max(x.residual_angle);
        }
    }
    let (measured, n) = period(&ts, &xs);
    let err = measured / analytic - 1.0;
    // Energy error at a large amplitude (0.8, −0.5 rad), halving dt: with the projection it is
    // second order; without it the midpoint kick keeps the energy of a linear potential to
    // round-off (module documentation).
    let drift = |dt: f64, project: bool| {
        let (mut b, mut c) = double_pendulum_3d([0.8, -0.5], [0.0; 2], r);
        let e0 = energy3(&b, g);
        let mut worst = 0.0_f64;
        for s in 0..(3.0 / dt) as usize {
            step(&mut b, &mut c, dt, g, s as f64 * dt, project);
            worst = worst.max((energy3(&b, g) - e0).abs());
        }
        worst
    };
    let scale = PEND.m[0] * 9.81 * PEND.l[0];
    let (e1, e2, free) = (drift(2e-3, true) / scale, drift(1e-3, true) / scale, drift(1e-3, false) / scale);
    println!(
        "3D revolute double pendulum (axes and gravity turned 0.7 rad about (1,2,3)): slow mode T = {measured:.6} s against {analytic:.6} s over {n} periods ({err:+.2e}); residual {res:.1e} of the size; energy error {e1:.3e} → {e2:.3e} m g L, ratio {:.2} (no projection: {free:.1e})",
        e1 / e2
    );
    assert!(err.abs() < 5e-3, "period {err:e}");
    assert!(res < 1e-8, "residual {res:e}");
    assert!(e1 / e2 > 3.5 && e1 / e2 < 4.5, "energy order {}", e1 / e2);
    assert!(free < 1e-11, "energy without projection {free:e}");
}

/// Two free bodies in space (no gravity) joined by a driven revolute joint about a tilted axis,
/// the pair tumbling: returns (relative momentum change, relative angular momentum change about
/// the origin, worst gait error [rad], worst axis residual).
fn tumbling_gait() -> (f64, f64, f64, f64) {
    let q = turn();
    let mut b = vec![
        free3("a", 2.0, [0.1, 0.2, 0.3], DVec3::new(-0.3, 0.0, 0.1), q),
        free3("b", 1.0, [0.05, 0.04, 0.08], DVec3::new(0.3, 0.1, 0.0), DQuat::from_rotation_x(0.3)),
    ];
    let (v, w) = (DVec3::new(0.2, -0.1, 0.3), DVec3::new(0.5, -0.2, 0.8));
    for body in &mut b {
        body.set_velocity(v + w.cross(body.position), w);
    }
    let mut c = Constraints::new();
    c.revolute(&b, "motor", Some(0), Some(1), DVec3::new(0.05, 0.05, 0.05), DVec3::new(0.2, 1.0, -0.4)).unwrap();
    let law = Gait::Sinusoid { amplitude: 0.6, omega: 4.0, phase: 0.0, offset: 0.0 };
    c.set_gait(0, law.clone());
    c.project(&mut b, 0.0).unwrap();
    let momentum = |b: &[Body]| b.iter().map(|x| x.velocity * x.mass()).sum::<DVec3>();
    let spin = |b: &[Body]| b.iter().map(|x| x.position.cross(x.velocity * x.mass()) + x.angular_momentum).sum::<DVec3>();
    let (p0, l0) = (momentum(&b), spin(&b));
    let dt = 1e-3;
    let (mut gait_err, mut axis) = (0.0_f64, 0.0_f64);
    for s in 0..3000 {
        step(&mut b, &mut c, dt, DVec3::ZERO, s as f64 * dt, true);
        let t = (s + 1) as f64 * dt;
        let rep = &c.reports(&b, t)[0];
        gait_err = gait_err.max((rep.angle - law.eval(t).0).abs());
        axis = axis.max(rep.residual_angle).max(rep.residual_length);
    }
    ((momentum(&b) - p0).length() / p0.length(), (spin(&b) - l0).length() / l0.length(), gait_err, axis)
}

#[test]
fn driven_revolute_joint_between_tumbling_bodies_keeps_momentum() {
    let (dp, dl, gait, axis) = tumbling_gait();
    println!("tumbling pair with a driven 3D hinge, 3 s: momentum {dp:.1e}, angular momentum {dl:.1e} (relative), gait error {gait:.1e} rad, residual {axis:.1e}");
    assert!(dp < 1e-12 && dl < 1e-10, "{dp:e} {dl:e}");
    assert!(gait < 1e-10 && axis < 1e-10, "{gait:e} {axis:e}");
}

#[test]
fn welded_spinning_bodies_turn_as_one() {
    // Two bodies welded, spun about a direction that is not a principal axis of the pair: the
    // pair is one rigid body, so its relative orientation stays, and torque-free it keeps its
    // angular momentum and, to second order in dt, its kinetic energy.
    let mut b = vec![
        free3("a", 1.0, [0.02, 0.03, 0.04], DVec3::new(-0.2, 0.0, 0.0), DQuat::IDENTITY),
        free3("b", 3.0, [0.05, 0.02, 0.06], DVec3::new(0.15, 0.05, 0.02), DQuat::from_rotation_y(0.4)),
    ];
    let w = DVec3::new(1.0, 2.0, 0.5);
    for body in &mut b {
        body.set_velocity(w.cross(body.position), w);
    }
    let mut c = Constraints::new();
    c.weld(&b, "glue", Some(0), Some(1), DVec3::ZERO).unwrap();
    c.project(&mut b, 0.0).unwrap();
    let rel0 = b[0].orientation.inverse() * b[1].orientation;
    let ke = |b: &[Body]| energy3(b, DVec3::ZERO);
    let spin = |b: &[Body]| b.iter().map(|x| x.position.cross(x.velocity * x.mass()) + x.angular_momentum).sum::<DVec3>();
    let run = |dt: f64| {
        let mut b = b.clone();
        let mut c = c.clone();
        let (e0, l0) = (ke(&b), spin(&b));
        let (mut de, mut bend) = (0.0_f64, 0.0_f64);
        for s in 0..(2.0 / dt) as usize {
            step(&mut b, &mut c, dt, DVec3::ZERO, s as f64 * dt, true);
            de = de.max((ke(&b) - e0).abs() / e0);
            let d = rel0.inverse() * (b[0].orientation.inverse() * b[1].orientation);
            bend = bend.max(2.0 * DVec3::new(d.x, d.y, d.z).length());
        }
        (de, bend, (spin(&b) - l0).length() / l0.length())
    };
    let (de1, bend1, dl1) = run(2e-3);
    let (de2, bend2, dl2) = run(1e-3);
    println!("welded spinning pair, 2 s: energy {de1:.2e} → {de2:.2e} (ratio {:.2}), relative turn {bend1:.1e} / {bend2:.1e} rad, angular momentum {dl1:.1e} / {dl2:.1e}", de1 / de2);
    assert!(bend1 < 1e-10 && bend2 < 1e-10);
    assert!(dl1 < 1e-10 && dl2 < 1e-10);
    assert!(de2 < 1e-6 && de1 / de2 > 3.5, "energy {de1:e} {de2:e}");
}

#[test]
fn slider_in_3d_accelerates_along_its_axis() {
    // A body on a slider to the world along n = (1, 1, 1)/√3 under gravity −g ẑ: it slides with
    // a = (g·n) n from rest, exactly ½ a t² for the midpoint kick, and does not turn.
    let g = DVec3::new(0.0, 0.0, -9.81);
    let n = DVec3::ONE.normalize();
    let mut b = vec![free3("block", 2.0, [0.1, 0.2, 0.3], DVec3::new(0.1, 0.2, 0.3), DQuat::from_rotation_z(0.2))];
    let mut c = Constraints::new();
    c.slider(&b, "rail", None, Some(0), DVec3::new(0.1, 0.2, 0.3), n).unwrap();
    c.project(&mut b, 0.0).unwrap();
    let (x0, q0) = (b[0].position, b[0].orientation);
    let dt = 1e-3;
    for s in 0..1000 {
        step(&mut b, &mut c, dt, g, s as f64 * dt, true);
    }
    let want = x0 + n * (0.5 * g.dot(n) * 1.0);
    let (off, tilt) = ((b[0].position - want).length(), b[0].orientation.angle_between(q0));
    println!("3D slider: {off:.1e} m from ½ (g·n) n t² after 1 s, turned {tilt:.1e} rad");
    assert!(off < 1e-10 && tilt < 1e-10);
}

#[test]
fn three_d_joint_refusals() {
    let b = vec![free3("c", 1.0, [1.0; 3], DVec3::ZERO, DQuat::IDENTITY), free("flat", 1.0, 1.0, DVec3::X, 0.0)];
    assert_eq!(Constraints::new().revolute(&b, "h", Some(0), Some(1), DVec3::X, DVec3::Z).unwrap_err(), JointError::NotPlanar("h".into()));
    assert_eq!(Constraints::new().revolute(&b, "h", None, Some(0), DVec3::X, DVec3::ZERO).unwrap_err(), JointError::BadAxis("h".into()));
    assert_eq!(Constraints::new().revolute(&b, "h", None, Some(0), DVec3::X, DVec3::NAN).unwrap_err(), JointError::BadAxis("h".into()));
}


#[test]
fn spring_in_3d_keeps_angular_momentum_about_its_anchor_and_energy_to_second_order() {
    // A 3D body on a spring from the world origin to a point off its centre, no gravity, started
    // stretched and spinning: the spring's force is central about the origin, so the angular
    // momentum about it (R × mV + L) is kept to round-off by the drift–kick–drift step, and the
    // energy ½mV² + ½Ω·L + ½k(ℓ − ℓ₀)² to second order in dt.
    let build = || {
        let mut b = vec![free3("bob", 2.0, [0.02, 0.05, 0.08], DVec3::new(0.3, 0.4, 0.5), turn())];
        b[0].set_velocity(DVec3::new(0.1, -0.2, 0.05), DVec3::new(0.4, 0.3, -0.6));
        let mut c = Constraints::new();
        c.spring(&b, "line", None, DVec3::ZERO, Some(0), DVec3::new(0.35, 0.4, 0.45), Some(0.5), 50.0, 0.0).unwrap();
        (b, c)
    };
    let spin = |b: &[Body]| b[0].position.cross(b[0].velocity * b[0].mass()) + b[0].angular_momentum;
    let run = |dt: f64| {
        let (mut b, mut c) = build();
        let energy = |b: &[Body], c: &mut Constraints| {
            let r = c.add_spring_forces(&mut b.to_vec());
            energy3(b, DVec3::ZERO) + 0.5 * 50.0 * r[0].extension * r[0].extension
        };
        let (e0, l0) = (energy(&b, &mut c), spin(&b));
        let (mut de, mut dl) = (0.0_f64, 0.0_f64);
        for s in 0..(3.0 / dt) as usize {
            step(&mut b, &mut c, dt, DVec3::ZERO, s as f64 * dt, false);
            de = de.max((energy(&b, &mut c) - e0).abs() / e0);
            dl = dl.max((spin(&b) - l0).length() / l0.length());
        }
        (de, dl)
    };
    let ((e1, l1), (e2, l2)) = (run(2e-3), run(1e-3));
    println!("3D spring: energy {e1:.2e} → {e2:.2e} (ratio {:.2}); angular momentum about the anchor {l1:.1e}, {l2:.1e}", e1 / e2);
    assert!(l1 < 1e-12 && l2 < 1e-12, "{l1:e} {l2:e}");
    assert!(e2 < 1e-4 && e1 / e2 > 3.5 && e1 / e2 < 4.5, "{e1:e} {e2:e}");
}
