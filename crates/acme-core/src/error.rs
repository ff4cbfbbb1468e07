//! The crate's one error type.

use acme_shape::{Dim, Real, ShapeError};
use thiserror::Error;

use crate::Stencil;

/// Everything that can go wrong in acme-core. Each variant names the offending field (or
/// argument) and says why it was rejected.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum CoreError {
    /// A number that must be finite was NaN or infinite.
    #[error("{field} must be finite, got {value}")]
    NotFinite {
        /// The field or argument.
        field: &'static str,
        /// The value given.
        value: Real,
    },
    /// A number that must be strictly positive was zero or negative.
    #[error("{field} must be positive, got {value}")]
    NotPositive {
        /// The field or argument.
        field: &'static str,
        /// The value given.
        value: Real,
    },
    /// A number lies outside its allowed range.
    #[error("{field} = {value} is out of range: {expected}")]
    OutOfRange {
        /// The field or argument.
        field: &'static str,
        /// The value given.
        value: Real,
        /// The allowed range, in words.
        expected: &'static str,
    },
    /// A required field was not given.
    #[error("{field} is required")]
    Missing {
        /// The field.
        field: &'static str,
    },
    /// A material was given both a mass and a density.
    #[error("mass and density: give exactly one, not both")]
    MassAndDensity,
    /// The fracture strain (given, or derived from a fracture energy on a lattice, see
    /// [`crate::Material::check_thresholds`]) does not exceed the dent strain.
    #[error("fracture strain {fracture} must exceed the dent strain {dent}")]
    FractureNotAboveDent {
        /// The dent strain (given, or the yield stress over Young's modulus).
        dent: Real,
        /// The fracture strain.
        fracture: Real,
    },
    /// A grid cannot become a body.
    #[error("grid: {reason}")]
    InvalidGrid {
        /// Why.
        reason: String,
    },
    /// The stencil does not exist in this dimension (the body diagonals need 3D).
    #[error("stencil {stencil:?} has no {dim:?}-dimensional form")]
    StencilDim {
        /// The stencil asked for.
        stencil: Stencil,
        /// The dimension asked for.
        dim: Dim,
    },
    /// An index into particles, springs or patches is out of range.
    #[error("{field}: index {index} is out of range (length {len})")]
    IndexOutOfRange {
        /// What was indexed.
        field: &'static str,
        /// The index given.
        index: usize,
        /// The length of the indexed array.
        len: usize,
    },
    /// An array has the wrong length.
    #[error("{field}: length {got} does not match the expected {expected}")]
    LengthMismatch {
        /// The array.
        field: &'static str,
        /// Its length.
        got: usize,
        /// The length it must have.
        expected: usize,
    },
    /// Scene extents that are not a box (min must be below max, finite).
    #[error("scene extents: {reason}")]
    InvalidExtents {
        /// Why.
        reason: String,
    },
    /// A body of one dimension was put into a scene of the other.
    #[error("a {body:?}-dimensional body cannot join a {scene:?}-dimensional scene")]
    DimMismatch {
        /// The body's dimension.
        body: Dim,
        /// The scene's dimension.
        scene: Dim,
    },
    /// A static load case is malformed.
    #[error("load case: {reason}")]
    InvalidLoadCase {
        /// Why.
        reason: String,
    },
    /// The constrained spring network has a zero-energy mode that the loads excite (a
    /// mechanism, e.g. the shear of the axis-only stencil): there is no static solution.
    #[error(
        "the spring network is a mechanism under these constraints (zero stiffness met after {iterations} iterations)"
    )]
    Mechanism {
        /// Conjugate-gradient iterations done before the zero-stiffness direction was met.
        iterations: usize,
    },
    /// A body would need more memory than the budget allows ([`acme_shape::MemoryBudget`]).
    #[error(
        "{what} would need about {estimate} bytes, above the memory budget of {budget} bytes \
         (use fewer cells, or raise the budget with acme_shape::MemoryBudget)"
    )]
    OverBudget {
        /// What would be allocated.
        what: &'static str,
        /// The estimate, in bytes.
        estimate: u64,
        /// The budget in force, in bytes.
        budget: u64,
    },
    /// The shape could not be rasterised or sampled.
    #[error(transparent)]
    Shape(#[from] ShapeError),
    /// The conjugate-gradient solve stopped before reaching its tolerance.
    #[error(
        "static solve did not converge: relative residual {residual:e} after {iterations} iterations"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Relative residual reached.
        residual: Real,
    },
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: Real) -> Result<Real, CoreError> {
    if !value.is_finite() {
        Err(CoreError::NotFinite { field, value })
    } else if value <= 0.0 {
        Err(CoreError::NotPositive { field, value })
    } else {
        Ok(value)
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: &'static str, value: Real) -> Result<Real, CoreError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CoreError::NotFinite { field, value })
    }
}
