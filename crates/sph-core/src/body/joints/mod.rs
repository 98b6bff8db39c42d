//! Joints, prescribed gaits and springs between rigid bodies (2D and 3D), solved with Lagrange
//! multipliers inside the drift–kick–drift body step.
//!
//! Method: Kajtar & Monaghan (2008), "SPH simulations of swimming linked bodies", J. Comput.
//! Phys. 227, link bodies by constraint forces found from Lagrange multipliers. Each body has the
//! generalised velocity u = (v, ω) and the inverse mass matrix M⁻¹ = diag(1/m, Q I⁻¹ Qᵀ) (a
//! planar body: q = (x, y, θ), M = diag(m, m, I_z); M⁻¹ = 0 for a prescribed body or a free body
//! still held by `fixed_until`: infinite mass following its own motion). A joint contributes
//! position constraints C(q, t) = 0 with Jacobian J = ∂C/∂q, so that dC/dt = J u − b(t):
//!
//! * hinge (pin): C = p_a − p_b (2 rows; 3 in 3D), p = R + Q s the anchor point on each body;
//!   in 3D (a revolute joint about the axis n fixed in a) also n_a·t_k = 0 for the two vectors
//!   t_1, t_2 ⊥ the axis fixed in b (2 rows, J = ±(n × t_k) on ω);
//! * weld: the hinge rows plus the relative angle about the axis, θ_rel − θ_ref = 0 (3 rows; 6 in
//!   3D, whose axis is then z);
//! * slider (prismatic along an axis n fixed in body a): n⊥·(p_b − p_a) = 0 (t_k·(p_b − p_a) = 0
//!   for both t_k in 3D) and the rotation rows;
//! * a gait on a hinge: θ_rel − θ_ref = φ(t) (one more row, b = φ'(t)), θ_ref the relative
//!   angle when the joint was made. In 3D θ_rel is the turn about n from a reference vector fixed
//!   in a to its copy fixed in b (equal at creation), with J = ∓n on ω_a, ω_b.
//!
//! The 3D rows are the planar ones when n = ẑ; planar joints keep the planar rows (rows.rs), and a
//! 3D double pendulum built in a turned frame follows the planar solver to 9e-14 m (tests).
//!
//! **Kick.** The constraint force is Jᵀλ and the kick becomes
//! u⁺ = u⁻ + dt M⁻¹ (F_ext + Jᵀλ), with J evaluated at the mid-step (drifted) configuration
//! q_{1/2}. λ solves the small dense system (J M⁻¹ Jᵀ) λ = r with, depending on [`VelocityRule`],
//!
//! * `Endpoint` (J u⁺ = b(t₁)): r = (b − J (u⁻ + dt M⁻¹F_ext)) / dt;
//! * `Midpoint` (J (u⁻ + u⁺)/2 = (φ(t₁) − φ(t₀))/dt, 0 for passive rows):
//!   r = 2 (b̄ − J (u⁻ + ½ dt M⁻¹F_ext)) / dt.
//!
//! Time reversibility: flipping the velocities at the end of a step and stepping back retraces
//! the same mid-point q_{1/2} (q₁ − ½dt u⁺ = q_{1/2}), the same J and F_ext, and the kick
//! u⁻ = u⁺ − dt M⁻¹(F_ext + Jᵀλ) with the *same* λ, provided the velocity condition imposed at
//! q_{1/2} is itself symmetric under u⁻ ↔ −u⁺. The `Midpoint` condition J(u⁻ + u⁺)/2 = 0 is
//! (it maps to itself), so that kick is exactly reversible and its constraint force does no work
//! (λ·J(u⁻+u⁺)/2 = 0). The `Endpoint` condition J u⁺ = 0 is not: the reversed step imposes
//! J(q_{1/2}) u⁻ = 0, which the forward step never made true (it made J(q₀) u⁻ = 0 at the
//! previous end point), so it differs from the forward step by O(dt) in the normal velocity
//! component; its constraint force does work of order dt² λ·J̇u per step. Both keep C = O(dt²)
//! (Endpoint) or O(dt³) (Midpoint) per step before projection. `Midpoint` is the default; the
//! tests measure both (double pendulum, 0.8 and −0.5 rad, 10 s each way at dt = 1e-3 s):
//! reversal error 7e-14 (Midpoint, no projection) against 2 (Endpoint, no projection); max
//! energy error with a spring 9.3e-7 m₁gL₁, ratio 4.00 per halving of dt (Midpoint, no
//! projection) against 8.5e-3, ratio 1.9, i.e. first order (Endpoint with projection); with
//! gravity only (a linear potential) the Midpoint kick conserves the energy to round-off,
//! since h F·(u⁻+u⁺)/2 = m g·(q₁ − q₀) exactly.
//!
//! **Projection.** After the second drift, [`Constraints::project`] moves the free bodies by
//! Newton steps δq = M⁻¹Jᵀδλ, (J M⁻¹ Jᵀ) δλ = −C(q, t₁), J re-evaluated each iteration, until
//! |C| < 1e-12 × the joint's size (angle rows: 1e-12 rad), then projects the velocities,
//! u ← u + M⁻¹Jᵀμ, (J M⁻¹ Jᵀ) μ = b(t₁) − J u. Both moves are along M⁻¹Jᵀ, so internal joints
//! keep the total momentum and the centre of mass; the position move at fixed velocities would
//! change Σ m r × v, so for each group of free bodies linked only to each other the velocity
//! solve also restores the group's angular momentum about its centre of mass (one more row whose
//! M⁻¹Jᵀ is a rigid rotation of the group). Hinge forces act at the midpoint of the two anchor
//! points so that their moments cancel even where C ≠ 0 at mid-step. Projection is what keeps
//! the drift at round-off over long runs; it is not part of the symmetric step: the reversed step
//! starts from the projected q₁, not from the drifted one, so reversibility then holds only to
//! the size of the projection corrections: measured 1.2e-5 m at dt = 1e-3 and 1.5e-6 m at
//! dt = 5e-4 (third order) on the test above, against 7e-14 without projection. Without
//! projection the Midpoint drift of the hinge gap stayed bounded near 3e-5 m over 1e5 steps
//! (Endpoint: 0.3 m); with it, 1.4e-14 m.
//!
//! Reported joint forces and torques are λ + μ/dt, the kick's multiplier plus the velocity
//! projection's impulse per step: λ alone is O(dt) off the continuous multiplier (a driven arm's
//! motor torque: 1.6e-4 N m off at dt = 1e-3), the sum is second order (4e-8 N m, 1e-8 at
//! dt = 5e-4). A joint's power is Σ λ_i J_i (u⁻ + u⁺)/2, so Σ power·dt + projection work is the
//! kinetic energy the joints gave.
//!
//! Springs ([`Spring`]) add T n at their end points, T = k (ℓ − ℓ₀) + c dℓ/dt, evaluated at the
//! mid-step positions and the velocities u⁻ (the damper lags by dt/2, a first-order error in the
//! damping only; measured decay rate c/(2m) +2e-4 relative at ω₀ dt = 5e-3).
//!
//! A hinge may carry a rotational spring–damper ([`HingeDamper`], damper.rs): the spring's torque at
//! the mid-step angle joins F_ext; the damper is a soft row g·ū + λ_d/c = 0 of the same kick
//! (2/(c dt) on its diagonal of J M⁻¹ Jᵀ), implicit and unconditionally stable, and its absorbed
//! power c (g·ū)² is exactly the kinetic energy it takes per dt (a damped compound pendulum:
//! E₀ − E − Σ P dt = 1.2e-5 J of 0.18 J absorbed at dt = 1e-3, ratio 4.01 per halving).
//!
//! The engine's step with constraints: drift ½dt; gather fluid forces; [`Constraints::add_spring_forces`];
//! [`Constraints::solve_kick`] (kicks every body: those in no joint through [`Body::kick`]);
//! drift ½dt; [`Constraints::project`]. Call `project` once at t = 0 before the first step so that
//! the initial state satisfies the constraints.
//!
//! Damping (`damp` of the initial relaxation) scales u⁻ before the solve, so the constraints
//! still hold exactly (slightly different from [`Body::kick`], which also scales the force
//! increment). A joint between a planar and a 3D body returns [`JointError::NotPlanar`]. In 3D
//! the kick works on ω with M⁻¹T and leaves out the gyroscopic Ω × L term, as [`Body::kick`]
//! does (the drift's Ω = Q I⁻¹ Qᵀ L carries it).

mod damper;
mod dense;
mod rows;
mod snapshot;
mod solve;
mod spring;
#[cfg(test)]
mod tests;

pub use damper::HingeDamper;
pub use spring::{Spring, SpringRate, SpringReport, SPRING_DT};

use super::Body;
use glam::DVec3;

/// Errors from building or solving the constraints.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum JointError {
    /// J M⁻¹ Jᵀ is singular: the named joints constrain the same motion twice (over-constrained)
    /// or act only on bodies of infinite mass.
    #[error("singular constraint system (redundant or immovable constraints) between joints: {}", .0.join(", "))]
    Singular(Vec<String>),
    /// The joint (or spring) links a planar (2D) body to a 3D one.
    #[error("joint '{0}': links a planar (2D) body to a 3D one")]
    NotPlanar(String),
    /// A 3D joint's axis is zero or not finite.
    #[error("joint '{0}': its axis must be a non-zero vector")]
    BadAxis(String),
    /// A body index is out of range, or both ends are the world / the same body.
    #[error("joint '{0}': bad body indices")]
    BadBodies(String),
    /// The position projection did not reach its tolerance.
    #[error("position projection did not converge: relative residual {0:e}")]
    NoConvergence(f64),
}

/// Which velocity condition the kick imposes (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum VelocityRule {
    /// J(q_{1/2}) (u⁻ + u⁺)/2 = (φ(t₁) − φ(t₀))/dt: symmetric, exactly reversible, workless.
    #[default]
    Midpoint,
    /// J(q_{1/2}) u⁺ = φ'(t₁): the velocity constraint holds exactly after the kick.
    Endpoint,
}

/// A prescribed relative angle φ(t) \[rad\] of a hinge: θ_b − θ_a − θ_ref = φ(t), θ_ref the relative
/// angle when the joint was made (so φ(0) should be 0, or the first projection snaps to it).
#[derive(Clone)]
pub enum Gait {
    /// φ = offset + A sin(ωt + ψ).
    Sinusoid {
        /// A \[rad\].
        amplitude: f64,
        /// ω [rad/s].
        omega: f64,
        /// ψ \[rad\].
        phase: f64,
        /// Constant offset \[rad\].
        offset: f64,
    },
    /// Piecewise-linear through (time, angle) points, held constant outside them.
    Table {
        /// Increasing times \[s\].
        time: Vec<f64>,
        /// Angles \[rad\].
        angle: Vec<f64>,
    },
    /// A user law t ↦ (φ, φ', φ'') (shared, so that a copy of the constraints follows the same law).
    Custom(std::sync::Arc<dyn Fn(f64) -> (f64, f64, f64) + Send + Sync>),
}

impl std::fmt::Debug for Gait {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Gait::Sinusoid { amplitude, omega, phase, offset } => {
                write!(f, "Sinusoid {{ amplitude: {amplitude}, omega: {omega}, phase: {phase}, offset: {offset} }}")
            }
            Gait::Table { time, angle } => write!(f, "Table {{ time: {time:?}, angle: {angle:?} }}"),
            Gait::Custom(_) => write!(f, "Custom(..)"),
        }
    }
}

impl Gait {
    /// (φ, φ', φ'') at time `t` (a table's slope is that of its segment, its φ'' is 0).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match self {
            Gait::Sinusoid { amplitude, omega, phase, offset } => {
                let (s, c) = (omega * t + phase).sin_cos();
                (offset + amplitude * s, amplitude * omega * c, -amplitude * omega * omega * s)
            }
            Gait::Table { time, angle } => {
                let n = time.len();
                if n == 0 {
                    return (0.0, 0.0, 0.0);
                }
                let k = time.partition_point(|&tk| tk <= t);
                if k == 0 {
                    (angle[0], 0.0, 0.0)
                } else if k == n {
                    (angle[n - 1], 0.0, 0.0)
                } else {
                    let slope = (angle[k] - angle[k - 1]) / (time[k] - time[k - 1]);
                    (angle[k - 1] + slope * (t - time[k - 1]), slope, 0.0)
                }
            }
            Gait::Custom(law) => law(t),
        }
    }
}

/// The kind of a joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// Pin: the anchor points coincide (2 rows; +1 with a gait).
    Hinge,
    /// Fixed: pin plus constant relative angle (3 rows).
    Weld,
    /// Prismatic: the anchor of b moves along `axis` (a unit vector fixed in body a, given in
    /// world coordinates at creation) and the relative angle is constant (2 rows).
    Slider {
        /// Axis at creation, world frame.
        axis: DVec3,
    },
}

/// A joint between bodies `a` and `b` (`None` = the world).
#[derive(Clone, Debug)]
pub struct Joint {
    /// Name (used in errors and reports).
    pub name: String,
    /// Hinge, weld or slider.
    pub kind: JointKind,
    /// First body (None = world).
    pub a: Option<usize>,
    /// Second body (None = world).
    pub b: Option<usize>,
    /// Prescribed relative angle (hinges; on a weld or slider it drives the angle row).
    pub gait: Option<Gait>,
    /// Anchor in a's body frame (world point if a is the world).
    s_a: DVec3,
    /// Anchor in b's body frame (world point if b is the world).
    s_b: DVec3,
    /// Slider axis in a's body frame (world if a is the world); in 3D also the hinge's (or the
    /// weld's reference) axis.
    axis_a: DVec3,
    /// Whether the joint is planar (both ends planar bodies or the world): its rows are the
    /// planar solver's (x, y, θ); else the 3D rows of a revolute joint.
    planar: bool,
    /// 3D: two unit vectors ⊥ the axis, in a's frame (world if a is the world).
    perp_a: [DVec3; 2],
    /// 3D: the axis and the same two vectors at creation, in b's frame.
    frame_b: [DVec3; 3],
    /// θ_b − θ_a at creation (planar; 0 in 3D, whose angle is measured from the pose at creation).
    theta_ref: f64,
    /// Length scale for the point rows' tolerance \[m\].
    size: f64,
    /// Multipliers of the last kick, one per row.
    lambda: Vec<f64>,
    /// Power of the joint forces in the last kick, Σ λ_i J_i (u⁻ + u⁺)/2 \[W\].
    power: f64,
    /// Work of the last velocity projection's impulses \[J\].
    projection_work: f64,
    /// Impulses μ of the last velocity projection, one per row [N s].
    impulse: Vec<f64>,
    /// Relative angle (from θ_ref) at the last projection, unwrapped.
    angle: f64,
    /// Rotational spring–damper on a hinge (None: none, nothing computed).
    pub damper: Option<HingeDamper>,
    /// Power the damper took out of the bodies in the last kick, c (ω_b − ω_a)² averaged \[W\].
    damper_power: f64,
    /// Spring–damper torque on body b in the last kick \[N m\].
    damper_torque: f64,
}

/// What a joint does, from the last kick's multipliers and the current state.
#[derive(Clone, Debug, PartialEq)]
pub struct JointReport {
    /// Joint name.
    pub name: String,
    /// Relative angle θ_b − θ_a − θ_ref \[rad\] about the axis, unwrapped.
    pub angle: f64,
    /// (ω_b − ω_a)·axis [rad/s].
    pub angular_velocity: f64,
    /// Constraint force on body b (on the world if b is the world) over the last step \[N\] (per
    /// metre in 2D): (λ + μ/dt) on the point rows, λ the kick's multiplier, μ the impulse of the
    /// velocity projection that ended the step. λ alone is O(dt) off the continuous multiplier
    /// (the projection carries the rest); the sum is the mean force of the step.
    pub force: DVec3,
    /// Joint torque on body b from the rotation rows, (λ + μ/dt) as `force` [N m]: along the
    /// axis the gait's motor torque (0 for a free hinge); in 3D also the moment perpendicular to
    /// the axis that keeps the axes aligned.
    pub torque: DVec3,
    /// The joint's axis in the world frame now (ẑ in 2D): `torque·axis` is the motor torque.
    pub axis: DVec3,
    /// Power the joint put into the bodies during the last kick, Σ λ_i J_i (u⁻ + u⁺)/2
    /// = torque·(ω_b − ω_a) + force·(relative anchor velocity), the velocities averaged over the
    /// kick (so Σ power dt is exactly the kinetic energy the kicks gave) \[W\].
    pub power: f64,
    /// Energy the last velocity projection's impulses put into the bodies, Σ μ_i J_i (u + u')/2
    /// \[J\] (for a gait row this is part of the drive: the projection enforces φ'(t) exactly).
    pub projection_work: f64,
    /// Position residual |p_a − p_b| (slider: the off-axis distance) \[m\].
    pub residual_length: f64,
    /// Angle residual \[rad\] (0 for a plain hinge).
    pub residual_angle: f64,
    /// Torque of the hinge's spring–damper on body b in the last kick, −c Δω̄ − k (θ − θ₀)
    /// \[N m\] (0 without one).
    pub damper_torque: f64,
    /// Power the hinge's damper absorbed in the last kick, c Δω̄² ≥ 0, Δω̄ the relative angular
    /// velocity averaged over the kick \[W\] (exactly the kinetic energy it took, per dt).
    pub damper_power: f64,
}

/// Statistics of one projection.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Projection {
    /// Newton iterations done.
    pub iterations: usize,
    /// Final max |C| / size.
    pub residual: f64,
}

/// All joints and springs of a scene.
#[derive(Clone, Debug, Default)]
pub struct Constraints {
    /// Joints.
    pub joints: Vec<Joint>,
    /// Springs and dampers.
    pub springs: Vec<Spring>,
    /// Velocity condition of the kick.
    pub rule: VelocityRule,
    /// Step of the last kick \[s\].
    dt: f64,
}

fn check_ends(bodies: &[Body], name: &str, a: Option<usize>, b: Option<usize>) -> Result<(), JointError> {
    let bad = |i: Option<usize>| i.is_some_and(|i| i >= bodies.len());
    if bad(a) || bad(b) || a == b {
        return Err(JointError::BadBodies(name.into()));
    }
    if let (Some(a), Some(b)) = (a, b) {
        if bodies[a].planar != bodies[b].planar {
            return Err(JointError::NotPlanar(name.into()));
        }
    }
    Ok(())
}

/// Body-frame offset of world point `p` on end `e` (the point itself for the world), z dropped
/// when `planar`.
fn local_offset(bodies: &[Body], e: Option<usize>, p: DVec3, planar: bool) -> DVec3 {
    let s = local_vector(bodies, e, p - e.map_or(DVec3::ZERO, |i| bodies[i].position));
    if planar {
        DVec3::new(s.x, s.y, 0.0)
    } else {
        s
    }
}

/// A world vector in the body frame of end `e` (unchanged for the world).
fn local_vector(bodies: &[Body], e: Option<usize>, v: DVec3) -> DVec3 {
    e.map_or(v, |i| bodies[i].orientation.inverse() * v)
}

/// Whether a joint between `a` and `b` is planar (its bodies are; the world is either).
fn is_planar(bodies: &[Body], a: Option<usize>, b: Option<usize>) -> bool {
    [a, b].into_iter().flatten().all(|i| bodies[i].planar)
}

/// Planar angle of end `e` (0 for the world).
fn end_angle(bodies: &[Body], e: Option<usize>) -> f64 {
    e.map_or(0.0, |i| bodies[i].angle())
}

/// Wrap to (−π, π].
fn wrap(x: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let y = x - t * (x / t).round();
    if y <= -std::f64::consts::PI {
        y + t
    } else {
        y
    }
}

impl Constraints {
    /// No joints, no springs, the `Midpoint` rule.
    pub fn new() -> Self {
        Self::default()
    }

    #[allow(clippy::too_many_arguments)]
    fn add_joint(&mut self, bodies: &[Body], name: &str, kind: JointKind, a: Option<usize>, b: Option<usize>, anchor: DVec3, axis: DVec3) -> Result<usize, JointError> {
        check_ends(bodies, name, a, b)?;
        let planar = is_planar(bodies, a, b);
        let (s_a, s_b) = (local_offset(bodies, a, anchor, planar), local_offset(bodies, b, anchor, planar));
        let (mut perp_a, mut frame_b) = ([DVec3::ZERO; 2], [DVec3::ZERO; 3]);
        let axis_a = if planar {
            match kind {
                JointKind::Slider { .. } => {
                    let n = local_vector(bodies, a, axis);
                    DVec3::new(n.x, n.y, 0.0).normalize()
                }
                _ => DVec3::X,
            }
        } else {
            if !(axis.is_finite() && axis.length() > 0.0) {
                return Err(JointError::BadAxis(name.into()));
            }
            let n = axis.normalize();
            let t1 = n.any_orthonormal_vector();
            let t2 = n.cross(t1);
            perp_a = [local_vector(bodies, a, t1), local_vector(bodies, a, t2)];
            frame_b = [n, t1, t2].map(|v| local_vector(bodies, b, v));
            local_vector(bodies, a, n)
        };
        let arm = |e: Option<usize>, s: DVec3| if e.is_some() { s.length() } else { 0.0 };
        let size = arm(a, s_a).max(arm(b, s_b)).max([a, b].into_iter().flatten().map(|i| bodies[i].radius).fold(0.0, f64::max));
        let theta_ref = if planar { wrap(end_angle(bodies, b) - end_angle(bodies, a)) } else { 0.0 };
        self.joints.push(Joint {
            name: name.into(),
            kind,
            a,
            b,
            gait: None,
            s_a,
            s_b,
            axis_a,
            planar,
            perp_a,
            frame_b,
            theta_ref,
            size: if size > 0.0 { size } else { 1.0 },
            lambda: Vec::new(),
            power: 0.0,
            projection_work: 0.0,
            impulse: Vec::new(),
            angle: 0.0,
            damper: None,
            damper_power: 0.0,
            damper_torque: 0.0,
        });
        Ok(self.joints.len() - 1)
    }

    /// A hinge (pin) between `a` and `b` (`None` = world) at the world point `anchor` (the bodies'
    /// current state, normally t = 0, fixes the anchor in each body frame). Returns its index.
    /// Between 3D bodies it turns about the world z axis; [`Constraints::revolute`] names the axis.
    pub fn hinge(&mut self, bodies: &[Body], name: &str, a: Option<usize>, b: Option<usize>, anchor: DVec3) -> Result<usize, JointError> {
        self.add_joint(bodies, name, JointKind::Hinge, a, b, anchor, DVec3::Z)
    }

    /// A revolute joint (3D hinge) about `axis` (a world direction at creation; it turns with a)
    /// through `anchor`; between planar bodies the axis is z whatever is given.
    pub fn revolute(&mut self, bodies: &[Body], name: &str, a: Option<usize>, b: Option<usize>, anchor: DVec3, axis: DVec3) -> Result<usize, JointError> {
        self.add_joint(bodies, name, JointKind::Hinge, a, b, anchor, axis)
    }

    /// A weld (fixed joint) between `a` and `b` at `anchor`, as [`Constraints::hinge`].
    pub fn weld(&mut self, bodies: &[Body], name: &str, a: Option<usize>, b: Option<usize>, anchor: DVec3) -> Result<usize, JointError> {
        self.add_joint(bodies, name, JointKind::Weld, a, b, anchor, DVec3::Z)
    }

    /// A slider: the point of b at `anchor` moves along `axis` (world, at creation; it turns with
    /// a), with no relative rotation.
    pub fn slider(&mut self, bodies: &[Body], name: &str, a: Option<usize>, b: Option<usize>, anchor: DVec3, axis: DVec3) -> Result<usize, JointError> {
        self.add_joint(bodies, name, JointKind::Slider { axis }, a, b, anchor, axis)
    }

    /// Prescribe the relative angle of joint `joint`: θ_b − θ_a − θ_ref = φ(t).
    pub fn set_gait(&mut self, joint: usize, gait: Gait) {
        self.joints[joint].gait = Some(gait);
    }

    /// Put a rotational spring–damper on hinge `joint` (module [`damper`](HingeDamper)).
    pub fn set_damper(&mut self, joint: usize, damper: HingeDamper) {
        self.joints[joint].damper = Some(damper);
    }

    /// A linear spring–damper from the world point `pa` on `a` to the world point `pb` on `b`
    /// (`None` = fixed in the world), rest length `rest` (None = the current distance),
    /// stiffness `k` [N/m], damping `c` [N s/m]. Returns its index.
    #[allow(clippy::too_many_arguments)]
    pub fn spring(&mut self, bodies: &[Body], name: &str, a: Option<usize>, pa: DVec3, b: Option<usize>, pb: DVec3, rest: Option<f64>, k: f64, c: f64) -> Result<usize, JointError> {
        check_ends(bodies, name, a, b)?;
        let planar = is_planar(bodies, a, b);
        let (s_a, s_b) = (local_offset(bodies, a, pa, planar), local_offset(bodies, b, pb, planar));
        let flat = |p: DVec3| if planar { DVec3::new(p.x, p.y, 0.0) } else { p };
        let rest = rest.unwrap_or_else(|| (flat(pb) - flat(pa)).length());
        self.springs.push(Spring { name: name.into(), a, b, s_a, s_b, planar, rest, stiffness: k, damping: c, tension_only: false });
        Ok(self.springs.len() - 1)
    }

    /// Which bodies (of `n`) are in at least one joint (springs do not count).
    pub fn involved(&self, n: usize) -> Vec<bool> {
        let mut v = vec![false; n];
        for j in &self.joints {
            for i in [j.a, j.b].into_iter().flatten() {
                if i < n {
                    v[i] = true;
                }
            }
        }
        v
    }
}
