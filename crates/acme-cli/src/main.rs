//! `acme`: the command line of the acme library. It runs RON scene files (docs/scenes.md),
//! says what a scene will cost before running it, resumes a run from a checkpoint, and turns
//! a run's output into pictures and plots. Everything it does goes through the library's
//! public API (the `acme` facade); docs/cli.md is its manual.
//!
//! ```text
//! acme run examples/scenes/two_spheres.ron            # frames, series.csv and a summary in out/two_spheres/
//! acme info examples/scenes/two_spheres.ron           # particles, memory, stable step, estimated run time
//! acme resume out/two_spheres/checkpoint.ckpt         # go on from the last checkpoint
//! acme render out/two_spheres --color speed --gif     # PNGs (and a GIF) from the frames
//! acme plot out/two_spheres                           # energy and contact force against time
//! ```
//!
//! Exit status: 0 on success, 1 on any error (the message names the file and the cause), 2
//! for a command line clap refuses.

mod info;
mod plot;
mod render;
mod run;
mod series;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Colliding deformable objects from scene files.
#[derive(Parser, Debug)]
#[command(name = "acme", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Runs a scene file: frames, a time series (series.csv), checkpoints, and a summary.
    Run(run::RunArgs),
    /// Says what a scene holds and will cost, without running it.
    Info(info::InfoArgs),
    /// Goes on with a run from a checkpoint written by `acme run --checkpoint-every`.
    Resume(run::ResumeArgs),
    /// Draws the frames of a run as PNG pictures (and an animated GIF).
    Render(render::RenderArgs),
    /// Plots a run's energy and contact force against time (with Hertz's curve when the scene
    /// reports an impact).
    Plot(plot::PlotArgs),
}

/// An error of a command: what went wrong, the chain of causes below it.
pub(crate) type CliResult = Result<(), Box<dyn std::error::Error>>;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run::run(args),
        Command::Info(args) => info::info(&args),
        Command::Resume(args) => run::resume(args),
        Command::Render(args) => render::render(&args),
        Command::Plot(args) => plot::plot(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            let mut source = e.source();
            while let Some(cause) = source {
                eprintln!("  caused by: {cause}");
                source = cause.source();
            }
            ExitCode::FAILURE
        }
    }
}

/// The output directory of a scene when none is given: `out/` + the scene file's stem.
pub(crate) fn default_out_dir(scene: &std::path::Path) -> PathBuf {
    let stem = scene
        .file_stem()
        .map_or_else(|| "run".into(), |s| s.to_string_lossy().into_owned());
    PathBuf::from("out").join(stem)
}

/// Sets the number of worker threads of the force loop (0: one per core).
pub(crate) fn set_threads(threads: Option<usize>) -> CliResult {
    if let Some(n) = threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| format!("--threads {n}: {e}"))?;
    }
    Ok(())
}
