//! # sph-core
//!
//! A weakly compressible SPH engine after J.J. Monaghan, "Applications of SPH to engineering fluid
//! dynamics": kernel estimation, the continuity and momentum equations with a Tait equation of
//! state, laminar and artificial viscosity, density diffusion, Monaghan-Kajtar boundary force
//! particles, rigid and prescribed-motion bodies ([`body`]), and symplectic drift-kick-drift time
//! stepping. One source serves 2D and 3D ([`dim`]).
//!
//! "Monaghan eq. N" in the doc comments is equation N of J.J. Monaghan, *Applications of SPH to
//! engineering fluid dynamics*, the paper this engine follows; other papers are cited by author,
//! year and journal where they are used.
//!
//! A scene (TOML, [`scene`]) is assembled into a [`model::Model`]: a [`World`] (particle sets,
//! bodies, time) and the [`scheme`] that steps it. Only the terms the scene names are built
//! ([`terms::registry`]); each pass of a step walks the neighbours once ([`neighbours`]) for all
//! the terms bound to a pair of particle sets. `docs/architecture.md` describes the shape.

#![warn(missing_docs)]

pub mod body;
pub mod boundary;
pub mod checkpoint;
pub mod diagnostics;
pub mod dim;
pub mod equations;
pub mod gauge;
pub mod error;
pub mod io;
pub mod kernel;
pub mod model;
pub mod neighbours;
pub mod open_boundary;
pub mod particles;
pub mod penetration;
pub mod physics;
pub mod probe;
pub mod reduce;
pub mod render;
pub mod scene;
pub mod scheme;
pub mod simulation;
pub mod snapshot;
pub mod solid_mesh;
pub mod study;
pub mod terms;
pub mod tracer;
pub mod world;

pub use dim::{Dim, D2, D3};
pub use error::{Error, SceneError, StepError};
pub use io::Output;
pub use particles::Kind;
pub use io::{Frame, RunSummary};
pub use simulation::{PeakDensityError, Progress, Simulation, DENSITY_WARNING};
pub use world::World;
