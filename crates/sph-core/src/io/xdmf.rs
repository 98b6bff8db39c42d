//! XDMF 3 index over `particles.h5`, extended after every frame so ParaView can open a run that is
//! still going (or that stopped).
//!
//! The file is kept open: each frame seeks back over the fixed footer, writes its `<Grid>` and the
//! footer again, so writing frame n costs O(1), not O(n), and the file is valid XML after every frame.

use std::fs::File;
use std::io::{Seek, SeekFrom, Write};
use std::path::Path;

const HEADER: &str = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
const FOOTER: &str = "  </Grid>\n </Domain>\n</Xdmf>\n";

/// An XDMF temporal collection being appended to, one `<Grid>` per frame.
pub(crate) struct XdmfWriter {
    file: File,
    h5: String,
    dim: usize,
    /// Extra per-particle float fields of every frame (the tracers, by name).
    pub(crate) scalars: Vec<String>,
}

impl XdmfWriter {
    /// Create (or truncate) `path` as an empty collection over the HDF5 file `h5` (a path
    /// relative to the XDMF file).
    pub(crate) fn create(path: &Path, h5: &str, dim: usize) -> std::io::Result<Self> {
        let mut file = File::create(path)?;
        file.write_all(HEADER.as_bytes())?;
        file.write_all(FOOTER.as_bytes())?;
        file.flush()?;
        Ok(Self { file, h5: h5.to_string(), dim, scalars: Vec::new() })
    }

    /// Open an existing index `path` (ending in the footer) to append to it.
    pub(crate) fn reopen(path: &Path, h5: &str, dim: usize) -> std::io::Result<Self> {
        let file = std::fs::OpenOptions::new().read(true).write(true).open(path)?;
        Ok(Self { file, h5: h5.to_string(), dim, scalars: Vec::new() })
    }

    /// Append the grid of frame `name` (time [s], `n` particles) before the footer.
    pub(crate) fn append(&mut self, name: &str, time: f64, n: usize) -> std::io::Result<()> {
        let grid = grid(&self.h5, self.dim, name, time, n, &self.scalars);
        self.file.seek(SeekFrom::End(-(FOOTER.len() as i64)))?;
        self.file.write_all(grid.as_bytes())?;
        self.file.write_all(FOOTER.as_bytes())?;
        self.file.flush()
    }
}

/// One frame's `<Grid>`: Polyvertex topology, geometry and every per-particle field from HDF5
/// (the built-in ones, then `scalars`: the tracers).
fn grid(h5: &str, dim: usize, name: &str, time: f64, n: usize, scalars: &[String]) -> String {
    let geom = if dim == 2 { "XY" } else { "XYZ" };
    let g = format!("{h5}:/frames/{name}");
    let mut s = format!("   <Grid Name=\"frame{name}\" GridType=\"Uniform\">\n    <Time Value=\"{time:.9e}\"/>\n");
    s += &format!("    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{n}\"/>\n");
    s += &format!("    <Geometry GeometryType=\"{geom}\">\n     <DataItem Dimensions=\"{n} {dim}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{g}/position</DataItem>\n    </Geometry>\n");
    s += &format!("    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n     <DataItem Dimensions=\"{n} {dim}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{g}/velocity</DataItem>\n    </Attribute>\n");
    let builtin = [("density", "Float", 8), ("pressure", "Float", 8), ("mass", "Float", 8), ("id", "UInt", 8), ("kind", "UChar", 1), ("material", "UInt", 2)];
    for (field, ty, prec) in builtin.into_iter().chain(scalars.iter().map(|t| (t.as_str(), "Float", 8))) {
        s += &format!("    <Attribute Name=\"{field}\" AttributeType=\"Scalar\" Center=\"Node\">\n     <DataItem Dimensions=\"{n}\" NumberType=\"{ty}\" Precision=\"{prec}\" Format=\"HDF\">{g}/{field}</DataItem>\n    </Attribute>\n");
    }
    s += "   </Grid>\n";
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Checks that `text` is well-formed (every tag closed in order) and counts the `<Grid` start tags.
    fn grids_if_well_formed(text: &str) -> usize {
        let mut stack: Vec<String> = Vec::new();
        let mut grids = 0;
        let mut rest = text;
        while let Some(i) = rest.find('<') {
            let j = rest[i..].find('>').expect("unclosed tag") + i;
            let tag = &rest[i + 1..j];
            rest = &rest[j + 1..];
            if tag.starts_with('?') {
                continue;
            }
            if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(stack.pop().as_deref(), Some(name.trim()), "mismatched </{name}>");
            } else {
                let name = tag.split_whitespace().next().unwrap().trim_end_matches('/').to_string();
                if name == "Grid" {
                    grids += 1;
                }
                if !tag.ends_with('/') {
                    stack.push(name);
                }
            }
        }
        assert!(stack.is_empty(), "unclosed: {stack:?}");
        assert!(rest.trim().is_empty());
        grids
    }

    #[test]
    fn each_frame_appends_one_grid_and_the_file_stays_valid() {
        let dir = std::env::temp_dir().join(format!("sph-xdmf-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("p.xdmf");
        let mut w = XdmfWriter::create(&path, "p.h5", 2).unwrap();
        // The collection itself is one <Grid>; frames add one each.
        assert_eq!(grids_if_well_formed(&std::fs::read_to_string(&path).unwrap()), 1);
        w.append("000000", 0.0, 10).unwrap();
        let one = std::fs::read_to_string(&path).unwrap();
        assert_eq!(grids_if_well_formed(&one), 1 + 1);
        w.append("000001", 0.1, 10).unwrap();
        w.append("000002", 0.2, 10).unwrap();
        let three = std::fs::read_to_string(&path).unwrap();
        assert_eq!(grids_if_well_formed(&three), 1 + 3);
        assert_eq!(three.matches("<Time Value=").count(), 3);
        assert!(three.contains("p.h5:/frames/000002/position") && three.ends_with(FOOTER));
        assert_eq!(three.matches("</Xdmf>").count(), 1);
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// Cost of the index alone over a run of many frames, against rewriting it whole after each
    /// frame (the former writer). `cargo test --release -p sph-core xdmf_cost -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn xdmf_cost() {
        let dir = std::env::temp_dir().join(format!("sph-xdmf-bench-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for frames in [1000usize, 4000] {
            let t = std::time::Instant::now();
            let mut w = XdmfWriter::create(&dir.join("a.xdmf"), "p.h5", 3).unwrap();
            for i in 0..frames {
                w.append(&format!("{i:06}"), i as f64, 100_000).unwrap();
            }
            let append = t.elapsed().as_secs_f64();
            let t = std::time::Instant::now();
            let mut body = String::new();
            for i in 0..frames {
                body += &grid("p.h5", 3, &format!("{i:06}"), i as f64, 100_000, &[]);
                let tmp = dir.join("b.xdmf.tmp");
                std::fs::write(&tmp, format!("{HEADER}{body}{FOOTER}")).unwrap();
                std::fs::rename(&tmp, dir.join("b.xdmf")).unwrap();
            }
            let rewrite = t.elapsed().as_secs_f64();
            assert_eq!(std::fs::read(dir.join("a.xdmf")).unwrap(), std::fs::read(dir.join("b.xdmf")).unwrap());
            println!("{frames} frames: append {append:.3} s, rewrite-whole {rewrite:.3} s");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
