//! A world with the scheme that steps it, and the same for either dimension ([`AnyWorld`]).

use crate::dim::{Dim, D2, D3};
use crate::error::StepError;
use crate::scheme::{tracers, Scheme, Stage};
use crate::world::{DtLimit, World};
use std::ops::{Deref, DerefMut};

/// A world and its scheme. Dereferences to the [`World`] (the state).
#[derive(Clone, Debug)]
pub struct Model<D: Dim> {
    /// The state.
    pub world: World<D>,
    /// What advances it.
    pub scheme: Box<dyn Scheme<D>>,
}

impl<D: Dim> Deref for Model<D> {
    type Target = World<D>;
    fn deref(&self) -> &World<D> {
        &self.world
    }
}

impl<D: Dim> DerefMut for Model<D> {
    fn deref_mut(&mut self) -> &mut World<D> {
        &mut self.world
    }
}

impl<D: Dim> Model<D> {
    /// Pair a world with its scheme and evaluate the initial state.
    pub fn new(mut world: World<D>, mut scheme: Box<dyn Scheme<D>>) -> Self {
        scheme.initialise(&mut world);
        world.dt = scheme.max_dt(&world).0;
        Model { world, scheme }
    }

    /// The time step the next step will take before clipping to an output time, and its limit.
    pub fn next_dt(&self) -> (f64, DtLimit) {
        let (dt, limit) = self.scheme.max_dt(&self.world);
        match tracers::max_dt(&self.world) {
            Some(d) if d < dt && limit != DtLimit::Fixed => (d, DtLimit::Diffusion),
            _ => (dt, limit),
        }
    }

    /// Advance one step, no further than `t_stop`. Returns the step taken.
    pub fn step(&mut self, t_stop: f64) -> Result<f64, StepError> {
        let (mut dt, mut limit) = self.next_dt();
        let remaining = t_stop - self.world.time;
        if remaining > 0.0 && dt >= remaining * (1.0 - 1e-9) {
            dt = remaining;
            limit = DtLimit::Output;
        } else if remaining > 0.0 && dt > 0.5 * remaining {
            // Two nearly equal steps instead of a full one and a sliver.
            dt = 0.5 * remaining;
            limit = DtLimit::Output;
        }
        self.scheme.step(&mut self.world, dt)?;
        if tracers::active(&self.world) {
            tracers::step(&mut self.world, dt);
        }
        self.world.dt_limit = limit;
        Ok(dt)
    }

    /// One step of exactly `dt` [s], which may be negative: without dissipation (no viscosity,
    /// density diffusion or shifting; boundary-force bodies; no joint projection) steps of −dt
    /// retrace the path (drift–kick–drift is time-reversible), a check of the integrator.
    pub fn step_by(&mut self, dt: f64) -> Result<(), StepError> {
        self.scheme.step(&mut self.world, dt)?;
        if tracers::active(&self.world) {
            tracers::step(&mut self.world, dt);
        }
        self.world.dt_limit = DtLimit::Fixed;
        Ok(())
    }

    /// Re-sort and re-evaluate after the state was changed from outside.
    pub fn refresh(&mut self) {
        self.scheme.initialise(&mut self.world);
    }

    /// The assembled pipeline: the scheme's stages with their terms.
    pub fn stages(&self) -> Vec<Stage> {
        let mut out = self.scheme.stages(&self.world);
        let t = tracers::describe(&self.world);
        if !t.is_empty() {
            out.push(Stage { name: "tracers".into(), lines: t });
        }
        out
    }
}

/// A model in 2D or 3D.
#[derive(Clone, Debug)]
#[allow(missing_docs)]
pub enum AnyWorld {
    D2(Model<D2>),
    D3(Model<D3>),
}

/// Call `$body` with `$w` bound to the [`Model`] inside an [`AnyWorld`], whatever its dimension.
#[macro_export]
macro_rules! with_world {
    ($any:expr, |$w:ident| $body:expr) => {
        match $any {
            $crate::model::AnyWorld::D2($w) => $body,
            $crate::model::AnyWorld::D3($w) => $body,
        }
    };
}
