//! NURBS curves and surfaces on glam: rational Cox–de Boor evaluation with derivatives,
//! validation, exact measures by quadrature, and tessellations with a provable tolerance.

// The index loops follow The NURBS Book's algorithms, where indices carry the meaning.
#![allow(clippy::needless_range_loop)]

mod basis;
mod bounds;
mod curve;
mod surface;

pub use basis::{MAX_DEGREE, MIN_RELATIVE_DOMAIN};
pub(crate) use bounds::RefinedSpan;
pub(crate) use curve::CURVE_BYTES_PER_SAMPLE;
pub(crate) use curve::CurveTessellation;
pub use curve::MAX_WEIGHT_RATIO;
#[cfg(test)]
pub(crate) use curve::unit_circle as curve_unit_circle;
pub use curve::{NurbsCurve, NurbsProfile};
pub(crate) use surface::SURFACE_BYTES_PER_POINT;
pub(crate) use surface::SurfaceTessellation;
pub use surface::{NurbsPatch, NurbsSurface};
