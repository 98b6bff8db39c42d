//! Scene files (TOML): the serde types, with units and defaults. `docs/scenes.md` is the
//! user-facing copy of this contract; every struct denies unknown keys.

mod assemble;
mod bodies;
mod body_cfg;
mod dfsph;
mod gauges;
mod geometry;
mod joints;
mod load;
mod multi_fluid;
mod open;
mod quality;
mod skin;
mod tracers;
mod surface_tension;
mod validate;
mod value;
mod wall_start;
mod walls;

pub use assemble::{build, Built};
pub use load::{blame_override, load_file, load_str, locate};
pub use body_cfg::{BodyCfg, Coupling, EllipseCfg, MotionCfg, Numbers};
pub use dfsph::DfsphCfg;
pub use joints::{GaitCfg, JointCfg, JointType, SpringCfg};
pub use quality::{Preset, Quality};
pub use skin::SkinCfg;
pub use tracers::TracerCfg;
pub use surface_tension::SurfaceTensionCfg;
pub use value::Value;
pub use open::{InletCfg, OutletCfg, PressureCfg, VelocityCfg};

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
    /// Gauges sampled into `gauges.csv`: wall forces and free-surface elevations.
    #[serde(default)]
    pub gauge: Vec<GaugeCfg>,
    /// Rigid bodies: free (moved by the fluid) or prescribed (moving on a motion law).
    #[serde(default)]
    pub body: Vec<BodyCfg>,
    /// Joints between bodies or a body and the world (2D; `docs/scenes.md`, joints).
    #[serde(default)]
    pub joint: Vec<JointCfg>,
    /// Springs and dampers between body points or a body point and a world point (2D).
    #[serde(default)]
    pub spring: Vec<SpringCfg>,
    /// Elastic skins over chains of bodies (2D; `docs/scenes.md`, skin).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub skin: Vec<SkinCfg>,
    /// Open boundaries where fluid enters ([`crate::open_boundary`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub inlet: Vec<InletCfg>,
    /// Open boundaries where fluid leaves.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub outlet: Vec<OutletCfg>,
    /// Scalar tracers carried by the fluid (salinity, temperature, dye).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tracer: Vec<TracerCfg>,
    /// Surface tension between pairs of fluids (absent: none).
    #[serde(default)]
    pub surface_tension: Vec<SurfaceTensionCfg>,
}

fn d_h_over_dx() -> f64 {
    1.3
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
    /// Time between rows of the time series (diagnostics, probes, gauges, bodies, joints,
    /// springs) [s] (default: the output interval, one row per frame).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_interval: Option<f64>,
    /// Acoustic CFL factor of wcsph; absent: [`DEFAULT_CFL`].
    #[serde(default)]
    pub cfl: Option<f64>,
    /// Fixed time step [s]; absent: adaptive.
    pub dt: Option<f64>,
    /// Project the bodies back onto their joints after every step (default true). Off, the step is
    /// exactly time-reversible without dissipation and the joint gap drifts at O(dt²) (bounded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_projection: Option<bool>,
    /// Stop after this many steps.
    pub max_steps: Option<u64>,
    /// Time between checkpoints [s] (absent: a checkpoint only when the run stops).
    pub checkpoint_interval: Option<f64>,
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
    /// ε of the repulsion between particles of different fluids (Monaghan & Rafiee 2013; default
    /// 0.08 when the fills use several fluids; 0 turns it off).
    pub interface_repulsion: Option<f64>,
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

/// wcsph's acoustic CFL factor (dt = cfl·h/(c + |v|max)) when a scene names none: 0.4, the largest
/// that keeps every validation case's error (validation/studies/*_cfl: Taylor-Green loses accuracy
/// above 0.4 — 1.2% at 0.4, 13.7% at 0.6 — while the dam-break front and the hydrostatic tank are
/// unchanged up to 1.0). dfsph has its own factor, `simulation.dfsph.cfl`.
pub const DEFAULT_CFL: f64 = 0.4;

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
    /// The inside of a closed triangle mesh (3D).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshCfg>,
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
    /// Initial tracer values by `[[tracer]]` name (default 0 for each tracer).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tracers: Option<std::collections::BTreeMap<String, f64>>,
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

/// Boundary models.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryModel {
    /// Monaghan & Kajtar 2009 boundary force particles: a force of distance only.
    #[default]
    #[serde(alias = "monaghan_kajtar2009")]
    ForceParticles,
    /// Fixed wall particles in layers (dynamic boundary condition, Crespo et al. 2007): no-slip.
    DynamicParticles,
    /// Fixed wall particles in layers whose pressure is extrapolated from the fluid (generalised
    /// wall boundary condition, Adami, Hu & Adams 2012, JCP 231, 7057): no-slip with viscosity.
    #[serde(rename = "adami2012", alias = "wall_particles")]
    Adami2012,
}

impl BoundaryCfg {
    /// The boundary model: the scene's `model`, else `adami2012` (wall particles with extrapolated
    /// pressure: measured to hold still water and to give the dam-break front nearest the
    /// experiments, docs/choosing-settings.md) for boxes, polylines and circles, and
    /// `force_particles` for meshes (wall-particle layers along meshes are not built).
    pub fn model(&self) -> BoundaryModel {
        self.model_name.unwrap_or(if self.mesh.is_some() { BoundaryModel::ForceParticles } else { BoundaryModel::Adami2012 })
    }
}

impl BoundaryModel {
    /// True for the models built as layers of particles on the fluid's lattice.
    pub fn is_layered(self) -> bool {
        matches!(self, BoundaryModel::DynamicParticles | BoundaryModel::Adami2012)
    }
}

/// A triangle mesh file (3D): Wavefront OBJ (`v`/`f` lines), ASCII or binary STL. The vertices
/// are scaled, then rotated, then offset. A fill or a body needs a closed mesh.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MeshCfg {
    /// Path, relative to the scene file.
    pub file: String,
    /// Scale factor applied to the vertices (default 1; e.g. 0.001 for a CAD file in mm).
    pub scale: Option<f64>,
    /// Rotation [degrees] about the x, then the y, then the z axis (world axes, through the
    /// origin of the file's coordinates, after scaling; default none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<Vec<f64>>,
    /// Offset added after scaling and rotating [m].
    pub offset: Option<Vec<f64>>,
}

/// `[[boundary]]`: exactly one of `box`, `polyline`, `circle`, `mesh`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct BoundaryCfg {
    /// Boundary model (default: `adami2012` for boxes, polylines and circles, `force_particles`
    /// for meshes; see [`BoundaryCfg::model`]).
    #[serde(rename = "model", default, skip_serializing_if = "Option::is_none")]
    pub model_name: Option<BoundaryModel>,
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
    /// Free slip (`adami2012` walls only; default false, no-slip): the fluid feels the wall's
    /// pressure but no viscous term, so it slides along it.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub slip: bool,
    /// Layers of wall particles (dynamic particles; default: as many as the kernel support reaches,
    /// ⌈support/dx⌉, so fluid by the wall has its full neighbourhood: 3 at h = 1.3 dx for
    /// Wendland C2, 4 at h = 2 dx).
    #[serde(default)]
    pub layers: Option<usize>,
}

/// `[[gauge]]`: `type = "force"` (the fluid's force on a `[[boundary]]`) or `type = "elevation"`
/// (the free surface above a horizontal position).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum GaugeCfg {
    /// Force of the fluid on a wall [N; per metre in 2D].
    Force {
        /// Column prefix (default `gauge<N>`).
        name: Option<String>,
        /// The boundary: its index in the `[[boundary]]` list.
        boundary: usize,
        /// Only the boundary's particles inside this box (e.g. one wall of a tank) [m].
        region: Option<BoxCfg>,
    },
    /// Free-surface elevation [m] along the vertical line through `position`.
    Elevation {
        /// Column prefix (default `gauge<N>`).
        name: Option<String>,
        /// Horizontal position: x (2D) or [x, y] (3D) [m].
        position: Vec<f64>,
    },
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
