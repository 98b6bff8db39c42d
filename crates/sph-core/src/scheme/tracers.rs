//! The tracer stage, after a scheme's step (any scheme): diffusion of every tracer with D > 0 over
//! the fluid ← fluid pairs ([`crate::terms::tracer_diffusion`]), one explicit Euler step
//! Cⁿ⁺¹ = Cⁿ + dt (dC/dt)(xⁿ⁺¹, Cⁿ), and the per-particle rest density from the new values when a
//! tracer sets it. The rate of a tracer is an output no pair-term list of a pass has (those add to
//! an acceleration or a density rate), so the stage runs its own walk (`neighbour_sums`) instead
//! of widening the passes' output type. A scene without diffusing tracers never runs it; its time
//! step limit is dt ≤ 0.1 h²/D ([`crate::tracer::DIFFUSION_DT`]).
//!
//! Advection needs no code: the values are per particle and travel with it through the re-sorts.

use super::stages::neighbour_sums;
use crate::dim::Dim;
use crate::kernel::Kernel;
use crate::particles::SetKind;
use crate::terms::tracer_diffusion::{lattice_calibration, TracerDiffusion};
use crate::tracer::{density_factor, max_diffusivity, sets_density, DIFFUSION_DT};
use crate::with_kernel;
use crate::world::World;
use rayon::prelude::*;

/// True when the stage has work: some tracer diffuses.
pub fn active<D: Dim>(w: &World<D>) -> bool {
    max_diffusivity(&w.physics.tracers) > 0.0
}

/// The diffusion step limit 0.1 h²/D_max, if some tracer diffuses.
pub fn max_dt<D: Dim>(w: &World<D>) -> Option<f64> {
    let d = max_diffusivity(&w.physics.tracers);
    (d > 0.0).then(|| DIFFUSION_DT * w.physics.h * w.physics.h / d)
}

/// What `sph check` prints for the stage (empty without tracers).
pub fn describe<D: Dim>(w: &World<D>) -> Vec<String> {
    let h = w.physics.h;
    let mut out: Vec<String> = w
        .physics
        .tracers
        .iter()
        .map(|t| if t.diffusivity > 0.0 { TracerDiffusion::new(t.diffusivity, h, calibration(w)).describe(&t.name) } else { format!("{}: advected (D = 0)", t.name) })
        .collect();
    if sets_density(&w.physics.tracers) {
        out.push("fluid: rest density ρ₀ = ρ₀,fluid (1 + Σ β C) per particle, used by the equation of state".into());
    }
    out
}

/// λ of the scene's kernel and lattice ([`lattice_calibration`]).
fn calibration<D: Dim>(w: &World<D>) -> f64 {
    let (kind, h) = (w.physics.kernel, w.physics.h);
    with_kernel!(kind, h, D::N, |k| lattice_calibration(&k, w.physics.dx, D::N, 0.01 * h * h))
}

/// Diffuse every tracer with D > 0 by one step `dt` and refresh the rest densities.
pub fn step<D: Dim>(w: &mut World<D>, dt: f64) {
    let (kind, h, per) = (w.physics.kernel, w.physics.h, w.periodic.any);
    with_kernel!(kind, h, D::N, |k| if per { diffuse::<D, _, true>(&k, w, dt) } else { diffuse::<D, _, false>(&k, w, dt) });
    rest_density(w);
}

fn diffuse<D: Dim, K: Kernel, const PERIODIC: bool>(k: &K, w: &mut World<D>, dt: f64) {
    let fluids: Vec<usize> = w.fluid_sets().collect();
    for t in 0..w.physics.tracers.len() {
        let d = w.physics.tracers[t].diffusivity;
        if d <= 0.0 {
            continue;
        }
        let term = TracerDiffusion::new(d, w.physics.h, lattice_calibration(k, w.physics.dx, D::N, 0.01 * w.physics.h * w.physics.h));
        // Every rate from the old values, then the update.
        let rates: Vec<(usize, Vec<f64>)> = fluids
            .iter()
            .map(|&f| {
                let (rho, m, c) = (&w.particles.rho, &w.particles.m, &w.particles.tracers[t]);
                let sums = neighbour_sums::<D, K, f64, PERIODIC>(k, &w.walk(), &w.particles.x, f, &fluids, |acc, i, j, _w, fac, r_ij| {
                    *acc += term.pair(rho[i], rho[j], m[j], c[i], c[j], D::norm2(r_ij).sqrt(), fac);
                });
                (f, sums)
            })
            .collect();
        for (f, sums) in rates {
            let r = w.sets[f].range.clone();
            let (c, rho) = (&mut w.particles.tracers[t][r.clone()], &w.particles.rho[r]);
            c.par_iter_mut().zip(sums.par_iter().zip(rho.par_iter())).with_min_len(1024).for_each(|(c, (s, rho))| *c += dt * s / rho);
        }
    }
}

/// ρ₀ᵢ = ρ₀,fluid (1 + Σ β C) of every fluid particle, when a tracer sets the density.
pub fn rest_density<D: Dim>(w: &mut World<D>) {
    if !sets_density(&w.physics.tracers) {
        return;
    }
    let tracers = &w.physics.tracers;
    for set in &w.sets {
        let SetKind::Fluid { fluid } = set.kind else { continue };
        let rho_f = w.physics.materials[fluid].eos.rho0;
        let vals = &w.particles.tracers;
        for i in set.range.clone() {
            w.particles.rho0[i] = rho_f * density_factor(tracers, |k| vals[k][i]);
        }
    }
}
