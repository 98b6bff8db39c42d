//! The start state of `dynamic_particles` walls (fixed wall particles whose density follows the
//! continuity equation, Crespo et al. 2007): each wall particle within reach of the fluid starts
//! with the pressure the fluid around it implies, extrapolated with the hydrostatic term of Adami,
//! Hu & Adams (2012, eq. 27), p_w = (Σ_f p_f W_wf + g·Σ_f ρ_f r_wf W_wf) / Σ_f W_wf (at least the
//! background pressure: a wall above the free surface keeps its rest density), and the density its
//! equation of state gives for that pressure; its mass follows (fixed volume, as a fluid particle
//! built at a hydrostatic density). Left at rest density, the walls under a column of water push
//! back only with the fluid's own pressure term: a tank built at rest stirs at 1.4% of √(gH)
//! within 0.1 s (`cases/hydrostatic_2d.toml` without damping at h = 2 dx; tests/hydrostatic.rs).

use crate::dim::Dim;
use crate::particles::SetKind;
use crate::scheme::stages::{equation_of_state, extrapolation_sums};
use crate::world::World;

/// Put every `dynamic_particles` wall particle in reach of the fluid in hydrostatic balance with it.
pub fn hydrostatic<D: Dim>(w: &mut World<D>) {
    let walls: Vec<usize> = (0..w.sets.len()).filter(|&s| matches!(w.sets[s].kind, SetKind::Wall { .. })).collect();
    let fluids: Vec<usize> = w.fluid_sets().collect();
    if walls.is_empty() || fluids.is_empty() {
        return;
    }
    w.sort();
    equation_of_state(w);
    let g = w.physics.gravity.unwrap_or_default();
    let (kind, h, periodic) = (w.physics.kernel, w.physics.h, w.periodic.any);
    for s in walls {
        let SetKind::Wall { fluid } = w.sets[s].kind else { unreachable!("wall sets") };
        let eos = w.physics.materials[fluid].eos;
        let sums = crate::with_kernel!(kind, h, D::N, |k| if periodic {
            extrapolation_sums::<D, _, true>(&k, w, s, &fluids)
        } else {
            extrapolation_sums::<D, _, false>(&k, w, s, &fluids)
        });
        let ps = &mut w.particles;
        for (i, e) in w.sets[s].range.clone().zip(sums) {
            if e.sw > 0.0 {
                let pw = e.pressure::<D>(g).max(eos.background);
                let rho = eos.density(pw);
                ps.m[i] *= rho / ps.rho[i];
                ps.rho[i] = rho;
                ps.p[i] = pw;
            }
        }
    }
}
