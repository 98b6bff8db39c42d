//! `[[boundary]]` entries → their particle sets: force particles (with their boundary group) or
//! wall-particle layers, by each wall's model, and the bounds of all wall particles.

use super::assemble::{force_setup, ForceEnv};
use super::geometry::boundary_points;
use super::validate::Ctx;
use super::{BoundaryModel, Scene};
use crate::dim::Dim;
use crate::error::SceneError;
use crate::particles::SetKind;
use crate::physics::BoundaryGroup;

/// The walls of a scene.
pub(super) struct Walls {
    /// Per boundary: its key, its particles' positions and its set kind.
    pub(super) sets: Vec<(String, Vec<Vec<f64>>, SetKind)>,
    /// Boundary groups of the force-particle walls.
    pub(super) groups: Vec<BoundaryGroup>,
    /// Lower corner of the wall particles' bounds (f64::MAX where there are none).
    pub(super) lo: Vec<f64>,
    /// Upper corner.
    pub(super) hi: Vec<f64>,
}

/// Build every `[[boundary]]`: `fluid` are the fill particles (they decide a wall's side),
/// `origin` the first fill's lattice origin (wall layers continue it).
pub(super) fn build<D: Dim>(scene: &Scene, cx: &Ctx, env: &ForceEnv, fluid: &[[f64; 3]], origin: &[f64]) -> Result<Walls, SceneError> {
    let mut groups = Vec::new();
    let mut bounds_lo: Vec<f64> = vec![f64::MAX; D::N];
    let mut bounds_hi: Vec<f64> = vec![f64::MIN; D::N];
    let mut boundary_sets = Vec::new();
    for (i, b) in scene.boundary.iter().enumerate() {
        let key = format!("boundary[{i}]");
        let default_offset = b.model() == BoundaryModel::ForceParticles && (b.box_.is_some() || b.circle.is_some());
        let fp = force_setup::<D>(cx, &key, b.stiffness, b.beta, b.offset, default_offset.then_some(env.fluid_depth), env)?;
        let (k, strength) = (fp.k, fp.strength);
        let offset = if b.model().is_layered() { 0.0 } else { fp.offset };
        let pts = boundary_points::<D>(cx, &key, b, env.dx, env.support, offset, fluid, origin)?;
        if pts.is_empty() {
            return Err(cx.err(&key, "places no boundary particle"));
        }
        for p in &pts {
            for a in 0..D::N {
                bounds_lo[a] = bounds_lo[a].min(p[a]);
                bounds_hi[a] = bounds_hi[a].max(p[a]);
            }
        }
        if b.slip && b.model() != BoundaryModel::Adami2012 {
            return Err(cx.err(&format!("{key}.slip"), "free slip needs model = \"adami2012\" (wall particles with extrapolated pressure)"));
        }
        match b.model() {
            BoundaryModel::ForceParticles => {
                let gi = groups.len() as u16;
                groups.push(BoundaryGroup { name: key.clone(), k, beta: b.beta, strength, offset, free_body: false });
                boundary_sets.push((key.clone(), pts, SetKind::BoundaryForce { group: gi as usize }));
            }
            BoundaryModel::DynamicParticles => boundary_sets.push((key.clone(), pts, SetKind::Wall { fluid: 0 })),
            BoundaryModel::Adami2012 => boundary_sets.push((key.clone(), pts, SetKind::SolidWall { fluid: 0, slip: b.slip })),
        }
    }

    Ok(Walls { sets: boundary_sets, groups, lo: bounds_lo, hi: bounds_hi })
}
