//! Scene files (TOML): the serde types, with units and defaults. `docs/scenes.md` is the
//! user-facing copy of this contract; every struct denies unknown keys.

mod assemble;
mod bodies;
mod dfsph;
mod geometry;
mod load;
mod quality;
mod validate;

pub use assemble::{build, Built};
pub use load::{blame_override, load_file, load_str, locate};
pub use dfsph::DfsphCfg;
pub use quality::{Preset, Quality};

use crate::equations::density_diffusion::DiffusionModel;
use crate::equations::viscosity::LaminarForm;
use crate::kernel::KernelKind;
use serde::{Deserialize, Serialize};

/// A whole scene.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Run-wide settings.
    pub simulation: SimulationCfg,
    /// Fluid materials (at least one).
    #[serde(default)]
    pub fluid: Vec<FluidCfg>,
    /// Regions filled with fluid particles at spacing dx (later fills replace earlier ones).
    #[serde(default)]
    pub fill: Vec<FillCfg>,
    /// Walls.
    #[serde(default)]
    pub boundary: Vec<BoundaryCfg>,
    /// Points sampled into `probes.csv`.
    #[serde(default)]
    pub probe: Vec<ProbeCfg>,
    /// Rigid bodies: free (moved by the fluid) or prescribed (moving on a motion law).
    #[serde(default)]
    pub body: Vec<BodyCfg>,
}

fn d_h_over_dx() -> f64 {
    1.3
}
fn d_cfl() -> f64 {
    0.2
}
fn d_max_density_error() -> f64 {
    0.1
}
fn d_gamma() -> f64 {
    7.0
}
fn d_beta() -> f64 {
    3.0
}
fn d_delta() -> f64 {
    0.1
}

/// `[simulation]`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SimulationCfg {
    /// 2 or 3.
    pub dimension: usize,
    /// Time-stepping scheme (default `wcsph`).
    #[serde(default)]
    pub scheme: SchemeKind,
    /// Preset filling in dx, h/dx, kernel and cfl where the scene omits them ([`quality`]).
    pub quality: Option<Quality>,
    /// Initial particle spacing [m].
    pub dx: f64,
    /// h/dx (default 1.3).
    #[serde(default = "d_h_over_dx")]
    pub h_over_dx: f64,
    /// Kernel (default `wendland_c2`).
    #[serde(default)]
    pub kernel: KernelKind,
    /// Simulated time to reach [s].
    pub end_time: f64,
    /// Time between output frames [s] (default end_time/50).
    pub output_interval: Option<f64>,
    /// Acoustic CFL factor (default 0.2).
    #[serde(default = "d_cfl")]
    pub cfl: f64,
    /// Fixed time step [s]; absent: adaptive.
    pub dt: Option<f64>,
    /// Stop after this many steps.
    pub max_steps: Option<u64>,
    /// Body force per unit mass [m/s²] (default zero).
    pub gravity: Option<Vec<f64>>,
    /// Periodic axes, one flag per dimension (default none). Needs `domain`.
    pub periodic: Option<Vec<bool>>,
    /// Domain box [m]; particles leaving it stop the run; periodic axes wrap at it.
    pub domain: Option<BoxCfg>,
    /// The guard stops the run when max |ρ/ρ₀ - 1| exceeds this (default 0.1).
    #[serde(default = "d_max_density_error")]
    pub max_density_error: f64,
    /// Laminar viscosity formula (default `laminar`).
    #[serde(default)]
    pub viscosity_form: LaminarForm,
    /// Monaghan artificial viscosity α (absent: off).
    pub artificial_viscosity: Option<f64>,
    /// δ-SPH density diffusion (absent: off).
    pub density_diffusion: Option<DiffusionCfg>,
    /// Particle shifting (absent: off).
    pub shifting: Option<ShiftingCfg>,
    /// Initial relaxation: velocities decay as exp(-t/time_scale) until `until` (absent: off).
    pub damping: Option<DampingCfg>,
    /// Solver settings of the divergence-free scheme (only with `scheme = "dfsph"`).
    pub dfsph: Option<DfsphCfg>,
}

/// `simulation.scheme`: what advances the state each step.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum SchemeKind {
    /// Weakly compressible SPH: Tait equation of state, continuity density, drift-kick-drift
    /// (Monaghan, "Applications of SPH to engineering fluid dynamics").
    #[default]
    Wcsph,
    /// Divergence-free SPH (Bender & Koschier 2015, 2017): summation density, a divergence-free and a
    /// constant-density pressure solve per step, time step from the particle speed.
    Dfsph,
}

/// `simulation.damping`: an initial relaxation phase (e.g. to settle a tank before measuring).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DampingCfg {
    /// End of the relaxation [s].
    pub until: f64,
    /// Velocity e-folding time [s] (default until/10).
    pub time_scale: Option<f64>,
}

fn d_shift() -> f64 {
    2.0
}

/// `simulation.shifting`: Lind et al. 2012 Fickian particle shifting.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ShiftingCfg {
    /// A in δr = -A h |v| dt ∇C (default 2).
    #[serde(default = "d_shift")]
    pub coefficient: f64,
}

/// `simulation.density_diffusion`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DiffusionCfg {
    /// `molteni2009` or `fourtakas2019`.
    pub model: DiffusionModel,
    /// δ (default 0.1).
    #[serde(default = "d_delta")]
    pub delta: f64,
}

/// `[[fluid]]`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FluidCfg {
    /// Name that fills refer to.
    pub name: String,
    /// Rest density ρ₀ [kg/m³].
    pub density: f64,
    /// Kinematic viscosity ν [m²/s] (default 0).
    #[serde(default)]
    pub viscosity: f64,
    /// Sound speed c₀ [m/s]; absent: 10 × reference_speed.
    pub sound_speed: Option<f64>,
    /// Largest expected flow speed [m/s]; absent: √(2 g H) from the fills.
    pub reference_speed: Option<f64>,
    /// Tait exponent γ (default 7).
    #[serde(default = "d_gamma")]
    pub gamma: f64,
    /// Background pressure added to the EOS [Pa] (default 0).
    #[serde(default)]
    pub background_pressure: f64,
}

/// An axis-aligned box.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BoxCfg {
    /// Lower corner [m].
    pub min: Vec<f64>,
    /// Upper corner [m].
    pub max: Vec<f64>,
}

/// A circle (2D) or sphere (3D).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CircleCfg {
    /// Centre [m].
    pub center: Vec<f64>,
    /// Radius [m].
    pub radius: f64,
}

/// `[[fill]]`: exactly one of `box`, `circle`, `sphere`, `polygon`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct FillCfg {
    /// Fluid name (default: the first fluid).
    pub fluid: Option<String>,
    /// Box region.
    #[serde(rename = "box")]
    pub box_: Option<BoxCfg>,
    /// Disc region (2D).
    pub circle: Option<CircleCfg>,
    /// Ball region (3D).
    pub sphere: Option<CircleCfg>,
    /// Polygon region (2D), vertices [m].
    pub polygon: Option<Vec<Vec<f64>>>,
    /// Initial velocity [m/s] (default zero): per component a number or an expression in x, y, z
    /// (and `pi`), e.g. `["-cos(2*pi*x)*sin(2*pi*y)", "sin(2*pi*x)*cos(2*pi*y)"]`.
    pub velocity: Option<Vec<Value>>,
    /// Initial pressure [Pa] (number or expression); the density follows from the EOS. Overrides
    /// `hydrostatic`.
    pub pressure: Option<Value>,
    /// Start in hydrostatic balance (default: true when gravity is set).
    pub hydrostatic: Option<bool>,
    /// Particle arrangement: `square` (default) or `hexagonal` (2D; same area per particle). A
    /// hexagonal packing is the stable arrangement of particles under pressure.
    #[serde(default)]
    pub lattice: Lattice,
}

/// Fill arrangement.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum Lattice {
    /// Square (cubic in 3D) lattice of spacing dx.
    #[default]
    Square,
    /// Hexagonal lattice (2D only).
    Hexagonal,
}

/// A number, or an expression of position `x`, `y`, `z` (constants `pi`, `e`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Value {
    /// A constant.
    Number(f64),
    /// An expression, e.g. `"0.5*sin(2*pi*x)"`.
    Expr(String),
}

impl Value {
    /// Compile into a function of position; errors carry the parser's message.
    pub fn compile(&self) -> Result<Box<dyn Fn(&[f64]) -> f64>, String> {
        use exmex::Express;
        match self {
            Value::Number(v) => {
                let v = *v;
                Ok(Box::new(move |_| v))
            }
            Value::Expr(s) => {
                // `pi` and `e` as whole words become exmex's PI and E.
                let mut text = String::new();
                let mut word = String::new();
                for c in s.chars().chain(std::iter::once(' ')) {
                    if c.is_alphanumeric() || c == '_' || (c == '.' && word.is_empty()) {
                        word.push(c);
                        continue;
                    }
                    text += match word.as_str() {
                        "pi" => "PI",
                        "e" => "E",
                        w => w,
                    };
                    word.clear();
                    text.push(c);
                }
                let ex = exmex::parse::<f64>(&text).map_err(|e| format!("cannot parse `{s}`: {e}"))?;
                let names: Vec<String> = ex.var_names().iter().map(|n| n.to_string()).collect();
                let mut slots = Vec::new();
                for n in &names {
                    match n.as_str() {
                        "x" => slots.push(0),
                        "y" => slots.push(1),
                        "z" => slots.push(2),
                        other => return Err(format!("unknown variable `{other}` in `{s}` (use x, y, z, pi)")),
                    }
                }
                Ok(Box::new(move |p: &[f64]| {
                    let args: Vec<f64> = slots.iter().map(|&k| p.get(k).copied().unwrap_or(0.0)).collect();
                    ex.eval(&args).unwrap_or(f64::NAN)
                }))
            }
        }
    }
}

/// Boundary models.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryModel {
    /// Monaghan & Kajtar 2009 boundary force particles (default).
    #[default]
    ForceParticles,
    /// Fixed wall particles in layers (dynamic boundary condition, Crespo et al. 2007): no-slip.
    DynamicParticles,
    /// Fixed wall particles in layers whose pressure is extrapolated from the fluid (generalised
    /// wall boundary condition, Adami, Hu & Adams 2012, JCP 231, 7057): no-slip with viscosity.
    #[serde(rename = "adami2012", alias = "wall_particles")]
    Adami2012,
}

impl BoundaryModel {
    /// True for the models built as layers of particles on the fluid's lattice.
    pub fn is_layered(self) -> bool {
        matches!(self, BoundaryModel::DynamicParticles | BoundaryModel::Adami2012)
    }
}

/// A triangle mesh file (3D): Wavefront OBJ (`v`/`f` lines) or ASCII STL.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MeshCfg {
    /// Path, relative to the scene file.
    pub file: String,
    /// Scale factor applied to the vertices (default 1).
    pub scale: Option<f64>,
    /// Offset added after scaling [m].
    pub offset: Option<Vec<f64>>,
}

/// `[[boundary]]`: exactly one of `box`, `polyline`, `circle`, `mesh`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct BoundaryCfg {
    /// Boundary model (default `force_particles`).
    #[serde(default)]
    pub model: BoundaryModel,
    /// Box walls (inner faces at min/max).
    #[serde(rename = "box")]
    pub box_: Option<BoxCfg>,
    /// Box sides left open: `left`, `right`, `bottom`, `top` (2D) and `back`, `front` (3D, z).
    #[serde(default)]
    pub open: Vec<String>,
    /// Polyline vertices [m] (2D).
    pub polyline: Option<Vec<Vec<f64>>>,
    /// Close the polyline (default false).
    #[serde(default)]
    pub closed: bool,
    /// Circle (2D).
    pub circle: Option<CircleCfg>,
    /// Triangle mesh (3D).
    pub mesh: Option<MeshCfg>,
    /// β: fluid spacing / boundary-particle spacing (force particles; default 3).
    #[serde(default = "d_beta")]
    pub beta: f64,
    /// K [m²/s²] (force particles; default max(|g|·H, (c₀/10)²), H = fluid height).
    pub stiffness: Option<f64>,
    /// Force particles: distance [m] by which they are set back behind the wall line (outward for
    /// boxes, inward for circles), so that resting fluid, which stands off boundary force particles,
    /// fills the box up to its wall. Default: the computed equilibrium stand-off minus dx/2 (boxes and
    /// circles); 0 for polylines and meshes.
    pub offset: Option<f64>,
    /// Layers of wall particles (dynamic particles; default: as many as the kernel support reaches,
    /// ⌈support/dx⌉, so fluid by the wall has its full neighbourhood: 3 at h = 1.3 dx for
    /// Wendland C2, 4 at h = 2 dx).
    #[serde(default)]
    pub layers: Option<usize>,
}

/// `[[probe]]`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ProbeCfg {
    /// Column label (default `probe<N>`).
    pub name: Option<String>,
    /// Position [m].
    pub position: Vec<f64>,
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
/// `box`, `polygon` (2D) or `sphere`, `box` (3D); free bodies give `density` or `mass`,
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
