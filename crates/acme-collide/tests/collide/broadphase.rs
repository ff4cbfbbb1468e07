//! The three broadphases against each other and against hand-made scenes.

use acme_collide::{
    Broadphase, CollideError, CollisionList, GridBroadphase, NaiveBroadphase, PointCloud,
    SceneExtents, VoxelBroadphase, point_distance,
};
use acme_shape::{Dim, Real, Vector};
use proptest::prelude::*;

/// A scene: per body, its positions and active indices.
#[derive(Clone, Debug)]
struct Scene {
    dim: Dim,
    bodies: Vec<(u32, Vec<Vector>, Vec<u32>)>,
}

impl Scene {
    fn clouds(&self) -> Vec<PointCloud<'_>> {
        self.bodies
            .iter()
            .map(|(id, p, a)| PointCloud::new(*id, p, a))
            .collect()
    }
}

/// All three searches; asserts they agree and returns the list.
fn all_agree(scene: &Scene, d_t: Real, extents: SceneExtents, voxels: usize) -> CollisionList {
    let clouds = scene.clouds();
    let naive = NaiveBroadphase::new(scene.dim)
        .find_contacts(&clouds, d_t)
        .unwrap();
    let voxel = VoxelBroadphase::new(scene.dim, extents, voxels)
        .unwrap()
        .find_contacts(&clouds, d_t)
        .unwrap();
    let grid = GridBroadphase::new(scene.dim)
        .find_contacts(&clouds, d_t)
        .unwrap();
    assert_eq!(voxel, naive, "classic voxel broadphase differs from naive");
    assert_eq!(grid, naive, "modern grid broadphase differs from naive");
    naive
}

fn unit_extents() -> SceneExtents {
    SceneExtents {
        min: Vector::splat(-1.0),
        max: Vector::splat(1.0),
    }
}

fn scene_strategy(dim: Dim) -> impl Strategy<Value = (Scene, Real, usize, Real)> {
    let z = dim == Dim::Three;
    let point = (-1.2f64..1.2, -1.2f64..1.2, -1.2f64..1.2)
        .prop_map(move |(x, y, zz)| Vector::new(x, y, if z { zz } else { 0.0 }));
    let body = prop::collection::vec(point, 0..30);
    (
        prop::collection::vec(body, 2..6),
        0.02f64..0.4,
        1usize..10,
        // Extents a little smaller than the points' spread, so some points are outside.
        0.6f64..1.3,
        prop::collection::vec(
            (0usize..6, 0usize..6, -1.0f64..1.0, -1.0f64..1.0, 0u8..3),
            0..6,
        ),
    )
        .prop_map(move |(bodies, d_t, voxels, half, planted)| {
            let mut bodies: Vec<(u32, Vec<Vector>, Vec<u32>)> = bodies
                .into_iter()
                .enumerate()
                // Ids out of order and sparse, to test the sorting by id.
                .map(|(i, p)| (((i as u32) * 7919) % 13, p, Vec::new()))
                .collect();
            let n = bodies.len();
            // Planted pairs on a line x = 0 → x = D: the computed distance is D exactly
            // (dy = dz = 0 and sqrt(D²) = D), with D = d_t and one ulp either side.
            for (i, j, y, zz, which) in planted {
                let (i, j) = (i % n, j % n);
                if i == j {
                    continue;
                }
                let target = match which {
                    0 => d_t,
                    1 => d_t.next_up(),
                    _ => d_t.next_down(),
                };
                let zz = if z { zz } else { 0.0 };
                bodies[i].1.push(Vector::new(0.0, y, zz));
                bodies[j].1.push(Vector::new(target, y, zz));
            }
            // Active: every point but a few, in a shuffled order.
            for (_, p, a) in &mut bodies {
                *a = (0..p.len() as u32).rev().filter(|k| k % 5 != 3).collect();
            }
            (Scene { dim, bodies }, d_t, voxels, half)
        })
}

proptest! {
    // 48 cases in the suite; set PROPTEST_CASES for a longer search.
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48),
        ..ProptestConfig::default()
    })]

    #[test]
    fn classic_modern_and_naive_agree_in_3d((scene, d_t, voxels, half) in scene_strategy(Dim::Three)) {
        let extents = SceneExtents { min: Vector::splat(-half), max: Vector::splat(half) };
        let list = all_agree(&scene, d_t, extents, voxels);
        check_list(&scene, &list, d_t);
    }

    #[test]
    fn classic_modern_and_naive_agree_in_2d((scene, d_t, voxels, half) in scene_strategy(Dim::Two)) {
        let extents = SceneExtents { min: Vector::splat(-half), max: Vector::splat(half) };
        let list = all_agree(&scene, d_t, extents, voxels);
        check_list(&scene, &list, d_t);
    }
}

/// Every reported pair is within d_t with a unit normal from a to b, and the order is sorted.
fn check_list(scene: &Scene, list: &CollisionList, d_t: Real) {
    let pos = |id: u32, i: u32| {
        let b = scene.bodies.iter().find(|b| b.0 == id).unwrap();
        b.1[i as usize]
    };
    let keys: Vec<_> = list.contacts.iter().map(|c| (c.a, c.b)).collect();
    let mut sorted = keys.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(keys, sorted);
    for c in &list.contacts {
        assert!(c.a < c.b && !c.pairs.is_empty());
        for w in c.pairs.windows(2) {
            assert!((w[0].a, w[0].b) < (w[1].a, w[1].b));
        }
        for p in &c.pairs {
            let (pa, pb) = (pos(c.a, p.a), pos(c.b, p.b));
            assert_eq!(p.distance, point_distance(pa, pb));
            assert!(p.distance <= d_t);
            if p.distance > 0.0 {
                assert!((p.normal.length() - 1.0).abs() < 1e-12);
                assert!((pa + p.normal * p.distance - pb).length() < 1e-12);
            }
        }
    }
}

#[test]
fn planted_pairs_at_exactly_d_t_are_in_and_one_ulp_beyond_is_out() {
    let d_t = 0.1;
    for dim in [Dim::Two, Dim::Three] {
        let a = vec![
            Vector::new(0.0, 0.0, 0.0),
            Vector::new(0.0, 0.5, 0.0),
            Vector::new(0.0, -0.5, 0.0),
        ];
        let b = vec![
            Vector::new(d_t, 0.0, 0.0),
            Vector::new(d_t.next_up(), 0.5, 0.0),
            Vector::new(d_t.next_down(), -0.5, 0.0),
        ];
        let scene = Scene {
            dim,
            bodies: vec![(0, a, vec![0, 1, 2]), (1, b, vec![0, 1, 2])],
        };
        for voxels in [1, 3, 8, 40] {
            let list = all_agree(&scene, d_t, unit_extents(), voxels);
            let pairs: Vec<_> = list.contacts[0].pairs.iter().map(|p| (p.a, p.b)).collect();
            // Exactly d_t (inclusive) and one ulp below are in; one ulp above is out.
            assert_eq!(pairs, vec![(0, 0), (2, 2)]);
            assert_eq!(list.contacts[0].pairs[0].distance, d_t);
        }
    }
}

#[test]
fn parallel_and_serial_runs_give_identical_lists() {
    // A dense scene: two interpenetrating lattices of 4000 points, many pairs across many
    // voxels and cells (enough points for the grid search to split its work).
    let lattice = |offset: Vector| -> Vec<Vector> {
        let mut v = Vec::new();
        for i in 0..20 {
            for j in 0..20 {
                for k in 0..10 {
                    v.push(offset + Vector::new(i as Real, j as Real, k as Real) * 0.05);
                }
            }
        }
        v
    };
    let a = lattice(Vector::ZERO);
    let b = lattice(Vector::new(0.013, 0.021, 0.017));
    let active: Vec<u32> = (0..a.len() as u32).collect();
    let clouds = [
        PointCloud::new(4, &a, &active),
        PointCloud::new(9, &b, &active),
    ];
    let extents = SceneExtents {
        min: Vector::ZERO,
        max: Vector::splat(1.0),
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let g = GridBroadphase::new(Dim::Three)
                .find_contacts(&clouds, 0.04)
                .unwrap();
            let v = VoxelBroadphase::new(Dim::Three, extents, 8)
                .unwrap()
                .find_contacts(&clouds, 0.04)
                .unwrap();
            (g, v)
        })
    };
    let (g1, v1) = run(1);
    let (g4, v4) = run(4);
    assert!(g1.pair_count() > 1000, "pairs {}", g1.pair_count());
    assert_eq!(g1, g4);
    assert_eq!(v1, v4);
    assert_eq!(g1, v1);
}

#[test]
fn points_outside_the_extents_are_never_missed() {
    // Two bodies touching far outside the scene extents, beyond a corner.
    let a = vec![Vector::new(5.0, 5.0, 5.0), Vector::new(-7.0, 0.0, 0.0)];
    let b = vec![Vector::new(5.05, 5.0, 5.0), Vector::new(-7.0, 0.05, 0.0)];
    let scene = Scene {
        dim: Dim::Three,
        bodies: vec![(0, a, vec![0, 1]), (1, b, vec![0, 1])],
    };
    let clouds = scene.clouds();
    let mut classic = VoxelBroadphase::new(Dim::Three, unit_extents(), 8).unwrap();
    let list = classic.find_contacts(&clouds, 0.1).unwrap();
    assert_eq!(list.pair_count(), 2);
    assert_eq!(classic.outside_count(), 4);
    let list_naive = all_agree(&scene, 0.1, unit_extents(), 8);
    assert_eq!(list, list_naive);
    // A point on the upper boundary is inside.
    let c = vec![Vector::splat(1.0)];
    let d = vec![Vector::splat(0.99)];
    let clouds = [PointCloud::new(0, &c, &[0]), PointCloud::new(1, &d, &[0])];
    assert_eq!(classic.find_contacts(&clouds, 0.1).unwrap().pair_count(), 1);
    assert_eq!(classic.outside_count(), 0);
}

#[test]
fn fine_voxels_widen_the_neighbourhood_instead_of_missing_pairs() {
    // 40 voxels over 2 units: voxels of 0.05, tolerance 0.3 spans six of them.
    let a = vec![Vector::new(0.0, 0.0, 0.0)];
    let b = vec![Vector::new(0.29, 0.0, 0.0)];
    let scene = Scene {
        dim: Dim::Three,
        bodies: vec![(0, a, vec![0]), (1, b, vec![0])],
    };
    assert_eq!(all_agree(&scene, 0.3, unit_extents(), 40).pair_count(), 1);
}

#[test]
fn exposed_interior_points_enter_by_appending_to_active() {
    let a = vec![Vector::new(0.0, 0.0, 0.0), Vector::new(0.5, 0.0, 0.0)];
    let b = vec![Vector::new(0.55, 0.0, 0.0)];
    let mut active_a = vec![0u32];
    let mut grid = GridBroadphase::new(Dim::Three);
    let mut voxel = VoxelBroadphase::new(Dim::Three, unit_extents(), 8).unwrap();
    let before = {
        let clouds = [
            PointCloud::new(0, &a, &active_a),
            PointCloud::new(1, &b, &[0]),
        ];
        assert_eq!(voxel.find_contacts(&clouds, 0.1).unwrap().pair_count(), 0);
        grid.find_contacts(&clouds, 0.1).unwrap()
    };
    assert!(before.is_empty());
    // Point 1 was interior; a fracture exposes it.
    active_a.push(1);
    let clouds = [
        PointCloud::new(0, &a, &active_a),
        PointCloud::new(1, &b, &[0]),
    ];
    let after = grid.find_contacts(&clouds, 0.1).unwrap();
    assert_eq!(after, voxel.find_contacts(&clouds, 0.1).unwrap());
    assert_eq!(after.colliding_points(0).collect::<Vec<_>>(), vec![1]);
    assert_eq!(after.colliding_bodies().collect::<Vec<_>>(), vec![0, 1]);
}

#[test]
fn marks_and_lookups() {
    let a = vec![Vector::new(0.0, 0.0, 0.0), Vector::new(1.0, 0.0, 0.0)];
    let b = vec![Vector::new(0.05, 0.0, 0.0), Vector::new(0.0, 0.05, 0.0)];
    let c = vec![Vector::new(1.05, 0.0, 0.0)];
    let d = vec![Vector::new(9.0, 0.0, 0.0)];
    let clouds = [
        PointCloud::new(20, &a, &[0, 1]),
        PointCloud::new(10, &b, &[0, 1]),
        PointCloud::new(30, &c, &[0]),
        PointCloud::new(40, &d, &[0]),
    ];
    let list = GridBroadphase::new(Dim::Two)
        .find_contacts(&clouds, 0.1)
        .unwrap();
    assert_eq!(
        list.contacts.iter().map(|c| (c.a, c.b)).collect::<Vec<_>>(),
        vec![(10, 20), (20, 30)]
    );
    assert_eq!(
        list.colliding_bodies().collect::<Vec<_>>(),
        vec![10, 20, 30]
    );
    assert_eq!(list.colliding_points(20).collect::<Vec<_>>(), vec![0, 1]);
    assert_eq!(list.colliding_points(10).collect::<Vec<_>>(), vec![0, 1]);
    assert_eq!(list.colliding_points(40).count(), 0);
    assert_eq!(list.contact(30, 20).unwrap().pairs.len(), 1);
    assert!(list.contact(10, 30).is_none());
    // Normal from a (body 10, point 1 at (0, .05)) to b (body 20, point 0 at the origin).
    let p = list.contact(10, 20).unwrap().pairs[1];
    assert_eq!((p.a, p.b), (1, 0));
    assert!((p.normal - Vector::new(0.0, -1.0, 0.0)).length() < 1e-15);
}

#[test]
fn coincident_points_have_a_zero_normal() {
    let a = vec![Vector::new(0.3, 0.3, 0.3)];
    let clouds = [PointCloud::new(0, &a, &[0]), PointCloud::new(1, &a, &[0])];
    let list = GridBroadphase::new(Dim::Three)
        .find_contacts(&clouds, 0.1)
        .unwrap();
    let p = list.contacts[0].pairs[0];
    assert_eq!((p.distance, p.normal), (0.0, Vector::ZERO));
}

#[test]
fn grid_culls_distant_bodies() {
    // 100 bodies of 4 points, spread 10 apart, and one touching pair.
    let mut bodies: Vec<Vec<Vector>> = (0..100)
        .map(|i| {
            let o = Vector::new((i % 10) as Real * 10.0, (i / 10) as Real * 10.0, 0.0);
            (0..4)
                .map(|k| o + Vector::new(k as Real * 0.1, 0.0, 0.0))
                .collect()
        })
        .collect();
    bodies[1] = (0..4)
        .map(|k| Vector::new(0.35 + k as Real * 0.1, 0.0, 0.0))
        .collect();
    let active = [0u32, 1, 2, 3];
    let clouds: Vec<_> = bodies
        .iter()
        .enumerate()
        .map(|(i, p)| PointCloud::new(i as u32, p, &active))
        .collect();
    let mut grid = GridBroadphase::new(Dim::Two);
    let list = grid.find_contacts(&clouds, 0.1).unwrap();
    // Body 0 has points at x = 0, .1, .2, .3 and body 1 at .35, .45, .55, .65: only
    // (.3, .35) is within 0.1.
    assert_eq!(list.pair_count(), 1);
    assert_eq!(grid.stats().body_pairs, 1);
    // Only points within d_t of the partner's box enter the grid: .3 of body 0 and .35 of
    // body 1; the other 398 points never do.
    assert_eq!(grid.stats().candidates, 2);
}

#[test]
fn bad_input_gives_typed_errors() {
    let p = vec![
        Vector::ZERO,
        Vector::new(Real::NAN, 0.0, 0.0),
        Vector::new(0.0, 0.0, 0.5),
    ];
    let mut searches: Vec<Box<dyn Broadphase>> = vec![
        Box::new(NaiveBroadphase::new(Dim::Two)),
        Box::new(VoxelBroadphase::new(Dim::Two, unit_extents(), 8).unwrap()),
        Box::new(GridBroadphase::new(Dim::Two)),
    ];
    for s in &mut searches {
        let ok = [PointCloud::new(0, &p, &[0])];
        for d_t in [0.0, -1.0, Real::NAN, Real::INFINITY] {
            assert!(matches!(
                s.find_contacts(&ok, d_t),
                Err(CollideError::InvalidTolerance { .. })
            ));
        }
        let nan = [PointCloud::new(5, &p, &[0, 1])];
        assert!(matches!(
            s.find_contacts(&nan, 0.1),
            Err(CollideError::NonFinitePosition {
                body: 5,
                point: 1,
                ..
            })
        ));
        let off = [PointCloud::new(5, &p, &[2])];
        assert_eq!(
            s.find_contacts(&off, 0.1),
            Err(CollideError::OffPlane {
                body: 5,
                point: 2,
                z: 0.5
            })
        );
        let range = [PointCloud::new(5, &p, &[3])];
        assert_eq!(
            s.find_contacts(&range, 0.1),
            Err(CollideError::ActiveOutOfRange {
                body: 5,
                index: 3,
                len: 3
            })
        );
        let twice = [PointCloud::new(5, &p, &[0, 0])];
        assert_eq!(
            s.find_contacts(&twice, 0.1),
            Err(CollideError::DuplicateActive { body: 5, point: 0 })
        );
        let same = [PointCloud::new(5, &p, &[0]), PointCloud::new(5, &p, &[0])];
        assert_eq!(
            s.find_contacts(&same, 0.1),
            Err(CollideError::DuplicateBody { body: 5 })
        );
        // After errors the search still works (scratch left clean).
        let good = [PointCloud::new(0, &p, &[0]), PointCloud::new(1, &p, &[0])];
        assert_eq!(s.find_contacts(&good, 0.1).unwrap().pair_count(), 1);
    }
    assert_eq!(
        VoxelBroadphase::new(Dim::Three, unit_extents(), 0).err(),
        Some(CollideError::ZeroVoxels)
    );
    assert!(matches!(
        VoxelBroadphase::new(Dim::Three, unit_extents(), 1000),
        Err(CollideError::TooManyVoxels { .. })
    ));
    let flat = SceneExtents {
        min: Vector::ZERO,
        max: Vector::new(1.0, 1.0, 0.0),
    };
    assert!(matches!(
        VoxelBroadphase::new(Dim::Three, flat, 8),
        Err(CollideError::InvalidExtents { .. })
    ));
    // The same extents are fine in 2D, where z is unused.
    assert!(VoxelBroadphase::new(Dim::Two, flat, 8).is_ok());
    // A tolerance far too small for the span of the points near contact.
    let far = vec![Vector::ZERO, Vector::new(1e6, 0.0, 0.0)];
    let near = vec![
        Vector::new(1e-9, 0.0, 0.0),
        Vector::new(1e6 + 1e-9, 0.0, 0.0),
    ];
    let big = vec![Vector::new(-1.0, 0.0, 0.0), Vector::new(2e6, 0.0, 0.0)];
    let clouds = [
        PointCloud::new(0, &far, &[0, 1]),
        PointCloud::new(1, &near, &[0, 1]),
        PointCloud::new(2, &big, &[0, 1]),
    ];
    assert!(matches!(
        GridBroadphase::new(Dim::Two).find_contacts(&clouds, 1e-4),
        Err(CollideError::GridSpanTooLarge { .. })
    ));
}

#[test]
fn regression_bvh_leaf_ids_with_an_empty_cloud_first() {
    // parry3d 0.31.1's `Bvh::from_iter` panics ("key not present") for one or two leaves whose
    // ids are not 0 and 1; an empty first cloud used to give leaves 1 and 2.
    let a = vec![Vector::ZERO];
    let b = vec![Vector::new(0.05, 0.0, 0.0)];
    let clouds = [
        PointCloud::new(0, &[], &[]),
        PointCloud::new(1, &a, &[0]),
        PointCloud::new(2, &b, &[0]),
    ];
    let list = GridBroadphase::new(Dim::Three)
        .find_contacts(&clouds, 0.1)
        .unwrap();
    assert_eq!(list.pair_count(), 1);
}

#[test]
fn one_grid_search_reused_over_moving_and_changing_scenes_matches_naive() {
    // The modern search keeps its body tree between queries (refit while the bodies stay the
    // same, rebuild when they change): its answers must not depend on that history.
    let mut seed = 0x9E37_79B9_7F4A_7C15u64;
    let mut rand = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as Real / (1u64 << 53) as Real
    };
    let mut grid = GridBroadphase::new(Dim::Three);
    let mut naive = NaiveBroadphase::new(Dim::Three);
    let mut bodies: Vec<Vec<Vector>> = Vec::new();
    let mut total_pairs = 0;
    for step in 0..60 {
        if step % 10 == 0 {
            // A different set of bodies (count, sizes, one sometimes empty).
            let count = 2 + (rand() * 6.0) as usize;
            bodies = (0..count)
                .map(|b| {
                    let n = if b == 1 && step % 20 == 0 {
                        0
                    } else {
                        1 + (rand() * 20.0) as usize
                    };
                    let c = Vector::new(rand(), rand(), rand()) * 1.0;
                    (0..n)
                        .map(|_| c + Vector::new(rand(), rand(), rand()) * 0.5)
                        .collect()
                })
                .collect();
        } else {
            // The same bodies, moved (rigid shift and jitter).
            for b in &mut bodies {
                let shift = (Vector::new(rand(), rand(), rand()) - Vector::splat(0.5)) * 0.4;
                for p in b.iter_mut() {
                    *p += shift + (Vector::new(rand(), rand(), rand()) - Vector::splat(0.5)) * 0.02;
                }
            }
        }
        let actives: Vec<Vec<u32>> = bodies
            .iter()
            .map(|b| (0..b.len() as u32).collect())
            .collect();
        let clouds: Vec<_> = bodies
            .iter()
            .zip(&actives)
            .enumerate()
            .map(|(i, (p, a))| PointCloud::new(i as u32, p, a))
            .collect();
        let expected = naive.find_contacts(&clouds, 0.15).unwrap();
        total_pairs += expected.pair_count();
        assert_eq!(
            grid.find_contacts(&clouds, 0.15).unwrap(),
            expected,
            "step {step}"
        );
    }
    assert!(
        total_pairs > 50,
        "too few contacts to test anything: {total_pairs}"
    );
}

#[test]
fn far_from_the_origin_the_searches_still_agree() {
    // Coordinates near 10⁷ with d_t = 10⁻³: ulps of 2·10⁻⁹, boxes and cells must not round
    // pairs away. Planted pairs at d_t (offsets of 2⁻¹⁰ along x from x = 2²³ are exact) and
    // 2⁻²⁸ (two ulps of the coordinate) beyond.
    let base = Vector::new(8_388_608.0, 1.0e7, -3.0e6);
    let d_t = 1.0 / 1024.0;
    let ulp = 2.0 * f64::EPSILON * 8_388_608.0;
    let a = vec![
        base,
        base + Vector::new(0.0, 0.01, 0.0),
        base + Vector::new(0.0, -0.01, 0.0),
    ];
    let b = vec![
        base + Vector::new(d_t, 0.0, 0.0),
        base + Vector::new(d_t + ulp, 0.01, 0.0),
        base + Vector::new(-d_t, -0.01, 0.0),
    ];
    assert_eq!(point_distance(a[0], b[0]), d_t);
    assert!(point_distance(a[1], b[1]) > d_t);
    let scene = Scene {
        dim: Dim::Three,
        bodies: vec![(0, a, vec![0, 1, 2]), (1, b, vec![0, 1, 2])],
    };
    let extents = SceneExtents {
        min: base - Vector::splat(1.0),
        max: base + Vector::splat(1.0),
    };
    let list = all_agree(&scene, d_t, extents, 8);
    let pairs: Vec<_> = list.contacts[0].pairs.iter().map(|p| (p.a, p.b)).collect();
    assert_eq!(pairs, vec![(0, 0), (2, 2)]);
}
