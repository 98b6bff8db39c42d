//! The [`Constraints`](super::Constraints) hook of a scene with `[[joint]]`s or `[[spring]]`s: it
//! wraps the Lagrange-multiplier solver of [`super::joints`] (Kajtar & Monaghan 2008,
//! J. Comput. Phys. 227) into the engine's step. Per step: drift ½dt (scheme) → gather fluid
//! forces (scheme) → [`joints::Constraints::add_spring_forces`] → [`joints::Constraints::solve_kick`]
//! (this hook's `kick`) → drift ½dt (scheme) → [`joints::Constraints::project`] (this hook's
//! `after_drift`). The assembly projects once at t = 0 ([`Linked::start`]).

use super::joints::{self, JointReport, SpringReport};
use super::{Body, Constraints};
use glam::DVec3;

/// Joints and springs of a scene, stepped with the bodies.
#[derive(Clone, Debug)]
pub struct Linked {
    /// The solver.
    pub inner: joints::Constraints,
    /// One line per joint and spring for `sph check`.
    pub lines: Vec<String>,
    /// What the springs did at the last kick.
    springs: Vec<SpringReport>,
    /// The explicit springs' step limit (SPRING_DT × 2/rate of the stiffest) and its owner.
    dt_limit: Option<(f64, String)>,
    /// Project positions and velocities onto the joints after each drift (`simulation.joint_projection`).
    pub project: bool,
}

impl Linked {
    /// Wrap `inner`, described by `lines`.
    pub fn new(inner: joints::Constraints, lines: Vec<String>) -> Self {
        Linked { inner, lines, springs: Vec::new(), dt_limit: None, project: true }
    }

    /// Project the initial state onto the constraints (t = 0) and evaluate the springs once so
    /// the first frame reports them. Returns the solver's error text.
    pub fn start(&mut self, bodies: &mut [Body], t: f64) -> Result<(), joints::JointError> {
        self.inner.project(bodies, t)?;
        self.dt_limit = self.inner.stiffest(bodies).map(|s| {
            let what = if s.hinge { format!("joint {} (rotational {})", s.name, s.key) } else { format!("spring {} ({})", s.name, s.key) };
            (joints::SPRING_DT * 2.0 / s.rate, what)
        });
        let mut scratch = bodies.to_vec();
        self.springs = self.inner.add_spring_forces(&mut scratch);
        Ok(())
    }
}

impl Constraints for Linked {
    fn describe(&self) -> String {
        let mut s = format!(
            "{} joints, {} springs (Lagrange multipliers, Kajtar & Monaghan 2008; midpoint velocity rule, {})",
            self.inner.joints.len(),
            self.inner.springs.len(),
            if self.project { "projection after the drift" } else { "no projection (simulation.joint_projection = false)" }
        );
        for l in &self.lines {
            s.push_str("\n    ");
            s.push_str(l);
        }
        s
    }

    fn kick(&mut self, bodies: &mut [Body], dt: f64, g: DVec3, damp: f64, t: f64) -> Result<(), String> {
        self.springs = self.inner.add_spring_forces(bodies);
        self.inner.solve_kick(bodies, dt, g, damp, t).map_err(|e| e.to_string())
    }

    fn after_drift(&mut self, bodies: &mut [Body], t: f64) -> Result<(), String> {
        if !self.project {
            return Ok(());
        }
        self.inner.project(bodies, t).map(|_| ()).map_err(|e| e.to_string())
    }

    fn max_dt(&self) -> Option<(f64, String)> {
        self.dt_limit.clone()
    }

    fn joint_reports(&self, bodies: &[Body], t: f64) -> Vec<JointReport> {
        self.inner.reports(bodies, t)
    }

    fn spring_reports(&self) -> Vec<SpringReport> {
        self.springs.clone()
    }

    fn save(&self, s: &mut crate::snapshot::Snapshot) {
        self.inner.save(s);
        let r = &self.springs;
        s.put_text("constraints/spring_names", r.iter().map(|x| x.name.clone()).collect());
        s.put_f64("constraints/spring_reports", 5, r.iter().flat_map(|x| [x.length, x.extension, x.rate, x.tension, x.dissipated]).collect());
    }

    fn load(&mut self, s: &crate::snapshot::Snapshot) -> Result<(), String> {
        self.inner.load(s)?;
        let names = s.text("constraints/spring_names")?;
        let v = s.f64_n("constraints/spring_reports", 5 * names.len())?;
        self.springs = names
            .iter()
            .zip(v.chunks_exact(5))
            .map(|(n, x)| SpringReport { name: n.clone(), length: x[0], extension: x[1], rate: x[2], tension: x[3], dissipated: x[4] })
            .collect();
        Ok(())
    }

    fn boxed(&self) -> Box<dyn Constraints> {
        Box::new(self.clone())
    }
}
