//! Measuring a run: Hertz's reference for an impact, a meter that measures one, and summaries
//! of a fracturing run.
//!
//! - [`accuracy`]: the grid from an accuracy target, from the error laws the accuracy sweep
//!   measured ([`ErrorModel::resolution_for`](accuracy::ErrorModel::resolution_for)).
//! - [`hertz`]: Hertz's contact time, peak force, largest approach and contact radius for two
//!   elastic spheres or a sphere on a rigid half-space, and the force–time curve F(t).
//! - [`impact`]: [`ImpactMeter`] measures the same quantities, and the coefficient of
//!   restitution, for two bodies of a [`Simulation`](crate::Simulation), step by step.
//! - [`pieces()`] and [`Tally`]: what a fracturing run leaves (the bodies, heaviest first, with
//!   their share of the mass) and the damage events it saw.
//!
//! ```
//! use acme_sim::analysis::{ElasticSphere, HertzReference};
//!
//! // The rubber spheres of VALIDATION.md §1.2 meeting at 1 m/s.
//! let rubber = ElasticSphere { radius: 0.05, young_modulus: 10e6, poisson: 0.25, density: 1100.0 };
//! let hertz = HertzReference::identical_spheres(&rubber, 1.0)?;
//! assert!((hertz.contact_duration - 7.430e-3).abs() < 1e-6);
//! assert!((hertz.peak_force - 142.6).abs() < 0.1);
//! # Ok::<(), acme_sim::analysis::AnalysisError>(())
//! ```

use acme_core::BodyHandle;
use acme_shape::Real;
use thiserror::Error;

pub mod accuracy;
pub mod hertz;
pub mod impact;
pub mod pieces;
pub mod tally;

pub use hertz::{ElasticSphere, HertzReference};
pub use impact::{ImpactErrors, ImpactMeasurement, ImpactMeter, ImpactTable};
pub use pieces::{Piece, PiecesTable, pieces, pieces_table};
pub use tally::Tally;

/// What can stop a measurement or a reference computation.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AnalysisError {
    /// An input value is invalid.
    #[error("invalid `{field}`: {reason}")]
    InvalidParameter {
        /// The input, as a dotted path (`a.radius`, `speed`, `gap`).
        field: &'static str,
        /// Why it was rejected.
        reason: String,
    },
    /// A body the meter follows is not in the scene (removed, or split into pieces).
    #[error("body `{role}` ({handle:?}) is not in the scene")]
    NoBody {
        /// Which of the meter's bodies: `a` or `b`.
        role: &'static str,
        /// Its handle.
        handle: BodyHandle,
    },
    /// The two bodies do not approach each other at the start, so there is no impact speed to
    /// measure the restitution against.
    #[error(
        "the bodies do not approach each other at the start (closing speed {closing_speed} m/s)"
    )]
    NotApproaching {
        /// The closing speed of the centres of mass along their line (m/s).
        closing_speed: Real,
    },
}

/// `x`, unless it is not positive and finite.
pub(crate) fn positive(field: &'static str, x: Real) -> Result<Real, AnalysisError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(AnalysisError::InvalidParameter {
            field,
            reason: format!("must be positive and finite, got {x}"),
        })
    }
}
