//! # acme-shape
//!
//! Geometry for acme, knowing nothing of physics: the shapes an object is cut from, solids made
//! of one or more closed shells, and the cookie cutter that cuts a solid into a [`CellGrid`].
//!
//! * Shapes: [`Circle`], [`Sphere`], [`Polygon`], [`PolyMesh`] (closed polygonal mesh),
//!   [`NurbsCurve`] (closed, planar), [`NurbsSurface`] of [`NurbsPatch`]es (closed), with
//!   [`NurbsProfile`] for surfaces of revolution. Each is validated at construction
//!   ([`ShapeError`] names the field and the reason). 2D shapes live in the plane z = 0.
//! * [`Shell`]: one closed boundary; [`Solid`]: shells of one dimension, a point being inside
//!   when it is inside an odd number of them (nested shells make hollow bodies).
//! * [`Solid::rasterize`] with [`RasterOptions`] and [`FillMethod`]: a cell is filled exactly
//!   when its centre is inside; filled cells with an empty axis neighbour are peripheral.
//!   Scan-line crossings use exact predicates with symbolic perturbation, NURBS a tessellation
//!   within [`NURBS_RASTER_TOLERANCE`] of a cell with a proved sampling step.
//! * The exact surface: [`Solid::signed_distance`], [`Solid::surface_patches`]
//!   ([`SurfacePatch`]), [`Solid::measure`], [`Solid::surface_measure`].
//! * Limits: coordinates within ±[`MAX_COORDINATE`], lengths above [`MIN_LENGTH`] (so that no
//!   product in a predicate or a measure can overflow or underflow), NURBS weights within
//!   [`MAX_WEIGHT_RATIO`] of each other; derived quantities that still overflow are
//!   [`ShapeError::Overflow`]. Every allocation sized by a resolution (grids, tessellations,
//!   patches, generated meshes) is estimated first and refused above the [`MemoryBudget`]
//!   ([`ShapeError::OverBudget`]); see [`Solid::estimate_raster_bytes`] and
//!   [`Solid::estimate_patch_bytes`].
//!
//! ```
//! use acme_shape::{FillMethod, RasterOptions, Solid, Sphere, Vector};
//!
//! // An egg shell of two spheres: the fill lies between them.
//! let shell = Solid::new(vec![
//!     Sphere::new(Vector::ZERO, 1.0)?.into(),
//!     Sphere::new(Vector::ZERO, 0.7)?.into(),
//! ])?;
//! let grid = shell.rasterize(&RasterOptions { cells: 40, fill: FillMethod::SeedFill })?;
//! let error = (grid.filled_measure() - shell.measure()).abs() / shell.measure();
//! assert!(error < 0.02);
//! assert!(!shell.contains(Vector::ZERO));
//! # Ok::<(), acme_shape::ShapeError>(())
//! ```
//!
//! ## Feature flags
//! - `proptest-support`: the `proptest` module of strategies for shapes,
//!   solids and raster options, for other crates' property tests.

mod analytic;
mod budget;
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
#[cfg(test)]
mod regressions;
mod shell;
mod solid;
mod surface;

pub use analytic::{Circle, Sphere};
pub use budget::{BUDGET_ENV, DEFAULT_BUDGET_FRACTION, FALLBACK_BUDGET_BYTES, MemoryBudget};
pub use error::{MAX_COORDINATE, MIN_LENGTH, ShapeError};
pub use grid::{CellGrid, CellState, Dim};
pub use mesh::{MAX_ICOSPHERE_SUBDIVISIONS, PolyMesh};
pub use nurbs::{
    MAX_DEGREE, MAX_WEIGHT_RATIO, MIN_RELATIVE_DOMAIN, NurbsCurve, NurbsPatch, NurbsProfile,
    NurbsSurface,
};
pub use polygon::Polygon;
pub use raster::{FillMethod, MAX_GRID_CELLS, MIN_RELATIVE_CELL_SIZE, RasterOptions};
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
