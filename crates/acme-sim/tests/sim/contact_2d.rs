//! A 2D lattice is a plate one cell thick: its masses are ρ·l³ and its springs Y·l. Its
//! embedded-surface contact must press with the same plate, so a flat face of width W pushed
//! δ into a wall feels `κ·(W·l)·δ = β·E·W·δ` (κ = β·E/l), whatever the cell size. The curve's
//! patches carry only their length; contact.rs multiplies it by l. Without that the force came
//! out 1/l times too large (×20 at l = 5 mm).

use acme_collide::Obstacle;
use acme_core::{Body, LatticeOptions, Material, Scene};
use acme_shape::{Dim, Polygon, RasterOptions, Solid, Vector};
use acme_sim::{SimConfig, Simulation, TimestepRule};
use glam::DVec2;

/// Total contact force on a W-wide square pressed `delta` into the half-space y ≤ 0, from one
/// tiny step out of rest: F = Δp/dt.
fn wall_force(cells: usize, delta: f64) -> f64 {
    let w = 0.1;
    let y0 = -delta;
    let square = Polygon::new(vec![
        DVec2::new(-0.5 * w, y0),
        DVec2::new(0.5 * w, y0),
        DVec2::new(0.5 * w, y0 + w),
        DVec2::new(-0.5 * w, y0 + w),
    ])
    .unwrap();
    let material = Material::builder("block")
        .density(1000.0)
        .young_modulus(1e6)
        .restitution(1.0)
        .build()
        .unwrap();
    let body = Body::from_solid(
        &Solid::from_shell(square),
        &RasterOptions {
            cells,
            ..Default::default()
        },
        &material,
        &LatticeOptions::modern(),
    )
    .unwrap();
    let mut scene = Scene::with_extents(
        Dim::Two,
        (Vector::new(-0.2, -0.2, 0.0), Vector::new(0.2, 0.2, 0.0)),
    )
    .unwrap();
    let h = scene.insert(body).unwrap();
    let config = SimConfig {
        gravity: Vector::ZERO,
        timestep: TimestepRule::Fixed(1e-9),
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(scene, config).unwrap();
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Y,
    })
    .unwrap();
    let report = sim.step().unwrap();
    let p = sim.scene().get(h).unwrap().momentum();
    p.y / report.dt
}

#[test]
fn a_2d_face_presses_with_the_plate_one_cell_thick() {
    let delta = 1e-5;
    // β = 1 (SimConfig::modern), E = 1 MPa, W = 0.1 m.
    let expected = 1e6 * 0.1 * delta;
    for cells in [10, 20] {
        let f = wall_force(cells, delta);
        assert!(
            (f / expected - 1.0).abs() < 0.02,
            "{cells} cells: F = {f} N, β·E·W·δ = {expected} N"
        );
    }
}
