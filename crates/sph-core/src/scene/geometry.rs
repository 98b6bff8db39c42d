//! Geometry of fills and boundaries: the region a fill covers, and the points of a boundary's
//! particles (force particles along its shape, or wall-particle layers).

use super::validate::{positive, vector, Ctx};
use super::{BoundaryCfg, FillCfg, MeshCfg};
use crate::boundary::geometry;
use crate::dim::Dim;
use crate::error::SceneError;
use crate::solid_mesh::{SolidMesh, Triangle};

pub(super) struct Region {
    pub(super) lo: Vec<f64>,
    pub(super) hi: Vec<f64>,
    pub(super) inside: Box<dyn Fn(&[f64]) -> bool>,
}

pub(super) fn region<D: Dim>(cx: &Ctx, key: &str, f: &FillCfg) -> Result<Region, SceneError> {
    let count = [f.box_.is_some(), f.circle.is_some(), f.sphere.is_some(), f.polygon.is_some(), f.mesh.is_some()]
        .iter()
        .filter(|&&b| b)
        .count();
    if count != 1 {
        return Err(cx.err(key, format!("needs exactly one shape of box, circle, sphere, polygon, mesh (found {count})")));
    }
    if let Some(m) = &f.mesh {
        if D::N != 3 {
            return Err(cx.err(&format!("{key}.mesh"), "a mesh fill needs dimension 3"));
        }
        let solid = solid_mesh(cx, &format!("{key}.mesh"), m)?;
        let (lo, hi) = solid.bounds();
        return Ok(Region { lo: lo.to_vec(), hi: hi.to_vec(), inside: Box::new(move |p| solid.inside([p[0], p[1], p[2]])) });
    }
    if let Some(b) = &f.box_ {
        vector::<D>(cx, &format!("{key}.box.min"), &b.min)?;
        vector::<D>(cx, &format!("{key}.box.max"), &b.max)?;
        if b.min.iter().zip(&b.max).any(|(a, c)| c <= a) {
            return Err(cx.err(&format!("{key}.box"), "max must exceed min on every axis"));
        }
        let (lo, hi) = (b.min.clone(), b.max.clone());
        let (l2, h2) = (lo.clone(), hi.clone());
        return Ok(Region { lo, hi, inside: Box::new(move |p| p.iter().enumerate().all(|(i, &c)| c >= l2[i] && c <= h2[i])) });
    }
    if let Some(c) = f.circle.as_ref().or(f.sphere.as_ref()) {
        let name = if f.circle.is_some() { "circle" } else { "sphere" };
        if (name == "circle") != (D::N == 2) {
            return Err(cx.err(&format!("{key}.{name}"), format!("a {name} needs dimension {}", if name == "circle" { 2 } else { 3 })));
        }
        vector::<D>(cx, &format!("{key}.{name}.center"), &c.center)?;
        positive(cx, &format!("{key}.{name}.radius"), c.radius)?;
        let (center, r) = (c.center.clone(), c.radius);
        let lo = center.iter().map(|x| x - r).collect();
        let hi = center.iter().map(|x| x + r).collect();
        return Ok(Region {
            lo,
            hi,
            inside: Box::new(move |p| p.iter().zip(&center).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() <= r * r),
        });
    }
    let poly = f.polygon.clone().unwrap_or_default();
    let pkey = format!("{key}.polygon");
    if D::N != 2 {
        return Err(cx.err(&pkey, "a polygon fill needs dimension 2"));
    }
    if poly.len() < 3 || poly.iter().any(|v| v.len() != 2) {
        return Err(cx.err(&pkey, "needs at least 3 vertices of 2 components"));
    }
    let lo = vec![poly.iter().map(|v| v[0]).fold(f64::MAX, f64::min), poly.iter().map(|v| v[1]).fold(f64::MAX, f64::min)];
    let hi = vec![poly.iter().map(|v| v[0]).fold(f64::MIN, f64::max), poly.iter().map(|v| v[1]).fold(f64::MIN, f64::max)];
    Ok(Region { lo, hi, inside: Box::new(move |p| geometry::inside_polygon(p, &poly)) })
}

/// The triangles of a `mesh` table: read from its file (relative to the scene file), scaled,
/// rotated and offset.
pub(super) fn mesh_triangles(cx: &Ctx, key: &str, m: &MeshCfg) -> Result<Vec<Triangle>, SceneError> {
    let base = std::path::Path::new(cx.file).parent().unwrap_or(std::path::Path::new("."));
    let tris = crate::io::mesh::read(&base.join(&m.file)).map_err(|e| cx.err(&format!("{key}.file"), e))?;
    let scale = m.scale.unwrap_or(1.0);
    if !(scale > 0.0 && scale.is_finite()) {
        return Err(cx.err(&format!("{key}.scale"), format!("must be a positive number, got {scale}")));
    }
    let three = |k: &str, v: &Option<Vec<f64>>| -> Result<[f64; 3], SceneError> {
        match v {
            None => Ok([0.0; 3]),
            Some(v) if v.len() == 3 && v.iter().all(|c| c.is_finite()) => Ok([v[0], v[1], v[2]]),
            Some(v) => Err(cx.err(&format!("{key}.{k}"), format!("needs 3 finite numbers, got {}", v.len()))),
        }
    };
    Ok(crate::solid_mesh::transform(&tris, scale, three("rotation", &m.rotation)?, three("offset", &m.offset)?))
}

/// A `mesh` table as a closed solid (fills, bodies, wall-particle layers); an open mesh is refused
/// naming the edge.
pub(super) fn solid_mesh(cx: &Ctx, key: &str, m: &MeshCfg) -> Result<SolidMesh, SceneError> {
    let tris = mesh_triangles(cx, key, m)?;
    SolidMesh::new(&tris).map_err(|e| cx.err(&format!("{key}.file"), format!("{}: {e}", m.file)))
}

/// Whether the fluid lies inside a closed mesh (a tank) rather than outside it (an obstacle): a
/// vote of the fill points within `depth` of its surface (of all fill points in its bounds when
/// none is that close; outside when there are none).
pub(super) fn fluid_inside(solid: &SolidMesh, fluid: &[[f64; 3]], depth: f64) -> bool {
    let (lo, hi) = solid.bounds();
    let near: Vec<&[f64; 3]> = fluid.iter().filter(|p| (0..3).all(|a| p[a] >= lo[a] - depth && p[a] <= hi[a] + depth)).collect();
    let vote = |pts: &mut dyn Iterator<Item = &&[f64; 3]>| pts.map(|p| if solid.inside(**p) { 1i64 } else { -1 }).sum::<i64>();
    let close = vote(&mut near.iter().filter(|p| solid.distance_within(***p, depth).is_some()));
    if close != 0 {
        close > 0
    } else {
        vote(&mut near.iter()) > 0
    }
}

/// Wall-particle layers along a closed mesh: the fluid's lattice points (`origin + (k + ½) dx`)
/// on the wall side of the surface (outside a tank, inside an obstacle) no deeper than `depth`.
fn mesh_layers(solid: &SolidMesh, fluid: &[[f64; 3]], origin: &[f64], dx: f64, depth: f64) -> Vec<Vec<f64>> {
    let wall_outside = fluid_inside(solid, fluid, depth);
    let (lo, hi) = solid.bounds();
    let range = |a: usize| ((lo[a] - depth - origin[a]) / dx - 0.5).floor() as i64..=((hi[a] + depth - origin[a]) / dx - 0.5).ceil() as i64;
    let mut out = Vec::new();
    for k in range(2) {
        for j in range(1) {
            for i in range(0) {
                let p = [0, 1, 2].map(|a| origin[a] + ([i, j, k][a] as f64 + 0.5) * dx);
                if solid.distance_within(p, depth).is_some() && solid.inside(p) != wall_outside {
                    out.push(p.to_vec());
                }
            }
        }
    }
    out
}

/// The scene's closed-mesh boundaries that the fluid lies outside of (obstacles), by name: fill
/// particles inside them are left out. Open meshes (force particles only) are not obstacles.
pub(super) fn mesh_obstacles<D: Dim>(scene: &super::Scene, cx: &Ctx, fluid: &[[f64; 3]], depth: f64) -> Result<Vec<(String, SolidMesh)>, SceneError> {
    let mut out = Vec::new();
    for (i, b) in scene.boundary.iter().enumerate() {
        if let (3, Some(m)) = (D::N, &b.mesh) {
            let key = format!("boundary[{i}].mesh");
            if let Ok(mut solid) = SolidMesh::new(&mesh_triangles(cx, &key, m)?) {
                solid.set_reach(depth);
                if !fluid_inside(&solid, fluid, depth) {
                    out.push((format!("boundary[{i}]"), solid));
                }
            }
        }
    }
    Ok(out)
}

const SIDES: [[&str; 2]; 3] = [["left", "right"], ["bottom", "top"], ["back", "front"]];

fn side_index(name: &str) -> Option<(usize, usize)> {
    let alt = [["x-", "x+"], ["y-", "y+"], ["z-", "z+"]];
    for axis in 0..3 {
        for end in 0..2 {
            if SIDES[axis][end] == name || alt[axis][end] == name {
                return Some((axis, end));
            }
        }
    }
    None
}

/// Points of a boundary's geometry: force particles at spacing dx/β, or wall-particle layers.
#[allow(clippy::too_many_arguments)]
pub(super) fn boundary_points<D: Dim>(cx: &Ctx, key: &str, b: &BoundaryCfg, dx: f64, support: f64, offset: f64, fluid: &[[f64; 3]], origin: &[f64]) -> Result<Vec<Vec<f64>>, SceneError> {
    let count = [b.box_.is_some(), b.polyline.is_some(), b.circle.is_some(), b.mesh.is_some()].iter().filter(|&&x| x).count();
    if count != 1 {
        return Err(cx.err(key, format!("needs exactly one shape of box, polyline, circle, mesh (found {count})")));
    }
    let mut open = [[false; 2]; 3];
    for (i, s) in b.open.iter().enumerate() {
        match side_index(s) {
            Some((axis, end)) if axis < D::N => open[axis][end] = true,
            _ => return Err(cx.err(&format!("{key}.open[{i}]"), format!("unknown side `{s}` (use left, right, bottom, top{})", if D::N == 3 { ", back, front" } else { "" }))),
        }
    }
    if let Some(poly) = &b.polyline {
        if D::N == 2 && poly.len() >= 2 && poly.iter().all(|v| v.len() == 2) {
            if let Some((i, j)) = crate::boundary::layers::self_crossing(poly, b.closed) {
                return Err(cx.err(&format!("{key}.polyline"), format!("crosses itself: segment {i} (vertices {i}-{}) crosses segment {j}", i + 1)));
            }
        }
    }
    if b.model().is_layered() {
        // Default: the kernel's reach (a wall thinner than the support lets fluid leak at h = 2 dx).
        let layers = b.layers.unwrap_or(((support / dx) - 1e-9).ceil().max(1.0) as usize);
        if layers == 0 {
            return Err(cx.err(&format!("{key}.layers"), "needs at least 1 layer"));
        }
        let depth = layers as f64 * dx;
        if let Some(poly) = &b.polyline {
            if D::N != 2 {
                return Err(cx.err(&format!("{key}.polyline"), "a polyline boundary needs dimension 2 (use box or mesh in 3D)"));
            }
            if poly.len() < 2 || poly.iter().any(|v| v.len() != 2 || v.iter().any(|c| !c.is_finite())) {
                return Err(cx.err(&format!("{key}.polyline"), "needs at least 2 vertices of 2 finite components"));
            }
            return Ok(crate::boundary::layers::polyline(poly, b.closed, fluid, origin, dx, depth));
        }
        if let Some(c) = &b.circle {
            if D::N != 2 {
                return Err(cx.err(&format!("{key}.circle"), "a circle boundary needs dimension 2"));
            }
            vector::<D>(cx, &format!("{key}.circle.center"), &c.center)?;
            positive(cx, &format!("{key}.circle.radius"), c.radius)?;
            return Ok(crate::boundary::layers::circle(&c.center, c.radius, fluid, origin, dx, depth));
        }
        if let Some(m) = &b.mesh {
            if D::N != 3 {
                return Err(cx.err(&format!("{key}.mesh"), "a mesh boundary needs dimension 3"));
            }
            let solid = solid_mesh(cx, &format!("{key}.mesh"), m).map_err(|e| SceneError {
                message: format!("{} (wall-particle layers need a closed mesh; model = \"force_particles\" takes an open one)", e.message),
                ..e
            })?;
            let mut solid = solid;
            solid.set_reach(depth);
            return Ok(mesh_layers(&solid, fluid, origin, dx, depth));
        }
        let Some(bx) = &b.box_ else { unreachable!("one shape") };
        vector::<D>(cx, &format!("{key}.box.min"), &bx.min)?;
        vector::<D>(cx, &format!("{key}.box.max"), &bx.max)?;
        let mut pts = Vec::new();
        for axis in 0..D::N {
            for end in 0..2 {
                if open[axis][end] {
                    continue;
                }
                let mut lo = bx.min.clone();
                let mut hi = bx.max.clone();
                for j in 0..axis {
                    if !open[j][0] {
                        lo[j] -= depth;
                    }
                    if !open[j][1] {
                        hi[j] += depth;
                    }
                }
                if end == 0 {
                    hi[axis] = bx.min[axis];
                    lo[axis] = bx.min[axis] - depth;
                } else {
                    lo[axis] = bx.max[axis];
                    hi[axis] = bx.max[axis] + depth;
                }
                pts.extend(geometry::lattice(&lo, &hi, dx).into_iter().map(|p| p[..D::N].to_vec()));
            }
        }
        return Ok(pts);
    }
    if b.beta < 1.0 || !b.beta.is_finite() {
        return Err(cx.err(&format!("{key}.beta"), format!("must be ≥ 1, got {}", b.beta)));
    }
    let ds = dx / b.beta;
    let pts = if let Some(bx) = &b.box_ {
        let lo = vector::<D>(cx, &format!("{key}.box.min"), &bx.min)?;
        let hi = vector::<D>(cx, &format!("{key}.box.max"), &bx.max)?;
        let (mut lo, mut hi) = (D::to_vec(lo), D::to_vec(hi));
        if lo.iter().zip(&hi).any(|(a, c)| c <= a) {
            return Err(cx.err(&format!("{key}.box"), "max must exceed min on every axis"));
        }
        for a in 0..D::N {
            lo[a] -= offset;
            hi[a] += offset;
        }
        geometry::box_surface(&lo, &hi, ds, &open)
    } else if let Some(poly) = &b.polyline {
        if D::N != 2 {
            return Err(cx.err(&format!("{key}.polyline"), "a polyline boundary needs dimension 2 (use box or mesh in 3D)"));
        }
        if poly.len() < 2 || poly.iter().any(|v| v.len() != 2) {
            return Err(cx.err(&format!("{key}.polyline"), "needs at least 2 vertices of 2 components"));
        }
        geometry::polyline(poly, b.closed, ds)
    } else if let Some(c) = &b.circle {
        if D::N != 2 {
            return Err(cx.err(&format!("{key}.circle"), "a circle boundary needs dimension 2"));
        }
        vector::<D>(cx, &format!("{key}.circle.center"), &c.center)?;
        positive(cx, &format!("{key}.circle.radius"), c.radius)?;
        if offset >= c.radius {
            return Err(cx.err(&format!("{key}.offset"), "must be smaller than the circle radius"));
        }
        geometry::circle(&c.center, c.radius - offset, ds)
    } else {
        let m = b.mesh.as_ref().expect("one shape");
        if D::N != 3 {
            return Err(cx.err(&format!("{key}.mesh"), "a mesh boundary needs dimension 3"));
        }
        let tris = mesh_triangles(cx, &format!("{key}.mesh"), m)?;
        tris.iter().flat_map(|t| geometry::triangle(&t[0], &t[1], &t[2], ds)).collect()
    };
    Ok(geometry::dedup(pts, 1e-3 * ds))
}


/// A test "is `x` within `radius` of one of `points`" (a hash grid over the points).
pub(super) fn near_points(points: &[Vec<f64>], radius: f64, dim: usize) -> impl Fn(&[f64]) -> bool + '_ {
    let cell = move |p: &[f64]| -> [i64; 3] { [0, 1, 2].map(|a| if a < p.len() { (p[a] / radius).floor() as i64 } else { 0 }) };
    let mut grid: std::collections::HashMap<[i64; 3], Vec<usize>> = std::collections::HashMap::new();
    for (k, p) in points.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(k);
    }
    move |x: &[f64]| {
        let c = cell(x);
        (-1..=1).any(|i| {
            (-1..=1).any(|j| {
                (-1i64..=1).filter(|&k| dim == 3 || k == 0).any(|k| {
                    grid.get(&[c[0] + i, c[1] + j, c[2] + k]).is_some_and(|l| {
                        l.iter().any(|&q| points[q].iter().zip(x).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() < radius * radius)
                    })
                })
            })
        })
    }
}
