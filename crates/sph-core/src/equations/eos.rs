//! Tait (Cole) equation of state: P = B[(ρ/ρ₀)^γ - 1], B = c₀² ρ₀/γ (Monaghan 1994; γ = 7 for water).
//!
//! With c₀ ≈ 10 × the largest flow speed, density varies by about 1% (Monaghan §3).

/// Weakly compressible equation of state of one fluid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tait {
    /// Rest density ρ₀ [kg/m³].
    pub rho0: f64,
    /// Reference sound speed c₀ [m/s].
    pub c0: f64,
    /// Polytropic exponent γ.
    pub gamma: f64,
    /// Background pressure added to P [Pa] (0 for free-surface flows).
    pub background: f64,
}

impl Tait {
    /// Stiffness B = c₀² ρ₀ / γ [Pa].
    #[inline(always)]
    pub fn b(&self) -> f64 {
        self.c0 * self.c0 * self.rho0 / self.gamma
    }

    /// Pressure at density ρ.
    #[inline(always)]
    pub fn pressure(&self, rho: f64) -> f64 {
        let ratio = rho / self.rho0;
        let pw = if self.gamma == 7.0 {
            let r2 = ratio * ratio;
            r2 * r2 * r2 * ratio
        } else {
            ratio.powf(self.gamma)
        };
        self.b() * (pw - 1.0) + self.background
    }

    /// Density at pressure P (the inverse of [`Tait::pressure`]).
    pub fn density(&self, p: f64) -> f64 {
        self.rho0 * (1.0 + (p - self.background) / self.b()).max(0.0).powf(1.0 / self.gamma)
    }

    /// Local sound speed c = c₀ (ρ/ρ₀)^((γ-1)/2).
    pub fn sound_speed(&self, rho: f64) -> f64 {
        self.c0 * (rho / self.rho0).max(0.0).powf(0.5 * (self.gamma - 1.0))
    }

    /// Specific internal energy e(ρ) with de = (P/ρ²) dρ and e(ρ₀) = 0 (background pressure excluded).
    pub fn internal_energy(&self, rho: f64) -> f64 {
        let g = self.gamma;
        let b = self.b();
        (b / self.rho0) * ((rho / self.rho0).powf(g - 1.0) / (g - 1.0) + self.rho0 / rho - g / (g - 1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_and_internal_energy_are_consistent() {
        let eos = Tait { rho0: 1000.0, c0: 30.0, gamma: 7.0, background: 0.0 };
        for rho in [990.0, 1000.0, 1013.0] {
            assert!((eos.density(eos.pressure(rho)) - rho).abs() < 1e-9);
            // de/dρ = P/ρ²
            let e = 1e-4;
            let de = (eos.internal_energy(rho + e) - eos.internal_energy(rho - e)) / (2.0 * e);
            assert!((de - eos.pressure(rho) / (rho * rho)).abs() < 1e-6 * (1.0 + de.abs()));
        }
        assert!(eos.internal_energy(1000.0).abs() < 1e-12);
    }
}
