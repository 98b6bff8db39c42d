//! Particle sets: what a contiguous range of the storage is, and the output code of its kind.

use std::ops::Range;

/// The kind code of a particle in output (`kind` dataset) and in Python.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Kind {
    /// A fluid particle: moves, carries density and pressure.
    Fluid = 0,
    /// A boundary force particle (Monaghan & Kajtar 2009): repels fluid, carries no pressure.
    Boundary = 1,
    /// A fixed wall particle (dynamic boundary condition, Crespo et al. 2007): evolves density and
    /// pressure like fluid but never moves; gives no-slip walls for viscous flow.
    Wall = 2,
    /// A boundary force particle on a rigid body (see [`crate::body`]).
    Body = 3,
    /// A solid particle of a pressure-coupled rigid body (Adami, Hu & Adams 2012).
    Solid = 4,
    /// A skin particle between linked bodies: a spring-held point mass that meets the fluid as a
    /// solid particle (see [`crate::body::skin`]).
    Skin = 5,
}

/// What a set of particles is and how it takes part in a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetKind {
    /// One fluid phase; `fluid` indexes the scene's fluids.
    Fluid {
        /// Index of the fluid (its material) in [`crate::physics::Physics::materials`].
        fluid: usize,
    },
    /// Fixed wall particles (dynamic boundary condition) taking fluid `fluid`'s equation of state.
    Wall {
        /// Index of the fluid whose equation of state the wall's density follows.
        fluid: usize,
    },
    /// Fixed wall particles whose pressure is extrapolated from the fluid around them (generalised
    /// wall boundary of Adami, Hu & Adams 2012), taking fluid `fluid`'s equation of state.
    SolidWall {
        /// Index of the fluid whose equation of state gives the wall's density.
        fluid: usize,
        /// Free slip: no viscous term between the fluid and this wall (pressure only).
        slip: bool,
    },
    /// Fixed Monaghan-Kajtar boundary force particles of one boundary group.
    BoundaryForce {
        /// Index into [`crate::physics::Physics::boundary_groups`].
        group: usize,
    },
    /// The particles of one rigid body: solid particles (pressure coupling) or boundary force
    /// particles (`force_particles`).
    Body {
        /// Index of the body in the world's body list.
        body: usize,
        /// Index into [`crate::physics::Physics::boundary_groups`] (its contact strength).
        group: usize,
        /// True for the pressure coupling (solid particles), false for boundary force particles.
        solid: bool,
    },
    /// The skin particles of every `[[skin]]` (moving solid particles, [`crate::body::skin`]).
    Skin {
        /// Index into [`crate::physics::Physics::boundary_groups`].
        group: usize,
    },
}

/// A named set of particles: a contiguous index range of the storage.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleSet {
    /// Name shown by `sph check` (`water`, `boundary[0]`, `body cylinder`).
    pub name: String,
    /// What the set is.
    pub kind: SetKind,
    /// Its particles in the storage.
    pub range: Range<usize>,
    /// A fixed wall whose force from the fluid is measured (a force gauge names it): its
    /// particles then get the reaction of their pair terms each step.
    pub measured: bool,
}

impl ParticleSet {
    /// Output kind code.
    pub fn output_kind(&self) -> Kind {
        match self.kind {
            SetKind::Fluid { .. } => Kind::Fluid,
            SetKind::Wall { .. } | SetKind::SolidWall { .. } => Kind::Wall,
            SetKind::BoundaryForce { .. } => Kind::Boundary,
            SetKind::Body { solid: true, .. } => Kind::Solid,
            SetKind::Body { solid: false, .. } => Kind::Body,
            SetKind::Skin { .. } => Kind::Skin,
        }
    }

    /// Output `material` column: the fluid index (fluid and wall sets) or the boundary group.
    pub fn material(&self) -> u16 {
        match self.kind {
            SetKind::Fluid { fluid } | SetKind::Wall { fluid } | SetKind::SolidWall { fluid, .. } => fluid as u16,
            SetKind::BoundaryForce { group } | SetKind::Body { group, .. } | SetKind::Skin { group } => group as u16,
        }
    }

    /// True for fluid sets.
    pub fn is_fluid(&self) -> bool {
        matches!(self.kind, SetKind::Fluid { .. })
    }

    /// True when the set's particles carry a pressure that the fluid's pressure term sees (fluid,
    /// wall and solid particles; not boundary force particles).
    pub fn has_pressure(&self) -> bool {
        !matches!(self.kind, SetKind::BoundaryForce { .. } | SetKind::Body { solid: false, .. })
    }

    /// True for particles whose pressure is extrapolated from the fluid (solid walls, the solid
    /// particles of pressure-coupled bodies, skin particles).
    pub fn is_solid(&self) -> bool {
        matches!(self.kind, SetKind::SolidWall { .. } | SetKind::Body { solid: true, .. } | SetKind::Skin { .. })
    }

    /// True for `adami2012` wall particles (fixed, pressure extrapolated from the fluid), whose dry
    /// particles leave the fluid's pressure term ([`crate::terms::wall_pressure`]).
    pub fn is_fluid_facing_wall(&self) -> bool {
        matches!(self.kind, SetKind::SolidWall { .. })
    }

    /// True when the set moves every step and must be re-sorted into cells (fluid).
    pub fn is_sorted_each_step(&self) -> bool {
        self.is_fluid()
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.range.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.range.is_empty()
    }
}
