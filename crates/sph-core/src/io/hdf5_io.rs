//! `particles.h5`: root attributes `dimension`, `scene`; one group per frame `/frames/NNNNNN` with
//! datasets `position` (N×D), `velocity` (N×D), `density`, `pressure`, `mass`, `id`, `kind`,
//! `material` and attributes `time`, `step`; with `[[tracer]]`s one dataset per tracer, named after
//! it, and the attribute `tracers` (their names, comma-separated). The file is flushed after each frame.

use crate::error::Error;
use super::Frame;
use crate::body::BodyState;
use hdf5::types::VarLenUnicode;
use std::path::{Path, PathBuf};

/// One column of a frame, for writing without materialising the whole frame.
pub enum Column {
    /// N × D floats (`position`, `velocity`).
    Vectors(Vec<f64>, usize),
    /// N floats.
    Scalars(Vec<f64>),
    /// N ids.
    Ids(Vec<u64>),
    /// N kinds.
    Kinds(Vec<u8>),
    /// N material indices.
    Materials(Vec<u16>),
}

/// A frame written: group name, time [s], step, particles.
pub type FrameEntry = (String, f64, u64, usize);

/// Appends frames to a new `particles.h5`.
pub struct FrameWriter {
    file: hdf5::File,
    frames: hdf5::Group,
}

impl FrameWriter {
    /// Create the file with its root attributes.
    pub fn create(path: &Path, dimension: usize, scene: &str) -> Result<Self, Error> {
        let file = hdf5::File::create(path)?;
        file.new_attr::<u32>().create("dimension")?.write_scalar(&(dimension as u32))?;
        let text: VarLenUnicode = scene.parse().map_err(|e| Error::Output(format!("scene text: {e:?}")))?;
        file.new_attr::<VarLenUnicode>().create("scene")?.write_scalar(&text)?;
        let frames = file.create_group("frames")?;
        file.flush()?;
        Ok(Self { file, frames })
    }

    /// Open an existing file to append to it, keeping its first `keep` frames (later ones are
    /// removed). Returns the writer and the kept frames.
    pub fn reopen(path: &Path, keep: usize) -> Result<(Self, Vec<FrameEntry>), Error> {
        let file = hdf5::File::open_rw(path)?;
        let frames = file.group("frames")?;
        let mut names = frames.member_names()?;
        names.sort();
        if names.len() < keep {
            return Err(Error::Output(format!("{} holds {} frames, the checkpoint expects {keep}", path.display(), names.len())));
        }
        let mut kept = Vec::new();
        for (i, name) in names.iter().enumerate() {
            if i >= keep {
                frames.unlink(name)?;
                continue;
            }
            let g = frames.group(name)?;
            let n = g.dataset("id")?.shape().first().copied().unwrap_or(0);
            kept.push((name.clone(), g.attr("time")?.read_scalar()?, g.attr("step")?.read_scalar()?, n));
        }
        file.flush()?;
        Ok((Self { file, frames }, kept))
    }

    /// Write one frame as group `name` column by column (`columns` is called once per dataset
    /// name and returns it), then the attributes, and flush. Only one column is in memory at a time.
    pub fn write_columns(&mut self, name: &str, time: f64, step: u64, mut columns: impl FnMut(&str) -> Column) -> Result<(), Error> {
        let g = self.frames.create_group(name)?;
        for field in ["position", "velocity", "density", "pressure", "mass", "id", "kind", "material"] {
            match columns(field) {
                Column::Vectors(v, d) => g.new_dataset::<f64>().shape((v.len() / d, d)).create(field)?.write_raw(v.as_slice())?,
                Column::Scalars(v) => g.new_dataset::<f64>().shape(v.len()).create(field)?.write_raw(v.as_slice())?,
                Column::Ids(v) => g.new_dataset::<u64>().shape(v.len()).create(field)?.write_raw(v.as_slice())?,
                Column::Kinds(v) => g.new_dataset::<u8>().shape(v.len()).create(field)?.write_raw(v.as_slice())?,
                Column::Materials(v) => g.new_dataset::<u16>().shape(v.len()).create(field)?.write_raw(v.as_slice())?,
            }
        }
        g.new_attr::<f64>().create("time")?.write_scalar(&time)?;
        g.new_attr::<u64>().create("step")?.write_scalar(&step)?;
        self.file.flush()?;
        Ok(())
    }
}

impl FrameWriter {
    /// Add the tracers to frame `name`: one dataset of N floats per tracer, named after it, and
    /// the attribute `tracers` listing their names (comma-separated).
    pub fn write_tracers(&mut self, name: &str, tracers: &[(String, Vec<f64>)]) -> Result<(), Error> {
        let g = self.frames.group(name)?;
        for (field, v) in tracers {
            g.new_dataset::<f64>().shape(v.len()).create(field.as_str())?.write_raw(v.as_slice())?;
        }
        let names: VarLenUnicode = tracers.iter().map(|t| t.0.as_str()).collect::<Vec<_>>().join(",").parse().map_err(|e| Error::Output(format!("tracer names: {e:?}")))?;
        g.new_attr::<VarLenUnicode>().create("tracers")?.write_scalar(&names)?;
        self.file.flush()?;
        Ok(())
    }

    /// Add the bodies' state to frame `name`: datasets `body_position`, `body_velocity`,
    /// `body_orientation` (w, x, y, z), `body_angular_velocity`, `body_force`, `body_torque`
    /// (one row of 3 or 4 per body) and the attribute `body_names` (comma-separated).
    pub fn write_bodies(&mut self, name: &str, bodies: &[BodyState]) -> Result<(), Error> {
        let g = self.frames.group(name)?;
        let n = bodies.len();
        let rows3 = |f: &dyn Fn(&BodyState) -> [f64; 3]| -> Vec<f64> { bodies.iter().flat_map(f).collect() };
        for (field, data) in [
            ("body_position", rows3(&|b| b.position)),
            ("body_velocity", rows3(&|b| b.velocity)),
            ("body_angular_velocity", rows3(&|b| b.angular_velocity)),
            ("body_force", rows3(&|b| b.force)),
            ("body_torque", rows3(&|b| b.torque)),
        ] {
            g.new_dataset::<f64>().shape((n, 3)).create(field)?.write_raw(data.as_slice())?;
        }
        let q: Vec<f64> = bodies.iter().flat_map(|b| b.orientation).collect();
        g.new_dataset::<f64>().shape((n, 4)).create("body_orientation")?.write_raw(q.as_slice())?;
        let names: VarLenUnicode = bodies.iter().map(|b| b.name.as_str()).collect::<Vec<_>>().join(",").parse().map_err(|e| Error::Output(format!("body names: {e:?}")))?;
        g.new_attr::<VarLenUnicode>().create("body_names")?.write_scalar(&names)?;
        self.file.flush()?;
        Ok(())
    }
}

/// Reads frames back from a run's output directory (written by the CLI or by Python).
pub struct OutputReader {
    file: hdf5::File,
    /// Spatial dimension.
    pub dimension: usize,
    /// The scene TOML as run.
    pub scene: String,
    /// Frame group names in order.
    pub names: Vec<String>,
    /// Directory.
    pub dir: PathBuf,
}

/// Open the `particles.h5` of an output directory.
pub fn read_output(dir: &Path) -> Result<OutputReader, Error> {
    let path = dir.join("particles.h5");
    if !path.exists() {
        return Err(Error::Output(format!("{} does not exist", path.display())));
    }
    let file = hdf5::File::open(&path)?;
    let dimension = file.attr("dimension")?.read_scalar::<u32>()? as usize;
    let scene = file.attr("scene")?.read_scalar::<VarLenUnicode>()?.as_str().to_string();
    let mut names = file.group("frames")?.member_names()?;
    names.sort();
    Ok(OutputReader { file, dimension, scene, names, dir: dir.to_path_buf() })
}

impl OutputReader {
    /// Number of frames.
    pub fn len(&self) -> usize {
        self.names.len()
    }
    /// True when no frame was written.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }
    /// Read frame `i`.
    pub fn frame(&self, i: usize) -> Result<Frame, Error> {
        let name = self.names.get(i).ok_or_else(|| Error::Output(format!("no frame {i} (there are {})", self.len())))?;
        let g = self.file.group(&format!("frames/{name}"))?;
        let mut tracers = Vec::new();
        if g.attr_names()?.iter().any(|a| a == "tracers") {
            let names = g.attr("tracers")?.read_scalar::<VarLenUnicode>()?.as_str().to_string();
            for t in names.split(',').filter(|t| !t.is_empty()) {
                tracers.push((t.to_string(), g.dataset(t)?.read_raw()?));
            }
        }
        Ok(Frame {
            tracers,
            dimension: self.dimension,
            time: g.attr("time")?.read_scalar()?,
            step: g.attr("step")?.read_scalar()?,
            position: g.dataset("position")?.read_raw()?,
            velocity: g.dataset("velocity")?.read_raw()?,
            density: g.dataset("density")?.read_raw()?,
            pressure: g.dataset("pressure")?.read_raw()?,
            mass: g.dataset("mass")?.read_raw()?,
            id: g.dataset("id")?.read_raw()?,
            kind: g.dataset("kind")?.read_raw()?,
            material: g.dataset("material")?.read_raw()?,
        })
    }
}
