//! Energy through fragmentation: a ball punches through a brittle plate (the `shatter`
//! example, coarse). Breaking springs only removes energy (each broken spring takes its
//! stored energy with it) and the contacts are conservative, so the total mechanical energy
//! (kinetic + springs + gravity) can only fall, whatever the fragments do.
//!
//! Before overlaps were limited to what motion explains (contact.rs, `collect_pushes` and the
//! bumper offsets), particles that fracture left inside each other's tolerance were pushed
//! apart at once: this scene ended with 13× its impact energy, fragments at 400 m/s.

use acme_core::{Body, FractureThreshold, LatticeOptions, Material, Scene};
use acme_shape::{Dim, PolyMesh, RasterOptions, Solid, Sphere, Vector};
use acme_sim::{Event, SimConfig, Simulation};

#[test]
fn a_shattering_plate_gains_no_energy() {
    let (side, cells) = (0.10, 16);
    let l = side / cells as f64;
    let thick = 2.0 * l;
    let glass = Material::builder("plate")
        .density(2500.0)
        .young_modulus(2e9)
        .fracture(FractureThreshold::Energy(2.0))
        .build()
        .unwrap();
    let steel = Material::builder("ball")
        .density(7800.0)
        .young_modulus(5e9)
        .build()
        .unwrap();
    let plate = Body::from_solid(
        &Solid::from_shell(
            PolyMesh::cuboid(
                Vector::new(0.0, 0.0, 0.5 * thick),
                Vector::new(0.5 * side, 0.5 * side, 0.5 * thick),
            )
            .unwrap(),
        ),
        &RasterOptions {
            cells,
            ..Default::default()
        },
        &glass,
        &LatticeOptions::modern(),
    )
    .unwrap();
    let r = 0.025;
    let mut ball = Body::from_solid(
        &Solid::from_shell(Sphere::new(Vector::new(0.0, 0.0, thick + r + 0.5 * l), r).unwrap()),
        &RasterOptions {
            cells: 8,
            ..Default::default()
        },
        &steel,
        &LatticeOptions::modern(),
    )
    .unwrap();
    ball.set_velocity(Vector::new(0.0, 0.0, -20.0), Vector::ZERO)
        .unwrap();
    let mut scene = Scene::with_extents(
        Dim::Three,
        (Vector::new(-0.1, -0.1, -0.1), Vector::new(0.1, 0.1, 0.1)),
    )
    .unwrap();
    scene.insert(plate).unwrap();
    scene.insert(ball).unwrap();
    let mut sim = Simulation::new(scene, SimConfig::modern()).unwrap();
    let e0 = sim.energy().total();
    let (mut broken, mut splits) = (0, 0);
    let mut worst: f64 = 0.0;
    while sim.time() < 1.5e-3 {
        sim.step().unwrap();
        for e in sim.drain_events() {
            match e {
                Event::Fractured { .. } => broken += 1,
                Event::Split { .. } => splits += 1,
                _ => {}
            }
        }
        worst = worst.max(sim.energy().total() / e0);
    }
    // The scene must really fragment, or the test shows nothing.
    assert!(
        broken > 100 && splits > 5,
        "{broken} broken, {splits} splits"
    );
    // Penalty energy while in contact is not in the total, so the total may dip; it may not
    // rise above the start by more than the integrator's own error (Verlet: ~1e-3 here).
    assert!(worst < 1.01, "energy rose to {worst} × the start");
    // No piece flies off faster than twice the ball's speed (an elastic bounce of a light
    // fragment off the ball); the bug's fragments flew at 20× it.
    let fastest = sim
        .scene()
        .iter()
        .flat_map(|(_, b)| b.particles.velocity.iter().map(|v| v.length()))
        .fold(0.0, f64::max);
    assert!(fastest < 2.0 * 20.0 + 5.0, "fastest particle {fastest} m/s");
}
