//! Neighbour search shared by every pair term: a global [`Lattice`] of cells, one [`SetGrid`] per
//! particle set over the set's own cells, and the one neighbour walk ([`pairs::collect`]) that
//! computes each pair's separation, distance and kernel values once for all the terms of a pass.

pub mod grid;
pub mod pairs;

pub use grid::{Lattice, Periodic, SetGrid};
pub use pairs::Pairs;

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
