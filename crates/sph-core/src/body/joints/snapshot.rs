//! The joint solver's state in a checkpoint (`constraints/...`): per joint the last kick's
//! multipliers λ, the last projection's impulses μ, power, projection work and the unwrapped
//! relative angle, the last kick's step, and (only when a hinge has a spring–damper) each joint's
//! damper power and torque. The constraints themselves (anchors, axes, θ_ref)
//! are rebuilt from the scene; λ and μ are not warm starts (every kick solves afresh) but feed
//! `joints.csv`, and the unwrapped angle carries the turn count.

use super::Constraints;
use crate::snapshot::Snapshot;

impl Constraints {
    /// Put the state into `s` under `constraints/`.
    pub fn save(&self, s: &mut Snapshot) {
        // Every field named, no `..`: a new field does not compile until it is saved here or
        // marked as built from the scene (`_`).
        let Constraints { joints: _, springs: _, rule: _, dt: _ } = self;
        for j in &self.joints {
            let super::Joint { name: _, kind: _, a: _, b: _, gait: _, s_a: _, s_b: _, axis_a: _, planar: _, perp_a: _, frame_b: _, theta_ref: _, size: _, lambda: _, power: _, projection_work: _, impulse: _, angle: _, damper: _, damper_power: _, damper_torque: _ } = j;
        }
        let flat = |f: &dyn Fn(&super::Joint) -> &Vec<f64>| -> (Vec<u64>, Vec<f64>) {
            (self.joints.iter().map(|j| f(j).len() as u64).collect(), self.joints.iter().flat_map(|j| f(j).iter().copied()).collect())
        };
        let (ln, lv) = flat(&|j| &j.lambda);
        let (im, iv) = flat(&|j| &j.impulse);
        s.put_text("constraints/joint_names", self.joints.iter().map(|j| j.name.clone()).collect());
        s.put_u64("constraints/lambda_rows", ln);
        s.put_f64("constraints/lambda", 1, lv);
        s.put_u64("constraints/impulse_rows", im);
        s.put_f64("constraints/impulse", 1, iv);
        s.put_f64("constraints/power", 1, self.joints.iter().map(|j| j.power).collect());
        s.put_f64("constraints/projection_work", 1, self.joints.iter().map(|j| j.projection_work).collect());
        s.put_f64("constraints/angle", 1, self.joints.iter().map(|j| j.angle).collect());
        s.put_f64("constraints/dt", 1, vec![self.dt]);
        if self.joints.iter().any(|j| j.damper.is_some()) {
            s.put_f64("constraints/damper", 2, self.joints.iter().flat_map(|j| [j.damper_power, j.damper_torque]).collect());
        }
    }

    /// Restore what [`Constraints::save`] wrote (the joints must be the scene's, by name).
    pub fn load(&mut self, s: &Snapshot) -> Result<(), String> {
        let names = s.text("constraints/joint_names")?;
        let ours: Vec<&str> = self.joints.iter().map(|j| j.name.as_str()).collect();
        if names.iter().map(String::as_str).ne(ours.iter().copied()) {
            return Err(format!("the checkpoint's joints {names:?} are not the scene's {ours:?}"));
        }
        let n = self.joints.len();
        let split = |rows: &str, vals: &str| -> Result<Vec<Vec<f64>>, String> {
            let (r, v) = (s.u64(rows)?, s.f64(vals)?);
            if r.len() != n || r.iter().sum::<u64>() as usize != v.len() {
                return Err(format!("checkpoint arrays '{rows}' and '{vals}' do not match {n} joints"));
            }
            let mut at = 0;
            Ok(r.iter().map(|&k| {
                let out = v[at..at + k as usize].to_vec();
                at += k as usize;
                out
            }).collect())
        };
        let lambda = split("constraints/lambda_rows", "constraints/lambda")?;
        let impulse = split("constraints/impulse_rows", "constraints/impulse")?;
        let (power, work, angle) = (s.f64_n("constraints/power", n)?, s.f64_n("constraints/projection_work", n)?, s.f64_n("constraints/angle", n)?);
        for (k, j) in self.joints.iter_mut().enumerate() {
            j.lambda = lambda[k].clone();
            j.impulse = impulse[k].clone();
            j.power = power[k];
            j.projection_work = work[k];
            j.angle = angle[k];
        }
        self.dt = s.scalar("constraints/dt")?;
        if self.joints.iter().any(|j| j.damper.is_some()) {
            let d = s.f64_n("constraints/damper", 2 * n)?;
            for (j, x) in self.joints.iter_mut().zip(d.chunks_exact(2)) {
                (j.damper_power, j.damper_torque) = (x[0], x[1]);
            }
        }
        Ok(())
    }
}
