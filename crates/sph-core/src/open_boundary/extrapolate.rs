//! Buffer quantities extrapolated from the fluid: each buffer particle takes the value
//! interpolated at its ghost node, its mirror image across the boundary plane inside the fluid
//! (Tafuni, Domínguez, Vacondio & Crespo 2018, CMAME 342, 604, §3.1 and eq. 18). Tafuni et al.
//! correct the interpolation to first order (their eqs. 19–21) and extrapolate with the ghost's
//! gradient; this is the zeroth-order (Shepard) interpolation of their eq. 18 with the correction
//! left out, q_b = Σ_j q_j V_j W(x_g − x_j) / Σ_j V_j W(x_g − x_j), which imposes a zero normal
//! gradient at the plane. The sources j are the fluid particles outside every buffer.

use crate::dim::Dim;
use crate::kernel::Kernel;
use crate::neighbours::{Lattice, Periodic, SetGrid};
use crate::particles::Particles;
use rayon::prelude::*;
use std::ops::Range;

/// The fluid set a ghost node is interpolated from.
pub struct Sources<'a, D: Dim> {
    /// The particles.
    pub ps: &'a Particles<D>,
    /// The fluid set's storage range (stored sorted by cell, so `grid` indexes it directly).
    pub range: Range<usize>,
    /// Its grid.
    pub grid: &'a SetGrid,
    /// Cell geometry.
    pub lattice: &'a Lattice,
    /// Minimum image.
    pub periodic: &'a Periodic<D>,
    /// Per particle of the set: true when it may be a source (outside every buffer).
    pub source: &'a [bool],
}

/// Shepard sums at one point: (Σ V W, Σ ρ V W, Σ v V W).
fn sums<D: Dim, K: Kernel>(k: &K, s: &Sources<'_, D>, g: D::Vector) -> (f64, f64, D::Vector) {
    let s2 = k.support() * k.support();
    let (mut sw, mut sr, mut sv) = (0.0, 0.0, D::Vector::default());
    let base = s.range.start;
    s.grid.for_each_range(s.lattice, s.lattice.cell_of::<D>(g), |r| {
        for j in base + r.start..base + r.end {
            if !s.source[j - base] {
                continue;
            }
            let d = if s.periodic.any { s.periodic.wrap(g - s.ps.x[j]) } else { g - s.ps.x[j] };
            let r2 = D::norm2(d);
            if r2 >= s2 {
                continue;
            }
            let wv = k.w(r2.sqrt()) * s.ps.m[j] / s.ps.rho[j];
            sw += wv;
            sr += s.ps.rho[j] * wv;
            sv += s.ps.v[j] * wv;
        }
    });
    (sw, sr, sv)
}

/// Density and velocity interpolated at each ghost node, in the order given; `None` where the
/// ghost has too few fluid neighbours (Σ V W below `min_weight`), so the buffer particle keeps its
/// value.
pub fn at_ghosts<D: Dim, K: Kernel>(k: &K, s: &Sources<'_, D>, ghosts: &[D::Vector], min_weight: f64) -> Vec<Option<(f64, D::Vector)>> {
    ghosts
        .par_iter()
        .with_min_len(64)
        .map(|&g| {
            let (sw, sr, sv) = sums(k, s, g);
            (sw > min_weight).then(|| (sr / sw, sv * (1.0 / sw)))
        })
        .collect()
}
