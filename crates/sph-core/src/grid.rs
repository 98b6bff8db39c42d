//! Uniform cell grid for neighbour search, rebuilt every step.
//!
//! Cells are half a kernel support wide and a query reaches two cells each way (5 × 5 cells in 2D):
//! that tests 25h² of area for the π(2h)² = 12.6h² support circle, against 36h² for 3 × 3 cells of a
//! full support, so 30% fewer wasted candidates. (A periodic axis shorter than 5 half-cells falls
//! back to full-support cells.) Particles are counting-sorted by cell (x fastest), so the cells of one
//! row form one contiguous index range: a query visits 5 ranges in 2D and 25 in 3D, reading particles
//! that sit next to each other in memory. Periodic axes wrap cell indices and use the minimum image.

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

/// The cell grid: cell `c` holds sorted particles `start[c]..start[c+1]`.
#[derive(Clone, Debug, Default)]
pub struct Grid {
    /// Origin of the grid.
    pub origin: [f64; 3],
    /// Cell edge per axis (≥ support).
    pub cell: [f64; 3],
    /// Cells per axis (1 on unused axes).
    pub n: [usize; 3],
    /// Which axes wrap.
    pub periodic: [bool; 3],
    /// Cells a query reaches on each side (2 with half-support cells, 1 with full-support cells).
    pub reach: usize,
    /// Prefix sums of the cell counts (length cells + 1).
    pub start: Vec<u32>,
    /// Cell coordinates of each sorted particle.
    pub coords: Vec<[u32; 3]>,
}

impl Grid {
    /// Cell coordinates of a point, clamped into the grid.
    #[inline]
    pub fn coords_of<D: Dim>(&self, x: D::Vector) -> [u32; 3] {
        let mut c = [0u32; 3];
        for (i, ci) in c.iter_mut().enumerate().take(D::N) {
            let f = ((D::get(x, i) - self.origin[i]) / self.cell[i]).floor();
            *ci = (f.max(0.0) as usize).min(self.n[i] - 1) as u32;
        }
        c
    }

    #[inline]
    fn linear(&self, c: [u32; 3]) -> usize {
        c[0] as usize + self.n[0] * (c[1] as usize + self.n[1] * c[2] as usize)
    }

    /// Build the grid over `x` and return the order that sorts particles by cell.
    ///
    /// `lo`/`hi` bound the grid on periodic axes (the period); other axes use the particles' extent.
    pub fn build<D: Dim>(
        x: &[D::Vector],
        support: f64,
        periodic: [bool; 3],
        lo: D::Vector,
        hi: D::Vector,
    ) -> (Grid, Vec<u32>) {
        let (mut bmin, mut bmax) = x
            .par_iter()
            .fold(
                || (D::from_slice(&[f64::MAX; 3]), D::from_slice(&[f64::MIN; 3])),
                |(a, b), &p| (D::min(a, p), D::max(b, p)),
            )
            .reduce(
                || (D::from_slice(&[f64::MAX; 3]), D::from_slice(&[f64::MIN; 3])),
                |(a, b), (c, d)| (D::min(a, c), D::max(b, d)),
            );
        // Half-support cells unless a periodic axis is too short for a reach of two cells.
        let short = (0..D::N).any(|i| periodic[i] && (D::get(hi, i) - D::get(lo, i)) < 5.0 * 0.5 * support);
        let reach = if short { 1 } else { 2 };
        let size = support / reach as f64;
        let mut g = Grid { periodic, reach, n: [1; 3], cell: [size; 3], ..Default::default() };
        for i in 0..D::N {
            if periodic[i] {
                D::set(&mut bmin, i, D::get(lo, i));
                D::set(&mut bmax, i, D::get(hi, i));
                let l = D::get(hi, i) - D::get(lo, i);
                g.n[i] = ((l / size).floor() as usize).max(1);
                g.cell[i] = l / g.n[i] as f64;
            } else {
                let l = (D::get(bmax, i) - D::get(bmin, i)).max(0.0);
                g.n[i] = (l / size).floor() as usize + 1;
            }
            g.origin[i] = D::get(bmin, i);
        }
        let ncell = g.n[0] * g.n[1] * g.n[2];
        let mut count = vec![0u32; ncell + 1];
        let lin: Vec<u32> = x.par_iter().map(|&p| g.linear(g.coords_of::<D>(p)) as u32).collect();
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
        drop(lin);
        g.coords = order.par_iter().map(|&i| g.coords_of::<D>(x[i as usize])).collect();
        g.start = count;
        (g, order)
    }

    /// The cells along one axis that a query from cell `ci` reaches: either one contiguous span
    /// `[lo, hi]` or (periodic wrap) a list of single cells. Never repeats a cell.
    #[inline(always)]
    fn axis_cells(&self, axis: usize, ci: u32) -> ([i64; 5], usize, bool) {
        let n = self.n[axis] as i64;
        let (c, r) = (ci as i64, self.reach as i64);
        if n == 1 {
            ([0; 5], 1, false)
        } else if !self.periodic[axis] || (c >= r && c + r < n) {
            ([(c - r).max(0), (c + r).min(n - 1), 0, 0, 0], 2, true)
        } else if n >= 2 * r + 1 {
            let mut out = [0i64; 5];
            for (k, o) in (-r..=r).enumerate() {
                out[k] = (c + o).rem_euclid(n);
            }
            (out, (2 * r + 1) as usize, false)
        } else {
            let mut out = [0i64; 5];
            for (k, o) in out.iter_mut().enumerate().take(n as usize) {
                *o = k as i64;
            }
            (out, n as usize, false)
        }
    }

    /// Call `f` with each index range of sorted particles that may lie within one support of a point
    /// in cell `c`. Ranges never repeat a particle.
    #[inline(always)]
    pub fn for_each_range<D: Dim>(&self, c: [u32; 3], mut f: impl FnMut(Range<usize>)) {
        let expand = |(cells, k, span): ([i64; 5], usize, bool)| -> ([i64; 5], usize) {
            if span {
                let mut out = [0i64; 5];
                let mut m = 0;
                for v in cells[0]..=cells[1] {
                    out[m] = v;
                    m += 1;
                }
                (out, m)
            } else {
                (cells, k)
            }
        };
        let x = self.axis_cells(0, c[0]);
        let (ys, yk) = expand(self.axis_cells(1, c[1]));
        let (zs, zk) = if D::N == 3 { expand(self.axis_cells(2, c[2])) } else { ([0; 5], 1) };
        for &z in &zs[..zk] {
            for &y in &ys[..yk] {
                let row = self.n[0] * (y as usize + self.n[1] * z as usize);
                if x.2 {
                    let a = self.start[row + x.0[0] as usize] as usize;
                    let b = self.start[row + x.0[1] as usize + 1] as usize;
                    if b > a {
                        f(a..b);
                    }
                } else {
                    for &xc in &x.0[..x.1] {
                        let a = self.start[row + xc as usize] as usize;
                        let b = self.start[row + xc as usize + 1] as usize;
                        if b > a {
                            f(a..b);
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

    fn check<D: Dim>(n: usize, periodic: [bool; 3], seed: u64) {
        let mut rng = Lcg(seed);
        let lo = D::from_slice(&[0.0; 3]);
        let hi = D::from_slice(&[1.0, 0.8, 0.6]);
        let x: Vec<D::Vector> = (0..n)
            .map(|_| D::from_slice(&[rng.next(), 0.8 * rng.next(), 0.6 * rng.next()]))
            .collect();
        let support = 0.13;
        let per = Periodic::<D> {
            period: D::from_slice(&[
                if periodic[0] { 1.0 } else { 0.0 },
                if periodic[1] { 0.8 } else { 0.0 },
                if periodic[2] { 0.6 } else { 0.0 },
            ]),
            any: periodic.iter().any(|&p| p),
        };
        let (g, order) = Grid::build::<D>(&x, support, periodic, lo, hi);
        let sorted: Vec<D::Vector> = order.iter().map(|&i| x[i as usize]).collect();
        for i in 0..n {
            let mut found = Vec::new();
            g.for_each_range::<D>(g.coords[i], |r| {
                for j in r {
                    if D::norm2(per.wrap(sorted[i] - sorted[j])) < support * support {
                        found.push(order[j]);
                    }
                }
            });
            let mut brute: Vec<u32> = (0..n)
                .filter(|&j| D::norm2(per.wrap(sorted[i] - x[j])) < support * support)
                .map(|j| j as u32)
                .collect();
            let len = found.len();
            found.sort_unstable();
            found.dedup();
            assert_eq!(found.len(), len, "a neighbour was visited twice");
            brute.sort_unstable();
            assert_eq!(found, brute, "particle {i}");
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
