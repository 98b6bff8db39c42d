//! A closed triangle mesh as a solid (3D): the region a mesh encloses, for fluid fills from CAD
//! geometry, rigid bodies with their mass properties, and wall-particle layers along a mesh.
//!
//! - Closed: every edge belongs to exactly two triangles that traverse it in opposite directions
//!   (vertices welded by position first, as STL stores each triangle's corners separately); a mesh
//!   with a hole, a non-manifold edge or flipped triangles is refused, naming the edge.
//! - Inside: the parity of the surface crossings of the vertical line through p below p. The
//!   triangles are bucketed by their xy bounds, so a query reads only those over its column. A line
//!   through an edge or a vertex (common on a lattice beside axis-aligned faces) is decided as if
//!   moved by (−ε, −ε²) in xy: the "top-left" rule of rasterisers, with each edge's side evaluated
//!   once in a canonical vertex order, so an edge shared by two triangles counts for exactly one.
//!   The generalised winding number (Van Oosterom & Strackee 1983, IEEE Trans. Biomed. Eng. 30,
//!   125: 1 inside, 0 outside) is kept as an independent check (the tests compare the two).
//! - Distance: to the nearest triangle within a reach, read from a 3D bucket grid.
//! - Mass properties: volume, centroid and second moments by the divergence theorem, one signed
//!   tetrahedron (origin, a, b, c) per triangle, ∫ x xᵀ dV = V/20 (Σ vᵢ vᵢᵀ + (Σ vᵢ)(Σ vᵢ)ᵀ)
//!   (exact for polyhedra); principal moments and axes by Jacobi rotations.

use glam::{DMat3, DQuat, DVec3};
use std::collections::HashMap;

/// One triangle: three vertices [m].
pub type Triangle = [[f64; 3]; 3];

/// A closed, consistently oriented triangle mesh with outward normals.
#[derive(Clone, Debug, PartialEq)]
pub struct SolidMesh {
    tris: Vec<[DVec3; 3]>,
    lo: [f64; 3],
    hi: [f64; 3],
    /// Bucket edge [m] of `columns`.
    cell: f64,
    /// Triangles by the xy buckets their bounds overlap.
    columns: HashMap<[i64; 2], Vec<u32>>,
    /// Bucket edge [m] of `cells`: the reach of distance queries ([`SolidMesh::set_reach`]).
    cell3: f64,
    /// Triangles by the 3D buckets their bounds overlap.
    cells: HashMap<[i64; 3], Vec<u32>>,
}

/// Volume, centroid and principal inertia of a solid of unit density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshMass {
    /// Volume [m³].
    pub volume: f64,
    /// Centroid [m].
    pub centroid: [f64; 3],
    /// Principal moments of inertia per unit density about the centroid [m⁵].
    pub moments: [f64; 3],
    /// Rotation taking the principal axes (body frame x, y, z) to the world frame.
    pub axes: DQuat,
}

/// Scale, rotate (degrees about x, then y, then z, world axes) and offset a mesh's vertices: the
/// transform of the scene's `mesh` tables.
pub fn transform(tris: &[Triangle], scale: f64, rotation_deg: [f64; 3], offset: [f64; 3]) -> Vec<Triangle> {
    let [rx, ry, rz] = rotation_deg.map(f64::to_radians);
    let q = DQuat::from_rotation_z(rz) * DQuat::from_rotation_y(ry) * DQuat::from_rotation_x(rx);
    tris.iter().map(|t| t.map(|v| (q * (DVec3::from_array(v) * scale) + DVec3::from_array(offset)).to_array())).collect()
}

impl SolidMesh {
    /// Check that `tris` close a volume (see the module docs) and orient them outward. Zero-area
    /// triangles are dropped first. Errors say which edge is open, shared by more than two
    /// triangles, or traversed twice in one direction.
    pub fn new(tris: &[Triangle]) -> Result<SolidMesh, String> {
        let (mut lo, mut hi) = ([f64::MAX; 3], [f64::MIN; 3]);
        for v in tris.iter().flatten() {
            for a in 0..3 {
                lo[a] = lo[a].min(v[a]);
                hi[a] = hi[a].max(v[a]);
            }
        }
        let size = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
        if tris.is_empty() || !(size > 0.0 && size.is_finite()) {
            return Err("the mesh encloses no volume".into());
        }
        // Weld vertices that coincide to 1e-9 of the mesh size.
        let tol = 1e-9 * size;
        let mut ids: HashMap<[i64; 3], usize> = HashMap::new();
        let mut pos: Vec<[f64; 3]> = Vec::new();
        let mut id = |v: &[f64; 3]| -> usize {
            let k = v.map(|c| (c / tol).round() as i64);
            *ids.entry(k).or_insert_with(|| {
                pos.push(*v);
                pos.len() - 1
            })
        };
        let mut kept = Vec::new();
        let mut faces = Vec::new();
        for t in tris {
            let f = [id(&t[0]), id(&t[1]), id(&t[2])];
            let [a, b, c] = t.map(DVec3::from_array);
            if f[0] == f[1] || f[1] == f[2] || f[2] == f[0] || (b - a).cross(c - a).length() <= tol * tol {
                continue;
            }
            faces.push(f);
            kept.push([a, b, c]);
        }
        // Each undirected edge: how often it is traversed each way.
        let mut edges: HashMap<(usize, usize), (u32, u32)> = HashMap::new();
        for f in &faces {
            for k in 0..3 {
                let (i, j) = (f[k], f[(k + 1) % 3]);
                let e = edges.entry((i.min(j), i.max(j))).or_default();
                if i < j {
                    e.0 += 1;
                } else {
                    e.1 += 1;
                }
            }
        }
        let mut bad: Vec<_> = edges.iter().filter(|(_, &(f, b))| (f, b) != (1, 1)).collect();
        bad.sort();
        if let Some(((i, j), &(f, b))) = bad.first() {
            let at = |k: usize| format!("({:.6}, {:.6}, {:.6})", pos[k][0], pos[k][1], pos[k][2]);
            let what = match f + b {
                1 => "belongs to one triangle only: the mesh has a hole there".to_string(),
                2 => "is traversed in the same direction by both its triangles: they are not consistently oriented".to_string(),
                n => format!("is shared by {n} triangles (non-manifold)"),
            };
            return Err(format!("not a closed surface: the edge {}–{} {what} ({} such edges); a fill or a body needs a closed, consistently oriented mesh", at(*i), at(*j), bad.len()));
        }
        // Buckets: about 2√T per side (16-256), so a bucket holds a few triangles of a fine mesh.
        let per_side = (2.0 * (kept.len() as f64).sqrt()).clamp(16.0, 256.0);
        let cell = size / per_side;
        let mut m = SolidMesh { tris: kept, lo, hi, cell, columns: HashMap::new(), cell3: cell, cells: HashMap::new() };
        if m.signed_volume() < 0.0 {
            for t in &mut m.tris {
                t.swap(1, 2);
            }
        }
        for (k, t) in m.tris.iter().enumerate() {
            let (a, b) = (bucket(t[0].min(t[1]).min(t[2]).to_array(), cell), bucket(t[0].max(t[1]).max(t[2]).to_array(), cell));
            for i in a[0]..=b[0] {
                for j in a[1]..=b[1] {
                    m.columns.entry([i, j]).or_default().push(k as u32);
                }
            }
        }
        m.set_reach(size / 16.0);
        Ok(m)
    }

    /// Size the distance buckets for queries reaching `reach` [m] (e.g. a wall's layer depth), so
    /// that a query reads the 27 buckets around its point. Queries reaching farther still work,
    /// reading more buckets.
    pub fn set_reach(&mut self, reach: f64) {
        self.cell3 = reach.max(self.cell);
        self.cells.clear();
        for (k, t) in self.tris.iter().enumerate() {
            let (a, b) = (bucket(t[0].min(t[1]).min(t[2]).to_array(), self.cell3), bucket(t[0].max(t[1]).max(t[2]).to_array(), self.cell3));
            for i in a[0]..=b[0] {
                for j in a[1]..=b[1] {
                    for l in a[2]..=b[2] {
                        self.cells.entry([i, j, l]).or_default().push(k as u32);
                    }
                }
            }
        }
    }

    /// The triangles, outward oriented.
    pub fn triangles(&self) -> impl Iterator<Item = Triangle> + '_ {
        self.tris.iter().map(|t| t.map(|v| v.to_array()))
    }

    /// Axis-aligned bounds (lower, upper) [m].
    pub fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        (self.lo, self.hi)
    }

    fn signed_volume(&self) -> f64 {
        self.tris.iter().map(|[a, b, c]| a.dot(b.cross(*c))).sum::<f64>() / 6.0
    }

    /// Generalised winding number at `p`: 1 inside, 0 outside.
    pub fn winding_number(&self, p: [f64; 3]) -> f64 {
        let p = DVec3::from_array(p);
        let mut omega = 0.0;
        for t in &self.tris {
            let [a, b, c] = t.map(|v| v - p);
            let (la, lb, lc) = (a.length(), b.length(), c.length());
            let num = a.dot(b.cross(c));
            let den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
            omega += 2.0 * num.atan2(den);
        }
        omega / (4.0 * std::f64::consts::PI)
    }

    /// True when `p` is inside the closed surface (crossing parity, see the module docs).
    pub fn inside(&self, p: [f64; 3]) -> bool {
        if (0..3).any(|a| p[a] < self.lo[a] || p[a] > self.hi[a]) {
            return false;
        }
        let b = bucket(p, self.cell);
        let Some(list) = self.columns.get(&[b[0], b[1]]) else { return false };
        let below = list.iter().filter(|&&k| crossing(&self.tris[k as usize], p[0], p[1]).is_some_and(|z| z < p[2])).count();
        below % 2 == 1
    }

    /// Distance from `p` to the surface [m].
    pub fn distance(&self, p: [f64; 3]) -> f64 {
        let p = DVec3::from_array(p);
        self.tris.iter().map(|&[a, b, c]| (closest_point(p, a, b, c) - p).length()).fold(f64::MAX, f64::min)
    }

    /// Distance from `p` to the surface when it is at most `reach`, else `None` (reads only the
    /// buckets within `reach`).
    pub fn distance_within(&self, p: [f64; 3], reach: f64) -> Option<f64> {
        let (a, b) = (bucket(p.map(|c| c - reach), self.cell3), bucket(p.map(|c| c + reach), self.cell3));
        let q = DVec3::from_array(p);
        let mut best = f64::INFINITY;
        let mut seen: Vec<u32> = Vec::new();
        for i in a[0]..=b[0] {
            for j in a[1]..=b[1] {
                for l in a[2]..=b[2] {
                    if let Some(list) = self.cells.get(&[i, j, l]) {
                        seen.extend_from_slice(list);
                    }
                }
            }
        }
        seen.sort_unstable();
        seen.dedup();
        for k in seen {
            let [ta, tb, tc] = self.tris[k as usize];
            best = best.min((closest_point(q, ta, tb, tc) - q).length());
        }
        (best <= reach).then_some(best)
    }

    /// True when `p` lies inside the solid grown by `margin` (shrunk for a negative margin).
    pub fn contains(&self, p: [f64; 3], margin: f64) -> bool {
        if margin > 0.0 {
            self.inside(p) || self.distance_within(p, margin).is_some_and(|d| d < margin)
        } else if margin < 0.0 {
            self.inside(p) && self.distance_within(p, -margin).is_none_or(|d| d > -margin)
        } else {
            self.inside(p)
        }
    }

    /// Volume, centroid and principal moments and axes for unit density.
    pub fn mass(&self) -> MeshMass {
        let (mut v6, mut first, mut second) = (0.0, DVec3::ZERO, DMat3::ZERO);
        for &[a, b, c] in &self.tris {
            let d = a.dot(b.cross(c));
            v6 += d;
            first += d * (a + b + c);
            let s = a + b + c;
            let outer = |u: DVec3| DMat3::from_cols(u * u.x, u * u.y, u * u.z);
            second += (outer(a) + outer(b) + outer(c) + outer(s)) * (d / 120.0);
        }
        let volume = v6 / 6.0;
        let centroid = first / (4.0 * v6);
        let outer_c = DMat3::from_cols(centroid * centroid.x, centroid * centroid.y, centroid * centroid.z);
        let cov = second - outer_c * volume;
        let trace = cov.x_axis.x + cov.y_axis.y + cov.z_axis.z;
        let inertia = DMat3::from_diagonal(DVec3::splat(trace)) - cov;
        let (moments, axes) = principal_axes(inertia);
        MeshMass { volume, centroid: centroid.to_array(), moments, axes }
    }

    /// Half the smallest thickness, estimated from the centroid's distance to the surface.
    pub fn half_thickness(&self) -> f64 {
        self.distance(self.mass().centroid)
    }
}

fn bucket(p: [f64; 3], cell: f64) -> [i64; 3] {
    p.map(|c| (c / cell).floor() as i64)
}

/// Height at which the vertical line through (x, y), moved by (−ε, −ε²), crosses the triangle;
/// `None` when it misses it (or the triangle is vertical). Each edge's side is evaluated from its
/// vertices in lexicographic order and negated for the other direction, so two triangles sharing
/// an edge see exactly opposite values.
fn crossing(t: &[DVec3; 3], x: f64, y: f64) -> Option<f64> {
    // e(p→q) > 0: (x, y) left of p→q.
    let side = |p: DVec3, q: DVec3| -> f64 {
        let (p0, p1, sign) = if (p.x, p.y) <= (q.x, q.y) { (p, q, 1.0) } else { (q, p, -1.0) };
        sign * ((p1.x - p0.x) * (y - p0.y) - (p1.y - p0.y) * (x - p0.x))
    };
    let [a, mut b, mut c] = *t;
    let area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if area == 0.0 {
        return None;
    }
    if area < 0.0 {
        std::mem::swap(&mut b, &mut c);
    }
    let mut e = [0.0; 3];
    for (k, (p, q)) in [(b, c), (c, a), (a, b)].into_iter().enumerate() {
        let v = side(p, q);
        // On the edge: inside when the moved point is, i.e. the edge rises (dy > 0) or runs
        // left along y (dy = 0, dx < 0).
        let (dx, dy) = (q.x - p.x, q.y - p.y);
        if v < 0.0 || (v == 0.0 && !(dy > 0.0 || (dy == 0.0 && dx < 0.0))) {
            return None;
        }
        e[k] = v;
    }
    let sum = e[0] + e[1] + e[2];
    Some(if sum > 0.0 { (e[0] * a.z + e[1] * b.z + e[2] * c.z) / sum } else { (a.z + b.z + c.z) / 3.0 })
}

/// Eigenvalues and a proper rotation of eigenvectors of a symmetric 3 × 3 matrix (cyclic Jacobi).
fn principal_axes(m: DMat3) -> ([f64; 3], DQuat) {
    let mut a = [[0.0; 3]; 3];
    for (j, col) in [m.x_axis, m.y_axis, m.z_axis].iter().enumerate() {
        for i in 0..3 {
            a[i][j] = col[i];
        }
    }
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let scale = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off <= 1e-30 * scale * scale {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() <= 1e-300 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let (c, s) = (1.0 / (t * t + 1.0).sqrt(), t / (t * t + 1.0).sqrt());
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let col = |j: usize| DVec3::new(v[0][j], v[1][j], v[2][j]);
    let (x, y) = (col(0), col(1));
    // A right-handed frame: z = x × y (the third eigenvector up to sign).
    let r = DMat3::from_cols(x, y, x.cross(y));
    ([a[0][0], a[1][1], a[2][2]], DQuat::from_mat3(&r).normalize())
}

/// Closest point to `p` on the triangle (a, b, c) (Ericson, Real-Time Collision Detection, §5.1.5).
fn closest_point(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// The 12 triangles of an axis-aligned box, outward oriented (for tests and generated scenes).
pub fn box_triangles(lo: [f64; 3], hi: [f64; 3]) -> Vec<Triangle> {
    let p = |i: usize| [if i & 1 == 0 { lo[0] } else { hi[0] }, if i & 2 == 0 { lo[1] } else { hi[1] }, if i & 4 == 0 { lo[2] } else { hi[2] }];
    // Faces as corner indices, counter-clockwise seen from outside.
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    quads.iter().flat_map(|q| [[p(q[0]), p(q[1]), p(q[2])], [p(q[0]), p(q[2]), p(q[3])]]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_mesh_has_the_box_mass_properties_in_any_orientation() {
        // 1 × 2 × 3 box: V = 6, I = V (b² + c²)/12 … = 6.5, 5, 2.5 about x, y, z.
        let tris = box_triangles([0.0; 3], [1.0, 2.0, 3.0]);
        for rot in [[0.0; 3], [0.0, 0.0, 30.0], [20.0, -35.0, 50.0]] {
            let m = SolidMesh::new(&transform(&tris, 1.0, rot, [0.3, 0.0, -1.0])).unwrap().mass();
            assert!((m.volume - 6.0).abs() < 1e-12, "{rot:?} {}", m.volume);
            let mut mo = m.moments;
            mo.sort_by(f64::total_cmp);
            for (got, want) in mo.iter().zip([2.5, 5.0, 6.5]) {
                assert!((got - want).abs() < 1e-10, "{rot:?}: {mo:?}");
            }
            // The centroid moves with the transform; the axes map body x/y/z onto box edges.
            let c = transform(&[[[0.5, 1.0, 1.5]; 3]], 1.0, rot, [0.3, 0.0, -1.0])[0][0];
            assert!((0..3).all(|a| (m.centroid[a] - c[a]).abs() < 1e-12), "{:?} vs {c:?}", m.centroid);
            for (k, &i) in m.moments.iter().enumerate() {
                let axis = m.axes * [DVec3::X, DVec3::Y, DVec3::Z][k];
                let edge = [(2.5, [0.0, 0.0, 1.0]), (5.0, [0.0, 1.0, 0.0]), (6.5, [1.0, 0.0, 0.0])].iter().find(|(v, _)| (v - i).abs() < 1e-8).unwrap().1;
                let e = DVec3::from_array(transform(&[[edge; 3]], 1.0, rot, [0.0; 3])[0][0]);
                assert!((axis.dot(e).abs() - 1.0).abs() < 1e-9, "{rot:?} axis {k} {axis:?} vs {e:?}");
            }
        }
    }

    #[test]
    fn inward_triangles_are_flipped_and_inside_is_the_winding_number() {
        let mut tris = box_triangles([0.0; 3], [1.0; 3]);
        for t in &mut tris {
            t.swap(1, 2);
        }
        let m = SolidMesh::new(&tris).unwrap();
        assert!((m.mass().volume - 1.0).abs() < 1e-12);
        // On the lattice beside the faces (level with edges and vertices), inside = the box.
        let n = 10;
        for i in -1..=n {
            for j in -1..=n {
                for k in [-1, 0, 5, n - 1, n] {
                    let p = [(i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64, (k as f64 + 0.5) / n as f64];
                    let want = p.iter().all(|&c| c > 0.0 && c < 1.0);
                    assert_eq!(m.inside(p), want, "{p:?}");
                }
            }
        }
        // The crossing parity agrees with the winding number on a turned box and a sphere-like
        // mesh (an octahedron), at lattice points level with vertices and edges.
        let turned = SolidMesh::new(&transform(&box_triangles([0.0; 3], [1.0, 0.5, 0.25]), 1.0, [10.0, 20.0, 45.0], [0.0; 3])).unwrap();
        let octa: Vec<Triangle> = {
            let v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]];
            (0..4).flat_map(|k| [[v[k], v[(k + 1) % 4], [0.0, 0.0, 1.0]], [v[(k + 1) % 4], v[k], [0.0, 0.0, -1.0]]]).collect()
        };
        let octa = SolidMesh::new(&octa).unwrap();
        assert!((octa.mass().volume - 4.0 / 3.0).abs() < 1e-12);
        for solid in [&turned, &octa] {
            let mut n_in = 0;
            for i in -12..=12 {
                for j in -12..=12 {
                    for k in -12..=12 {
                        let p = [i as f64 / 10.0, j as f64 / 10.0, k as f64 / 10.0];
                        let w = solid.winding_number(p);
                        if solid.distance(p) < 1e-9 {
                            continue; // on the surface: either answer
                        }
                        assert_eq!(solid.inside(p), w > 0.5, "{p:?}: winding number {w}");
                        n_in += solid.inside(p) as usize;
                    }
                }
            }
            assert!(n_in > 20, "{n_in}");
        }
        assert!((m.distance([0.5, 0.5, 0.5]) - 0.5).abs() < 1e-12);
        assert_eq!(m.distance_within([0.5, 0.5, 0.5], 0.4), None);
        assert!((m.distance_within([0.5, 0.5, 0.2], 0.4).unwrap() - 0.2).abs() < 1e-12);
        assert!((m.distance([2.0, 0.5, 0.5]) - 1.0).abs() < 1e-12);
        assert!(m.contains([1.05, 0.5, 0.5], 0.1) && !m.contains([0.95, 0.5, 0.5], -0.1));
    }

    #[test]
    fn open_and_inconsistent_meshes_are_refused_naming_the_edge() {
        let tris = box_triangles([0.0; 3], [1.0; 3]);
        let err = SolidMesh::new(&tris[..11]).unwrap_err();
        assert!(err.contains("hole") && err.contains("edge ("), "{err}");
        let mut flipped = tris.clone();
        flipped[0].swap(1, 2);
        let err = SolidMesh::new(&flipped).unwrap_err();
        assert!(err.contains("consistently oriented"), "{err}");
    }
}
