//! What the impact examples (`dent`, `shatter`, `egg_shell`) share: the run loop that records
//! frames and counts damage events (`acme::sim::analysis::Tally`), and the printed summary
//! lines. Each example includes it
//! with `#[path = "common/mod.rs"] mod common;`.

#![allow(dead_code)]

use std::error::Error;

use acme::io::{Frame, PngOptions, Recorder, View};
use acme::sim::analysis::{Piece, Tally};
use acme::sim::{Simulation, StepReport};

/// Steps `sim` until `end` (s), recording the start and every step, counting damage events,
/// and calling `each` after every step. With `verbose`, prints a line every 100 steps.
pub fn run(
    sim: &mut Simulation,
    end: f64,
    recorder: &mut Recorder,
    verbose: bool,
    mut each: impl FnMut(&Simulation, &StepReport),
) -> Result<Tally, Box<dyn Error>> {
    let mut tally = Tally::default();
    recorder.record(sim)?;
    while sim.time() < end {
        let rep = sim.step()?;
        tally.record(rep.time, &sim.drain_events());
        each(sim, &rep);
        recorder.record(sim)?;
        if verbose && rep.step % 100 == 0 {
            eprintln!(
                "step {} t = {:.3} ms dt = {:.2e} s: {} bodies, {} springs broken, E = {:.4e} J",
                rep.step,
                1e3 * rep.time,
                rep.dt,
                sim.scene().len(),
                tally.broken,
                sim.energy().total()
            );
        }
    }
    Ok(tally)
}

/// The energy line, the energy account (what the dissipative forces and damage took, and the
/// residual no force explains), and a warning when the run gained more than 1 %.
pub fn print_energy(sim: &Simulation) {
    let w = sim.work();
    let (start, end) = (w.start, w.now);
    println!(
        "  energy (kinetic + springs + gravity + contact): {start:.4} J at the start, {end:.4} J at the end"
    );
    println!(
        "  energy account: contact damping {:.4e} J, friction {:.4e} J, springs' dashpots {:.4e} J, \
         damage {:.4e} J, moving walls and holds {:+.4e} J, residual {:+.4e} J ({:+.2} % of the \
         {:.4} J in play)",
        w.contact_damping,
        w.friction,
        w.internal_damping,
        w.damage,
        w.external,
        w.residual(),
        100.0 * w.relative_residual(),
        w.scale
    );
    if end > 1.01 * start {
        println!(
            "  WARNING: the energy rose by {:.1} % during the run: a known gap of fragmenting \
             runs (docs/fracture.md)",
            100.0 * (end / start - 1.0)
        );
    }
}

/// The heaviest eight pieces, one line each, and a count of the rest.
pub fn print_pieces(pieces: &[Piece]) {
    for p in pieces.iter().take(8) {
        println!(
            "    {:<24} {:>8.3} g  {:>5} particles",
            p.name,
            1e3 * p.mass,
            p.particles
        );
    }
    if pieces.len() > 8 {
        let singles = pieces.iter().filter(|p| p.particles == 1).count();
        println!(
            "    ... {} more ({singles} of them single particles)",
            pieces.len() - 8
        );
    }
}

/// Draws `frame` into `name` beside the frames (900 × 600, `view`), closes the recorder and
/// says where everything went; with `--no-frames` writes nothing.
pub fn finish(
    recorder: Recorder,
    frame: &Frame,
    name: &str,
    view: View,
) -> Result<(), Box<dyn Error>> {
    let options = PngOptions {
        width: 900,
        height: 600,
        view,
        ..Default::default()
    };
    let png = recorder.write_png(frame, name, &options)?;
    let summary = recorder.finish()?;
    if let (Some(dir), Some(png)) = (summary.dir(), png) {
        let n = summary.frames_written();
        println!(
            "  wrote {n} frames to {} and {}",
            dir.display(),
            png.display()
        );
    }
    Ok(())
}
