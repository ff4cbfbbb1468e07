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
//!
//! ```text
//! cargo run --release --example shatter -- [--cells N] [--speed V] [--out DIR] [--no-frames]
//!     [--verbose]
//! ```

use std::error::Error;
use std::path::PathBuf;
use std::time::Instant;

use acme::collide::Obstacle;
use acme::core::{Body, FractureThreshold, LatticeOptions, Material, Scene};
use acme::io::{Frame, FrameSchedule, Recorder, RecorderOptions, View};
use acme::shape::{Dim, PolyMesh, RasterOptions, Solid, Sphere, Vector};
use acme::sim::analysis::pieces;
use acme::sim::{SimConfig, Simulation};

#[path = "common/mod.rs"]
mod common;

struct Args {
    cells: usize,
    speed: f64,
    out: PathBuf,
    frames: bool,
    verbose: bool,
    gc: f64,
    time: f64,
}

fn parse_args() -> Result<Args, Box<dyn Error>> {
    let mut a = Args {
        cells: 40,
        speed: 15.0,
        out: PathBuf::from("out/shatter"),
        frames: true,
        verbose: false,
        gc: 2.0,
        time: 2.5e-3,
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--cells" => a.cells = it.next().ok_or("missing N")?.parse()?,
            "--speed" => a.speed = it.next().ok_or("missing V")?.parse()?,
            "--out" => a.out = PathBuf::from(it.next().ok_or("missing DIR")?),
            "--no-frames" => a.frames = false,
            "--verbose" => a.verbose = true,
            "--gc" => a.gc = it.next().ok_or("missing G")?.parse()?,
            "--time" => a.time = it.next().ok_or("missing T")?.parse()?,
            "-h" | "--help" => {
                println!("shatter [--cells N] [--speed V] [--out DIR] [--no-frames] [--verbose]");
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    Ok(a)
}

fn main() -> Result<(), Box<dyn Error>> {
    let args = parse_args()?;
    let (side, r) = (0.10, 0.015);
    let l = side / args.cells as f64;
    let thick = 3.0 * l;
    let glass = Material::builder("plate")
        .color([90, 160, 210])
        .density(2500.0)
        .young_modulus(2e9)
        .fracture(FractureThreshold::Energy(args.gc))
        .build()?;
    let steel = Material::builder("ball")
        .color([200, 60, 40])
        .density(7800.0)
        .young_modulus(5e9)
        .build()?;
    let plate = Body::from_solid(
        &Solid::from_shell(PolyMesh::cuboid(
            Vector::new(0.0, 0.0, 0.5 * thick),
            Vector::new(0.5 * side, 0.5 * side, 0.5 * thick),
        )?),
        &RasterOptions {
            cells: args.cells,
            ..Default::default()
        },
        &glass,
        &LatticeOptions::modern(),
    )?;
    let s0 = glass
        .fracture_strain(plate.options.stencil, Dim::Three, plate.cell_size)?
        .unwrap_or(f64::NAN);
    let ball_cells = ((2.0 * r / l).round() as usize).max(3);
    let mut ball = Body::from_solid(
        &Solid::from_shell(Sphere::new(Vector::new(0.0, 0.0, thick + r + 0.5 * l), r)?),
        &RasterOptions {
            cells: ball_cells,
            ..Default::default()
        },
        &steel,
        &LatticeOptions::modern(),
    )?;
    ball.set_velocity(Vector::new(0.0, 0.0, -args.speed), Vector::ZERO)?;
    let particles = plate.particle_count() + ball.particle_count();
    let plate_mass = plate.total_mass();
    let mut scene = Scene::with_extents(
        Dim::Three,
        (
            Vector::new(-0.07, -0.07, -0.03),
            Vector::new(0.07, 0.07, 0.05),
        ),
    )?;
    let hp = scene.insert(plate)?;
    let hb = scene.insert(ball)?;
    let config = SimConfig::modern();
    let mut sim = Simulation::new(scene, config)?;
    // Two bars under the plate, 1 cm in from its edges.
    for x in [-0.04, 0.04] {
        sim.add_obstacle(Obstacle::aabb(
            Vector::new(x, 0.0, -0.005),
            Vector::new(0.005, 0.06, 0.005),
        ))?;
    }

    let end = args.time;
    // 31 evenly spaced frames, plain text and VTK; an earlier run's frames are replaced.
    let mut options = RecorderOptions::new(FrameSchedule::evenly(end, 31));
    options.overwrite = true;
    let mut recorder = Recorder::open(args.frames.then_some(args.out.as_path()), options)?;
    let started = Instant::now();
    let tally = common::run(&mut sim, end, &mut recorder, args.verbose, |_, _| {})?;
    let wall = started.elapsed().as_secs_f64();
    // The pieces: every body but the ball (the plate's handle is gone once it split).
    let pieces = pieces(&sim, &[hb]);
    let total: f64 = pieces.iter().map(|p| p.mass).sum();
    println!(
        "shatter: ball r = 1.5 cm (E = 5 GPa) at {} m/s onto a brittle plate 10 × 10 × {:.2} cm \
         (E = 2 GPa, G_c = 2 J/m², s0 = {:.2e}) on two bars",
        args.speed,
        100.0 * thick,
        s0
    );
    println!(
        "  cell {:.2} mm, {} particles, {} steps, {:.1} ms simulated, {:.1} s wall",
        1e3 * l,
        particles,
        sim.steps(),
        1e3 * sim.time(),
        wall
    );
    common::print_energy(&sim);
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
    common::print_pieces(&pieces);
    // The end state as a picture beside the frames (none with --no-frames).
    common::finish(
        recorder,
        &Frame::from_simulation(&sim, 0),
        "shatter.png",
        View::Oblique,
    )?;
    Ok(())
}
