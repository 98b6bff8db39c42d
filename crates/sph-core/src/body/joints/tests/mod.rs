//! Tests on a stand-alone drift–kick–drift loop (gravity, no fluid), as the engine steps bodies:
//! pendulum periods, energy order, drift, momentum, springs and reversibility here; each joint kind
//! and the solver's refusals in [`kinds`].

use super::*;
use crate::body::{Dynamics, Motion};
use glam::DQuat;
use std::f64::consts::{PI, TAU};

const G: DVec3 = DVec3::new(0.0, -9.81, 0.0);

fn free(name: &str, mass: f64, inertia: f64, center: DVec3, angle: f64) -> Body {
    let d = Dynamics::Free { mass, inertia: [inertia; 3], fixed_until: 0.0 };
    let mut b = Body::new(name.into(), d, 0, vec![], &[], center, true);
    b.orientation = DQuat::from_rotation_z(angle);
    b
}

/// One engine-like step: drift ½, springs + constrained kick, drift ½, projection (optional).
fn step(bodies: &mut [Body], c: &mut Constraints, dt: f64, g: DVec3, t: f64, project: bool) {
    for b in bodies.iter_mut() {
        b.drift(0.5 * dt, t + 0.5 * dt);
        b.force = DVec3::ZERO;
        b.torque = DVec3::ZERO;
    }
    c.add_spring_forces(bodies);
    c.solve_kick(bodies, dt, g, 1.0, t).unwrap();
    for b in bodies.iter_mut() {
        b.drift_back(0.5 * dt, t + dt);
    }
    if project {
        c.project(bodies, t + dt).unwrap();
    }
}

fn energy(bodies: &[Body], g: DVec3) -> f64 {
    bodies
        .iter()
        .map(|b| match b.dynamics {
            Dynamics::Free { mass, inertia, .. } => 0.5 * mass * b.velocity.length_squared() + 0.5 * inertia[2] * b.omega.z * b.omega.z - mass * g.dot(b.position),
            _ => 0.0,
        })
        .sum()
}

/// Double pendulum: rod 1 (L1, m1, centroidal I1) hinged to the world at the origin, rod 2
/// (L2, m2, I2) hinged at rod 1's end; angles from the downward vertical.
struct Pend {
    m: [f64; 2],
    l: [f64; 2],
    i: [f64; 2],
}

const PEND: Pend = Pend { m: [1.0, 0.5], l: [1.0, 0.8], i: [1.0 / 12.0, 0.5 * 0.64 / 12.0] };

fn down(th: f64) -> DVec3 {
    DVec3::new(th.sin(), -th.cos(), 0.0)
}

fn double_pendulum(th: [f64; 2], w: [f64; 2], rule: VelocityRule) -> (Vec<Body>, Constraints) {
    let p = &PEND;
    let elbow = down(th[0]) * p.l[0];
    let c1 = down(th[0]) * (0.5 * p.l[0]);
    let c2 = elbow + down(th[1]) * (0.5 * p.l[1]);
    let mut b = vec![free("rod1", p.m[0], p.i[0], c1, th[0]), free("rod2", p.m[1], p.i[1], c2, th[1])];
    let z = DVec3::Z;
    b[0].set_velocity((z * w[0]).cross(c1), z * w[0]);
    b[1].set_velocity((z * w[0]).cross(elbow) + (z * w[1]).cross(c2 - elbow), z * w[1]);
    let mut c = Constraints::new();
    c.rule = rule;
    c.hinge(&b, "pivot", None, Some(0), DVec3::ZERO).unwrap();
    c.hinge(&b, "elbow", Some(0), Some(1), elbow).unwrap();
    c.project(&mut b, 0.0).unwrap();
    (b, c)
}

/// Small-angle eigenfrequencies ω² and mode shapes of the double physical pendulum:
/// M q̈ + K q = 0, q = (θ1, θ2), M = [[m1 d1² + I1 + m2 L1², m2 L1 d2], [m2 L1 d2, m2 d2² + I2]],
/// K = diag((m1 d1 + m2 L1) g, m2 d2 g), d = L/2; det(K − ω² M) = 0.
fn modes(g: f64) -> [(f64, [f64; 2]); 2] {
    let p = &PEND;
    let d = [0.5 * p.l[0], 0.5 * p.l[1]];
    let m11 = p.m[0] * d[0] * d[0] + p.i[0] + p.m[1] * p.l[0] * p.l[0];
    let m12 = p.m[1] * p.l[0] * d[1];
    let m22 = p.m[1] * d[1] * d[1] + p.i[1];
    let k11 = (p.m[0] * d[0] + p.m[1] * p.l[0]) * g;
    let k22 = p.m[1] * d[1] * g;
    let (a, b, c) = (m11 * m22 - m12 * m12, -(k11 * m22 + k22 * m11), k11 * k22);
    let disc = (b * b - 4.0 * a * c).sqrt();
    [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)].map(|w2| {
        let v = [w2 * m12, k11 - w2 * m11];
        let n = v[0].hypot(v[1]);
        (w2, [v[0] / n, v[1] / n])
    })
}

/// Mean period from upward zero crossings of a sampled signal.
fn period(ts: &[f64], xs: &[f64]) -> (f64, usize) {
    let mut cross = Vec::new();
    for k in 1..xs.len() {
        if xs[k - 1] < 0.0 && xs[k] >= 0.0 {
            let s = xs[k - 1] / (xs[k - 1] - xs[k]);
            cross.push(ts[k - 1] + s * (ts[k] - ts[k - 1]));
        }
    }
    let n = cross.len();
    ((cross[n - 1] - cross[0]) / (n - 1) as f64, n - 1)
}

#[test]
fn double_pendulum_normal_mode_periods() {
    let dt = 1e-3;
    for (k, (w2, shape)) in modes(9.81).into_iter().enumerate() {
        let eps = 1e-3;
        let (mut b, mut c) = double_pendulum([eps * shape[0], eps * shape[1]], [0.0; 2], VelocityRule::Midpoint);
        let analytic = TAU / w2.sqrt();
        let steps = (12.0 * analytic / dt) as usize;
        let (mut ts, mut xs) = (vec![], vec![]);
        for s in 0..steps {
            step(&mut b, &mut c, dt, G, s as f64 * dt, true);
            ts.push((s + 1) as f64 * dt);
            xs.push(b[0].angle() * shape[0].signum());
        }
        let (measured, n) = period(&ts, &xs);
        let err = measured / analytic - 1.0;
        println!("double pendulum mode {k}: shape {shape:?}, analytic T = {analytic:.6} s, measured {measured:.6} s over {n} periods, error {err:+.2e} (dt {dt})");
        assert!(err.abs() < 5e-3);
    }
}

#[test]
fn physical_pendulum_period() {
    let (m, l, ic) = (1.0, 1.0, 1.0 / 12.0);
    let th = 1e-3;
    let mut b = vec![free("rod", m, ic, down(th) * 0.5 * l, th)];
    let mut c = Constraints::new();
    c.hinge(&b, "pivot", None, Some(0), DVec3::ZERO).unwrap();
    let analytic = TAU * ((ic + m * 0.25 * l * l) / (m * 9.81 * 0.5 * l)).sqrt();
    let dt = 1e-3;
    let (mut ts, mut xs) = (vec![], vec![]);
    for s in 0..(10.5 * analytic / dt) as usize {
        step(&mut b, &mut c, dt, G, s as f64 * dt, true);
        ts.push((s + 1) as f64 * dt);
        xs.push(b[0].angle());
    }
    let (measured, n) = period(&ts, &xs);
    let err = measured / analytic - 1.0;
    println!("physical pendulum: 2π sqrt(I_p/(m g d)) = {analytic:.6} s, measured {measured:.6} s over {n} periods, error {err:+.2e}");
    assert!(err.abs() < 5e-3);
}

/// Max |E − E0| / (m1 g L1) over 10 s of a double pendulum (θ = 0.8, −0.5), optionally with a
/// spring (k = 5 N/m, pre-stretched by 0.2 m) from rod 2's tip to a world point.
fn max_energy_error(dt: f64, rule: VelocityRule, project: bool, spring: bool) -> f64 {
    let (mut b, mut c) = double_pendulum([0.8, -0.5], [0.0, 1.0], rule);
    let tip = DVec3::new(0.8_f64.sin(), -0.8_f64.cos(), 0.0) * PEND.l[0] + down(-0.5) * PEND.l[1];
    let anchor = DVec3::new(1.5, -1.0, 0.0);
    let k = 5.0;
    if spring {
        c.spring(&b, "spring", Some(1), tip, None, anchor, Some((anchor - tip).length() - 0.2), k, 0.0).unwrap();
    }
    let total = |b: &mut [Body], c: &Constraints| {
        let pe: f64 = c.add_spring_forces(b).iter().map(|r| 0.5 * k * r.extension * r.extension).sum();
        energy(b, G) + pe
    };
    let e0 = total(&mut b, &c);
    let scale = PEND.m[0] * 9.81 * PEND.l[0];
    let steps = (10.0 / dt).round() as usize;
    let mut worst: f64 = 0.0;
    for s in 0..steps {
        step(&mut b, &mut c, dt, G, s as f64 * dt, project);
        worst = worst.max((total(&mut b, &c) - e0).abs() / scale);
    }
    worst
}

#[test]
fn energy_error_is_second_order() {
    for spring in [false, true] {
        for (rule, project) in [(VelocityRule::Midpoint, true), (VelocityRule::Midpoint, false), (VelocityRule::Endpoint, true)] {
            let e: Vec<f64> = [4e-3, 2e-3, 1e-3].iter().map(|&dt| max_energy_error(dt, rule, project, spring)).collect();
            println!(
                "energy, spring {spring}, {rule:?}, projection {project}: max |E - E0|/(m1 g L1) over 10 s at dt 4e-3, 2e-3, 1e-3: {:.3e} {:.3e} {:.3e}; ratios {:.2} {:.2}",
                e[0], e[1], e[2], e[0] / e[1], e[1] / e[2]
            );
            if rule == VelocityRule::Midpoint && (project || spring) {
                assert!(e[1] / e[2] >= 3.0 && e[0] / e[1] >= 3.0);
            }
            if rule == VelocityRule::Midpoint && !project && !spring {
                // Gravity alone is a linear potential: the midpoint kick conserves E to round-off.
                assert!(e[2] < 1e-12);
            }
        }
    }
}

#[test]
fn constraint_residual_after_1e5_steps() {
    for (rule, project) in [(VelocityRule::Midpoint, true), (VelocityRule::Endpoint, true), (VelocityRule::Midpoint, false), (VelocityRule::Endpoint, false)] {
        let (mut b, mut c) = double_pendulum([1.2, -0.7], [0.0, 2.0], rule);
        let dt = 1e-3;
        let mut worst: f64 = 0.0;
        for s in 0..100_000 {
            step(&mut b, &mut c, dt, G, s as f64 * dt, project);
            if s % 100 == 99 {
                for r in c.reports(&b, (s + 1) as f64 * dt) {
                    worst = worst.max(r.residual_length);
                }
            }
        }
        let end: f64 = c.reports(&b, 100.0).iter().map(|r| r.residual_length).fold(0.0, f64::max);
        // Body size: the rods' half-lengths (the hinge arms), 0.4 to 0.5 m.
        println!("residual {rule:?}, projection {project}: after 1e5 steps |p_a - p_b| = {end:.3e} m, max over run {worst:.3e} m (rod lengths 1 and 0.8 m)");
        if project {
            assert!(worst < 1e-8 * 0.4, "{worst}");
        }
    }
}

/// Two free bodies with a sinusoidal gait on their hinge, zero gravity: max |ΔP|, |ΔL| (about the
/// origin), max gait error, max joint torque, motor work over 20 s.
fn gait_run(project: bool) -> (f64, f64, f64, f64, f64, f64) {
    let mut b = vec![free("head", 2.0, 0.3, DVec3::ZERO, 0.2), free("tail", 1.0, 0.1, DVec3::new(1.0, 0.1, 0.0), -0.3)];
    b[0].set_velocity(DVec3::new(0.3, -0.1, 0.0), DVec3::new(0.0, 0.0, 0.5));
    b[1].set_velocity(DVec3::new(0.2, 0.4, 0.0), DVec3::new(0.0, 0.0, -1.0));
    let mut c = Constraints::new();
    let j = c.hinge(&b, "waist", Some(0), Some(1), DVec3::new(0.55, 0.05, 0.0)).unwrap();
    let (amp, om) = (0.4, 3.0);
    c.set_gait(j, Gait::Sinusoid { amplitude: amp, omega: om, phase: 0.0, offset: 0.0 });
    c.project(&mut b, 0.0).unwrap();
    let mom = |b: &[Body]| -> (DVec3, f64) {
        let p = b.iter().map(|x| x.velocity * x.mass()).sum::<DVec3>();
        let l = b.iter().map(|x| x.mass() * x.position.cross(x.velocity).z + x.angular_momentum.z).sum::<f64>();
        (p, l)
    };
    let (p0, l0) = mom(&b);
    let ke0 = energy(&b, DVec3::ZERO);
    let theta_ref = b[1].angle() - b[0].angle();
    let dt = 1e-3;
    let (mut dp, mut dl, mut dphi, mut tmax, mut work) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64, 0.0);
    for s in 0..20_000 {
        let t1 = (s + 1) as f64 * dt;
        step(&mut b, &mut c, dt, DVec3::ZERO, s as f64 * dt, project);
        let (p, l) = mom(&b);
        dp = dp.max((p - p0).length());
        dl = dl.max((l - l0).abs());
        let rel = b[1].angle() - b[0].angle() - theta_ref;
        dphi = dphi.max((super::wrap(rel - amp * (om * t1).sin())).abs());
        let r = &c.reports(&b, t1)[0];
        tmax = tmax.max(r.torque.z.abs());
        work += r.power * dt + r.projection_work;
    }
    let ke = |b: &[Body]| energy(b, DVec3::ZERO);
    (dp, dl, dphi, tmax, work, ke(&b) - ke0)
}

#[test]
fn gait_between_free_bodies_conserves_momentum() {
    for project in [true, false] {
        let (dp, dl, dphi, tmax, work, dke) = gait_run(project);
        println!("gait, projection {project}: 20000 steps of 1e-3 s, max |ΔP| = {dp:.3e} kg m/s, max |ΔL| = {dl:.3e} kg m²/s, max |θ_b - θ_a - θ_ref - φ| = {dphi:.3e} rad, max joint torque {tmax:.4} N m, motor work Σ (power dt + projection_work) = {work:.6e} J, kinetic energy change {dke:.6e} J");
        assert!(dp < 1e-12 && dl < 1e-12);
        if project {
            assert!(dphi < 1e-10 && (work - dke).abs() < 1e-6 * dke.abs());
        } else {
            assert!((work - dke).abs() < 1e-12);
        }
    }
}

fn spring_run(c_damp: f64) -> (f64, f64) {
    let (m, k, rest) = (2.0, 50.0, 0.8);
    let mut b = vec![free("float", m, 0.1, DVec3::new(1.0, 0.0, 0.0), 0.0)];
    let mut c = Constraints::new();
    c.spring(&b, "line", None, DVec3::ZERO, Some(0), DVec3::new(1.0, 0.0, 0.0), Some(rest), k, c_damp).unwrap();
    let dt = 1e-3;
    let (mut ts, mut xs) = (vec![], vec![]);
    for s in 0..20_000 {
        step(&mut b, &mut c, dt, DVec3::ZERO, s as f64 * dt, true);
        ts.push((s + 1) as f64 * dt);
        xs.push(b[0].position.x - rest);
    }
    let (t, _) = period(&ts, &xs);
    // Decay rate from the peaks: ln(A_first / A_last) / (t_last - t_first).
    let peaks: Vec<(f64, f64)> = (1..xs.len() - 1).filter(|&i| xs[i] > xs[i - 1] && xs[i] >= xs[i + 1] && xs[i] > 0.0).map(|i| (ts[i], xs[i])).collect();
    let (f, l) = (peaks[0], peaks[peaks.len().min(15) - 1]);
    (t, (f.1 / l.1).ln() / (l.0 - f.0))
}

#[test]
fn spring_mass_period_and_decay() {
    let (m, k): (f64, f64) = (2.0, 50.0);
    let (t, _) = spring_run(0.0);
    let analytic = TAU * (m / k).sqrt();
    println!("spring: 2π sqrt(m/k) = {analytic:.6} s, measured {t:.6} s, error {:+.2e}", t / analytic - 1.0);
    assert!((t / analytic - 1.0).abs() < 5e-3);
    let cd = 0.8;
    let (td, gamma) = spring_run(cd);
    let g_an = cd / (2.0 * m);
    let td_an = TAU / (k / m - g_an * g_an).sqrt();
    println!("damped spring: decay rate c/(2m) = {g_an:.6} 1/s, measured {gamma:.6} ({:+.2e}); period {td:.6} vs {td_an:.6} s", gamma / g_an - 1.0);
    assert!((gamma / g_an - 1.0).abs() < 1e-2);
    // The report: tension and dissipated power.
    let mut b = vec![free("float", m, 0.1, DVec3::new(1.0, 0.0, 0.0), 0.0)];
    b[0].set_velocity(DVec3::new(0.5, 0.0, 0.0), DVec3::ZERO);
    let mut c = Constraints::new();
    c.spring(&b, "line", None, DVec3::ZERO, Some(0), DVec3::new(1.0, 0.0, 0.0), Some(0.8), k, cd).unwrap();
    let r = c.add_spring_forces(&mut b).remove(0);
    assert!((r.extension - 0.2).abs() < 1e-12 && (r.tension - (k * 0.2 + cd * 0.5)).abs() < 1e-12 && (r.dissipated - cd * 0.25).abs() < 1e-12);
    assert!((b[0].force.x + r.tension).abs() < 1e-12, "pulls the body back towards the anchor");
}

/// Max |Δx|, |Δθ| after n steps forward, velocities flipped, n steps back (10 s each way).
fn reversal(rule: VelocityRule, project: bool, dt: f64) -> f64 {
    let (mut b, mut c) = double_pendulum([0.8, -0.5], [0.0, 1.0], rule);
    let start: Vec<(DVec3, f64)> = b.iter().map(|x| (x.position, x.angle())).collect();
    let n = (10.0 / dt).round() as usize;
    for s in 0..n {
        step(&mut b, &mut c, dt, G, s as f64 * dt, project);
    }
    for x in b.iter_mut() {
        x.velocity = -x.velocity;
        x.omega = -x.omega;
        x.angular_momentum = -x.angular_momentum;
    }
    for s in 0..n {
        step(&mut b, &mut c, dt, G, (n + s) as f64 * dt, project);
    }
    b.iter().zip(&start).map(|(x, (p, a))| (x.position - *p).length().max((x.angle() - a).abs())).fold(0.0, f64::max)
}

#[test]
fn reversibility() {
    for (rule, project) in [(VelocityRule::Midpoint, false), (VelocityRule::Midpoint, true), (VelocityRule::Endpoint, false), (VelocityRule::Endpoint, true)] {
        for dt in [1e-3, 5e-4] {
            let e = reversal(rule, project, dt);
            println!("reversal, {rule:?}, projection {project}, dt {dt}: 10 s forward, flip, 10 s back: max |Δx|, |Δθ| = {e:.3e}");
            if rule == VelocityRule::Midpoint && !project {
                assert!(e < 1e-9);
            }
        }
    }
}

mod kinds;
mod spatial;
