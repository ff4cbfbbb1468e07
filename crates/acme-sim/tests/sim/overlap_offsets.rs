//! Overlaps that no motion explains start from an offset (modern mode, contact.rs,
//! `grown_offset`, unit-tested there; fracture_energy.rs shows it on a shattering plate). What
//! a user sets up is honoured: a grain that moves into a wall bounces as usual, and one placed
//! inside a wall, before the first step or by editing the scene between steps, is pushed out
//! (the first force pass after an edit allows any overlap).

use acme_collide::Obstacle;
use acme_core::statics::block_grid;
use acme_core::{Body, Dim, LatticeOptions, Material, Scene, Vector};
use acme_sim::{SimConfig, Simulation, TimestepRule};

/// A single-particle body (no surface: it meets the wall through its bumper) at height `z`
/// with velocity `vz`, over the half-space z ≤ 0; returns the simulation and the handle.
fn grain(z: f64, vz: f64) -> (Simulation, acme_core::BodyHandle) {
    let grid = block_grid(Dim::Three, [1, 1, 1], 0.01);
    let m = Material::builder("grain")
        .density(1000.0)
        .young_modulus(1e6)
        .restitution(1.0)
        .build()
        .unwrap();
    let mut body = Body::from_grid(&grid, &m, &LatticeOptions::modern()).unwrap();
    body.particles.position[0] = Vector::new(0.0, 0.0, z);
    body.particles.velocity[0] = Vector::new(0.0, 0.0, vz);
    let mut scene =
        Scene::with_extents(Dim::Three, (Vector::splat(-0.1), Vector::splat(0.1))).unwrap();
    let h = scene.insert(body).unwrap();
    let config = SimConfig {
        gravity: Vector::ZERO,
        timestep: TimestepRule::Fixed(1e-5),
        // A grain at rest has no energy, so any push would read as a blow-up.
        energy_blowup: 1e300,
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(scene, config).unwrap();
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Z,
    })
    .unwrap();
    (sim, h)
}

fn speed(sim: &Simulation, h: acme_core::BodyHandle) -> f64 {
    sim.scene().get(h).unwrap().particles.velocity[0].z
}

#[test]
fn a_grain_put_inside_a_wall_by_an_edit_is_pushed_out() {
    let (mut sim, h) = grain(0.05, 0.0);
    sim.step().unwrap();
    sim.scene_mut().get_mut(h).unwrap().particles.position[0].z = -0.003;
    for _ in 0..400 {
        sim.step().unwrap();
    }
    assert!(speed(&sim, h) > 1.0, "{} m/s", speed(&sim, h));
}

#[test]
fn a_grain_that_moves_into_a_wall_bounces() {
    let (mut sim, h) = grain(0.007, -1.0);
    for _ in 0..400 {
        sim.step().unwrap();
    }
    let v = speed(&sim, h);
    assert!((v - 1.0).abs() < 0.02, "rebound {v} m/s");
}

#[test]
fn a_grain_placed_inside_a_wall_before_the_first_step_is_pushed_out() {
    let (mut sim, h) = grain(-0.003, 0.0);
    for _ in 0..400 {
        sim.step().unwrap();
    }
    assert!(speed(&sim, h) > 1.0, "{} m/s", speed(&sim, h));
}
