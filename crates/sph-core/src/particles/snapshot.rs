//! The particle storage in a checkpoint: every array of [`Particles`] under its own name
//! (`particles/<name>`), in storage order (the order the neighbour sums run in, so a resumed run
//! adds in the same order). A new per-particle array is one line in [`Particles::save`] and one in
//! [`Particles::load`]; the particle count is whatever the checkpoint holds (inlets may change it).

use super::Particles;
use crate::dim::Dim;
use crate::snapshot::Snapshot;

fn vectors<D: Dim>(a: &[D::Vector]) -> Vec<f64> {
    a.iter().flat_map(|&v| D::to_vec(v)).collect()
}

fn unvectors<D: Dim>(s: &Snapshot, name: &str, n: usize) -> Result<Vec<D::Vector>, String> {
    let v = s.f64_n(name, n * D::N)?;
    Ok(v.chunks_exact(D::N).map(D::from_slice).collect())
}

/// The names this storage writes (and the only ones it accepts back).
pub const ARRAYS: [&str; 9] = ["id", "position", "velocity", "density", "pressure", "mass", "acceleration", "density_rate", "velocity_start"];

impl<D: Dim> Particles<D> {
    /// Put every array into `s` as `particles/<name>`.
    pub fn save(&self, s: &mut Snapshot) {
        // Every field named, no `..`: a new array does not compile until it is saved here (and
        // loaded below) or marked as scratch.
        let Particles { x: _, v: _, rho: _, p: _, m: _, id: _, a: _, drho: _, v_start: _, scratch_vec: _, scratch_f64: _, scratch_u64: _, tracers: _, rho0: _ } = self;
        s.put_u64("particles/id", self.id.clone());
        s.put_f64("particles/position", D::N, vectors::<D>(&self.x));
        s.put_f64("particles/velocity", D::N, vectors::<D>(&self.v));
        s.put_f64("particles/density", 1, self.rho.clone());
        s.put_f64("particles/pressure", 1, self.p.clone());
        s.put_f64("particles/mass", 1, self.m.clone());
        s.put_f64("particles/acceleration", D::N, vectors::<D>(&self.a));
        s.put_f64("particles/density_rate", 1, self.drho.clone());
        s.put_f64("particles/velocity_start", D::N, vectors::<D>(&self.v_start));
        // Tracers by index (their names are the scene's, in `Physics::tracers` order); the
        // per-particle rest density only when a tracer sets it.
        for (k, t) in self.tracers.iter().enumerate() {
            s.put_f64(&format!("particles/tracer{k}"), 1, t.clone());
        }
        if !self.rho0.is_empty() {
            s.put_f64("particles/rest_density", 1, self.rho0.clone());
        }
    }

    /// Replace every array by the checkpoint's (same names as [`Particles::save`]; an array the
    /// checkpoint lacks, or one this build does not know, is an error).
    pub fn load(&mut self, s: &Snapshot) -> Result<(), String> {
        let tracer_names: Vec<String> = (0..self.tracers.len()).map(|k| format!("tracer{k}")).collect();
        let known = |n: &str| ARRAYS.contains(&n) || tracer_names.iter().any(|t| t == n) || (n == "rest_density" && !self.rho0.is_empty());
        if let Some(extra) = s.names_in("particles").into_iter().find(|n| !known(n)) {
            return Err(format!("the checkpoint has a particle array 'particles/{extra}' that this build does not know"));
        }
        let id = s.u64("particles/id")?.to_vec();
        let n = id.len();
        let scalars = |name: &str| s.f64_n(name, n).map(|v| v.to_vec());
        self.x = unvectors::<D>(s, "particles/position", n)?;
        self.v = unvectors::<D>(s, "particles/velocity", n)?;
        self.rho = scalars("particles/density")?;
        self.p = scalars("particles/pressure")?;
        self.m = scalars("particles/mass")?;
        self.a = unvectors::<D>(s, "particles/acceleration", n)?;
        self.drho = scalars("particles/density_rate")?;
        self.v_start = unvectors::<D>(s, "particles/velocity_start", n)?;
        for k in 0..self.tracers.len() {
            self.tracers[k] = scalars(&format!("particles/tracer{k}"))?;
        }
        if !self.rho0.is_empty() {
            self.rho0 = scalars("particles/rest_density")?;
        }
        self.id = id;
        Ok(())
    }
}
