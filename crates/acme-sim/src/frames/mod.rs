//! Frames: snapshots of the scene saved while a run goes, for animation after it (thesis ch. 6,
//! MODEL.md §10).
//!
//! A [`Frame`] is plain data: the scene extents, and per body its name, color, particle count and
//! particle positions (what the thesis stores), plus the frame's index, step and simulated time.
//! It does not depend on the simulation's body type, so anything that can list positions can
//! write frames.
//!
//! # Key pieces
//! - [`FrameSchedule`] says how often (every n steps or every Δt of simulated time) and how many;
//!   its [`FrameClock`] decides at each step whether a frame is due. Time-based frame k is due at
//!   the first step with t ≥ k·Δt: no drift (k·Δt is never accumulated) and never two frames for
//!   one slot.
//! - [`FrameWriter`] writes each frame as one numbered file per format into one directory:
//!   `frame_000042.txt` (plain), `frame_000042.vtu` (VTK, with the `frames.pvd` index that
//!   ParaView plays as an animation), `frame_000042.png`, and optionally `frames.gif` at the end.
//! - [`render_png`] draws one frame into an image without ParaView; [`Progress`] is the run's
//!   progress bar on stderr.
//!
//! # Safety of the files
//! Every file is written to a hidden temporary file in the same directory, synced, then renamed
//! over its final name, so a reader (or a crash) never sees half a frame; the `.pvd` index is
//! rewritten the same way after every frame, so it is always a valid file listing only complete
//! frames. [`FrameWriter::create`] refuses a directory that already holds frames unless
//! [`FrameOptions::overwrite`] is set (then the old frame files are removed first, so two runs
//! never mix).
//!
//! # The plain format (version 1)
//! Text, one item per line, numbers in Rust's shortest round-trip form (`{:e}`), so reading a
//! frame back gives the same `f64` bits ([`read_plain_frame`]):
//! ```text
//! acme-frame 1
//! index 42
//! step 1000
//! time 1.25e-3
//! dim 3
//! extents -1e-1 -1e-1 -1e-1 1e-1 1e-1 1e-1
//! bodies 1
//! body 0
//! name sphere A
//! color 230 60 40
//! particles 2 classes
//! 1e-2 0e0 -3.5e-2 p
//! 2e-2 0e0 -3.5e-2 i
//! end
//! ```
//! `extents` is min x y z then max x y z; `dim` is 2 or 3 (2D frames still write z); each
//! position line is x y z, followed by `p` (peripheral) or `i` (interior) when the `particles`
//! line says `classes`. The name is the rest of its line, verbatim (no line breaks allowed).
//! docs/frames.md has the full specification.
//!
//! # Performance
//! Writing is O(particles) per frame. The `.pvd` index is rewritten whole after each frame
//! (O(frames) bytes; 1000 frames is about 100 kB per rewrite). The GIF is encoded frame by
//! frame as the run goes, so memory stays at one small image.

mod atomic;
mod error;
mod plain;
mod progress;
mod render;
mod schedule;
mod vtk;
mod writer;

pub use error::FrameError;
pub use plain::{format_plain_frame, parse_plain_frame, read_plain_frame, write_plain_frame};
pub use progress::{Progress, ProgressOptions};
pub use render::{Background, Camera, PngOptions, View, render_png};
pub use schedule::{FrameClock, FrameInterval, FrameSchedule};
pub use writer::{FrameFormats, FrameOptions, FrameSummary, FrameWriter, GifOptions};

use acme_shape::{Dim, Real, Vector};
use serde::{Deserialize, Serialize};

/// One saved frame: the scene at the end of a step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// The frame's number (0, 1, 2, ... in a run), used in its file names.
    pub index: u64,
    /// The simulation step it was taken at.
    pub step: u64,
    /// Simulated time, in seconds.
    pub time: Real,
    /// Planar or spatial scene (a 2D scene is drawn in the xy plane).
    pub dim: Dim,
    /// The scene extents (min corner, max corner), so that the environment's boundaries can be
    /// drawn and every frame of a run is framed alike.
    pub extents: (Vector, Vector),
    /// The bodies, in scene order.
    pub bodies: Vec<FrameBody>,
}

/// One body of a [`Frame`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameBody {
    /// The body's name (no line breaks).
    pub name: String,
    /// Its display color, RGB.
    pub color: [u8; 3],
    /// Every particle's position (the particle count is `positions.len()`).
    pub positions: Vec<Vector>,
    /// Optionally, per particle, whether it is peripheral (on the surface) or interior; when
    /// given, one flag per position.
    pub peripheral: Option<Vec<bool>>,
}

impl FrameBody {
    /// A body with positions only (no particle classes).
    #[must_use]
    pub fn new(name: impl Into<String>, color: [u8; 3], positions: Vec<Vector>) -> Self {
        Self {
            name: name.into(),
            color,
            positions,
            peripheral: None,
        }
    }
}

impl Frame {
    /// The total particle count over all bodies.
    #[must_use]
    pub fn particle_count(&self) -> usize {
        self.bodies.iter().map(|b| b.positions.len()).sum()
    }

    /// Checks what every writer relies on: finite time, finite and ordered extents, finite
    /// positions, one class flag per particle when classes are given, names without line breaks.
    ///
    /// # Errors
    /// [`FrameError::NonFinitePosition`] naming the body and particle, or
    /// [`FrameError::BadFrame`] naming the field.
    pub fn validate(&self) -> Result<(), FrameError> {
        let bad = |field: String, reason: String| FrameError::BadFrame {
            frame: self.index,
            field,
            reason,
        };
        if !self.time.is_finite() {
            return Err(bad("time".into(), format!("{} is not finite", self.time)));
        }
        let (lo, hi) = self.extents;
        if !lo.is_finite() || !hi.is_finite() {
            return Err(bad("extents".into(), format!("({lo}, {hi}) is not finite")));
        }
        if lo.cmpgt(hi).any() {
            return Err(bad(
                "extents".into(),
                format!("min {lo} exceeds max {hi} in some coordinate"),
            ));
        }
        for (b, body) in self.bodies.iter().enumerate() {
            if body.name.contains(['\n', '\r']) {
                return Err(bad(
                    format!("bodies[{b}].name"),
                    "contains a line break".into(),
                ));
            }
            if let Some(flags) = &body.peripheral
                && flags.len() != body.positions.len()
            {
                return Err(bad(
                    format!("bodies[{b}].peripheral"),
                    format!(
                        "{} flags for {} particles",
                        flags.len(),
                        body.positions.len()
                    ),
                ));
            }
            if let Some(p) = body.positions.iter().position(|p| !p.is_finite()) {
                return Err(FrameError::NonFinitePosition {
                    frame: self.index,
                    body_index: b,
                    body: body.name.clone(),
                    particle: p,
                    position: format!("{:?}", body.positions[p]),
                });
            }
        }
        Ok(())
    }
}
