//! Whole-system diagnostics: energies, momentum, extremes (one row of `diagnostics.csv`).
//!
//! E = Σ m (½|v|² + e(ρ) - g·x) over fluid particles, with e(ρ) the Tait internal energy
//! (de = P/ρ² dρ). Without dissipation and walls, E is conserved to second order in dt.

use crate::dim::Dim;
use crate::particles::Kind;
use crate::world::World;
use rayon::prelude::*;
use serde::Serialize;

/// One diagnostics row.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct Diagnostics {
    /// Steps taken.
    pub step: u64,
    /// Simulated time [s].
    pub time: f64,
    /// Last time step [s].
    pub dt: f64,
    /// Fluid particles.
    pub n_fluid: usize,
    /// Σ ½ m |v|² [J] (per metre in 2D).
    pub kinetic: f64,
    /// Σ -m g·x [J].
    pub potential: f64,
    /// Σ m e(ρ) [J].
    pub internal: f64,
    /// kinetic + potential + internal [J].
    pub total: f64,
    /// Σ m v per axis [kg m/s] (z is 0 in 2D).
    pub momentum: [f64; 3],
    /// Largest fluid speed [m/s].
    pub max_speed: f64,
    /// Largest |ρ/ρ₀ - 1|.
    pub max_density_error: f64,
}

impl Diagnostics {
    /// CSV header matching [`Diagnostics::csv_row`].
    pub const CSV_HEADER: &'static str = "step,time,dt,n_fluid,kinetic,potential,internal,total,momentum_x,momentum_y,momentum_z,max_speed,max_density_error";

    /// This row as CSV.
    pub fn csv_row(&self) -> String {
        format!(
            "{},{:.9e},{:.6e},{},{:.9e},{:.9e},{:.9e},{:.12e},{:.9e},{:.9e},{:.9e},{:.6e},{:.6e}",
            self.step,
            self.time,
            self.dt,
            self.n_fluid,
            self.kinetic,
            self.potential,
            self.internal,
            self.total,
            self.momentum[0],
            self.momentum[1],
            self.momentum[2],
            self.max_speed,
            self.max_density_error
        )
    }
}

/// Measure the diagnostics of a world.
pub fn measure<D: Dim>(w: &World<D>) -> Diagnostics {
    let ps = &w.particles;
    let mats = &w.physics.materials;
    let g = w.physics.gravity.unwrap_or_default();
    #[derive(Default, Clone, Copy)]
    struct Acc {
        n: usize,
        ke: f64,
        pe: f64,
        ie: f64,
        mom: [f64; 3],
        vmax: f64,
        derr: f64,
    }
    let acc = (0..ps.len())
        .into_par_iter()
        .filter(|&i| ps.kind[i] == Kind::Fluid)
        .fold(Acc::default, |mut a, i| {
            let m = ps.m[i];
            let v = ps.v[i];
            let eos = &mats[ps.material[i] as usize].eos;
            let v2 = D::norm2(v);
            a.n += 1;
            a.ke += 0.5 * m * v2;
            a.pe -= m * D::dot(g, ps.x[i]);
            a.ie += m * eos.internal_energy(ps.rho[i]);
            for k in 0..D::N {
                a.mom[k] += m * D::get(v, k);
            }
            a.vmax = a.vmax.max(v2.sqrt());
            a.derr = a.derr.max((ps.rho[i] / eos.rho0 - 1.0).abs());
            a
        })
        .reduce(Acc::default, |a, b| Acc {
            n: a.n + b.n,
            ke: a.ke + b.ke,
            pe: a.pe + b.pe,
            ie: a.ie + b.ie,
            mom: [a.mom[0] + b.mom[0], a.mom[1] + b.mom[1], a.mom[2] + b.mom[2]],
            vmax: a.vmax.max(b.vmax),
            derr: a.derr.max(b.derr),
        });
    Diagnostics {
        step: w.steps,
        time: w.time,
        dt: w.dt,
        n_fluid: acc.n,
        kinetic: acc.ke,
        potential: acc.pe,
        internal: acc.ie,
        total: acc.ke + acc.pe + acc.ie,
        momentum: acc.mom,
        max_speed: acc.vmax,
        max_density_error: acc.derr,
    }
}
