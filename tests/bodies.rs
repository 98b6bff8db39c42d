//! Rigid bodies (Monaghan §4.1; Monaghan & Kajtar 2009), pressure-coupled unless a test says otherwise: Archimedes,
//! momentum conservation with the fluid, the added-mass start of a released cylinder, contact with
//! the floor, and a prescribed piston against linear wave-maker theory. CI resolution; the
//! full-resolution runs are in validation/bodies.md.

mod common;
use common::*;
use sph_core::simulation::BodyState;
use sph_core::Simulation;

/// A tank of still water (fixed wall particles) with one body; `body` is the [[body]] table body.
fn tank(width: f64, depth: f64, dx: f64, body: &str, extra: &str) -> String {
    format!(
        r#"
[simulation]
dimension = 2
dx = {dx}
h_over_dx = 2.0
end_time = 10.0
gravity = [0.0, -9.81]
artificial_viscosity = 0.05
density_diffusion = {{ model = "fourtakas2019", delta = 0.1 }}
{extra}

[[fluid]]
name = "water"
density = 1000.0

[[fill]]
box = {{ min = [0.0, 0.0], max = [{width}, {depth}] }}

[[boundary]]
model = "dynamic_particles"
box = {{ min = [0.0, 0.0], max = [{width}, {top}] }}
open = ["top"]

[[body]]
name = "b"
{body}
"#,
        top = depth + 0.4
    )
}

fn body(sim: &Simulation) -> BodyState {
    sim.bodies().remove(0)
}

/// Free-surface height away from the body: median over columns with |x - x_body| > `clear` of the
/// highest fluid particle, plus dx/2.
fn water_level(sim: &Simulation, x_body: f64, clear: f64, dx: f64) -> f64 {
    let f = sim.frame();
    let mut tops: std::collections::BTreeMap<i64, f64> = Default::default();
    for p in fluid_positions(&f) {
        if (p[0] - x_body).abs() > clear && p[0] > 2.0 * dx {
            let t = tops.entry((p[0] / dx).floor() as i64).or_insert(f64::MIN);
            *t = t.max(p[1]);
        }
    }
    let mut v: Vec<f64> = tops.values().cloned().collect();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2] + 0.5 * dx
}

/// Mean draft (water level minus the body's lowest point) over the sample times.
fn mean_draft(sim: &mut Simulation, times: &[f64], half_height: f64, clear: f64, dx: f64) -> f64 {
    let mut sum = 0.0;
    for &t in times {
        advance(sim, t);
        let b = body(sim);
        let level = water_level(sim, b.position[0], clear, dx);
        let draft = level - (b.position[1] - half_height);
        println!("t = {t}: level {level:.4} m, centre {:.4} m, draft {draft:.4} m, angle {:.4}", b.position[1], b.angle);
        sum += draft;
    }
    sum / times.len() as f64
}

/// Archimedes (issue: within 3%): a box of density ratio 0.5 floats with draft 0.5 × height.
#[test]
fn floating_box_settles_to_the_archimedes_draft() {
    let dx = 0.02;
    let mut sim = case("floating_box_2d", &["simulation.dx=0.02"]);
    let draft = mean_draft(&mut sim, &[1.5, 1.6, 1.7, 1.8, 1.9, 2.0], 0.1, 0.3, dx);
    let err = draft / 0.1 - 1.0;
    println!("box: mean draft {draft:.4} m vs 0.1 m: {:+.2}%", 100.0 * err);
    assert!(err.abs() < 0.03, "draft error {:.2}%", 100.0 * err);
}

/// Archimedes for a cylinder: at density ratio 0.5 half of it is submerged, draft = radius.
#[test]
fn floating_cylinder_settles_to_the_archimedes_draft() {
    let dx = 0.02;
    let text = tank(
        1.2,
        0.5,
        dx,
        "circle = { center = [0.6, 0.5], radius = 0.15 }\ndensity = 500.0\nfixed_until = 0.3",
        "damping = { until = 1.0, time_scale = 0.1 }",
    );
    let mut sim = scene(&text, &[]);
    let draft = mean_draft(&mut sim, &[1.5, 1.6, 1.7, 1.8, 1.9, 2.0], 0.15, 0.3, dx);
    let err = draft / 0.15 - 1.0;
    println!("cylinder: mean draft {draft:.4} m vs 0.15 m: {:+.2}%", 100.0 * err);
    assert!(err.abs() < 0.03, "draft error {:.2}%", 100.0 * err);
}

/// Submerged cylinder (R = 0.12 m, density `density`) held in a 1.92 m × 1.44 m tank of sound speed
/// `c0`; the water settles (relaxation until 1 s) and `fixed_until` then releases it.
fn submerged_cylinder(density: f64, dx: f64, c0: f64) -> Simulation {
    let body = format!("circle = {{ center = [0.96, 0.72], radius = 0.12 }}\ndensity = {density}\nfixed_until = 1.0");
    let text = tank(1.92, 1.44, dx, &body, "damping = { until = 1.0, time_scale = 0.1 }");
    scene(&text, &[&format!("fluid[0].sound_speed={c0}")])
}

const RHO_G_A: f64 = 1000.0 * 9.81 * std::f64::consts::PI * 0.12 * 0.12;

/// Buoyancy of a held, fully submerged body equals ρ_f g A (PHYSICS_REFERENCE §3.3: "expect a few %
/// error"): within 3% once the water has settled (measured -0.6% at R/dx = 6: the body's lattice
/// volume is 1.0% below πR², the water at its depth 0.44% denser than ρ₀ at c₀ = 40 m/s).
///
/// A body of the fluid's density released there stays put: drift below 1% of its diameter over
/// 1 s free (the issue). Its mass is density × its lattice volume (the fluid it displaces), and the
/// water is given c₀ = 80 m/s, which compresses it by p/(ρ₀c₀²) = 0.11% at the body's depth
/// (at 40 m/s, 0.44%, enough to lift a body of density ρ₀ by 1.2% of D in that second).
/// Measured 0.26% (0.61 mm); with h = 1.3 dx it drifted 2.1-5.6%, with h = 1.7 dx 3.7% (validation/bodies.md).
#[test]
fn submerged_body_feels_archimedes_and_a_neutral_one_stays_put() {
    let mut held = submerged_cylinder(500.0, 0.02, 40.0);
    advance(&mut held, 1.0);
    let f = body(&held).force[1] / RHO_G_A;
    println!("held buoyancy {f:.4} ρgA");
    assert!((f - 1.0).abs() < 0.03, "buoyancy {f:.4} ρ g A");

    let mut sim = submerged_cylinder(1000.0, 0.02, 80.0);
    advance(&mut sim, 1.0);
    let start = body(&sim).position;
    let mut worst: f64 = 0.0;
    for t in [1.25, 1.5, 1.75, 2.0] {
        advance(&mut sim, t);
        let b = body(&sim);
        let drift = ((b.position[0] - start[0]).powi(2) + (b.position[1] - start[1]).powi(2)).sqrt();
        println!("t = {t}: drift {:.3} mm ({:.2}% of the diameter)", 1e3 * drift, 100.0 * drift / 0.24);
        worst = worst.max(drift);
    }
    assert!(worst < 0.01 * 0.24, "drift {:.2} mm exceeds 1% of the diameter", 1e3 * worst);
}

/// A body twice as dense as water sinks and comes to rest on the floor, not through it.
#[test]
fn dense_body_sinks_and_rests_on_the_floor() {
    let text = tank(1.0, 0.6, 0.02, "circle = { center = [0.5, 0.35], radius = 0.08 }\ndensity = 2000.0", "");
    let mut sim = scene(&text, &[]);
    let mut lowest = f64::MAX;
    for k in 1..=30 {
        advance(&mut sim, 0.1 * k as f64);
        lowest = lowest.min(body(&sim).position[1] - 0.08);
    }
    let b = body(&sim);
    let speed = (b.velocity[0].powi(2) + b.velocity[1].powi(2)).sqrt();
    println!("bottom at rest {:.4} m, lowest {lowest:.4} m, speed {speed:.4} m/s", b.position[1] - 0.08);
    // The floor's surface is y = 0; the body's particles are inset below its surface by about a dx,
    // so "through the floor" means its surface below -dx. At rest: below 1% of √(g R) ≈ 0.009 m/s.
    assert!(b.position[1] - 0.08 < 0.05, "the body did not sink");
    assert!(lowest > -0.02, "the body went through the floor (bottom at {lowest:.4} m)");
    assert!(speed < 0.01, "not at rest: {speed:.4} m/s");
}

/// Σ m v of the fluid plus M V of the (first) body, 3 components.
fn momentum(sim: &Simulation) -> [f64; 3] {
    let f = sim.frame();
    let d = f.dimension;
    let b = body(sim);
    let mut p = [0, 1, 2].map(|a| b.mass * b.velocity[a]);
    for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
        for (a, pa) in p.iter_mut().enumerate().take(d) {
            *pa += f.mass[i] * f.velocity[d * i + a];
        }
    }
    p
}

/// Fluid + body linear momentum is conserved (issue: relative 1e-8) in a closed, gravity-free
/// periodic box where a uniform stream pushes a free cylinder, with either coupling.
#[test]
fn fluid_and_body_momentum_is_conserved() {
    for coupling in ["pressure", "boundary_force"] {
        momentum_is_conserved(coupling);
    }
}

fn momentum_is_conserved(coupling: &str) {
    let text = r#"
[simulation]
dimension = 2
dx = 0.02
end_time = 1.0
dt = 0.0002
periodic = [true, true]
domain = { min = [0.0, 0.0], max = [0.6, 0.6] }

[[fluid]]
name = "water"
density = 1000.0
sound_speed = 10.0

[[fill]]
box = { min = [0.0, 0.0], max = [0.6, 0.6] }
velocity = [0.5, 0.1]

[[body]]
name = "c"
circle = { center = [0.3, 0.3], radius = 0.08 }
density = 800.0
"#;
    let text = format!("{text}coupling = \"{coupling}\"\n");
    let mut sim = scene(&text, &[]);
    let p0 = momentum(&sim);
    let scale = (p0[0].powi(2) + p0[1].powi(2)).sqrt();
    for _ in 0..500 {
        sim.step_toward(1.0).unwrap();
    }
    let p1 = momentum(&sim);
    let v = body(&sim).velocity;
    let rel = ((p1[0] - p0[0]).powi(2) + (p1[1] - p0[1]).powi(2)).sqrt() / scale;
    println!("{coupling}: body velocity {v:?}; momentum change {rel:.3e} of |P|");
    assert!(v[0] > 0.05, "the stream did not push the body");
    assert!(rel < 1e-8, "momentum drift {rel:.3e}");
}

/// Added mass: released from rest deep in still water, a cylinder of density ratio 0.5 should start
/// with a = g (ρf - ρc)/(ρf + ρc) = g/3 (2D added-mass coefficient 1) — within 5% (the issue). The
/// tank is 16 radii wide and 12 deep with the cylinder in its middle, so walls, floor and free surface
/// change the added mass by about 1%. "Starts with": a is the least-squares slope of v = a t over the
/// first 16 ms (samples every 4 ms; 5 acoustic times R/c₀, enough for the pressure field to form
/// around the body; the body moves 0.02 dx), at R/dx = 12: measured +1.8% (C_m = 0.98 from the force
/// the held body feels and its mass, a = (F - M g)/(M + C_m ρ_f A)); validation/bodies.md has R/dx
/// 6 and 12. Afterwards the acceleration falls (to ~0.7 g/3 by 0.12 s): the SPH particle lattice
/// under the ambient pressure behaves like an elastic solid for displacements below a dx (its shear
/// stiffness grows with the pressure: a 20 kPa background pressure makes the fall much faster, a
/// shallower cylinder falls less), which this test deliberately stays before.
#[test]
fn released_cylinder_starts_with_the_added_mass_acceleration() {
    let mut sim = submerged_cylinder(500.0, 0.01, 40.0);
    advance(&mut sim, 1.0);
    let (held, mass) = (body(&sim).force[1], body(&sim).mass);
    let (mut tv, mut tt) = (0.0, 0.0);
    for k in 1..=4 {
        let t = 0.004 * k as f64;
        advance(&mut sim, 1.0 + t);
        tv += t * body(&sim).velocity[1];
        tt += t * t;
    }
    let a = tv / tt;
    let expected = 9.81 / 3.0;
    let cm = ((held - mass * 9.81) / a - mass) / (RHO_G_A / 9.81);
    println!("initial acceleration {a:.4} m/s² vs g/3 = {expected:.4} ({:+.2}%); held force {:.4} ρgA, so C_m = {cm:.3}", 100.0 * (a / expected - 1.0), held / RHO_G_A);
    assert!((a / expected - 1.0).abs() < 0.05, "a = {a:.4} m/s²");
    assert!((cm - 1.0).abs() < 0.05, "added-mass coefficient {cm:.3}");
}

/// Monaghan's figure 1: the buoyant cylinder rises from near the floor, reaches the free surface and
/// breaks through it (its centre rises above the still water level, 1.0 m), and never leaves the basin.
/// The rise against time at finer resolution, with the added-mass/drag reference, is in
/// validation/bodies.md.
#[test]
fn buoyant_cylinder_rises_through_the_free_surface() {
    let mut sim = case("buoyant_cylinder_2d", &["simulation.dx=0.02"]);
    let (mut highest, mut t_surface) = (f64::MIN, f64::NAN);
    for k in 1..=80 {
        let t = 0.025 * k as f64;
        advance(&mut sim, t);
        let y = body(&sim).position[1];
        if y + 0.1 >= 1.0 && t_surface.is_nan() {
            t_surface = t;
        }
        highest = highest.max(y);
    }
    println!("top reaches the still surface at t = {t_surface} s; highest centre {highest:.3} m");
    assert!(t_surface < 1.6, "the cylinder did not reach the surface by 1.6 s");
    assert!(highest > 1.0, "its centre stayed below the still surface (highest {highest:.3} m)");
}

/// Surface elevation at x: mean height of the three highest fluid particles within 1.5 dx of x, plus
/// dx/2, minus the still depth (the single highest particle within dx/2 swung by ±15% between
/// periods).
fn elevation(sim: &Simulation, x: f64, dx: f64, depth: f64) -> f64 {
    let f = sim.frame();
    let mut ys: Vec<f64> = fluid_positions(&f).iter().filter(|p| (p[0] - x).abs() < 1.5 * dx).map(|p| p[1]).collect();
    ys.sort_by(f64::total_cmp);
    ys[ys.len() - 3..].iter().sum::<f64>() / 3.0 + 0.5 * dx - depth
}

/// A piston wave maker: the piston follows x = (S/2) sin(2πt/T) exactly (to round-off), and the wave
/// at x = 1 m (4 depths out, clear of the piston's evanescent modes) has the height of Biesel's
/// transfer function H/S = 2(cosh 2kd - 1)/(sinh 2kd + 2kd) within 10% (the issue). H is twice the
/// first-harmonic amplitude of the elevation over t = 2-4 s (two whole periods after the start-up
/// front has passed, before the reflection from the far wall returns at 5.4 s): the linear theory's
/// quantity. Crest-to-trough heights per period also carry the bound second harmonic and particle
/// noise (they spread over 0.045-0.056 m between periods). Measured -5.0% (dx = 12.5 mm, h = 2 dx;
/// validation/bodies.md has the whole flume); with h = 1.3 dx the wave was 20% low, not for want of
/// resolution (28% low at dx/1.5).
#[test]
fn piston_follows_its_law_and_makes_the_biesel_wave_height() {
    let (d, period, stroke, dx) = (0.25, 1.0, 0.04, 0.0125);
    let mut sim = case("wave_maker_2d", &[]);
    let x0 = body(&sim).position[0];
    let (mut worst, mut first, mut gauge) = (0.0f64, (0.0, 0.0), (0.0, 0.0));
    let (mut n, mut k) = (0, 0);
    let omega = std::f64::consts::TAU / period;
    while sim.time() < 4.0 - 1e-9 {
        k += 1;
        let t = 0.02 * k as f64;
        advance(&mut sim, t);
        let b = body(&sim);
        let law = x0 + 0.5 * stroke * (omega * t).sin();
        worst = worst.max((b.position[0] - law).abs());
        if t > 2.0 + 1e-9 {
            let eta = elevation(&sim, 1.0, dx, d);
            first = (first.0 + eta * (omega * t).cos(), first.1 + eta * (omega * t).sin());
            // The case's wave gauge at x = 1 m (gauges.csv column x1_0_elevation).
            let g = sim.sample_gauges()[1][0] - d;
            gauge = (gauge.0 + g * (omega * t).cos(), gauge.1 + g * (omega * t).sin());
            n += 1;
        }
    }
    // First harmonic over whole periods: amplitude = 2 |Σ η e^{-iωt}| / n.
    let h = 2.0 * 2.0 * (first.0 * first.0 + first.1 * first.1).sqrt() / n as f64;
    let h_gauge = 2.0 * 2.0 * (gauge.0 * gauge.0 + gauge.1 * gauge.1).sqrt() / n as f64;
    // Linear dispersion ω² = g k tanh(kd) by Newton's method, then Biesel.
    let mut kw = omega * omega / 9.81;
    for _ in 0..50 {
        let f = 9.81 * kw * (kw * d).tanh() - omega * omega;
        let df = 9.81 * ((kw * d).tanh() + kw * d / (kw * d).cosh().powi(2));
        kw -= f / df;
    }
    let kd2 = 2.0 * kw * d;
    let h_theory = stroke * 2.0 * (kd2.cosh() - 1.0) / (kd2.sinh() + kd2);
    println!("piston error {worst:.2e} m; kd = {:.3}; H = {h:.4} m vs Biesel {h_theory:.4} m ({:+.1}%) from {n} samples", kw * d, 100.0 * (h / h_theory - 1.0));
    assert!(worst < 1e-9, "the piston left its law by {worst:.3e} m");
    assert!((h / h_theory - 1.0).abs() < 0.10, "H = {h:.4} m vs {h_theory:.4} m");
    // The wave gauge (the kernel-smoothed surface, gauge.rs) reads the same wave: its first
    // harmonic within 10% of Biesel and within 5% of the particles' elevation above (measured
    // -6.0% and -1.1%).
    println!("wave gauge at x = 1 m: H = {h_gauge:.4} m ({:+.1}% of Biesel, {:+.1}% of the particles' H)", 100.0 * (h_gauge / h_theory - 1.0), 100.0 * (h_gauge / h - 1.0));
    assert!((h_gauge / h_theory - 1.0).abs() < 0.10, "gauge H = {h_gauge:.4} m vs {h_theory:.4} m");
    assert!((h_gauge / h - 1.0).abs() < 0.05, "gauge H = {h_gauge:.4} m vs particles' {h:.4} m");
}

/// Bad body tables are rejected naming the key.
#[test]
fn bad_bodies_name_their_key() {
    let base = tank(1.0, 0.5, 0.02, "BODY", "");
    for (body, key) in [
        ("circle = { center = [0.5, 0.4], radius = 0.1 }", "body[0]"),
        ("circle = { center = [0.5, 0.4], radius = 0.1 }\ndensity = 500.0\nmotion = { type = \"ramp\", end = 1.0 }", "body[0].motion"),
        ("circle = { center = [0.5, 0.4], radius = 0.1 }\nbox = { min = [0, 0], max = [1, 1] }\ndensity = 5.0", "body[0]"),
        ("sphere = { center = [0.5, 0.4, 0.0], radius = 0.1 }\ndensity = 5.0", "body[0].sphere"),
        ("circle = { center = [0.5, 0.4], radius = 0.01 }\ndensity = 500.0", "body[0]"),
        ("circle = { center = [0.5, 0.4], radius = 0.01 }\ndensity = 500.0\ncoupling = \"boundary_force\"", "body[0].offset"),
        ("circle = { center = [0.5, 0.4], radius = 0.1 }\ndensity = 500.0\noffset = 0.01", "body[0].offset"),
        ("circle = { center = [0.5, 0.4], radius = 0.1 }\ndensity = 500.0\ncoupling = \"glue\"", "body[0].coupling"),
        ("box = { min = [0.4, 0.3], max = [0.6, 0.5] }\nmotion = { type = \"sinusoid\", period = 0.0 }", "body[0].motion.period"),
        ("box = { min = [0.4, 0.3], max = [0.6, 0.5] }\nmotion = { type = \"table\", time = [0.0, 0.0] }", "body[0].motion.time"),
    ] {
        let text = base.replace("BODY", body);
        match Simulation::from_toml_str(&text, "t.toml", &[]) {
            Ok(_) => panic!("accepted: {body}"),
            Err(e) => assert_eq!(e.key, key, "{body}: {e}"),
        }
    }
}

/// The same conservation in 3D: a sheared stream pushes a sphere; linear momentum to 1e-8.
#[test]
fn fluid_and_sphere_momentum_is_conserved_in_3d() {
    let text = r#"
[simulation]
dimension = 3
dx = 0.025
end_time = 1.0
dt = 0.0005
periodic = [true, true, true]
domain = { min = [0.0, 0.0, 0.0], max = [0.3, 0.3, 0.3] }

[[fluid]]
name = "water"
density = 1000.0
sound_speed = 10.0

[[fill]]
box = { min = [0.0, 0.0, 0.0], max = [0.3, 0.3, 0.3] }
velocity = ["0.5*sin(2*pi*y/0.3)", "0.0", "0.1"]

[[body]]
name = "s"
sphere = { center = [0.15, 0.12, 0.15], radius = 0.06 }
density = 700.0
"#;
    let mut sim = scene(text, &[]);
    let p0 = momentum(&sim);
    let scale = sim.frame().mass.iter().sum::<f64>() * 0.5;
    for _ in 0..100 {
        sim.step_toward(1.0).unwrap();
    }
    let p1 = momentum(&sim);
    let b = body(&sim);
    let rel = (0..3).map(|a| (p1[a] - p0[a]).powi(2)).sum::<f64>().sqrt() / scale;
    println!("sphere v {:?} ω {:?}; momentum change {rel:.3e} of M|v|", b.velocity, b.angular_velocity);
    assert!(b.velocity[0] > 0.05, "the stream did not push the sphere");
    assert!(rel < 1e-8, "momentum drift {rel:.3e}");
}

/// A pressure-coupled body with h < 2 dx gets a warning naming `simulation.h_over_dx` (run.json,
/// the CLI's summary, Python's RuntimeWarning); at h = 2 dx, or with boundary force particles, none.
#[test]
fn pressure_bodies_below_h_2dx_are_warned_about() {
    let body = "circle = { center = [0.5, 0.3], radius = 0.1 }\ndensity = 500.0";
    let warned = |coupling: &str, h_over_dx: f64| {
        let text = tank(1.0, 0.5, 0.02, &format!("{body}\ncoupling = \"{coupling}\""), "");
        let sim = scene(&text, &[&format!("simulation.h_over_dx={h_over_dx}")]);
        sim.warnings().iter().any(|w| w.contains("simulation.h_over_dx"))
    };
    assert!(warned("pressure", 1.3));
    assert!(!warned("pressure", 2.0));
    assert!(!warned("boundary_force", 1.3));
}

/// The force on a body is the fluid's from the first evaluation on: a held cylinder in settled-looking
/// water reports an upward force before any step (bodies.csv's t = 0 row).
#[test]
fn body_force_is_reported_before_the_first_step() {
    let sim = submerged_cylinder(500.0, 0.02, 40.0);
    let f = body(&sim).force[1] / RHO_G_A;
    println!("force at t = 0: {f:.4} ρgA");
    assert!(f > 0.5, "force at t = 0 is {f:.4} ρgA");
}
