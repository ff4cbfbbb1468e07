//! Counting the damage events of a run.

use acme_shape::Real;

use crate::Event;

/// The damage events of a run: feed it each step's events with [`record`](Self::record).
///
/// ```
/// use acme_core::BodyHandle;
/// use acme_sim::Event;
/// use acme_sim::analysis::Tally;
///
/// let body = BodyHandle { index: 0, generation: 0 };
/// let mut tally = Tally::default();
/// tally.record(1e-3, &[Event::Dented { body, springs: 4, step: 10 }]);
/// tally.record(2e-3, &[Event::Fractured { body, spring: 7, particles: [1, 2], step: 20 }]);
/// assert_eq!((tally.dent_events, tally.dented_springs, tally.broken), (1, 4, 1));
/// assert_eq!(tally.first_break, Some(2e-3));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tally {
    /// Springs broken.
    pub broken: usize,
    /// Bodies split into pieces.
    pub splits: usize,
    /// Dent events (one per body and step).
    pub dent_events: usize,
    /// Springs dented, summed over the dent events.
    pub dented_springs: usize,
    /// Simulated time of the first break (s).
    pub first_break: Option<Real>,
}

impl Tally {
    /// Counts `events`, those of the step that ended at `time` (s).
    pub fn record(&mut self, time: Real, events: &[Event]) {
        for e in events {
            match e {
                Event::Fractured { .. } => {
                    self.broken += 1;
                    self.first_break.get_or_insert(time);
                }
                Event::Split { .. } => self.splits += 1,
                Event::Dented { springs, .. } => {
                    self.dent_events += 1;
                    self.dented_springs += springs;
                }
                _ => {}
            }
        }
    }
}
