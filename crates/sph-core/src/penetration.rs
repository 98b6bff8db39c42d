//! Bodies passing into walls or into each other: the stability guard's contact check.
//!
//! The contact force between a free body and the walls or other bodies (Monaghan & Kajtar 2009,
//! `terms/boundary_force.rs`) grows as two solid particles approach, but it is finite: a fast or
//! heavy body can push through it. Two solid particles of different sets closer than
//! [`OVERLAP`] × dx are taken as interpenetrating (at rest in contact they sit about dx apart;
//! measured: a gate toppled onto a wall reached 0.07 dx at the default contact stiffness, and kept
//! ≥ 0.42 dx with `stiffness = 20`, validation/stability.md). Bodies joined by a joint overlap by
//! construction and are not checked against each other; skins neither.

use crate::body::Dynamics;
use crate::dim::Dim;
use crate::particles::SetKind;
use crate::world::World;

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

impl<D: Dim> World<D> {
    /// The closest approach of a free body's particle to a wall, boundary or unlinked body
    /// particle, when it is closer than `limit` [m]; `None` otherwise (or without free bodies).
    pub fn closest_contact(&self, limit: f64) -> Option<Approach> {
        let ps = &self.particles;
        let mut best: Option<Approach> = None;
        for (b, set) in self.sets.iter().enumerate() {
            let SetKind::Body { body, .. } = set.kind else { continue };
            if !matches!(self.bodies[body].dynamics, Dynamics::Free { .. }) {
                continue;
            }
            for (o, other) in self.sets.iter().enumerate() {
                let fixed = matches!(other.kind, SetKind::Wall { .. } | SetKind::SolidWall { .. } | SetKind::BoundaryForce { .. });
                let unlinked = match other.kind {
                    SetKind::Body { body: ob, .. } => ob != body && !self.physics.linked_bodies.iter().any(|&(p, q)| (p, q) == (body, ob) || (q, p) == (body, ob)),
                    _ => false,
                };
                if o == b || !(fixed || unlinked) {
                    continue;
                }
                let (grid, base) = (&self.grids[o], other.range.start);
                for i in set.range.clone() {
                    let c = self.lattice.cell_of::<D>(ps.x[i]);
                    grid.for_each_range(&self.lattice, c, |range| {
                        for p in range {
                            let j = base + grid.order.as_ref().map_or(p, |ord| ord[p] as usize);
                            let d = D::norm2(self.periodic.wrap(ps.x[i] - ps.x[j])).sqrt();
                            if d < limit && best.is_none_or(|a| d < a.distance) {
                                best = Some(Approach { body_particle: i, other_set: o, other_particle: j, distance: d });
                            }
                        }
                    });
                }
            }
        }
        best
    }
}
