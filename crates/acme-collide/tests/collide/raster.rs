//! parry-assisted rasterisation against acme-shape's scan-line cookie cutter (issue 3: at 60
//! cells the two agree on ≥ 99 % of the filled cells and differ only on the peripheral layer).

use acme_collide::CollideError;
use acme_collide::raster::{
    MeshRasterizer, ParryRasterizer, compare_grids, placement, rasterize_mesh,
};
use acme_shape::{CellState, PolyMesh, RasterOptions, Vector};

fn check(name: &str, mesh: &PolyMesh) {
    let opts = RasterOptions::with_cells(60);
    let scan = rasterize_mesh(mesh, &opts, MeshRasterizer::ScanLine).unwrap();
    let parry_grid = rasterize_mesh(mesh, &opts, MeshRasterizer::ParryParity).unwrap();
    // Same placement (compare_grids refuses otherwise) and the same placement function.
    let agreement = compare_grids(&scan, &parry_grid).unwrap();
    let empty = placement(mesh.aabb(), 60).unwrap();
    assert_eq!(
        (empty.origin, empty.cell_size, empty.dims),
        (scan.origin, scan.cell_size, scan.dims)
    );
    println!(
        "{name}: {agreement:?}, fraction {:.6}",
        agreement.fraction()
    );
    assert!(scan.count(CellState::Interior) > 0);
    assert!(agreement.fraction() >= 0.99, "{name}: {agreement:?}");
    assert_eq!(agreement.disagreeing_off_shell, 0, "{name}");
}

#[test]
fn cube_agrees_with_the_scan_lines() {
    // Off-centre, so cell centres are not symmetric about the mesh.
    check(
        "cube",
        &PolyMesh::cube(Vector::new(0.3, -0.2, 0.1), 1.0).unwrap(),
    );
}

#[test]
fn icosphere_agrees_with_the_scan_lines() {
    check(
        "icosphere",
        &PolyMesh::icosphere(Vector::new(0.1, 0.2, -0.3), 1.0, 3).unwrap(),
    );
}

#[test]
fn torus_agrees_with_the_scan_lines() {
    check(
        "torus",
        &PolyMesh::torus(Vector::ZERO, 1.0, 0.4, 32, 16).unwrap(),
    );
}

#[test]
fn rows_through_edges_take_the_tie_break() {
    // A cube centred at the origin at an odd cell count: the centre row y = z = 0 runs through
    // the diagonals of the ±x faces' triangulation, where parity is fragile.
    let mesh = PolyMesh::cube(Vector::ZERO, 1.0).unwrap();
    let parry = ParryRasterizer::new(&mesh).unwrap();
    let mut grid = placement(mesh.aabb(), 9).unwrap();
    let stats = parry.classify(&mut grid);
    assert!(stats.tie_break_rows >= 1, "{stats:?}");
    // Every cell centre is inside the cube: 9³ filled, 7³ interior.
    assert_eq!(grid.filled_count(), 729);
    assert_eq!(grid.count(CellState::Interior), 343);
}

#[test]
fn misplaced_grids_are_refused() {
    let mesh = PolyMesh::cube(Vector::ZERO, 1.0).unwrap();
    let a = placement(mesh.aabb(), 10).unwrap();
    let b = placement(mesh.aabb(), 11).unwrap();
    assert!(matches!(
        compare_grids(&a, &b),
        Err(CollideError::InvalidMesh {
            field: "placement",
            ..
        })
    ));
    assert!(placement(mesh.aabb(), 0).is_err());
}
