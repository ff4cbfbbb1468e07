//! # acme-io
//!
//! What an acme run writes out: frames, snapshots of the scene saved while a run goes, for
//! animation after it (thesis ch. 6, MODEL.md §10), the progress bar, and a [`Recorder`] that
//! does both from the simulation after every step. The physics crates write no files.
//!
//! ## Features
//!
//! Plain-text frames, fields, schedules, the recorder, atomic writing and [`FrameError`] are
//! always there; the heavy parts are Cargo features, all four on by default:
//!
//! | feature | adds | through |
//! |---|---|---|
//! | `vtk` | VTK frames (`.vtu`, compressed: [`VtkCompression`]) and the ParaView `frames.pvd` index ([`FrameFormats::vtk`]) | base64, flate2, lz4_flex |
//! | `png` | [`render_png`] (particles by body or by a field, [`ColorBy`], with a legend), [`Camera`], [`write_png`], [`write_png_image`], [`Recorder::write_png`], PNG frames and the GIF ([`FrameFormats::png`], [`FrameFormats::gif`]); re-exports `image` | image, font8x8 |
//! | `progress` | [`Progress`], the bar a [`Recorder`] draws for [`RecorderOptions::progress`] | indicatif |
//! | `plot` | [`Plot`], [`Series`], [`Recorder::write_plot`]: quantities against time as SVG (and PNG with `png`); [`ScatterPlot`], [`Points`]: points on linear or logarithmic axes, as SVG | plotters (its SVG backend only) |
//!
//! Items that need a feature say so in their docs ("Available with feature ..."). The option
//! types (formats, [`PngOptions`], [`GifOptions`], [`ProgressOptions`]) exist whatever the
//! features, so code reads the same in every build: a format whose feature is off is refused
//! with [`FrameError::FeatureDisabled`], and a progress bar without its feature draws nothing.
//!
//! ```
//! use acme_io::{Frame, FrameBody, FrameSchedule};
//! use acme_shape::{Dim, Vector};
//!
//! // A frame every 1 ms of simulated time, at most 100 frames.
//! let mut clock = FrameSchedule::every_time(1e-3).with_max_frames(100).clock()?;
//! assert_eq!(clock.poll(0, 0.0), Some(0));
//! assert_eq!(clock.poll(1, 4e-4), None);
//! assert_eq!(clock.poll(3, 1.2e-3), Some(1));
//!
//! let frame = Frame {
//!     index: 1,
//!     step: 3,
//!     time: 1.2e-3,
//!     dim: Dim::Two,
//!     extents: (Vector::new(-1.0, -1.0, 0.0), Vector::new(1.0, 1.0, 0.0)),
//!     bodies: vec![FrameBody::new("disc", [200, 40, 40], vec![Vector::ZERO])],
//! };
//! # #[cfg(feature = "png")] {
//! use acme_io::{PngOptions, render_png};
//! let image = render_png(&frame, &PngOptions { width: 64, height: 64, ..Default::default() })?;
//! assert_eq!(image.get_pixel(32, 32).0, [200, 40, 40]);
//! # }
//! # Ok::<(), acme_io::FrameError>(())
//! ```
//!
//! ## Frames
//!
//! A [`Frame`] is plain data: the scene extents, and per body its name, color, particle count and
//! particle positions (what the thesis stores), plus the frame's index, step and simulated time.
//! It does not depend on the simulation's body type, so anything that can list positions can
//! write frames.
//!
//! ## Key pieces
//! - [`FrameSchedule`] says how often (every n steps or every Δt of simulated time) and how many;
//!   its [`FrameClock`] decides at each step whether a frame is due. Time-based frame k is due at
//!   the first step with t ≥ k·Δt: no drift (k·Δt is never accumulated) and never two frames for
//!   one slot.
//! - [`FrameWriter`] writes each frame as one numbered file per format into one directory:
//!   `frame_000042.txt` (plain), `frame_000042.vtu` (VTK, with the `frames.pvd` index that
//!   ParaView plays as an animation), `frame_000042.png`, and optionally `frames.gif` at the end.
//! - [`render_png`] draws one frame into an image without ParaView; [`Progress`] is the run's
//!   progress bar on stderr.
//! - [`Frame::from_simulation`] takes a frame of a [`Simulation`](acme_sim::Simulation) now;
//!   [`Recorder`] is writer, schedule and progress bar in one: `record(&sim)` after every step.
//!
//! ## Safety of the files
//! Every file is written to a hidden temporary file in the same directory, synced, then renamed
//! over its final name, so a reader (or a crash) never sees half a frame; the `.pvd` index is
//! rewritten the same way after every frame, so it is always a valid file listing only complete
//! frames. [`FrameWriter::create`] refuses a directory that already holds frames unless
//! [`FrameOptions::overwrite`] is set (then the old frame files are removed first, so two runs
//! never mix).
//!
//! ## Fields
//! Besides positions, a frame can carry per particle its velocity (m/s), displacement from the
//! reference configuration (m), the signed largest strain of its springs, its damage (the
//! broken fraction of the springs it was built with) and the virial stress of its springs (Pa):
//! [`FrameFields`] selects them (default velocity, strain and damage; [`RecorderOptions::fields`]),
//! [`ParticleFields`] holds them. docs/frames.md gives each definition.
//!
//! ## The plain format (version 2)
//! Text, one item per line, numbers in Rust's shortest round-trip form (`{:e}`), so reading a
//! frame back gives the same `f64` bits ([`read_plain_frame`]); each body's `columns` line
//! names its particle lines' columns:
//! ```text
//! acme-frame 2
//! index 42
//! step 1000
//! time 1.25e-3
//! dim 3
//! extents -1e-1 -1e-1 -1e-1 1e-1 1e-1 1e-1
//! bodies 1
//! body 0
//! name sphere A
//! color 230 60 40
//! particles 2
//! columns x y z class vx vy vz damage
//! 1e-2 0e0 -3.5e-2 p 1e0 0e0 0e0 0e0
//! 2e-2 0e0 -3.5e-2 i -5e-1 0e0 0e0 2.5e-1
//! end
//! ```
//! `extents` is min x y z then max x y z; `dim` is 2 or 3 (2D frames still write z). Columns:
//! `x y z` (always), `class` (`p` peripheral, `i` interior), `vx vy vz`, `ux uy uz`
//! (displacement), `strain`, `damage`, `sxx syy szz syz sxz sxy` (stress). The name is the rest
//! of its line, verbatim (no line breaks allowed). Version-1 files (`particles N [classes]`, no
//! `columns` line) are still read. docs/frames.md has the full specification.
//!
//! ## Performance
//! Writing is O(particles) per frame. The `.pvd` index is rewritten whole after each frame
//! (O(frames) bytes; 1000 frames is about 100 kB per rewrite). The GIF is encoded frame by
//! frame as the run goes, so memory stays at one small image.

// The docs name feature-gated items; a build without them keeps the text, not the links.
#![cfg_attr(
    not(all(
        feature = "vtk",
        feature = "png",
        feature = "progress",
        feature = "plot"
    )),
    allow(rustdoc::broken_intra_doc_links)
)]

mod atomic;
mod checkpoint;
mod colormap;
mod error;
mod fields;
mod frame;
mod plain;
#[cfg(feature = "plot")]
mod plot;
#[cfg(feature = "progress")]
mod progress;
mod recorder;
mod render;
mod schedule;
#[cfg(feature = "png")]
mod text;
#[cfg(feature = "vtk")]
mod vtk;
mod writer;

pub use checkpoint::{read_checkpoint, write_bytes_atomic, write_checkpoint};
pub use colormap::ColorMap;
pub use error::FrameError;
pub use fields::{FrameFields, ParticleFields, Stress, von_mises};
pub use frame::{Frame, FrameBody};
pub use plain::{format_plain_frame, parse_plain_frame, read_plain_frame, write_plain_frame};
#[cfg(feature = "plot")]
pub use plot::{Plot, Points, ScatterPlot, Series};
#[cfg(feature = "progress")]
pub use progress::Progress;
pub use recorder::{ProgressOptions, Recorder, RecorderOptions, RecorderState, RecorderSummary};
pub use render::{Background, ColorBy, PngOptions, View};
#[cfg(feature = "png")]
pub use render::{Camera, render_png};
pub use schedule::{FrameClock, FrameInterval, FrameSchedule};
pub use writer::{
    FrameFormats, FrameOptions, FrameSummary, FrameWriter, FrameWriterState, GifOptions,
    VtkCompression,
};
#[cfg(feature = "png")]
pub use writer::{write_png, write_png_image};

/// The image crate, whose `RgbImage` [`render_png`] returns.
///
/// Available with feature `png`.
#[cfg(feature = "png")]
pub use image;
