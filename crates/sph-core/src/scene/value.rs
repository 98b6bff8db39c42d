//! Numbers or expressions of position in scenes (initial velocity and pressure fields), and of
//! position and time (inlet velocities).

use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A compiled function of position (x, y, z) and time t.
pub type FieldFn = Arc<dyn Fn(&[f64], f64) -> f64 + Send + Sync>;

/// A number, or an expression of position `x`, `y`, `z` (constants `pi`, `e`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Value {
    /// A constant.
    Number(f64),
    /// An expression, e.g. `"0.5*sin(2*pi*x)"`.
    Expr(String),
}

impl Value {
    /// Compile into a function of position; errors carry the parser's message.
    pub fn compile(&self) -> Result<Box<dyn Fn(&[f64]) -> f64>, String> {
        let (f, _) = self.compile_vars(false)?;
        Ok(Box::new(move |p: &[f64]| f(p, 0.0)))
    }

    /// Compile into a function of position and time `t`, and whether it depends on `t`.
    pub fn compile_xt(&self) -> Result<(FieldFn, bool), String> {
        self.compile_vars(true)
    }

    /// Compile into a function of time `t` alone (a joint's gait); a position variable is an
    /// error.
    pub fn compile_t(&self) -> Result<Arc<dyn Fn(f64) -> f64 + Send + Sync>, String> {
        if let Value::Expr(s) = self {
            if let Some(v) = ["x", "y", "z"].into_iter().find(|v| words(s).any(|w| w == *v)) {
                return Err(format!("`{s}` uses `{v}`: a gait is a function of time only (use t, pi)"));
            }
        }
        let (f, _) = self.compile_vars(true)?;
        Ok(Arc::new(move |t: f64| f(&[0.0; 3], t)))
    }

    fn compile_vars(&self, with_t: bool) -> Result<(FieldFn, bool), String> {
        use exmex::Express;
        match self {
            Value::Number(v) => {
                let v = *v;
                Ok((Arc::new(move |_: &[f64], _| v), false))
            }
            Value::Expr(s) => {
                // `pi` and `e` as whole words become exmex's PI and E.
                let mut text = String::new();
                let mut word = String::new();
                for c in s.chars().chain(std::iter::once(' ')) {
                    if c.is_alphanumeric() || c == '_' || (c == '.' && word.is_empty()) {
                        word.push(c);
                        continue;
                    }
                    text += match word.as_str() {
                        "pi" => "PI",
                        "e" => "E",
                        w => w,
                    };
                    word.clear();
                    text.push(c);
                }
                let ex = exmex::parse::<f64>(&text).map_err(|e| format!("cannot parse `{s}`: {e}"))?;
                let names: Vec<String> = ex.var_names().iter().map(|n| n.to_string()).collect();
                let mut slots = Vec::new();
                for n in &names {
                    match n.as_str() {
                        "x" => slots.push(0),
                        "y" => slots.push(1),
                        "z" => slots.push(2),
                        "t" if with_t => slots.push(3),
                        other if with_t => return Err(format!("unknown variable `{other}` in `{s}` (use x, y, z, t, pi)")),
                        other => return Err(format!("unknown variable `{other}` in `{s}` (use x, y, z, pi)")),
                    }
                }
                let timed = slots.contains(&3);
                Ok((
                    Arc::new(move |p: &[f64], t: f64| {
                        let args: Vec<f64> = slots.iter().map(|&k| if k == 3 { t } else { p.get(k).copied().unwrap_or(0.0) }).collect();
                        ex.eval(&args).unwrap_or(f64::NAN)
                    }),
                    timed,
                ))
            }
        }
    }
}

/// The identifier-like words of an expression.
fn words(s: &str) -> impl Iterator<Item = &str> {
    s.split(|c: char| !(c.is_alphanumeric() || c == '_')).filter(|w| !w.is_empty())
}
