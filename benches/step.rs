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

use acme::core::{Body, LatticeOptions, Material, Scene, Stencil};
use acme::shape::{CellGrid, CellState, Dim, Vector};
use acme::sim::{ContactModel, SimConfig, Simulation, TimestepRule};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

#[path = "common/cpu.rs"]
mod cpu;
use cpu::cpu_timed;
use rayon::prelude::*;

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
    simulation_of(sphere60(stencil))
}

/// A simulation of `body` alone at the fixed step 0.05, stepped once.
fn simulation_of(body: Body) -> (Simulation, usize) {
    let springs = body.spring_count();
    let extent = Vector::splat(100.0);
    let mut scene = Scene::with_extents(Dim::Three, (-extent, extent)).expect("scene");
    scene.insert(body).expect("a 3D body");
    let config = SimConfig {
        timestep: TimestepRule::Fixed(0.05),
        // A lone body meets nothing; the bumper model needs no embedded surface (the surface
        // model refuses a body without one, and this lattice is cut without it).
        contact: ContactModel::Bumper { tolerance: None },
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(scene, config).expect("simulation");
    // The first step builds the per-body state; it is not what is measured.
    sim.step().expect("first step");
    (sim, springs)
}

/// The bench's own baseline: a plain gather kernel for the same lattice and the same step
/// (velocity Verlet, f64), laid out as ../shared/peers/README.md describes: a fixed-width
/// neighbour table of `width` slots per particle (padded with the particle itself, rest 0, so a
/// pad adds exactly zero force), every spring evaluated from both ends, the force, the
/// velocity update and the next drift fused in one pass, positions double-buffered, each thread
/// a contiguous range of particles. k = 1 and m = 1 (as sphere60 has). It has none of acme's
/// generality (no per-spring constants, no contact, no watchdog): it is the floor to measure
/// acme's step against.
struct Plain {
    width: usize,
    neighbours: Vec<u32>,
    rest: Vec<f64>,
    /// The positions the next pass reads (acme's positions after the last step's drift).
    x: Vec<Vector>,
    /// The buffer the next pass writes.
    x_next: Vec<Vector>,
    v: Vec<Vector>,
    /// The acceleration of the last pass (acme's `accel_old` after the drift).
    a: Vec<Vector>,
    dt: f64,
}

impl Plain {
    /// The kernel for `body` (unit masses and stiffnesses) at step `dt`, started as acme's
    /// `Simulation` starts: accelerations at the initial positions, then the first drift.
    fn new(body: &Body, dt: f64) -> Self {
        assert!(body.particles.mass.iter().all(|&m| m == 1.0));
        assert!(body.springs.stiffness.iter().all(|&k| k == 1.0));
        let n = body.particle_count();
        let table = &body.spring_table;
        let width = (0..n).map(|i| table.of(i as u32).len()).max().unwrap_or(0);
        let mut neighbours = Vec::with_capacity(n * width);
        let mut rest = Vec::with_capacity(n * width);
        for i in 0..n {
            // The same springs in the same order as acme's spring table, so each particle's
            // sum adds the same terms in the same order.
            let own = table.of(i as u32);
            for &sp in own {
                let [a, b] = body.springs.ends[sp as usize];
                neighbours.push(a ^ b ^ i as u32);
                rest.push(body.springs.rest_length[sp as usize]);
            }
            for _ in own.len()..width {
                neighbours.push(i as u32);
                rest.push(0.0);
            }
        }
        let x0 = body.particles.position.clone();
        let v = body.particles.velocity.clone();
        let mut plain = Self {
            width,
            neighbours,
            rest,
            x_next: vec![Vector::ZERO; n],
            a: vec![Vector::ZERO; n],
            x: x0,
            v,
            dt,
        };
        for i in 0..n {
            plain.a[i] = plain.force(&plain.x, i);
        }
        let h = 0.5 * dt * dt;
        for ((x, v), a) in plain.x.iter_mut().zip(&plain.v).zip(&plain.a) {
            *x += *v * dt + *a * h;
        }
        plain
    }

    /// The spring force on particle `i` at positions `x`.
    #[inline(always)]
    fn force(&self, x: &[Vector], i: usize) -> Vector {
        plain_force(self.width, &self.neighbours, &self.rest, x, i)
    }

    /// One step: per particle, the force at `x`, the kick `v += ½(a + a')·dt`, and the drift of
    /// the next step into `x_next`; then the buffers swap. Contiguous ranges, one per thread of
    /// the current rayon pool.
    fn step(&mut self) {
        let Self {
            width,
            neighbours,
            rest,
            x,
            x_next,
            v,
            a,
            dt,
        } = self;
        let (width, dt) = (*width, *dt);
        let (h_kick, h_drift) = (0.5 * dt, 0.5 * dt * dt);
        let per_thread = x.len().div_ceil(rayon::current_num_threads()).max(1);
        let (x_now, neighbours, rest) = (&x[..], &neighbours[..], &rest[..]);
        x_next
            .par_chunks_mut(per_thread)
            .zip(v.par_chunks_mut(per_thread))
            .zip(a.par_chunks_mut(per_thread))
            .enumerate()
            .for_each(|(c, ((xo, v), a))| {
                let first = c * per_thread;
                for (k, ((xo, v), a)) in xo.iter_mut().zip(v).zip(a).enumerate() {
                    let i = first + k;
                    let a1 = plain_force(width, neighbours, rest, x_now, i);
                    *v += (*a + a1) * h_kick;
                    *a = a1;
                    *xo = x_now[i] + (*v * dt + a1 * h_drift);
                }
            });
        std::mem::swap(x, x_next);
    }

    /// The positions of acme's state after the same number of steps (the ones the next pass
    /// reads are already drifted once more).
    fn positions(&self) -> &[Vector] {
        &self.x_next
    }
}

/// The plain kernel's spring force on particle `i` at positions `x` (k = 1), for the widths
/// of sphere60's stencils (6 and 18 slots; any other width takes the loop with a run-time
/// bound).
#[inline(always)]
fn plain_force(width: usize, neighbours: &[u32], rest: &[f64], x: &[Vector], i: usize) -> Vector {
    match width {
        6 => plain_force_of::<6>(neighbours, rest, x, i),
        18 => plain_force_of::<18>(neighbours, rest, x, i),
        _ => {
            let xi = x[i];
            let mut f = Vector::ZERO;
            for (&j, &rest) in neighbours[i * width..(i + 1) * width]
                .iter()
                .zip(&rest[i * width..(i + 1) * width])
            {
                let d = x[j as usize] - xi;
                let len = d.dot(d).sqrt();
                let s = (len - rest) / len;
                f += d * if len > 0.0 { s } else { 0.0 };
            }
            f
        }
    }
}

/// [`plain_force`] with the width known at compile time: the slots' vectors are gathered first,
/// then the lengths and scales computed slot by slot (packed square roots and divisions), then
/// summed in slot order (the same bits as the loop above).
#[inline(always)]
fn plain_force_of<const W: usize>(
    neighbours: &[u32],
    rest: &[f64],
    x: &[Vector],
    i: usize,
) -> Vector {
    let nbr: &[u32; W] = neighbours[i * W..(i + 1) * W].try_into().expect("row");
    let rest: &[f64; W] = rest[i * W..(i + 1) * W].try_into().expect("row");
    let xi = x[i];
    let mut d = [Vector::ZERO; W];
    let mut len2 = [0.0; W];
    for s in 0..W {
        d[s] = x[nbr[s] as usize] - xi;
        len2[s] = d[s].dot(d[s]);
    }
    let mut scale = [0.0; W];
    for s in 0..W {
        let len = len2[s].sqrt();
        let q = (len - rest[s]) / len;
        scale[s] = if len > 0.0 { q } else { 0.0 };
    }
    let mut f = Vector::ZERO;
    for s in 0..W {
        f += d[s] * scale[s];
    }
    f
}

/// Steps acme and the plain kernel from the same body and checks that they agree: the same
/// springs summed in the same order give the same bits, up to the sign of zeros.
fn check_plain_against_acme(stencil: Stencil) {
    let body = sphere60(stencil);
    let mut plain = Plain::new(&body, 0.05);
    let (mut sim, _) = simulation_of(body);
    for _ in 1..4 {
        sim.step().expect("step");
        plain.step();
    }
    plain.step();
    let (_, b) = sim.scene().iter().next().expect("the body");
    let mut worst: f64 = 0.0;
    let mut same = 0;
    for ((x, y), (v, w)) in b
        .particles
        .position
        .iter()
        .zip(plain.positions())
        .zip(b.particles.velocity.iter().zip(&plain.v))
    {
        worst = worst.max((*x - *y).abs().max_element());
        worst = worst.max((*v - *w).abs().max_element());
        same += usize::from(x == y && v == w);
    }
    assert!(
        worst < 1e-12,
        "the plain kernel differs from acme by {worst:e}"
    );
    eprintln!(
        "plain kernel vs acme after 4 steps ({stencil:?}): largest difference {worst:e}, \
         {same} of {} particles identical",
        b.particle_count()
    );
}

fn step(c: &mut Criterion) {
    // acme's full step and the plain kernel's, side by side in one group (one run, so their
    // ratio is measured together).
    let mut group = c.benchmark_group("sphere60_step");
    for (name, stencil) in [("6", Stencil::Axis), ("6+12", Stencil::FaceDiagonal)] {
        check_plain_against_acme(stencil);
        let (mut sim, springs) = simulation(stencil);
        let mut plain = Plain::new(&sphere60(stencil), 0.05);
        group.throughput(Throughput::Elements(springs as u64));
        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("thread pool");
            // The pool is entered once per step (a few µs, against milliseconds of work).
            let id = BenchmarkId::new(format!("acme/{name}"), format!("{threads}t"));
            group.bench_function(id, |b| {
                b.iter(|| black_box(pool.install(|| sim.step().expect("step"))));
            });
            let id = BenchmarkId::new(format!("plain/{name}"), format!("{threads}t"));
            group.bench_function(id, |b| {
                b.iter(|| pool.install(|| plain.step()));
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
        let mut plain = Plain::new(&sphere60(stencil), 0.05);
        group.throughput(Throughput::Elements(springs as u64));
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("thread pool");
        group.bench_function(BenchmarkId::new(format!("acme/{name}"), "1t"), |b| {
            b.iter_custom(|iters| {
                cpu_timed(|| {
                    for _ in 0..iters {
                        black_box(pool.install(|| sim.step().expect("step")));
                    }
                })
            });
        });
        group.bench_function(BenchmarkId::new(format!("plain/{name}"), "1t"), |b| {
            b.iter_custom(|iters| {
                cpu_timed(|| {
                    for _ in 0..iters {
                        pool.install(|| plain.step());
                    }
                })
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

criterion_group!(benches, step);
criterion_main!(benches);
