//! Scalar quantities a run produces, which a reference file or a self-convergence study compares.

use crate::simulation::Simulation;

/// A measured scalar of the current state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Surge front [m]: the largest x of fluid particles within 2 dx of the lowest fluid particle
    /// at t = 0 (splash above the floor is ignored), as in `tests/dam_break.rs`.
    Front,
    /// Σ ½ m |v|² over fluid particles [J] (per metre in 2D).
    KineticEnergy,
    /// Largest fluid speed [m/s].
    MaxSpeed,
    /// Pressure [Pa] at the scene's first `[[probe]]` (0 while no fluid is within reach of it).
    ProbePressure,
}

impl std::str::FromStr for Quantity {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "front" => Ok(Quantity::Front),
            "kinetic_energy" => Ok(Quantity::KineticEnergy),
            "max_speed" => Ok(Quantity::MaxSpeed),
            "probe_pressure" => Ok(Quantity::ProbePressure),
            _ => Err(format!("unknown quantity `{s}` (front, kinetic_energy, max_speed, probe_pressure)")),
        }
    }
}

impl Quantity {
    /// Scene-independent name.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Front => "front",
            Quantity::KineticEnergy => "kinetic_energy",
            Quantity::MaxSpeed => "max_speed",
            Quantity::ProbePressure => "probe_pressure",
        }
    }

    /// Measure on `sim`; `floor` is the floor height for [`Quantity::Front`].
    pub fn measure(self, sim: &Simulation, floor: f64) -> f64 {
        match self {
            Quantity::Front => {
                let f = sim.frame();
                let d = f.dimension;
                let band = floor + 2.0 * sim.scene.simulation.dx;
                (0..f.len())
                    .filter(|&i| f.kind[i] == 0 && f.position[i * d + d - 1] < band)
                    .map(|i| f.position[i * d])
                    .fold(f64::MIN, f64::max)
            }
            Quantity::KineticEnergy => sim.diagnostics().kinetic,
            Quantity::MaxSpeed => sim.diagnostics().max_speed,
            Quantity::ProbePressure => sim.sample_probes().first().and_then(|p| p.pressure).unwrap_or(0.0),
        }
    }
}

/// The lowest fluid coordinate along the last axis (the floor for [`Quantity::Front`]).
pub fn floor_of(sim: &Simulation) -> f64 {
    let f = sim.frame();
    let d = f.dimension;
    (0..f.len()).filter(|&i| f.kind[i] == 0).map(|i| f.position[i * d + d - 1]).fold(f64::MAX, f64::min)
}
