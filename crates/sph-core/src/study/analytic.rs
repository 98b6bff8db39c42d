//! Analytic solutions that a validated case names, each reduced to one error number per run.
//! The formulas and sample times are those of the end-to-end tests in `tests/` (poiseuille.rs,
//! taylor_green.rs, hydrostatic.rs), read off the scene instead of hard-coded.

use crate::simulation::{Frame, Simulation};
use std::f64::consts::PI;

/// Fluid rows of a frame.
fn fluid(f: &Frame) -> impl Iterator<Item = usize> + '_ {
    (0..f.len()).filter(|&i| f.kind[i] == 0)
}

/// The first fill box (min, max), which the analytic cases use for their geometry.
fn fill_box(sim: &Simulation) -> Result<(Vec<f64>, Vec<f64>), String> {
    sim.scene
        .fill
        .first()
        .and_then(|f| f.box_.as_ref())
        .map(|b| (b.min.clone(), b.max.clone()))
        .ok_or_else(|| "the analytic metrics need the first [[fill]] to be a box".to_string())
}

/// Start-up plane Poiseuille flow (Morris, Fox & Zhu 1997, eq. 21): the series solution
/// u(y, t) = F/(2ν) y(L-y) - Σ 4FL²/(νπ³(2n+1)³) sin((2n+1)πy/L) exp(-(2n+1)²π²νt/L²).
#[derive(Clone, Debug)]
pub struct Poiseuille {
    /// Channel width L [m] (first fill box height).
    pub width: f64,
    /// Wall position y = 0 [m] (first fill box bottom).
    pub y0: f64,
    /// Kinematic viscosity ν [m²/s].
    pub nu: f64,
    /// Driving body force F [m/s²] (gravity x).
    pub force: f64,
}

impl Poiseuille {
    /// Read L, ν and F off the scene.
    pub fn from_sim(sim: &Simulation) -> Result<Self, String> {
        let (min, max) = fill_box(sim)?;
        let nu = sim.scene.fluid.first().map(|f| f.viscosity).unwrap_or(0.0);
        let force = sim.scene.simulation.gravity.as_ref().and_then(|g| g.first().copied()).unwrap_or(0.0);
        if nu <= 0.0 || force == 0.0 || sim.dimension() != 2 {
            return Err("the poiseuille metric needs a 2D scene with fluid[0].viscosity > 0 and a body force along x".into());
        }
        Ok(Self { width: max[1] - min[1], y0: min[1], nu, force })
    }
    /// Centreline speed of the steady flow v0 = F L²/(8ν).
    pub fn v0(&self) -> f64 {
        self.force * self.width * self.width / (8.0 * self.nu)
    }
    /// u(y, t) from the series (200 terms).
    pub fn exact(&self, y: f64, t: f64) -> f64 {
        let (l, nu, f) = (self.width, self.nu, self.force);
        let y = y - self.y0;
        let mut u = f / (2.0 * nu) * y * (l - y);
        for n in 0..200 {
            let k = (2 * n + 1) as f64;
            u -= 4.0 * f * l * l / (nu * PI.powi(3) * k.powi(3)) * (k * PI * y / l).sin() * (-k * k * PI * PI * nu * t / (l * l)).exp();
        }
        u
    }
    /// Morris' four snapshot times, t ν/L² = 0.0225, 0.045, 0.1125, 0.225.
    pub fn times(&self) -> Vec<f64> {
        [0.0225, 0.045, 0.1125, 0.225].iter().map(|s| s * self.width * self.width / self.nu).collect()
    }
    /// RMS of (u - u_exact)/v0 over the fluid particles of one frame.
    pub fn observe(&self, f: &Frame) -> f64 {
        let d = f.dimension;
        let (mut s, mut n) = (0.0, 0usize);
        for i in fluid(f) {
            let e = (f.velocity[i * d] - self.exact(f.position[i * d + 1], f.time)) / self.v0();
            s += e * e;
            n += 1;
        }
        (s / n.max(1) as f64).sqrt()
    }
}

/// Taylor-Green vortex (Taylor & Green 1937): u = -U e^{bt} cos(2πx/L) sin(2πy/L), b = -8π²ν/L², so
/// the kinetic energy decays as e^{2bt}. The error is the relative error of the least-squares
/// decay rate of ln KE over the first L/U (eleven samples).
#[derive(Clone, Debug)]
pub struct TaylorGreen {
    /// Period L [m] (domain width).
    pub length: f64,
    /// Kinematic viscosity ν [m²/s].
    pub nu: f64,
    /// Time span of the fit [s].
    pub span: f64,
}

impl TaylorGreen {
    /// Read L, ν off the scene and U from the initial maximum speed.
    pub fn from_sim(sim: &Simulation) -> Result<Self, String> {
        let d = sim.scene.simulation.domain.as_ref().ok_or("the taylor_green metric needs simulation.domain")?;
        let length = d.max[0] - d.min[0];
        let nu = sim.scene.fluid.first().map(|f| f.viscosity).unwrap_or(0.0);
        let u = sim.diagnostics().max_speed;
        if nu <= 0.0 || u <= 0.0 {
            return Err("the taylor_green metric needs fluid[0].viscosity > 0 and an initial velocity field".into());
        }
        Ok(Self { length, nu, span: (length / u).min(sim.end_time()) })
    }
    /// Exact decay rate of ln KE, -16π²ν/L² [1/s].
    pub fn rate(&self) -> f64 {
        -16.0 * PI * PI * self.nu / (self.length * self.length)
    }
    /// Eleven sample times over [0, span].
    pub fn times(&self) -> Vec<f64> {
        (0..=10).map(|k| self.span * k as f64 / 10.0).collect()
    }
    /// |fitted rate / exact rate - 1| from (t, ln KE) samples.
    pub fn error(&self, ts: &[f64], ln_ke: &[f64]) -> f64 {
        (super::convergence::slope(ts, ln_ke) / self.rate() - 1.0).abs()
    }
}

/// Still water in a tank: after settling, the pressure extrapolated to the bottom from a
/// least-squares fit of p(y) over the interior (|x - x_c| < 0.3 W, 0.1 H < y < 0.8 H) equals ρ g H.
/// The error is the largest |p(0)/(ρgH) - 1| at the last three half-seconds of the run (those after
/// the damping phase).
#[derive(Clone, Debug)]
pub struct Hydrostatic {
    /// Water depth H [m] (first fill box).
    pub depth: f64,
    /// Tank bottom [m].
    pub y0: f64,
    /// Tank centre x [m] and width W [m].
    pub xc: f64,
    /// Width of the fill [m].
    pub width: f64,
    /// ρ g [Pa/m].
    pub rho_g: f64,
    /// Sample times [s].
    pub at: Vec<f64>,
}

impl Hydrostatic {
    /// Geometry, ρ₀ and g from the scene.
    pub fn from_sim(sim: &Simulation) -> Result<Self, String> {
        let (min, max) = fill_box(sim)?;
        let rho = sim.scene.fluid.first().map(|f| f.density).unwrap_or(0.0);
        let g = sim.scene.simulation.gravity.as_ref().map(|g| g.iter().map(|x| x * x).sum::<f64>().sqrt()).unwrap_or(0.0);
        let d = sim.dimension();
        if g <= 0.0 || d != 2 {
            return Err("the hydrostatic metric needs a 2D scene with gravity".into());
        }
        let end = sim.end_time();
        let settle = sim.scene.simulation.damping.as_ref().map(|d| d.until).unwrap_or(0.0);
        let at: Vec<f64> = [end - 1.0, end - 0.5, end].into_iter().filter(|&t| t > settle).collect();
        let at = if at.is_empty() { vec![end] } else { at };
        Ok(Self { depth: max[1] - min[1], y0: min[1], xc: 0.5 * (min[0] + max[0]), width: max[0] - min[0], rho_g: rho * g, at })
    }
    /// p(0)/(ρgH) - 1 in one frame.
    pub fn observe(&self, f: &Frame) -> f64 {
        let d = f.dimension;
        let (mut ys, mut ps) = (Vec::new(), Vec::new());
        for i in fluid(f) {
            let (x, y) = (f.position[i * d], f.position[i * d + 1] - self.y0);
            if (x - self.xc).abs() < 0.3 * self.width && y > 0.1 * self.depth && y < 0.8 * self.depth {
                ys.push(y);
                ps.push(f.pressure[i]);
            }
        }
        let n = ys.len().max(1) as f64;
        let (my, mp) = (ys.iter().sum::<f64>() / n, ps.iter().sum::<f64>() / n);
        let p0 = mp - super::convergence::slope(&ys, &ps) * my;
        p0 / (self.rho_g * self.depth) - 1.0
    }
}
