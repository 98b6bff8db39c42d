//! Probes: Shepard-normalised SPH interpolation at fixed points (kernel estimation; Monaghan,
//! "Applications of SPH to engineering fluid dynamics", eq. 6),
//! A(r) ≈ Σ_b (m_b/ρ_b) A_b W(r - r_b) / Σ_b (m_b/ρ_b) W(r - r_b), over fluid particles.

use crate::dim::Dim;
use crate::kernel::Kernel;
use crate::world::World;

/// A named sampling point.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// Column label.
    pub name: String,
    /// Position [m] (dimension components).
    pub position: Vec<f64>,
}

/// Interpolated values at a point; `None` fields when no fluid particle is within reach.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sample {
    /// Pressure [Pa].
    pub pressure: Option<f64>,
    /// Density [kg/m³].
    pub density: Option<f64>,
    /// Velocity [m/s].
    pub velocity: Option<Vec<f64>>,
}

/// Sample the fluid at `x`.
pub fn sample<D: Dim>(w: &World<D>, x: D::Vector) -> Sample {
    let k = w.physics.kernel.build(w.physics.h, D::N);
    let ps = &w.particles;
    let (mut sw, mut sp, mut sr) = (0.0, 0.0, 0.0);
    let mut sv = D::Vector::default();
    let c = w.lattice.cell_of::<D>(x);
    for f in w.fluid_sets() {
        let base = w.sets[f].range.start;
        w.grids[f].for_each_range(&w.lattice, c, |range| {
            for j in (base + range.start)..(base + range.end) {
                let r = D::norm2(w.periodic.wrap(x - ps.x[j])).sqrt();
                let wv = k.w(r) * ps.m[j] / ps.rho[j];
                if wv > 0.0 {
                    sw += wv;
                    sp += wv * ps.p[j];
                    sr += wv * ps.rho[j];
                    sv += ps.v[j] * wv;
                }
            }
        });
    }
    if sw <= 0.0 {
        return Sample::default();
    }
    Sample { pressure: Some(sp / sw), density: Some(sr / sw), velocity: Some(D::to_vec(sv * (1.0 / sw))) }
}
