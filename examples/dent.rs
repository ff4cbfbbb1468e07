//! A hard ball strikes a soft, ductile plate lying on the ground and leaves a permanent dent.
//!
//! The plate (8 × 8 × 2 cm, E = 200 MPa, σ_y = 2 MPa, so ε_y = 1 %) dents with the modern
//! elastic–perfectly-plastic return map (docs/fracture.md); the ball (r = 1.5 cm, E = 2 GPa)
//! never dents. Prints the dent events, the ball's rebound and the dent's depth, writes frames
//! (plain text, VTK) and a PNG of the end state under `out/dent/`.
//!
//! ```text
//! cargo run --release --example dent -- [--cells N] [--speed V] [--out DIR] [--no-frames]
//! ```

use std::error::Error;
use std::path::PathBuf;
use std::time::Instant;

use acme::collide::Obstacle;
use acme::core::{Body, DentThreshold, LatticeOptions, Material, Scene};
use acme::io::{Frame, FrameSchedule, Recorder, RecorderOptions, View};
use acme::shape::{Dim, PolyMesh, RasterOptions, Solid, Sphere, Vector};
use acme::sim::{SimConfig, Simulation};

#[path = "common/mod.rs"]
mod common;

struct Args {
    cells: usize,
    speed: f64,
    out: PathBuf,
    frames: bool,
}

fn parse_args() -> Result<Args, Box<dyn Error>> {
    let mut a = Args {
        cells: 36,
        speed: 4.0,
        out: PathBuf::from("out/dent"),
        frames: true,
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--cells" => a.cells = it.next().ok_or("missing N")?.parse()?,
            "--speed" => a.speed = it.next().ok_or("missing V")?.parse()?,
            "--out" => a.out = PathBuf::from(it.next().ok_or("missing DIR")?),
            "--no-frames" => a.frames = false,
            "-h" | "--help" => {
                println!("dent [--cells N] [--speed V] [--out DIR] [--no-frames]");
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    Ok(a)
}

fn main() -> Result<(), Box<dyn Error>> {
    let args = parse_args()?;
    let (side, thick, r) = (0.08, 0.02, 0.015);
    let l = side / args.cells as f64;
    let plate_material = Material::builder("plate")
        .color([170, 170, 180])
        .density(2700.0)
        .young_modulus(2e8)
        .dent(DentThreshold::YieldStress(2e6))
        .build()?;
    let ball_material = Material::builder("ball")
        .color([200, 60, 40])
        .density(7800.0)
        .young_modulus(2e9)
        .build()?;
    let plate_solid = Solid::from_shell(PolyMesh::cuboid(
        Vector::new(0.0, 0.0, 0.5 * thick),
        Vector::new(0.5 * side, 0.5 * side, 0.5 * thick),
    )?);
    let plate = Body::from_solid(
        &plate_solid,
        &RasterOptions {
            cells: args.cells,
            ..Default::default()
        },
        &plate_material,
        &LatticeOptions::modern(),
    )?;
    // The ball on the same spacing, its surface half a cell above the plate.
    let ball_cells = ((2.0 * r / l).round() as usize).max(3);
    let centre = Vector::new(0.0, 0.0, thick + r + 0.5 * l);
    let mut ball = Body::from_solid(
        &Solid::from_shell(Sphere::new(centre, r)?),
        &RasterOptions {
            cells: ball_cells,
            ..Default::default()
        },
        &ball_material,
        &LatticeOptions::modern(),
    )?;
    ball.set_velocity(Vector::new(0.0, 0.0, -args.speed), Vector::ZERO)?;
    let particles = plate.particle_count() + ball.particle_count();
    let ball_mass = ball.total_mass();
    let mut scene = Scene::with_extents(
        Dim::Three,
        (
            Vector::new(-0.06, -0.06, -0.01),
            Vector::new(0.06, 0.06, 0.06),
        ),
    )?;
    let hp = scene.insert(plate)?;
    let hb = scene.insert(ball)?;
    let mut sim = Simulation::new(scene, SimConfig::modern())?;
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Z,
    })?;

    let end = 3.0e-3;
    // 31 evenly spaced frames, plain text and VTK; an earlier run's frames are replaced.
    let mut options = RecorderOptions::new(FrameSchedule::evenly(end, 31));
    options.overwrite = true;
    let mut recorder = Recorder::open(args.frames.then_some(args.out.as_path()), options)?;
    // Depth of the top face at the impact point below the top face's rim, and the plate's
    // top-centre particles (within one cell of the axis) and rim particles (beyond 3 cm).
    let top_site = {
        let b = sim.scene().get(hp).ok_or("plate")?;
        b.particles.site.iter().map(|s| s[2]).max().unwrap_or(0)
    };
    let depth = |sim: &Simulation| -> f64 {
        let b = sim.scene().get(hp).expect("plate");
        let (mut centre, mut nc, mut rim, mut nr) = (0.0, 0, 0.0, 0);
        for (i, (x, s)) in b
            .particles
            .position
            .iter()
            .zip(&b.particles.site)
            .enumerate()
        {
            if s[2] != top_site {
                continue;
            }
            let x0 = b.reference_position(i);
            let rho = (x0.x * x0.x + x0.y * x0.y).sqrt();
            if rho < l {
                centre += x.z;
                nc += 1;
            } else if rho > 0.03 {
                rim += x.z;
                nr += 1;
            }
        }
        rim / nr.max(1) as f64 - centre / nc.max(1) as f64
    };
    let started = Instant::now();
    let (mut deepest, mut late) = (0.0f64, Vec::new());
    let tally = common::run(&mut sim, end, &mut recorder, false, |sim, rep| {
        if rep.step % 20 == 0 {
            let d = depth(sim);
            deepest = deepest.max(d);
            if rep.time > 0.7 * end {
                late.push(d);
            }
        }
    })?;
    let wall = started.elapsed().as_secs_f64();
    let plate = sim.scene().get(hp).ok_or("plate")?;
    let ball = sim.scene().get(hb).ok_or("ball")?;
    let plastic = plate
        .springs
        .rest_length
        .iter()
        .zip(&plate.springs.ends)
        .filter(|(rest, [a, b])| {
            let built = (plate.reference_position(*b as usize)
                - plate.reference_position(*a as usize))
            .length();
            (**rest / built - 1.0).abs() > 1e-9
        })
        .count();
    let permanent = late.iter().sum::<f64>() / late.len().max(1) as f64;
    let rebound = ball.momentum().z / ball_mass;
    println!(
        "dent: ball r = 1.5 cm (E = 2 GPa) at {} m/s onto a plate 8 × 8 × 2 cm (E = 200 MPa, \
         σ_y = 2 MPa) on the ground",
        args.speed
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
    // A slice through the impact point (|y| < 1.5 cells), seen from the side.
    let mut slice = Frame::from_simulation(&sim, 0);
    for fb in &mut slice.bodies {
        let keep: Vec<bool> = fb.positions.iter().map(|x| x.y.abs() < 1.5 * l).collect();
        let mut k = keep.iter();
        fb.positions.retain(|_| *k.next().unwrap_or(&false));
        if let Some(p) = fb.peripheral.as_mut() {
            let mut k = keep.iter();
            p.retain(|_| *k.next().unwrap_or(&false));
        }
    }
    // The end state as a picture beside the frames (none with --no-frames).
    common::finish(recorder, &slice, "dent.png", View::Xz)?;
    Ok(())
}
