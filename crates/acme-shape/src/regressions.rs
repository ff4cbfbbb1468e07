//! Regression tests: the crashes and misreports of issue 14 and those the fuzz harness
//! (crates/acme-fuzz) found, each named for what it was. None of them may allocate much: the
//! requests that used to take gigabytes run under a small scoped budget and must be refused
//! before they allocate.

use glam::DVec2;

use crate::{
    Circle, FillMethod, MemoryBudget, NurbsCurve, NurbsPatch, NurbsSurface, PolyMesh, Polygon,
    RasterOptions, Real, ShapeError, Shell, Solid, Sphere, Vector,
};

const SMALL: MemoryBudget = MemoryBudget::from_bytes(1 << 30);

fn field_of(e: &ShapeError) -> Option<&'static str> {
    match e {
        ShapeError::InvalidField { field, .. } => Some(field),
        _ => None,
    }
}

fn reason_of(e: &ShapeError) -> String {
    match e {
        ShapeError::InvalidField { reason, .. } => reason.clone(),
        e => e.to_string(),
    }
}

/// Issue 14: a second shell of radius ~1e-20 beside a normal one: "capacity overflow" or a
/// 7.5 GB allocation in `Solid::new` (its box rounded to nothing, the piece count to
/// `usize::MAX`). A radius that cannot be told from its centre is now refused; one that can
/// makes an ordinary nested solid.
#[test]
fn second_shell_of_radius_1e_minus_20_neither_overflows_nor_allocates() {
    let e = Circle::new(DVec2::new(0.3, 0.0), 1e-20).unwrap_err();
    assert_eq!(field_of(&e), Some("radius"), "{e}");
    assert!(reason_of(&e).contains("resolution"), "{e}");
    let e = Sphere::new(Vector::new(1.0, 0.0, 0.0), 1e-20).unwrap_err();
    assert_eq!(field_of(&e), Some("radius"), "{e}");
    let e = NurbsSurface::sphere(Vector::new(1.0, 0.0, 0.0), 1e-20).unwrap_err();
    assert_eq!(field_of(&e), Some("radius"), "{e}");
    // Resolvable at the origin: a hole far below a cell, which the cutter simply misses.
    let solid = SMALL
        .scoped(|| {
            Solid::new(vec![
                Shell::from(Sphere::new(Vector::ZERO, 1.0).unwrap()),
                Shell::from(Sphere::new(Vector::ZERO, 1e-20).unwrap()),
            ])
        })
        .unwrap();
    let g = solid.rasterize(&RasterOptions::with_cells(8)).unwrap();
    assert!(g.filled_count() > 0);
}

/// Issue 14: coordinates near ±1e300 or `f64::MAX` were accepted by `Polygon::new` and
/// `PolyMesh::new` (area and perimeter overflowed to infinity), then aborted when sampled.
#[test]
fn coordinates_near_1e300_or_f64_max_are_rejected_by_polygon_and_mesh() {
    for big in [1e300, Real::MAX, 1e51] {
        let v = vec![
            DVec2::new(-big, 0.0),
            DVec2::new(big, 0.0),
            DVec2::new(0.0, big),
        ];
        let e = Polygon::new(v).unwrap_err();
        assert_eq!(field_of(&e), Some("vertices"), "{e}");
        assert!(reason_of(&e).contains("MAX_COORDINATE"), "{e}");
        let cube = PolyMesh::cube(Vector::ZERO, 1.0).unwrap();
        let v: Vec<Vector> = cube.vertices().iter().map(|&p| p * big).collect();
        let faces = cube.triangles().iter().map(|t| t.to_vec()).collect();
        let e = PolyMesh::new(v, faces).unwrap_err();
        assert_eq!(field_of(&e), Some("vertices"), "{e}");
        let e = PolyMesh::cuboid(Vector::ZERO, Vector::new(1.0, big, 1.0)).unwrap_err();
        assert_eq!(field_of(&e), Some("half.y"), "{e}");
    }
}

/// Issue 14: an overflowed polygon area was reported as "the polygon encloses zero area".
/// The coordinates that can overflow are now refused for what they are, and a derived
/// quantity that still overflows is `ShapeError::Overflow`, never "zero area".
#[test]
fn overflowed_polygon_area_is_not_reported_as_zero_area() {
    let v = vec![
        DVec2::new(-1e200, -1e200),
        DVec2::new(1e200, -1e200),
        DVec2::new(0.0, 1e200),
    ];
    let e = Polygon::new(v).unwrap_err();
    assert!(!e.to_string().contains("zero area"), "{e}");
    assert_eq!(
        crate::error::check_derived("vertices", "area", Real::INFINITY),
        Err(ShapeError::Overflow {
            field: "vertices",
            quantity: "area"
        })
    );
    // A genuinely flat polygon still says so.
    let flat = vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(1.0, 0.0),
        DVec2::new(2.0, 0.0),
    ];
    assert!(Polygon::new(flat).is_err());
}

/// A knot span of 1e-300 inside [0, 1]: the derivative bounds of the control net overflow.
/// Reported as an overflow of `control_points`, not as an allocation of `usize::MAX` samples.
#[test]
fn derivative_bound_overflow_is_reported_as_overflow() {
    let pts = vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(1.0, 0.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(0.0, 1.0),
        DVec2::new(0.0, 0.0),
    ];
    let knots = vec![0.0, 0.0, 0.0, 1e-300, 0.5, 1.0, 1.0, 1.0];
    let e = SMALL
        .scoped(|| NurbsCurve::new(2, knots, pts, vec![1.0; 5]))
        .unwrap_err();
    assert!(
        matches!(
            e,
            ShapeError::Overflow {
                field: "control_points",
                ..
            }
        ),
        "{e}"
    );
}

/// Issue 14: NURBS weights like 1.9e14 or 1e-300 were accepted, then `NurbsSurface::new`
/// aborted or `surface_patches` ran for minutes while memory grew to 3.5 GB.
#[test]
fn nurbs_weights_of_1_9e14_or_1e_minus_300_are_rejected() {
    let s = NurbsSurface::sphere(Vector::ZERO, 1.0).unwrap();
    let p = &s.patches()[0];
    for factor in [1.9e14, 1e-300, 1e7] {
        let mut w = p.weights().to_vec();
        w[7] *= factor;
        let e = NurbsPatch::new(
            2,
            2,
            p.knots_u().to_vec(),
            p.knots_v().to_vec(),
            p.counts(),
            p.control_points().to_vec(),
            w,
        )
        .unwrap_err();
        assert_eq!(field_of(&e), Some("weights"), "{factor}: {e}");
    }
    let (pts, mut w, k) = crate::nurbs::curve_unit_circle();
    w[3] = 1.9e14;
    let e = NurbsCurve::new(2, k, pts, w).unwrap_err();
    assert_eq!(field_of(&e), Some("weights"), "{e}");
}

/// Issue 14: `NurbsCurve::circle` with radius 1e-300 aborted; a sphere of radius 1e-300 or
/// 1e300 rasterised to zero cells and reported Ok. Both ends of the range are now refused at
/// construction, with the reason.
#[test]
fn radius_of_1e_minus_300_or_1e300_is_rejected_with_the_reason() {
    for (r, why) in [(1e-300, "MIN_LENGTH"), (1e300, "MAX_COORDINATE")] {
        for e in [
            NurbsCurve::circle(DVec2::new(0.5, -0.5), r).unwrap_err(),
            NurbsCurve::circle(DVec2::ZERO, r).unwrap_err(),
            Circle::new(DVec2::ZERO, r).unwrap_err(),
            Sphere::new(Vector::ZERO, r).unwrap_err(),
            NurbsSurface::sphere(Vector::ZERO, r).unwrap_err(),
            PolyMesh::icosphere(Vector::ZERO, r, 1).unwrap_err(),
        ] {
            assert_eq!(field_of(&e), Some("radius"), "{r}: {e}");
            assert!(reason_of(&e).contains(why), "{r}: {e}");
        }
    }
}

/// Issue 14: a grid of [1, 2³¹] cells passed the cell-count guard and allocated 8.6 GB.
#[test]
fn grid_of_1_by_2_pow_31_cells_is_refused_before_allocating() {
    let n = (1u64 << 31) as Real;
    let strip = Solid::from_shell(
        Polygon::new(vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, n),
            DVec2::new(0.0, n),
        ])
        .unwrap(),
    );
    for fill in [FillMethod::ScanParity, FillMethod::SeedFill] {
        let opts = RasterOptions {
            cells: 1 << 31,
            fill,
        };
        let estimate = strip.estimate_raster_bytes(&opts).unwrap();
        assert!(estimate >= 2 << 31, "{estimate}");
        match SMALL.scoped(|| strip.rasterize(&opts)) {
            Err(ShapeError::OverBudget {
                estimate: e,
                budget,
                ..
            }) => {
                assert_eq!(budget, SMALL.bytes());
                assert!(e >= 2 << 31, "{e}");
            }
            other => panic!("{:?}", other.map(|g| g.dims)),
        }
    }
}

/// Issue 14: a 1290³ grid passed the guard and took 4.2 GB.
#[test]
fn grid_of_1290_cubed_cells_is_refused_before_allocating() {
    let ball = Solid::from_shell(Sphere::new(Vector::ZERO, 1.0).unwrap());
    let opts = RasterOptions::with_cells(1290);
    let estimate = ball.estimate_raster_bytes(&opts).unwrap();
    assert!(estimate >= 2 * 1290u64.pow(3), "{estimate}");
    let e = SMALL.scoped(|| ball.rasterize(&opts)).unwrap_err();
    assert!(
        matches!(e, ShapeError::OverBudget { what: "rasterisation", budget, .. } if budget == 1 << 30),
        "{e}"
    );
    let e = SMALL
        .scoped(|| ball.rasterize_with_cell_size(2.0 / 1290.0, FillMethod::SeedFill))
        .unwrap_err();
    assert!(matches!(e, ShapeError::OverBudget { .. }), "{e}");
}

/// Issue 14: the 10⁸ guard of `surface_patches` was skipped for overflowed measures (inf/inf
/// is NaN); every shape's own `surface_patches` had no guard at all.
#[test]
fn tiny_patch_sizes_are_refused_for_every_shape() {
    let shells: Vec<Shell> = vec![
        Circle::new(DVec2::ZERO, 1.0).unwrap().into(),
        Sphere::new(Vector::ZERO, 1.0).unwrap().into(),
        Polygon::new(vec![
            DVec2::ZERO,
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
        ])
        .unwrap()
        .into(),
        PolyMesh::cube(Vector::ZERO, 1.0).unwrap().into(),
        NurbsCurve::circle(DVec2::ZERO, 1.0).unwrap().into(),
        NurbsSurface::sphere(Vector::ZERO, 1.0).unwrap().into(),
    ];
    for s in shells {
        for size in [1e-300, 1e-9] {
            let e = SMALL.scoped(|| s.surface_patches(size)).unwrap_err();
            assert!(matches!(e, ShapeError::OverBudget { .. }), "{size}: {e}");
            let solid = Solid::from_shell(s.clone());
            let e = SMALL.scoped(|| solid.surface_patches(size)).unwrap_err();
            assert!(
                matches!(e, ShapeError::OverBudget { .. }) || field_of(&e) == Some("max_size"),
                "{size}: {e}"
            );
        }
    }
    let e = Sphere::new(Vector::ZERO, 1.0)
        .unwrap()
        .surface_patches(Real::NAN)
        .unwrap_err();
    assert_eq!(field_of(&e), Some("max_size"));
}

/// Generated meshes are sized by their counts: a torus of 32768 × 32768 quads would be 2³¹
/// triangles.
#[test]
fn generated_meshes_are_budgeted() {
    let e = SMALL
        .scoped(|| PolyMesh::torus(Vector::ZERO, 2.0, 1.0, 1 << 15, 1 << 15))
        .unwrap_err();
    assert!(
        matches!(
            e,
            ShapeError::OverBudget {
                what: "torus mesh",
                ..
            }
        ),
        "{e}"
    );
    let tiny = MemoryBudget::from_bytes(1 << 20);
    let e = tiny
        .scoped(|| PolyMesh::icosphere(Vector::ZERO, 1.0, 7))
        .unwrap_err();
    assert!(
        matches!(
            e,
            ShapeError::OverBudget {
                what: "icosphere mesh",
                ..
            }
        ),
        "{e}"
    );
}

/// Issue 14: mesh errors named an edge but not a face.
#[test]
fn mesh_errors_name_the_faces() {
    let cube = PolyMesh::cube(Vector::ZERO, 1.0).unwrap();
    let v = cube.vertices().to_vec();
    let quads: Vec<Vec<u32>> = vec![
        vec![0, 4, 6, 2],
        vec![1, 3, 7, 5],
        vec![0, 1, 5, 4],
        vec![2, 6, 7, 3],
        vec![0, 2, 3, 1],
        vec![4, 5, 7, 6],
    ];
    // Face 5 missing: the open edges belong to faces 0 to 3.
    match PolyMesh::new(v.clone(), quads[..5].to_vec()).unwrap_err() {
        ShapeError::OpenMesh { edge, face } => {
            assert!(face < 5, "{face}");
            assert!(quads[face].contains(&edge[0]) && quads[face].contains(&edge[1]));
        }
        e => panic!("{e}"),
    }
    // Face 2 reversed: it and a neighbour run an edge the same way.
    let mut flipped = quads.clone();
    flipped[2].reverse();
    match PolyMesh::new(v.clone(), flipped).unwrap_err() {
        ShapeError::InconsistentOrientation { faces, .. } => {
            assert!(faces.contains(&2), "{faces:?}");
        }
        e => panic!("{e}"),
    }
    // Face 1 twice: its edges have four users, faces 1 and 6 among them.
    let mut twice = quads.clone();
    twice.push(quads[1].clone());
    match PolyMesh::new(v, twice).unwrap_err() {
        ShapeError::NonManifold { faces, .. } => {
            assert!(faces.contains(&1) && faces.contains(&6), "{faces:?}");
        }
        e => panic!("{e}"),
    }
}

/// Found by the fuzz harness: an empty control net panicked (index out of bounds) in the
/// weight check instead of being refused.
#[test]
fn empty_control_net_is_refused_without_panicking() {
    assert!(NurbsCurve::new(1, vec![0.0, 1.0], vec![], vec![]).is_err());
    assert!(NurbsPatch::new(1, 1, vec![0.0, 1.0], vec![0.0, 1.0], [0, 0], vec![], vec![]).is_err());
}

/// Found by the fuzz harness: `Solid::surface_patches` gathered each shell's pieces and then
/// copied them, holding twice the budget at its peak. Pieces are now written in place; the
/// estimate is the allocation.
#[test]
fn patch_estimate_is_the_allocation() {
    let solid = Solid::new(vec![
        Shell::from(Sphere::new(Vector::ZERO, 1.0).unwrap()),
        Shell::from(Sphere::new(Vector::ZERO, 0.5).unwrap()),
    ])
    .unwrap();
    let estimate = solid.estimate_patch_bytes(0.01).unwrap();
    let patches = solid.surface_patches(0.01).unwrap();
    assert_eq!(
        estimate,
        (patches.capacity() * size_of::<crate::SurfacePatch>()) as u64
    );
    let e = MemoryBudget::from_bytes(estimate - 1)
        .scoped(|| solid.surface_patches(0.01))
        .unwrap_err();
    assert!(matches!(e, ShapeError::OverBudget { estimate: x, .. } if x == estimate));
}

/// A cell size the coordinates cannot resolve (a centimetre-wide ball ten million kilometres
/// out, cut into 60 cells) is refused instead of cut into noise.
#[test]
fn cells_below_the_resolution_of_the_coordinates_are_refused() {
    let far = Solid::from_shell(Sphere::new(Vector::new(1e10, 0.0, 0.0), 0.01).unwrap());
    let e = far.rasterize(&RasterOptions::with_cells(60)).unwrap_err();
    assert_eq!(field_of(&e), Some("cells"), "{e}");
    let e = far
        .rasterize_with_cell_size(1e-4, FillMethod::ScanParity)
        .unwrap_err();
    assert_eq!(field_of(&e), Some("cell_size"), "{e}");
    // A metre-sized ball 10 km out is fine.
    let near = Solid::from_shell(Sphere::new(Vector::new(1e4, 0.0, 0.0), 1.0).unwrap());
    assert!(near.rasterize(&RasterOptions::with_cells(10)).is_ok());
}

/// Fuzz, 10⁶ inputs of `nurbs_curve` (seed 2026, inputs 111159, 128293, 326899, 590800): a
/// domain far narrower than the knots' magnitude passed the knot checks, and the curve's
/// reversal (a clockwise control net) rounded it to nothing: no tessellation point, an index
/// out of bounds in the bounding box. Now `BadKnots` naming the domain.
#[test]
fn a_domain_too_narrow_for_its_knots_is_refused_not_reversed_to_nothing() {
    // A clockwise octagon of degree 1: its knots run to 1e115, its domain is [1, 8].
    let pts: Vec<DVec2> = (0..8)
        .map(|i| {
            let a = -std::f64::consts::TAU * f64::from(i % 7) / 7.0;
            DVec2::new(a.cos(), a.sin())
        })
        .collect();
    let knots = vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 1e115];
    let e = NurbsCurve::new(1, knots, pts.clone(), vec![1.0; 8]).unwrap_err();
    assert!(matches!(e, ShapeError::BadKnots { .. }), "{e:?}");
    assert!(reason_of(&e).contains("cannot be told apart"), "{e}");
    // The same net on ordinary knots is a curve.
    let knots = vec![0.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 7.0];
    assert!(NurbsCurve::new(1, knots, pts, vec![1.0; 8]).is_ok());
}
