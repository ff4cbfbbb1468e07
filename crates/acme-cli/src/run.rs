//! `acme run` and `acme resume`: a scene stepped to its end with a progress bar, its frames,
//! its time series and its checkpoints written to the output directory, and a summary.

use std::path::{Path, PathBuf};
use std::time::Instant;

use acme::io::{Progress, ProgressOptions};
use acme::scene::{ReportOutcome, Run, SceneFile};

use crate::CliResult;
use crate::series::{Row, SeriesWriter};

/// `acme run`.
#[derive(clap::Args, Debug)]
pub(crate) struct RunArgs {
    /// The scene file (RON, docs/scenes.md).
    scene: PathBuf,
    /// Where frames, series.csv and checkpoints go (default: out/ + the scene file's stem).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Stop at this simulated time (s) instead of the scene's `end`.
    #[arg(long, value_name = "T")]
    until: Option<f64>,
    /// Worker threads of the force loop (default: one per core).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Replace the output of an earlier run in the output directory.
    #[arg(long)]
    overwrite: bool,
    /// Write no frames (the series, checkpoints and the summary still are).
    #[arg(long)]
    no_frames: bool,
    /// Write the whole state to OUT/checkpoint.ckpt every N steps (`acme resume` goes on
    /// from it).
    #[arg(long, value_name = "N")]
    checkpoint_every: Option<u64>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// `acme resume`.
#[derive(clap::Args, Debug)]
pub(crate) struct ResumeArgs {
    /// A checkpoint written by `acme run --checkpoint-every` (OUT/checkpoint.ckpt).
    checkpoint: PathBuf,
    /// Stop at this simulated time (s) instead of where the run was going.
    #[arg(long, value_name = "T")]
    until: Option<f64>,
    /// Worker threads of the force loop (default: one per core).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Write a checkpoint every N steps (default: as the run did).
    #[arg(long, value_name = "N")]
    checkpoint_every: Option<u64>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// The checkpoint's file name in a run's output directory.
pub(crate) const CHECKPOINT: &str = "checkpoint.ckpt";

pub(crate) fn run(args: RunArgs) -> CliResult {
    crate::set_threads(args.threads)?;
    if args.checkpoint_every == Some(0) {
        return Err("--checkpoint-every must be at least 1 step".into());
    }
    let scene = SceneFile::from_path(&args.scene)?;
    let mut setup = scene.build()?;
    if let Some(t) = args.until {
        if !(t.is_finite() && t > 0.0) {
            return Err(format!("--until {t}: the end time must be positive and finite").into());
        }
        setup.end_time = t;
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| crate::default_out_dir(&args.scene));
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let series = SeriesWriter::create(&out, args.overwrite)?;
    let frames = (!args.no_frames).then_some(out.as_path());
    let run = Run::new(setup, frames, args.overwrite)?;
    let checkpoints = args
        .checkpoint_every
        .map(|every| Checkpoints::new(&out, every, &args.scene));
    drive(run, series, checkpoints, args.quiet, &out)
}

pub(crate) fn resume(args: ResumeArgs) -> CliResult {
    crate::set_threads(args.threads)?;
    let saved = crate::run::read_run_checkpoint(&args.checkpoint)?;
    let out = args
        .checkpoint
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let mut run = Run::restore(&saved.run, Some(&out))?;
    if let Some(t) = args.until {
        if !(t.is_finite() && t > run.simulation().time()) {
            return Err(format!(
                "--until {t}: the end time must be finite and after the checkpoint's {:e} s",
                run.simulation().time()
            )
            .into());
        }
        run.set_end_time(t);
    }
    let series = SeriesWriter::resume(&out, run.simulation().steps())?;
    let every = args.checkpoint_every.or(saved.every);
    if every == Some(0) {
        return Err("--checkpoint-every must be at least 1 step".into());
    }
    let checkpoints = every.map(|every| Checkpoints::new(&out, every, &saved.scene));
    eprintln!(
        "resuming {} at step {}, t = {:e} s",
        saved.scene.display(),
        run.simulation().steps(),
        run.simulation().time()
    );
    drive(run, series, checkpoints, args.quiet, &out)
}

/// Steps `run` to its end: the series row and the progress bar every step, a checkpoint
/// when due, then the summary.
fn drive(
    mut run: Run,
    mut series: SeriesWriter,
    mut checkpoints: Option<Checkpoints>,
    quiet: bool,
    out: &Path,
) -> CliResult {
    let started = Instant::now();
    let first_step = run.simulation().steps();
    let mut progress = Progress::new(run.expected_end(), ProgressOptions { quiet })?;
    while !run.is_done() {
        let report = run.step()?;
        series.push(Row::of(run.simulation(), &report))?;
        // With `stop_after_contact`, the end comes sooner once the contact has ended.
        progress.set_end_time(run.expected_end());
        progress.update(report.step, report.time);
        if let Some(c) = &mut checkpoints {
            c.maybe_write(&run, &mut series)?;
        }
    }
    progress.finish();
    series.flush()?;
    let steps = run.simulation().steps() - first_step;
    let summary = run.finish()?;
    let wall = started.elapsed().as_secs_f64();
    println!("{summary}");
    for r in &summary.reports {
        if let ReportOutcome::Impact { measured, hertz } = r {
            crate::plot::write_impact(
                out,
                &crate::plot::ImpactReference {
                    hertz: *hertz,
                    contact_start: measured.contact_start,
                },
            )?;
        }
    }
    for plot in crate::plot::write_plots(out, "svg", (900, 560))? {
        println!("plot: {}", plot.display());
    }
    println!(
        "wall time {wall:.2} s for {steps} steps ({:.0} steps/s)",
        steps as f64 / wall.max(1e-9)
    );
    println!("series: {}", series.path().display());
    if let Some(path) = checkpoints.as_ref().and_then(|c| c.last.as_ref()) {
        println!("checkpoint: {} (acme resume {0})", path.display());
    }
    println!("output: {}", out.display());
    Ok(())
}

/// Checkpoints every `every` steps, written atomically over `OUT/checkpoint.ckpt`.
struct Checkpoints {
    path: PathBuf,
    every: u64,
    scene: PathBuf,
    last: Option<PathBuf>,
}

impl Checkpoints {
    fn new(out: &Path, every: u64, scene: &Path) -> Self {
        Self {
            path: out.join(CHECKPOINT),
            every,
            scene: scene.to_path_buf(),
            last: None,
        }
    }

    fn maybe_write(&mut self, run: &Run, series: &mut SeriesWriter) -> CliResult {
        if !run.simulation().steps().is_multiple_of(self.every) {
            return Ok(());
        }
        // The series up to this step is on disk before the checkpoint that resumes after it.
        series.flush()?;
        write_run_checkpoint(&self.path, run, &self.scene, Some(self.every))?;
        self.last = Some(self.path.clone());
        Ok(())
    }
}

/// What `acme resume` reads: the scene file's path (for messages), the checkpoint interval and
/// the run's whole state ([`Run::save`]).
pub(crate) struct RunCheckpoint {
    pub scene: PathBuf,
    pub every: Option<u64>,
    pub run: Vec<u8>,
}

/// The first line of a run checkpoint; the run's bytes follow the header lines.
const RUN_MAGIC: &str = "acme-run-checkpoint 1";

fn write_run_checkpoint(path: &Path, run: &Run, scene: &Path, every: Option<u64>) -> CliResult {
    let state = run.save()?;
    let mut bytes = format!(
        "{RUN_MAGIC}\nscene {}\nevery {}\n\n",
        scene.display(),
        every.map_or_else(|| "none".into(), |n| n.to_string())
    )
    .into_bytes();
    bytes.extend_from_slice(&state);
    acme::io::write_bytes_atomic(path, &bytes, true)?;
    Ok(())
}

pub(crate) fn read_run_checkpoint(path: &Path) -> Result<RunCheckpoint, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let bad = |why: &str| format!("{}: not an acme run checkpoint: {why}", path.display());
    let end = bytes
        .windows(2)
        .position(|w| w == b"\n\n")
        .ok_or_else(|| bad("no header"))?;
    let header = std::str::from_utf8(&bytes[..end]).map_err(|_| bad("the header is not text"))?;
    let mut lines = header.lines();
    if lines.next() != Some(RUN_MAGIC) {
        return Err(bad(&format!("the first line is not `{RUN_MAGIC}`")));
    }
    let scene = lines
        .next()
        .and_then(|l| l.strip_prefix("scene "))
        .ok_or_else(|| bad("no `scene` line"))?;
    let every = match lines.next().and_then(|l| l.strip_prefix("every ")) {
        Some("none") => None,
        Some(n) => Some(n.parse().map_err(|_| bad("a bad `every` line"))?),
        None => return Err(bad("no `every` line")),
    };
    Ok(RunCheckpoint {
        scene: PathBuf::from(scene),
        every,
        run: bytes[end + 2..].to_vec(),
    })
}
