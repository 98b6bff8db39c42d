//! An elastic skin between linked bodies: point-mass skin particles held to each other and to the
//! bodies by linear springs, meeting the fluid as moving solid particles.
//!
//! After Kajtar & Monaghan, "On the fish-like swimming of linked bodies with and without skin"
//! (arXiv:0912.4577): skin particles are joined to each other and anchored to the bodies' boundary
//! particles by linear springs, interact with the fluid like boundary particles, and the total mass
//! of bodies plus skin is held fixed. This repository's construction (scene/skin.rs): the skin
//! fills the gap between each pair of adjacent bodies of a chain (the fluid lattice points inside
//! the pair's convex hull and outside both bodies), so the fluid no longer reaches into the notches
//! at the joints; each skin particle is
//!
//! * anchored to both bodies of its gap by zero-rest-length springs to the body-frame points where
//!   it started, of stiffness (1 − t) k and t k, t ∈ [0, 1] its position along the line between the
//!   two centres (so at rest it sits at the blend of where the two bodies carry it);
//! * linked to the skin particles within 1.5 dx by springs of stiffness k and their start lengths.
//!
//! A skin particle i of mass m_i moves by m_i dv/dt = F_fluid + F_springs, with F_fluid = m'_i a_i,
//! the reaction its solid-particle pair terms put in `a` per unit of its storage mass m'_i (as a
//! body's particles do). It is stepped with the bodies' drift–kick–drift: drift ½dt, springs at the
//! mid-step positions and the start velocities (as the `[[spring]]`s), kick, drift ½dt; each spring
//! pulls its two ends (a skin particle, a body point) with equal and opposite forces, so fluid +
//! bodies + skin keep their momentum to round-off.

use super::joints::SPRING_DT;
use super::{from3, to3, Body, Dynamics};
use crate::dim::Dim;
use crate::particles::Particles;
use glam::DVec3;

/// A spring between two skin particles (local indices) with its rest length.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// First skin particle.
    pub a: usize,
    /// Second skin particle.
    pub b: usize,
    /// Rest length ℓ₀ \[m\].
    pub rest: f64,
    /// Stiffness [N/m].
    pub stiffness: f64,
    /// Damping [N s/m].
    pub damping: f64,
}

/// A zero-rest-length spring from a skin particle to a point fixed on a body.
#[derive(Clone, Debug, PartialEq)]
pub struct Anchor {
    /// Skin particle (local index).
    pub skin: usize,
    /// Body index.
    pub body: usize,
    /// The point in the body frame, from its centre of mass \[m\].
    pub local: DVec3,
    /// Stiffness [N/m].
    pub stiffness: f64,
    /// Damping [N s/m].
    pub damping: f64,
}

/// The skin particles' dynamics: masses, springs and last accelerations.
#[derive(Clone, Debug, PartialEq)]
pub struct Skin {
    /// Storage range of the skin set (member k at `particles.start + k`; its grid keeps that order).
    pub particles: std::ops::Range<usize>,
    /// Mass of each skin particle \[kg\] (per metre of depth in 2D).
    pub mass: Vec<f64>,
    /// Skin–skin springs.
    pub links: Vec<Link>,
    /// Skin–body springs.
    pub anchors: Vec<Anchor>,
    /// Acceleration of each skin particle at the last kick (the solid pressure's wall acceleration).
    pub accel: Vec<DVec3>,
    /// Period on each axis (0 where not periodic), for the springs' minimum-image vectors.
    pub period: [f64; 3],
}

/// The world point and velocity of a body-frame point.
fn body_point(b: &Body, local: DVec3) -> (DVec3, DVec3, DVec3) {
    let arm = b.orientation * local;
    (b.position + arm, b.velocity + b.omega.cross(arm), arm)
}

impl Skin {
    /// Minimum-image difference `to − from` on the periodic axes.
    fn delta(&self, to: DVec3, from: DVec3) -> DVec3 {
        let mut d = (to - from).to_array();
        for (c, &l) in d.iter_mut().zip(&self.period) {
            if l > 0.0 {
                *c -= l * (*c / l).round();
            }
        }
        DVec3::from_array(d)
    }

    /// Put the skin particles' last accelerations into `a` (read by the solid pressure as the
    /// wall's acceleration, Adami et al. 2012 eq. 27), as [`Body::place`] does for a body.
    pub fn place<D: Dim>(&self, ps: &mut Particles<D>) {
        for (i, a) in self.particles.clone().zip(&self.accel) {
            ps.a[i] = from3::<D>(*a);
        }
    }

    /// Drift the skin particles by `half` × their velocities.
    pub fn drift<D: Dim>(&self, ps: &mut Particles<D>, half: f64) {
        for i in self.particles.clone() {
            let v = ps.v[i];
            ps.x[i] += v * half;
        }
    }

    /// The spring forces on each skin particle at the current positions and velocities; adds the
    /// reactions of the anchors to the bodies' `force` and `torque`. Returns the elastic energy.
    fn spring_forces<D: Dim>(&self, ps: &Particles<D>, bodies: &mut [Body], out: &mut [DVec3]) -> f64 {
        let s0 = self.particles.start;
        let x = |k: usize| to3::<D>(ps.x[s0 + k]);
        let v = |k: usize| to3::<D>(ps.v[s0 + k]);
        let mut energy = 0.0;
        for l in &self.links {
            let d = self.delta(x(l.b), x(l.a));
            let len = d.length();
            let n = if len > 0.0 { d / len } else { DVec3::ZERO };
            let tension = l.stiffness * (len - l.rest) + l.damping * n.dot(v(l.b) - v(l.a));
            out[l.a] += n * tension;
            out[l.b] -= n * tension;
            energy += 0.5 * l.stiffness * (len - l.rest).powi(2);
        }
        for an in &self.anchors {
            let (p, vp, arm) = body_point(&bodies[an.body], an.local);
            let d = self.delta(p, x(an.skin));
            let f = d * an.stiffness + (vp - v(an.skin)) * an.damping;
            out[an.skin] += f;
            let b = &mut bodies[an.body];
            b.force -= f;
            b.torque -= arm.cross(f);
            energy += 0.5 * an.stiffness * d.length_squared();
        }
        energy
    }

    /// Elastic energy of the springs at the current state [J] (per metre of depth in 2D).
    pub fn elastic_energy<D: Dim>(&self, ps: &Particles<D>, bodies: &[Body]) -> f64 {
        let mut scratch = bodies.to_vec();
        let mut f = vec![DVec3::ZERO; self.mass.len()];
        self.spring_forces(ps, &mut scratch, &mut f)
    }

    /// Kinetic energy of the skin particles [J].
    pub fn kinetic_energy<D: Dim>(&self, ps: &Particles<D>) -> f64 {
        self.particles.clone().zip(&self.mass).map(|(i, m)| 0.5 * m * D::norm2(ps.v[i])).sum()
    }

    /// Kick: the fluid's reaction (in `ps.a` after a force evaluation) plus the springs at the
    /// mid-step state give the new velocities v = (v + dt F/m)·`damp`; the anchors' reactions
    /// join the bodies' force and torque (call after [`Body::gather`], before the bodies' kick).
    /// In a planar scene the forces stay in the plane.
    pub fn kick<D: Dim>(&mut self, ps: &mut Particles<D>, bodies: &mut [Body], dt: f64, damp: f64, gravity: DVec3) {
        let mut f: Vec<DVec3> = self.particles.clone().map(|i| to3::<D>(ps.a[i]) * ps.m[i]).collect();
        self.spring_forces(ps, bodies, &mut f);
        for (k, i) in self.particles.clone().enumerate() {
            let v0 = to3::<D>(ps.v[i]);
            let v1 = (v0 + (f[k] / self.mass[k] + gravity) * dt) * damp;
            self.accel[k] = (v1 - v0) / dt;
            ps.v[i] = from3::<D>(v1);
        }
    }

    /// The explicit springs' step limit: dt ≤ SPRING_DT × 2/rate, the rate max(√(K/m), C/m) of
    /// the stiffest particle (K, C: the sums of its springs' stiffness and damping, a bound on
    /// their largest eigenvalue with the neighbours' share counted once).
    pub fn max_dt(&self) -> Option<f64> {
        let n = self.mass.len();
        let (mut k, mut c) = (vec![0.0; n], vec![0.0; n]);
        for l in &self.links {
            for e in [l.a, l.b] {
                k[e] += 2.0 * l.stiffness;
                c[e] += 2.0 * l.damping;
            }
        }
        for a in &self.anchors {
            k[a.skin] += a.stiffness;
            c[a.skin] += a.damping;
        }
        let rate = (0..n).map(|i| (k[i] / self.mass[i]).sqrt().max(c[i] / self.mass[i])).fold(0.0, f64::max);
        (rate > 0.0).then(|| SPRING_DT * 2.0 / rate)
    }

    /// Largest skin-particle speed [m/s].
    pub fn max_speed<D: Dim>(&self, ps: &Particles<D>) -> f64 {
        self.particles.clone().map(|i| D::norm2(ps.v[i]).sqrt()).fold(0.0, f64::max)
    }

    /// Total mass of the skin [kg].
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }
}

/// Take `share` [kg] of mass from a free body (its inertia scales with it), so that bodies plus
/// skin keep the bodies' mass (Kajtar & Monaghan). Errors when a body would be left with none.
pub fn take_mass(body: &mut Body, share: f64) -> Result<(), String> {
    if let Dynamics::Free { mass, inertia, .. } = &mut body.dynamics {
        let left = *mass - share;
        if !(left > 0.0) {
            return Err(format!("the skin's share of body `{}` ({share:.4e} kg) is not less than its mass ({:.4e} kg)", body.name, mass));
        }
        let f = left / *mass;
        *mass = left;
        for i in inertia.iter_mut() {
            *i *= f;
        }
    }
    Ok(())
}

/// The state of a skin, for `sph check`, tests and Python.
#[derive(Clone, Debug, PartialEq)]
pub struct SkinReport {
    /// Skin particles.
    pub particles: usize,
    /// Skin–skin springs.
    pub links: usize,
    /// Skin–body anchor springs.
    pub anchors: usize,
    /// Total mass [kg] (taken from the bodies).
    pub mass: f64,
    /// Stiffness of the skin–skin springs [N/m] (the largest, when tables differ).
    pub stiffness: f64,
    /// Kinetic energy of the skin particles [J].
    pub kinetic: f64,
    /// Elastic energy of every spring [J].
    pub elastic: f64,
    /// Largest relative stretch |ℓ − ℓ₀|/ℓ₀ of a skin–skin spring.
    pub max_stretch: f64,
}

impl Skin {
    /// The skin's state now.
    pub fn report<D: Dim>(&self, ps: &Particles<D>, bodies: &[Body]) -> SkinReport {
        let s0 = self.particles.start;
        let max_stretch = self
            .links
            .iter()
            .map(|l| (self.delta(to3::<D>(ps.x[s0 + l.b]), to3::<D>(ps.x[s0 + l.a])).length() - l.rest).abs() / l.rest)
            .fold(0.0, f64::max);
        SkinReport {
            particles: self.mass.len(),
            links: self.links.len(),
            anchors: self.anchors.len(),
            mass: self.total_mass(),
            stiffness: self.links.iter().map(|l| l.stiffness).fold(0.0, f64::max),
            kinetic: self.kinetic_energy(ps),
            elastic: self.elastic_energy(ps, bodies),
            max_stretch,
        }
    }
}
