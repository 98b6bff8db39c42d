//! Checkpoints of a simulation and resuming from one: [`Simulation::write_checkpoint`] puts the
//! model's state ([`crate::checkpoint`]) and the run's (next output and checkpoint times, the
//! density-error peak, the output files' frame count and lengths) into `DIR/checkpoint.h5`;
//! [`Simulation::resume`] refuses a checkpoint of another scene or format, restores the state into
//! a simulation freshly built from the scene, and re-opens `DIR` to append.

use super::{PeakDensityError, Simulation};
use crate::error::Error;
use crate::io::checkpoint::{self, refuse, Header, FORMAT_VERSION};
use crate::io::Output;
use crate::snapshot::Snapshot;
use crate::with_world;
use std::path::{Path, PathBuf};

/// FNV-1a, 64 bits: a stable hash (the same in every process and build).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

impl Simulation {
    /// Hash of the resolved scene (every key, defaults filled in, the output interval as run),
    /// leaving out the keys that only say when to stop or checkpoint (`simulation.end_time`,
    /// `max_steps`, `checkpoint_interval`): a run may be resumed with a later end time.
    pub fn scene_hash(&self) -> String {
        let mut s = self.scene.clone();
        s.simulation.end_time = 0.0;
        s.simulation.max_steps = None;
        s.simulation.checkpoint_interval = None;
        s.simulation.output_interval = Some(self.output_interval);
        let text = serde_json::to_string(&s).unwrap_or_else(|_| self.scene_text.clone());
        format!("{:016x}", fnv1a(text.as_bytes()))
    }

    /// Write the current state as `checkpoint.h5` in `out`'s directory (atomically), with
    /// `status` (`periodic`, `completed`, `interrupted`, `unstable`). Returns its path.
    pub fn write_checkpoint(&self, out: &Output, status: &str) -> Result<PathBuf, Error> {
        // Every field named, no `..`: a new field does not compile until it is saved below or
        // marked as built from the scene (`_`).
        let Simulation {
            world: _,
            scene: _,
            scene_text: _,
            output_interval: _,
            probes: _,
            build_warnings: _,
            gauges: _,
            next_output: _,
            next_sample: _,
            next_checkpoint: _,
            peak_density: _,
        } = self;
        let mut s = with_world!(&self.world, |m| crate::checkpoint::capture(m));
        let p = self.peak_density;
        let (first_t, first_s) = p.first_above_warning.unwrap_or((f64::NAN, 0));
        s.put_f64("run/times", 1, vec![self.next_output, self.next_checkpoint, self.next_sample]);
        s.put_f64("run/peak_density_error", 1, vec![p.value, p.time, first_t]);
        s.put_u64("run/peak_density_step", vec![p.step, first_s, p.first_above_warning.is_some() as u64]);
        s.put_u64("run/frames", vec![out.frames() as u64]);
        let marks = out.marks()?;
        s.put_text("run/files", marks.iter().map(|m| m.0.clone()).collect());
        s.put_u64("run/file_lengths", marks.iter().map(|m| m.1).collect());
        let header = Header {
            format_version: FORMAT_VERSION,
            version: env!("CARGO_PKG_VERSION").to_string(),
            scene_hash: self.scene_hash(),
            scene: self.scene_text.clone(),
            dimension: self.dimension() as u32,
            time: self.time(),
            step: self.steps(),
            status: status.to_string(),
        };
        checkpoint::write(out.dir(), &header, &s)
    }

    /// Continue from `dir/checkpoint.h5`: this simulation must be built from the scene that
    /// wrote it (overrides of `simulation.end_time`, `max_steps` and `checkpoint_interval`
    /// aside). Restores the state and returns `dir`'s output re-opened after the checkpoint's
    /// last frame. A checkpoint of another scene, dimension or format is refused
    /// ([`Error::Scene`], naming the file) before anything is changed.
    pub fn resume(&mut self, dir: &Path) -> Result<Output, Error> {
        let path = dir.join(checkpoint::FILE);
        let (header, snap) = checkpoint::read(&path)?;
        if header.dimension as usize != self.dimension() {
            return Err(refuse(&path, "dimension", format!("the checkpoint is {}D, the scene {}D", header.dimension, self.dimension())));
        }
        let ours = self.scene_hash();
        if header.scene_hash != ours {
            return Err(refuse(
                &path,
                "scene_hash",
                format!(
                    "the checkpoint was written by another scene (hash {}, this scene {ours}): only simulation.end_time, \
                     simulation.max_steps and simulation.checkpoint_interval may differ on resume (and output_interval must \
                     then be given, not derived from end_time)",
                    header.scene_hash
                ),
            ));
        }
        let bad = |e: String| refuse(&path, "checkpoint", e);
        let mut restored = self.clone();
        with_world!(&mut restored.world, |m| crate::checkpoint::restore(m, &snap)).map_err(bad)?;
        restored.load_run_state(&snap).map_err(bad)?;
        let frames = snap.count("run/frames").map_err(bad)? as usize;
        let names = snap.text("run/files").map_err(bad)?;
        let lengths = snap.u64("run/file_lengths").map_err(bad)?;
        if names.len() != lengths.len() {
            return Err(bad("'run/files' and 'run/file_lengths' differ in length".into()));
        }
        let marks: Vec<(String, u64)> = names.iter().cloned().zip(lengths.iter().copied()).collect();
        let out = Output::resume(dir, &restored, frames, &marks)?;
        *self = restored;
        Ok(out)
    }

    /// Build the simulation stored in `dir/checkpoint.h5` (its scene text, with `overrides`, e.g.
    /// a later `simulation.end_time`) and resume it. Relative paths in the scene are read from
    /// the current directory.
    pub fn resume_dir(dir: &Path, overrides: &[String]) -> Result<(Self, Output), Error> {
        let path = dir.join(checkpoint::FILE);
        let header = checkpoint::read_header(&path)?;
        let mut sim = Self::from_toml_str(&header.scene, &path.display().to_string(), overrides)?;
        let out = sim.resume(dir)?;
        Ok((sim, out))
    }

    fn load_run_state(&mut self, s: &Snapshot) -> Result<(), String> {
        // Three values: the next frame, checkpoint and time-series row (two in checkpoints written
        // before `simulation.sample_interval`: rows came with the frames).
        let t = s.f64_n("run/times", 3).or_else(|_| s.f64_n("run/times", 2))?;
        (self.next_output, self.next_checkpoint) = (t[0], t[1]);
        self.next_sample = t.get(2).copied().unwrap_or(t[0]);
        let v = s.f64_n("run/peak_density_error", 3)?;
        let k = s.u64("run/peak_density_step")?;
        if k.len() != 3 {
            return Err("checkpoint array 'run/peak_density_step' must have 3 values".into());
        }
        self.peak_density = PeakDensityError { value: v[0], time: v[1], step: k[0], first_above_warning: (k[2] == 1).then_some((v[2], k[1])) };
        Ok(())
    }
}
