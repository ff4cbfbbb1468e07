//! `acme info`: what a scene holds and what running it will cost, from the built scene alone.

use std::path::PathBuf;

use acme::scene::SceneFile;
use acme::shape::{Dim, MemoryBudget};
use acme::sim::TimestepRule;

use crate::CliResult;

/// Cost of one particle-step on the 2-core reference machine (s): the upper ends of the ranges
/// docs/performance.md measured for many-body scenes, 0.07–0.10 µs in 2D and 0.21–0.27 µs in
/// 3D. A rough guide: contacts and fracture cost more, a larger machine less.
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
    let end = setup.end_time;
    if dt.is_finite() && dt > 0.0 {
        let steps = (end / dt).ceil();
        let cost = if dim == Dim::Two { COST_2D } else { COST_3D };
        let seconds = steps * f.particles as f64 * cost;
        println!(
            "end {end:e} s: at least {steps:.0} steps (contacts stiffen and shorten the step)"
        );
        let shown = if seconds < 0.1 {
            "under 0.1 s".to_string()
        } else {
            format!("about {seconds:.1} s")
        };
        println!(
            "estimated run time: {shown} on 2 cores ({:.2} µs per particle-step, \
             docs/performance.md)",
            cost * 1e6
        );
    } else {
        println!("end {end:e} s: nothing bounds the step (no springs and no contact yet)");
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

fn rule_name(rule: &TimestepRule) -> &'static str {
    match rule {
        TimestepRule::Stable { .. } => "stable",
        TimestepRule::Fixed(_) => "fixed",
        TimestepRule::FixedUnchecked(_) => "fixed (unchecked)",
        TimestepRule::Displacement { .. } => "displacement",
    }
}
