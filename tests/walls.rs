//! Walls that keep still water still: tanks built at rest and left alone (no damping, no
//! relaxation) with wall particles whose pressure is extrapolated from the fluid (Adami, Hu &
//! Adams 2012, `adami2012`, the default wall model), for a box (2D and 3D), a sloping polyline
//! floor and a circular basin; the wall side of a polyline or circle is found from the fluid.
//!
//! Criteria (the walls issue): every frame, rms speed < 0.1% of √(gH) and max speed < 1% of √(gH);
//! floor pressure within 1% of ρgH. Measured (1 m × 0.5 m, dx 0.02, h = 2 dx, 5 s): rms ≤ 0.029%,
//! max ≤ 0.40% (at a top corner of the water, t = 0.1-0.2 s); floor 1.0039 ρgH. The wall particles
//! above the free surface are left out of the pressure term (`terms/wall_pressure.rs`): with them
//! in, their negative extrapolated pressure threw the corner particle at 1.38% of √(gH). With
//! `dynamic_particles` walls the same tank reaches 2.2% and with the 2009 boundary force particles
//! 67% (validation/walls.md).

mod common;
use common::*;

/// Limits in % of √(gH): rms always, max from `settle` on, `early` before.
struct Limits {
    rms: f64,
    max: f64,
    settle: f64,
    early: f64,
}

/// The walls issue's criteria: rms < 0.1%, max < 1%, at every frame.
const CRITERIA: Limits = Limits { rms: 0.1, max: 1.0, settle: 0.0, early: 1.0 };

/// Run a scene to `t_end`, checking every `every` s against `lim`. Returns the largest (rms, max)
/// seen, in % of √(gH).
fn stays_at_rest(sim: &mut sph_core::Simulation, depth: f64, t_end: f64, every: f64, lim: &Limits, what: &str) -> (f64, f64) {
    let scale = (9.81 * depth).sqrt();
    let (mut worst_rms, mut worst_max) = (0.0f64, 0.0f64);
    let n = (t_end / every).round() as usize;
    for k in 1..=n {
        let t = every * k as f64;
        advance(sim, t);
        let (rms, max) = speeds(&sim.frame());
        let (rms, max) = (100.0 * rms / scale, 100.0 * max / scale);
        worst_rms = worst_rms.max(rms);
        worst_max = worst_max.max(max);
        assert!(rms < lim.rms, "{what}: rms speed {rms:.3}% of √(gH) at t = {t:.2}");
        let limit = if t >= lim.settle - 1e-9 { lim.max } else { lim.early };
        assert!(max < limit, "{what}: max speed {max:.3}% of √(gH) at t = {t:.2} (limit {limit}%)");
    }
    println!("{what}: rms ≤ {worst_rms:.3}%, max ≤ {worst_max:.3}% of √(gH) over {t_end} s");
    (worst_rms, worst_max)
}

#[test]
fn still_tank_with_wall_particles_stays_at_rest_and_the_floor_feels_rho_g_h() {
    let mut sim = case("still_tank_2d", &[]);
    stays_at_rest(&mut sim, 0.5, 5.0, 0.1, &CRITERIA, "still tank 2D");
    let p0 = hydrostatic_fit(&sim.frame(), (0.2, 0.8), (0.05, 0.4)).0;
    let rgh = 1000.0 * 9.81 * 0.5;
    println!("floor pressure {p0:.1} Pa = {:.4} ρgH", p0 / rgh);
    assert!((p0 / rgh - 1.0).abs() < 0.01, "floor pressure {p0} Pa vs ρgH = {rgh} Pa");
    // Force gauges on the wall groups: the hydrostatic thrust ρgH²/2 on the right wall (the
    // gauge's box holds the wall's particles at x ≥ 1 m, the corner below the floor included) and the
    // water's weight ρgHL on the floor, both within 1%; the elevation gauge reads H within dx/4.
    let g = sim.sample_gauges();
    let (thrust, weight) = (1000.0 * 9.81 * 0.5 * 0.5 / 2.0, 1000.0 * 9.81 * 0.5 * 1.0);
    println!("right wall {:.1} N/m = {:.4} ρgH²/2; floor {:.1} N/m = {:.4} ρgHL; elevation {:.5} m", g[0][0], g[0][0] / thrust, -g[1][1], -g[1][1] / weight, g[2][0]);
    assert!((g[0][0] / thrust - 1.0).abs() < 0.01, "wall thrust {} N/m vs {thrust}", g[0][0]);
    assert!((-g[1][1] / weight - 1.0).abs() < 0.01, "floor load {} N/m vs {weight}", -g[1][1]);
    assert!((g[2][0] - 0.5).abs() < 0.005, "elevation {} m vs 0.5", g[2][0]);
}

/// 3D, 10 × 10 × 8 particles (dx 0.04, h = 2 dx): NOT at the 2D standard. Measured: rms 0.21-0.29%
/// at t = 0.1-0.3 s falling to 0.11% at 1 s, max 1.19% at t = 0.2 s (the top of a vertical edge,
/// where two walls meet the free surface), ≤ 0.80% from 0.4 s. The rms is the coarse lattice's (8
/// particles deep): at the start every particle feels what the one at the tank's centre at its height feels, to
/// 3·10⁻⁴ g, and at dx 0.02 (16 deep)
/// the same tank stays within rms 0.096%, max 0.73% (0.5 s, validation/walls.md). Held to those
/// figures (rms < 0.4%, max < 1.5%, and < 1% from 0.6 s) so a regression shows; the 1%/0.1%
/// criteria are missed at this resolution (README).
#[test]
fn still_tank_in_3d_stays_at_rest() {
    let mut sim = scene(
        r#"
[simulation]
dimension = 3
dx = 0.04
h_over_dx = 2.0
end_time = 1.0
gravity = [0.0, 0.0, -9.81]
artificial_viscosity = 0.02
density_diffusion = { model = "fourtakas2019", delta = 0.1 }
[[fluid]]
name = "water"
density = 1000.0
[[fill]]
box = { min = [0.0, 0.0, 0.0], max = [0.4, 0.4, 0.32] }
[[boundary]]
box = { min = [0.0, 0.0, 0.0], max = [0.4, 0.4, 0.5] }
open = ["front"]
"#,
        &[],
    );
    stays_at_rest(&mut sim, 0.32, 1.0, 0.1, &Limits { rms: 0.4, max: 1.0, settle: 0.6, early: 1.5 }, "still tank 3D");
}

/// A floor sloping 1 in 5 under the water (polyline walls on the fluid's lattice, a staircase at
/// dx), at the flat-floor standard. Measured (dx 0.02, h = 2 dx, 2 s): rms ≤ 0.034%, max ≤ 0.40%
/// (a top corner). It was 4.0% and rms 0.64% while the lattice had holes: every 5th column a
/// lattice point on the slope's line belonged to neither the fill nor the wall, and the point
/// under the corner of the side wall and the slope was left out of the wall (boundary/layers.rs).
#[test]
fn tank_with_a_sloping_floor_stays_at_rest() {
    let mut sim = scene(
        r#"
[simulation]
dimension = 2
dx = 0.02
h_over_dx = 2.0
end_time = 2.0
gravity = [0.0, -9.81]
artificial_viscosity = 0.02
density_diffusion = { model = "fourtakas2019", delta = 0.1 }
[[fluid]]
name = "water"
density = 1000.0
[[fill]]
polygon = [[0.0, 0.0], [1.0, 0.2], [1.0, 0.5], [0.0, 0.5]]
[[boundary]]
polyline = [[0.0, 0.8], [0.0, 0.0], [1.0, 0.2], [1.0, 0.8]]
"#,
        &[],
    );
    stays_at_rest(&mut sim, 0.5, 2.0, 0.1, &CRITERIA, "sloping floor");
}

#[test]
fn circular_basin_stays_at_rest() {
    // The lower half of a disc of radius 0.5 m, filled to its centre line.
    let n = 64;
    let mut poly: Vec<String> = (0..=n)
        .map(|k| {
            let t = std::f64::consts::PI * (1.0 + k as f64 / n as f64);
            format!("[{:.6}, {:.6}]", 0.5 + 0.5 * t.cos(), 0.5 + 0.5 * t.sin())
        })
        .collect();
    poly.dedup();
    let text = format!(
        r#"
[simulation]
dimension = 2
dx = 0.02
h_over_dx = 2.0
end_time = 2.0
gravity = [0.0, -9.81]
artificial_viscosity = 0.02
density_diffusion = {{ model = "fourtakas2019", delta = 0.1 }}
[[fluid]]
name = "water"
density = 1000.0
[[fill]]
polygon = [{}]
[[boundary]]
circle = {{ center = [0.5, 0.5], radius = 0.5 }}
"#,
        poly.join(", ")
    );
    let mut sim = scene(&text, &[]);
    stays_at_rest(&mut sim, 0.5, 2.0, 0.1, &CRITERIA, "circular basin");
}

#[test]
fn a_polyline_that_crosses_itself_is_refused_naming_the_key() {
    let text = r#"
[simulation]
dimension = 2
dx = 0.05
end_time = 0.1
gravity = [0.0, -9.81]
[[fluid]]
name = "water"
density = 1000.0
[[fill]]
box = { min = [0.2, 0.2], max = [0.4, 0.4] }
[[boundary]]
polyline = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]
"#;
    let e = sph_core::Simulation::from_toml_str(text, "bad.toml", &[]).unwrap_err();
    assert_eq!(e.key, "boundary[0].polyline", "{e}");
    assert!(e.line.is_some() && e.message.contains("crosses itself"), "{e}");
}

#[test]
fn a_fill_reaching_into_a_wall_is_trimmed_with_a_warning() {
    let text = r#"
[simulation]
dimension = 2
dx = 0.05
end_time = 0.1
gravity = [0.0, -9.81]
[[fluid]]
name = "water"
density = 1000.0
[[fill]]
box = { min = [-0.1, 0.0], max = [0.5, 0.5] }
[[boundary]]
box = { min = [0.0, 0.0], max = [1.0, 1.0] }
open = ["top"]
"#;
    let sim = sph_core::Simulation::from_toml_str(text, "overlap.toml", &[]).unwrap();
    let w = sim.warnings();
    assert!(w.iter().any(|m| m.contains("fill[0]") && m.contains("boundary[0]")), "{w:?}");
    // The particles left are all inside the tank.
    let f = sim.frame();
    assert!(fluid_positions(&f).iter().all(|p| p[0] > 0.0), "fluid left inside the wall");
}
