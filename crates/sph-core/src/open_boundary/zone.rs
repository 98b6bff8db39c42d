//! The geometry of one open boundary: a plane patch (a segment in 2D, a rectangle in 3D) with its
//! outward normal, and the buffer of `layers` particle layers behind it.

use crate::dim::Dim;
use crate::equations::eos::Tait;
use std::sync::Arc;

/// Inflow or outflow, with what each imposes (Tafuni et al. 2018, §3: each buffer quantity is
/// either prescribed or extrapolated from the fluid).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ZoneKind {
    /// Inlet of one fluid: its buffer particles take the prescribed velocity of their lattice
    /// column; their pressure is prescribed (`Some(p)`, the density the fluid's equation of state
    /// gives) or their density extrapolated from the fluid (`None`).
    Inlet {
        /// Prescribed pressure [Pa]; `None`: density extrapolated (or set by `level`).
        pressure: Option<f64>,
        /// The fluid that enters: index of its `[[fluid]]` (material).
        fluid: usize,
        /// A free surface at the inlet: its buffer holds water below this level only, in
        /// hydrostatic balance under it.
        level: Option<WaterLevel>,
    },
    /// Outlet, for every fluid: its buffer particles' velocity is prescribed (`Some`) or
    /// extrapolated (`None`); their pressure prescribed (`Some(p)`: each fluid's density at p) or
    /// their density extrapolated.
    Outlet {
        /// Prescribed pressure [Pa]; `None`: density extrapolated (or set by `level`).
        pressure: Option<f64>,
        /// A free surface at the outlet (the downstream level of a subcritical channel): its
        /// buffer takes the hydrostatic pressure under it.
        level: Option<WaterLevel>,
        /// Prescribed velocity [m/s] as D components; `None`: extrapolated.
        velocity: Option<[f64; 3]>,
    },
}

impl ZoneKind {
    /// The pressure this boundary prescribes at `x` in a fluid of equation of state `eos` [Pa]:
    /// the hydrostatic pressure under its water level, else its `pressure`; `None`: the density
    /// is extrapolated.
    pub fn pressure_at<D: Dim>(&self, eos: &Tait, x: D::Vector) -> Option<f64> {
        match *self {
            ZoneKind::Inlet { level: Some(l), .. } | ZoneKind::Outlet { level: Some(l), .. } => Some(l.pressure::<D>(eos, x)),
            ZoneKind::Inlet { pressure, .. } | ZoneKind::Outlet { pressure, .. } => pressure,
        }
    }
}

/// The free-surface level at an inlet (a river, a channel fed from a reservoir) or an outlet (the
/// downstream level): the buffer's particles take the hydrostatic pressure under it,
/// p = p_b + ρ₀ g (level − height); an inlet's buffer holds fluid below the level only.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterLevel {
    /// Height of the free surface [m], measured along `up`.
    pub height: f64,
    /// Unit vector against gravity (D components used).
    pub up: [f64; 3],
    /// |g| [m/s²].
    pub g: f64,
}

impl WaterLevel {
    /// Depth of `x` below the level [m] (0 above it).
    pub fn depth<D: Dim>(&self, x: D::Vector) -> f64 {
        (self.height - D::dot(x, D::from_slice(&self.up[..D::N]))).max(0.0)
    }

    /// The hydrostatic pressure at `x` under the level in a fluid of equation of state `eos` [Pa]
    /// (its background pressure included, as [`Tait::density`] takes it).
    pub fn pressure<D: Dim>(&self, eos: &Tait, x: D::Vector) -> f64 {
        eos.background + eos.rho0 * self.g * self.depth::<D>(x)
    }
}

/// One open boundary. Positions are classified by their signed distance s = (x − o)·n along the
/// outward normal n (pointing from the fluid into the buffer) and their tangential coordinates:
/// the buffer is 0 ≤ s < depth over the patch; s ≥ depth is outside (particles there are removed).
#[derive(Clone, Debug)]
pub struct Zone<D: Dim> {
    /// Scene key (`inlet[0]`, `outlet[1]`), used in messages and reports.
    pub name: String,
    /// Inlet or outlet.
    pub kind: ZoneKind,
    /// A corner of the patch [m].
    pub origin: D::Vector,
    /// Outward unit normal (from the fluid into the buffer).
    pub normal: D::Vector,
    /// Unit tangents along the patch edges (D − 1 of them) with the edge lengths [m].
    pub tangents: Vec<(D::Vector, f64)>,
    /// Buffer depth along the normal: layers · dx [m].
    pub depth: f64,
    /// Tangential tolerance [m]: a particle up to this far beside the patch still belongs to it
    /// (fluid may sit a fraction of dx inside a wall layer).
    pub margin: f64,
    /// Inlets: the prescribed velocity of each lattice column of the patch (tangential cells of
    /// one spacing, first tangent fastest; see [`Zone::column`]); empty for outlets.
    pub inflow: Vec<D::Vector>,
    /// Inlets whose velocity depends on time: the law that sets [`Zone::inflow`] at each step
    /// ([`Zone::set_time`]); `None`: the inflow is fixed.
    pub law: Option<InflowLaw<D>>,
    /// Inlets: the value of each of the scene's tracers in the water that enters (kept by the
    /// buffer's particles, given to every particle created); empty for outlets.
    pub tracers: Vec<f64>,
}

/// A time-dependent inflow: the velocity of each lattice column as a function of position and
/// time, evaluated at the column's centre in the buffer layer next to the plane.
#[derive(Clone)]
pub struct InflowLaw<D: Dim> {
    /// Where each column's velocity is evaluated [m] (one per entry of [`Zone::inflow`]).
    pub columns: Vec<D::Vector>,
    /// Velocity [m/s] at (position, time t [s]).
    pub velocity: Arc<dyn Fn(&[f64], f64) -> D::Vector + Send + Sync>,
}

impl<D: Dim> std::fmt::Debug for InflowLaw<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "InflowLaw {{ columns: {} }}", self.columns.len())
    }
}

/// Where a position lies relative to a zone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// On the fluid side of the plane, or beside the patch.
    Fluid,
    /// In the buffer.
    Buffer,
    /// Past the buffer's far side (removed).
    Beyond,
}

impl<D: Dim> Zone<D> {
    /// Signed distance along the outward normal [m].
    #[inline]
    pub fn s(&self, x: D::Vector) -> f64 {
        D::dot(x - self.origin, self.normal)
    }

    /// True when `x` projects onto the patch (within the margin).
    #[inline]
    pub fn over_patch(&self, x: D::Vector) -> bool {
        self.over_patch_within(x, self.margin)
    }

    /// True when `x` projects onto the patch widened by `margin` [m] (0: the patch itself; two
    /// patches side by side share their edge's margins, and a position there belongs to the one
    /// it lies over).
    #[inline]
    pub fn over_patch_within(&self, x: D::Vector, margin: f64) -> bool {
        let r = x - self.origin;
        self.tangents.iter().all(|&(t, len)| {
            let c = D::dot(r, t);
            c >= -margin && c <= len + margin
        })
    }

    /// Give particle `i` this inlet's tracer values (`tracers`: per tracer, per particle).
    pub fn give_tracers(&self, tracers: &mut [Vec<f64>], i: usize) {
        for (c, &v) in tracers.iter_mut().zip(&self.tracers) {
            c[i] = v;
        }
    }

    /// Where `x` lies.
    #[inline]
    pub fn place(&self, x: D::Vector) -> Place {
        let s = self.s(x);
        if s < 0.0 || !self.over_patch(x) {
            Place::Fluid
        } else if s < self.depth {
            Place::Buffer
        } else {
            Place::Beyond
        }
    }

    /// Lattice columns along each tangent at spacing `dx`.
    pub fn counts(&self, dx: f64) -> Vec<usize> {
        self.tangents.iter().map(|&(_, len)| ((len / dx).round() as usize).max(1)).collect()
    }

    /// The lattice column (index into [`Zone::inflow`]) over which `x` lies, clamped to the patch.
    pub fn column(&self, x: D::Vector, counts: &[usize]) -> usize {
        let r = x - self.origin;
        let (mut col, mut stride) = (0, 1);
        for (a, &(t, len)) in self.tangents.iter().enumerate() {
            let c = (D::dot(r, t) / len * counts[a] as f64).floor().clamp(0.0, (counts[a] - 1) as f64) as usize;
            col += c * stride;
            stride *= counts[a];
        }
        col
    }

    /// Inlets with a time-dependent velocity: set each column's inflow to the law at time `t`. A
    /// velocity that would point out of the fluid (the scene checks it does not, at 1000 times up
    /// to `end_time`; a run taken further is not checked) is clamped to its tangential part: an
    /// inlet does not suck fluid back.
    pub fn set_time(&mut self, t: f64) {
        let Some(law) = &self.law else { return };
        let inward = self.normal * -1.0;
        for (v, &x) in self.inflow.iter_mut().zip(&law.columns) {
            let u = (law.velocity)(&D::to_vec(x), t);
            let un = D::dot(u, inward);
            *v = if un < 0.0 { u - inward * un } else { u };
        }
    }

    /// True for inlets.
    pub fn is_inlet(&self) -> bool {
        matches!(self.kind, ZoneKind::Inlet { .. })
    }

    /// The buffer lattice at spacing `dx`: layer k at s = (k + ½)dx, k < layers, tangential
    /// coordinates (i + ½)dx along each edge (the fill lattice of a patch whose corners lie on
    /// lattice lines).
    pub fn lattice(&self, dx: f64) -> Vec<D::Vector> {
        let layers = (self.depth / dx).round() as usize;
        let counts = self.counts(dx);
        let mut out = Vec::new();
        let total: usize = counts.iter().product();
        for k in 0..layers {
            for flat in 0..total {
                let mut x = self.origin + self.normal * ((k as f64 + 0.5) * dx);
                let mut rest = flat;
                for (a, &(t, len)) in self.tangents.iter().enumerate() {
                    let i = rest % counts[a];
                    rest /= counts[a];
                    let step = len / counts[a] as f64;
                    x += t * ((i as f64 + 0.5) * step);
                }
                out.push(x);
            }
        }
        out
    }

    /// The ghost node of a buffer position: its mirror image across the plane, inside the fluid
    /// (Tafuni et al. 2018, §3.1, Fig. 2).
    #[inline]
    pub fn ghost(&self, x: D::Vector) -> D::Vector {
        x - self.normal * (2.0 * self.s(x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::D2;
    use glam::DVec2;

    #[test]
    fn classifies_and_mirrors() {
        let z = Zone::<D2> {
            name: "outlet[0]".into(),
            kind: ZoneKind::Outlet { pressure: Some(0.0), level: None, velocity: None },
            origin: DVec2::new(1.0, 0.0),
            normal: DVec2::new(1.0, 0.0),
            tangents: vec![(DVec2::new(0.0, 1.0), 0.5)],
            depth: 0.3,
            margin: 0.01,
            inflow: Vec::new(),
            law: None,
            tracers: Vec::new(),
        };
        assert_eq!(z.place(DVec2::new(0.9, 0.2)), Place::Fluid);
        assert_eq!(z.place(DVec2::new(1.1, 0.2)), Place::Buffer);
        assert_eq!(z.place(DVec2::new(1.1, 0.6)), Place::Fluid);
        assert_eq!(z.place(DVec2::new(1.35, 0.2)), Place::Beyond);
        assert!((z.ghost(DVec2::new(1.1, 0.2)) - DVec2::new(0.9, 0.2)).length() < 1e-12);
        let l = z.lattice(0.1);
        assert_eq!(l.len(), 15);
        assert!((l[0] - DVec2::new(1.05, 0.05)).length() < 1e-12);
        assert!(l.iter().all(|&x| z.place(x) == Place::Buffer));
        let counts = z.counts(0.1);
        assert_eq!(counts, vec![5]);
        assert_eq!((0..5).map(|k| z.column(l[k + 5], &counts)).collect::<Vec<_>>(), vec![0, 1, 2, 3, 4]);
    }
}
