//! The main job: two identical rubber-like spheres collide head-on and rebound.
//!
//! R = 5 cm, E = 10 MPa, ρ = 1100 kg/m³, relative speed 1 m/s (VALIDATION.md §1.2). Prints the
//! contact duration, peak force, largest approach and coefficient of restitution beside
//! Hertz's values, writes frames (plain text, VTK with a ParaView `.pvd` index) and a PNG.
//!
//! ```text
//! cargo run --release --example two_spheres -- [--cells-per-radius N] [--align site|corner]
//!     [--classic] [--out DIR] [--no-frames] [--restitution E] [--damping wb|dashpot|none]
//! ```
//!
//! The default, 20 cells per radius with the centre on a lattice site (41 cells across, 72 274
//! particles), is the resolution of the validation cases (docs/contact.md): t_c, F_max and δ_max
//! within 2.1 %, 0.4 % and 5.8 % of Hertz. `--restitution 0.5` rebounds with e = 0.5000
//! (Walton–Braun, the default) or 0.5004 (`--damping dashpot`).

use std::error::Error;
use std::time::Instant;

use acme::prelude::*;

fn main() -> Result<(), Box<dyn Error>> {
    let args = Args::parse()?;
    // Set-up: two spheres half a cell apart, closing at 1 m/s.
    let (r, v) = (0.05, 1.0);
    let ball = ElasticSphere {
        radius: r,
        young_modulus: 10e6,
        poisson: 0.25,
        density: 1100.0,
    };
    let hertz = HertzReference::identical_spheres(&ball, v)?;
    let cells = 2 * args.cells_per_radius + usize::from(!args.corner);
    let gap = 0.5 * 2.0 * r / cells as f64;
    let mut config = SimConfig::for_mode(args.mode);
    config.damping = args.damping.unwrap_or(config.damping);
    let extent = Vector::new(3.0 * r, 1.5 * r, 1.5 * r);
    let mut sim = Simulation::new(Scene::with_extents(Dim::Three, (-extent, extent))?, config)?;
    let mut handles = Vec::new();
    for (name, color, side) in [
        ("left", [220, 60, 50], -1.0),
        ("right", [50, 110, 220], 1.0),
    ] {
        let rubber = Material::builder(name)
            .color(color)
            .density(1100.0)
            .young_modulus(10e6);
        let sphere = Sphere::new(Vector::new(side * (r + 0.5 * gap), 0.0, 0.0), r)?;
        let body = Body::builder(
            &Solid::from_shell(sphere),
            &rubber.restitution(args.restitution).build()?,
        )
        .cells(cells)
        .velocity(Vector::new(-side * 0.5 * v, 0.0, 0.0));
        handles.push(sim.add_body(&body)?);
    }

    // Run: through contact and rebound, 41 frames and a progress bar.
    let end = 2.0 * hertz.contact_duration + gap / v;
    let mut options = RecorderOptions::new(FrameSchedule::evenly(end, 41));
    (options.overwrite, options.progress, options.end_time) =
        (true, Some(ProgressOptions::default()), Some(end));
    let mut recorder = Recorder::open(args.out.as_deref(), options)?;
    let mut meter = ImpactMeter::new(&sim, handles[0], handles[1], gap)?;
    let started = Instant::now();
    recorder.record(&sim)?;
    while sim.time() < end {
        let report = sim.step()?;
        meter.observe(&sim, &report)?;
        recorder.record(&sim)?;
    }
    let wall = started.elapsed().as_secs_f64();
    let view = PngOptions {
        width: 900,
        height: 600,
        view: View::Oblique,
        ..Default::default()
    };
    let png = recorder.write_png(&Frame::from_simulation(&sim, 0), "collision.png", &view)?;
    let summary = recorder.finish()?;

    // Report: the measured impact beside Hertz.
    let impact = meter.finish(&sim)?;
    let particles: usize = sim.scene().iter().map(|(_, b)| b.particle_count()).sum();
    let at = if args.corner {
        "cell corner"
    } else {
        "lattice site"
    };
    println!(
        "two_spheres: R = 5 cm, E = 10 MPa, rho = 1100 kg/m3, v = 1 m/s, {:?} mode",
        args.mode
    );
    println!(
        "  {cells} cells across ({} per radius, centre on a {at}), {particles} particles, {} steps, {wall:.2} s wall",
        args.cells_per_radius,
        sim.steps()
    );
    println!(
        "  {:<22} {:>12} {:>12} {:>9}",
        "quantity", "measured", "Hertz", "error"
    );
    let row = |name: &str, m: f64, h: f64, unit: &str, scale: f64| {
        let (ms, hs, err) = (m * scale, h * scale, 100.0 * (m / h - 1.0));
        println!("  {name:<22} {ms:>9.3} {unit:<2} {hs:>9.3} {unit:<2} {err:>+8.1}%");
    };
    row(
        "contact duration",
        impact.contact_duration.unwrap_or(f64::NAN),
        hertz.contact_duration,
        "ms",
        1e3,
    );
    row("peak force", impact.peak_force, hertz.peak_force, "N", 1.0);
    row(
        "largest approach",
        impact.largest_approach,
        hertz.largest_approach,
        "mm",
        1e3,
    );
    println!(
        "  {:<22} {:>12.4} {:>12} (set {})",
        "restitution e", impact.restitution, "-", args.restitution
    );
    if let (Some(dir), Some(png)) = (summary.dir(), png) {
        let n = summary.frames_written();
        println!(
            "  wrote {n} frames to {} (open frames.pvd in ParaView) and {}",
            dir.display(),
            png.display()
        );
    }
    Ok(())
}

/// The command line.
struct Args {
    cells_per_radius: usize,
    corner: bool,
    mode: Mode,
    out: Option<std::path::PathBuf>,
    restitution: f64,
    damping: Option<ContactDamping>,
}

impl Args {
    fn parse() -> Result<Self, Box<dyn Error>> {
        let mut a = Self {
            cells_per_radius: 20,
            corner: false,
            mode: Mode::Modern,
            out: Some("out/two_spheres".into()),
            restitution: 1.0,
            damping: None,
        };
        let mut it = std::env::args().skip(1);
        while let Some(arg) = it.next() {
            let mut value = || it.next().ok_or(format!("{arg} needs a value"));
            match arg.as_str() {
                "--cells-per-radius" => a.cells_per_radius = value()?.parse()?,
                "--align" => {
                    a.corner = match value()?.as_str() {
                        "corner" => true,
                        "site" => false,
                        other => return Err(format!("--align site|corner, got {other}").into()),
                    }
                }
                "--classic" => a.mode = Mode::Classic,
                "--out" => a.out = Some(value()?.into()),
                "--no-frames" => a.out = None,
                "--restitution" => a.restitution = value()?.parse()?,
                "--damping" => {
                    a.damping = Some(match value()?.as_str() {
                        "wb" => ContactDamping::WaltonBraun,
                        "dashpot" => ContactDamping::Dashpot,
                        "none" => ContactDamping::None,
                        other => {
                            return Err(format!("--damping wb|dashpot|none, got {other}").into());
                        }
                    })
                }
                other => {
                    return Err(format!("unknown argument {other} (see the file's header)").into());
                }
            }
        }
        Ok(a)
    }
}
