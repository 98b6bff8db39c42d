//! The per-step neighbourhood of DFSPH and its two pressure solves (Bender & Koschier 2017, IEEE
//! TVCG 23(3), "Divergence-free SPH for incompressible and viscous fluids", Algorithms 2 and 3).
//!
//! Everything is written in the rest volume V_j = m_j/ρ₀ⱼ of each neighbour and the normalised
//! density ρ̂ = ρ/ρ₀ (as SPlisHSPlasH does, so several fluids share one system):
//! - summation density ρ̂_i = V_i W(0) + Σ_j V_j W_ij over fluid and wall particles (eq. 4 of BK17);
//! - the stiffness κ_i [m²/s²] of a particle gives the pressure acceleration
//!   a_i = −Σ_fluid V_j (κ_i + (ρ₀ⱼ/ρ₀ᵢ) κ_j) ∇W_ij − Σ_wall V_b κ_i ∇W_ib (the wall term of
//!   Akinci et al. 2012 as SPlisHSPlasH's DFSPH uses it). Mirroring the pressure into the wall
//!   (2 κ_i in the wall term, which makes a uniform κ exert no force on a full support) was tried
//!   first: in the hydrostatic tank it drove an odd-even x-oscillation of the column next to a
//!   side wall at 0.2 m/s (20 × the bulk), so it was dropped;
//! - the DFSPH factor α_i = 1/(|Σ_all V_j ∇W_ij|² + Σ_fluid |V_j ∇W_ij|²) (eq. 11 of BK17; 0 when
//!   the denominator vanishes);
//! - the density rate Dρ̂_i/Dt = Σ_all V_j (v_i − v_j)·∇W_ij (wall particles with their velocity).
//!
//! Both solves are the relaxed Jacobi iteration κ_i ← max(κ_i − ω (s_i − (Aκ)_i) α_i/Δ, 0)
//! (without the max, and with the error the mean |s_i − (Aκ)_i|, when the system is `signed`)
//! (ω = ½ in 2D as SPlisHSPlasH, 0.3 in 3D: see [`omega`]) with
//! (Aκ)_i = Δ [Σ_fluid V_j (a_i − a_j)·∇W_ij + Σ_wall V_b a_i·∇W_ib] the change the pressure
//! accelerations make; Δ = dt for the divergence solve (source s_i = −(Dρ̂_i/Dt)⁺) and dt² for the
//! constant-density solve (source s_i = 1 − ρ̂*_i, ρ̂*_i = ρ̂_i + dt Dρ̂_i/Dt with the predicted
//! velocities, eq. 15 of BK17). The error is the mean of the positive part of the predicted
//! compression −(s_i − (Aκ)_i).

use crate::dim::Dim;
use crate::kernel::Kernel;
use crate::neighbours::{Pair, Pairs};
use std::ops::Range;
use crate::scheme::pass::{self, Source, BLOCK};
use crate::terms::{Nothing, State};
use crate::world::World;
use rayon::prelude::*;

/// A wall (or body) neighbour of a fluid particle.
#[derive(Clone, Copy, Debug)]
pub struct WallNb<V> {
    /// Storage index.
    pub j: u32,
    /// V_j ∇_i W_ij.
    pub vgw: V,
}

/// The neighbourhood of every fluid particle for one step, with the sums the solves reuse.
#[derive(Clone, Debug, Default)]
pub struct Hood<V> {
    /// Storage index of each fluid particle (fluid sets in order).
    pub idx: Vec<usize>,
    /// The wall and body neighbours of fluid particle k are `wall[wall_first[k]..wall_first[k + 1]]`
    /// (its fluid neighbours are in `fluid`; a sum over all neighbours takes the fluid ones first,
    /// the order the walk found them in).
    pub wall_first: Vec<u32>,
    /// The wall and body neighbours.
    pub wall: Vec<WallNb<V>>,
    /// ρ̂_i by summation.
    pub rho_hat: Vec<f64>,
    /// α_i.
    pub alpha: Vec<f64>,
    /// −(1/d) Σ_all V_j r_ij·∇W_ij: the normalisation of the SPH gradient (1 in the continuum).
    pub moment: Vec<f64>,
    /// Σ_all V_j ∇W_ij: a_i = −κ_i · this − Σ_fluid ratio κ_j V_j ∇W_ij.
    pub g_all: Vec<V>,
    /// The fluid neighbours, by fluid index (position in `idx`): the two solves iterate over
    /// these only (a wall particle enters them through `g_all`), on dense per-fluid arrays.
    pub fluid_first: Vec<u32>,
    pub fluid: Vec<FluidNb<V>>,
    /// Rest density of each fluid particle (by fluid index) and whether all are equal.
    pub rest: Vec<f64>,
    pub uniform: bool,
    /// Per set: the fluid index of its first particle (fluid sets only, else `usize::MAX`).
    pub set_base: Vec<usize>,
}

/// A fluid neighbour of a fluid particle, by fluid index.
#[derive(Clone, Copy, Debug)]
pub struct FluidNb<V> {
    /// Fluid index of the neighbour.
    pub k: u32,
    /// V_j ∇_i W_ij.
    pub vgw: V,
}

impl<V> Hood<V> {
    /// Number of neighbours (fluid and wall) of fluid particle k.
    #[inline]
    pub fn count(&self, k: usize) -> usize {
        (self.fluid_first[k + 1] - self.fluid_first[k] + self.wall_first[k + 1] - self.wall_first[k]) as usize
    }
    /// Wall and body neighbours of fluid particle k.
    #[inline]
    pub fn wall_of(&self, k: usize) -> &[WallNb<V>] {
        &self.wall[self.wall_first[k] as usize..self.wall_first[k + 1] as usize]
    }
    /// Number of fluid particles.
    pub fn len(&self) -> usize {
        self.idx.len()
    }
    /// Fluid neighbours of fluid particle k.
    #[inline]
    pub fn fluid_of(&self, k: usize) -> &[FluidNb<V>] {
        &self.fluid[self.fluid_first[k] as usize..self.fluid_first[k + 1] as usize]
    }
}

/// The pairs of fluid destinations `dst` (storage indices, one fluid set) with source set `src`
/// (a fluid set or one of the walls the neighbourhood was built with), as the neighbour walk of
/// [`crate::scheme::pass::walk`] stores them at the positions the neighbourhood was built at:
/// the same pairs in the same order, r_ij, r and the kernel factor computed as the walk computes
/// them. The non-pressure pass reads these instead of walking the grids a second time.
pub fn stored_pairs<D: Dim, K: Kernel, const PERIODIC: bool>(hood: &Hood<D::Vector>, k: &K, w: &World<D>, dst: Range<usize>, src: usize, with_w: bool, pairs: &mut Pairs<D>) {
    pairs.clear();
    let (x, per) = (&w.particles.x, &w.periodic);
    let set = &w.sets[src];
    // Fluid index of storage index i: the set's first fluid index plus i's offset in the set.
    let d = w.sets.iter().position(|s| s.range.contains(&dst.start)).expect("a destination in a set");
    let (first, from) = (hood.set_base[d], w.sets[d].range.start);
    let push = |i: usize, j: usize, pairs: &mut Pairs<D>| {
        let r_ij = if PERIODIC { per.wrap(x[i] - x[j]) } else { x[i] - x[j] };
        let r = D::norm2(r_ij).sqrt();
        pairs.list.push(Pair { j: j as u32, r, fac: k.fac(r), w: if with_w { k.w(r) } else { 0.0 }, r_ij });
    };
    for i in dst {
        let kf = first + (i - from);
        if set.is_fluid() {
            for nb in hood.fluid_of(kf) {
                let j = hood.idx[nb.k as usize];
                if set.range.contains(&j) {
                    push(i, j, pairs);
                }
            }
        } else {
            for nb in hood.wall_of(kf) {
                let j = nb.j as usize;
                if set.range.contains(&j) {
                    push(i, j, pairs);
                }
            }
        }
        pairs.first.push(pairs.list.len() as u32);
    }
}

/// Build the neighbourhood of every fluid particle from the world's grids (sorted for the current
/// positions): each fluid particle sees the fluid sets and the sets in `walls`. `vol[i]` is the rest
/// volume of particle i, `rho0[i]` its rest density.
pub fn build<D: Dim, K: Kernel, const PERIODIC: bool>(k: &K, w: &World<D>, walls: &[usize], vol: &[f64], rho0: &[f64]) -> Hood<D::Vector> {
    let walk = w.walk();
    let fluids: Vec<usize> = w.fluid_sets().collect();
    let state = State::<D> { x: &w.particles.x, v: &[], rho: &[], m: &[], pr2: &[], vol: &[], v_wall: &[], wet: &[], rho0: &[] };
    let w0 = k.w(0.0);
    // Fluid index of each fluid particle (its position in `idx`: fluid sets in order).
    let mut pos = vec![u32::MAX; w.len()];
    for (k, i) in fluids.iter().flat_map(|&f| w.sets[f].range.clone()).enumerate() {
        pos[i] = k as u32;
    }
    // Per block: neighbour counts (fluid, wall), the fluid and wall neighbours, the scalar sums.
    type Block<V> = (Vec<(u32, u32)>, Vec<FluidNb<V>>, Vec<WallNb<V>>, Vec<[f64; 3]>, Vec<V>);
    let sources: Vec<usize> = fluids.iter().chain(walls).copied().collect();
    let mut hood = Hood::<D::Vector>::default();
    hood.fluid_first.push(0);
    hood.wall_first.push(0);
    hood.set_base = vec![usize::MAX; w.sets.len()];
    for &f in &fluids {
        let range = w.sets[f].range.clone();
        let starts: Vec<usize> = range.clone().step_by(BLOCK).collect();
        // One pair buffer per source set, kept by each worker across its blocks: a destination's
        // neighbours are then read source by source, the order of the walk, without a list per
        // particle (an allocation per particle and step, 9% of a dam break's time before).
        let blocks: Vec<Block<D::Vector>> = starts
            .par_iter()
            .map_init(
                || vec![Pairs::<D>::default(); sources.len()],
                |bufs, &i0| {
                    let dst = i0..(i0 + BLOCK).min(range.end);
                    let n = dst.len();
                    let mut unused = vec![0.0f64; n];
                    for (&s, pairs) in sources.iter().zip(bufs.iter_mut()) {
                        let src = Source { base: walk.sets[s].range.start, grid: &walk.grids[s] };
                        pass::walk::<D, K, Nothing, Nothing, f64, PERIODIC, true>(k, &walk, &state, dst.clone(), &src, &Nothing, &Nothing, true, pairs, &mut unused);
                    }
                    let mut counts = Vec::with_capacity(n);
                    let (mut fluid, mut wall) = (Vec::new(), Vec::new());
                    let mut scal = Vec::with_capacity(n);
                    let mut vecs = Vec::with_capacity(n);
                    for (kk, i) in dst.clone().enumerate() {
                        let (mut rho, mut mom) = (0.0, 0.0);
                        let (mut g_f, mut g_b, mut sq) = (D::Vector::default(), D::Vector::default(), 0.0);
                        let (nf, nw) = (fluid.len(), wall.len());
                        for (&s, pairs) in sources.iter().zip(bufs.iter()) {
                            let fluid_src = w.sets[s].is_fluid();
                            for q in pairs.of(kk) {
                                let j = q.j as usize;
                                rho += vol[j] * q.w;
                                mom -= vol[j] * q.fac * q.r * q.r / D::N as f64;
                                let vgw = q.r_ij * (q.fac * vol[j]);
                                if fluid_src {
                                    g_f += vgw;
                                    sq += D::norm2(vgw);
                                    fluid.push(FluidNb { k: pos[j], vgw });
                                } else {
                                    g_b += vgw;
                                    wall.push(WallNb { j: q.j, vgw });
                                }
                            }
                        }
                        let g_all = g_f + g_b;
                        let den = D::norm2(g_all) + sq;
                        let alpha = if den > 1e-9 / (w.physics.h * w.physics.h) { 1.0 / den } else { 0.0 };
                        counts.push(((fluid.len() - nf) as u32, (wall.len() - nw) as u32));
                        scal.push([rho + vol[i] * w0, alpha, mom]);
                        vecs.push(g_all);
                    }
                    // Exact size: the blocks all live until they are joined into the neighbourhood.
                    fluid.shrink_to_fit();
                    wall.shrink_to_fit();
                    (counts, fluid, wall, scal, vecs)
                },
            )
            .collect();
        hood.set_base[f] = hood.idx.len();
        hood.idx.extend(range.clone());
        // Exact capacity: growing by doubling left up to half the largest array unused.
        let n = range.len();
        hood.fluid.reserve_exact(blocks.iter().map(|b| b.1.len()).sum());
        hood.wall.reserve_exact(blocks.iter().map(|b| b.2.len()).sum());
        hood.fluid_first.reserve_exact(n);
        hood.wall_first.reserve_exact(n);
        for a in [&mut hood.moment, &mut hood.rho_hat, &mut hood.alpha] {
            a.reserve_exact(n);
        }
        hood.g_all.reserve_exact(n);
        for (counts, fluid, wall, scal, vecs) in blocks {
            for (cf, cw) in counts {
                let (lf, lw) = (*hood.fluid_first.last().unwrap_or(&0), *hood.wall_first.last().unwrap_or(&0));
                hood.fluid_first.push(lf + cf);
                hood.wall_first.push(lw + cw);
            }
            hood.fluid.extend(fluid);
            hood.wall.extend(wall);
            for [r, a, m] in scal {
                hood.moment.push(m);
                hood.rho_hat.push(r);
                hood.alpha.push(a);
            }
            hood.g_all.extend(vecs);
        }
    }
    hood.rest = hood.idx.iter().map(|&i| rho0[i]).collect();
    hood.uniform = hood.rest.windows(2).all(|p| p[0] == p[1]);
    hood
}

/// Dρ̂_i/Dt = Σ_all V_j (v_i − v_j)·∇W_ij for every fluid particle.
pub fn density_rate<D: Dim>(hood: &Hood<D::Vector>, v: &[D::Vector]) -> Vec<f64> {
    (0..hood.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|k| {
            let vi = v[hood.idx[k]];
            let fluid = hood.fluid_of(k).iter().map(|nb| D::dot(vi - v[hood.idx[nb.k as usize]], nb.vgw));
            fluid.chain(hood.wall_of(k).iter().map(|nb| D::dot(vi - v[nb.j as usize], nb.vgw))).sum()
        })
        .collect()
}

/// Pressure acceleration of every fluid particle (one per fluid particle) from κ (storage-wide).
pub fn pressure_accel<D: Dim>(hood: &Hood<D::Vector>, kappa: &[f64]) -> Vec<D::Vector> {
    let dense: Vec<f64> = hood.idx.iter().map(|&i| kappa[i]).collect();
    let mut a = vec![D::Vector::default(); hood.len()];
    accel_dense::<D>(hood, &dense, &mut a);
    a
}

/// a_k = −κ_k Σ_all V_j ∇W_kj − Σ_fluid (ρ₀ⱼ/ρ₀ₖ) κ_j V_j ∇W_kj, κ and a by fluid index.
fn accel_dense<D: Dim>(hood: &Hood<D::Vector>, kappa: &[f64], a: &mut [D::Vector]) {
    a.par_iter_mut().enumerate().with_min_len(256).for_each(|(k, a)| {
        let mut s = hood.g_all[k] * (-kappa[k]);
        if hood.uniform {
            for nb in hood.fluid_of(k) {
                s -= nb.vgw * kappa[nb.k as usize];
            }
        } else {
            let r0 = hood.rest[k];
            for nb in hood.fluid_of(k) {
                let j = nb.k as usize;
                s -= nb.vgw * ((hood.rest[j] / r0) * kappa[j]);
            }
        }
        *a = s;
    });
}

/// What one solve reached.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Solve {
    /// Iterations taken.
    pub iterations: usize,
    /// Mean predicted compression at the last iteration (per step for the divergence solve:
    /// mean (Dρ̂/Dt)⁺ · dt), a fraction of ρ₀.
    pub error: f64,
    /// It reached the tolerance within the iteration cap.
    pub converged: bool,
}

/// The linear system of one solve.
pub struct System<'a> {
    /// Source s_i per fluid particle.
    pub source: &'a [f64],
    /// Δ: dt (divergence) or dt² (density).
    pub delta: f64,
    /// Tolerance on the mean error (in the units of the source).
    pub tolerance: f64,
    /// Fewest and most iterations.
    pub iterations: (usize, usize),
    /// Particles whose residual is left out (too few neighbours, divergence solve), if any.
    pub skip: Option<&'a [bool]>,
    /// Jacobi relaxation weight ω.
    pub omega: f64,
    /// Signed κ (no clamp at 0) and the error as the mean |residual|, for flows without a free
    /// surface (`simulation.dfsph.negative_pressure`).
    pub signed: bool,
}

/// Jacobi relaxation weight ω per dimension: SPlisHSPlasH's 0.5 in 2D. In 3D (Wendland C2 at
/// h = 1.3 dx: ~73 neighbours against SPlisHSPlasH's ~33 with its cubic kernel of support 2 dx)
/// 0.5 diverged: the 3D dam break (`cases/dam_break_3d.toml`, dx = 0.0146 m, adami2012 walls)
/// blew up at step 13 with ω = 0.5 and ran to t = 0.3 s with 1.3% peak compression and 15
/// density iterations a step with ω = 0.3 (0.2: 23 iterations). In 2D, 0.3 needed 35 iterations
/// a step on the peers' dam break against 22 with 0.5.
pub fn omega(dimension: usize) -> f64 {
    if dimension == 2 {
        0.5
    } else {
        0.3
    }
}

/// Relaxed Jacobi iterations on κ (storage-wide; only fluid entries are read or written) until the
/// mean error is within the tolerance (and the fewest iterations are done) or the cap is reached;
/// returns what was reached and leaves κ in `kappa`.
pub fn solve<D: Dim>(hood: &Hood<D::Vector>, sys: &System<'_>, kappa: &mut [f64]) -> Solve {
    solve_with::<D>(hood, sys, kappa, None)
}

/// The accelerations that moving boundary particles (free rigid bodies) take from κ within a
/// solve, written at their storage indices (the others are left at zero).
pub type Response<'a, V> = &'a dyn Fn(&[f64], &mut [V]);

/// [`solve`] with boundary particles that respond to κ: (Aκ)_i then also holds
/// −Δ Σ_wall V_b a_b(κ)·∇W_ib, so the solve sees a body give way under the pressure it feels.
pub fn solve_with<D: Dim>(hood: &Hood<D::Vector>, sys: &System<'_>, kappa: &mut [f64], response: Option<Response<'_, D::Vector>>) -> Solve {
    let n = hood.len();
    let mut out = Solve::default();
    if n == 0 {
        out.converged = true;
        return out;
    }
    let (min_it, max_it) = sys.iterations;
    // Dense per-fluid copies: κ, the accelerations, the update and the residual error.
    let mut kap: Vec<f64> = hood.idx.iter().map(|&i| kappa[i]).collect();
    let mut next = vec![0.0; n];
    let mut err = vec![0.0; n];
    let mut acc = vec![D::Vector::default(); n];
    // Accelerations of the boundary particles that respond to κ (storage-wide), if any.
    let moving = response.is_some();
    let mut wall_acc = if moving { vec![D::Vector::default(); kappa.len()] } else { Vec::new() };
    while out.iterations < max_it {
        accel_dense::<D>(hood, &kap, &mut acc);
        if let Some(r) = response {
            for (k, &i) in hood.idx.iter().enumerate() {
                kappa[i] = kap[k];
            }
            r(kappa, &mut wall_acc);
        }
        let (acc, kap_ref, wall_acc) = (&acc, &kap, &wall_acc);
        next.par_iter_mut().zip(err.par_iter_mut()).enumerate().with_min_len(256).for_each(|(k, (new, e))| {
            let ai = acc[k];
            let mut ap = D::dot(ai, hood.g_all[k]);
            for nb in hood.fluid_of(k) {
                ap -= D::dot(acc[nb.k as usize], nb.vgw);
            }
            if moving {
                for nb in hood.wall_of(k) {
                    ap -= D::dot(wall_acc[nb.j as usize], nb.vgw);
                }
            }
            ap *= sys.delta;
            let r = sys.source[k] - ap;
            let raw = kap_ref[k] - sys.omega * r * hood.alpha[k] / sys.delta;
            *new = if sys.signed { raw } else { raw.max(0.0) };
            let skipped = sys.skip.is_some_and(|s| s[k]);
            *e = if skipped { 0.0 } else if sys.signed { r.abs() } else { (-r).max(0.0) };
        });
        std::mem::swap(&mut kap, &mut next);
        // In index order: the same sum on any number of threads.
        let total: f64 = err.iter().sum();
        out.iterations += 1;
        out.error = total / n as f64;
        if out.error <= sys.tolerance && out.iterations >= min_it {
            out.converged = true;
            break;
        }
    }
    for (k, &i) in hood.idx.iter().enumerate() {
        kappa[i] = kap[k];
    }
    out
}
