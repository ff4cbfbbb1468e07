//! Contact search: modern grid vs classic voxels vs naive, on three scenes at three sizes.
//!
//! Run: `cargo bench --bench broadphase -- --warm-up-time 1 --measurement-time 3`.
//! The tables in docs/contact-detection.md come from this file.

use std::hint::black_box;

use acme::collide::raster::{MeshRasterizer, rasterize_mesh};
use acme::collide::{
    Broadphase, GridBroadphase, NaiveBroadphase, Obstacle, PointCloud, SceneExtents,
    VoxelBroadphase, obstacle_contacts,
};
use acme::shape::{Dim, PolyMesh, RasterOptions, Real, Vector};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

/// The peripheral particles of a sphere `cells` cells across (cell `l`) centred at `centre`:
/// the lattice cells whose centre is inside and that have an axis neighbour outside.
fn sphere_surface(cells: usize, l: Real, centre: Vector) -> Vec<Vector> {
    let r = 0.5 * cells as Real * l;
    let inside = |i: i64, j: i64, k: i64| {
        let p =
            Vector::new(i as Real + 0.5, j as Real + 0.5, k as Real + 0.5) * l - Vector::splat(r);
        p.length() <= r
    };
    let n = cells as i64;
    let mut out = Vec::new();
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                if inside(i, j, k)
                    && [
                        (1, 0, 0),
                        (-1, 0, 0),
                        (0, 1, 0),
                        (0, -1, 0),
                        (0, 0, 1),
                        (0, 0, -1),
                    ]
                    .iter()
                    .any(|&(a, b, c)| !inside(i + a, j + b, k + c))
                {
                    let p = Vector::new(i as Real + 0.5, j as Real + 0.5, k as Real + 0.5) * l;
                    out.push(centre + p - Vector::splat(r));
                }
            }
        }
    }
    out
}

/// Bodies as (positions, active = all).
struct Scene {
    bodies: Vec<Vec<Vector>>,
    active: Vec<Vec<u32>>,
    extents: SceneExtents,
    d_t: Real,
}

impl Scene {
    fn new(bodies: Vec<Vec<Vector>>, d_t: Real) -> Self {
        let active = bodies
            .iter()
            .map(|b| (0..b.len() as u32).collect())
            .collect();
        let mut min = Vector::splat(Real::INFINITY);
        let mut max = Vector::splat(Real::NEG_INFINITY);
        for p in bodies.iter().flatten() {
            min = min.min(*p);
            max = max.max(*p);
        }
        // The user's scene box: a little larger than what is in it.
        let pad = (max - min) * 0.05 + Vector::splat(d_t);
        Self {
            bodies,
            active,
            extents: SceneExtents {
                min: min - pad,
                max: max + pad,
            },
            d_t,
        }
    }

    fn clouds(&self) -> Vec<PointCloud<'_>> {
        self.bodies
            .iter()
            .zip(&self.active)
            .enumerate()
            .map(|(i, (p, a))| PointCloud::new(i as u32, p, a))
            .collect()
    }

    fn points(&self) -> usize {
        self.bodies.iter().map(Vec::len).sum()
    }
}

/// Two spheres `cells` across (diameter 1), their nearest lattice points half a cell apart
/// (d_t = one cell). A sphere's outermost lattice points lie half a cell inside its radius.
fn two_spheres(cells: usize) -> Scene {
    let l = 1.0 / cells as Real;
    let a = sphere_surface(cells, l, Vector::ZERO);
    let b = sphere_surface(cells, l, Vector::new(1.0 - 0.5 * l, 0.0, 0.0));
    Scene::new(vec![a, b], l)
}

/// `side³` small spheres (4 cells across) on a jittered lattice 3 diameters apart; every
/// 50th one is moved to touch its neighbour.
fn spread_bodies(side: usize) -> Scene {
    let l = 0.25;
    let mut seed = 0x2545_F491_4F6C_DD1Du64;
    let mut rand = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as Real / (1u64 << 53) as Real
    };
    let mut bodies = Vec::new();
    for k in 0..side {
        for j in 0..side {
            for i in 0..side {
                let n = bodies.len();
                let jitter = Vector::new(rand(), rand(), rand()) * 0.5;
                let mut c = Vector::new(i as Real, j as Real, k as Real) * 3.0 + jitter;
                if n % 50 == 1 && i > 0 {
                    // Touch the previous body: outermost points (1.5 cells from the centre)
                    // half a cell apart, within d_t = one cell.
                    let prev: &Vec<Vector> = &bodies[n - 1];
                    let prev_centre = prev.iter().copied().sum::<Vector>() / prev.len() as Real;
                    c = prev_centre + Vector::new(3.5 * l, 0.0, 0.0);
                }
                bodies.push(sphere_surface(4, l, c));
            }
        }
    }
    Scene::new(bodies, l)
}

/// A sphere `cells` across resting on a flat ground slab of peripheral points (the ground
/// as a body: a square of 2·cells × 2·cells points in z = 0), its lowest points half a cell
/// above it.
fn grazing(cells: usize) -> Scene {
    let l = 1.0 / cells as Real;
    let sphere = sphere_surface(cells, l, Vector::new(0.0, 0.0, 0.5));
    let n = 2 * cells;
    let mut ground = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            ground.push(Vector::new(
                (i as Real + 0.5) * l - 1.0,
                (j as Real + 0.5) * l - 1.0,
                0.0,
            ));
        }
    }
    Scene::new(vec![sphere, ground], l)
}

fn run_scene(c: &mut Criterion, group: &str, scenes: Vec<(String, Scene)>, naive_up_to: usize) {
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    for (label, scene) in &scenes {
        let clouds = scene.clouds();
        let mut grid = GridBroadphase::new(Dim::Three);
        let mut voxel = VoxelBroadphase::new(Dim::Three, scene.extents, 8).unwrap();
        let pairs = grid.find_contacts(&clouds, scene.d_t).unwrap().pair_count();
        assert_eq!(
            pairs,
            voxel
                .find_contacts(&clouds, scene.d_t)
                .unwrap()
                .pair_count()
        );
        eprintln!(
            "{group}/{label}: {} bodies, {} points, {pairs} pairs, grid candidates {}",
            scene.bodies.len(),
            scene.points(),
            grid.stats().candidates
        );
        g.bench_with_input(BenchmarkId::new("modern-grid", label), scene, |b, s| {
            b.iter(|| black_box(grid.find_contacts(&clouds, s.d_t).unwrap()))
        });
        g.bench_with_input(BenchmarkId::new("classic-voxel", label), scene, |b, s| {
            b.iter(|| black_box(voxel.find_contacts(&clouds, s.d_t).unwrap()))
        });
        if scene.points() <= naive_up_to {
            let mut naive = NaiveBroadphase::new(Dim::Three);
            g.bench_with_input(BenchmarkId::new("naive", label), scene, |b, s| {
                b.iter(|| black_box(naive.find_contacts(&clouds, s.d_t).unwrap()))
            });
        }
    }
    g.finish();
}

fn benches(c: &mut Criterion) {
    run_scene(
        c,
        "two-spheres",
        [15, 30, 60]
            .map(|n| (format!("{n}-cells"), two_spheres(n)))
            .into(),
        12_000,
    );
    run_scene(
        c,
        "spread-bodies",
        [5, 10, 20]
            .map(|s| (format!("{}-bodies", s * s * s), spread_bodies(s)))
            .into(),
        40_000,
    );
    run_scene(
        c,
        "grazing-ground",
        [15, 30, 60]
            .map(|n| (format!("{n}-cells"), grazing(n)))
            .into(),
        12_000,
    );

    // The ground as a static half-space obstacle instead of a body.
    let mut g = c.benchmark_group("grazing-halfspace");
    g.sample_size(10);
    let ground = Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Z,
    };
    for n in [15, 30, 60] {
        let l = 1.0 / n as Real;
        let sphere = sphere_surface(n, l, Vector::new(0.0, 0.0, 0.5));
        let active: Vec<u32> = (0..sphere.len() as u32).collect();
        let cloud = PointCloud::new(0, &sphere, &active);
        g.bench_function(BenchmarkId::new("obstacle", format!("{n}-cells")), |b| {
            b.iter(|| black_box(obstacle_contacts(&ground, &cloud, l).unwrap()))
        });
    }
    g.finish();

    // Rasterising a mesh at 60 cells: acme-shape's scan lines vs parry3d row parity.
    let mut g = c.benchmark_group("mesh-raster-60");
    g.sample_size(10);
    let meshes = [
        (
            "cube",
            PolyMesh::cube(Vector::new(0.3, -0.2, 0.1), 1.0).unwrap(),
        ),
        (
            "icosphere",
            PolyMesh::icosphere(Vector::ZERO, 1.0, 3).unwrap(),
        ),
        (
            "torus",
            PolyMesh::torus(Vector::ZERO, 1.0, 0.4, 32, 16).unwrap(),
        ),
    ];
    let opts = RasterOptions::with_cells(60);
    for (name, mesh) in &meshes {
        for (label, method) in [
            ("scan-line", MeshRasterizer::ScanLine),
            ("parry-parity", MeshRasterizer::ParryParity),
        ] {
            g.bench_function(BenchmarkId::new(label, name), |b| {
                b.iter(|| black_box(rasterize_mesh(mesh, &opts, method).unwrap()))
            });
        }
    }
    g.finish();
}

criterion_group!(broadphase, benches);
criterion_main!(broadphase);
