//! # acme-shape
//!
//! Geometry for acme, knowing nothing of physics: the shapes an object is cut from (circle,
//! sphere, polygon, closed polygonal mesh, NURBS curve, NURBS surface), solids made of one or
//! more closed shells, and the cookie-cutter grid ([`CellGrid`]) that a solid is rasterised onto.
//!
//! 2D shapes live in the plane z = 0; a 2D grid has one cell along z.
//!
//! ```
//! use acme_shape::{RasterOptions, Solid, Sphere, Vector};
//!
//! let ball = Solid::from_shell(Sphere::new(Vector::ZERO, 1.0)?);
//! let grid = ball.rasterize(&RasterOptions::with_cells(40))?;
//! let error = (grid.filled_measure() - ball.measure()).abs() / ball.measure();
//! assert!(error < 0.02);
//! # Ok::<(), acme_shape::ShapeError>(())
//! ```

mod analytic;
mod bvh;
mod error;
mod exact;
mod grid;
mod mesh;
mod nurbs;
mod polygon;
#[cfg(any(test, feature = "proptest-support"))]
pub mod proptest;
mod quadrature;
mod raster;
mod shell;
mod solid;
mod surface;

pub use analytic::{Circle, Sphere};
pub use error::ShapeError;
pub use grid::{CellGrid, CellState, Dim};
pub use mesh::{MAX_ICOSPHERE_SUBDIVISIONS, PolyMesh};
pub use nurbs::{MAX_DEGREE, NurbsCurve, NurbsPatch, NurbsProfile, NurbsSurface};
pub use polygon::Polygon;
pub use raster::{FillMethod, MAX_GRID_CELLS, RasterOptions};
pub use shell::Shell;
pub use solid::{NURBS_RASTER_TOLERANCE, Solid};
pub use surface::SurfacePatch;

/// The floating-point type of geometry and particle state. One alias, so the precision can be
/// changed in one place (the choice is measured in the simulation's benchmarks).
pub type Real = f64;

/// The vector type of geometry and particle state (3D; 2D uses z = 0).
pub type Vector = glam::DVec3;

/// The point type of planar shapes (the plane z = 0).
pub type Vector2 = glam::DVec2;
