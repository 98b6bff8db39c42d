//! A rotational spring–damper on a hinge (a power take-off): torque on body b
//! τ = −c (ω_b − ω_a) − k (θ − θ₀), and −τ on body a (θ = θ_b − θ_a − θ_ref, unwrapped).
//!
//! **Spring** (k): an external torque evaluated at the mid-step configuration, like the linear
//! springs ([`super::Spring`]): its potential ½ k (θ − θ₀)² is conserved to second order in dt.
//!
//! **Damper** (c): implicit, a *soft* row of the constrained kick. With g the relative-angle row
//! (−1 on ω_a, +1 on ω_b) and ū = (u⁻ + u⁺)/2 the kick's mean velocity, the damper torque is
//! λ_d = −c g·ū: the row g·ū + λ_d/c = 0 joins the joint rows of the kick as
//! (J M⁻¹ Jᵀ + 2/(c dt)) λ = r, the midpoint form of `solve_kick` with 2/(c dt) on its diagonal.
//! Any c ≥ 0 is stable (no dt limit), and the kinetic energy the kick takes out is exactly
//! −λ_d g·ū dt = c (g·ū)² dt = P dt, the reported absorbed power: a run's Σ P dt is the energy
//! the damper took, to round-off, and E₀ − E − Σ P dt is the integrator's own error (second
//! order in dt; tests/joints.rs).

/// A hinge's rotational spring–damper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HingeDamper {
    /// c [N m s/rad] (per metre of depth in 2D).
    pub damping: f64,
    /// k [N m/rad] (per metre of depth in 2D).
    pub stiffness: f64,
    /// θ₀ [rad], from the relative angle at creation.
    pub rest_angle: f64,
}
