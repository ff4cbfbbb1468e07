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

/// Least-squares slope of ln(error) against ln(cells).
fn fitted_order(solid: &Solid, exact: Real, cells: &[usize]) -> Real {
    let pts: Vec<(Real, Real)> = cells
        .iter()
        .map(|&n| {
            (
                (n as Real).ln(),
                rel_error(solid, exact, n).max(1e-300).ln(),
            )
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
    // order over every resolution from 20 to 80 is at least 1 (cells⁻¹; the theory for smooth
    // convex shapes gives 4/3 in 2D and 3/2 in 3D).
    let mean = |solid: &Solid, exact: Real, r: std::ops::RangeInclusive<usize>| {
        let n = r.clone().count() as Real;
        r.map(|c| rel_error(solid, exact, c)).sum::<Real>() / n
    };
    let ladder: Vec<usize> = (20..=80).collect();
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
        let order = fitted_order(&solid, exact, &ladder);
        println!(
            "{name}: mean over 20..=29: {low:.2e}, over 71..=80: {high:.2e}, fitted order {order:.2}"
        );
        assert!(high < 0.5 * low, "{name}: {low} -> {high}");
        if ladder.iter().all(|&n| rel_error(&solid, exact, n) > 0.0) {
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

#[test]
#[ignore]
fn explore_errors() {
    for (name, solid, exact) in cases() {
        let e: Vec<String> = [20, 24, 28, 34, 40, 48, 57, 60, 68, 80]
            .iter()
            .map(|&n| {
                format!(
                    "{n}:{:.2e}",
                    (raster(&solid, n, FillMethod::ScanParity).filled_measure() - exact) / exact
                )
            })
            .collect();
        println!("{name}: {}", e.join(" "));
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
