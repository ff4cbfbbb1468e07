//! The one error type of acme-io.

use std::path::{Path, PathBuf};

/// Everything that can go wrong while scheduling, writing, reading or rendering frames, or
/// recording a run.
///
/// Variants that only a feature can produce exist only with that feature; the enum is
/// `#[non_exhaustive]`, so a `match` written without a feature still compiles with it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FrameError {
    /// A file or directory could not be created, written, renamed, synced or read.
    #[error("frame I/O on {path}: {source}")]
    Io {
        /// The file or directory the operation was on.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The output directory already holds frames of an earlier run and `overwrite` is off.
    #[error(
        "{dir} already holds {count} frame file(s) of an earlier run (e.g. {example}); \
         choose another directory or set FrameOptions::overwrite"
    )]
    ExistingFrames {
        /// The output directory.
        dir: PathBuf,
        /// How many frame files were found.
        count: usize,
        /// The name of one of them.
        example: String,
    },
    /// A particle position (or the frame's time or extents) is NaN or infinite: such a frame is
    /// never written, because it would hide an instability.
    #[error(
        "frame {frame}: body {body_index} ({body:?}) particle {particle} has a non-finite \
         position {position}"
    )]
    NonFinitePosition {
        /// The frame's index.
        frame: u64,
        /// The body's position in `Frame::bodies`.
        body_index: usize,
        /// The body's name.
        body: String,
        /// The particle's index in the body.
        particle: usize,
        /// The offending position, as written by `{:?}`.
        position: String,
    },
    /// A frame's content is inconsistent (names the field and the reason).
    #[error("frame {frame}: bad {field}: {reason}")]
    BadFrame {
        /// The frame's index.
        frame: u64,
        /// The offending field, e.g. `bodies[1].peripheral`.
        field: String,
        /// Why it is rejected.
        reason: String,
    },
    /// An option is out of range (names the field and the reason).
    #[error("bad frame option {field}: {reason}")]
    BadOption {
        /// The offending option, e.g. `PngOptions::width`.
        field: &'static str,
        /// Why it is rejected.
        reason: String,
    },
    /// A frame was given to the writer with an index not above the last one written, which would
    /// overwrite a frame of this run.
    #[error("frame index {index} is not above the last written index {last}")]
    IndexNotIncreasing {
        /// The index given.
        index: u64,
        /// The last index written by this writer.
        last: u64,
    },
    /// A plain frame file (or string) does not follow the format.
    #[error("plain frame{}: line {line}: {reason}", at_path(.path.as_deref()))]
    Parse {
        /// The file read, if it came from a file.
        path: Option<PathBuf>,
        /// 1-based line number.
        line: usize,
        /// What was expected.
        reason: String,
    },
    /// Output was asked for that this build of acme-io does not include: turn the named Cargo
    /// feature on (or the format off).
    #[error("{field} needs acme-io's Cargo feature `{feature}`, which this build does not enable")]
    FeatureDisabled {
        /// The option that asked for it, e.g. `FrameFormats::vtk`.
        field: &'static str,
        /// The feature it needs (`vtk`, `png`).
        feature: &'static str,
    },
    /// A checkpoint could not be saved or read: the simulation holds what cannot be saved, or
    /// the file is not a checkpoint, of another version, truncated, corrupted or inconsistent.
    #[error("checkpoint {path}: {source}")]
    Checkpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// What acme-sim found.
        #[source]
        source: acme_sim::CheckpointError,
    },
    /// The VTU file could not be encoded (its compressor failed).
    ///
    /// Available with feature `vtk`.
    #[cfg(feature = "vtk")]
    #[error("VTK output for {path}: {message}")]
    Vtk {
        /// The file being written.
        path: PathBuf,
        /// The compressor's message.
        message: String,
    },
    /// The image crate could not encode a PNG or GIF.
    ///
    /// Available with feature `png`.
    #[cfg(feature = "png")]
    #[error("image encoding for {path}: {source}")]
    Image {
        /// The file being written.
        path: PathBuf,
        /// The image crate's error.
        #[source]
        source: image::ImageError,
    },
    /// The data of a plot are unusable (names the series and the reason).
    ///
    /// Available with feature `plot`.
    #[cfg(feature = "plot")]
    #[error("plot series {series:?}: {reason}")]
    BadPlotData {
        /// The series' label (empty for the plot as a whole).
        series: String,
        /// What is wrong.
        reason: String,
    },
    /// plotters could not draw a plot.
    ///
    /// Available with feature `plot`.
    #[cfg(feature = "plot")]
    #[error("plot: {message}")]
    Plot {
        /// plotters' message.
        message: String,
    },
    /// A progress-bar template was rejected by indicatif.
    ///
    /// Available with feature `progress`.
    #[cfg(feature = "progress")]
    #[error("progress bar template: {0}")]
    ProgressTemplate(String),
}

fn at_path(path: Option<&Path>) -> String {
    path.map(|p| format!(" {}", p.display()))
        .unwrap_or_default()
}

impl FrameError {
    /// An I/O error on `path`.
    pub(crate) fn io(path: &Path, source: std::io::Error) -> Self {
        FrameError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
