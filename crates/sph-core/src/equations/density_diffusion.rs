//! Density diffusion ("δ-SPH") added to the continuity equation.
//!
//! Molteni & Colagrossi 2009 (CPC 180, 861): dρ_a/dt += δ h c₀ Σ_b (m_b/ρ_b) ψ_ab·∇_a W_ab,
//! ψ_ab = 2(ρ_a - ρ_b) r_ab/(r² + 0.01h²), a Laplacian of density that damps acoustic noise.
//! Fourtakas et al. 2019 (Comput. Fluids 190, 346) subtract the hydrostatic part of ρ_a - ρ_b so that
//! still water under gravity gets no spurious flux. With p^H_a - p^H_b = ρ₀ g·r_ab and the Tait
//! EOS linearised (dρ = dp/c₀²), that part is ρ₀ g·r_ab / c₀² (g the gravity vector).

use serde::{Deserialize, Serialize};

/// Density-diffusion model (`simulation.density_diffusion.model`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DiffusionModel {
    /// Molteni & Colagrossi 2009.
    Molteni2009,
    /// Molteni & Colagrossi with the hydrostatic correction of Fourtakas et al. 2019.
    Fourtakas2019,
}

/// One neighbour's diffusive density rate, before the factor δ h c₀.
///
/// `vol_b` is m_b/ρ_b; `drho_ab` is ρ_a - ρ_b (minus its hydrostatic part when corrected); `fac`
/// is (dW/dr)/r; `eta2` is 0.01h².
#[inline(always)]
pub fn molteni(vol_b: f64, drho_ab: f64, fac: f64, r2: f64, eta2: f64) -> f64 {
    2.0 * vol_b * drho_ab * fac * r2 / (r2 + eta2)
}
