//! Triangle meshes for 3D boundaries: Wavefront OBJ (`v x y z`, `f i j k ...`) and ASCII STL.

use std::path::Path;

/// Read triangles from an OBJ or ASCII STL file.
pub fn read(path: &Path) -> Result<Vec<[[f64; 3]; 3]>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let lower = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let tris = if lower == "stl" { stl(&text) } else { obj(&text) }.map_err(|e| format!("{}: {e}", path.display()))?;
    if tris.is_empty() {
        return Err(format!("{}: no triangles", path.display()));
    }
    Ok(tris)
}

fn nums(words: &[&str], line: usize) -> Result<[f64; 3], String> {
    let mut v = [0.0; 3];
    for (k, w) in words.iter().take(3).enumerate() {
        v[k] = w.parse().map_err(|_| format!("line {line}: `{w}` is not a number"))?;
    }
    if words.len() < 3 {
        return Err(format!("line {line}: a vertex needs 3 coordinates"));
    }
    Ok(v)
}

fn obj(text: &str) -> Result<Vec<[[f64; 3]; 3]>, String> {
    let mut v = Vec::new();
    let mut tris = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first() {
            Some(&"v") => v.push(nums(&w[1..], n + 1)?),
            Some(&"f") => {
                let idx: Result<Vec<usize>, String> = w[1..]
                    .iter()
                    .map(|s| {
                        let i: i64 = s.split('/').next().unwrap_or("").parse().map_err(|_| format!("line {}: bad face index `{s}`", n + 1))?;
                        let i = if i < 0 { v.len() as i64 + i } else { i - 1 };
                        if i < 0 || i as usize >= v.len() {
                            return Err(format!("line {}: face index {s} out of range", n + 1));
                        }
                        Ok(i as usize)
                    })
                    .collect();
                let idx = idx?;
                for k in 1..idx.len().saturating_sub(1) {
                    tris.push([v[idx[0]], v[idx[k]], v[idx[k + 1]]]);
                }
            }
            _ => {}
        }
    }
    Ok(tris)
}

fn stl(text: &str) -> Result<Vec<[[f64; 3]; 3]>, String> {
    let mut tris = Vec::new();
    let mut cur = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let w: Vec<&str> = line.split_whitespace().collect();
        if w.first() == Some(&"vertex") {
            cur.push(nums(&w[1..], n + 1)?);
            if cur.len() == 3 {
                tris.push([cur[0], cur[1], cur[2]]);
                cur.clear();
            }
        }
    }
    Ok(tris)
}
