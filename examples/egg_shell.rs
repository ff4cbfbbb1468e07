//! A hollow egg dropped onto the ground cracks into pieces.
//!
//! The shell is a solid of two NURBS eggs, an outer one (equatorial radius 2 cm, the upper
//! half 1.3 times as tall) and an inner one 3 mm smaller all round, so the cookie cutter fills
//! only the space between them (MODEL.md §2). E = 5 GPa, ρ = 2000 kg/m³, fracture energy
//! G_c = 15 J/m² (the breaking strain follows from the cell size, docs/fracture.md). It starts
//! just above the ground (a stone slab on a half-space) with the speed of a fall from
//! `--height`. Prints the cracks and the pieces, writes frames (plain text, VTK) and a PNG of
//! the end state under `out/egg_shell/`.
//!
//! The default, 24 cells across, runs in about 10 s; the energy falls 0.289 → 0.284 J (the
//! cracks take the rest). `--cells 40` (9445 particles, ~90 s) falls 0.288 → 0.241 J.
//!
//! ```text
//! cargo run --release --example egg_shell -- [--cells N] [--height H] [--out DIR] [--no-frames]
//!     [--verbose]
//! ```

use std::error::Error;
use std::path::PathBuf;
use std::time::Instant;

use acme::collide::Obstacle;
use acme::core::{Body, FractureThreshold, LatticeOptions, Material, Scene};
use acme::io::{Frame, FrameSchedule, Recorder, RecorderOptions, View};
use acme::shape::{Dim, NurbsSurface, PolyMesh, RasterOptions, Shell, Solid, Vector};
use acme::sim::analysis::pieces;
use acme::sim::{SimConfig, Simulation};

#[path = "common/mod.rs"]
mod common;

struct Args {
    cells: usize,
    height: f64,
    out: PathBuf,
    frames: bool,
    verbose: bool,
}

fn parse_args() -> Result<Args, Box<dyn Error>> {
    let mut a = Args {
        cells: 24,
        height: 1.0,
        verbose: false,
        out: PathBuf::from("out/egg_shell"),
        frames: true,
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--cells" => a.cells = it.next().ok_or("missing N")?.parse()?,
            "--height" => a.height = it.next().ok_or("missing H")?.parse()?,
            "--out" => a.out = PathBuf::from(it.next().ok_or("missing DIR")?),
            "--no-frames" => a.frames = false,
            "--verbose" => a.verbose = true,
            "-h" | "--help" => {
                println!(
                    "egg_shell [--cells N] [--height H] [--out DIR] [--no-frames] [--verbose]"
                );
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    Ok(a)
}

fn main() -> Result<(), Box<dyn Error>> {
    let args = parse_args()?;
    let g = 9.81;
    let (r, elongation, wall) = (0.02, 1.3, 0.003);
    let ri = r - wall;
    // The inner egg's top is `wall` below the outer one's.
    let elongation_inner = (r * elongation - wall) / ri;
    let material = Material::builder("egg")
        .color([235, 215, 170])
        .density(2000.0)
        .young_modulus(5e9)
        .fracture(FractureThreshold::Energy(15.0))
        .build()?;
    // The egg's lowest point a hair above the ground (z = 0).
    let lift = 0.5 * (2.0 * r * (1.0 + elongation)) / args.cells as f64;
    let centre = Vector::new(0.0, 0.0, r + lift);
    let solid = Solid::new(vec![
        Shell::from(NurbsSurface::egg(centre, r, elongation)?),
        Shell::from(NurbsSurface::egg(centre, ri, elongation_inner)?),
    ])?;
    let mut egg = Body::from_solid(
        &solid,
        &RasterOptions {
            cells: args.cells,
            ..Default::default()
        },
        &material,
        &LatticeOptions::modern(),
    )?;
    let s0 = material
        .fracture_strain(egg.options.stencil, Dim::Three, egg.cell_size)?
        .unwrap_or(f64::NAN);
    let v = (2.0 * g * args.height).sqrt();
    egg.set_velocity(Vector::new(0.0, 0.0, -v), Vector::ZERO)?;
    let particles = egg.particle_count();
    let mass = egg.total_mass();
    let l = egg.cell_size;
    let mut scene = Scene::with_extents(
        Dim::Three,
        (
            Vector::new(-0.05, -0.05, -0.02),
            Vector::new(0.05, 0.05, 0.07),
        ),
    )?;
    let he = scene.insert(egg)?;
    // The ground: a stone slab (6 × 6 cm, two cells thick, E = 20 GPa) on a half-space. Its
    // cells are no larger than the egg's: the bumper tolerance of fragments is the largest
    // cell size in the scene.
    let stone = Material::builder("ground")
        .color([120, 120, 120])
        .density(2500.0)
        .young_modulus(2e10)
        .build()?;
    let slab_cells = (0.06 / l).ceil() as usize;
    let slab_l = 0.06 / slab_cells as f64;
    let slab = Body::from_solid(
        &Solid::from_shell(PolyMesh::cuboid(
            Vector::new(0.0, 0.0, -slab_l),
            Vector::new(0.03, 0.03, slab_l),
        )?),
        &RasterOptions {
            cells: slab_cells,
            ..Default::default()
        },
        &stone,
        &LatticeOptions::modern(),
    )?;
    let slab_particles = slab.particle_count();
    let hs = scene.insert(slab)?;
    let mut config = SimConfig::modern();
    config.gravity = Vector::new(0.0, 0.0, -g);
    let mut sim = Simulation::new(scene, config)?;
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::new(0.0, 0.0, -2.0 * slab_l),
        normal: Vector::Z,
    })?;

    let end = 1.5e-3;
    // 31 evenly spaced frames, plain text and VTK; an earlier run's frames are replaced.
    let mut options = RecorderOptions::new(FrameSchedule::evenly(end, 31));
    options.overwrite = true;
    let mut recorder = Recorder::open(args.frames.then_some(args.out.as_path()), options)?;
    let started = Instant::now();
    let tally = common::run(&mut sim, end, &mut recorder, args.verbose, |_, _| {})?;
    let wall_s = started.elapsed().as_secs_f64();
    let pieces = pieces(&sim, &[hs]);
    let total: f64 = pieces.iter().map(|p| p.mass).sum();
    println!(
        "egg_shell: hollow NURBS egg (r = 2 cm, wall 3 mm, E = 5 GPa, G_c = 15 J/m², s0 = {:.2e}) \
         dropped from {} m ({v:.2} m/s) onto the ground",
        s0, args.height
    );
    println!(
        "  cell {:.2} mm, {} particles ({:.2} g) and a slab of {} on the ground, {} steps, \
         {:.2} ms simulated, {:.1} s wall",
        1e3 * l,
        particles,
        1e3 * mass,
        slab_particles,
        sim.steps(),
        1e3 * sim.time(),
        wall_s
    );
    common::print_energy(&sim);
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
        for x in &b.particles.position {
            lowest = lowest.min(x.z);
        }
    }
    println!(
        "  the shell's centre of mass moves at {:+.2} m/s vertically; its lowest particle is at \
         z = {:.2} mm",
        momentum.z / total,
        1e3 * lowest
    );
    println!("  masses: total {:.3} g; the largest:", 1e3 * total);
    common::print_pieces(&pieces);
    // The end state as a picture beside the frames (none with --no-frames).
    common::finish(
        recorder,
        &Frame::from_simulation(&sim, 0),
        "egg_shell.png",
        View::Xz,
    )?;
    Ok(())
}
