//! The recorder: a run's frame writer, frame schedule and progress bar in one object, fed the
//! simulation after every step.

use std::path::{Path, PathBuf};

use acme_shape::Real;
use acme_sim::Simulation;
use serde::{Deserialize, Serialize};

#[cfg(feature = "progress")]
use crate::Progress;
#[cfg(feature = "png")]
use crate::render::PngOptions;
use crate::{
    Frame, FrameClock, FrameError, FrameFields, FrameFormats, FrameOptions, FrameSchedule,
    FrameSummary, FrameWriter,
};

/// Options of a progress bar (`Progress`, feature `progress`).
///
/// They exist whatever the features, so that a [`RecorderOptions`] reads the same with the bar
/// compiled in or not; without feature `progress` a [`Recorder`] given them draws nothing (the
/// bar is display only, no output is lost).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ProgressOptions {
    /// Never draw, even on a terminal. Default off.
    pub quiet: bool,
}

/// Options of a [`Recorder`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecorderOptions {
    /// When frames are taken.
    pub schedule: FrameSchedule,
    /// The files each frame is written as (default: plain text, and VTK when feature `vtk` is
    /// on).
    pub formats: FrameFormats,
    /// The per-particle fields each frame carries (default: velocity, strain and damage).
    #[serde(default)]
    pub fields: FrameFields,
    /// Replace the frames of an earlier run in the directory (see [`FrameOptions::overwrite`]).
    /// Default off.
    pub overwrite: bool,
    /// Skip fsync before each rename (see [`FrameOptions::no_sync`]). Default off.
    pub no_sync: bool,
    /// Show a progress bar on stderr (drawn only at a terminal and outside CI; needs feature
    /// `progress`, otherwise nothing is drawn). Needs `end_time`. Default `None`.
    pub progress: Option<ProgressOptions>,
    /// The simulated time the run ends at (s), positive and finite: the progress bar's 100 %.
    /// Default `None`.
    pub end_time: Option<Real>,
}

impl RecorderOptions {
    /// Frames on `schedule` in the default formats, no progress bar, an existing run's
    /// frames refused, every file synced.
    #[must_use]
    pub fn new(schedule: FrameSchedule) -> Self {
        Self {
            schedule,
            formats: FrameFormats::default(),
            fields: FrameFields::default(),
            overwrite: false,
            no_sync: false,
            progress: None,
            end_time: None,
        }
    }

    /// Checks the schedule, and the end time and that a progress bar has one.
    ///
    /// # Errors
    /// [`FrameError::BadOption`] naming the field.
    pub fn validate(&self) -> Result<(), FrameError> {
        self.schedule.validate()?;
        if let Some(end) = self.end_time
            && !(end.is_finite() && end > 0.0)
        {
            return Err(FrameError::BadOption {
                field: "RecorderOptions::end_time",
                reason: format!("must be positive and finite, got {end}"),
            });
        }
        if self.progress.is_some() && self.end_time.is_none() {
            return Err(FrameError::BadOption {
                field: "RecorderOptions::end_time",
                reason: "a progress bar needs the run's end time".into(),
            });
        }
        Ok(())
    }
}

/// What a finished [`Recorder`] wrote.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecorderSummary {
    /// What the frame writer wrote (directory, frames, files, `.pvd`, GIF); `None` for a
    /// recorder made [`without_frames`](Recorder::without_frames).
    pub frames: Option<FrameSummary>,
    /// The pictures written with [`Recorder::write_png`], in order.
    pub pictures: Vec<PathBuf>,
}

impl RecorderSummary {
    /// Frames written (0 without frames).
    #[must_use]
    pub fn frames_written(&self) -> u64 {
        self.frames.as_ref().map_or(0, |f| f.frames_written)
    }

    /// The output directory, if frames were written to one.
    #[must_use]
    pub fn dir(&self) -> Option<&Path> {
        self.frames.as_ref().map(|f| f.dir.as_path())
    }
}

/// One line saying what was written: the frame count and directory, the ParaView index and
/// GIF when there are, and the pictures; "wrote no frames" for a run without frames.
impl std::fmt::Display for RecorderSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let Some(frames) = &self.frames else {
            return write!(f, "wrote no frames");
        };
        write!(
            f,
            "wrote {} frames to {}",
            frames.frames_written,
            frames.dir.display()
        )?;
        if let Some(pvd) = &frames.pvd {
            let name = pvd.file_name().unwrap_or_default().to_string_lossy();
            write!(f, " (open {name} in ParaView)")?;
        }
        if let Some(gif) = &frames.gif {
            write!(f, ", {}", gif.display())?;
        }
        for picture in &self.pictures {
            write!(f, " and {}", picture.display())?;
        }
        Ok(())
    }
}

/// Where a [`Recorder`] stands ([`Recorder::state`]): what a run's checkpoint keeps of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecorderState {
    clock: FrameClock,
    writer: Option<crate::FrameWriterState>,
    /// The pictures written, by name in the directory.
    pictures: Vec<String>,
}

/// Records a run: writes a frame whenever the schedule says one is due and keeps the progress
/// bar up to date. Call [`record`](Self::record) once before the first step (the frame at
/// t = 0) and after every step, then [`finish`](Self::finish).
///
/// ```
/// use acme_io::{FrameSchedule, Recorder, RecorderOptions};
/// use acme_core::{Body, LatticeOptions, Material, Scene};
/// use acme_shape::{Dim, RasterOptions, Solid, Sphere, Vector};
/// use acme_sim::{SimConfig, Simulation};
///
/// let material = Material::builder("rubber").density(1100.0).young_modulus(1e7).build()?;
/// let ball = Body::from_solid(
///     &Solid::from_shell(Sphere::new(Vector::ZERO, 0.01)?),
///     &RasterOptions { cells: 4, ..Default::default() },
///     &material,
///     &LatticeOptions::modern(),
/// )?;
/// let mut scene = Scene::with_extents(Dim::Three, (Vector::splat(-0.1), Vector::splat(0.1)))?;
/// scene.insert(ball)?;
/// let mut sim = Simulation::new(scene, SimConfig::modern())?;
///
/// let dir = std::env::temp_dir().join(format!("acme-io-recorder-doc-{}", std::process::id()));
/// let mut options = RecorderOptions::new(FrameSchedule::every_steps(5));
/// options.overwrite = true;
/// let mut recorder = Recorder::create(&dir, options)?;
/// recorder.record(&sim)?; // frame 0, at t = 0
/// for _ in 0..10 {
///     sim.step()?;
///     recorder.record(&sim)?; // frames 1 and 2, at steps 5 and 10
/// }
/// let summary = recorder.finish()?;
/// assert_eq!(summary.frames_written(), 3);
/// assert!(dir.join("frame_000002.txt").exists());
/// # std::fs::remove_dir_all(&dir)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct Recorder {
    /// `None` for a recorder without frames.
    writer: Option<FrameWriter>,
    clock: FrameClock,
    /// The fields of each frame.
    fields: FrameFields,
    /// Whether PNGs of [`Recorder::write_png`] are synced (as the frames).
    #[cfg(feature = "png")]
    sync: bool,
    #[cfg(feature = "progress")]
    progress: Option<Progress>,
    /// The pictures [`Recorder::write_png`] wrote.
    pictures: Vec<PathBuf>,
}

impl Recorder {
    /// A recorder writing a run's frames into `dir` (created if missing; see
    /// [`FrameWriter::create`]).
    ///
    /// # Errors
    /// [`FrameError::BadOption`] for a bad schedule, end time or format option (named);
    /// [`FrameError::FeatureDisabled`] for a format whose feature is off; and the errors of
    /// [`FrameWriter::create`] (a directory holding an earlier run's frames without
    /// `overwrite`, I/O).
    pub fn create(dir: impl AsRef<Path>, options: RecorderOptions) -> Result<Self, FrameError> {
        options.validate()?;
        let writer = FrameWriter::create(
            dir,
            FrameOptions {
                formats: options.formats,
                overwrite: options.overwrite,
                no_sync: options.no_sync,
            },
        )?;
        Self::with_writer(Some(writer), &options)
    }

    /// A recorder that writes no frames (`schedule` and `formats` are not used), only keeps the
    /// progress bar: for a run asked not to write files.
    ///
    /// # Errors
    /// [`FrameError::BadOption`] for a bad schedule or end time (named).
    pub fn without_frames(options: RecorderOptions) -> Result<Self, FrameError> {
        options.validate()?;
        Self::with_writer(None, &options)
    }

    /// Where this recorder stands: its frame clock, its writer's state and the pictures it
    /// wrote. A checkpoint of a run keeps it, and [`resume`](Self::resume) goes on from it.
    #[must_use]
    pub fn state(&self) -> RecorderState {
        RecorderState {
            clock: self.clock.clone(),
            writer: self.writer.as_ref().map(FrameWriter::state),
            pictures: self
                .pictures
                .iter()
                .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
                .collect(),
        }
    }

    /// A recorder for a run resumed from a checkpoint taken at `state`, its frames going on in
    /// `dir` (`None`, or a state without a writer: no frames): the frames up to the checkpoint
    /// stay, later ones are removed, and the next frame is the one the saved run would have
    /// taken next (see [`FrameWriter::resume`]). `options` are the run's own (their
    /// `overwrite` is not used).
    ///
    /// # Errors
    /// As [`create`](Self::create) and [`FrameWriter::resume`].
    pub fn resume(
        dir: Option<&Path>,
        options: RecorderOptions,
        state: RecorderState,
    ) -> Result<Self, FrameError> {
        options.validate()?;
        let writer = match (dir, &state.writer) {
            (Some(dir), Some(ws)) => Some(FrameWriter::resume(
                dir,
                FrameOptions {
                    formats: options.formats,
                    overwrite: false,
                    no_sync: options.no_sync,
                },
                ws,
            )?),
            _ => None,
        };
        let mut recorder = Self::with_writer(writer, &options)?;
        recorder.clock = state.clock;
        if let Some(dir) = recorder.dir().map(Path::to_path_buf) {
            recorder.pictures = state.pictures.iter().map(|n| dir.join(n)).collect();
        }
        Ok(recorder)
    }

    /// [`create`](Self::create) in `dir`, or [`without_frames`](Self::without_frames) when
    /// `dir` is `None` (a run asked to write no files).
    ///
    /// # Errors
    /// As [`create`](Self::create) and [`without_frames`](Self::without_frames).
    pub fn open(dir: Option<&Path>, options: RecorderOptions) -> Result<Self, FrameError> {
        match dir {
            Some(dir) => Self::create(dir, options),
            None => Self::without_frames(options),
        }
    }

    fn with_writer(
        writer: Option<FrameWriter>,
        options: &RecorderOptions,
    ) -> Result<Self, FrameError> {
        #[cfg(feature = "progress")]
        let progress = match (options.progress, options.end_time) {
            (Some(p), Some(end)) => Some(Progress::new(end, p)?),
            _ => None,
        };
        Ok(Self {
            writer,
            clock: options.schedule.clock()?,
            fields: options.fields,
            #[cfg(feature = "png")]
            sync: !options.no_sync,
            #[cfg(feature = "progress")]
            progress,
            pictures: Vec::new(),
        })
    }

    /// Records the simulation's state now (at [`Simulation::steps`] and
    /// [`Simulation::time`]): writes a frame if one is due and updates the progress bar.
    /// Returns the index of the frame written, if any. Calling it twice for one step writes at
    /// most one frame.
    ///
    /// # Errors
    /// The errors of [`FrameWriter::write`]: a non-finite position (naming body and particle;
    /// nothing is written), I/O naming the file.
    pub fn record(&mut self, sim: &Simulation) -> Result<Option<u64>, FrameError> {
        let (step, time) = (sim.steps(), sim.time());
        let mut written = None;
        if let Some(writer) = self.writer.as_mut()
            && let Some(index) = self.clock.poll(step, time)
        {
            writer.write(&Frame::from_simulation_with(sim, index, self.fields))?;
            written = Some(index);
        }
        #[cfg(feature = "progress")]
        if let Some(bar) = self.progress.as_mut() {
            if written.is_some() {
                bar.set_frames_written(self.writer.as_ref().map_or(0, FrameWriter::frames_written));
            }
            bar.update(step, time);
        }
        Ok(written)
    }

    /// The output directory (`None` without frames).
    #[must_use]
    pub fn dir(&self) -> Option<&Path> {
        self.writer.as_ref().map(FrameWriter::dir)
    }

    /// Frames written so far.
    #[must_use]
    pub fn frames_written(&self) -> u64 {
        self.writer.as_ref().map_or(0, FrameWriter::frames_written)
    }

    /// Renders `frame` (for the state now: [`Frame::from_simulation`]) and writes it as a PNG
    /// named `file_name` in the output directory, atomically. Writes nothing without frames.
    /// Returns the file's path.
    ///
    /// Available with feature `png`.
    ///
    /// # Errors
    /// As [`write_png`](crate::write_png).
    #[cfg(feature = "png")]
    pub fn write_png(
        &mut self,
        frame: &Frame,
        file_name: impl AsRef<Path>,
        options: &PngOptions,
    ) -> Result<Option<PathBuf>, FrameError> {
        let Some(dir) = self.dir() else {
            return Ok(None);
        };
        let path = dir.join(file_name);
        crate::writer::write_png_synced(frame, options, &path, self.sync)?;
        self.pictures.push(path.clone());
        Ok(Some(path))
    }

    /// Writes `plot` as `file_name` (`.svg`, or `.png` with feature `png`) in the output
    /// directory, `width` × `height` pixels, atomically; listed among the pictures. Writes
    /// nothing without frames. Returns the file's path.
    ///
    /// Available with feature `plot`.
    ///
    /// # Errors
    /// As [`Plot::write`](crate::Plot::write).
    #[cfg(feature = "plot")]
    pub fn write_plot(
        &mut self,
        plot: &crate::Plot<'_>,
        file_name: impl AsRef<Path>,
        (width, height): (u32, u32),
    ) -> Result<Option<PathBuf>, FrameError> {
        let Some(dir) = self.dir() else {
            return Ok(None);
        };
        let path = dir.join(file_name);
        plot.write(&path, width, height)?;
        self.pictures.push(path.clone());
        Ok(Some(path))
    }

    /// Closes the progress bar (left on screen in its final state) and the frame writer
    /// (completing the GIF, if any), and says what was written.
    ///
    /// # Errors
    /// As [`FrameWriter::finish`].
    pub fn finish(self) -> Result<RecorderSummary, FrameError> {
        #[cfg(feature = "progress")]
        if let Some(bar) = self.progress {
            bar.finish();
        }
        let frames = self.writer.map(FrameWriter::finish).transpose()?;
        Ok(RecorderSummary {
            frames,
            pictures: self.pictures,
        })
    }
}
