//! `[[joint]]` and `[[spring]]` (links between rigid bodies, 2D and 3D): the serde types, their
//! validation, and their assembly into the [`Linked`] constraint hook around the Lagrange-multiplier
//! solver of [`crate::body::joints`] (Kajtar & Monaghan 2008, "SPH simulations of swimming linked
//! bodies", J. Comput. Phys. 227). Errors name the file, line and key.

use super::validate::{vector, Ctx};
use super::Scene;
use crate::body::joints::{self, Gait, JointError};
use crate::body::{Body, Dynamics, Linked, Shape};
use crate::dim::Dim;
use crate::error::SceneError;
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// `joint.type`.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum JointType {
    /// Pin: the anchor points of the two bodies coincide; free relative rotation (or a gait).
    Hinge,
    /// Fixed: pin plus a constant relative angle.
    Weld,
    /// Prismatic: the anchor of the second body slides along `axis` (fixed in the first), no
    /// relative rotation.
    Slider,
}

/// `[[joint]]`: a joint between two bodies, or between one body and the world (2D: in the plane;
/// 3D: a hinge turns about its `axis`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JointCfg {
    /// Label in `joints.csv` (default `joint<N>`).
    pub name: Option<String>,
    /// `hinge`, `weld` or `slider`.
    #[serde(rename = "type")]
    pub kind: JointType,
    /// Names of the two bodies `[a, b]`, or one name `[b]` for a joint to the world.
    pub bodies: Vec<String>,
    /// World point [m] at t = 0 where the bodies are joined (fixed in each body from then on).
    pub anchor: Vec<f64>,
    /// Slider axis, or in 3D a hinge's rotation axis (world direction at t = 0; it turns with
    /// the first body). Sliders, and hinges in 3D (required there).
    pub axis: Option<Vec<f64>>,
    /// Prescribed relative angle θ_b − θ_a − θ₀ (θ₀ at t = 0) [rad]. Hinges only.
    pub gait: Option<GaitCfg>,
    /// Rotational damper c [N m s/rad] (per metre of depth in 2D): torque −c (ω_b − ω_a) on b,
    /// the opposite on a; default 0 (none). Hinges without a gait only.
    pub damping: Option<f64>,
    /// Rotational spring k [N m/rad] (per metre of depth in 2D): torque −k (θ − rest_angle) on b;
    /// default 0. Hinges without a gait only.
    pub stiffness: Option<f64>,
    /// The spring's rest angle θ − θ₀ [rad] (default 0: the pose at t = 0). Needs `stiffness`.
    pub rest_angle: Option<f64>,
}

/// `joint.gait`: `type = "sinusoid" | "table"`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum GaitCfg {
    /// φ(t) = s(t) (offset + A sin(2π f t + phase)), s a start-up ramp (1 − cos(π t/ramp))/2 for
    /// t < ramp, 1 after (ramp = 0: none).
    Sinusoid {
        /// A [rad].
        amplitude: f64,
        /// f [Hz] (give frequency or period).
        frequency: Option<f64>,
        /// 1/f [s].
        period: Option<f64>,
        /// Phase [rad] (default 0).
        #[serde(default)]
        phase: f64,
        /// Constant offset [rad] (default 0).
        #[serde(default)]
        offset: f64,
        /// Start-up ramp duration [s] (default 0: none; then φ(0) ≠ 0 snaps the pose at t = 0).
        #[serde(default)]
        ramp: f64,
    },
    /// Piecewise-linear through (time, angle) points, held outside them.
    Table {
        /// Increasing times [s].
        time: Vec<f64>,
        /// Angles [rad].
        angle: Vec<f64>,
    },
    /// φ(t) an expression of the time `t` [s] (constants `pi`, `e`), e.g.
    /// `"0.3*sin(2*pi*t)*(1 - exp(-t))"`; φ' by a central difference.
    Expression {
        /// φ(t) [rad].
        angle: String,
    },
}

/// Step of the central differences of an expression gait [s]: φ' to ~1e-10 relative for laws
/// slower than 100 rad/s (truncation h²φ'''/6, round-off ε φ/h).
const GAIT_DT: f64 = 1e-5;

/// `[[spring]]`: a linear spring–damper between two body points, or a body point and a world point.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SpringCfg {
    /// Label in `springs.csv` (default `spring<N>`).
    pub name: Option<String>,
    /// One or two body names; with one, the second end is fixed in the world.
    pub bodies: Vec<String>,
    /// The two end points [m] at t = 0: on the first body, then on the second body (or the fixed
    /// world point).
    pub points: Vec<Vec<f64>>,
    /// Rest length ℓ₀ [m] (default: the initial distance between the points).
    pub rest_length: Option<f64>,
    /// k [N/m] (per metre of depth in 2D).
    pub stiffness: f64,
    /// c [N s/m] (default 0).
    #[serde(default)]
    pub damping: f64,
    /// Pull only, never push (a slack mooring line; default false).
    #[serde(default)]
    pub tension_only: bool,
}

fn finite(cx: &Ctx, key: &str, v: f64) -> Result<f64, SceneError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(cx.err(key, format!("must be a finite number, got {v}")))
    }
}

fn non_negative(cx: &Ctx, key: &str, v: f64) -> Result<f64, SceneError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(cx.err(key, format!("must be ≥ 0, got {v}")))
    }
}

/// Body indices of `names` (1 or 2 distinct bodies).
fn ends(cx: &Ctx, key: &str, names: &[String], bodies: &[Body]) -> Result<Vec<usize>, SceneError> {
    if names.is_empty() || names.len() > 2 {
        return Err(cx.err(key, format!("needs one or two body names, got {}", names.len())));
    }
    let idx = names
        .iter()
        .map(|n| {
            bodies.iter().position(|b| &b.name == n).ok_or_else(|| {
                let known: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
                cx.err(key, format!("no [[body]] is named `{n}` (bodies: {})", if known.is_empty() { "none".into() } else { known.join(", ") }))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    if idx.len() == 2 && idx[0] == idx[1] {
        return Err(cx.err(key, format!("names body `{}` twice: a joint links two different bodies (or one body to the world)", names[0])));
    }
    Ok(idx)
}

/// The gait law: ramp × (offset + A sin(ωt + ψ)), with exact first and second derivatives.
fn sinusoid(amplitude: f64, omega: f64, phase: f64, offset: f64, ramp: f64) -> Gait {
    if ramp == 0.0 {
        return Gait::Sinusoid { amplitude, omega, phase, offset };
    }
    Gait::Custom(std::sync::Arc::new(move |t: f64| {
        let (s, c) = (omega * t + phase).sin_cos();
        let (g, g1, g2) = (offset + amplitude * s, amplitude * omega * c, -amplitude * omega * omega * s);
        let (r, r1, r2) = if t < ramp {
            let a = PI / ramp;
            (0.5 * (1.0 - (a * t).cos()), 0.5 * a * (a * t).sin(), 0.5 * a * a * (a * t).cos())
        } else {
            (1.0, 0.0, 0.0)
        };
        (r * g, r1 * g + r * g1, r2 * g + 2.0 * r1 * g1 + r * g2)
    }))
}

fn gait(cx: &Ctx, key: &str, g: &GaitCfg, end_time: f64) -> Result<(Gait, String), SceneError> {
    Ok(match g {
        GaitCfg::Sinusoid { amplitude, frequency, period, phase, offset, ramp } => {
            let f = match (frequency, period) {
                (Some(f), None) if f.is_finite() && *f > 0.0 => *f,
                (None, Some(p)) if p.is_finite() && *p > 0.0 => 1.0 / p,
                (Some(_), Some(_)) => return Err(cx.err(&format!("{key}.period"), "give frequency or period, not both")),
                (None, None) => return Err(cx.err(key, "a sinusoid gait needs frequency [Hz] or period [s]")),
                (Some(f), None) => return Err(cx.err(&format!("{key}.frequency"), format!("must be a positive number, got {f}"))),
                (None, Some(p)) => return Err(cx.err(&format!("{key}.period"), format!("must be a positive number, got {p}"))),
            };
            let a = finite(cx, &format!("{key}.amplitude"), *amplitude)?;
            let ph = finite(cx, &format!("{key}.phase"), *phase)?;
            let off = finite(cx, &format!("{key}.offset"), *offset)?;
            let r = non_negative(cx, &format!("{key}.ramp"), *ramp)?;
            (sinusoid(a, TAU * f, ph, off, r), format!("gait {off} + {a} sin(2π·{f} t + {ph}) rad{}", if r > 0.0 { format!(", ramp {r} s") } else { String::new() }))
        }
        GaitCfg::Table { time, angle } => {
            if time.len() < 2 || time.windows(2).any(|w| !(w[1] > w[0])) || time.iter().any(|t| !t.is_finite()) {
                return Err(cx.err(&format!("{key}.time"), "needs at least 2 finite, strictly increasing times"));
            }
            if angle.len() != time.len() || angle.iter().any(|a| !a.is_finite()) {
                return Err(cx.err(&format!("{key}.angle"), format!("needs {} finite angles (one per time)", time.len())));
            }
            (Gait::Table { time: time.clone(), angle: angle.clone() }, format!("gait table of {} points", time.len()))
        }
        GaitCfg::Expression { angle } => {
            let k = format!("{key}.angle");
            let f = super::value::Value::Expr(angle.clone()).compile_t().map_err(|e| cx.err(&k, e))?;
            // Finite over the run (and a little past it, for the step that ends it).
            let end = end_time.max(0.0) * 1.01 + 1e-3;
            if let Some(t) = (0..=1000).map(|i| end * i as f64 / 1000.0).find(|&t| !f(t).is_finite()) {
                return Err(cx.err(&k, format!("`{angle}` is not finite at t = {t} s (it must be over the whole run)")));
            }
            let law = Gait::Custom(std::sync::Arc::new(move |t: f64| {
                let h = GAIT_DT;
                let (a, b, c) = (f(t - h), f(t), f(t + h));
                (b, (c - a) / (2.0 * h), (c - 2.0 * b + a) / (h * h))
            }));
            (law, format!("gait φ(t) = {angle} rad"))
        }
    })
}

/// The hinge spring–damper of `[[joint]]` `j` (None when it names neither damping nor stiffness,
/// or both are 0: nothing is built); refused on welds, sliders and gaits (no free angle to damp).
fn hinge_damper(cx: &Ctx, key: &str, j: &JointCfg) -> Result<Option<joints::HingeDamper>, SceneError> {
    let c = j.damping.map(|v| non_negative(cx, &format!("{key}.damping"), v)).transpose()?;
    let k = j.stiffness.map(|v| non_negative(cx, &format!("{key}.stiffness"), v)).transpose()?;
    let rest = j.rest_angle.map(|v| finite(cx, &format!("{key}.rest_angle"), v)).transpose()?;
    let named = [(c.is_some(), "damping"), (k.is_some(), "stiffness"), (rest.is_some(), "rest_angle")];
    let Some(&(_, first)) = named.iter().find(|(on, _)| *on) else { return Ok(None) };
    if j.kind != JointType::Hinge {
        let kind = if j.kind == JointType::Weld { "weld" } else { "slider" };
        return Err(cx.err(&format!("{key}.{first}"), format!("a rotational spring–damper acts on a hinge's free angle; a {kind} has none")));
    }
    if j.gait.is_some() {
        return Err(cx.err(&format!("{key}.{first}"), "the gait prescribes this hinge's angle: a spring–damper on it would only load the motor (give one or the other)"));
    }
    if rest.is_some() && k.is_none() {
        return Err(cx.err(&format!("{key}.rest_angle"), "needs stiffness: the rest angle is the rotational spring's"));
    }
    let (damping, stiffness) = (c.unwrap_or(0.0), k.unwrap_or(0.0));
    if damping == 0.0 && stiffness == 0.0 {
        return Ok(None);
    }
    Ok(Some(joints::HingeDamper { damping, stiffness, rest_angle: rest.unwrap_or(0.0) }))
}

/// True when `p` lies within one body size (the largest side of its bounding box) of `shape`.
fn near<D: Dim>(shape: &Shape, p: DVec3) -> bool {
    let (lo, hi) = shape.bounds();
    let size = (0..D::N).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
    shape.contains(&p.to_array()[..D::N], size)
}

/// The error for a solver refusal of joint `i` (singular names its joints).
fn solver_err(cx: &Ctx, scene: &Scene, e: JointError, fallback: &str) -> SceneError {
    let key = match &e {
        JointError::Singular(names) => names
            .first()
            .and_then(|n| scene.joint.iter().enumerate().position(|(i, j)| j.name.clone().unwrap_or_else(|| format!("joint{i}")) == *n))
            .map(|i| format!("joint[{i}]"))
            .unwrap_or_else(|| fallback.into()),
        _ => fallback.into(),
    };
    let hint = if matches!(e, JointError::Singular(_)) { ": remove a redundant joint, or free a body (a joint between prescribed bodies or a prescribed body and the world cannot move)" } else { "" };
    cx.err(&key, format!("{e}{hint}"))
}

/// Build the scene's joints and springs on the built `bodies` (their t = 0 state), project the
/// initial state onto the constraints, and return the hook; `None` when the scene has neither
/// (the bodies are then kicked alone, exactly as before).
pub(super) fn build<D: Dim>(scene: &Scene, cx: &Ctx, shapes: &[Shape], bodies: &mut [Body]) -> Result<Option<Linked>, SceneError> {
    if scene.joint.is_empty() && scene.spring.is_empty() {
        return Ok(None);
    }
    let mut c = joints::Constraints::new();
    let mut lines = Vec::new();
    let mut names: Vec<String> = Vec::new();
    for (i, j) in scene.joint.iter().enumerate() {
        let key = format!("joint[{i}]");
        let name = j.name.clone().unwrap_or_else(|| format!("joint{i}"));
        if names.contains(&name) {
            return Err(cx.err(&format!("{key}.name"), format!("joint `{name}` is defined twice")));
        }
        names.push(name.clone());
        let idx = ends(cx, &format!("{key}.bodies"), &j.bodies, bodies)?;
        let anchor = crate::body::to3::<D>(vector::<D>(cx, &format!("{key}.anchor"), &j.anchor)?);
        if !idx.iter().any(|&b| near::<D>(&shapes[b], anchor)) {
            return Err(cx.err(
                &format!("{key}.anchor"),
                format!("{:?} is more than one body size away from {}: the anchor is the world point at t = 0 where the bodies are joined", j.anchor, j.bodies.join(" and ")),
            ));
        }
        let (a, b) = if idx.len() == 2 { (Some(idx[0]), Some(idx[1])) } else { (None, Some(idx[0])) };
        // The solver gives the world, prescribed bodies and bodies held by fixed_until infinite
        // mass: a joint between two of them has nothing to move.
        let immovable = |e: Option<usize>| match e.map(|i| &bodies[i].dynamics) {
            None | Some(Dynamics::Prescribed { .. }) => true,
            Some(Dynamics::Free { fixed_until, .. }) => *fixed_until > 0.0,
        };
        if immovable(a) && immovable(b) {
            return Err(cx.err(
                &format!("{key}.bodies"),
                "neither end can move (the world, a prescribed body, or a body held by fixed_until): the joint has nothing to act on; joints on held bodies are not supported",
            ));
        }
        let takes_axis = j.kind == JointType::Slider || (j.kind == JointType::Hinge && D::N == 3);
        if j.axis.is_some() && !takes_axis {
            let why = if j.kind == JointType::Hinge { "a 2D hinge turns about z: axis applies to sliders and 3D hinges" } else { "applies to sliders (and hinges in 3D) only" };
            return Err(cx.err(&format!("{key}.axis"), why));
        }
        let axis = match &j.axis {
            Some(ax) => {
                let ax = crate::body::to3::<D>(vector::<D>(cx, &format!("{key}.axis"), ax)?);
                if !(ax.length() > 0.0) {
                    return Err(cx.err(&format!("{key}.axis"), "must not be zero"));
                }
                Some(ax.normalize())
            }
            None if takes_axis => {
                let what = if j.kind == JointType::Slider { format!("a slider needs axis = [{}]", if D::N == 3 { "x, y, z" } else { "x, y" }) } else { "a hinge in 3D needs axis = [x, y, z], the direction it turns about".to_string() };
                return Err(cx.err(&key, what));
            }
            None => None,
        };
        if j.gait.is_some() && j.kind != JointType::Hinge {
            return Err(cx.err(&format!("{key}.gait"), format!("a gait drives a hinge's angle; a {} has no free angle to drive", if j.kind == JointType::Weld { "weld" } else { "slider" })));
        }
        let damper = hinge_damper(cx, &key, j)?;
        let fail = |e: JointError| cx.err(&key, e.to_string());
        let k = match j.kind {
            JointType::Hinge => match axis {
                Some(ax) => c.revolute(bodies, &name, a, b, anchor, ax).map_err(fail)?,
                None => c.hinge(bodies, &name, a, b, anchor).map_err(fail)?,
            },
            JointType::Weld => c.weld(bodies, &name, a, b, anchor).map_err(fail)?,
            JointType::Slider => c.slider(bodies, &name, a, b, anchor, axis.unwrap_or(DVec3::X)).map_err(fail)?,
        };
        let kind = match j.kind {
            JointType::Hinge => "hinge",
            JointType::Weld => "weld",
            JointType::Slider => "slider",
        };
        let mut line = format!("joint {name}: {kind} {} at {:?}", j.bodies.join("–"), j.anchor);
        if let Some(ax) = axis {
            line.push_str(&format!(" axis [{}]", ax.to_array()[..D::N].iter().map(|x| format!("{x:.4}")).collect::<Vec<_>>().join(", ")));
        }
        if idx.len() == 1 {
            line.push_str(" (to the world)");
        }
        if let Some(g) = &j.gait {
            let (law, text) = gait(cx, &format!("{key}.gait"), g, scene.simulation.end_time)?;
            c.set_gait(k, law);
            line.push_str(&format!(", {text}"));
        }
        if let Some(d) = damper {
            c.set_damper(k, d);
            if d.damping > 0.0 {
                line.push_str(&format!(", rotational damper c {} N m s/rad", d.damping));
            }
            if d.stiffness > 0.0 {
                line.push_str(&format!(", rotational spring k {} N m/rad about {} rad", d.stiffness, d.rest_angle));
            }
        }
        lines.push(line);
    }
    let mut spring_names: Vec<String> = Vec::new();
    for (i, s) in scene.spring.iter().enumerate() {
        let key = format!("spring[{i}]");
        let name = s.name.clone().unwrap_or_else(|| format!("spring{i}"));
        if spring_names.contains(&name) {
            return Err(cx.err(&format!("{key}.name"), format!("spring `{name}` is defined twice")));
        }
        spring_names.push(name.clone());
        let idx = ends(cx, &format!("{key}.bodies"), &s.bodies, bodies)?;
        if s.points.len() != 2 {
            return Err(cx.err(&format!("{key}.points"), format!("needs 2 points (one per end; a world end's fixed point), got {}", s.points.len())));
        }
        let p: Vec<DVec3> = (0..2).map(|e| Ok(crate::body::to3::<D>(vector::<D>(cx, &format!("{key}.points[{e}]"), &s.points[e])?))).collect::<Result<_, SceneError>>()?;
        let k = non_negative(cx, &format!("{key}.stiffness"), s.stiffness)?;
        let damping = non_negative(cx, &format!("{key}.damping"), s.damping)?;
        let rest = match s.rest_length {
            Some(l) => Some(non_negative(cx, &format!("{key}.rest_length"), l)?),
            None => None,
        };
        let b = idx.get(1).copied();
        let n = c.spring(bodies, &name, Some(idx[0]), p[0], b, p[1], rest, k, damping).map_err(|e| cx.err(&key, e.to_string()))?;
        c.springs[n].tension_only = s.tension_only;
        lines.push(format!(
            "spring {name}: {} k {k} N/m, c {damping} N s/m, rest {:.6} m{}",
            if b.is_some() { s.bodies.join("–") } else { format!("{}–world", s.bodies[0]) },
            c.springs[n].rest,
            if s.tension_only { ", tension only" } else { "" }
        ));
    }
    let mut linked = Linked::new(c, lines);
    linked.project = scene.simulation.joint_projection.unwrap_or(true);
    linked.start(bodies, 0.0).map_err(|e| solver_err(cx, scene, e, "joint"))?;
    // A fixed step must be inside the explicit springs' stability limit ω dt < 2 (c w dt < 2);
    // an adaptive step keeps a quarter of it (DtLimit::Spring).
    if let (Some(dt), Some(s)) = (scene.simulation.dt, linked.inner.stiffest(bodies)) {
        if s.rate * dt >= 2.0 {
            let key = if s.hinge {
                format!("joint[{}].{}", scene.joint.iter().enumerate().position(|(i, j)| j.name.clone().unwrap_or_else(|| format!("joint{i}")) == s.name).unwrap_or(0), s.key)
            } else {
                format!("spring[{}].{}", spring_names.iter().position(|n| *n == s.name).unwrap_or(0), s.key)
            };
            let what = if s.key == "stiffness" { "ω = √(k w)" } else { "c w" };
            return Err(cx.err(
                &key,
                format!(
                    "`{}` is too stiff for simulation.dt = {dt}: {what} = {:.4e} 1/s with the bodies' masses (w = Σ 1/m + |arm|²/I), and the explicit spring step is unstable for dt ≥ 2/{} = {:.3e} s; take dt ≤ {:.3e} s ({} of the limit) or a softer spring",
                    s.name,
                    s.rate,
                    if s.key == "stiffness" { "ω" } else { "(c w)" },
                    2.0 / s.rate,
                    joints::SPRING_DT * 2.0 / s.rate,
                    joints::SPRING_DT
                ),
            ));
        }
    }
    Ok(Some(linked))
}

/// Pairs of bodies joined by a joint: they take no contact force from each other (they overlap
/// at the joint by construction).
pub(super) fn linked_pairs(linked: Option<&Linked>) -> Vec<(usize, usize)> {
    linked
        .map(|l| l.inner.joints.iter().filter_map(|j| Some((j.a?, j.b?))).collect())
        .unwrap_or_default()
}
