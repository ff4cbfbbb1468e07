//! The thesis's Figure 7: two circles (2D) collide head-on; the deformation is largest near the
//! point of impact and fades away from it.
//!
//! Two equal discs (R = 5 cm, E = 1 MPa, ρ = 1100 kg/m³, e = 1, relative speed 1 m/s; a 2D body
//! is a plate one cell thick) are run twice: with the thesis's 4-stencil (axis springs only,
//! k = Y·l) and with acme's shear-stable 2D stencil (4 axis + 4 diagonal springs,
//! k_axis = 2·k_diag = 3Yl/4). Everything else is the same (embedded-surface contact, velocity
//! Verlet, the stable timestep rule), so the runs differ by the stencil alone.
//!
//! What they show: with 4 + 4 the strain is largest at the contact and falls off steadily, by
//! more than an order of magnitude across the disc (the thesis's Figure 7). The 4-stencil has no
//! shear stiffness: each row of particles is a chain of its own, the compression runs down the
//! rows and out at the far side, and the discs neither keep their shape nor rebound (e < 0) —
//! the defect MODEL.md §3 names. (At 2 m/s its run trips the energy watchdog.)
//!
//! For each run it writes, under `out/two_circles/<run>/`, the frames (plain text and VTK with a
//! ParaView `.pvd` index), the frame of the moment of deepest compression (`deepest/`) and a PNG
//! of that moment (`out/two_circles/<run>_deepest.png`): every particle is coloured by the
//! largest strain of its springs, |len/rest − 1| (grey < 0.1 %, blue < 0.3 %, cyan < 1 %,
//! green < 2 %, yellow < 4 %, orange < 8 %, red beyond), with the undeformed circle, moved
//! with the centre of mass, drawn as a thin grey outline.
//!
//! It prints, per run, the deformation binned by distance from the contact point (in the
//! reference configuration): the mean spring strain, and the mean particle displacement relative
//! to the rigid motion of the body's centre of mass. The strain is the clean measure; the
//! displacement is also largest at the contact but rises a little again toward the far side,
//! which lags behind the centre of mass while the disc is compressed.
//! `--help` lists the options.

use std::{
    error::Error,
    path::{Path, PathBuf},
    time::Instant,
};

use acme::io::{Camera, FrameBody, FrameOptions, FrameWriter, render_png, write_png_image};
use acme::prelude::*;
use clap::Parser;

#[path = "setup/two_circles.rs"]
mod setup;
use setup::{DENSITY, RADIUS, TwoCircles, YOUNG, two_circles};

/// Two discs collide head-on, with the thesis's 4-stencil and with acme's 4 + 4; prints the
/// deformation by distance from the contact point.
#[derive(Parser)]
#[command(allow_negative_numbers = true)]
struct Args {
    /// Lattice cells across each circle (at least 5).
    #[arg(long, default_value_t = 61)]
    cells: usize,
    /// The relative speed (m/s, positive).
    #[arg(long, default_value_t = 1.0)]
    speed: Real,
    /// Directory for the frames and the pictures.
    #[arg(long, default_value = "out/two_circles")]
    out: PathBuf,
    /// Write no files.
    #[arg(long)]
    no_frames: bool,
}

/// One run's set-up.
struct Run {
    name: &'static str,
    stencil: Stencil,
}

/// Distance bins, in units of R, from the contact point.
const BINS: [Real; 9] = [0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.01];

/// Per bin: (springs, Σ|strain|, particles, Σ|u|).
type Profile = [(usize, Real, usize, Real); 8];

fn bin_of(distance_over_r: Real) -> Option<usize> {
    (0..8).find(|&b| distance_over_r >= BINS[b] && distance_over_r < BINS[b + 1])
}

/// The deformation of `body` (positions `x`) binned by reference distance from `contact`:
/// spring strain, and displacement relative to the rigid translation of the centre of mass.
fn profile(body: &Body, x: &[Vector], contact: Vector, into: &mut Profile) {
    let n = body.particle_count();
    let reference: Vec<Vector> = (0..n).map(|i| body.reference_position(i)).collect();
    let com_ref = reference.iter().copied().sum::<Vector>() / n as Real;
    let com = x.iter().copied().sum::<Vector>() / n as Real;
    for (sp, &[a, b]) in body.springs.ends.iter().enumerate() {
        let (a, b) = (a as usize, b as usize);
        let mid = 0.5 * (reference[a] + reference[b]);
        if let Some(k) = bin_of((mid - contact).length() / RADIUS) {
            let strain = (x[b] - x[a]).length() / body.springs.rest_length[sp] - 1.0;
            into[k].0 += 1;
            into[k].1 += strain.abs();
        }
    }
    for i in 0..n {
        if let Some(k) = bin_of((reference[i] - contact).length() / RADIUS) {
            let u = (x[i] - com) - (reference[i] - com_ref);
            into[k].2 += 1;
            into[k].3 += u.length();
        }
    }
}

/// Largest |strain| of each particle's springs.
fn particle_strain(body: &Body, x: &[Vector]) -> Vec<Real> {
    let mut out = vec![0.0; body.particle_count()];
    for (sp, &[a, b]) in body.springs.ends.iter().enumerate() {
        let s =
            ((x[b as usize] - x[a as usize]).length() / body.springs.rest_length[sp] - 1.0).abs();
        for p in [a, b] {
            out[p as usize] = Real::max(out[p as usize], s);
        }
    }
    out
}

/// Strain classes of the PNG: upper bounds and colours (the last class is unbounded).
const CLASSES: [(Real, [u8; 3]); 7] = [
    (0.001, [200, 200, 200]),
    (0.003, [70, 90, 200]),
    (0.01, [40, 180, 220]),
    (0.02, [60, 190, 80]),
    (0.04, [240, 210, 40]),
    (0.08, [245, 130, 30]),
    (Real::INFINITY, [210, 30, 30]),
];

/// The picture of the deepest compression: particles by strain class, the undeformed outline on
/// top.
fn strain_png(
    sim: &Simulation,
    handles: [BodyHandle; 2],
    snapshot: &[Vec<Vector>; 2],
    path: &Path,
) -> Result<(), Box<dyn Error>> {
    let mut classes: Vec<Vec<Vector>> = vec![Vec::new(); CLASSES.len()];
    let mut ghost = Vec::new();
    let mut lo = Vector::splat(Real::INFINITY);
    let mut hi = Vector::splat(Real::NEG_INFINITY);
    let mut l: Real = 0.0;
    for (h, x) in handles.iter().zip(snapshot) {
        let body = sim.scene().get(*h).ok_or("body")?;
        l = l.max(body.cell_size);
        let n = body.particle_count();
        for (p, s) in x.iter().zip(particle_strain(body, x)) {
            let c = CLASSES.iter().position(|(top, _)| s < *top).unwrap_or(6);
            classes[c].push(*p);
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        // The undeformed circle, carried by the centre of mass: a fine ring of points.
        let com = x.iter().copied().sum::<Vector>() / n as Real;
        for k in 0..2000 {
            let phi = k as Real / 2000.0 * std::f64::consts::TAU;
            ghost.push(com + Vector::new(phi.cos(), phi.sin(), 0.0) * RADIUS);
        }
    }
    let margin = Vector::new(0.1 * RADIUS, 0.1 * RADIUS, 0.0);
    let mut bodies: Vec<FrameBody> = classes
        .into_iter()
        .zip(CLASSES)
        .enumerate()
        .map(|(c, (points, (_, color)))| FrameBody::new(format!("strain class {c}"), color, points))
        .collect();
    bodies.push(FrameBody::new("undeformed outline", [90, 90, 90], ghost));
    let frame = Frame {
        index: 0,
        step: sim.steps(),
        time: sim.time(),
        dim: Dim::Two,
        extents: (lo - margin, hi + margin),
        bodies,
    };
    let mut options = PngOptions {
        width: 1200,
        height: 640,
        view: View::Xy,
        outline: false,
        ..Default::default()
    };
    let camera = Camera::fit(&frame, &options)?;
    // Particles touch (half a cell each), the outline is a hairline.
    let particle_px = (0.5 * l * camera.scale) as f32;
    let image = {
        options.point_radius_px = Some(particle_px);
        let mut particles = frame.clone();
        particles.bodies.pop();
        let mut image = render_png(&particles, &options)?;
        options.point_radius_px = Some(1.0);
        let outline = Frame {
            bodies: vec![frame.bodies.last().cloned().ok_or("outline")?],
            ..frame
        };
        let ring = render_png(&outline, &options)?;
        // Overlay the ring's dark pixels on the particles.
        for (dst, src) in image.pixels_mut().zip(ring.pixels()) {
            if src.0 != [255, 255, 255] {
                *dst = *src;
            }
        }
        image
    };
    write_png_image(&image, path)?;
    Ok(())
}

/// What one run measured.
struct Outcome {
    particles: usize,
    springs: usize,
    steps: u64,
    wall: Real,
    contact_time: Real,
    approach: Real,
    restitution: Real,
    profile: Profile,
}

fn run(args: &Args, run: &Run) -> Result<Outcome, Box<dyn Error>> {
    // Set-up: two discs half a cell apart (examples/setup/two_circles.rs, the same scenes as
    // examples/scenes/two_circles.ron and two_circles_4stencil.ron).
    let TwoCircles {
        mut sim,
        handles: [ha, hb],
        gap,
        end,
        after_contact,
    } = two_circles(args.cells, args.speed, run.stencil)?;
    let particles = sim.scene().iter().map(|(_, b)| b.particle_count()).sum();
    let springs = sim.scene().iter().map(|(_, b)| b.spring_count()).sum();

    let dir = args.out.join(run.name);
    // 41 evenly spaced frames, plain text and VTK; an earlier run's frames are replaced.
    let mut options = RecorderOptions::new(FrameSchedule::evenly(end, 41));
    options.overwrite = true;
    let mut recorder = Recorder::open((!args.no_frames).then_some(dir.as_path()), options)?;

    let com = |sim: &Simulation| {
        let s = sim.scene();
        let (a, b) = (s.get(ha).unwrap(), s.get(hb).unwrap());
        (
            a.centre_of_mass(),
            b.centre_of_mass(),
            a.momentum() / a.total_mass(),
            b.momentum() / b.total_mass(),
        )
    };
    let positions = |sim: &Simulation, h: BodyHandle| {
        sim.scene()
            .get(h)
            .map(|b| b.particles.position.clone())
            .unwrap_or_default()
    };
    let (a0, b0, va0, vb0) = com(&sim);
    let d0 = (b0 - a0).x;
    let v_before = (vb0 - va0).x;
    let started = Instant::now();
    let (mut t_on, mut t_off) = (None, None);
    let mut deepest = (0.0, [Vec::new(), Vec::new()], None::<Frame>);
    recorder.record(&sim)?;
    while sim.time() < end {
        let rep = sim.step()?;
        if rep.contact_force > 0.0 {
            t_on.get_or_insert(rep.time);
            t_off = None;
        } else if t_on.is_some() && t_off.is_none() {
            t_off = Some(rep.time);
        }
        let (pa, pb, _, _) = com(&sim);
        let approach = d0 - (pb - pa).x;
        if approach > deepest.0 {
            deepest = (
                approach,
                [positions(&sim, ha), positions(&sim, hb)],
                Some(Frame::from_simulation(&sim, 0)),
            );
        }
        recorder.record(&sim)?;
        // Well after separation there is nothing more to see.
        if t_off.is_some_and(|t| rep.time > t + after_contact) {
            break;
        }
    }
    let wall = started.elapsed().as_secs_f64();
    let (_, _, va1, vb1) = com(&sim);
    let restitution = -(vb1 - va1).x / v_before;

    // The measure at the deepest compression: both bodies, each from its own contact point
    // (the point of its circle facing the other, in its reference configuration).
    let mut prof: Profile = [(0, 0.0, 0, 0.0); 8];
    for (k, h) in [ha, hb].into_iter().enumerate() {
        let body = sim.scene().get(h).ok_or("body")?;
        let n = body.particle_count();
        let com_ref = (0..n).map(|i| body.reference_position(i)).sum::<Vector>() / n as Real;
        let toward = if k == 0 { 1.0 } else { -1.0 };
        let contact = com_ref + Vector::new(toward * RADIUS, 0.0, 0.0);
        profile(body, &deepest.1[k], contact, &mut prof);
    }
    if recorder.finish()?.frames.is_some() {
        if let Some(frame) = deepest.2.as_ref() {
            let options = FrameOptions {
                overwrite: true,
                ..Default::default()
            };
            let mut w = FrameWriter::create(dir.join("deepest"), options)?;
            w.write(frame)?;
            w.finish()?;
        }
        let png = args.out.join(format!("{}_deepest.png", run.name));
        strain_png(&sim, [ha, hb], &deepest.1, &png)?;
        println!(
            "  {}: frames in {}, deepest compression in {}/deepest and {}",
            run.name,
            dir.display(),
            dir.display(),
            png.display()
        );
    }
    Ok(Outcome {
        particles,
        springs,
        steps: sim.steps(),
        wall,
        contact_time: match (t_on, t_off) {
            (Some(a), Some(b)) => b - a,
            _ => Real::NAN,
        },
        approach: deepest.0 - gap,
        restitution,
        profile: prof,
    })
}

fn main() -> Result<(), Box<dyn Error>> {
    let args = Args::parse();
    if args.cells < 5 {
        return Err(format!("--cells must be at least 5, got {}", args.cells).into());
    }
    if !(args.speed.is_finite() && args.speed > 0.0) {
        return Err(format!("--speed must be positive, got {}", args.speed).into());
    }
    let runs = [
        Run {
            name: "axis_4",
            stencil: Stencil::Axis,
        },
        Run {
            name: "diagonal_4+4",
            stencil: Stencil::FaceDiagonal,
        },
    ];
    println!(
        "two_circles: R = {} cm, E = {} MPa, rho = {DENSITY} kg/m3, e = 1, relative speed {} m/s, \
         {} cells across",
        RADIUS * 100.0,
        YOUNG / 1e6,
        args.speed,
        args.cells
    );
    let mut outcomes = Vec::new();
    for r in &runs {
        outcomes.push(run(&args, r)?);
    }
    println!();
    for (r, o) in runs.iter().zip(&outcomes) {
        println!(
            "  {:<13} {} particles, {} springs, {} steps, {:.2} s wall; contact {:.3} ms, \
             largest approach {:.2} mm, e = {:.3}",
            r.name,
            o.particles,
            o.springs,
            o.steps,
            o.wall,
            o.contact_time * 1e3,
            o.approach * 1e3,
            o.restitution
        );
    }
    println!();
    println!("  deformation at the deepest compression, by distance from the contact point:");
    println!(
        "  {:<13} {:>12} {:>14} {:>16}",
        "run", "distance/R", "mean |strain|", "mean |u|/l (rigid)"
    );
    let l = 2.0 * RADIUS / args.cells as Real;
    for (r, o) in runs.iter().zip(&outcomes) {
        for (k, bin) in o.profile.iter().enumerate() {
            let strain = if bin.0 > 0 {
                bin.1 / bin.0 as Real
            } else {
                Real::NAN
            };
            let u = if bin.2 > 0 {
                bin.3 / bin.2 as Real
            } else {
                Real::NAN
            };
            println!(
                "  {:<13} {:>5.2}-{:<5.2} {:>13.3}% {:>16.3}",
                r.name,
                BINS[k],
                BINS[k + 1].min(2.0),
                100.0 * strain,
                u / l
            );
        }
        let near = o.profile[0].1 / o.profile[0].0.max(1) as Real;
        let far = o.profile[7].1 / o.profile[7].0.max(1) as Real;
        println!(
            "  {:<13} strain near the contact / at the far side = {:.1}",
            r.name,
            near / far
        );
    }
    Ok(())
}
