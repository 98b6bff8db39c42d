//! Reading a scene: `--set` overrides, serde parsing, and errors that name file, line and key.

use super::Scene;
use crate::error::SceneError;

/// Read and parse a scene file, applying `KEY=VALUE` overrides. Returns the scene and the TOML text
/// as run (overrides applied).
pub fn load_file(path: &std::path::Path, overrides: &[String]) -> Result<(Scene, String), SceneError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| SceneError {
        file: file.clone(),
        line: None,
        key: "(file)".into(),
        message: format!("cannot read: {e}"),
    })?;
    load_str(&text, &file, overrides)
}

/// Parse scene text (`file` is used in messages only).
pub fn load_str(text: &str, file: &str, overrides: &[String]) -> Result<(Scene, String), SceneError> {
    let original = text;
    let text = super::quality::apply(&apply_overrides(text, file, overrides)?);
    match toml::from_str::<Scene>(&text) {
        Ok(scene) => Ok((scene, text)),
        Err(e) => {
            let span = e.span();
            let line = span.as_ref().map(|s| line_of(&text, s.start));
            let key = span.as_ref().and_then(|s| key_at(&text, s.start)).unwrap_or_else(|| "(document)".into());
            let err = SceneError { file: file.to_string(), line, key, message: e.message().trim().to_string() };
            // A table that an override created (absent from the file) is that override's fault too.
            let spans = key_spans(original);
            let created = |k: &str| !spans.iter().any(|(p, _)| p == k);
            Err(blame(err, overrides, &created))
        }
    }
}

/// Attribute an error to the `--set KEY=VALUE` override that caused it: when the error's key is the
/// override's key or lies inside it, the error names `--set KEY=VALUE` instead of a line of the
/// scene file (`file` becomes `--set KEY=VALUE`, `line` becomes `None`). Other errors are returned
/// unchanged. Use it on errors from building a scene loaded with overrides.
pub fn blame_override(err: SceneError, overrides: &[String]) -> SceneError {
    blame(err, overrides, &|_| false)
}

/// As [`blame_override`]; `created(k)` also blames an override for an error at an ancestor key `k`
/// of its key when that ancestor is not in the scene file (the override created it).
fn blame(err: SceneError, overrides: &[String], created: &dyn Fn(&str) -> bool) -> SceneError {
    let under = |inner: &str, outer: &str| {
        inner == outer || (inner.starts_with(outer) && matches!(inner.as_bytes().get(outer.len()), Some(b'.' | b'[')))
    };
    for o in overrides.iter().rev() {
        let key = o.split('=').next().unwrap_or(o).trim();
        if key.is_empty() {
            continue;
        }
        if under(&err.key, key) || (under(key, &err.key) && created(&err.key)) {
            return SceneError { file: format!("--set {o}"), line: None, ..err };
        }
    }
    err
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].bytes().filter(|&b| b == b'\n').count() + 1
}

/// Every key path in the document with the byte span of its key and of its value.
fn key_spans(text: &str) -> Vec<(String, std::ops::Range<usize>)> {
    use toml_edit::{Item, TableLike, Value};
    fn item(it: &Item, path: &str, out: &mut Vec<(String, std::ops::Range<usize>)>) {
        match it {
            Item::Table(t) => table(t, path, out),
            Item::ArrayOfTables(a) => {
                for (i, t) in a.iter().enumerate() {
                    let p = format!("{path}[{i}]");
                    if let Some(s) = t.span() {
                        out.push((p.clone(), s));
                    }
                    table(t, &p, out);
                }
            }
            Item::Value(Value::InlineTable(t)) => table(t, path, out),
            _ => {}
        }
    }
    fn table(t: &dyn TableLike, path: &str, out: &mut Vec<(String, std::ops::Range<usize>)>) {
        for (k, it) in t.iter() {
            let p = if path.is_empty() { k.to_string() } else { format!("{path}.{k}") };
            if let Some(s) = t.key(k).and_then(|k| k.span()) {
                out.push((p.clone(), s));
            }
            if let Some(s) = it.span() {
                out.push((p.clone(), s));
            }
            item(it, &p, out);
        }
    }
    let mut out = Vec::new();
    if let Ok(doc) = toml_edit::Document::parse(text.to_string()) {
        table(doc.as_table(), "", &mut out);
    }
    out
}

/// The dotted path of the deepest key whose key or value span holds `offset`.
fn key_at(text: &str, offset: usize) -> Option<String> {
    key_spans(text)
        .into_iter()
        .filter(|(_, s)| s.contains(&offset) || s.start == offset)
        .min_by_key(|(_, s)| s.len())
        .map(|(p, _)| p)
}

/// The 1-based line where a dotted key such as `fluid[0].density` is written; for a key that is
/// absent, the line of its nearest written parent.
pub fn locate(text: &str, key: &str) -> Option<usize> {
    let spans = key_spans(text);
    let mut k = key.to_string();
    loop {
        if let Some((_, s)) = spans.iter().find(|(p, _)| *p == k) {
            return Some(line_of(text, s.start));
        }
        match k.rfind(['.', '[']) {
            Some(i) => k.truncate(i),
            None => return None,
        }
    }
}

/// `a.b[2].c` → [("a", None), ("b", Some(2)), ("c", None)].
fn split_key(key: &str) -> Vec<(String, Option<usize>)> {
    key.split('.')
        .filter(|s| !s.is_empty())
        .map(|p| match p.find('[') {
            Some(b) => (p[..b].to_string(), p[b + 1..].trim_end_matches(']').parse().ok()),
            None => (p.to_string(), None),
        })
        .collect()
}

/// Apply `a.b.c=value` (or `fluid[0].density=900`) overrides to the TOML text.
fn apply_overrides(text: &str, file: &str, overrides: &[String]) -> Result<String, SceneError> {
    if overrides.is_empty() {
        return Ok(text.to_string());
    }
    let mut doc: toml_edit::DocumentMut = text.parse().map_err(|e: toml_edit::TomlError| SceneError {
        file: file.to_string(),
        line: e.span().map(|s| line_of(text, s.start)),
        key: "(document)".into(),
        message: e.message().to_string(),
    })?;
    for o in overrides {
        let err = |message: String| SceneError {
            file: format!("--set {o}"),
            line: None,
            key: o.split('=').next().unwrap_or(o).trim().to_string(),
            message,
        };
        let Some((key, raw)) = o.split_once('=') else {
            return Err(err("an override must look like KEY=VALUE, e.g. simulation.end_time=0.5".into()));
        };
        let value: toml_edit::Value = raw.trim().parse().unwrap_or_else(|_| toml_edit::Value::from(raw.trim()));
        let parts = split_key(key.trim());
        let mut tl: &mut dyn toml_edit::TableLike = doc.as_table_mut();
        for (n, (name, index)) in parts.iter().enumerate() {
            let last = n + 1 == parts.len();
            match index {
                Some(i) => {
                    let len = tl.get(name).and_then(|it| it.as_array_of_tables()).map(|a| a.len());
                    let Some(len) = len else { return Err(err(format!("there is no [[{name}]] array to index"))) };
                    if last {
                        return Err(err(format!("`{name}[{i}]` is a table; name a key inside it")));
                    }
                    let arr = tl.get_mut(name).and_then(|it| it.as_array_of_tables_mut());
                    tl = arr
                        .and_then(|a| a.get_mut(*i))
                        .ok_or_else(|| err(format!("`{name}` has {len} entries, no index {i}")))?;
                }
                None if last => {
                    tl.insert(name, toml_edit::Item::Value(value.clone()));
                }
                None => {
                    if tl.get(name).is_none() {
                        tl.insert(name, toml_edit::Item::Table(toml_edit::Table::new()));
                    }
                    tl = tl
                        .get_mut(name)
                        .and_then(|it| it.as_table_like_mut())
                        .ok_or_else(|| err(format!("`{name}` is not a table")))?;
                }
            }
        }
    }
    Ok(doc.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = r#"
[simulation]
dimension = 2
dx = 0.01
end_time = 1.0

[[fluid]]
name = "water"
density = 1000.0
sound_speed = 20.0

[[fill]]
box = { min = [0.0, 0.0], max = [0.1, 0.1] }
"#;

    #[test]
    fn overrides_and_locations() {
        let (s, text) = load_str(SCENE, "t.toml", &["simulation.end_time=0.5".into(), "fluid[0].density=900".into()]).unwrap();
        assert_eq!(s.simulation.end_time, 0.5);
        assert_eq!(s.fluid[0].density, 900.0);
        assert_eq!(locate(&text, "fluid[0].density"), Some(9));
        assert_eq!(locate(&text, "simulation.dx"), Some(4));
        assert_eq!(locate(&text, "fill[0].box.min"), Some(13));
    }

    #[test]
    fn unknown_key_names_line_and_key() {
        let bad = SCENE.replace("dx = 0.01", "dx = 0.01\nfoo = 3");
        let e = load_str(&bad, "t.toml", &[]).unwrap_err();
        assert_eq!(e.line, Some(5), "{e}");
        assert!(e.key.contains("foo"), "{e}");
        let bad = SCENE.replace("density = 1000.0", "density = \"heavy\"");
        let e = load_str(&bad, "t.toml", &[]).unwrap_err();
        assert_eq!(e.line, Some(9), "{e}");
        assert_eq!(e.key, "fluid[0].density", "{e}");
    }
}
