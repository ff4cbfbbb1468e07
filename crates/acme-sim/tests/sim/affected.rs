//! The classic affected front (skip_unaffected) skips only particles whose springs cannot
//! have changed, so it gives the same motion as evaluating everything — also for a body that
//! starts at rest but strained (one particle displaced: a pre-stressed part), which the front
//! once missed because its velocities are uniform.

use acme_core::statics::block_grid;
use acme_core::{Body, Dim, LatticeOptions, Material, Scene, Vector};
use acme_sim::{Integrator, SimConfig, Simulation, TimestepRule};

/// The 6×4×4 block of the thesis's lattice, undisplaced.
fn block() -> Body {
    let grid = block_grid(Dim::Three, [6, 4, 4], 0.01);
    let m = Material::builder("block")
        .density(1000.0)
        .young_modulus(1e6)
        .build()
        .unwrap();
    Body::from_grid(&grid, &m, &LatticeOptions::classic()).unwrap()
}

fn run(skip: bool) -> Vec<Vector> {
    let mut body = block();
    // Displace one corner particle: the body is at rest but strained.
    body.particles.position[0] += Vector::new(1e-4, 0.0, 0.0);
    let mut scene =
        Scene::with_extents(Dim::Three, (Vector::splat(-0.1), Vector::splat(0.1))).unwrap();
    let h = scene.insert(body).unwrap();
    let mut config = SimConfig::classic();
    config.gravity = Vector::ZERO;
    config.skip_unaffected = skip;
    // The thesis's displacement rule alone lets a small vibration run at ω·t ≫ 2, and its
    // update gains energy as exp(π·ω·t) per period (its defects, docs/time-stepping.md):
    // Verlet at the stable rule keeps this comparison of the skipping alone bounded.
    config.integrator = Integrator::VelocityVerlet;
    config.timestep = TimestepRule::Stable {
        rho: 0.5,
        safety: 0.5,
    };
    let mut sim = Simulation::new(scene, config).unwrap();
    for _ in 0..200 {
        sim.step().unwrap();
    }
    sim.scene().get(h).unwrap().particles.position.clone()
}

#[test]
fn a_strained_body_at_rest_moves_alike_with_and_without_skipping() {
    let all = run(false);
    let skipped = run(true);
    let moved = all
        .iter()
        .zip(run_reference().iter())
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f64::max);
    // The strain must set the body ringing, or the comparison shows nothing.
    assert!(moved > 1e-6, "the body did not move ({moved})");
    // Skipped particles sit at rest length to round-off, so the runs agree to round-off of
    // the motion (before the fix the strained body never moved with skipping: difference =
    // the whole motion).
    let diff = all
        .iter()
        .zip(&skipped)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f64::max);
    assert!(
        diff < 1e-9 * moved,
        "runs differ by {diff} m (motion {moved} m)"
    );
}

/// The lattice's reference positions (undisplaced block).
fn run_reference() -> Vec<Vector> {
    block().particles.position
}
