//! The force evaluation: one gather pass over each particle's neighbours that sums every enabled
//! pair term (continuity, pressure, viscosity, density diffusion, boundary force).
//!
//! Each destination particle writes only its own acceleration and density rate, so the pass is
//! parallel over particles with no locks, and pair forces are antisymmetric by construction.

use crate::boundary::force_particles::boundary_force;
use crate::dim::Dim;
use crate::equations::{continuity::continuity, density_diffusion, momentum::pressure_factor, viscosity};
use crate::grid::{Grid, Periodic};
use crate::kernel::Kernel;
use crate::particles::{Kind, Particles};
use crate::physics::Physics;
use rayon::prelude::*;

/// Per-material constants copied into a flat table for the hot loop.
#[derive(Clone, Copy, Debug, Default)]
struct Mat {
    nu: f64,
    c0: f64,
    rho0: f64,
}

/// Which sums a pass evaluates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pass {
    /// Pressure from the EOS, accelerations and density rates.
    Full,
    /// Density rates only (continuity and density diffusion): the end-of-step drift of ρ.
    Continuity,
}

/// Evaluate accelerations `a` and density rates `drho` of all fluid and wall particles (boundary
/// force particles get zero). A [`Pass::Continuity`] pass leaves `a` and `p` untouched.
pub fn evaluate<D: Dim, K: Kernel>(k: K, ps: &mut Particles<D>, grid: &Grid, per: &Periodic<D>, phys: &Physics<D>, pass: Pass) {
    match pass {
        Pass::Full => evaluate_impl::<D, K, true>(k, ps, grid, per, phys),
        Pass::Continuity => evaluate_impl::<D, K, false>(k, ps, grid, per, phys),
    }
}

fn evaluate_impl<D: Dim, K: Kernel, const FULL: bool>(k: K, ps: &mut Particles<D>, grid: &Grid, per: &Periodic<D>, phys: &Physics<D>) {
    // Equation of state.
    if FULL {
        let mats = &phys.materials;
        let (p, rho, kind, material) = (&mut ps.p, &ps.rho, &ps.kind, &ps.material);
        p.par_iter_mut().enumerate().with_min_len(1024).for_each(|(i, p)| {
            *p = match kind[i] {
                Kind::Boundary => 0.0,
                _ => mats[material[i] as usize].eos.pressure(rho[i]),
            };
        });
    }
    let mats: Vec<Mat> =
        phys.materials.iter().map(|m| Mat { nu: m.nu, c0: m.eos.c0, rho0: m.eos.rho0 }).collect();
    let strength: Vec<f64> = phys.boundary_groups.iter().map(|g| g.strength).collect();
    let h = phys.h;
    let inv_h = 1.0 / h;
    let s2 = k.support() * k.support();
    let eps2 = 1e-12 * h * h;
    let visc = phys.viscosity;
    let art = phys.artificial_viscosity;
    let diff = phys.density_diffusion;
    let hydro = match (diff, phys.gravity) {
        (Some(d), Some(g)) if d.model == density_diffusion::DiffusionModel::Fourtakas2019 => Some(g),
        _ => None,
    };
    let gravity = phys.gravity.unwrap_or_default();
    // No-slip walls (Adami, Hu & Adams 2012, JCP 231, 7057): in the viscous term a wall particle
    // carries 2 v_wall - ṽ, ṽ the Shepard average of the fluid velocity around it, so the velocity
    // profile is mirrored through the wall surface. Built only for scenes with walls and viscosity.
    let wall_v: Option<Vec<D::Vector>> =
        (FULL && visc.is_some() && ps.kind.contains(&Kind::Wall)).then(|| wall_velocity(&k, ps, grid, per));

    let Particles { x, v, rho, p, m, kind, material, a, drho, .. } = ps;
    let (x, v, rho, p, m, kind, material) = (&*x, &*v, &*rho, &*p, &*m, &*kind, &*material);
    a.par_iter_mut().zip(drho.par_iter_mut()).enumerate().with_min_len(256).for_each(|(i, (ai, di))| {
        let kind_i = kind[i];
        if kind_i == Kind::Boundary {
            if FULL {
                *ai = D::Vector::default();
            }
            *di = 0.0;
            return;
        }
        let fluid_i = FULL && kind_i == Kind::Fluid;
        let (xi, vi, rhoi, mi) = (x[i], v[i], rho[i], m[i]);
        let mat_i = mats[material[i] as usize];
        let pr_i = p[i] / (rhoi * rhoi);
        let mut acc = D::Vector::default();
        let mut dr = 0.0;
        grid.for_each_range::<D>(grid.coords[i], |range| {
            for j in range {
                let r_ij = per.wrap(xi - x[j]);
                let r2 = D::norm2(r_ij);
                if r2 >= s2 || r2 < eps2 {
                    continue;
                }
                let r = r2.sqrt();
                if kind[j] == Kind::Boundary {
                    if FULL && fluid_i {
                        let f = boundary_force(strength[material[j] as usize], r2, r, inv_h, mi, m[j]);
                        acc += r_ij * f;
                    }
                    continue;
                }
                let fac = k.fac(r);
                let grad = r_ij * fac;
                let (vj, rhoj, mj) = (v[j], rho[j], m[j]);
                let v_ij = vi - vj;
                dr += continuity::<D>(mj, v_ij, grad);
                if let Some(dd) = diff {
                    let mut drho_ij = rhoi - rhoj;
                    if let Some(g) = hydro {
                        // Fourtakas 2019: remove the hydrostatic density difference ρ₀ g·r_ij / c₀².
                        drho_ij -= mat_i.rho0 * D::dot(g, r_ij) / (mat_i.c0 * mat_i.c0);
                    }
                    dr += dd.delta * h * mat_i.c0 * density_diffusion::molteni(mj, rhoj, drho_ij, fac, r2, h);
                }
                if fluid_i {
                    let mut pi_ij = pressure_factor(pr_i, p[j] / (rhoj * rhoj));
                    if visc.is_some() || art.is_some() {
                        let vr = D::dot(v_ij, r_ij);
                        if let Some(vs) = visc {
                            let (nu_j, vr) = match (&wall_v, kind[j]) {
                                (Some(wv), Kind::Wall) => (mat_i.nu, D::dot(vi - wv[j], r_ij)),
                                _ => (mats[material[j] as usize].nu, vr),
                            };
                            let nr = viscosity::mixed_nu_over_rho(mat_i.nu, rhoi, nu_j, rhoj);
                            pi_ij += viscosity::laminar(vs.form, vs.c, nr, vr, r, r2, h);
                        }
                        if let Some(av) = art {
                            let c_mean = 0.5 * (mat_i.c0 + mats[material[j] as usize].c0);
                            pi_ij += viscosity::artificial(av.alpha, c_mean, 0.5 * (rhoi + rhoj), vr, r2, h);
                        }
                    }
                    acc -= grad * (mj * pi_ij);
                }
            }
        });
        if FULL {
            *ai = if fluid_i { acc + gravity } else { D::Vector::default() };
        }
        *di = dr;
    });
}

/// Velocity of each wall particle for the viscous term: 2 v_wall - ṽ (zero for other kinds).
fn wall_velocity<D: Dim, K: Kernel>(k: &K, ps: &Particles<D>, grid: &Grid, per: &Periodic<D>) -> Vec<D::Vector> {
    let (x, v, m, rho, kind) = (&ps.x, &ps.v, &ps.m, &ps.rho, &ps.kind);
    (0..ps.len())
        .into_par_iter()
        .with_min_len(1024)
        .map(|i| {
            if kind[i] != Kind::Wall {
                return D::Vector::default();
            }
            let mut sw = 0.0;
            let mut sv = D::Vector::default();
            grid.for_each_range::<D>(grid.coords[i], |range| {
                for j in range {
                    if kind[j] == Kind::Fluid {
                        let w = k.w(D::norm2(per.wrap(x[i] - x[j])).sqrt()) * m[j] / rho[j];
                        sw += w;
                        sv += v[j] * w;
                    }
                }
            });
            let mean = if sw > 0.0 { sv * (1.0 / sw) } else { D::Vector::default() };
            v[i] * 2.0 - mean
        })
        .collect()
}

/// Particle shifting displacement of every fluid particle for a step `dt` (zero for other kinds and
/// at free surfaces). Uses the current grid, so call it right after a force evaluation.
pub fn shifting<D: Dim, K: Kernel>(k: K, ps: &Particles<D>, grid: &Grid, per: &Periodic<D>, coefficient: f64, dx: f64, h: f64, dt: f64) -> Vec<D::Vector> {
    use crate::equations::shifting::{surface_threshold, tensile_factor};
    let w_dx = k.w(dx);
    let threshold = surface_threshold(D::N);
    let (x, v, m, rho, kind) = (&ps.x, &ps.v, &ps.m, &ps.rho, &ps.kind);
    let s2 = k.support() * k.support();
    (0..ps.len())
        .into_par_iter()
        .with_min_len(1024)
        .map(|i| {
            if kind[i] != Kind::Fluid {
                return D::Vector::default();
            }
            let mut grad_c = D::Vector::default();
            let mut div_r = 0.0;
            grid.for_each_range::<D>(grid.coords[i], |range| {
                for j in range {
                    if j == i || kind[j] == Kind::Boundary {
                        continue;
                    }
                    let r_ij = per.wrap(x[i] - x[j]);
                    let r2 = D::norm2(r_ij);
                    if r2 >= s2 || r2 == 0.0 {
                        continue;
                    }
                    let r = r2.sqrt();
                    let vol = m[j] / rho[j];
                    let grad = r_ij * k.fac(r);
                    grad_c += grad * (vol * tensile_factor(k.w(r), w_dx));
                    div_r -= vol * D::dot(r_ij, grad);
                }
            });
            if div_r < threshold {
                return D::Vector::default();
            }
            grad_c * (-coefficient * h * D::norm2(v[i]).sqrt() * dt)
        })
        .collect()
}
