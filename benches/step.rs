//! One full step (spring forces + integration) of the `sphere60` lattice through
//! `Simulation::step`, at 1 and 2 threads.
//!
//! `sphere60`: every cell whose centre is strictly inside a sphere of radius 30 cells on a 60³
//! grid (113,104 particles), unit mass, k = 1 on every spring, fixed t = 0.05, with the
//! 6-stencil (330,828 springs) and the 6 + 12 stencil. The particles start displaced by up to
//! ±0.01 cells (fixed seed) so the springs carry force.
//!
//! Run: `cargo bench --bench step -- --warm-up-time 1 --measurement-time 3`.
//! Throughput is reported per spring, so criterion's `elem/s` gives ns per spring per step as
//! 1e9 / (elem/s). The tables in docs/performance.md come from this file.

use std::hint::black_box;
use std::time::{Duration, Instant};

use acme::core::{Body, LatticeOptions, Material, Scene, Stencil};
use acme::shape::{CellGrid, CellState, Dim, Vector};
use acme::sim::{SimConfig, Simulation, TimestepRule};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

const SPHERE60_PARTICLES: usize = 113_104;
const SPHERE60_AXIS_SPRINGS: usize = 330_828;

/// The sphere60 body with unit mass and k = 1 on every spring of `stencil`.
fn sphere60(stencil: Stencil) -> Body {
    let n = 60usize;
    let mut grid = CellGrid::new(Dim::Three, Vector::ZERO, 1.0, [n, n, n]);
    for idx in 0..grid.len() {
        let c = grid.coords(idx);
        // Twice the centre's offset from the sphere's centre, in integers: strictly inside
        // radius 30 is |2·offset|² < 60².
        let d2: i64 = c
            .iter()
            .map(|&x| {
                let o = 2 * x as i64 + 1 - n as i64;
                o * o
            })
            .sum();
        if d2 < (n * n) as i64 {
            // Body::from_grid reclassifies interior cells with a missing axis neighbour.
            grid.states[idx] = CellState::Interior;
        }
    }
    // Unit density on unit cells: m = 1. Young's modulus so that every spring has k = 1:
    // k = Y·l (6-stencil), k = 2·Y·l/5 (6 + 12).
    let young = match stencil {
        Stencil::Axis => 1.0,
        _ => 2.5,
    };
    let material = Material::builder("sphere60")
        .density(1.0)
        .young_modulus(young)
        .build()
        .expect("material");
    let options = LatticeOptions {
        stencil,
        surface_correction: false,
        ..LatticeOptions::modern()
    };
    let mut body = Body::from_grid(&grid, &material, &options).expect("body");
    assert_eq!(body.particle_count(), SPHERE60_PARTICLES);
    assert!(body.particles.mass.iter().all(|&m| m == 1.0));
    assert!(
        body.springs
            .stiffness
            .iter()
            .all(|&k| (k - 1.0).abs() < 1e-12)
    );
    if stencil == Stencil::Axis {
        assert_eq!(body.spring_count(), SPHERE60_AXIS_SPRINGS);
    }
    let mut state: u64 = 42;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    for x in &mut body.particles.position {
        *x += Vector::new(next(), next(), next()) * 0.02;
    }
    body
}

fn simulation(stencil: Stencil) -> (Simulation, usize) {
    let body = sphere60(stencil);
    let springs = body.spring_count();
    let extent = Vector::splat(100.0);
    let mut scene = Scene::with_extents(Dim::Three, (-extent, extent)).expect("scene");
    scene.insert(body).expect("a 3D body");
    let config = SimConfig {
        timestep: TimestepRule::Fixed(0.05),
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(scene, config).expect("simulation");
    // The first step builds the per-body state; it is not what is measured.
    sim.step().expect("first step");
    (sim, springs)
}

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("sphere60_step");
    for (name, stencil) in [("6", Stencil::Axis), ("6+12", Stencil::FaceDiagonal)] {
        let (mut sim, springs) = simulation(stencil);
        group.throughput(Throughput::Elements(springs as u64));
        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("thread pool");
            // The pool is entered once per step (a few µs, against milliseconds of work).
            let id = BenchmarkId::new(name, format!("{threads}t"));
            group.bench_function(id, |b| {
                b.iter(|| black_box(pool.install(|| sim.step().expect("step"))));
            });
        }
    }
    group.finish();

    // The same single-threaded steps timed in CPU time (all threads of the process, from
    // /proc/self/task/*/schedstat): on a shared machine the wall time includes the time spent
    // waiting for a core, the CPU time does not.
    let mut group = c.benchmark_group("sphere60_step_cpu");
    for (name, stencil) in [("6", Stencil::Axis), ("6+12", Stencil::FaceDiagonal)] {
        let (mut sim, springs) = simulation(stencil);
        group.throughput(Throughput::Elements(springs as u64));
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("thread pool");
        group.bench_function(BenchmarkId::new(name, "1t"), |b| {
            b.iter_custom(|iters| {
                let (cpu0, wall0) = (cpu_time_ns(), Instant::now());
                for _ in 0..iters {
                    black_box(pool.install(|| sim.step().expect("step")));
                }
                match (cpu0, cpu_time_ns()) {
                    (Some(a), Some(b)) => Duration::from_nanos(b - a),
                    _ => wall0.elapsed(),
                }
            });
        });
    }
    group.finish();

    // What a step pays besides the spring loop: the watchdog's energy account (every 16th
    // step) and the stability bound, each measured alone on the 6 + 12 sphere.
    let mut group = c.benchmark_group("sphere60_parts");
    let (sim, _) = simulation(Stencil::FaceDiagonal);
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        group.bench_function(BenchmarkId::new("energy", format!("{threads}t")), |b| {
            b.iter(|| black_box(pool.install(|| sim.energy())));
        });
    }
    group.bench_function("stability_bound", |b| {
        b.iter(|| black_box(sim.stability_bound()));
    });
    group.finish();
}

/// CPU time of every thread of this process so far (ns), where Linux's schedstat exists.
fn cpu_time_ns() -> Option<u64> {
    let mut total = 0;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let stat = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        total += stat.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(total)
}

criterion_group!(benches, step);
criterion_main!(benches);
