//! The neighbour walk every pass shares: for a block of destination particles and one source set,
//! collect each pair within the kernel support with its separation r_ij = x_i − x_j (minimum
//! image), distance r and kernel factor fac = (dW/dr)/r (and W when a term asks for it). Terms
//! then read these per-pair values instead of recomputing them.

use super::grid::{Lattice, Periodic, SetGrid};
use crate::dim::Dim;
use crate::kernel::Kernel;
use std::ops::Range;

/// Pairs of a block of destinations with one source set (structure of arrays).
#[derive(Clone, Debug)]
pub struct Pairs<D: Dim> {
    /// Pairs of the k-th destination of the block are `first[k]..first[k + 1]`.
    pub first: Vec<u32>,
    /// Source particle (storage index).
    pub j: Vec<u32>,
    /// r_ij = x_i − x_j (minimum image on periodic axes).
    pub r_ij: Vec<D::Vector>,
    /// |r_ij|.
    pub r: Vec<f64>,
    /// (dW/dr)/r, so that ∇_i W_ij = fac · r_ij.
    pub fac: Vec<f64>,
    /// W(r), filled only when a term of the pass asks for it.
    pub w: Vec<f64>,
}

impl<D: Dim> Default for Pairs<D> {
    fn default() -> Self {
        Self { first: Vec::new(), j: Vec::new(), r_ij: Vec::new(), r: Vec::new(), fac: Vec::new(), w: Vec::new() }
    }
}

impl<D: Dim> Pairs<D> {
    /// The pair indices of the k-th destination of the block.
    #[inline(always)]
    pub fn of(&self, k: usize) -> Range<usize> {
        self.first[k] as usize..self.first[k + 1] as usize
    }

    fn clear(&mut self) {
        self.first.clear();
        self.j.clear();
        self.r_ij.clear();
        self.r.clear();
        self.fac.clear();
        self.w.clear();
    }
}

/// What the walk needs to know about the source set.
pub struct Source<'a> {
    /// First storage index of the set.
    pub base: usize,
    /// Its cell grid.
    pub grid: &'a SetGrid,
}

/// Fill `out` with the pairs of destinations `dst` (storage indices; positions `x`) with the source
/// set `src`, for kernel `k`. Pairs closer than 10⁻⁶ h (a particle with itself) are left out.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub fn collect<D: Dim, K: Kernel, const PERIODIC: bool>(
    k: &K,
    h: f64,
    lat: &Lattice,
    per: &Periodic<D>,
    x: &[D::Vector],
    dst: Range<usize>,
    src: &Source<'_>,
    with_w: bool,
    out: &mut Pairs<D>,
) {
    out.clear();
    out.first.push(0);
    let s2 = k.support() * k.support();
    let eps2 = 1e-12 * h * h;
    for i in dst {
        let xi = x[i];
        let c = lat.cell_of::<D>(xi);
        src.grid.for_each_range(lat, c, |range| {
            let push = |j: usize, out: &mut Pairs<D>| {
                let r_ij = if PERIODIC { per.wrap(xi - x[j]) } else { xi - x[j] };
                let r2 = D::norm2(r_ij);
                if r2 < s2 && r2 >= eps2 {
                    let r = r2.sqrt();
                    out.j.push(j as u32);
                    out.r_ij.push(r_ij);
                    out.r.push(r);
                    out.fac.push(k.fac(r));
                    if with_w {
                        out.w.push(k.w(r));
                    }
                }
            };
            match &src.grid.order {
                None => {
                    for j in (src.base + range.start)..(src.base + range.end) {
                        push(j, out);
                    }
                }
                Some(order) => {
                    for &o in &order[range] {
                        push(src.base + o as usize, out);
                    }
                }
            }
        });
        out.first.push(out.j.len() as u32);
    }
}
