//! What the impact examples (`dent`, `shatter`, `egg_shell`) share: the frame writer, the run
//! loop that writes frames and counts damage events (`acme::sim::analysis::Tally`), and the
//! printed summary lines. Each
//! example includes it with `#[path = "common/mod.rs"] mod common;`.

#![allow(dead_code)]

use std::error::Error;
use std::path::Path;

use acme::sim::analysis::{Piece, Tally};
use acme::sim::frames::{FrameFormats, FrameOptions, FrameSchedule};
use acme::sim::{FrameWriter, Simulation, StepReport};

/// Plain-text and VTK frames under `out` (an earlier run's frames there are replaced), or none.
pub fn frame_writer(out: &Path, enabled: bool) -> Result<Option<FrameWriter>, Box<dyn Error>> {
    if !enabled {
        return Ok(None);
    }
    Ok(Some(FrameWriter::create(
        out,
        FrameOptions {
            formats: FrameFormats {
                plain: true,
                vtk: true,
                png: None,
                gif: None,
            },
            overwrite: true,
            ..Default::default()
        },
    )?))
}

/// Steps `sim` until `end` (s), writing 31 evenly spaced frames, counting damage events, and
/// calling `each` after every step. With `verbose`, prints a line every 100 steps.
pub fn run(
    sim: &mut Simulation,
    end: f64,
    writer: &mut Option<FrameWriter>,
    verbose: bool,
    mut each: impl FnMut(&Simulation, &StepReport),
) -> Result<Tally, Box<dyn Error>> {
    let mut clock = FrameSchedule::every_time(end / 30.0)
        .with_max_frames(31)
        .clock()?;
    let mut tally = Tally::default();
    if let (Some(w), Some(k)) = (writer.as_mut(), clock.poll(0, 0.0)) {
        w.write(&sim.frame(k))?;
    }
    while sim.time() < end {
        let rep = sim.step()?;
        tally.record(rep.time, &sim.drain_events());
        each(sim, &rep);
        if let (Some(w), Some(k)) = (writer.as_mut(), clock.poll(rep.step, rep.time)) {
            w.write(&sim.frame(k))?;
        }
        if verbose && rep.step % 100 == 0 {
            eprintln!(
                "step {} t = {:.3} ms dt = {:.2e} s: {} bodies, {} springs broken, E = {:.4e} J",
                rep.step,
                1e3 * rep.time,
                rep.dt,
                sim.scene().bodies.len(),
                tally.broken,
                sim.energy().total()
            );
        }
    }
    Ok(tally)
}

/// The energy line, and a warning when the run gained more than 1 %.
pub fn print_energy(start: f64, end: f64) {
    println!(
        "  energy (kinetic + springs + gravity): {start:.4} J at the start, {end:.4} J at the end"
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

/// Renders `frame` to `png` (900 × 600, `view`), closes the frame writer and says where
/// everything went; without a writer (`--no-frames`) writes nothing.
pub fn finish(
    writer: Option<FrameWriter>,
    frame: &acme::sim::frames::Frame,
    png: &Path,
    view: acme::sim::frames::View,
) -> Result<(), Box<dyn Error>> {
    let Some(w) = writer else {
        return Ok(());
    };
    let image = acme::sim::frames::render_png(
        frame,
        &acme::sim::frames::PngOptions {
            width: 900,
            height: 600,
            view,
            ..Default::default()
        },
    )?;
    image.save(png)?;
    let summary = w.finish()?;
    println!(
        "  wrote {} frames to {} and {}",
        summary.frames_written,
        summary.dir.display(),
        png.display()
    );
    Ok(())
}
