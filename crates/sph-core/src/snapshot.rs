//! A named-array container for checkpoints: every piece of state that a resumed run needs (the
//! particle storage array by array, the particle sets, the bodies, the joint solver, the scheme's
//! warm starts, the run counters) is put here under a name `group/name`, and read back by name.
//! It knows nothing about files: `io::checkpoint` writes it to HDF5 (one group per `group`, one
//! dataset per name) and reads it back. New state is one more `put_*` and `get`: the format keeps
//! arrays by name, so adding one does not move the others.

/// The values of one entry.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// 64-bit floats (bit-exact).
    F64(Vec<f64>),
    /// 64-bit unsigned integers (counters, ids, codes).
    U64(Vec<u64>),
    /// Strings (names, warnings).
    Text(Vec<String>),
}

/// One named array: `rows × cols` values, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// `group/name`, e.g. `particles/position`.
    pub name: String,
    /// Values per row (D for vectors, 1 for scalars).
    pub cols: usize,
    /// The values.
    pub values: Values,
}

/// Named arrays, in insertion order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    /// Entries.
    pub entries: Vec<Entry>,
}

impl Snapshot {
    /// Add (or replace) an entry.
    pub fn put(&mut self, name: &str, cols: usize, values: Values) {
        debug_assert!(name.matches('/').count() == 1, "snapshot names are group/name: {name}");
        self.entries.retain(|e| e.name != name);
        self.entries.push(Entry { name: name.to_string(), cols: cols.max(1), values });
    }
    /// Add floats, `cols` per row.
    pub fn put_f64(&mut self, name: &str, cols: usize, v: Vec<f64>) {
        self.put(name, cols, Values::F64(v));
    }
    /// Add unsigned integers.
    pub fn put_u64(&mut self, name: &str, v: Vec<u64>) {
        self.put(name, 1, Values::U64(v));
    }
    /// Add strings.
    pub fn put_text(&mut self, name: &str, v: Vec<String>) {
        self.put(name, 1, Values::Text(v));
    }

    /// The entry `name`, or an error naming it.
    pub fn get(&self, name: &str) -> Result<&Entry, String> {
        self.entries.iter().find(|e| e.name == name).ok_or_else(|| format!("the checkpoint has no array '{name}'"))
    }
    /// True when `name` is present.
    pub fn has(&self, name: &str) -> bool {
        self.entries.iter().any(|e| e.name == name)
    }
    /// Floats of `name`.
    pub fn f64(&self, name: &str) -> Result<&[f64], String> {
        match &self.get(name)?.values {
            Values::F64(v) => Ok(v),
            _ => Err(format!("checkpoint array '{name}' is not f64")),
        }
    }
    /// Integers of `name`.
    pub fn u64(&self, name: &str) -> Result<&[u64], String> {
        match &self.get(name)?.values {
            Values::U64(v) => Ok(v),
            _ => Err(format!("checkpoint array '{name}' is not u64")),
        }
    }
    /// Strings of `name`.
    pub fn text(&self, name: &str) -> Result<&[String], String> {
        match &self.get(name)?.values {
            Values::Text(v) => Ok(v),
            _ => Err(format!("checkpoint array '{name}' is not text")),
        }
    }
    /// Floats of `name`, which must hold exactly `n` values.
    pub fn f64_n(&self, name: &str, n: usize) -> Result<&[f64], String> {
        let v = self.f64(name)?;
        if v.len() != n {
            return Err(format!("checkpoint array '{name}' has {} values, expected {n}", v.len()));
        }
        Ok(v)
    }
    /// The single float `name`.
    pub fn scalar(&self, name: &str) -> Result<f64, String> {
        Ok(self.f64_n(name, 1)?[0])
    }
    /// The single integer `name`.
    pub fn count(&self, name: &str) -> Result<u64, String> {
        let v = self.u64(name)?;
        if v.len() != 1 {
            return Err(format!("checkpoint array '{name}' has {} values, expected 1", v.len()));
        }
        Ok(v[0])
    }
    /// Names of the entries of `group`.
    pub fn names_in(&self, group: &str) -> Vec<&str> {
        self.entries.iter().filter_map(|e| e.name.strip_prefix(group).and_then(|r| r.strip_prefix('/'))).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn put_get_by_name() {
        let mut s = Snapshot::default();
        s.put_f64("a/x", 2, vec![1.0, 2.0, 3.0, 4.0]);
        s.put_u64("a/n", vec![7]);
        s.put_text("b/names", vec!["w".into()]);
        assert_eq!(s.f64("a/x").unwrap(), &[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(s.count("a/n").unwrap(), 7);
        assert!(s.scalar("a/x").is_err());
        assert!(s.f64("a/none").unwrap_err().contains("a/none"));
        assert_eq!(s.names_in("a"), vec!["x", "n"]);
    }
}
