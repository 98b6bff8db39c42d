//! Scalar tracers (issue 13 item 2; `../shared/PHYSICS_REFERENCE_2.md` §5 and §2.2).
//!
//! - Diffusion of a step on a still lattice (periodic strip, no gravity, fluid at rest: ρ = ρ₀
//!   and p = 0 exactly, so no particle moves) against the exact periodic erf solution: L∞ error
//!   below 1% of the jump at 2√(Dt) = 0.2, the tracer mass Σ m C conserved to round-off, and the
//!   error falling with dx at fixed h/dx.
//! - Pure advection: with D = 0 every particle keeps its value bit for bit through a moving,
//!   re-sorted flow.
//! - Lock exchange: see `lock_exchange_front_froude_number`.

mod common;
use common::*;
use sph_core::Frame;

/// A periodic strip 1 m × 10 dx, C = 1 on 0.5 ≤ x < 1 (a step up at 0.5, down at 1 ≡ 0).
fn strip(n: usize) -> String {
    let dx = 1.0 / n as f64;
    let ly = 10.0 * dx;
    format!(
        r#"
[simulation]
dimension = 2
dx = {dx}
h_over_dx = 1.3
end_time = 100.0
periodic = [true, true]
domain = {{ min = [0.0, 0.0], max = [1.0, {ly}] }}

[[fluid]]
name = "water"
density = 1000.0
sound_speed = 1e-3

[[tracer]]
name = "dye"
diffusivity = 1e-4

[[fill]]
box = {{ min = [0.0, 0.0], max = [0.5, {ly}] }}

[[fill]]
box = {{ min = [0.5, 0.0], max = [1.0, {ly}] }}
tracers = {{ dye = 1.0 }}
"#
    )
}

/// Exact periodic solution: the steps at 0.5 (up) and 1 (down) smoothed by erf, with images.
fn exact(x: f64, s: f64) -> f64 {
    (-3..=3).map(|n| 0.5 * (libm_erf((x - 0.5 - n as f64) / s) - libm_erf((x - 1.0 - n as f64) / s))).sum()
}

/// erf to 1.2e-7 (Numerical Recipes erfc, Chebyshev fit): far below the 1% tolerance.
fn libm_erf(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t * (-z * z - 1.26551223 + t * (1.00002368 + t * (0.37409196 + t * (0.09678418 + t * (-0.18628806 + t * (0.27886807 + t * (-1.13520398 + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277))))))))).exp();
    if x >= 0.0 { 1.0 - r } else { r - 1.0 }
}

fn tracer_mass(f: &Frame) -> f64 {
    let c = f.tracer("dye").unwrap();
    (0..f.len()).filter(|&i| f.kind[i] == 0).map(|i| f.mass[i] * c[i]).sum()
}

/// (L∞ error / jump at t = 100, relative change of Σ m C, largest displacement) at n particles per metre.
fn diffuse(n: usize) -> (f64, f64, f64) {
    let mut sim = scene(&strip(n), &[]);
    let f0 = sim.frame();
    advance(&mut sim, 100.0);
    let f = sim.frame();
    let s = 2.0 * (1e-4f64 * 100.0).sqrt();
    let c = f.tracer("dye").unwrap();
    let err = (0..f.len()).map(|i| (c[i] - exact(f.position[2 * i], s)).abs()).fold(0.0, f64::max);
    let (m0, m1) = (tracer_mass(&f0), tracer_mass(&f));
    let moved = (0..f.position.len()).map(|k| (f.position[k] - f0.position[k]).abs()).fold(0.0, f64::max);
    (err, (m1 - m0).abs() / m0, moved)
}

#[test]
fn step_diffuses_as_erf_conserving_the_total() {
    let (e1, c1, moved1) = diffuse(100);
    let (e2, c2, moved2) = diffuse(200);
    println!("dx = 1/100: L∞ error {e1:.3e} of the jump, Σ m C change {c1:.1e}, max displacement {moved1:.1e} m");
    println!("dx = 1/200: L∞ error {e2:.3e} of the jump, Σ m C change {c2:.1e}, max displacement {moved2:.1e} m");
    println!("error ratio {:.2}", e1 / e2);
    assert_eq!(moved1.max(moved2), 0.0, "the lattice must stay still");
    assert!(e2 < 0.01, "L∞ error {e2} of the jump at dx = 1/200 (tolerance 1%)");
    assert!(c1.max(c2) < 1e-12, "tracer mass changed by {} (round-off expected)", c1.max(c2));
    // Second order at fixed h/dx (Brookshaw operator on a lattice, dt ∝ h²): 4x expected.
    assert!(e1 / e2 > 3.0, "error ratio {} when halving dx (≥ 3 expected)", e1 / e2);
}

const FLOW: &str = r#"
[simulation]
dimension = 2
dx = 0.02
h_over_dx = 1.3
end_time = 1.0
periodic = [true, true]
domain = { min = [0.0, 0.0], max = [1.0, 1.0] }

[[fluid]]
name = "fluid"
density = 1.0
sound_speed = 10.0

[[tracer]]
name = "dye"

[[tracer]]
name = "salinity"
density_coefficient = 0.0

[[fill]]
box = { min = [0.0, 0.0], max = [1.0, 1.0] }
velocity = ["0.3 - 0.5*cos(2*pi*x)*sin(2*pi*y)", "0.1 + 0.5*sin(2*pi*x)*cos(2*pi*y)"]

[[fill]]
circle = { center = [0.5, 0.5], radius = 0.2 }
velocity = ["0.3 - 0.5*cos(2*pi*x)*sin(2*pi*y)", "0.1 + 0.5*sin(2*pi*x)*cos(2*pi*y)"]
tracers = { dye = 0.75, salinity = 0.035 }
"#;

#[test]
fn advection_without_diffusion_is_exact() {
    let mut sim = scene(FLOW, &[]);
    let f0 = sim.frame();
    advance(&mut sim, 0.5);
    let f = sim.frame();
    let moved = (0..f.len()).map(|i| ((f.position[2 * i] - f0.position[2 * i]).powi(2) + (f.position[2 * i + 1] - f0.position[2 * i + 1]).powi(2)).sqrt()).fold(0.0, f64::max);
    println!("{} steps, particles moved up to {moved:.3} m", sim.steps());
    assert!(moved > 0.1, "the flow must move the particles (moved {moved})");
    for name in ["dye", "salinity"] {
        assert_eq!(f.tracer(name).unwrap(), f0.tracer(name).unwrap(), "{name} changed without diffusion");
    }
    let dyed = f0.tracer("dye").unwrap().iter().filter(|&&c| c == 0.75).count();
    assert!(dyed > 300, "the circle fill carries the dye ({dyed} particles)");
}

#[test]
fn unknown_tracer_names_are_errors_naming_the_key() {
    let bad = FLOW.replace("tracers = { dye = 0.75, salinity = 0.035 }", "tracers = { dey = 0.75 }");
    let e = sph_core::Simulation::from_toml_str(&bad, "<test>", &[]).err().expect("unknown tracer must fail").to_string();
    assert!(e.contains("fill[1].tracers.dey") && e.contains("no [[tracer]] is named `dey`"), "{e}");
    let bad = FLOW.replace("name = \"dye\"", "name = \"density\"");
    let e = sph_core::Simulation::from_toml_str(&bad, "<test>", &[]).err().expect("reserved name must fail").to_string();
    assert!(e.contains("tracer[0].name"), "{e}");
}

/// Distances of the heavy (floor) and light (lid) fronts from the gate: the third-outermost brine
/// particle to the right and fresh particle to the left (robust to a single stray particle).
fn fronts(f: &Frame, s0: f64, gate: f64) -> (f64, f64) {
    let s = f.tracer("salinity").unwrap();
    let (mut brine, mut fresh): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
        if s[i] > 0.5 * s0 { brine.push(f.position[2 * i]) } else { fresh.push(f.position[2 * i]) }
    }
    brine.sort_by(f64::total_cmp);
    fresh.sort_by(f64::total_cmp);
    (brine[brine.len() - 3] - gate, gate - fresh[2])
}

/// Least-squares slope of x(t) over the samples with x in [lo, hi].
fn speed(t: &[f64], x: &[f64], lo: f64, hi: f64) -> (f64, usize) {
    let p: Vec<(f64, f64)> = t.iter().zip(x).filter(|(_, &x)| x >= lo && x <= hi).map(|(&t, &x)| (t, x)).collect();
    let n = p.len() as f64;
    let (mt, mx) = (p.iter().map(|q| q.0).sum::<f64>() / n, p.iter().map(|q| q.1).sum::<f64>() / n);
    let sxy: f64 = p.iter().map(|q| (q.0 - mt) * (q.1 - mx)).sum();
    let sxx: f64 = p.iter().map(|q| (q.0 - mt).powi(2)).sum();
    (sxy / sxx, p.len())
}

/// CI band of the mean front Froude number at H/dx = 20 (target 0.45-0.50 at full resolution,
/// validation/lock_exchange.py). Why it is wider below: the front's position (the third-outermost
/// particle) is noisy at this resolution, and viscous drag on the floor and lid slows the fronts
/// as the artificial viscosity grows (measured at H/dx = 20: Fr 0.35 at α = 0.02, 0.40 at α = 0.01
/// with δ-SPH, 0.456 at the case's α = 0.002). A Froude number above the inviscid 0.5 is never
/// physical, so the upper bound stays.
const FR_CI: (f64, f64) = (0.35, 0.50);

/// Lock exchange (`cases/lock_exchange_2d.toml`: brine S = 0.065 with β = 0.77, Δρ/ρ = 0.050,
/// H = 0.2 m, full-depth lock in a closed tank 6H long) at CI resolution H/dx = 20: the fronts'
/// speed, as Fr = U/√(g'H), while each front is 0.5H-1.15H from the gate (after the initial
/// acceleration, t > 2√(H/g') = 1.3 s); the run stops at t = 2.3 s, once both fronts are past the
/// window. Measured with the case's α 0.002 and δ-SPH (2026-12-22): heavy 0.438, light 0.474,
/// mean 0.456 (inside the full-resolution target 0.45-0.50). Before, at α 0.01 without δ-SPH,
/// the heavy nose's leading particle sank through the floor at t ≈ 2.4 s and the mean was 0.43.
#[test]
fn lock_exchange_front_froude_number() {
    let (h, s0, gate) = (0.2, 0.065, 0.6);
    let gp = 9.81 * 0.77 * s0;
    let mut sim = case("lock_exchange_2d", &["simulation.end_time=2.3"]);
    let (mut t, mut xh, mut xl) = (Vec::new(), Vec::new(), Vec::new());
    let mut next = 0.0;
    let mut lowest = f64::MAX;
    while next <= 2.3 + 1e-9 {
        advance(&mut sim, next);
        let f = sim.frame();
        lowest = (0..f.len()).filter(|&i| f.kind[i] == 0).map(|i| f.position[2 * i + 1]).fold(lowest, f64::min);
        let (a, b) = fronts(&f, s0, gate);
        t.push(sim.time());
        xh.push(a);
        xl.push(b);
        next += 0.05;
    }
    let ((uh, nh), (ul, nl)) = (speed(&t, &xh, 0.5 * h, 1.15 * h), speed(&t, &xl, 0.5 * h, 1.15 * h));
    let u_ref = (gp * h).sqrt();
    let (fh, fl) = (uh / u_ref, ul / u_ref);
    let fm = 0.5 * (fh + fl);
    println!("heavy front Fr {fh:.3} ({nh} samples), light front Fr {fl:.3} ({nl} samples), mean {fm:.3}; theory 0.5, lab 0.46-0.48, target 0.45-0.50");
    assert!(nh >= 5 && nl >= 5, "the fronts must cross the window 0.5H-1.15H ({nh}, {nl} samples)");
    // No fluid particle below the floor's surface y = 0 (the fill starts at dx/2 = 5 mm; measured
    // lowest 2.8 mm to t = 2.3 s, 3.0 mm to 4 s; without δ-SPH the heavy nose's lead particle went through).
    println!("lowest fluid particle {:.1} mm above the floor", 1e3 * lowest);
    assert!(lowest > 0.0, "a fluid particle went below the floor (y = {lowest:.4} m)");
    assert!((FR_CI.0..=FR_CI.1).contains(&fm), "mean front Froude number {fm:.3} outside the CI band {FR_CI:?}");
}

/// A still two-layer tank stratified by salinity alone (one fluid; brine S = 0.065 with β = 0.77
/// under fresh water, Δρ/ρ = 0.05), 0.4 m × 0.2 m, closed by a lid, dx 0.01, no viscosity, after
/// 1 s: the rms speed in units of √(g'H), and per layer (fresh, brine) the mean density error
/// ρ/ρ₀ᵢ − 1 with its hydrostatic value p/(ρ₀ᵢ c₀²). `diffusion`: δ-SPH (Fourtakas 2019, δ 0.1).
fn stratified_tank(diffusion: bool) -> (f64, [(f64, f64); 2]) {
    let dd = if diffusion { r#"density_diffusion = { model = "fourtakas2019", delta = 0.1 }"# } else { "" };
    let text = format!(
        r#"
[simulation]
dimension = 2
dx = 0.01
h_over_dx = 2.0
end_time = 1.0
gravity = [0.0, -9.81]
{dd}

[[fluid]]
name = "water"
density = 1000.0
sound_speed = 7.0

[[tracer]]
name = "salinity"
diffusivity = 0.0
density_coefficient = 0.77

[[fill]]
box = {{ min = [0.0, 0.0], max = [0.4, 0.1] }}
tracers = {{ salinity = 0.065 }}

[[fill]]
box = {{ min = [0.0, 0.1], max = [0.4, 0.2] }}

[[boundary]]
box = {{ min = [0.0, 0.0], max = [0.4, 0.2] }}
"#
    );
    let mut sim = scene(&text, &[]);
    advance(&mut sim, 1.0);
    let f = sim.frame();
    let s = f.tracer("salinity").unwrap();
    let u_ref = (9.81 * 0.77 * 0.065 * 0.2f64).sqrt();
    let (mut v2, mut n) = (0.0, 0.0);
    let mut err = [(0.0, 0.0, 0.0); 2];
    for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
        let (y, vx, vy) = (f.position[2 * i + 1], f.velocity[2 * i], f.velocity[2 * i + 1]);
        v2 += vx * vx + vy * vy;
        n += 1.0;
        let brine = s[i] > 0.5 * 0.065;
        let rho0 = 1000.0 * (1.0 + 0.77 * s[i]);
        // Hydrostatic pressure below the lid (p = 0 there): fresh over 0.1 m, then brine.
        let p = if brine { 1000.0 * 9.81 * 0.1 + 1000.0 * (1.0 + 0.77 * 0.065) * 9.81 * (0.1 - y) } else { 1000.0 * 9.81 * (0.2 - y) };
        let e = &mut err[brine as usize];
        e.0 += f.density[i] / rho0 - 1.0;
        e.1 += p / (rho0 * 49.0);
        e.2 += 1.0;
    }
    ((v2 / n).sqrt() / u_ref, [(err[0].0 / err[0].2, err[0].1 / err[0].2), (err[1].0 / err[1].2, err[1].1 / err[1].2)])
}

/// The salinity-stratified tank above stays at rest, with and without δ-SPH density diffusion.
///
/// The fill: each particle of the lower (brine) fill starts with the weight of both layers above
/// it; until 2026-12-22 a fill of one fluid counted only its own depth, so the brine started 1.7%
/// too light for its load and the tank sloshed (rms 0.19 √(g'H) after 1 s).
///
/// Diffusion: the term acts on the density error ρ − ρ₀ᵢ, not on ρ, so the stratification is no
/// density error. Diffusing ρ itself (as the term did before 2026-12-22) carried the brine's 5%
/// into the fresh layer and the run went unstable within the second. Measured: each layer's mean
/// density error within 0.06% (fresh) and 0.20% (brine) of the hydrostatic one; bound 0.5%.
///
/// The lid: under it the extrapolated wall pressure falls below the background pressure, as above
/// a free surface, and the lid's wall particles counted as dry (left out of the pressure term)
/// until the same date; the fluid under it then stirred at rms 0.24 √(g'H) after 1 s. A wall
/// particle whose support the fluid and walls fill is now never dry (stages::solid_pressure).
/// Measured rms speed after 1 s: 1.4e-2 (no diffusion) and 9.1e-3 √(g'H) (diffusion), the rest
/// of it at the lid's corners; without any wall particle dry: 1.1e-3. Bound 3e-2 √(g'H): eight
/// times below the dry lid's, and 1% of √(gH) = 1.4 m/s (the still-tank criterion) is 4.5e-2.
#[test]
fn a_salinity_stratified_tank_under_a_lid_stays_at_rest() {
    for diffusion in [false, true] {
        let (rms, err) = stratified_tank(diffusion);
        println!("density diffusion {diffusion}: rms speed {rms:.2e} √(g'H)");
        assert!(rms < 3e-2, "the stratified tank moves (diffusion {diffusion}): rms speed {rms:.2e} √(g'H)");
        for (k, name) in ["fresh", "brine"].iter().enumerate() {
            let (got, want) = err[k];
            println!("  {name}: mean ρ/ρ₀ − 1 = {:.4}%, hydrostatic {:.4}%", 100.0 * got, 100.0 * want);
            assert!((got - want).abs() < 0.005, "{name} layer's density error {:.3}% against the hydrostatic {:.3}% (diffusion {diffusion})", 100.0 * got, 100.0 * want);
        }
    }
}
