//! The physics a scene switched on, assembled once at build time: materials, boundary groups and
//! the optional terms' constants. Optional terms are `Option`s: a term the scene does not name is
//! `None`, and [`crate::terms::registry`] then builds no term object for it.

use crate::dim::Dim;
use crate::equations::density_diffusion::DiffusionModel;
use crate::equations::eos::Tait;
use crate::equations::viscosity::LaminarForm;
use crate::kernel::KernelKind;

/// Per-fluid material constants.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Name from the scene.
    pub name: String,
    /// Equation of state.
    pub eos: Tait,
    /// Kinematic viscosity ν [m²/s] (0: inviscid).
    pub nu: f64,
}

/// Laminar viscosity (Monaghan, "Applications of SPH to engineering fluid dynamics", eqs. 10-11), active when any fluid has ν > 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viscosity {
    /// Which formula.
    pub form: LaminarForm,
    /// Its constant C (2(d+2) for `laminar_r2`; calibrated to the kernel for `laminar`).
    pub c: f64,
}

/// Monaghan (1992) artificial viscosity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArtificialViscosity {
    /// α (typically 0.01-0.1).
    pub alpha: f64,
}

/// δ-SPH density diffusion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DensityDiffusion {
    /// Which model.
    pub model: DiffusionModel,
    /// δ (0.1 recommended).
    pub delta: f64,
}

/// Particle shifting (Lind et al. 2012).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shifting {
    /// A (1-6, 2 recommended).
    pub coefficient: f64,
}

/// Several fluids (Monaghan & Rafiee 2013): set when the scene's particles belong to more than one
/// `[[fluid]]`; the pressure and continuity terms then take the multi-fluid forms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MultiFluid {
    /// ε of the interface repulsion (0: off).
    pub repulsion: f64,
}

/// Surface tension between two fluids (`[[surface_tension]]`; continuum surface force,
/// [`crate::scheme::surface_tension`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceTension {
    /// The two fluids (material indices); the colour is 1 in the first, 0 in the second.
    pub fluids: (usize, usize),
    /// σ [N/m].
    pub sigma: f64,
}

/// A group of boundary force particles sharing one strength.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryGroup {
    /// Scene label, e.g. `boundary[0]`.
    pub name: String,
    /// K [m²/s²].
    pub k: f64,
    /// β = fluid spacing / boundary spacing.
    pub beta: f64,
    /// K/β^(d-1), the prefactor of the force.
    pub strength: f64,
    /// Set-back of the particles behind the wall line [m].
    pub offset: f64,
    /// The particles belong to a free rigid body, which feels contact forces from walls and other
    /// bodies (fixed walls and prescribed bodies do not).
    pub free_body: bool,
}

/// Everything the force loop needs besides particle state.
#[derive(Clone, Debug)]
pub struct Physics<D: Dim> {
    /// Kernel.
    pub kernel: KernelKind,
    /// Smoothing length h [m].
    pub h: f64,
    /// Fluids.
    pub materials: Vec<Material>,
    /// Boundary force groups (material index of boundary particles).
    pub boundary_groups: Vec<BoundaryGroup>,
    /// Body force per unit mass [m/s²]; `None` when zero.
    pub gravity: Option<D::Vector>,
    /// Laminar viscosity; `None` when every ν is 0.
    pub viscosity: Option<Viscosity>,
    /// Artificial viscosity; `None` unless the scene names it.
    pub artificial_viscosity: Option<ArtificialViscosity>,
    /// Density diffusion; `None` unless the scene names it.
    pub density_diffusion: Option<DensityDiffusion>,
    /// Particle shifting; `None` unless the scene names it.
    pub shifting: Option<Shifting>,
    /// The multi-fluid formulation; `None` with one fluid.
    pub multi_fluid: Option<MultiFluid>,
    /// Surface tension per pair of fluids; empty unless the scene names `[[surface_tension]]`.
    pub surface_tension: Vec<SurfaceTension>,
    /// Initial relaxation (end time, e-folding time) [s]; `None` unless the scene names it.
    pub damping: Option<(f64, f64)>,
    /// Initial particle spacing [m].
    pub dx: f64,
    /// Some body is pressure-coupled (its solid particles need the pressure pass).
    pub solid_bodies: bool,
    /// Pairs of bodies (indices) joined by a `[[joint]]`: no contact force between them.
    pub linked_bodies: Vec<(usize, usize)>,
    /// Scalar tracers (`[[tracer]]`), in the order of [`crate::particles::Particles::tracers`].
    pub tracers: Vec<crate::tracer::Tracer>,
}

impl<D: Dim> Physics<D> {
    /// Support radius of the kernel.
    pub fn support(&self) -> f64 {
        self.kernel.support_over_h() * self.h
    }

    /// Largest sound speed among the fluids.
    pub fn c0_max(&self) -> f64 {
        self.materials.iter().map(|m| m.eos.c0).fold(0.0, f64::max)
    }

    /// The capillary time-step limit 0.25 √(ρ̄ h³/(2π σ)) over the surface-tension pairs, ρ̄ the
    /// mean rest density of the two fluids (Brackbill, Kothe & Zemach 1992; Morris 2000); `None`
    /// without surface tension.
    pub fn capillary_dt(&self) -> Option<f64> {
        let h3 = self.h * self.h * self.h;
        let rho = |p: &SurfaceTension| 0.5 * (self.materials[p.fluids.0].eos.rho0 + self.materials[p.fluids.1].eos.rho0);
        self.surface_tension.iter().filter(|p| p.sigma > 0.0).map(|p| 0.25 * (rho(p) * h3 / (2.0 * std::f64::consts::PI * p.sigma)).sqrt()).reduce(f64::min)
    }

    /// Largest kinematic viscosity among the fluids.
    pub fn nu_max(&self) -> f64 {
        self.materials.iter().map(|m| m.nu).fold(0.0, f64::max)
    }
}
