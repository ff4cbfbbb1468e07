//! A hollow egg dropped onto the ground cracks into pieces.
//!
//! The shell is a solid of two NURBS eggs, an outer one (equatorial radius 2 cm, the upper
//! half 1.3 times as tall) and an inner one 3 mm smaller all round, so the cookie cutter fills
//! only the space between them (MODEL.md §2). E = 5 GPa, ρ = 2000 kg/m³, fracture energy
//! G_c = 15 J/m² (the breaking strain follows from the cell size, docs/fracture.md). It starts
//! just above the ground (a stone slab on a half-space) with the speed of a fall from
//! `--height`. Prints the cracks and the pieces, writes frames (plain text, VTK) and a PNG of
//! the end state under `out/egg_shell/`. `--help` lists the options.
//!
//! The default, 24 cells across, runs in about 6 s; the energy falls 0.289 → 0.271 J (the
//! cracks take 0.015 J; the account's residual is −1.2 %). `--cells 40` (9445 particles,
//! ~70 s) falls 0.288 → 0.267 J.

use std::{error::Error, path::PathBuf, time::Instant};

use acme::prelude::*;
use clap::Parser;

#[path = "setup/egg_shell.rs"]
mod setup;
use setup::{EggShell, egg_shell};

/// A hollow egg falls onto the ground and cracks; prints the cracks and the pieces.
#[derive(Parser)]
struct Args {
    /// Lattice cells along the egg's height (its largest extent).
    #[arg(long, default_value_t = 24)]
    cells: usize,
    /// The height it falls from (m): it starts at the ground with the speed of that fall.
    #[arg(long, default_value_t = 1.0)]
    height: f64,
    /// Directory for the frames and the picture.
    #[arg(long, default_value = "out/egg_shell")]
    out: PathBuf,
    /// Write no files.
    #[arg(long)]
    no_frames: bool,
    /// Print a line every 100 steps (on stderr).
    #[arg(long)]
    verbose: bool,
}

fn main() -> Result<(), Box<dyn Error>> {
    let args = Args::parse();

    // Set-up: the shell between two eggs above a slab on the ground, falling
    // (examples/setup/egg_shell.rs, the same scene as examples/scenes/egg_shell.ron).
    let EggShell {
        mut sim,
        egg: he,
        slab: hs,
        material: egg,
        speed: v,
    } = egg_shell(args.cells, args.height)?;
    let body = sim.scene().get(he).ok_or("egg")?;
    let (particles, mass, l) = (body.particle_count(), body.total_mass(), body.cell_size);
    let s0 = (egg.fracture_strain(body.options.stencil, Dim::Three, l)?).unwrap_or(f64::NAN);
    let slab_particles = sim.scene().get(hs).ok_or("slab")?.particle_count();

    // Run: 1.5 ms, 31 evenly spaced frames.
    let end = 1.5e-3;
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
    let wall_s = started.elapsed().as_secs_f64();

    // Report: the energy, the cracks, the pieces (every body but the slab).
    let pieces = pieces(&sim, &[hs]);
    let total: f64 = pieces.iter().map(|p| p.mass).sum();
    println!(
        "egg_shell: hollow NURBS egg (r = 2 cm, wall 3 mm, E = 5 GPa, G_c = 15 J/m², s0 = {s0:.2e}) \
         dropped from {} m ({v:.2} m/s) onto the ground",
        args.height
    );
    println!(
        "  cell {:.2} mm, {particles} particles ({:.2} g) and a slab of {slab_particles} on the \
         ground, {} steps, {:.2} ms simulated, {wall_s:.1} s wall",
        1e3 * l,
        1e3 * mass,
        sim.steps(),
        1e3 * sim.time()
    );
    for line in sim.work().to_string().lines() {
        println!("  {line}");
    }
    println!(
        "  {} springs broke (first at {:.3} ms), {} splits: {} {}, {} the whole egg",
        tally.broken,
        1e3 * tally.first_break.unwrap_or(f64::NAN),
        tally.splits,
        pieces.len(),
        if pieces.len() == 1 { "piece" } else { "pieces" },
        if sim.scene().contains(he) {
            "still"
        } else {
            "none is"
        }
    );
    let (mut momentum, mut lowest) = (Vector::ZERO, f64::INFINITY);
    for (_, b) in sim.scene().iter().filter(|(h, _)| *h != hs) {
        momentum += b.momentum();
        lowest = b.particles.position.iter().fold(lowest, |m, x| m.min(x.z));
    }
    println!(
        "  the shell's centre of mass moves at {:+.2} m/s vertically; its lowest particle is at \
         z = {:.2} mm",
        momentum.z / total,
        1e3 * lowest
    );
    println!("  masses: total {:.3} g; the largest:", 1e3 * total);
    if !pieces.is_empty() {
        println!("{}", pieces_table(&pieces, 8));
    }

    // The picture: the end state, seen from the side.
    let view = PngOptions::new(900, 600, View::Xz);
    recorder.write_png(&Frame::from_simulation(&sim, 0), "egg_shell.png", &view)?;
    let written = recorder.finish()?;
    if written.dir().is_some() {
        println!("  {written}");
    }
    Ok(())
}
