//! The reported state of a rigid body (`bodies.csv`, HDF5 frames, Python).

use super::{Body, Dynamics};

/// The state of one rigid body (3 components; z is 0 in 2D).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BodyState {
    /// Scene name.
    pub name: String,
    /// `free` or `prescribed`.
    pub motion: &'static str,
    /// Mass [kg] (per metre in 2D; infinite for prescribed bodies).
    pub mass: f64,
    /// Centre of mass [m].
    pub position: [f64; 3],
    /// Velocity [m/s].
    pub velocity: [f64; 3],
    /// Rotation angle about z [rad].
    pub angle: f64,
    /// Orientation quaternion (w, x, y, z).
    pub orientation: [f64; 4],
    /// Angular velocity [rad/s].
    pub angular_velocity: [f64; 3],
    /// Force from the fluid and contacts, gravity excluded [N] (per metre in 2D).
    pub force: [f64; 3],
    /// Torque about the centre of mass [N m].
    pub torque: [f64; 3],
}


impl From<&Body> for BodyState {
    fn from(b: &Body) -> Self {
        BodyState {
            name: b.name.clone(),
            motion: match b.dynamics {
                Dynamics::Free { .. } => "free",
                Dynamics::Prescribed { .. } => "prescribed",
            },
            mass: b.mass(),
            position: b.position.to_array(),
            velocity: b.velocity.to_array(),
            angle: b.angle(),
            orientation: [b.orientation.w, b.orientation.x, b.orientation.y, b.orientation.z],
            angular_velocity: b.omega.to_array(),
            force: b.force.to_array(),
            torque: b.torque.to_array(),
        }
    }
}
