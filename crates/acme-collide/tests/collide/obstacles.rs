//! Static obstacles: distances and normals against analytic values, and bad input.

use acme_collide::{CollideError, MeshObstacle, Obstacle, PointCloud, obstacle_contacts};
use acme_shape::{Real, Vector};
use glam::DQuat;

/// Signed distance from parry3d (f32) for cross-checks.
fn parry_signed(obstacle: &Obstacle, p: Vector) -> Real {
    let (pose, shape) = obstacle.parry_shape().unwrap();
    let proj = shape.project_point(&pose, p.as_vec3(), false);
    let d = (proj.point.as_dvec3() - p).length();
    if proj.is_inside { -d } else { d }
}

#[test]
fn ground_plane_distances_are_exact_in_f64_far_from_the_origin() {
    // A tilted plane through a point 3·10⁶ from the origin; test points at known offsets t
    // along the unit normal n = (1, 2, 2)/3 plus a tangential shift.
    let p0 = Vector::new(1e6, 2e6, 2e6);
    let n = Vector::new(1.0, 2.0, 2.0) / 3.0;
    let tangent = Vector::new(2.0, -1.0, 0.0) / 5.0f64.sqrt();
    let ground = Obstacle::HalfSpace {
        point: p0,
        normal: Vector::new(1.0, 2.0, 2.0), // not unit: normalised internally
    };
    for t in [-0.3, -1e-3, 0.0, 1e-4, 0.25] {
        let p = p0 + n * t + tangent * 37.0;
        let (d, normal) = ground.signed_distance(p).unwrap();
        // f64 rounding of coordinates near 3e6: a few 1e-10.
        assert!((d - t).abs() < 1e-8, "t {t}: d {d}");
        assert!((normal - n).length() < 1e-15);
        // parry3d in f32 is off by up to ~0.1 here (ulp of 3e6 in f32 is 0.25).
        let e32 = (parry_signed(&ground, p) - t).abs();
        println!(
            "t {t}: f64 error {:.1e}, parry f32 error {e32:.1e}",
            (d - t).abs()
        );
        assert!(e32 < 1.0, "parry f32 error {e32}");
    }
}

#[test]
fn ball_distances_match_the_analytic_formula() {
    let ball = Obstacle::Ball {
        centre: Vector::new(1.0, -2.0, 0.5),
        radius: 0.75,
    };
    for p in [
        Vector::new(3.0, -2.0, 0.5),
        Vector::new(1.0, -2.0, 0.6),
        Vector::new(0.0, 0.0, 0.0),
    ] {
        let offset = p - Vector::new(1.0, -2.0, 0.5);
        let (d, n) = ball.signed_distance(p).unwrap();
        assert!((d - (offset.length() - 0.75)).abs() < 1e-15);
        assert!((n - offset.normalize()).length() < 1e-15);
        assert!((d - parry_signed(&ball, p)).abs() < 1e-5);
    }
}

#[test]
fn rotated_box_distances_match_analytic_values_and_parry() {
    let rotation = DQuat::from_rotation_z(30f64.to_radians());
    let centre = Vector::new(0.5, 0.25, -1.0);
    let half = Vector::new(1.0, 0.5, 0.25);
    let cuboid = Obstacle::Cuboid {
        centre,
        half_extents: half,
        rotation,
    };
    let world = |local: Vector| centre + rotation * local;
    // (local point, analytic signed distance, analytic local normal)
    let cases = [
        (Vector::new(1.5, 0.0, 0.0), 0.5, Vector::X),
        (Vector::new(0.0, -0.9, 0.1), 0.4, -Vector::Y),
        (Vector::new(0.0, 0.0, 0.2), -0.05, Vector::Z),
        (Vector::new(0.8, 0.1, 0.0), -0.2, Vector::X),
        (
            Vector::new(2.0, 1.5, 0.0),
            2.0f64.sqrt(),
            Vector::new(1.0, 1.0, 0.0) / 2.0f64.sqrt(),
        ),
    ];
    for (local, expected, n_local) in cases {
        let p = world(local);
        let (d, n) = cuboid.signed_distance(p).unwrap();
        assert!((d - expected).abs() < 1e-12, "{local}: {d} vs {expected}");
        assert!((n - rotation * n_local).length() < 1e-12);
        // parry3d's f32 cuboid agrees to f32 precision.
        assert!((d - parry_signed(&cuboid, p)).abs() < 1e-5, "{local}");
    }
    // The contact query (which prepares the box once) gives the same values.
    let points: Vec<Vector> = cases.iter().map(|c| world(c.0)).collect();
    let found = obstacle_contacts(
        &cuboid,
        &PointCloud::new(0, &points, &[0, 1, 2, 3, 4]),
        0.45,
    )
    .unwrap();
    assert_eq!(
        found.iter().map(|c| c.point).collect::<Vec<_>>(),
        vec![1, 2, 3]
    );
    for c in found {
        assert_eq!(
            (c.distance, c.normal),
            cuboid.signed_distance(points[c.point as usize]).unwrap()
        );
    }
}

/// A closed, outward-facing cube mesh of half edge `h` centred at `c`.
fn cube_mesh(c: Vector, h: Real) -> (Vec<Vector>, Vec<[u32; 3]>) {
    let v: Vec<Vector> = (0..8)
        .map(|i| {
            c + Vector::new(
                if i & 1 == 0 { -h } else { h },
                if i & 2 == 0 { -h } else { h },
                if i & 4 == 0 { -h } else { h },
            )
        })
        .collect();
    let quads = [
        [0, 2, 3, 1], // z−
        [4, 5, 7, 6], // z+
        [0, 1, 5, 4], // y−
        [2, 6, 7, 3], // y+
        [0, 4, 6, 2], // x−
        [1, 3, 7, 5], // x+
    ];
    let t = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    (v, t)
}

#[test]
fn closed_mesh_gives_signed_box_distances() {
    let c = Vector::new(5.0, 5.0, 5.0);
    let (v, t) = cube_mesh(c, 1.0);
    let mesh = Obstacle::TriMesh(Box::new(MeshObstacle::new(&v, &t).unwrap()));
    let cases = [
        (Vector::new(1.5, 0.0, 0.0), 0.5, Vector::X),
        (Vector::new(0.2, -0.7, 0.1), -0.3, -Vector::Y),
        (Vector::new(0.0, 0.0, 0.0), -1.0, Vector::ZERO), // centre: any face
        (
            Vector::new(2.0, 2.0, 0.0),
            2.0f64.sqrt(),
            Vector::new(1.0, 1.0, 0.0) / 2.0f64.sqrt(),
        ),
        (Vector::new(0.0, 0.0, -1.0), 0.0, -Vector::Z),
    ];
    for (local, expected, n) in cases {
        let (d, normal) = mesh.signed_distance(c + local).unwrap();
        // parry works in f32 relative to the mesh centre: ~1e-7 of the mesh size.
        assert!((d - expected).abs() < 1e-5, "{local}: {d} vs {expected}");
        if n != Vector::ZERO {
            assert!((normal - n).length() < 1e-5, "{local}: normal {normal}");
        }
    }
}

#[test]
fn open_mesh_gives_unsigned_distances() {
    // A floor square z = 0 from two triangles facing +z.
    let v = [
        Vector::new(-1.0, -1.0, 0.0),
        Vector::new(1.0, -1.0, 0.0),
        Vector::new(1.0, 1.0, 0.0),
        Vector::new(-1.0, 1.0, 0.0),
    ];
    let t = [[0, 1, 2], [0, 2, 3]];
    let m = MeshObstacle::new(&v, &t).unwrap();
    assert!(!m.is_closed());
    let floor = Obstacle::TriMesh(Box::new(m));
    let (d, n) = floor.signed_distance(Vector::new(0.2, 0.3, -0.4)).unwrap();
    assert!((d - 0.4).abs() < 1e-6);
    assert!((n + Vector::Z).length() < 1e-6);
}

#[test]
fn contacts_within_d_t_include_penetration_and_are_sorted() {
    let ground = Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Z,
    };
    let d_t: Real = 0.1;
    let p: Vec<Vector> = [-0.2, 1.0, 0.0, 0.05, d_t, d_t.next_up(), -50.0]
        .iter()
        .map(|&z| Vector::new(0.3, -0.2, z))
        .collect();
    let cloud = PointCloud::new(0, &p, &[6, 5, 4, 3, 2, 1, 0]);
    let contacts = obstacle_contacts(&ground, &cloud, d_t).unwrap();
    let points: Vec<u32> = contacts.iter().map(|c| c.point).collect();
    // z ≤ d_t inclusive, however deep; one ulp above d_t is out.
    assert_eq!(points, vec![0, 2, 3, 4, 6]);
    assert_eq!(contacts[0].distance, -0.2);
    assert_eq!(contacts[4].distance, -50.0);
    assert!(contacts.iter().all(|c| c.normal == Vector::Z));
    // A mesh obstacle: a point deep inside a big cube is found though far from every face.
    let (v, t) = cube_mesh(Vector::ZERO, 10.0);
    let cube = Obstacle::TriMesh(Box::new(MeshObstacle::new(&v, &t).unwrap()));
    let q = [
        Vector::ZERO,
        Vector::new(10.05, 0.0, 0.0),
        Vector::new(10.5, 0.0, 0.0),
    ];
    let found = obstacle_contacts(&cube, &PointCloud::new(1, &q, &[0, 1, 2]), d_t).unwrap();
    assert_eq!(
        found.iter().map(|c| c.point).collect::<Vec<_>>(),
        vec![0, 1]
    );
    assert!((found[0].distance + 10.0).abs() < 1e-4);
    assert!((found[1].distance - 0.05).abs() < 1e-5);
}

#[test]
fn bad_obstacles_and_meshes_are_named() {
    let field = |o: Obstacle| match o.validate() {
        Err(CollideError::InvalidObstacle { field, .. }) => field,
        other => panic!("expected an error, got {other:?}"),
    };
    assert_eq!(
        field(Obstacle::HalfSpace {
            point: Vector::ZERO,
            normal: Vector::ZERO
        }),
        "HalfSpace.normal"
    );
    assert_eq!(
        field(Obstacle::Ball {
            centre: Vector::ZERO,
            radius: -1.0
        }),
        "Ball.radius"
    );
    assert_eq!(
        field(Obstacle::Cuboid {
            centre: Vector::ZERO,
            half_extents: Vector::ONE,
            rotation: DQuat::from_xyzw(0.0, 0.0, 0.0, 2.0),
        }),
        "Cuboid.rotation"
    );
    assert_eq!(
        field(Obstacle::aabb(Vector::ZERO, Vector::new(1.0, 0.0, 1.0))),
        "Cuboid.half_extents"
    );
    assert_eq!(
        field(Obstacle::Ball {
            centre: Vector::new(Real::NAN, 0.0, 0.0),
            radius: 1.0
        }),
        "Ball.centre"
    );
    let ground = Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Z,
    };
    let p = [Vector::new(0.0, 0.0, Real::NAN)];
    assert!(matches!(
        obstacle_contacts(&ground, &PointCloud::new(3, &p, &[0]), 0.1),
        Err(CollideError::NonFinitePosition {
            body: 3,
            point: 0,
            ..
        })
    ));
    assert!(matches!(
        obstacle_contacts(&ground, &PointCloud::new(3, &p, &[0]), 0.0),
        Err(CollideError::InvalidTolerance { .. })
    ));

    let mesh_field = |v: &[Vector], t: &[[u32; 3]]| match MeshObstacle::new(v, t) {
        Err(CollideError::InvalidMesh { field, .. }) => field,
        other => panic!("expected an error, got {other:?}"),
    };
    let (v, mut t) = cube_mesh(Vector::ZERO, 1.0);
    assert_eq!(mesh_field(&v, &[]), "triangles");
    assert_eq!(mesh_field(&v, &[[0, 1, 9]]), "triangles");
    // Inside-out: every triangle reversed.
    let inverted: Vec<[u32; 3]> = t.iter().map(|&[a, b, c]| [a, c, b]).collect();
    assert_eq!(mesh_field(&v, &inverted), "triangles");
    // One triangle flipped: inconsistent orientation.
    t[0] = [t[0][0], t[0][2], t[0][1]];
    assert_eq!(mesh_field(&v, &t), "topology");
}

/// `support_distance`: the depth along a fixed face normal, which keeps growing past the
/// middle of a thin box where the nearest face flips (issue 11, pass-through).
#[test]
fn support_distance_measures_along_the_entry_face() {
    let rotation = DQuat::from_rotation_z(0.4);
    let plate = Obstacle::Cuboid {
        centre: Vector::new(1.0, 2.0, 3.0),
        half_extents: Vector::new(0.5, 0.5, 0.05),
        rotation,
    };
    let top = rotation * Vector::Z;
    let side = rotation * Vector::X;
    // From the top face down through the plate: the depth below the top face grows
    // linearly, while the nearest-face distance turns back past the middle.
    for k in 0..=10 {
        let depth = 0.01 * k as f64;
        let p = Vector::new(1.0, 2.0, 3.05) - depth * top;
        let d = plate.support_distance(p, top).unwrap();
        assert!((d + depth).abs() < 1e-12, "{depth}: {d}");
        let (nearest, _) = plate.signed_distance(p).unwrap();
        assert!(
            (nearest + depth.min(0.1 - depth)).abs() < 1e-12,
            "{depth}: {nearest}"
        );
    }
    // Along a side face, and outside (positive).
    let p = Vector::new(1.0, 2.0, 3.0) + 0.7 * side;
    assert!((plate.support_distance(p, side).unwrap() - 0.2).abs() < 1e-12);
    // A half-space has a supporting plane for its own normal only; a ball has none.
    let floor = Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::new(0.0, 0.0, 2.0),
    };
    assert_eq!(
        floor.support_distance(Vector::new(5.0, 1.0, -0.25), Vector::Z),
        Some(-0.25)
    );
    assert_eq!(floor.support_distance(Vector::ZERO, Vector::X), None);
    let ball = Obstacle::Ball {
        centre: Vector::ZERO,
        radius: 1.0,
    };
    assert_eq!(ball.support_distance(Vector::ZERO, Vector::Z), None);
}
