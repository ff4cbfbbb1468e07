//! The simulation's error type.

use acme_shape::Real;
use thiserror::Error;

/// Everything that can go wrong in acme-sim, naming the field or the body, particle and step.
#[derive(Debug, Error)]
pub enum SimError {
    /// A configuration value is invalid.
    #[error("invalid `{field}`: {reason}")]
    InvalidParameter {
        /// The field, as a dotted path in the configuration.
        field: &'static str,
        /// Why it was rejected.
        reason: String,
    },
    /// A user-fixed timestep is above the explicit integrator's stability bound.
    #[error(
        "fixed timestep {dt:e} s is above the stability bound {bound:e} s (2/ω_max); the run would blow up"
    )]
    UnstableTimestep {
        /// The requested step.
        dt: Real,
        /// The bound 2/ω_max.
        bound: Real,
    },
    /// The instability watchdog stopped the run.
    #[error(
        "instability at step {step} (t = {time:e} s): body `{body}`, particle {particle}: {reason}"
    )]
    Unstable {
        /// The body's name.
        body: String,
        /// The particle's index in that body.
        particle: usize,
        /// The step number.
        step: u64,
        /// Simulated time.
        time: Real,
        /// What was seen (NaN, energy blow-up).
        reason: String,
    },
    /// A contact-detection error.
    #[error(transparent)]
    Collide(#[from] acme_collide::CollideError),
    /// A model error (bodies, materials).
    #[error(transparent)]
    Core(#[from] acme_core::CoreError),
}
