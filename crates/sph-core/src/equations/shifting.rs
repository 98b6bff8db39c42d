//! Particle shifting (Lind et al. 2012, JCP 231, 1499; Skillen et al. 2013, CMAME 265, 163):
//! after each step fluid particles move by δr_a = -A h |v_a| dt ∇C_a, with the concentration gradient
//! ∇C_a = Σ_b V_b [1 + R (W_ab/W(dx))ⁿ] ∇_a W_ab (R = 0.2, n = 4 keep particles from pairing).
//! Particles at or next to a free surface (∇·r < 1.5 in 2D, 2.75 in 3D) are not shifted.
//! It keeps the particle distribution isotropic where the flow stretches it (stagnation points);
//! velocities are not corrected (the shift is a small fraction of the step's displacement).

/// Anti-pairing factor 1 + R (W_ab / W(dx))ⁿ with R = 0.2, n = 4.
#[inline(always)]
pub fn tensile_factor(w_ab: f64, w_dx: f64) -> f64 {
    let q = w_ab / w_dx;
    let q2 = q * q;
    1.0 + 0.2 * q2 * q2
}

/// ∇·r below which a particle counts as being at a free surface.
pub fn surface_threshold(dim: usize) -> f64 {
    if dim == 2 {
        1.5
    } else {
        2.75
    }
}
