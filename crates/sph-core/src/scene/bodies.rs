//! `[[body]]` entries → [`Shape`]s (checked first, so fluid can be cleared from them) and
//! [`Body`]s with their boundary force particles.

use super::assemble::{force_setup, ForceEnv};
use super::validate::{positive, vector, Ctx};
use super::{BodyCfg, Coupling, MotionCfg, Scene};
use crate::body::{Body, Dynamics, Motion, Shape};
use crate::dim::Dim;
use crate::error::SceneError;
use crate::particles::{ParticleSet, Particles, SetKind};
use crate::physics::BoundaryGroup;
use glam::DVec3;

fn to3(v: &[f64]) -> [f64; 3] {
    [v[0], v.get(1).copied().unwrap_or(0.0), v.get(2).copied().unwrap_or(0.0)]
}

/// A validated D-component vector at `key`, as 3 components (z = 0 in 2D).
fn vec3<D: Dim>(cx: &Ctx, key: &str, v: &[f64]) -> Result<DVec3, SceneError> {
    Ok(crate::body::to3::<D>(vector::<D>(cx, key, v)?))
}

/// The shape of every body, validated.
pub(super) fn shapes<D: Dim>(scene: &Scene, cx: &Ctx, dx: f64) -> Result<Vec<Shape>, SceneError> {
    scene.body.iter().enumerate().map(|(i, b)| shape::<D>(cx, &format!("body[{i}]"), b, dx)).collect()
}

fn shape<D: Dim>(cx: &Ctx, key: &str, b: &BodyCfg, dx: f64) -> Result<Shape, SceneError> {
    let count = [b.circle.is_some(), b.sphere.is_some(), b.ellipse.is_some(), b.box_.is_some(), b.polygon.is_some(), b.mesh.is_some()]
        .iter()
        .filter(|&&x| x)
        .count();
    if count != 1 {
        return Err(cx.err(key, format!("needs exactly one shape of circle, ellipse, box, polygon (2D) or sphere, box, mesh (3D) (found {count})")));
    }
    let need = |name: &str, dim: usize| -> Result<(), SceneError> {
        if D::N != dim {
            return Err(cx.err(&format!("{key}.{name}"), format!("a {name} body needs dimension {dim}")));
        }
        Ok(())
    };
    if let Some(c) = b.circle.as_ref().or(b.sphere.as_ref()) {
        let name = if b.circle.is_some() { "circle" } else { "sphere" };
        need(name, if name == "circle" { 2 } else { 3 })?;
        vector::<D>(cx, &format!("{key}.{name}.center"), &c.center)?;
        positive(cx, &format!("{key}.{name}.radius"), c.radius)?;
        let center = to3(&c.center);
        return Ok(if name == "circle" { Shape::Circle { center, radius: c.radius } } else { Shape::Sphere { center, radius: c.radius } });
    }
    if let Some(e) = &b.ellipse {
        need("ellipse", 2)?;
        vector::<D>(cx, &format!("{key}.ellipse.center"), &e.center)?;
        if e.semi_axes.len() != 2 || e.semi_axes.iter().any(|a| !(a.is_finite() && *a > 0.0)) {
            return Err(cx.err(&format!("{key}.ellipse.semi_axes"), "needs 2 positive numbers"));
        }
        return Ok(Shape::Ellipse { center: to3(&e.center), semi_axes: [e.semi_axes[0], e.semi_axes[1]] });
    }
    if let Some(bx) = &b.box_ {
        let lo = vector::<D>(cx, &format!("{key}.box.min"), &bx.min)?;
        let hi = vector::<D>(cx, &format!("{key}.box.max"), &bx.max)?;
        if (0..D::N).any(|a| D::get(hi, a) <= D::get(lo, a)) {
            return Err(cx.err(&format!("{key}.box"), "max must exceed min on every axis"));
        }
        return Ok(Shape::Box { min: to3(&bx.min), max: to3(&bx.max), dim: D::N });
    }
    if let Some(m) = &b.mesh {
        need("mesh", 3)?;
        let mut solid = super::geometry::solid_mesh(cx, &format!("{key}.mesh"), m)?;
        // Distance queries reach the solid-particle depth (about the kernel support).
        let (lo, hi) = solid.bounds();
        solid.set_reach(((0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max) / 8.0).min(4.0 * dx));
        return Ok(Shape::Mesh(Box::new(solid)));
    }
    let poly = b.polygon.as_ref().expect("one shape");
    need("polygon", 2)?;
    if poly.len() < 3 || poly.iter().any(|v| v.len() != 2 || v.iter().any(|c| !c.is_finite())) {
        return Err(cx.err(&format!("{key}.polygon"), "needs at least 3 vertices of 2 finite components"));
    }
    let s = Shape::Polygon { vertices: poly.iter().map(|v| [v[0], v[1]]).collect() };
    if s.mass_properties().measure <= 0.0 {
        return Err(cx.err(&format!("{key}.polygon"), "has zero area"));
    }
    Ok(s)
}

fn motion<D: Dim>(cx: &Ctx, key: &str, m: &MotionCfg) -> Result<Motion, SceneError> {
    let optional = |k: &str, v: &Option<Vec<f64>>| -> Result<[f64; 3], SceneError> {
        match v {
            Some(v) => Ok(vec3::<D>(cx, &format!("{key}.{k}"), v)?.to_array()),
            None => Ok([0.0; 3]),
        }
    };
    Ok(match m {
        MotionCfg::Sinusoid { amplitude, angle_amplitude, period, phase } => {
            positive(cx, &format!("{key}.period"), *period)?;
            if !angle_amplitude.is_finite() || !phase.is_finite() {
                return Err(cx.err(key, "angle_amplitude and phase must be finite"));
            }
            Motion::Sinusoid { amplitude: optional("amplitude", amplitude)?, angle_amplitude: *angle_amplitude, period: *period, phase: *phase }
        }
        MotionCfg::Ramp { velocity, angular_velocity, start, end } => {
            if !(start.is_finite() && end.is_finite() && end > start) {
                return Err(cx.err(&format!("{key}.end"), format!("must be later than start ({start}), got {end}")));
            }
            Motion::Ramp { velocity: optional("velocity", velocity)?, angular_velocity: *angular_velocity, start: *start, end: *end }
        }
        MotionCfg::Table { time, displacement, angle } => {
            let n = time.len();
            if n < 2 || time.windows(2).any(|w| !(w[1] > w[0])) || time.iter().any(|t| !t.is_finite()) {
                return Err(cx.err(&format!("{key}.time"), "needs at least 2 finite, strictly increasing times"));
            }
            let disp = match displacement {
                Some(d) if d.len() != n => return Err(cx.err(&format!("{key}.displacement"), format!("needs {n} rows (one per time), got {}", d.len()))),
                Some(d) => d
                    .iter()
                    .enumerate()
                    .map(|(r, v)| Ok(vec3::<D>(cx, &format!("{key}.displacement[{r}]"), v)?.to_array()))
                    .collect::<Result<Vec<_>, SceneError>>()?,
                None => vec![[0.0; 3]; n],
            };
            let ang = match angle {
                Some(a) if a.len() != n || a.iter().any(|x| !x.is_finite()) => {
                    return Err(cx.err(&format!("{key}.angle"), format!("needs {n} finite values (one per time)")))
                }
                Some(a) => a.clone(),
                None => vec![0.0; n],
            };
            Motion::Table { time: time.clone(), displacement: disp, angle: ang }
        }
    })
}

/// The scene's name for body `i`, default `body<i>`.
fn body_name(i: usize, b: &BodyCfg) -> String {
    b.name.clone().unwrap_or_else(|| format!("body{i}"))
}

/// Depth whose hydrostatic load sets a body's default particle inset: that of its lowest point when
/// it pierces the free surface (the bottom carries the buoyancy of a floating body), else that of
/// its centroid (the mean load around a submerged body). At least dx.
fn load_depth(shape: &Shape, env: &ForceEnv) -> f64 {
    let height = |p: [f64; 3]| p.iter().zip(&env.up).map(|(a, b)| a * b).sum::<f64>();
    let (lo, hi) = shape.bounds();
    let corners = (0..8).map(|c| [0, 1, 2].map(|a| if c >> a & 1 == 0 { lo[a] } else { hi[a] }));
    let (low, top) = corners.fold((f64::MAX, f64::MIN), |(l, t), p| (l.min(height(p)), t.max(height(p))));
    let reference = if top > env.surface { low } else { height(shape.mass_properties().centroid) };
    (env.surface - reference).max(env.dx)
}

/// The fluid's lattice points (`origin + (k + ½) dx`) over the shape's bounding box that `keep` accepts.
fn lattice_points(shape: &Shape, origin: &[f64], dx: f64, dim: usize, keep: impl Fn(&[f64; 3]) -> bool) -> Vec<[f64; 3]> {
    let (lo, hi) = shape.bounds();
    let range = |a: usize| {
        let k0 = ((lo[a] - origin[a]) / dx - 0.5).floor() as i64;
        let k1 = ((hi[a] - origin[a]) / dx - 0.5).ceil() as i64;
        k0..=k1
    };
    let mut points = Vec::new();
    let zs: Vec<i64> = if dim == 3 { range(2).collect() } else { vec![0] };
    for i in range(0) {
        for j in range(1) {
            for &k in &zs {
                let mut p = [0.0; 3];
                for (a, n) in [i, j, k].iter().enumerate().take(dim) {
                    p[a] = origin[a] + (*n as f64 + 0.5) * dx;
                }
                if keep(&p) {
                    points.push(p);
                }
            }
        }
    }
    points
}

/// Solid particles of a pressure-coupled body on the fluid's lattice: the lattice points inside the
/// shape and less than the kernel support (plus dx/2) below its surface, each of volume dx^d.
/// Continuing the fluid's own lattice matters: at rest the fluid then meets a solid of its own
/// arrangement, and a held cylinder at R/dx = 6 feels ρgA within 2.7% (h = 1.3 dx; 0.5% at
/// h = 2 dx), against 8% for body-fitted rings of particles (validation/bodies.md).
fn solid_lattice(shape: &Shape, origin: &[f64], env: &ForceEnv, dim: usize) -> (Vec<[f64; 3]>, Vec<f64>) {
    let depth = env.support + 0.5 * env.dx;
    let points = lattice_points(shape, origin, env.dx, dim, |p| shape.contains(p, 0.0) && !shape.contains(p, -depth));
    let n = points.len();
    (points, vec![env.dx.powi(dim as i32); n])
}

/// Volume of a pressure-coupled body as the fluid sees it: dx^d per lattice point inside the shape,
/// i.e. the fluid the body displaces (the lattice points cleared of fluid). A body of given density
/// gets this volume's mass, so that a body of the fluid's density is neutral in the discrete model
/// too; for a lattice-aligned box it is the exact volume, for a circle of R/dx = 6 it is 1% less.
fn lattice_volume(shape: &Shape, origin: &[f64], dx: f64, dim: usize) -> f64 {
    lattice_points(shape, origin, dx, dim, |p| shape.contains(p, 0.0)).len() as f64 * dx.powi(dim as i32)
}

/// Push every body's particles into `ps` as one set per body (solid particles or boundary force
/// particles by its coupling, one boundary group per body) and return the bodies.
#[allow(clippy::too_many_arguments)]
pub(super) fn build<D: Dim>(scene: &Scene, cx: &Ctx, shapes: &[Shape], origins: &[Vec<f64>], env: &ForceEnv, rho0: f64, ps: &mut Particles<D>, sets: &mut Vec<ParticleSet>, groups: &mut Vec<BoundaryGroup>) -> Result<Vec<Body>, SceneError> {
    let vol = env.dx.powi(D::N as i32);
    let mut bodies = Vec::new();
    for (i, (b, shape)) in scene.body.iter().zip(shapes).enumerate() {
        let key = format!("body[{i}]");
        let name = body_name(i, b);
        if scene.body[..i].iter().enumerate().any(|(j, o)| body_name(j, o) == name) {
            return Err(cx.err(&format!("{key}.name"), format!("body `{name}` is defined twice")));
        }
        let fp = force_setup::<D>(cx, &key, b.stiffness, b.beta, b.offset, Some(load_depth(shape, env)), env)?;
        if b.coupling == Coupling::Pressure && b.offset.is_some() {
            return Err(cx.err(&format!("{key}.offset"), "applies to coupling = \"boundary_force\" only"));
        }
        if b.coupling == Coupling::BoundaryForce && fp.offset >= shape.half_thickness() {
            return Err(cx.err(
                &format!("{key}.offset"),
                format!("the particle inset ({:.3e} m) must be smaller than the body's half-thickness ({:.3e} m): make the body larger than a few dx or set offset", fp.offset, shape.half_thickness()),
            ));
        }
        let mp = shape.mass_properties();
        let center = DVec3::from_array(mp.centroid);
        let dynamics = match (&b.motion, b.density, b.mass) {
            (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
                return Err(cx.err(&format!("{key}.motion"), "a prescribed body (motion) takes no density or mass"))
            }
            (Some(m), None, None) => {
                for (k, set) in [("velocity", b.velocity.is_some()), ("angular_velocity", b.angular_velocity.is_some()), ("fixed_until", b.fixed_until.is_some()), ("inertia", b.inertia.is_some())] {
                    if set {
                        return Err(cx.err(&format!("{key}.{k}"), "applies to free bodies only (this body has a motion)"));
                    }
                }
                let pivot = match &b.pivot {
                    Some(p) => vec3::<D>(cx, &format!("{key}.pivot"), p)?,
                    None => center,
                };
                let axis = match (&b.axis, D::N) {
                    (Some(_), 2) => return Err(cx.err(&format!("{key}.axis"), "2D bodies rotate about z: remove axis")),
                    (Some(a), _) => {
                        let a = vec3::<D>(cx, &format!("{key}.axis"), a)?;
                        if a.length() == 0.0 {
                            return Err(cx.err(&format!("{key}.axis"), "must not be zero"));
                        }
                        a.normalize()
                    }
                    (None, _) => DVec3::Z,
                };
                Dynamics::Prescribed { motion: motion::<D>(cx, &format!("{key}.motion"), m)?, pivot, axis }
            }
            (None, Some(_), Some(_)) => return Err(cx.err(&format!("{key}.mass"), "give density or mass, not both")),
            (None, None, None) => return Err(cx.err(&key, "give density or mass (a free body) or motion (a prescribed body)")),
            (None, density, mass) => {
                let mass = match (density, mass) {
                    (Some(rho), _) => {
                        positive(cx, &format!("{key}.density"), rho)?;
                        rho * match b.coupling {
                            Coupling::Pressure => lattice_volume(shape, &origins[i], env.dx, D::N),
                            Coupling::BoundaryForce => mp.measure,
                        }
                    }
                    (_, Some(m)) => {
                        positive(cx, &format!("{key}.mass"), m)?;
                        m
                    }
                    _ => unreachable!(),
                };
                let inertia = match b.inertia.as_ref().map(|n| n.values()).as_deref() {
                    None => mp.inertia.map(|c| c * mass / mp.measure),
                    Some(v) if D::N == 2 && v.len() == 1 && v[0] > 0.0 && v[0].is_finite() => [v[0]; 3],
                    Some(v) if D::N == 3 && v.len() == 3 && v.iter().all(|c| *c > 0.0 && c.is_finite()) => [v[0], v[1], v[2]],
                    Some(_) => return Err(cx.err(&format!("{key}.inertia"), format!("needs {} positive number(s)", if D::N == 2 { 1 } else { 3 }))),
                };
                let fixed_until = b.fixed_until.unwrap_or(0.0);
                if !(fixed_until >= 0.0 && fixed_until.is_finite()) {
                    return Err(cx.err(&format!("{key}.fixed_until"), "must be ≥ 0"));
                }
                Dynamics::Free { mass, inertia, fixed_until }
            }
        };
        let (points, volumes, solid, offset) = match b.coupling {
            Coupling::BoundaryForce => {
                let pts = shape.surface_points(env.dx / b.beta, fp.offset);
                let n = pts.len();
                (pts, vec![vol; n], false, fp.offset)
            }
            Coupling::Pressure => {
                let (pts, vols) = solid_lattice(shape, &origins[i], env, D::N);
                (pts, vols, true, 0.0)
            }
        };
        if points.is_empty() {
            return Err(cx.err(&key, format!("is thinner than dx = {}: it holds no solid particle", env.dx)));
        }
        let group = groups.len() as u16;
        let free_body = matches!(dynamics, Dynamics::Free { .. });
        groups.push(BoundaryGroup { name: key.clone(), k: fp.k, beta: b.beta, strength: fp.strength, offset, free_body });
        let first = ps.len() as u64;
        for (p, v) in points.iter().zip(&volumes) {
            ps.push(ps.len() as u64, D::from_slice(p), D::Vector::default(), rho0, rho0 * v);
        }
        let members: Vec<u64> = (first..ps.len() as u64).collect();
        sets.push(ParticleSet { name: format!("body {name}"), kind: SetKind::Body { body: bodies.len(), group: group as usize, solid }, range: first as usize..ps.len(), measured: false });
        let mut body = Body::new(name, dynamics, group, members, &points, center, D::N == 2);
        if let (Shape::Mesh(m), true) = (shape, free_body) {
            // The principal moments are about the mesh's principal axes: they are the body frame.
            body.set_frame(m.mass().axes);
        }
        let v = match &b.velocity {
            Some(v) => vec3::<D>(cx, &format!("{key}.velocity"), v)?,
            None => DVec3::ZERO,
        };
        let w = match b.angular_velocity.as_ref().map(|n| n.values()).as_deref() {
            Some(w) if D::N == 2 && w.len() == 1 => DVec3::new(0.0, 0.0, w[0]),
            Some(w) if D::N == 3 && w.len() == 3 => DVec3::new(w[0], w[1], w[2]),
            Some(_) => return Err(cx.err(&format!("{key}.angular_velocity"), format!("needs {} component(s)", if D::N == 2 { 1 } else { 3 }))),
            None => DVec3::ZERO,
        };
        if !(v.is_finite() && w.is_finite()) {
            return Err(cx.err(&format!("{key}.velocity"), "must be finite"));
        }
        body.set_velocity(v, w);
        bodies.push(body);
    }
    Ok(bodies)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_volume_counts_the_fluid_the_body_displaces() {
        // A box on lattice lines: exactly its area.
        let b = Shape::Box { min: [0.06, 0.16, 0.0], max: [0.14, 0.24, 0.0], dim: 2 };
        assert!((lattice_volume(&b, &[0.0, 0.0], 0.02, 2) - 0.08 * 0.08).abs() < 1e-15);
        // R = 6 dx centred on a lattice vertex: 112 points (counted by hand over the quadrant:
        // 28 per quarter), 0.990 of πR².
        let c = Shape::Circle { center: [0.96, 0.72, 0.0], radius: 0.12 };
        assert!((lattice_volume(&c, &[0.0, 0.0], 0.02, 2) - 112.0 * 0.02 * 0.02).abs() < 1e-15);
    }
}
