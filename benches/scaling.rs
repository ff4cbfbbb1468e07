//! Target 5 of issue 10: the cost per particle-step of a full `Simulation::step` from 10⁴ to
//! 10⁶ particles, for one body in free flight and for a pair in contact, with the memory per
//! particle (`Simulation::footprint`) printed beside each size. Modern defaults (6 + 12
//! stencil with the surface correction, velocity Verlet, the stable step, the watchdog) on
//! rubber spheres. CPU time, one thread (steadier than wall time on a shared machine);
//! throughput in particles, so 1e9 / (elem/s) is ns per particle-step.
//!
//! Run: `cargo bench --bench scaling -- --warm-up-time 1 --measurement-time 3`. The table in
//! docs/performance.md comes from this file.

use acme::core::{Body, Material, Mode, Scene};
use acme::shape::{Dim, Solid, Sphere, Vector};
use acme::sim::{SimConfig, Simulation};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

#[path = "common/cpu.rs"]
mod cpu;
#[path = "common/restarting.rs"]
mod restarting;
use restarting::Restarting;

/// Rubber (E = 10 MPa, ρ = 1100 kg/m³, e = 1: no dashpot), as in the two_spheres example.
fn rubber() -> Material {
    Material::builder("rubber")
        .density(1100.0)
        .young_modulus(10e6)
        .build()
        .expect("material")
}

/// A modern-mode sphere of radius 5 cm centred at `centre`, `cells` across, moving at `v`.
fn ball(cells: usize, centre: Vector, v: Vector) -> Body {
    let solid = Solid::from_shell(Sphere::new(centre, 0.05).expect("sphere"));
    Body::builder(&solid, &rubber())
        .cells(cells)
        .velocity(v)
        .build(Mode::Modern)
        .expect("ball")
}

/// Cells across a sphere of about `particles` particles (π/6 of the cube's cells).
fn cells_for(particles: usize) -> usize {
    (6.0 * particles as f64 / std::f64::consts::PI)
        .cbrt()
        .round() as usize
}

/// One modern sphere of about `particles` particles in free flight, stepped once (the
/// modern defaults: the 6 + 12 stencil with the surface correction, velocity Verlet, the
/// stable step, the watchdog). Its particles get a small random displacement so the springs
/// carry force.
fn one_body(particles: usize) -> Simulation {
    let mut b = ball(
        cells_for(particles),
        Vector::ZERO,
        Vector::new(1.0, 0.0, 0.0),
    );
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
    let mut scene = Scene::new(Dim::Three);
    scene.insert(b).expect("a 3D body");
    let mut sim = Simulation::new(scene, SimConfig::modern()).expect("simulation");
    sim.step().expect("first step");
    sim
}

/// Two modern spheres of about `particles / 2` particles each, closing at 2 m/s, stepped until
/// their contact has carried force for a few steps: a pair in contact.
fn pair_in_contact(particles: usize) -> Simulation {
    let cells = cells_for(particles / 2);
    let l = 0.1 / cells as f64;
    let mut scene = Scene::new(Dim::Three);
    for x in [-1.0, 1.0] {
        let centre = Vector::new(x * (0.05 + 0.25 * l), 0.0, 0.0);
        let b = ball(cells, centre, Vector::new(-x, 0.0, 0.0));
        scene.insert(b).expect("a 3D body");
    }
    let mut sim = Simulation::new(scene, SimConfig::modern()).expect("simulation");
    let mut touching = 0;
    while touching < 4 {
        if sim.step().expect("step").contact_force > 0.0 {
            touching += 1;
        }
        assert!(sim.steps() < 10_000, "the spheres never met");
    }
    sim
}

/// Target 5: the cost per particle-step from 10⁴ to 10⁶ particles, for one body and for a pair
/// in contact (CPU time, one thread; throughput in particles). The pair is restored from a
/// checkpoint every 16 steps so that it stays in contact however long criterion runs. The
/// memory per particle (`Simulation::footprint`) is printed beside each size.
fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    group.sample_size(10);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("thread pool");
    // Under `cargo test --benches` (criterion's test mode: no `--bench` argument) each row runs
    // once, in the test profile, so CI checks that the bench still runs; the 10⁶-particle
    // set-up alone would take minutes there, so only the smallest size runs.
    let sizes: &[usize] = if std::env::args().any(|a| a == "--bench") {
        &[10_000, 100_000, 1_000_000]
    } else {
        &[10_000]
    };
    for &particles in sizes {
        for kind in ["one", "pair"] {
            let start = if kind == "one" {
                one_body(particles)
            } else {
                pair_in_contact(particles)
            };
            let f = start.footprint();
            eprintln!(
                "scaling {kind} {particles}: {} particles, {} springs, {} patches, {:.0} bytes \
                 per particle ({:.0} body, {:.0} state)",
                f.particles,
                f.springs,
                f.patches,
                f.total_bytes() as f64 / f.particles as f64,
                f.body_bytes as f64 / f.particles as f64,
                f.state_bytes as f64 / f.particles as f64,
            );
            let mut run = Restarting::new(start, 16);
            group.throughput(Throughput::Elements(f.particles as u64));
            let id = BenchmarkId::new(kind, particles);
            group.bench_function(id, |b| b.iter_custom(|iters| run.steps(iters, &pool)));
        }
    }
    group.finish();
}

criterion_group!(benches, scaling);
criterion_main!(benches);
