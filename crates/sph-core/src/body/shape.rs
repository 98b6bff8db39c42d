//! Rigid-body shapes: mass properties per unit density and the surface on which the body's
//! boundary force particles sit.
//!
//! Everything is in 3 components (z = 0 in 2D); in 2D "area" is per metre of depth and the moment of
//! inertia is about z. Moments are about the centroid along the shape's own axes (principal axes
//! for the symmetric shapes; a polygon's are returned as the polar moment, all 2D needs).

use crate::boundary::geometry;
use crate::solid_mesh::SolidMesh;

/// A body shape in world coordinates at t = 0.
#[derive(Clone, Debug, PartialEq)]
#[allow(missing_docs)] // fields are the usual geometric ones [m]
pub enum Shape {
    /// Disc (2D).
    Circle { center: [f64; 3], radius: f64 },
    /// Ball (3D).
    Sphere { center: [f64; 3], radius: f64 },
    /// Axis-aligned box (2D or 3D; z extent ignored in 2D).
    Box { min: [f64; 3], max: [f64; 3], dim: usize },
    /// Ellipse with semi-axes along x and y (2D).
    Ellipse { center: [f64; 3], semi_axes: [f64; 2] },
    /// Simple polygon, counter-clockwise or clockwise (2D).
    Polygon { vertices: Vec<[f64; 2]> },
    /// Closed triangle mesh (3D); its principal moments are along its principal axes
    /// ([`SolidMesh::mass`]), which become the body frame.
    Mesh(Box<SolidMesh>),
}

/// Size, centroid and moments of a shape for unit density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// Area (2D) or volume (3D) [m² or m³].
    pub measure: f64,
    /// Centroid [m].
    pub centroid: [f64; 3],
    /// Principal moments per unit density about the centroid [m⁴ or m⁵] (2D: all three = I_z).
    pub inertia: [f64; 3],
}

impl Shape {
    /// Area/volume, centroid and moment of inertia for unit density.
    pub fn mass_properties(&self) -> MassProperties {
        use std::f64::consts::PI;
        match self {
            Shape::Circle { center, radius: r } => {
                let a = PI * r * r;
                let i = a * r * r / 2.0;
                MassProperties { measure: a, centroid: *center, inertia: [i; 3] }
            }
            Shape::Sphere { center, radius: r } => {
                let v = 4.0 / 3.0 * PI * r.powi(3);
                MassProperties { measure: v, centroid: *center, inertia: [0.4 * v * r * r; 3] }
            }
            Shape::Ellipse { center, semi_axes: [a, b] } => {
                let m = PI * a * b;
                MassProperties { measure: m, centroid: *center, inertia: [m * (a * a + b * b) / 4.0; 3] }
            }
            Shape::Box { min, max, dim } => {
                let s: Vec<f64> = (0..3).map(|i| if i < *dim { max[i] - min[i] } else { 0.0 }).collect();
                let c = [0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1]), if *dim == 3 { 0.5 * (min[2] + max[2]) } else { 0.0 }];
                if *dim == 2 {
                    let a = s[0] * s[1];
                    MassProperties { measure: a, centroid: c, inertia: [a * (s[0] * s[0] + s[1] * s[1]) / 12.0; 3] }
                } else {
                    let v = s[0] * s[1] * s[2];
                    let i = |p: f64, q: f64| v * (p * p + q * q) / 12.0;
                    MassProperties { measure: v, centroid: c, inertia: [i(s[1], s[2]), i(s[0], s[2]), i(s[0], s[1])] }
                }
            }
            Shape::Polygon { vertices } => {
                // Shoelace sums for area, first and second moments (about the origin), then shift to the centroid.
                let (mut a2, mut cx, mut cy, mut ixx, mut iyy) = (0.0, 0.0, 0.0, 0.0, 0.0);
                for k in 0..vertices.len() {
                    let [x0, y0] = vertices[k];
                    let [x1, y1] = vertices[(k + 1) % vertices.len()];
                    let cr = x0 * y1 - x1 * y0;
                    a2 += cr;
                    cx += (x0 + x1) * cr;
                    cy += (y0 + y1) * cr;
                    ixx += (y0 * y0 + y0 * y1 + y1 * y1) * cr;
                    iyy += (x0 * x0 + x0 * x1 + x1 * x1) * cr;
                }
                let a = 0.5 * a2;
                let (cx, cy) = (cx / (3.0 * a2), cy / (3.0 * a2));
                let polar = (ixx + iyy) / 12.0 * a.signum() - a.abs() * (cx * cx + cy * cy);
                MassProperties { measure: a.abs(), centroid: [cx, cy, 0.0], inertia: [polar; 3] }
            }
            Shape::Mesh(m) => {
                let mm = m.mass();
                MassProperties { measure: mm.volume, centroid: mm.centroid, inertia: mm.moments }
            }
        }
    }

    /// Boundary force particles at spacing `ds` on the surface moved inward by `inset` (the
    /// stand-off that resting fluid keeps from the particles, so the fluid meets the true surface).
    pub fn surface_points(&self, ds: f64, inset: f64) -> Vec<[f64; 3]> {
        let to3 = |p: Vec<f64>| [p[0], p[1], p.get(2).copied().unwrap_or(0.0)];
        match self {
            Shape::Circle { center, radius } => geometry::circle(&center[..2], radius - inset, ds).into_iter().map(to3).collect(),
            Shape::Sphere { center, radius } => geometry::sphere(center, radius - inset, ds),
            Shape::Ellipse { center, semi_axes: [a, b] } => {
                let (a, b) = (a - inset, b - inset);
                // Perimeter by fine sampling, then points at equal arc length.
                let n_fine = 4096;
                let pt = |t: f64| [center[0] + a * t.cos(), center[1] + b * t.sin()];
                let mut arc = vec![0.0; n_fine + 1];
                for k in 1..=n_fine {
                    let (p, q) = (pt((k - 1) as f64 / n_fine as f64 * std::f64::consts::TAU), pt(k as f64 / n_fine as f64 * std::f64::consts::TAU));
                    arc[k] = arc[k - 1] + ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt();
                }
                let n = (arc[n_fine] / ds).ceil().max(3.0) as usize;
                let mut out = Vec::with_capacity(n);
                let mut k = 0;
                for m in 0..n {
                    let s = arc[n_fine] * m as f64 / n as f64;
                    while arc[k + 1] < s {
                        k += 1;
                    }
                    let t = (k as f64 + (s - arc[k]) / (arc[k + 1] - arc[k])) / n_fine as f64 * std::f64::consts::TAU;
                    let p = pt(t);
                    out.push([p[0], p[1], 0.0]);
                }
                out
            }
            Shape::Box { min, max, dim } => {
                let lo: Vec<f64> = (0..*dim).map(|i| min[i] + inset).collect();
                let hi: Vec<f64> = (0..*dim).map(|i| max[i] - inset).collect();
                geometry::dedup(geometry::box_surface(&lo, &hi, ds, &[[false; 2]; 3]), 1e-3 * ds).into_iter().map(to3).collect()
            }
            Shape::Polygon { vertices } => {
                let inner: Vec<Vec<f64>> = inset_polygon(vertices, inset).iter().map(|v| v.to_vec()).collect();
                geometry::polyline(&inner, true, ds).into_iter().map(to3).collect()
            }
            Shape::Mesh(m) => {
                // Each triangle sampled at ds and moved inward along its normal by the inset.
                let pts = m
                    .triangles()
                    .flat_map(|[a, b, c]| {
                        let [va, vb, vc] = [a, b, c].map(glam::DVec3::from_array);
                        let n = (vb - va).cross(vc - va).normalize();
                        geometry::triangle(&a, &b, &c, ds).into_iter().map(move |p| (0..3).map(|k| p[k] - inset * n[k]).collect::<Vec<f64>>())
                    })
                    .collect();
                geometry::dedup(pts, 0.25 * ds).into_iter().map(to3).collect()
            }
        }
    }

    /// True when `p` lies inside the shape grown by `margin` (used to clear fluid from a body).
    pub fn contains(&self, p: &[f64], margin: f64) -> bool {
        let d2 = |c: &[f64; 3]| p.iter().zip(c).map(|(a, b)| (a - b) * (a - b)).sum::<f64>();
        match self {
            Shape::Circle { center, radius } | Shape::Sphere { center, radius } => d2(center) < (radius + margin).powi(2),
            Shape::Ellipse { center, semi_axes: [a, b] } => {
                ((p[0] - center[0]) / (a + margin)).powi(2) + ((p[1] - center[1]) / (b + margin)).powi(2) < 1.0
            }
            Shape::Box { min, max, dim } => (0..*dim).all(|i| p[i] > min[i] - margin && p[i] < max[i] + margin),
            Shape::Polygon { vertices } => {
                let poly: Vec<Vec<f64>> = vertices.iter().map(|v| v.to_vec()).collect();
                let edge = (0..vertices.len()).map(|k| segment_distance(p, vertices[k], vertices[(k + 1) % vertices.len()])).fold(f64::MAX, f64::min);
                let inside = geometry::inside_polygon(p, &poly);
                if margin >= 0.0 { inside || edge < margin } else { inside && edge > -margin }
            }
            Shape::Mesh(m) => m.contains([p[0], p[1], p.get(2).copied().unwrap_or(0.0)], margin),
        }
    }

    /// Axis-aligned bounds (lower, upper).
    pub fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        match self {
            Shape::Circle { center: c, radius: r } | Shape::Sphere { center: c, radius: r } => {
                ([c[0] - r, c[1] - r, c[2] - r], [c[0] + r, c[1] + r, c[2] + r])
            }
            Shape::Ellipse { center: c, semi_axes: [a, b] } => ([c[0] - a, c[1] - b, 0.0], [c[0] + a, c[1] + b, 0.0]),
            Shape::Box { min, max, .. } => (*min, *max),
            Shape::Polygon { vertices } => {
                let (mut lo, mut hi) = ([f64::MAX, f64::MAX, 0.0], [f64::MIN, f64::MIN, 0.0]);
                for v in vertices {
                    for i in 0..2 {
                        lo[i] = lo[i].min(v[i]);
                        hi[i] = hi[i].max(v[i]);
                    }
                }
                (lo, hi)
            }
            Shape::Mesh(m) => m.bounds(),
        }
    }

    /// Smallest half-width of the shape (an inset must stay below it).
    pub fn half_thickness(&self) -> f64 {
        match self {
            Shape::Circle { radius, .. } | Shape::Sphere { radius, .. } => *radius,
            Shape::Ellipse { semi_axes: [a, b], .. } => a.min(*b),
            Shape::Box { min, max, dim } => (0..*dim).map(|i| 0.5 * (max[i] - min[i])).fold(f64::MAX, f64::min),
            Shape::Polygon { vertices } => {
                let mp = self.mass_properties();
                let c = [mp.centroid[0], mp.centroid[1]];
                (0..vertices.len()).map(|k| segment_distance(&c, vertices[k], vertices[(k + 1) % vertices.len()])).fold(f64::MAX, f64::min)
            }
            Shape::Mesh(m) => m.half_thickness(),
        }
    }
}

fn segment_distance(p: &[f64], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = (ux * ux + uy * uy).max(1e-300);
    let t = (((p[0] - a[0]) * ux + (p[1] - a[1]) * uy) / l2).clamp(0.0, 1.0);
    ((p[0] - a[0] - t * ux).powi(2) + (p[1] - a[1] - t * uy).powi(2)).sqrt()
}

/// Move every edge of a polygon inward by `d` and intersect neighbouring edges (mitred corners).
fn inset_polygon(v: &[[f64; 2]], d: f64) -> Vec<[f64; 2]> {
    if d == 0.0 {
        return v.to_vec();
    }
    let n = v.len();
    let area2: f64 = (0..n).map(|k| v[k][0] * v[(k + 1) % n][1] - v[(k + 1) % n][0] * v[k][1]).sum();
    let s = if area2 > 0.0 { 1.0 } else { -1.0 };
    // Inward normal of edge k (from v[k] to v[k+1]).
    let normal = |k: usize| {
        let (a, b) = (v[k], v[(k + 1) % n]);
        let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
        let l = (ux * ux + uy * uy).sqrt().max(1e-300);
        [-s * uy / l, s * ux / l]
    };
    (0..n)
        .map(|k| {
            let (n0, n1) = (normal((k + n - 1) % n), normal(k));
            // Corner point p with p·n0 = v·n0 + d and p·n1 = v·n1 + d.
            let det = n0[0] * n1[1] - n0[1] * n1[0];
            let (r0, r1) = (v[k][0] * n0[0] + v[k][1] * n0[1] + d, v[k][0] * n1[0] + v[k][1] * n1[1] + d);
            if det.abs() < 1e-12 {
                [v[k][0] + d * n1[0], v[k][1] + d * n1[1]]
            } else {
                [(r0 * n1[1] - r1 * n0[1]) / det, (n0[0] * r1 - n1[0] * r0) / det]
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygon_mass_properties_match_the_box() {
        // A 2 × 1 rectangle as a polygon (either orientation) equals the box formulas.
        let b = Shape::Box { min: [1.0, 2.0, 0.0], max: [3.0, 3.0, 0.0], dim: 2 }.mass_properties();
        for verts in [vec![[1.0, 2.0], [3.0, 2.0], [3.0, 3.0], [1.0, 3.0]], vec![[1.0, 2.0], [1.0, 3.0], [3.0, 3.0], [3.0, 2.0]]] {
            let p = Shape::Polygon { vertices: verts }.mass_properties();
            assert!((p.measure - b.measure).abs() < 1e-12);
            assert!((p.centroid[0] - 2.0).abs() < 1e-12 && (p.centroid[1] - 2.5).abs() < 1e-12);
            assert!((p.inertia[2] - b.inertia[2]).abs() < 1e-12, "{} vs {}", p.inertia[2], b.inertia[2]);
        }
        assert!((b.inertia[2] - 2.0 * 5.0 / 12.0).abs() < 1e-12);
    }

    #[test]
    fn inset_surfaces_sit_inside_by_the_inset() {
        let shapes = [
            Shape::Circle { center: [0.0; 3], radius: 1.0 },
            Shape::Ellipse { center: [0.0; 3], semi_axes: [1.0, 0.5] },
            Shape::Box { min: [-1.0, -0.5, 0.0], max: [1.0, 0.5, 0.0], dim: 2 },
            Shape::Polygon { vertices: vec![[-1.0, -0.5], [1.0, -0.5], [0.0, 0.5]] },
        ];
        for s in &shapes {
            let pts = s.surface_points(0.01, 0.05);
            assert!(pts.len() > 50);
            for p in &pts {
                assert!(s.contains(p, -0.04), "{s:?}: {p:?} less deep than the inset");
                assert!(!s.contains(p, -0.06), "{s:?}: {p:?} deeper than the inset");
            }
        }
    }
}
