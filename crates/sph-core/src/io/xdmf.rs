//! XDMF 3 index over `particles.h5`, rewritten after every frame so ParaView can open a run that is
//! still going (or that stopped).

use std::io::Write;
use std::path::Path;

pub(crate) fn write(path: &Path, h5: &str, dim: usize, frames: &[(String, f64, u64, usize)]) -> std::io::Result<()> {
    let mut s = String::from(
        "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
    );
    let geom = if dim == 2 { "XY" } else { "XYZ" };
    for (name, time, _step, n) in frames {
        let g = format!("{h5}:/frames/{name}");
        s += &format!("   <Grid Name=\"frame{name}\" GridType=\"Uniform\">\n    <Time Value=\"{time:.9e}\"/>\n");
        s += &format!("    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{n}\"/>\n");
        s += &format!("    <Geometry GeometryType=\"{geom}\">\n     <DataItem Dimensions=\"{n} {dim}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{g}/position</DataItem>\n    </Geometry>\n");
        s += &format!("    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n     <DataItem Dimensions=\"{n} {dim}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{g}/velocity</DataItem>\n    </Attribute>\n");
        for (field, ty, prec) in [("density", "Float", 8), ("pressure", "Float", 8), ("mass", "Float", 8), ("id", "UInt", 8), ("kind", "UChar", 1), ("material", "UInt", 2)] {
            s += &format!("    <Attribute Name=\"{field}\" AttributeType=\"Scalar\" Center=\"Node\">\n     <DataItem Dimensions=\"{n}\" NumberType=\"{ty}\" Precision=\"{prec}\" Format=\"HDF\">{g}/{field}</DataItem>\n    </Attribute>\n");
        }
        s += "   </Grid>\n";
    }
    s += "  </Grid>\n </Domain>\n</Xdmf>\n";
    let tmp = path.with_extension("xdmf.tmp");
    std::fs::File::create(&tmp)?.write_all(s.as_bytes())?;
    std::fs::rename(tmp, path)
}
