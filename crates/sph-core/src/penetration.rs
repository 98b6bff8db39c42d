//! Bodies passing into walls or into each other: the stability guard's contact check.
//!
//! The contact force between a free body and the walls or other bodies (Monaghan & Kajtar 2009,
//! `terms/boundary_force.rs`) grows as two solid particles approach, but it is finite: a fast or
//! heavy body can push through it. Two solid particles of different sets closer than
//! [`OVERLAP`] × dx are taken as interpenetrating (at rest in contact they sit about dx apart;
//! measured: a gate toppled onto a wall reached 0.07 dx at the default contact stiffness, and kept
//! ≥ 0.42 dx with `stiffness = 20`, validation/stability.md). Which sets are checked against
//! which is the world's choice (`World::closest_contact`): bodies joined by a joint overlap by
//! construction and are not checked against each other; skins neither.

use crate::dim::Dim;
use crate::neighbours::{Lattice, Periodic, SetGrid};
use std::ops::Range;

/// Closest distance between solid particles of different sets, in particle spacings, below which
/// the guard stops the run.
pub const OVERLAP: f64 = 0.25;

/// The closest approach found: the body particle (storage index), the other set and its particle,
/// and their distance [m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Approach {
    /// Storage index of the free body's particle.
    pub body_particle: usize,
    /// Index of the other particle set.
    pub other_set: usize,
    /// Storage index of the other particle.
    pub other_particle: usize,
    /// Their distance [m].
    pub distance: f64,
}

/// The closest pair (particle i of `from`, particle j of the set whose grid is `grid` and whose
/// storage starts at `base`) nearer than `limit` [m] and than `best`; `best` is updated.
#[allow(clippy::too_many_arguments)]
pub fn closer<D: Dim>(lattice: &Lattice, periodic: &Periodic<D>, x: &[D::Vector], from: Range<usize>, grid: &SetGrid, base: usize, other_set: usize, limit: f64, best: &mut Option<Approach>) {
    for i in from {
        grid.for_each_index(lattice, lattice.cell_of::<D>(x[i]), base, |j| {
            let d = D::norm2(periodic.wrap(x[i] - x[j])).sqrt();
            if d < limit && best.is_none_or(|a| d < a.distance) {
                *best = Some(Approach { body_particle: i, other_set, other_particle: j, distance: d });
            }
        });
    }
}
