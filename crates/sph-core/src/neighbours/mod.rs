//! Neighbour search shared by every pair term: a global [`Lattice`] of cells, one [`SetGrid`] per
//! particle set over the set's own cells, and the per-pair values ([`pairs`]) that the one neighbour
//! walk of a pass ([`crate::scheme::pass::walk`]) computes once for all the terms bound to a pair of
//! particle sets.

pub mod grid;
pub mod pairs;

pub use grid::{Lattice, Periodic, SetGrid};
pub use pairs::{Pair, Pairs};

use crate::dim::Dim;
use crate::particles::ParticleSet;

/// Where a pass walks: the lattice, the sets with their grids, and the periodic images.
pub struct Walk<'a, D: Dim> {
    /// Cell geometry.
    pub lattice: &'a Lattice,
    /// Minimum image.
    pub periodic: &'a Periodic<D>,
    /// The sets.
    pub sets: &'a [ParticleSet],
    /// One grid per set.
    pub grids: &'a [SetGrid],
    /// Smoothing length [m].
    pub h: f64,
}
