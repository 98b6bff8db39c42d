//! The SPH equations as small pair functions; [`crate::forces`] sums them over neighbours.
//!
//! Notation: `r_ab = x_a - x_b`, `v_ab = v_a - v_b`, `∇_a W_ab = fac(|r_ab|) r_ab`.

pub mod continuity;
pub mod density_diffusion;
pub mod eos;
pub mod momentum;
pub mod shifting;
pub mod viscosity;
