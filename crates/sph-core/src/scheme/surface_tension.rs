//! Surface tension between two fluids (`[[surface_tension]]`) by the continuum surface force
//! (CSF) of Morris 2000, "Simulating surface tension with smoothed particle hydrodynamics",
//! Int. J. Numer. Meth. Fluids 33, 333–353 (doi 10.1002/1097-0363(20000615)33:3<333::AID-FLD11>3.0.CO;2-7),
//! with the curvature normalised as in the reproducing divergence of Adami, Hu & Adams 2010,
//! "A new surface-tension formulation for multi-phase SPH using a reproducing divergence
//! approximation", J. Comput. Phys. 229, 5011–5021 (doi 10.1016/j.jcp.2010.03.022).
//!
//! Three steps, each its own neighbour pass over the particles of the pair's two fluids (walls
//! and other fluids take no part), run only when a scene names the term:
//! 1. colour c = 1 in the first fluid, 0 in the second; its gradient (Morris eq. 17)
//!    n_i = Σ_j V_j (c_j − c_i) ∇_i W_ij, V_j = m_j/ρ_j. The normal of particle i is *reliable*
//!    when |n_i| > 0.01/h (Morris eqs. 19–21); n̂ = n/|n| there, and 0 elsewhere;
//! 2. curvature κ_i = −∇·n̂ over the reliable neighbours only (Morris's correction), with the
//!    divergence normalised by the first moment of the kernel gradient over the same neighbours
//!    (Adami et al. 2010, as PySPH's `AdamiReproducingDivergence`, with φ_ij = 1 since both fluids
//!    share one colour):
//!    ∇·n̂_i = d Σ_j V_j (n̂_i − n̂_j)·∇_i W_ij / Σ_j V_j r_ij·∇_i W_ij;
//! 3. force per unit volume σ κ n (Morris eq. 25), so a_i += σ κ_i n_i / ρ_i on reliable
//!    particles. κ > 0 for a drop of the first fluid (n points inward), κ < 0 for a bubble of it;
//!    in both cases the force points into the enclosed fluid and the pressure there is higher by
//!    σ/R in 2D (2σ/R in 3D), the Laplace law that tests/surface_tension.rs checks.
//!
//! Why this combination: Morris's CSF takes the physical σ (Hysing et al. 2009 case 1 asks for
//! σ = 24.5 as given; pairwise cohesion models such as Akinci 2013 need σ calibrated), and the
//! difference form of the colour gradient gives no spurious normals away from the interface or
//! beside walls. Morris divides the truncated divergence by Σ V_j W_ij; the Adami normalisation by
//! Σ V_j r_ij·∇W_ij is exact for a linear normal field on any neighbourhood symmetric under
//! reflection, which the band of reliable particles is to first order, at the same cost.
//!
//! Limits: not momentum-conserving (Σ_i m_i a_i = σ Σ_i V_i κ_i n_i is zero only for a symmetric
//! interface; tests/surface_tension.rs measures the drift); no contact angle (a wall is not part
//! of the colour field, so an interface meeting a wall feels no wall adhesion); the capillary
//! time-step limit dt ≤ 0.25 √(ρ̄ h³/(2π σ)) is
//! [`crate::physics::Physics::capillary_dt`], one of [`crate::world::World::next_dt`]'s limits.

use super::stages::neighbour_sums;
use crate::dim::Dim;
use crate::kernel::Kernel;
use crate::particles::SetKind;
use crate::physics::SurfaceTension;
use crate::world::World;

/// Reliable-normal threshold ε h: a normal counts where |n| > ε/h (Morris 2000, eqs. 19–21).
pub const NORMAL_THRESHOLD: f64 = 0.01;

/// The interface of one pair of fluids: the particles with a reliable normal.
#[derive(Clone, Debug)]
pub struct Interface<D: Dim> {
    /// Storage index of each reliable particle.
    pub index: Vec<usize>,
    /// Its colour gradient n = ∇c [1/m] (the discrete delta is |n|).
    pub n: Vec<D::Vector>,
    /// Its curvature κ [1/m] (positive where the first fluid is convex).
    pub kappa: Vec<f64>,
}

/// Fluid sets of the pair, each with its colour.
fn pair_sets<D: Dim>(w: &World<D>, pair: &SurfaceTension) -> Vec<(usize, f64)> {
    w.fluid_sets()
        .filter_map(|s| match w.sets[s].kind {
            SetKind::Fluid { fluid } if fluid == pair.fluids.0 => Some((s, 1.0)),
            SetKind::Fluid { fluid } if fluid == pair.fluids.1 => Some((s, 0.0)),
            _ => None,
        })
        .collect()
}

/// Normals and curvature of the interface between the pair's fluids at the current state
/// (steps 1 and 2 of the module doc: two neighbour passes).
pub fn interface<D: Dim, K: Kernel, const PERIODIC: bool>(k: &K, w: &World<D>, pair: &SurfaceTension) -> Interface<D> {
    let sets = pair_sets(w, pair);
    let srcs: Vec<usize> = sets.iter().map(|&(s, _)| s).collect();
    let (x, m, rho) = (&w.particles.x, &w.particles.m, &w.particles.rho);
    let mut colour = vec![0.0f64; w.len()];
    for &(s, c) in &sets {
        colour[w.sets[s].range.clone()].fill(c);
    }
    // Step 1: colour gradient, unit normal where reliable.
    let threshold = NORMAL_THRESHOLD / w.physics.h;
    let mut n = vec![D::Vector::default(); w.len()];
    let mut unit = vec![D::Vector::default(); w.len()];
    let mut reliable = vec![false; w.len()];
    for &s in &srcs {
        let sums = neighbour_sums::<D, K, D::Vector, PERIODIC>(k, &w.walk(), x, s, &srcs, |acc, i, j, _w, fac, r_ij| {
            let dc = colour[j] - colour[i];
            if dc != 0.0 {
                *acc += r_ij * (fac * dc * m[j] / rho[j]);
            }
        });
        for (kk, i) in w.sets[s].range.clone().enumerate() {
            let norm = D::norm2(sums[kk]).sqrt();
            n[i] = sums[kk];
            if norm > threshold {
                unit[i] = sums[kk] * (1.0 / norm);
                reliable[i] = true;
            }
        }
    }
    // Step 2: curvature over reliable neighbours, reproducing-divergence normalisation.
    let mut out = Interface::<D> { index: Vec::new(), n: Vec::new(), kappa: Vec::new() };
    let d = D::N as f64;
    for &s in &srcs {
        let sums = neighbour_sums::<D, K, (f64, f64), PERIODIC>(k, &w.walk(), x, s, &srcs, |acc, i, j, _w, fac, r_ij| {
            if reliable[i] && reliable[j] {
                let vj = m[j] / rho[j];
                acc.0 += vj * fac * D::dot(unit[i] - unit[j], r_ij);
                acc.1 += vj * fac * D::dot(r_ij, r_ij);
            }
        });
        for (kk, i) in w.sets[s].range.clone().enumerate() {
            let (num, den) = sums[kk];
            if reliable[i] && den < 0.0 {
                out.index.push(i);
                out.n.push(n[i]);
                out.kappa.push(-d * num / den);
            }
        }
    }
    out
}

/// Add the surface-tension acceleration σ κ n/ρ of every named pair to `a` (storage-wide).
pub fn add_accelerations<D: Dim, K: Kernel, const PERIODIC: bool>(k: &K, w: &World<D>, a: &mut [D::Vector]) {
    for pair in &w.physics.surface_tension {
        let it = interface::<D, K, PERIODIC>(k, w, pair);
        for ((&i, &n), &kappa) in it.index.iter().zip(&it.n).zip(&it.kappa) {
            a[i] += n * (pair.sigma * kappa / w.particles.rho[i]);
        }
    }
}

/// What `sph check` prints for the named pairs.
pub fn describe<D: Dim>(w: &World<D>) -> Vec<String> {
    let mats = &w.physics.materials;
    w.physics
        .surface_tension
        .iter()
        .map(|p| {
            format!(
                "{} | {}: surface tension σ = {} N/m, CSF (Morris 2000; curvature by Adami et al. 2010's reproducing divergence; normals where |∇c| > {}/h)",
                mats[p.fluids.0].name, mats[p.fluids.1].name, p.sigma, NORMAL_THRESHOLD
            )
        })
        .collect()
}
