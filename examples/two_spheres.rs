//! The main job: two identical rubber-like spheres collide head-on and rebound.
//!
//! R = 5 cm, E = 10 MPa, ρ = 1100 kg/m³, relative speed 1 m/s (VALIDATION.md §1.2). Prints the
//! contact duration, peak force, largest approach and coefficient of restitution beside
//! Hertz's values, writes frames (plain text, VTK with a ParaView `.pvd` index; velocity,
//! strain and damage per particle), the mid-plane at peak compression coloured by stress
//! (`collision.png`) and the contact force against time beside Hertz's (`force.png`).
//! `--help` lists the options.
//!
//! The default, 20 cells per radius with the centre on a lattice site (41 cells across, 72 274
//! particles), is the resolution of the validation cases (docs/contact.md): t_c, F_max and δ_max
//! within 2.1 %, 0.4 % and 5.8 % of Hertz. `--restitution 0.5` rebounds with e = 0.5000
//! (Walton–Braun, the default) or 0.5004 (`--damping dashpot`).

use std::{error::Error, path::PathBuf, time::Instant};

use acme::prelude::*;
use clap::Parser;

#[path = "setup/two_spheres.rs"]
mod setup;
use setup::{TwoSpheres, two_spheres};

/// Two rubber spheres collide head-on at 1 m/s; prints the impact beside Hertz.
#[derive(Parser)]
struct Args {
    /// Lattice cells per sphere radius.
    #[arg(long, default_value_t = 20)]
    cells_per_radius: usize,
    /// Where each sphere's centre sits: `site` (a lattice site) or `corner` (a cell corner).
    #[arg(long, default_value = "site", value_parser = ["site", "corner"])]
    align: String,
    /// The thesis's classic model instead of the modern one.
    #[arg(long)]
    classic: bool,
    /// Directory for the frames and the picture.
    #[arg(long, default_value = "out/two_spheres")]
    out: PathBuf,
    /// Write no files.
    #[arg(long)]
    no_frames: bool,
    /// The material's coefficient of restitution.
    #[arg(long, default_value_t = 1.0)]
    restitution: f64,
    /// The contact damping: none, walton-braun (wb) or dashpot (default: the mode's).
    #[arg(long)]
    damping: Option<ContactDamping>,
}

fn main() -> Result<(), Box<dyn Error>> {
    let args = Args::parse();
    let mode = if args.classic {
        Mode::Classic
    } else {
        Mode::Modern
    };

    // Set-up: two spheres half a cell apart, closing at 1 m/s (examples/setup/two_spheres.rs,
    // the same scene as examples/scenes/two_spheres.ron).
    let TwoSpheres {
        mut sim,
        handles,
        hertz,
        gap,
        end,
        cells,
    } = two_spheres(
        args.cells_per_radius,
        args.align == "site",
        mode,
        args.restitution,
        args.damping,
    )?;

    // Run: through contact and rebound, 41 frames and a progress bar.
    let mut options = RecorderOptions::new(FrameSchedule::evenly(end, 41));
    (options.overwrite, options.progress, options.end_time) =
        (true, Some(ProgressOptions::default()), Some(end));
    let mut recorder = Recorder::open((!args.no_frames).then_some(args.out.as_path()), options)?;
    let mut meter = ImpactMeter::new(&sim, handles[0], handles[1], gap)?;
    // The contact force of every step, and the stress at Hertz's moment of peak compression.
    let (mut times, mut forces, mut peak) = (Vec::new(), Vec::new(), None);
    let started = Instant::now();
    recorder.record(&sim)?;
    while sim.time() < end {
        let report = sim.step()?;
        meter.observe(&sim, &report)?;
        recorder.record(&sim)?;
        times.push(report.time);
        forces.push(report.contact_force);
        let peak_time = meter
            .contact_start()
            .map(|t| t + 0.5 * hertz.contact_duration);
        if peak.is_none() && peak_time.is_some_and(|t| sim.time() >= t) {
            let stress = FrameFields {
                stress: true,
                ..FrameFields::NONE
            };
            peak = Some(Frame::from_simulation_with(&sim, 0, stress));
        }
    }
    let wall = started.elapsed().as_secs_f64();
    // Pictures: the mid-plane slice at peak compression coloured by stress, and the contact
    // force beside Hertz's curve (which starts at the measured first touch).
    let mut slice = peak.unwrap_or_else(|| Frame::from_simulation(&sim, 0));
    let half_cell = sim
        .scene()
        .iter()
        .map(|(_, b)| 0.5 * b.cell_size)
        .fold(0.0, f64::max);
    slice
        .bodies
        .iter_mut()
        .for_each(|b| b.retain(|_, x| x.y.abs() < half_cell));
    let view = PngOptions::new(900, 600, View::Xz).colored_by(ColorBy::Stress);
    recorder.write_png(&slice, "collision.png", &view)?;
    let start = meter.contact_start().unwrap_or(0.0);
    let (hertz_t, hertz_f): (Vec<f64>, Vec<f64>) = hertz
        .force_curve(400)
        .into_iter()
        .map(|(t, f)| (start + t, f))
        .unzip();
    let plot = Plot::contact_force(&times, &forces, Some(("Hertz", &hertz_t, &hertz_f)));
    recorder.write_plot(&plot, "force.png", (900, 600))?;
    let written = recorder.finish()?;

    // Report: the measured impact beside Hertz.
    let impact = meter.finish(&sim)?;
    let particles: usize = sim.scene().iter().map(|(_, b)| b.particle_count()).sum();
    let (per_radius, steps) = (args.cells_per_radius, sim.steps());
    let at = if args.align == "site" {
        "lattice site"
    } else {
        "cell corner"
    };
    println!("two_spheres: R = 5 cm, E = 10 MPa, rho = 1100 kg/m3, v = 1 m/s, {mode:?} mode");
    println!(
        "  {cells} cells across ({per_radius} per radius, centre on a {at}), {particles} \
         particles, {steps} steps, {wall:.2} s wall"
    );
    println!("{} (set {})", impact.table(&hertz), args.restitution);
    if !args.no_frames {
        println!("  {written}");
    }
    Ok(())
}
