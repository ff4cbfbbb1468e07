//! Issue 14 item 3: errors that name the real cause. Each input below was once misreported:
//! a zero particle mass as an invalid `timestep.trial`, a position of 1e300 as an invalid
//! `timestep`, a NaN velocity as a non-finite position by index, and an unstable unchecked
//! step as "d_t is too small for the scene's size".

use acme_core::statics::block_grid;
use acme_core::{Body, Dim, LatticeOptions, Material, Mode, Scene, Vector};
use acme_sim::{BodyItem, ContactModel, SimConfig, SimError, Simulation, TimestepRule};

fn block() -> Body {
    let m = Material::builder("block")
        .density(1000.0)
        .young_modulus(1e6)
        .build()
        .unwrap();
    Body::from_grid(
        &block_grid(Dim::Three, [2, 2, 2], 0.01),
        &m,
        &LatticeOptions::modern(),
    )
    .unwrap()
}

fn bumper(mode: Mode) -> SimConfig {
    SimConfig {
        contact: ContactModel::Bumper { tolerance: None },
        ..SimConfig::for_mode(mode)
    }
}

fn invalid_body(body: Body, config: SimConfig) -> (String, BodyItem, &'static str, String) {
    let mut scene =
        Scene::with_extents(Dim::Three, (Vector::splat(-1.0), Vector::splat(1.0))).unwrap();
    scene.insert(body).unwrap();
    match Simulation::new(scene, config) {
        Err(SimError::InvalidBody {
            body,
            item,
            field,
            reason,
            ..
        }) => (body, item, field, reason),
        Err(other) => panic!("expected InvalidBody, got {other}"),
        Ok(_) => panic!("accepted"),
    }
}

#[test]
fn a_zero_mass_names_the_particle_and_the_mass() {
    for mode in [Mode::Modern, Mode::Classic] {
        let mut b = block();
        b.particles.mass[3] = 0.0;
        let (body, item, field, _) = invalid_body(b, bumper(mode));
        assert_eq!(
            (body.as_str(), item, field),
            ("block", BodyItem::Particle(3), "particles.mass")
        );
    }
}

#[test]
fn a_position_beyond_the_coordinate_limit_names_the_position() {
    let mut b = block();
    b.particles.position[1] = Vector::new(1e300, 0.0, 0.0);
    let (_, item, field, reason) = invalid_body(b, bumper(Mode::Modern));
    assert_eq!((item, field), (BodyItem::Particle(1), "particles.position"));
    assert!(reason.contains("MAX_COORDINATE"), "{reason}");
}

#[test]
fn a_nan_velocity_names_the_body_the_particle_and_the_velocity() {
    let mut b = block();
    b.particles.velocity[5] = Vector::new(f64::NAN, 0.0, 0.0);
    let (body, item, field, _) = invalid_body(b, bumper(Mode::Modern));
    assert_eq!(
        (body.as_str(), item, field),
        ("block", BodyItem::Particle(5), "particles.velocity")
    );
}

#[test]
fn an_unstable_unchecked_step_says_how_far_past_the_bound_it_is() {
    let mut b = block();
    b.particles.velocity[0] = Vector::new(1.0, 0.0, 0.0);
    let mut scene = Scene::new(Dim::Three);
    scene.insert(b).unwrap();
    let config = SimConfig {
        timestep: TimestepRule::FixedUnchecked(1e-2),
        ..bumper(Mode::Modern)
    };
    let mut sim = Simulation::new(scene, config).unwrap();
    let bound = sim.stability_bound();
    match sim.run_until(1.0) {
        Err(SimError::Unstable { body, reason, .. }) => {
            assert_eq!(body, "block");
            let ratio = format!("{:.3} × the stability bound", 1e-2 / bound);
            assert!(reason.contains(&ratio), "{reason} (expected “{ratio}”)");
        }
        Err(SimError::EnergyGain { stage, .. }) => {
            assert_eq!(stage, acme_sim::EnergySource::Integration);
        }
        other => panic!("expected Unstable, got {other:?}"),
    }
}
