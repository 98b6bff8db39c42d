//! Particle storage: one structure of arrays for every particle, partitioned into named
//! [`ParticleSet`]s (each fluid phase, each wall or boundary group, each body) that occupy
//! contiguous index ranges. Pair terms are bound to pairs of sets, so no inner loop asks what
//! kind a particle is.
//!
//! Moving fluid sets are re-ordered by neighbour cell every step (see [`crate::neighbours`]);
//! `id` is the stable global label (u64, independent of the index) that output uses to keep frames
//! comparable. Body sets keep their member order (a body finds its particles by position in its
//! set, not through an id map).

mod set;
pub mod snapshot;

pub use set::{Kind, ParticleSet, SetKind};

use crate::dim::Dim;
use rayon::prelude::*;
use std::ops::Range;

/// Structure-of-arrays particle state.
#[derive(Clone, Debug)]
pub struct Particles<D: Dim> {
    /// Position [m].
    pub x: Vec<D::Vector>,
    /// Velocity [m/s] (during a force evaluation: the predicted end-of-step velocity).
    pub v: Vec<D::Vector>,
    /// Density [kg/m³].
    pub rho: Vec<f64>,
    /// Pressure [Pa], from the equation of state (or extrapolated, for solid particles).
    pub p: Vec<f64>,
    /// Mass [kg].
    pub m: Vec<f64>,
    /// Stable global label.
    pub id: Vec<u64>,
    /// Acceleration [m/s²] from the last force evaluation (body particles: the reaction per unit
    /// particle mass that they pass to their body).
    pub a: Vec<D::Vector>,
    /// Density rate [kg/m³/s] from the last continuity evaluation.
    pub drho: Vec<f64>,
    /// Velocity at the start of the step (drift-kick-drift scratch; `v` then holds the prediction
    /// used by velocity-dependent terms).
    pub v_start: Vec<D::Vector>,
    /// Tracer values, one array per `[[tracer]]` in [`crate::physics::Physics::tracers`] order
    /// (every particle has an entry; only fluid particles carry a meaningful value). Empty
    /// without tracers.
    pub tracers: Vec<Vec<f64>>,
    /// Per-particle rest density ρ₀ [kg/m³] set by tracers with a density coefficient (see
    /// [`crate::tracer`]); empty otherwise, and then the fluid's ρ₀ applies.
    pub rho0: Vec<f64>,
    scratch_vec: Vec<D::Vector>,
    scratch_f64: Vec<f64>,
    scratch_u64: Vec<u64>,
}

impl<D: Dim> Default for Particles<D> {
    fn default() -> Self {
        Self {
            x: Vec::new(),
            v: Vec::new(),
            rho: Vec::new(),
            p: Vec::new(),
            m: Vec::new(),
            id: Vec::new(),
            a: Vec::new(),
            drho: Vec::new(),
            v_start: Vec::new(),
            tracers: Vec::new(),
            rho0: Vec::new(),
            scratch_vec: Vec::new(),
            scratch_f64: Vec::new(),
            scratch_u64: Vec::new(),
        }
    }
}

impl<D: Dim> Particles<D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Reserve room for `n` more particles in every array.
    pub fn reserve(&mut self, n: usize) {
        self.x.reserve_exact(n);
        self.v.reserve_exact(n);
        self.rho.reserve_exact(n);
        self.p.reserve_exact(n);
        self.m.reserve_exact(n);
        self.id.reserve_exact(n);
        self.a.reserve_exact(n);
        self.drho.reserve_exact(n);
        self.v_start.reserve_exact(n);
        for t in &mut self.tracers {
            t.reserve_exact(n);
        }
        if !self.rho0.is_empty() {
            self.rho0.reserve_exact(n);
        }
    }

    /// Append one particle with global label `id` (tracer values 0; rest density, if particles
    /// carry one, `rho`).
    pub fn push(&mut self, id: u64, x: D::Vector, v: D::Vector, rho: f64, m: f64) {
        self.id.push(id);
        self.x.push(x);
        self.v.push(v);
        self.rho.push(rho);
        self.p.push(0.0);
        self.m.push(m);
        self.a.push(D::Vector::default());
        self.drho.push(0.0);
        self.v_start.push(v);
        for t in &mut self.tracers {
            t.push(0.0);
        }
        if !self.rho0.is_empty() {
            self.rho0.push(rho);
        }
    }

    /// Re-order the particles of `range` by `order` (new position `range.start + k` takes old
    /// position `range.start + order[k]`). Accelerations and rates are not carried: they are
    /// recomputed right after a re-sort.
    pub fn permute(&mut self, range: Range<usize>, order: &[u32]) {
        debug_assert_eq!(order.len(), range.len());
        // Gather each array's slice into a reused scratch buffer and copy back: no allocation per
        // step (per-step allocations of this size fragment the heap and inflate RSS).
        fn gather<T: Copy + Send + Sync>(src: &mut [T], scratch: &mut Vec<T>, order: &[u32]) {
            scratch.clear();
            scratch.par_extend(order.par_iter().map(|&k| src[k as usize]));
            src.copy_from_slice(scratch);
        }
        let r = range;
        gather(&mut self.x[r.clone()], &mut self.scratch_vec, order);
        gather(&mut self.v[r.clone()], &mut self.scratch_vec, order);
        gather(&mut self.v_start[r.clone()], &mut self.scratch_vec, order);
        gather(&mut self.rho[r.clone()], &mut self.scratch_f64, order);
        gather(&mut self.m[r.clone()], &mut self.scratch_f64, order);
        for t in &mut self.tracers {
            gather(&mut t[r.clone()], &mut self.scratch_f64, order);
        }
        if !self.rho0.is_empty() {
            gather(&mut self.rho0[r.clone()], &mut self.scratch_f64, order);
        }
        gather(&mut self.id[r], &mut self.scratch_u64, order);
    }

    /// [`Particles::permute`] that also carries pressure, acceleration and density rate: for a
    /// re-sort between steps (open boundaries), after which the next step's first drift still
    /// reads them.
    pub fn permute_all(&mut self, range: Range<usize>, order: &[u32]) {
        self.permute(range.clone(), order);
        let gather = |src: &mut [f64], order: &[u32]| {
            let tmp: Vec<f64> = order.iter().map(|&k| src[k as usize]).collect();
            src.copy_from_slice(&tmp);
        };
        gather(&mut self.p[range.clone()], order);
        gather(&mut self.drho[range.clone()], order);
        let a = &mut self.a[range];
        let tmp: Vec<D::Vector> = order.iter().map(|&k| a[k as usize]).collect();
        a.copy_from_slice(&tmp);
    }

    /// Keep the particles of `range` whose `keep` flag (one per particle of the range) is set, in
    /// their order; the particles after the range move down. Ids are untouched (open boundaries).
    pub fn retain_in(&mut self, range: Range<usize>, keep: &[bool]) {
        debug_assert_eq!(keep.len(), range.len());
        fn retain<T: Copy>(a: &mut Vec<T>, range: &Range<usize>, keep: &[bool]) {
            let mut w = range.start;
            for r in range.clone() {
                if keep[r - range.start] {
                    a[w] = a[r];
                    w += 1;
                }
            }
            a.drain(w..range.end);
        }
        retain(&mut self.x, &range, keep);
        retain(&mut self.v, &range, keep);
        retain(&mut self.rho, &range, keep);
        retain(&mut self.p, &range, keep);
        retain(&mut self.m, &range, keep);
        retain(&mut self.id, &range, keep);
        retain(&mut self.a, &range, keep);
        retain(&mut self.drho, &range, keep);
        retain(&mut self.v_start, &range, keep);
        for t in &mut self.tracers {
            retain(t, &range, keep);
        }
        if !self.rho0.is_empty() {
            retain(&mut self.rho0, &range, keep);
        }
    }

    /// Insert particles `(id, x, v, ρ, m)` at storage index `at` (zero pressure, acceleration,
    /// density rate and tracers; rest density ρ); the particles from `at` on move up.
    pub fn insert_at(&mut self, at: usize, new: &[(u64, D::Vector, D::Vector, f64, f64)]) {
        let zero = D::Vector::default();
        self.id.splice(at..at, new.iter().map(|n| n.0));
        self.x.splice(at..at, new.iter().map(|n| n.1));
        self.v.splice(at..at, new.iter().map(|n| n.2));
        self.v_start.splice(at..at, new.iter().map(|n| n.2));
        self.rho.splice(at..at, new.iter().map(|n| n.3));
        self.m.splice(at..at, new.iter().map(|n| n.4));
        self.p.splice(at..at, new.iter().map(|_| 0.0));
        self.a.splice(at..at, new.iter().map(|_| zero));
        self.drho.splice(at..at, new.iter().map(|_| 0.0));
        for t in &mut self.tracers {
            t.splice(at..at, new.iter().map(|_| 0.0));
        }
        if !self.rho0.is_empty() {
            self.rho0.splice(at..at, new.iter().map(|n| n.3));
        }
    }

    /// Indices of the particles in ascending id order (the row order of output frames).
    pub fn id_order(&self) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.len()).collect();
        order.sort_unstable_by_key(|&i| self.id[i]);
        order
    }
}
