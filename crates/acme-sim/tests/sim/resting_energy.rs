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
    let r = 0.01;
    let rubber = Material::builder("disc")
        .density(1100.0)
        .young_modulus(10e6)
        .restitution(0.5)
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
    while sim.time() < until {
        let report = sim.step().unwrap();
        assert!(report.damping_work <= 0.0, "{report:?}");
        assert!(report.internal_damping_work <= 0.0, "{report:?}");
        booked += report.damping_work + report.internal_damping_work;
        let e = sim.energy().total();
        low = low.min(e);
        worst_rise = worst_rise.max(e - low);
    }
    let lost = e0 - sim.energy().total();
    let work = sim.work();
    println!("{dim:?}: {work:?}, residual {:e}", work.residual());
    assert!(booked < 0.0, "the dissipative forces did no work");
    assert!((work.contact_damping + work.internal_damping - booked).abs() <= 1e-12 * lost);
    assert!(
        work.residual().abs() <= 1e-2 * work.scale,
        "residual {:e} J of {:e} J in play",
        work.residual(),
        work.scale
    );
    (released, worst_rise, lost)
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
