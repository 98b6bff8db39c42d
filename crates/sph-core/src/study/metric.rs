//! What a study measures in each run: an error against a reference file, against an analytic
//! solution the case names, or (`self`) against the finest run of the study.

use super::analytic::{Hydrostatic, Poiseuille, TaylorGreen};
use super::quantity::{floor_of, Quantity};
use super::reference::Reference;
use crate::simulation::Simulation;

/// The error measure of a study.
#[derive(Clone, Debug)]
pub enum Metric {
    /// RMS relative deviation from a reference time series (`--reference FILE`).
    Reference(Reference),
    /// Start-up Poiseuille flow, RMS velocity error over the four Morris times / v0.
    Poiseuille,
    /// Taylor-Green vortex, relative error of the kinetic-energy decay rate.
    TaylorGreen,
    /// Hydrostatic tank, largest relative error of the bottom pressure.
    Hydrostatic,
    /// Self-convergence of a quantity's time series against the finest run (20 samples over the run).
    SelfConvergence(Quantity),
}

impl Metric {
    /// The names `--metric` accepts.
    pub const NAMES: &'static str = "reference, poiseuille, taylor_green, hydrostatic, self";

    /// Parse `--metric` (with `--reference` and `--quantity` where they apply).
    pub fn parse(name: &str, reference: Option<&std::path::Path>, quantity: Option<&str>) -> Result<Self, String> {
        let q = quantity.map(str::parse::<Quantity>).transpose()?;
        match name {
            "reference" => {
                let path = reference.ok_or("--metric reference needs --reference FILE")?;
                Ok(Metric::Reference(Reference::read(path)?))
            }
            "poiseuille" => Ok(Metric::Poiseuille),
            "taylor_green" => Ok(Metric::TaylorGreen),
            "hydrostatic" => Ok(Metric::Hydrostatic),
            "self" => Ok(Metric::SelfConvergence(q.unwrap_or(Quantity::KineticEnergy))),
            _ => Err(format!("unknown metric `{name}` ({})", Self::NAMES)),
        }
    }

    /// Short name.
    pub fn name(&self) -> String {
        match self {
            Metric::Reference(r) => format!("reference ({})", r.quantity.name()),
            Metric::Poiseuille => "poiseuille".into(),
            Metric::TaylorGreen => "taylor_green".into(),
            Metric::Hydrostatic => "hydrostatic".into(),
            Metric::SelfConvergence(q) => format!("self ({})", q.name()),
        }
    }

    /// What the error column means, for `study.md`.
    pub fn definition(&self) -> String {
        match self {
            Metric::Reference(r) => format!(
                "RMS of {}/reference - 1 over the {} reference times ({:.4}-{:.4} s)",
                r.quantity.name(),
                r.times.len(),
                r.times[0],
                r.times[r.times.len() - 1]
            ),
            Metric::Poiseuille => "RMS of (u - u_exact)/v0 over fluid particles at t ν/L² = 0.0225, 0.045, 0.1125, 0.225 (Morris et al. 1997 series)".into(),
            Metric::TaylorGreen => "|fitted decay rate of ln KE / (-16π²ν/L²) - 1| over t in [0, L/U]".into(),
            Metric::Hydrostatic => "max |p(0)/(ρgH) - 1| (p(y) least-squares fit in the interior) at the last three half-second marks".into(),
            Metric::SelfConvergence(q) => format!(
                "‖q - q_finest‖/‖q_finest‖ of {} at 20 times, against the finest dx with the same other settings",
                q.name()
            ),
        }
    }

    /// True when the error needs the other runs (self-convergence).
    pub fn is_relative(&self) -> bool {
        matches!(self, Metric::SelfConvergence(_))
    }
}

/// The metric used when none is named: `reference` with a reference file, else the analytic solution
/// the scene file is named after (`poiseuille`, `taylor_green`, `hydrostatic`), else `self`.
pub fn default_name(scene: &std::path::Path, has_reference: bool) -> &'static str {
    if has_reference {
        return "reference";
    }
    let stem = scene.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
    ["poiseuille", "taylor_green", "hydrostatic"].into_iter().find(|m| stem.contains(m)).unwrap_or("self")
}

enum Kind {
    Reference(Quantity),
    Poiseuille(Poiseuille),
    TaylorGreen(TaylorGreen),
    Hydrostatic(Hydrostatic),
    Series(Quantity),
}

/// Records one run's observations at the metric's sample times.
pub struct Observer {
    kind: Kind,
    times: Vec<f64>,
    floor: f64,
    reference: Option<Reference>,
    /// Observed values, one per sample time.
    pub series: Vec<f64>,
}

impl Observer {
    /// Prepare for a freshly built simulation.
    pub fn new(metric: &Metric, sim: &Simulation) -> Result<Self, String> {
        let end = sim.end_time();
        let (kind, times, reference) = match metric {
            Metric::Reference(r) => {
                let times: Vec<f64> = r.times.clone();
                if times[times.len() - 1] > end * (1.0 + 1e-9) {
                    return Err(format!("the reference runs to t = {} s, past the scene's end_time {end} s", times[times.len() - 1]));
                }
                (Kind::Reference(r.quantity), times, Some(r.clone()))
            }
            Metric::Poiseuille => {
                let p = Poiseuille::from_sim(sim)?;
                let t = p.times();
                (Kind::Poiseuille(p), t, None)
            }
            Metric::TaylorGreen => {
                let p = TaylorGreen::from_sim(sim)?;
                let t = p.times();
                (Kind::TaylorGreen(p), t, None)
            }
            Metric::Hydrostatic => {
                let p = Hydrostatic::from_sim(sim)?;
                let t = p.at.clone();
                (Kind::Hydrostatic(p), t, None)
            }
            Metric::SelfConvergence(q) => (Kind::Series(*q), (1..=20).map(|k| end * k as f64 / 20.0).collect(), None),
        };
        Ok(Self { kind, times, floor: floor_of(sim), reference, series: Vec::new() })
    }

    /// Sample times [s], ascending; the run stops at the last one.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Observe the state at the next sample time.
    pub fn observe(&mut self, sim: &Simulation) {
        let v = match &self.kind {
            Kind::Reference(q) | Kind::Series(q) => q.measure(sim, self.floor),
            Kind::Poiseuille(p) => p.observe(&sim.frame()),
            Kind::TaylorGreen(_) => sim.diagnostics().kinetic.ln(),
            Kind::Hydrostatic(h) => h.observe(&sim.frame()),
        };
        self.series.push(v);
    }

    /// The run's error, for metrics that need no other run.
    pub fn error(&self) -> Option<f64> {
        if self.series.len() < self.times.len() {
            return None;
        }
        match &self.kind {
            Kind::Reference(_) => self.reference.as_ref().map(|r| r.error(&self.series)),
            Kind::Poiseuille(_) => Some((self.series.iter().map(|e| e * e).sum::<f64>() / self.series.len() as f64).sqrt()),
            Kind::TaylorGreen(tg) => Some(tg.error(&self.times, &self.series)),
            Kind::Hydrostatic(_) => Some(self.series.iter().fold(0.0, |m: f64, e| m.max(e.abs()))),
            Kind::Series(_) => None,
        }
    }
}
