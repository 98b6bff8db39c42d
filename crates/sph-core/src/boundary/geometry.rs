//! Points on and inside shapes: lattices that fill fluid regions, and particles spaced along
//! boundaries (polylines, circles, box faces, triangles).

/// A lattice of spacing `dx` filling the axis-aligned box [lo, hi): points at lo + (i + ½)dx.
/// Points are fixed-size (unused axes 0): a fill of 10⁶ particles allocates one array, not 10⁶.
pub fn lattice(lo: &[f64], hi: &[f64], dx: f64) -> Vec<[f64; 3]> {
    let n: Vec<usize> = (0..lo.len()).map(|i| (((hi[i] - lo[i]) / dx) + 1e-9).floor().max(0.0) as usize).collect();
    cells(lo, &vec![0; lo.len()], &n, dx)
}

/// The points of the square lattice of spacing `dx` with a cell corner at `anchor` (points at
/// anchor + (k + ½) dx) that lie in the box [lo, hi]: a later fill on the lattice of the first,
/// so that it meets the fluid around it without gaps or overlaps whatever its bounding box.
pub fn anchored_lattice(lo: &[f64], hi: &[f64], dx: f64, anchor: &[f64]) -> Vec<[f64; 3]> {
    let d = lo.len();
    let first: Vec<i64> = (0..d).map(|i| ((lo[i] - anchor[i]) / dx - 0.5).ceil() as i64).collect();
    let last: Vec<i64> = (0..d).map(|i| ((hi[i] - anchor[i]) / dx - 0.5).floor() as i64).collect();
    let n: Vec<usize> = (0..d).map(|i| (last[i] - first[i] + 1).max(0) as usize).collect();
    cells(anchor, &first, &n, dx)
}

/// The centres origin + (first + k + ½) dx, k < n along each axis, first axis fastest.
fn cells(origin: &[f64], first: &[i64], n: &[usize], dx: f64) -> Vec<[f64; 3]> {
    let d = origin.len();
    let total: usize = n.iter().product();
    let mut out = Vec::with_capacity(total);
    let mut idx = vec![0usize; d];
    for _ in 0..total {
        let mut p = [0.0; 3];
        for i in 0..d {
            p[i] = origin[i] + ((first[i] + idx[i] as i64) as f64 + 0.5) * dx;
        }
        out.push(p);
        for i in 0..d {
            idx[i] += 1;
            if idx[i] < n[i] {
                break;
            }
            idx[i] = 0;
        }
    }
    out
}

/// A hexagonal lattice filling the 2D box [lo, hi) with the same area per point as a square
/// lattice of spacing `dx`: spacing s = dx·√(2/√3) along rows, rows s√3/2 apart, odd rows offset by s/2.
pub fn hexagonal_lattice(lo: &[f64], hi: &[f64], dx: f64) -> Vec<[f64; 3]> {
    let s = dx * (2.0 / 3f64.sqrt()).sqrt();
    let dy = s * 3f64.sqrt() / 2.0;
    let ny = (((hi[1] - lo[1]) / dy) + 1e-9).floor() as usize;
    let nx = (((hi[0] - lo[0]) / s) + 1e-9).floor() as usize;
    let mut out = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        let off = if j % 2 == 1 { 0.5 * s } else { 0.0 };
        for i in 0..nx {
            let x = lo[0] + (i as f64 + 0.25) * s + off;
            if x < hi[0] {
                out.push([x, lo[1] + (j as f64 + 0.5) * dy, 0.0]);
            }
        }
    }
    out
}

/// Points along the segment a→b at spacing ≤ `ds`, including a, excluding b.
pub fn segment(a: &[f64], b: &[f64], ds: f64) -> Vec<Vec<f64>> {
    let len = a.iter().zip(b).map(|(p, q)| (q - p) * (q - p)).sum::<f64>().sqrt();
    let n = ((len / ds) - 1e-9).ceil().max(1.0) as usize;
    (0..n)
        .map(|k| {
            let t = k as f64 / n as f64;
            a.iter().zip(b).map(|(p, q)| p + t * (q - p)).collect()
        })
        .collect()
}

/// Points along a polyline at spacing ≤ `ds`; `closed` joins the last vertex to the first.
pub fn polyline(vertices: &[Vec<f64>], closed: bool, ds: f64) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    let n = vertices.len();
    let segs = if closed { n } else { n.saturating_sub(1) };
    for s in 0..segs {
        out.extend(segment(&vertices[s], &vertices[(s + 1) % n], ds));
    }
    if !closed {
        if let Some(last) = vertices.last() {
            out.push(last.clone());
        }
    }
    out
}

/// Points on a circle (2D) at arc spacing ≤ `ds`.
pub fn circle(center: &[f64], radius: f64, ds: f64) -> Vec<Vec<f64>> {
    let n = ((2.0 * std::f64::consts::PI * radius / ds).ceil() as usize).max(3);
    (0..n)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            vec![center[0] + radius * t.cos(), center[1] + radius * t.sin()]
        })
        .collect()
}

/// Points on the faces of the box [lo, hi] (2D or 3D) at spacing ≤ `ds`, corners and edges
/// included, skipping the faces marked in `open[axis][end]` (end 0 = min face). Shared edges
/// repeat; callers de-duplicate.
pub fn box_surface(lo: &[f64], hi: &[f64], ds: f64, open: &[[bool; 2]; 3]) -> Vec<Vec<f64>> {
    let d = lo.len();
    let mut pts = Vec::new();
    for axis in 0..d {
        for end in 0..2 {
            if open[axis][end] {
                continue;
            }
            if d == 2 {
                let o = 1 - axis;
                let mut a = vec![0.0; 2];
                let mut c = vec![0.0; 2];
                a[axis] = if end == 0 { lo[axis] } else { hi[axis] };
                c[axis] = a[axis];
                a[o] = lo[o];
                c[o] = hi[o];
                pts.extend(segment(&a, &c, ds));
                pts.push(c);
            } else {
                let mut flo = lo.to_vec();
                let mut fhi = hi.to_vec();
                flo[axis] = if end == 0 { lo[axis] } else { hi[axis] };
                fhi[axis] = flo[axis];
                // Face lattice including its edges.
                let n: Vec<usize> = (0..3).map(|i| (((fhi[i] - flo[i]) / ds) - 1e-9).ceil().max(0.0) as usize).collect();
                for i in 0..=n[0] {
                    for j in 0..=n[1] {
                        for k in 0..=n[2] {
                            let idx = [i, j, k];
                            pts.push((0..3).map(|q| if n[q] == 0 { flo[q] } else { flo[q] + (fhi[q] - flo[q]) * idx[q] as f64 / n[q] as f64 }).collect());
                        }
                    }
                }
            }
        }
    }
    pts
}

/// About 4πr²/ds² nearly evenly spread points on a sphere (Fibonacci spiral).
pub fn sphere(center: &[f64; 3], radius: f64, ds: f64) -> Vec<[f64; 3]> {
    let n = ((4.0 * std::f64::consts::PI * radius * radius / (ds * ds)).ceil() as usize).max(12);
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let t = golden * k as f64;
            [center[0] + radius * r * t.cos(), center[1] + radius * r * t.sin(), center[2] + radius * z]
        })
        .collect()
}

/// Points on the triangle (a, b, c) at spacing about `ds` (a triangular lattice in barycentric
/// coordinates, edges included). Shared edges of a mesh produce coincident points; callers
/// de-duplicate.
pub fn triangle(a: &[f64], b: &[f64], c: &[f64], ds: f64) -> Vec<Vec<f64>> {
    let dist = |p: &[f64], q: &[f64]| p.iter().zip(q).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt();
    let longest = dist(a, b).max(dist(b, c)).max(dist(c, a));
    let n = ((longest / ds) - 1e-9).ceil().max(1.0) as usize;
    let mut out = Vec::new();
    for i in 0..=n {
        for j in 0..=(n - i) {
            let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
            let w = 1.0 - u - v;
            out.push((0..3).map(|k| w * a[k] + u * b[k] + v * c[k]).collect());
        }
    }
    out
}

/// Remove points closer than `tol` to an earlier point (grid hashing).
pub fn dedup(points: Vec<Vec<f64>>, tol: f64) -> Vec<Vec<f64>> {
    use std::collections::HashMap;
    let key = |p: &[f64]| -> Vec<i64> { p.iter().map(|x| (x / tol).floor() as i64).collect() };
    let mut seen: HashMap<Vec<i64>, Vec<usize>> = HashMap::new();
    let mut out: Vec<Vec<f64>> = Vec::new();
    'next: for p in points {
        let k = key(&p);
        let d = k.len();
        let mut off = vec![-1i64; d];
        loop {
            let nk: Vec<i64> = k.iter().zip(&off).map(|(a, b)| a + b).collect();
            if let Some(list) = seen.get(&nk) {
                for &i in list {
                    let q: &Vec<f64> = &out[i];
                    if p.iter().zip(q).map(|(x, y)| (x - y) * (x - y)).sum::<f64>() < tol * tol {
                        continue 'next;
                    }
                }
            }
            let mut a = 0;
            while a < d {
                off[a] += 1;
                if off[a] <= 1 {
                    break;
                }
                off[a] = -1;
                a += 1;
            }
            if a == d {
                break;
            }
        }
        seen.entry(k).or_default().push(out.len());
        out.push(p);
    }
    out
}

/// Even-odd point-in-polygon test (2D).
pub fn inside_polygon(p: &[f64], poly: &[Vec<f64>]) -> bool {
    let mut inside = false;
    let n = poly.len();
    let mut j = n - 1;
    for i in 0..n {
        let (xi, yi, xj, yj) = (poly[i][0], poly[i][1], poly[j][0], poly[j][1]);
        if (yi > p[1]) != (yj > p[1]) && p[0] < (xj - xi) * (p[1] - yi) / (yj - yi) + xi {
            inside = !inside;
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_and_segments() {
        let l = lattice(&[0.0, 0.0], &[1.0, 0.5], 0.1);
        assert_eq!(l.len(), 50);
        assert!((l[0][0] - 0.05).abs() < 1e-12);
        let p = polyline(&[vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]], false, 0.1);
        assert_eq!(p.len(), 21);
        let t = dedup([triangle(&[0., 0., 0.], &[1., 0., 0.], &[0., 1., 0.], 0.25), triangle(&[1., 0., 0.], &[1., 1., 0.], &[0., 1., 0.], 0.25)].concat(), 1e-6);
        assert_eq!(t.len(), 49); // the diagonal (√2) sets the spacing: a 7 × 7 grid
        assert!(inside_polygon(&[0.5, 0.5], &[vec![0., 0.], vec![1., 0.], vec![1., 1.], vec![0., 1.]]));
        assert!(!inside_polygon(&[1.5, 0.5], &[vec![0., 0.], vec![1., 0.], vec![1., 1.], vec![0., 1.]]));
    }
}
