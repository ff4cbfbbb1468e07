//! What can go wrong with a scene file, each error naming where: the file, the line and column
//! when known, and the field path of the entry (`bodies[1].shape.radius`).

use std::fmt;
use std::path::PathBuf;

use acme_collide::CollideError;
use acme_core::CoreError;
use acme_io::FrameError;
use acme_shape::{Real, ShapeError};
use acme_sim::{AnalysisError, SimError};

/// A place in a scene file: its name, and the line and column (1-based) when known.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The file's name as given (its path, or the name passed to
    /// [`SceneFile::from_str`](crate::SceneFile::from_str)).
    pub file: String,
    /// Line and column, 1-based; `None` when the place could not be found in the text.
    pub position: Option<(usize, usize)>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.position {
            Some((line, column)) => write!(f, "{}:{line}:{column}", self.file),
            None => f.write_str(&self.file),
        }
    }
}

/// What the acme API said when it refused a scene entry (or a step of a run).
#[derive(Debug, thiserror::Error)]
pub enum Cause {
    /// A shape was refused (acme-shape).
    #[error(transparent)]
    Shape(#[from] ShapeError),
    /// A material, a body or the scene was refused (acme-core).
    #[error(transparent)]
    Core(#[from] CoreError),
    /// An obstacle was refused (acme-collide).
    #[error(transparent)]
    Collide(#[from] CollideError),
    /// The configuration, a hold or a step was refused (acme-sim).
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A report could not be made (acme-sim's analysis).
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// Frames could not be written (acme-io).
    #[error(transparent)]
    Frames(#[from] FrameError),
    /// A mesh file could not be read.
    #[error("{0}")]
    MeshFile(String),
    /// A run could not be saved (acme-sim's checkpoint).
    #[error(transparent)]
    Checkpoint(#[from] acme_sim::CheckpointError),
}

/// An error of a scene file: reading, parsing, building or running it.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{}: cannot read the scene file: {source}", file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The text is not a scene document: bad syntax, an unknown or missing field, a value of
    /// the wrong type. The message says what was expected.
    #[error("{at}: {path}: {message}")]
    Parse {
        /// Where.
        at: Location,
        /// The field path (`.` for the document itself).
        path: String,
        /// What was wrong and what was expected.
        message: String,
    },
    /// An entry that parses but does not fit the rest of the scene (an unknown material, two
    /// resolutions, a shape of the wrong dimension, ...).
    #[error("{at}: {path}: {reason}")]
    Invalid {
        /// Where.
        at: Location,
        /// The field path.
        path: String,
        /// What was wrong and what was expected.
        reason: String,
    },
    /// The acme API refused an entry.
    #[error("{at}: {path}: {source}")]
    Build {
        /// Where.
        at: Location,
        /// The field path of the entry.
        path: String,
        /// What the API said.
        source: Box<Cause>,
    },
    /// A run stopped: a step, an edit, a report or the frames failed.
    #[error("{file}: {path}: at t = {time:e} s (step {step}): {source}")]
    Run {
        /// The scene file's name.
        file: String,
        /// What failed: `step`, `frames`, `report[i]`, `edits[i]`.
        path: String,
        /// Simulated time (s).
        time: Real,
        /// Steps done.
        step: u64,
        /// What the API said.
        source: Box<Cause>,
    },
    /// A run's checkpoint ([`Run::restore`](crate::Run::restore)) is not one, is of another
    /// format, or holds a simulation checkpoint that is refused.
    #[error("run checkpoint: {reason}")]
    Checkpoint {
        /// What is wrong with it.
        reason: String,
    },
    /// An edit could not be applied when its time came (its body is gone, its name is
    /// ambiguous, ...).
    #[error("{file}: {path}: at t = {time:e} s: {reason}")]
    Edit {
        /// The scene file's name.
        file: String,
        /// The edit's field path (`edits[2]`).
        path: String,
        /// Simulated time (s).
        time: Real,
        /// Why.
        reason: String,
    },
}
