//! Surface tension (`[[surface_tension]]`, continuum surface force of Morris 2000 with the
//! curvature normalised as in Adami, Hu & Adams 2010; `docs/scenes.md`, surface tension): a static
//! 2D droplet against the Laplace law, a square droplet relaxing to a circle, the Hysing et al.
//! 2009 rising bubble case 1 against the benchmark's reference series, the momentum drift of the
//! (not momentum-conserving) CSF, and the refusals.

mod common;
use common::{advance, case, reference_csv, root, scene};
use sph_core::kernel::{Kernel, WendlandC2};
use sph_core::model::AnyWorld;
use sph_core::scheme::surface_tension::interface;
use sph_core::{Frame, Simulation};

/// Volume of the particles of fluid `material`, and the circularity of the region they fill:
/// the perimeter of the circle of that area over the length of the 0.5 contour of the colour
/// field (Shepard-interpolated with the Wendland C2 kernel of smoothing length `h` onto a grid
/// of spacing `dx/4`; marching squares). Hysing et al. 2009 define circularity this way.
pub fn circularity(f: &Frame, material: u16, h: f64, dx: f64) -> (f64, f64) {
    let d = f.dimension;
    let k = WendlandC2::new(h, 2);
    let s = k.support();
    let fluid: Vec<usize> = (0..f.len()).filter(|&i| f.kind[i] == 0).collect();
    let area: f64 = fluid.iter().filter(|&&i| f.material[i] == material).map(|&i| f.mass[i] / f.density[i]).sum();
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    for &i in fluid.iter().filter(|&&i| f.material[i] == material) {
        for a in 0..2 {
            lo[a] = lo[a].min(f.position[i * d + a] - 2.0 * s);
            hi[a] = hi[a].max(f.position[i * d + a] + 2.0 * s);
        }
    }
    let near: Vec<usize> = fluid
        .iter()
        .copied()
        .filter(|&i| (0..2).all(|a| f.position[i * d + a] > lo[a] - s && f.position[i * d + a] < hi[a] + s))
        .collect();
    let g = 0.25 * dx;
    let (nx, ny) = (((hi[0] - lo[0]) / g) as usize + 1, ((hi[1] - lo[1]) / g) as usize + 1);
    let mut c = vec![0.0f64; nx * ny];
    for iy in 0..ny {
        for ix in 0..nx {
            let (x, y) = (lo[0] + ix as f64 * g, lo[1] + iy as f64 * g);
            let (mut sc, mut sw) = (0.0, 0.0);
            for &j in &near {
                let r = ((x - f.position[j * d]).powi(2) + (y - f.position[j * d + 1]).powi(2)).sqrt();
                if r < s {
                    let w = k.w(r) * f.mass[j] / f.density[j];
                    sw += w;
                    if f.material[j] == material {
                        sc += w;
                    }
                }
            }
            c[iy * nx + ix] = if sw > 0.0 { sc / sw - 0.5 } else { -0.5 };
        }
    }
    let mut perimeter = 0.0;
    for iy in 0..ny - 1 {
        for ix in 0..nx - 1 {
            // Corners counter-clockwise, and the crossings of the 0 level on the four edges.
            let corner = [(ix, iy), (ix + 1, iy), (ix + 1, iy + 1), (ix, iy + 1)];
            let v: Vec<f64> = corner.iter().map(|&(a, b)| c[b * nx + a]).collect();
            let mut pts = Vec::new();
            for e in 0..4 {
                let (a, b) = (v[e], v[(e + 1) % 4]);
                if (a > 0.0) != (b > 0.0) {
                    let t = a / (a - b);
                    let (p, q) = (corner[e], corner[(e + 1) % 4]);
                    pts.push((p.0 as f64 + t * (q.0 as f64 - p.0 as f64), p.1 as f64 + t * (q.1 as f64 - p.1 as f64)));
                }
            }
            for pair in pts.chunks(2).filter(|p| p.len() == 2) {
                perimeter += g * ((pair[0].0 - pair[1].0).powi(2) + (pair[0].1 - pair[1].1).powi(2)).sqrt();
            }
        }
    }
    (2.0 * (std::f64::consts::PI * area).sqrt() / perimeter, area)
}

/// The solver's curvature on the interface of its first surface-tension pair: the mean of κ over
/// the particles with a reliable normal weighted by the discrete delta |n| V (the weight the force
/// integral gives each), and the number of those particles.
fn mean_curvature(sim: &Simulation) -> (f64, usize) {
    let AnyWorld::D2(m) = &sim.world else { panic!("2D") };
    let w: &sph_core::World<sph_core::D2> = m;
    let pair = w.physics.surface_tension[0];
    let it = sph_core::with_kernel!(w.physics.kernel, w.physics.h, 2, |k| if w.periodic.any {
        interface::<sph_core::D2, _, true>(&k, w, &pair)
    } else {
        interface::<sph_core::D2, _, false>(&k, w, &pair)
    });
    let (mut num, mut den) = (0.0, 0.0);
    for ((&i, n), &kappa) in it.index.iter().zip(&it.n).zip(&it.kappa) {
        let weight = n.length() * w.particles.m[i] / w.particles.rho[i];
        num += weight * kappa;
        den += weight;
    }
    (num / den, it.index.len())
}

/// Mean pressure of the fluid particles within `r_in` of `centre` minus that beyond `r_out`; the
/// largest fluid speed; the total momentum of the fluid.
fn laplace_jump(f: &Frame, centre: [f64; 2], r_in: f64, r_out: f64) -> (f64, f64, [f64; 2]) {
    let (mut pi, mut ni, mut po, mut no, mut vmax, mut mom) = (0.0, 0.0, 0.0, 0.0, 0.0f64, [0.0; 2]);
    for i in (0..f.len()).filter(|&i| f.kind[i] == 0) {
        let (x, y) = (f.position[2 * i] - centre[0], f.position[2 * i + 1] - centre[1]);
        let r = (x * x + y * y).sqrt();
        if r < r_in {
            pi += f.pressure[i];
            ni += 1.0;
        } else if r > r_out {
            po += f.pressure[i];
            no += 1.0;
        }
        let (u, v) = (f.velocity[2 * i], f.velocity[2 * i + 1]);
        vmax = vmax.max((u * u + v * v).sqrt());
        mom[0] += f.mass[i] * u;
        mom[1] += f.mass[i] * v;
    }
    (pi / ni - po / no, vmax, mom)
}

/// A drop of one fluid in another of the same density (ρ = 1, ν = 0.05, c₀ = 20), no gravity, in
/// a periodic unit box; `shape` is the drop's fill table.
fn droplet_scene(dx: f64, shape: &str, end: f64) -> String {
    format!(
        r#"
[simulation]
dimension = 2
dx = {dx}
h_over_dx = 2.0
end_time = {end}
periodic = [true, true]
domain = {{ min = [0.0, 0.0], max = [1.0, 1.0] }}
[[fluid]]
name = "drop"
density = 1.0
viscosity = 0.05
sound_speed = 20.0
background_pressure = 10.0
[[fluid]]
name = "ambient"
density = 1.0
viscosity = 0.05
sound_speed = 20.0
[[fill]]
fluid = "ambient"
box = {{ min = [0.0, 0.0], max = [1.0, 1.0] }}
[[fill]]
fluid = "drop"
{shape}
[[surface_tension]]
fluids = ["drop", "ambient"]
coefficient = 1.0
"#
    )
}

/// Laplace law for a static 2D droplet: R = 0.25, σ = 1 (Δp = σ/R = 4 Pa), dx = 1/50 (the drop 25
/// particles across), h = 2 dx. The pressure jump between the drop's core (r < R − 2h) and the
/// ambient fluid beyond R + 2h, averaged over t = 0.6-1.0 (a few capillary times
/// √(ρR³/σ) = 0.125 s), within 5% of σ/R; the solver's mean curvature on the interface and the
/// largest spurious speed against the capillary speed √(σ/(ρR)) = 2 m/s are printed; the CSF's
/// momentum drift (its force sums to zero only for a symmetric interface) is measured.
#[test]
fn static_droplet_obeys_the_laplace_law() {
    let env = |k: &str, d: f64| std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d);
    let (dx, radius, sigma) = (env("ST_DX", 0.02), 0.25, 1.0);
    let hdx = env("ST_HDX", 2.0);
    let nu = env("ST_NU", 0.05);
    let tend = env("ST_T", 1.0);
    let text = droplet_scene(dx, "circle = { center = [0.5, 0.5], radius = 0.25 }", 1.0).replace("h_over_dx = 2.0", &format!("h_over_dx = {hdx}")).replace("viscosity = 0.05", &format!("viscosity = {nu}"));
    let mut sim = scene(&text, &[]);
    let h = hdx * dx;
    let (kappa0, n0) = mean_curvature(&sim);
    println!("t = 0: mean curvature {kappa0:.4} on {n0} interface particles, 1/R = {:.4} ({:+.2}%)", 1.0 / radius, 100.0 * (kappa0 * radius - 1.0));
    let u_cap = (sigma / radius).sqrt();
    let mass: f64 = sim.frame().mass.iter().sum();
    let (mut jumps, mut vmax_late, mut drift) = (Vec::new(), 0.0f64, 0.0f64);
    for k in 1..=((tend / 0.1).round() as usize) {
        let t = 0.1 * k as f64;
        advance(&mut sim, t);
        let f = sim.frame();
        let (dp, vmax, mom) = laplace_jump(&f, [0.5, 0.5], radius - 2.0 * h, radius + 2.0 * h);
        let (kappa, _) = mean_curvature(&sim);
        let (circ, _) = circularity(&f, 0, h, dx);
        let p_drift = (mom[0].hypot(mom[1])) / (mass * u_cap);
        drift = drift.max(p_drift);
        println!("t = {t:.1}: Δp = {dp:.4} ({:+.2}% of σ/R), κ̄ = {kappa:.4} ({:+.2}% of 1/R), max speed {vmax:.2e} = {:.2e} √(σ/ρR), circularity {circ:.4}, steps {}, |Σ m v|/(M √(σ/ρR)) = {p_drift:.2e}", 100.0 * (dp * radius / sigma - 1.0), 100.0 * (kappa * radius - 1.0), vmax / u_cap, sim.steps());
        if t > 0.55 {
            jumps.push(dp);
            vmax_late = vmax_late.max(vmax);
        }
    }
    let dp = jumps.iter().sum::<f64>() / jumps.len() as f64;
    let err = dp * radius / sigma - 1.0;
    println!("mean Δp over t = 0.6-1.0: {dp:.4}, σ/R = {:.4} ({:+.2}%); largest speed {:.2e} √(σ/ρR); momentum drift ≤ {drift:.2e}", sigma / radius, 100.0 * err, vmax_late / u_cap);
    assert!(err.abs() < 0.05, "Laplace jump {dp:.4} against σ/R = {:.4} ({:+.2}%)", sigma / radius, 100.0 * err);
    assert!(vmax_late < 0.05 * u_cap, "spurious speed {vmax_late:.3e} m/s against √(σ/ρR) = {u_cap}");
    assert!(drift < 1e-3, "momentum drift {drift:.2e} of M √(σ/ρR)");
}
