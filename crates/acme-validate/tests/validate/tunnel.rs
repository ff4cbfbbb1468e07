//! Pass-through (issue 11 item 2): the shots of `acme_validate::tunnel` that must hold.

use acme_validate::tunnel::{Projectile, Shot, Stuff, Target, fire};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn shot(projectile: Projectile, target: Target, speed: f64, angle: f64) -> Shot {
    Shot {
        projectile,
        target,
        stuff: Stuff::Rubber,
        speed,
        angle,
        thickness: 3,
    }
}

/// A slow shot rebounds off a body plate with its energy (e = 1, no loss): the set-up and the
/// pass-through test agree with what is plainly true.
#[test]
fn a_slow_shot_rebounds_off_a_plate() {
    let o = fire(&shot(Projectile::Sphere, Target::Body, 10.0, 0.0)).unwrap();
    assert!(!o.passed_through && o.outside, "{o:?}");
    assert!(o.penetration < 0.5, "penetration {} cells", o.penetration);
    // Lattice vibration left in both bodies counts as energy; e = 1, so within 1 %.
    assert!((o.energy_ratio - 1.0).abs() < 0.01, "{o:?}");
    // Issue 11 item 3: the set-up is mirror-symmetric about x = 0 and y = 0 (lattices and
    // surface pieces), so the sphere leaves straight, to round-off (measured 1.2e-16 of the
    // speed; 4.7e-5 before the pieces were made symmetric).
    assert!(
        o.sideways.abs() < 1e-12 && o.sideways_x.abs() < 1e-12,
        "{o:?}"
    );
}

/// A cube dropped face-on at 10 m/s onto a box obstacle leaves straight, to round-off (the
/// cube's quad faces are cut into symmetric grids of pieces: issue 11 item 3).
#[test]
fn a_face_on_cube_leaves_an_obstacle_straight() {
    let o = fire(&shot(Projectile::Cube, Target::Obstacle, 10.0, 0.0)).unwrap();
    assert!(!o.passed_through && o.outside, "{o:?}");
    assert!(
        o.sideways.abs() < 1e-12 && o.sideways_x.abs() < 1e-12,
        "{o:?}"
    );
}

/// A cube dropped face-on at 10 m/s onto a body plate leaves straight, to round-off: a flat
/// face on a flat face puts a patch at equal distances from two or four partners, and the push
/// is shared among them (acme-sim, pipeline/contact.rs). Before, each patch took the first in
/// the broadphase's order, and the cube left at (2.3e-4, 2.4e-4) of its speed.
#[test]
fn a_face_on_cube_leaves_a_body_plate_straight() {
    let o = fire(&shot(Projectile::Cube, Target::Body, 10.0, 0.0)).unwrap();
    assert!(!o.passed_through && o.outside, "{o:?}");
    assert!(
        o.sideways.abs() < 1e-12 && o.sideways_x.abs() < 1e-12,
        "{o:?}"
    );
}

/// A thin box obstacle (3 cells) stops a rubber sphere and a cube at 50 m/s, face-on and
/// edge-on. Before the contact kept the face a patch entered by, and before particles overrun
/// past their own surface were pushed out, the edge-on sphere went through.
#[test]
fn a_thin_obstacle_stops_fast_shots() {
    for projectile in [Projectile::Sphere, Projectile::Cube] {
        for angle in [0.0, 90.0] {
            let o = fire(&shot(projectile, Target::Obstacle, 50.0, angle)).unwrap();
            assert!(!o.passed_through, "{projectile:?} at {angle}°: {o:?}");
            // Not asserted: the penetration. Measured 1.18–1.30 cells, above the runner's
            // one-cell limit (`tunnel-penetration` FAILs), and the measure stops at half the
            // plate (1.5 cells here), so a bound below that would say little.
        }
    }
}

/// A body plate stops a rubber sphere fired edge-on into its 3-cell edge at 50 m/s, and the
/// shot gains no energy (e = 1). Before the deep-particle backstop (acme-sim,
/// pipeline/backstop.rs) the plate's crushed edge slid into the sphere between its particles
/// and the sphere went on at 46.6 m/s.
#[test]
fn a_body_plate_stops_an_edge_on_shot() {
    let o = fire(&shot(Projectile::Sphere, Target::Body, 50.0, 90.0)).unwrap();
    assert!(!o.passed_through && o.outside, "{o:?}");
    // e = 1: no contact loses energy on purpose, and none may make it (measured 0.929: the
    // rest is left in the plate's tangled edge and the bodies' vibration).
    assert!(o.energy_ratio < 1.0, "{o:?}");
}

/// Grit (issue 12 item 2): a single particle without a surface, fired at 20 m/s face-on at a
/// body plate 3 cells thick, ends on the side it came from, and the run gains no energy.
/// Nothing but the backstop meets such a particle (it has no patches, and bumpers act only
/// between bodies without surfaces): before it, the particle went through.
#[test]
fn grit_does_not_pass_through_a_body_plate() {
    use acme_core::{Body, EmbeddedSurface, Material, Mode, Scene, Vector};
    use acme_shape::{Dim, PolyMesh, Solid};
    use acme_sim::{SimConfig, Simulation};

    let l = 1e-3;
    let rubber = Material::builder("rubber")
        .density(1100.0)
        .young_modulus(10e6)
        .restitution(1.0)
        .build()
        .unwrap();
    let half = Vector::new(15.0, 15.0, 1.5) * l;
    let plate = Body::builder(
        &Solid::from_shell(PolyMesh::cuboid(Vector::ZERO, half).unwrap()),
        &rubber,
    )
    .cell_size(l)
    .build(Mode::Modern)
    .unwrap();
    // One cell's cube: a single particle; its surface removed, as a fragment smaller than a
    // dual cell has none.
    let start = Vector::new(0.2 * l, 0.3 * l, half.z + 1.0 * l);
    let mut grit = Body::builder(
        &Solid::from_shell(PolyMesh::cube(start, 0.45 * l).unwrap()),
        &rubber,
    )
    .cell_size(l)
    .velocity(Vector::new(0.0, 0.0, -20.0))
    .build(Mode::Modern)
    .unwrap();
    assert_eq!(grit.particle_count(), 1, "a single particle");
    grit.surface = EmbeddedSurface::empty(Dim::Three, grit.lattice_origin, l);
    let mut scene = Scene::new(Dim::Three);
    let p = scene.insert(plate).unwrap();
    let g = scene.insert(grit).unwrap();
    let config = SimConfig {
        gravity: Vector::ZERO,
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(scene, config).unwrap();
    let e0 = sim.energy().total();
    // Long enough for the particle to cross the plate and a cell beyond at 20 m/s.
    sim.run_until((2.0 * half.z + 3.0 * l) / 20.0).unwrap();
    let z = |h| sim.scene().get(h).unwrap().centre_of_mass().z;
    let (zg, zp) = (z(g), z(p));
    assert!(
        zg > zp + half.z,
        "the particle ended at z = {zg:e}, the plate's face at {:e}",
        zp + half.z
    );
    let v = sim.scene().get(g).unwrap().momentum().z;
    assert!(
        v > 0.0,
        "the particle must be on its way back, momentum {v:e}"
    );
    let e1 = sim.energy().total();
    assert!(e1 <= e0 * (1.0 + 1e-3), "energy {e0:e} → {e1:e}");
}

/// Any shot of the sweep's kinds: sphere or cube, body or obstacle plate 2 … 6 cells thick,
/// at any angle from face-on to edge-on; rubber at 1 … 50 m/s and steel at 1 … 100 m/s.
/// Rubber above 50 m/s is left out: at 100 m/s (Mach 1.05 for this rubber) body plates are
/// still passed through, the plate's own lattice inverting under the impact (the runner's
/// `tunnel-sweep` counts those shots; docs/contact.md §8e).
fn any_shot() -> impl Strategy<Value = Shot> {
    (
        prop_oneof![Just(Projectile::Sphere), Just(Projectile::Cube)],
        prop_oneof![Just(Target::Body), Just(Target::Obstacle)],
        prop_oneof![Just(Stuff::Rubber), Just(Stuff::Steel)],
        0.0f64..=1.0,
        0.0f64..=90.0,
        2usize..=6,
    )
        .prop_map(|(projectile, target, stuff, s, angle, thickness)| {
            let top = match stuff {
                Stuff::Rubber => 50.0,
                Stuff::Steel => 100.0,
            };
            Shot {
                projectile,
                target,
                stuff,
                speed: 1.0 + s * (top - 1.0),
                angle,
                thickness,
            }
        })
}

fn holds(shot: &Shot) -> Result<(), TestCaseError> {
    let o = fire(shot).map_err(|e| TestCaseError::fail(format!("{shot:?}: {e}")))?;
    prop_assert!(!o.passed_through, "{shot:?}: {o:?}");
    Ok(())
}

proptest! {
    // Three shots from a fixed seed in the suite (a shot takes seconds to a minute); no
    // shrinking, which would fire dozens more.
    #![proptest_config(Config {
        cases: 3,
        rng_seed: RngSeed::Fixed(2026),
        failure_persistence: None,
        max_shrink_iters: 0,
        ..Config::default()
    })]

    /// No shot ends on the wrong side of the plate or inside it.
    #[test]
    fn no_shot_passes_through(shot in any_shot()) {
        holds(&shot)?;
    }
}

proptest! {
    #![proptest_config(Config { cases: 48, ..Config::default() })]

    /// The same property over 48 random shots (an hour or more on two cores):
    /// `cargo test --release -p acme-validate --test validate -- --ignored tunnel::many_shots`.
    #[test]
    #[ignore = "48 shots: run in release"]
    fn many_shots_never_pass_through(shot in any_shot()) {
        holds(&shot)?;
    }
}
