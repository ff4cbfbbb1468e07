//! A hard ball strikes a soft, ductile plate lying on the ground and leaves a permanent dent.
//!
//! The plate (8 × 8 × 2 cm, E = 200 MPa, σ_y = 2 MPa, so ε_y = 1 %) dents with the modern
//! elastic–perfectly-plastic return map (docs/fracture.md); the ball (r = 1.5 cm, E = 2 GPa)
//! never dents. Prints the dent events, the ball's rebound and the dent's depth, writes frames
//! (plain text, VTK) and a PNG of the end state under `out/dent/`. `--help` lists the options.

use std::{error::Error, path::PathBuf, time::Instant};

use acme::prelude::*;
use clap::Parser;

#[path = "setup/dent.rs"]
mod setup;
use setup::{Dent, dent};

/// A hard ball dents a soft plate on the ground; prints the dent and the rebound.
#[derive(Parser)]
struct Args {
    /// Lattice cells across the plate (8 cm).
    #[arg(long, default_value_t = 36)]
    cells: usize,
    /// The ball's speed (m/s).
    #[arg(long, default_value_t = 4.0)]
    speed: f64,
    /// Directory for the frames and the picture.
    #[arg(long, default_value = "out/dent")]
    out: PathBuf,
    /// Write no files.
    #[arg(long)]
    no_frames: bool,
}

fn main() -> Result<(), Box<dyn Error>> {
    let args = Args::parse();

    // Set-up: a plate on the ground, the ball on the same spacing half a cell above it
    // (examples/setup/dent.rs, the same scene as examples/scenes/dent.ron).
    let Dent {
        mut sim,
        plate: hp,
        ball: hb,
        cell: l,
    } = dent(args.cells, args.speed)?;
    let particles: usize = sim.scene().iter().map(|(_, b)| b.particle_count()).sum();
    let ball_mass = sim.scene().get(hb).ok_or("ball")?.total_mass();

    // The dent's depth: the plate's top face at the impact point (within one cell of the axis)
    // below its rim (beyond 3 cm).
    let top_site = {
        let b = sim.scene().get(hp).ok_or("plate")?;
        b.particles.site.iter().map(|s| s[2]).max().unwrap_or(0)
    };
    let depth = |sim: &Simulation| -> f64 {
        let b = sim.scene().get(hp).expect("plate");
        let (mut centre, mut nc, mut rim, mut nr) = (0.0, 0, 0.0, 0);
        for i in (0..b.particle_count()).filter(|&i| b.particles.site[i][2] == top_site) {
            let (x, x0) = (b.particles.position[i], b.reference_position(i));
            let rho = x0.truncate().length();
            if rho < l {
                (centre, nc) = (centre + x.z, nc + 1);
            } else if rho > 0.03 {
                (rim, nr) = (rim + x.z, nr + 1);
            }
        }
        rim / nr.max(1) as f64 - centre / nc.max(1) as f64
    };

    // Run: 3 ms, 31 evenly spaced frames; the depth every 20 steps.
    let end = 3.0e-3;
    let mut options = RecorderOptions::new(FrameSchedule::evenly(end, 31));
    options.overwrite = true;
    let mut recorder = Recorder::open((!args.no_frames).then_some(args.out.as_path()), options)?;
    let (mut tally, mut deepest, mut late) = (Tally::default(), 0.0f64, Vec::new());
    let started = Instant::now();
    recorder.record(&sim)?;
    while sim.time() < end {
        let rep = sim.step()?;
        tally.record(rep.time, &sim.drain_events());
        if rep.step % 20 == 0 {
            let d = depth(&sim);
            deepest = deepest.max(d);
            if rep.time > 0.7 * end {
                late.push(d);
            }
        }
        recorder.record(&sim)?;
    }
    let wall = started.elapsed().as_secs_f64();

    // Report: the energy, the dents, the rebound and the depth.
    let plate = sim.scene().get(hp).ok_or("plate")?;
    let plastic = (plate.springs.rest_length.iter().zip(&plate.springs.ends))
        .filter(|(rest, [a, b])| {
            let built =
                plate.reference_position(*b as usize) - plate.reference_position(*a as usize);
            (**rest / built.length() - 1.0).abs() > 1e-9
        })
        .count();
    let permanent = late.iter().sum::<f64>() / late.len().max(1) as f64;
    let rebound = sim.scene().get(hb).ok_or("ball")?.momentum().z / ball_mass;
    println!(
        "dent: ball r = 1.5 cm (E = 2 GPa) at {} m/s onto a plate 8 × 8 × 2 cm (E = 200 MPa, \
         σ_y = 2 MPa) on the ground",
        args.speed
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
        "  {} dent events ({} spring dents); {plastic} of {} plate springs keep a plastic rest \
         length",
        tally.dent_events,
        tally.dented_springs,
        plate.spring_count()
    );
    if rebound > 0.0 {
        println!(
            "  the ball rebounds at {rebound:.2} m/s (coefficient of restitution {:.2})",
            rebound / args.speed
        );
    } else {
        println!("  the ball still moves down at {:.2} m/s", -rebound);
    }
    println!(
        "  dent depth: {:.2} mm at the deepest, {:.2} mm permanent (mean over the last 30 %)",
        1e3 * deepest,
        1e3 * permanent
    );

    // The picture: a slice through the impact point (|y| < 1.5 cells), seen from the side.
    let mut slice = Frame::from_simulation(&sim, 0);
    for fb in &mut slice.bodies {
        fb.retain(|_, x| x.y.abs() < 1.5 * l);
    }
    let view = PngOptions::new(900, 600, View::Xz);
    recorder.write_png(&slice, "dent.png", &view)?;
    let written = recorder.finish()?;
    if written.dir().is_some() {
        println!("  {written}");
    }
    Ok(())
}
