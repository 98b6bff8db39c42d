//! `[[skin]]`: an elastic skin over a chain of bodies (2D), built as the point-mass skin particles
//! and springs of [`crate::body::skin`] (after Kajtar & Monaghan, arXiv:0912.4577). Errors name
//! the file, line and key.
//!
//! Construction (this repository's): for each pair of adjacent bodies of `bodies`, the skin takes
//! the fluid's lattice points inside the convex hull of the two shapes and outside both, the
//! notches and gaps at their joint into which the fluid would otherwise reach. Those points are
//! cleared of fluid and become skin particles of volume dx² (they meet the fluid as moving solid
//! particles). The skin's mass, `density` × dx² per particle, is taken from the two bodies by the
//! particles' anchor weights, so bodies plus skin keep the bodies' mass.

use super::validate::Ctx;
use super::Scene;
use crate::body::joints::SPRING_DT;
use crate::body::skin::{take_mass, Anchor, Link, Skin};
use crate::body::{Body, Shape};
use crate::dim::Dim;
use crate::error::SceneError;
use crate::particles::{ParticleSet, Particles, SetKind};
use crate::physics::BoundaryGroup;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// `[[skin]]`: an elastic skin spanning the joints of a chain of bodies.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SkinCfg {
    /// Names of the bodies in chain order (at least two); the skin fills the gap of each adjacent pair.
    pub bodies: Vec<String>,
    /// Stiffness k of every spring [N/m] (per metre of depth in 2D). Default: the stiffest the
    /// acoustic time step allows (the springs then never shorten the step).
    pub stiffness: Option<f64>,
    /// Damping c of every spring [N s/m] (default 0).
    pub damping: Option<f64>,
    /// Density of the skin [kg/m³] (default: the first fluid's rest density).
    pub density: Option<f64>,
}

/// The skin particles of one gap, before the bodies exist.
pub(super) struct Gap {
    /// Table index.
    skin: usize,
    /// Body indices (a, b).
    pair: (usize, usize),
    /// Skin particle positions (3 components, z = 0).
    points: Vec<[f64; 3]>,
}

/// Convex hull (counter-clockwise, Andrew's monotone chain) of 2D points.
fn hull(mut p: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut h: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = h.len();
        let pts: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in pts {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h
}

/// True when `q` lies inside the counter-clockwise convex polygon `h`, `margin` inside its edges.
fn inside_hull(h: &[[f64; 2]], q: [f64; 2], margin: f64) -> bool {
    (0..h.len()).all(|i| {
        let (a, b) = (h[i], h[(i + 1) % h.len()]);
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let len = ex.hypot(ey);
        (ex * (q[1] - a[1]) - ey * (q[0] - a[0])) / len >= margin
    })
}

/// Body index of each name in the chain of `[[skin]]` `i`.
fn chain(scene: &Scene, cx: &Ctx, i: usize, names: &[String]) -> Result<Vec<usize>, SceneError> {
    let key = format!("skin[{i}].bodies");
    if names.len() < 2 {
        return Err(cx.err(&key, "needs at least two bodies (the skin spans the joints between them)"));
    }
    let body_names: Vec<String> = scene.body.iter().enumerate().map(|(j, b)| b.name.clone().unwrap_or_else(|| format!("body{j}"))).collect();
    let mut out = Vec::new();
    for n in names {
        let j = body_names.iter().position(|b| b == n).ok_or_else(|| cx.err(&key, format!("names `{n}`, which is no body (bodies: {})", body_names.join(", "))))?;
        if out.contains(&j) {
            return Err(cx.err(&key, format!("names body `{n}` twice")));
        }
        out.push(j);
    }
    Ok(out)
}

/// The skin particles of every `[[skin]]` gap on the lattice `origin + (k + ½) dx` of body a's fill,
/// validated (2D only, each gap holds at least one particle, no particle in two skins).
pub(super) fn gaps<D: Dim>(scene: &Scene, cx: &Ctx, shapes: &[Shape], origins: &[Vec<f64>], dx: f64) -> Result<Vec<Gap>, SceneError> {
    let mut out: Vec<Gap> = Vec::new();
    for (i, s) in scene.skin.iter().enumerate() {
        if D::N != 2 {
            return Err(cx.err(&format!("skin[{i}]"), "a skin needs simulation.dimension = 2 (as joints do)"));
        }
        let ids = chain(scene, cx, i, &s.bodies)?;
        for w in ids.windows(2) {
            let (a, b) = (w[0], w[1]);
            let mut outline: Vec<[f64; 2]> = Vec::new();
            for &k in &[a, b] {
                outline.extend(shapes[k].surface_points(0.25 * dx, 0.0).iter().map(|p| [p[0], p[1]]));
            }
            let h = hull(outline);
            let (lo, hi) = (shapes[a].bounds(), shapes[b].bounds());
            let o = &origins[a];
            let range = |ax: usize| {
                let (l, u) = (lo.0[ax].min(hi.0[ax]), lo.1[ax].max(hi.1[ax]));
                ((l - o[ax]) / dx - 0.5).floor() as i64..=((u - o[ax]) / dx - 0.5).ceil() as i64
            };
            let mut points = Vec::new();
            for ix in range(0) {
                for iy in range(1) {
                    let p = [o[0] + (ix as f64 + 0.5) * dx, o[1] + (iy as f64 + 0.5) * dx, 0.0];
                    if inside_hull(&h, [p[0], p[1]], 0.0) && !shapes.iter().any(|sh| sh.contains(&p[..2], 0.0)) {
                        points.push(p);
                    }
                }
            }
            let name = |k: usize| s.bodies[ids.iter().position(|&j| j == k).expect("in chain")].clone();
            if points.is_empty() {
                return Err(cx.err(
                    &format!("skin[{i}].bodies"),
                    format!("the gap between `{}` and `{}` holds no lattice point outside both bodies (dx = {dx}): the skin fills that gap, so it needs one", name(a), name(b)),
                ));
            }
            let near = |p: &[f64; 3], q: &[f64; 3]| (p[0] - q[0]).hypot(p[1] - q[1]) < 0.5 * dx;
            if let Some(g) = out.iter().find(|g| g.points.iter().any(|q| points.iter().any(|p| near(p, q)))) {
                return Err(cx.err(&format!("skin[{i}].bodies"), format!("the gap between `{}` and `{}` overlaps that of skin[{}]", name(a), name(b), g.skin)));
            }
            out.push(Gap { skin: i, pair: (a, b), points });
        }
    }
    Ok(out)
}

/// True when a fill particle at `x` lies in a skin gap (within dx/2 of a skin particle).
pub(super) fn covers(gaps: &[Gap], x: &[f64], dx: f64) -> bool {
    gaps.iter().any(|g| g.points.iter().any(|p| (p[0] - x[0]).hypot(p[1] - x[1]) < 0.5 * dx))
}

/// The skin of one table alone (its particles from local index `first`), with or without its
/// damping: to size its springs' step limit.
fn table(mass: &[f64], links: &[Link], anchors: &[Anchor], first: usize, damped: bool) -> Skin {
    let c = |c: f64| if damped { c } else { 0.0 };
    Skin {
        particles: 0..0,
        mass: mass.to_vec(),
        links: links.iter().map(|l| Link { a: l.a - first, b: l.b - first, damping: c(l.damping), ..l.clone() }).collect(),
        anchors: anchors.iter().map(|a| Anchor { skin: a.skin - first, damping: c(a.damping), ..a.clone() }).collect(),
        accel: Vec::new(),
        period: [0.0; 3],
    }
}

/// Push the skin particles as one set `skin`, take their mass from the bodies, and return the
/// skin's dynamics. `acoustic_dt` (cfl h / c₀) sets the default stiffness.
#[allow(clippy::too_many_arguments)]
pub(super) fn build<D: Dim>(scene: &Scene, cx: &Ctx, gaps: &[Gap], bodies: &mut [Body], rho0: f64, dx: f64, acoustic_dt: f64, ps: &mut Particles<D>, sets: &mut Vec<ParticleSet>, groups: &mut Vec<BoundaryGroup>) -> Result<Option<Skin>, SceneError> {
    if gaps.is_empty() {
        return Ok(None);
    }
    let vol = dx * dx;
    let start = ps.len();
    let (mut mass, mut links, mut anchors, mut shares) = (Vec::new(), Vec::new(), Vec::new(), vec![0.0; bodies.len()]);
    // Unit-stiffness springs first (their weights); each table's k and c are applied once its
    // particles are known.
    for (i, s) in scene.skin.iter().enumerate() {
        let key = |k: &str| format!("skin[{i}].{k}");
        let density = s.density.unwrap_or(rho0);
        if !(density > 0.0 && density.is_finite()) {
            return Err(cx.err(&key("density"), format!("must be a positive number, got {density}")));
        }
        if let Some(k) = s.stiffness.filter(|k| !(*k > 0.0 && k.is_finite())) {
            return Err(cx.err(&key("stiffness"), format!("must be a positive number [N/m], got {k}")));
        }
        let c = s.damping.unwrap_or(0.0);
        if !(c >= 0.0 && c.is_finite()) {
            return Err(cx.err(&key("damping"), format!("must be ≥ 0 [N s/m], got {c}")));
        }
        let (l0, a0, first) = (links.len(), anchors.len(), mass.len());
        for g in gaps.iter().filter(|g| g.skin == i) {
            let (a, b) = g.pair;
            let (ca, cb) = (bodies[a].position, bodies[b].position);
            let axis = cb - ca;
            let base = mass.len();
            for (k, p) in g.points.iter().enumerate() {
                let x = DVec3::from_array(*p);
                let t = ((x - ca).dot(axis) / axis.length_squared()).clamp(0.0, 1.0);
                let m = density * vol;
                mass.push(m);
                for (body, w) in [(a, 1.0 - t), (b, t)] {
                    if w > 0.0 {
                        let bd = &bodies[body];
                        anchors.push(Anchor { skin: base + k, body, local: bd.orientation.inverse() * (x - bd.position), stiffness: w, damping: w });
                        shares[body] += w * m;
                    }
                }
                ps.push(ps.len() as u64, D::from_slice(p), D::Vector::default(), rho0, rho0 * vol);
            }
            for k in 0..g.points.len() {
                for j in k + 1..g.points.len() {
                    let (p, q) = (DVec3::from_array(g.points[k]), DVec3::from_array(g.points[j]));
                    let rest = (q - p).length();
                    if rest < 1.5 * dx {
                        links.push(Link { a: base + k, b: base + j, rest, stiffness: 1.0, damping: 1.0 });
                    }
                }
            }
        }
        // Default stiffness: the spring rate of the stiffest particle of this table at unit k
        // (Skin::max_dt's bound), scaled so its limit equals the acoustic step.
        let k = match s.stiffness {
            Some(k) => k,
            None if !acoustic_dt.is_finite() => {
                return Err(cx.err(&key("stiffness"), "give it [N/m]: without fluid there is no acoustic time step to derive the default from"));
            }
            None => {
                // max_dt = SPRING_DT·2/√(K/m) at k = 1 → k = (max_dt(1)/acoustic_dt)².
                let unit = table(&mass[first..], &links[l0..], &anchors[a0..], first, false);
                unit.max_dt().map_or(1.0, |d| (d / acoustic_dt).powi(2))
            }
        };
        for l in &mut links[l0..] {
            (l.stiffness, l.damping) = (k, c);
        }
        for an in &mut anchors[a0..] {
            (an.stiffness, an.damping) = (k * an.stiffness, c * an.damping);
        }
        // A fixed step must be inside the explicit springs' stability limit (rate·dt < 2).
        if let Some(dt) = scene.simulation.dt {
            let this = table(&mass[first..], &links[l0..], &anchors[a0..], first, true);
            if let Some(limit) = this.max_dt().filter(|&d| dt * SPRING_DT >= d) {
                // Name the damping only when the springs alone would be stable.
                let undamped = table(&mass[first..], &links[l0..], &anchors[a0..], first, false);
                let what = if c > 0.0 && undamped.max_dt().is_none_or(|d| dt * SPRING_DT < d) { "damping" } else { "stiffness" };
                return Err(cx.err(
                    &key(what),
                    format!("with simulation.dt = {dt} s the skin's springs are unstable (their explicit limit is {:.3e} s): lower stiffness/damping or dt", limit / SPRING_DT),
                ));
            }
        }
    }
    for (b, share) in bodies.iter_mut().zip(&shares) {
        if *share > 0.0 {
            take_mass(b, *share).map_err(|e| cx.err("skin", e))?;
        }
    }
    let group = groups.len();
    groups.push(BoundaryGroup { name: "skin".into(), k: 0.0, beta: 1.0, strength: 0.0, offset: 0.0, free_body: false });
    sets.push(ParticleSet { name: "skin".into(), kind: SetKind::Skin { group }, range: start..ps.len(), measured: false });
    let n = mass.len();
    Ok(Some(Skin { particles: start..ps.len(), mass, links, anchors, accel: vec![DVec3::ZERO; n], period: [0.0; 3] }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_a_square_with_an_inner_point_is_the_square() {
        let h = hull(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5], [0.5, 0.0]]);
        assert_eq!(h.len(), 4);
        assert!(inside_hull(&h, [0.5, 0.5], 0.0) && inside_hull(&h, [0.1, 0.9], 0.05));
        assert!(!inside_hull(&h, [1.1, 0.5], 0.0) && !inside_hull(&h, [0.5, 0.98], 0.05));
    }
}
