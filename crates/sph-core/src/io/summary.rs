//! What a finished run reports: `run.json`.

/// What a finished run reports (also `run.json`).
#[derive(Clone, Debug, serde::Serialize)]
pub struct RunSummary {
    /// `completed`, `unstable` or `interrupted`.
    pub status: String,
    /// Error message when not completed.
    pub message: Option<String>,
    /// Particles by kind.
    pub n_fluid: usize,
    /// Boundary force particles.
    pub n_boundary: usize,
    /// Wall particles.
    pub n_wall: usize,
    /// Body particles (solid or boundary force particles of rigid bodies).
    pub n_body: usize,
    /// Steps taken in this run.
    pub steps: u64,
    /// Simulated time reached [s].
    pub time: f64,
    /// Wall-clock seconds of the stepping loop.
    pub wall_seconds: f64,
    /// Particles × steps / wall seconds.
    pub particle_steps_per_second: f64,
    /// Rayon threads.
    pub threads: usize,
    /// Frames written.
    pub frames: usize,
    /// Peak resident memory of the process [bytes] (Linux; 0 elsewhere).
    pub peak_rss_bytes: u64,
    /// sph-core version.
    pub version: String,
    /// Largest max |ρ/ρ₀ − 1| over the fluid seen since the simulation was built (every step).
    pub max_density_error: f64,
    /// Warnings about the run's accuracy (e.g. density error above [`DENSITY_WARNING`]); the CLI
    /// prints them to stderr, Python raises them as `RuntimeWarning`s.
    pub warnings: Vec<String>,
    /// Iterations and errors of the pressure solves over the run, means and maxima (`dfsph` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solver: Option<crate::diagnostics::RunStats>,
}

