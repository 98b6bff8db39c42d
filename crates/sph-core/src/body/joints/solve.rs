//! The constrained kick, the projection and the reports.

use super::rows::{held, inv_mass, join, set_velocity, spin_rows, split, velocity, Gen, InvMass, Row, RowKind};
use super::{wrap, Constraints, JointError, JointReport, Projection, VelocityRule};
use crate::body::{Body, Dynamics};
use glam::{DQuat, DVec3};

/// Position tolerance of the projection, relative to the joint size (and in rad for angles).
const TOL: f64 = 1e-12;
/// Newton iterations at most.
const MAX_ITER: usize = 30;

impl Constraints {
    /// The constrained kick of the step [t0, t0 + dt], called between the two half drifts (the
    /// bodies at the mid-step configuration, their `force`/`torque` the external ones: fluid,
    /// contacts and springs; gravity is added here). Every body is kicked: bodies in no joint by
    /// [`Body::kick`]; the others by u⁺ = damp·u⁻ + dt M⁻¹(F_ext + M g + Jᵀλ), λ from
    /// (J M⁻¹ Jᵀ) λ = r (module documentation, [`VelocityRule`]). Prescribed bodies keep their
    /// motion; free bodies held by `fixed_until` act as fixed and are left at rest.
    pub fn solve_kick(&mut self, bodies: &mut [Body], dt: f64, gravity: DVec3, damp: f64, t0: f64) -> Result<(), JointError> {
        let n = bodies.len();
        let involved = self.involved(n);
        for (b, inv) in bodies.iter_mut().zip(&involved) {
            if !inv {
                b.kick(dt, gravity, damp, t0);
            }
        }
        if self.joints.is_empty() {
            return Ok(());
        }
        for j in &self.joints {
            super::check_ends(bodies, &j.name, j.a, j.b)?;
        }
        let (t_half, t1) = (t0 + 0.5 * dt, t0 + dt);
        let w: Vec<InvMass> = bodies.iter().map(|b| inv_mass(b, t0)).collect();
        let mut u: Vec<Gen> = vec![[0.0; 6]; n];
        let mut f: Vec<Gen> = vec![[0.0; 6]; n];
        for (i, b) in bodies.iter().enumerate() {
            if !involved[i] || held(b, t0) {
                continue;
            }
            let v = velocity(b);
            if let Dynamics::Free { mass, .. } = b.dynamics {
                u[i] = v.map(|x| damp * x);
                // F/m + g and M⁻¹T (the gyroscopic Ω × L part left out, as Body::kick does).
                let lin = b.force / mass + gravity;
                let lin = if b.planar { DVec3::new(lin.x, lin.y, 0.0) } else { lin };
                f[i] = join(lin, w[i].ang * b.torque);
            } else {
                u[i] = v;
            }
        }
        // Hinge spring–dampers (damper.rs): the spring's torque at the mid-step angle joins the
        // external forces; each damper adds a soft row, always in the midpoint form.
        let mut spring_torque = vec![0.0; self.joints.len()];
        let mut rows = self.rows(bodies, t_half);
        let n_hard = rows.len();
        for (ji, j) in self.joints.iter().enumerate() {
            let Some(d) = j.damper else { continue };
            let axis = j.world_axis(bodies);
            if d.stiffness != 0.0 {
                let rel = j.relative_angle(bodies);
                let tau = -d.stiffness * (j.angle + wrap(rel - j.angle) - d.rest_angle);
                spring_torque[ji] = tau;
                for (e, sign) in [(j.a, -1.0), (j.b, 1.0)] {
                    if let Some(i) = e {
                        let a = w[i].ang * (axis * (sign * tau));
                        for m in 0..3 {
                            f[i][3 + m] += a[m];
                        }
                    }
                }
            }
            if d.damping > 0.0 {
                let mut row = Row::turn(ji, 0.0, j.a, j.b, axis);
                row.soft = 2.0 / (d.damping * dt);
                rows.push(row);
            }
        }
        let r: Vec<f64> = rows
            .iter()
            .map(|row| {
                let jf = row.dot(&f);
                let ju = row.dot(&u);
                if row.soft > 0.0 {
                    return -2.0 * (ju + 0.5 * dt * jf) / dt;
                }
                match self.rule {
                    VelocityRule::Endpoint => {
                        let b = if row.gait { self.joints[row.joint].gait.as_ref().unwrap().eval(t1).1 } else { 0.0 };
                        (b - ju - dt * jf) / dt
                    }
                    VelocityRule::Midpoint => {
                        let b = match (row.gait, self.joints[row.joint].gait.as_ref()) {
                            (true, Some(g)) => (g.eval(t1).0 - g.eval(t0).0) / dt,
                            _ => 0.0,
                        };
                        2.0 * (b - ju - 0.5 * dt * jf) / dt
                    }
                }
            })
            .collect();
        let lambda = self.solve(&rows, &w, &r)?;
        let mut du: Vec<Gen> = vec![[0.0; 6]; n];
        Self::apply(&rows, &w, &lambda, &mut du);
        let mean: Vec<Gen> = (0..n).map(|i| std::array::from_fn(|m| u[i][m] + 0.5 * dt * (f[i][m] + du[i][m]))).collect();
        for (i, b) in bodies.iter_mut().enumerate() {
            if !involved[i] {
                continue;
            }
            if held(b, t0) {
                set_velocity(b, [0.0; 6]);
                b.acceleration = DVec3::ZERO;
                b.angular_acceleration = DVec3::ZERO;
            } else if let Dynamics::Free { .. } = b.dynamics {
                let a: Gen = std::array::from_fn(|m| f[i][m] + du[i][m]);
                set_velocity(b, std::array::from_fn(|m| u[i][m] + dt * a[m]));
                (b.acceleration, b.angular_acceleration) = split(&a);
            }
        }
        for (j, tau) in self.joints.iter_mut().zip(&spring_torque) {
            j.lambda.clear();
            j.power = 0.0;
            j.projection_work = 0.0;
            j.impulse.clear();
            j.damper_torque = *tau;
            j.damper_power = 0.0;
        }
        self.dt = dt;
        for (row, l) in rows[..n_hard].iter().zip(&lambda) {
            let j = &mut self.joints[row.joint];
            j.lambda.push(*l);
            j.power += l * row.dot(&mean);
        }
        // A damper's multiplier is its torque on b; the kinetic energy it takes is −λ g·ū dt.
        for (row, l) in rows[n_hard..].iter().zip(&lambda[n_hard..]) {
            let j = &mut self.joints[row.joint];
            j.damper_torque += l;
            j.damper_power = -l * row.dot(&mean);
        }
        Ok(())
    }

    /// Position and velocity projection at time `t` (after the second drift): Newton steps
    /// δq = M⁻¹Jᵀδλ, (J M⁻¹ Jᵀ) δλ = −C, until max |C|/size < 1e-12 (or round-off stops the
    /// decrease), then u ← u + M⁻¹Jᵀμ with (J M⁻¹ Jᵀ) μ = b(t) − J u. Moving positions at fixed
    /// velocities changes Σ m r × v; for each group of free bodies linked only to each other the
    /// velocity solve therefore carries one more row, L_cm(u) = L_cm before the projection
    /// (its M⁻¹Jᵀ is a rigid rotation about the group's centre of mass), so internal joints keep
    /// linear and angular momentum to round-off. Returns the iterations and the final residual.
    pub fn project(&mut self, bodies: &mut [Body], t: f64) -> Result<Projection, JointError> {
        if self.joints.is_empty() {
            return Ok(Projection::default());
        }
        for j in &self.joints {
            super::check_ends(bodies, &j.name, j.a, j.b)?;
        }
        let n = bodies.len();
        let w: Vec<InvMass> = bodies.iter().map(|b| inv_mass(b, t)).collect();
        let residual = |rows: &[Row]| rows.iter().map(|r| r.c.abs() / r.scale).fold(0.0, f64::max);
        let groups = self.free_groups(&w);
        let u0: Vec<Gen> = bodies.iter().map(velocity).collect();
        let spin_before: Vec<Vec<f64>> = groups.iter().map(|g| spin_rows(bodies, g, 0).iter().map(|r| r.dot(&u0)).collect()).collect();
        let mut rows = self.rows(bodies, t);
        let mut res = residual(&rows);
        let mut it = 0;
        while res >= TOL && it < MAX_ITER {
            let minus_c: Vec<f64> = rows.iter().map(|r| -r.c).collect();
            let dl = self.solve(&rows, &w, &minus_c)?;
            let mut dq: Vec<Gen> = vec![[0.0; 6]; n];
            Self::apply(&rows, &w, &dl, &mut dq);
            for (b, d) in bodies.iter_mut().zip(&dq) {
                if d.iter().any(|x| *x != 0.0) {
                    let (dx, turn) = split(d);
                    b.position += dx;
                    let q = if b.planar { DQuat::from_rotation_z(turn.z) } else { DQuat::from_scaled_axis(turn) };
                    b.orientation = (q * b.orientation).normalize();
                }
            }
            it += 1;
            rows = self.rows(bodies, t);
            let new = residual(&rows);
            if new > 0.5 * res && new < 1e3 * TOL {
                res = new;
                break; // round-off floor
            }
            res = new;
        }
        if res > 1e-6 {
            return Err(JointError::NoConvergence(res));
        }
        let u: Vec<Gen> = bodies.iter().map(velocity).collect();
        for (g, l) in groups.iter().zip(&spin_before) {
            for (mut row, l) in spin_rows(bodies, g, usize::MAX).into_iter().zip(l) {
                row.rate = *l;
                rows.push(row);
            }
        }
        let r: Vec<f64> = rows.iter().map(|row| row.rate - row.dot(&u)).collect();
        let mu = self.solve(&rows, &w, &r)?;
        let mut du: Vec<Gen> = vec![[0.0; 6]; n];
        Self::apply(&rows, &w, &mu, &mut du);
        for (i, b) in bodies.iter_mut().enumerate() {
            if !w[i].is_zero() {
                set_velocity(b, std::array::from_fn(|m| u[i][m] + du[i][m]));
            }
        }
        // Work of the velocity projection's impulses, μ_i J_i (u + u')/2, per joint.
        let mean: Vec<Gen> = (0..n).map(|i| std::array::from_fn(|m| u[i][m] + 0.5 * du[i][m])).collect();
        for j in &mut self.joints {
            j.projection_work = 0.0;
            j.impulse.clear();
        }
        for (row, m) in rows.iter().zip(&mu) {
            if let Some(j) = self.joints.get_mut(row.joint) {
                j.projection_work += m * row.dot(&mean);
                j.impulse.push(*m);
            }
        }
        for j in &mut self.joints {
            let rel = j.relative_angle(bodies);
            j.angle += wrap(rel - j.angle);
        }
        Ok(Projection { iterations: it, residual: res })
    }

    /// Per-joint reports from the last kick's multipliers and the current state at time `t`.
    pub fn reports(&self, bodies: &[Body], t: f64) -> Vec<JointReport> {
        let rows = self.rows(bodies, t);
        self.joints
            .iter()
            .enumerate()
            .map(|(ji, j)| {
                let rel = j.relative_angle(bodies);
                let w = |e: Option<usize>| e.map_or(DVec3::ZERO, |i| bodies[i].omega);
                let mut rep = JointReport {
                    name: j.name.clone(),
                    angle: j.angle + wrap(rel - j.angle),
                    angular_velocity: (w(j.b) - w(j.a)).dot(j.world_axis(bodies)),
                    force: DVec3::ZERO,
                    torque: DVec3::ZERO,
                    axis: j.world_axis(bodies),
                    power: j.power,
                    projection_work: j.projection_work,
                    residual_length: 0.0,
                    residual_angle: 0.0,
                    damper_torque: j.damper_torque,
                    damper_power: j.damper_power,
                };
                let mine: Vec<&Row> = rows.iter().filter(|r| r.joint == ji).collect();
                let mut sq = 0.0;
                for (k, row) in mine.iter().enumerate() {
                    let mu = if self.dt > 0.0 { j.impulse.get(k).copied().unwrap_or(0.0) / self.dt } else { 0.0 };
                    let l = j.lambda.get(k).copied().unwrap_or(0.0) + mu;
                    let jb = row.jac[1].1;
                    match row.kind {
                        RowKind::Point => {
                            rep.force += DVec3::new(jb[0], jb[1], jb[2]) * l;
                            sq += row.c * row.c;
                        }
                        RowKind::Angle => {
                            rep.torque += DVec3::new(jb[3], jb[4], jb[5]) * l;
                            rep.residual_angle = rep.residual_angle.max(row.c.abs());
                        }
                    }
                }
                rep.residual_length = sq.sqrt();
                rep
            })
            .collect()
    }
}
