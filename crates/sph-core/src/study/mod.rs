//! Speed-accuracy studies: run a scene once per combination of varied keys, measure each run's
//! cost (particles, steps, CPU and wall seconds, peak memory) and error ([`metric`]), and find the
//! Pareto front and the observed order of convergence with dx ([`convergence`]). `sph study` and
//! `validation/studies/run.sh` drive it; [`report`] and [`plot`] write `study.csv`, `study.md` and
//! `study.png`.

pub mod analytic;
pub mod convergence;
pub mod metric;
pub mod pareto;
pub mod plot;
pub mod quantity;
pub mod reference;
pub mod report;
mod run;

pub use metric::Metric;
pub use run::{Event, Plan, RunRow, Study};

/// One varied key: `KEY=V1,V2,...` (a value `none` removes the key from the scene, e.g. to run
/// without `simulation.density_diffusion`).
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Dotted scene key, e.g. `simulation.dx`.
    pub key: String,
    /// Values as TOML literals.
    pub values: Vec<String>,
}

impl std::str::FromStr for Axis {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (key, vals) = s.split_once('=').ok_or_else(|| format!("--vary `{s}`: expected KEY=V1,V2,..."))?;
        let key = key.trim().to_string();
        if key.is_empty() || key.contains(char::is_whitespace) {
            return Err(format!("--vary `{s}`: missing or malformed key"));
        }
        let values: Vec<String> = vals.split(',').map(|v| v.trim().to_string()).collect();
        if values.iter().any(|v| v.is_empty()) {
            return Err(format!("--vary `{s}`: empty value (write KEY=V1,V2,...)"));
        }
        Ok(Axis { key, values })
    }
}

/// Every combination of the axes' values (cartesian product, first axis slowest).
pub fn combinations(axes: &[Axis]) -> Vec<Vec<(String, String)>> {
    let mut out: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for a in axes {
        out = out
            .into_iter()
            .flat_map(|c| {
                a.values.iter().map(move |v| {
                    let mut c = c.clone();
                    c.push((a.key.clone(), v.clone()));
                    c
                })
            })
            .collect();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_and_multiply() {
        let a: Axis = "simulation.dx=0.01, 0.005".parse().unwrap();
        assert_eq!(a.values, vec!["0.01", "0.005"]);
        let b: Axis = "simulation.kernel=\"wendland_c2\",\"gaussian\",\"cubic_spline\"".parse().unwrap();
        let c = combinations(&[a, b]);
        assert_eq!(c.len(), 6);
        assert_eq!(c[1], vec![("simulation.dx".into(), "0.01".into()), ("simulation.kernel".into(), "\"gaussian\"".into())]);
        for bad in ["simulation.dx", "=1,2", "simulation.dx=1,,2", "simulation.dx="] {
            assert!(bad.parse::<Axis>().is_err(), "{bad}");
        }
    }
}
