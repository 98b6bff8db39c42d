//! DFSPH for confined flows (no free surface, `simulation.dfsph.negative_pressure = true`): the
//! gauge of the singular pressure systems of a wall-less periodic box, particle shifting after the
//! advection with the velocity carried to the shifted position, and the viscous step factor.
//!
//! Projection schemes keep the density but not the isotropy of the particle distribution: in the
//! Taylor–Green vortex the particles cluster along the streamlines out of the hyperbolic points
//! (measured: without shifting the signed run blew up at t ≈ 0.12). Incompressible SPH needs
//! shifting there (Xu, Stansby & Laurence 2009, JCP 228, 6703; Lind et al. 2012, JCP 231, 1499);
//! this is the shared Fickian shift of `stages::shifting` (Lind et al. 2012 eq. 12 with Skillen
//! et al. 2013's δr = −A h |v| dt ∇C), applied to xⁿ⁺¹ before the neighbourhood of the next step
//! is built, so the summation density and the factor see the shifted particles.

use super::Dfsph;
use crate::dim::Dim;
use crate::kernel::Kernel;
use crate::scheme::stages;
use crate::with_kernel;
use crate::world::World;
use rayon::prelude::*;

/// Viscous step factor of DFSPH: dt ≤ VISCOUS_DT h²/(2(d+2) ν), below WCSPH's 0.35
/// (`world::VISCOUS_DT`): the explicit v* = v + dt a^np with the mirrored wall velocity blew up the
/// start-up Poiseuille flow (`cases/poiseuille_2d.toml`) within ~130 steps at 0.35 (the cross-channel
/// divergence grew ×1.2 a step from round-off); at 0.25 and 0.2 it runs to t = 0.225 s with the same
/// profile (0.51% of v0). Free-surface cases at their resolution are not limited by it (water,
/// h ~ mm: the limit is seconds).
pub(super) const VISCOUS_DT: f64 = 0.25;

/// Largest shift coefficient per sub-step, A |v|max dt_sub / h: the shift is an explicit diffusion
/// of the particle concentration with D = A h |v| dt, stable only for D/h² small. WCSPH's step
/// (acoustic) gives 0.37 on the Taylor–Green case with A = 20; the DFSPH step (viscous or speed
/// limited, 5 × longer) gives 1.9, which blew up at step 10. Measured at 0.19 (10 sub-steps): stable
/// to t = 1; A = 10 at 0.19 was not enough shifting (blew up at t ≈ 0.1).
const SHIFT_PER_SUBSTEP: f64 = 0.2;

impl<D: Dim> Dfsph<D> {
    /// Shift the fluid particles (if the scene names `simulation.shifting`) at their advected
    /// positions, in sub-steps of at most [`SHIFT_PER_SUBSTEP`]; each sorts the particles into
    /// cells first (the shift's neighbour walk needs it) and gives every shifted particle the
    /// velocity at its new position to first order ([`velocity_change`]).
    pub(super) fn shift(&mut self, w: &mut World<D>, dt: f64) {
        let Some(sh) = w.physics.shifting else { return };
        let (kind, h) = (w.physics.kernel, w.physics.h);
        let n = (sh.coefficient * w.extremes.v_max * dt / (SHIFT_PER_SUBSTEP * h)).ceil().clamp(1.0, 100.0) as usize;
        let sub = dt / n as f64;
        for _ in 0..n {
            self.sort(w);
            let shift = with_kernel!(kind, h, D::N, |k| if w.periodic.any {
                stages::shifting::<D, _, true>(&k, w, sh.coefficient, sub)
            } else {
                stages::shifting::<D, _, false>(&k, w, sh.coefficient, sub)
            });
            let dv = with_kernel!(kind, h, D::N, |k| if w.periodic.any {
                velocity_change::<D, _, true>(&k, w, &shift)
            } else {
                velocity_change::<D, _, false>(&k, w, &shift)
            });
            let ps = &mut w.particles;
            ps.v.par_iter_mut().zip(dv.par_iter()).with_min_len(1024).for_each(|(v, d)| *v += *d);
            ps.x.par_iter_mut().zip(shift.par_iter()).with_min_len(1024).for_each(|(x, s)| *x += *s);
        }
    }

    /// The pressure systems are singular: signed κ and no wall particles, so a uniform κ exerts no
    /// force (a = −Σ V_j (κ_i + κ_j) ∇W_ij with Σ V_j ∇W_ij = 0 on a full support). A periodic box
    /// also holds a fixed volume, so the mean of the density source, 1 − mean ρ̂*, is not a
    /// compression the pressure can remove but the lattice sum of a disordered distribution:
    /// measured on the Taylor–Green vortex, the Jacobi iteration then stalled at that mean residual
    /// and, warm-started, drove a growing uniform (tensile) κ until the run blew up at t = 0.09.
    /// A background κ (mean 0.5 or 1 m²/s² instead of 0) was measured too: decay rate −1.88 and
    /// −1.92 against −1.87, so none is kept.
    pub(super) fn singular(&self) -> bool {
        self.settings.negative_pressure && self.walls.is_empty()
    }
}

/// Subtract the mean: the source of a singular system made compatible (its component along the
/// null space, the uniform κ, removed).
pub(super) fn remove_mean(v: &mut [f64]) {
    if v.is_empty() {
        return;
    }
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    v.iter_mut().for_each(|x| *x -= mean);
}

/// Subtract the mean of κ over the entries `idx`: the gauge of a singular system, κ of zero mean
/// (as the Taylor–Green pressure −¼(cos 4πx + cos 4πy)).
pub(super) fn remove_mean_at(idx: &[usize], kappa: &mut [f64]) {
    if idx.is_empty() {
        return;
    }
    let mean = idx.iter().map(|&i| kappa[i]).sum::<f64>() / idx.len() as f64;
    idx.iter().for_each(|&i| kappa[i] -= mean);
}

/// The velocity a shifted particle takes at its new position, to first order (Xu, Stansby &
/// Laurence 2009; Lind et al. 2012, §3.2): δv_i = (δr_i·∇)v_i with the SPH gradient
/// ∇v_i = Σ_fluid V_j (v_j − v_i) ⊗ ∇_i W_ij. Measured on the Taylor–Green vortex: without it the
/// kinetic energy rose 3.5% over the first 0.1 time units (the exact flow loses 15%). One entry per
/// storage index (zero outside the fluid).
pub(super) fn velocity_change<D: Dim, K: Kernel, const PERIODIC: bool>(k: &K, w: &World<D>, shift: &[D::Vector]) -> Vec<D::Vector> {
    let mut out = vec![D::Vector::default(); w.len()];
    let fluids: Vec<usize> = w.fluid_sets().collect();
    let (v, m, rho) = (&w.particles.v, &w.particles.m, &w.particles.rho);
    for &f in &fluids {
        let sums = stages::neighbour_sums::<D, K, D::Vector, PERIODIC>(k, &w.walk(), &w.particles.x, f, &fluids, |acc, i, j, _wv, fac, r_ij| {
            *acc += (v[j] - v[i]) * (m[j] / rho[j] * fac * D::dot(shift[i], r_ij));
        });
        for (kk, i) in w.sets[f].range.clone().enumerate() {
            out[i] = sums[kk];
        }
    }
    out
}
