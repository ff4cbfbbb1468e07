//! Issue 10 item 3: a steady step allocates nothing. A counting global allocator (acme-fuzz's
//! `Counting`, this test binary's own) counts the heap allocations of each step of a two-body
//! contact scene after warm-up; events and frames aside, the count must be zero. (Here rather
//! than in acme-sim because acme-sim forbids unsafe code, which an allocator needs.)

use acme_collide::Obstacle;
use acme_core::{Body, Material, Scene};
use acme_fuzz::alloc::{Counting, allocations};
use acme_shape::{Dim, Solid, Sphere, Vector};
use acme_sim::{SimConfig, Simulation};

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The counter is global: the tests take turns.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn pair(restitution: f64) -> Simulation {
    let rubber = Material::builder("rubber")
        .density(1100.0)
        .young_modulus(10e6)
        .restitution(restitution)
        .build()
        .unwrap();
    let mut sim = Simulation::new(Scene::new(Dim::Three), SimConfig::modern()).unwrap();
    for (x, v) in [(-0.0102, 1.0), (0.0102, -1.0)] {
        let ball = Solid::from_shell(Sphere::new(Vector::new(x, 0.0, 0.0), 0.01).unwrap());
        sim.add_body(
            &Body::builder(&ball, &rubber)
                .cells(9)
                .velocity(Vector::new(v, 0.0, 0.0)),
        )
        .unwrap();
    }
    sim
}

/// The allocations of each of `n` steps, after the first contact and 20 steps more.
fn allocations_per_step(sim: &mut Simulation, n: usize) -> Vec<usize> {
    let _turn = SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    while sim.step().unwrap().contact_force <= 0.0 {}
    for _ in 0..20 {
        sim.step().unwrap();
    }
    sim.drain_events();
    (0..n)
        .map(|_| {
            let before = allocations();
            let r = sim.step().unwrap();
            assert!(r.contact_force > 0.0, "the spheres must still touch");
            allocations() - before
        })
        .collect()
}

#[test]
fn a_steady_elastic_contact_step_allocates_nothing() {
    let per_step = allocations_per_step(&mut pair(1.0), 50);
    println!("allocations per steady step (e = 1): {per_step:?}");
    assert!(per_step.iter().all(|&n| n == 0), "{per_step:?}");
}

/// With Walton–Braun damping (e < 1) the pair records its loading curve, one point per step
/// while the contact loads; that list grows by doubling, so a whole loading phase of n steps
/// allocates about log2(n) times and every other step nothing.
#[test]
fn a_damped_contact_step_allocates_only_to_grow_its_loading_curve() {
    let per_step = allocations_per_step(&mut pair(0.5), 50);
    println!("allocations per steady step (e = 0.5): {per_step:?}");
    let total: usize = per_step.iter().sum();
    assert!(per_step.iter().all(|&n| n <= 1), "{per_step:?}");
    // 70 loading steps at most so far: the curve doubled at most 7 times in all, so no
    // more than 3 times in these 50.
    assert!(total <= 3, "{total} allocations in 50 steps: {per_step:?}");
}

/// A sphere pressed onto a floor (the obstacle stage's patches, entry faces and pair damping):
/// once the contact is under way a step allocates nothing, but for the rare step where the
/// growing contact outgrows a map (its memory doubles, so that happens a few times a contact).
#[test]
fn a_steady_obstacle_contact_step_allocates_nothing() {
    let rubber = Material::builder("rubber")
        .density(1100.0)
        .young_modulus(10e6)
        .build()
        .unwrap();
    let mut sim = Simulation::new(Scene::new(Dim::Three), SimConfig::modern()).unwrap();
    let ball = Solid::from_shell(Sphere::new(Vector::new(0.0, 0.0, 0.0102), 0.01).unwrap());
    sim.add_body(
        &Body::builder(&ball, &rubber)
            .cells(9)
            .velocity(Vector::new(0.0, 0.0, -1.0)),
    )
    .unwrap();
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Z,
    })
    .unwrap();
    let _turn = SERIAL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    while sim.step().unwrap().obstacle_force <= 0.0 {}
    for _ in 0..20 {
        sim.step().unwrap();
    }
    sim.drain_events();
    let per_step: Vec<usize> = (0..50)
        .map(|_| {
            let before = allocations();
            let r = sim.step().unwrap();
            assert!(
                r.obstacle_force > 0.0,
                "the ball must still touch the floor"
            );
            allocations() - before
        })
        .collect();
    println!("allocations per steady floor step: {per_step:?}");
    let growing = per_step.iter().filter(|&&n| n > 0).count();
    assert!(
        growing <= 2,
        "{growing} of 50 steps allocated: {per_step:?}"
    );
}
