//! Open boundaries: inlets that create fluid particles and outlets that remove them, with buffer
//! zones in the style of Tafuni, Domínguez, Vacondio & Crespo (2018), "A versatile algorithm for
//! the treatment of open boundary conditions in smoothed particle hydrodynamics GPU models",
//! Comput. Methods Appl. Mech. Engrg. 342, 604–624 (the DualSPHysics inlet/outlet).
//!
//! Each boundary is a plane patch with `layers` layers of buffer particles behind it. Buffer
//! particles belong to the fluid set (the fluid sees them as ordinary neighbours, so its kernel
//! is complete at the plane) but their state is imposed, not integrated: their acceleration and
//! density rate are zeroed after each evaluation ([`OpenBoundaries::hold`]), so they move at
//! their velocity, and after each step ([`OpenBoundaries::update`]) each quantity of the buffer
//! is prescribed or extrapolated from the fluid at the particle's ghost node (§3.1; see
//! [`extrapolate`]). Membership is by position: a particle is a buffer particle while it lies in
//! the buffer (no flag is stored).
//!
//! - **Inlet** (§3.2): buffer particles keep the velocity they were created with (the inlet's
//!   `velocity`); their density is prescribed or extrapolated. When an inlet particle crosses the
//!   plane into the fluid it becomes fluid, and a new buffer particle with its velocity, density
//!   and mass is created one buffer depth upstream (x + depth·n), so the buffer lattice stays
//!   full. New particles take fresh ids (one above the largest so far): no other id changes.
//! - **Outlet** (§3.3): fluid particles that cross the plane become buffer particles; their
//!   velocity is extrapolated (or prescribed), their density prescribed from the outlet pressure
//!   (or extrapolated); a particle that leaves the far side of the buffer is removed.
//!
//! With several fluids each inlet brings one fluid (its buffer particles belong to that fluid's
//! set) and outlets take every fluid: [`OpenBoundaries::update`] runs once per fluid set, each
//! buffer particle extrapolated from the fluid of its own set, a prescribed pressure turned into
//! its own fluid's density. A particle of another fluid that flows into an inlet's buffer is
//! removed like fluid flowing back.
//!
//! A scene without open boundaries holds `None` in [`crate::world::World::open`] and runs none of
//! this.

mod extrapolate;
mod snapshot;
mod zone;

pub use extrapolate::Sources;
pub use zone::{InflowLaw, Place, WaterLevel, Zone, ZoneKind};

use crate::dim::Dim;
use crate::equations::eos::Tait;
use crate::kernel::Kernel;
use crate::neighbours::{Lattice, Periodic, SetGrid};
use crate::particles::Particles;
use rayon::prelude::*;
use std::ops::Range;

/// Particles and mass that crossed one open boundary since the start [kg; per metre in 2D].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Totals {
    /// Particles created (inlets).
    pub created: u64,
    /// Particles removed past the buffer's far side.
    pub removed: u64,
    /// Mass created [kg].
    pub mass_created: f64,
    /// Mass removed [kg].
    pub mass_removed: f64,
}

/// A fluid set the open boundaries act on.
#[derive(Clone, Debug)]
pub struct OpenFluid {
    /// Index of the set in the world.
    pub set: usize,
    /// Its fluid (material index, as in [`ZoneKind::Inlet`]'s `fluid`).
    pub fluid: usize,
    /// Its name (`sph check`).
    pub name: String,
    /// Its equation of state: a prescribed pressure becomes this fluid's density.
    pub eos: Tait,
}

/// The open boundaries of a world, acting on its fluid sets.
#[derive(Clone, Debug)]
pub struct OpenBoundaries<D: Dim> {
    /// The boundaries, inlets and outlets in scene order.
    pub zones: Vec<Zone<D>>,
    /// The fluid sets they act on, in set order.
    pub fluids: Vec<OpenFluid>,
    /// Particle spacing [m].
    pub dx: f64,
    /// The next free particle id.
    pub next_id: u64,
    /// Per zone: what crossed it.
    pub totals: Vec<Totals>,
    /// Ids of the inlet buffer particles after the last update, ascending, of every fluid set (an
    /// inlet particle that leaves its buffer into the fluid is replaced: only these are).
    inlet_ids: Vec<u64>,
    /// The inlet buffers' ids of the fluid sets updated so far in this step ([`OpenBoundaries::commit`]).
    fresh_ids: Vec<u64>,
    /// Per particle of the set, scratch: (zone + 1 or 0, place).
    places: Vec<(u16, Place)>,
    /// Per zone: its lattice columns along each tangent.
    counts: Vec<Vec<usize>>,
}

/// What [`OpenBoundaries::update`] changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Changed {
    /// Particles created.
    pub created: usize,
    /// Particles removed.
    pub removed: usize,
}

impl<D: Dim> OpenBoundaries<D> {
    /// Open boundaries on the fluid sets `fluids` (storage `ranges`, one per fluid) of `ps`;
    /// `next_id` above every id.
    pub fn new(zones: Vec<Zone<D>>, fluids: Vec<OpenFluid>, dx: f64, ps: &Particles<D>, ranges: &[Range<usize>]) -> Self {
        let next_id = ps.id.iter().max().map_or(0, |m| m + 1);
        let totals = vec![Totals::default(); zones.len()];
        let counts = zones.iter().map(|z| z.counts(dx)).collect();
        let mut ob = OpenBoundaries { zones, fluids, dx, next_id, totals, inlet_ids: Vec::new(), fresh_ids: Vec::new(), places: Vec::new(), counts };
        for r in ranges {
            ob.classify(ps, r.clone());
            let ids = ob.inlet_buffer_ids(ps, r.clone());
            ob.fresh_ids.extend(ids);
        }
        ob.commit();
        ob
    }

    /// After [`OpenBoundaries::update`] has run on every fluid set: their inlet buffers' ids become
    /// the ones the next step looks up.
    pub fn commit(&mut self) {
        self.inlet_ids = std::mem::take(&mut self.fresh_ids);
        self.inlet_ids.sort_unstable();
    }

    /// What `sph check` prints: one line per boundary.
    pub fn describe(&self) -> Vec<String> {
        let many = self.fluids.len() > 1;
        let v = |p: Option<f64>, eos: &Tait| p.map_or("density extrapolated".to_string(), |p| format!("pressure {p} Pa (density {} kg/m³)", eos.density(p)));
        let first = self.fluids.first();
        self.zones
            .iter()
            .map(|z| match z.kind {
                ZoneKind::Inlet { pressure, fluid, level } => {
                    let f = self.fluids.iter().find(|f| f.fluid == fluid).or(first);
                    format!(
                        "{}: {}buffer {} m deep, velocity prescribed per column{}, {}; particles created at the plane (Tafuni et al. 2018)",
                        z.name,
                        if many { format!("{}, ", f.map_or("", |f| &f.name)) } else { String::new() },
                        z.depth,
                        if z.law.is_some() { " (varying in time)" } else { "" },
                        match level {
                            Some(l) => format!("water level {} m (buffer below it, hydrostatic pressure)", l.height),
                            None => f.map_or(String::new(), |f| v(pressure, &f.eos)),
                        }
                    )
                }
                ZoneKind::Outlet { level: Some(l), velocity, .. } => format!(
                    "{}: {}buffer {} m deep, velocity {}, water level {} m (hydrostatic pressure under it); particles removed past the buffer",
                    z.name,
                    if many { "every fluid, " } else { "" },
                    z.depth,
                    velocity.map_or("extrapolated".to_string(), |u| format!("{:?} m/s", &u[..D::N])),
                    l.height
                ),
                ZoneKind::Outlet { pressure, velocity, .. } => format!(
                    "{}: {}buffer {} m deep, velocity {}, {}; particles removed past the buffer",
                    z.name,
                    if many { "every fluid, " } else { "" },
                    z.depth,
                    velocity.map_or("extrapolated".to_string(), |u| format!("{:?} m/s", &u[..D::N])),
                    match (pressure, many) {
                        (Some(p), true) => format!("pressure {p} Pa (each fluid's density)"),
                        _ => first.map_or(String::new(), |f| v(pressure, &f.eos)),
                    }
                ),
            })
            .collect()
    }

    /// Where each particle of `range` lies: the first zone whose buffer (or beyond) holds it
    /// over its patch, else the first that holds it within its margin ([`locate`]).
    fn classify(&mut self, ps: &Particles<D>, range: Range<usize>) {
        let zones = &self.zones;
        self.places.clear();
        self.places.par_extend(ps.x[range].par_iter().with_min_len(1024).map(|&x| locate(zones, x)));
    }

    fn inlet_buffer_ids(&self, ps: &Particles<D>, range: Range<usize>) -> Vec<u64> {
        let mut ids: Vec<u64> = range
            .zip(&self.places)
            .filter(|(_, &(z, p))| p == Place::Buffer && self.zones[z as usize - 1].is_inlet())
            .map(|(i, _)| ps.id[i])
            .collect();
        ids.sort_unstable();
        ids
    }

    /// Zero the acceleration of every buffer particle of `range` after a force evaluation: buffer
    /// particles move at their imposed velocity.
    pub fn hold(&self, ps: &mut Particles<D>, range: Range<usize>) {
        let zones = &self.zones;
        let (x, a) = (&ps.x[range.clone()], &mut ps.a[range]);
        a.par_iter_mut().zip(x.par_iter()).with_min_len(1024).for_each(|(a, &x)| {
            if zones.iter().any(|z| z.place(x) != Place::Fluid) {
                *a = D::Vector::default();
            }
        });
    }

    /// Particle shifting with open boundaries: no shift for a buffer particle (its state is
    /// imposed) and none that would carry a fluid particle into a buffer (it would leave the fluid
    /// by shifting, not by the flow). `shift` is indexed like `range`'s particles.
    pub fn hold_shift(&self, ps: &Particles<D>, range: Range<usize>, shift: &mut [D::Vector]) {
        let zones = &self.zones;
        let x = &ps.x[range];
        shift.par_iter_mut().zip(x.par_iter()).with_min_len(1024).for_each(|(s, &x)| {
            if zones.iter().any(|z| z.place(x) != Place::Fluid || z.place(x + *s) != Place::Fluid) {
                *s = D::Vector::default();
            }
        });
    }

    /// Inlets with a time-dependent velocity: their columns' inflow at the step's end time `t`
    /// (once per step, before [`OpenBoundaries::update`]).
    pub fn set_time(&mut self, t: f64) {
        for z in &mut self.zones {
            z.set_time(t);
        }
    }

    /// After a step, on the fluid set `self.fluids[j]` (storage `range`): impose or extrapolate
    /// the buffer state, create inlet particles, remove the particles past the buffers. The set's
    /// grid must be the one of the step (positions moved by at most half a step since). Returns
    /// what changed in count; when anything did, the set's range has grown or shrunk and the
    /// caller must rebuild the grid. Call [`OpenBoundaries::commit`] once every set is updated.
    #[allow(clippy::too_many_arguments)]
    pub fn update<K: Kernel>(&mut self, k: &K, j: usize, ps: &mut Particles<D>, range: Range<usize>, grid: &SetGrid, lattice: &Lattice, periodic: &Periodic<D>) -> Changed {
        let eos = self.fluids[j].eos;
        self.classify(ps, range.clone());
        let base = range.start;
        // Buffer particles and their ghosts.
        let buffer: Vec<usize> = (0..range.len()).filter(|&l| self.places[l].1 == Place::Buffer).collect();
        let source: Vec<bool> = self.places.iter().map(|&(z, _)| z == 0).collect();
        let ghosts: Vec<D::Vector> = buffer.iter().map(|&l| self.zones[self.places[l].0 as usize - 1].ghost(ps.x[base + l])).collect();
        // A ghost with less than a fifth of a full kernel's weight of fluid keeps its value.
        let min_weight = 0.2;
        let values = {
            let s = Sources { ps, range: range.clone(), grid, lattice, periodic, source: &source };
            extrapolate::at_ghosts(k, &s, &ghosts, min_weight)
        };
        for (&l, val) in buffer.iter().zip(&values) {
            let i = base + l;
            let zone = &self.zones[self.places[l].0 as usize - 1];
            let p_p = zone.kind.pressure_at::<D>(&eos, ps.x[i]);
            let v_p = match zone.kind {
                ZoneKind::Outlet { velocity, .. } => velocity,
                ZoneKind::Inlet { .. } => None,
            };
            match (p_p, val) {
                (Some(p), _) => ps.rho[i] = eos.density(p),
                (None, Some((r, _))) => ps.rho[i] = *r,
                _ => {}
            }
            if zone.is_inlet() {
                ps.v[i] = zone.inflow[zone.column(ps.x[i], &self.counts[self.places[l].0 as usize - 1])];
                // Tracers: the inlet's values (diffusion from the fluid does not change them).
                zone.give_tracers(&mut ps.tracers, i);
            } else {
                match (v_p, val) {
                    (Some(v), _) => ps.v[i] = D::from_slice(&v[..D::N]),
                    (None, Some((_, v))) => ps.v[i] = *v,
                    _ => {}
                }
            }
            ps.drho[i] = 0.0;
            ps.a[i] = D::Vector::default();
        }
        // Inlet particles that left their buffer into the fluid: a new one a buffer depth upstream.
        let mut spawn: Vec<(usize, usize)> = Vec::new();
        for (l, &(z, _)) in self.places.iter().enumerate() {
            if z != 0 {
                continue;
            }
            let i = base + l;
            if self.inlet_ids.binary_search(&ps.id[i]).is_err() {
                continue;
            }
            // It was an inlet buffer particle; which inlet now holds it just behind the plane?
            let x = ps.x[i];
            if let Some(zi) = first_over(&self.zones, |zn, margin| zn.is_inlet() && zn.s(x) < 0.0 && zn.over_patch_within(x, margin)) {
                spawn.push((i, zi));
            }
        }
        // Removal: past any buffer's far side, and fluid that flowed back into an inlet buffer
        // (it would disturb the buffer's lattice, and crossing back it would be replaced twice).
        let keep: Vec<bool> = (0..range.len())
            .map(|l| {
                let (z, p) = self.places[l];
                !(p == Place::Beyond || (p == Place::Buffer && self.zones[z as usize - 1].is_inlet() && self.inlet_ids.binary_search(&ps.id[base + l]).is_err()))
            })
            .collect();
        for (l, &(z, _)) in self.places.iter().enumerate() {
            if !keep[l] {
                let t = &mut self.totals[z as usize - 1];
                t.removed += 1;
                t.mass_removed += ps.m[base + l];
            }
        }
        let removed = keep.iter().filter(|&&k| !k).count();
        // New particles, in storage order of their parents (deterministic on any thread count).
        let mut new = Vec::with_capacity(spawn.len());
        for &(i, zi) in &spawn {
            let zone = &self.zones[zi];
            let x = ps.x[i] + zone.normal * zone.depth;
            let v = zone.inflow[zone.column(x, &self.counts[zi])];
            new.push((self.next_id, x, v, ps.rho[i], ps.m[i]));
            self.next_id += 1;
            let t = &mut self.totals[zi];
            t.created += 1;
            t.mass_created += ps.m[i];
        }
        let changed = Changed { created: new.len(), removed };
        if removed > 0 {
            ps.retain_in(range.clone(), &keep);
        }
        let end = range.end - removed;
        if !new.is_empty() {
            ps.insert_at(end, &new);
            for (n, &(_, zi)) in spawn.iter().enumerate() {
                self.zones[zi].give_tracers(&mut ps.tracers, end + n);
            }
        }
        let new_range = range.start..end + new.len();
        // The inlet buffers now: classified afresh (the new particles are in them).
        self.classify(ps, new_range.clone());
        let ids = self.inlet_buffer_ids(ps, new_range);
        self.fresh_ids.extend(ids);
        changed
    }
}

/// Where `x` lies among `zones`: (zone + 1, place) of the first zone whose buffer (or beyond)
/// holds it over its patch, else of the first that holds it within its margin; (0, fluid) when
/// none does. Zones side by side (two inlets of two fluids) share the margin at their common
/// edge: a particle there belongs to the zone it lies over.
fn locate<D: Dim>(zones: &[Zone<D>], x: D::Vector) -> (u16, Place) {
    first_over(zones, |z, margin| z.s(x) >= 0.0 && z.over_patch_within(x, margin)).map_or((0, Place::Fluid), |z| (z as u16 + 1, zones[z].place(x)))
}

/// The first zone for which `holds(zone, 0)` (a position over its patch itself), else the first
/// for which `holds(zone, its margin)`.
fn first_over<D: Dim>(zones: &[Zone<D>], holds: impl Fn(&Zone<D>, f64) -> bool) -> Option<usize> {
    zones.iter().position(|z| holds(z, 0.0)).or_else(|| zones.iter().position(|z| holds(z, z.margin)))
}
