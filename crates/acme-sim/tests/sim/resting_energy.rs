//! Issue 11: the default pair damping never adds energy. A rubber disc (2D) and a rubber
//! sphere (3D) with e = 0.5 dropped onto a half-space floor under gravity, default modern
//! configuration. Before the damping moved to the centres of mass (contact.rs,
//! `centre_damping`), the disc's energy fell as it bounced and then, resting on the floor,
//! climbed back above where it started (internal vibration pumped by the contact's factor).
//!
//! Checked: the total energy (kinetic + springs + gravity + contact layers) never rises above
//! its running minimum by more than 1e-3 of the potential energy the drop releases, and at
//! least half of the drop energy is gone by the end (the bounces dissipate); the contact
//! damping and the springs' dashpots (on by default for e < 1) never do positive work in a
//! step; the energy account closes: what the dissipative forces booked is what the energy lost,
//! to 1 % of the energy in play (the rest is the integrator's error on the elastic forces).

use acme_collide::Obstacle;
use acme_core::{Body, LatticeOptions, Material, Scene};
use acme_shape::{Circle, Dim, RasterOptions, Solid, Sphere, Vector};
use acme_sim::{SimConfig, Simulation};
use glam::DVec2;

fn drop_on_floor(dim: Dim, cells: usize, until: f64) -> (f64, f64, f64) {
    let (released, rise, lost, _) = drop_with_friction(dim, cells, until, 0.0);
    (released, rise, lost)
}

/// As `drop_on_floor` with friction `mu`; also returns the largest kinetic energy over the last
/// 20 ms.
fn drop_with_friction(dim: Dim, cells: usize, until: f64, mu: f64) -> (f64, f64, f64, f64) {
    let r = 0.01;
    let rubber = Material::builder("disc")
        .density(1100.0)
        .young_modulus(10e6)
        .restitution(0.5)
        .friction(mu, mu)
        .build()
        .unwrap();
    let solid = match dim {
        Dim::Two => Solid::from_shell(Circle::new(DVec2::ZERO, r).unwrap()),
        Dim::Three => Solid::from_shell(Sphere::new(Vector::ZERO, r).unwrap()),
    };
    let grid = solid
        .rasterize(&RasterOptions {
            cells,
            ..Default::default()
        })
        .unwrap();
    let mut body = Body::from_grid(&grid, &rubber, &LatticeOptions::modern()).unwrap();
    body.embed_surface(&solid.surface_patches(grid.cell_size / 2.0).unwrap())
        .unwrap();
    let mass = body.total_mass();
    let mut scene = Scene::with_extents(dim, (Vector::splat(-1.0), Vector::splat(1.0))).unwrap();
    scene.insert(body).unwrap();
    let g = 9.81;
    let config = SimConfig {
        gravity: Vector::new(0.0, -g, 0.0),
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(scene, config).unwrap();
    let drop = 0.005;
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::new(0.0, -r - drop, 0.0),
        normal: Vector::Y,
    })
    .unwrap();
    let released = mass * g * drop;
    let e0 = sim.energy().total();
    let (mut low, mut worst_rise) = (e0, 0.0_f64);
    let mut booked = 0.0;
    let mut late_kinetic: f64 = 0.0;
    while sim.time() < until {
        let report = sim.step().unwrap();
        if sim.time() > until - 0.02 {
            late_kinetic = late_kinetic.max(sim.energy().kinetic);
        }
        assert!(report.damping_work <= 0.0, "{report:?}");
        assert!(report.internal_damping_work <= 0.0, "{report:?}");
        booked += report.damping_work + report.internal_damping_work + report.friction_work;
        let e = sim.energy().total();
        low = low.min(e);
        worst_rise = worst_rise.max(e - low);
    }
    let lost = e0 - sim.energy().total();
    let work = sim.work();
    println!("{dim:?}: {work:?}, residual {:e}", work.residual());
    assert!(booked < 0.0, "the dissipative forces did no work");
    assert!(
        (work.contact_damping + work.internal_damping + work.friction - booked).abs()
            <= 1e-12 * lost,
        "{work:?} against {booked:e}"
    );
    assert!(
        work.residual().abs() <= 1e-2 * work.scale,
        "residual {:e} J of {:e} J in play",
        work.residual(),
        work.scale
    );
    (released, worst_rise, lost, late_kinetic)
}

#[test]
fn a_disc_resting_on_the_floor_gains_no_energy() {
    let (released, rise, lost) = drop_on_floor(Dim::Two, 17, 0.15);
    println!("disc: released {released:e} J, worst rise {rise:e} J, lost {lost:e} J");
    assert!(rise <= 1e-3 * released, "rise {rise:e} J of {released:e} J");
    assert!(lost >= 0.5 * released, "lost {lost:e} J of {released:e} J");
}

#[test]
fn a_sphere_resting_on_the_floor_gains_no_energy() {
    let (released, rise, lost) = drop_on_floor(Dim::Three, 9, 0.06);
    println!("sphere: released {released:e} J, worst rise {rise:e} J, lost {lost:e} J");
    assert!(rise <= 1e-3 * released, "rise {rise:e} J of {released:e} J");
    assert!(lost >= 0.5 * released, "lost {lost:e} J of {released:e} J");
}

#[test]
fn a_disc_with_friction_comes_to_rest_on_the_floor() {
    // Without friction a resting disc keeps rocking (a rigid rotation about the contact that no
    // damper sees: docs/contact.md, "Not yet at rest"); with it, the rocking stops. Issue 11's
    // bar: kinetic energy below 1e-6 of the potential energy released.
    let (released, rise, _, late) = drop_with_friction(Dim::Two, 17, 0.2, 0.5);
    println!(
        "disc, μ = 0.5: released {released:e} J, worst rise {rise:e} J, kinetic at the end {late:e} J"
    );
    assert!(rise <= 1e-3 * released, "rise {rise:e} J of {released:e} J");
    assert!(
        late < 1e-6 * released,
        "kinetic {late:e} J of {released:e} J"
    );
}

/// The pile: 25 rubber discs (17 cells across, e = 0.5, μ = 0.5) dropped into a box of
/// three half-spaces under the default configuration come to rest. Long (about 2 minutes in
/// release): `cargo test -p acme-sim --release --test sim -- --ignored pile`. Passes since the
/// modern step rule holds its step (session 5: kinetic energy 3.6e-11 J at the end, 2.5e-8 of
/// the 1.43e-3 J released); before, the pile reached 6e-7 of it at 0.54 s, then its energy
/// rose by 1.3e-4 of it and came back as motion (docs/contact.md, "At rest, with friction").
#[test]
#[ignore = "about 2 minutes in release; the scene is pile_probe 25 0.6 0 2d 0.5"]
fn a_pile_of_discs_with_friction_comes_to_rest() {
    let r = 0.01;
    let g = 9.81;
    let rubber = Material::builder("disc")
        .density(1100.0)
        .young_modulus(10e6)
        .restitution(0.5)
        .friction(0.5, 0.5)
        .build()
        .unwrap();
    let config = SimConfig {
        gravity: Vector::new(0.0, -g, 0.0),
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(Scene::new(Dim::Two), config).unwrap();
    let pitch = 2.3 * r;
    for k in 0..25 {
        let (i, j) = (k % 5, k / 5);
        let x = (i as f64 - 2.0) * pitch + 0.001 * (j % 2) as f64;
        let y = r + 0.002 + j as f64 * pitch;
        let solid = Solid::from_shell(Circle::new(DVec2::new(x, y), r).unwrap());
        sim.add_body(&Body::builder(&solid, &rubber).cells(17))
            .unwrap();
    }
    let half = 5.0 * pitch / 2.0 + 0.002;
    for (point, normal) in [
        (Vector::ZERO, Vector::Y),
        (Vector::new(-half, 0.0, 0.0), Vector::X),
        (Vector::new(half, 0.0, 0.0), -Vector::X),
    ] {
        sim.add_obstacle(Obstacle::HalfSpace { point, normal })
            .unwrap();
    }
    let e0 = sim.energy().total();
    let (mut low, mut rise, mut late) = (e0, 0.0_f64, 0.0_f64);
    while sim.time() < 0.6 {
        sim.step().unwrap();
        let e = sim.energy();
        low = low.min(e.total());
        rise = rise.max(e.total() - low);
        if sim.time() > 0.58 {
            late = late.max(e.kinetic);
        }
    }
    let released = e0 - sim.energy().total();
    println!("pile: released {released:e} J, worst rise {rise:e} J, kinetic at the end {late:e} J");
    assert!(rise <= 1e-3 * released, "rise {rise:e} of {released:e}");
    assert!(late < 1e-6 * released, "kinetic {late:e} of {released:e}");
}

/// Issue 14's stress table: with dissipation off, a frictionless disc resting on the floor
/// keeps its energy over 2.5·10⁵ steps (2.6 s). Before the modern step rule held its step
/// (pipeline/timestep.rs, `StepHold`), the step followed the contact's flickering stiffness
/// (±10 % from step to step), leapfrog's energy error walked instead of oscillating, and the
/// disc gained a third of its energy by 2.75 s (the watchdog stopped it at 2.3 s); at a fixed
/// step it kept it to 1e-4.
#[test]
fn a_disc_resting_without_dissipation_keeps_its_energy_for_a_quarter_million_steps() {
    let config = SimConfig {
        damping: acme_sim::ContactDamping::None,
        internal_damping: acme_sim::InternalDamping::None,
        gravity: Vector::new(0.0, -9.81, 0.0),
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(Scene::new(Dim::Two), config).unwrap();
    let rubber = Material::builder("disc")
        .density(1100.0)
        .young_modulus(10e6)
        .build()
        .unwrap();
    let disc = Circle::new(DVec2::new(0.0, 0.0101), 0.01).unwrap();
    sim.add_body(&Body::builder(&Solid::from_shell(disc), &rubber).cells(9))
        .unwrap();
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Y,
    })
    .unwrap();
    let e0 = sim.energy().total();
    let mut worst: f64 = 0.0;
    while sim.steps() < 250_000 {
        sim.step().unwrap();
        if sim.steps().is_multiple_of(1000) {
            worst = worst.max((sim.energy().total() - e0).abs());
        }
    }
    // Measured: 3e-8 J of 8.3e-5 J (3.6e-4); the bound is 1e-3 of the start. Issue 11's target
    // for contact scenes with dissipation off, 1e-4, is not met yet (the old rule: 0.34).
    assert!(
        worst < 1e-3 * e0,
        "|ΔE| reached {worst:.3e} J of {e0:.3e} J"
    );
}
