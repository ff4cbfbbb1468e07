//! Many deformable grains in a box, compressed by a moving wall (issue 11): PeriDEM's headline
//! test. A few hundred rubber grains — discs and hexagons of two sizes in 2D, spheres in 3D —
//! are dropped into a box of half-spaces with friction, left to settle, then squeezed by the
//! top wall moving down at a constant speed. Writes the top wall's force against its travel
//! (`wall.csv` and a plot, `wall.svg`) and frames, and prints the energy account, the cost per
//! particle-step, the largest overlap with the walls at rest and the step the stiffest contact
//! imposes.
//!
//! The grains count as settled once their mean particle speed is below 2 mm/s after they have
//! had time to fall (or at 1.5 s); the lid is then placed 0.2 R above the highest particle and
//! moves down for `--squeeze-for`. examples/scenes/granular.ron is this run at its defaults as a
//! scene file (a `Settled` edit, a lid placed `Above` the bodies, `end_after`).
//!
//! Defaults: 2D, 120 grains 8 cells across, μ = 0.3, the wall moves down for 0.11 s at
//! 0.05 m/s (5.5 mm, 6 % of the settled pile's height); out/granular. `--help` lists the
//! options.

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
    /// How long the lid moves down once placed (s): at the defaults 0.11 s at 0.05 m/s is
    /// 5.5 mm, 6 % of the settled pile's 9 cm (the first 1 mm closes the lid's gap).
    #[arg(long, default_value_t = 0.11)]
    squeeze_for: f64,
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

#[path = "setup/granular.rs"]
mod setup;
use setup::{Granular, SETTLE_AT_LATEST, SETTLED_SPEED, granular, mean_speed, top as sim_top};

fn main() -> Result<(), Box<dyn Error>> {
    let args = Args::parse();
    if args.count == 0 {
        return Err("--count must be at least 1".into());
    }
    if !(args.squeeze_for.is_finite() && args.squeeze_for > 0.0) {
        return Err("--squeeze-for must be a positive time (s)".into());
    }
    let three = args.dim == 3;
    let Granular {
        mut sim,
        floor,
        grains: k,
        particles,
        half,
        weight,
        settle_after,
        lid_gap,
    } = granular(three, args.count, args.cells, args.mu)?;

    // Settle: until the grains are slow (or 1.5 s).
    let mut options = RecorderOptions::new(FrameSchedule::every_time(5e-3));
    options.overwrite = true;
    let mut recorder = Recorder::open((!args.no_frames).then_some(args.out.as_path()), options)?;
    let started = Instant::now();
    recorder.record(&sim)?;
    // The floor's load averaged over the last 10 ms (a resting contact's force alternates
    // from step to step under the pair damping; its mean is what holds the pile).
    let mut window: Vec<(f64, f64)> = Vec::new();
    while sim.time() < SETTLE_AT_LATEST {
        let r = sim.step()?;
        recorder.record(&sim)?;
        window.push((r.dt, -sim.obstacle_loads()[floor].force.y));
        if window.len() > 4096 {
            window.drain(..2048);
        }
        if sim.time() > settle_after && mean_speed(&sim) < SETTLED_SPEED {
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

    // Squeeze: the lid starts just above the pile and moves down for `--squeeze-for`.
    let lid = sim.add_moving_obstacle(
        Obstacle::HalfSpace {
            point: Vector::new(0.0, height + lid_gap, 0.0),
            normal: -Vector::Y,
        },
        PrescribedMotion::Velocity(Vector::new(0.0, -args.speed, 0.0)),
    )?;
    let squeeze_end = settled_at + args.squeeze_for;
    let mut csv = String::from("time_s,travel_m,lid_force_n,floor_force_n,kinetic_j,residual_j\n");
    let mut curve = Vec::new();
    let mut next = 0;
    let (mut peak_dt, mut low_dt) = (0.0_f64, f64::INFINITY);
    // Loads averaged over each sample's 20 steps.
    let (mut lid_impulse, mut floor_impulse, mut span) = (0.0, 0.0, 0.0);
    let travel = loop {
        let report = sim.step()?;
        recorder.record(&sim)?;
        peak_dt = peak_dt.max(report.dt);
        low_dt = low_dt.min(report.dt);
        lid_impulse += report.dt * sim.obstacle_loads()[lid].force.y;
        floor_impulse -= report.dt * sim.obstacle_loads()[floor].force.y;
        span += report.dt;
        let (moved, _) = sim.obstacle_travel(lid).ok_or("no lid")?;
        let travel = -moved.y;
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
        if sim.time() >= squeeze_end {
            break travel;
        }
    };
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
        "  squeezed {:.2} mm ({:.2} % of the pile's height, the first {:.2} mm the lid's gap) in {} s \
         at {} m/s: lid force {:.4} N at the end ({:.2} × the weight)",
        1e3 * travel,
        100.0 * travel / height,
        1e3 * lid_gap,
        args.squeeze_for,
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
