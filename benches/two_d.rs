//! A 2D scene must not pay for the third dimension.
//!
//! - `planar_step`: the same planar lattice (300 × 300 particles, disturbed with a fixed seed)
//!   stepped through `Simulation::step` as a 2D body and as a one-cell-thick 3D slab. With the
//!   axis stencil and with the face-diagonal one the two have exactly the same springs (a slab
//!   has no depth neighbours either); the 2D body takes the planar kernels. Timed in CPU time
//!   at 1 thread (`…/cpu`) and in wall time at 1 and 2 threads.
//! - `planar_broadphase`: the rims of two touching discs (radius 150 cells, all points at
//!   z = 0) through the modern grid broadphase and the classic voxels, built for 2D (9-cell
//!   neighbourhoods) and for 3D (27-cell).
//!
//! Run: `cargo bench --bench two_d -- --warm-up-time 1 --measurement-time 3`.
//! The tables in docs/performance.md come from this file.

use std::hint::black_box;

use acme::collide::{Broadphase, GridBroadphase, PointCloud, SceneExtents, VoxelBroadphase};
use acme::core::statics::block_grid;
use acme::core::{Body, LatticeOptions, Material, Scene, Stencil};
use acme::shape::{Dim, Real, Vector};
use acme::sim::{ContactModel, SimConfig, Simulation, TimestepRule};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

#[path = "common/cpu.rs"]
mod cpu;
use cpu::cpu_timed;

const L: Real = 0.01;

fn planar_block(dim: Dim, stencil: Stencil) -> Body {
    let grid = block_grid(dim, [300, 300, 1], L);
    let material = Material::builder("plate")
        .density(1000.0)
        .young_modulus(1e6)
        .build()
        .expect("material");
    let options = LatticeOptions {
        stencil,
        surface_correction: false,
        ..LatticeOptions::modern()
    };
    let mut body = Body::from_grid(&grid, &material, &options).expect("body");
    let mut state: u64 = 3;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    for x in &mut body.particles.position {
        *x += Vector::new(next(), next(), 0.0) * (0.02 * L);
    }
    body
}

fn simulation(dim: Dim, stencil: Stencil) -> (Simulation, usize) {
    let body = planar_block(dim, stencil);
    let springs = body.spring_count();
    let (lo, hi) = match dim {
        Dim::Two => (Vector::new(-1.0, -1.0, 0.0), Vector::new(4.0, 4.0, 0.0)),
        Dim::Three => (Vector::splat(-1.0), Vector::splat(4.0)),
    };
    let mut scene = Scene::with_extents(dim, (lo, hi)).expect("scene");
    scene.insert(body).expect("body");
    let config = SimConfig {
        timestep: TimestepRule::Fixed(1e-6),
        // A lone body meets nothing; the bumper model needs no embedded surface (the surface
        // model refuses a body without one since 4af4bac, and this lattice is cut without it).
        contact: ContactModel::Bumper { tolerance: None },
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(scene, config).expect("simulation");
    sim.step().expect("first step");
    (sim, springs)
}

fn planar_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("planar_step");
    for (name, stencil) in [("axis", Stencil::Axis), ("face", Stencil::FaceDiagonal)] {
        let (mut flat, springs_2d) = simulation(Dim::Two, stencil);
        let (mut slab, springs_3d) = simulation(Dim::Three, stencil);
        assert_eq!(
            springs_2d, springs_3d,
            "the slab must have the same springs"
        );
        // Single-threaded CPU time first (see benches/step.rs: on a shared machine it is the
        // steadier measure), then wall time at 1 and 2 threads.
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("thread pool");
        for (label, sim) in [("2d", &mut flat), ("slab", &mut slab)] {
            let id = BenchmarkId::new(format!("{name}/{label}"), "cpu");
            group.bench_function(id, |b| {
                b.iter_custom(|iters| {
                    cpu_timed(|| {
                        for _ in 0..iters {
                            black_box(one.install(|| sim.step().expect("step")));
                        }
                    })
                });
            });
        }
        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("thread pool");
            group.bench_function(BenchmarkId::new(format!("{name}/2d"), threads), |b| {
                b.iter(|| black_box(pool.install(|| flat.step().expect("step"))));
            });
            group.bench_function(BenchmarkId::new(format!("{name}/slab"), threads), |b| {
                b.iter(|| black_box(pool.install(|| slab.step().expect("step"))));
            });
        }
    }
    group.finish();
}

/// Lattice points of a disc of `radius` cells centred at `centre` that have an axis neighbour
/// outside (the rim).
fn rim(radius: i64, centre: Vector) -> Vec<Vector> {
    let inside = |i: i64, j: i64| i * i + j * j < radius * radius;
    let mut out = Vec::new();
    for j in -radius..=radius {
        for i in -radius..=radius {
            if inside(i, j)
                && [(1, 0), (-1, 0), (0, 1), (0, -1)]
                    .iter()
                    .any(|&(a, b)| !inside(i + a, j + b))
            {
                out.push(centre + Vector::new(i as Real, j as Real, 0.0) * L);
            }
        }
    }
    out
}

fn planar_broadphase(c: &mut Criterion) {
    let r = 150;
    // Overlapping by one cell, so the contact zone is a few cells wide (a rim reaches r − 1
    // cells from its centre: centres 2r − 1 cells apart left the rims exactly d_t apart, which
    // the broadphase's strict test does not count).
    let a = rim(r, Vector::ZERO);
    let b = rim(r, Vector::new((2 * r - 3) as Real * L, 0.0, 0.0));
    let active_a: Vec<u32> = (0..a.len() as u32).collect();
    let active_b: Vec<u32> = (0..b.len() as u32).collect();
    let clouds = [
        PointCloud::new(0, &a, &active_a),
        PointCloud::new(1, &b, &active_b),
    ];
    let d_t = L;
    let extents = |dim: Dim| {
        let z = if dim == Dim::Two { 0.0 } else { 1.0 };
        SceneExtents {
            min: Vector::new(-2.0, -2.0, -z),
            max: Vector::new(5.0, 2.0, z),
        }
    };
    let mut group = c.benchmark_group("planar_broadphase");
    let mut pairs = Vec::new();
    for (label, dim) in [("2d", Dim::Two), ("3d", Dim::Three)] {
        let mut grid = GridBroadphase::new(dim);
        pairs.push(grid.find_contacts(&clouds, d_t).expect("grid").pair_count());
        group.bench_function(BenchmarkId::new("grid", label), |bench| {
            bench.iter(|| black_box(grid.find_contacts(&clouds, d_t).expect("grid")));
        });
        let mut voxel = VoxelBroadphase::new(dim, extents(dim), 8).expect("voxels");
        pairs.push(
            voxel
                .find_contacts(&clouds, d_t)
                .expect("voxel")
                .pair_count(),
        );
        group.bench_function(BenchmarkId::new("voxel", label), |bench| {
            bench.iter(|| black_box(voxel.find_contacts(&clouds, d_t).expect("voxel")));
        });
    }
    assert!(pairs[0] > 0, "the discs must touch");
    assert!(pairs.iter().all(|&p| p == pairs[0]), "{pairs:?}");
    group.finish();
}

criterion_group!(benches, planar_step, planar_broadphase);
criterion_main!(benches);
