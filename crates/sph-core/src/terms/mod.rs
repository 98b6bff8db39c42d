//! Physics terms as small pieces a scheme composes: each pair term is one file, bound to a pair of
//! particle sets (destination ← source), and adds its sum over the neighbours that the shared walk
//! ([`crate::neighbours::pairs`]) collected. [`registry`] decides from the assembled physics which
//! terms act on which set pair; a term the scene does not name is never built, so it is in no list
//! and costs nothing.
//!
//! Two kinds of term, and why neither needs 2ⁿ compiled variants:
//! - the *core* term of a binding ([`Core`]: pressure, continuity, boundary force — the one term a
//!   scheme always has for that pair of sets) is fused into the neighbour walk, which is
//!   monomorphised per kernel × dimension × periodicity × core term: a fixed, small set that does
//!   not grow with the optional terms;
//! - every *optional* term ([`PairTerm`]: viscosities, density diffusion, and what later issues
//!   add) is a trait object dispatched once per block of destinations, looping over the pairs the
//!   walk stored for it. A scene that names no optional term stores no pairs at all, so the walk is
//!   the same machine code as a build without optional terms;
//! - the optional terms nearly every scene names (the viscosities, density diffusion) also have an
//!   inline form ([`inline`]): when every optional term of a binding has one, the walk evaluates
//!   them pair by pair beside the core term and stores no pairs.

pub mod artificial_viscosity;
pub mod boundary_force;
pub mod continuity;
pub mod density_diffusion;
pub mod inline;
pub mod interface_repulsion;
pub mod laminar_viscosity;
pub mod multi_fluid_pressure;
pub mod pressure;
pub mod wall_pressure;
pub mod registry;
pub mod volume_continuity;
pub mod tracer_diffusion;

use crate::dim::Dim;
use crate::neighbours::Pairs;
pub use boundary_force::BoundaryForce;
pub use continuity::Continuity;
pub use inline::{ForceInline, Inlinable, Inline, RateInline};
pub use multi_fluid_pressure::MultiFluidPressure;
pub use pressure::Pressure;
pub use wall_pressure::{MultiFluidWallPressure, WallPressure};
pub use volume_continuity::VolumeContinuity;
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
    /// 1 for a particle that takes part in the fluid–wall pressure term, 0 for a dry wall particle
    /// (above the free surface, [`wall_pressure`]); empty outside the wcsph forces pass.
    pub wet: &'a [f64],
    /// Rest density ρ₀ per particle where a tracer sets it (a `[[tracer]]` that sets it, tracer.rs; the rates pass),
    /// else empty.
    pub rho0: &'a [f64],
}

/// A term fused into the neighbour walk: its pair contribution is inlined into the walk's loop.
pub trait FusedTerm<D: Dim, O>: Copy + Send + Sync + Debug {
    /// What `sph check` prints.
    fn describe(&self) -> String;
    /// Add the pair (i, j) to `acc`.
    #[allow(clippy::too_many_arguments)]
    fn pair(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, r: f64, fac: f64, acc: &mut O);
}

/// The core term of a force binding (the walk is compiled once per variant).
#[derive(Clone, Copy, Debug)]
pub enum ForceCore {
    /// Momentum pressure term.
    Pressure(Pressure),
    /// Momentum pressure term between fluid and `adami2012` wall particles (dry ones left out).
    WallPressure(WallPressure),
    /// Momentum pressure term for several fluids.
    MultiFluidPressure(MultiFluidPressure),
    /// Momentum pressure term for several fluids between fluid and `adami2012` wall particles (dry ones left out).
    MultiFluidWallPressure(MultiFluidWallPressure),
    /// Boundary force particles (fluid, reaction or contact).
    BoundaryForce(BoundaryForce),
}

/// The core term of a density-rate binding.
#[derive(Clone, Copy, Debug)]
pub enum RateCore {
    /// Continuity.
    Continuity(Continuity),
    /// Continuity in the volume form, for several fluids.
    VolumeContinuity(VolumeContinuity),
}

/// The empty fused term: a walk that only stores pairs for the optional terms.
#[derive(Clone, Copy, Debug, Default)]
pub struct Nothing;

impl<D: Dim, O> FusedTerm<D, O> for Nothing {
    fn describe(&self) -> String {
        String::new()
    }
    #[inline(always)]
    fn pair(&self, _s: &State<'_, D>, _i: usize, _j: usize, _r_ij: D::Vector, _r: f64, _fac: f64, _acc: &mut O) {}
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
    /// The term in the form the walk can evaluate inline ([`inline`]), if it has one.
    fn inline(&self) -> Option<Inlinable<D>> {
        None
    }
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
