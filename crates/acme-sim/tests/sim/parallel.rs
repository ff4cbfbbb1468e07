//! The parallel force loop gives bit for bit the serial result: a few steps of a body larger
//! than one work chunk, in a 1-thread and a 2-thread rayon pool, must leave identical
//! positions, velocities and energies.

use acme_core::statics::block_grid;
use acme_core::{Body, LatticeOptions, Material, Mode, Scene, Stencil};
use acme_shape::{Dim, Vector};
use acme_sim::{ContactModel, InternalDamping, SimConfig, Simulation, TimestepRule};

/// A block of `cells` with a deterministic disturbance of positions and velocities.
fn disturbed_block(dim: Dim, cells: [usize; 3], stencil: Stencil, mode: Mode) -> Body {
    let l = 0.01;
    let grid = block_grid(dim, cells, l);
    let material = Material::builder("block")
        .density(1000.0)
        .young_modulus(1e6)
        .restitution(0.8)
        .build()
        .unwrap();
    let options = LatticeOptions {
        stencil,
        ..LatticeOptions::for_mode(mode)
    };
    let mut body = Body::from_grid(&grid, &material, &options).unwrap();
    let z = if dim == Dim::Two { 0.0 } else { 1.0 };
    let mut state: u64 = 7;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    for (x, v) in body
        .particles
        .position
        .iter_mut()
        .zip(body.particles.velocity.iter_mut())
    {
        *x += Vector::new(next(), next(), z * next()) * (0.05 * l);
        *v = Vector::new(next(), next(), z * next()) * 0.1;
    }
    body
}

/// Positions, velocities (as bits) and the energy after `steps` steps in a pool of `threads`.
fn run(config: &SimConfig, body: &Body, threads: usize, steps: usize) -> (Vec<u64>, u64) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut scene =
            Scene::with_extents(body.dim, (Vector::splat(-1.0), Vector::splat(1.0))).unwrap();
        scene.insert(body.clone()).unwrap();
        let mut sim = Simulation::new(scene, config.clone()).unwrap();
        for _ in 0..steps {
            sim.step().unwrap();
        }
        let (_, b) = sim.scene().iter().next().unwrap();
        let bits = b
            .particles
            .position
            .iter()
            .chain(&b.particles.velocity)
            .flat_map(|v| v.to_array())
            .map(f64::to_bits)
            .collect();
        (bits, sim.energy().total().to_bits())
    })
}

fn assert_same_with_one_and_two_threads(config: SimConfig, body: Body) {
    let steps = 5;
    let (serial, e1) = run(&config, &body, 1, steps);
    let (parallel, e2) = run(&config, &body, 2, steps);
    assert_eq!(serial.len(), parallel.len());
    let differing = serial.iter().zip(&parallel).filter(|(a, b)| a != b).count();
    assert_eq!(differing, 0, "{differing} state components differ");
    assert_eq!(e1, e2, "energies differ");
    // The run moved something: the test would be empty on a body at rest.
    let (start, _) = run(&config, &body, 1, 0);
    assert_ne!(start, serial);
}

#[test]
fn modern_3d_steps_are_bit_identical_at_one_and_two_threads() {
    // 17³ = 4913 particles and ~40k springs: more than one chunk of each.
    let body = disturbed_block(
        Dim::Three,
        [17, 17, 17],
        Stencil::FaceDiagonal,
        Mode::Modern,
    );
    let config = SimConfig {
        timestep: TimestepRule::Stable {
            rho: 0.5,
            safety: 0.5,
        },
        internal_damping: InternalDamping::Ratio(0.05),
        // A block has no exact surface: its particles would meet through bumpers.
        contact: ContactModel::Bumper { tolerance: None },
        ..SimConfig::modern()
    };
    assert_same_with_one_and_two_threads(config, body);
}

#[test]
fn classic_2d_steps_are_bit_identical_at_one_and_two_threads() {
    // The classic rules (k/e² in extension, the thesis's update) on a 2D body of 4900
    // particles; every particle affected from the start (it moves non-uniformly).
    let body = disturbed_block(Dim::Two, [70, 70, 1], Stencil::Axis, Mode::Classic);
    let mut config = SimConfig::for_mode(Mode::Classic);
    config.timestep = TimestepRule::Fixed(1e-5);
    assert_same_with_one_and_two_threads(config, body);
}
