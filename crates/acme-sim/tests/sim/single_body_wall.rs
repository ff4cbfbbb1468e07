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

/// A rubber ball `cells` across (radius 6 mm) at 10 m/s, e = 1, no gravity, face-on into a
/// box obstacle 3 mm thick: `E(end)/E(0) − 1` once the contact (about 0.5 ms, Hertz) is over,
/// with the modern step rule at `safety`.
fn lossless_energy_change(cells: usize, safety: f64) -> f64 {
    use glam::DQuat;
    let r = 6e-3;
    let rubber = Material::builder("rubber")
        .density(1100.0)
        .young_modulus(10e6)
        .restitution(1.0)
        .build()
        .unwrap();
    let l = 2.0 * r / cells as f64;
    let mut ball = Body::from_solid(
        &Solid::from_shell(Sphere::new(Vector::new(0.0, 0.0, r + 0.5 * l), r).unwrap()),
        &RasterOptions {
            cells,
            ..Default::default()
        },
        &rubber,
        &LatticeOptions::modern(),
    )
    .unwrap();
    ball.set_velocity(Vector::new(0.0, 0.0, -10.0), Vector::ZERO)
        .unwrap();
    let config = SimConfig {
        gravity: Vector::ZERO,
        timestep: acme_sim::TimestepRule::Stable { rho: 0.5, safety },
        ..SimConfig::modern()
    };
    let mut scene = Scene::new(Dim::Three);
    scene.insert(ball).unwrap();
    let mut sim = Simulation::new(scene, config).unwrap();
    sim.add_obstacle(Obstacle::Cuboid {
        centre: Vector::new(0.0, 0.0, -1.5e-3),
        half_extents: Vector::new(15e-3, 15e-3, 1.5e-3),
        rotation: DQuat::IDENTITY,
    })
    .unwrap();
    let e0 = sim.energy().total();
    let mut last_touch = 0.0;
    while sim.time() < 1.2e-3 {
        let r = sim.step().unwrap();
        if r.obstacle_force > 0.0 {
            last_touch = sim.time();
        }
    }
    assert!(
        last_touch > 0.0 && last_touch < 1e-3,
        "the ball must hit and leave (last contact at {last_touch} s)"
    );
    sim.energy().total() / e0 - 1.0
}

/// Issue 11 item 3: with dissipation off no contact gains more than 1e-4 of its energy. A
/// lossless penalty contact is a conservative force, so what it changes of the energy is the
/// integrator's error, which falls with the step. A push that is not the gradient of its
/// energy shows as a change that does not: until session 10 the stiffness followed the
/// patch's current area, and this ball ended +1.13e-3 at the default step and +1.29e-3 at a
/// quarter of it (now −1.3e-4 and −6e-6). Bounds: a gain of at most 1e-4 (the issue's) at the
/// default step, and a change of at most 2e-5 at a quarter of it (the default step's error
/// is 1.3e-4; a second-order integrator's falls sixteenfold).
#[test]
fn a_lossless_wall_contact_changes_the_energy_only_by_the_integrators_error() {
    let coarse = lossless_energy_change(12, 0.5);
    let fine = lossless_energy_change(12, 0.125);
    println!("default step {coarse:+.3e}, a quarter of it {fine:+.3e}");
    assert!(coarse <= 1e-4, "gained {coarse:+.3e}");
    assert!(fine.abs() <= 2e-5, "changed {fine:+.3e} at a quarter step");
}
