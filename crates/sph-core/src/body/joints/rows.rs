//! Constraint rows C(q, t), their Jacobians J, and the assembled J M⁻¹ Jᵀ solve.

use super::dense::cholesky_solve;
use super::{end_angle, wrap, Constraints, JointError, JointKind};
use crate::body::{Body, Dynamics};
use glam::DVec3;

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
    /// Added to the row's diagonal of J M⁻¹ Jᵀ: 0 for a constraint, 2/(c dt) for a damper's
    /// soft row (damper.rs).
    pub soft: f64,
}

impl Row {
    pub(super) fn dot(&self, u: &[[f64; 3]]) -> f64 {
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

pub(super) fn held(b: &Body, t: f64) -> bool {
    matches!(b.dynamics, Dynamics::Free { fixed_until, .. } if t < fixed_until)
}

/// u = (vx, vy, ω).
pub(super) fn velocity(b: &Body) -> [f64; 3] {
    [b.velocity.x, b.velocity.y, b.omega.z]
}

/// Write u back into a free body (velocity, ω, L = I ω).
pub(super) fn set_velocity(b: &mut Body, u: [f64; 3]) {
    if let Dynamics::Free { inertia, .. } = b.dynamics {
        b.velocity = DVec3::new(u[0], u[1], 0.0);
        b.omega = DVec3::new(0.0, 0.0, u[2]);
        b.angular_momentum = DVec3::new(0.0, 0.0, inertia[2] * u[2]);
    }
}

/// The row L_cm = Σ m (r − R_cm) × v + I ω of a group of free bodies (M⁻¹ Jᵀ of it is a rigid
/// rotation about the group's centre of mass, which moves no momentum and no joint).
pub(super) fn spin_row(bodies: &[Body], group: &[usize], joint: usize) -> Row {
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
    Row { joint, kind: RowKind::Angle, c: 0.0, jac, rate: 0.0, gait: false, scale: 1.0, soft: 0.0 }
}

impl Constraints {
    /// Groups of free bodies linked only to each other (no joint to the world, a prescribed or a
    /// held body): their internal joints keep the group's angular momentum.
    #[allow(clippy::needless_range_loop)]
    pub(super) fn free_groups(&self, w: &[[f64; 3]]) -> Vec<Vec<usize>> {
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
            let pt = |c: f64, ja: [f64; 3], jb: [f64; 3]| Row { joint: ji, kind: RowKind::Point, c, jac: vec![(ea, ja), (eb, jb)], rate: 0.0, gait: false, scale: j.size, soft: 0.0 };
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
                    soft: 0.0,
                });
            }
        }
        rows
    }

    /// Solve (J W Jᵀ) x = r, W = M⁻¹; a singular system names its joints.
    pub(super) fn solve(&self, rows: &[Row], w: &[[f64; 3]], r: &[f64]) -> Result<Vec<f64>, JointError> {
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
            g[i][i] += rows[i].soft;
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
    pub(super) fn apply(rows: &[Row], w: &[[f64; 3]], x: &[f64], du: &mut [[f64; 3]]) {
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
}
