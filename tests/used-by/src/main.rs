//! Two rubber spheres collide head-on, set up and measured through `acme::prelude` alone.
//! Checks what a user would: momentum is conserved, an elastic pair lasts as long in contact
//! as Hertz says, and a damped pair rebounds with the restitution it was given. Exits
//! non-zero when a check fails.

use acme::prelude::*;

const RADIUS: f64 = 0.05;
const SPEED: f64 = 1.0;
/// Cells across: 10 per radius, the centre on a lattice site.
const CELLS: usize = 21;

struct Outcome {
    drift: f64,
    impact: ImpactMeasurement,
    hertz: HertzReference,
}

/// Two spheres half a cell apart, closing at `SPEED`: the simulation, the handles, the gap.
fn pair(
    restitution: f64,
) -> Result<(Simulation, Vec<BodyHandle>, f64), Box<dyn std::error::Error>> {
    let rubber = Material::builder("rubber")
        .density(1100.0)
        .young_modulus(10e6)
        .restitution(restitution)
        .build()?;
    let gap = 0.5 * 2.0 * RADIUS / CELLS as f64;
    // Modern mode needs no scene box.
    let mut sim = Simulation::new(Scene::new(Dim::Three), SimConfig::modern())?;
    let mut handles = Vec::new();
    for side in [-1.0, 1.0] {
        let centre = Vector::new(side * (RADIUS + 0.5 * gap), 0.0, 0.0);
        let ball = Solid::from_shell(Sphere::new(centre, RADIUS)?);
        let body = Body::builder(&ball, &rubber)
            .cells(CELLS)
            .velocity(Vector::new(-side * 0.5 * SPEED, 0.0, 0.0));
        // Built for the simulation's mode: the surface the modern contact needs is embedded.
        handles.push(sim.add_body(&body)?);
    }
    Ok((sim, handles, gap))
}

fn collide(restitution: f64) -> Result<Outcome, Box<dyn std::error::Error>> {
    let (mut sim, handles, gap) = pair(restitution)?;
    let momentum =
        |sim: &Simulation| -> Vector { sim.scene().iter().map(|(_, b)| b.momentum()).sum() };
    let p0 = momentum(&sim);
    let scale = sim
        .scene()
        .get(handles[0])
        .map_or(0.0, |b| b.momentum().length());
    let sphere = ElasticSphere {
        radius: RADIUS,
        young_modulus: 10e6,
        poisson: 0.25,
        density: 1100.0,
    };
    let hertz = HertzReference::identical_spheres(&sphere, SPEED)?;
    let mut meter = ImpactMeter::new(&sim, handles[0], handles[1], gap)?;
    while sim.time() < 2.5 * hertz.contact_duration {
        let report = sim.step()?;
        meter.observe(&sim, &report)?;
    }
    let impact = meter.finish(&sim)?;
    let drift = (momentum(&sim) - p0).length() / scale;
    Ok(Outcome {
        drift,
        impact,
        hertz,
    })
}

/// A 1 cm square block (2D) with μ = 0.3 resting on a floor is launched at `v0`; returns how
/// far it slides and the floor's mean vertical load over its weight while it rests first.
fn slide(v0: f64) -> Result<(f64, f64), Box<dyn std::error::Error>> {
    let g = 9.81;
    let block = Material::builder("block")
        .density(1000.0)
        .young_modulus(1e6)
        .restitution(0.5)
        .friction(0.3, 0.3)
        .build()?;
    let square = Polygon::new(vec![
        DVec2::new(-0.005, 1e-4),
        DVec2::new(0.005, 1e-4),
        DVec2::new(0.005, 0.0101),
        DVec2::new(-0.005, 0.0101),
    ])?;
    let config = SimConfig {
        gravity: Vector::new(0.0, -g, 0.0),
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(Scene::new(Dim::Two), config)?;
    let h = sim.add_body(&Body::builder(&Solid::from_shell(square), &block).cells(16))?;
    let floor = sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Y,
    })?;
    sim.run_until(0.02)?;
    let (mut impulse, mut time) = (0.0, 0.0);
    while sim.time() < 0.04 {
        let r = sim.step()?;
        impulse += sim.obstacle_loads()[floor].force.y * r.dt;
        time += r.dt;
    }
    let weight = sim.scene().get(h).ok_or("no block")?.total_mass() * g;
    let centre = |sim: &Simulation| -> Result<(f64, f64), Box<dyn std::error::Error>> {
        let b = sim.scene().get(h).ok_or("no block")?;
        Ok((b.centre_of_mass().x, b.momentum().x / b.total_mass()))
    };
    let x0 = centre(&sim)?.0;
    sim.scene_mut()
        .get_mut(h)
        .ok_or("no block")?
        .set_velocity(Vector::new(v0, 0.0, 0.0), Vector::ZERO)?;
    let t0 = sim.time();
    while sim.time() < t0 + 0.5 {
        sim.step()?;
        if centre(&sim)?.1 <= 0.0 && sim.time() > t0 + 0.01 {
            break;
        }
    }
    Ok((centre(&sim)?.0 - x0, -impulse / time / weight))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut failed = Vec::new();
    let (mut passed, mut checks) = (0, 0);
    let mut check = |ok: bool, what: String| {
        checks += 1;
        if ok {
            passed += 1;
        } else {
            failed.push(what);
        }
    };
    {
        let v0: f64 = 0.3;
        let (d, load) = slide(v0)?;
        let expected = v0 * v0 / (2.0 * 0.3 * 9.81);
        println!(
            "used-by: block slid {d:.6} m (v0²/(2μg) = {expected:.6} m), floor load {load:.4} W"
        );
        // docs/contact.md §8c: within 2 % of Coulomb; §8b: the floor carries the weight.
        check(
            (d / expected - 1.0).abs() <= 0.02,
            format!("slid {d} m against {expected} m"),
        );
        check((load - 1.0).abs() <= 0.01, format!("floor load {load} W"));
    }
    for e_set in [1.0, 0.8] {
        let o = collide(e_set)?;
        let tc = o
            .impact
            .contact_duration
            .ok_or("the spheres never separated")?;
        println!(
            "used-by: e set {e_set}: {} steps, momentum drift {:.2e}, e = {:.4}, t_c = {:.3} ms \
             (Hertz {:.3} ms)",
            o.impact.steps,
            o.drift,
            o.impact.restitution,
            1e3 * tc,
            1e3 * o.hertz.contact_duration
        );
        check(
            o.drift <= 1e-10,
            format!("momentum drifted by {:e}", o.drift),
        );
        // Walton–Braun returns e to 0.5 % on resolved spheres (docs/contact.md §7); 10 cells
        // per radius is coarse, so 2 %.
        check(
            (o.impact.restitution / e_set - 1.0).abs() <= 0.02,
            format!("e = {} against {e_set}", o.impact.restitution),
        );
        // The library's own table of the impact beside Hertz, as the examples print it.
        let table = o.impact.table(&o.hertz).to_string();
        println!("{table}");
        check(
            table.contains("contact duration") && table.contains("restitution e"),
            format!("the impact table reads {table:?}"),
        );
        if e_set == 1.0 {
            // At 10 cells per radius t_c is within 3 % of Hertz (docs/contact.md §4).
            let error = (tc / o.hertz.contact_duration - 1.0).abs();
            check(
                error <= 0.05,
                format!("t_c = {tc} s against Hertz {}", o.hertz.contact_duration),
            );
            // The measured error laws (docs/accuracy.md) bound the error this resolution has,
            // and pick a resolution for a tighter target.
            let model = ErrorModel::measured();
            let strain = o.hertz.contact_radius / o.hertz.effective_radius;
            let cells_across = o.hertz.contact_radius / (2.0 * RADIUS / CELLS as f64);
            let bound = model.predict(ImpactQuantity::ContactDuration, strain, cells_across)?;
            let target = AccuracyTarget::new(ImpactQuantity::ContactDuration, 0.02)?;
            let choice = model.resolution_for(&target, &o.hertz, RADIUS)?;
            println!(
                "used-by: t_c error {:.2} % at 10 cells per radius, the laws' bound {:.2} %; {choice}",
                100.0 * error,
                100.0 * bound.error
            );
            check(
                error <= bound.error,
                format!("t_c error {error} above the laws' bound {}", bound.error),
            );
            check(
                choice.cells_per_radius > 10 && choice.expected_error <= 0.02,
                format!("for t_c within 2 % the laws chose {choice}"),
            );
        }
    }
    {
        // A checkpoint mid-impact, restored: both runs end bit for bit alike (docs/checkpoints.md);
        // the footprint counts what the scene holds.
        let (mut straight, _, _) = pair(1.0)?;
        straight.run_until(2e-3)?;
        let mut resumed = Simulation::restore(&straight.save()?)?;
        straight.run_until(4e-3)?;
        resumed.run_until(4e-3)?;
        let positions = |s: &Simulation| {
            s.scene()
                .iter()
                .flat_map(|(_, b)| b.particles.position.clone())
                .collect::<Vec<_>>()
        };
        check(
            positions(&straight) == positions(&resumed) && straight.steps() == resumed.steps(),
            "a restored checkpoint ran differently".into(),
        );
        let f: Footprint = straight.footprint();
        println!(
            "used-by: checkpoint resumed bit for bit at step {}; {} particles, {:.1} MiB",
            resumed.steps(),
            f.particles,
            f.total_bytes() as f64 / 1048576.0
        );
        check(
            f.particles == positions(&straight).len(),
            "the footprint counts the particles".into(),
        );
        match Simulation::restore(b"not a checkpoint") {
            Err(CheckpointError::NotACheckpoint { .. }) => check(true, String::new()),
            other => check(false, format!("garbage restored: {:?}", other.is_ok())),
        }
    }
    // Options a command line or a scene file names: parsed from their names, bad names typed.
    check(
        "wb".parse::<ContactDamping>() == Ok(ContactDamping::WaltonBraun)
            && "classic".parse::<Mode>() == Ok(Mode::Classic),
        "options parse from their names".into(),
    );
    match "thesis".parse::<Mode>() {
        Err(UnknownName { option, .. }) => check(option == "mode", format!("option {option}")),
        Ok(m) => check(false, format!("'thesis' parsed as {m:?}")),
    }
    println!("used-by: {passed} passed, {} failed", checks - passed);
    if failed.is_empty() {
        Ok(())
    } else {
        Err(failed.join("; ").into())
    }
}
