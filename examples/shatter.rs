//! A ball breaks a brittle plate lying on two supports into pieces.
//!
//! At the default 15 m/s the ball punches through: the plate keeps most of its mass around a
//! hole and the crushed disc under the ball leaves as hundreds of fragments, most of them
//! single particles (cell-sized grit). Fragments that are smaller than one lattice cell meet
//! each other through bumpers only (docs/fracture.md).
//!
//! The plate (10 × 10 × 0.75 cm, E = 2 GPa, fracture energy G_c = 2 J/m², so the breaking
//! strain s0 = √(G_c/(1.8·E·l)) follows from the cell size, docs/fracture.md) rests on two
//! bars; a ball (r = 1.5 cm, E = 5 GPa) hits its centre. Prints the number of pieces and their
//! masses, writes frames (plain text, VTK) and a PNG of the end state under `out/shatter/`.
//! `--help` lists the options.

use std::{error::Error, path::PathBuf, time::Instant};

use acme::prelude::*;
use clap::Parser;

#[path = "setup/shatter.rs"]
mod setup;
use setup::{Shatter, shatter};

/// A ball breaks a brittle plate on two bars; prints the pieces.
#[derive(Parser)]
struct Args {
    /// Lattice cells across the plate (10 cm); the plate is three cells thick.
    #[arg(long, default_value_t = 40)]
    cells: usize,
    /// The ball's speed (m/s).
    #[arg(long, default_value_t = 15.0)]
    speed: f64,
    /// Directory for the frames and the picture.
    #[arg(long, default_value = "out/shatter")]
    out: PathBuf,
    /// Write no files.
    #[arg(long)]
    no_frames: bool,
    /// Print a line every 100 steps (on stderr).
    #[arg(long)]
    verbose: bool,
    /// The plate's fracture energy G_c (J/m²).
    #[arg(long, default_value_t = 2.0)]
    gc: f64,
    /// The simulated time (s).
    #[arg(long, default_value_t = 2.5e-3)]
    time: f64,
}

fn main() -> Result<(), Box<dyn Error>> {
    let args = Args::parse();

    // Set-up: the plate on two bars 1 cm in from its edges, the ball on the same spacing half
    // a cell above it (examples/setup/shatter.rs, the same scene as
    // examples/scenes/shatter.ron).
    let Shatter {
        mut sim,
        plate: hp,
        ball: hb,
        glass,
        thick,
    } = shatter(args.cells, args.speed, args.gc)?;
    let plate = sim.scene().get(hp).ok_or("plate")?;
    let (plate_mass, stencil, l) = (plate.total_mass(), plate.options.stencil, plate.cell_size);
    let s0 = (glass.fracture_strain(stencil, Dim::Three, plate.cell_size)?).unwrap_or(f64::NAN);
    let particles: usize = sim.scene().iter().map(|(_, b)| b.particle_count()).sum();

    // Run: `--time`, 31 evenly spaced frames.
    let end = args.time;
    let mut options = RecorderOptions::new(FrameSchedule::evenly(end, 31));
    options.overwrite = true;
    let mut recorder = Recorder::open((!args.no_frames).then_some(args.out.as_path()), options)?;
    let mut tally = Tally::default();
    let started = Instant::now();
    recorder.record(&sim)?;
    while sim.time() < end {
        let rep = sim.step()?;
        tally.record(rep.time, &sim.drain_events());
        recorder.record(&sim)?;
        if args.verbose && rep.step % 100 == 0 {
            let (bodies, energy) = (sim.scene().len(), sim.energy().total());
            eprintln!(
                "step {} t = {:.3} ms dt = {:.2e} s: {bodies} bodies, {} springs broken, \
                 E = {energy:.4e} J",
                rep.step,
                1e3 * rep.time,
                rep.dt,
                tally.broken
            );
        }
    }
    let wall = started.elapsed().as_secs_f64();

    // Report: the energy, the cracks, the pieces (every body but the ball: the plate's handle
    // is gone once it split).
    let pieces = pieces(&sim, &[hb]);
    let total: f64 = pieces.iter().map(|p| p.mass).sum();
    println!(
        "shatter: ball r = 1.5 cm (E = 5 GPa) at {} m/s onto a brittle plate 10 × 10 × {:.2} cm \
         (E = 2 GPa, G_c = {} J/m², s0 = {s0:.2e}) on two bars",
        args.speed,
        100.0 * thick,
        args.gc
    );
    println!(
        "  cell {:.2} mm, {particles} particles, {} steps, {:.1} ms simulated, {wall:.1} s wall",
        1e3 * l,
        sim.steps(),
        1e3 * sim.time()
    );
    for line in sim.work().to_string().lines() {
        println!("  {line}");
    }
    println!(
        "  {} springs broke (first at {:.3} ms), {} splits; the plate is {} {} (whole plate: {})",
        tally.broken,
        1e3 * tally.first_break.unwrap_or(f64::NAN),
        tally.splits,
        pieces.len(),
        if pieces.len() == 1 { "piece" } else { "pieces" },
        if sim.scene().contains(hp) {
            "intact"
        } else {
            "gone"
        }
    );
    println!(
        "  masses: total {:.2} g of {:.2} g; the largest:",
        1e3 * total,
        1e3 * plate_mass
    );
    if !pieces.is_empty() {
        println!("{}", pieces_table(&pieces, 8));
    }

    // The picture: the end state, seen from above at an angle.
    let view = PngOptions::new(900, 600, View::Oblique);
    recorder.write_png(&Frame::from_simulation(&sim, 0), "shatter.png", &view)?;
    let written = recorder.finish()?;
    if written.dir().is_some() {
        println!("  {written}");
    }
    Ok(())
}
