//! One frame of particle data in id order, as written to and read from `particles.h5`.

/// Particle data of one frame, in id order (row i is particle id i).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// Spatial dimension.
    pub dimension: usize,
    /// Time [s].
    pub time: f64,
    /// Step.
    pub step: u64,
    /// Positions, N × D row-major.
    pub position: Vec<f64>,
    /// Velocities, N × D row-major.
    pub velocity: Vec<f64>,
    /// Densities.
    pub density: Vec<f64>,
    /// Pressures.
    pub pressure: Vec<f64>,
    /// Masses.
    pub mass: Vec<f64>,
    /// Global ids, ascending.
    pub id: Vec<u64>,
    /// Kinds (0 fluid, 1 boundary force particle, 2 wall particle, 3 body particle, 4 solid particle).
    pub kind: Vec<u8>,
    /// Fluid index (fluid and wall particles) or boundary group (boundary particles).
    pub material: Vec<u16>,
    /// Tracer values by name (`[[tracer]]` order), each in id order; empty without tracers.
    pub tracers: Vec<(String, Vec<f64>)>,
}

impl Frame {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.id.len()
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }
    /// The values of tracer `name`, if the frame has it.
    pub fn tracer(&self, name: &str) -> Option<&[f64]> {
        self.tracers.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_slice())
    }
}

