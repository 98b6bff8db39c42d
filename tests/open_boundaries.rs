//! Open boundaries (issue 17): plane Poiseuille flow entering a channel through an inlet with a
//! uniform profile and leaving through an outlet (`cases/channel_inlet_2d.toml`, H = 1 m,
//! U = 1 m/s, Re = 10, 20 particles across, h = 2 dx). Downstream (x = 2H, 1H before the outlet)
//! the profile must be the parabola u = 6 U y (H − y)/H² within 2% of its centreline speed 1.5 U:
//! each particle's u − u_parabola(y), averaged over t ∈ [3, 5] s in bins of dx across the channel
//! (binning u itself would mix the layers of particles near the walls into the error); and in the
//! steady state the mass flux out (removed at the outlet, and the net mass crossing the section
//! x = 2H) must equal the flux in (created at the inlet) within 1%. Also: ids stay unique and old ids
//! untouched, the run is identical on 1 and 2 threads, and bad input is refused naming the key.

mod common;
use common::*;

const H: f64 = 1.0;
const U: f64 = 1.0;
const RHO: f64 = 1000.0;

/// Mass created at the inlet and removed at the outlet so far [kg per metre].
fn totals(sim: &sph_core::Simulation) -> (f64, f64) {
    let t = sim.open_boundary_totals();
    assert_eq!(t.len(), 2);
    assert_eq!(t[0].0, "inlet[0]");
    assert_eq!(t[1].0, "outlet[0]");
    (t[0].1.mass_created, t[1].1.mass_removed)
}

#[test]
fn channel_profile_develops_to_the_parabola_and_mass_flux_balances() {
    let mut sim = case("channel_inlet_2d", &[]);
    let dx = 0.05;
    let nb = (H / dx).round() as usize;
    let (t0, t1, xs) = (3.0, 5.0, 2.0 * H);
    advance(&mut sim, t0);
    let first = sim.frame();
    let (in0, out0) = totals(&sim);
    let mut sum_u = vec![0.0; nb];
    let mut count = vec![0usize; nb];
    let mut section_flux = Vec::new();
    let mut frames = 0;
    let mut t = t0;
    // Net mass crossing the plane x = xs between frames (ids present in both; a particle moves
    // at most 0.15 m in 0.1 s).
    let mut crossed = 0.0;
    let mut prev = first.clone();
    while t < t1 - 1e-9 {
        t += 0.1;
        advance(&mut sim, t);
        let f = sim.frame();
        frames += 1;
        let d = f.dimension;
        for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
            if let Ok(j) = prev.id.binary_search(&f.id[i]) {
                let (a, b) = (prev.position[j * d], f.position[i * d]);
                if a < xs && b >= xs {
                    crossed += f.mass[i];
                } else if a >= xs && b < xs {
                    crossed -= f.mass[i];
                }
            }
        }
        // Ids ascending and unique (output order), original ids of fluid that stayed unchanged.
        assert!(f.id.windows(2).all(|w| w[0] < w[1]), "ids not unique and ascending");
        let (mut mu, width) = (0.0, 0.5);
        for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
            let (x, y, u) = (f.position[i * d], f.position[i * d + 1], f.velocity[i * d]);
            if (x - xs).abs() < 0.5 * width {
                mu += f.mass[i] * u;
                let b = ((y / dx).floor().max(0.0) as usize).min(nb - 1);
                sum_u[b] += u - 6.0 * U * y * (H - y) / (H * H);
                count[b] += 1;
            }
        }
        section_flux.push(mu / width);
        prev = f;
    }
    let (in1, out1) = totals(&sim);
    let flux_in = (in1 - in0) / (t1 - t0);
    let flux_out = (out1 - out0) / (t1 - t0);
    let flux_slab = section_flux.iter().sum::<f64>() / section_flux.len() as f64;
    let flux_section = crossed / (t1 - t0);
    let nominal = RHO * U * H;
    println!(
        "flux in {flux_in:.2} (nominal {nominal}), out at the outlet {flux_out:.2}, across x = 2H {flux_section:.2} (net crossings), slab estimate Σ m u / 0.5H at 2H {flux_slab:.2} kg/s/m ({frames} frames)"
    );
    // Profile against the parabola, in bins of dx across the channel.
    let umax = 1.5 * U;
    let mut worst: f64 = 0.0;
    for b in 0..nb {
        let y = (b as f64 + 0.5) * dx;
        let exact = 6.0 * U * y * (H - y) / (H * H);
        let e = sum_u[b] / count[b] as f64;
        worst = worst.max(e.abs() / umax);
        println!("y = {y:.3}: mean u − u_parabola = {e:+.4} m/s (parabola at the bin centre {exact:.4}; {} samples)", count[b]);
    }
    println!("profile at x = 2H: max |u − u_parabola| = {:.2}% of the centreline speed", 100.0 * worst);
    // Ids of fluid particles present at t0 and at t1 are the same labels (nothing renumbered):
    // the particles created since then all have ids above every id at t0.
    let last = sim.frame();
    let max0 = *first.id.iter().max().unwrap();
    let kept = first.id.iter().filter(|id| last.id.binary_search(id).is_ok()).count();
    assert!(kept > 0 && last.id.iter().filter(|&&id| id > max0).count() + kept == last.len(), "ids were renumbered");
    assert!(worst < 0.02, "profile error {:.2}% of the centreline speed (target 2%)", 100.0 * worst);
    assert!((flux_in / nominal - 1.0).abs() < 0.01, "inlet flux {flux_in} against the imposed {nominal}");
    assert!((flux_out / flux_in - 1.0).abs() < 0.01, "outlet flux {flux_out} against inlet flux {flux_in}");
    assert!((flux_section / flux_in - 1.0).abs() < 0.01, "flux across x = 2H {flux_section} against inlet flux {flux_in}");
    // The slab estimate weighs the particles' velocities by their number in the slab, which the
    // particle arrangement near the walls biases low (measured −1.0%): a looser check.
    assert!((flux_slab / flux_in - 1.0).abs() < 0.02, "slab flux estimate at x = 2H {flux_slab} against inlet flux {flux_in}");
}

#[test]
fn channel_frames_are_identical_on_1_and_2_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut sim = case("channel_inlet_2d", &[]);
            advance(&mut sim, 0.3);
            (sim.frame(), sim.open_boundary_totals())
        })
    };
    let ((f1, t1), (f2, t2)) = (run(1), run(2));
    assert!(t1[0].1.created > 0 && t1[1].1.removed > 0, "nothing crossed: {t1:?}");
    assert_eq!(t1, t2);
    assert_eq!(f1.id, f2.id);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&f1.position), bits(&f2.position));
    assert_eq!(bits(&f1.velocity), bits(&f2.velocity));
    assert_eq!(bits(&f1.density), bits(&f2.density));
}

/// The channel scene with one line replaced; the build must fail naming `key`.
fn refused(from: &str, to: &str, key: &str) {
    let text = std::fs::read_to_string(root().join("cases/channel_inlet_2d.toml")).unwrap();
    assert!(text.contains(from), "{from}");
    let text = text.replacen(from, to, 1);
    match sph_core::Simulation::from_toml_str(&text, "<test>", &[]) {
        Ok(_) => panic!("accepted: {to}"),
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.contains(key), "`{to}`: the error does not name {key}: {msg}");
            println!("{to} → {msg}");
        }
    }
}

#[test]
fn bad_open_boundaries_are_refused_naming_the_key() {
    let inlet_normal = "normal = [1.0, 0.0]             # the flow direction: into the channel";
    refused("dimension = 2", "dimension = 2\nscheme = \"dfsph\"", "simulation.scheme");
    refused("dimension = 2", "dimension = 2\nshifting = { coefficient = 2.0 }", "simulation.shifting");
    refused(inlet_normal, "normal = [1.0, 0.2]", "inlet[0].normal");
    refused(inlet_normal, "normal = [-1.0, 0.0]", "inlet[0].normal");
    refused("velocity = 1.0 ", "velocity = [-1.0, 0.0] ", "inlet[0].velocity");
    refused("velocity = 1.0 ", "velocity = 20.0 ", "inlet[0].velocity");
    refused("velocity = 1.0 ", "velocity = [1.0, 0.0, 0.0] ", "inlet[0].velocity");
    refused("velocity = 1.0 ", "velocity = \"4*t\" ", "inlet[0].velocity");
    refused("velocity = 1.0 ", "velocity = 1.0\nlayers = 1 ", "inlet[0].layers");
    refused("segment = [[0.0, 0.0], [0.0, 1.0]]", "segment = [[0.0, -0.2], [0.0, 1.0]]", "inlet[0]");
    refused("segment = [[3.0, 0.0], [3.0, 1.0]]", "segment = [[3.0, 0.0], [3.0, 1.0]]\nvelocity = -0.5", "outlet[0].velocity");
    refused("segment = [[3.0, 0.0], [3.0, 1.0]]", "segment = [[3.0, 0.0], [3.0, 1.0]]\npressure = \"zero\"", "outlet[0].pressure");
    refused("segment = [[3.0, 0.0], [3.0, 1.0]]", "segment = [[3.0, 0.0], [3.0, 1.0]]\nspeed = 1", "speed");
    refused("segment = [[3.0, 0.0], [3.0, 1.0]]", "segment = [[-0.1, 0.0], [-0.1, 1.0]]", "outlet[0]");
    refused("output_interval = 0.25", "output_interval = 0.25\ndomain = { min = [-0.1, -0.5], max = [5.0, 1.5] }", "inlet[0]");
}

/// Run test of `cases/cylinder_re100_2d.toml` (Schaefer & Turek 2D-2, Re 100; the benchmark itself
/// is `validation/cylinder_re100.py`, minutes of CPU): the case builds with its background
/// pressure, outlet pressure and δ-SPH, runs 0.05 s of the impulsive start, the gauge's drag is
/// finite and downstream, and no fluid is lost (the cavity that opened behind the cylinder without
/// the background pressure shows as a falling fluid count, though only after ~0.5 s).
#[test]
fn cylinder_re100_case_builds_and_starts() {
    let mut sim = case("cylinder_re100_2d", &[]);
    let n0 = sim.frame().kind.iter().filter(|&&k| k == 0).count();
    let mut cd = Vec::new();
    for i in 1..=5 {
        advance(&mut sim, 0.01 * i as f64);
        let g = sim.sample_gauges();
        cd.push(2.0 * g[0][0] / (1.0 * 1.0 * 1.0 * 0.1));
    }
    let n1 = sim.frame().kind.iter().filter(|&&k| k == 0).count();
    let mean = cd.iter().sum::<f64>() / cd.len() as f64;
    println!("fluid {n0} -> {n1}; Cd samples {cd:?}, mean {mean:.3}");
    assert!(cd.iter().all(|c| c.is_finite()), "{cd:?}");
    assert!(mean > 0.5 && mean < 10.0, "mean Cd {mean} over t in [0.01, 0.05] s");
    assert!(n1 as f64 > 0.99 * n0 as f64, "fluid count {n0} -> {n1}");
}
