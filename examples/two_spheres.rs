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
//! within 2.1 %, 0.4 % and 5.8 % of Hertz, in about 20 s (release, 2 cores, frames included).
//! `--restitution 0.5` rebounds with e = 0.5000 (Walton–Braun, the default) or 0.5004
//! (`--damping dashpot`).

use std::error::Error;
use std::path::PathBuf;
use std::time::Instant;

use acme::core::{Body, LatticeOptions, Material, Mode, Scene};
use acme::shape::{RasterOptions, Solid, Sphere, Vector};
use acme::sim::analysis::ImpactMeter;
use acme::sim::frames::{
    FrameFormats, FrameOptions, FrameSchedule, PngOptions, Progress, ProgressOptions, View,
};
use acme::sim::{ContactDamping, FrameWriter, SimConfig, Simulation};

/// Hertz, VALIDATION.md §1.2 (ν = 0.25, v = 1 m/s).
const HERTZ_TC: f64 = 7.430e-3;
const HERTZ_FMAX: f64 = 142.6;
const HERTZ_DELTA: f64 = 2.524e-3;

struct Args {
    cells_per_radius: usize,
    corner: bool,
    mode: Mode,
    out: PathBuf,
    frames: bool,
    restitution: f64,
    damping: Option<ContactDamping>,
}

fn parse_args() -> Result<Args, Box<dyn Error>> {
    let mut a = Args {
        cells_per_radius: 20,
        corner: false,
        mode: Mode::Modern,
        out: PathBuf::from("out/two_spheres"),
        frames: true,
        restitution: 1.0,
        damping: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--cells-per-radius" => a.cells_per_radius = it.next().ok_or("missing N")?.parse()?,
            "--align" => {
                a.corner = match it.next().as_deref() {
                    Some("corner") => true,
                    Some("site") => false,
                    other => return Err(format!("--align site|corner, got {other:?}").into()),
                }
            }
            "--classic" => a.mode = Mode::Classic,
            "--out" => a.out = PathBuf::from(it.next().ok_or("missing DIR")?),
            "--no-frames" => a.frames = false,
            "--restitution" => a.restitution = it.next().ok_or("missing E")?.parse()?,
            "--damping" => {
                a.damping = Some(match it.next().as_deref() {
                    Some("wb") => ContactDamping::WaltonBraun,
                    Some("dashpot") => ContactDamping::Dashpot,
                    Some("none") => ContactDamping::None,
                    other => {
                        return Err(format!("--damping wb|dashpot|none, got {other:?}").into());
                    }
                })
            }
            "-h" | "--help" => {
                println!(
                    "two_spheres [--cells-per-radius N] [--align site|corner] [--classic] \
                     [--out DIR] [--no-frames] [--restitution E] [--damping wb|dashpot|none]"
                );
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    Ok(a)
}

/// A sphere body of radius `r` at `centre`: `cells` across (odd puts the centre on a lattice
/// site, even on a cell corner).
fn sphere(
    name: &str,
    color: [u8; 3],
    centre: Vector,
    r: f64,
    cells: usize,
    mode: Mode,
    e: f64,
) -> Result<Body, Box<dyn Error>> {
    let solid = Solid::from_shell(Sphere::new(centre, r)?);
    let grid = solid.rasterize(&RasterOptions {
        cells,
        ..Default::default()
    })?;
    let material = Material::builder(name)
        .color(color)
        .density(1100.0)
        .young_modulus(10e6)
        .restitution(e)
        .build()?;
    let mut body = Body::from_grid(&grid, &material, &LatticeOptions::for_mode(mode))?;
    if mode == Mode::Modern {
        body.embed_surface(&solid.surface_patches(grid.cell_size / 2.0)?)?;
    }
    Ok(body)
}

fn main() -> Result<(), Box<dyn Error>> {
    let args = parse_args()?;
    let r = 0.05;
    let v = 1.0;
    let cells = 2 * args.cells_per_radius + usize::from(!args.corner);
    // A small gap so the run starts just before contact.
    let l = 2.0 * r / cells as f64;
    let gap = 0.5 * l;
    let ca = Vector::new(-(r + 0.5 * gap), 0.0, 0.0);
    let cb = Vector::new(r + 0.5 * gap, 0.0, 0.0);
    let mut a = sphere(
        "left",
        [220, 60, 50],
        ca,
        r,
        cells,
        args.mode,
        args.restitution,
    )?;
    let mut b = sphere(
        "right",
        [50, 110, 220],
        cb,
        r,
        cells,
        args.mode,
        args.restitution,
    )?;
    a.set_velocity(Vector::new(0.5 * v, 0.0, 0.0), Vector::ZERO)?;
    b.set_velocity(Vector::new(-0.5 * v, 0.0, 0.0), Vector::ZERO)?;
    let particles = a.particle_count() + b.particle_count();
    let extent = Vector::new(3.0 * r, 1.5 * r, 1.5 * r);
    let mut scene = Scene::new(acme::shape::Dim::Three, (-extent, extent))?;
    let ha = scene.bodies.insert(a);
    let hb = scene.bodies.insert(b);
    let mut config = SimConfig::for_mode(args.mode);
    if let Some(d) = args.damping {
        config.damping = d;
    }
    let mut sim = Simulation::new(scene, config)?;

    let end = 2.0 * HERTZ_TC + gap / v;
    let mut writer = if args.frames {
        let formats = FrameFormats {
            plain: true,
            vtk: true,
            png: None,
            gif: None,
        };
        Some(FrameWriter::create(
            &args.out,
            FrameOptions {
                formats,
                overwrite: true,
                ..Default::default()
            },
        )?)
    } else {
        None
    };
    let mut clock = FrameSchedule::every_time(end / 40.0)
        .with_max_frames(41)
        .clock()?;
    let mut progress = Progress::new(end, ProgressOptions::default())?;

    // t_c, F_max, δ_max (from first touch of the exact surfaces, `gap` away now) and e.
    let mut meter = ImpactMeter::new(&sim, ha, hb, gap)?;
    let started = Instant::now();
    if let (Some(w), Some(k)) = (writer.as_mut(), clock.poll(0, 0.0)) {
        w.write(&sim.frame(k))?;
    }
    while sim.time() < end {
        let rep = sim.step()?;
        meter.observe(&sim, &rep)?;
        if let (Some(w), Some(k)) = (writer.as_mut(), clock.poll(rep.step, rep.time)) {
            w.write(&sim.frame(k))?;
            progress.set_frames_written(w.frames_written());
        }
        progress.update(rep.step, rep.time);
    }
    progress.finish();
    let wall = started.elapsed().as_secs_f64();
    let impact = meter.finish(&sim)?;
    let tc = impact.contact_duration.unwrap_or(f64::NAN);
    println!(
        "two_spheres: R = 5 cm, E = 10 MPa, rho = 1100 kg/m3, v = 1 m/s, {:?} mode",
        args.mode
    );
    println!(
        "  {} cells across ({} per radius, centre on a {}), {} particles, {} steps, {:.2} s wall",
        cells,
        args.cells_per_radius,
        if args.corner {
            "cell corner"
        } else {
            "lattice site"
        },
        particles,
        sim.steps(),
        wall
    );
    println!(
        "  {:<22} {:>12} {:>12} {:>9}",
        "quantity", "measured", "Hertz", "error"
    );
    let row = |name: &str, m: f64, h: f64, unit: &str, scale: f64| {
        println!(
            "  {:<22} {:>9.3} {unit:<2} {:>9.3} {unit:<2} {:>+8.1}%",
            name,
            m * scale,
            h * scale,
            100.0 * (m / h - 1.0)
        );
    };
    row("contact duration", tc, HERTZ_TC, "ms", 1e3);
    row("peak force", impact.peak_force, HERTZ_FMAX, "N", 1.0);
    row(
        "largest approach",
        impact.largest_approach,
        HERTZ_DELTA,
        "mm",
        1e3,
    );
    println!(
        "  {:<22} {:>12.4} {:>12} (set {})",
        "restitution e", impact.restitution, "-", args.restitution
    );
    if let Some(w) = writer {
        let png = args.out.join("collision.png");
        let frame = sim.frame(0);
        let image = acme::sim::frames::render_png(
            &frame,
            &PngOptions {
                width: 900,
                height: 600,
                view: View::Oblique,
                ..Default::default()
            },
        )?;
        image.save(&png)?;
        let summary = w.finish()?;
        println!(
            "  wrote {} frames to {} (open frames.pvd in ParaView) and {}",
            summary.frames_written,
            summary.dir.display(),
            png.display()
        );
    }
    Ok(())
}
