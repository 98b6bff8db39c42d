//! What a reader of a simulation sees of its current state: columns and frames in stable id
//! order, the tracers, and the [`FrameSource`] the writers read.

use super::{BodyState, Frame, Simulation};
use crate::diagnostics::Diagnostics;
use crate::dim::Dim;
use crate::io::{Column, FrameSource};
use crate::model::Model;
use crate::probe::Sample;
use crate::with_world;

impl Simulation {
    /// One column of the current state in id order (`position`, `velocity`, `density`,
    /// `pressure`, `mass`, `id`, `kind`, `material`).
    pub fn column(&self, field: &str) -> Column {
        fn get<D: Dim>(w: &Model<D>, field: &str) -> Column {
            let ps = &w.particles;
            let order = ps.id_order();
            let vectors = |a: &[D::Vector]| Column::Vectors(order.iter().flat_map(|&i| D::to_vec(a[i])).collect(), D::N);
            let scalars = |a: &[f64]| Column::Scalars(order.iter().map(|&i| a[i]).collect());
            if let Some(k) = w.physics.tracers.iter().position(|t| t.name == field) {
                return scalars(&ps.tracers[k]);
            }
            match field {
                "position" => vectors(&ps.x),
                "velocity" => vectors(&ps.v),
                "density" => scalars(&ps.rho),
                "pressure" => scalars(&ps.p),
                "mass" => scalars(&ps.m),
                "id" => Column::Ids(order.iter().map(|&i| ps.id[i]).collect()),
                "kind" => {
                    let set = w.set_of_each();
                    Column::Kinds(order.iter().map(|&i| w.sets[set[i]].output_kind() as u8).collect())
                }
                _ => {
                    let set = w.set_of_each();
                    Column::Materials(order.iter().map(|&i| w.sets[set[i]].material()).collect())
                }
            }
        }
        with_world!(&self.world, |w| get(w, field))
    }

    /// The current state in id order.
    pub fn frame(&self) -> Frame {
        let mut f = Frame { dimension: self.dimension(), time: self.time(), step: self.steps(), ..Default::default() };
        for field in ["position", "velocity", "density", "pressure", "mass", "id", "kind", "material"] {
            match (field, self.column(field)) {
                ("position", Column::Vectors(v, _)) => f.position = v,
                ("velocity", Column::Vectors(v, _)) => f.velocity = v,
                ("density", Column::Scalars(v)) => f.density = v,
                ("pressure", Column::Scalars(v)) => f.pressure = v,
                ("mass", Column::Scalars(v)) => f.mass = v,
                (_, Column::Ids(v)) => f.id = v,
                (_, Column::Kinds(v)) => f.kind = v,
                (_, Column::Materials(v)) => f.material = v,
                _ => unreachable!("column() returns the type of each field"),
            }
        }
        for name in self.tracer_names() {
            if let Column::Scalars(v) = self.column(&name) {
                f.tracers.push((name, v));
            }
        }
        f
    }

    /// Names of the scene's tracers (`[[tracer]]`), in order.
    pub fn tracer_names(&self) -> Vec<String> {
        with_world!(&self.world, |w| w.physics.tracers.iter().map(|t| t.name.clone()).collect())
    }

    /// The values of tracer `name` in id order (every particle; only fluid particles carry one),
    /// or `None` when the scene has no such tracer.
    pub fn tracer(&self, name: &str) -> Option<Vec<f64>> {
        match self.tracer_names().iter().any(|t| t == name) {
            true => match self.column(name) {
                Column::Scalars(v) => Some(v),
                _ => None,
            },
            false => None,
        }
    }
}

impl FrameSource for Simulation {
    fn dimension(&self) -> usize {
        Simulation::dimension(self)
    }
    fn time(&self) -> f64 {
        Simulation::time(self)
    }
    fn steps(&self) -> u64 {
        Simulation::steps(self)
    }
    fn n_particles(&self) -> usize {
        Simulation::n_particles(self)
    }
    fn column(&self, field: &str) -> Column {
        Simulation::column(self, field)
    }
    fn bodies(&self) -> Vec<BodyState> {
        Simulation::bodies(self)
    }
    fn diagnostics(&self) -> Diagnostics {
        Simulation::diagnostics(self)
    }
    fn joints(&self) -> (Vec<crate::body::joints::JointReport>, Vec<crate::body::joints::SpringReport>) {
        Simulation::joints(self)
    }
    fn probe_names(&self) -> Vec<String> {
        self.probes.iter().map(|p| p.name.clone()).collect()
    }
    fn sample_probes(&self) -> Vec<Sample> {
        Simulation::sample_probes(self)
    }
    fn tracer_names(&self) -> Vec<String> {
        Simulation::tracer_names(self)
    }
    fn scene_text(&self) -> &str {
        &self.scene_text
    }
    fn gauge_columns(&self) -> Vec<String> {
        self.gauges.iter().flat_map(|g| g.columns(self.dimension())).collect()
    }
    fn sample_gauges(&self) -> Vec<f64> {
        Simulation::sample_gauges(self).concat()
    }
}
