//! Schemes own the time step. A scheme is built from the assembled physics and the particle sets
//! ([`wcsph::Wcsph`], `simulation.scheme = "wcsph"`), lists its stages for `sph check`, and
//! advances a [`World`] by one step; the world holds the state. A second scheme is a new file here
//! and one arm in the scene assembly's scheme choice; [`dfsph::Dfsph`] (`"dfsph"`) is the
//! divergence-free incompressible scheme.

pub mod dfsph;
pub mod pass;
pub mod stages;
pub mod tracers;
pub mod surface_tension;
pub mod wcsph;

use crate::dim::Dim;
use crate::error::StepError;
use crate::world::{DtLimit, World};
use std::fmt::Debug;

/// One stage of a step as `sph check` prints it: its name and what runs in it (terms with the
/// sets they act between).
#[derive(Clone, Debug, PartialEq)]
pub struct Stage {
    /// Stage name, e.g. `forces`.
    pub name: String,
    /// What runs in it, one entry per line.
    pub lines: Vec<String>,
}

/// A time-stepping scheme.
pub trait Scheme<D: Dim>: Send + Sync + Debug {
    /// Scene name of the scheme (`simulation.scheme`).
    fn name(&self) -> &'static str;
    /// The stages of a step, in order, generated from the assembled terms.
    fn stages(&self, w: &World<D>) -> Vec<Stage>;
    /// Evaluate everything the first step needs (forces, rates, extremes) at the initial state,
    /// or again after the state was changed from outside.
    fn initialise(&mut self, w: &mut World<D>);
    /// The largest step the current state allows, and which limit set it.
    fn max_dt(&self, w: &World<D>) -> (f64, DtLimit) {
        w.next_dt()
    }
    /// Advance by `dt`: the time, step count and extremes are updated and the guard has run.
    fn step(&mut self, w: &mut World<D>, dt: f64) -> Result<(), StepError>;
    /// Iterations and errors of an iterative scheme's pressure solves: the last step's and the
    /// run's means and maxima (`None` for explicit schemes).
    fn solver_stats(&self) -> Option<(dfsph::StepStats, dfsph::RunStats)> {
        None
    }
    /// Warnings about the steps taken so far (e.g. a solve that did not converge).
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }
    /// Put the scheme's state between steps (warm starts, statistics) into a checkpoint as
    /// `scheme/<name>`. Nothing by default: an explicit scheme keeps only scratch arrays, which
    /// every step rewrites before it reads them.
    fn save_state(&self, _s: &mut crate::snapshot::Snapshot) {}
    /// Restore what [`Scheme::save_state`] wrote into a world whose particle state was just
    /// restored, rebuilding anything derived from it.
    fn restore_state(&mut self, _w: &mut World<D>, _s: &crate::snapshot::Snapshot) -> Result<(), String> {
        Ok(())
    }
    /// A boxed copy.
    fn boxed(&self) -> Box<dyn Scheme<D>>;
}

impl<D: Dim> Clone for Box<dyn Scheme<D>> {
    fn clone(&self) -> Self {
        self.boxed()
    }
}
