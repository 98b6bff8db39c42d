//! Stages that several schemes share: the equation of state, the pressure of solid particles
//! extrapolated from the fluid (Adami, Hu & Adams 2012), the mirrored velocity of wall and solid
//! particles for no-slip viscous terms, and particle shifting. Each runs the shared neighbour walk.

use super::pass::{self, Source, BLOCK};
use crate::dim::Dim;
use crate::equations::eos::Tait;
use crate::equations::shifting::{surface_threshold, tensile_factor};
use crate::kernel::Kernel;
use crate::neighbours::{Pairs, Walk};
use crate::terms::{Nothing, State};
use crate::particles::SetKind;
use crate::world::World;
use rayon::prelude::*;
use std::ops::AddAssign;

/// Sum `add(acc, j, w, fac, r_ij)` over the neighbours in sets `srcs` of every particle of set
/// `dst`, in a fixed order; one result per particle of `dst`.
#[allow(clippy::too_many_arguments)]
pub fn neighbour_sums<D: Dim, K: Kernel, O: Copy + Default + Send + Sync, const PERIODIC: bool>(
    k: &K,
    walk: &Walk<'_, D>,
    x: &[D::Vector],
    dst: usize,
    srcs: &[usize],
    add: impl Fn(&mut O, usize, usize, f64, f64, D::Vector) + Sync + Send,
) -> Vec<O> {
    let range = walk.sets[dst].range.clone();
    let mut out = vec![O::default(); range.len()];
    let state = State::<D> { x, v: &[], rho: &[], m: &[], pr2: &[], vol: &[], v_wall: &[], wet: &[], rho0: &[] };
    out.par_chunks_mut(BLOCK).enumerate().for_each_init(Pairs::<D>::default, |pairs, (c, block)| {
        let i0 = range.start + c * BLOCK;
        let dst_r = i0..i0 + block.len();
        let mut unused = vec![0.0f64; block.len()];
        for &s in srcs {
            let src = Source { base: walk.sets[s].range.start, grid: &walk.grids[s] };
            pass::walk::<D, K, Nothing, Nothing, f64, PERIODIC, true>(k, walk, &state, dst_r.clone(), &src, &Nothing, &Nothing, true, pairs, &mut unused);
            for (kk, i) in dst_r.clone().enumerate() {
                for q in pairs.of(kk) {
                    add(&mut block[kk], i, q.j as usize, q.w, q.fac, q.r_ij);
                }
            }
        }
    });
    out
}

/// Pressure from the equation of state for fluid and wall sets; zero for boundary force particles.
pub fn equation_of_state<D: Dim>(w: &mut World<D>) {
    for set in &w.sets {
        let r = set.range.clone();
        match set.kind {
            // Tracers that set the density (salt water) give each fluid particle its own ρ₀.
            SetKind::Fluid { fluid } if !w.particles.rho0.is_empty() => {
                let eos = w.physics.materials[fluid].eos;
                let (p, rho, rho0) = (&mut w.particles.p[r.clone()], &w.particles.rho[r.clone()], &w.particles.rho0[r]);
                p.par_iter_mut().zip(rho.par_iter().zip(rho0.par_iter())).with_min_len(1024).for_each(|(p, (&rho, &rho0))| *p = Tait { rho0, ..eos }.pressure(rho));
            }
            SetKind::Fluid { fluid } | SetKind::Wall { fluid } => {
                let eos = w.physics.materials[fluid].eos;
                let (p, rho) = (&mut w.particles.p[r.clone()], &w.particles.rho[r]);
                p.par_iter_mut().zip(rho.par_iter()).with_min_len(1024).for_each(|(p, &rho)| *p = eos.pressure(rho));
            }
            SetKind::BoundaryForce { .. } | SetKind::Body { solid: false, .. } => w.particles.p[r].fill(0.0),
            SetKind::Body { solid: true, .. } | SetKind::SolidWall { .. } | SetKind::Skin { .. } => {}
        }
    }
}

/// Accumulator of the solid-pressure extrapolation: Σ W, Σ p W, Σ ρ r W per fluid, and the fluid's
/// share Σ V W of the particle's kernel support.
#[derive(Clone, Copy, Default)]
pub struct Extrapolation<V> {
    /// Σ W.
    pub sw: f64,
    /// Σ p W.
    pub sp: f64,
    /// Σ ρ r_wf W.
    pub sr: V,
    /// Σ V W.
    pub sv: f64,
    /// Σ V W r̂_wf: towards the particle from the fluid around it.
    pub sd: V,
}

impl<V: Copy> Extrapolation<V> {
    /// Adami, Hu & Adams (2012) eq. 27: p_w = (Σ p_f W + (g − a_w)·Σ ρ_f r_wf W) / Σ W, for
    /// `g_minus_a` = g − a_w (undefined when Σ W = 0).
    #[inline]
    pub fn pressure<D: Dim<Vector = V>>(&self, g_minus_a: V) -> f64 {
        (self.sp + D::dot(g_minus_a, self.sr)) / self.sw
    }
}

/// The extrapolation sums of every particle of set `dst` over the fluid sets `fluids` around it.
pub fn extrapolation_sums<D: Dim, K: Kernel, const PERIODIC: bool>(k: &K, w: &World<D>, dst: usize, fluids: &[usize]) -> Vec<Extrapolation<D::Vector>> {
    let (p, rho, m) = (&w.particles.p, &w.particles.rho, &w.particles.m);
    neighbour_sums::<D, K, Extrapolation<D::Vector>, PERIODIC>(k, &w.walk(), &w.particles.x, dst, fluids, |acc, _i, j, wv, _fac, r_ij| {
        acc.sw += wv;
        acc.sp += p[j] * wv;
        acc.sr += r_ij * (rho[j] * wv);
        acc.sv += m[j] / rho[j] * wv;
        let r = D::norm2(r_ij).sqrt();
        if r > 0.0 {
            acc.sd += r_ij * (m[j] / rho[j] * wv / r);
        }
    })
}

/// A fixed wall particle whose kernel support fluid and fixed walls fill (Σ_j V_j W, its own
/// V W(0) included) to at least `FULL_SUPPORT`, with the fluid's share at least `FLUID_SHARE`,
/// has no free surface next to it (a lid, a corner under water): it is never dry. Measured on
/// lattices (h = 2 dx): 1.00 under a lid and in its corners (fluid share 0.1–0.3 on the first
/// layer); 0.79 and below for a side wall's first-layer particles at and above a free surface; its
/// inner layers reach 0.95, but the fluid's share there is 0.02.
const FULL_SUPPORT: f64 = 0.9;
/// See [`FULL_SUPPORT`].
const FLUID_SHARE: f64 = 0.05;
/// A lid's inner layers (fluid share below [`FLUID_SHARE`]) count as full when the fluid around
/// them lies within about 25° of straight below (the cosine of the mean direction to it); a side
/// wall's particles above a free surface see the fluid diagonally below, at 45° or more.
const OVER_FLUID: f64 = 0.9;

impl<V: AddAssign> AddAssign for Extrapolation<V> {
    fn add_assign(&mut self, o: Self) {
        self.sw += o.sw;
        self.sp += o.sp;
        self.sr += o.sr;
        self.sv += o.sv;
        self.sd += o.sd;
    }
}

/// Pressure of every solid particle of a pressure-coupled body (Adami, Hu & Adams 2012, eq. 27):
/// p_w = (Σ_f p_f W_wf + (g − a_w)·Σ_f ρ_f r_wf W_wf) / Σ_f W_wf over the fluid around it, so the
/// fluid sees the hydrostatic (and, for a moving body, accelerating) pressure continued into the
/// body; a_w is the particle's rigid acceleration, which `Body::place` leaves in `a`. Its density
/// from the EOS of the fluid with the largest weight around it, its mass from its fixed volume. A
/// solid particle with no fluid in reach gets p = 0, ρ = ρ₀ of the first fluid.
///
/// `wet` gets one entry per particle: 0 for a dry particle of a fixed `adami2012` wall, which the
/// fluid–wall pressure term leaves out ([`crate::terms::wall_pressure`]); 1 for every other
/// particle, bodies' solid particles included. Dry: the hydrostatic term takes the particle's
/// pressure to or below the background pressure p_b while the fluid around it is above p_b
/// (p_w ≤ p_b < Σ p_f W / Σ W), so the fluid's free surface (p = p_b) lies between the fluid and the
/// particle; or no fluid is in reach. A wall under suction in a confined flow (the fluid around it
/// at or below p_b too) stays wet, and without gravity no wall particle is dry. Nor is a particle
/// whose kernel support the fluid and the fixed walls fill ([`FULL_SUPPORT`]): under a lid the
/// extrapolated pressure also falls below p_b, but no free surface lies there, and leaving the lid
/// out let the fluid under it stir at 0.4 m/s in a still, closed tank (tests/tracers.rs).
/// `wall_fill[s]` caches, per particle of fixed-wall set `s`, the walls' share Σ_w V_w W of its
/// support (fixed walls do not move; recomputed when the set's size changes).
pub fn solid_pressure<D: Dim, K: Kernel, const PERIODIC: bool>(k: &K, w: &mut World<D>, wet: &mut Vec<f64>, wall_fill: &mut Vec<Vec<f64>>) {
    wet.clear();
    wet.resize(w.len(), 1.0);
    let g = w.physics.gravity.unwrap_or_default();
    let fluids: Vec<usize> = w.fluid_sets().collect();
    let fixed: Vec<usize> = (0..w.sets.len()).filter(|&s| matches!(w.sets[s].kind, SetKind::SolidWall { .. })).collect();
    wall_fill.resize(w.sets.len(), Vec::new());
    for s in 0..w.sets.len() {
        if !w.sets[s].is_solid() {
            continue;
        }
        // Fixed walls do not accelerate; a body's particles carry their rigid acceleration in `a`.
        let moving = !matches!(w.sets[s].kind, SetKind::SolidWall { .. });
        if !moving && g != D::Vector::default() && wall_fill[s].len() != w.sets[s].range.len() {
            let (m, rho) = (&w.particles.m, &w.particles.rho);
            let mut fill = neighbour_sums::<D, K, f64, PERIODIC>(k, &w.walk(), &w.particles.x, s, &fixed, |acc, _i, j, wv, _fac, _r| {
                *acc += m[j] / rho[j] * wv;
            });
            // The neighbour sums leave the particle itself out: add its own V W(0).
            for (f, i) in fill.iter_mut().zip(w.sets[s].range.clone()) {
                *f += m[i] / rho[i] * k.w(0.0);
            }
            wall_fill[s] = fill;
        }
        // One sum per fluid set, to pick the dominant fluid's EOS.
        let per_fluid: Vec<Vec<Extrapolation<D::Vector>>> = fluids.iter().map(|&f| extrapolation_sums::<D, K, PERIODIC>(k, w, s, &[f])).collect();
        // Tracers that set the rest density (salt water): the Shepard mean ρ₀ of the fluid around
        // each solid particle gives its density, so the wall matches the fluid it supports.
        let rest: Vec<(f64, f64)> = if w.particles.rho0.is_empty() {
            Vec::new()
        } else {
            let rho0 = &w.particles.rho0;
            neighbour_sums::<D, K, (f64, f64), PERIODIC>(k, &w.walk(), &w.particles.x, s, &fluids, |acc, _i, j, wv, _fac, _r| {
                acc.0 += wv;
                acc.1 += rho0[j] * wv;
            })
        };
        let range = w.sets[s].range.clone();
        for (kk, i) in range.enumerate() {
            let mut total = Extrapolation::<D::Vector>::default();
            let mut best = (0.0, 0usize);
            for (fi, sums) in per_fluid.iter().enumerate() {
                total += sums[kk];
                if sums[kk].sw > best.0 {
                    best = (sums[kk].sw, fi);
                }
            }
            let (pw, rw, dry) = if total.sw == 0.0 {
                (0.0, w.physics.materials[0].eos.rho0, true)
            } else {
                let SetKind::Fluid { fluid } = w.sets[fluids[best.1]].kind else { unreachable!("fluid sets") };
                let a_w = if moving { w.particles.a[i] } else { D::Vector::default() };
                let pw = total.pressure::<D>(g - a_w);
                // Under a suction below −B the EOS gives zero density; a floor of ρ₀/10 keeps the
                // particle's mass (which follows its density) finite for the guard to report on.
                let mut eos = w.physics.materials[fluid].eos;
                if let Some(&(sw, s0)) = rest.get(kk).filter(|r| r.0 > 0.0) {
                    eos.rho0 = s0 / sw;
                }
                (pw, eos.density(pw).max(0.1 * eos.rho0), pw <= eos.background && total.sp > eos.background * total.sw)
            };
            let full = wall_fill[s].get(kk).is_some_and(|&sw| {
                // Over the fluid (a lid's layers): the fluid around lies straight below.
                let (d, gn) = (D::norm2(total.sd).sqrt(), D::norm2(g).sqrt());
                let over = d > 0.0 && gn > 0.0 && -D::dot(total.sd, g) / (d * gn) >= OVER_FLUID;
                sw + total.sv >= FULL_SUPPORT && (total.sv >= FLUID_SHARE || over)
            });
            if dry && !moving && !full {
                wet[i] = 0.0;
            }
            // The volume m/ρ of a solid particle is fixed (Adami 2012): its mass follows its density.
            let ps = &mut w.particles;
            ps.m[i] *= rw / ps.rho[i];
            ps.p[i] = pw;
            ps.rho[i] = rw;
        }
    }
}

/// Velocity of each wall or solid particle for no-slip viscous terms (Adami, Hu & Adams 2012):
/// 2 v_wall − ṽ, ṽ the Shepard average of the fluid velocity around it; zero for other particles.
pub fn mirrored_velocity<D: Dim, K: Kernel, const PERIODIC: bool>(k: &K, w: &World<D>, out: &mut Vec<D::Vector>) {
    out.clear();
    out.resize(w.len(), D::Vector::default());
    let fluids: Vec<usize> = w.fluid_sets().collect();
    let (v, m, rho) = (&w.particles.v, &w.particles.m, &w.particles.rho);
    for s in 0..w.sets.len() {
        if !(matches!(w.sets[s].kind, SetKind::Wall { .. }) || w.sets[s].is_solid()) {
            continue;
        }
        let sums = neighbour_sums::<D, K, (f64, D::Vector), PERIODIC>(k, &w.walk(), &w.particles.x, s, &fluids, |acc, _i, j, wv, _fac, _r| {
            let wv = wv * m[j] / rho[j];
            acc.0 += wv;
            acc.1 += v[j] * wv;
        });
        for (kk, i) in w.sets[s].range.clone().enumerate() {
            let (sw, sv) = sums[kk];
            let mean = if sw > 0.0 { sv * (1.0 / sw) } else { D::Vector::default() };
            out[i] = v[i] * 2.0 - mean;
        }
    }
}

/// Particle shifting (Lind et al. 2012, JCP 231, 1499; Skillen et al. 2013): the displacement
/// δr = −A h |v| dt ∇C of every fluid particle for a step `dt` (zero at free surfaces), with
/// ∇C = Σ_j V_j [1 + R (W_ij/W(dx))ⁿ] ∇W over fluid, wall and solid neighbours; next to another
/// fluid only the shift along the interface is kept. One entry per storage index (zero for other
/// sets).
pub fn shifting<D: Dim, K: Kernel, const PERIODIC: bool>(k: &K, w: &World<D>, coefficient: f64, dt: f64) -> Vec<D::Vector> {
    let w_dx = k.w(w.physics.dx);
    let threshold = surface_threshold(D::N);
    let h = w.physics.h;
    let mut out = vec![D::Vector::default(); w.len()];
    let srcs: Vec<usize> = (0..w.sets.len()).filter(|&s| w.sets[s].has_pressure()).collect();
    let (v, m, rho) = (&w.particles.v, &w.particles.m, &w.particles.rho);
    for f in w.fluid_sets() {
        let sums = neighbour_sums::<D, K, (D::Vector, f64), PERIODIC>(k, &w.walk(), &w.particles.x, f, &srcs, |acc, _i, j, wv, fac, r_ij| {
            let vol = m[j] / rho[j];
            acc.0 += r_ij * (fac * vol * tensile_factor(wv, w_dx));
            acc.1 -= vol * D::dot(r_ij, r_ij * fac);
        });
        // Several fluids: the shift of a particle near another fluid keeps only its component along
        // the interface (normal n = Σ_{j ∈ other fluids} V_j ∇W), so shifting never moves particles
        // across an interface (the sum above counts every fluid, so the interface is no surface).
        let others: Vec<usize> = w.fluid_sets().filter(|&o| o != f).collect();
        let normals = if w.physics.multi_fluid.is_some() && !others.is_empty() {
            neighbour_sums::<D, K, D::Vector, PERIODIC>(k, &w.walk(), &w.particles.x, f, &others, |acc, _i, j, _wv, fac, r_ij| {
                *acc += r_ij * (fac * m[j] / rho[j]);
            })
        } else {
            Vec::new()
        };
        for (kk, i) in w.sets[f].range.clone().enumerate() {
            let (grad_c, div_r) = sums[kk];
            if div_r >= threshold {
                let mut dr = grad_c * (-coefficient * h * D::norm2(v[i]).sqrt() * dt);
                if let Some(&n) = normals.get(kk) {
                    let n2 = D::norm2(n);
                    if n2 > 0.0 {
                        dr -= n * (D::dot(dr, n) / n2);
                    }
                }
                out[i] = dr;
            }
        }
    }
    out
}
