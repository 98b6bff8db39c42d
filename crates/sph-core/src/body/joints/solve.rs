//! Constraint rows, the dense multiplier solve, the constrained kick and the projection.

use super::{end_angle, wrap, Constraints, JointError, JointKind, JointReport, Projection, VelocityRule};
use crate::body::{Body, Dynamics};
use glam::{DQuat, DVec3};

/// Position tolerance of the projection, relative to the joint size (and in rad for angles).
const TOL: f64 = 1e-12;
/// Newton iterations at most.
const MAX_ITER: usize = 30;
/// A Cholesky pivot below this fraction of its diagonal entry marks a dependent row.
const PIVOT_TOL: f64 = 1e-10;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum RowKind {
    Point,
    Angle,
}

/// One scalar constraint: C, its Jacobian entries on up to two bodies, the target rate b(t).
#[derive(Clone, Debug)]
pub(super) struct Row {
    pub joint: usize,
    pub kind: RowKind,
    pub c: f64,
    pub jac: Vec<(Option<usize>, [f64; 3])>,
    /// b(t) = φ'(t) for gait rows, else 0.
    pub rate: f64,
    /// Whether the row's target moves with the gait.
    pub gait: bool,
    pub scale: f64,
}

impl Row {
    fn dot(&self, u: &[[f64; 3]]) -> f64 {
        self.jac.iter().filter_map(|(e, j)| e.map(|i| (0..3).map(|k| j[k] * u[i][k]).sum::<f64>())).sum()
    }
}

/// ẑ × v.
fn perp(v: DVec3) -> DVec3 {
    DVec3::new(-v.y, v.x, 0.0)
}

/// World point and arm (from the centre) of a body-frame offset on end `e`.
fn point(bodies: &[Body], e: Option<usize>, s: DVec3) -> (DVec3, DVec3) {
    match e {
        Some(i) => {
            let arm = bodies[i].orientation * s;
            let p = bodies[i].position + arm;
            (DVec3::new(p.x, p.y, 0.0), DVec3::new(arm.x, arm.y, 0.0))
        }
        None => (s, DVec3::ZERO),
    }
}

/// M⁻¹ as (1/m, 1/m, 1/I_z); zero for prescribed bodies and for free bodies held at `t`.
pub(super) fn inv_mass(b: &Body, t: f64) -> [f64; 3] {
    match b.dynamics {
        Dynamics::Free { mass, inertia, fixed_until } if t >= fixed_until => [1.0 / mass, 1.0 / mass, 1.0 / inertia[2]],
        _ => [0.0; 3],
    }
}

fn held(b: &Body, t: f64) -> bool {
    matches!(b.dynamics, Dynamics::Free { fixed_until, .. } if t < fixed_until)
}

/// u = (vx, vy, ω).
fn velocity(b: &Body) -> [f64; 3] {
    [b.velocity.x, b.velocity.y, b.omega.z]
}

/// Write u back into a free body (velocity, ω, L = I ω).
fn set_velocity(b: &mut Body, u: [f64; 3]) {
    if let Dynamics::Free { inertia, .. } = b.dynamics {
        b.velocity = DVec3::new(u[0], u[1], 0.0);
        b.omega = DVec3::new(0.0, 0.0, u[2]);
        b.angular_momentum = DVec3::new(0.0, 0.0, inertia[2] * u[2]);
    }
}

/// Dense symmetric positive-definite solve by Cholesky. On a (near-)zero pivot, returns the rows
/// involved: the failing row and the earlier rows it is a combination of.
pub(super) fn cholesky_solve(g: &[Vec<f64>], rhs: &[f64]) -> Result<Vec<f64>, Vec<usize>> {
    let n = rhs.len();
    let mut l = vec![vec![0.0; n]; n];
    for k in 0..n {
        let d = g[k][k] - (0..k).map(|j| l[k][j] * l[k][j]).sum::<f64>();
        if !(d > PIVOT_TOL * g[k][k]) || g[k][k] <= 0.0 {
            // Row k depends on rows 0..k: solve G₀₀ c = G₀ₖ with the factor so far.
            let mut rows = vec![k];
            if g[k][k] > 0.0 && k > 0 {
                let c = back(&l, &forward(&l, &(0..k).map(|i| g[i][k]).collect::<Vec<_>>()));
                let cmax = c.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                rows.extend((0..k).filter(|&i| c[i].abs() > 1e-6 * cmax));
            }
            rows.sort_unstable();
            return Err(rows);
        }
        l[k][k] = d.sqrt();
        for i in k + 1..n {
            l[i][k] = (g[i][k] - (0..k).map(|j| l[i][j] * l[k][j]).sum::<f64>()) / l[k][k];
        }
    }
    Ok(back(&l, &forward(&l, rhs)))
}

/// Solve L y = r (first r.len() rows of L).
fn forward(l: &[Vec<f64>], r: &[f64]) -> Vec<f64> {
    let n = r.len();
    let mut y = vec![0.0; n];
    for i in 0..n {
        y[i] = (r[i] - (0..i).map(|j| l[i][j] * y[j]).sum::<f64>()) / l[i][i];
    }
    y
}

/// Solve Lᵀ x = y.
fn back(l: &[Vec<f64>], y: &[f64]) -> Vec<f64> {
    let n = y.len();
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        x[i] = (y[i] - (i + 1..n).map(|j| l[j][i] * x[j]).sum::<f64>()) / l[i][i];
    }
    x
}

/// The row L_cm = Σ m (r − R_cm) × v + I ω of a group of free bodies (M⁻¹ Jᵀ of it is a rigid
/// rotation about the group's centre of mass, which moves no momentum and no joint).
fn spin_row(bodies: &[Body], group: &[usize], joint: usize) -> Row {
    let mt: f64 = group.iter().map(|&i| bodies[i].mass()).sum();
    let rc = group.iter().map(|&i| bodies[i].position * bodies[i].mass()).sum::<DVec3>() / mt;
    let jac = group
        .iter()
        .map(|&i| {
            let (b, d) = (&bodies[i], bodies[i].position - rc);
            let iz = match b.dynamics {
                Dynamics::Free { inertia, .. } => inertia[2],
                _ => 0.0,
            };
            (Some(i), [-b.mass() * d.y, b.mass() * d.x, iz])
        })
        .collect();
    Row { joint, kind: RowKind::Angle, c: 0.0, jac, rate: 0.0, gait: false, scale: 1.0 }
}

impl Constraints {
    /// Groups of free bodies linked only to each other (no joint to the world, a prescribed or a
    /// held body): their internal joints keep the group's angular momentum.
    fn free_groups(&self, w: &[[f64; 3]]) -> Vec<Vec<usize>> {
        let n = w.len();
        let mut parent: Vec<usize> = (0..n).collect();
        fn root(p: &mut [usize], mut i: usize) -> usize {
            while p[i] != i {
                p[i] = p[p[i]];
                i = p[i];
            }
            i
        }
        let mut anchored = vec![false; n];
        for j in &self.joints {
            match (j.a, j.b) {
                (Some(a), Some(b)) => {
                    let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
                    parent[ra] = rb;
                }
                (Some(i), None) | (None, Some(i)) => anchored[i] = true,
                _ => {}
            }
        }
        for (i, wi) in w.iter().enumerate() {
            if *wi == [0.0; 3] {
                anchored[i] = true;
            }
        }
        let involved = self.involved(n);
        let mut out: Vec<Vec<usize>> = Vec::new();
        let mut bad = vec![false; n];
        for i in 0..n {
            if anchored[i] {
                let r = root(&mut parent, i);
                bad[r] = true;
            }
        }
        let mut index = vec![usize::MAX; n];
        for i in 0..n {
            let r = root(&mut parent, i);
            if involved[i] && !bad[r] {
                if index[r] == usize::MAX {
                    index[r] = out.len();
                    out.push(Vec::new());
                }
                out[index[r]].push(i);
            }
        }
        out
    }

    /// All rows at the current configuration and time `t`.
    pub(super) fn rows(&self, bodies: &[Body], t: f64) -> Vec<Row> {
        let mut rows = Vec::new();
        for (ji, j) in self.joints.iter().enumerate() {
            let (pa, arm_a) = point(bodies, j.a, j.s_a);
            let (pb, arm_b) = point(bodies, j.b, j.s_b);
            let (ea, eb) = (j.a, j.b);
            let pt = |c: f64, ja: [f64; 3], jb: [f64; 3]| Row { joint: ji, kind: RowKind::Point, c, jac: vec![(ea, ja), (eb, jb)], rate: 0.0, gait: false, scale: j.size };
            match j.kind {
                JointKind::Hinge | JointKind::Weld => {
                    // C = p_a − p_b; d p/dt = V + ω ẑ × arm. The arms go to the common point
                    // (p_a + p_b)/2 (they differ from the material arms by ∓C/2), so the pair of
                    // joint forces ±λ acts at one point and has no net moment: the angular
                    // momentum of linked free bodies is kept even while C ≠ 0 at mid-step.
                    let c = pa - pb;
                    let (arm_a, arm_b) = (arm_a - 0.5 * c, arm_b + 0.5 * c);
                    rows.push(pt(c.x, [1.0, 0.0, -arm_a.y], [-1.0, 0.0, arm_b.y]));
                    rows.push(pt(c.y, [0.0, 1.0, arm_a.x], [0.0, -1.0, -arm_b.x]));
                }
                JointKind::Slider { .. } => {
                    // C = n⊥·(p_b − p_a), n⊥ = ẑ × n turning with a.
                    let n = match j.a {
                        Some(i) => bodies[i].orientation * j.axis_a,
                        None => j.axis_a,
                    };
                    let np = perp(DVec3::new(n.x, n.y, 0.0));
                    let d = pb - pa;
                    let wa = -n.dot(d) - np.dot(perp(arm_a));
                    rows.push(pt(np.dot(d), [-np.x, -np.y, wa], [np.x, np.y, np.dot(perp(arm_b))]));
                }
            }
            let angle_row = !matches!(j.kind, JointKind::Hinge) || j.gait.is_some();
            if angle_row {
                let (phi, dphi, _) = j.gait.as_ref().map_or((0.0, 0.0, 0.0), |g| g.eval(t));
                let rel = end_angle(bodies, j.b) - end_angle(bodies, j.a);
                rows.push(Row {
                    joint: ji,
                    kind: RowKind::Angle,
                    c: wrap(rel - j.theta_ref - phi),
                    jac: vec![(ea, [0.0, 0.0, -1.0]), (eb, [0.0, 0.0, 1.0])],
                    rate: dphi,
                    gait: j.gait.is_some(),
                    scale: 1.0,
                });
            }
        }
        rows
    }

    /// Solve (J W Jᵀ) x = r, W = M⁻¹; a singular system names its joints.
    fn solve(&self, rows: &[Row], w: &[[f64; 3]], r: &[f64]) -> Result<Vec<f64>, JointError> {
        let n = rows.len();
        let mut g = vec![vec![0.0; n]; n];
        for i in 0..n {
            for k in i..n {
                let mut s = 0.0;
                for (ei, ji) in &rows[i].jac {
                    for (ek, jk) in &rows[k].jac {
                        if let (Some(a), Some(b)) = (ei, ek) {
                            if a == b {
                                s += (0..3).map(|m| ji[m] * w[*a][m] * jk[m]).sum::<f64>();
                            }
                        }
                    }
                }
                g[i][k] = s;
                g[k][i] = s;
            }
        }
        cholesky_solve(&g, r).map_err(|bad| {
            let mut names: Vec<String> = Vec::new();
            for i in bad {
                let name = self.joints.get(rows[i].joint).map_or("(angular momentum of a linked group)", |j| j.name.as_str());
                if !names.iter().any(|x| x == name) {
                    names.push(name.to_string());
                }
            }
            JointError::Singular(names)
        })
    }

    /// Add W Jᵀ x (per body) into `du`.
    fn apply(rows: &[Row], w: &[[f64; 3]], x: &[f64], du: &mut [[f64; 3]]) {
        for (row, xi) in rows.iter().zip(x) {
            for (e, j) in &row.jac {
                if let Some(i) = e {
                    for m in 0..3 {
                        du[*i][m] += w[*i][m] * j[m] * xi;
                    }
                }
            }
        }
    }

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
        let w: Vec<[f64; 3]> = bodies.iter().map(|b| inv_mass(b, t0)).collect();
        let mut u = vec![[0.0; 3]; n];
        let mut f = vec![[0.0; 3]; n];
        for (i, b) in bodies.iter().enumerate() {
            if !involved[i] || held(b, t0) {
                continue;
            }
            let v = velocity(b);
            if let Dynamics::Free { mass, inertia, .. } = b.dynamics {
                u[i] = v.map(|x| damp * x);
                f[i] = [b.force.x / mass + gravity.x, b.force.y / mass + gravity.y, b.torque.z / inertia[2]];
            } else {
                u[i] = v;
            }
        }
        let rows = self.rows(bodies, t_half);
        let r: Vec<f64> = rows
            .iter()
            .map(|row| {
                let jf = row.dot(&f);
                let ju = row.dot(&u);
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
        let mut du = vec![[0.0; 3]; n];
        Self::apply(&rows, &w, &lambda, &mut du);
        let mean: Vec<[f64; 3]> = (0..n).map(|i| std::array::from_fn(|m| u[i][m] + 0.5 * dt * (f[i][m] + du[i][m]))).collect();
        for (i, b) in bodies.iter_mut().enumerate() {
            if !involved[i] {
                continue;
            }
            if held(b, t0) {
                set_velocity(b, [0.0; 3]);
                b.acceleration = DVec3::ZERO;
                b.angular_acceleration = DVec3::ZERO;
            } else if let Dynamics::Free { .. } = b.dynamics {
                let a: [f64; 3] = std::array::from_fn(|m| f[i][m] + du[i][m]);
                set_velocity(b, std::array::from_fn(|m| u[i][m] + dt * a[m]));
                b.acceleration = DVec3::new(a[0], a[1], 0.0);
                b.angular_acceleration = DVec3::new(0.0, 0.0, a[2]);
            }
        }
        for j in &mut self.joints {
            j.lambda.clear();
            j.power = 0.0;
            j.projection_work = 0.0;
        }
        for (row, l) in rows.iter().zip(&lambda) {
            let j = &mut self.joints[row.joint];
            j.lambda.push(*l);
            j.power += l * row.dot(&mean);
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
        let w: Vec<[f64; 3]> = bodies.iter().map(|b| inv_mass(b, t)).collect();
        let residual = |rows: &[Row]| rows.iter().map(|r| r.c.abs() / r.scale).fold(0.0, f64::max);
        let groups = self.free_groups(&w);
        let spin_before: Vec<f64> = groups.iter().map(|g| spin_row(bodies, g, 0).dot(&bodies.iter().map(velocity).collect::<Vec<_>>())).collect();
        let mut rows = self.rows(bodies, t);
        let mut res = residual(&rows);
        let mut it = 0;
        while res >= TOL && it < MAX_ITER {
            let minus_c: Vec<f64> = rows.iter().map(|r| -r.c).collect();
            let dl = self.solve(&rows, &w, &minus_c)?;
            let mut dq = vec![[0.0; 3]; n];
            Self::apply(&rows, &w, &dl, &mut dq);
            for (b, d) in bodies.iter_mut().zip(&dq) {
                if d.iter().any(|x| *x != 0.0) {
                    b.position += DVec3::new(d[0], d[1], 0.0);
                    b.orientation = (DQuat::from_rotation_z(d[2]) * b.orientation).normalize();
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
        let u: Vec<[f64; 3]> = bodies.iter().map(velocity).collect();
        for (g, l) in groups.iter().zip(&spin_before) {
            let mut row = spin_row(bodies, g, usize::MAX);
            row.rate = *l;
            rows.push(row);
        }
        let r: Vec<f64> = rows.iter().map(|row| row.rate - row.dot(&u)).collect();
        let mu = self.solve(&rows, &w, &r)?;
        let mut du = vec![[0.0; 3]; n];
        Self::apply(&rows, &w, &mu, &mut du);
        for (i, b) in bodies.iter_mut().enumerate() {
            if w[i] != [0.0; 3] {
                set_velocity(b, std::array::from_fn(|m| u[i][m] + du[i][m]));
            }
        }
        // Work of the velocity projection's impulses, μ_i J_i (u + u')/2, per joint.
        let mean: Vec<[f64; 3]> = (0..n).map(|i| std::array::from_fn(|m| u[i][m] + 0.5 * du[i][m])).collect();
        for j in &mut self.joints {
            j.projection_work = 0.0;
        }
        for (row, m) in rows.iter().zip(&mu) {
            if let Some(j) = self.joints.get_mut(row.joint) {
                j.projection_work += m * row.dot(&mean);
            }
        }
        for j in &mut self.joints {
            let rel = wrap(end_angle(bodies, j.b) - end_angle(bodies, j.a) - j.theta_ref);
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
                let rel = wrap(end_angle(bodies, j.b) - end_angle(bodies, j.a) - j.theta_ref);
                let w = |e: Option<usize>| e.map_or(0.0, |i| bodies[i].omega.z);
                let mut rep = JointReport {
                    name: j.name.clone(),
                    angle: j.angle + wrap(rel - j.angle),
                    angular_velocity: w(j.b) - w(j.a),
                    force: DVec3::ZERO,
                    torque: DVec3::ZERO,
                    power: j.power,
                    projection_work: j.projection_work,
                    residual_length: 0.0,
                    residual_angle: 0.0,
                };
                let mine: Vec<&Row> = rows.iter().filter(|r| r.joint == ji).collect();
                let mut sq = 0.0;
                for (k, row) in mine.iter().enumerate() {
                    let l = j.lambda.get(k).copied().unwrap_or(0.0);
                    let jb = row.jac[1].1;
                    match row.kind {
                        RowKind::Point => {
                            rep.force += DVec3::new(jb[0], jb[1], 0.0) * l;
                            sq += row.c * row.c;
                        }
                        RowKind::Angle => {
                            rep.torque.z += l;
                            rep.residual_angle = row.c.abs();
                        }
                    }
                }
                rep.residual_length = sq.sqrt();
                rep
            })
            .collect()
    }
}
