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

/// Net fluid mass that crossed the plane x = `xs` downstream between frames `prev` and `f` (ids
/// present in both; a particle moves much less than the buffers' depth between them).
fn net_crossing(prev: &sph_core::Frame, f: &sph_core::Frame, xs: f64) -> f64 {
    let d = f.dimension;
    let mut crossed = 0.0;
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
    crossed
}

#[test]
fn channel_profile_develops_to_the_parabola_and_mass_flux_balances() {
    channel_profile_and_flux(&[]);
}

/// The same channel with particle shifting (Lind et al. 2012, A = 2): buffer particles are not
/// shifted and no fluid particle is shifted into a buffer, so the inlet still creates exactly ρUH
/// and the same profile and flux criteria hold.
#[test]
fn channel_with_particle_shifting_keeps_the_parabola_and_mass_flux() {
    channel_profile_and_flux(&["simulation.shifting={coefficient=2.0}"]);
}

fn channel_profile_and_flux(overrides: &[&str]) {
    let mut sim = case("channel_inlet_2d", overrides);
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
        crossed += net_crossing(&prev, &f, xs);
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

/// Two fluids through open boundaries (`cases/channel_two_fluids_2d.toml`): water (1000 kg/m³)
/// enters through an inlet over the channel's lower half and an oil (800 kg/m³) through one over
/// its upper half, both at the uniform U, and both leave through one outlet. With one dynamic
/// viscosity μ for both the developed flow is the one-fluid parabola u = 6 U y (H − y)/H² across
/// the interface (velocity and shear stress continuous at y = H/2, where the parabola is
/// symmetric), so over t ∈ [3, 5] s at x = 2H: the profile of both fluids together within 2% of
/// 1.5U (as the one-fluid channel); each inlet creates ρ_k U H/2 within 1%, and the net mass of each
/// fluid crossing x = 2H and the outlet's removals balance it within 1% (each fluid carries half
/// the flow); the interface stays at H/2: the water's volume depth in the slab at 2H (Σ m/ρ over
/// its width) within half a particle spacing of H/2 at every frame (the interface repulsion
/// keeps a gap of under a spacing between the fluids). Measured: profile 1.73%, inlets exact,
/// crossings 0.00% (water) and −0.25% (oil), outlet −0.53%, depths 0.487–0.513 m (±0.25 dx).
#[test]
fn two_fluids_enter_through_their_own_inlets_and_keep_their_interface() {
    let mut sim = case("channel_two_fluids_2d", &[]);
    let dx = 0.05;
    let nb = (H / dx).round() as usize;
    let (t0, t1, xs, width) = (3.0, 5.0, 2.0 * H, 0.5);
    let rho = [1000.0, 800.0];
    advance(&mut sim, t0);
    let at = |sim: &sph_core::Simulation| {
        let t = sim.open_boundary_totals();
        assert_eq!(t.iter().map(|z| z.0.as_str()).collect::<Vec<_>>(), ["inlet[0]", "inlet[1]", "outlet[0]"]);
        [t[0].1.mass_created, t[1].1.mass_created, t[2].1.mass_removed]
    };
    let before = at(&sim);
    let mut prev = sim.frame();
    let (mut sum_u, mut count) = (vec![0.0; nb], vec![0usize; nb]);
    let mut crossed = [0.0; 2];
    let mut t = t0;
    while t < t1 - 1e-9 {
        t += 0.1;
        advance(&mut sim, t);
        let f = sim.frame();
        let d = f.dimension;
        let mut depth = 0.0;
        for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
            let (x, y, u) = (f.position[i * d], f.position[i * d + 1], f.velocity[i * d]);
            assert!(f.material[i] < 2, "a fluid particle of material {}", f.material[i]);
            if (x - xs).abs() < 0.5 * width {
                let b = ((y / dx).floor().max(0.0) as usize).min(nb - 1);
                sum_u[b] += u - 6.0 * U * y * (H - y) / (H * H);
                count[b] += 1;
                if f.material[i] == 0 {
                    depth += f.mass[i] / f.density[i] / width;
                }
            }
        }
        println!("t = {t:.1} s: water depth at x = 2H {depth:.4} m");
        assert!((depth - 0.5 * H).abs() < 0.5 * dx, "t = {t:.1} s: the water's depth at x = 2H is {depth} m (H/2 = {})", 0.5 * H);
        for (q, c) in crossed.iter_mut().enumerate() {
            let mine = |fr: &sph_core::Frame| {
                let mut g = fr.clone();
                for k in 0..g.len() {
                    if g.material[k] as usize != q {
                        g.kind[k] = 9;
                    }
                }
                g
            };
            *c += net_crossing(&mine(&prev), &mine(&f), xs);
        }
        prev = f;
    }
    let after = at(&sim);
    let span = t1 - t0;
    let worst = (0..nb).map(|b| (sum_u[b] / count[b] as f64).abs() / (1.5 * U)).fold(0.0, f64::max);
    println!("profile at x = 2H, both fluids: max |u − u_parabola| = {:.2}% of 1.5U", 100.0 * worst);
    let created: Vec<f64> = (0..2).map(|q| (after[q] - before[q]) / span).collect();
    let removed = (after[2] - before[2]) / span;
    for q in 0..2 {
        let nominal = rho[q] * U * 0.5 * H;
        println!("fluid {q}: created {:.2}, crossing x = 2H {:.2} kg/s/m (nominal {nominal})", created[q], crossed[q] / span);
        assert!((created[q] / nominal - 1.0).abs() < 0.01, "fluid {q}: inlet flux {} against {nominal}", created[q]);
        assert!((crossed[q] / span / created[q] - 1.0).abs() < 0.01, "fluid {q}: flux across x = 2H {} against its inlet's {}", crossed[q] / span, created[q]);
    }
    let total_in = created[0] + created[1];
    println!("outlet removed {removed:.2} kg/s/m against {total_in:.2} created");
    assert!((removed / total_in - 1.0).abs() < 0.01, "outlet flux {removed} against the inlets' {total_in}");
    assert!(worst < 0.02, "profile error {:.2}% of the centreline speed (target 2%)", 100.0 * worst);
}

/// Several fluids at open boundaries: an inlet names a `[[fluid]]` that exists.
#[test]
fn an_inlet_names_a_known_fluid() {
    let text = std::fs::read_to_string(root().join("cases/channel_two_fluids_2d.toml")).unwrap();
    let bad = text.replacen("fluid = \"oil\"\n\n[[outlet]]", "fluid = \"brine\"\n\n[[outlet]]", 1);
    assert_ne!(bad, text);
    let err = sph_core::Simulation::from_toml_str(&bad, "two.toml", &[]).err().expect("an unknown inlet fluid must be refused").to_string();
    assert!(err.contains("inlet[1].fluid") && err.contains("brine") && err.contains("water, oil"), "{err}");
}

/// A time-dependent inlet: the channel's inflow pulses, u(t) = U (1 + ½ sin 2πt/T), T = 4 s (an
/// expression in t). Over two periods, sampled every 0.1 s: the mass created at the inlet follows
/// the law's ρ H ∫₀ᵗ u dt within one buffer layer, ρ H dx = 50 kg/m (the buffer spawns whole
/// lattice layers; an inflow stuck at U would be off by up to ρ H U T/(2π) = 637 kg/m, 13 layers);
/// and the water carries the pulse: in each half of the second period (the first holds the
/// start-up) the net mass crossing x = 2H is the law's ρ H ∫u dt over it (2637 and 1363 kg/m; a
/// steady flow would carry 2000 in each) within 5% of the steady half period's 2000 kg/m, 100
/// kg/m. What differs is the mass the weakly compressible water stores between the inlet and 2H
/// as the pressure that drives the channel changes with the flow's acceleration (ρ 3H du/dt up to
/// 2.4 kPa at the inlet, and the pulsating wall shear): measured 2055, 2010, 2065 kg/m at t = 4,
/// 6, 8 s, a 2.5% swing of the mean density, which the crossings match to the particle (measured
/// +58 and −68 kg/m against the law).
#[test]
fn a_pulsating_inlet_carries_its_law_into_the_channel() {
    let (period, dx) = (4.0, 0.05);
    let mut sim = case("channel_inlet_2d", &["inlet[0].velocity=\"1 + 0.5*sin(2*pi*t/4)\""]);
    let created = |sim: &sph_core::Simulation| sim.open_boundary_totals()[0].1.mass_created;
    // ρ H ∫₀ᵗ U (1 + ½ sin 2πt/T) dt.
    let law = |t: f64| RHO * H * U * (t + 0.5 * period / (2.0 * std::f64::consts::PI) * (1.0 - (2.0 * std::f64::consts::PI * t / period).cos()));
    let (mut t, mut worst, mut prev) = (0.0, 0.0f64, sim.frame());
    let (mut crossed, mut stored) = ([0.0; 2], Vec::new());
    while t < 2.0 * period - 1e-9 {
        t += 0.1;
        advance(&mut sim, t);
        let f = sim.frame();
        worst = worst.max((created(&sim) - law(t)).abs());
        if t > period + 1e-9 {
            crossed[if t <= 1.5 * period + 1e-9 { 0 } else { 1 }] += net_crossing(&prev, &f, 2.0 * H);
        }
        if ((t / period * 2.0).round() - t / period * 2.0).abs() < 1e-6 {
            let d = f.dimension;
            stored.push((0..f.len()).filter(|&i| f.kind[i] == 0 && f.position[i * d] >= 0.0 && f.position[i * d] < 2.0 * H).map(|i| f.mass[i]).sum::<f64>());
        }
        prev = f;
    }
    let entered = [law(1.5 * period) - law(period), law(2.0 * period) - law(1.5 * period)];
    let layer = RHO * H * dx;
    println!(
        "created mass against ρH∫u dt: worst {worst:.1} kg/m ({:.2} layers); second period's halves: the law {entered:.1?}, crossed x = 2H {crossed:.1?} kg/m ({:+.1}, {:+.1}); mass in [0, 2H] every half period {stored:.1?} kg/m",
        worst / layer,
        crossed[0] - entered[0],
        crossed[1] - entered[1]
    );
    assert!(worst <= layer, "the inlet created {worst} kg/m more or less than its law carries in (one layer: {layer})");
    for k in 0..2 {
        assert!((crossed[k] - entered[k]).abs() < 0.05 * RHO * H * U * 0.5 * period, "half period {k}: {} kg/m crossed x = 2H, the law carried {} in", crossed[k], entered[k]);
    }
}

/// Open boundaries with a free surface: a dam break that flows out of the domain
/// (`cases/dam_break_outflow_2d.toml` at a/20: the column a = 0.146 m wide, H = 2a high, an outlet
/// across the floor at x = 4a where the dam-break tank has its far wall). The water leaves: by
/// t = 1.5 s more than half of it has gone through the outlet (measured 71%; the rest drains as a
/// thinning layer), the outflow goes on over the last 0.5 s, and what was removed plus what is in
/// the domain is the initial mass to round-off. Nothing piles up at the outlet: the depth just upstream of
/// its plane stays below 4H/9 (Ritter's depth at the dam site, the most that the collapsing
/// column delivers anywhere downstream of it; an outlet that reflected the flow would raise a bore
/// there, as the far wall of the closed tank does, up to ~H) plus 2 dx. The run stays stable (no
/// guard stop).
#[test]
fn a_dam_break_flows_out_through_an_outlet() {
    let dx = 0.0073;
    let (a, l) = (0.146, 0.584);
    let mut sim = case("dam_break_outflow_2d", &["simulation.dx=0.0073"]);
    let f0 = sim.frame();
    let mass0: f64 = (0..f0.len()).filter(|&i| f0.kind[i] == 0).map(|i| f0.mass[i]).sum();
    let (mut t, mut deepest, mut when) = (0.0, 0.0f64, 0.0);
    let (mut left, mut left_at_1s) = (mass0, mass0);
    while t < 1.5 - 1e-9 {
        t += 0.02;
        advance(&mut sim, t);
        let f = sim.frame();
        let d = f.dimension;
        let fluid = || (0..f.len()).filter(|&i| f.kind[i] == 0);
        // Depth just upstream of the outlet plane: the highest particle within 3 dx of it.
        let depth = fluid().filter(|&i| f.position[i * d] >= l - 3.0 * dx && f.position[i * d] < l).map(|i| f.position[i * d + 1] + 0.5 * dx).fold(0.0, f64::max);
        if depth > deepest {
            (deepest, when) = (depth, t);
        }
        left = fluid().filter(|&i| f.position[i * d] < l).map(|i| f.mass[i]).sum();
        if (t - 1.0).abs() < 1e-9 {
            left_at_1s = left;
        }
    }
    let totals = sim.open_boundary_totals();
    let removed = totals[0].1.mass_removed;
    let f = sim.frame();
    let in_domain: f64 = (0..f.len()).filter(|&i| f.kind[i] == 0).map(|i| f.mass[i]).sum();
    let ritter = 4.0 * (2.0 * a) / 9.0;
    println!(
        "t = 1.5 s: {:.1}% of the water left upstream of the outlet ({:.1}% at t = 1 s), {:.1}% removed; deepest at the outlet {deepest:.4} m (t = {when:.2} s) against 4H/9 = {ritter:.4} m; mass removed + in the domain − initial = {:.2e} kg/m",
        100.0 * left / mass0,
        100.0 * left_at_1s / mass0,
        100.0 * removed / mass0,
        removed + in_domain - mass0
    );
    assert!((removed + in_domain - mass0).abs() < 1e-9 * mass0, "mass not conserved: {removed} removed + {in_domain} left vs {mass0}");
    assert!(removed > 0.5 * mass0, "only {:.1}% of the water left through the outlet by t = 1.5 s", 100.0 * removed / mass0);
    assert!(left < 0.9 * left_at_1s, "the outflow stalled: {left} kg/m upstream at t = 1.5 s, {left_at_1s} at t = 1 s");
    assert!(deepest < ritter + 2.0 * dx, "the water piled up at the outlet: {deepest} m deep at t = {when} s (4H/9 = {ritter} m)");
}

/// An open channel with a free surface (`cases/open_channel_2d.toml`): water enters at U = 0.5
/// m/s through an inlet with a water level d = 0.5 m (its buffer below the level only, hydrostatic
/// under it), runs over a free-slip floor and leaves through an outlet held at the same level
/// (hydrostatic pressure, velocity extrapolated); Fr = 0.23, dx = d/20. Nothing slows the water,
/// so the exact solution is uniform flow at depth d and speed U. In the first second the free
/// surface settles by about 1 cm (its particles' kernels are truncated) while both boundaries
/// hold the level: that launches a surface wave which both level boundaries reflect, so the mean
/// speed swings (+4% at t = 2 s, then about ±2.5% with a period of about 4.3 s, undamped). Over
/// t ∈ [3, 14] s, every 0.25 s, on x ∈ [0.5, 2.5] m: the mean depth Σ(m/ρ)/length within 2% of d
/// and the mean speed within 3% of U (the wave's swing); the free surface (the highest particle
/// in each 0.1 m, + dx/2) within half a spacing of d everywhere; the mass created equals ρUd per
/// second within 1% and the mass removed equals it within 2%. Measured: depth −1.12…+0.75%, speed
/// −2.42…+2.50%, surface within 0.0093 m (0.37 dx), created +0.39% (whole buffer columns), removed
/// −0.57%. With the
/// outlet's pressure extrapolated instead (no level downstream: a subcritical channel needs
/// one), the water piled up: +4% depth and −11% speed at the outlet in 6 s.
#[test]
fn an_open_channel_keeps_its_water_level_between_level_boundaries() {
    let mut sim = case("open_channel_2d", &["simulation.end_time=14.0"]);
    let (d, u0, dx, rho) = (0.5, 0.5, 0.025, 1000.0);
    let (t0, t1) = (3.0, 14.0);
    let (x0, x1) = (0.5, 2.5);
    advance(&mut sim, t0);
    let at = |sim: &sph_core::Simulation| {
        let t = sim.open_boundary_totals();
        (t[0].1.mass_created, t[1].1.mass_removed)
    };
    let (c0, r0) = at(&sim);
    let mut t = t0;
    let (mut worst_depth, mut worst_u, mut worst_surface): (f64, f64, f64) = (0.0, 0.0, 0.0);
    while t < t1 - 1e-9 {
        t += 0.25;
        advance(&mut sim, t);
        let f = sim.frame();
        let dm = f.dimension;
        let span: Vec<usize> = (0..f.len()).filter(|&i| f.kind[i] == 0 && f.position[i * dm] > x0 && f.position[i * dm] < x1).collect();
        let depth = span.iter().map(|&i| f.mass[i] / f.density[i]).sum::<f64>() / (x1 - x0);
        let mass: f64 = span.iter().map(|&i| f.mass[i]).sum();
        let u = span.iter().map(|&i| f.mass[i] * f.velocity[i * dm]).sum::<f64>() / mass;
        let mut tops = vec![f64::MIN; 20];
        for &i in &span {
            let b = (((f.position[i * dm] - x0) / 0.1) as usize).min(19);
            tops[b] = tops[b].max(f.position[i * dm + 1] + 0.5 * dx);
        }
        let surface = tops.iter().map(|&y| (y - d).abs()).fold(0.0, f64::max);
        println!("t = {t:.2} s: depth {depth:.4} m ({:+.2}%), speed {u:.4} m/s ({:+.2}%), surface within {surface:.4} m of d", 100.0 * (depth / d - 1.0), 100.0 * (u / u0 - 1.0));
        worst_depth = worst_depth.max((depth / d - 1.0).abs());
        worst_u = worst_u.max((u / u0 - 1.0).abs());
        worst_surface = worst_surface.max(surface);
    }
    let (c1, r1) = at(&sim);
    let nominal = rho * u0 * d;
    let (created, removed) = ((c1 - c0) / (t1 - t0), (r1 - r0) / (t1 - t0));
    println!("created {created:.2}, removed {removed:.2} kg/s/m (ρUd = {nominal})");
    assert!(worst_depth < 0.02, "depth off by {:.2}% of d", 100.0 * worst_depth);
    assert!(worst_u < 0.03, "speed off by {:.2}% of U", 100.0 * worst_u);
    assert!(worst_surface < 0.5 * dx, "the free surface is {worst_surface} m from the level (half a spacing: {})", 0.5 * dx);
    assert!((created / nominal - 1.0).abs() < 0.01, "inlet flux {created} against ρUd = {nominal}");
    assert!((removed / nominal - 1.0).abs() < 0.02, "outlet flux {removed} against ρUd = {nominal}");
}

/// Water levels in 3D (rectangular patches): the open channel 0.3 m wide between free-slip side
/// walls, d = 0.5 m, U = 0.5 m/s, dx = d/10, inlet and outlet at the level. Over t = 0.5–1.5 s the
/// inlet creates ρ U d w = 75 kg/s within 2% (whole buffer columns of 6 × 10 particles, 15 kg, in
/// 1 s), the outlet removes it within 5%, and the water in the channel stays within 2% of its
/// initial mass. Measured: created 75.29 kg/s (+0.39%), removed 76.55 (+2.1%), mass −0.36%.
#[test]
fn an_open_channel_in_3d_runs_between_water_levels() {
    let text = r#"
[simulation]
dimension = 3
dx = 0.05
h_over_dx = 1.3
end_time = 1.5
output_interval = 0.5
gravity = [0.0, 0.0, -9.81]
density_diffusion = { model = "fourtakas2019", delta = 0.1 }
artificial_viscosity = 0.02
domain = { min = [-0.5, -0.3, -0.2], max = [2.5, 0.6, 1.2] }

[[fluid]]
name = "water"
density = 1000.0
reference_speed = 2.5

[[fill]]
box = { min = [0.0, 0.0, 0.0], max = [2.2, 0.3, 0.5] }
velocity = [0.5, 0.0, 0.0]

[[boundary]]
box = { min = [-0.4, 0.0, 0.0], max = [2.4, 0.3, 1.0] }
open = ["left", "right", "z+"]
slip = true

[[inlet]]
rectangle = [[0.0, 0.0, 0.0], [0.0, 0.3, 0.0], [0.0, 0.0, 0.8]]
normal = [1.0, 0.0, 0.0]
velocity = 0.5
water_level = 0.5

[[outlet]]
rectangle = [[2.0, 0.0, 0.0], [2.0, 0.3, 0.0], [2.0, 0.0, 0.8]]
normal = [1.0, 0.0, 0.0]
water_level = 0.5
"#;
    let mut sim = sph_core::Simulation::from_toml_str(text, "open_channel_3d.toml", &[]).unwrap_or_else(|e| panic!("{e}"));
    let mass = |sim: &sph_core::Simulation| {
        let f = sim.frame();
        (0..f.len()).filter(|&i| f.kind[i] == 0).map(|i| f.mass[i]).sum::<f64>()
    };
    let m0 = mass(&sim);
    advance(&mut sim, 0.5);
    let t = sim.open_boundary_totals();
    let (c0, r0) = (t[0].1.mass_created, t[1].1.mass_removed);
    advance(&mut sim, 1.5);
    let t = sim.open_boundary_totals();
    let (created, removed) = (t[0].1.mass_created - c0, t[1].1.mass_removed - r0);
    let m1 = mass(&sim);
    println!("3D open channel, t = 0.5-1.5 s: created {created:.2} kg/s, removed {removed:.2} kg/s (ρUdw = 75); mass {:+.2}%", 100.0 * (m1 / m0 - 1.0));
    assert!((created / 75.0 - 1.0).abs() < 0.02, "inlet flux {created} kg/s against 75");
    assert!((removed / 75.0 - 1.0).abs() < 0.05, "outlet flux {removed} kg/s against 75");
    assert!((m1 / m0 - 1.0).abs() < 0.02, "the channel's water changed by {:+.2}%", 100.0 * (m1 / m0 - 1.0));
}

/// A water level is a height against gravity that sets the buffer's pressure: refused with a
/// `pressure`, without gravity, on an inlet whose normal is not horizontal, or below every buffer
/// particle.
#[test]
fn water_levels_are_validated() {
    let text = std::fs::read_to_string(root().join("cases/open_channel_2d.toml")).unwrap();
    let refused = |from: &str, to: &str, key: &str, says: &str| {
        let bad = text.replacen(from, to, 1);
        assert_ne!(bad, text, "{from}");
        let err = sph_core::Simulation::from_toml_str(&bad, "channel.toml", &[]).err().unwrap_or_else(|| panic!("{to}: accepted")).to_string();
        assert!(err.contains(key) && err.contains(says), "{to}: {err}");
    };
    refused("water_level = 0.5\n", "water_level = 0.5\npressure = 100.0\n", "inlet[0].water_level", "not both");
    refused("gravity = [0.0, -9.81]", "gravity = [0.0, 0.0]", "inlet[0].water_level", "gravity");
    refused("gravity = [0.0, -9.81]", "gravity = [-1.0, -9.81]", "inlet[0].normal", "horizontal");
    refused("water_level = 0.5\n", "water_level = -0.1\n", "inlet[0].water_level", "below every buffer particle");
    refused("water_level = 0.5    ", "water_level = nan    ", "outlet[0].water_level", "finite");
}

/// Open boundaries in 3D (rectangular patches): a square duct, 0.2 m × 0.2 m inside adami2012
/// walls, fluid entering through an inlet rectangle at U = 0.5 m/s (uniform) and leaving through
/// an outlet rectangle 1 m downstream, ν = 0.01 m²/s (Re = U·0.2/ν = 10), 8 particles across,
/// started from rest. Over t = 1.5-2.5 s (not yet steady: the viscous time a²/ν is 4 s, but the
/// pressure waves that balance the fluxes take a few tenths of a second): the mass created at the inlet is ρ U A, 20 kg/s,
/// within 1% (the buffer's lattice carries it exactly, up to one layer of 8 × 8 particles,
/// 0.16 kg, in 1 s); the mass removed at the outlet equals it within 2%; ids stay unique.
/// Measured: 20.000 kg/s in, 19.625 out (−1.9%: the duct's water is still being compressed by
/// the pressure that builds up for the viscous drop, so the balance is near its bound).
#[test]
fn a_duct_flows_through_rectangular_open_boundaries_in_3d() {
    let text = r#"
[simulation]
dimension = 3
dx = 0.025
h_over_dx = 2.0
end_time = 2.5
output_interval = 0.5
[[fluid]]
name = "water"
density = 1000.0
viscosity = 0.01
reference_speed = 1.0
[[fill]]
box = { min = [0.0, 0.0, 0.0], max = [1.1, 0.2, 0.2] }
hydrostatic = false
[[boundary]]
box = { min = [-0.2, 0.0, 0.0], max = [1.3, 0.2, 0.2] }
open = ["left", "right"]
[[inlet]]
rectangle = [[0.0, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, 0.2]]
normal = [1.0, 0.0, 0.0]
velocity = 0.5
[[outlet]]
rectangle = [[1.0, 0.0, 0.0], [1.0, 0.2, 0.0], [1.0, 0.0, 0.2]]
normal = [1.0, 0.0, 0.0]
"#;
    let mut sim = scene(text, &[]);
    let totals = |sim: &sph_core::Simulation| {
        let t = sim.open_boundary_totals();
        (t[0].1.mass_created, t[1].1.mass_removed)
    };
    advance(&mut sim, 1.5);
    let (in0, out0) = totals(&sim);
    advance(&mut sim, 2.5);
    let (in1, out1) = totals(&sim);
    let (flux_in, flux_out) = (in1 - in0, out1 - out0);
    let nominal = 1000.0 * 0.5 * 0.2 * 0.2;
    let f = sim.frame();
    println!("3D duct, t = 1.5-2.5 s: flux in {flux_in:.3} kg/s (ρUA = {nominal}), out {flux_out:.3} kg/s; {} particles", f.len());
    assert!(f.id.windows(2).all(|w| w[0] < w[1]), "ids not unique and ascending");
    assert!((flux_in / nominal - 1.0).abs() < 0.01, "inlet flux {flux_in} against ρUA = {nominal}");
    assert!((flux_out / flux_in - 1.0).abs() < 0.02, "outlet flux {flux_out} against inlet flux {flux_in}");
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
    refused(inlet_normal, "normal = [1.0, 0.2]", "inlet[0].normal");
    refused(inlet_normal, "normal = [-1.0, 0.0]", "inlet[0].normal");
    refused("velocity = 1.0 ", "velocity = [-1.0, 0.0] ", "inlet[0].velocity");
    refused("velocity = 1.0 ", "velocity = 20.0 ", "inlet[0].velocity");
    refused("velocity = 1.0 ", "velocity = [1.0, 0.0, 0.0] ", "inlet[0].velocity");
    // In time: flowing out after t = 1 s, past c₀/3 = 5 m/s by t = 1.25 s, an unknown variable.
    refused("velocity = 1.0 ", "velocity = \"1 - t\" ", "inlet[0].velocity");
    refused("velocity = 1.0 ", "velocity = \"4*t\" ", "inlet[0].velocity");
    refused("velocity = 1.0 ", "velocity = \"1 + s\" ", "inlet[0].velocity");
    refused("velocity = 1.0 ", "velocity = 1.0\ntime_factor = [[0.0, 0.0], [1.0, -1.0]] ", "inlet[0].time_factor");
    refused("velocity = 1.0 ", "velocity = 1.0\ntime_factor = [[1.0, 0.0], [0.5, 1.0]] ", "inlet[0].time_factor");
    refused("velocity = 1.0 ", "velocity = 1.0\ntime_factor = [] ", "inlet[0].time_factor");
    refused("velocity = 1.0 ", "velocity = 1.0\ntime_factor = [[0.0, 0.0], [0.1, 6.0]] ", "inlet[0].velocity");
    refused("velocity = 1.0 ", "velocity = 1.0\nlayers = 1 ", "inlet[0].layers");
    refused("segment = [[0.0, 0.0], [0.0, 1.0]]", "segment = [[0.0, -0.2], [0.0, 1.0]]", "inlet[0]");
    refused("segment = [[3.0, 0.0], [3.0, 1.0]]", "segment = [[3.0, 0.0], [3.0, 1.0]]\nvelocity = -0.5", "outlet[0].velocity");
    refused("segment = [[3.0, 0.0], [3.0, 1.0]]", "segment = [[3.0, 0.0], [3.0, 1.0]]\npressure = \"zero\"", "outlet[0].pressure");
    refused("segment = [[3.0, 0.0], [3.0, 1.0]]", "segment = [[3.0, 0.0], [3.0, 1.0]]\nspeed = 1", "speed");
    refused("segment = [[3.0, 0.0], [3.0, 1.0]]", "segment = [[-0.1, 0.0], [-0.1, 1.0]]", "outlet[0]");
    refused("output_interval = 0.25", "output_interval = 0.25\ndomain = { min = [-0.1, -0.5], max = [5.0, 1.5] }", "inlet[0]");
}

/// The Re 20 cylinder (cases/cylinder_re20_2d.toml) with the cylinder as a held rigid body instead
/// of a wall: the same lattice points carry the extrapolated pressure (a body's solid particles
/// reach the kernel's depth, here the whole disc, as the wall's 5 layers do), so the body feels
/// the force the wall's gauge reads: mean drag over t = 0.5-1 s within 1% (measured: equal to
/// all printed digits, 1.19840e-2 N/m both, Cd 5.992 at this dx, still developing at t = 1 s).
#[test]
fn a_held_body_in_the_channel_feels_the_force_of_the_wall_cylinder() {
    let path = root().join("cases/cylinder_re20_2d.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let wall = "[[boundary]]                    # the cylinder: wall particles inside the circle\ncircle = { center = [0.2, 0.2], radius = 0.05 }\nlayers = 5                      # radius/dx: solid to the centre (no fill particles left in a core)\n";
    assert!(text.contains(wall));
    let gauge = "[[gauge]]\ntype = \"force\"\nname = \"cylinder\"\nboundary = 1\n";
    assert!(text.contains(gauge));
    let body = "[[body]]\nname = \"cylinder\"\ncircle = { center = [0.2, 0.2], radius = 0.05 }\ndensity = 1.0\nfixed_until = 1e9\n";
    let as_body = text.replace(wall, body).replace(gauge, "");
    let o = vec!["simulation.end_time=1.0".to_string()];
    let mut a = sph_core::Simulation::from_toml_str(&text, path.to_str().unwrap(), &o).unwrap_or_else(|e| panic!("{e}"));
    let mut b = sph_core::Simulation::from_toml_str(&as_body, path.to_str().unwrap(), &o).unwrap_or_else(|e| panic!("{e}"));
    let (mut fa, mut fb, mut n) = (0.0, 0.0, 0);
    for k in 1..=20 {
        let t = 0.05 * k as f64;
        advance(&mut a, t);
        advance(&mut b, t);
        if t > 0.5 + 1e-9 {
            fa += a.sample_gauges()[0][0];
            fb += b.bodies()[0].force[0];
            n += 1;
        }
    }
    let (fa, fb) = (fa / n as f64, fb / n as f64);
    let cd = |f: f64| 2.0 * f / (1.0 * 0.2 * 0.2 * 0.1);
    println!("drag over t = 0.5-1 s: wall {fa:.5e} N/m (Cd {:.3}), held body {fb:.5e} N/m (Cd {:.3}), {:+.3}%", cd(fa), cd(fb), 100.0 * (fb / fa - 1.0));
    assert!(fa > 0.0 && (fb / fa - 1.0).abs() < 0.01, "wall {fa} vs body {fb}");
    assert_eq!(b.bodies()[0].position, [0.2, 0.2, 0.0], "the held body moved");
}

/// A free disc of the water's density released on the centreline of the channel
/// (cases/channel_inlet_2d.toml) is carried downstream by the flow: between t = 0.5 and 1 s it
/// moves at 0.6-1.1 × the centreline speed 1.5 m/s (a disc of a third of the width lags the
/// centreline: the flow it blocks is slower on average, by Faxén's correction) and stays on the
/// centreline (|y − 0.5| < dx); the inlet keeps feeding and the outlet keeps removing particles.
/// Measured: 1.483 m/s (0.989 ×), y = 0.5000 m.
#[test]
fn a_free_body_is_carried_through_the_channel() {
    let path = root().join("cases/channel_inlet_2d.toml");
    let text = std::fs::read_to_string(&path).unwrap() + "\n[[body]]\nname = \"disc\"\ncircle = { center = [0.6, 0.5], radius = 0.15 }\ndensity = 1000.0\n";
    let o = vec!["simulation.end_time=1.0".to_string()];
    let mut sim = sph_core::Simulation::from_toml_str(&text, path.to_str().unwrap(), &o).unwrap_or_else(|e| panic!("{e}"));
    advance(&mut sim, 0.5);
    let x0 = sim.bodies()[0].position[0];
    advance(&mut sim, 1.0);
    let b = sim.bodies().remove(0);
    let u = (b.position[0] - x0) / 0.5;
    let (created, removed) = totals(&sim);
    println!("disc: x {:.3} -> {:.3} m, mean speed {u:.3} m/s = {:.3} × 1.5 m/s, y {:.4} m; created {created}, removed {removed}", x0, b.position[0], u / 1.5, b.position[1]);
    assert!(u > 0.6 * 1.5 && u < 1.1 * 1.5, "disc speed {u} m/s");
    assert!((b.position[1] - 0.5).abs() < 0.05, "disc left the centreline: y = {}", b.position[1]);
    assert!(created > 0.0 && removed > 0.0);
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

/// Dye through the inlet (`[[inlet]] tracers = { dye = 1.0 }`, D = 0) into the channel, whose
/// fill carries dye = 0.25: the tracer is advected exactly, so every fluid particle holds 1 or
/// 0.25 and nothing in between; the inlet's buffer starts with the inlet's value (not the fill's);
/// and the dyed mass downstream of the inlet plane equals the mass the inlet created (each
/// particle that crosses the plane is replaced by one created upstream), to round-off, while the
/// front has not reached the outlet (t = 1.5 s: the centreline carries it ~1.5U t = 2.25 m of
/// the 3 m).
#[test]
fn dye_enters_through_the_inlet_and_is_carried_exactly() {
    let text = std::fs::read_to_string(root().join("cases/channel_inlet_2d.toml")).unwrap();
    let text = text.replacen("hydrostatic = false", "hydrostatic = false\ntracers = { dye = 0.25 }", 1);
    let text = text.replacen("velocity = 1.0 ", "tracers = { dye = 1.0 }\nvelocity = 1.0 ", 1);
    let text = format!("{text}\n[[tracer]]\nname = \"dye\"\n");
    let mut sim = scene(&text, &[]);
    let dyed_in_buffer = |sim: &sph_core::Simulation| {
        let f = sim.frame();
        let dye = f.tracer("dye").unwrap();
        let d = f.dimension;
        let (mut buffer, mut fluid, mut n_other) = (0.0, 0.0, 0);
        for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
            let c = dye[i];
            if c != 1.0 && c != 0.25 {
                n_other += 1;
            }
            if c == 1.0 {
                if f.position[i * d] < 0.0 {
                    buffer += f.mass[i];
                } else {
                    fluid += f.mass[i];
                }
            }
        }
        (buffer, fluid, n_other)
    };
    let (buffer0, fluid0, other0) = dyed_in_buffer(&sim);
    let inlet_buffer_mass: f64 = {
        let f = sim.frame();
        (0..f.len()).filter(|&i| f.kind[i] == 0 && f.position[i * f.dimension] < 0.0).map(|i| f.mass[i]).sum()
    };
    assert_eq!(other0, 0);
    assert_eq!(fluid0, 0.0, "dye downstream of the inlet at t = 0");
    assert_eq!(buffer0, inlet_buffer_mass, "the inlet's buffer must start with the inlet's dye");
    advance(&mut sim, 1.5);
    let (buffer1, fluid1, other1) = dyed_in_buffer(&sim);
    let (created, removed) = totals(&sim);
    println!("t = 1.5 s: dyed mass downstream {fluid1:.6} kg/m, created {created:.6}, removed at the outlet {removed:.3}; buffer {buffer1:.3} (t = 0: {buffer0:.3}); other values {other1}");
    assert_eq!(other1, 0, "dye values other than 1 and 0.25: the tracer was not carried exactly");
    assert!(fluid1 > 0.9 * RHO * U * H * 1.5, "too little dye downstream: {fluid1}");
    assert!((fluid1 - created).abs() <= 1e-9 * created, "dyed mass downstream {fluid1} against the mass created {created}");
}

#[test]
fn inlet_tracers_are_validated() {
    let text = std::fs::read_to_string(root().join("cases/channel_inlet_2d.toml")).unwrap();
    let bad = |text: String, key: &str| match sph_core::Simulation::from_toml_str(&text, "<test>", &[]) {
        Ok(_) => panic!("accepted, expected an error naming {key}"),
        Err(e) => assert!(e.to_string().contains(key), "{e}"),
    };
    let with = |inlet: &str, tracer: &str| format!("{}\n[[tracer]]\nname = \"dye\"\n{tracer}\n", text.replacen("velocity = 1.0 ", &format!("{inlet}\nvelocity = 1.0 "), 1));
    bad(with("tracers = { smoke = 1.0 }", ""), "inlet[0].tracers.smoke");
    bad(with("tracers = { dye = 1.0 }", "density_coefficient = 0.7"), "tracer[0].density_coefficient");
}
