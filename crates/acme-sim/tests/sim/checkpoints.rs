//! Issue 13 item 3: checkpoints. A run saved after N steps and resumed for M more ends bit for
//! bit where a run of N + M steps ends (positions, velocities, events, the energy account),
//! including a scene that has fractured, a classic one, and one with friction, a moving wall
//! and a hold. A damaged checkpoint is a typed error, never garbage.

use std::sync::Arc;

use acme_collide::Obstacle;
use acme_core::{Body, Material, Mode, Scene};
use acme_shape::{Circle, Dim, Solid, Vector};
use acme_sim::{
    CHECKPOINT_VERSION, CheckpointError, Event, PrescribedMotion, SimConfig, Simulation,
};
use glam::DVec2;

use super::golden::{classic_pair, impact, state_hash};

/// Runs `sim` `m` more steps and returns its hash, events and energy account.
fn finish(mut sim: Simulation, m: usize) -> (u64, Vec<Event>, acme_sim::WorkAccount, f64) {
    let mut events = Vec::new();
    for _ in 0..m {
        sim.step().unwrap();
        events.extend(sim.drain_events());
    }
    (state_hash(&sim), events, sim.work(), sim.time())
}

/// Saves `sim` and checks that the saved and the restored runs end alike after `m` steps.
fn resumes_bit_exactly(sim: Simulation, m: usize) {
    let bytes = sim.save().unwrap();
    let restored = Simulation::restore(&bytes).unwrap();
    assert_eq!(restored.steps(), sim.steps());
    assert_eq!(state_hash(&restored), state_hash(&sim));
    // Saving the restored run gives the same bytes: nothing was lost or changed on the way.
    assert!(
        restored.save().unwrap() == bytes,
        "the restored run saves other bytes"
    );
    let straight = finish(sim, m);
    let resumed = finish(restored, m);
    assert_eq!(straight.0, resumed.0, "positions and velocities differ");
    assert_eq!(straight.1, resumed.1, "events differ");
    assert_eq!(straight.2, resumed.2, "energy accounts differ");
    assert_eq!(straight.3, resumed.3, "times differ");
}

#[test]
fn a_fractured_impact_resumes_bit_exactly() {
    let (sim, broken) = impact(Mode::Modern, 20.0, 1.5, 300);
    assert!(broken > 0, "the plate must have fractured before the save");
    let pieces_before = sim.scene().len();
    resumes_bit_exactly(sim, 150);
    assert!(pieces_before >= 2);
}

#[test]
fn a_classic_impact_resumes_bit_exactly() {
    resumes_bit_exactly(classic_pair(250), 150);
}

fn disc_scene() -> Simulation {
    let rubber = Material::builder("disc")
        .density(1100.0)
        .young_modulus(10e6)
        .restitution(0.5)
        .friction(0.6, 0.5)
        .build()
        .unwrap();
    let config = SimConfig {
        gravity: Vector::new(0.0, -9.81, 0.0),
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(Scene::new(Dim::Two), config).unwrap();
    let disc = |x: f64, y: f64| Solid::from_shell(Circle::new(DVec2::new(x, y), 0.01).unwrap());
    let slider = sim
        .add_body(
            &Body::builder(&disc(0.0, 0.0100), &rubber)
                .cells(9)
                .velocity(Vector::new(0.5, 0.0, 0.0)),
        )
        .unwrap();
    let held = sim
        .add_body(&Body::builder(&disc(0.03, 0.0100), &rubber).cells(9))
        .unwrap();
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Y,
    })
    .unwrap();
    // A wall closing in from the right on keyframes, and the second disc held and lifted.
    sim.add_moving_obstacle(
        Obstacle::HalfSpace {
            point: Vector::new(0.06, 0.0, 0.0),
            normal: Vector::new(-1.0, 0.0, 0.0),
        },
        PrescribedMotion::Keyframes(vec![
            (0.0, Vector::ZERO),
            (0.02, Vector::new(-0.02, 0.0, 0.0)),
        ]),
    )
    .unwrap();
    let top: Vec<u32> = {
        let b = sim.scene().get(held).unwrap();
        let y_max = b
            .particles
            .position
            .iter()
            .map(|p| p.y)
            .fold(f64::MIN, f64::max);
        (0..b.particle_count() as u32)
            .filter(|&i| b.particles.position[i as usize].y > y_max - 1e-9)
            .collect()
    };
    sim.hold(
        held,
        &top,
        PrescribedMotion::Velocity(Vector::new(0.0, 0.05, 0.0)),
    )
    .unwrap();
    let _ = slider;
    sim
}

#[test]
fn friction_a_moving_wall_and_a_hold_resume_bit_exactly() {
    let mut sim = disc_scene();
    let mut touched = false;
    while sim.time() < 0.02 {
        sim.step().unwrap();
        touched |= sim.obstacle_loads()[0].force.y < 0.0;
    }
    assert!(touched, "the disc must have met the floor before the save");
    resumes_bit_exactly(sim, 300);
}

#[test]
fn a_checkpoint_before_the_first_step_and_after_an_edit_resumes_bit_exactly() {
    resumes_bit_exactly(disc_scene(), 50);
    let mut sim = disc_scene();
    sim.run_until(0.002).unwrap();
    let (h, _) = sim.scene().iter().next().unwrap();
    sim.scene_mut()
        .get_mut(h)
        .unwrap()
        .set_velocity(Vector::new(-0.3, 0.0, 0.0), Vector::ZERO)
        .unwrap();
    resumes_bit_exactly(sim, 100);
}

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[test]
fn a_damaged_checkpoint_is_a_typed_error() {
    let mut sim = disc_scene();
    sim.run_until(0.003).unwrap();
    let bytes = sim.save().unwrap();
    let err = |b: &[u8]| Simulation::restore(b).map(|_| ()).unwrap_err();

    assert!(matches!(
        err(b"hello, world: not a checkpoint at all"),
        CheckpointError::NotACheckpoint { .. }
    ));
    assert!(matches!(
        err(&bytes[..10]),
        CheckpointError::NotACheckpoint { .. }
    ));
    match err(&bytes[..bytes.len() - 7]) {
        CheckpointError::Truncated { expected, found } => assert_eq!(expected, found + 7),
        other => panic!("{other}"),
    }
    let mut flipped = bytes.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 0x10;
    assert!(matches!(err(&flipped), CheckpointError::Corrupted { .. }));
    // A later format, and format 1 (before the bodies carried their built springs).
    for version in [CHECKPOINT_VERSION + 1, 1] {
        let mut other_version = bytes.clone();
        other_version[8..12].copy_from_slice(&version.to_le_bytes());
        match err(&other_version) {
            CheckpointError::Version { found, supported } => {
                assert_eq!(found, format!("checkpoint format {version}"));
                assert_eq!(supported, format!("checkpoint format {CHECKPOINT_VERSION}"));
            }
            other => panic!("{other}"),
        }
    }
    // A closure path cannot be saved; the error says what to use instead.
    sim.add_moving_obstacle(
        Obstacle::Ball {
            centre: Vector::new(0.0, 0.5, 0.0),
            radius: 0.01,
        },
        PrescribedMotion::Path(Arc::new(|t| Vector::new(t, 0.0, 0.0))),
    )
    .unwrap();
    match sim.save() {
        Err(CheckpointError::Unsavable { reason }) => assert!(reason.contains("Keyframes")),
        other => panic!("{:?}", other.map(|b| b.len())),
    }
}

/// Bytes changed behind a matching hash (a crafted file) never give a panic: restoring is an
/// error, or a simulation that steps or fails with an error.
#[test]
fn crafted_checkpoints_never_panic() {
    let mut sim = disc_scene();
    sim.run_until(0.003).unwrap();
    let bytes = sim.save().unwrap();
    let header = 28;
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let (mut decoded, mut refused) = (0, 0);
    for _ in 0..300 {
        let mut b = bytes.clone();
        for _ in 0..1 + next() % 4 {
            let at = header + (next() as usize) % (b.len() - header);
            b[at] = next() as u8;
        }
        let h = fnv1a(&b[header..]);
        b[20..28].copy_from_slice(&h.to_le_bytes());
        match Simulation::restore(&b) {
            Ok(mut s) => {
                decoded += 1;
                for _ in 0..3 {
                    if s.step().is_err() {
                        break;
                    }
                }
            }
            Err(_) => refused += 1,
        }
    }
    println!("{decoded} decoded, {refused} refused");
    assert!(refused > 0);
}

#[test]
fn a_moving_mesh_obstacle_is_saved_and_rebuilt() {
    let mut sim = classic_pair(150);
    // A closed tetrahedron (outward faces) below the spheres, rising.
    let vertices = [
        Vector::new(0.0, -0.3, 0.0),
        Vector::new(0.05, -0.3, 0.0),
        Vector::new(0.0, -0.25, 0.0),
        Vector::new(0.0, -0.3, 0.05),
    ];
    let triangles = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    let mesh = acme_collide::MeshObstacle::new(&vertices, &triangles).unwrap();
    let i = sim
        .add_moving_obstacle(
            Obstacle::TriMesh(Box::new(mesh)),
            PrescribedMotion::Velocity(Vector::new(0.0, 1.0, 0.0)),
        )
        .unwrap();
    sim.run_until(sim.time() + 1e-4).unwrap();
    let restored = Simulation::restore(&sim.save().unwrap()).unwrap();
    let origin = |s: &Simulation| match &s.obstacles()[i] {
        Obstacle::TriMesh(m) => m.origin(),
        other => panic!("{other:?}"),
    };
    assert!(origin(&sim).y > -0.275, "the mesh must have moved");
    assert_eq!(origin(&restored), origin(&sim));
    let p = Vector::new(0.01, -0.29, 0.01) + (origin(&sim) - Vector::new(0.025, -0.275, 0.025));
    assert_eq!(
        format!("{:?}", restored.obstacles()[i].signed_distance(p)),
        format!("{:?}", sim.obstacles()[i].signed_distance(p))
    );
    resumes_bit_exactly(sim, 30);
}

/// A fracture piece may have complete cells and no surface patches (a chunk from the inside of
/// its parent); the step accepts it, since it keeps its parent's standing, and so must a
/// restore. Found when the default β was tried at 2: this test's plate then shed such a piece
/// and its checkpoint was refused as `Inconsistent` (docs/contact.md §5).
#[test]
fn a_piece_without_a_surface_is_restored() {
    let (mut sim, broken) = impact(Mode::Modern, 20.0, 1.5, 300);
    assert!(broken > 0);
    let (handle, _) = sim
        .scene()
        .iter()
        .max_by_key(|(_, b)| b.particle_count())
        .unwrap();
    let body = sim.scene_mut().get_mut(handle).unwrap();
    body.surface = acme_core::EmbeddedSurface::empty(
        body.dim,
        body.surface.lattice_origin,
        body.surface.cell_size,
    );
    // The running simulation takes the piece as it is ...
    sim.validate().unwrap();
    // ... and its checkpoint restores and runs on bit for bit.
    resumes_bit_exactly(sim, 50);
}
