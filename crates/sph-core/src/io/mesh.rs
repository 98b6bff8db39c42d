//! Triangle meshes for 3D boundaries: Wavefront OBJ (`v x y z`, `f` lines with `i`, `i/t`,
//! `i//n` or `i/t/n` entries, negative indices relative to the end, polygons fan-triangulated),
//! ASCII STL and binary STL (what CAD tools export).
//!
//! A `.stl` file is binary when its size is 84 + 50·n bytes for the triangle count n stored at
//! bytes 80..84 (some exporters start a binary header with `solid` too, so the size decides
//! first); otherwise it must be ASCII STL, starting with `solid`.

use std::path::Path;

/// One triangle: three vertices [m, before the scene's scale and offset].
pub type Triangle = [[f64; 3]; 3];

/// Read triangles from an OBJ, ASCII STL or binary STL file (chosen by the `.stl` extension and,
/// for STL, by the content). Errors name the file and, for text formats, the line.
pub fn read(path: &Path) -> Result<Vec<Triangle>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let lower = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let tris = if lower == "stl" { stl(&bytes) } else { text(&bytes).and_then(obj) }.map_err(|e| format!("{}: {e}", path.display()))?;
    if tris.is_empty() {
        return Err(format!("{}: no triangles", path.display()));
    }
    Ok(tris)
}

fn text(bytes: &[u8]) -> Result<&str, String> {
    std::str::from_utf8(bytes).map_err(|e| format!("not a text file ({e})"))
}

fn nums(words: &[&str], line: usize) -> Result<[f64; 3], String> {
    if words.len() < 3 {
        return Err(format!("line {line}: a vertex needs 3 coordinates"));
    }
    let mut v = [0.0f64; 3];
    for (k, w) in words.iter().take(3).enumerate() {
        v[k] = w.parse().map_err(|_| format!("line {line}: `{w}` is not a number"))?;
        if !v[k].is_finite() {
            return Err(format!("line {line}: `{w}` is not finite"));
        }
    }
    Ok(v)
}

fn obj(text: &str) -> Result<Vec<Triangle>, String> {
    let mut v = Vec::new();
    let mut tris = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first() {
            Some(&"v") => v.push(nums(&w[1..], n + 1)?),
            Some(&"f") => {
                let idx = w[1..]
                    .iter()
                    .map(|s| {
                        // `i`, `i/t`, `i//n`, `i/t/n`: the vertex index is the first field.
                        let i: i64 = s.split('/').next().unwrap_or("").parse().map_err(|_| format!("line {}: bad face index `{s}`", n + 1))?;
                        let i = if i < 0 { v.len() as i64 + i } else { i - 1 };
                        if i < 0 || i as usize >= v.len() {
                            return Err(format!("line {}: face index {s} out of range (1..{} so far)", n + 1, v.len()));
                        }
                        Ok(i as usize)
                    })
                    .collect::<Result<Vec<usize>, String>>()?;
                if idx.len() < 3 {
                    return Err(format!("line {}: a face needs at least 3 vertices", n + 1));
                }
                // Fan triangulation of a (convex, planar) polygon.
                for k in 1..idx.len() - 1 {
                    tris.push([v[idx[0]], v[idx[k]], v[idx[k + 1]]]);
                }
            }
            _ => {}
        }
    }
    Ok(tris)
}

fn stl(bytes: &[u8]) -> Result<Vec<Triangle>, String> {
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if bytes.len() as u64 == 84 + 50 * n as u64 {
            return binary_stl(&bytes[84..], n);
        }
    }
    let starts_solid = bytes.iter().position(|b| !b.is_ascii_whitespace()).is_some_and(|i| bytes[i..].starts_with(b"solid"));
    if !starts_solid {
        let n = if bytes.len() >= 84 { u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]).to_string() } else { "?".into() };
        return Err(format!(
            "neither ASCII STL (it does not start with `solid`) nor binary STL ({} bytes, but a binary STL with the {n} triangles its header counts has 84 + 50·{n} bytes)",
            bytes.len()
        ));
    }
    ascii_stl(text(bytes)?)
}

fn binary_stl(body: &[u8], n: usize) -> Result<Vec<Triangle>, String> {
    let f = |r: &[u8], k: usize| f32::from_le_bytes([r[4 * k], r[4 * k + 1], r[4 * k + 2], r[4 * k + 3]]) as f64;
    let mut tris = Vec::with_capacity(n);
    for (t, rec) in body.chunks_exact(50).enumerate() {
        // 12 floats: the normal (ignored), then three vertices; 2 attribute bytes.
        let v = |j: usize| [f(rec, 3 + 3 * j), f(rec, 4 + 3 * j), f(rec, 5 + 3 * j)];
        let tri = [v(0), v(1), v(2)];
        if tri.iter().flatten().any(|x| !x.is_finite()) {
            return Err(format!("binary STL triangle {t}: a vertex is not finite"));
        }
        tris.push(tri);
    }
    Ok(tris)
}

fn ascii_stl(text: &str) -> Result<Vec<Triangle>, String> {
    let mut tris = Vec::new();
    let mut cur = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first() {
            Some(&"vertex") => {
                cur.push(nums(&w[1..], n + 1)?);
                if cur.len() > 3 {
                    return Err(format!("line {}: a facet has more than 3 vertices", n + 1));
                }
            }
            Some(&"endloop") => {
                if cur.len() != 3 {
                    return Err(format!("line {}: a facet needs 3 vertices, found {}", n + 1, cur.len()));
                }
                tris.push([cur[0], cur[1], cur[2]]);
                cur.clear();
            }
            _ => {}
        }
    }
    if !cur.is_empty() {
        return Err("the last facet is not closed (`endloop` missing)".into());
    }
    Ok(tris)
}

#[cfg(test)]
mod tests {
    use super::*;

    const CUBE_CORNER: [Triangle; 2] = [[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.5]]];

    fn tmp(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("sph-mesh-test-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }

    fn binary(tris: &[Triangle], header: &[u8]) -> Vec<u8> {
        let mut b = vec![0u8; 80];
        b[..header.len()].copy_from_slice(header);
        b.extend((tris.len() as u32).to_le_bytes());
        for t in tris {
            b.extend([0f32; 3].iter().flat_map(|x| x.to_le_bytes()));
            for v in t {
                b.extend(v.iter().flat_map(|&x| (x as f32).to_le_bytes()));
            }
            b.extend([0u8, 0]);
        }
        b
    }

    #[test]
    fn binary_stl_is_read_also_with_a_solid_header() {
        for (name, header) in [("plain.stl", &b"binary STL from CAD"[..]), ("solid.stl", &b"solid exported by a CAD tool"[..])] {
            let p = tmp(name, &binary(&CUBE_CORNER, header));
            assert_eq!(read(&p).unwrap(), CUBE_CORNER.to_vec(), "{name}");
        }
        // Truncated: not 84 + 50 n bytes, and not ASCII.
        let mut b = binary(&CUBE_CORNER, b"x");
        b.pop();
        let e = read(&tmp("short.stl", &b)).unwrap_err();
        assert!(e.contains("short.stl") && e.contains("84 + 50"), "{e}");
    }

    #[test]
    fn ascii_stl_is_read_and_checked() {
        let mut s = String::from("solid corner\n");
        for t in CUBE_CORNER {
            s += "  facet normal 0 0 1\n    outer loop\n";
            for v in t {
                s += &format!("      vertex {} {} {}\n", v[0], v[1], v[2]);
            }
            s += "    endloop\n  endfacet\n";
        }
        s += "endsolid corner\n";
        assert_eq!(read(&tmp("a.STL", s.as_bytes())).unwrap(), CUBE_CORNER.to_vec());
        let bad = s.replacen("      vertex 1 0 0\n", "", 1);
        let e = read(&tmp("bad.stl", bad.as_bytes())).unwrap_err();
        assert!(e.contains("bad.stl") && e.contains("line 6") && e.contains("3 vertices"), "{e}");
        let e = read(&tmp("nan.stl", s.replacen("vertex 1 0 0", "vertex 1 zero 0", 1).as_bytes())).unwrap_err();
        assert!(e.contains("`zero` is not a number"), "{e}");
    }

    #[test]
    fn obj_faces_with_texture_and_normal_indices_and_polygons() {
        let obj = "# a unit square split in two, then a quad with v/vt/vn and a negative-index triangle\n\
                   v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n\
                   f 1/1/1 2/1/1 3/1/1 4/1/1\n\
                   f 1//1 2//1 3//1\n\
                   f 1/1 3/1 4/1\n\
                   f -4 -3 -1\n";
        let tris = read(&tmp("m.obj", obj.as_bytes())).unwrap();
        let (a, b, c, d) = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]);
        assert_eq!(tris, vec![[a, b, c], [a, c, d], [a, b, c], [a, c, d], [a, b, d]]);
        let e = read(&tmp("bad.obj", b"v 0 0 0\nv 1 0 0\nf 1 2 3\n")).unwrap_err();
        assert!(e.contains("bad.obj") && e.contains("line 3") && e.contains("out of range"), "{e}");
        let e = read(&tmp("two.obj", b"v 0 0 0\nv 1 0 0\nf 1 2\n")).unwrap_err();
        assert!(e.contains("at least 3"), "{e}");
        let e = read(&tmp("empty.obj", b"v 0 0 0\n")).unwrap_err();
        assert!(e.contains("no triangles"), "{e}");
    }
}
