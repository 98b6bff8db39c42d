//! Constraint rows C(q, t), their Jacobians J, and the assembled J M⁻¹ Jᵀ solve.
//!
//! Every body has the generalised velocity u = (v, ω) (six components; a planar body uses
//! v_x, v_y, ω_z only and has zero inverse mass on the others), so one set of rows serves 2D and
//! 3D. Planar joints keep the rows of the planar solver; a 3D joint's rows are written with the
//! world-frame vectors of its axis (module documentation of [`super`]).

use super::dense::cholesky_solve;
use super::{wrap, Constraints, Joint, JointError, JointKind};
use crate::body::{Body, Dynamics};
use glam::{DMat3, DVec3};

/// A generalised velocity or Jacobian row of one body: (v_x, v_y, v_z, ω_x, ω_y, ω_z).
pub(super) type Gen = [f64; 6];

/// (linear, angular) halves of a [`Gen`].
pub(super) fn split(g: &Gen) -> (DVec3, DVec3) {
    (DVec3::new(g[0], g[1], g[2]), DVec3::new(g[3], g[4], g[5]))
}

/// A [`Gen`] from its halves.
pub(super) fn join(lin: DVec3, ang: DVec3) -> Gen {
    [lin.x, lin.y, lin.z, ang.x, ang.y, ang.z]
}

/// M⁻¹ of one body: 1/m per translation axis and the world-frame inverse inertia Q I⁻¹ Qᵀ
/// (planar: 1/m on x, y and 1/I_z on z only; zero for the world, prescribed and held bodies).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct InvMass {
    pub lin: DVec3,
    pub ang: DMat3,
}

impl InvMass {
    pub const ZERO: InvMass = InvMass { lin: DVec3::ZERO, ang: DMat3::ZERO };

    /// True for an immovable end.
    pub fn is_zero(&self) -> bool {
        *self == Self::ZERO
    }

    /// M⁻¹ g.
    pub fn times(&self, g: &Gen) -> Gen {
        let (l, a) = split(g);
        join(self.lin * l, self.ang * a)
    }
}

/// Σ_k a_k b_k of two generalised vectors.
pub(super) fn dot6(a: &Gen, b: &Gen) -> f64 {
    (0..6).map(|k| a[k] * b[k]).sum()
}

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
    pub jac: Vec<(Option<usize>, Gen)>,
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
    pub(super) fn dot(&self, u: &[Gen]) -> f64 {
        self.jac.iter().filter_map(|(e, j)| e.map(|i| dot6(j, &u[i]))).sum()
    }

    /// A rotation-only row: −g on end a, +g on end b (a relative angle about g).
    pub(super) fn turn(joint: usize, c: f64, a: Option<usize>, b: Option<usize>, g: DVec3) -> Row {
        let jac = vec![(a, join(DVec3::ZERO, -g)), (b, join(DVec3::ZERO, g))];
        Row { joint, kind: RowKind::Angle, c, jac, rate: 0.0, gait: false, scale: 1.0, soft: 0.0 }
    }
}

/// ẑ × v.
fn perp(v: DVec3) -> DVec3 {
    DVec3::new(-v.y, v.x, 0.0)
}

/// A body-frame vector of end `e` in the world frame (the world's own vectors are world vectors).
pub(super) fn world(bodies: &[Body], e: Option<usize>, v: DVec3) -> DVec3 {
    e.map_or(v, |i| bodies[i].orientation * v)
}

/// World point and arm (from the centre) of a body-frame offset on end `e` (z dropped when planar).
fn point(bodies: &[Body], e: Option<usize>, s: DVec3, planar: bool) -> (DVec3, DVec3) {
    match e {
        Some(i) => {
            let arm = bodies[i].orientation * s;
            let p = bodies[i].position + arm;
            if planar {
                (DVec3::new(p.x, p.y, 0.0), DVec3::new(arm.x, arm.y, 0.0))
            } else {
                (p, arm)
            }
        }
        None => (s, DVec3::ZERO),
    }
}

/// Q diag(d) Qᵀ of a body's orientation.
fn rotated(b: &Body, d: DVec3) -> DMat3 {
    let r = DMat3::from_quat(b.orientation);
    r * DMat3::from_diagonal(d) * r.transpose()
}

/// M⁻¹ of a body; zero for prescribed bodies and for free bodies held at `t`.
pub(super) fn inv_mass(b: &Body, t: f64) -> InvMass {
    match b.dynamics {
        Dynamics::Free { mass, inertia, fixed_until } if t >= fixed_until => {
            if b.planar {
                InvMass { lin: DVec3::new(1.0 / mass, 1.0 / mass, 0.0), ang: DMat3::from_diagonal(DVec3::new(0.0, 0.0, 1.0 / inertia[2])) }
            } else {
                InvMass { lin: DVec3::splat(1.0 / mass), ang: rotated(b, DVec3::from_array(inertia).recip()) }
            }
        }
        _ => InvMass::ZERO,
    }
}

pub(super) fn held(b: &Body, t: f64) -> bool {
    matches!(b.dynamics, Dynamics::Free { fixed_until, .. } if t < fixed_until)
}

/// u = (v, ω) (planar: v_z = ω_x = ω_y = 0).
pub(super) fn velocity(b: &Body) -> Gen {
    if b.planar {
        [b.velocity.x, b.velocity.y, 0.0, 0.0, 0.0, b.omega.z]
    } else {
        join(b.velocity, b.omega)
    }
}

/// Write u back into a free body (velocity, ω, L = Q I Qᵀ ω).
pub(super) fn set_velocity(b: &mut Body, u: Gen) {
    if let Dynamics::Free { inertia, .. } = b.dynamics {
        let (v, w) = split(&u);
        if b.planar {
            b.velocity = DVec3::new(v.x, v.y, 0.0);
            b.omega = DVec3::new(0.0, 0.0, w.z);
            b.angular_momentum = DVec3::new(0.0, 0.0, inertia[2] * w.z);
        } else {
            b.velocity = v;
            b.omega = w;
            b.angular_momentum = rotated(b, DVec3::from_array(inertia)) * w;
        }
    }
}

/// The rows L_cm = Σ m (r − R_cm) × v + I ω of a group of free bodies, one per axis (z only
/// when planar); M⁻¹ Jᵀ of each is a rigid rotation about the group's centre of mass, which
/// moves no momentum and no joint.
pub(super) fn spin_rows(bodies: &[Body], group: &[usize], joint: usize) -> Vec<Row> {
    let mt: f64 = group.iter().map(|&i| bodies[i].mass()).sum();
    let rc = group.iter().map(|&i| bodies[i].position * bodies[i].mass()).sum::<DVec3>() / mt;
    let planar = group.iter().all(|&i| bodies[i].planar);
    let axes: &[DVec3] = if planar { &[DVec3::Z] } else { &[DVec3::X, DVec3::Y, DVec3::Z] };
    axes.iter()
        .map(|&e| {
            let jac = group
                .iter()
                .map(|&i| {
                    let (b, d) = (&bodies[i], bodies[i].position - rc);
                    let inertia = match b.dynamics {
                        Dynamics::Free { inertia, .. } => DVec3::from_array(inertia),
                        _ => DVec3::ZERO,
                    };
                    let ang = if planar { DVec3::new(0.0, 0.0, inertia.z) } else { rotated(b, inertia) * e };
                    let lin = e.cross(d) * b.mass();
                    (Some(i), join(if planar { DVec3::new(lin.x, lin.y, 0.0) } else { lin }, ang))
                })
                .collect();
            Row { joint, kind: RowKind::Angle, c: 0.0, jac, rate: 0.0, gait: false, scale: 1.0, soft: 0.0 }
        })
        .collect()
}

impl Joint {
    /// The joint's axis in the world frame: ẑ for a planar joint, else the hinge (slider,
    /// weld) axis turning with body a.
    pub(super) fn world_axis(&self, bodies: &[Body]) -> DVec3 {
        if self.planar {
            DVec3::Z
        } else {
            world(bodies, self.a, self.axis_a)
        }
    }

    /// The relative angle about the axis from its value at creation, wrapped to (−π, π]:
    /// θ_b − θ_a − θ_ref (planar), or the angle from a's reference vector to b's about the axis.
    pub(super) fn relative_angle(&self, bodies: &[Body]) -> f64 {
        if self.planar {
            let angle = |e: Option<usize>| e.map_or(0.0, |i| bodies[i].angle());
            wrap(angle(self.b) - angle(self.a) - self.theta_ref)
        } else {
            let n = self.world_axis(bodies);
            let (ra, rb) = (world(bodies, self.a, self.perp_a[0]), world(bodies, self.b, self.frame_b[1]));
            n.dot(ra.cross(rb)).atan2(ra.dot(rb))
        }
    }
}

impl Constraints {
    /// Groups of free bodies linked only to each other (no joint to the world, a prescribed or a
    /// held body): their internal joints keep the group's angular momentum.
    #[allow(clippy::needless_range_loop)]
    pub(super) fn free_groups(&self, w: &[InvMass]) -> Vec<Vec<usize>> {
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
            if wi.is_zero() {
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
            let (pa, arm_a) = point(bodies, j.a, j.s_a, j.planar);
            let (pb, arm_b) = point(bodies, j.b, j.s_b, j.planar);
            let (ea, eb) = (j.a, j.b);
            let pt = |c: f64, ja: Gen, jb: Gen| Row { joint: ji, kind: RowKind::Point, c, jac: vec![(ea, ja), (eb, jb)], rate: 0.0, gait: false, scale: j.size, soft: 0.0 };
            match j.kind {
                JointKind::Hinge | JointKind::Weld => {
                    // C = p_a − p_b; d p/dt = V + ω × arm. The arms go to the common point
                    // (p_a + p_b)/2 (they differ from the material arms by ∓C/2), so the pair of
                    // joint forces ±λ acts at one point and has no net moment: the angular
                    // momentum of linked free bodies is kept even while C ≠ 0 at mid-step.
                    let c = pa - pb;
                    let (arm_a, arm_b) = (arm_a - 0.5 * c, arm_b + 0.5 * c);
                    if j.planar {
                        rows.push(pt(c.x, [1.0, 0.0, 0.0, 0.0, 0.0, -arm_a.y], [-1.0, 0.0, 0.0, 0.0, 0.0, arm_b.y]));
                        rows.push(pt(c.y, [0.0, 1.0, 0.0, 0.0, 0.0, arm_a.x], [0.0, -1.0, 0.0, 0.0, 0.0, -arm_b.x]));
                    } else {
                        for (k, e) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
                            rows.push(pt(c[k], join(e, arm_a.cross(e)), join(-e, -arm_b.cross(e))));
                        }
                    }
                }
                JointKind::Slider { .. } if j.planar => {
                    // C = n⊥·(p_b − p_a), n⊥ = ẑ × n turning with a.
                    let n = world(bodies, j.a, j.axis_a);
                    let np = perp(DVec3::new(n.x, n.y, 0.0));
                    let d = pb - pa;
                    let wa = -n.dot(d) - np.dot(perp(arm_a));
                    rows.push(pt(np.dot(d), [-np.x, -np.y, 0.0, 0.0, 0.0, wa], [np.x, np.y, 0.0, 0.0, 0.0, np.dot(perp(arm_b))]));
                }
                JointKind::Slider { .. } => {
                    // C_k = t_k·(p_b − p_a), t_1, t_2 ⊥ the axis, turning with a:
                    // dC/dt = ω_a·(t × d − arm_a × t) + t·(v_b − v_a) + ω_b·(arm_b × t).
                    let d = pb - pa;
                    for s in j.perp_a {
                        let tk = world(bodies, j.a, s);
                        rows.push(pt(tk.dot(d), join(-tk, tk.cross(d) - arm_a.cross(tk)), join(tk, arm_b.cross(tk))));
                    }
                }
            }
            if !j.planar {
                // The axes stay parallel: C_k = n_a·t_k with t_1, t_2 ⊥ the axis fixed in b,
                // dC/dt = (ω_a − ω_b)·(n_a × t_k), so the row turns about t_k × n_a.
                let n = j.world_axis(bodies);
                for s in &j.frame_b[1..] {
                    let tk = world(bodies, j.b, *s);
                    rows.push(Row::turn(ji, n.dot(tk), ea, eb, tk.cross(n)));
                }
            }
            let angle_row = !matches!(j.kind, JointKind::Hinge) || j.gait.is_some();
            if angle_row {
                let (phi, dphi, _) = j.gait.as_ref().map_or((0.0, 0.0, 0.0), |g| g.eval(t));
                let mut row = Row::turn(ji, wrap(j.relative_angle(bodies) - phi), ea, eb, j.world_axis(bodies));
                row.rate = dphi;
                row.gait = j.gait.is_some();
                rows.push(row);
            }
        }
        rows
    }

    /// Solve (J W Jᵀ) x = r, W = M⁻¹; a singular system names its joints.
    pub(super) fn solve(&self, rows: &[Row], w: &[InvMass], r: &[f64]) -> Result<Vec<f64>, JointError> {
        let n = rows.len();
        let mut g = vec![vec![0.0; n]; n];
        for i in 0..n {
            for k in i..n {
                let mut s = 0.0;
                for (ei, ji) in &rows[i].jac {
                    for (ek, jk) in &rows[k].jac {
                        if let (Some(a), Some(b)) = (ei, ek) {
                            if a == b {
                                s += dot6(ji, &w[*a].times(jk));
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
    pub(super) fn apply(rows: &[Row], w: &[InvMass], x: &[f64], du: &mut [Gen]) {
        for (row, xi) in rows.iter().zip(x) {
            for (e, j) in &row.jac {
                if let Some(i) = e {
                    let d = w[*i].times(j);
                    for m in 0..6 {
                        du[*i][m] += d[m] * xi;
                    }
                }
            }
        }
    }
}
