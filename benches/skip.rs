//! Issue 10 item 4: a scene pays only for what it needs. Each group compares a case that skips
//! a pass with the same case made to run it, a full `Simulation::step` at the modern defaults
//! (6 + 12 stencil with the surface correction, velocity Verlet, the stable step, the watchdog)
//! on rubber spheres (R = 5 cm, E = 10 MPa), CPU time at one thread (steadier than wall time
//! on a shared machine).
//!
//! - `rigid_flight`: one sphere in free flight under gravity, asleep (rigid flight: its
//!   positions and velocities written each step, nothing else) against the same sphere with
//!   rigid flight off (the full evaluation). The target: asleep ≤ 5 % of awake.
//! - `damage`: a strained sphere (particles displaced by ±0.5 % of a cell, so it vibrates and
//!   stays awake) without thresholds (the damage pass skips it) against the same with a
//!   fracture threshold no spring reaches (the pass judges every spring).
//! - `contact`: two strained spheres whose boxes are apart (the contact stages skip them)
//!   against two pressed together at 2 m/s (both restored from a checkpoint every 16 steps,
//!   so the pair stays in contact).
//! - `dissipation`: a strained sphere with e = 1 (no springs' dashpot) against e = 0.9 (the
//!   dashpot on the half-step velocities).
//! - `moving`: one strained sphere moving at 1 m/s alone, and beside 8 and 32 spheres at rest
//!   in free space (zero velocity, apart from each other: they fall asleep at the first step),
//!   with rigid flight on and off: with it the cost follows the moving body.
//!
//! Run: `cargo bench --bench skip -- --warm-up-time 1 --measurement-time 3`. The table in
//! docs/performance.md comes from this file. Under `cargo test --benches` each row runs once.

use acme::core::{Body, FractureThreshold, Material, Mode, Scene};
use acme::shape::{Dim, Solid, Sphere, Vector};
use acme::sim::{SimConfig, Simulation};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

#[path = "common/cpu.rs"]
mod cpu;
#[path = "common/restarting.rs"]
mod restarting;
use restarting::Restarting;

/// Cells across each sphere: 4,169 particles.
const CELLS: usize = 20;
const R: f64 = 0.05;

fn rubber(restitution: f64, fracture: bool) -> Material {
    let mut m = Material::builder("rubber")
        .density(1100.0)
        .young_modulus(10e6)
        .restitution(restitution);
    if fracture {
        // An energy per spring no spring of this run comes near: the pass judges them all and
        // breaks none.
        m = m.fracture(FractureThreshold::Energy(1e30));
    }
    m.build().expect("material")
}

/// A sphere centred at `centre` moving at `v`; `strained`: its particles displaced by up to
/// ±0.5 % of a cell (fixed seed), so its springs carry force and it never sleeps.
fn ball(material: &Material, centre: Vector, v: Vector, strained: bool) -> Body {
    let solid = Solid::from_shell(Sphere::new(centre, R).expect("sphere"));
    let mut b = Body::builder(&solid, material)
        .cells(CELLS)
        .velocity(v)
        .build(Mode::Modern)
        .expect("ball");
    if strained {
        let l = b.cell_size;
        let mut state: u64 = 42;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for x in &mut b.particles.position {
            *x += Vector::new(next(), next(), next()) * (0.01 * l);
        }
    }
    b
}

fn simulation(bodies: Vec<Body>, config: SimConfig) -> Simulation {
    let mut scene = Scene::new(Dim::Three);
    for b in bodies {
        scene.insert(b).expect("a 3D body");
    }
    let mut sim = Simulation::new(scene, config).expect("simulation");
    sim.step().expect("first step");
    sim
}

fn with_rigid_flight(on: bool) -> SimConfig {
    let mut c = SimConfig::modern();
    if !on {
        c.rigid_flight = None;
    }
    c
}

/// Two strained spheres pressed together at 2 m/s, stepped until their contact has carried
/// force for a few steps.
fn pair_in_contact() -> Simulation {
    let l = 2.0 * R / CELLS as f64;
    let m = rubber(1.0, false);
    let bodies = [-1.0, 1.0]
        .map(|x: f64| {
            ball(
                &m,
                Vector::new(x * (R + 0.25 * l), 0.0, 0.0),
                Vector::new(-x, 0.0, 0.0),
                true,
            )
        })
        .into();
    let mut sim = simulation(bodies, with_rigid_flight(false));
    let mut touching = 0;
    while touching < 4 {
        if sim.step().expect("step").contact_force > 0.0 {
            touching += 1;
        }
        assert!(sim.steps() < 10_000, "the spheres never met");
    }
    sim
}

/// Times `sim`'s steps in CPU time at one thread, in runs of up to `every` steps timed
/// together (reading the CPU clock costs tens of microseconds, more than a sleeping body's
/// step), restoring it from its start after every `every` steps (outside the timing) so that a
/// contact lasts however long criterion runs.
fn bench_steps(
    c: &mut Criterion,
    group: &str,
    row: &str,
    param: &str,
    start: Simulation,
    every: u64,
) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("thread pool");
    let mut run = Restarting::new(start, every);
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    g.bench_function(BenchmarkId::new(row, param), |b| {
        b.iter_custom(|iters| run.steps(iters, &pool));
    });
    g.finish();
}

/// Steps between restores where nothing needs one (bodies in free flight): none, in effect.
const LONG: u64 = u64::MAX;

fn rigid_flight(c: &mut Criterion) {
    let gravity = Vector::new(0.0, 0.0, -9.81);
    for (row, on) in [("asleep", true), ("awake", false)] {
        let b = ball(&rubber(1.0, false), Vector::ZERO, Vector::X, false);
        let sim = simulation(
            vec![b],
            SimConfig {
                gravity,
                ..with_rigid_flight(on)
            },
        );
        assert_eq!(sim.bodies_in_rigid_flight().count(), usize::from(on));
        bench_steps(c, "rigid_flight", row, "one", sim, LONG);
    }
}

fn skipped_passes(c: &mut Criterion) {
    let strained = |m: &Material| ball(m, Vector::ZERO, Vector::X, true);
    for (row, fracture) in [("none", false), ("judged", true)] {
        let sim = simulation(
            vec![strained(&rubber(1.0, fracture))],
            with_rigid_flight(false),
        );
        bench_steps(c, "damage", row, "one", sim, LONG);
    }
    let m = rubber(1.0, false);
    let apart = simulation(
        vec![
            ball(&m, Vector::new(-0.2, 0.0, 0.0), Vector::X, true),
            ball(&m, Vector::new(0.2, 0.0, 0.0), -Vector::X, true),
        ],
        with_rigid_flight(false),
    );
    bench_steps(c, "contact", "apart", "pair", apart, 16);
    bench_steps(c, "contact", "touching", "pair", pair_in_contact(), 16);
    for (row, e) in [("e1", 1.0), ("e0.9", 0.9)] {
        let sim = simulation(vec![strained(&rubber(e, false))], with_rigid_flight(false));
        bench_steps(c, "dissipation", row, "one", sim, LONG);
    }
}

/// One strained sphere moving at 1 m/s along +x from the end of a row of `resting` spheres at
/// rest, 0.2 m apart (farther than twice the wake margin), moving away from them.
fn moving_among(resting: usize, rigid: bool) -> Simulation {
    let m = rubber(1.0, false);
    let mut bodies = vec![ball(&m, Vector::ZERO, Vector::X, true)];
    for i in 0..resting {
        let (x, y) = ((i % 8) as f64, (i / 8) as f64);
        bodies.push(ball(
            &m,
            Vector::new(-0.2 * (x + 1.0), 0.2 * y, 0.0),
            Vector::ZERO,
            false,
        ));
    }
    let sim = simulation(bodies, with_rigid_flight(rigid));
    if rigid {
        assert_eq!(sim.bodies_in_rigid_flight().count(), resting);
    }
    sim
}

fn moving(c: &mut Criterion) {
    for (row, rigid) in [("rigid_flight", true), ("full", false)] {
        for resting in [0usize, 8, 32] {
            let sim = moving_among(resting, rigid);
            bench_steps(c, "moving", row, &format!("1+{resting}"), sim, LONG);
        }
    }
}

criterion_group!(benches, rigid_flight, skipped_passes, moving);
criterion_main!(benches);
