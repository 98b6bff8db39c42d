//! Physics terms as small pieces a scheme composes: each pair term is one file, bound to a pair of
//! particle sets (destination ← source), and adds its sum over the neighbours that the shared walk
//! ([`crate::neighbours::pairs`]) collected. [`registry`] decides from the assembled physics which
//! terms act on which set pair; a term the scene does not name is never built, so it is in no list
//! and costs nothing.
//!
//! Why this avoids 2ⁿ compiled variants: terms are trait objects dispatched once per block of
//! destinations (not per pair), and only the walk is monomorphised (kernel × dimension ×
//! periodicity). Each term's inner loop is its own tight loop over the block's pairs.

pub mod artificial_viscosity;
pub mod boundary_force;
pub mod continuity;
pub mod density_diffusion;
pub mod laminar_viscosity;
pub mod pressure;
pub mod registry;

use crate::dim::Dim;
use crate::neighbours::Pairs;
use std::fmt::Debug;
use std::ops::Range;

/// Read-only particle state a pass's terms see (storage-wide arrays, indexed by storage index).
#[derive(Clone, Copy)]
pub struct State<'a, D: Dim> {
    /// Positions.
    pub x: &'a [D::Vector],
    /// Velocities (the predicted ones during a force evaluation).
    pub v: &'a [D::Vector],
    /// Densities.
    pub rho: &'a [f64],
    /// Masses.
    pub m: &'a [f64],
    /// P/ρ² per particle (forces pass; empty otherwise).
    pub pr2: &'a [f64],
    /// Volume m/ρ per particle (when a term needs it; empty otherwise).
    pub vol: &'a [f64],
    /// Mirrored velocity 2 v_wall − ṽ of wall and solid particles for no-slip viscous terms (empty
    /// when no term needs it).
    pub v_wall: &'a [D::Vector],
}

/// A pair term adding to output `O` (an acceleration `D::Vector` or a density rate `f64`) of the
/// destinations of a block, from one source set.
pub trait PairTerm<D: Dim, O>: Send + Sync + Debug {
    /// What `sph check` prints: the model and its constants.
    fn describe(&self) -> String;
    /// True when the term reads W (the walk then computes it).
    fn needs_w(&self) -> bool {
        false
    }
    /// Add the term's sum for destinations `dst` (storage indices, block order) over `pairs` to
    /// `out` (one entry per destination).
    fn add(&self, s: &State<'_, D>, dst: Range<usize>, pairs: &Pairs<D>, out: &mut [O]);
    /// A boxed copy.
    fn boxed(&self) -> Box<dyn PairTerm<D, O>>;
}

impl<D: Dim, O> Clone for Box<dyn PairTerm<D, O>> {
    fn clone(&self) -> Self {
        self.boxed()
    }
}

/// Which side of a pair a wall or solid particle is on, for terms that use its mirrored velocity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mirror {
    /// Neither: both particles move with the fluid.
    None,
    /// The source j is a wall or solid particle.
    Source,
    /// The destination i is (a body's reaction).
    Destination,
}
