//! `acme info`: what a scene holds and what running it will cost, from the built scene alone.

use std::path::PathBuf;

use acme::scene::SceneFile;
use acme::shape::{Dim, MemoryBudget};
use acme::sim::TimestepRule;

use crate::CliResult;

/// Cost of one particle-step on the 2-core reference machine (s), used when a step cannot be
/// timed on a copy: the upper ends of the ranges docs/performance.md measured for many-body
/// scenes, 0.07–0.10 µs in 2D and 0.21–0.27 µs in 3D.
const COST_2D: f64 = 0.10e-6;
const COST_3D: f64 = 0.27e-6;

/// `acme info`.
#[derive(clap::Args, Debug)]
pub(crate) struct InfoArgs {
    /// The scene file (RON, docs/scenes.md).
    scene: PathBuf,
}

fn mib(bytes: u64) -> String {
    let mib = bytes as f64 / (1024.0 * 1024.0);
    if mib >= 1.0 {
        format!("{mib:.1} MiB")
    } else {
        format!("{:.1} KiB", bytes as f64 / 1024.0)
    }
}

pub(crate) fn info(args: &InfoArgs) -> CliResult {
    let setup = SceneFile::from_path(&args.scene)?.build()?;
    let sim = &setup.simulation;
    let scene = sim.scene();
    let dim = scene.dim();
    println!("scene: {}", args.scene.display());
    if let Some(d) = &setup.description {
        println!("  {d}");
    }
    println!(
        "{} bodies ({}), {} obstacles, {} edits, {:?} mode",
        scene.len(),
        if dim == Dim::Two { "2D" } else { "3D" },
        sim.obstacles().len(),
        setup.edits.len(),
        sim.config().mode
    );
    println!(
        "{:<20} {:>10} {:>10} {:>9} {:>11}  material",
        "body", "particles", "springs", "patches", "cell (m)"
    );
    for (_, b) in scene.iter() {
        println!(
            "{:<20} {:>10} {:>10} {:>9} {:>11.4e}  {}",
            b.name,
            b.particle_count(),
            b.spring_count(),
            b.surface.reference.len(),
            b.cell_size,
            b.material.name()
        );
    }
    let f = sim.footprint();
    println!(
        "{:<20} {:>10} {:>10} {:>9}",
        "total", f.particles, f.springs, f.patches
    );
    for (name, choice) in &setup.accuracy {
        println!("resolution of `{name}` from its accuracy target: {choice}");
    }
    let budget = MemoryBudget::current().bytes();
    println!(
        "memory: bodies {} + step state {} = {} (budget {})",
        mib(f.body_bytes),
        mib(f.state_bytes),
        mib(f.total_bytes()),
        mib(budget)
    );
    let bound = sim.stability_bound();
    let dt = match sim.config().timestep {
        TimestepRule::Stable { safety, .. } => safety * bound,
        TimestepRule::Fixed(dt) | TimestepRule::FixedUnchecked(dt) => dt,
        TimestepRule::Displacement { trial, .. } => trial.min(bound),
    };
    println!(
        "stable step: 2/ω_max = {bound:.4e} s; the {} rule steps about {dt:.4e} s before contact",
        rule_name(&sim.config().timestep)
    );
    // The scene's `end`, or sooner when `stop_after_contact` stops the run after the contact.
    let estimate = setup.estimate_end();
    println!("{estimate}");
    let end = estimate.time;
    if dt.is_finite() && dt > 0.0 {
        let steps = (end / dt).ceil();
        println!(
            "to {end:.4e} s: at least {steps:.0} steps (contacts stiffen and shorten the step)"
        );
        // The cost of a step measured on this machine, on a copy of the scene (a checkpoint
        // restored), a few steps after the first (which builds the state): nothing of the
        // scene itself is run.
        let per_step = time_steps(sim, 4);
        let (cost, how) = match per_step {
            Some(t) => (t, "measured here on a copy, 4 steps".to_string()),
            None => {
                let c = if dim == Dim::Two { COST_2D } else { COST_3D };
                (
                    c * f.particles as f64,
                    format!("{:.2} µs per particle-step, docs/performance.md", c * 1e6),
                )
            }
        };
        let seconds = steps * cost;
        let shown = if seconds < 0.1 {
            "under 0.1 s".to_string()
        } else {
            format!("about {seconds:.1} s")
        };
        println!(
            "estimated run time: {shown} ({:.3} ms a step before contact, {how})",
            cost * 1e3
        );
    } else {
        println!("to {end:.4e} s: nothing bounds the step (no springs and no contact yet)");
    }
    match &setup.frames {
        Some(frames) => println!(
            "frames: {:?}{}",
            frames.options.schedule.every,
            frames
                .options
                .schedule
                .max_frames
                .map_or_else(String::new, |n| format!(", at most {n}"))
        ),
        None => println!("frames: none"),
    }
    Ok(())
}

/// Seconds per step of a copy of `sim` (restored from its checkpoint): the median of `n`
/// steps after a first that builds the step's state; `None` when the copy cannot be made or
/// stepped (the estimate then falls back to the documented cost).
fn time_steps(sim: &acme::sim::Simulation, n: usize) -> Option<f64> {
    let mut copy = acme::sim::Simulation::restore(&sim.save().ok()?).ok()?;
    copy.step().ok()?;
    let mut times = Vec::with_capacity(n);
    for _ in 0..n {
        let t = std::time::Instant::now();
        copy.step().ok()?;
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    times.get(n / 2).copied()
}

fn rule_name(rule: &TimestepRule) -> &'static str {
    match rule {
        TimestepRule::Stable { .. } => "stable",
        TimestepRule::Fixed(_) => "fixed",
        TimestepRule::FixedUnchecked(_) => "fixed (unchecked)",
        TimestepRule::Displacement { .. } => "displacement",
    }
}
