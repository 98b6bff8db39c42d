//! Stability at the extremes (issue 5, part 3). Every run here either stays within a stated
//! accuracy or is stopped by the stability guard with a clear message (step, time, particle,
//! quantity); never a panic, never a non-finite value in a written frame.
//!
//! The fast cases run in CI (`cargo test --release --test stability`); the long ones are
//! `#[ignore]`d and run by `validation/stability/run.sh` (`-- --ignored --nocapture`), which
//! prints the table committed as `validation/stability.md`.

mod common;
use common::*;
use common::guarded::*;
use sph_core::world::DtLimit;
use sph_core::{Frame, Simulation, DENSITY_WARNING};

const KERNELS: [&str; 5] = ["wendland_c2", "wendland_c4", "cubic_spline", "quintic_spline", "gaussian"];

/// Dam-break surge front: the largest x of fluid within 2 dx of the floor.
fn front(f: &Frame, dx: f64) -> f64 {
    fluid_positions(f).iter().filter(|p| p[1] < 2.0 * dx).map(|p| p[0]).fold(0.0, f64::max)
}

/// A dam break (Martin & Moyce column a × 2a in a 4a-wide tank) of column width `a` [m] with
/// `n` particles across it; everything that has a length or time unit is scaled with `a`, so the
/// scene is dynamically similar at any `a` (Froude number, Mach number, Reynolds number, K/(gH)).
fn dam_break(a: f64, n: usize, kernel: &str, cfl: f64, extra: &[&str]) -> Simulation {
    let g = 9.81;
    let dx = a / n as f64;
    // The case's c0 = 10 × 4 m/s at a = 0.146 m, i.e. c0 = 33.4 √(g a); ν = 1e-6 m²/s at a = 0.146.
    let reference_speed = 4.0 / (g * 0.146f64).sqrt() * (g * a).sqrt();
    let nu = 1e-6 * (a / 0.146f64).powf(1.5);
    let text = format!(
        "[simulation]\ndimension = 2\ndx = {dx:e}\nh_over_dx = 1.3\nkernel = \"{kernel}\"\nend_time = {t:e}\n\
         output_interval = {t:e}\ncfl = {cfl}\ngravity = [0.0, -9.81]\n\
         density_diffusion = {{ model = \"fourtakas2019\", delta = 0.1 }}\nartificial_viscosity = 0.02\n\
         [[fluid]]\nname = \"water\"\ndensity = 1000.0\nviscosity = {nu:e}\nreference_speed = {reference_speed:e}\n\
         [[fill]]\nbox = {{ min = [0.0, 0.0], max = [{a:e}, {a2:e}] }}\n\
         [[boundary]]\nbox = {{ min = [0.0, 0.0], max = [{a4:e}, {a8:e}] }}\nopen = [\"top\"]\n",
        t = 3.0 * (a / g).sqrt(),
        a2 = 2.0 * a,
        a4 = 4.0 * a,
        a8 = 8.0 * a,
    );
    scene(&text, extra)
}

/// Run a dam break to the dimensionless times `ts` (T = t √(g/a)) and return the fronts Z/a there,
/// or the guard's message.
fn dam_break_fronts(a: f64, n: usize, kernel: &str, cfl: f64, ts: &[f64], name: &str) -> Result<Vec<f64>, String> {
    dam_break_run(a, n, kernel, cfl, &[], ts, name).map(|(z, _)| z)
}

/// As [`dam_break_fronts`], with overrides; also returns the mean dt over h/c0 (the effective
/// acoustic CFL number the run achieved).
fn dam_break_run(a: f64, n: usize, kernel: &str, cfl: f64, extra: &[&str], ts: &[f64], name: &str) -> Result<(Vec<f64>, f64), String> {
    let mut sim = dam_break(a, n, kernel, cfl, extra);
    let (h, c0) = sph_core::with_world!(&sim.world, |w| (w.physics.h, w.physics.c0_max()));
    let dx = a / n as f64;
    let mut z = Vec::new();
    for &tt in ts {
        sim.output_interval = 1e9; // one frame (t = 0) is enough for the finiteness check here
        match drive(&mut sim, tt * (a / 9.81).sqrt(), name) {
            Outcome::Completed => z.push(front(&sim.frame(), dx) / a),
            Outcome::Stopped(m) => return Err(m),
        }
    }
    Ok((z, sim.time() / sim.steps() as f64 / (h / c0)))
}

// ---------------------------------------------------------------------------------------------
// CFL factor: swept upward. CI checks the default (0.2) and the largest allowed (1.0) for every
// kernel; the full sweep (and beyond 1 with a fixed dt) is `cfl_sweep_full` below.

/// Stable means: completed, and the front at T = 1, 2 within 3% of a (Z/a within 0.03) of a run
/// at CFL 0.1 with the same kernel (the dt-converged answer: 0.1 and 0.2 agree to < 0.1% of a).
/// 3% of a is ~1/3 of the scatter between the experiments themselves.
const CFL_FRONT_TOL: f64 = 0.03;

/// The outcome at an acoustic CFL number `cfl`: through `simulation.cfl` up to 1 (the largest a
/// scene may set), beyond through the equivalent fixed `simulation.dt = cfl·h/c0`.
fn cfl_outcome(kernel: &str, cfl: f64, reference: &[f64]) -> (&'static str, String) {
    let ts = [1.0, 2.0];
    let name = format!("cfl-{kernel}-{cfl}");
    let r = if cfl <= 1.0 {
        dam_break_run(0.146, 10, kernel, cfl, &[], &ts, &name)
    } else {
        let probe = dam_break(0.146, 10, kernel, 0.2, &[]);
        let (h, c0) = sph_core::with_world!(&probe.world, |w| (w.physics.h, w.physics.c0_max()));
        dam_break_run(0.146, 10, kernel, 1.0, &[&format!("simulation.dt={:e}", cfl * h / c0)], &ts, &name)
    };
    match r {
        Err(m) => ("stopped by guard", m),
        Ok((z, eff)) => {
            let dev = z.iter().zip(reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            let verdict = if dev < CFL_FRONT_TOL { "stable" } else { "inaccurate" };
            (verdict, format!("Z/a at T=1,2: {:.3}, {:.3}; deviation from CFL 0.1: {:.4}; mean dt = {eff:.3} h/c0", z[0], z[1], dev))
        }
    }
}

#[test]
fn cfl_default_is_stable_and_largest_allowed_is_stable_or_stopped_for_every_kernel() {
    for kernel in KERNELS {
        let reference = dam_break_fronts(0.146, 10, kernel, 0.1, &[1.0, 2.0], "cfl-ref").expect("CFL 0.1 must be stable");
        let (v, m) = cfl_outcome(kernel, 0.2, &reference);
        println!("{kernel} CFL 0.2: {v}: {m}");
        assert_eq!(v, "stable", "{kernel}: the default CFL 0.2 must be stable and accurate: {m}");
        // 1.0 (the largest a scene may set): either accurate or stopped by the guard (drive()
        // has checked the message and that no frame holds a non-finite value).
        let (v, m) = cfl_outcome(kernel, 1.0, &reference);
        println!("{kernel} CFL 1.0: {v}: {m}");
        assert_ne!(v, "inaccurate", "{kernel}: CFL 1.0 completed but left the stated accuracy without the guard noticing: {m}");
    }
}

#[test]
#[ignore = "long: validation/stability/run.sh"]
fn cfl_sweep_full() {
    let cfls = [0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.5, 3.0];
    println!("| kernel | largest stable CFL (h/c0 units) | first failure |");
    println!("|---|---|---|");
    for kernel in KERNELS {
        let reference = dam_break_fronts(0.146, 10, kernel, 0.1, &[1.0, 2.0], "cfl-ref").expect("CFL 0.1 must be stable");
        let mut largest = 0.1;
        let mut first_failure = String::from("none up to 3.0");
        for &c in &cfls {
            let (v, m) = cfl_outcome(kernel, c, &reference);
            eprintln!("{kernel} {c}: {v}: {m}");
            if v != "stable" {
                first_failure = format!("{c}: {v}: {m}");
                break;
            }
            largest = c;
        }
        println!("| {kernel} | {largest} | {first_failure} |");
    }
}

// ---------------------------------------------------------------------------------------------
// Sound speed too low: a density error above 1% is reported as a warning.

#[test]
fn low_sound_speed_is_reported_as_a_warning_and_the_normal_one_is_not() {
    // Before the surge reaches the far wall (T = 2), the case's c0 = 33 √(ga) keeps the density
    // error < 1% (no warning); c0 = 5 √(ga) (reference_speed = 0.5 √(ga), Mach ≈ 0.3) does not.
    let a: f64 = 0.146;
    let t = 2.0 * (a / 9.81).sqrt();
    let mut normal = dam_break(a, 10, "wendland_c2", 0.2, &[]);
    let s = normal.run(Some(t), None, &mut |_| true).expect("normal run");
    println!("c0 = 40 m/s: max density error {:.3}%, warnings {:?}", 100.0 * s.max_density_error, s.warnings);
    assert!(s.max_density_error < DENSITY_WARNING && s.warnings.is_empty());

    // Marginal: c0 = 15 √(ga) (Mach ≈ 0.1 at the front): completes, with the warning.
    let marginal = format!("fluid[0].reference_speed={}", 1.5 * (9.81 * a).sqrt());
    let mut sim = dam_break(a, 10, "wendland_c2", 0.2, &[&marginal]);
    let s = sim.run(Some(t), None, &mut |_| true).expect("c0 = 15 √(ga) completes");
    println!("c0 = {:.2} m/s: max density error {:.2}%, warnings {:?}", 15.0 * (9.81 * a).sqrt(), 100.0 * s.max_density_error, s.warnings);
    assert!(s.max_density_error > DENSITY_WARNING && s.warnings.len() == 1);
    // Far too low: the guard may stop the run (density error > 10%); the warning is there too.
    let low = format!("fluid[0].reference_speed={}", 0.5 * (9.81 * a).sqrt());
    let mut sim = dam_break(a, 10, "wendland_c2", 0.2, &[&low]);
    let (s, stopped) = match sim.run(Some(t), None, &mut |_| true) {
        Ok(s) => (s.max_density_error, None),
        Err(e) => (sim.peak_density_error().value, Some(e.to_string())),
    };
    let w = sim.warnings();
    println!("c0 = {:.2} m/s: max density error {:.2}%, stopped: {stopped:?}, warnings {w:?}", 10.0 * 0.5 * (9.81 * a).sqrt(), 100.0 * s);
    assert!(s > DENSITY_WARNING, "expected a density error above 1% at Mach 0.3");
    assert_eq!(w.len(), 1);
    assert!(w[0].contains("density error") && w[0].contains("sound_speed"), "{}", w[0]);
}

// ---------------------------------------------------------------------------------------------
// Zero viscosity with strong shear: two velocity jumps of 2U across about one particle spacing
// (u = U tanh(20 sin 2πy), doubly periodic, no viscosity, no artificial viscosity).

fn shear_layer(n: usize) -> Simulation {
    let text = format!(
        "[simulation]\ndimension = 2\ndx = {dx:e}\nend_time = 1.0\noutput_interval = 0.25\nperiodic = [true, true]\n\
         domain = {{ min = [0.0, 0.0], max = [1.0, 1.0] }}\n\
         [[fluid]]\nname = \"f\"\ndensity = 1.0\nsound_speed = 10.0\nbackground_pressure = 1.0\n\
         [[fill]]\nbox = {{ min = [0.0, 0.0], max = [1.0, 1.0] }}\n\
         velocity = [\"tanh(20*sin(2*pi*y))\", \"0.05*sin(2*pi*x)\"]\n",
        dx = 1.0 / n as f64
    );
    scene(&text, &[])
}

#[test]
fn inviscid_strong_shear_conserves_momentum_and_does_not_gain_energy() {
    let mut sim = shear_layer(40);
    let d0 = sim.diagnostics();
    let outcome = drive(&mut sim, 1.0, "shear");
    let d = sim.diagnostics();
    println!("{outcome:?}: KE/KE0 = {:.4}, total E/E0 = {:.6}, momentum {:?} (0: {:?})", d.kinetic / d0.kinetic, d.total / d0.total, d.momentum, d0.momentum);
    if let Outcome::Completed = outcome {
        // No dissipation is named, so nothing may create energy: total energy within 1% (the
        // symplectic scheme's error at CFL 0.2 is ~1e-4; 1% flags a blow-up well before NaN).
        assert!((d.total / d0.total - 1.0).abs() < 0.01, "energy drift");
        // Pairwise-antisymmetric forces: momentum is exact up to round-off (|p| scale: Σ m U = 1).
        for k in 0..2 {
            assert!((d.momentum[k] - d0.momentum[k]).abs() < 1e-9, "momentum {k}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Viscosity so high that the viscous limit sets dt: Poiseuille at ν = 1e-2 m²/s (10⁴ × water),
// with the body force scaled (F = 8 ν v0/L²) so v0 = 2.5e-5 m/s; times scale with L²/ν.

#[test]
fn high_viscosity_poiseuille_takes_the_viscous_step_and_stays_accurate() {
    let (l, nu, v0) = (1e-3f64, 1e-2f64, 2.5e-5f64);
    let f = 8.0 * nu * v0 / (l * l);
    let mut sim = case(
        "poiseuille_2d",
        &[&format!("fluid[0].viscosity={nu}"), &format!("simulation.gravity=[{f}, 0.0]"), "simulation.end_time=1.0"],
    );
    let h = sph_core::with_world!(&sim.world, |w| w.physics.h);
    let dt_visc = sph_core::world::VISCOUS_DT * h * h / (2.0 * 4.0 * nu);
    let dt_acoustic = 0.2 * h / (10.0 * v0);
    let exact = |y: f64, t: f64| {
        let mut u = f / (2.0 * nu) * y * (l - y);
        for n in 0..200 {
            let k = (2 * n + 1) as f64;
            u -= 4.0 * f * l * l / (nu * std::f64::consts::PI.powi(3) * k.powi(3))
                * (k * std::f64::consts::PI * y / l).sin()
                * (-k * k * std::f64::consts::PI.powi(2) * nu * t / (l * l)).exp();
        }
        u
    };
    let mut viscous_steps = 0;
    for t_star in [0.0225, 0.045, 0.1125, 0.225] {
        let t = t_star * l * l / nu;
        while sim.time() < t * (1.0 - 1e-12) {
            sim.step_toward(t).unwrap_or_else(|e| panic!("{e}"));
            let (dt, limit) = sph_core::with_world!(&sim.world, |w| (w.dt, w.dt_limit));
            match limit {
                DtLimit::Viscous => {
                    // The step is the viscous limit to round-off.
                    assert!((dt / dt_visc - 1.0).abs() < 1e-12, "dt {dt} vs viscous {dt_visc}");
                    viscous_steps += 1;
                }
                DtLimit::Output => assert!(dt <= dt_visc * (1.0 + 1e-12)),
                l => panic!("a {l:?} limit set dt = {dt}, not the viscous one"),
            }
        }
        let fr = sim.frame();
        let worst = (0..fr.len())
            .filter(|&i| fr.kind[i] == 0)
            .map(|i| (fr.velocity[2 * i] - exact(fr.position[2 * i + 1], t)).abs() / v0)
            .fold(0.0, f64::max);
        println!("νt/L² = {t_star}: max |u - u_exact| = {:.3}% of v0", 100.0 * worst);
        // Same tolerance as tests/poiseuille.rs (3% of v0): the result must not depend on ν.
        assert!(worst < 0.03, "profile error {:.2}% of v0", 100.0 * worst);
    }
    println!("{viscous_steps} viscous-limited steps; dt_visc/dt_acoustic = {:.2e}", dt_visc / dt_acoustic);
    assert!(viscous_steps > 100 && dt_visc < 1e-3 * dt_acoustic);
}

// ---------------------------------------------------------------------------------------------
// Hydrostatic tank at 20 × 20 (dx = 0.05) for the disorder / coincidence / long-run cases.

fn small_tank(extra: &[&str]) -> Simulation {
    let mut o = vec!["simulation.dx=0.05"];
    o.extend_from_slice(extra);
    case("hydrostatic_2d", &o)
}

/// Deterministic uniform numbers in [-1, 1) (a 64-bit LCG, Knuth's constants).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// Max speed / √(gH) over the fluid, and the bottom pressure / ρgH from a fit of p(y) in the core.
fn at_rest(f: &Frame) -> (f64, f64, f64) {
    let (mut ys, mut ps, mut sp) = (Vec::new(), Vec::new(), Vec::new());
    for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
        let (x, y) = (f.position[2 * i], f.position[2 * i + 1]);
        sp.push((f.velocity[2 * i].powi(2) + f.velocity[2 * i + 1].powi(2)).sqrt() / 9.81f64.sqrt());
        if (x - 0.5).abs() < 0.3 && y > 0.1 && y < 0.8 {
            ys.push(y);
            ps.push(f.pressure[i]);
        }
    }
    let n = ys.len() as f64;
    let (my, mp) = (ys.iter().sum::<f64>() / n, ps.iter().sum::<f64>() / n);
    let slope = sph_core::study::convergence::slope(&ys, &ps);
    sp.sort_by(f64::total_cmp);
    (sp[(0.99 * sp.len() as f64) as usize], *sp.last().unwrap(), (mp - slope * my) / 9810.0)
}

/// Settled means: bottom pressure within 5% of ρgH, 99% of particles below 2% of √(gH), the
/// fastest below 5% (looser than tests/hydrostatic.rs at 50 × 50, 3%/1%/2%: at 20 × 20 the
/// core holds 6 columns and the wall layers are 15% of the tank).
fn assert_settled(f: &Frame, what: &str) {
    let (p99, max, p0) = at_rest(f);
    println!("{what} at t = {:.2}: p(0)/ρgH = {p0:.4}, |v|/√(gH) 99% {:.3}%, max {:.3}%", f.time, 100.0 * p99, 100.0 * max);
    assert!((p0 - 1.0).abs() < 0.05 && p99 < 0.02 && max < 0.05, "{what}: not at rest");
}

/// The small tank with every fluid particle displaced by up to ±amp·dx in each axis (uniform), run
/// to `t_end`; returns the guard's message if it stopped the run.
fn disordered(amp: f64, t_end: f64) -> (Simulation, Option<String>) {
    let mut sim = small_tank(&[&format!("simulation.end_time={t_end}")]);
    let f = sim.frame();
    let mut rng = Lcg(42);
    let mut x = f.position.clone();
    for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
        x[2 * i] = (x[2 * i] + amp * 0.05 * rng.next()).clamp(0.001, 0.999);
        x[2 * i + 1] += amp * 0.05 * rng.next();
    }
    sim.set_fluid_state(Some(&x), None).unwrap();
    match drive(&mut sim, t_end, &format!("disorder-{amp}")) {
        Outcome::Completed => (sim, None),
        Outcome::Stopped(m) => (sim, Some(m)),
    }
}

#[test]
fn highly_disordered_start_settles_or_is_stopped() {
    // ±0.25 dx: neighbours can start 0.5 dx apart; settled (or stopped) by t = 2 s.
    match disordered(0.25, 2.0) {
        (sim, None) => assert_settled(&sim.frame(), "disorder ±0.25 dx"),
        (_, Some(m)) => println!("disorder ±0.25 dx: stopped by the guard: {m}"),
    }
}

#[test]
#[ignore = "long: validation/stability/run.sh"]
fn disorder_sweep() {
    println!("| disorder | t [s] | outcome | p(0)/ρgH | |v|/√(gH) 99% | max |");
    println!("|---|---|---|---|---|---|");
    for amp in [0.1, 0.25, 0.35, 0.45, 0.5] {
        for t in [2.0, 4.0] {
            match disordered(amp, t) {
                (sim, None) => {
                    let (p99, max, p0) = at_rest(&sim.frame());
                    let ok = (p0 - 1.0).abs() < 0.05 && p99 < 0.02 && max < 0.05;
                    println!("| ±{amp} dx | {t} | {} | {p0:.4} | {:.2}% | {:.2}% |", if ok { "settled" } else { "not settled" }, 100.0 * p99, 100.0 * max);
                }
                (_, Some(m)) => println!("| ±{amp} dx | {t} | stopped: {m} | | | |"),
            }
        }
    }
}

#[test]
fn nearly_coincident_and_coincident_particles_do_not_produce_nan() {
    // Fluid particle 1 moved onto particle 0 (exactly), particle 3 to 1e-9 dx from particle 2,
    // particle 5 to 1e-3 dx from particle 4.
    let mut sim = small_tank(&["simulation.end_time=1.5"]);
    let f = sim.frame();
    let fl: Vec<usize> = (0..f.len()).filter(|&i| f.kind[i] == 0).collect();
    let mut x = f.position.clone();
    for (pair, off) in [(0, 0.0), (1, 1e-9), (2, 1e-3)] {
        let (a, b) = (fl[2 * pair + 200], fl[2 * pair + 201]);
        x[2 * b] = x[2 * a] + off * 0.05;
        x[2 * b + 1] = x[2 * a + 1];
    }
    sim.set_fluid_state(Some(&x), None).unwrap();
    match drive(&mut sim, 1.5, "coincident") {
        Outcome::Completed => assert_settled(&sim.frame(), "coincident"),
        Outcome::Stopped(m) => println!("coincident: stopped by the guard: {m}"),
    }
}

// ---------------------------------------------------------------------------------------------
// No neighbours: a single particle, and a droplet, in free fall: y = y0 - g t²/2.

#[test]
fn single_particle_falls_freely() {
    let text = "[simulation]\ndimension = 2\ndx = 0.01\nend_time = 1.0\ngravity = [0.0, -9.81]\n\
                domain = { min = [-1.0, -6.0], max = [1.0, 1.0] }\n\
                [[fluid]]\nname = \"w\"\ndensity = 1000.0\nsound_speed = 10.0\n\
                [[fill]]\nbox = { min = [0.0, 0.0], max = [0.01, 0.01] }\n";
    let mut sim = scene(text, &[]);
    assert_eq!(sim.n_particles(), 1);
    let y0 = sim.frame().position[1];
    assert!(matches!(drive(&mut sim, 1.0, "single"), Outcome::Completed));
    let f = sim.frame();
    let (y, v) = (f.position[1], f.velocity[1]);
    println!("single particle: y - y0 = {:.15} (exact -4.905), v = {v:.15}, {} steps", y - y0, sim.steps());
    // Drift-kick-drift is exact for a constant acceleration; only round-off over ~1e4 steps
    // remains (relative 1e-12 is ~1e4 × ε).
    assert!(((y - y0) / -4.905 - 1.0).abs() < 1e-12 && (v / -9.81 - 1.0).abs() < 1e-12);
    assert_eq!(f.position[0], 0.005);
}

#[test]
fn droplet_without_walls_falls_freely_and_holds_together() {
    let text = "[simulation]\ndimension = 2\ndx = 0.01\nend_time = 1.0\ngravity = [0.0, -9.81]\n\
                domain = { min = [-1.0, -6.0], max = [1.0, 1.0] }\n\
                [[fluid]]\nname = \"w\"\ndensity = 1000.0\nsound_speed = 10.0\n\
                [[fill]]\ncircle = { center = [0.0, 0.0], radius = 0.05 }\nhydrostatic = false\n";
    let mut sim = scene(text, &[]);
    let com = |f: &Frame| {
        let fl = fluid_positions(f);
        let n = fl.len() as f64;
        let c = (fl.iter().map(|p| p[0]).sum::<f64>() / n, fl.iter().map(|p| p[1]).sum::<f64>() / n);
        let r = fl.iter().map(|p| ((p[0] - c.0).powi(2) + (p[1] - c.1).powi(2)).sqrt()).fold(0.0, f64::max);
        (c, r)
    };
    let (c0, r0) = com(&sim.frame());
    assert!(matches!(drive(&mut sim, 1.0, "droplet"), Outcome::Completed));
    let (c1, r1) = com(&sim.frame());
    println!("droplet ({} particles): Δy_com = {:.12} (exact -4.905), Δx_com = {:.2e}, radius {r0:.4} → {r1:.4}", sim.n_particles(), c1.1 - c0.1, c1.0 - c0.0);
    // Internal forces are pairwise antisymmetric and equal masses: the centre of mass falls as
    // g t²/2 to round-off (1e-10 relative; the particles' sum of 78 terms loses a few digits).
    assert!(((c1.1 - c0.1) / -4.905 - 1.0).abs() < 1e-10 && (c1.0 - c0.0).abs() < 1e-10);
    // In free fall nothing loads the droplet: it keeps its size within one particle spacing.
    assert!((r1 - r0).abs() < 0.01, "droplet radius {r0} → {r1}");
}

// ---------------------------------------------------------------------------------------------
// Scale: the same dimensionless dam break at a = 1 mm, the case's 0.146 m and 1 km.

#[test]
fn dam_break_at_millimetre_and_kilometre_scale_gives_the_same_dimensionless_front() {
    let ts = [1.0, 2.0, 2.5];
    let mut rows = Vec::new();
    for a in [1e-3, 0.146, 1e3] {
        let z = dam_break_fronts(a, 10, "wendland_c2", 0.2, &ts, &format!("scale-{a}")).unwrap_or_else(|m| panic!("a = {a}: {m}"));
        println!("a = {a:e} m: Z/a at T = 1, 2, 2.5: {z:.6?}");
        rows.push(z);
    }
    // Dynamically similar scenes: the dimensionless fronts agree to 1e-6 (floating-point
    // round-off differs with the scale and grows through the particle dynamics; measured < 1e-9 at
    // T ≤ 2.5). A hidden absolute tolerance or unit would show as a difference of order 1.
    for z in &rows[1..] {
        for (a, b) in z.iter().zip(&rows[0]) {
            assert!((a - b).abs() < 1e-6, "{z:?} vs {:?}", rows[0]);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Long hydrostatic run: stays at rest. CI: 20,000 steps at 20 × 20; validation: 100,000 steps at
// the case's 50 × 50.

fn hydrostatic_steps(extra: &[&str], steps: u64, name: &str) {
    let mut sim = case("hydrostatic_2d", extra);
    sim.scene.simulation.max_steps = Some(steps);
    sim.output_interval = 1.0;
    assert!(matches!(drive(&mut sim, 1e9, name), Outcome::Completed), "{name}: the tank must stay at rest");
    assert_eq!(sim.steps(), steps);
    assert_settled(&sim.frame(), name);
}

#[test]
fn hydrostatic_20k_steps_stays_at_rest() {
    hydrostatic_steps(&["simulation.dx=0.05"], 20_000, "hydrostatic-20k");
}

#[test]
#[ignore = "long: validation/stability/run.sh"]
fn hydrostatic_100k_steps_stays_at_rest() {
    hydrostatic_steps(&[], 100_000, "hydrostatic-100k");
}

#[test]
#[ignore = "long: validation/stability/run.sh"]
fn disorder_with_shifting_or_longer_relaxation() {
    // The ±0.45 dx start with particle shifting (A = 2) or with the relaxation held 3 s instead
    // of 1 s: does either recover the hydrostatic pressure?
    println!("| disorder ±0.45 dx, t = 4 s | outcome | p(0)/ρgH | |v|/√(gH) 99% | max | mean ρ/ρ₀ | surface y |");
    println!("|---|---|---|---|---|---|---|");
    for (label, extra) in [
        ("as is", vec![]),
        ("shifting A = 2", vec!["simulation.shifting={ coefficient = 2.0 }"]),
        ("damping until 3 s", vec!["simulation.damping={ until = 3.0 }"]),
    ] {
        let mut o = vec!["simulation.end_time=4.0"];
        o.extend(extra.iter().copied());
        let mut sim = small_tank(&o);
        let f = sim.frame();
        let mut rng = Lcg(42);
        let mut x = f.position.clone();
        for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
            x[2 * i] = (x[2 * i] + 0.45 * 0.05 * rng.next()).clamp(0.001, 0.999);
            x[2 * i + 1] += 0.45 * 0.05 * rng.next();
        }
        sim.set_fluid_state(Some(&x), None).unwrap();
        match drive(&mut sim, 4.0, label) {
            Outcome::Completed => {
                let f = sim.frame();
                let (p99, max, p0) = at_rest(&f);
                let fl: Vec<usize> = (0..f.len()).filter(|&i| f.kind[i] == 0).collect();
                let mean_rho = fl.iter().map(|&i| f.density[i]).sum::<f64>() / fl.len() as f64 / 1000.0;
                let top = fl.iter().map(|&i| f.position[2 * i + 1]).fold(0.0, f64::max);
                println!("| {label} | completed | {p0:.4} | {:.2}% | {:.2}% | {mean_rho:.4} | {top:.3} |", 100.0 * p99, 100.0 * max);
            }
            Outcome::Stopped(m) => println!("| {label} | stopped: {m} | | | | | |"),
        }
    }
}

/// The walls issue's long run: `cases/still_tank_2d.toml` (adami2012 walls, built at rest, no
/// damping, no relaxation) for 100,000 steps. Criteria as tests/walls.rs: at every sample (0.5 s)
/// rms speed < 0.1% and max speed < 1% of √(gH) (from t = 0.3 s; the first frames settle the top
/// corners of the water), floor pressure within 1% of ρg(H − y_probe).
#[test]
#[ignore = "long: validation/stability/run.sh"]
fn still_tank_100k_steps_without_relaxation_stays_at_rest() {
    let mut sim = case("still_tank_2d", &["simulation.end_time=1e9"]);
    let (depth, scale) = (0.5, (9.81f64 * 0.5).sqrt());
    let (mut worst_rms, mut worst_max, mut worst_p) = (0.0f64, 0.0f64, 0.0f64);
    let mut t = 0.0;
    while sim.steps() < 100_000 {
        t += 0.5;
        advance(&mut sim, t);
        let f = sim.frame();
        let v: Vec<f64> = (0..f.len()).filter(|&i| f.kind[i] == 0).map(|i| f.velocity[2 * i].hypot(f.velocity[2 * i + 1])).collect();
        let rms = (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt() / scale;
        let max = v.iter().cloned().fold(0.0, f64::max) / scale;
        // Floor pressure as tests/walls.rs measures it: the hydrostatic line through the
        // particles' pressures away from the walls, at y = 0 (the probe half a dx above the floor
        // reads 1.4-2% low: its kernel sum is cut by the wall).
        let p = hydrostatic_fit(&f, (0.2, 0.8), (0.05, 0.4)).0 / (1000.0 * 9.81 * depth) - 1.0;
        worst_rms = worst_rms.max(rms);
        worst_max = worst_max.max(max);
        worst_p = worst_p.max(p.abs());
        println!("still-100k t = {t:.1} s, step {}: rms {:.4}%, max {:.4}% of √(gH), floor p {:+.3}%", sim.steps(), 100.0 * rms, 100.0 * max, 100.0 * p);
    }
    println!("still-100k: {} steps to t = {t:.1} s: worst rms {:.4}%, max {:.4}% of √(gH), floor p within {:.3}%", sim.steps(), 100.0 * worst_rms, 100.0 * worst_max, 100.0 * worst_p);
    assert!(worst_rms < 1e-3 && worst_max < 1e-2 && worst_p < 1e-2, "the still tank did not stay at rest over 100,000 steps");
}

/// A gate 0.1 × 0.4 m (1000 kg/m³) on a free hinge at the middle of its foot, toppled by water
/// H = 0.2 m deep on its left onto the floor (its foot's corner) and the far wall.
fn toppling_gate(stiffness: Option<f64>) -> Simulation {
    let k = stiffness.map_or(String::new(), |k| format!("stiffness = {k}\n"));
    scene(
        &format!(
            r#"
[simulation]
dimension = 2
dx = 0.02
h_over_dx = 2.0
end_time = 1.0
output_interval = 0.05
gravity = [0.0, -9.81]
artificial_viscosity = 0.02
density_diffusion = {{ model = "fourtakas2019", delta = 0.1 }}
[[fluid]]
name = "water"
density = 1000.0
[[fill]]
box = {{ min = [0.0, 0.0], max = [0.3, 0.2] }}
[[boundary]]
model = "adami2012"
box = {{ min = [0.0, 0.0], max = [0.6, 0.5] }}
open = ["top"]
[[body]]
name = "gate"
box = {{ min = [0.3, 0.0], max = [0.4, 0.4] }}
density = 1000.0
{k}[[joint]]
type = "hinge"
bodies = ["gate"]
anchor = [0.35, 0.0]
"#
        ),
        &[],
    )
}

#[test]
fn a_body_driven_into_the_walls_is_stopped_naming_it_or_held_out_by_a_stiffer_contact() {
    // At the default contact stiffness the gate's corner reaches 0.07 dx of a floor particle by
    // t = 0.4 s (it is passing into the wall): the guard stops the run naming the body's particle
    // and `overlap` (closer than 0.25 dx). With stiffness = 20 m²/s² the contact holds it
    // out (closest approach 0.42 dx) and the run completes.
    match drive(&mut toppling_gate(None), 1.0, "gate-soft") {
        Outcome::Stopped(m) => {
            println!("toppling gate, default contact: {m}");
            assert!(m.contains("(body gate): overlap") && m.contains("boundary[0]") && m.contains("body[0].stiffness"), "{m}");
        }
        Outcome::Completed => panic!("the gate passed into the wall unnoticed"),
    }
    let outcome = drive(&mut toppling_gate(Some(20.0)), 1.0, "gate-stiff");
    assert!(matches!(outcome, Outcome::Completed), "{outcome:?}");
}

