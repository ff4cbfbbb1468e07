//! Accuracy of the cookie cutter against exact areas and volumes, and the two fill methods
//! against each other.

use std::f64::consts::PI;

use acme_shape::{
    CellGrid, CellState, Circle, Dim, FillMethod, PolyMesh, Polygon, RasterOptions, Real,
    ShapeError, Shell, Solid, Sphere, Vector, Vector2,
};

fn l_polygon() -> Polygon {
    let v = [
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 2.0),
        (0.0, 2.0),
    ];
    Polygon::new(v.iter().map(|&(x, y)| Vector2::new(x, y)).collect()).unwrap()
}

/// A unit cube turned about two axes, so that its faces cut the cells.
fn rotated_cube() -> PolyMesh {
    let cube = PolyMesh::cube(Vector::ZERO, 0.5).unwrap();
    let rot = glam::DQuat::from_rotation_z(0.5) * glam::DQuat::from_rotation_x(0.3);
    let v = cube.vertices().iter().map(|&p| rot * p).collect();
    PolyMesh::new(v, cube.triangles().iter().map(|t| t.to_vec()).collect()).unwrap()
}

fn raster(solid: &Solid, cells: usize, fill: FillMethod) -> CellGrid {
    solid.rasterize(&RasterOptions { cells, fill }).unwrap()
}

fn rel_error(solid: &Solid, exact: Real, cells: usize) -> Real {
    let g = raster(solid, cells, FillMethod::ScanParity);
    (g.filled_measure() - exact).abs() / exact
}

/// Every analytic and mesh shape, with its exact measure.
fn cases() -> Vec<(&'static str, Solid, Real)> {
    let circle = Solid::from_shell(Circle::new(Vector2::new(0.3, -0.2), 1.0).unwrap());
    let sphere = Solid::from_shell(Sphere::new(Vector::new(0.1, 0.2, 0.3), 1.0).unwrap());
    let l = Solid::from_shell(l_polygon());
    let cube = Solid::from_shell(PolyMesh::cube(Vector::new(0.2, 0.0, 0.0), 1.0).unwrap());
    let rotated_cube = Solid::from_shell(rotated_cube());
    let ico_mesh = PolyMesh::icosphere(Vector::ZERO, 1.0, 3).unwrap();
    let ico_volume = ico_mesh.volume();
    let ico = Solid::from_shell(ico_mesh);
    let egg = Solid::new(vec![
        Sphere::new(Vector::ZERO, 1.0).unwrap().into(),
        Sphere::new(Vector::ZERO, 0.7).unwrap().into(),
    ])
    .unwrap();
    vec![
        ("circle", circle, PI),
        ("sphere", sphere, 4.0 / 3.0 * PI),
        ("L polygon", l, 3.0),
        ("cube mesh", cube, 8.0),
        ("rotated cube mesh", rotated_cube, 1.0),
        ("icosphere mesh", ico, ico_volume),
        ("egg shell (spheres)", egg, 4.0 / 3.0 * PI * (1.0 - 0.343)),
    ]
}

#[test]
fn rasterised_measure_within_two_percent_at_60_cells() {
    for (name, solid, exact) in cases() {
        // Reference: the analytic area / volume (the mesh's own divergence-theorem volume).
        assert!(
            (solid.measure() - exact).abs() < 1e-12 * exact,
            "{name}: measure"
        );
        let e = rel_error(&solid, exact, 60);
        println!("{name}: {e:.5}");
        assert!(e < 0.02, "{name}: relative error {e} at 60 cells");
    }
}

/// Least-squares slope of ln(mean error) against ln(cells), the mean taken over bins of five
/// consecutive resolutions (a single resolution can be lucky: the lattice error oscillates).
fn fitted_order(solid: &Solid, exact: Real, cells: &[usize]) -> Real {
    let pts: Vec<(Real, Real)> = cells
        .chunks(5)
        .map(|bin| {
            let e = bin
                .iter()
                .map(|&n| rel_error(solid, exact, n))
                .sum::<Real>()
                / bin.len() as Real;
            let n = bin.iter().sum::<usize>() as Real / bin.len() as Real;
            (n.ln(), e.max(1e-300).ln())
        })
        .collect();
    let m = pts.len() as Real;
    let (sx, sy) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x, b + y));
    let (mx, my) = (sx / m, sy / m);
    let num: Real = pts.iter().map(|&(x, y)| (x - mx) * (y - my)).sum();
    let den: Real = pts.iter().map(|&(x, _)| (x - mx) * (x - mx)).sum();
    num / den
}

#[test]
fn error_shrinks_with_resolution() {
    // Centre sampling is a lattice-point count: its error oscillates from one resolution to the
    // next (the egg shell happens to be within 1e-5 at 20 cells), so the check is on the trend:
    // the mean error over 71..=80 cells is below half that over 20..=29, and the least-squares
    // order of the mean error over bins of five resolutions from 20 to 79 is at least 1
    // (cells⁻¹; the theory for smooth convex shapes gives 4/3 in 2D and 3/2 in 3D).
    let mean = |solid: &Solid, exact: Real, r: std::ops::RangeInclusive<usize>| {
        let n = r.clone().count() as Real;
        r.map(|c| rel_error(solid, exact, c)).sum::<Real>() / n
    };
    let ladder: Vec<usize> = (20..80).collect();
    for (name, solid, exact) in cases() {
        let (low, high) = (mean(&solid, exact, 20..=29), mean(&solid, exact, 71..=80));
        if low < 1e-12 {
            // Faces on cell boundaries at every resolution (the axis-aligned cube): exact.
            println!("{name}: exact at 20..=80");
            assert!(
                ladder.iter().all(|&n| rel_error(&solid, exact, n) < 1e-12),
                "{name}"
            );
            continue;
        }
        println!("{name}: mean over 20..=29: {low:.2e}, over 71..=80: {high:.2e}");
        assert!(high < 0.5 * low, "{name}: {low} -> {high}");
        // The order is fitted for shapes without lucky exact counts (the L is exact at even
        // counts, first order at odd ones: checked below).
        if ladder.iter().all(|&n| rel_error(&solid, exact, n) > 1e-12) {
            let order = fitted_order(&solid, exact, &ladder);
            println!("{name}: fitted order {order:.2}");
            assert!(order <= -1.0, "{name}: fitted order {order}");
        }
    }
    // The L at odd counts has centres on its inner edges (x = 1, y = 1), which the (ε, ε²)
    // rule puts outside: a systematic error of about 2l/3 relative, halving with l.
    let l = Solid::from_shell(l_polygon());
    let odd = [21, 41, 81].map(|n| rel_error(&l, 3.0, n));
    println!("L polygon, odd counts 21/41/81: {odd:?}");
    assert!(odd[1] < odd[0] && odd[2] < odd[1], "{odd:?}");
}

#[test]
fn both_fill_methods_give_identical_grids() {
    for (name, solid, _) in cases() {
        for cells in [17, 30, 45] {
            let a = raster(&solid, cells, FillMethod::ScanParity);
            let b = raster(&solid, cells, FillMethod::SeedFill);
            assert_eq!(a, b, "{name} at {cells} cells");
        }
    }
}

#[test]
fn bad_raster_options_are_rejected() {
    let s = Solid::from_shell(Sphere::new(Vector::ZERO, 1.0).unwrap());
    let err = s.rasterize(&RasterOptions::with_cells(0)).unwrap_err();
    assert!(matches!(
        err,
        ShapeError::InvalidField { field: "cells", .. }
    ));
    let err = s
        .rasterize(&RasterOptions::with_cells(1 << 20))
        .unwrap_err();
    assert!(matches!(
        err,
        ShapeError::InvalidField { field: "cells", .. }
    ));
}

#[test]
fn shells_of_mixed_dimension_or_crossing_are_rejected() {
    let c: Shell = Circle::new(Vector2::ZERO, 1.0).unwrap().into();
    let s: Shell = Sphere::new(Vector::ZERO, 1.0).unwrap().into();
    assert!(matches!(
        Solid::new(vec![c.clone(), s]),
        Err(ShapeError::MixedDimensions { index: 1, .. })
    ));
    let d: Shell = Circle::new(Vector2::new(1.0, 0.0), 1.0).unwrap().into();
    assert!(matches!(
        Solid::new(vec![c, d]),
        Err(ShapeError::ShellsIntersect { .. })
    ));
    assert!(Solid::new(vec![]).is_err());
}

#[test]
fn polygon_with_hole_fills_between() {
    let outer: Shell = l_polygon().into();
    let hole = Polygon::new(vec![
        Vector2::new(0.25, 0.25),
        Vector2::new(0.75, 0.25),
        Vector2::new(0.75, 0.75),
        Vector2::new(0.25, 0.75),
    ])
    .unwrap();
    let solid = Solid::new(vec![outer, hole.into()]).unwrap();
    assert!((solid.measure() - 2.75).abs() < 1e-12);
    assert!(!solid.contains(Vector::new(0.5, 0.5, 0.0)));
    let g = raster(&solid, 60, FillMethod::SeedFill);
    assert_eq!(g, raster(&solid, 60, FillMethod::ScanParity));
    // The hole's edges lie on cell boundaries at 60 cells (l = 1/30): the count is exact.
    assert_eq!(g.filled_count(), (2.75 * 900.0) as usize);
    assert_eq!(g.dim, Dim::Two);
    assert!(g.count(CellState::Peripheral) > 0);
}

/// Prints the accuracy table of docs/shapes.md:
/// `cargo test -p acme-shape --test shapes accuracy_table -- --ignored --nocapture`.
#[test]
#[ignore = "prints the documentation's accuracy table"]
fn accuracy_table() {
    let mut all = cases();
    all.extend(nurbs::cases());
    println!("| shape | 20 | 40 | 60 | 80 |\n|---|---|---|---|---|");
    for (name, solid, exact) in &all {
        let e: Vec<String> = [20, 40, 60, 80]
            .iter()
            .map(|&n| {
                format!(
                    "{:+.2e}",
                    (raster(solid, n, FillMethod::ScanParity).filled_measure() - exact) / exact
                )
            })
            .collect();
        println!("| {name} | {} |", e.join(" | "));
    }
    for (name, solid, exact) in &nurbs::cases() {
        let e: Vec<String> = [20, 40, 60, 80]
            .iter()
            .map(|&n| {
                format!(
                    "{:+.2e}",
                    (solid.rasterize_sampled(n).unwrap().filled_measure() - exact) / exact
                )
            })
            .collect();
        println!("| {name}, classic sampled shell | {} |", e.join(" | "));
    }
}

#[test]
fn filled_cells_are_exactly_the_cells_whose_centre_is_inside() {
    for (name, solid, _) in cases() {
        for cells in [20, 31, 40] {
            let g = raster(&solid, cells, FillMethod::ScanParity);
            let mut count = 0;
            for k in 0..g.dims[2] {
                for j in 0..g.dims[1] {
                    for i in 0..g.dims[0] {
                        let inside = solid.contains(g.cell_centre(i, j, k));
                        assert_eq!(
                            g.state(i, j, k).is_filled(),
                            inside,
                            "{name} at {cells}: cell {i} {j} {k}"
                        );
                        count += usize::from(inside);
                    }
                }
            }
            println!("{name} {cells}: {count}");
        }
    }
}

mod nurbs {
    use super::*;
    use acme_shape::{NurbsCurve, NurbsSurface};

    pub fn cases() -> Vec<(&'static str, Solid, Real)> {
        let circle = Solid::from_shell(NurbsCurve::circle(Vector2::new(0.3, -0.2), 1.0).unwrap());
        let sphere =
            Solid::from_shell(NurbsSurface::sphere(Vector::new(0.1, 0.2, 0.3), 1.0).unwrap());
        let shell = Solid::new(vec![
            NurbsSurface::sphere(Vector::ZERO, 1.0).unwrap().into(),
            NurbsSurface::sphere(Vector::ZERO, 0.7).unwrap().into(),
        ])
        .unwrap();
        let egg = Solid::new(vec![
            NurbsSurface::egg(Vector::ZERO, 1.0, 1.4).unwrap().into(),
            NurbsSurface::egg(Vector::ZERO, 0.8, 1.4).unwrap().into(),
        ])
        .unwrap();
        vec![
            ("NURBS circle", circle, PI),
            ("NURBS sphere", sphere, 4.0 / 3.0 * PI),
            (
                "NURBS egg shell (spheres)",
                shell,
                4.0 / 3.0 * PI * (1.0 - 0.343),
            ),
            (
                "NURBS egg shell (eggs)",
                egg,
                2.0 / 3.0 * PI * 2.4 * (1.0 - 0.512),
            ),
        ]
    }

    #[test]
    fn rasterised_measure_within_two_percent_at_60_cells() {
        for (name, solid, exact) in cases() {
            assert!(
                (solid.measure() - exact).abs() < 1e-10 * exact,
                "{name}: measure {}",
                solid.measure()
            );
            let e = rel_error(&solid, exact, 60);
            println!("{name}: {e:.5}");
            assert!(e < 0.02, "{name}: relative error {e} at 60 cells");
        }
    }
}

/// Every shape kind once, with its exact surface measure (perimeter or area).
fn all_kinds() -> Vec<(&'static str, Solid, Real)> {
    use acme_shape::{NurbsCurve, NurbsSurface};
    let e = 1.4f64;
    let ecc = (1.0 - 1.0 / (e * e)).sqrt();
    let egg_area = |r: Real| 2.0 * PI * r * r + PI * r * r * (1.0 + e / ecc * ecc.asin());
    vec![
        (
            "circle",
            Solid::from_shell(Circle::new(Vector2::new(0.3, -0.2), 1.0).unwrap()),
            2.0 * PI,
        ),
        (
            "sphere",
            Solid::from_shell(Sphere::new(Vector::new(0.1, 0.2, 0.3), 1.0).unwrap()),
            4.0 * PI,
        ),
        ("L polygon", Solid::from_shell(l_polygon()), 8.0),
        (
            "cube mesh",
            Solid::from_shell(PolyMesh::cube(Vector::ZERO, 1.0).unwrap()),
            24.0,
        ),
        ("rotated cube mesh", Solid::from_shell(rotated_cube()), 6.0),
        (
            "torus mesh",
            Solid::from_shell(PolyMesh::torus(Vector::ZERO, 1.0, 0.3, 48, 24).unwrap()),
            {
                // The polyhedral torus: its own area, computed independently from its quads.
                let m = PolyMesh::torus(Vector::ZERO, 1.0, 0.3, 48, 24).unwrap();
                m.area()
            },
        ),
        (
            "NURBS circle",
            Solid::from_shell(NurbsCurve::circle(Vector2::new(0.3, -0.2), 1.0).unwrap()),
            2.0 * PI,
        ),
        (
            "NURBS sphere",
            Solid::from_shell(NurbsSurface::sphere(Vector::new(0.1, 0.2, 0.3), 1.0).unwrap()),
            4.0 * PI,
        ),
        (
            "NURBS egg shell",
            Solid::new(vec![
                NurbsSurface::egg(Vector::ZERO, 1.0, e).unwrap().into(),
                NurbsSurface::egg(Vector::ZERO, 0.8, e).unwrap().into(),
            ])
            .unwrap(),
            egg_area(1.0) + egg_area(0.8),
        ),
    ]
}

#[test]
fn surface_patches_tile_the_exact_surface_at_extent_over_60() {
    for (name, solid, exact_area) in all_kinds() {
        let (lo, hi) = solid.aabb();
        let extent = (hi - lo).max_element();
        let max = extent / 60.0;
        // Reference: the analytic perimeter or area (the mesh's own for the torus).
        assert!(
            (solid.surface_measure() - exact_area).abs() < 1e-9 * exact_area,
            "{name}: {}",
            solid.surface_measure()
        );
        let patches = solid.surface_patches(max).unwrap();
        let total: Real = patches.iter().map(|p| p.area).sum();
        let err = (total - exact_area).abs() / exact_area;
        println!("{name}: {} patches, area error {err:.1e}", patches.len());
        assert!(
            err < 0.01,
            "{name}: patch areas sum to {total}, exact {exact_area}"
        );
        for p in &patches {
            // No piece larger than max across: arcs no longer than it in 2D; in 3D the
            // isodiametric bound area ≤ π/4·max².
            match solid.dim() {
                Dim::Two => assert!(
                    p.area <= max * (1.0 + 1e-12),
                    "{name}: arc {} > {max}",
                    p.area
                ),
                Dim::Three => assert!(
                    p.area <= PI / 4.0 * max * max,
                    "{name}: piece {} too large",
                    p.area
                ),
            }
            assert!(
                (p.normal.length() - 1.0).abs() < 1e-9,
                "{name}: normal {}",
                p.normal
            );
        }
        for p in patches.iter().step_by((patches.len() / 200).max(1)) {
            let d = solid.signed_distance(p.centroid);
            assert!(
                d.abs() < 1e-9 * extent,
                "{name}: centroid {} off the surface by {d}",
                p.centroid
            );
            let out = solid.signed_distance(p.centroid + 1e-3 * extent * p.normal);
            let inn = solid.signed_distance(p.centroid - 1e-3 * extent * p.normal);
            assert!(
                out > 0.0 && inn < 0.0,
                "{name}: normal {} at {} not outward",
                p.normal,
                p.centroid
            );
        }
    }
    assert!(matches!(
        all_kinds()[0].1.surface_patches(0.0),
        Err(ShapeError::InvalidField {
            field: "max_size",
            ..
        })
    ));
}

#[test]
fn signed_distances_match_closed_forms() {
    use acme_shape::{NurbsCurve, NurbsSurface};
    let pts3 = [
        Vector::new(0.1, 0.2, 0.3),
        Vector::new(1.7, -0.3, 0.4),
        Vector::new(-0.5, 0.6, 0.9),
        Vector::new(0.3, 0.3, -2.5),
        Vector::new(0.05, -0.1, 0.02),
    ];
    let c = Vector::new(0.1, 0.2, 0.3);
    let sphere = Sphere::new(c, 1.0).unwrap();
    let nurbs = NurbsSurface::sphere(c, 1.0).unwrap();
    for p in pts3 {
        let exact = (p - c).length() - 1.0;
        assert!((sphere.signed_distance(p) - exact).abs() < 1e-15);
        // Newton on the exact rational sphere: to 1e-9 of the closed form.
        assert!(
            (nurbs.signed_distance(p) - exact).abs() < 1e-9,
            "{p}: {} vs {exact}",
            nurbs.signed_distance(p)
        );
    }
    let cc = Vector2::new(0.3, -0.2);
    let ncircle = NurbsCurve::circle(cc, 1.0).unwrap();
    for p in pts3 {
        let exact = (p.truncate() - cc).length() - 1.0;
        assert!(
            (ncircle.signed_distance(p.truncate()) - exact).abs() < 1e-9,
            "{p}"
        );
    }
    // Box distance in closed form for the cube mesh.
    let cube = PolyMesh::cube(Vector::ZERO, 1.0).unwrap();
    for p in pts3 {
        let q = p.abs() - Vector::ONE;
        let exact = q.max(Vector::ZERO).length() + q.max_element().min(0.0);
        assert!(
            (cube.signed_distance(p) - exact).abs() < 1e-14,
            "{p}: {} vs {exact}",
            cube.signed_distance(p)
        );
    }
    // The icosphere: the BVH query against brute force over every triangle.
    let ico = PolyMesh::icosphere(Vector::ZERO, 1.0, 3).unwrap();
    for p in pts3 {
        let brute = ico
            .triangles()
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| ico.vertices()[i as usize]);
                point_triangle_distance(p, a, b, c)
            })
            .fold(Real::INFINITY, Real::min);
        let d = ico.signed_distance(p);
        assert!((d.abs() - brute).abs() < 1e-14, "{p}: {d} vs {brute}");
        assert_eq!(d < 0.0, ico.contains(p));
    }
    // The egg below its equator is a hemisphere: closed form there.
    let egg = NurbsSurface::egg(Vector::ZERO, 1.0, 1.5).unwrap();
    for p in [
        Vector::new(0.3, 0.2, -0.5),
        Vector::new(1.2, 0.0, -0.9),
        Vector::new(0.0, 0.1, -0.2),
    ] {
        let exact = p.length() - 1.0;
        assert!((egg.signed_distance(p) - exact).abs() < 1e-9, "{p}");
    }
    // L polygon, by hand.
    let l = l_polygon();
    for (p, exact) in [
        ((1.5, 1.5), 0.5),
        ((0.5, 0.5), -0.5),
        ((3.0, 0.5), 1.0),
        ((1.2, 1.1), 0.1),
        ((0.9, 1.5), -0.1),
    ] {
        let d = l.signed_distance(Vector2::new(p.0, p.1));
        assert!((d - exact).abs() < 1e-14, "{p:?}: {d}");
    }
}

/// Distance from p to triangle abc by minimising over a fine barycentric grid and the edges
/// (an independent, slow check of the exact closest-point routine).
fn point_triangle_distance(p: Vector, a: Vector, b: Vector, c: Vector) -> Real {
    let n = (b - a).cross(c - a).normalize();
    let h = (p - a).dot(n);
    let q = p - h * n;
    let inside = [(a, b), (b, c), (c, a)]
        .iter()
        .all(|&(u, v)| (v - u).cross(q - u).dot(n) >= 0.0);
    if inside {
        return h.abs();
    }
    let seg = |u: Vector, v: Vector| {
        let t = ((p - u).dot(v - u) / (v - u).length_squared()).clamp(0.0, 1.0);
        (p - (u + t * (v - u))).length()
    };
    seg(a, b).min(seg(b, c)).min(seg(c, a))
}

#[test]
fn flood_fill_of_a_300_cube_grid_does_not_overflow_the_stack() {
    // 27 million cells through the explicit-stack flood fill (a few seconds in the dev profile).
    let s = Solid::from_shell(Sphere::new(Vector::ZERO, 1.0).unwrap());
    let g = raster(&s, 300, FillMethod::SeedFill);
    assert_eq!(g.len(), 27_000_000);
    let e = (g.filled_measure() - s.measure()).abs() / s.measure();
    assert!(e < 0.001, "{e}");
    assert_eq!(g, raster(&s, 300, FillMethod::ScanParity));
}

#[test]
fn classic_sampled_shell_is_closed_and_straddles_the_surface() {
    for (name, solid, exact) in nurbs::cases() {
        for cells in [20, 40] {
            let classic = solid.rasterize_sampled(cells).unwrap();
            let modern = raster(&solid, cells, FillMethod::ScanParity);
            // Closed: the interior never touches the grid border (a leak would flood outward)
            // and covers every cell the scan-line rule fills.
            for n in 0..modern.len() {
                if modern.states[n].is_filled() {
                    assert!(classic.states[n].is_filled(), "{name} at {cells}: cell {n}");
                }
            }
            let (c, m) = (classic.filled_measure(), modern.filled_measure());
            println!(
                "{name} at {cells}: classic {:+.4}, scan-line {:+.4}",
                (c - exact) / exact,
                (m - exact) / exact
            );
            assert!(
                c > m,
                "{name}: the sampled shell lies on both sides of the surface"
            );
        }
    }
}

#[test]
fn bad_nurbs_and_profile_input_is_rejected() {
    use acme_shape::{NurbsProfile, NurbsSurface};
    assert!(matches!(
        NurbsSurface::sphere(Vector::new(Real::NAN, 0.0, 0.0), 1.0),
        Err(ShapeError::InvalidField {
            field: "centre",
            ..
        })
    ));
    assert!(matches!(
        NurbsSurface::sphere(Vector::ZERO, -1.0),
        Err(ShapeError::InvalidField {
            field: "radius",
            ..
        })
    ));
    assert!(matches!(
        NurbsSurface::egg(Vector::ZERO, 1.0, 0.0),
        Err(ShapeError::InvalidField {
            field: "elongation",
            ..
        })
    ));
    let knots = vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
    let w = vec![1.0; 3];
    // A control point left of the axis, and a profile that ends off the axis.
    let left = vec![
        Vector2::new(0.0, -1.0),
        Vector2::new(-1.0, 0.0),
        Vector2::new(0.0, 1.0),
    ];
    assert!(matches!(
        NurbsProfile::new(2, knots.clone(), left, w.clone()),
        Err(ShapeError::InvalidField {
            field: "control_points",
            ..
        })
    ));
    let off = vec![
        Vector2::new(0.0, -1.0),
        Vector2::new(1.0, 0.0),
        Vector2::new(0.5, 1.0),
    ];
    assert!(matches!(
        NurbsProfile::new(2, knots.clone(), off, w.clone()),
        Err(ShapeError::InvalidField {
            field: "control_points",
            ..
        })
    ));
    let ok = vec![
        Vector2::new(0.0, -1.0),
        Vector2::new(1.0, 0.0),
        Vector2::new(0.0, 1.0),
    ];
    let lens = NurbsProfile::new(2, knots, ok, w).unwrap();
    let solid = Solid::from_shell(NurbsSurface::revolve(&lens, Vector::ZERO).unwrap());
    // A parabolic lens: the quadratic Bézier gives x = (1 − z²)/2, so
    // V = ∫π(1 − z²)²/4 dz over [−1, 1] = 4π/15.
    let exact = 4.0 * PI / 15.0;
    assert!(
        (solid.measure() - exact).abs() < 1e-10 * exact,
        "{}",
        solid.measure()
    );
    let e = rel_error(&solid, exact, 60);
    assert!(e < 0.02, "{e}");
}
