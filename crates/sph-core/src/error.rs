//! Errors: bad scenes (exit code 2 in the CLI), unstable runs (exit code 3), output failures.

use thiserror::Error;

/// A scene that cannot be run. The message names the file, the line and the key.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{file}{}: {key}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct SceneError {
    /// Scene file (or `<string>`).
    pub file: String,
    /// 1-based line of the offending key, when known.
    pub line: Option<usize>,
    /// Dotted key path, e.g. `fluid[0].density`.
    pub key: String,
    /// What is wrong.
    pub message: String,
}

/// A run that went unstable: the guard stopped it.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("unstable at step {step} (t = {time:.6e} s): particle {particle} ({set}): {quantity} = {value}{}", hint(.quantity))]
pub struct StepError {
    /// Step number at which the check failed.
    pub step: u64,
    /// Simulated time [s].
    pub time: f64,
    /// Stable id of the offending particle.
    pub particle: u64,
    /// The particle set it belongs to: its fluid, boundary or body (e.g. `air`, `boundary[0]`).
    pub set: String,
    /// Which quantity failed: `position`, `velocity`, `density`, `density_error`, `outside_domain`,
    /// `body` (a non-finite body state), `overlap` (a body passing into a wall or another body).
    pub quantity: String,
    /// Its value, as text.
    pub value: String,
}

fn hint(q: &str) -> &'static str {
    match q {
        "density_error" => " (above simulation.max_density_error: raise the sound speed or lower the CFL factor)",
        "outside_domain" => " (left simulation.domain: a leak through a wall, or the domain is too small)",
        "overlap" => " (the body is passing into a wall or another body: its contact force is too soft for this impact)",
        _ => " (try a smaller simulation.cfl)",
    }
}

/// Anything that can go wrong while running.
#[derive(Debug, Error)]
pub enum Error {
    /// Bad scene.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// Unstable run.
    #[error(transparent)]
    Unstable(#[from] StepError),
    /// Output could not be written.
    #[error("output: {0}")]
    Output(String),
    /// Stopped by the caller (Ctrl-C).
    #[error("interrupted")]
    Interrupted,
}

impl From<hdf5::Error> for Error {
    fn from(e: hdf5::Error) -> Self {
        Error::Output(e.to_string())
    }
}

impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Self {
        Error::Output(e.to_string())
    }
}
