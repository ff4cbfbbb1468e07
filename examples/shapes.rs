//! The cookie cutter on one object of every shape kind: each is rasterised at 60 cells across
//! its largest extent, and its particle count and area (2D) or volume (3D) are printed against
//! the exact value.
//!
//! Run with `cargo run --release --example shapes`.

use std::f64::consts::PI;
use std::time::Instant;

use acme::shape::{
    CellState, Circle, Dim, NurbsCurve, NurbsSurface, PolyMesh, Polygon, RasterOptions, Real,
    ShapeError, Solid, Sphere, Vector, Vector2,
};

const CELLS: usize = 60;

fn main() -> Result<(), ShapeError> {
    let l_shape = Polygon::new(
        [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]
        .iter()
        .map(|&(x, y)| Vector2::new(x, y))
        .collect(),
    )?;
    let icosphere = PolyMesh::icosphere(Vector::ZERO, 1.0, 3)?;
    let icosphere_volume = icosphere.volume();
    let elongation = 1.4;
    let egg_shell = Solid::new(vec![
        NurbsSurface::egg(Vector::ZERO, 1.0, elongation)?.into(),
        NurbsSurface::egg(Vector::ZERO, 0.8, elongation)?.into(),
    ])?;
    // Exact values from closed forms (the icosphere: its own divergence-theorem volume).
    let shapes: Vec<(&str, Solid, Real)> = vec![
        (
            "circle r=1",
            Solid::from_shell(Circle::new(Vector2::ZERO, 1.0)?),
            PI,
        ),
        (
            "sphere r=1",
            Solid::from_shell(Sphere::new(Vector::ZERO, 1.0)?),
            4.0 / 3.0 * PI,
        ),
        ("L polygon", Solid::from_shell(l_shape), 3.0),
        (
            "cube mesh h=1",
            Solid::from_shell(PolyMesh::cube(Vector::ZERO, 1.0)?),
            8.0,
        ),
        (
            "icosphere mesh (1280)",
            Solid::from_shell(icosphere),
            icosphere_volume,
        ),
        (
            "NURBS circle r=1",
            Solid::from_shell(NurbsCurve::circle(Vector2::ZERO, 1.0)?),
            PI,
        ),
        (
            "NURBS sphere r=1",
            Solid::from_shell(NurbsSurface::sphere(Vector::ZERO, 1.0)?),
            4.0 / 3.0 * PI,
        ),
        (
            "NURBS egg shell 1/0.8",
            egg_shell,
            2.0 / 3.0 * PI * (1.0 + elongation) * (1.0 - 0.8f64.powi(3)),
        ),
    ];
    println!(
        "{:<22} {:>3} {:>6} {:>9} {:>10} {:>10} {:>10} {:>9} {:>8} {:>8}",
        "shape",
        "dim",
        "cells",
        "particles",
        "peripheral",
        "measured",
        "exact",
        "rel.err",
        "ms",
        "ms again"
    );
    for (name, solid, exact) in &shapes {
        let opts = RasterOptions::with_cells(CELLS);
        let start = Instant::now();
        let grid = solid.rasterize(&opts)?;
        let first_ms = start.elapsed().as_secs_f64() * 1e3;
        let start = Instant::now();
        let again = solid.rasterize(&opts)?;
        let again_ms = start.elapsed().as_secs_f64() * 1e3;
        assert_eq!(grid, again, "rasterising is deterministic");
        let measured = grid.filled_measure();
        let dim = match solid.dim() {
            Dim::Two => "2D",
            Dim::Three => "3D",
        };
        println!(
            "{:<22} {:>3} {:>6} {:>9} {:>10} {:>10.5} {:>10.5} {:>+9.2e} {:>8.2} {:>8.2}",
            name,
            dim,
            CELLS,
            grid.filled_count(),
            grid.count(CellState::Peripheral),
            measured,
            exact,
            (measured - exact) / exact,
            first_ms,
            again_ms
        );
    }
    println!(
        "(ms: rasterisation time, first and second call; a NURBS surface's first use builds the \
         tessellation it keeps)"
    );
    Ok(())
}
