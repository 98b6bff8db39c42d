//! Output of a run: `particles.h5` (+ `particles.xdmf` for ParaView), `diagnostics.csv`,
//! `probes.csv`, `bodies.csv`, `joints.csv`, `springs.csv`, `run.json`. Layout in `docs/output.md`.

pub mod checkpoint;
pub mod export;
mod frame;
pub mod hdf5_io;
pub mod mesh;
mod resume;
mod summary;
mod xdmf;

pub use frame::Frame;
pub use hdf5_io::{read_output, Column, OutputReader};
pub use summary::RunSummary;

use crate::body::joints::{JointReport, SpringReport};
use crate::body::BodyState;
use crate::diagnostics::Diagnostics;
use crate::error::Error;
use crate::probe::Sample;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Columns of `bodies.csv`: one row per body per frame.
pub const BODY_HEADER: &str = "time,body,x,y,z,vx,vy,vz,angle,omega_x,omega_y,omega_z,fx,fy,fz,torque_x,torque_y,torque_z";

/// Columns of `joints.csv`: one row per `[[joint]]` per frame.
pub const JOINT_HEADER: &str = "time,joint,angle,angular_velocity,fx,fy,torque,power,residual,damper_torque,damper_power";

/// Columns of `joints.csv` in 3D: the force's z, and the torque about the axis (`torque`) then
/// its world components (the moment that holds the axis as well).
pub const JOINT_HEADER_3D: &str = "time,joint,angle,angular_velocity,fx,fy,fz,torque,torque_x,torque_y,torque_z,power,residual,damper_torque,damper_power";

/// Columns of `springs.csv`: one row per `[[spring]]` per frame.
pub const SPRING_HEADER: &str = "time,spring,length,extension,rate,tension,dissipated_power";

/// What the writers read from a running simulation (implemented by
/// [`crate::simulation::Simulation`]; the run loop sits above the writers, which know nothing of it).
pub trait FrameSource {
    /// 2 or 3.
    fn dimension(&self) -> usize;
    /// Simulated time [s].
    fn time(&self) -> f64;
    /// Steps taken.
    fn steps(&self) -> u64;
    /// Number of particles.
    fn n_particles(&self) -> usize;
    /// One column of the current state in id order.
    fn column(&self, field: &str) -> Column;
    /// The bodies' state.
    fn bodies(&self) -> Vec<BodyState>;
    /// The diagnostics row of the current state.
    fn diagnostics(&self) -> Diagnostics;
    /// The joints' reports now and the springs' at the last kick (both empty without them).
    fn joints(&self) -> (Vec<JointReport>, Vec<SpringReport>);
    /// Probe names, in order.
    fn probe_names(&self) -> Vec<String>;
    /// Samples at the probes.
    fn sample_probes(&self) -> Vec<Sample>;
    /// The scene TOML as run.
    fn scene_text(&self) -> &str;
    /// Names of the tracers (`[[tracer]]`), each also a [`FrameSource::column`] (default none).
    fn tracer_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// Columns of `gauges.csv` after `time` (empty: no gauge file).
    fn gauge_columns(&self) -> Vec<String>;
    /// Gauge values, one per column.
    fn sample_gauges(&self) -> Vec<f64>;
}

/// An output directory being written.
pub struct Output {
    dir: PathBuf,
    h5: hdf5_io::FrameWriter,
    frames: Vec<(String, f64, u64, usize)>,
    dimension: usize,
    diagnostics: File,
    probes: Option<File>,
    gauges: Option<File>,
    bodies: Option<File>,
    joints: Option<File>,
    springs: Option<File>,
    xdmf: xdmf::XdmfWriter,
}

impl Output {
    /// Create (or overwrite) the output files in `dir` for `sim`.
    pub fn create(dir: &Path, sim: &dyn FrameSource) -> Result<Self, Error> {
        std::fs::create_dir_all(dir)?;
        let h5 = hdf5_io::FrameWriter::create(&dir.join("particles.h5"), sim.dimension(), sim.scene_text())?;
        let mut diagnostics = File::create(dir.join("diagnostics.csv"))?;
        writeln!(diagnostics, "{}", sim.diagnostics().csv_header())?;
        let probe_names = sim.probe_names();
        let probes = if probe_names.is_empty() {
            None
        } else {
            let mut f = File::create(dir.join("probes.csv"))?;
            let mut cols = vec!["time".to_string()];
            for name in &probe_names {
                cols.push(format!("{name}_pressure"));
                cols.push(format!("{name}_density"));
                for axis in ["x", "y", "z"].iter().take(sim.dimension()) {
                    cols.push(format!("{name}_velocity_{axis}"));
                }
            }
            writeln!(f, "{}", cols.join(","))?;
            Some(f)
        };
        let gauge_columns = sim.gauge_columns();
        let gauges = if gauge_columns.is_empty() {
            None
        } else {
            let mut f = File::create(dir.join("gauges.csv"))?;
            writeln!(f, "time,{}", gauge_columns.join(","))?;
            Some(f)
        };
        let bodies = if sim.bodies().is_empty() {
            None
        } else {
            let mut f = File::create(dir.join("bodies.csv"))?;
            writeln!(f, "{}", BODY_HEADER)?;
            Some(f)
        };
        let (jr, sr) = sim.joints();
        let csv = |name: &str, header: &str, any: bool| -> Result<Option<File>, Error> {
            if !any {
                return Ok(None);
            }
            let mut f = File::create(dir.join(name))?;
            writeln!(f, "{header}")?;
            Ok(Some(f))
        };
        let joints = csv("joints.csv", if sim.dimension() == 3 { JOINT_HEADER_3D } else { JOINT_HEADER }, !jr.is_empty())?;
        let springs = csv("springs.csv", SPRING_HEADER, !sr.is_empty())?;
        let mut xdmf = xdmf::XdmfWriter::create(&dir.join("particles.xdmf"), "particles.h5", sim.dimension())?;
        xdmf.scalars = sim.tracer_names();
        Ok(Self { dir: dir.to_path_buf(), h5, frames: Vec::new(), dimension: sim.dimension(), diagnostics, probes, gauges, bodies, joints, springs, xdmf })
    }

    /// Frames written so far.
    pub fn frames(&self) -> usize {
        self.frames.len()
    }

    /// Simulated time [s] of the last frame written, if any.
    pub fn last_time(&self) -> Option<f64> {
        self.frames.last().map(|f| f.1)
    }

    /// The output directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Append the current state as a frame ([`Output::write_fields`]) and a row of every time
    /// series ([`Output::write_sample`]); flush all.
    pub fn write_frame(&mut self, sim: &dyn FrameSource) -> Result<(), Error> {
        self.write_fields(sim)?;
        self.write_sample(sim)
    }

    /// Append the current state as a frame of `particles.h5` (fields, bodies, tracers) and
    /// `particles.xdmf`.
    pub fn write_fields(&mut self, sim: &dyn FrameSource) -> Result<(), Error> {
        let name = format!("{:06}", self.frames.len());
        let bodies = sim.bodies();
        self.h5.write_columns(&name, sim.time(), sim.steps(), |field| sim.column(field))?;
        if !bodies.is_empty() {
            self.h5.write_bodies(&name, &bodies)?;
        }
        let tracers: Vec<(String, Vec<f64>)> = sim
            .tracer_names()
            .into_iter()
            .filter_map(|t| match sim.column(&t) {
                Column::Scalars(v) => Some((t, v)),
                _ => None,
            })
            .collect();
        if !tracers.is_empty() {
            self.h5.write_tracers(&name, &tracers)?;
        }
        self.xdmf.append(&name, sim.time(), sim.n_particles())?;
        self.frames.push((name, sim.time(), sim.steps(), sim.n_particles()));
        Ok(())
    }

    /// Append a row of the current state to every time series: `diagnostics.csv`, and
    /// `bodies.csv`, `joints.csv`, `springs.csv`, `gauges.csv`, `probes.csv` where the scene has
    /// them (at every `simulation.sample_interval`, by default with each frame); flush all.
    pub fn write_sample(&mut self, sim: &dyn FrameSource) -> Result<(), Error> {
        if let Some(f) = &mut self.bodies {
            let bodies = sim.bodies();
            for b in &bodies {
                let v = |a: &[f64]| a.iter().map(|x| format!("{x:.9e}")).collect::<Vec<_>>().join(",");
                writeln!(
                    f,
                    "{:.9e},{},{},{},{:.9e},{},{},{}",
                    sim.time(),
                    b.name,
                    v(&b.position),
                    v(&b.velocity),
                    b.angle,
                    v(&b.angular_velocity),
                    v(&b.force),
                    v(&b.torque)
                )?;
            }
            f.flush()?;
        }
        if self.joints.is_some() || self.springs.is_some() {
            let (jr, sr) = sim.joints();
            let t = sim.time();
            if let Some(f) = &mut self.joints {
                for j in &jr {
                    let res = j.residual_length.max(j.residual_angle);
                    let (fo, tq) = (j.force, j.torque);
                    let forces = if sim.dimension() == 3 {
                        format!("{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}", fo.x, fo.y, fo.z, tq.dot(j.axis), tq.x, tq.y, tq.z)
                    } else {
                        format!("{:.9e},{:.9e},{:.9e}", fo.x, fo.y, tq.z)
                    };
                    writeln!(f, "{t:.9e},{},{:.9e},{:.9e},{forces},{:.9e},{res:.3e},{:.9e},{:.9e}", j.name, j.angle, j.angular_velocity, j.power, j.damper_torque, j.damper_power)?;
                }
                f.flush()?;
            }
            if let Some(f) = &mut self.springs {
                for s in &sr {
                    writeln!(f, "{t:.9e},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}", s.name, s.length, s.extension, s.rate, s.tension, s.dissipated)?;
                }
                f.flush()?;
            }
        }
        writeln!(self.diagnostics, "{}", sim.diagnostics().csv_row())?;
        self.diagnostics.flush()?;
        if let Some(f) = &mut self.gauges {
            let row: Vec<String> = std::iter::once(sim.time()).chain(sim.sample_gauges()).map(|x| format!("{x:.9e}")).collect();
            writeln!(f, "{}", row.join(","))?;
            f.flush()?;
        }
        if let Some(f) = &mut self.probes {
            let mut row = vec![format!("{:.9e}", sim.time())];
            for s in sim.sample_probes() {
                let num = |v: Option<f64>| v.map(|x| format!("{x:.9e}")).unwrap_or_else(|| "nan".into());
                row.push(num(s.pressure));
                row.push(num(s.density));
                match s.velocity {
                    Some(v) => row.extend(v.iter().map(|x| format!("{x:.9e}"))),
                    None => row.extend((0..self.dimension).map(|_| "nan".to_string())),
                }
            }
            writeln!(f, "{}", row.join(","))?;
            f.flush()?;
        }
        Ok(())
    }

    /// Write `run.json`.
    pub fn finish(&mut self, summary: &RunSummary) -> Result<(), Error> {
        let text = serde_json::to_string_pretty(summary).map_err(|e| Error::Output(e.to_string()))?;
        std::fs::write(self.dir.join("run.json"), text + "\n")?;
        Ok(())
    }
}
