//! Scalar tracers carried by the fluid particles (`[[tracer]]`: salinity, temperature, dye): what
//! each one is, as assembled from the scene. The values live in
//! [`crate::particles::Particles::tracers`], one array per tracer in this order; they are
//! Lagrangian, so advection is exact (a particle keeps its value as it moves). Diffusion, when a
//! tracer has a diffusivity, is [`crate::terms::tracer_diffusion`] run by
//! [`crate::scheme::tracers`].
//!
//! A tracer with a density coefficient β sets the particle's rest density
//! ρ₀ᵢ = ρ₀,fluid (1 + Σₖ βₖ Cₖ,ᵢ) (salt water: ρ₀ = ρ_fresh (1 + β S), a linear equation of state
//! of sea water), which the equation of state then uses in place of the fluid's ρ₀.

/// Explicit diffusion step factor: dt ≤ DIFFUSION_DT h²/D (Cleary & Monaghan 1999, JCP 148, 227,
/// their stability constant 0.1 for the conduction operator).
pub const DIFFUSION_DT: f64 = 0.1;

/// One tracer.
#[derive(Clone, Debug, PartialEq)]
pub struct Tracer {
    /// Name (output dataset, `sph render --field`, Python `sim.tracer(name)`).
    pub name: String,
    /// Diffusivity D [m²/s] (0: advected only).
    pub diffusivity: f64,
    /// β in ρ₀ = ρ₀,fluid (1 + β C) [1/(unit of the tracer)] (0: the tracer does not set density).
    pub density_coefficient: f64,
}

/// Rest-density factor 1 + Σₖ βₖ Cₖ of a particle whose tracer values are `value(k)`.
#[inline]
pub fn density_factor(tracers: &[Tracer], value: impl Fn(usize) -> f64) -> f64 {
    1.0 + tracers.iter().enumerate().map(|(k, t)| t.density_coefficient * value(k)).sum::<f64>()
}

/// True when some tracer sets the rest density (the particles then carry a per-particle ρ₀).
pub fn sets_density(tracers: &[Tracer]) -> bool {
    tracers.iter().any(|t| t.density_coefficient != 0.0)
}

/// Largest diffusivity (0 without diffusing tracers).
pub fn max_diffusivity(tracers: &[Tracer]) -> f64 {
    tracers.iter().map(|t| t.diffusivity).fold(0.0, f64::max)
}
