//! Reference data files: a CSV of `time,<quantity>` rows (SI units; `#` lines are comments, the
//! first other line is the header naming the quantity), e.g. the Martin & Moyce (1952) surge front
//! in `validation/reference/dam_break_front_si.csv`.

use super::quantity::Quantity;
use std::path::Path;

/// A reference time series of one quantity.
#[derive(Clone, Debug)]
pub struct Reference {
    /// Compared quantity (from the header).
    pub quantity: Quantity,
    /// Times [s], ascending.
    pub times: Vec<f64>,
    /// Values at those times (SI).
    pub values: Vec<f64>,
}

impl Reference {
    /// Read and check a reference CSV.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("--reference {}: {e}", path.display()))?;
        Self::parse(&text).map_err(|e| format!("--reference {}: {e}", path.display()))
    }

    /// Parse CSV text.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#'));
        let header = lines.next().ok_or("empty file")?;
        let cols: Vec<&str> = header.split(',').map(str::trim).collect();
        if cols.len() != 2 || cols[0] != "time" {
            return Err(format!("header must be `time,<quantity>`, got `{header}`"));
        }
        let quantity: Quantity = cols[1].parse()?;
        let (mut times, mut values) = (Vec::new(), Vec::new());
        for (n, l) in lines.enumerate() {
            let v: Vec<f64> = l.split(',').map(|s| s.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|e| format!("row {}: {e}", n + 1))?;
            if v.len() != 2 || !v.iter().all(|x| x.is_finite()) {
                return Err(format!("row {} must hold two finite numbers: `{l}`", n + 1));
            }
            if times.last().is_some_and(|&t| v[0] <= t) || v[0] < 0.0 {
                return Err(format!("row {}: times must be ascending and ≥ 0", n + 1));
            }
            times.push(v[0]);
            values.push(v[1]);
        }
        if times.is_empty() {
            return Err("no data rows".into());
        }
        Ok(Self { quantity, times, values })
    }

    /// RMS relative deviation √(mean (q_i/r_i - 1)²) of measured values at [`Reference::times`].
    pub fn error(&self, measured: &[f64]) -> f64 {
        let s: f64 = measured.iter().zip(&self.values).map(|(q, r)| (q / r - 1.0).powi(2)).sum();
        (s / self.values.len() as f64).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_rejects() {
        let r = Reference::parse("# c\ntime,front\n0.1,0.2\n0.2,0.4\n").unwrap();
        assert_eq!(r.times, vec![0.1, 0.2]);
        assert!((r.error(&[0.22, 0.36]) - 0.1).abs() < 1e-12);
        assert!(Reference::parse("t,front\n0.1,1\n").is_err());
        assert!(Reference::parse("time,front\n0.2,1\n0.1,1\n").is_err());
        assert!(Reference::parse("time,colour\n0.1,1\n").is_err());
        assert!(Reference::parse("time,front\n").is_err());
    }
}
