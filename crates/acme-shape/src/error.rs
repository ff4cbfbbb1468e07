//! The crate's one error type.

use thiserror::Error;

/// Why a shape, a solid or a rasterisation request was rejected. Every variant names the
/// offending field (or element) and the reason.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum ShapeError {
    /// A scalar or vector argument is out of range: NaN, infinite, not positive, too large ...
    #[error("invalid `{field}`: {reason}")]
    InvalidField {
        /// The argument or field.
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A polygon (or a NURBS curve's tessellation) crosses or touches itself.
    #[error("`{field}` is not simple: edge {first} and edge {second} intersect")]
    SelfIntersecting {
        /// The polygon's field.
        field: &'static str,
        /// Index of the first edge (edge i runs from vertex i to vertex i + 1).
        first: usize,
        /// Index of the second edge.
        second: usize,
    },
    /// A mesh face refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {index}, but the mesh has {count} vertices")]
    IndexOutOfRange {
        /// The face.
        face: usize,
        /// The bad index.
        index: u32,
        /// Number of vertices.
        count: usize,
    },
    /// A mesh face has fewer than three vertices, repeats one, or has zero area.
    #[error("face {face} is degenerate: {reason}")]
    DegenerateFace {
        /// The face (index into the faces given to the constructor).
        face: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// An edge belongs to only one face: the mesh has a hole.
    #[error("mesh is open: edge {edge:?} belongs to one face only")]
    OpenMesh {
        /// The edge, as its two vertex indices.
        edge: [u32; 2],
    },
    /// An edge belongs to more than two faces, or the faces around a vertex form more than one
    /// fan.
    #[error("mesh is not manifold at {what}")]
    NonManifold {
        /// The edge or vertex, in words.
        what: String,
    },
    /// Two faces sharing an edge run through it in the same direction.
    #[error("mesh is inconsistently oriented: edge {edge:?} is used twice in the same direction")]
    InconsistentOrientation {
        /// The edge, as its two vertex indices.
        edge: [u32; 2],
    },
    /// A knot vector is decreasing, has the wrong length, or is not finite.
    #[error("bad knot vector `{field}`: {reason}")]
    BadKnots {
        /// The knot vector's field.
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A NURBS weight is zero, negative or not finite.
    #[error("weight {index} of `{field}` is {value}: weights must be positive and finite")]
    NonPositiveWeight {
        /// The weights' field.
        field: &'static str,
        /// Index of the bad weight.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A NURBS curve or surface does not close up.
    #[error("`{field}` is not closed: {reason}")]
    NotClosed {
        /// The curve's or surface's field.
        field: &'static str,
        /// Where it is open.
        reason: String,
    },
    /// The shells of a solid are not all planar or all spatial.
    #[error(
        "shell {index} is {found}D but shell 0 is {expected}D: all shells of a solid share one dimension"
    )]
    MixedDimensions {
        /// The first shell whose dimension differs.
        index: usize,
        /// Dimension of shell 0.
        expected: usize,
        /// Dimension of the shell at `index`.
        found: usize,
    },
    /// Two shells of a solid cross each other (shells must be disjoint or nested).
    #[error("shells {first} and {second} cross each other: shells must be disjoint or nested")]
    ShellsIntersect {
        /// The first shell.
        first: usize,
        /// The second shell.
        second: usize,
    },
}

/// Shorthand for the invalid-field variant.
pub(crate) fn invalid(field: &'static str, reason: impl Into<String>) -> ShapeError {
    ShapeError::InvalidField {
        field,
        reason: reason.into(),
    }
}

/// Rejects a NaN, infinite or non-positive length.
pub(crate) fn check_positive(field: &'static str, value: f64) -> Result<(), ShapeError> {
    if !value.is_finite() {
        return Err(invalid(field, format!("must be finite, got {value}")));
    }
    if value <= 0.0 {
        return Err(invalid(field, format!("must be positive, got {value}")));
    }
    Ok(())
}

/// Rejects a point with a NaN or infinite coordinate.
pub(crate) fn check_finite(field: &'static str, coords: &[f64]) -> Result<(), ShapeError> {
    if coords.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("coordinates must be finite, got {coords:?}"),
        ))
    }
}
