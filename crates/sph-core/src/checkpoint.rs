//! A model's whole state as a [`Snapshot`], and back: what a resumed run needs to take the same
//! steps, bit for bit, as a run that never stopped.
//!
//! The model is first rebuilt from its scene (so everything constant: physics, terms, body
//! shapes, joint anchors, fixed sets sorted into cells, is the scene's), then [`restore`]
//! overwrites the state that evolves: every particle array in storage order (`particles/`), the
//! sets' names and ranges (`sets/`; inlets may change them), the bodies' state (`bodies/`), the
//! constraint hook's (`constraints/`), the scheme's warm starts and statistics (`scheme/`), and
//! the world's clock, step counter, last dt and its limit, extremes (which the next dt reads) and
//! work counter (`world/`), and the open boundaries' next id, inlet buffer and totals (`open/`). The cell grids are rebuilt from the restored positions without
//! moving a particle (each step re-sorts before its first neighbour walk).

use crate::body::Body;
use crate::dim::Dim;
use crate::model::Model;
use crate::neighbours::SetGrid;
use crate::snapshot::Snapshot;
use crate::world::{DtLimit, Extremes, World};
use glam::{DQuat, DVec3};

const LIMITS: [DtLimit; 7] = [DtLimit::Acoustic, DtLimit::Viscous, DtLimit::Force, DtLimit::Fixed, DtLimit::Speed, DtLimit::Output, DtLimit::Spring];

/// Everything that evolves in `m`.
pub fn capture<D: Dim>(m: &Model<D>) -> Snapshot {
    let mut s = Snapshot::default();
    let w = &m.world;
    // Every field named, no `..`: a new field of the world does not compile until it is put in
    // the checkpoint here or marked as built from the scene (`_`) below.
    let World {
        particles: _,
        sets: _,
        grids: _,
        lattice: _,
        physics: _,
        settings: _,
        domain: _,
        periodic: _,
        time: _,
        steps: _,
        dt: _,
        dt_limit: _,
        extremes: _,
        particle_steps: _,
        bodies: _,
        constraints: _,
        reduce: _,
        open: _,
        skin: _,
    } = w;
    w.particles.save(&mut s);
    s.put_text("sets/name", w.sets.iter().map(|x| x.name.clone()).collect());
    s.put_u64("sets/start", w.sets.iter().map(|x| x.range.start as u64).collect());
    s.put_u64("sets/end", w.sets.iter().map(|x| x.range.end as u64).collect());
    save_bodies(&w.bodies, &mut s);
    if let Some(o) = &w.open {
        o.save(&mut s);
    }
    w.constraints.save(&mut s);
    if let Some(skin) = &w.skin {
        // Every field named: the accelerations evolve; masses, springs and the period come from
        // the scene, the range from the sets.
        let crate::body::Skin { particles: _, mass: _, links: _, anchors: _, accel, period: _ } = skin;
        s.put_f64("skin/accel", 3, accel.iter().flat_map(|a| a.to_array()).collect());
    }
    m.scheme.save_state(&mut s);
    let code = LIMITS.iter().position(|l| *l == w.dt_limit).unwrap_or(0) as u64;
    s.put_u64("world/counters", vec![w.steps, w.particle_steps, code]);
    s.put_f64("world/clock", 1, vec![w.time, w.dt]);
    s.put_f64("world/extremes", 1, vec![w.extremes.v_max, w.extremes.a_max, w.extremes.density_error]);
    s
}

/// Overwrite the evolving state of `m` (built from the same scene) with `s`.
pub fn restore<D: Dim>(m: &mut Model<D>, s: &Snapshot) -> Result<(), String> {
    let Model { world: w, scheme } = m;
    let names = s.text("sets/name")?;
    let (start, end) = (s.u64("sets/start")?, s.u64("sets/end")?);
    let ours: Vec<&str> = w.sets.iter().map(|x| x.name.as_str()).collect();
    if names.iter().map(String::as_str).ne(ours.iter().copied()) || start.len() != names.len() || end.len() != names.len() {
        return Err(format!("the checkpoint's particle sets {names:?} are not the scene's {ours:?}"));
    }
    w.particles.load(s)?;
    let n = w.particles.len() as u64;
    for (k, set) in w.sets.iter_mut().enumerate() {
        if start[k] > end[k] || end[k] > n {
            return Err(format!("checkpoint set '{}' has range {}..{} outside {n} particles", set.name, start[k], end[k]));
        }
        set.range = start[k] as usize..end[k] as usize;
    }
    for k in 0..w.sets.len() {
        if let crate::particles::SetKind::Body { body, .. } = w.sets[k].kind {
            w.bodies[body].particles = w.sets[k].range.clone();
        }
    }
    load_bodies(&mut w.bodies, s)?;
    if let Some(skin) = &mut w.skin {
        if let Some(k) = w.sets.iter().position(|x| matches!(x.kind, crate::particles::SetKind::Skin { .. })) {
            skin.particles = w.sets[k].range.clone();
        }
        let n = skin.mass.len();
        let a = s.f64_n("skin/accel", 3 * n)?;
        skin.accel = (0..n).map(|k| v3(&a, k)).collect();
    }
    if let Some(o) = &mut w.open {
        o.load(s)?;
    }
    w.constraints.load(s)?;
    let c = s.u64("world/counters")?;
    if c.len() != 3 {
        return Err("checkpoint array 'world/counters' must have 3 values".into());
    }
    (w.steps, w.particle_steps) = (c[0], c[1]);
    w.dt_limit = *LIMITS.get(c[2] as usize).ok_or("checkpoint array 'world/counters': unknown dt limit code")?;
    let clock = s.f64_n("world/clock", 2)?;
    (w.time, w.dt) = (clock[0], clock[1]);
    let e = s.f64_n("world/extremes", 3)?;
    w.extremes = Extremes { v_max: e[0], a_max: e[1], density_error: e[2] };
    index_grids(w);
    scheme.restore_state(w, s)
}

/// Rebuild every set's grid over the particles where they are, keeping the storage order: a
/// set stored sorted gets a plain grid, any other an indexed one (as bodies have).
fn index_grids<D: Dim>(w: &mut World<D>) {
    w.grids.resize(w.sets.len(), SetGrid::default());
    for k in 0..w.sets.len() {
        let r = w.sets[k].range.clone();
        let (mut grid, order) = SetGrid::build::<D>(&w.lattice, &w.particles.x[r]);
        let sorted = order.iter().enumerate().all(|(i, &o)| o as usize == i);
        grid.order = (!sorted).then_some(order);
        w.grids[k] = grid;
    }
}

fn v3(v: &[f64], k: usize) -> DVec3 {
    DVec3::new(v[3 * k], v[3 * k + 1], v[3 * k + 2])
}

/// The evolving state of the bodies, one row each (`bodies/<quantity>`).
fn save_bodies(bodies: &[Body], s: &mut Snapshot) {
    // Every field named: the evolving ones are saved below; the others come from the scene.
    for b in bodies {
        let Body {
            name: _,
            dynamics: _,
            group: _,
            members: _,
            particles: _,
            local: _,
            center0: _,
            position: _,
            velocity: _,
            orientation: _,
            angular_momentum: _,
            omega: _,
            acceleration: _,
            angular_acceleration: _,
            force: _,
            torque: _,
            radius: _,
            planar: _,
        } = b;
    }
    s.put_text("bodies/name", bodies.iter().map(|b| b.name.clone()).collect());
    let rows = |f: &dyn Fn(&Body) -> DVec3| -> Vec<f64> { bodies.iter().flat_map(|b| f(b).to_array()).collect() };
    s.put_f64("bodies/position", 3, rows(&|b| b.position));
    s.put_f64("bodies/velocity", 3, rows(&|b| b.velocity));
    s.put_f64("bodies/angular_momentum", 3, rows(&|b| b.angular_momentum));
    s.put_f64("bodies/omega", 3, rows(&|b| b.omega));
    s.put_f64("bodies/acceleration", 3, rows(&|b| b.acceleration));
    s.put_f64("bodies/angular_acceleration", 3, rows(&|b| b.angular_acceleration));
    s.put_f64("bodies/force", 3, rows(&|b| b.force));
    s.put_f64("bodies/torque", 3, rows(&|b| b.torque));
    s.put_f64("bodies/orientation", 4, bodies.iter().flat_map(|b| [b.orientation.x, b.orientation.y, b.orientation.z, b.orientation.w]).collect());
}

fn load_bodies(bodies: &mut [Body], s: &Snapshot) -> Result<(), String> {
    let names = s.text("bodies/name")?;
    if names.iter().map(String::as_str).ne(bodies.iter().map(|b| b.name.as_str())) {
        return Err(format!("the checkpoint's bodies {names:?} are not the scene's"));
    }
    let n = bodies.len();
    let get = |q: &str| s.f64_n(&format!("bodies/{q}"), 3 * n);
    let (x, v, l, om) = (get("position")?, get("velocity")?, get("angular_momentum")?, get("omega")?);
    let (a, al, f, t) = (get("acceleration")?, get("angular_acceleration")?, get("force")?, get("torque")?);
    let q = s.f64_n("bodies/orientation", 4 * n)?;
    for (k, b) in bodies.iter_mut().enumerate() {
        b.position = v3(x, k);
        b.velocity = v3(v, k);
        b.angular_momentum = v3(l, k);
        b.omega = v3(om, k);
        b.acceleration = v3(a, k);
        b.angular_acceleration = v3(al, k);
        b.force = v3(f, k);
        b.torque = v3(t, k);
        b.orientation = DQuat::from_xyzw(q[4 * k], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3]);
    }
    Ok(())
}
