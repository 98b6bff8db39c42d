//! Diffusion of a scalar tracer C (a mass fraction: salinity, dye concentration) in the form of
//! Cleary & Monaghan 1999 (J. Comput. Phys. 148, 227, eq. 8 with the conductivity k = ρ D):
//!
//! dCᵢ/dt = (1/ρᵢ) Σⱼ (mⱼ/ρⱼ) k̄ᵢⱼ (Cᵢ − Cⱼ) Fᵢⱼ,  k̄ᵢⱼ = 4 kᵢ kⱼ/(kᵢ + kⱼ),  kᵢ = ρᵢ D,
//! Fᵢⱼ = rᵢⱼ·∇ᵢWᵢⱼ/(rᵢⱼ² + η²),  η² = 0.01 h²,
//!
//! Brookshaw's (1985) Laplacian with the harmonic mean of the conductivities (2 k̄ᵢⱼ = 4kᵢkⱼ/(kᵢ+kⱼ)
//! keeps the flux continuous across a jump of ρD). mᵢ dCᵢ/dt = Σⱼ Kᵢⱼ (Cᵢ − Cⱼ) with
//! Kᵢⱼ = mᵢmⱼ k̄ᵢⱼ Fᵢⱼ/(ρᵢρⱼ) symmetric in (i, j): each pair moves as much tracer mass m C into i
//! as out of j, so Σᵢ mᵢ Cᵢ (the tracer mass) is conserved to round-off. (Σ Vᵢ Cᵢ is not: V = m/ρ
//! changes with the density, while m is fixed; a mass fraction's conserved total is Σ m C.)
//! Fᵢⱼ < 0, so the sum relaxes Cᵢ towards its neighbours. Only fluid particles take part: walls
//! and bodies carry no tracer and exchange none (zero flux through them).

/// Tracer diffusion between fluid particles, with diffusivity D and η² = 0.01 h².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TracerDiffusion {
    /// D [m²/s] times the lattice calibration λ ([`lattice_calibration`]).
    pub diffusivity: f64,
    /// η² = 0.01 h² [m²].
    pub eta2: f64,
    /// λ.
    pub calibration: f64,
}

/// The constant λ that makes the operator exact for a quadratic field on the initial lattice:
/// λ = −d / Σ_b dx^d r_b² F(r_b) over a square (cubic) lattice of spacing `dx` around a particle.
///
/// The Brookshaw Laplacian's kernel sum Σ_b V_b r_b² F_b equals −d only in the continuum limit
/// with η → 0; at a fixed h/dx its lattice value differs by a constant (measured: the uncalibrated
/// operator missed the erf step by 0.56% of the jump at both dx = 1/100 and 1/200 with Wendland C2,
/// h = 1.3 dx, tests/tracers.rs), so the error did not fall with dx. A single constant keeps every
/// pair symmetric (the total stays conserved); it is the discrete analogue of the calibrated
/// constant of the `laminar` viscosity ([`crate::equations::viscosity::constant`]).
pub fn lattice_calibration<K: crate::kernel::Kernel>(k: &K, dx: f64, dim: usize, eta2: f64) -> f64 {
    let n = (k.support() / dx).ceil() as i64 + 1;
    let nz = if dim == 3 { n } else { 0 };
    let mut sum = 0.0;
    for a in -n..=n {
        for b in -n..=n {
            for c in -nz..=nz {
                let r2 = ((a * a + b * b + c * c) as f64) * dx * dx;
                let r = r2.sqrt();
                if r == 0.0 || r >= k.support() {
                    continue;
                }
                sum += dx.powi(dim as i32) * r2 * (k.fac(r) * r2 / (r2 + eta2));
            }
        }
    }
    -(dim as f64) / sum
}

impl TracerDiffusion {
    /// The term for diffusivity `d` at smoothing length `h` with lattice calibration λ.
    pub fn new(d: f64, h: f64, calibration: f64) -> Self {
        Self { diffusivity: d * calibration, eta2: 0.01 * h * h, calibration }
    }

    /// What `sph check` prints.
    pub fn describe(&self, name: &str) -> String {
        format!(
            "{name}: Cleary & Monaghan 1999 diffusion, D = {:e} m²/s (harmonic mean of ρD; lattice calibration λ = {:.5}), fluid ← fluid only",
            self.diffusivity / self.calibration,
            self.calibration
        )
    }

    /// The pair's contribution (mⱼ/ρⱼ) k̄ᵢⱼ (Cᵢ − Cⱼ) Fᵢⱼ to ρᵢ dCᵢ/dt, at separation r (fac =
    /// W'(r)/r, so rᵢⱼ·∇ᵢW = fac r²).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn pair(&self, rho_i: f64, rho_j: f64, m_j: f64, c_i: f64, c_j: f64, r: f64, fac: f64) -> f64 {
        let (k_i, k_j) = (rho_i * self.diffusivity, rho_j * self.diffusivity);
        let k_mean = 4.0 * k_i * k_j / (k_i + k_j);
        let r2 = r * r;
        (m_j / rho_j) * k_mean * (c_i - c_j) * (fac * r2 / (r2 + self.eta2))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pair_flux_is_antisymmetric_and_downhill() {
        let t = TracerDiffusion::new(1e-3, 0.01, 1.0);
        let (mi, mj, ri, rj) = (0.11, 0.1, 1050.0, 1000.0);
        let fac = -3.0;
        let fij = mi * t.pair(ri, rj, mj, 1.0, 0.0, 0.005, fac) / ri;
        let fji = mj * t.pair(rj, ri, mi, 0.0, 1.0, 0.005, fac) / rj;
        assert!((fij + fji).abs() <= 1e-15 * fij.abs());
        assert!(fij < 0.0, "the richer particle loses tracer");
    }
}
