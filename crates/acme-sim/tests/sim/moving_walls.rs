//! Issue 11 item 5: obstacles on a prescribed path and the loads the bodies put on every
//! obstacle. A body at rest on the floor loads it with its weight (momentum balance: the
//! floor's reaction is all that holds the weight); a wall that moves pushes a body and does work
//! on it, which the energy account books as external.

use std::sync::Arc;

use acme_collide::Obstacle;
use acme_core::{Body, Material, Scene};
use acme_shape::{Circle, Dim, Solid, Vector};
use acme_sim::{PrescribedMotion, SimConfig, SimError, Simulation};
use glam::DVec2;

fn rubber() -> Material {
    Material::builder("disc")
        .density(1100.0)
        .young_modulus(10e6)
        .restitution(0.5)
        .build()
        .unwrap()
}

fn disc(sim: &mut Simulation, x: f64, y: f64) -> acme_core::BodyHandle {
    let solid = Solid::from_shell(Circle::new(DVec2::new(x, y), 0.01).unwrap());
    sim.add_body(&Body::builder(&solid, &rubber()).cells(13))
        .unwrap()
}

#[test]
fn a_pile_at_rest_loads_the_floor_with_its_weight() {
    let g = 9.81;
    let config = SimConfig {
        gravity: Vector::new(0.0, -g, 0.0),
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(Scene::new(Dim::Two), config).unwrap();
    // Three discs: two side by side on the floor, one on top, between two walls.
    for (x, y) in [(-0.0105, 0.0102), (0.0105, 0.0102), (0.0, 0.0290)] {
        disc(&mut sim, x, y);
    }
    let floor = sim
        .add_obstacle(Obstacle::HalfSpace {
            point: Vector::ZERO,
            normal: Vector::Y,
        })
        .unwrap();
    for side in [-1.0, 1.0] {
        sim.add_obstacle(Obstacle::HalfSpace {
            point: Vector::new(side * 0.0212, 0.0, 0.0),
            normal: Vector::new(-side, 0.0, 0.0),
        })
        .unwrap();
    }
    let weight: f64 = sim.scene().iter().map(|(_, b)| b.total_mass()).sum::<f64>() * g;
    sim.run_until(0.15).unwrap();
    // Averaged over 50 ms of rest (the contacts still ring a little).
    let (mut impulse, mut time) = (Vector::ZERO, 0.0);
    while sim.time() < 0.2 {
        let r = sim.step().unwrap();
        impulse += sim.obstacle_loads()[floor].force * r.dt;
        time += r.dt;
    }
    let load = impulse / time;
    println!("floor load {load} N, weight {weight} N");
    // The floor is pushed down by the weight, within 1 %; the walls take no vertical load
    // (frictionless), and the floor no sideways one.
    assert!(
        (-load.y / weight - 1.0).abs() < 0.01,
        "{load} against {weight}"
    );
    assert!(load.x.abs() < 0.01 * weight, "{load}");
    for wall in [1, 2] {
        assert!(sim.obstacle_loads()[wall].force.y.abs() < 1e-12 * weight);
    }
}

#[test]
fn a_moving_wall_pushes_a_body_and_its_work_is_booked() {
    let mut sim = Simulation::new(Scene::new(Dim::Two), SimConfig::modern()).unwrap();
    let h = disc(&mut sim, 0.0, 0.0);
    let speed = 1.0;
    let wall = sim
        .add_moving_obstacle(
            Obstacle::HalfSpace {
                point: Vector::new(-0.0105, 0.0, 0.0),
                normal: Vector::X,
            },
            PrescribedMotion::Velocity(Vector::new(speed, 0.0, 0.0)),
        )
        .unwrap();
    let mut pushed = false;
    while sim.time() < 0.01 {
        sim.step().unwrap();
        pushed |= sim.obstacle_loads()[wall].force.x < 0.0;
    }
    assert!(pushed, "the wall never met the disc");
    let (travel, velocity) = sim.obstacle_travel(wall).unwrap();
    assert!((travel.x - speed * sim.time()).abs() < 1e-12, "{travel}");
    assert_eq!(velocity, Vector::new(speed, 0.0, 0.0));
    let body = sim.scene().get(h).unwrap();
    let v = body.momentum() / body.total_mass();
    // A wall at constant speed hits a resting body with restitution e = 0.5 at least: the body
    // leaves at (1 + e)·speed or faster while the wall keeps pushing.
    assert!(v.x >= 1.4 * speed, "{v}");
    let w = sim.work();
    println!("{w:?}, residual {:e}", w.residual());
    assert!(w.external > 0.0, "the wall did no work: {w:?}");
    // The energy it gave is booked: the residual is the integrator's error.
    assert!(w.residual().abs() < 0.02 * w.scale, "{w:?}");
}

#[test]
fn a_path_moves_the_wall_and_a_bad_one_is_an_error() {
    let mut sim = Simulation::new(Scene::new(Dim::Two), SimConfig::modern()).unwrap();
    disc(&mut sim, 0.0, 0.0);
    let floor = Obstacle::HalfSpace {
        point: Vector::new(0.0, -0.05, 0.0),
        normal: Vector::Y,
    };
    let lift = sim
        .add_moving_obstacle(
            floor.clone(),
            PrescribedMotion::Path(Arc::new(|t| {
                Vector::new(0.0, 1e-3 * (t * 100.0).sin(), 0.0)
            })),
        )
        .unwrap();
    sim.run_until(0.005).unwrap();
    let (travel, _) = sim.obstacle_travel(lift).unwrap();
    assert!((travel.y - 1e-3 * (sim.time() * 100.0).sin()).abs() < 1e-15);
    match &sim.obstacles()[lift] {
        Obstacle::HalfSpace { point, .. } => assert!((point.y + 0.05 - travel.y).abs() < 1e-15),
        other => panic!("{other:?}"),
    }
    // Stopping it keeps it where it is.
    sim.set_obstacle_motion(lift, PrescribedMotion::Static)
        .unwrap();
    sim.run_until(0.006).unwrap();
    assert_eq!(sim.obstacle_travel(lift).unwrap().0, travel);
    // Errors name the field.
    let bad = |r: Result<(), SimError>| match r {
        Err(SimError::InvalidParameter { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        bad(sim.set_obstacle_motion(7, PrescribedMotion::Static)),
        "obstacle"
    );
    assert_eq!(
        bad(sim.set_obstacle_motion(
            lift,
            PrescribedMotion::Velocity(Vector::new(f64::NAN, 0.0, 0.0))
        )),
        "obstacle motion"
    );
    sim.set_obstacle_motion(
        lift,
        PrescribedMotion::Path(Arc::new(|t| Vector::splat(1.0 / (t - t)))),
    )
    .unwrap();
    assert_eq!(bad(sim.step().map(|_| ())), "obstacle motion");
}

#[test]
fn keyframes_move_the_wall_piecewise_linearly_and_bad_ones_are_refused() {
    let mut sim = Simulation::new(Scene::new(Dim::Two), SimConfig::modern()).unwrap();
    disc(&mut sim, 0.0, 0.0);
    let floor = Obstacle::HalfSpace {
        point: Vector::new(0.0, -0.05, 0.0),
        normal: Vector::Y,
    };
    // Up 1 mm over 2 ms, back down 0.5 mm by 4 ms, then at rest.
    let keys = vec![
        (0.0, Vector::ZERO),
        (2e-3, Vector::new(0.0, 1e-3, 0.0)),
        (4e-3, Vector::new(0.0, 0.5e-3, 0.0)),
    ];
    let lift = sim
        .add_moving_obstacle(floor, PrescribedMotion::Keyframes(keys))
        .unwrap();
    let expected = |t: f64| {
        if t <= 2e-3 {
            0.5 * t
        } else if t <= 4e-3 {
            1e-3 - 0.25 * (t - 2e-3)
        } else {
            0.5e-3
        }
    };
    while sim.time() < 5e-3 {
        sim.step().unwrap();
        let (travel, _) = sim.obstacle_travel(lift).unwrap();
        let t = sim.time();
        assert!((travel.y - expected(t)).abs() < 1e-15, "{t}: {travel}");
    }
    // After the last point it stays.
    assert_eq!(sim.obstacle_travel(lift).unwrap().1, Vector::ZERO);
    let mut field = |k: Vec<(f64, Vector)>| match sim
        .set_obstacle_motion(lift, PrescribedMotion::Keyframes(k))
    {
        Err(SimError::InvalidParameter { field, reason }) => (field, reason),
        other => panic!("{other:?}"),
    };
    assert!(field(vec![]).1.contains("empty"));
    assert!(
        field(vec![(0.0, Vector::ZERO), (0.0, Vector::X)])
            .1
            .contains("after")
    );
    let (f, reason) = field(vec![(f64::NAN, Vector::ZERO)]);
    assert_eq!(f, "obstacle motion");
    assert!(reason.contains("not finite"), "{reason}");
}
