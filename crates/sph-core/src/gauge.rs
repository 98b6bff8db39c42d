//! Gauges, sampled at every output frame into `gauges.csv`: the force of the fluid on a wall (a
//! `[[boundary]]`, optionally only its particles inside a box: one wall of a tank), and the
//! free-surface elevation along a vertical line (a wave gauge).
//!
//! Force: F = Σ_k m_k a_k over the wall's particles, a_k the reaction of the fluid's pair terms
//! on wall particle k (pressure and viscous terms for wall particles, the boundary force for
//! boundary force particles): the exact opposite of what the wall does to the fluid.
//! Elevation: the highest point of the line where the fluid's kernel sum Σ_j V_j W(x − x_j)
//! reaches ½ (the free surface of a kernel-smoothed fluid), found on steps of dx/4.

use crate::dim::Dim;
use crate::kernel::Kernel;
use crate::world::World;

/// What a gauge measures.
#[derive(Clone, Debug, PartialEq)]
pub enum GaugeKind {
    /// Force on the particles of set `set` inside `region` (all of them when `None`).
    Force {
        /// Index of the wall's particle set.
        set: usize,
        /// Box (lower, upper corner) selecting the wall's particles.
        region: Option<(Vec<f64>, Vec<f64>)>,
    },
    /// Free-surface elevation above the horizontal position `at` (x in 2D, (x, y) in 3D).
    Elevation {
        /// Horizontal position [m].
        at: Vec<f64>,
    },
}

/// A named gauge.
#[derive(Clone, Debug, PartialEq)]
pub struct Gauge {
    /// Column prefix in `gauges.csv`.
    pub name: String,
    /// What it measures.
    pub kind: GaugeKind,
}

impl Gauge {
    /// The `gauges.csv` columns of this gauge for dimension `dim`.
    pub fn columns(&self, dim: usize) -> Vec<String> {
        match self.kind {
            GaugeKind::Force { .. } => ["fx", "fy", "fz"].iter().take(dim).map(|c| format!("{}_{c}", self.name)).collect(),
            GaugeKind::Elevation { .. } => vec![format!("{}_elevation", self.name)],
        }
    }
}

/// The gauge's values at the current state (force components [N, per metre in 2D], or the
/// elevation [m]; NaN when no fluid reaches the gauge's line).
pub fn sample<D: Dim>(w: &World<D>, g: &Gauge) -> Vec<f64> {
    let ps = &w.particles;
    match &g.kind {
        GaugeKind::Force { set, region } => {
            let r = w.sets[*set].range.clone();
            let inside = |i: usize| {
                region.as_ref().is_none_or(|(lo, hi)| (0..D::N).all(|a| (lo[a]..=hi[a]).contains(&D::get(ps.x[i], a))))
            };
            let f = w.reduce.sum(r, |i| {
                let mut c = [0.0; 3];
                if inside(i) {
                    for (a, ca) in c.iter_mut().enumerate().take(D::N) {
                        *ca = ps.m[i] * D::get(ps.a[i], a);
                    }
                }
                c
            });
            f[..D::N].to_vec()
        }
        GaugeKind::Elevation { at } => {
            let k = w.physics.kernel.build(w.physics.h, D::N);
            let up = D::N - 1;
            let (lo, hi) = (D::get(w.domain.0, up), D::get(w.domain.1, up));
            let step = 0.25 * w.physics.dx;
            let colour = |z: f64| {
                let mut x = D::Vector::default();
                for (a, &c) in at.iter().enumerate() {
                    D::set(&mut x, a, c);
                }
                D::set(&mut x, up, z);
                let c = w.lattice.cell_of::<D>(x);
                let mut sum = 0.0;
                for f in w.fluid_sets() {
                    w.grids[f].for_each_index(&w.lattice, c, w.sets[f].range.start, |j| {
                        sum += ps.m[j] / ps.rho[j] * k.w(D::norm2(w.periodic.wrap(x - ps.x[j])).sqrt());
                    });
                }
                sum
            };
            let n = ((hi - lo) / step).ceil() as usize;
            let mut z = hi;
            let mut above = colour(z);
            for _ in 0..n {
                let below = colour(z - step);
                if below >= 0.5 && above < 0.5 {
                    return vec![z - step + step * (below - 0.5) / (below - above)];
                }
                z -= step;
                above = below;
            }
            vec![f64::NAN]
        }
    }
}
