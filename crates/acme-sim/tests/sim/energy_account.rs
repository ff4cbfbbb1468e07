//! Issue 11: the energy account and the watchdog's energy balance. The account books the work
//! of every force that is not conservative (contact damping, the springs' dashpots, damage);
//! what it cannot explain is the residual, which the watchdog checks and, when it grows past
//! `SimConfig::energy_balance` of the energy in play, stops the run naming what made energy.

use acme_core::statics::block_grid;
use acme_core::{Body, Dim, LatticeOptions, Material, Mode, Scene, Vector};
use acme_sim::{EnergySource, InternalDamping, SimConfig, SimError, Simulation, TimestepRule};

/// Two equal particles joined by one spring (the classic stencil on a 2 × 1 × 1 grid),
/// stretched by 1 % of a cell.
fn spring_pair(config: SimConfig) -> (Simulation, f64) {
    let grid = block_grid(Dim::Three, [2, 1, 1], 0.01);
    let m = Material::builder("pair")
        .density(1000.0)
        .young_modulus(1e6)
        .build()
        .unwrap();
    let options = LatticeOptions {
        mode: Mode::Modern,
        ..LatticeOptions::classic()
    };
    let mut body = Body::from_grid(&grid, &m, &options).unwrap();
    assert_eq!((body.particle_count(), body.spring_count()), (2, 1));
    let w0 = (2.0 * body.springs.stiffness[0] / body.particles.mass[0]).sqrt();
    body.particles.position[1].x += 1e-4;
    let mut scene =
        Scene::with_extents(Dim::Three, (Vector::splat(-0.1), Vector::splat(0.1))).unwrap();
    scene.insert(body).unwrap();
    (Simulation::new(scene, config).unwrap(), w0)
}

#[test]
fn the_bound_of_a_damped_spring_is_the_damped_oscillators() {
    // Central differences on `μẍ + cẋ + kx = 0` are stable up to ω·dt = 2(√(1 + ζ²) − ζ).
    for zeta in [0.0, 0.1, 0.3, 0.7] {
        let config = SimConfig {
            internal_damping: InternalDamping::Ratio(zeta),
            ..SimConfig::modern()
        };
        let (sim, w0) = spring_pair(config);
        let expected = 2.0 / w0 * ((1.0 + zeta * zeta).sqrt() - zeta);
        let bound = sim.stability_bound();
        assert!(
            (bound / expected - 1.0).abs() < 1e-12,
            "ζ = {zeta}: {bound:e} against {expected:e}"
        );
    }
}

#[test]
fn an_elastic_run_books_no_work_and_its_residual_stays_small() {
    let config = SimConfig {
        internal_damping: InternalDamping::None,
        ..SimConfig::modern()
    };
    let (mut sim, _) = spring_pair(config);
    let before = sim.work();
    assert_eq!(before.residual(), 0.0);
    sim.run_until(0.01).unwrap();
    let w = sim.work();
    assert_eq!(
        (w.contact_damping, w.internal_damping, w.damage),
        (0.0, 0.0, 0.0)
    );
    // Velocity Verlet at half the bound keeps a spring's energy to (ω·dt)²/8 = 1/8 of its
    // oscillation, in phase; the residual is that error, no drift.
    assert!(w.residual().abs() <= 0.13 * w.scale, "{w:?}");
}

#[test]
fn the_dashpot_books_what_the_spring_loses() {
    let config = SimConfig {
        internal_damping: InternalDamping::Ratio(0.05),
        ..SimConfig::modern()
    };
    let (mut sim, _) = spring_pair(config);
    let mut booked = 0.0;
    while sim.time() < 0.01 {
        let r = sim.step().unwrap();
        assert!(r.internal_damping_work <= 0.0);
        booked += r.internal_damping_work;
    }
    let w = sim.work();
    assert!((w.internal_damping - booked).abs() < 1e-15);
    let lost = w.start - w.now;
    // Most of the oscillation is gone after ~100 periods at ζ = 0.05, and the dashpot's
    // booked work is that loss to the integrator's error.
    assert!(lost > 0.9 * w.start, "{w:?}");
    assert!(
        (booked + lost).abs() < 0.05 * lost,
        "booked {booked:e}, lost {lost:e}"
    );
}

#[test]
fn a_step_past_the_bound_is_stopped_as_energy_made_by_the_integration() {
    let mut config = SimConfig {
        internal_damping: InternalDamping::None,
        ..SimConfig::modern()
    };
    // The blow-up factor would let a slow growth run for long: the balance stops it first.
    config.energy_blowup = 1e12;
    let (probe, w0) = spring_pair(config.clone());
    drop(probe);
    config.timestep = TimestepRule::FixedUnchecked(2.05 / w0);
    let (mut sim, _) = spring_pair(config);
    let err = sim.run_until(1.0).unwrap_err();
    match err {
        SimError::EnergyGain {
            stage,
            gained,
            scale,
            limit,
            ..
        } => {
            assert_eq!(stage, EnergySource::Integration);
            assert!(gained > limit * scale, "{err}");
            assert_eq!(limit, 0.5);
        }
        other => panic!("expected EnergyGain, got {other}"),
    }
}

#[test]
fn config_errors_name_the_field() {
    for (config, field) in [
        (
            SimConfig {
                internal_damping: InternalDamping::Ratio(-0.1),
                ..SimConfig::modern()
            },
            "internal_damping",
        ),
        (
            SimConfig {
                energy_balance: Some(f64::NAN),
                ..SimConfig::modern()
            },
            "energy_balance",
        ),
        (
            SimConfig {
                energy_balance: Some(0.0),
                ..SimConfig::modern()
            },
            "energy_balance",
        ),
    ] {
        let scene = Scene::new(Dim::Three);
        match Simulation::new(scene, config) {
            Err(SimError::InvalidParameter { field: f, .. }) => assert_eq!(f, field),
            Err(other) => panic!("{field}: {other}"),
            Ok(_) => panic!("{field}: accepted"),
        }
    }
}

#[test]
fn from_restitution_damps_lossy_materials_only() {
    use acme_sim::ContactDamping;
    let d = InternalDamping::FromRestitution;
    assert_eq!(d.ratio(1.0, ContactDamping::WaltonBraun), None);
    assert_eq!(d.ratio(0.5, ContactDamping::None), None);
    assert_eq!(d.ratio(0.5, ContactDamping::ClassicSpring), None);
    let z = d.ratio(0.5, ContactDamping::WaltonBraun).unwrap();
    // VALIDATION.md §4: e = 0.5 ↔ ζ = 0.21545.
    assert!((z - 0.21545).abs() < 5e-6, "{z}");
    assert_eq!(
        InternalDamping::Ratio(0.0).ratio(0.5, ContactDamping::Dashpot),
        None
    );
    assert_eq!(
        InternalDamping::None.ratio(0.5, ContactDamping::Dashpot),
        None
    );
}
