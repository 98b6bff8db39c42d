//! Layers of wall particles behind any wall shape: the points of the fluid's own lattice (spacing
//! dx, shifted by `origin`) that lie on the wall side of the shape and no deeper than `depth`
//! behind it. Which side is the wall's is decided by the fluid: the side holding most of the fill
//! particles within `depth` of the shape is the fluid's (for a shape no fluid touches, the side
//! holding most of all the fill particles).

/// Distance from `p` to the segment a→b, the side of p relative to the direction a→b (+1 left) and
/// the parameter of the nearest point (0 at a, 1 at b).
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> (f64, f64, f64) {
    let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
    let (px, py) = (p[0] - a[0], p[1] - a[1]);
    let len2 = ex * ex + ey * ey;
    let t = if len2 > 0.0 { ((px * ex + py * ey) / len2).clamp(0.0, 1.0) } else { 0.0 };
    let (dx, dy) = (px - t * ex, py - t * ey);
    let side = if ex * py - ey * px >= 0.0 { 1.0 } else { -1.0 };
    ((dx * dx + dy * dy).sqrt(), side, t)
}

/// Signed distance to a polyline: |d| to the nearest segment, positive on its left. Where the
/// nearest point is a vertex joining two segments, the side is that of the corner: at a left turn
/// the left side is the wedge left of both segments, at a right turn the union of their left
/// sides. (Taking the side of one of the two segments put the lattice point below the corner of a
/// wall and a 1-in-5 floor, nearest to the corner, on the fluid's side: a hole in the wall.)
fn polyline_distance(p: [f64; 2], v: &[[f64; 2]], closed: bool) -> f64 {
    let n = v.len();
    let segs = if closed { n } else { n - 1 };
    let mut best = (f64::MAX, 1.0, 0usize, 0.0);
    for s in 0..segs {
        let (d, side, t) = segment_distance(p, v[s], v[(s + 1) % n]);
        if d < best.0 - 1e-12 * (1.0 + d) {
            best = (d, side, s, t);
        }
    }
    let (d, mut side, s, t) = best;
    // The vertex the nearest point sits on, with its incoming and outgoing segments.
    let corner = if t <= 0.0 && (closed || s > 0) {
        Some(((s + segs - 1) % segs, s))
    } else if t >= 1.0 && (closed || s + 1 < segs) {
        Some((s, (s + 1) % segs))
    } else {
        None
    };
    if let Some((s1, s2)) = corner {
        let (a, b, c) = (v[s1], v[(s1 + 1) % n], v[(s2 + 1) % n]);
        let cross = |o: [f64; 2], e: [f64; 2], q: [f64; 2]| (e[0] - o[0]) * (q[1] - o[1]) - (e[1] - o[1]) * (q[0] - o[0]);
        let (left1, left2) = (cross(a, b, p) >= 0.0, cross(b, c, p) >= 0.0);
        let left = if cross(a, b, c) > 0.0 { left1 && left2 } else { left1 || left2 };
        side = if left { 1.0 } else { -1.0 };
    }
    d * side
}

/// True when two segments properly cross (touching at shared end points does not count).
fn crosses(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let orient = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
    let (o1, o2, o3, o4) = (orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b));
    o1 * o2 < 0.0 && o3 * o4 < 0.0
}

/// The first pair of non-adjacent segments of a polyline that cross, if any.
pub fn self_crossing(v: &[Vec<f64>], closed: bool) -> Option<(usize, usize)> {
    let p: Vec<[f64; 2]> = v.iter().map(|q| [q[0], q[1]]).collect();
    let n = p.len();
    let segs = if closed { n } else { n.saturating_sub(1) };
    for i in 0..segs {
        for j in i + 2..segs {
            if closed && i == 0 && j == segs - 1 {
                continue;
            }
            if crosses(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]) {
                return Some((i, j));
            }
        }
    }
    None
}

/// Lattice points over the box [lo − depth, hi + depth] (2D).
fn candidates(lo: [f64; 2], hi: [f64; 2], depth: f64, origin: &[f64], dx: f64) -> Vec<[f64; 2]> {
    let range = |a: usize| {
        let k0 = ((lo[a] - depth - origin[a]) / dx - 0.5).floor() as i64;
        let k1 = ((hi[a] + depth - origin[a]) / dx - 0.5).ceil() as i64;
        k0..=k1
    };
    let mut out = Vec::new();
    for j in range(1) {
        for i in range(0) {
            out.push([origin[0] + (i as f64 + 0.5) * dx, origin[1] + (j as f64 + 0.5) * dx]);
        }
    }
    out
}

/// Which side (+1 left / −1 right) of a signed distance `f` the fluid is on, by a vote of the
/// fluid points within `depth` (of all fluid points when none is that close); `default` when
/// there is no fluid.
fn fluid_side(f: impl Fn([f64; 2]) -> f64, fluid: &[[f64; 3]], depth: f64, default: f64) -> f64 {
    let mut vote = 0i64;
    for reach in [depth, f64::INFINITY] {
        for q in fluid {
            let d = f([q[0], q[1]]);
            if d.abs() <= reach {
                vote += if d > 0.0 { 1 } else { -1 };
            }
        }
        if vote != 0 {
            break;
        }
    }
    match vote.signum() {
        0 => default,
        s => s as f64,
    }
}

/// Lattice keys (cell indices on the lattice of spacing `dx` shifted by `origin`) of the fluid points.
fn occupied(fluid: &[[f64; 3]], origin: &[f64], dx: f64) -> std::collections::HashSet<(i64, i64)> {
    let key = |a: usize, q: &[f64; 3]| ((q[a] - origin[a]) / dx - 0.5).round() as i64;
    fluid.iter().map(|q| (key(0, q), key(1, q))).collect()
}

/// True for a lattice point `q` behind the shape (signed distance `d`, positive on the fluid's
/// side), at most `depth` deep, or on the shape's line (|d| ≤ 10⁻⁹ dx) where the fill left it
/// empty: a lattice point exactly on a sloping line (every 5th column under a slope of 1 in 5)
/// is inside neither the fill's polygon nor the wall, and the hole it leaves beside the wall set
/// the water next to a staircase floor moving at 4% of √(gH) (tests/walls.rs).
fn behind(q: [f64; 2], d: f64, depth: f64, dx: f64, filled: &std::collections::HashSet<(i64, i64)>, origin: &[f64]) -> bool {
    if d.abs() <= 1e-9 * dx {
        let key = |a: usize| ((q[a] - origin[a]) / dx - 0.5).round() as i64;
        return !filled.contains(&(key(0), key(1)));
    }
    d < 0.0 && d >= -depth
}

/// Wall particles behind a 2D polyline (vertices `v`), `depth` deep, on the side away from the fluid.
pub fn polyline(v: &[Vec<f64>], closed: bool, fluid: &[[f64; 3]], origin: &[f64], dx: f64, depth: f64) -> Vec<Vec<f64>> {
    let p: Vec<[f64; 2]> = v.iter().map(|q| [q[0], q[1]]).collect();
    let lo = [p.iter().map(|q| q[0]).fold(f64::MAX, f64::min), p.iter().map(|q| q[1]).fold(f64::MAX, f64::min)];
    let hi = [p.iter().map(|q| q[0]).fold(f64::MIN, f64::max), p.iter().map(|q| q[1]).fold(f64::MIN, f64::max)];
    let f = |q: [f64; 2]| polyline_distance(q, &p, closed);
    let side = fluid_side(f, fluid, depth, 1.0);
    let filled = occupied(fluid, origin, dx);
    candidates(lo, hi, depth, origin, dx)
        .into_iter()
        .filter(|&q| behind(q, f(q) * side, depth, dx, &filled, origin))
        .map(|q| q.to_vec())
        .collect()
}

/// Wall particles behind a circle: outside it when the fluid is inside (a basin), inside it when
/// the fluid is outside (an obstacle).
pub fn circle(center: &[f64], radius: f64, fluid: &[[f64; 3]], origin: &[f64], dx: f64, depth: f64) -> Vec<Vec<f64>> {
    let c = [center[0], center[1]];
    // Positive inside.
    let f = |q: [f64; 2]| radius - ((q[0] - c[0]).powi(2) + (q[1] - c[1]).powi(2)).sqrt();
    let side = fluid_side(f, fluid, depth, 1.0);
    let filled = occupied(fluid, origin, dx);
    candidates([c[0] - radius, c[1] - radius], [c[0] + radius, c[1] + radius], depth, origin, dx)
        .into_iter()
        .filter(|&q| behind(q, f(q) * side, depth, dx, &filled, origin))
        .map(|q| q.to_vec())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_floor_polyline_gets_layers_below_the_fluid() {
        let fluid: Vec<[f64; 3]> = (0..10).map(|i| [0.05 + 0.1 * i as f64, 0.05, 0.0]).collect();
        let floor = vec![vec![0.0, 0.0], vec![1.0, 0.0]];
        let pts = polyline(&floor, false, &fluid, &[0.0, 0.0], 0.1, 0.3);
        assert!(!pts.is_empty());
        assert!(pts.iter().all(|q| q[1] < 0.0 && q[1] > -0.3), "{pts:?}");
        // Three layers of lattice points under [0, 1], plus those within reach past the ends.
        assert_eq!(pts.iter().filter(|q| q[0] > 0.0 && q[0] < 1.0).count(), 30);
    }

    #[test]
    fn a_sloping_floor_leaves_no_hole_in_the_lattice() {
        // The tank of tests/walls.rs: a side wall, a floor sloping 1 in 5, on the lattice of dx 0.02.
        let dx = 0.02;
        let line = vec![vec![0.0, 0.8], vec![0.0, 0.0], vec![1.0, 0.2], vec![1.0, 0.8]];
        let poly = [vec![0.0, 0.0], vec![1.0, 0.2], vec![1.0, 0.5], vec![0.0, 0.5]];
        let mut fluid = Vec::new();
        for j in 0..25 {
            for i in 0..50 {
                let q = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx, 0.0];
                if crate::boundary::geometry::inside_polygon(&q[..2], &poly) {
                    fluid.push(q);
                }
            }
        }
        let wall = polyline(&line, false, &fluid, &[0.0, 0.0], dx, 4.0 * dx);
        let has = |pts: &[[f64; 2]], x: f64, y: f64| pts.iter().any(|q| (q[0] - x).abs() < 1e-9 && (q[1] - y).abs() < 1e-9);
        let w: Vec<[f64; 2]> = wall.iter().map(|q| [q[0], q[1]]).collect();
        let f: Vec<[f64; 2]> = fluid.iter().map(|q| [q[0], q[1]]).collect();
        // (0.25, 0.05) lies on the slope's line and outside the fill's polygon: the wall takes it.
        assert!(!has(&f, 0.25, 0.05) && has(&w, 0.25, 0.05));
        // (0.01, -0.05) is nearest to the corner vertex (0, 0), below the floor: wall, not fluid side.
        assert!(has(&w, 0.01, -0.05));
        // Every lattice point within 3 dx of the fluid under the slope is fluid or wall.
        for j in -6..25 {
            for i in 0..50 {
                let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                if y > x / 5.0 - 3.0 * dx && y < 0.5 {
                    assert!(has(&f, x, y) != has(&w, x, y), "({x}, {y}): fluid {} wall {}", has(&f, x, y), has(&w, x, y));
                }
            }
        }
    }

    #[test]
    fn a_basin_circle_has_its_wall_outside_and_an_obstacle_inside() {
        let inside: Vec<[f64; 3]> = vec![[0.0, 0.3, 0.0], [0.3, 0.0, 0.0], [-0.3, 0.0, 0.0]];
        let basin = circle(&[0.0, 0.0], 0.35, &inside, &[0.0, 0.0], 0.05, 0.15);
        assert!(basin.iter().all(|q| (q[0] * q[0] + q[1] * q[1]).sqrt() > 0.35));
        let outside: Vec<[f64; 3]> = vec![[0.0, 0.4, 0.0], [0.4, 0.0, 0.0]];
        let obstacle = circle(&[0.0, 0.0], 0.35, &outside, &[0.0, 0.0], 0.05, 0.15);
        assert!(obstacle.iter().all(|q| (q[0] * q[0] + q[1] * q[1]).sqrt() < 0.35));
    }

    #[test]
    fn crossing_polylines_are_found() {
        let z = vec![vec![0.0, 0.0], vec![1.0, 1.0], vec![1.0, 0.0], vec![0.0, 1.0]];
        assert_eq!(self_crossing(&z, false), Some((0, 2)));
        let l = vec![vec![0.0, 1.0], vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]];
        assert_eq!(self_crossing(&l, false), None);
        assert_eq!(self_crossing(&l, true), None);
    }
}
