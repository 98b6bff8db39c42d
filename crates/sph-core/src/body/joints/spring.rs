//! Linear springs and dashpots between body points or a body point and a fixed world point
//! (mooring lines, power take-off).

use super::Constraints;
use crate::body::{Body, Dynamics};
use glam::DVec3;

/// The explicit spring forces are stable for ω dt < 2 (ω² = k w, w the end points' inverse
/// effective mass) and explicit dampers for c w dt < 2; the adaptive step keeps
/// dt ≤ SPRING_DT × 2/rate, a quarter of the stability limit (the spring's period then spans at
/// least 4π steps: ~1% period error).
pub const SPRING_DT: f64 = 0.25;

/// The stiffest explicit spring of a set of constraints: its rate (ω or c w) [1/s], what sets it
/// (`k` or `c`), and the spring or hinge it belongs to.
#[derive(Clone, Debug, PartialEq)]
pub struct SpringRate {
    /// max(√(k w), c w) [1/s]; the step is unstable above dt = 2/rate.
    pub rate: f64,
    /// "stiffness" or "damping".
    pub key: &'static str,
    /// Spring or joint name.
    pub name: String,
    /// Whether it is a hinge's rotational spring (else a `[[spring]]`).
    pub hinge: bool,
}

/// 1/m and 1/I of a free body: I_z when planar, the smallest principal moment in 3D (an upper
/// bound of the inverse inertia about any axis); (0, 0) for the world or a prescribed body.
fn inverse(bodies: &[Body], e: Option<usize>) -> (f64, f64) {
    match e.map(|i| &bodies[i]) {
        Some(Body { dynamics: Dynamics::Free { mass, inertia, .. }, planar, .. }) => {
            (1.0 / mass, 1.0 / if *planar { inertia[2] } else { inertia.iter().copied().fold(f64::MAX, f64::min) })
        }
        _ => (0.0, 0.0),
    }
}

/// A linear spring–damper: tension T = k (ℓ − ℓ₀) + c dℓ/dt along the line between its two end
/// points (T > 0 pulls them together), optionally tension-only (a slack mooring line).
#[derive(Clone, Debug, PartialEq)]
pub struct Spring {
    /// Name.
    pub name: String,
    /// First end's body (None = a fixed world point).
    pub a: Option<usize>,
    /// Second end's body (None = a fixed world point).
    pub b: Option<usize>,
    /// End on a, body frame (world point if a is None).
    pub(super) s_a: DVec3,
    /// End on b, body frame (world point if b is None).
    pub(super) s_b: DVec3,
    /// Planar ends (forces in the plane, torque about z only).
    pub(super) planar: bool,
    /// Rest length ℓ₀ \[m\].
    pub rest: f64,
    /// Stiffness k [N/m] (per metre of depth in 2D).
    pub stiffness: f64,
    /// Damping c [N s/m].
    pub damping: f64,
    /// T = max(T, 0): the line goes slack instead of pushing.
    pub tension_only: bool,
}

/// What a spring did at the last [`Constraints::add_spring_forces`].
#[derive(Clone, Debug, PartialEq)]
pub struct SpringReport {
    /// Spring name.
    pub name: String,
    /// Length ℓ \[m\].
    pub length: f64,
    /// Extension ℓ − ℓ₀ \[m\].
    pub extension: f64,
    /// Extension rate dℓ/dt [m/s].
    pub rate: f64,
    /// Tension T \[N\] (positive pulls the ends together).
    pub tension: f64,
    /// Power dissipated by the damper, c (dℓ/dt)² (0 while slack) \[W\].
    pub dissipated: f64,
}

/// World position and velocity of a point fixed on end `e`, with its arm from the centre (z
/// dropped when `planar`).
fn end(bodies: &[Body], e: Option<usize>, s: DVec3, planar: bool) -> (DVec3, DVec3, DVec3) {
    let flat = |v: DVec3| if planar { DVec3::new(v.x, v.y, 0.0) } else { v };
    match e {
        Some(i) => {
            let b = &bodies[i];
            let arm = flat(b.orientation * s);
            let p = b.position + arm;
            let v = b.velocity + b.omega.cross(arm);
            (flat(p), flat(v), arm)
        }
        None => (s, DVec3::ZERO, DVec3::ZERO),
    }
}

impl Constraints {
    /// The stiffest explicit spring or damper (None without any): each `[[spring]]` with
    /// w = Σ_ends (1/m + |s|²/I), an upper bound of the inverse effective mass along the line
    /// for any orientation, and each hinge's rotational spring with w = Σ 1/I (the hinge's
    /// damper is implicit and sets no limit).
    pub fn stiffest(&self, bodies: &[Body]) -> Option<SpringRate> {
        let mut best: Option<SpringRate> = None;
        let mut consider = |rate: f64, key: &'static str, name: &str, hinge: bool| {
            if rate > 0.0 && !matches!(&best, Some(b) if b.rate >= rate) {
                best = Some(SpringRate { rate, key, name: name.to_string(), hinge });
            }
        };
        for s in &self.springs {
            let w: f64 = [(s.a, s.s_a), (s.b, s.s_b)]
                .iter()
                .map(|&(e, arm)| {
                    let (im, ii) = inverse(bodies, e);
                    im + arm.length_squared() * ii
                })
                .sum();
            consider((s.stiffness * w).sqrt(), "stiffness", &s.name, false);
            consider(s.damping * w, "damping", &s.name, false);
        }
        for j in &self.joints {
            if let Some(d) = j.damper {
                let w = inverse(bodies, j.a).1 + inverse(bodies, j.b).1;
                consider((d.stiffness * w).sqrt(), "stiffness", &j.name, true);
            }
        }
        best
    }

    /// Add every spring's force F = ±T n and torque arm × F to the bodies' `force` and
    /// `torque` (call after the fluid forces are gathered, before [`Constraints::solve_kick`]).
    /// Evaluated at the bodies' current (mid-step) positions and velocities.
    pub fn add_spring_forces(&self, bodies: &mut [Body]) -> Vec<SpringReport> {
        let mut out = Vec::with_capacity(self.springs.len());
        for s in &self.springs {
            let (pa, va, arm_a) = end(bodies, s.a, s.s_a, s.planar);
            let (pb, vb, arm_b) = end(bodies, s.b, s.s_b, s.planar);
            let d = pb - pa;
            let len = d.length();
            let n = if len > 0.0 { d / len } else { DVec3::ZERO };
            let rate = n.dot(vb - va);
            let mut tension = s.stiffness * (len - s.rest) + s.damping * rate;
            if s.tension_only && tension < 0.0 {
                tension = 0.0;
            }
            let fa = n * tension;
            for (e, f, arm) in [(s.a, fa, arm_a), (s.b, -fa, arm_b)] {
                if let Some(i) = e {
                    bodies[i].force += f;
                    // In the plane arm × f lies along z alone.
                    bodies[i].torque += arm.cross(f);
                }
            }
            let dissipated = if tension == 0.0 { 0.0 } else { s.damping * rate * rate };
            out.push(SpringReport { name: s.name.clone(), length: len, extension: len - s.rest, rate, tension, dissipated });
        }
        out
    }
}
