//! The body-dynamics hook of a step: between gathering the forces on the bodies and their kick, a
//! [`Constraints`] object may couple bodies (joints solved with Lagrange multipliers, springs)
//! before it kicks them. Without joints every body kicks on its own ([`Unconstrained`]).

use super::Body;
use glam::DVec3;
use std::fmt::Debug;

/// Kicks the bodies of a world after their forces are gathered, and corrects them after the drift.
pub trait Constraints: Send + Sync + Debug {
    /// One line for `sph check`.
    fn describe(&self) -> String;
    /// Kick every body by `dt` with its gathered force and torque plus gravity `g` (velocities
    /// scaled by `damp`, the optional initial relaxation); `t` is the time at the start of the step.
    fn kick(&mut self, bodies: &mut [Body], dt: f64, g: DVec3, damp: f64, t: f64) -> Result<(), String>;
    /// Called after the bodies' second drift (e.g. to project positions back onto the constraints).
    fn after_drift(&mut self, _bodies: &mut [Body], _t: f64) -> Result<(), String> {
        Ok(())
    }
    /// What each joint does now (none without joints), for `joints.csv` and `sim.joints`.
    fn joint_reports(&self, _bodies: &[Body], _t: f64) -> Vec<super::joints::JointReport> {
        Vec::new()
    }
    /// What each spring did at the last kick (none without springs).
    fn spring_reports(&self) -> Vec<super::joints::SpringReport> {
        Vec::new()
    }
    /// Put the hook's own state (beyond the bodies') into a checkpoint (nothing by default).
    fn save(&self, _s: &mut crate::snapshot::Snapshot) {}
    /// Restore what [`Constraints::save`] wrote.
    fn load(&mut self, _s: &crate::snapshot::Snapshot) -> Result<(), String> {
        Ok(())
    }
    /// The largest stable-and-accurate step of the hook's explicit springs and the spring or
    /// joint that sets it (None: no limit).
    fn max_dt(&self) -> Option<(f64, String)> {
        None
    }
    /// A boxed copy.
    fn boxed(&self) -> Box<dyn Constraints>;
}

impl Clone for Box<dyn Constraints> {
    fn clone(&self) -> Self {
        self.boxed()
    }
}

/// No joints: each body is kicked alone.
#[derive(Clone, Copy, Debug, Default)]
pub struct Unconstrained;

impl Constraints for Unconstrained {
    fn describe(&self) -> String {
        "bodies: each kicked alone (no joints)".into()
    }
    fn kick(&mut self, bodies: &mut [Body], dt: f64, g: DVec3, damp: f64, t: f64) -> Result<(), String> {
        for b in bodies {
            b.kick(dt, g, damp, t);
        }
        Ok(())
    }
    fn boxed(&self) -> Box<dyn Constraints> {
        Box::new(*self)
    }
}
