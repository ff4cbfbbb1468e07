//! Running a built scene one step at a time: edits applied when their time comes, frames
//! recorded, reports gathered; the summary at the end.

use std::collections::VecDeque;
use std::fmt;
use std::path::Path;

use acme_core::BodyHandle;
#[cfg(feature = "png")]
use acme_io::Frame;
use acme_io::{PngOptions, Recorder, RecorderOptions, RecorderSummary};
use acme_shape::Real;
use acme_sim::analysis::{
    HertzReference, ImpactMeasurement, ImpactMeter, Piece, Tally, pieces, pieces_table,
};
use acme_sim::{Event, Simulation, StepReport, WorkAccount};

use crate::Setup;
use crate::build::EndAfter;
use crate::edit::{Due, EditError, Names, ScheduledEdit};
use crate::error::{Cause, SceneError};

/// A report the summary gives, its bodies resolved.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Report {
    /// The impact of bodies `a` and `b` beside Hertz ([`ImpactMeter`]).
    Impact {
        /// One body.
        a: BodyHandle,
        /// The other.
        b: BodyHandle,
        /// The gap between their surfaces at the start (m).
        gap: Real,
        /// Hertz's values.
        hertz: HertzReference,
    },
    /// The energy account.
    Energy,
    /// Springs broken, splits, dents.
    Events,
    /// The bodies at the end, heaviest first, but those excluded.
    Pieces {
        /// Left out.
        excluding: Vec<BodyHandle>,
        /// Listed one by one.
        largest: usize,
    },
}

/// What one report found.
#[derive(Clone, Debug, PartialEq)]
pub enum ReportOutcome {
    /// An impact and its Hertz reference.
    Impact {
        /// The measurement.
        measured: ImpactMeasurement,
        /// Hertz's values.
        hertz: HertzReference,
    },
    /// The energy account at the end.
    Energy(WorkAccount),
    /// The damage events of the run.
    Events(Tally),
    /// The pieces at the end and how many to list.
    Pieces {
        /// Heaviest first.
        pieces: Vec<Piece>,
        /// Listed one by one.
        largest: usize,
    },
}

/// A scene running: call [`step`](Self::step) until [`is_done`](Self::is_done), then
/// [`finish`](Self::finish).
///
/// ```
/// use acme_scene::{Run, SceneFile};
///
/// let text = r#"Scene(
///     materials: [(name: "rubber", density: 1100, young_modulus: 1e7)],
///     bodies: [
///         (name: "a", material: "rubber", shape: Sphere(centre: (-0.011, 0, 0), radius: 0.01),
///          resolution: Cells(5), velocity: (1, 0, 0)),
///         (name: "b", material: "rubber", shape: Sphere(centre: (0.011, 0, 0), radius: 0.01),
///          resolution: Cells(5)),
///     ],
///     end: 2e-4,
///     report: [Energy],
///     edits: [(time: 1e-4, action: Delete(body: "b"))],
/// )"#;
/// let setup = SceneFile::from_str(text, "doc.ron")?.build()?;
/// let mut run = Run::new(setup, None, false)?;
/// while !run.is_done() {
///     run.step()?;
/// }
/// assert_eq!(run.simulation().scene().len(), 1);
/// let summary = run.finish()?;
/// assert!(summary.to_string().contains("energy account"));
/// # Ok::<(), acme_scene::SceneError>(())
/// ```
pub struct Run {
    sim: Simulation,
    names: Names,
    end: Real,
    /// When the contact between bodies ended, and how long after it the run stops.
    watch: ContactWatch,
    recorder: Recorder,
    /// The recorder's options (a resumed run's recorder is opened again with them).
    options: RecorderOptions,
    pictures: Vec<(String, PngOptions)>,
    reports: Vec<Report>,
    /// One meter per impact report, by its index in `reports`.
    meters: Vec<(usize, ImpactMeter)>,
    tally: Tally,
    /// The timed edits to come, in order of time.
    edits: VecDeque<ScheduledEdit>,
    /// The triggered edits still waiting for their condition, in file order.
    triggered: Vec<ScheduledEdit>,
    /// The end measured from an edit, until that edit is applied.
    end_after: Option<EndAfter>,
    events: Vec<Event>,
    file: String,
    description: Option<String>,
    particles: usize,
}

impl Run {
    /// Starts the run of `setup`: applies the edits due at t = 0, opens the frames in
    /// `out_dir` (none when `None` or when the scene asks for none; `overwrite` replaces an
    /// earlier run's frames there) and records the first frame.
    ///
    /// # Errors
    /// [`SceneError::Run`] when the frames cannot be opened or written, or an impact meter
    /// refuses its bodies; [`SceneError::Edit`] for an edit due at the start that fails.
    pub fn new(setup: Setup, out_dir: Option<&Path>, overwrite: bool) -> Result<Self, SceneError> {
        let Setup {
            simulation,
            names,
            end_time,
            stop_after_contact,
            frames,
            reports,
            edits,
            end_after,
            description,
            file,
            accuracy: _,
        } = setup;
        let (triggered, timed): (Vec<ScheduledEdit>, Vec<ScheduledEdit>) = edits
            .into_iter()
            .partition(|e| matches!(e.due, Due::When(_)));
        let (options, pictures, dir) = match frames {
            Some(f) => (f.options, f.pictures, out_dir),
            None => (placeholder_options(end_time), Vec::new(), None),
        };
        let mut options = options;
        options.overwrite = overwrite;
        let recorder = Recorder::open(dir, options);
        options.overwrite = false;
        let mut run = Self {
            sim: simulation,
            names,
            end: end_time,
            watch: ContactWatch::new(stop_after_contact),
            recorder: match recorder {
                Ok(r) => r,
                Err(e) => {
                    return Err(SceneError::Run {
                        file,
                        path: "frames".into(),
                        time: 0.0,
                        step: 0,
                        source: Box::new(e.into()),
                    });
                }
            },
            options,
            pictures,
            reports,
            meters: Vec::new(),
            tally: Tally::default(),
            edits: timed.into(),
            triggered,
            end_after,
            events: Vec::new(),
            file,
            description,
            particles: 0,
        };
        run.apply_due_edits()?;
        for (i, r) in run.reports.iter().enumerate() {
            if let Report::Impact { a, b, gap, .. } = r {
                let meter = ImpactMeter::new(&run.sim, *a, *b, *gap);
                let meter = meter.map_err(|e| run.fail(format!("report[{i}]"), e))?;
                run.meters.push((i, meter));
            }
        }
        run.particles = count_particles(&run.sim);
        run.recorder
            .record(&run.sim)
            .map_err(|e| run.fail("frames", e))?;
        Ok(run)
    }

    fn fail(&self, path: impl Into<String>, cause: impl Into<Cause>) -> SceneError {
        SceneError::Run {
            file: self.file.clone(),
            path: path.into(),
            time: self.sim.time(),
            step: self.sim.steps(),
            source: Box::new(cause.into()),
        }
    }

    /// Applies every timed edit whose time has come, then every triggered edit whose
    /// condition holds (all conditions read the state before any of them is applied).
    fn apply_due_edits(&mut self) -> Result<(), SceneError> {
        while self
            .edits
            .front()
            .is_some_and(|e| matches!(e.due, Due::At(t) if t <= self.sim.time()))
        {
            let Some(e) = self.edits.pop_front() else {
                break;
            };
            self.apply(e)?;
        }
        if self.triggered.is_empty() {
            return Ok(());
        }
        let holds: Vec<bool> = self
            .triggered
            .iter()
            .map(|e| matches!(e.due, Due::When(w) if w.holds(&self.sim)))
            .collect();
        if !holds.contains(&true) {
            return Ok(());
        }
        let mut waiting = Vec::with_capacity(self.triggered.len());
        for (e, due) in std::mem::take(&mut self.triggered).into_iter().zip(holds) {
            if due {
                self.apply(e)?;
            } else {
                waiting.push(e);
            }
        }
        self.triggered = waiting;
        Ok(())
    }

    /// Applies one edit now; an edit that `end_after` names sets the end.
    fn apply(&mut self, e: ScheduledEdit) -> Result<(), SceneError> {
        let time = self.sim.time();
        let error = |reason: String, this: &Self| SceneError::Edit {
            file: this.file.clone(),
            path: e.path.clone(),
            time,
            reason,
        };
        match e.edit.apply(&mut self.sim, &mut self.names) {
            Ok(()) => {}
            Err(EditError::Name(reason) | EditError::Placement(reason)) => {
                return Err(error(reason, self));
            }
            Err(EditError::Refused(cause)) => return Err(self.fail(e.path, cause)),
        }
        if let Some(after) = &self.end_after
            && e.name.as_deref() == Some(after.edit.as_str())
        {
            self.end = self.end.min(time + after.time);
            self.end_after = None;
        }
        Ok(())
    }

    /// One step: the edits due applied first, then the step, the meters, the event tally
    /// and the frame if one is due.
    ///
    /// # Errors
    /// [`SceneError::Run`] for a step the simulation refuses (naming why, e.g. an unstable
    /// run), a frame that cannot be written or a meter whose body is gone;
    /// [`SceneError::Edit`] for an edit that cannot be applied.
    pub fn step(&mut self) -> Result<StepReport, SceneError> {
        self.apply_due_edits()?;
        let report = self.sim.step().map_err(|e| self.fail("step", e))?;
        self.watch.observe(&report);
        for k in 0..self.meters.len() {
            let (i, meter) = &mut self.meters[k];
            let i = *i;
            if let Err(e) = meter.observe(&self.sim, &report) {
                return Err(self.fail(format!("report[{i}]"), e));
            }
        }
        self.events = self.sim.drain_events();
        self.tally.record(report.time, &self.events);
        self.recorder
            .record(&self.sim)
            .map_err(|e| self.fail("frames", e))?;
        Ok(report)
    }

    /// The run's whole state as bytes, to go on later with [`Run::restore`]: the simulation's
    /// checkpoint ([`Simulation::save`], bit-exact), the edits still to come, the names, the
    /// reports with their meters and tally, and where the frames stand (so a resumed run
    /// writes the frames the saved one would have written next, with the same numbers).
    ///
    /// # Errors
    /// [`SceneError::Run`] (`checkpoint`) when the simulation cannot be saved (a closure
    /// path, which scene files never make).
    pub fn save(&self) -> Result<Vec<u8>, SceneError> {
        let sim = self.sim.save().map_err(|e| self.fail("checkpoint", e))?;
        let saved = SavedRun {
            format: RUN_FORMAT,
            sim,
            names: self.names.clone(),
            end: self.end,
            watch: self.watch,
            options: self.options,
            recorder: self.recorder.state(),
            pictures: self.pictures.clone(),
            reports: self.reports.clone(),
            meters: self.meters.clone(),
            tally: self.tally,
            edits: self.edits.iter().cloned().collect(),
            triggered: self.triggered.clone(),
            end_after: self.end_after.clone(),
            events: self.events.clone(),
            file: self.file.clone(),
            description: self.description.clone(),
            particles: self.particles,
        };
        postcard::to_stdvec(&saved).map_err(|e| {
            self.fail(
                "checkpoint",
                acme_sim::CheckpointError::Unsavable {
                    reason: e.to_string(),
                },
            )
        })
    }

    /// A run from the bytes of [`Run::save`], its frames going on in `out_dir` (where the
    /// saved run wrote them; `None` for none): stepped to its end it gives what the saved run
    /// would have given, frames and reports alike. Frames the saved run wrote after it was
    /// saved are replaced.
    ///
    /// ```
    /// use acme_scene::{Run, SceneFile};
    ///
    /// let text = r#"Scene(
    ///     materials: [(name: "rubber", density: 1100, young_modulus: 1e7)],
    ///     bodies: [
    ///         (name: "a", material: "rubber", shape: Circle(centre: (-0.011, 0), radius: 0.01),
    ///          resolution: Cells(6), velocity: (1, 0, 0)),
    ///         (name: "b", material: "rubber", shape: Circle(centre: (0.011, 0), radius: 0.01),
    ///          resolution: Cells(6)),
    ///     ],
    ///     end: 3e-4,
    ///     report: [Energy],
    /// )"#;
    /// let scene = SceneFile::from_str(text, "doc.ron")?;
    /// let mut straight = Run::new(scene.build()?, None, false)?;
    /// let mut first = Run::new(scene.build()?, None, false)?;
    /// for _ in 0..20 {
    ///     straight.step()?;
    ///     first.step()?;
    /// }
    /// let mut resumed = Run::restore(&first.save()?, None)?;
    /// while !straight.is_done() {
    ///     straight.step()?;
    ///     resumed.step()?;
    /// }
    /// assert!(resumed.is_done());
    /// assert_eq!(resumed.finish()?.to_string(), straight.finish()?.to_string());
    /// # Ok::<(), acme_scene::SceneError>(())
    /// ```
    ///
    /// # Errors
    /// [`SceneError::Checkpoint`] for bytes that are not a run's checkpoint, of another
    /// format, or whose simulation checkpoint is refused (truncated, corrupted, inconsistent);
    /// [`SceneError::Run`] (`frames`) when the frames cannot be opened again.
    pub fn restore(bytes: &[u8], out_dir: Option<&Path>) -> Result<Self, SceneError> {
        let bad = |reason: String| SceneError::Checkpoint { reason };
        // The format first: another format's state need not decode as this one's.
        let (format, _) = postcard::take_from_bytes::<u32>(bytes)
            .map_err(|e| bad(format!("does not decode: {e}")))?;
        if format != RUN_FORMAT {
            return Err(bad(format!(
                "run checkpoint format {format}, this build reads {RUN_FORMAT}"
            )));
        }
        let saved: SavedRun =
            postcard::from_bytes(bytes).map_err(|e| bad(format!("does not decode: {e}")))?;
        let sim = Simulation::restore(&saved.sim).map_err(|e| bad(e.to_string()))?;
        let recorder = Recorder::resume(out_dir, saved.options, saved.recorder);
        let recorder = recorder.map_err(|e| SceneError::Run {
            file: saved.file.clone(),
            path: "frames".into(),
            time: sim.time(),
            step: sim.steps(),
            source: Box::new(e.into()),
        })?;
        Ok(Self {
            sim,
            names: saved.names,
            end: saved.end,
            watch: saved.watch,
            recorder,
            options: saved.options,
            pictures: saved.pictures,
            reports: saved.reports,
            meters: saved.meters,
            tally: saved.tally,
            edits: saved.edits.into(),
            triggered: saved.triggered,
            end_after: saved.end_after,
            events: saved.events,
            file: saved.file,
            description: saved.description,
            particles: saved.particles,
        })
    }

    /// Sets the end time (s): a resumed run may go further, or stop sooner, than it was going
    /// to. Not checked here: a time already passed ends the run at the next
    /// [`is_done`](Self::is_done).
    pub fn set_end_time(&mut self, end: Real) {
        self.end = end;
    }

    /// True once the simulated time has reached the end time, or the scene's
    /// `stop_after_contact` has passed since the contact between bodies ended.
    #[must_use]
    pub fn is_done(&self) -> bool {
        self.sim.time() >= self.end || self.watch.stopped
    }

    /// The time the run is now known to end at (s): the end time, or, once the contact
    /// between bodies has ended under the scene's `stop_after_contact`, that long after the
    /// contact's end if that is sooner (a contact that starts again puts it back to the end
    /// time until it ends). A progress bar's ETA uses it.
    #[must_use]
    pub fn expected_end(&self) -> Real {
        match (self.watch.delay, self.watch.ended) {
            (Some(delay), Some(ended)) => (ended + delay).min(self.end),
            _ => self.end,
        }
    }

    /// The simulation (to draw progress, write a checkpoint, look at the bodies).
    #[must_use]
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// The end time (s).
    #[must_use]
    pub fn end_time(&self) -> Real {
        self.end
    }

    /// The bodies and obstacles by name (bodies added by edits included).
    #[must_use]
    pub fn names(&self) -> &Names {
        &self.names
    }

    /// The events of the last step.
    #[must_use]
    pub fn last_events(&self) -> &[Event] {
        &self.events
    }

    /// The edits still to come (timed, and triggered ones still waiting for their condition).
    #[must_use]
    pub fn pending_edits(&self) -> usize {
        self.edits.len() + self.triggered.len()
    }

    /// Writes the pictures of the state now (needs feature `png`).
    fn write_pictures(&mut self) -> Result<(), SceneError> {
        #[cfg(feature = "png")]
        for (file, options) in std::mem::take(&mut self.pictures) {
            let frame = Frame::from_simulation(&self.sim, 0);
            self.recorder
                .write_png(&frame, &file, &options)
                .map_err(|e| self.fail("frames.pictures", e))?;
        }
        #[cfg(not(feature = "png"))]
        if !self.pictures.is_empty() && self.recorder.dir().is_some() {
            return Err(self.fail(
                "frames.pictures",
                acme_io::FrameError::FeatureDisabled {
                    field: "frames.pictures",
                    feature: "png",
                },
            ));
        }
        Ok(())
    }

    /// Ends the run: writes the pictures of the end state, closes the frames and gathers the
    /// reports.
    ///
    /// # Errors
    /// [`SceneError::Run`] when a picture or the frames cannot be written, or an impact's body
    /// is gone.
    pub fn finish(mut self) -> Result<RunSummary, SceneError> {
        self.write_pictures()?;
        let mut outcomes = Vec::with_capacity(self.reports.len());
        for (i, r) in self.reports.iter().enumerate() {
            outcomes.push(match r {
                Report::Impact { hertz, .. } => {
                    let meter = self
                        .meters
                        .iter()
                        .find(|(k, _)| *k == i)
                        .map(|(_, m)| m.finish(&self.sim));
                    match meter {
                        Some(Ok(measured)) => ReportOutcome::Impact {
                            measured,
                            hertz: *hertz,
                        },
                        Some(Err(e)) => return Err(self.fail(format!("report[{i}]"), e)),
                        None => continue,
                    }
                }
                Report::Energy => ReportOutcome::Energy(self.sim.work()),
                Report::Events => ReportOutcome::Events(self.tally),
                Report::Pieces { excluding, largest } => ReportOutcome::Pieces {
                    pieces: pieces(&self.sim, excluding),
                    largest: *largest,
                },
            });
        }
        let Self {
            sim,
            recorder,
            file,
            description,
            particles,
            ..
        } = self;
        let written = match recorder.finish() {
            Ok(w) => w,
            Err(e) => {
                return Err(SceneError::Run {
                    file,
                    path: "frames".into(),
                    time: sim.time(),
                    step: sim.steps(),
                    source: Box::new(e.into()),
                });
            }
        };
        Ok(RunSummary {
            title: description.unwrap_or(file),
            bodies: sim.scene().len(),
            particles,
            steps: sim.steps(),
            time: sim.time(),
            reports: outcomes,
            written,
        })
    }
}

/// Options for a recorder that writes nothing (a scene without frames).
/// The format of [`Run::save`]'s bytes (the simulation's checkpoint inside has its own).
/// Format 2 added the contact watch (`stop_after_contact`); format 3 the bodies' built springs
/// (in the bodies that edits add: the simulation's checkpoint, format 2, has its own); format 4
/// triggered edits, placed obstacles and `end_after`; format 5 the springs' damage
/// (`Springs::damage`) in the bodies that edits add.
const RUN_FORMAT: u32 = 5;

/// Watches the contact force between bodies for `stop_after_contact`: the run stops at the
/// first step more than `delay` after the last step with a contact force.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
struct ContactWatch {
    /// `stop_after_contact` (s); `None`: the watch never stops the run.
    delay: Option<Real>,
    /// A contact force has been seen.
    touched: bool,
    /// The time of the first step without a contact force since the last one with it.
    ended: Option<Real>,
    /// The delay has passed since the contact ended.
    stopped: bool,
}

impl ContactWatch {
    fn new(delay: Option<Real>) -> Self {
        Self {
            delay,
            touched: false,
            ended: None,
            stopped: false,
        }
    }

    fn observe(&mut self, report: &StepReport) {
        if report.contact_force > 0.0 {
            self.touched = true;
            self.ended = None;
        } else if self.touched && self.ended.is_none() {
            self.ended = Some(report.time);
        }
        if let (Some(delay), Some(ended)) = (self.delay, self.ended) {
            self.stopped |= report.time > ended + delay;
        }
    }
}

/// A run's state: [`Run`]'s fields, the simulation as its checkpoint.
#[derive(serde::Serialize, serde::Deserialize)]
struct SavedRun {
    format: u32,
    sim: Vec<u8>,
    names: Names,
    end: Real,
    watch: ContactWatch,
    options: RecorderOptions,
    recorder: acme_io::RecorderState,
    pictures: Vec<(String, PngOptions)>,
    reports: Vec<Report>,
    meters: Vec<(usize, ImpactMeter)>,
    tally: Tally,
    edits: Vec<ScheduledEdit>,
    triggered: Vec<ScheduledEdit>,
    end_after: Option<EndAfter>,
    events: Vec<Event>,
    file: String,
    description: Option<String>,
    particles: usize,
}

fn placeholder_options(end: Real) -> RecorderOptions {
    let mut o = RecorderOptions::new(acme_io::FrameSchedule::every_steps(1));
    o.end_time = Some(end);
    o
}

fn count_particles(sim: &Simulation) -> usize {
    sim.scene().iter().map(|(_, b)| b.particle_count()).sum()
}

/// What a run did and found: counts, the reports, the files written. Its `Display` prints
/// them, the reports with the library's own tables (the lines the matching example prints).
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// The scene's description, or its file's name.
    pub title: String,
    /// Bodies at the end.
    pub bodies: usize,
    /// Particles at the start.
    pub particles: usize,
    /// Steps done.
    pub steps: u64,
    /// Simulated time at the end (s).
    pub time: Real,
    /// What each report found, in the scene's order.
    pub reports: Vec<ReportOutcome>,
    /// The frames and pictures written.
    pub written: RecorderSummary,
}

impl fmt::Display for RunSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}", self.title)?;
        write!(
            f,
            "  {} particles, {} steps, {:.3} ms simulated, {} {} at the end",
            self.particles,
            self.steps,
            1e3 * self.time,
            self.bodies,
            if self.bodies == 1 { "body" } else { "bodies" }
        )?;
        for r in &self.reports {
            writeln!(f)?;
            match r {
                ReportOutcome::Impact { measured, hertz } => {
                    write!(f, "{}", measured.table(hertz))?;
                }
                ReportOutcome::Energy(work) => {
                    let text = work.to_string();
                    let mut lines = text.lines().peekable();
                    while let Some(line) = lines.next() {
                        write!(f, "  {line}")?;
                        if lines.peek().is_some() {
                            writeln!(f)?;
                        }
                    }
                }
                ReportOutcome::Events(t) => write!(
                    f,
                    "  {} springs broke{}, {} splits, {} dent events ({} spring dents)",
                    t.broken,
                    t.first_break
                        .map_or_else(String::new, |t0| format!(" (first at {:.3} ms)", 1e3 * t0)),
                    t.splits,
                    t.dent_events,
                    t.dented_springs
                )?,
                ReportOutcome::Pieces { pieces, largest } => {
                    let total: Real = pieces.iter().map(|p| p.mass).sum();
                    write!(
                        f,
                        "  {} {}, {:.3} g in all; the largest:",
                        pieces.len(),
                        if pieces.len() == 1 { "piece" } else { "pieces" },
                        1e3 * total
                    )?;
                    if !pieces.is_empty() {
                        write!(f, "\n{}", pieces_table(pieces, *largest))?;
                    }
                }
            }
        }
        if self.written.dir().is_some() {
            write!(f, "\n  {}", self.written)?;
        }
        Ok(())
    }
}
