//! Boundary force particles (Monaghan & Kajtar 2009, CPC 180, 1811; Monaghan eq. 12).
//!
//! A boundary particle k repels fluid particle a with the acceleration
//! f_ak = (K/β^(d-1)) (r_ak/|r_ak|²) Φ(|r_ak|/h) · 2m_k/(m_a + m_k),
//! Φ(q) = (1.77/32)(1 + 5q/2 + 2q²)(2 - q)⁵ for q < 2 (the 1-D Wendland C4 shape scaled so Φ(0) = 1.77).
//! Boundary particles sit β times closer than fluid particles (β = 3 recommended), so a particle
//! sliding along a wall feels an almost uniform force. K [m²/s²] scales with g·depth for a
//! still tank (MK2009) and with the dynamic pressure / ρ for violent flow.

/// The MK2009 boundary function Φ(q).
#[inline(always)]
pub fn phi(q: f64) -> f64 {
    if q >= 2.0 {
        0.0
    } else {
        let t = 2.0 - q;
        let t2 = t * t;
        (1.77 / 32.0) * (1.0 + 2.5 * q + 2.0 * q * q) * t2 * t2 * t
    }
}

/// Magnitude factor of f_ak along r_ak: `strength · Φ(r/h)/r² · 2m_k/(m_a+m_k)`, with
/// `strength = K/β^(d-1)`. Multiply by r_ak to get the acceleration of a.
#[inline(always)]
pub fn boundary_force(strength: f64, r2: f64, r: f64, inv_h: f64, m_a: f64, m_k: f64) -> f64 {
    strength * phi(r * inv_h) / r2 * (2.0 * m_k / (m_a + m_k))
}

/// Acceleration normal to a flat wall of boundary particles (spacing `ds`, a line in 2D, a square
/// lattice in 3D) on a particle at distance `y`, with `strength = K/β^(d-1)` and equal masses.
pub fn wall_acceleration(strength: f64, y: f64, h: f64, ds: f64, dim: usize) -> f64 {
    let n = (2.0 * h / ds).ceil() as i64 + 1;
    let mut sum = 0.0;
    let range = if dim == 2 { 0..=0 } else { -n..=n };
    for j in range {
        for i in -n..=n {
            let s2 = (i as f64 * ds).powi(2) + (j as f64 * ds).powi(2);
            let r2 = y * y + s2;
            sum += strength * y * phi(r2.sqrt() / h) / r2;
        }
    }
    sum
}

/// Distance from a flat wall at which the wall's acceleration equals `target` (bisection in
/// (0.01h, 2h)): the stand-off at which resting fluid settles on boundary force particles.
pub fn equilibrium_distance(strength: f64, target: f64, h: f64, ds: f64, dim: usize) -> f64 {
    let (mut lo, mut hi) = (0.01 * h, 2.0 * h);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if wall_acceleration(strength, mid, h, ds, dim) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phi_values_match_mk2009() {
        // Monaghan & Kajtar 2009, section 4 (the 1.77 normalisation): w(0) = 1.770, w(0.5) = 1.155, w(1) = 0.304, w(1.5) = 0.016.
        for (q, w) in [(0.0, 1.770), (0.5, 1.155), (1.0, 0.304), (1.5, 0.016)] {
            assert!((phi(q) - w).abs() < 1.5e-3, "Φ({q}) = {}", phi(q));
        }
        assert_eq!(phi(2.0), 0.0);
    }
}
