//! Whole-system diagnostics: energies, momentum, extremes (one row of `diagnostics.csv`).
//!
//! E = Σ m (½|v|² + e(ρ) - g·x) over fluid particles, with e(ρ) the Tait internal energy
//! (de = P/ρ² dρ). Without dissipation and walls, E is conserved to second order in dt.

use crate::dim::Dim;
use crate::particles::SetKind;
use crate::world::World;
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
    /// The pressure solves of the last step (iterative schemes only: `dfsph`).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub solver: Option<StepStats>,
}

/// Iterations and final errors of the two solves of one step.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct StepStats {
    /// Constant-density solve iterations.
    pub density_iterations: usize,
    /// Its final mean compression (fraction of ρ₀).
    pub density_error: f64,
    /// Divergence solve iterations.
    pub divergence_iterations: usize,
    /// Its final mean (Dρ̂/Dt)⁺ dt (fraction of ρ₀ per step).
    pub divergence_error: f64,
}

/// Means and maxima of [`StepStats`] over the steps taken (`run.json`).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct RunStats {
    /// Steps counted.
    pub steps: u64,
    /// Mean constant-density iterations.
    pub density_iterations_mean: f64,
    /// Largest constant-density iterations.
    pub density_iterations_max: usize,
    /// Mean final compression.
    pub density_error_mean: f64,
    /// Largest final compression.
    pub density_error_max: f64,
    /// Mean divergence iterations.
    pub divergence_iterations_mean: f64,
    /// Largest divergence iterations.
    pub divergence_iterations_max: usize,
    /// Mean final divergence error.
    pub divergence_error_mean: f64,
    /// Largest final divergence error.
    pub divergence_error_max: f64,
    /// Steps whose constant-density solve stopped at the iteration cap.
    pub density_not_converged: u64,
    /// Steps whose divergence solve stopped at the iteration cap.
    pub divergence_not_converged: u64,
}



impl Diagnostics {
    /// CSV header matching [`Diagnostics::csv_row`].
    pub const CSV_HEADER: &'static str = "step,time,dt,n_fluid,kinetic,potential,internal,total,momentum_x,momentum_y,momentum_z,max_speed,max_density_error";

    /// The CSV header of this row: [`Diagnostics::CSV_HEADER`], with the solver columns
    /// `density_iterations,density_error,divergence_iterations,divergence_error` when the scheme
    /// reports them.
    pub fn csv_header(&self) -> String {
        match self.solver {
            Some(_) => format!("{},density_iterations,density_error,divergence_iterations,divergence_error", Self::CSV_HEADER),
            None => Self::CSV_HEADER.to_string(),
        }
    }

    /// This row as CSV.
    pub fn csv_row(&self) -> String {
        let mut row = format!(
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
        );
        if let Some(s) = self.solver {
            row += &format!(",{},{:.6e},{},{:.6e}", s.density_iterations, s.density_error, s.divergence_iterations, s.divergence_error);
        }
        row
    }
}

/// Measure the diagnostics of a world (sums in a fixed order: the same on any thread count).
pub fn measure<D: Dim>(w: &World<D>) -> Diagnostics {
    let ps = &w.particles;
    let g = w.physics.gravity.unwrap_or_default();
    let (mut n, mut sums, mut vmax, mut derr) = (0, [0.0; 6], 0.0f64, 0.0f64);
    for k in w.fluid_sets() {
        let SetKind::Fluid { fluid } = w.sets[k].kind else { continue };
        let eos = w.physics.materials[fluid].eos;
        let range = w.sets[k].range.clone();
        n += range.len();
        let s = w.reduce.sum(range.clone(), |i| {
            let (m, v) = (ps.m[i], ps.v[i]);
            let mut mom = [0.0; 3];
            for (a, c) in mom.iter_mut().enumerate().take(D::N) {
                *c = m * D::get(v, a);
            }
            [0.5 * m * D::norm2(v), -m * D::dot(g, ps.x[i]), m * eos.internal_energy(ps.rho[i]), mom[0], mom[1], mom[2]]
        });
        for (t, x) in sums.iter_mut().zip(s) {
            *t += x;
        }
        // Tracers may set each particle's rest density.
        let rho0 = |i: usize| if ps.rho0.is_empty() { eos.rho0 } else { ps.rho0[i] };
        let [v, d] = w.reduce.max_n(range, |i| [D::norm2(ps.v[i]).sqrt(), (ps.rho[i] / rho0(i) - 1.0).abs()]);
        vmax = vmax.max(v);
        derr = derr.max(d);
    }
    let [ke, pe, ie, mx, my, mz] = sums;
    Diagnostics {
        step: w.steps,
        time: w.time,
        dt: w.dt,
        n_fluid: n,
        kinetic: ke,
        potential: pe,
        internal: ie,
        total: ke + pe + ie,
        momentum: [mx, my, mz],
        max_speed: vmax,
        max_density_error: derr,
        solver: None,
    }
}
