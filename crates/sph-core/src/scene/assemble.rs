//! The one mapping from a validated [`Scene`] to a built model: particles from fills and
//! boundaries laid out in particle sets (each fluid, each boundary, each body), materials, the
//! assembled [`Physics`], and the scheme. Every rejection names its TOML key and line.

use super::geometry::{region, Region};
use super::validate::{memory_budget_particles, positive, vector, Ctx};
use super::{Scene, SchemeKind};
use crate::boundary::geometry;
use crate::dim::{Dim, D2, D3};
use crate::equations::eos::Tait;
use crate::error::SceneError;
use crate::model::{AnyWorld, Model};
use crate::particles::{ParticleSet, Particles, SetKind};
use crate::physics::{ArtificialViscosity, DensityDiffusion, Material, Physics, Viscosity};
use crate::gauge::Gauge;
use crate::probe::Probe;
use crate::scheme::dfsph::Dfsph;
use crate::scheme::wcsph::Wcsph;
use crate::world::{Settings, World};

/// A scene built and ready to step.
pub struct Built {
    /// The model (world and scheme).
    pub world: AnyWorld,
    /// Probes.
    pub probes: Vec<Probe>,
    /// Frame interval [s].
    pub output_interval: f64,
    /// What the assembly changed or doubts (e.g. fill particles inside a wall left out).
    pub warnings: Vec<String>,
    /// Gauges.
    pub gauges: Vec<Gauge>,
}


/// Validate `scene` (whose TOML text is `text`, read from `file`) and build the simulation.
pub fn build(scene: &Scene, text: &str, file: &str) -> Result<Built, SceneError> {
    let cx = Ctx { text, file };
    let s = &scene.simulation;
    let mut warnings = Vec::new();
    let mut gauges = Vec::new();
    let world = match s.dimension {
        2 => AnyWorld::D2(build_world::<D2>(scene, &cx, &mut warnings, &mut gauges)?),
        3 => AnyWorld::D3(build_world::<D3>(scene, &cx, &mut warnings, &mut gauges)?),
        d => return Err(cx.err("simulation.dimension", format!("must be 2 or 3, got {d}"))),
    };
    let probes = scene
        .probe
        .iter()
        .enumerate()
        .map(|(i, p)| Probe { name: p.name.clone().unwrap_or_else(|| format!("probe{i}")), position: p.position.clone() })
        .collect();
    let output_interval = s.output_interval.unwrap_or(s.end_time / 50.0);
    Ok(Built { world, probes, output_interval, warnings, gauges })
}

/// What the default strength and set-back of boundary force particles depend on.
pub(super) struct ForceEnv {
    pub g_mag: f64,
    /// Unit vector against gravity (zero without gravity).
    pub up: Vec<f64>,
    /// Height of the initial free surface along `up` [m].
    pub surface: f64,
    pub fluid_depth: f64,
    pub c0_max: f64,
    pub dx: f64,
    pub h: f64,
    /// Kernel support radius [m].
    pub support: f64,
}

/// Strength and set-back of a set of boundary force particles.
pub(super) struct ForceSetup {
    /// K [m²/s²].
    pub k: f64,
    /// K/β^(d-1).
    pub strength: f64,
    /// Set-back behind the surface [m].
    pub offset: f64,
}

/// K (default max(g·H, (c₀/10)²)), K/β^(d-1), and the set-back: the scene's `offset`, or (when
/// `load_depth` is given) the stand-off of resting fluid under the hydrostatic load at that depth
/// minus dx/2, else 0.
pub(super) fn force_setup<D: Dim>(cx: &Ctx, key: &str, stiffness: Option<f64>, beta: f64, offset: Option<f64>, load_depth: Option<f64>, env: &ForceEnv) -> Result<ForceSetup, SceneError> {
    let k = match stiffness {
        Some(k) => {
            positive(cx, &format!("{key}.stiffness"), k)?;
            k
        }
        None => (env.g_mag * env.fluid_depth).max((env.c0_max / 10.0).powi(2)),
    };
    if beta < 1.0 || !beta.is_finite() {
        return Err(cx.err(&format!("{key}.beta"), format!("must be ≥ 1, got {beta}")));
    }
    let strength = k / beta.powi(D::N as i32 - 1);
    let offset = match offset {
        Some(o) => {
            if !(o >= 0.0 && o.is_finite()) {
                return Err(cx.err(&format!("{key}.offset"), format!("must be ≥ 0, got {o}")));
            }
            o
        }
        None if load_depth.is_some() => {
            // Resting fluid presses on the wall with P ≈ ρ g D: the first row needs g·D/dx.
            let depth = load_depth.unwrap_or(0.0);
            let load = if env.g_mag * depth > 0.0 { env.g_mag * depth } else { k };
            let gap = crate::boundary::force_particles::equilibrium_distance(strength, load / env.dx, env.h, env.dx / beta, D::N);
            (gap - 0.5 * env.dx).max(0.0)
        }
        None => 0.0,
    };
    Ok(ForceSetup { k, strength, offset })
}

fn build_world<D: Dim>(scene: &Scene, cx: &Ctx, warnings: &mut Vec<String>, gauges: &mut Vec<Gauge>) -> Result<Model<D>, SceneError> {
    let s = &scene.simulation;
    // Bodies alone (no [[fill]]: e.g. linked bodies in air) need no fluid.
    let no_fluid = scene.fill.is_empty() && !scene.body.is_empty();
    super::validate::tables(scene, cx, no_fluid)?;
    let gravity = match &s.gravity {
        Some(g) => vector::<D>(cx, "simulation.gravity", g)?,
        None => D::Vector::default(),
    };
    let g_mag = D::norm2(gravity).sqrt();
    let dx = s.dx;
    let h = s.h_over_dx * dx;
    let support = s.kernel.support_over_h() * h;
    let vol = dx.powi(D::N as i32);

    // Fluid particles from the fills, later fills replacing earlier ones where they overlap.
    struct Seed {
        x: [f64; 3],
        v: [f64; 3],
        p: Option<f64>,
        fluid: usize,
        fill: usize,
    }
    let tracer_setup = super::tracers::Setup::new(scene, cx)?;
    let mut seeds: Vec<Seed> = Vec::new();
    let mut fill_hydro = Vec::new();
    let mut regions = Vec::new();
    for (i, f) in scene.fill.iter().enumerate() {
        let key = format!("fill[{i}]");
        let fluid = match &f.fluid {
            None => 0,
            Some(n) => scene.fluid.iter().position(|m| &m.name == n).ok_or_else(|| {
                cx.err(&format!("{key}.fluid"), format!("no [[fluid]] is named `{n}`"))
            })?,
        };
        let vel: Vec<Box<dyn Fn(&[f64]) -> f64>> = match &f.velocity {
            Some(v) if v.len() != D::N => {
                return Err(cx.err(&format!("{key}.velocity"), format!("needs {} components, got {}", D::N, v.len())))
            }
            Some(v) => v
                .iter()
                .enumerate()
                .map(|(k, c)| c.compile().map_err(|e| cx.err(&format!("{key}.velocity[{k}]"), e)))
                .collect::<Result<_, _>>()?,
            None => (0..D::N).map(|_| Box::new(|_: &[f64]| 0.0) as Box<dyn Fn(&[f64]) -> f64>).collect(),
        };
        let pressure = match &f.pressure {
            Some(p) => Some(p.compile().map_err(|e| cx.err(&format!("{key}.pressure"), e))?),
            None => None,
        };
        let reg = region::<D>(cx, &key, f)?;
        // Refuse before allocating: a dx typo can ask for billions of particles.
        let estimate: f64 = (0..D::N).map(|a| ((reg.hi[a] - reg.lo[a]) / dx).max(1.0)).product();
        let budget = memory_budget_particles();
        if estimate > budget {
            return Err(cx.err(
                "simulation.dx",
                format!("{key} would place about {estimate:.3e} particles at dx = {dx}: more than this machine's memory holds (about {budget:.1e}); check dx and the fill's size"),
            ));
        }
        seeds.retain(|sd| !(reg.inside)(&sd.x[..D::N]));
        let before = seeds.len();
        let points = match f.lattice {
            // A later fill continues the first fill's lattice (a bubble or a layer in a tank).
            super::Lattice::Square if !regions.is_empty() && scene.fill[0].lattice == super::Lattice::Square => {
                let anchor: &Region = &regions[0];
                geometry::anchored_lattice(&reg.lo, &reg.hi, dx, &anchor.lo)
            }
            super::Lattice::Square => geometry::lattice(&reg.lo, &reg.hi, dx),
            super::Lattice::Hexagonal if D::N == 2 => geometry::hexagonal_lattice(&reg.lo, &reg.hi, dx),
            super::Lattice::Hexagonal => return Err(cx.err(&format!("{key}.lattice"), "a hexagonal lattice needs dimension 2")),
        };
        for x in points {
            let p = &x[..D::N];
            if (reg.inside)(p) {
                let mut v = [0.0; 3];
                for (k, c) in vel.iter().enumerate() {
                    v[k] = c(p);
                }
                let pr = pressure.as_ref().map(|c| c(p));
                if v.iter().chain(pr.iter()).any(|c| !c.is_finite()) {
                    return Err(cx.err(&format!("{key}.velocity"), format!("is not finite at {p:?}")));
                }
                seeds.push(Seed { x, v, p: pr, fluid, fill: i });
            }
        }
        if seeds.len() == before {
            return Err(cx.err(&key, format!("places no particle: the shape is smaller than dx = {dx}")));
        }
        fill_hydro.push(f.hydrostatic.unwrap_or(g_mag > 0.0));
        regions.push(reg);
    }

    // Bodies displace the fluid: clear fill particles inside a pressure-coupled body, and within
    // dx/2 of a boundary-force body's surface, so the first fluid row starts at the resting
    // stand-off from its particles.
    let shapes = super::bodies::shapes::<D>(scene, cx, dx)?;
    if !shapes.is_empty() {
        let margin: Vec<f64> = scene.body.iter().map(|b| if b.coupling == super::Coupling::Pressure { 0.0 } else { 0.5 * dx }).collect();
        seeds.retain(|sd| !shapes.iter().zip(&margin).any(|(s, m)| s.contains(&sd.x[..D::N], *m)));
    }
    // Each body's solid particles continue the lattice of the fill around its centroid (else the
    // first fill), so at rest the fluid meets a solid of its own arrangement.
    let origins: Vec<Vec<f64>> = shapes
        .iter()
        .map(|s| {
            let c = s.mass_properties().centroid;
            regions.iter().find(|r| (r.inside)(&c[..D::N])).or(regions.first()).map_or(vec![0.0; D::N], |r| r.lo.clone())
        })
        .collect();
    // A skin takes the fluid's place in the gaps between its bodies.
    let skin_gaps = super::skin::gaps::<D>(scene, cx, &shapes, &origins, dx)?;
    seeds.retain(|sd| !super::skin::covers(&skin_gaps, &sd.x, dx));

    // Height along -g, for hydrostatic starts and default speeds.
    let up: Vec<f64> = if g_mag > 0.0 { D::to_vec(gravity).iter().map(|c| -c / g_mag).collect() } else { vec![0.0; D::N] };
    let height = |x: &[f64]| x.iter().zip(&up).map(|(a, b)| a * b).sum::<f64>();
    let fluid_depth = {
        let hs: Vec<f64> = seeds.iter().map(|sd| height(&sd.x)).collect();
        if hs.is_empty() { 0.0 } else { hs.iter().cloned().fold(f64::MIN, f64::max) - hs.iter().cloned().fold(f64::MAX, f64::min) + dx }
    };

    // A fluid is used when a fill holds it or an inlet brings it.
    let used: Vec<bool> = (0..scene.fluid.len()).map(|f| seeds.iter().any(|sd| sd.fluid == f) || scene.inlet.iter().any(|c| c.fluid_index(scene) == Some(f))).collect();
    let mut materials = Vec::new();
    for (i, f) in scene.fluid.iter().enumerate() {
        let c0 = match (f.sound_speed, f.reference_speed) {
            (Some(c), _) => {
                positive(cx, &format!("fluid[{i}].sound_speed"), c)?;
                c
            }
            (None, Some(v)) => {
                positive(cx, &format!("fluid[{i}].reference_speed"), v)?;
                10.0 * v
            }
            // A lighter fluid beside a denser one: derived from the densest (multi_fluid::assemble).
            (None, None) if super::multi_fluid::derives_sound_speed(scene, &used, i) => f64::NAN,
            (None, None) if g_mag > 0.0 && fluid_depth > 0.0 => 10.0 * (2.0 * g_mag * fluid_depth).sqrt(),
            (None, None) => {
                return Err(cx.err(
                    &format!("fluid[{i}].sound_speed"),
                    "give sound_speed or reference_speed (without gravity there is no √(2gH) to derive it from)",
                ))
            }
        };
        materials.push(Material {
            name: f.name.clone(),
            eos: Tait { rho0: f.density, c0, gamma: f.gamma, background: f.background_pressure },
            nu: f.viscosity,
        });
    }

    let multi_fluid = super::multi_fluid::assemble(scene, cx, &used, &mut materials)?;
    let surface_tension = super::surface_tension::assemble(scene, cx, &used)?;

    // Boundaries.
    // Without fluid the body particles' nominal density (their mass plays no part then).
    let rho0 = materials.first().map_or(1000.0, |m| m.eos.rho0);
    let surface = seeds.iter().map(|sd| height(&sd.x)).fold(f64::MIN, f64::max) + 0.5 * dx;
    let env = ForceEnv { g_mag, up: up.clone(), surface, fluid_depth, c0_max: materials.iter().map(|m| m.eos.c0).fold(0.0, f64::max), dx, h, support };
    let fluid_points: Vec<[f64; 3]> = seeds.iter().map(|sd| sd.x).collect();
    let super::walls::Walls { sets: boundary_sets, mut groups, lo: mut bounds_lo, hi: mut bounds_hi } = super::walls::build::<D>(scene, cx, &env, &fluid_points, regions.first().map_or(&[][..], |r| &r.lo))?;

    // Fill particles that sit among a layered wall's particles (a fill reaching into the wall) are
    // removed, with a warning naming the fill and the boundary.
    for (name, pts, kind) in &boundary_sets {
        if matches!(kind, SetKind::BoundaryForce { .. }) {
            continue;
        }
        let near = super::geometry::near_points(pts, 0.5 * dx * (1.0 - 1e-9), D::N);
        let before = seeds.len();
        let mut per_fill = vec![0usize; scene.fill.len()];
        seeds.retain(|sd| {
            let keep = !near(&sd.x[..D::N]);
            if !keep {
                per_fill[sd.fill] += 1;
            }
            keep
        });
        if seeds.len() < before {
            for (f, n) in per_fill.iter().enumerate().filter(|(_, n)| **n > 0) {
                warnings.push(format!("fill[{f}] reaches into the wall particles of {name}: {n} fluid particles there were left out"));
            }
        }
    }
    // Fill particles inside a closed-mesh obstacle (deeper than its wall layers) are left out too.
    let fluid_points: Vec<[f64; 3]> = seeds.iter().map(|sd| sd.x).collect();
    for (name, solid) in super::geometry::mesh_obstacles::<D>(scene, cx, &fluid_points, support)? {
        let before = seeds.len();
        seeds.retain(|sd| !solid.inside(sd.x));
        if seeds.len() < before {
            warnings.push(format!("the fill reaches into the mesh obstacle {name}: {} fluid particles inside it were left out", before - seeds.len()));
        }
    }
    if seeds.is_empty() && !no_fluid {
        return Err(cx.err("fill", "every fill particle lies inside a wall"));
    }
    // Open boundaries: the inlet buffers are seeded on their own lattice (fill particles there
    // and past any buffer are left out); a buffer reaching into a wall is refused.
    let fluids: Vec<(String, Tait)> = materials.iter().map(|m| (m.name.clone(), m.eos)).collect();
    let open = super::open::build::<D>(scene, cx, dx, support, &fluids, &tracer_setup.tracers, gravity)?;
    if let Some(open) = &open {
        for z in open.zones.iter().filter(|z| z.is_inlet()) {
            if !seeds.iter().any(|sd| {
                let x = D::from_slice(&sd.x);
                z.s(x) < 0.0 && z.s(x) >= -dx && z.over_patch(x)
            }) {
                return Err(cx.err(&format!("{}.normal", z.name), "no fill particle lies within dx downstream of the inlet (on the side `normal` points to): the normal must point into the fluid"));
            }
        }
        seeds.retain(|sd| open.zones.iter().all(|z| z.place(D::from_slice(&sd.x)) == crate::open_boundary::Place::Fluid || (!z.is_inlet() && z.place(D::from_slice(&sd.x)) == crate::open_boundary::Place::Buffer)));
        super::open::check_walls::<D>(cx, open, dx, &boundary_sets)?;
        for (_, inlet) in &open.inlets {
            for ((x, v), p) in inlet.x.iter().zip(&inlet.v).zip(&inlet.p) {
                seeds.push(Seed { x: *x, v: *v, p: *p, fluid: inlet.fluid, fill: 0 });
            }
        }
    }

    // Particles in sets: each fluid (ids in fill order, 0..n_fluid), then each boundary, then
    // each body, in arrays reserved to their exact size (grown by doubling they could hold twice
    // the memory).
    let mut ps = Particles::<D>::default();
    ps.reserve(seeds.len() + boundary_sets.iter().map(|b| b.1.len()).sum::<usize>());
    let mut sets: Vec<ParticleSet> = Vec::new();
    let mut tops = vec![f64::MIN; scene.fill.len()];
    for sd in &seeds {
        tops[sd.fill] = tops[sd.fill].max(height(&sd.x) + 0.5 * dx);
    }
    let top_all = tops.iter().cloned().fold(f64::MIN, f64::max);
    // A fill's rest density: its fluid's, times the factor of its tracers (salt water).
    let rho0_of_fill = |k: usize, f: &super::FillCfg| {
        tracer_setup.factor(k)
            * match &f.fluid {
                None => scene.fluid[0].density,
                Some(n) => scene.fluid.iter().find(|m| &m.name == n).map_or(0.0, |m| m.density),
            }
    };
    // Stacked layers whose rest densities differ: several fluids, or one fluid whose fills a
    // tracer makes denser (brine under fresh water). Each particle then carries the weight of
    // every fill above it, not only of its own fill.
    let stacked = multi_fluid.is_some() || (scene.fill.len() > 1 && tracer_setup.sets_density());
    let column: Vec<(&super::geometry::Region, f64)> = regions.iter().zip(scene.fill.iter()).enumerate().map(|(k, (r, f))| (r, rho0_of_fill(k, f))).collect();
    let (mut particle_fill, mut particle_rho0) = (Vec::new(), Vec::new());
    for (f, mat) in materials.iter().enumerate() {
        let start = ps.len();
        for (id, sd) in seeds.iter().enumerate().filter(|(_, sd)| sd.fluid == f) {
            // A tracer with a density coefficient changes the fill's rest density (salt water).
            let eos = Tait { rho0: mat.eos.rho0 * tracer_setup.factor(sd.fill), ..mat.eos };
            particle_fill.push(sd.fill);
            particle_rho0.push(mat.eos.rho0);
            let rho = if let Some(p) = sd.p {
                eos.density(p)
            } else if fill_hydro[sd.fill] && stacked {
                // Stacked layers: the weight of every fill above (layers, a bubble).
                eos.density(eos.background + super::multi_fluid::column_pressure(&sd.x[..D::N], &up, g_mag, top_all, dx, &column))
            } else if fill_hydro[sd.fill] {
                eos.density(eos.background + eos.rho0 * g_mag * (tops[sd.fill] - height(&sd.x)))
            } else {
                eos.rho0
            };
            ps.push(id as u64, D::from_slice(&sd.x), D::from_slice(&sd.v), rho, rho * vol);
        }
        if ps.len() > start {
            sets.push(ParticleSet { name: mat.name.clone(), kind: SetKind::Fluid { fluid: f }, range: start..ps.len(), measured: false });
        }
    }
    drop(seeds);
    for (name, pts, kind) in boundary_sets {
        let start = ps.len();
        for p in pts {
            ps.push(ps.len() as u64, D::from_slice(&p), D::Vector::default(), rho0, rho0 * vol);
        }
        sets.push(ParticleSet { name, kind, range: start..ps.len(), measured: false });
    }
    let mut bodies = super::bodies::build::<D>(scene, cx, &shapes, &origins, &env, rho0, &mut ps, &mut sets, &mut groups)?;
    let acoustic_dt = s.cfl.unwrap_or(super::DEFAULT_CFL) * h / env.c0_max;
    let mut skin = super::skin::build::<D>(scene, cx, &skin_gaps, &mut bodies, rho0, dx, acoustic_dt, &mut ps, &mut sets, &mut groups)?;
    let linked = super::joints::build::<D>(scene, cx, &shapes, &mut bodies)?;
    for s in &shapes {
        let (l, u) = s.bounds();
        for a in 0..D::N {
            bounds_lo[a] = bounds_lo[a].min(l[a]);
            bounds_hi[a] = bounds_hi[a].max(u[a]);
        }
    }

    tracer_setup.install(&mut ps, &particle_fill, &particle_rho0);
    if let Some(open) = &open {
        let fluid_ranges: Vec<_> = sets.iter().filter(|s| matches!(s.kind, SetKind::Fluid { .. })).map(|s| s.range.clone()).collect();
        super::open::give_inlet_tracers(open, &mut ps, &fluid_ranges);
    }

    // Domain.
    let periodic: Vec<bool> = match &s.periodic {
        Some(p) if p.len() != D::N => {
            return Err(cx.err("simulation.periodic", format!("needs {} flags, got {}", D::N, p.len())))
        }
        Some(p) => p.clone(),
        None => vec![false; D::N],
    };
    let (lo, hi) = match &s.domain {
        Some(d) => {
            let lo = vector::<D>(cx, "simulation.domain.min", &d.min)?;
            let hi = vector::<D>(cx, "simulation.domain.max", &d.max)?;
            if (0..D::N).any(|i| D::get(hi, i) <= D::get(lo, i)) {
                return Err(cx.err("simulation.domain", "max must exceed min on every axis"));
            }
            (lo, hi)
        }
        None => {
            if periodic.iter().any(|&p| p) {
                return Err(cx.err("simulation.periodic", "periodic axes need simulation.domain (the period)"));
            }
            let mut lo = D::Vector::default();
            let mut hi = D::Vector::default();
            for a in 0..D::N {
                let mut l = regions.iter().map(|r| r.lo[a]).fold(bounds_lo[a], f64::min);
                let mut u = regions.iter().map(|r| r.hi[a]).fold(bounds_hi[a], f64::max);
                let margin = (0.5 * (u - l)).max(4.0 * h);
                l -= margin;
                u += margin;
                D::set(&mut lo, a, l);
                D::set(&mut hi, a, u);
            }
            (lo, hi)
        }
    };
    for (i, r) in regions.iter().enumerate() {
        for a in 0..D::N {
            if r.lo[a] < D::get(lo, a) - 1e-12 || r.hi[a] > D::get(hi, a) + 1e-12 {
                return Err(cx.err(&format!("fill[{i}]"), "lies (partly) outside simulation.domain"));
            }
        }
    }
    let mut per = [false; 3];
    for a in 0..D::N {
        per[a] = periodic[a];
        if periodic[a] {
            let l = D::get(hi, a) - D::get(lo, a);
            if l < 3.0 * support {
                return Err(cx.err("simulation.domain", format!("the periodic length on axis {a} ({l}) must be at least 3 kernel supports ({})", 3.0 * support)));
            }
        }
    }
    for (i, p) in scene.probe.iter().enumerate() {
        vector::<D>(cx, &format!("probe[{i}].position"), &p.position)?;
    }
    gauges.extend(super::gauges::build::<D>(scene, cx, &mut sets)?);

    let physics = Physics {
        solid_bodies: sets.iter().any(|s| matches!(s.kind, SetKind::Body { solid: true, .. })),
        linked_bodies: super::joints::linked_pairs(linked.as_ref()),
        kernel: s.kernel,
        h,
        gravity: if g_mag > 0.0 { Some(gravity) } else { None },
        viscosity: if materials.iter().any(|m| m.nu > 0.0) {
            Some(Viscosity { form: s.viscosity_form, c: crate::equations::viscosity::constant(s.viscosity_form, s.kernel, D::N) })
        } else {
            None
        },
        artificial_viscosity: match s.artificial_viscosity {
            Some(a) if !(a >= 0.0 && a.is_finite()) => {
                return Err(cx.err("simulation.artificial_viscosity", format!("α must be ≥ 0, got {a}")))
            }
            Some(a) if a > 0.0 => Some(ArtificialViscosity { alpha: a }),
            _ => None,
        },
        density_diffusion: match &s.density_diffusion {
            Some(d) if !(d.delta >= 0.0 && d.delta.is_finite()) => {
                return Err(cx.err("simulation.density_diffusion.delta", format!("δ must be ≥ 0, got {}", d.delta)))
            }
            Some(d) if d.delta > 0.0 => Some(DensityDiffusion { model: d.model, delta: d.delta }),
            _ => None,
        },
        shifting: match &s.shifting {
            Some(c) if !(c.coefficient >= 0.0 && c.coefficient.is_finite()) => {
                return Err(cx.err("simulation.shifting.coefficient", format!("must be ≥ 0, got {}", c.coefficient)))
            }
            Some(c) if c.coefficient > 0.0 => Some(crate::physics::Shifting { coefficient: c.coefficient }),
            _ => None,
        },
        damping: match &s.damping {
            Some(d) => {
                positive(cx, "simulation.damping.until", d.until)?;
                let tau = d.time_scale.unwrap_or(d.until / 10.0);
                positive(cx, "simulation.damping.time_scale", tau)?;
                Some((d.until, tau))
            }
            None => None,
        },
        dx,
        materials,
        boundary_groups: groups,
        multi_fluid,
        tracers: tracer_setup.tracers,
        surface_tension,
    };
    let settings = Settings { cfl: s.cfl.unwrap_or(super::DEFAULT_CFL), fixed_dt: s.dt, max_density_error: s.max_density_error, periodic: per };
    if let Some(open) = &open {
        super::open::check_domain::<D>(&cx, open, dx, lo, hi)?;
    }
    let mut world = World::new(ps, sets, physics, settings, (lo, hi), bodies);
    if let Some(open) = open {
        super::open::install(cx, &mut world, open, dx)?;
    }
    if let Some(l) = linked {
        world.constraints = Box::new(l);
    }
    if let Some(sk) = &mut skin {
        for a in 0..D::N {
            sk.period[a] = if per[a] { D::get(hi, a) - D::get(lo, a) } else { 0.0 };
        }
    }
    // Its particles start at rest with zero acceleration, as `World::new` left them: nothing to place.
    world.skin = skin;
    super::wall_start::hydrostatic(&mut world);
    super::dfsph::check_other_scheme(scene, cx)?;
    let scheme: Box<dyn crate::scheme::Scheme<D>> = match s.scheme {
        SchemeKind::Wcsph => Box::new(Wcsph::new(&world)),
        SchemeKind::Dfsph => Box::new(Dfsph::new(&world, super::dfsph::settings(scene, cx, warnings)?)),
    };
    Ok(Model::new(world, scheme))
}
