//! The divergence-free scheme's state in a checkpoint (`scheme/...`): the warm starts κ·dt² and
//! κᵛ·dt (storage order, like the particle arrays), the lattice calibration, and the solver
//! statistics of the run so far (means, maxima, warnings). The neighbourhood is rebuilt from the
//! restored positions: the fluid was sorted into cells at those positions at the end of the last
//! step, so the (stable) sort leaves the order as it is and the rebuilt lists equal the saved ones.

use super::Dfsph;
use crate::diagnostics::{RunStats, StepStats};
use crate::dim::Dim;
use crate::snapshot::Snapshot;
use crate::world::World;

impl<D: Dim> Dfsph<D> {
    /// Put the state into `s`.
    pub(super) fn save(&self, s: &mut Snapshot) {
        // Every field named, no `..`: a new field does not compile until it is saved here or
        // marked as assembled from the scene / rebuilt each step (`_`).
        let Dfsph {
            settings: _,
            forces: _,
            wall_velocity: _,
            walls: _,
            vol: _,
            rho0: _,
            hood: _,
            kappa: _,
            kappa_v: _,
            v_wall: _,
            initialised: _,
            lattice_sum: _,
            gradient_norm: _,
            last: _,
            totals: _,
            sums: _,
            warnings: _,
            unconverged: _,
        } = self;
        s.put_f64("scheme/kappa", 1, self.kappa.clone());
        s.put_f64("scheme/kappa_v", 1, self.kappa_v.clone());
        s.put_f64("scheme/calibration", 1, vec![self.lattice_sum, self.gradient_norm]);
        let (l, t) = (self.last, self.totals);
        s.put_f64("scheme/last_step", 1, vec![l.density_iterations as f64, l.density_error, l.divergence_iterations as f64, l.divergence_error]);
        s.put_u64("scheme/run_counts", vec![
            t.steps,
            t.density_iterations_max as u64,
            t.divergence_iterations_max as u64,
            t.density_not_converged,
            t.divergence_not_converged,
            self.unconverged,
        ]);
        s.put_f64("scheme/run_values", 1, vec![
            t.density_iterations_mean,
            t.density_error_mean,
            t.density_error_max,
            t.divergence_iterations_mean,
            t.divergence_error_mean,
            t.divergence_error_max,
        ]);
        s.put_f64("scheme/sums", 1, self.sums.to_vec());
        s.put_text("scheme/warnings", self.warnings.clone());
    }

    /// Restore what [`Dfsph::save`] wrote and rebuild the neighbourhood.
    pub(super) fn restore(&mut self, w: &mut World<D>, s: &Snapshot) -> Result<(), String> {
        let n = w.len();
        self.kappa = s.f64_n("scheme/kappa", n)?.to_vec();
        self.kappa_v = s.f64_n("scheme/kappa_v", n)?.to_vec();
        let c = s.f64_n("scheme/calibration", 2)?;
        (self.lattice_sum, self.gradient_norm) = (c[0], c[1]);
        let l = s.f64_n("scheme/last_step", 4)?;
        self.last = StepStats { density_iterations: l[0] as usize, density_error: l[1], divergence_iterations: l[2] as usize, divergence_error: l[3] };
        let k = s.u64("scheme/run_counts")?;
        let v = s.f64_n("scheme/run_values", 6)?;
        if k.len() != 6 {
            return Err("checkpoint array 'scheme/run_counts' must have 6 values".into());
        }
        self.totals = RunStats {
            steps: k[0],
            density_iterations_max: k[1] as usize,
            divergence_iterations_max: k[2] as usize,
            density_not_converged: k[3],
            divergence_not_converged: k[4],
            density_iterations_mean: v[0],
            density_error_mean: v[1],
            density_error_max: v[2],
            divergence_iterations_mean: v[3],
            divergence_error_mean: v[4],
            divergence_error_max: v[5],
        };
        self.unconverged = k[5];
        let sums = s.f64_n("scheme/sums", 4)?;
        self.sums.copy_from_slice(sums);
        self.warnings = s.text("scheme/warnings")?.to_vec();
        self.initialised = true;
        self.neighbourhood(w);
        Ok(())
    }
}
