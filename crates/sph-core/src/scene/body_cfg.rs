//! `[[body]]` tables: shapes, mass, motion and coupling of rigid bodies.

use super::{BoxCfg, CircleCfg, MeshCfg};
use serde::{Deserialize, Serialize};

fn d_beta() -> f64 {
    3.0
}

/// An ellipse (2D).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EllipseCfg {
    /// Centre [m].
    pub center: Vec<f64>,
    /// Semi-axes along x and y [m].
    pub semi_axes: Vec<f64>,
}

/// `[[body]]`: a rigid body, pressure-coupled through solid particles (the default) or made of
/// boundary force particles (`coupling = "boundary_force"`). Exactly one shape of `circle`, `ellipse`,
/// `box`, `polygon` (2D) or `sphere`, `box`, `mesh` (3D); free bodies give `density` or `mass`,
/// prescribed bodies give `motion`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct BodyCfg {
    /// Label in `bodies.csv` (default `body<N>`).
    pub name: Option<String>,
    /// Disc (2D).
    pub circle: Option<CircleCfg>,
    /// Ball (3D).
    pub sphere: Option<CircleCfg>,
    /// Ellipse (2D).
    pub ellipse: Option<EllipseCfg>,
    /// Axis-aligned box.
    #[serde(rename = "box")]
    pub box_: Option<BoxCfg>,
    /// Polygon vertices [m] (2D).
    pub polygon: Option<Vec<Vec<f64>>>,
    /// Closed triangle mesh (3D): volume, centre of mass and inertia from the mesh; the body frame
    /// is the mesh's principal axes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshCfg>,
    /// Body density [kg/m³]: mass and inertia from the shape.
    pub density: Option<f64>,
    /// Mass [kg] (per metre in 2D), instead of `density`.
    pub mass: Option<f64>,
    /// Moment(s) of inertia about the centre of mass [kg m²]: one number (2D, about z) or three
    /// principal moments (3D). Default: from the shape and the mass.
    pub inertia: Option<Numbers>,
    /// Initial velocity [m/s] (free bodies).
    pub velocity: Option<Vec<f64>>,
    /// Initial angular velocity [rad/s]: a number (2D) or 3 components (3D) (free bodies).
    pub angular_velocity: Option<Numbers>,
    /// Held at rest until this time [s] (free bodies; e.g. while the fluid settles).
    pub fixed_until: Option<f64>,
    /// Prescribed motion (kinematic body).
    pub motion: Option<MotionCfg>,
    /// Centre of a prescribed rotation [m] (default: the centre of mass).
    pub pivot: Option<Vec<f64>>,
    /// Axis of a prescribed rotation (3D; default z).
    pub axis: Option<Vec<f64>>,
    /// How body and fluid push on each other (default `pressure`).
    #[serde(default)]
    pub coupling: Coupling,
    /// β: fluid spacing / boundary-particle spacing (default 3; `boundary_force` coupling).
    #[serde(default = "d_beta")]
    pub beta: f64,
    /// K [m²/s²] of the boundary force (default as for `[[boundary]]`): the fluid force with the
    /// `boundary_force` coupling, the contact force with walls and other bodies with either.
    pub stiffness: Option<f64>,
    /// Inset of the particles below the true surface [m] (default: the computed equilibrium
    /// stand-off minus dx/2, as for boxes), so the fluid meets the body at its true surface.
    pub offset: Option<f64>,
}

/// `body.coupling`: how a rigid body and the fluid exert force on each other.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum Coupling {
    /// Solid particles filling the body's skin to the kernel's depth carry the pressure
    /// extrapolated from the fluid (Adami, Hu & Adams 2012); the body feels the reaction of their
    /// pressure and viscous force on the fluid (no-slip with laminar viscosity).
    #[default]
    Pressure,
    /// Boundary force particles on the surface (Monaghan & Kajtar 2009; Monaghan eq. 12): free-slip,
    /// the force a function of distance only.
    BoundaryForce,
}

/// `body.motion`: `type = "sinusoid" | "ramp" | "table"`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum MotionCfg {
    /// d(t) = A sin(2πt/T + φ) - A sin φ; angle likewise with `angle_amplitude`.
    Sinusoid {
        /// Displacement amplitude A [m] per axis (default zero).
        amplitude: Option<Vec<f64>>,
        /// Angle amplitude Θ [rad] (default 0).
        #[serde(default)]
        angle_amplitude: f64,
        /// Period T [s].
        period: f64,
        /// Phase φ [rad] (default 0).
        #[serde(default)]
        phase: f64,
    },
    /// Constant velocity and angular velocity from `start` to `end`, at rest outside.
    Ramp {
        /// Velocity [m/s] (default zero).
        velocity: Option<Vec<f64>>,
        /// Angular velocity [rad/s] (default 0).
        #[serde(default)]
        angular_velocity: f64,
        /// Start time [s] (default 0).
        #[serde(default)]
        start: f64,
        /// End time [s].
        end: f64,
    },
    /// Piecewise-linear displacement (and angle) through points in time.
    Table {
        /// Times [s], increasing.
        time: Vec<f64>,
        /// Displacement at each time [m] (default zero).
        displacement: Option<Vec<Vec<f64>>>,
        /// Angle at each time [rad] (default zero).
        angle: Option<Vec<f64>>,
    },
}

/// One number or a list of numbers.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Numbers {
    /// A single number.
    One(f64),
    /// Several numbers.
    Many(Vec<f64>),
}

impl Numbers {
    /// The numbers as a list.
    pub fn values(&self) -> Vec<f64> {
        match self {
            Numbers::One(v) => vec![*v],
            Numbers::Many(v) => v.clone(),
        }
    }
}
