//! `sph export`: a run's frames (read back from `particles.h5`) as files other tools read —
//! VTU (VTK XML UnstructuredGrid, + a `.pvd` time series), VTKHDF (VTK's HDF5 UnstructuredGrid,
//! version 2.0), PLY (binary little endian) and CSV. One file per frame, named
//! `frame_NNNNNN.<ext>` after the frame's index in `particles.h5`, each with every per-particle
//! field: position, velocity, density, pressure, mass, id, kind, material, then each tracer by
//! name (`[[tracer]]`; float64, after `mass` in CSV and PLY). Layouts in
//! `docs/output.md`.

use super::OutputReader;
use crate::error::Error;
use super::Frame;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// An export format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// VTK XML UnstructuredGrid (`.vtu`) of VTK_VERTEX cells, data appended raw; plus `frames.pvd`.
    Vtu,
    /// VTK HDF5 UnstructuredGrid (`.vtkhdf`), format version 2.0.
    VtkHdf,
    /// Stanford PLY, binary little endian, one `vertex` element with x y z and the fields.
    Ply,
    /// Comma-separated values with a header row.
    Csv,
}

impl std::str::FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "vtu" => Ok(Format::Vtu),
            "vtkhdf" => Ok(Format::VtkHdf),
            "ply" => Ok(Format::Ply),
            "csv" => Ok(Format::Csv),
            _ => Err(format!("unknown format `{s}` (vtu, vtkhdf, ply or csv)")),
        }
    }
}

impl Format {
    /// File name extension (and the folder name under `export/`).
    pub fn extension(self) -> &'static str {
        match self {
            Format::Vtu => "vtu",
            Format::VtkHdf => "vtkhdf",
            Format::Ply => "ply",
            Format::Csv => "csv",
        }
    }
}

/// Write frames `frames` (indices into `reader`) of a run to `dest` in `format`, one file per
/// frame (`frame_NNNNNN.<ext>`), and for VTU the time series `frames.pvd`. Returns the paths
/// written, in order (the `.pvd` last).
pub fn export(reader: &OutputReader, format: Format, frames: &[usize], dest: &Path) -> Result<Vec<PathBuf>, Error> {
    std::fs::create_dir_all(dest).map_err(|e| Error::Output(format!("cannot create {}: {e}", dest.display())))?;
    let mut written = Vec::new();
    let mut series = Vec::new();
    for &i in frames {
        let frame = reader.frame(i)?;
        let name = format!("frame_{i:06}.{}", format.extension());
        let path = dest.join(&name);
        write_frame(&frame, format, &path).map_err(|e| Error::Output(format!("{}: {e}", path.display())))?;
        series.push((frame.time, name));
        written.push(path);
    }
    if format == Format::Vtu {
        let path = dest.join("frames.pvd");
        write_pvd(&path, &series).map_err(|e| Error::Output(format!("{}: {e}", path.display())))?;
        written.push(path);
    }
    Ok(written)
}

/// Write one frame to `path` in `format`.
pub fn write_frame(frame: &Frame, format: Format, path: &Path) -> Result<(), Error> {
    match format {
        Format::Vtu => write_vtu(frame, path)?,
        Format::VtkHdf => write_vtkhdf(frame, path)?,
        Format::Ply => write_ply(frame, path)?,
        Format::Csv => write_csv(frame, path)?,
    }
    Ok(())
}

/// Rows of `d` components as rows of 3 (z = 0 in 2D), as VTK and PLY want points.
fn to_3d(v: &[f64], d: usize) -> Vec<f64> {
    if d == 3 {
        return v.to_vec();
    }
    v.chunks_exact(d).flat_map(|r| [r[0], if d > 1 { r[1] } else { 0.0 }, 0.0]).collect()
}

fn le_bytes<T: Copy, const N: usize>(v: &[T], f: impl Fn(T) -> [u8; N]) -> Vec<u8> {
    v.iter().flat_map(|&x| f(x)).collect()
}

/// VTU, XML UnstructuredGrid with one VTK_VERTEX cell per particle; every array in one raw
/// appended block (UInt64 byte-count headers, little endian).
fn write_vtu(frame: &Frame, path: &Path) -> std::io::Result<()> {
    let n = frame.len();
    let d = frame.dimension;
    let ids: Vec<i64> = (0..n as i64).collect();
    let offsets: Vec<i64> = (1..=n as i64).collect();
    // (name, VTK type, components, bytes)
    let points = ("Points", "Float64", 3, le_bytes(&to_3d(&frame.position, d), f64::to_le_bytes));
    let mut point_data = vec![
        ("velocity", "Float64", 3, le_bytes(&to_3d(&frame.velocity, d), f64::to_le_bytes)),
        ("density", "Float64", 1, le_bytes(&frame.density, f64::to_le_bytes)),
        ("pressure", "Float64", 1, le_bytes(&frame.pressure, f64::to_le_bytes)),
        ("mass", "Float64", 1, le_bytes(&frame.mass, f64::to_le_bytes)),
        ("id", "UInt64", 1, le_bytes(&frame.id, u64::to_le_bytes)),
        ("kind", "UInt8", 1, frame.kind.clone()),
        ("material", "UInt16", 1, le_bytes(&frame.material, u16::to_le_bytes)),
    ];
    point_data.extend(frame.tracers.iter().map(|(name, v)| (name.as_str(), "Float64", 1, le_bytes(v, f64::to_le_bytes))));
    let cells = vec![
        ("connectivity", "Int64", 1, le_bytes(&ids, i64::to_le_bytes)),
        ("offsets", "Int64", 1, le_bytes(&offsets, i64::to_le_bytes)),
        ("types", "UInt8", 1, vec![1u8; n]),
    ];
    let mut offset = 0usize;
    let mut tag = |(name, ty, comps, bytes): &(&str, &str, usize, Vec<u8>)| {
        let s = format!(
            "        <DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{comps}\" format=\"appended\" offset=\"{offset}\"/>\n"
        );
        offset += 8 + bytes.len();
        s
    };
    let mut xml = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n");
    xml += &format!("  <UnstructuredGrid>\n    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{:e}</DataArray>\n    </FieldData>\n", frame.time);
    xml += &format!("    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n      <PointData Scalars=\"density\" Vectors=\"velocity\">\n");
    for a in &point_data {
        xml += &tag(a);
    }
    xml += "      </PointData>\n      <Points>\n";
    xml += &tag(&points);
    xml += "      </Points>\n      <Cells>\n";
    for a in &cells {
        xml += &tag(a);
    }
    xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
    let mut w = BufWriter::new(File::create(path)?);
    w.write_all(xml.as_bytes())?;
    for (_, _, _, bytes) in point_data.iter().chain(std::iter::once(&points)).chain(cells.iter()) {
        w.write_all(&(bytes.len() as u64).to_le_bytes())?;
        w.write_all(bytes)?;
    }
    w.write_all(b"\n  </AppendedData>\n</VTKFile>\n")?;
    w.flush()
}

/// The ParaView collection over the VTU files: one `<DataSet>` per frame with its time.
fn write_pvd(path: &Path, series: &[(f64, String)]) -> std::io::Result<()> {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n");
    for (t, file) in series {
        s += &format!("    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{file}\"/>\n");
    }
    s += "  </Collection>\n</VTKFile>\n";
    std::fs::write(path, s)
}

/// PLY, binary little endian: x y z velocity_x velocity_y velocity_z density pressure mass as
/// double, id as uint (32 bit: PLY has no 64-bit integers), kind as uchar, material as uint (not
/// ushort: meshio 5.3's binary PLY reader does not know `ushort`).
fn write_ply(frame: &Frame, path: &Path) -> std::io::Result<()> {
    let n = frame.len();
    let d = frame.dimension;
    if frame.id.iter().any(|&i| i > u32::MAX as u64) {
        return Err(std::io::Error::other("a particle id exceeds PLY's 32-bit uint"));
    }
    let mut w = BufWriter::new(File::create(path)?);
    write!(w, "ply\nformat binary_little_endian 1.0\ncomment sph frame time {:e} s step {}\nelement vertex {n}\n", frame.time, frame.step)?;
    for p in ["x", "y", "z", "velocity_x", "velocity_y", "velocity_z", "density", "pressure", "mass"].into_iter().chain(frame.tracers.iter().map(|t| t.0.as_str())) {
        writeln!(w, "property double {p}")?;
    }
    w.write_all(b"property uint id\nproperty uchar kind\nproperty uint material\nend_header\n")?;
    let x = to_3d(&frame.position, d);
    let v = to_3d(&frame.velocity, d);
    for i in 0..n {
        for c in x[3 * i..3 * i + 3].iter().chain(&v[3 * i..3 * i + 3]).chain([&frame.density[i], &frame.pressure[i], &frame.mass[i]]).chain(frame.tracers.iter().map(|t| &t.1[i])) {
            w.write_all(&c.to_le_bytes())?;
        }
        w.write_all(&(frame.id[i] as u32).to_le_bytes())?;
        w.write_all(&[frame.kind[i]])?;
        w.write_all(&u32::from(frame.material[i]).to_le_bytes())?;
    }
    w.flush()
}

/// CSV: `id,kind,material,x,y[,z],velocity_x,velocity_y[,velocity_z],density,pressure,mass`,
/// numbers written so they read back exactly (shortest round-trip form).
fn write_csv(frame: &Frame, path: &Path) -> std::io::Result<()> {
    let d = frame.dimension;
    let axes = &["x", "y", "z"][..d];
    let mut w = BufWriter::new(File::create(path)?);
    let mut head = vec!["id".to_string(), "kind".into(), "material".into()];
    head.extend(axes.iter().map(|a| a.to_string()));
    head.extend(axes.iter().map(|a| format!("velocity_{a}")));
    head.extend(["density".into(), "pressure".into(), "mass".into()]);
    head.extend(frame.tracers.iter().map(|t| t.0.clone()));
    writeln!(w, "{}", head.join(","))?;
    for i in 0..frame.len() {
        write!(w, "{},{},{}", frame.id[i], frame.kind[i], frame.material[i])?;
        for c in frame.position[d * i..d * i + d].iter().chain(&frame.velocity[d * i..d * i + d]) {
            write!(w, ",{c}")?;
        }
        write!(w, ",{},{},{}", frame.density[i], frame.pressure[i], frame.mass[i])?;
        for t in &frame.tracers {
            write!(w, ",{}", t.1[i])?;
        }
        writeln!(w)?;
    }
    w.flush()
}

/// VTKHDF 2.0 UnstructuredGrid: group `/VTKHDF` (attributes `Version` = [2, 0], `Type` =
/// "UnstructuredGrid") with `NumberOfPoints`, `NumberOfCells`, `NumberOfConnectivityIds`,
/// `Points` (N × 3), `Connectivity`, `Offsets` (N + 1), `Types` (VTK_VERTEX), and `PointData`.
fn write_vtkhdf(frame: &Frame, path: &Path) -> Result<(), hdf5::Error> {
    use hdf5::types::FixedAscii;
    let n = frame.len();
    let d = frame.dimension;
    let file = hdf5::File::create(path)?;
    let root = file.create_group("VTKHDF")?;
    root.new_attr::<i64>().shape(2).create("Version")?.write_raw(&[2i64, 0])?;
    let ty = FixedAscii::<16>::from_ascii("UnstructuredGrid").map_err(|e| hdf5::Error::from(e.to_string().as_str()))?;
    root.new_attr::<FixedAscii<16>>().create("Type")?.write_scalar(&ty)?;
    for name in ["NumberOfPoints", "NumberOfCells", "NumberOfConnectivityIds"] {
        root.new_dataset::<i64>().shape(1).create(name)?.write_raw(&[n as i64])?;
    }
    root.new_dataset::<f64>().shape((n, 3)).create("Points")?.write_raw(&to_3d(&frame.position, d))?;
    let ids: Vec<i64> = (0..n as i64).collect();
    root.new_dataset::<i64>().shape(n).create("Connectivity")?.write_raw(&ids)?;
    let offsets: Vec<i64> = (0..=n as i64).collect();
    root.new_dataset::<i64>().shape(n + 1).create("Offsets")?.write_raw(&offsets)?;
    root.new_dataset::<u8>().shape(n).create("Types")?.write_raw(&vec![1u8; n])?;
    let pd = root.create_group("PointData")?;
    pd.new_dataset::<f64>().shape((n, 3)).create("velocity")?.write_raw(&to_3d(&frame.velocity, d))?;
    for (name, v) in [("density", &frame.density), ("pressure", &frame.pressure), ("mass", &frame.mass)].into_iter().chain(frame.tracers.iter().map(|t| (t.0.as_str(), &t.1))) {
        pd.new_dataset::<f64>().shape(n).create(name)?.write_raw(v)?;
    }
    pd.new_dataset::<u64>().shape(n).create("id")?.write_raw(&frame.id)?;
    pd.new_dataset::<u8>().shape(n).create("kind")?.write_raw(&frame.kind)?;
    pd.new_dataset::<u16>().shape(n).create("material")?.write_raw(&frame.material)?;
    let fd = root.create_group("FieldData")?;
    fd.new_dataset::<f64>().shape(1).create("TimeValue")?.write_raw(&[frame.time])?;
    root.create_group("CellData")?;
    file.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> Frame {
        Frame {
            dimension: 2,
            time: 0.25,
            step: 7,
            position: vec![0.0, 0.0, 1.0, 0.5, 2.0, 1.5],
            velocity: vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
            density: vec![1000.0, 1001.5, 999.25],
            pressure: vec![0.0, 10.0, -5.0],
            mass: vec![0.1; 3],
            id: vec![0, 1, 2],
            kind: vec![0, 0, 1],
            material: vec![0, 0, 3],
            tracers: Vec::new(),
        }
    }

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("sph-export-test-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn csv_reads_back_exactly() {
        let p = tmp("csv").join("f.csv");
        write_frame(&frame(), Format::Csv, &p).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), "id,kind,material,x,y,velocity_x,velocity_y,density,pressure,mass");
        let row: Vec<&str> = lines.nth(1).unwrap().split(',').collect();
        assert_eq!(row, ["1", "0", "0", "1", "0.5", "0.3", "0.4", "1001.5", "10", "0.1"]);
    }

    #[test]
    fn ply_header_and_record_size() {
        let p = tmp("ply").join("f.ply");
        write_frame(&frame(), Format::Ply, &p).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        let end = bytes.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
        let head = std::str::from_utf8(&bytes[..end]).unwrap();
        assert!(head.starts_with("ply\nformat binary_little_endian 1.0\n") && head.contains("element vertex 3\n"), "{head}");
        assert_eq!(bytes.len() - end, 3 * (9 * 8 + 4 + 1 + 4));
        let y1 = f64::from_le_bytes(bytes[end + 81 + 8..end + 81 + 16].try_into().unwrap());
        assert_eq!(y1, 0.5);
    }

    #[test]
    fn vtu_offsets_point_at_their_arrays() {
        let p = tmp("vtu").join("f.vtu");
        write_frame(&frame(), Format::Vtu, &p).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        let mark = b"<AppendedData encoding=\"raw\">\n   _";
        let start = bytes.windows(mark.len()).position(|w| w == mark).unwrap() + mark.len();
        let head = String::from_utf8_lossy(&bytes[..start]).to_string();
        assert!(head.contains("NumberOfPoints=\"3\" NumberOfCells=\"3\""));
        // The density array (second in PointData) holds its 3 values after its header.
        let off: usize = head.split("Name=\"density\"").nth(1).unwrap().split("offset=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap();
        let at = start + off;
        assert_eq!(u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap()), 24);
        assert_eq!(f64::from_le_bytes(bytes[at + 16..at + 24].try_into().unwrap()), 1001.5);
    }
}
