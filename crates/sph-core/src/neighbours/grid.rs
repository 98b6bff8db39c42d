//! Cell grids for neighbour search.
//!
//! Cells are half a kernel support wide and a query reaches two cells each way (5 × 5 cells in
//! 2D): that tests 25h² of area for the π(2h)² = 12.6h² support circle, against 36h² for 3 × 3
//! cells of a full support, so 30% fewer wasted candidates. (A periodic axis shorter than 5
//! half-cells falls back to full-support cells.) One [`Lattice`] fixes the cell geometry for the
//! whole world; each particle set has its own [`SetGrid`] over the cells its particles occupy,
//! counting-sorted by cell (x fastest), so the cells of one row form one contiguous index range: a
//! query visits 5 ranges per set in 2D and 25 in 3D. Periodic axes wrap cell indices and use the
//! minimum image.

use crate::dim::Dim;
use rayon::prelude::*;
use std::ops::Range;

/// Minimum-image convention on periodic axes.
#[derive(Clone, Copy, Debug)]
pub struct Periodic<D: Dim> {
    /// Period per axis; 0 on non-periodic axes.
    pub period: D::Vector,
    /// True when any axis is periodic.
    pub any: bool,
}

impl<D: Dim> Periodic<D> {
    /// No periodic axis.
    pub fn none() -> Self {
        Self { period: D::Vector::default(), any: false }
    }

    /// Shortest displacement `r` between two points under the periodic images.
    #[inline(always)]
    pub fn wrap(&self, mut r: D::Vector) -> D::Vector {
        if self.any {
            for i in 0..D::N {
                let l = D::get(self.period, i);
                if l > 0.0 {
                    let c = D::get(r, i);
                    D::set(&mut r, i, c - l * (c / l).round());
                }
            }
        }
        r
    }
}

/// The cell geometry shared by every set: origin, cell edge, periodic axes.
#[derive(Clone, Debug, Default)]
pub struct Lattice {
    /// Spatial dimension.
    pub dim: usize,
    /// Origin of cell (0, 0, 0) [m].
    pub origin: [f64; 3],
    /// Cell edge per axis [m].
    pub cell: [f64; 3],
    /// 1 / cell.
    pub inv_cell: [f64; 3],
    /// Which axes wrap.
    pub periodic: [bool; 3],
    /// Cells along each periodic axis (0 elsewhere).
    pub period_cells: [i64; 3],
    /// Cells a query reaches on each side (2 with half-support cells, 1 with full-support cells).
    pub reach: i64,
}

impl Lattice {
    /// The lattice for kernel support `support` over the domain `[lo, hi]` (the period on periodic axes).
    pub fn new<D: Dim>(support: f64, periodic: [bool; 3], lo: D::Vector, hi: D::Vector) -> Self {
        let short = (0..D::N).any(|i| periodic[i] && (D::get(hi, i) - D::get(lo, i)) < 5.0 * 0.5 * support);
        let reach = if short { 1 } else { 2 };
        let size = support / reach as f64;
        let mut l = Lattice { dim: D::N, reach, periodic, cell: [size; 3], ..Default::default() };
        for i in 0..3 {
            if i < D::N {
                l.origin[i] = D::get(lo, i);
                if periodic[i] {
                    let len = D::get(hi, i) - D::get(lo, i);
                    let n = ((len / size).floor() as i64).max(1);
                    l.period_cells[i] = n;
                    l.cell[i] = len / n as f64;
                }
            }
            l.inv_cell[i] = 1.0 / l.cell[i];
        }
        l
    }

    /// Cell coordinates of a point (wrapped into the period on periodic axes).
    #[inline(always)]
    pub fn cell_of<D: Dim>(&self, x: D::Vector) -> [i64; 3] {
        let mut c = [0i64; 3];
        for (i, ci) in c.iter_mut().enumerate().take(D::N) {
            let f = (D::get(x, i) - self.origin[i]) * self.inv_cell[i];
            // floor without a libm call (the portable x86-64 baseline has no rounding instruction).
            let t = f as i64;
            let f = t - ((t as f64) > f) as i64;
            *ci = if self.periodic[i] { f.rem_euclid(self.period_cells[i]) } else { f };
        }
        c
    }

    /// The cells along `axis` within reach of cell coordinate `c`, as at most two spans of local
    /// cell indices of a grid starting at `lo` with `n` cells (no cell twice).
    #[inline(always)]
    fn spans(&self, axis: usize, c: i64, lo: i64, n: usize) -> ([(i64, i64); 2], usize) {
        let r = self.reach;
        let n = n as i64;
        if !self.periodic[axis] {
            let (a, b) = ((c - r - lo).max(0), (c + r - lo).min(n - 1));
            return if a <= b { ([(a, b), (0, 0)], 1) } else { ([(0, 0); 2], 0) };
        }
        // Periodic axes: every grid spans the whole period (lo = 0).
        let p = self.period_cells[axis];
        if 2 * r + 1 >= p {
            return ([(0, p - 1), (0, 0)], 1);
        }
        let (s, e) = (c - r, c + r);
        if s < 0 {
            ([(s + p, p - 1), (0, e)], 2)
        } else if e >= p {
            ([(s, p - 1), (0, e - p)], 2)
        } else {
            ([(s, e), (0, 0)], 1)
        }
    }
}

/// The cells of one particle set: cell `k` of the set's box holds local particles
/// `start[k]..start[k+1]` (through `order` when the set is not stored sorted).
#[derive(Clone, Debug, Default)]
pub struct SetGrid {
    /// First cell of the box per axis.
    pub lo: [i64; 3],
    /// Cells per axis (1 on unused axes).
    pub n: [usize; 3],
    /// Prefix sums of the cell counts (length cells + 1).
    pub start: Vec<u32>,
    /// Local particle order by cell, for sets that keep their own order (bodies); `None` when the
    /// set itself is stored sorted by cell.
    pub order: Option<Vec<u32>>,
}

impl SetGrid {
    /// Build the grid of a set whose particles are at `x`, and return the local order that sorts
    /// them by cell (stable: particles of one cell keep their relative order).
    pub fn build<D: Dim>(lat: &Lattice, x: &[D::Vector]) -> (SetGrid, Vec<u32>) {
        let cells: Vec<[i64; 3]> = x.par_iter().map(|&p| lat.cell_of::<D>(p)).collect();
        let mut g = SetGrid { n: [1; 3], ..Default::default() };
        for a in 0..D::N {
            if lat.periodic[a] {
                g.lo[a] = 0;
                g.n[a] = lat.period_cells[a] as usize;
            } else if !cells.is_empty() {
                let (lo, hi) = cells.iter().fold((i64::MAX, i64::MIN), |(l, h), c| (l.min(c[a]), h.max(c[a])));
                g.lo[a] = lo;
                g.n[a] = (hi - lo + 1) as usize;
            }
        }
        let ncell = g.n[0] * g.n[1] * g.n[2];
        let lin: Vec<u32> = cells.par_iter().map(|c| g.linear(*c) as u32).collect();
        drop(cells);
        let mut count = vec![0u32; ncell + 1];
        for &c in &lin {
            count[c as usize + 1] += 1;
        }
        for c in 0..ncell {
            count[c + 1] += count[c];
        }
        let mut next = count.clone();
        let mut order = vec![0u32; x.len()];
        for (i, &c) in lin.iter().enumerate() {
            let slot = &mut next[c as usize];
            order[*slot as usize] = i as u32;
            *slot += 1;
        }
        g.start = count;
        (g, order)
    }

    #[inline(always)]
    fn linear(&self, c: [i64; 3]) -> usize {
        let l = [(c[0] - self.lo[0]) as usize, (c[1] - self.lo[1]) as usize, (c[2] - self.lo[2]) as usize];
        l[0] + self.n[0] * (l[1] + self.n[1] * l[2])
    }

    /// Call `f` with the storage index of each particle of the set (its storage starting at
    /// `base`) that may lie within one support of a point in cell `c`, through `order` when the
    /// set keeps its own order.
    pub fn for_each_index(&self, lat: &Lattice, c: [i64; 3], base: usize, mut f: impl FnMut(usize)) {
        self.for_each_range(lat, c, |range| match &self.order {
            None => (base + range.start..base + range.end).for_each(&mut f),
            Some(order) => order[range].iter().for_each(|&o| f(base + o as usize)),
        });
    }

    /// Call `f` with each range of local positions (into the set, or into `order`) that may hold a
    /// particle within one support of a point in cell `c`. Ranges never repeat a particle.
    #[inline(always)]
    pub fn for_each_range(&self, lat: &Lattice, c: [i64; 3], mut f: impl FnMut(Range<usize>)) {
        if self.start.len() < 2 {
            return;
        }
        let (xs, xk) = lat.spans(0, c[0], self.lo[0], self.n[0]);
        let (ys, yk) = if lat.dim >= 2 { lat.spans(1, c[1], self.lo[1], self.n[1]) } else { ([(0, 0), (0, 0)], 1) };
        let (zs, zk) = if lat.dim == 3 { lat.spans(2, c[2], self.lo[2], self.n[2]) } else { ([(0, 0), (0, 0)], 1) };
        for &(z0, z1) in &zs[..zk] {
            for z in z0..=z1 {
                for &(y0, y1) in &ys[..yk] {
                    for y in y0..=y1 {
                        let row = self.n[0] * (y as usize + self.n[1] * z as usize);
                        for &(x0, x1) in &xs[..xk] {
                            let a = self.start[row + x0 as usize] as usize;
                            let b = self.start[row + x1 as usize + 1] as usize;
                            if b > a {
                                f(a..b);
                            }
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::{D2, D3};

    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Two sets (one stored sorted by cell, one kept in its own order): every query finds exactly
    /// the brute-force neighbours in both.
    fn check<D: Dim>(n: usize, periodic: [bool; 3], seed: u64) {
        let mut rng = Lcg(seed);
        let lo = D::from_slice(&[0.0; 3]);
        let hi = D::from_slice(&[1.0, 0.8, 0.6]);
        let mut point = || D::from_slice(&[rng.next(), 0.8 * rng.next(), 0.6 * rng.next()]);
        let a: Vec<D::Vector> = (0..n).map(|_| point()).collect();
        let b: Vec<D::Vector> = (0..n / 3).map(|_| point()).collect();
        let support = 0.13;
        let per = Periodic::<D> {
            period: D::from_slice(&[
                if periodic[0] { 1.0 } else { 0.0 },
                if periodic[1] { 0.8 } else { 0.0 },
                if periodic[2] { 0.6 } else { 0.0 },
            ]),
            any: periodic.iter().any(|&p| p),
        };
        let lat = Lattice::new::<D>(support, periodic, lo, hi);
        let (ga, order_a) = SetGrid::build::<D>(&lat, &a);
        let sorted: Vec<D::Vector> = order_a.iter().map(|&i| a[i as usize]).collect();
        let (mut gb, order_b) = SetGrid::build::<D>(&lat, &b);
        gb.order = Some(order_b);
        for i in 0..n {
            let c = lat.cell_of::<D>(sorted[i]);
            let mut found_a = Vec::new();
            ga.for_each_range(&lat, c, |r| {
                for j in r {
                    if D::norm2(per.wrap(sorted[i] - sorted[j])) < support * support {
                        found_a.push(order_a[j]);
                    }
                }
            });
            let mut found_b = Vec::new();
            gb.for_each_range(&lat, c, |r| {
                for k in r {
                    let j = gb.order.as_ref().unwrap()[k] as usize;
                    if D::norm2(per.wrap(sorted[i] - b[j])) < support * support {
                        found_b.push(j as u32);
                    }
                }
            });
            for (found, pts) in [(&mut found_a, &a), (&mut found_b, &b)] {
                let len = found.len();
                found.sort_unstable();
                found.dedup();
                assert_eq!(found.len(), len, "a neighbour was visited twice");
                let brute: Vec<u32> = (0..pts.len())
                    .filter(|&j| D::norm2(per.wrap(sorted[i] - pts[j])) < support * support)
                    .map(|j| j as u32)
                    .collect();
                assert_eq!(*found, brute, "particle {i}");
            }
        }
    }

    #[test]
    fn same_neighbours_as_brute_force_2d() {
        check::<D2>(1500, [false, false, false], 1);
        check::<D2>(1500, [true, false, false], 2);
        check::<D2>(1500, [true, true, false], 3);
    }

    #[test]
    fn same_neighbours_as_brute_force_3d() {
        check::<D3>(3000, [false, false, false], 4);
        check::<D3>(3000, [true, false, true], 5);
        check::<D3>(3000, [true, true, true], 6);
    }
}
