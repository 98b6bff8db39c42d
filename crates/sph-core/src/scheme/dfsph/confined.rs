//! DFSPH for confined flows (no free surface): particle shifting after the advection.
//!
//! Projection schemes keep the density but not the isotropy of the particle distribution: in the
//! Taylor–Green vortex the particles cluster along the streamlines out of the hyperbolic points
//! and the flow decays too fast. Incompressible SPH needs shifting there (Xu, Stansby & Laurence
//! 2009, JCP 228, 6703; Lind et al. 2012, JCP 231, 1499); this is the shared Fickian shift of
//! `stages::shifting` (Lind et al. 2012 eq. 12 with Skillen et al. 2013's δr = −A h |v| dt ∇C),
//! applied to xⁿ⁺¹ before the neighbourhood of the next step is built, so the summation density
//! and the factor see the shifted particles. The signed solves (`negative_pressure`) are in the
//! solves themselves (`solvers::System::signed`).

use super::Dfsph;
use crate::dim::Dim;
use crate::scheme::stages;
use crate::with_kernel;
use crate::world::World;
use rayon::prelude::*;

impl<D: Dim> Dfsph<D> {
    /// Shift the fluid particles (if the scene names `simulation.shifting`) at their advected
    /// positions; sorts them into cells first, which the shift's neighbour walk needs.
    pub(super) fn shift(&mut self, w: &mut World<D>, dt: f64) {
        let Some(sh) = w.physics.shifting else { return };
        let n: usize = std::env::var("SPH_SHIFT_N").ok().and_then(|s| s.parse().ok()).unwrap_or(1);
        let sub = dt / n as f64;
        for _ in 0..n {
            self.sort(w);
            let (kind, h) = (w.physics.kernel, w.physics.h);
            let shift = with_kernel!(kind, h, D::N, |k| if w.periodic.any {
                stages::shifting::<D, _, true>(&k, w, sh.coefficient, sub)
            } else {
                stages::shifting::<D, _, false>(&k, w, sh.coefficient, sub)
            });
            w.particles.x.par_iter_mut().zip(shift.par_iter()).with_min_len(1024).for_each(|(x, s)| *x += *s);
        }
    }
}

impl<D: Dim> Dfsph<D> {
    /// The pressure systems are singular: signed κ and no wall particles, so a uniform κ exerts no
    /// force (a = −Σ V_j (κ_i + κ_j) ∇W_ij with Σ V_j ∇W_ij = 0 on a full support). A periodic box
    /// also holds a fixed volume, so the mean of the density source, 1 − mean ρ̂*, is not a
    /// compression the pressure can remove but the lattice sum of a disordered distribution:
    /// measured on the Taylor–Green vortex, the Jacobi iteration then stalled at that mean residual
    /// and, warm-started, drove a growing uniform (tensile) κ until the run blew up at t = 0.09.
    pub(super) fn singular(&self) -> bool {
        self.settings.negative_pressure && self.walls.is_empty()
    }
}

/// Subtract the mean: the source of a singular system is made compatible (its component along
/// the null space, the uniform κ, removed).
pub(super) fn remove_mean(v: &mut [f64]) {
    if v.is_empty() {
        return;
    }
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    v.iter_mut().for_each(|x| *x -= mean);
}

/// Subtract the mean of κ over the entries `idx` (the gauge of a singular system: κ of zero mean,
/// as the Taylor–Green pressure −¼(cos 4πx + cos 4πy)).
pub(super) fn remove_mean_at(idx: &[usize], kappa: &mut [f64], target: f64) {
    if idx.is_empty() {
        return;
    }
    let mean = idx.iter().map(|&i| kappa[i]).sum::<f64>() / idx.len() as f64 - target;
    idx.iter().for_each(|&i| kappa[i] -= mean);
}

/// Viscous step factor of DFSPH: dt ≤ this · h²/(2(d+2) ν). TODO measured.
pub(super) fn viscous_dt() -> f64 {
    std::env::var("SPH_VISC").ok().and_then(|s| s.parse().ok()).unwrap_or(crate::world::VISCOUS_DT)
}

/// Background κ of the density solve in a singular system. TODO
pub(super) fn background() -> f64 {
    std::env::var("SPH_KB").ok().and_then(|s| s.parse().ok()).unwrap_or(0.0)
}
