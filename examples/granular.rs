//! Many deformable grains in a box, compressed by a moving wall (issue 11): PeriDEM's headline
//! test. A few hundred rubber grains — discs and hexagons of two sizes in 2D, spheres in 3D —
//! are dropped into a box of half-spaces with friction, left to settle, then squeezed by the
//! top wall moving down at a constant speed. Writes the top wall's force against its travel
//! (`wall.csv` and a plot, `wall.svg`) and frames, and prints the energy account, the cost per
//! particle-step, the largest overlap with the walls at rest and the step the stiffest contact
//! imposes.
//!
//! Defaults: 2D, 120 grains 8 cells across, μ = 0.3, the wall travels 5 % of the settled pile's
//! height at 0.05 m/s; out/granular. `--help` lists the options.

use std::{error::Error, fmt::Write as _, path::PathBuf, time::Instant};

use acme::prelude::*;
use clap::Parser;

/// Grains in a box, settled under gravity, then squeezed by the lid; writes the lid's force
/// against its travel.
#[derive(Parser)]
struct Args {
    /// 2 (discs and hexagons) or 3 (spheres).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(2..=3))]
    dim: u8,
    /// The number of grains (at least 1).
    #[arg(long, default_value_t = 120)]
    count: usize,
    /// Lattice cells across a large grain (a small one gets 0.7 as many).
    #[arg(long, default_value_t = 8)]
    cells: usize,
    /// The friction coefficient, static and kinetic, between grains and with the walls.
    #[arg(long, default_value_t = 0.3)]
    mu: f64,
    /// How far the lid travels, as a fraction of the settled pile's height.
    #[arg(long, default_value_t = 0.05)]
    squeeze: f64,
    /// The lid's speed (m/s).
    #[arg(long, default_value_t = 0.05)]
    speed: f64,
    /// Directory for the frames, the force curve and the picture.
    #[arg(long, default_value = "out/granular")]
    out: PathBuf,
    /// Write no files.
    #[arg(long)]
    no_frames: bool,
}

/// A regular hexagon of circumradius `r` about `c`, turned by `turn`.
fn hexagon(c: DVec2, r: f64, turn: f64) -> Result<Polygon, ShapeError> {
    Polygon::new(
        (0..6)
            .map(|k| {
                let a = turn + k as f64 * std::f64::consts::PI / 3.0;
                c + r * DVec2::new(a.cos(), a.sin())
            })
            .collect(),
    )
}

fn main() -> Result<(), Box<dyn Error>> {
    let args = Args::parse();
    if args.count == 0 {
        return Err("--count must be at least 1".into());
    }
    let (dim, three) = if args.dim == 3 {
        (Dim::Three, true)
    } else {
        (Dim::Two, false)
    };
    let g = 9.81;
    // One rubber, coloured by shape in the frames (same name, so the same friction).
    let rubber = |color: [u8; 3]| {
        Material::builder("grain")
            .density(1100.0)
            .young_modulus(2e6)
            .restitution(0.5)
            .friction(args.mu, args.mu)
            .color(color)
            .build()
    };
    let (round, hexagonal) = (rubber([70, 130, 180])?, rubber([210, 120, 40])?);
    let config = SimConfig {
        gravity: Vector::new(0.0, -g, 0.0),
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(Scene::new(dim), config)?;

    // Grains on a loose grid above the floor: two sizes (r and 0.7 r), discs and hexagons.
    let r = 0.005;
    let pitch = 2.3 * r;
    let across = if three {
        (args.count as f64).cbrt().ceil().max(2.0) as usize
    } else {
        ((args.count as f64).sqrt() * 0.8).ceil().max(2.0) as usize
    };
    let half = across as f64 * pitch / 2.0 + 0.2 * r;
    let mut particles = 0;
    let mut k = 0;
    'rows: for row in 0.. {
        for i in 0..across {
            for j in 0..if three { across } else { 1 } {
                if k == args.count {
                    break 'rows;
                }
                let small = (k * 7) % 3 == 0;
                let size = if small { 0.7 * r } else { r };
                let jitter = 0.1 * r * (((k * 37) % 11) as f64 / 10.0 - 0.5);
                let x = -half + 0.2 * r + (i as f64 + 0.5) * pitch + jitter;
                let y = r + 0.002 + row as f64 * pitch;
                let z = if three {
                    -half + 0.2 * r + (j as f64 + 0.5) * pitch
                } else {
                    0.0
                };
                let (solid, material) = if three {
                    (
                        Solid::from_shell(Sphere::new(Vector::new(x, y, z), size)?),
                        &round,
                    )
                } else if k % 2 == 0 {
                    (
                        Solid::from_shell(Circle::new(DVec2::new(x, y), size)?),
                        &round,
                    )
                } else {
                    (
                        Solid::from_shell(hexagon(DVec2::new(x, y), size, 0.3 * k as f64)?),
                        &hexagonal,
                    )
                };
                let cells = if small {
                    (args.cells as f64 * 0.7).round().max(3.0) as usize
                } else {
                    args.cells
                };
                let h = sim.add_body(&Body::builder(&solid, material).cells(cells))?;
                particles += sim.scene().get(h).map_or(0, |b| b.particle_count());
                k += 1;
            }
        }
    }
    let floor = sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Y,
    })?;
    let mut sides = vec![(Vector::X, -half), (-Vector::X, half)];
    if three {
        sides.extend([(Vector::Z, -half), (-Vector::Z, half)]);
    }
    for (normal, at) in sides {
        let point = if normal.x != 0.0 {
            Vector::new(at, 0.0, 0.0)
        } else {
            Vector::new(0.0, 0.0, at)
        };
        sim.add_obstacle(Obstacle::HalfSpace { point, normal })?;
    }
    let weight: f64 = sim.scene().iter().map(|(_, b)| b.total_mass()).sum::<f64>() * g;

    // Settle: until the grains are slow (or 1.5 s).
    let mut options = RecorderOptions::new(FrameSchedule::every_time(5e-3));
    options.overwrite = true;
    let mut recorder = Recorder::open((!args.no_frames).then_some(args.out.as_path()), options)?;
    let started = Instant::now();
    recorder.record(&sim)?;
    let fall = (2.0 * sim_top(&sim) / g).sqrt();
    // The floor's load averaged over the last 10 ms (a resting contact's force alternates
    // from step to step under the pair damping; its mean is what holds the pile).
    let mut window: Vec<(f64, f64)> = Vec::new();
    while sim.time() < 1.5 {
        let r = sim.step()?;
        recorder.record(&sim)?;
        window.push((r.dt, -sim.obstacle_loads()[floor].force.y));
        if window.len() > 4096 {
            window.drain(..2048);
        }
        if sim.time() > fall + 0.1 && mean_speed(&sim) < 2e-3 {
            break;
        }
    }
    let settled_at = sim.time();
    let rest_speed = mean_speed(&sim);
    let height = sim_top(&sim);
    let floor_load = {
        let (mut t, mut impulse) = (0.0, 0.0);
        for (dt, f) in window.iter().rev() {
            if t >= 0.01 {
                break;
            }
            t += dt;
            impulse += dt * f;
        }
        impulse / t
    };
    let overlap = wall_overlap(&sim)?;
    let (settle_steps, settle_wall) = (sim.steps(), started.elapsed().as_secs_f64());

    // Squeeze: the lid starts just above the pile and moves down.
    let lid = sim.add_moving_obstacle(
        Obstacle::HalfSpace {
            point: Vector::new(0.0, height + 0.2 * r, 0.0),
            normal: -Vector::Y,
        },
        PrescribedMotion::Velocity(Vector::new(0.0, -args.speed, 0.0)),
    )?;
    let travel_end = args.squeeze * height + 0.2 * r;
    let mut csv = String::from("time_s,travel_m,lid_force_n,floor_force_n,kinetic_j,residual_j\n");
    let mut curve = Vec::new();
    let mut next = 0;
    let (mut peak_dt, mut low_dt) = (0.0_f64, f64::INFINITY);
    // Loads averaged over each sample's 20 steps.
    let (mut lid_impulse, mut floor_impulse, mut span) = (0.0, 0.0, 0.0);
    loop {
        let report = sim.step()?;
        recorder.record(&sim)?;
        peak_dt = peak_dt.max(report.dt);
        low_dt = low_dt.min(report.dt);
        lid_impulse += report.dt * sim.obstacle_loads()[lid].force.y;
        floor_impulse -= report.dt * sim.obstacle_loads()[floor].force.y;
        span += report.dt;
        let (travel, _) = sim.obstacle_travel(lid).ok_or("no lid")?;
        let travel = -travel.y;
        if sim.steps() >= next {
            let lid_force = lid_impulse / span;
            let floor_force = floor_impulse / span;
            (lid_impulse, floor_impulse, span) = (0.0, 0.0, 0.0);
            let w = sim.work();
            writeln!(
                csv,
                "{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}",
                sim.time(),
                travel,
                lid_force,
                floor_force,
                sim.energy().kinetic,
                w.residual()
            )?;
            curve.push((travel, lid_force));
            next = sim.steps() + 20;
        }
        if travel >= travel_end {
            break;
        }
    }
    let wall = started.elapsed().as_secs_f64();
    let steps = sim.steps();

    println!(
        "granular: {} {} (E = 2 MPa, e = 0.5, μ = {}) in a box {:.1} cm wide, {} particles",
        k,
        if three {
            "spheres"
        } else {
            "discs and hexagons"
        },
        args.mu,
        200.0 * half,
        particles
    );
    println!(
        "  settled after {settled_at:.3} s (mean particle speed {rest_speed:.2e} m/s), pile {:.2} cm high; \
         floor load {:.4} of the weight (the walls carry the rest by friction); largest overlap with a wall {:.3} cells",
        100.0 * height,
        floor_load / weight,
        overlap
    );
    println!(
        "  squeezed {:.2} mm at {} m/s: lid force {:.4} N at the end ({:.2} × the weight)",
        1e3 * travel_end,
        args.speed,
        curve.last().map_or(0.0, |c| c.1),
        curve.last().map_or(0.0, |c| c.1) / weight
    );
    println!(
        "  {steps} steps ({settle_steps} settling), dt {:.2e} … {:.2e} s (set by the stiffest contact anywhere), \
         {:.1} s wall, {:.3} µs per particle-step",
        low_dt,
        peak_dt,
        wall,
        1e6 * wall / (steps as f64 * particles as f64)
    );
    println!(
        "  settling took {settle_wall:.1} s wall; stability bound now {:.2e} s",
        sim.stability_bound()
    );
    for line in sim.work().to_string().lines() {
        println!("  {line}");
    }
    println!(
        "  (the account's residual is the integrator's error and the contact layers' energy \
         that leaves with every patch that loses contact: docs/contact.md §8d)"
    );
    if !args.no_frames {
        std::fs::create_dir_all(&args.out)?;
        std::fs::write(args.out.join("wall.csv"), &csv)?;
        std::fs::write(args.out.join("wall.svg"), svg(&curve, weight))?;
        println!(
            "  wrote {} and {}",
            args.out.join("wall.csv").display(),
            args.out.join("wall.svg").display()
        );
    }
    let frame = Frame::from_simulation(&sim, recorder.frames_written());
    let view = PngOptions::new(900, 600, View::Auto);
    recorder.write_png(&frame, "pile.png", &view)?;
    let written = recorder.finish()?;
    if written.dir().is_some() {
        println!("  {written}");
    }
    Ok(())
}

/// The highest particle (m).
fn sim_top(sim: &Simulation) -> f64 {
    sim.scene()
        .iter()
        .flat_map(|(_, b)| b.particles.position.iter().map(|p| p.y))
        .fold(0.0, f64::max)
}

/// Mean particle speed (m/s).
fn mean_speed(sim: &Simulation) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (_, b) in sim.scene().iter() {
        sum += b.particles.velocity.iter().map(|v| v.length()).sum::<f64>();
        n += b.particle_count();
    }
    sum / n.max(1) as f64
}

/// The deepest surface patch behind any wall, in cells.
fn wall_overlap(sim: &Simulation) -> Result<f64, Box<dyn Error>> {
    let mut worst: f64 = 0.0;
    for (_, b) in sim.scene().iter() {
        for patch in b.surface.current_patches(&b.particles) {
            for o in sim.obstacles() {
                let (d, _) = o.signed_distance(patch.centroid)?;
                worst = worst.max(-d / b.cell_size);
            }
        }
    }
    Ok(worst)
}

/// The lid's force against its travel, as an SVG line plot.
fn svg(curve: &[(f64, f64)], weight: f64) -> String {
    let (w, h, m) = (640.0, 420.0, 60.0);
    let x_max = curve.iter().map(|c| c.0).fold(1e-12, f64::max);
    let y_max = curve.iter().map(|c| c.1).fold(weight, f64::max);
    let px = |x: f64| m + (w - 1.5 * m) * x / x_max;
    let py = |y: f64| h - m - (h - 1.5 * m) * y / y_max;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <line x1=\"{m}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/>\n\
         <line x1=\"{m}\" y1=\"{}\" x2=\"{m}\" y2=\"{}\" stroke=\"black\"/>\n\
         <text x=\"{}\" y=\"{}\" text-anchor=\"middle\">lid travel (mm), 0 … {:.3}</text>\n\
         <text x=\"15\" y=\"{}\" transform=\"rotate(-90 15 {})\" text-anchor=\"middle\">lid force (N), 0 … {:.4}</text>\n\
         <line x1=\"{m}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"gray\" stroke-dasharray=\"4\"/>\n\
         <text x=\"{}\" y=\"{}\" fill=\"gray\">the pile's weight</text>\n<polyline fill=\"none\" stroke=\"steelblue\" points=\"",
        h - m,
        w - 0.5 * m,
        h - m,
        h - m,
        0.5 * m,
        0.5 * w,
        h - 15.0,
        1e3 * x_max,
        0.5 * h,
        0.5 * h,
        y_max,
        py(weight),
        w - 0.5 * m,
        py(weight),
        m + 5.0,
        py(weight) - 4.0
    );
    for (x, y) in curve {
        let _ = write!(s, "{:.1},{:.1} ", px(*x), py(*y));
    }
    s.push_str("\"/>\n</svg>\n");
    s
}
