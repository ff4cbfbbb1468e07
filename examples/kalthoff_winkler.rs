//! The Kalthoff–Winkler test: a notched steel plate struck between its notches at 32 m/s; each
//! notch tip cracks at about 70° to the notch (issue 12; set-up and references in
//! `acme_validate::kalthoff`, the figures in docs/fracture.md §7).
//!
//! Prints each crack's angle and writes a picture of the damage field (`--picture`, PNG).
//! `--help` lists the options.

use std::{error::Error, path::PathBuf, time::Instant};

use acme::io::write_png;
use acme::prelude::*;
use acme_validate::kalthoff::{self, KalthoffSetup, REFERENCE_ANGLE};
use clap::Parser;

/// A notched plate struck between its notches; prints the crack angles.
#[derive(Parser)]
struct Args {
    /// Cells across the plate's 100 mm width (a multiple of 4: the notches lie on cell
    /// boundaries).
    #[arg(long, default_value_t = 100)]
    cells: usize,
    /// The simulated time (s).
    #[arg(long, default_value_t = kalthoff::DURATION)]
    time: f64,
    /// Where to write the picture of the damage field.
    #[arg(long, default_value = "out/kalthoff_winkler/damage.png")]
    picture: PathBuf,
}

fn main() -> Result<(), Box<dyn Error>> {
    let args = Args::parse();
    let setup = KalthoffSetup {
        duration: args.time,
        ..KalthoffSetup::with_cells(args.cells)
    };
    let start = Instant::now();
    let run = kalthoff::run(setup)?;
    let wall = start.elapsed().as_secs_f64();
    println!(
        "Kalthoff–Winkler: {} × {} cells (l = {:.2} mm), {} particles, {} steps to {:.0} µs, \
         {wall:.1} s wall",
        args.cells,
        2 * args.cells,
        1e3 * setup.cell,
        run.particles,
        run.steps,
        1e6 * run.sim.time()
    );
    println!("  {} springs broken, {} pieces", run.broken, run.pieces);
    for line in run.sim.work().to_string().lines() {
        println!("  {line}");
    }
    for (name, crack) in [("upper", run.upper), ("lower", run.lower)] {
        match crack {
            Some(c) => println!(
                "  {name} crack: {:.1}° to the notch ({} damaged particles fitted, reaching {:.0} mm \
                 from the tip)",
                c.angle,
                c.points,
                1e3 * c.length
            ),
            None => println!("  {name} crack: none grew"),
        }
    }
    // The upper crack's path: where its damaged particles lie, 5 mm of height at a time.
    for (y, x, n) in run.upper_path(5e-3) {
        println!(
            "    y {:5.1} mm: x {:5.1} mm ({n} particles)",
            1e3 * y,
            1e3 * x
        );
    }
    if let Some(a) = run.mean_angle() {
        println!("  mean {a:.1}° against {REFERENCE_ANGLE}° measured (Kalthoff & Winkler 1988)");
    }
    if let Some(dir) = args.picture.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let fields = FrameFields {
        damage: true,
        ..FrameFields::default()
    };
    let frame = Frame::from_simulation_with(&run.sim, 0, fields);
    let options = PngOptions {
        point_radius_px: Some(1.5),
        outline: false,
        ..PngOptions::new(500, 1000, View::Xy).colored_by(ColorBy::Damage)
    };
    write_png(&frame, &options, &args.picture)?;
    println!("  damage field: {}", args.picture.display());
    Ok(())
}
