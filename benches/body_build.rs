//! Building a body: rasterise + springs + embedded surface, for a sphere 60 cells across.
//!
//! Run: `cargo bench --bench body_build` (one core: `RAYON_NUM_THREADS=1`). The figures in
//! docs/lattice.md come from this file. Groups:
//! - `sphere60/*`: the analytic sphere (radius 5 cm, 60 cells across: 113 104 particles),
//!   each stage alone (`rasterise`; `springs_*` = `Body::from_grid`; `surface` = sample the
//!   patches and embed them) and the whole `Body::from_solid`, for the classic (6 axis
//!   springs) and modern (6 + 12, surface correction) lattices.
//! - `nurbs60/*`: the same sphere as an exact rational NURBS surface (`NurbsSurface::sphere`).

use std::hint::black_box;

use acme::core::{Body, LatticeOptions, Material};
use acme::shape::{NurbsSurface, RasterOptions, Solid, Sphere, Vector};
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};

fn rubber() -> Material {
    Material::builder("rubber")
        .density(1100.0)
        .young_modulus(1e7)
        .build()
        .expect("valid material")
}

fn sphere60(c: &mut Criterion) {
    let solid = Solid::from_shell(Sphere::new(Vector::ZERO, 0.05).expect("valid sphere"));
    let raster = RasterOptions::with_cells(60);
    let material = rubber();
    let grid = solid.rasterize(&raster).expect("rasterises");
    let mut g = c.benchmark_group("sphere60");
    g.sample_size(20);
    g.bench_function("rasterise", |b| {
        b.iter(|| black_box(solid.rasterize(black_box(&raster)).expect("rasterises")))
    });
    for (name, options) in [
        ("classic", LatticeOptions::classic()),
        ("modern", LatticeOptions::modern()),
    ] {
        g.bench_function(format!("springs_{name}"), |b| {
            b.iter(|| {
                black_box(Body::from_grid(black_box(&grid), &material, &options).expect("builds"))
            })
        });
    }
    let body = Body::from_grid(&grid, &material, &LatticeOptions::modern()).expect("builds");
    g.bench_function("surface", |b| {
        b.iter_batched(
            || body.clone(),
            |mut body| {
                let patches = solid.surface_patches(grid.cell_size).expect("samples");
                body.embed_surface(&patches).expect("embeds");
                body
            },
            BatchSize::LargeInput,
        )
    });
    for (name, options) in [
        ("classic", LatticeOptions::classic()),
        ("modern", LatticeOptions::modern()),
    ] {
        g.bench_function(format!("from_solid_{name}"), |b| {
            b.iter(|| {
                black_box(
                    Body::from_solid(&solid, black_box(&raster), &material, &options)
                        .expect("builds"),
                )
            })
        });
    }
    g.finish();
}

fn nurbs60(c: &mut Criterion) {
    let solid = Solid::from_shell(NurbsSurface::sphere(Vector::ZERO, 0.05).expect("valid sphere"));
    let raster = RasterOptions::with_cells(60);
    let material = rubber();
    let mut g = c.benchmark_group("nurbs60");
    g.sample_size(10);
    g.bench_function("rasterise", |b| {
        b.iter(|| black_box(solid.rasterize(black_box(&raster)).expect("rasterises")))
    });
    g.bench_function("from_solid_modern", |b| {
        b.iter(|| {
            black_box(
                Body::from_solid(
                    &solid,
                    black_box(&raster),
                    &material,
                    &LatticeOptions::modern(),
                )
                .expect("builds"),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, sphere60, nurbs60);
criterion_main!(benches);
