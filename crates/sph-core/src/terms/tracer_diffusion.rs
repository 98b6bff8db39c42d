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
    /// D [m²/s].
    pub diffusivity: f64,
    /// η² = 0.01 h² [m²].
    pub eta2: f64,
}

impl TracerDiffusion {
    /// The term for diffusivity `d` at smoothing length `h`.
    pub fn new(d: f64, h: f64) -> Self {
        Self { diffusivity: d, eta2: 0.01 * h * h }
    }

    /// What `sph check` prints.
    pub fn describe(&self, name: &str) -> String {
        format!("{name}: Cleary & Monaghan 1999 diffusion, D = {:e} m²/s (harmonic mean of ρD), fluid ← fluid only", self.diffusivity)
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
        let t = TracerDiffusion::new(1e-3, 0.01);
        let (mi, mj, ri, rj) = (0.11, 0.1, 1050.0, 1000.0);
        let fac = -3.0;
        let fij = mi * t.pair(ri, rj, mj, 1.0, 0.0, 0.005, fac) / ri;
        let fji = mj * t.pair(rj, ri, mi, 0.0, 1.0, 0.005, fac) / rj;
        assert!((fij + fji).abs() <= 1e-15 * fij.abs());
        assert!(fij < 0.0, "the richer particle loses tracer");
    }
}
