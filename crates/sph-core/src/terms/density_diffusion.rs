//! δ-SPH density diffusion in the continuity equation (Molteni & Colagrossi 2009, CPC 180, 861;
//! with the hydrostatic correction of Fourtakas et al. 2019, Comput. Fluids 190, 346; formulas in
//! [`crate::equations::density_diffusion`]): dρ_i/dt += δ h c₀ Σ_j V_j ψ_ij·∇_i W_ij.

use super::{PairTerm, State};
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

impl<D: Dim> PairTerm<D, f64> for DensityDiffusion<D> {
    fn describe(&self) -> String {
        format!("density_diffusion: {:?}, δ = {}", self.model, self.delta)
    }
    fn add(&self, s: &State<'_, D>, dst: Range<usize>, pairs: &Pairs<D>, out: &mut [f64]) {
        for (k, i) in dst.enumerate() {
            let rho_i = s.rho[i];
            let mut dr = 0.0;
            for q in pairs.of(k) {
                let j = q.j as usize;
                let r_ij = q.r_ij;
                let mut drho_ij = rho_i - s.rho[j];
                if let Some(g) = self.hydrostatic {
                    // Fourtakas 2019: remove the hydrostatic density difference ρ₀ g·r_ij / c₀².
                    drho_ij -= D::dot(g, r_ij);
                }
                let r = q.r;
                dr += molteni(s.vol[j], drho_ij, q.fac, r * r, self.eta2);
            }
            out[k] += self.scale * dr;
        }
    }
    fn boxed(&self) -> Box<dyn PairTerm<D, f64>> {
        Box::new(*self)
    }
}
