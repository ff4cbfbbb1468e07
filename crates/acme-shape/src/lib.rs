//! # acme-shape
//!
//! Geometry for acme, knowing nothing of physics: the shapes an object is cut from (circle,
//! sphere, polygon, closed polygonal mesh, NURBS curve, NURBS surface), solids made of one or
//! more closed shells, and the cookie-cutter grid ([`CellGrid`]) that a solid is rasterised onto.
//!
//! 2D shapes live in the plane z = 0; a 2D grid has one cell along z.

mod grid;
mod surface;

pub use grid::{CellGrid, CellState, Dim};
pub use surface::SurfacePatch;

/// The floating-point type of geometry and particle state. One alias, so the precision can be
/// changed in one place (the choice is measured in the simulation's benchmarks).
pub type Real = f64;

/// The vector type of geometry and particle state (3D; 2D uses z = 0).
pub type Vector = glam::DVec3;
