//! Issue 10 item 4: rigid flight (pipeline/sleep.rs). A body in free flight with nothing but a
//! translation falls asleep and advances as a rigid body; its particles stay within 1e-12 of
//! the full evaluation (positions relative to the body's size, velocities relative to its
//! speed and to its lattice's wave speed), it wakes before it can touch anything, at an edit
//! and at a hold, a spinning body never sleeps, and a checkpoint of a sleeping body resumes
//! bit for bit.

use acme_collide::Obstacle;
use acme_core::{Body, BodyHandle, Material, Mode, Scene};
use acme_shape::{Dim, Solid, Sphere, Vector};
use acme_sim::{PrescribedMotion, SimConfig, Simulation};

use super::golden::state_hash;

const R: f64 = 0.05;

fn rubber() -> Material {
    Material::builder("rubber")
        .density(1100.0)
        .young_modulus(10e6)
        .build()
        .unwrap()
}

fn steel() -> Material {
    Material::builder("steel")
        .density(7800.0)
        .young_modulus(200e9)
        .build()
        .unwrap()
}

fn ball(material: &Material, cells: usize, centre: Vector, v: Vector) -> Body {
    let solid = Solid::from_shell(Sphere::new(centre, R).unwrap());
    Body::builder(&solid, material)
        .cells(cells)
        .velocity(v)
        .build(Mode::Modern)
        .unwrap()
}

fn config(rigid: bool, gravity: Vector) -> SimConfig {
    let mut c = SimConfig {
        gravity,
        ..SimConfig::modern()
    };
    if !rigid {
        c.rigid_flight = None;
    }
    c
}

fn sim_of(bodies: Vec<Body>, config: SimConfig) -> (Simulation, Vec<BodyHandle>) {
    let mut scene = Scene::new(Dim::Three);
    let handles = bodies
        .into_iter()
        .map(|b| scene.insert(b).unwrap())
        .collect();
    (Simulation::new(scene, config).unwrap(), handles)
}

/// Largest particle difference of positions and of velocities between two runs of one body.
fn differences(a: &Simulation, b: &Simulation, h: BodyHandle) -> (f64, f64) {
    let (pa, pb) = (
        &a.scene().get(h).unwrap().particles,
        &b.scene().get(h).unwrap().particles,
    );
    let dx = pa
        .position
        .iter()
        .zip(&pb.position)
        .map(|(x, y)| (*x - *y).length())
        .fold(0.0, f64::max);
    let dv = pa
        .velocity
        .iter()
        .zip(&pb.velocity)
        .map(|(x, y)| (*x - *y).length())
        .fold(0.0, f64::max);
    (dx, dv)
}

/// One body in free flight, `steps` steps with rigid flight and with the full evaluation:
/// returns both runs, the handle and the lattice's wave speed `c = √(E/ρ)`.
fn free_flight(
    material: &Material,
    cells: usize,
    v: Vector,
    gravity: Vector,
    steps: usize,
) -> (Simulation, Simulation, BodyHandle) {
    let b = ball(material, cells, Vector::new(0.01, -0.02, 0.03), v);
    let (mut rigid, h) = sim_of(vec![b.clone()], config(true, gravity));
    let (mut full, _) = sim_of(vec![b], config(false, gravity));
    for _ in 0..steps {
        let r = rigid.step().unwrap();
        let f = full.step().unwrap();
        assert_eq!(r.dt, f.dt, "the step rule must choose the same steps");
        assert_eq!(f.rigid_flight, 0);
    }
    (rigid, full, h[0])
}

/// The lattice's wave speed `√(E/ρ)` (m/s).
fn wave_speed(young: f64, density: f64) -> f64 {
    (young / density).sqrt()
}

/// The claim of pipeline/sleep.rs: rigid flight agrees with the full evaluation, for rubber,
/// with and without gravity, over 500 steps: every position to 1e-12 of the body's size, the
/// centre of mass's velocity to 1e-12 of its speed, every particle's velocity to 1e-12 of the
/// lattice's wave speed (the full evaluation's own round-off vibration, printed as its spread,
/// is about 1e-12 of the speed here: rigid flight has none); and the centre of mass follows
/// x0 + V·t + ½·g·t² (the exact translation) to 1e-12 of the distance travelled.
#[test]
fn rigid_flight_matches_the_full_evaluation() {
    let v = Vector::new(1.5, -0.5, 0.25);
    for gravity in [Vector::ZERO, Vector::new(0.0, 0.0, -9.81)] {
        let (rigid, full, h) = free_flight(&rubber(), 12, v, gravity, 500);
        assert!(rigid.in_rigid_flight(h), "a body in free flight must sleep");
        assert_eq!(rigid.bodies_in_rigid_flight().collect::<Vec<_>>(), vec![h]);
        assert!(!full.in_rigid_flight(h));
        let (dx, dv) = differences(&rigid, &full, h);
        let t = rigid.time();
        let speed = (v + gravity * t).length();
        let (br, bf) = (rigid.scene().get(h).unwrap(), full.scene().get(h).unwrap());
        let dv_com = (br.momentum() / br.total_mass() - bf.momentum() / bf.total_mass()).length();
        // The full evaluation's own round-off vibration: its particles' spread about their mean.
        let v_mean = bf.momentum() / bf.total_mass();
        let spread = bf
            .particles
            .velocity
            .iter()
            .map(|u| (*u - v_mean).length())
            .fold(0.0, f64::max);
        println!(
            "rubber, g = {gravity}: |dx| {dx:e} m, |dv| {dv:e} m/s ({:e} of the speed), \
             centre of mass {dv_com:e} m/s, the full evaluation's spread {spread:e} m/s, \
             t = {t:e} s",
            dv / speed
        );
        assert!(dx <= 1e-12 * 2.0 * R, "positions differ by {dx:e} m");
        assert!(
            dv_com <= 1e-12 * speed,
            "centre-of-mass velocities differ by {dv_com:e}"
        );
        assert!(
            dv <= 1e-12 * wave_speed(10e6, 1100.0),
            "velocities differ by {dv:e} m/s"
        );
        // The centre of mass against the exact translation.
        let body = rigid.scene().get(h).unwrap();
        let start = ball(&rubber(), 12, Vector::new(0.01, -0.02, 0.03), v).centre_of_mass();
        let exact = start + v * t + 0.5 * gravity * t * t;
        let travelled = (v * t + 0.5 * gravity * t * t).length();
        let err = (body.centre_of_mass() - exact).length();
        assert!(err <= 1e-12 * travelled, "centre of mass off by {err:e} m");
    }
}

/// Steel at 30 cells across: a stiff, fine lattice. The full evaluation's own round-off
/// vibration, `ω_max·ε·|x|`, is there above 1e-12 of a 1 m/s speed, so the velocities are
/// compared to the lattice's wave speed `√(E/ρ)` (5,064 m/s), as pipeline/sleep.rs states;
/// positions to the body's size.
#[test]
fn rigid_flight_of_a_stiff_lattice_is_within_its_round_off() {
    let v = Vector::new(1.0, 0.0, 0.0);
    let (rigid, full, h) = free_flight(&steel(), 30, v, Vector::new(0.0, 0.0, -9.81), 300);
    assert!(rigid.in_rigid_flight(h));
    let (dx, dv) = differences(&rigid, &full, h);
    let c = wave_speed(200e9, 7800.0);
    println!("steel: |dx| {dx:e} m, |dv| {dv:e} m/s");
    assert!(dx <= 1e-12 * 2.0 * R, "positions differ by {dx:e} m");
    assert!(dv <= 1e-12 * c, "velocities differ by {dv:e} m/s");
}

/// A spinning body carries centrifugal strain and its particles' velocities differ: it never
/// sleeps, and its run is the full evaluation's bit for bit.
#[test]
fn a_spinning_body_stays_awake() {
    let mut b = ball(&rubber(), 10, Vector::ZERO, Vector::ZERO);
    b.set_velocity(Vector::X, Vector::new(0.0, 0.0, 1e-3))
        .unwrap();
    let (mut rigid, h) = sim_of(vec![b.clone()], config(true, Vector::ZERO));
    let (mut full, _) = sim_of(vec![b], config(false, Vector::ZERO));
    for _ in 0..200 {
        assert_eq!(rigid.step().unwrap().rigid_flight, 0);
        full.step().unwrap();
    }
    assert!(!rigid.in_rigid_flight(h[0]));
    assert_eq!(state_hash(&rigid), state_hash(&full));
}

/// Two spheres approaching each other fall asleep, wake before they touch, and the impact is
/// the full evaluation's: the same peak contact force and rebound velocities to 1e-9 (the
/// contact amplifies the round-off difference of the approach a little).
#[test]
fn sleeping_bodies_wake_before_contact() {
    let run = |rigid: bool| {
        let a = ball(&rubber(), 10, Vector::new(-0.2, 0.0, 0.0), Vector::X);
        let b = ball(&rubber(), 10, Vector::new(0.2, 0.004, 0.0), -Vector::X);
        let (mut sim, h) = sim_of(vec![a, b], config(rigid, Vector::ZERO));
        let (mut peak, mut slept, mut touching_asleep) = (0.0_f64, false, false);
        while sim.time() < 0.2 {
            let r = sim.step().unwrap();
            peak = peak.max(r.contact_force);
            slept |= r.rigid_flight == 2;
            touching_asleep |= r.contact_force > 0.0 && r.rigid_flight > 0;
        }
        let v =
            sim.scene().get(h[0]).unwrap().momentum() / sim.scene().get(h[0]).unwrap().total_mass();
        (peak, v, slept, touching_asleep)
    };
    let (peak_r, v_r, slept, touching_asleep) = run(true);
    let (peak_f, v_f, _, _) = run(false);
    assert!(slept, "both bodies must have slept on the way");
    assert!(!touching_asleep, "a body must be awake while it touches");
    assert!(
        peak_f > 0.0 && v_f.x < 0.0,
        "the spheres must meet and rebound"
    );
    assert!(
        (peak_r - peak_f).abs() <= 1e-9 * peak_f,
        "peaks {peak_r} and {peak_f}"
    );
    assert!((v_r - v_f).length() <= 1e-9, "rebounds {v_r} and {v_f}");
}

/// A sleeping body flying at a wall wakes and bounces off it.
#[test]
fn a_sleeping_body_wakes_at_an_obstacle() {
    let b = ball(&rubber(), 10, Vector::ZERO, Vector::new(0.0, 0.0, -2.0));
    let (mut sim, h) = sim_of(vec![b], config(true, Vector::ZERO));
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::new(0.0, 0.0, -0.3),
        normal: Vector::Z,
    })
    .unwrap();
    sim.step().unwrap();
    assert!(sim.in_rigid_flight(h[0]), "far from the wall it sleeps");
    let mut touched = false;
    while sim.time() < 0.2 {
        let r = sim.step().unwrap();
        touched |= r.obstacle_force > 0.0;
        if r.obstacle_force > 0.0 {
            assert!(!sim.in_rigid_flight(h[0]));
        }
    }
    assert!(touched, "the ball must reach the wall");
    assert!(
        sim.scene().get(h[0]).unwrap().momentum().z > 0.0,
        "it rebounds"
    );
}

/// An edit through `scene_mut` and a hold wake a sleeping body.
#[test]
fn edits_and_holds_wake() {
    let b = ball(&rubber(), 8, Vector::ZERO, Vector::X);
    let (mut sim, h) = sim_of(vec![b], config(true, Vector::ZERO));
    sim.step().unwrap();
    assert!(sim.in_rigid_flight(h[0]));
    let _ = sim.scene_mut();
    assert!(!sim.in_rigid_flight(h[0]), "an edit wakes it");
    sim.step().unwrap();
    assert!(sim.in_rigid_flight(h[0]), "and it sleeps again");
    sim.hold(h[0], &[0], PrescribedMotion::Static).unwrap();
    assert!(!sim.in_rigid_flight(h[0]), "a hold wakes it");
    for _ in 0..5 {
        sim.step().unwrap();
        assert!(!sim.in_rigid_flight(h[0]), "a held body never sleeps");
    }
}

/// A checkpoint of a sleeping body resumes bit for bit, asleep.
#[test]
fn a_sleeping_body_resumes_bit_exactly() {
    let a = ball(&rubber(), 8, Vector::new(-0.2, 0.0, 0.0), Vector::X);
    let b = ball(&rubber(), 8, Vector::new(0.2, 0.0, 0.0), Vector::ZERO);
    let (mut sim, h) = sim_of(vec![a, b], config(true, Vector::new(0.0, -9.81, 0.0)));
    for _ in 0..20 {
        sim.step().unwrap();
    }
    assert!(sim.in_rigid_flight(h[0]) && sim.in_rigid_flight(h[1]));
    let mut restored = Simulation::restore(&sim.save().unwrap()).unwrap();
    assert!(restored.in_rigid_flight(h[0]) && restored.in_rigid_flight(h[1]));
    assert!(restored.save().unwrap() == sim.save().unwrap());
    for _ in 0..400 {
        let x = sim.step().unwrap();
        let y = restored.step().unwrap();
        assert_eq!(x, y);
    }
    assert_eq!(state_hash(&sim), state_hash(&restored));
    assert_eq!(sim.work(), restored.work());
}

#[test]
fn classic_mode_keeps_the_full_evaluation() {
    assert_eq!(SimConfig::classic().rigid_flight, None);
    assert!(SimConfig::modern().rigid_flight.is_some());
}
