//! `[[inlet]]` and `[[outlet]]` tables → validated [`Zone`]s and the inlet buffers' particles
//! (open boundaries, [`crate::open_boundary`]; Tafuni et al. 2018, CMAME 342, 604). Every
//! rejection names its key.

use super::validate::{vector, Ctx};
use super::value::FieldFn;
use super::{Scene, SchemeKind, Value};
use crate::dim::Dim;
use crate::equations::eos::Tait;
use crate::error::SceneError;
use crate::open_boundary::{InflowLaw, OpenBoundaries, OpenFluid, Place, Zone, ZoneKind};
use crate::world::World;
use crate::particles::{Particles, SetKind};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A velocity: a speed along the boundary's flow direction (number or expression of position and,
/// for inlets, time), or a vector of numbers or expressions.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum VelocityCfg {
    /// One component per axis.
    Vector(Vec<Value>),
    /// Speed along `normal` [m/s].
    Speed(Value),
}

/// A quantity prescribed as a number or `"extrapolated"` from the fluid.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum PressureCfg {
    /// Prescribed [Pa].
    Number(f64),
    /// `"extrapolated"`.
    Mode(String),
}

/// `[[inlet]]`: a plane patch where fluid enters at a prescribed velocity.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InletCfg {
    /// 2D: the two end points of the inlet segment [m].
    pub segment: Option<Vec<Vec<f64>>>,
    /// 3D: three corners p0, p1, p2 of the inlet rectangle (edges p1 − p0 ⟂ p2 − p0) [m].
    pub rectangle: Option<Vec<Vec<f64>>>,
    /// Flow direction through the plane: into the fluid (normalised; ⟂ to the patch).
    pub normal: Vec<f64>,
    /// Inflow velocity [m/s]: a speed along `normal` (number or expression in x, y, z and time t)
    /// or a vector.
    pub velocity: VelocityCfg,
    /// Buffer pressure [Pa] (number) or `"extrapolated"` (default).
    pub pressure: Option<PressureCfg>,
    /// Buffer layers (default ⌈support/dx⌉; fewer would leave the fluid's kernel incomplete).
    pub layers: Option<usize>,
    /// A factor of time multiplying `velocity`: (t [s], factor) points, piecewise linear between
    /// them, held at the first and last value outside (a measured hydrograph, a ramp from rest).
    pub time_factor: Option<Vec<[f64; 2]>>,
    /// Tracer values of the water that enters (`{ dye = 1.0 }`; unnamed tracers 0): the buffer's
    /// particles keep them and every particle the inlet creates carries them.
    pub tracers: Option<std::collections::BTreeMap<String, f64>>,
    /// The `[[fluid]]` that enters (its name; default the first fluid).
    pub fluid: Option<String>,
    /// Free-surface level at the inlet [m, height along −gravity]: the buffer holds fluid below it
    /// only, at the hydrostatic pressure under it (not with `pressure`).
    pub water_level: Option<f64>,
}

impl InletCfg {
    /// Index of the `[[fluid]]` that enters (`fluid`, default the first) among the scene's
    /// fluids; `None` for an unknown name.
    pub(super) fn fluid_index(&self, scene: &Scene) -> Option<usize> {
        self.fluid.as_ref().map_or(Some(0), |n| scene.fluid.iter().position(|m| &m.name == n))
    }
}

/// The piecewise-linear factor of `time_factor` at `t` (points sorted by time, at least one).
fn table_at(points: &[[f64; 2]], t: f64) -> f64 {
    let k = points.partition_point(|q| q[0] <= t);
    if k == 0 {
        points[0][1]
    } else if k == points.len() {
        points[k - 1][1]
    } else {
        let (a, b) = (points[k - 1], points[k]);
        a[1] + (t - a[0]) / (b[0] - a[0]) * (b[1] - a[1])
    }
}

/// `[[outlet]]`: a plane patch where fluid leaves.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutletCfg {
    /// 2D: the two end points of the outlet segment [m].
    pub segment: Option<Vec<Vec<f64>>>,
    /// 3D: three corners p0, p1, p2 of the outlet rectangle [m].
    pub rectangle: Option<Vec<Vec<f64>>>,
    /// Flow direction through the plane: out of the fluid.
    pub normal: Vec<f64>,
    /// Buffer velocity: absent or `"extrapolated"` (default), or prescribed as a speed along
    /// `normal` or a vector of numbers [m/s].
    pub velocity: Option<VelocityCfg>,
    /// Buffer pressure [Pa] (default 0) or `"extrapolated"`.
    pub pressure: Option<PressureCfg>,
    /// Free-surface level at the outlet [m, height along −gravity]: the buffer takes the
    /// hydrostatic pressure under it (not with `pressure`).
    pub water_level: Option<f64>,
    /// Buffer layers (default ⌈support/dx⌉).
    pub layers: Option<usize>,
}

/// An inlet's buffer particles: positions, velocities and, where the inlet prescribes it, the
/// pressure, to seed as fluid `fluid` (material index).
pub(super) struct InletSeeds {
    pub(super) x: Vec<[f64; 3]>,
    pub(super) v: Vec<[f64; 3]>,
    pub(super) p: Vec<Option<f64>>,
    pub(super) fluid: usize,
}

/// Validated zones and, per inlet, its initial buffer particles.
pub(super) struct Open<D: Dim> {
    pub(super) zones: Vec<Zone<D>>,
    pub(super) inlets: Vec<(String, InletSeeds)>,
}

/// The scene's open boundaries (`fluids`: each `[[fluid]]`'s name and equation of state); `None`
/// for a closed scene.
pub(super) fn build<D: Dim>(scene: &Scene, cx: &Ctx, dx: f64, support: f64, fluids: &[(String, Tait)], tracers: &[crate::tracer::Tracer], gravity: D::Vector) -> Result<Option<Open<D>>, SceneError> {
    if scene.inlet.is_empty() && scene.outlet.is_empty() {
        return Ok(None);
    }
    let first = if scene.inlet.is_empty() { "outlet[0]".to_string() } else { "inlet[0]".to_string() };
    let why = "open boundaries (inlet/outlet) work";
    if scene.simulation.scheme != SchemeKind::Wcsph {
        return Err(cx.err("simulation.scheme", format!("{why} with scheme = \"wcsph\" only so far ({first})")));
    }
    if scene.simulation.damping.is_some() {
        return Err(cx.err("simulation.damping", format!("damping would slow the inlet buffers: {why} without it ({first})")));
    }
    if let Some(k) = tracers.iter().position(|t| t.density_coefficient != 0.0) {
        return Err(cx.err(&format!("tracer[{k}].density_coefficient"), format!("{why} with tracers that do not set the rest density only so far ({first})")));
    }
    if fluids.is_empty() {
        return Err(cx.err("fluid", format!("{why} with a [[fluid]] ({first})")));
    }
    let default_layers = (support / dx - 1e-9).ceil() as usize;
    let periodic = scene.simulation.periodic.clone().unwrap_or_default();
    let mut zones = Vec::new();
    let mut inlets = Vec::new();
    let patch = |key: &str, segment: &Option<Vec<Vec<f64>>>, rectangle: &Option<Vec<Vec<f64>>>, normal: &[f64], layers: Option<usize>, inflow: bool| -> Result<Zone<D>, SceneError> {
        let (pts, name) = match (D::N, segment, rectangle) {
            (2, Some(s), None) => (s, "segment"),
            (3, None, Some(r)) => (r, "rectangle"),
            (2, _, _) => return Err(cx.err(key, "needs `segment = [[x0, y0], [x1, y1]]` (and no rectangle) in 2D")),
            _ => return Err(cx.err(key, "needs `rectangle = [p0, p1, p2]` (three corners, and no segment) in 3D")),
        };
        let pkey = format!("{key}.{name}");
        if pts.len() != D::N {
            return Err(cx.err(&pkey, format!("needs {} points, got {}", D::N, pts.len())));
        }
        let corners: Vec<D::Vector> = pts.iter().enumerate().map(|(i, p)| vector::<D>(cx, &format!("{pkey}[{i}]"), p)).collect::<Result<_, _>>()?;
        let nkey = format!("{key}.normal");
        let n = vector::<D>(cx, &nkey, normal)?;
        let nn = D::norm2(n).sqrt();
        if !(nn > 0.0) {
            return Err(cx.err(&nkey, "must be a non-zero vector"));
        }
        let n = n * (1.0 / nn);
        let mut tangents = Vec::new();
        for c in &corners[1..] {
            let e = *c - corners[0];
            let len = D::norm2(e).sqrt();
            if !(len > 0.0) {
                return Err(cx.err(&pkey, "has coincident corners"));
            }
            let t = e * (1.0 / len);
            if D::dot(t, n).abs() > 1e-6 {
                return Err(cx.err(&nkey, format!("must be perpendicular to the {name} (cosine {:.3e})", D::dot(t, n))));
            }
            if tangents.iter().any(|&(u, _): &(D::Vector, f64)| D::dot(u, t).abs() > 1e-6) {
                return Err(cx.err(&pkey, "edges p1 − p0 and p2 − p0 must be perpendicular"));
            }
            tangents.push((t, len));
        }
        for (a, &p) in periodic.iter().enumerate().take(D::N) {
            if p && D::get(n, a).abs() > 1e-12 {
                return Err(cx.err(&nkey, format!("points along periodic axis {a}: an open boundary needs a non-periodic axis")));
            }
        }
        let layers = layers.unwrap_or(default_layers);
        if layers < default_layers {
            return Err(cx.err(&format!("{key}.layers"), format!("must be at least ⌈support/dx⌉ = {default_layers}, got {layers}: a thinner buffer leaves the fluid's kernel incomplete")));
        }
        // Internally the normal points from the fluid into the buffer.
        let normal = if inflow { n * -1.0 } else { n };
        Ok(Zone { name: key.to_string(), kind: ZoneKind::Inlet { pressure: None, fluid: 0, level: None }, origin: corners[0], normal, tangents, depth: layers as f64 * dx, margin: 0.5 * dx, inflow: Vec::new(), law: None, tracers: Vec::new() })
    };
    // A free-surface level: needs gravity, and sets the pressure (so not with `pressure`).
    let water_level = |key: &str, level: Option<f64>, with_pressure: bool| -> Result<Option<crate::open_boundary::WaterLevel>, SceneError> {
        let lkey = format!("{key}.water_level");
        match level {
            None => Ok(None),
            Some(_) if with_pressure => Err(cx.err(&lkey, "sets the buffer's pressure (hydrostatic under the level): give `pressure` or `water_level`, not both")),
            Some(l) if !l.is_finite() => Err(cx.err(&lkey, format!("must be a finite height [m], got {l}"))),
            Some(l) => {
                let g = D::norm2(gravity).sqrt();
                if g == 0.0 {
                    return Err(cx.err(&lkey, "needs simulation.gravity (the level is a height against it)"));
                }
                let mut up = [0.0; 3];
                up[..D::N].copy_from_slice(&D::to_vec(gravity * (-1.0 / g)));
                Ok(Some(crate::open_boundary::WaterLevel { height: l, up, g }))
            }
        }
    };
    let pressure = |key: &str, p: &Option<PressureCfg>, default: Option<f64>| -> Result<Option<f64>, SceneError> {
        match p {
            None => Ok(default),
            Some(PressureCfg::Number(p)) if p.is_finite() => Ok(Some(*p)),
            Some(PressureCfg::Mode(m)) if m == "extrapolated" => Ok(None),
            Some(other) => Err(cx.err(key, format!("must be a number [Pa] or \"extrapolated\", got {other:?}"))),
        }
    };
    for (i, c) in scene.inlet.iter().enumerate() {
        let key = format!("inlet[{i}]");
        let mut z = patch(&key, &c.segment, &c.rectangle, &c.normal, c.layers, true)?;
        let fluid = c.fluid_index(scene).ok_or_else(|| {
            let names: Vec<&str> = fluids.iter().map(|f| f.0.as_str()).collect();
            cx.err(&format!("{key}.fluid"), format!("unknown fluid `{}` (the [[fluid]] names: {})", c.fluid.as_deref().unwrap_or(""), names.join(", ")))
        })?;
        let eos = fluids[fluid].1;
        let level = water_level(&key, c.water_level, c.pressure.is_some())?;
        if level.is_some() && D::dot(gravity, z.normal).abs() > 1e-9 * D::norm2(gravity).sqrt() {
            return Err(cx.err(&format!("{key}.normal"), "must be horizontal (perpendicular to gravity) for an inlet with a water_level"));
        }
        z.kind = ZoneKind::Inlet { pressure: pressure(&format!("{key}.pressure"), &c.pressure, None)?, fluid, level };
        z.tracers = super::tracers::values(tracers, cx, &key, c.tracers.as_ref())?;
        let vkey = format!("{key}.velocity");
        let inflow = z.normal * -1.0;
        let comps: Vec<(FieldFn, bool)> = match &c.velocity {
            VelocityCfg::Vector(v) if v.len() != D::N => return Err(cx.err(&vkey, format!("needs {} components, got {}", D::N, v.len()))),
            VelocityCfg::Vector(v) => v.iter().enumerate().map(|(k, c)| c.compile_xt().map_err(|e| cx.err(&format!("{vkey}[{k}]"), e))).collect::<Result<_, _>>()?,
            VelocityCfg::Speed(s) => {
                let (f, timed) = s.compile_xt().map_err(|e| cx.err(&vkey, e))?;
                (0..D::N)
                    .map(|a| {
                        let (f, na) = (f.clone(), D::get(inflow, a));
                        (Arc::new(move |p: &[f64], t: f64| f(p, t) * na) as FieldFn, timed)
                    })
                    .collect()
            }
        };
        let fkey = format!("{key}.time_factor");
        let factor = match &c.time_factor {
            None => None,
            Some(pts) if pts.is_empty() => return Err(cx.err(&fkey, "needs at least one [t, factor] point")),
            Some(pts) => {
                if let Some(q) = pts.iter().find(|q| !q[0].is_finite() || !q[1].is_finite() || q[1] < 0.0) {
                    return Err(cx.err(&fkey, format!("points are [t s, factor ≥ 0], finite; got {q:?} (a negative factor would reverse the inlet)")));
                }
                if let Some(w) = pts.windows(2).find(|w| w[1][0] <= w[0][0]) {
                    return Err(cx.err(&fkey, format!("times must increase; {} s follows {} s", w[1][0], w[0][0])));
                }
                Some(pts.clone())
            }
        };
        let timed = comps.iter().any(|c| c.1) || factor.is_some();
        let knots: Vec<f64> = factor.iter().flatten().map(|q| q[0]).filter(|&t| t >= 0.0).collect();
        let velocity = move |p: &[f64], t: f64| -> D::Vector {
            let f = factor.as_deref().map_or(1.0, |pts| table_at(pts, t));
            D::from_slice(&comps.iter().map(|c| (c.0)(p, t) * f).collect::<Vec<f64>>())
        };
        // A constant inflow must flow in everywhere; one that varies in time may start from rest
        // (or pause), so it must not flow out at any of 1000 times up to the end time (and the
        // time factor's points).
        let times: Vec<f64> = if timed { (0..=1000).map(|k| scene.simulation.end_time * k as f64 / 1000.0).chain(knots).collect() } else { vec![0.0] };
        let check = |p: &[f64], vmax: &mut f64| -> Result<(), SceneError> {
            for &t in &times {
                let vv = velocity(p, t);
                let v = D::to_vec(vv);
                let at = if timed { format!(" at t = {t} s") } else { String::new() };
                if v.iter().any(|c| !c.is_finite()) {
                    return Err(cx.err(&vkey, format!("is not finite at {p:?}{at}")));
                }
                let un = D::dot(vv, inflow);
                if un < 0.0 || (un == 0.0 && !timed) {
                    return Err(cx.err(&vkey, format!("must flow in (along {key}.normal) at every buffer particle; at {p:?}{at} it is {v:?}")));
                }
                *vmax = vmax.max(D::norm2(vv).sqrt());
            }
            Ok(())
        };
        let mut seeds = InletSeeds { x: Vec::new(), v: Vec::new(), p: Vec::new(), fluid };
        let mut vmax: f64 = 0.0;
        let counts = z.counts(dx);
        let columns = counts.iter().product::<usize>();
        for (n, x) in z.lattice(dx).into_iter().enumerate() {
            let p = D::to_vec(x);
            // The law is checked over time at the columns of the first layer (the others' values).
            if n < columns || !timed {
                check(&p, &mut vmax)?;
            }
            let v = D::to_vec(velocity(&p, 0.0));
            let mut a = [0.0; 3];
            a[..D::N].copy_from_slice(&p);
            let mut b = [0.0; 3];
            b[..D::N].copy_from_slice(&v);
            seeds.x.push(a);
            seeds.v.push(b);
        }
        if vmax > eos.c0 / 3.0 {
            return Err(cx.err(
                &vkey,
                format!("reaches {vmax} m/s, more than a third of the sound speed c₀ = {} m/s (weak compressibility needs c₀ ≳ 10 |v|): raise fluid.sound_speed or reference_speed", eos.c0),
            ));
        }
        // The first layer's velocities are the columns' (the lattice runs columns fastest).
        z.inflow = seeds.v[..columns].iter().map(|v| D::from_slice(&v[..D::N])).collect();
        if timed {
            let at: Vec<D::Vector> = seeds.x[..columns].iter().map(|x| D::from_slice(&x[..D::N])).collect();
            z.law = Some(InflowLaw { columns: at, velocity: Arc::new(velocity) });
        }
        // A water level: the buffer holds fluid below it only, at the hydrostatic pressure; a
        // prescribed pressure is the buffer's from the start.
        let at = |x: &[f64; 3]| D::from_slice(&x[..D::N]);
        if let Some(l) = level {
            let below: Vec<bool> = seeds.x.iter().map(|x| l.depth::<D>(at(x)) > 0.0).collect();
            if !below.iter().any(|&b| b) {
                return Err(cx.err(&format!("{key}.water_level"), format!("{} m lies below every buffer particle of the inlet: no fluid would enter", l.height)));
            }
            let mut k = below.iter();
            seeds.x.retain(|_| *k.next().unwrap());
            let mut k = below.iter();
            seeds.v.retain(|_| *k.next().unwrap());
        }
        seeds.p = seeds.x.iter().map(|x| z.kind.pressure_at::<D>(&eos, at(x))).collect();
        inlets.push((key, seeds));
        zones.push(z);
    }
    for (i, c) in scene.outlet.iter().enumerate() {
        let key = format!("outlet[{i}]");
        let mut z = patch(&key, &c.segment, &c.rectangle, &c.normal, c.layers, false)?;
        let vkey = format!("{key}.velocity");
        let velocity = match &c.velocity {
            None => None,
            Some(VelocityCfg::Speed(Value::Expr(m))) if m == "extrapolated" => None,
            Some(VelocityCfg::Speed(Value::Number(s))) => Some(D::to_vec(z.normal * *s)),
            Some(VelocityCfg::Vector(v)) if v.len() == D::N && v.iter().all(|c| matches!(c, Value::Number(_))) => {
                Some(v.iter().map(|c| if let Value::Number(x) = c { *x } else { 0.0 }).collect())
            }
            Some(_) => return Err(cx.err(&vkey, format!("takes a number (speed along {key}.normal), {} numbers, or \"extrapolated\"", D::N))),
        };
        let velocity = match velocity {
            Some(v) => {
                if !(D::dot(D::from_slice(&v), z.normal) > 0.0) || v.iter().any(|c| !c.is_finite()) {
                    return Err(cx.err(&vkey, format!("must flow out (along {key}.normal), got {v:?}: an outlet does not suck fluid back")));
                }
                let mut a = [0.0; 3];
                a[..D::N].copy_from_slice(&v);
                Some(a)
            }
            None => None,
        };
        let level = water_level(&key, c.water_level, c.pressure.is_some())?;
        z.kind = ZoneKind::Outlet { pressure: pressure(&format!("{key}.pressure"), &c.pressure, Some(0.0))?, level, velocity };
        zones.push(z);
    }
    // Buffers must not overlap: a particle belongs to one (patches may touch: side by side they
    // share only their margins).
    let over = |z: &Zone<D>, x: D::Vector| z.s(x) >= 0.0 && z.over_patch_within(x, 0.0);
    for (a, za) in zones.iter().enumerate() {
        for zb in &zones[a + 1..] {
            if za.lattice(dx).iter().any(|&x| over(zb, x)) || zb.lattice(dx).iter().any(|&x| over(za, x) && za.s(x) < za.depth) {
                return Err(cx.err(&zb.name, format!("its buffer overlaps the buffer of {}", za.name)));
            }
        }
    }
    Ok(Some(Open { zones, inlets }))
}

/// Refuse an inlet whose buffer particles sit among the particles of a layered wall (`walls`: per
/// boundary its key, particle positions and set kind).
pub(super) fn check_walls<D: Dim>(cx: &Ctx, open: &Open<D>, dx: f64, walls: &[(String, Vec<Vec<f64>>, SetKind)]) -> Result<(), SceneError> {
    for (key, inlet) in &open.inlets {
        for (name, pts, kind) in walls {
            if matches!(kind, SetKind::BoundaryForce { .. }) {
                continue;
            }
            let near = super::geometry::near_points(pts, 0.5 * dx * (1.0 - 1e-9), D::N);
            if let Some(x) = inlet.x.iter().find(|x| near(&x[..D::N])) {
                return Err(cx.err(key, format!("its buffer overlaps the wall particles of {name} (at {:?}): end the inlet at the wall surface", &x[..D::N])));
            }
        }
    }
    Ok(())
}

/// Give every particle of the fluid sets `ranges` that lies in an inlet's buffer that inlet's
/// tracer values (the buffer's particles took fill 0's when the tracers were installed).
pub(super) fn give_inlet_tracers<D: Dim>(open: &Open<D>, ps: &mut Particles<D>, ranges: &[std::ops::Range<usize>]) {
    for i in ranges.iter().flat_map(|r| r.clone()) {
        if let Some(z) = open.zones.iter().find(|z| z.is_inlet() && z.place(ps.x[i]) == Place::Buffer) {
            z.give_tracers(&mut ps.tracers, i);
        }
    }
}

/// Give `world` its open boundaries, acting on every fluid set.
pub(super) fn install<D: Dim>(cx: &Ctx, world: &mut World<D>, open: Open<D>, dx: f64) -> Result<(), SceneError> {
    let fluids: Vec<OpenFluid> = world
        .fluid_sets()
        .map(|k| {
            let SetKind::Fluid { fluid } = world.sets[k].kind else { unreachable!("fluid_sets gives fluid sets") };
            let m = &world.physics.materials[fluid];
            OpenFluid { set: k, fluid, name: m.name.clone(), eos: m.eos }
        })
        .collect();
    if fluids.is_empty() {
        return Err(cx.err("fill", "open boundaries need fluid"));
    }
    let ranges: Vec<_> = fluids.iter().map(|f| world.sets[f.set].range.clone()).collect();
    world.open = Some(OpenBoundaries::new(open.zones, fluids, dx, &world.particles, &ranges));
    Ok(())
}

/// Check that every buffer lies inside the domain `[lo, hi]`.
pub(super) fn check_domain<D: Dim>(cx: &Ctx, open: &Open<D>, dx: f64, lo: D::Vector, hi: D::Vector) -> Result<(), SceneError> {
    for z in &open.zones {
        for x in z.lattice(dx) {
            for far in [x - z.normal * (0.5 * dx), x + z.normal * (0.5 * dx)] {
                if (0..D::N).any(|a| D::get(far, a) < D::get(lo, a) - 1e-12 || D::get(far, a) > D::get(hi, a) + 1e-12) {
                    return Err(cx.err(&z.name, format!("its buffer ({} m deep) reaches outside simulation.domain at {:?}", z.depth, D::to_vec(far))));
                }
            }
        }
    }
    Ok(())
}
