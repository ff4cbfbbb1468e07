//! The numerical-stability stress table (issue 14, docs/reliability.md): scenes at the edges of
//! what acme is asked to do, each run with dissipation off, and for each whether it ran without
//! a NaN or a panic, how far its energy moved (|ΔE|/E, the largest over the run), or the typed
//! error that stopped it.
//!
//! ```text
//! cargo run --release --example stress
//! ```
//!
//! About two minutes, most of it the stiffness-ratio scene (its step is set by the stiff body).

use std::error::Error;
use std::time::Instant;

use acme::prelude::*;

/// Dissipation off: the energy must stay where it started.
fn elastic() -> SimConfig {
    SimConfig {
        gravity: Vector::ZERO,
        ..SimConfig::modern().without_dissipation()
    }
}

fn material(name: &str, young: f64, density: f64) -> Result<Material, Box<dyn Error>> {
    Ok(Material::builder(name)
        .density(density)
        .young_modulus(young)
        .build()?)
}

/// Two spheres of radius 1 cm, 9 cells across, meeting head-on at `speed` (relative) around
/// `at`, made of `a` and `b`.
fn pair(at: Vector, speed: f64, a: &Material, b: &Material) -> Result<Simulation, Box<dyn Error>> {
    let mut sim = Simulation::new(Scene::new(Dim::Three), elastic())?;
    let (r, gap) = (0.01, 0.0012);
    for (m, side) in [(a, -1.0), (b, 1.0)] {
        let centre = at + Vector::new(side * (r + 0.5 * gap), 0.0, 0.0);
        let body = Body::builder(&Solid::from_shell(Sphere::new(centre, r)?), m)
            .cells(9)
            .velocity(Vector::new(-side * 0.5 * speed, 0.0, 0.0));
        sim.add_body(&body)?;
    }
    Ok(sim)
}

/// What a run did: steps, the largest |E − E₀|/E₀ over it, and (E − E₀)/E₀ at the end.
type Outcome = (u64, f64, f64);

/// Runs `sim` for `steps` steps (or until `until` s).
fn run(sim: &mut Simulation, steps: u64, until: f64) -> Result<Outcome, SimError> {
    let e0 = sim.energy().total();
    let mut worst: f64 = 0.0;
    let mut last = 0.0;
    while sim.steps() < steps && sim.time() < until {
        sim.step()?;
        let e = sim.energy().total();
        if !e.is_finite() {
            return Ok((sim.steps(), f64::NAN, f64::NAN));
        }
        last = (e - e0) / e0;
        worst = worst.max(last.abs());
    }
    Ok((sim.steps(), worst, last))
}

fn main() -> Result<(), Box<dyn Error>> {
    let rubber = material("rubber", 10e6, 1100.0)?;
    println!(
        "{:<44} {:>9} {:>12} {:>12} {:>8}  outcome",
        "scene", "steps", "max |dE|/E", "end dE/E", "wall s"
    );
    let row = |name: &str, result: Result<Outcome, Box<dyn Error>>, wall: f64| match result {
        Ok((steps, de, end)) => println!(
            "{name:<44} {steps:>9} {de:>12.2e} {end:>+12.2e} {wall:>8.1}  {}",
            if de.is_finite() { "ok" } else { "NaN" }
        ),
        Err(e) => println!(
            "{name:<44} {:>9} {:>12} {:>12} {wall:>8.1}  error: {e}",
            "-", "-", "-"
        ),
    };

    // Stiffness ratio 10⁶: rubber against a body a million times stiffer (same density).
    let t = Instant::now();
    let stiff = material("stiff", 10e12, 1100.0)?;
    let r = pair(Vector::ZERO, 1.0, &rubber, &stiff)
        .and_then(|mut s| run(&mut s, 1_000_000, 0.0025).map_err(Into::into));
    row(
        "stiffness ratio 1e6 (1e7 vs 1e13 Pa), 1 m/s",
        r,
        t.elapsed().as_secs_f64(),
    );

    // Mass ratio 10⁴: the same rubber, one body 10⁴ times denser.
    let t = Instant::now();
    let dense = material("dense", 10e6, 1.1e7)?;
    let r = pair(Vector::ZERO, 1.0, &rubber, &dense)
        .and_then(|mut s| run(&mut s, 400_000, 0.004).map_err(Into::into));
    row("mass ratio 1e4, 1 m/s", r, t.elapsed().as_secs_f64());

    // Speeds up to 100 m/s (rubber's wave speed is about 95 m/s).
    for speed in [10.0, 30.0, 100.0] {
        let t = Instant::now();
        let r = pair(Vector::ZERO, speed, &rubber, &rubber)
            .and_then(|mut s| run(&mut s, 400_000, 0.02 / speed + 1e-3).map_err(Into::into));
        row(
            &format!("two rubber spheres at {speed} m/s"),
            r,
            t.elapsed().as_secs_f64(),
        );
    }

    // Shells one and two cells thick: a hollow sphere (radius 2 cm, 20 cells across) dropped at
    // 5 m/s onto a half-space.
    for wall_cells in [1.0, 2.0] {
        let t = Instant::now();
        let r = (|| -> Result<Outcome, Box<dyn Error>> {
            let (r, cells) = (0.02, 20);
            let l = 2.0 * r / cells as f64;
            let inner = r - wall_cells * l;
            let shell = Solid::new(vec![
                Shell::from(Sphere::new(Vector::new(0.0, 0.0, r + 0.5 * l), r)?),
                Shell::from(Sphere::new(Vector::new(0.0, 0.0, r + 0.5 * l), inner)?),
            ])?;
            let mut sim = Simulation::new(Scene::new(Dim::Three), elastic())?;
            sim.add_body(
                &Body::builder(&shell, &rubber)
                    .cells(cells)
                    .velocity(Vector::new(0.0, 0.0, -5.0)),
            )?;
            sim.add_obstacle(Obstacle::HalfSpace {
                point: Vector::ZERO,
                normal: Vector::Z,
            })?;
            Ok(run(&mut sim, 400_000, 0.01)?)
        })();
        row(
            &format!("shell {wall_cells} cell(s) thick at 5 m/s on a wall"),
            r,
            t.elapsed().as_secs_f64(),
        );
    }

    // A resting contact: a disc (2D, 9 cells across) on the floor under gravity, 10⁶ steps.
    let steps = 1_000_000;
    let t = Instant::now();
    let r = (|| -> Result<Outcome, Box<dyn Error>> {
        let config = SimConfig {
            gravity: Vector::new(0.0, -9.81, 0.0),
            ..elastic()
        };
        let mut sim = Simulation::new(Scene::new(Dim::Two), config)?;
        let disc = Circle::new(DVec2::new(0.0, 0.0101), 0.01)?;
        sim.add_body(&Body::builder(&Solid::from_shell(disc), &rubber).cells(9))?;
        sim.add_obstacle(Obstacle::HalfSpace {
            point: Vector::ZERO,
            normal: Vector::Y,
        })?;
        Ok(run(&mut sim, steps, f64::INFINITY)?)
    })();
    row(
        &format!("a disc resting on the floor, {steps} steps"),
        r,
        t.elapsed().as_secs_f64(),
    );

    // Far from the origin: the 1 m/s pair at x = 10⁴ m.
    let t = Instant::now();
    let r = pair(Vector::new(1e4, 0.0, 0.0), 1.0, &rubber, &rubber)
        .and_then(|mut s| run(&mut s, 400_000, 0.004).map_err(Into::into));
    row(
        "two spheres at x = 1e4 m, 1 m/s",
        r,
        t.elapsed().as_secs_f64(),
    );
    // And the same at the origin, to compare.
    let t = Instant::now();
    let r = pair(Vector::ZERO, 1.0, &rubber, &rubber)
        .and_then(|mut s| run(&mut s, 400_000, 0.004).map_err(Into::into));
    row("the same at the origin", r, t.elapsed().as_secs_f64());
    Ok(())
}
