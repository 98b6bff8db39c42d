//! Rigid bodies made of particles: solid particles carrying the fluid's extrapolated pressure
//! (Adami, Hu & Adams 2012; the default) or boundary force particles (Monaghan & Kajtar 2009;
//! Kajtar & Monaghan 2008), chosen per body by its coupling.
//!
//! A body's particles sit at fixed body-frame offsets s_k from its centre of mass R:
//! r_k = R + Q s_k, v_k = V + Ω × (r_k - R). The force on the body is the exact opposite of what its
//! particles exert on the fluid plus the contact forces from other bodies and walls,
//! F = Σ_k m_k a_k (a_k the reaction each particle feels), and the torque T = Σ_k (Q s_k) × m_k a_k.
//! A free body obeys M dV/dt = F + M g, dL/dt = T, Ω = Q I⁻¹ Qᵀ L; it is stepped with the fluid's
//! drift-kick-drift scheme (drift R and Q with V and Ω, kick V and L with the mid-step F and T), so
//! fluid + body momentum is conserved to round-off. A prescribed body follows a [`Motion`].

pub mod constraints;
pub mod joints;
pub mod linked;
pub mod state;
pub mod motion;
pub mod shape;
pub mod skin;

pub use constraints::{Constraints, Unconstrained};
pub use linked::Linked;
pub use state::BodyState;
pub use motion::Motion;
pub use shape::Shape;
pub use skin::Skin;

use crate::dim::Dim;
use crate::particles::Particles;
use glam::{DQuat, DVec3};

/// How a body moves.
#[derive(Clone, Debug, PartialEq)]
pub enum Dynamics {
    /// Moved by the forces on it.
    Free {
        /// Mass [kg] (per metre of depth in 2D).
        mass: f64,
        /// Principal moments of inertia in the body frame [kg m²] (2D: z is used).
        inertia: [f64; 3],
        /// Held at rest until this time [s] (forces are still measured).
        fixed_until: f64,
    },
    /// Follows a motion law; the fluid does not move it.
    Prescribed {
        /// Displacement and angle against time.
        motion: Motion,
        /// Rotation centre at t = 0 [m].
        pivot: DVec3,
        /// Rotation axis (unit; z in 2D).
        axis: DVec3,
    },
}

/// One rigid body and its state.
#[derive(Clone, Debug)]
pub struct Body {
    /// Scene name.
    pub name: String,
    /// Free or prescribed.
    pub dynamics: Dynamics,
    /// Boundary group of its particles (their `material`).
    pub group: u16,
    /// Global ids of its particles (in member order).
    pub members: Vec<u64>,
    /// Storage indices of its particles (its particle set), member k at `particles.start + k`.
    pub particles: std::ops::Range<usize>,
    /// Body-frame offsets of those particles from the centre of mass [m].
    pub local: Vec<DVec3>,
    /// Centre of mass at t = 0 [m].
    pub center0: DVec3,
    /// Centre of mass [m].
    pub position: DVec3,
    /// Velocity of the centre of mass [m/s].
    pub velocity: DVec3,
    /// Orientation (body frame → world).
    pub orientation: DQuat,
    /// Angular momentum about the centre of mass [kg m²/s] (free bodies).
    pub angular_momentum: DVec3,
    /// Angular velocity [rad/s].
    pub omega: DVec3,
    /// Acceleration of the centre of mass [m/s²]: the motion law's (prescribed) or that of the
    /// last kick (free; zero while held).
    pub acceleration: DVec3,
    /// Angular acceleration [rad/s²], as `acceleration`.
    pub angular_acceleration: DVec3,
    /// Force on the body from fluid and contacts at the last evaluation (gravity excluded) [N].
    pub force: DVec3,
    /// Torque about the centre of mass at the last evaluation [N m].
    pub torque: DVec3,
    /// Largest |s_k| [m].
    pub radius: f64,
    /// Motion confined to the plane (2D).
    pub planar: bool,
}

/// Ω = Q I⁻¹ Qᵀ L of a 3D body with principal moments `inertia` at orientation `q`.
fn spin(q: DQuat, inertia: [f64; 3], l: DVec3) -> DVec3 {
    q * ((q.inverse() * l) / DVec3::from_array(inertia))
}

/// `q` turned by the rotation vector `turn` (unchanged for a zero turn).
fn turned(q: DQuat, turn: DVec3) -> DQuat {
    if turn.length_squared() > 0.0 {
        (DQuat::from_scaled_axis(turn) * q).normalize()
    } else {
        q
    }
}

/// `D::Vector` → 3 components.
pub fn to3<D: Dim>(v: D::Vector) -> DVec3 {
    let mut a = [0.0; 3];
    for (i, c) in a.iter_mut().enumerate().take(D::N) {
        *c = D::get(v, i);
    }
    DVec3::from_array(a)
}

/// 3 components → `D::Vector` (z dropped in 2D).
pub fn from3<D: Dim>(v: DVec3) -> D::Vector {
    D::from_slice(&v.to_array())
}

impl Body {
    /// A body whose particles (ids `members`, world positions `points` at t = 0) surround a
    /// centre of mass `center`.
    pub fn new(name: String, dynamics: Dynamics, group: u16, members: Vec<u64>, points: &[[f64; 3]], center: DVec3, planar: bool) -> Self {
        let local: Vec<DVec3> = points.iter().map(|p| DVec3::from_array(*p) - center).collect();
        let radius = local.iter().map(|s| s.length()).fold(0.0, f64::max);
        let mut b = Body {
            name,
            dynamics,
            group,
            members,
            particles: 0..0,
            local,
            center0: center,
            position: center,
            velocity: DVec3::ZERO,
            orientation: DQuat::IDENTITY,
            angular_momentum: DVec3::ZERO,
            omega: DVec3::ZERO,
            acceleration: DVec3::ZERO,
            angular_acceleration: DVec3::ZERO,
            force: DVec3::ZERO,
            torque: DVec3::ZERO,
            radius,
            planar,
        };
        if let Dynamics::Prescribed { .. } = b.dynamics {
            b.prescribe(0.0);
        }
        b
    }

    /// Set the initial velocity and angular velocity of a free body.
    pub fn set_velocity(&mut self, v: DVec3, omega: DVec3) {
        self.velocity = v;
        if let Dynamics::Free { inertia, .. } = self.dynamics {
            let omega = if self.planar { DVec3::new(0.0, 0.0, omega.z) } else { omega };
            // L = Q I Qᵀ Ω (the body frame may be turned: a mesh body's principal axes).
            let q = self.orientation;
            self.angular_momentum = q * (DVec3::from_array(inertia) * (q.inverse() * omega));
            self.omega = omega;
        }
    }

    /// Make `axes` (the rotation from the body frame to the world) the body frame at t = 0: the
    /// orientation becomes `axes` and the particles' body-frame offsets are turned back by it, so
    /// they stay where they are. For a mesh body, whose principal axes need not be x, y, z.
    pub fn set_frame(&mut self, axes: DQuat) {
        let back = axes.inverse();
        for s in &mut self.local {
            *s = back * *s;
        }
        self.orientation = axes;
        self.update_omega();
    }

    /// Mass [kg], infinite for prescribed bodies.
    pub fn mass(&self) -> f64 {
        match self.dynamics {
            Dynamics::Free { mass, .. } => mass,
            Dynamics::Prescribed { .. } => f64::INFINITY,
        }
    }

    /// Rotation angle about z [rad] (the 2D angle; for 3D bodies the z part of the rotation).
    pub fn angle(&self) -> f64 {
        2.0 * self.orientation.z.atan2(self.orientation.w)
    }

    /// Ω = Q I⁻¹ Qᵀ L (z only in 2D).
    fn update_omega(&mut self) {
        if let Dynamics::Free { inertia, .. } = self.dynamics {
            self.omega = if self.planar {
                DVec3::new(0.0, 0.0, self.angular_momentum.z / inertia[2])
            } else {
                spin(self.orientation, inertia, self.angular_momentum)
            };
        }
    }

    /// State of a prescribed body at time `t`.
    fn prescribe(&mut self, t: f64) {
        if let Dynamics::Prescribed { motion, pivot, axis } = &self.dynamics {
            let (d, theta) = motion.at(t);
            let q = DQuat::from_axis_angle(*axis, theta);
            let pivot_now = *pivot + DVec3::from_array(d);
            let c = pivot_now + q * (self.center0 - *pivot);
            let (v, w) = motion.rate(t);
            let (a, alpha) = motion.acceleration(t);
            let (w_dir, alpha_dir, arm) = (*axis * w, *axis * alpha, c - pivot_now);
            // Velocity and acceleration of the centre: translation plus rotation about the pivot.
            self.velocity = DVec3::from_array(v) + w_dir.cross(arm);
            self.acceleration = DVec3::from_array(a) + alpha_dir.cross(arm) + w_dir.cross(w_dir.cross(arm));
            self.angular_acceleration = alpha_dir;
            self.position = c;
            self.orientation = q;
            self.omega = w_dir;
        }
    }

    /// First or second half-step drift: position and orientation move by `half` with the current
    /// velocities (free) or are set to their values at `t_new` (prescribed).
    pub fn drift(&mut self, half: f64, t_new: f64) {
        match self.dynamics {
            Dynamics::Free { .. } => {
                self.position += self.velocity * half;
                self.orientation = turned(self.orientation, self.omega * half);
                self.update_omega();
            }
            Dynamics::Prescribed { .. } => self.prescribe(t_new),
        }
    }

    /// The second half-step drift, after the kick: as [`Body::drift`], but a free 3D body turns
    /// with the angular velocity at the *end* of the half step, Ω(Q₁) = Q₁ I⁻¹ Q₁ᵀ L, found by
    /// fixed-point iteration (Q₁ = exp(½dt Ω(Q₁)) Q_½). This is the adjoint of the first half's
    /// explicit turn, so the step is symmetric (time-reversible) and an asymmetric body's kinetic
    /// energy ½ Ω·L is kept to second order in dt (with the explicit turn twice it was first order).
    /// Planar bodies, whose Ω does not depend on Q, and prescribed bodies drift as in `drift`.
    pub fn drift_back(&mut self, half: f64, t_new: f64) {
        let Dynamics::Free { inertia, .. } = self.dynamics else { return self.drift(half, t_new) };
        if self.planar {
            return self.drift(half, t_new);
        }
        self.position += self.velocity * half;
        let start = self.orientation;
        let mut q = start;
        for _ in 0..50 {
            let next = turned(start, spin(q, inertia, self.angular_momentum) * half);
            let moved = (next - q).length();
            q = next;
            if moved < 1e-15 {
                break;
            }
        }
        self.orientation = q;
        self.update_omega();
    }

    /// Kick: V += dt (F/M + g), L += dt T (free bodies not held), then scale by `damp` (the
    /// optional initial relaxation).
    pub fn kick(&mut self, dt: f64, gravity: DVec3, damp: f64, time: f64) {
        if let Dynamics::Free { mass, inertia, fixed_until } = self.dynamics {
            if time < fixed_until {
                self.velocity = DVec3::ZERO;
                self.angular_momentum = DVec3::ZERO;
                self.acceleration = DVec3::ZERO;
                self.angular_acceleration = DVec3::ZERO;
            } else {
                let mut f = self.force / mass + gravity;
                let mut t = self.torque;
                if self.planar {
                    f.z = 0.0;
                    t = DVec3::new(0.0, 0.0, t.z);
                }
                self.velocity = (self.velocity + f * dt) * damp;
                self.angular_momentum = (self.angular_momentum + t * dt) * damp;
                // dΩ/dt ≈ Q I⁻¹ Qᵀ T (the gyroscopic Ω × L part left out).
                let (i, q) = (DVec3::from_array(inertia), self.orientation);
                self.acceleration = f;
                self.angular_acceleration =
                    if self.planar { DVec3::new(0.0, 0.0, t.z / i.z) } else { q * ((q.inverse() * t) / i) };
            }
            self.update_omega();
        }
    }

    /// Put the body's particles where its state says, with their rigid velocity, and their rigid
    /// acceleration in `a` (read by the solid pressure pass before the force pass replaces it with
    /// the reaction).
    pub fn place<D: Dim>(&self, ps: &mut Particles<D>) {
        let (w, alpha) = (self.omega, self.angular_acceleration);
        for (i, s) in self.particles.clone().zip(&self.local) {
            let arm = self.orientation * *s;
            ps.x[i] = from3::<D>(self.position + arm);
            ps.v[i] = from3::<D>(self.velocity + w.cross(arm));
            ps.a[i] = from3::<D>(self.acceleration + alpha.cross(arm) + w.cross(w.cross(arm)));
        }
    }

    /// Sum the reactions on the body's particles (in `ps.a`, per unit particle mass) into force and torque.
    pub fn gather<D: Dim>(&mut self, ps: &Particles<D>) {
        let (mut f, mut t) = (DVec3::ZERO, DVec3::ZERO);
        for (i, s) in self.particles.clone().zip(&self.local) {
            let fk = to3::<D>(ps.a[i]) * ps.m[i];
            f += fk;
            t += (self.orientation * *s).cross(fk);
        }
        self.force = f;
        self.torque = t;
    }

    /// Bound on the speed of any of its particles [m/s].
    pub fn speed_bound(&self) -> f64 {
        self.velocity.length() + self.omega.length() * self.radius
    }

    /// Bound on the acceleration of any of its particles [m/s²] (free bodies; 0 when prescribed).
    pub fn acceleration_bound(&self, gravity: DVec3) -> f64 {
        match self.dynamics {
            Dynamics::Free { mass, inertia, .. } => {
                let i_min = if self.planar { inertia[2] } else { inertia.iter().cloned().fold(f64::MAX, f64::min) };
                (self.force / mass + gravity).length() + self.torque.length() / i_min * self.radius
            }
            Dynamics::Prescribed { .. } => 0.0,
        }
    }

    /// True when the state is finite.
    pub fn is_finite(&self) -> bool {
        self.position.is_finite() && self.velocity.is_finite() && self.orientation.is_finite() && self.angular_momentum.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_rotation_keeps_angular_momentum_and_spins_at_l_over_i() {
        let pts = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]];
        let mut b = Body::new("b".into(), Dynamics::Free { mass: 2.0, inertia: [2.0; 3], fixed_until: 0.0 }, 0, vec![0, 1], &pts, DVec3::ZERO, true);
        b.set_velocity(DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 0.0, 0.5));
        for _ in 0..100 {
            b.drift(0.005, 0.0);
            b.kick(0.01, DVec3::ZERO, 1.0, 0.0);
            b.drift(0.005, 0.0);
        }
        assert!((b.angle() - 0.5).abs() < 1e-12, "{}", b.angle());
        assert!((b.position.x - 1.0).abs() < 1e-12);
        assert!((b.omega.z - 0.5).abs() < 1e-15);
    }

    #[test]
    fn torque_free_asymmetric_top_keeps_l_and_energy() {
        // 3D free rotation (Euler's equations): L is constant in the world frame and the kinetic
        // energy ½ Ω·L is conserved to second order in the step (explicit turn, kick, implicit
        // turn; with the explicit turn in both halves it was first order: 4.8e-5 → 2.4e-5 on the
        // welded pair of joints/tests/spatial.rs).
        let d = Dynamics::Free { mass: 1.0, inertia: [1.0, 2.0, 3.0], fixed_until: 0.0 };
        let mut b = Body::new("top".into(), d, 0, vec![0], &[[0.0; 3]], DVec3::ZERO, false);
        b.set_velocity(DVec3::ZERO, DVec3::new(0.3, 1.0, 0.2));
        let (l0, e0) = (b.angular_momentum, 0.5 * b.omega.dot(b.angular_momentum));
        let run = |dt: f64| {
            let mut b = b.clone();
            let mut worst = 0.0_f64;
            for _ in 0..(5.0 / dt) as usize {
                b.drift(0.5 * dt, 0.0);
                b.kick(dt, DVec3::ZERO, 1.0, 0.0);
                b.drift_back(0.5 * dt, 0.0);
                worst = worst.max((0.5 * b.omega.dot(b.angular_momentum) - e0).abs() / e0);
            }
            (b, worst)
        };
        let ((b1, e1), (b2, e2)) = (run(2e-3), run(1e-3));
        println!("asymmetric top, 5 s: energy error {e1:.2e} at dt 2e-3, {e2:.2e} at 1e-3 (ratio {:.2})", e1 / e2);
        assert!((b2.angular_momentum - l0).length() < 1e-14);
        assert!(e2 < 1e-5 && e1 / e2 > 3.5, "energy {e1:e} -> {e2:e}");
        assert!(b2.orientation.angle_between(DQuat::IDENTITY) > 0.5 && b1.is_finite(), "it turned");
        // Stepped back with −dt it returns to the start (the two half drifts are adjoint).
        let mut c = b2.clone();
        for _ in 0..5000 {
            c.drift(-0.5e-3, 0.0);
            c.kick(-1e-3, DVec3::ZERO, 1.0, 0.0);
            c.drift_back(-0.5e-3, 0.0);
        }
        let back = (c.orientation - b.orientation).length().min((c.orientation + b.orientation).length());
        assert!(back < 1e-10, "reversal {back:e}");
    }

    #[test]
    fn prescribed_rotation_about_a_pivot() {
        let m = Motion::Ramp { velocity: [0.0; 3], angular_velocity: std::f64::consts::FRAC_PI_2, start: 0.0, end: 1.0 };
        let d = Dynamics::Prescribed { motion: m, pivot: DVec3::ZERO, axis: DVec3::Z };
        let mut b = Body::new("p".into(), d, 0, vec![0], &[[1.0, 0.0, 0.0]], DVec3::new(1.0, 0.0, 0.0), true);
        b.drift(0.0, 1.0);
        assert!((b.position - DVec3::new(0.0, 1.0, 0.0)).length() < 1e-12, "{:?}", b.position);
        b.drift(0.0, 0.5);
        // Mid-ramp the centre moves tangentially at Ω r = π/2.
        let v = b.velocity;
        assert!((v.length() - std::f64::consts::FRAC_PI_2).abs() < 1e-6 && v.dot(b.position).abs() < 1e-6, "{v:?}");
    }
}
