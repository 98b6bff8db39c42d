//! Repulsion between particles of different fluids (Monaghan & Rafiee 2013, eq. 2.14, as read
//! from its public re-implementation in jax-sph; the paper's own text was not available):
//! dv_i/dt += −ε Σ_{j ∈ other fluid} m_j |(ρ₀ᵢ − ρ₀ⱼ)/(ρ₀ᵢ + ρ₀ⱼ)| |P_i + P_j|/(ρ_i ρ_j) ∇_i W_ij.
//!
//! A small extra pressure across an interface only (the density-contrast factor switches it off
//! between fluids of equal rest density) that keeps particles of the two fluids from
//! interpenetrating. Antisymmetric in (i, j): momentum is conserved.

use super::{PairTerm, State};
use crate::dim::Dim;
use crate::neighbours::Pairs;
use std::ops::Range;

/// Interface repulsion of a destination fluid from a source fluid of another rest density.
#[derive(Clone, Copy, Debug)]
pub struct InterfaceRepulsion {
    /// ε of the scene.
    pub epsilon: f64,
    /// ε |ρ₀ᵢ − ρ₀ⱼ|/(ρ₀ᵢ + ρ₀ⱼ) of the two fluids.
    pub strength: f64,
}

impl<D: Dim> PairTerm<D, D::Vector> for InterfaceRepulsion {
    fn describe(&self) -> String {
        format!("interface_repulsion: Monaghan & Rafiee 2013, ε = {}, ε|Δρ₀/Σρ₀| = {:.4}", self.epsilon, self.strength)
    }
    fn add(&self, s: &State<'_, D>, dst: Range<usize>, pairs: &Pairs<D>, out: &mut [D::Vector]) {
        for (k, i) in dst.enumerate() {
            let (rho_i, p_i) = (s.rho[i], s.pr2[i] * s.rho[i] * s.rho[i]);
            let mut acc = D::Vector::default();
            for q in pairs.of(k) {
                let j = q.j as usize;
                let p_j = s.pr2[j] * s.rho[j] * s.rho[j];
                acc -= q.r_ij * (q.fac * s.m[j] * (p_i + p_j).abs() / (rho_i * s.rho[j]));
            }
            out[k] += acc * self.strength;
        }
    }
    fn boxed(&self) -> Box<dyn PairTerm<D, D::Vector>> {
        Box::new(*self)
    }
}
