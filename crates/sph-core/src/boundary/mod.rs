//! Boundaries: Monaghan-Kajtar boundary force particles and fixed (dynamic) wall particles, placed
//! along geometry from the scene.

pub mod force_particles;
pub mod geometry;
pub mod layers;
