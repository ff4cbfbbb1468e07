//! When frames are taken: every n steps or every Δt of simulated time, up to a count.

use acme_shape::Real;
use serde::{Deserialize, Serialize};

use crate::FrameError;

/// How far apart frames are.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum FrameInterval {
    /// A frame every n steps (n ≥ 1): at steps 0, n, 2n, ...
    Steps(u64),
    /// A frame every Δt seconds of simulated time (Δt > 0, finite): frame k at the first step
    /// with t ≥ k·Δt.
    Time(Real),
}

/// The user's frame settings (thesis ch. 6: the interval and the number of frames).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameSchedule {
    /// The spacing between frames.
    pub every: FrameInterval,
    /// Stop taking frames after this many (`None`: no limit). Must be at least 1 when given.
    pub max_frames: Option<u64>,
}

/// Time-based slots are counted as reached when t is within this fraction of Δt below k·Δt, so
/// that a time accumulated from steps (0.1 + 0.1 + 0.1 ≠ 0.3) does not push a frame one step
/// late. Far below any step size a simulation uses relative to its frame interval.
const SLOT_TOLERANCE: Real = 1e-9;

impl FrameSchedule {
    /// A frame every `n` steps, no limit.
    #[must_use]
    pub fn every_steps(n: u64) -> Self {
        Self {
            every: FrameInterval::Steps(n),
            max_frames: None,
        }
    }

    /// A frame every `dt` seconds of simulated time, no limit.
    #[must_use]
    pub fn every_time(dt: Real) -> Self {
        Self {
            every: FrameInterval::Time(dt),
            max_frames: None,
        }
    }

    /// `frames` frames evenly spread over `end` seconds of simulated time, the first at the
    /// start and the last at `end` (`every_time(end / (frames − 1))`, at most `frames`).
    #[must_use]
    pub fn evenly(end: Real, frames: u64) -> Self {
        Self::every_time(end / frames.saturating_sub(1).max(1) as Real).with_max_frames(frames)
    }

    /// The same schedule, stopping after `n` frames.
    #[must_use]
    pub fn with_max_frames(mut self, n: u64) -> Self {
        self.max_frames = Some(n);
        self
    }

    /// Checks the interval and the count.
    ///
    /// # Errors
    /// [`FrameError::BadOption`] for a zero step interval, a time interval that is not positive
    /// and finite, or `max_frames == Some(0)`.
    pub fn validate(&self) -> Result<(), FrameError> {
        match self.every {
            FrameInterval::Steps(0) => {
                return Err(FrameError::BadOption {
                    field: "FrameSchedule::every",
                    reason: "a step interval must be at least 1".into(),
                });
            }
            FrameInterval::Time(dt) if !(dt.is_finite() && dt > 0.0) => {
                return Err(FrameError::BadOption {
                    field: "FrameSchedule::every",
                    reason: format!("a time interval must be positive and finite, got {dt}"),
                });
            }
            _ => {}
        }
        if self.max_frames == Some(0) {
            return Err(FrameError::BadOption {
                field: "FrameSchedule::max_frames",
                reason: "must be at least 1 (leave it None for no limit)".into(),
            });
        }
        Ok(())
    }

    /// A clock that follows this schedule through a run.
    ///
    /// # Errors
    /// As [`FrameSchedule::validate`].
    pub fn clock(&self) -> Result<FrameClock, FrameError> {
        self.validate()?;
        Ok(FrameClock {
            schedule: *self,
            next_slot: 0,
            taken: 0,
        })
    }

    /// The slot (0, 1, 2, ...) that `(step, time)` has reached: the largest k with step ≥ k·n,
    /// or with t ≥ k·Δt (within [`SLOT_TOLERANCE`]). `None` before slot 0 (negative or NaN time).
    fn slot(&self, step: u64, time: Real) -> Option<u64> {
        match self.every {
            FrameInterval::Steps(n) => Some(step / n.max(1)),
            FrameInterval::Time(dt) => {
                let q = time / dt;
                // Also rejects NaN; a time beyond 2^64 slots saturates, which is harmless.
                if q.is_finite() && q >= -SLOT_TOLERANCE {
                    Some((q + SLOT_TOLERANCE).floor() as u64)
                } else {
                    None
                }
            }
        }
    }
}

/// Follows a [`FrameSchedule`] through a run: ask it after every step whether a frame is due.
/// Serializable, so that a resumed run takes its frames where the saved one would have.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrameClock {
    schedule: FrameSchedule,
    /// The first slot not yet served.
    next_slot: u64,
    /// Frames handed out so far.
    taken: u64,
}

impl FrameClock {
    /// Whether a frame is due at the end of `step`, at simulated time `time`; if so, returns the
    /// frame's index (0, 1, 2, ... without gaps) and counts it as taken.
    ///
    /// A frame is due when a new slot has been reached: slot k at step ≥ k·n, or at t ≥ k·Δt.
    /// When one step passes several slots, one frame is due, not several; later slots then
    /// follow from k·Δt again, so a long run does not drift. After `max_frames`, never.
    pub fn poll(&mut self, step: u64, time: Real) -> Option<u64> {
        if self.is_complete() {
            return None;
        }
        let slot = self.schedule.slot(step, time)?;
        if slot < self.next_slot {
            return None;
        }
        self.next_slot = slot.saturating_add(1);
        let index = self.taken;
        self.taken += 1;
        Some(index)
    }

    /// Frames handed out so far.
    #[must_use]
    pub fn frames_taken(&self) -> u64 {
        self.taken
    }

    /// True once `max_frames` frames have been taken (a run may stop writing then).
    #[must_use]
    pub fn is_complete(&self) -> bool {
        self.schedule.max_frames.is_some_and(|m| self.taken >= m)
    }

    /// The schedule this clock follows.
    #[must_use]
    pub fn schedule(&self) -> &FrameSchedule {
        &self.schedule
    }
}
