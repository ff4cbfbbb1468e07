//! The one error type of acme-validate.

use std::path::PathBuf;

use acme_shape::Real;
use thiserror::Error;

/// Everything that can stop a validation case or the runner.
///
/// A case that cannot run becomes a FAIL line whose note is this error's message; the runner
/// itself stops on a bad command line or a docs file it cannot write.
#[derive(Debug, Error)]
pub enum ValidateError {
    /// A setup value is invalid.
    #[error("invalid `{field}`: {reason}")]
    InvalidParameter {
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// A shape could not be built or rasterised.
    #[error(transparent)]
    Shape(#[from] acme_shape::ShapeError),
    /// A body, material, scene or static solve failed.
    #[error(transparent)]
    Core(#[from] acme_core::CoreError),
    /// The simulation stopped.
    #[error(transparent)]
    Sim(#[from] acme_sim::SimError),
    /// A scene file of the examples did not parse or build.
    #[error(transparent)]
    Scene(#[from] Box<acme_scene::SceneError>),
    /// A reference or a measurement of acme-sim's analysis module failed.
    #[error(transparent)]
    Analysis(#[from] acme_sim::AnalysisError),
    /// Two bodies never touched, or never separated, before the time limit.
    #[error(
        "no complete contact by t = {time:e} s ({steps} steps): never touched or never separated"
    )]
    NoContact {
        /// Simulated time reached (s).
        time: Real,
        /// Steps done.
        steps: u64,
    },
    /// A case ran but what it measures did not happen (a body vanished, a pulse never reached
    /// its probe, nothing broke): the message says what.
    #[error("{0}")]
    Measurement(String),
    /// The runner's command line is wrong.
    #[error("{0}")]
    Usage(String),
    /// The runner could not write its docs file.
    #[error("writing {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

impl From<&str> for ValidateError {
    fn from(what: &str) -> Self {
        ValidateError::Measurement(what.into())
    }
}

impl From<String> for ValidateError {
    fn from(what: String) -> Self {
        ValidateError::Measurement(what)
    }
}

/// A case's result or the error that stopped it.
pub type Fallible<T> = Result<T, ValidateError>;
