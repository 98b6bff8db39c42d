//! Re-opening a run's output directory where a checkpoint left it: `particles.h5` keeps the
//! frames written before the checkpoint (later ones, e.g. the extra frame of an interrupt, are
//! removed), and every CSV file and `particles.xdmf` is cut back to its length at the checkpoint
//! and appended to, so a resumed run's files equal those of a run that never stopped (no row
//! twice, none missing).

use super::{hdf5_io, xdmf, FrameSource, Output};
use crate::error::Error;
use std::fs::{File, OpenOptions};
use std::path::Path;

/// The text files of an output directory whose lengths a checkpoint records.
const FILES: [&str; 7] = ["particles.xdmf", "diagnostics.csv", "probes.csv", "gauges.csv", "bodies.csv", "joints.csv", "springs.csv"];

impl Output {
    /// The length [bytes] of each text file written so far (`particles.xdmf` and the CSV files
    /// this run has), for a checkpoint.
    pub fn marks(&self) -> Result<Vec<(String, u64)>, Error> {
        let mut out = Vec::new();
        for name in FILES {
            let open = match name {
                "probes.csv" => self.probes.is_some(),
                "gauges.csv" => self.gauges.is_some(),
                "bodies.csv" => self.bodies.is_some(),
                "joints.csv" => self.joints.is_some(),
                "springs.csv" => self.springs.is_some(),
                _ => true,
            };
            if open {
                out.push((name.to_string(), std::fs::metadata(self.dir.join(name))?.len()));
            }
        }
        Ok(out)
    }

    /// Re-open `dir` for `sim` as a checkpoint left it: `frames` frames in `particles.h5`, and
    /// each file of `marks` cut back to its recorded length.
    /// Nothing is changed unless every file is there and at least as long as at the checkpoint.
    pub fn resume(dir: &Path, sim: &dyn FrameSource, frames: usize, marks: &[(String, u64)]) -> Result<Self, Error> {
        for (name, len) in marks {
            let path = dir.join(name);
            let have = std::fs::metadata(&path).map_err(|e| Error::Output(format!("{}: {e}", path.display())))?.len();
            if have < *len {
                return Err(Error::Output(format!("{} is shorter ({have} bytes) than at the checkpoint ({len} bytes)", path.display())));
            }
        }
        let (h5, kept) = hdf5_io::FrameWriter::reopen(&dir.join("particles.h5"), frames)?;
        let open = |name: &str| -> Result<Option<File>, Error> {
            let Some((_, len)) = marks.iter().find(|(n, _)| n == name) else { return Ok(None) };
            let path = dir.join(name);
            let f = OpenOptions::new().write(true).open(&path)?;
            f.set_len(*len)?;
            drop(f);
            Ok(Some(OpenOptions::new().append(true).open(&path)?))
        };
        let diagnostics = open("diagnostics.csv")?.ok_or_else(|| Error::Output("the checkpoint records no diagnostics.csv".into()))?;
        if open("particles.xdmf")?.is_none() {
            return Err(Error::Output("the checkpoint records no particles.xdmf".into()));
        }
        let mut xdmf = xdmf::XdmfWriter::reopen(&dir.join("particles.xdmf"), "particles.h5", sim.dimension())?;
        xdmf.scalars = sim.tracer_names();
        Ok(Self {
            dir: dir.to_path_buf(),
            h5,
            frames: kept,
            dimension: sim.dimension(),
            diagnostics,
            probes: open("probes.csv")?,
            gauges: open("gauges.csv")?,
            bodies: open("bodies.csv")?,
            joints: open("joints.csv")?,
            springs: open("springs.csv")?,
            xdmf,
        })
    }
}
