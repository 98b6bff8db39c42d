//! Rigid bodies in the divergence-free scheme: the two-way coupling of Akinci et al. 2012
//! ("Versatile rigid-fluid coupling for incompressible SPH", ACM TOG 31(4), §4) as SPlisHSPlasH's
//! DFSPH uses it.
//!
//! A pressure-coupled body's solid particles are boundary particles of the pressure solves (they
//! are in the scheme's wall list): each has the rest volume V_k = dxᵈ/S of the fluid's lattice
//! (S the lattice sum, as wall particles), enters the summation density ρ̂_i (Akinci eq. 4 with
//! the volume of eq. 5 replaced by the lattice one: the body's particles continue the fluid's
//! lattice, so a particle next to a body at rest has ρ̂ = 1), the density rate with its rigid
//! velocity v_k = V + Ω × (r_k − R), and the pressure acceleration as −V_k κ_i ∇W_ik.
//!
//! Before the constant-density solve the body particles take the body's predicted velocity (gravity
//! and non-pressure reactions, as the fluid's v*), and inside both solves a free body responds to
//! the pressure of each iteration ([`solve`], Gissler et al. 2019 in its simplest form).
//!
//! The body feels the exact opposite of that pressure force (Akinci eq. 10–11): per body
//! particle F_k = Σ_i m_i (κ_i + κᵛ_i) V_k ∇_i W_ik over its fluid neighbours i (κᵛ of the
//! divergence solve, κ of the constant-density solve: both impulses dt·a went into the fluid's
//! velocity), plus the reactions of the non-pressure pair terms (viscosity, contact with walls
//! and other bodies), so fluid + body momentum is conserved. The body is then stepped with the
//! fluid's symplectic Euler: V, L += dt (F/M + g, T), then R, Q move by dt with the new V, Ω
//! (prescribed bodies take their motion law's state at t + dt), and its particles are placed at
//! the new pose before the neighbourhood.

use super::solvers::{self, Hood, Solve, System};
use crate::body::{from3, to3, Dynamics};
use glam::{DQuat, DVec3};
use crate::dim::Dim;
use crate::error::StepError;
use crate::particles::SetKind;
use crate::scheme::Stage;
use crate::terms::registry::Terms;
use crate::terms::ForceCore;
use crate::world::World;

/// The non-pressure terms a body particle feels from set `src` in the DFSPH force pass: the
/// registry's terms without its pressure core (the pressure reaction comes from the solves), but
/// with the contact core against walls and other bodies.
pub(super) fn reaction_terms<D: Dim>((core, terms): Terms<D, D::Vector, ForceCore>) -> Terms<D, D::Vector, ForceCore> {
    match core {
        Some(c @ ForceCore::BoundaryForce(_)) => (Some(c), terms),
        _ => (None, terms),
    }
}

/// True for a set the pressure solves see as a moving boundary: a pressure-coupled body.
pub(super) fn is_solid_body(kind: SetKind) -> bool {
    matches!(kind, SetKind::Body { solid: true, .. })
}

/// Storage-wide pressure reaction F_k = Σ_i m_i (κ_i + κᵛ_i) V_k ∇_i W_ik on every wall and body
/// particle (zero elsewhere), with κ, κᵛ as applied in this step. Summed serially over the fluid
/// particles in neighbourhood order, so the result does not depend on the thread count.
pub(super) fn pressure_reaction<D: Dim>(hood: &Hood<D::Vector>, kappa: &[f64], kappa_v: &[f64], m: &[f64]) -> Vec<D::Vector> {
    let mut f = vec![D::Vector::default(); m.len()];
    for (k, &i) in hood.idx.iter().enumerate() {
        let s = m[i] * (kappa[i] + kappa_v[i]);
        if s == 0.0 {
            continue;
        }
        for nb in hood.wall_of(k) {
            f[nb.j as usize] += nb.vgw * s;
        }
    }
    f
}

/// A free body's rigid response inside a solve.
struct Rigid {
    /// Its particles' storage indices and their arms Q s_k.
    range: std::ops::Range<usize>,
    arms: Vec<DVec3>,
    mass: f64,
    inertia: DVec3,
    orientation: DQuat,
    planar: bool,
}

impl Rigid {
    /// Linear and angular acceleration from force `f` and torque `t`.
    fn accelerations(&self, mut f: DVec3, t: DVec3) -> (DVec3, DVec3) {
        if self.planar {
            f.z = 0.0;
            return (f / self.mass, DVec3::new(0.0, 0.0, t.z / self.inertia.z));
        }
        let q = self.orientation;
        (f / self.mass, q * ((q.inverse() * t) / self.inertia))
    }
}

/// A pressure solve in which the free bodies give way (the rigid response of Gissler et al. 2019,
/// "Interlinked SPH pressure solvers for strong fluid-rigid coupling", ACM TOG 38(1), in its
/// simplest form): each iteration the pressure force of the current κ on each free body,
/// F = Σ_i m_i κ_i V_k ∇W_ik, gives it the accelerations F/M and I⁻¹T, and its particles'
/// a_k = A + α × (r_k − R) enter (Aκ)_i like a fluid neighbour's. Without it the solve saw the body
/// as infinitely heavy and a light body chattered. Bodies held (`fixed_until`) or prescribed do
/// not respond. The sums run serially in neighbourhood order (thread-count independent).
pub(super) fn solve<D: Dim>(w: &World<D>, hood: &Hood<D::Vector>, sys: &System<'_>, kappa: &mut [f64]) -> Solve {
    let rigid: Vec<Rigid> = w
        .bodies
        .iter()
        .filter_map(|b| match b.dynamics {
            Dynamics::Free { mass, inertia, fixed_until } if w.time >= fixed_until => Some(Rigid {
                range: b.particles.clone(),
                arms: b.local.iter().map(|s| b.orientation * *s).collect(),
                mass,
                inertia: DVec3::from_array(inertia),
                orientation: b.orientation,
                planar: b.planar,
            }),
            _ => None,
        })
        .collect();
    if rigid.is_empty() {
        return solvers::solve::<D>(hood, sys, kappa);
    }
    let mut owner = vec![u32::MAX; w.len()];
    for (r, b) in rigid.iter().enumerate() {
        owner[b.range.clone()].fill(r as u32);
    }
    // (fluid particle, body particle, m_i V_k ∇W_ik) of every fluid–free-body pair.
    let mut pairs = Vec::new();
    for (k, &i) in hood.idx.iter().enumerate() {
        for nb in hood.wall_of(k) {
            if owner[nb.j as usize] != u32::MAX {
                pairs.push((i, nb.j as usize, to3::<D>(nb.vgw * w.particles.m[i])));
            }
        }
    }
    let response = |kappa: &[f64], a: &mut [D::Vector]| {
        let mut ft = vec![(DVec3::ZERO, DVec3::ZERO); rigid.len()];
        for &(i, j, mv) in &pairs {
            let r = owner[j] as usize;
            let fk = mv * kappa[i];
            ft[r].0 += fk;
            ft[r].1 += rigid[r].arms[j - rigid[r].range.start].cross(fk);
        }
        for (b, &(f, t)) in rigid.iter().zip(&ft) {
            let (lin, ang) = b.accelerations(f, t);
            for (j, arm) in b.range.clone().zip(&b.arms) {
                a[j] = from3::<D>(lin + ang.cross(*arm));
            }
        }
    };
    solvers::solve_with::<D>(hood, sys, kappa, Some(&response))
}

/// Before the constant-density solve: give the body particles their predicted rigid velocity
/// v*_k = V* + Ω* × (r_k − R), with V*, Ω* after a kick by gravity and the non-pressure reactions
/// (in `a`) alone (a prescribed body: its velocity at t + dt), as the fluid's v* = v + dt a^np. The
/// solve then sees the body's fall under gravity within the step; with vⁿ it saw it a step late,
/// and a light floating body chattered on the fluid (F from 0 to 3 M g from step to step).
pub(super) fn predict<D: Dim>(w: &mut World<D>, dt: f64, damp: f64) {
    let (g, t0) = (w.gravity3(), w.time);
    for b in &w.bodies {
        let mut p = b.clone();
        p.gather(&w.particles);
        match p.dynamics {
            crate::body::Dynamics::Free { .. } => p.kick(dt, g, damp, t0),
            crate::body::Dynamics::Prescribed { .. } => p.drift(0.0, t0 + dt),
        }
        for (i, s) in b.particles.clone().zip(&b.local) {
            let arm = b.orientation * *s;
            w.particles.v[i] = crate::body::from3::<D>(p.velocity + p.omega.cross(arm));
        }
    }
}

/// After the constant-density solve: add the pressure reaction `f` ([`pressure_reaction`]) to the
/// body particles' non-pressure reactions (in `a`, per unit particle mass), gather force and torque, kick the bodies through
/// the constraint hook (`damp` the optional initial relaxation), move them by dt and place their
/// particles (position, rigid velocity) at the new pose.
pub(super) fn advance<D: Dim>(w: &mut World<D>, f: &[D::Vector], dt: f64, damp: f64) -> Result<(), StepError> {
    if w.bodies.is_empty() {
        return Ok(());
    }
    for set in w.sets.iter().filter(|s| is_solid_body(s.kind)) {
        for k in set.range.clone() {
            let ps = &mut w.particles;
            ps.a[k] += f[k] * (1.0 / ps.m[k]);
        }
    }
    w.gather_bodies();
    let (g, t0, t1) = (w.gravity3(), w.time, w.time + dt);
    if let Err(msg) = w.constraints.kick(&mut w.bodies, dt, g, damp, t0) {
        return Err(w.fail(w.bodies[0].particles.start, "constraint", msg));
    }
    for b in &mut w.bodies {
        b.drift(dt, t1);
    }
    if let Err(msg) = w.constraints.after_drift(&mut w.bodies, t1) {
        return Err(w.fail(w.bodies[0].particles.start, "constraint", msg));
    }
    w.place_bodies();
    Ok(())
}

/// For force gauges: the pressure reaction `f` of both solves on every fixed wall particle, as an
/// acceleration per unit particle mass (gauge force = Σ m_k a_k over its wall particles, the exact
/// opposite of the wall term −Σ_b V_b κ_i ∇W_ib the fluid felt). The viscous reaction of the walls
/// is not included (the dfsph force pass has no wall destinations).
pub(super) fn wall_reaction<D: Dim>(w: &mut World<D>, f: &[D::Vector]) {
    for set in w.sets.iter().filter(|s| matches!(s.kind, SetKind::Wall { .. } | SetKind::SolidWall { .. })) {
        for k in set.range.clone() {
            let ps = &mut w.particles;
            ps.a[k] = f[k] * (1.0 / ps.m[k]);
        }
    }
}

/// The `sph check` stage of the body dynamics (None without bodies).
pub(super) fn stage<D: Dim>(w: &World<D>) -> Option<Stage> {
    if w.bodies.is_empty() {
        return None;
    }
    let mut lines = vec![
        format!(
            "{} bodies: pressure reaction F_k = Σ_i m_i (κ_i + κᵛ_i) V_k ∇W_ik (Akinci et al. 2012) + non-pressure reactions → gather → {} → x += dt v (symplectic Euler) → place",
            w.bodies.len(),
            w.constraints.describe().lines().next().unwrap_or_default()
        ),
    ];
    lines.insert(0, "before the density solve: body particles take the predicted rigid velocity V* + Ω* × r (gravity and non-pressure reactions)".into());
    lines.insert(1, "in both solves: free bodies respond to each iteration's κ, a_k = F/M + I⁻¹T × r_k in (Aκ)_i (Gissler et al. 2019)".into());
    lines.push(format!("body particles: rest volume dxᵈ/lattice sum, in the density sum, density rate (rigid velocity) and pressure term; {} body particles", w.bodies.iter().map(|b| b.particles.len()).sum::<usize>()));
    Some(Stage { name: "body dynamics".into(), lines })
}
