//! # sph-core
//!
//! A weakly compressible SPH engine after J.J. Monaghan, "Applications of SPH to engineering fluid
//! dynamics": kernel estimation, the continuity and momentum equations with a Tait equation of
//! state, laminar and artificial viscosity, density diffusion, Monaghan-Kajtar boundary force
//! particles, rigid and prescribed-motion bodies ([`body`]), and symplectic drift-kick-drift time
//! stepping. One source serves 2D and 3D ([`dim`]).
//!
//! A scene (TOML, [`scene`]) is assembled into a [`World`]: only the terms the scene names are
//! built ([`physics`]), and [`forces`] sums them in one neighbour pass per step.

#![warn(missing_docs)]

pub mod body;
pub mod boundary;
pub mod diagnostics;
pub mod dim;
pub mod equations;
pub mod error;
pub mod forces;
pub mod grid;
pub mod io;
pub mod kernel;
pub mod particles;
pub mod physics;
pub mod probe;
pub mod render;
pub mod scene;
pub mod simulation;
pub mod study;
pub mod world;

pub use dim::{Dim, D2, D3};
pub use error::{Error, SceneError, StepError};
pub use io::Output;
pub use particles::Kind;
pub use simulation::{Frame, PeakDensityError, Progress, RunSummary, Simulation, DENSITY_WARNING};
pub use world::World;
