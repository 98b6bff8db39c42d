//! Continuity equation (Monaghan eq. 8): dρ_a/dt = Σ_b m_b v_ab · ∇_a W_ab.

use crate::dim::Dim;

/// One neighbour's contribution to dρ_a/dt.
#[inline(always)]
pub fn continuity<D: Dim>(m_b: f64, v_ab: D::Vector, grad_w: D::Vector) -> f64 {
    m_b * D::dot(v_ab, grad_w)
}
