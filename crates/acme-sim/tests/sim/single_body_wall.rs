//! One body alone against an obstacle: its surface patches must follow it every step (they
//! were refreshed only by the body-pair pass, which a lone body skips, so the obstacle saw the
//! patches where they were at the first step).

use acme_collide::Obstacle;
use acme_core::{Body, LatticeOptions, Material, Scene};
use acme_shape::{Dim, RasterOptions, Solid, Sphere, Vector};
use acme_sim::{SimConfig, Simulation};

#[test]
fn a_lone_ball_bounces_off_the_ground() {
    let r = 0.05;
    let material = Material::builder("ball")
        .density(1100.0)
        .young_modulus(1e7)
        .restitution(1.0)
        .build()
        .unwrap();
    let mut ball = Body::from_solid(
        &Solid::from_shell(Sphere::new(Vector::new(0.0, 0.0, r + 0.002), r).unwrap()),
        &RasterOptions {
            cells: 12,
            ..Default::default()
        },
        &material,
        &LatticeOptions::modern(),
    )
    .unwrap();
    ball.set_velocity(Vector::new(0.0, 0.0, -1.0), Vector::ZERO)
        .unwrap();
    let mut scene =
        Scene::with_extents(Dim::Three, (Vector::splat(-0.2), Vector::splat(0.2))).unwrap();
    let h = scene.insert(ball).unwrap();
    let config = SimConfig {
        gravity: Vector::ZERO,
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(scene, config).unwrap();
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Z,
    })
    .unwrap();
    let mut lowest: f64 = f64::INFINITY;
    // Hertz for this ball on a rigid wall lasts ~4 ms; run 20 ms.
    while sim.time() < 0.02 {
        sim.step().unwrap();
        let b = sim.scene().get(h).unwrap();
        lowest = lowest.min(
            b.particles
                .position
                .iter()
                .map(|x| x.z)
                .fold(f64::INFINITY, f64::min),
        );
    }
    let b = sim.scene().get(h).unwrap();
    let vz = b.momentum().z / b.total_mass();
    // Elastic (e = 1): it comes back up at nearly the impact speed (lattice vibration keeps a
    // little), and no particle got below the ground by more than a cell.
    assert!(vz > 0.9, "rebound speed {vz} m/s");
    assert!(lowest > -2.0 * r / 12.0, "lowest particle at z = {lowest}");
}
