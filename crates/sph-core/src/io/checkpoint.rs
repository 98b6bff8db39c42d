//! `checkpoint.h5`: the state a run resumes from (`sph run SCENE --resume DIR`).
//!
//! Root attributes: `format_version` (u32, [`FORMAT_VERSION`]), `version` (the engine's),
//! `scene_hash` (of the resolved scene without its stop keys: a checkpoint from another scene is
//! refused), `scene` (the scene TOML as run), `dimension`, `time`, `step`, `status` (`periodic`,
//! `completed`, `interrupted`, `unstable`). Then one group per [`Snapshot`] group and one dataset
//! per entry: f64 arrays (`rows × cols`, or `rows` when `cols` is 1), u64 arrays, and
//! variable-length UTF-8 string arrays. Layout in docs/output.md.
//!
//! Written atomically: the file is built as `.checkpoint.h5.tmp` in the same directory, synced to
//! disk, then renamed over `checkpoint.h5` (and the directory synced), so a crash while writing
//! leaves the previous checkpoint whole.

use crate::error::{Error, SceneError};
use crate::snapshot::{Snapshot, Values};
use hdf5::types::{TypeDescriptor, VarLenUnicode};
use std::path::{Path, PathBuf};

/// Version of the layout; a checkpoint of another version is refused.
pub const FORMAT_VERSION: u32 = 1;

/// File name of the checkpoint in a run's output directory.
pub const FILE: &str = "checkpoint.h5";

/// The root attributes of a checkpoint.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    /// [`FORMAT_VERSION`] of the writer.
    pub format_version: u32,
    /// Engine version of the writer.
    pub version: String,
    /// Hash of the resolved scene (see `Simulation::scene_hash`).
    pub scene_hash: String,
    /// The scene TOML as run.
    pub scene: String,
    /// 2 or 3.
    pub dimension: u32,
    /// Simulated time [s].
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// Why it was written: `periodic`, `completed`, `interrupted` or `unstable`.
    pub status: String,
}

fn text(s: &str) -> Result<VarLenUnicode, Error> {
    s.parse().map_err(|e| Error::Output(format!("checkpoint text: {e:?}")))
}

/// A refusal of checkpoint `path` (exit code 2 in the CLI).
pub fn refuse(path: &Path, key: &str, message: impl Into<String>) -> Error {
    Error::Scene(SceneError { file: path.display().to_string(), line: None, key: key.to_string(), message: message.into() })
}

/// Write `snapshot` with `header` as `dir/checkpoint.h5`, atomically. Returns the path.
pub fn write(dir: &Path, header: &Header, snapshot: &Snapshot) -> Result<PathBuf, Error> {
    let path = dir.join(FILE);
    let tmp = dir.join(format!(".{FILE}.tmp"));
    {
        let file = hdf5::File::create(&tmp)?;
        file.new_attr::<u32>().create("format_version")?.write_scalar(&header.format_version)?;
        file.new_attr::<VarLenUnicode>().create("version")?.write_scalar(&text(&header.version)?)?;
        file.new_attr::<VarLenUnicode>().create("scene_hash")?.write_scalar(&text(&header.scene_hash)?)?;
        file.new_attr::<VarLenUnicode>().create("scene")?.write_scalar(&text(&header.scene)?)?;
        file.new_attr::<u32>().create("dimension")?.write_scalar(&header.dimension)?;
        file.new_attr::<f64>().create("time")?.write_scalar(&header.time)?;
        file.new_attr::<u64>().create("step")?.write_scalar(&header.step)?;
        file.new_attr::<VarLenUnicode>().create("status")?.write_scalar(&text(&header.status)?)?;
        for e in &snapshot.entries {
            let (group, name) = e.name.split_once('/').ok_or_else(|| Error::Output(format!("checkpoint entry '{}' has no group", e.name)))?;
            let g = match file.group(group) {
                Ok(g) => g,
                Err(_) => file.create_group(group)?,
            };
            let rows = |len: usize| len / e.cols;
            match &e.values {
                Values::F64(v) if e.cols > 1 => g.new_dataset::<f64>().shape((rows(v.len()), e.cols)).create(name)?.write_raw(v)?,
                Values::F64(v) => g.new_dataset::<f64>().shape(v.len()).create(name)?.write_raw(v)?,
                Values::U64(v) => g.new_dataset::<u64>().shape(v.len()).create(name)?.write_raw(v)?,
                Values::Text(v) => {
                    let t: Vec<VarLenUnicode> = v.iter().map(|s| text(s)).collect::<Result<_, _>>()?;
                    g.new_dataset::<VarLenUnicode>().shape(t.len()).create(name)?.write_raw(&t)?
                }
            }
        }
        file.close()?;
    }
    std::fs::File::open(&tmp)?.sync_all()?;
    std::fs::rename(&tmp, &path)?;
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(path)
}

/// Read the root attributes of checkpoint `path`, refusing another [`FORMAT_VERSION`].
pub fn read_header(path: &Path) -> Result<Header, Error> {
    if !path.exists() {
        return Err(refuse(path, "checkpoint", "no checkpoint here (a run writes checkpoint.h5 into its output directory when it stops, and every simulation.checkpoint_interval)"));
    }
    let file = hdf5::File::open(path).map_err(|e| refuse(path, "checkpoint", format!("not a readable HDF5 checkpoint: {e}")))?;
    let bad = |key: &str| refuse(path, key, "missing or unreadable attribute: not a checkpoint of this program");
    let format_version = file.attr("format_version").and_then(|a| a.read_scalar::<u32>()).map_err(|_| bad("format_version"))?;
    if format_version != FORMAT_VERSION {
        return Err(refuse(path, "format_version", format!("checkpoint format version {format_version}, this build reads version {FORMAT_VERSION} only")));
    }
    let s = |key: &str| file.attr(key).and_then(|a| a.read_scalar::<VarLenUnicode>()).map(|v| v.as_str().to_string()).map_err(|_| bad(key));
    Ok(Header {
        format_version,
        version: s("version")?,
        scene_hash: s("scene_hash")?,
        scene: s("scene")?,
        dimension: file.attr("dimension").and_then(|a| a.read_scalar::<u32>()).map_err(|_| bad("dimension"))?,
        time: file.attr("time").and_then(|a| a.read_scalar::<f64>()).map_err(|_| bad("time"))?,
        step: file.attr("step").and_then(|a| a.read_scalar::<u64>()).map_err(|_| bad("step"))?,
        status: s("status")?,
    })
}

/// Read checkpoint `path`: its header (see [`read_header`]) and every array.
pub fn read(path: &Path) -> Result<(Header, Snapshot), Error> {
    let header = read_header(path)?;
    let file = hdf5::File::open(path)?;
    let mut snap = Snapshot::default();
    for group in file.member_names()? {
        let g = file.group(&group)?;
        for name in g.member_names()? {
            let ds = g.dataset(&name)?;
            let shape = ds.shape();
            let cols = if shape.len() == 2 { shape[1] } else { 1 };
            let full = format!("{group}/{name}");
            let values = match ds.dtype()?.to_descriptor()? {
                TypeDescriptor::Float(_) => Values::F64(ds.read_raw::<f64>()?),
                TypeDescriptor::Unsigned(_) => Values::U64(ds.read_raw::<u64>()?),
                TypeDescriptor::VarLenUnicode => Values::Text(ds.read_raw::<VarLenUnicode>()?.iter().map(|s| s.as_str().to_string()).collect()),
                other => return Err(refuse(path, &full, format!("unexpected type {other}"))),
            };
            snap.put(&full, cols, values);
        }
    }
    Ok((header, snap))
}
