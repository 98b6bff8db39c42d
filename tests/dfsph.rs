//! The divergence-free scheme (`simulation.scheme = "dfsph"`, Bender & Koschier 2015/2017) on the
//! cases the weakly compressible scheme is validated with, and its scene refusals.

mod common;
use common::*;

const A: f64 = 0.146;

/// `cases/<name>.toml` with the lines starting with one of `drop` removed (e.g. the damping).
fn case_without(name: &str, drop: &[&str], overrides: &[&str]) -> sph_core::Simulation {
    let text = std::fs::read_to_string(root().join("cases").join(format!("{name}.toml"))).unwrap();
    let kept: Vec<&str> = text.lines().filter(|l| !drop.iter().any(|d| l.trim_start().starts_with(d))).collect();
    scene(&kept.join("\n"), overrides)
}

/// Hydrostatic tank (`cases/hydrostatic_2d.toml`, 1 m of water, dynamic_particles walls) with
/// dfsph and without its damping: the water starts at rest on its lattice and is never relaxed.
/// At t = 1, 1.5, 2 s the solver's pressure, fitted by least squares to p(y) in the interior and
/// extrapolated to the bottom, must be within 2% of ρ g H (the issue's criterion), and the
/// fitted slope within 2% of ρ g. Speeds: every particle below 1% of √(gH) (the issue's
/// criterion; WCSPH's `tests/hydrostatic.rs` only holds it for the 99th percentile).
/// Measured (dx = H/50 = 0.02 m, 2,500 particles): p(0)/ρgH = 0.9866, 0.9866, 0.9856; slope/ρg =
/// 0.9978, 0.9975, 0.9956; max |v| = 0.951%, 0.796%, 0.959% of √(gH) (a 4% margin on the last).
/// The constant-density solve stops at its 100-iteration cap in almost every step (mean
/// compression 8·10⁻⁴ instead of 10⁻⁴: Jacobi needs ~600 for this depth, measured with a cap
/// of 1000); the test asserts the physics, not convergence, and prints the iteration counts.
#[test]
fn hydrostatic_pressure_from_the_solver_is_rho_g_h() {
    let (rho, g, depth) = (1000.0, 9.81, 1.0);
    let scale = (g * depth as f64).sqrt();
    // h = 1.3 dx: dfsph is unstable at the case's h = 2 dx (README, validation/schemes.md).
    let mut sim = case_without("hydrostatic_2d", &["damping"], &["simulation.scheme=dfsph", "simulation.h_over_dx=1.3"]);
    for t in [1.0, 1.5, 2.0] {
        advance(&mut sim, t);
        let f = sim.frame();
        let (p0, slope, p99, max) = hydrostatic_fit(&f, (0.2, 0.8), (0.1, 0.8));
        let stats = sim.solver_stats().unwrap();
        println!(
            "t = {t}: p(0)/ρgH = {:.4}, slope/ρg = {:.4}, |v| 99% {:.3}% max {:.3}% of √(gH); density iterations mean {:.1} max {}, error mean {:.2e}; divergence iterations mean {:.1}",
            p0 / (rho * g * depth),
            -slope / (rho * g),
            100.0 * p99 / scale,
            100.0 * max / scale,
            stats.density_iterations_mean,
            stats.density_iterations_max,
            stats.density_error_mean,
            stats.divergence_iterations_mean,
        );
        assert!((p0 / (rho * g * depth) - 1.0).abs() < 0.02, "bottom pressure {p0} Pa vs {}", rho * g * depth);
        assert!((-slope / (rho * g) - 1.0).abs() < 0.02, "pressure gradient {} Pa/m vs {}", -slope, rho * g);
        assert!(p99 < 0.01 * scale, "99th percentile speed {p99} m/s");
        assert!(max < 0.01 * scale, "max speed {max} m/s");
    }
}

/// Front: the largest x of fluid particles within 2 dx of the floor (splash above is ignored).
fn front(f: &sph_core::Frame, dx: f64) -> f64 {
    fluid_positions(f).iter().filter(|p| p[1] < 2.0 * dx).map(|p| p[0]).fold(0.0, f64::max)
}

/// Dam break (`cases/dam_break_2d.toml`, a/40) with dfsph and `adami2012` walls (the case's
/// force_particles walls carry no pressure, which DFSPH refuses): the same criteria as
/// `tests/dam_break.rs`: the surge front Z/a within 15% of the nearer of Koshizuka & Oka 1996 and
/// Martin & Moyce 1952 for 1 ≤ T ≤ 2.6, never ahead of Ritter's Z/a = 1 + 2T, no particle out of
/// the tank, where a particle centre up to dx/4 past the wall surface still counts as inside (the
/// walls' first particle row is dx/2 behind the surface; with the pressure clamped ≥ 0 a few
/// particles graze the floor: the deepest one is printed). The case's density diffusion is ignored (with a warning), its artificial viscosity
/// (α = 0.02 with c₀ = 40 m/s) acts as a non-pressure force. Measured: worst 10.7% (ahead of
/// both experiments by +6…+16%, as WCSPH is), deepest wall graze 0.05 dx, 506 steps, 22.5 density
/// iterations a step on average (5 solves at the cap of 100), 1 divergence iteration.
#[test]
fn dam_break_front_follows_experiments() {
    let dx = A / 40.0;
    let mut sim = case("dam_break_2d", &[&format!("simulation.dx={dx}"), "simulation.scheme=dfsph", "boundary[0].model=adami2012"]);
    assert!(sim.warnings().iter().any(|w| w.contains("density_diffusion is ignored")), "{:?}", sim.warnings());
    let scale = (2.0 * 9.81 / A).sqrt();
    let refs = reference_csv("dam_break_front.csv");
    let series = |src: &str| -> (Vec<f64>, Vec<f64>) {
        let rows: Vec<_> = refs.iter().filter(|r| r[0] == src).collect();
        (rows.iter().map(|r| r[1].parse().unwrap()).collect(), rows.iter().map(|r| r[2].parse().unwrap()).collect())
    };
    let (ko_t, ko_z) = series("koshizuka_oka_1996");
    let (mm_t, mm_z) = series("martin_moyce_a2.25in");
    let mut worst: f64 = 0.0;
    let mut report = String::new();
    let mut deepest: f64 = 0.0;
    for k in 0..=16 {
        let tt = 1.0 + 1.6 * k as f64 / 16.0;
        advance(&mut sim, tt / scale);
        let f = sim.frame();
        for p in fluid_positions(&f) {
            deepest = deepest.min(p[1]).min(p[0]).min(4.0 * A - p[0]);
            assert!(p[0] >= -0.25 * dx && p[0] <= 4.0 * A + 0.25 * dx && p[1] >= -0.25 * dx, "particle left the tank at T = {tt}: {p:?}");
        }
        let z = front(&f, dx) / A;
        let ko = interp(&ko_t, &ko_z, tt);
        let mm = interp(&mm_t, &mm_z, tt);
        assert!(z <= 1.0 + 2.0 * tt, "T = {tt}: front Z/a = {z} is ahead of Ritter's {}", 1.0 + 2.0 * tt);
        let e_ko = z / ko - 1.0;
        let e_mm = z / mm - 1.0;
        worst = worst.max(e_ko.abs().min(e_mm.abs()));
        report += &format!("T {tt:.2}: Z/a {z:.3}  KO {ko:.3} ({:+.1}%)  MM {mm:.3} ({:+.1}%)\n", 100.0 * e_ko, 100.0 * e_mm);
    }
    let s = sim.solver_stats().unwrap();
    println!(
        "{report}deepest penetration into a wall {:.2e} m ({:.3} dx); worst deviation from the nearer experiment {:.1}%; {} steps, density iterations mean {:.1} max {}, error mean {:.2e} max {:.2e}; divergence iterations mean {:.1} max {}; unconverged {} + {}",
        -deepest,
        -deepest / dx,
        100.0 * worst,
        sim.steps(),
        s.density_iterations_mean,
        s.density_iterations_max,
        s.density_error_mean,
        s.density_error_max,
        s.divergence_iterations_mean,
        s.divergence_iterations_max,
        s.density_not_converged,
        s.divergence_not_converged
    );
    assert!(worst < 0.15, "front deviates {:.1}% from the experiments:\n{report}", 100.0 * worst);
}

/// What dfsph cannot see is refused with the key named: boundary force particles (walls, or a
/// body's `coupling = "boundary_force"`) carry no pressure; joints are not validated with it.
#[test]
fn force_particle_walls_and_bodies_are_refused() {
    let path = root().join("cases/dam_break_2d.toml");
    let err = sph_core::Simulation::from_toml_file(&path, &["simulation.scheme=dfsph".into(), "boundary[0].model=\"force_particles\"".into()]).unwrap_err();
    assert_eq!(err.key, "boundary[0].model", "{err}");
    let cylinder = root().join("cases/buoyant_cylinder_2d.toml");
    let over = |extra: &str| vec!["simulation.scheme=dfsph".to_string(), "boundary[0].model=adami2012".into(), extra.into()];
    let err = sph_core::Simulation::from_toml_file(&cylinder, &over("body[0].coupling=\"boundary_force\"")).unwrap_err();
    assert_eq!(err.key, "body[0].coupling", "{err}");
    assert!(err.message.contains("coupling = \"pressure\""), "{err}");
    // The default (pressure) coupling is accepted.
    assert!(sph_core::Simulation::from_toml_file(&cylinder, &over("simulation.dx=0.02")).is_ok());
    let err = sph_core::Simulation::from_toml_file(&root().join("cases/raft_2d.toml"), &["simulation.scheme=dfsph".into()]).unwrap_err();
    assert_eq!(err.key, "joint", "{err}");
    let err = sph_core::Simulation::from_toml_file(&path, &["simulation.dfsph.max_iterations=10".into()]).unwrap_err();
    assert_eq!(err.key, "simulation.dfsph", "{err}");
}

/// `diagnostics.csv` carries the solver columns and `run.json` the run's solver statistics (means,
/// maxima, solves at the cap) only for dfsph; a cap of 1 iteration makes the unconverged-solve
/// warning appear with its step and error.
#[test]
fn solver_statistics_reach_diagnostics_and_run_json() {
    let dir = std::env::temp_dir().join(format!("dfsph_out_{}", std::process::id()));
    let over = ["simulation.dx=0.0146", "simulation.end_time=0.05", "simulation.output_interval=0.025", "simulation.scheme=dfsph", "boundary[0].model=adami2012"];
    let mut sim = case("dam_break_2d", &over);
    let mut out = sph_core::io::Output::create(&dir, &sim).unwrap();
    let summary = sim.run(None, Some(&mut out), &mut |_| true).unwrap();
    let csv = std::fs::read_to_string(dir.join("diagnostics.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.ends_with(",density_iterations,density_error,divergence_iterations,divergence_error"), "{header}");
    let last: Vec<&str> = csv.lines().last().unwrap().split(',').collect();
    assert_eq!(last.len(), header.split(',').count());
    assert!(last[13].parse::<usize>().unwrap() >= 2, "density iterations {}", last[13]);
    let json = std::fs::read_to_string(dir.join("run.json")).unwrap();
    for key in ["\"solver\"", "\"density_iterations_mean\"", "\"divergence_error_max\"", "\"density_not_converged\""] {
        assert!(json.contains(key), "run.json lacks {key}: {json}");
    }
    let s = summary.solver.unwrap();
    assert_eq!(s.steps, summary.steps);
    assert!(s.density_iterations_mean >= 2.0 && s.density_iterations_max <= 100, "{s:?}");
    let _ = std::fs::remove_dir_all(&dir);

    let mut capped = case("dam_break_2d", &[&over[..], &["simulation.dfsph.max_iterations=1", "simulation.dfsph.min_iterations=1"]].concat());
    advance(&mut capped, 0.02);
    let w = capped.warnings();
    assert!(w.iter().any(|m| m.contains("constant-density solve did not converge at step")), "{w:?}");
    assert!(capped.solver_stats().unwrap().density_not_converged > 0);

    let mut wc = case("dam_break_2d", &["simulation.dx=0.0146", "simulation.end_time=0.01"]);
    assert!(wc.solver_stats().is_none() && wc.diagnostics().csv_header() == sph_core::diagnostics::Diagnostics::CSV_HEADER);
    advance(&mut wc, 0.001);
}

// ---- Rigid bodies (Akinci et al. 2012 coupling; scheme/dfsph/bodies.rs) ----

/// The first body's state.
fn body(sim: &sph_core::Simulation) -> sph_core::simulation::BodyState {
    sim.bodies().remove(0)
}

/// Free-surface height away from the body (as tests/bodies.rs): median over columns with
/// |x − x_body| > `clear` of the highest fluid particle, plus dx/2.
fn water_level(sim: &sph_core::Simulation, x_body: f64, clear: f64, dx: f64) -> f64 {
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

/// Archimedes with dfsph: `cases/floating_box_2d.toml` (a 0.4 m × 0.2 m box of density ratio 0.5,
/// held until 0.3 s, relaxation until 1 s) at dx = 0.02 m; the mean draft over t = 1.5…2 s must be
/// within 3% of 0.1 m (the criterion of the WCSPH test in tests/bodies.rs). Run at h = 1.3 dx (the
/// case's h = 2 dx blows up with dfsph in the first steps, body or not: a bottom-corner particle is
/// driven into the wall) and max_dt = 1e-3 s (at the default 5e-3 the density solve stops at its
/// cap of 100 every step and the held box feels 0.89 M g instead of 0.954 M g). Measured: mean
/// draft 0.0973 m, −2.67% (a 0.33% margin: the level away from the body sinks ~0.4 dx in 2 s as
/// the surface rows compact), 2000 steps, 17.4 density iterations a step, 19 s. (Before the body
/// responded inside the solves: −2.76% at this max_dt, and at 5e-3 the box rattled, its force
/// jumping between 0 and 3 M g, at a draft 4.75% short.)
#[test]
fn floating_box_settles_to_the_archimedes_draft() {
    let dx = 0.02;
    let mut sim = case("floating_box_2d", &["simulation.dx=0.02", "simulation.scheme=dfsph", "simulation.h_over_dx=1.3", "simulation.dfsph.max_dt=1e-3"]);
    let times = [1.5, 1.6, 1.7, 1.8, 1.9, 2.0];
    let mut sum = 0.0;
    for &t in &times {
        advance(&mut sim, t);
        let b = body(&sim);
        let level = water_level(&sim, b.position[0], 0.3, dx);
        let draft = level - (b.position[1] - 0.1);
        println!("t = {t}: level {level:.4} m, centre {:.4} m, draft {draft:.4} m, angle {:.4}, v {:?}", b.position[1], b.angle, b.velocity);
        sum += draft;
    }
    let draft = sum / times.len() as f64;
    let err = draft / 0.1 - 1.0;
    let s = sim.solver_stats().unwrap();
    println!("box: mean draft {draft:.4} m vs 0.1 m: {:+.2}%; {} steps, density iterations mean {:.1}", 100.0 * err, sim.steps(), s.density_iterations_mean);
    assert!(err.abs() < 0.03, "draft error {:.2}%", 100.0 * err);
}

/// A tank of still water, `width` × `depth`, dynamic_particles walls, one `[[body]]` (tests/bodies.rs's
/// tank), with dfsph at h = 1.3 dx.
fn tank(width: f64, depth: f64, dx: f64, body: &str, extra: &str) -> String {
    format!(
        r#"
[simulation]
dimension = 2
scheme = "dfsph"
dx = {dx}
h_over_dx = 1.3
end_time = 10.0
gravity = [0.0, -9.81]
artificial_viscosity = 0.05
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

/// Buoyancy of a held, fully submerged cylinder (R = 0.12 m = 6 dx, centre 0.3 m deep in a
/// 1.2 m × 0.6 m tank) in still water with dfsph: the time-averaged vertical force within 3% of
/// ρ g πR² (the WCSPH test's criterion). Measured 0.9944 ρgA (the lattice volume is 0.990 πR²,
/// so +0.4% of ρ g V_lattice), horizontal force 3·10⁻¹⁴ ρgA; with 300 iterations 0.9939. In the
/// deeper tank of tests/bodies.rs (1.92 m × 1.44 m, centre 0.72 m deep) the cap of 100 iterations
/// left the deep water unconverged and the force was 1.045 ρgA (400 iterations: 1.009).
#[test]
fn held_cylinder_feels_archimedes() {
    let cylinder = "circle = { center = [0.6, 0.3], radius = 0.12 }\ndensity = 500.0\nfixed_until = 100.0";
    let mut sim = scene(&tank(1.2, 0.6, 0.02, cylinder, "damping = { until = 0.5, time_scale = 0.1 }"), &[]);
    let rho_g_a = 1000.0 * 9.81 * std::f64::consts::PI * 0.12 * 0.12;
    advance(&mut sim, 0.6);
    // The step's force is noisy (the clamped pressure of the few particles under the body jumps
    // from step to step): its time average over 0.6…1 s is compared.
    let (mut impulse, mut horizontal, t0) = (0.0, 0.0, sim.time());
    while sim.time() < 1.0 - 1e-12 {
        let before = sim.time();
        sim.step_toward(1.0).unwrap();
        let b = body(&sim);
        impulse += b.force[1] * (sim.time() - before);
        horizontal += b.force[0] * (sim.time() - before);
    }
    let f = impulse / (sim.time() - t0) / rho_g_a;
    let fx = horizontal / (sim.time() - t0) / rho_g_a;
    println!("mean horizontal force {fx:.2e} ρgA; {} steps", sim.steps());
    println!("held buoyancy {f:.4} ρgA");
    assert!((f - 1.0).abs() < 0.03, "buoyancy {f:.4} ρ g A");
}

/// A cylinder of the water's density (mass = density × its lattice volume, the fluid it displaces),
/// released at 0.6 s from the held test's position, stays put: drift below 1% of its diameter over
/// 1 s free (the WCSPH test's criterion in tests/bodies.rs) and no chatter (every sampled speed
/// below 1 cm/s). Measured: drift 0.26, 0.33, 0.07, 0.75% of D at 0.85…1.6 s, speeds ≤ 7.6 mm/s.
/// Before the body responded inside the solves (scheme/dfsph/bodies.rs, `solve`) it stayed
/// within 0.7% of D but rattled at up to 0.15 m/s.
#[test]
fn neutral_cylinder_stays_put() {
    let cylinder = "circle = { center = [0.6, 0.3], radius = 0.12 }\ndensity = 1000.0\nfixed_until = 0.6";
    let mut sim = scene(&tank(1.2, 0.6, 0.02, cylinder, "damping = { until = 0.5, time_scale = 0.1 }"), &[]);
    advance(&mut sim, 0.6);
    let start = body(&sim).position;
    let (mut worst, mut fastest): (f64, f64) = (0.0, 0.0);
    for t in [0.85, 1.1, 1.35, 1.6] {
        advance(&mut sim, t);
        let b = body(&sim);
        let drift = ((b.position[0] - start[0]).powi(2) + (b.position[1] - start[1]).powi(2)).sqrt();
        let speed = (b.velocity[0].powi(2) + b.velocity[1].powi(2)).sqrt();
        println!("t = {t}: drift {:.3} mm ({:.2}% of D), speed {:.2} mm/s", 1e3 * drift, 100.0 * drift / 0.24, 1e3 * speed);
        worst = worst.max(drift);
        fastest = fastest.max(speed);
    }
    assert!(worst < 0.01 * 0.24, "drift {:.2} mm exceeds 1% of the diameter", 1e3 * worst);
    assert!(fastest < 0.01, "speed {:.2} mm/s: the body chatters", 1e3 * fastest);
}

/// Fluid + body linear momentum is conserved with dfsph (tests/bodies.rs's case: a gravity-free
/// periodic box whose uniform stream pushes a free cylinder of density 800): every pressure impulse
/// of both solves on a fluid particle next to the body is returned to the body (Akinci et al. 2012,
/// eq. 10), so the change is round-off.
#[test]
fn fluid_and_body_momentum_is_conserved() {
    let text = r#"
[simulation]
dimension = 2
scheme = "dfsph"
dx = 0.02
end_time = 1.0
dt = 0.002
periodic = [true, true]
domain = { min = [0.0, 0.0], max = [0.6, 0.6] }

[[fluid]]
name = "water"
density = 1000.0
sound_speed = 10.0  # unused by dfsph (no equation of state), required by the scene

[[fill]]
box = { min = [0.0, 0.0], max = [0.6, 0.6] }
velocity = [0.5, 0.1]

[[body]]
name = "c"
circle = { center = [0.3, 0.3], radius = 0.08 }
density = 800.0
"#;
    let mut sim = scene(text, &[]);
    let momentum = |sim: &sph_core::Simulation| -> [f64; 2] {
        let f = sim.frame();
        let b = body(sim);
        let mut p = [b.mass * b.velocity[0], b.mass * b.velocity[1]];
        for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
            p[0] += f.mass[i] * f.velocity[2 * i];
            p[1] += f.mass[i] * f.velocity[2 * i + 1];
        }
        p
    };
    let p0 = momentum(&sim);
    let scale = (p0[0].powi(2) + p0[1].powi(2)).sqrt();
    for _ in 0..200 {
        sim.step_toward(1.0).unwrap();
    }
    let p1 = momentum(&sim);
    let v = body(&sim).velocity;
    let rel = ((p1[0] - p0[0]).powi(2) + (p1[1] - p0[1]).powi(2)).sqrt() / scale;
    println!("body velocity {v:?}; momentum change {rel:.3e} of |P|");
    assert!(v[0] > 0.05, "the stream did not push the body");
    assert!(rel < 1e-8, "momentum drift {rel:.3e}");
}

/// Force gauges see the pressure solves' wall reaction: `cases/still_tank_2d.toml` (1 m × 0.5 m of
/// still water, adami2012 walls) with dfsph at h = 1.3 dx (dfsph at the case's h = 2 dx is not
/// stable, docs/scenes.md). The floor gauge must carry the water's weight ρgHL and the right-wall
/// gauge the thrust ρgH²/2, each averaged over 21 samples at t = 0.5…1.5 s (the reaction of one
/// step is noisy), within 3% (the WCSPH test holds 1% with h = 2 dx; the lattice at h = 1.3 dx
/// carries its own 1-2% pressure error, tests above). Measured: thrust 1.0218 ρgH²/2, floor 1.0076 ρgHL.
#[test]
fn force_gauges_carry_the_weight_and_the_thrust() {
    let mut sim = case("still_tank_2d", &["simulation.scheme=dfsph", "simulation.h_over_dx=1.3"]);
    let (thrust, weight) = (1000.0 * 9.81 * 0.5 * 0.5 / 2.0, 1000.0 * 9.81 * 0.5 * 1.0);
    let (mut fx, mut fy, mut n) = (0.0, 0.0, 0.0);
    for k in 0..=20 {
        advance(&mut sim, 0.5 + 0.05 * k as f64);
        let g = sim.sample_gauges();
        fx += g[0][0];
        fy += -g[1][1];
        n += 1.0;
    }
    let (fx, fy) = (fx / n, fy / n);
    println!("right wall {fx:.1} N/m = {:.4} ρgH²/2; floor {fy:.1} N/m = {:.4} ρgHL", fx / thrust, fy / weight);
    assert!((fx / thrust - 1.0).abs() < 0.03, "wall thrust {fx} N/m vs {thrust}");
    assert!((fy / weight - 1.0).abs() < 0.03, "floor load {fy} N/m vs {weight}");
}
