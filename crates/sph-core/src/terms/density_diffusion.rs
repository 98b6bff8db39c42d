//! δ-SPH density diffusion in the continuity equation (Molteni & Colagrossi 2009, CPC 180, 861;
//! with the hydrostatic correction of Fourtakas et al. 2019, Comput. Fluids 190, 346; formulas in
//! [`crate::equations::density_diffusion`]): dρ_i/dt += δ h c₀ Σ_j V_j ψ_ij·∇_i W_ij. Where a
//! tracer sets the rest density per particle, ψ_ij is built from ρ − ρ₀ (the density error), so a
//! salinity stratification is not diffused away.

use super::{Inlinable, PairTerm, State};
use crate::dim::Dim;
use crate::equations::density_diffusion::{molteni, DiffusionModel};
use crate::neighbours::Pairs;
use std::ops::Range;

/// Density diffusion of the destination set (its δ h c₀ and, for Fourtakas, ρ₀ g / c₀²).
#[derive(Clone, Copy, Debug)]
pub struct DensityDiffusion<D: Dim> {
    /// Which model.
    pub model: DiffusionModel,
    /// δ.
    pub delta: f64,
    /// δ h c₀ of the destination's fluid.
    pub scale: f64,
    /// ρ₀ g / c₀² of the destination's fluid (Fourtakas 2019 with gravity), else `None`.
    pub hydrostatic: Option<D::Vector>,
    /// 0.01 h².
    pub eta2: f64,
}

impl<D: Dim> DensityDiffusion<D> {
    /// The pair (i, j)'s share of the sum, before the factor δ h c₀ (the walk inlines it when it
    /// stores no pairs).
    #[inline(always)]
    pub fn pair(&self, s: &State<'_, D>, i: usize, j: usize, r_ij: D::Vector, r: f64, fac: f64) -> f64 {
        let mut drho_ij = s.rho[i] - s.rho[j];
        if !s.rho0.is_empty() {
            // A tracer sets the rest density per particle (brine and fresh water in one fluid):
            // diffuse the departure from it, ρ − ρ₀, not ρ, or the diffusion would carry the
            // brine's density into the fresh water as if it were a density error.
            drho_ij -= s.rho0[i] - s.rho0[j];
        }
        if let Some(g) = self.hydrostatic {
            // Fourtakas 2019: remove the hydrostatic density difference ρ₀ g·r_ij / c₀².
            drho_ij -= D::dot(g, r_ij);
        }
        molteni(s.vol[j], drho_ij, fac, r * r, self.eta2)
    }
}

impl<D: Dim> PairTerm<D, f64> for DensityDiffusion<D> {
    fn describe(&self) -> String {
        format!("density_diffusion: {:?}, δ = {}", self.model, self.delta)
    }
    fn add(&self, s: &State<'_, D>, dst: Range<usize>, pairs: &Pairs<D>, out: &mut [f64]) {
        for (k, i) in dst.enumerate() {
            let mut dr = 0.0;
            for q in pairs.of(k) {
                dr += self.pair(s, i, q.j as usize, q.r_ij, q.r, q.fac);
            }
            out[k] += self.scale * dr;
        }
    }
    fn inline(&self) -> Option<Inlinable<D>> {
        Some(Inlinable::DensityDiffusion(*self))
    }
    fn boxed(&self) -> Box<dyn PairTerm<D, f64>> {
        Box::new(*self)
    }
}
