//! The evolving state of the open boundaries in a checkpoint (`open/`): the next free id, the
//! inlet buffer's ids and what crossed each boundary. Zones come from the scene.

use super::{OpenBoundaries, Totals};
use crate::dim::Dim;
use crate::snapshot::Snapshot;

impl<D: Dim> OpenBoundaries<D> {
    /// Put the evolving state into `s`.
    pub fn save(&self, s: &mut Snapshot) {
        s.put_u64("open/next_id", vec![self.next_id]);
        s.put_u64("open/inlet_ids", self.inlet_ids.clone());
        s.put_u64("open/counts", self.totals.iter().flat_map(|t| [t.created, t.removed]).collect());
        s.put_f64("open/mass", 2, self.totals.iter().flat_map(|t| [t.mass_created, t.mass_removed]).collect());
    }

    /// Take the evolving state from `s` (written by [`OpenBoundaries::save`] for the same scene).
    pub fn load(&mut self, s: &Snapshot) -> Result<(), String> {
        self.next_id = *s.u64("open/next_id")?.first().ok_or("checkpoint array 'open/next_id' is empty")?;
        self.inlet_ids = s.u64("open/inlet_ids")?.to_vec();
        let (counts, mass) = (s.u64("open/counts")?, s.f64_n("open/mass", 2 * self.totals.len())?);
        if counts.len() != 2 * self.totals.len() {
            return Err(format!("checkpoint array 'open/counts' has {} values for {} open boundaries", counts.len(), self.totals.len()));
        }
        for (k, t) in self.totals.iter_mut().enumerate() {
            *t = Totals { created: counts[2 * k], removed: counts[2 * k + 1], mass_created: mass[2 * k], mass_removed: mass[2 * k + 1] };
        }
        Ok(())
    }
}
