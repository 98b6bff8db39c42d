//! Particle storage: structure of arrays, one entry per particle (fluid, wall and boundary alike).
//!
//! Particles are re-ordered by neighbour cell every step (see [`crate::grid`]); `id` is the stable
//! label that output uses to keep frames comparable.

use crate::dim::Dim;
use rayon::prelude::*;

/// What a particle is. Stored as `u8` in output (`kind` dataset).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Kind {
    /// A fluid particle: moves, carries density and pressure.
    Fluid = 0,
    /// A boundary force particle (Monaghan & Kajtar 2009): repels fluid, carries no pressure.
    Boundary = 1,
    /// A fixed wall particle (dynamic boundary condition, Crespo et al. 2007): evolves density and
    /// pressure like fluid but never moves; gives no-slip walls for viscous flow.
    Wall = 2,
    /// A boundary force particle on a rigid body (see [`crate::body`]): moves with the body and
    /// passes the reaction of its force on the fluid back to it.
    Body = 3,
    /// A solid particle of a rigid body with pressure coupling (Adami, Hu & Adams 2012): fills the
    /// body's skin to the kernel's depth, moves with the body, takes the pressure extrapolated from
    /// the fluid around it, and passes the reaction of its pressure force on the fluid to the body.
    Solid = 4,
}

impl Kind {
    /// Boundary force particles, fixed or on a body: they repel fluid and carry no pressure.
    #[inline(always)]
    pub fn is_force_particle(self) -> bool {
        matches!(self, Kind::Boundary | Kind::Body)
    }

    /// Particles of a rigid body, of either coupling.
    #[inline(always)]
    pub fn is_body(self) -> bool {
        matches!(self, Kind::Body | Kind::Solid)
    }
}

/// Structure-of-arrays particle state.
#[derive(Clone, Debug)]
pub struct Particles<D: Dim> {
    /// Position [m].
    pub x: Vec<D::Vector>,
    /// Velocity [m/s] (during a force evaluation: the predicted end-of-step velocity).
    pub v: Vec<D::Vector>,
    /// Density [kg/m³].
    pub rho: Vec<f64>,
    /// Pressure [Pa], from the equation of state.
    pub p: Vec<f64>,
    /// Mass [kg].
    pub m: Vec<f64>,
    /// Stable label, 0..N.
    pub id: Vec<u64>,
    /// Particle kind.
    pub kind: Vec<Kind>,
    /// Index into the scene's fluids (fluid and wall particles) or boundary groups (boundary and body particles).
    pub material: Vec<u16>,
    /// Acceleration [m/s²] from the last force evaluation.
    pub a: Vec<D::Vector>,
    /// Density rate [kg/m³/s] from the last force evaluation.
    pub drho: Vec<f64>,
    /// Velocity at the start of the step (drift-kick-drift scratch; `v` then holds the prediction
    /// used by velocity-dependent terms).
    pub v_start: Vec<D::Vector>,
    /// Reused buffers for [`Particles::permute`] (no allocation per step, so no heap fragmentation).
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
            kind: Vec::new(),
            material: Vec::new(),
            a: Vec::new(),
            drho: Vec::new(),
            v_start: Vec::new(),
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
        self.kind.reserve_exact(n);
        self.material.reserve_exact(n);
        self.a.reserve_exact(n);
        self.drho.reserve_exact(n);
        self.v_start.reserve_exact(n);
    }

    /// Append one particle; `id` is its index at insertion.
    pub fn push(&mut self, x: D::Vector, v: D::Vector, rho: f64, m: f64, kind: Kind, material: u16) {
        self.id.push(self.x.len() as u64);
        self.x.push(x);
        self.v.push(v);
        self.rho.push(rho);
        self.p.push(0.0);
        self.m.push(m);
        self.kind.push(kind);
        self.material.push(material);
        self.a.push(D::Vector::default());
        self.drho.push(0.0);
        self.v_start.push(v);
    }

    /// Count of particles of one kind.
    pub fn count(&self, kind: Kind) -> usize {
        self.kind.iter().filter(|&&k| k == kind).count()
    }

    /// Re-order every array by `order` (new index i takes old index `order[i]`). Accelerations are not
    /// carried: they are recomputed right after a re-sort.
    pub fn permute(&mut self, order: &[u32]) {
        // Gather each array into a reused scratch buffer and swap: one array at a time, and no
        // allocation per step (per-step allocations of this size fragment the heap and inflate RSS).
        fn gather<T: Copy + Send + Sync>(src: &mut Vec<T>, scratch: &mut Vec<T>, order: &[u32]) {
            scratch.clear();
            scratch.par_extend(order.par_iter().map(|&i| src[i as usize]));
            std::mem::swap(src, scratch);
        }
        gather(&mut self.x, &mut self.scratch_vec, order);
        gather(&mut self.v, &mut self.scratch_vec, order);
        gather(&mut self.v_start, &mut self.scratch_vec, order);
        gather(&mut self.rho, &mut self.scratch_f64, order);
        gather(&mut self.m, &mut self.scratch_f64, order);
        gather(&mut self.id, &mut self.scratch_u64, order);
        let kind: Vec<Kind> = order.iter().map(|&i| self.kind[i as usize]).collect();
        self.kind = kind;
        let material: Vec<u16> = order.iter().map(|&i| self.material[i as usize]).collect();
        self.material = material;
    }

    /// Fill `slot` (reused, no allocation once sized) so that `slot[id]` = current index.
    pub fn index_of_ids_into(&self, slot: &mut Vec<u32>) {
        slot.resize(self.len(), 0);
        for (i, &id) in self.id.iter().enumerate() {
            slot[id as usize] = i as u32;
        }
    }

    /// Index of each id: `slot[id] = current index`.
    pub fn index_of_ids(&self) -> Vec<usize> {
        let mut slot = vec![0usize; self.len()];
        for (i, &id) in self.id.iter().enumerate() {
            slot[id as usize] = i;
        }
        slot
    }
}
