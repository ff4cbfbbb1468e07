//! The crate's one error type.

use thiserror::Error;

use crate::Real;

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
    #[error("mesh is open: edge {edge:?} of face {face} belongs to no other face")]
    OpenMesh {
        /// The edge, as its two vertex indices.
        edge: [u32; 2],
        /// The one face it belongs to (index into the faces given to the constructor).
        face: usize,
    },
    /// An edge belongs to more than two faces, or the faces around a vertex form more than one
    /// fan (for a NURBS surface: a side met by several others).
    #[error("mesh is not manifold at {what} (faces {faces:?})")]
    NonManifold {
        /// The edge or vertex, in words.
        what: String,
        /// The faces (NURBS: patches) that meet there.
        faces: Vec<usize>,
    },
    /// Two faces sharing an edge run through it in the same direction.
    #[error(
        "mesh is inconsistently oriented: faces {} and {} both run through edge {edge:?} in the same direction",
        faces[0], faces[1]
    )]
    InconsistentOrientation {
        /// The edge, as its two vertex indices.
        edge: [u32; 2],
        /// The two faces.
        faces: [usize; 2],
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
    /// A derived quantity (an area, a length, a volume, a derivative bound) overflowed `f64`
    /// although every input was finite.
    #[error("the {quantity} of `{field}` overflows f64: the input is too large or too extreme")]
    Overflow {
        /// The input it was computed from.
        field: &'static str,
        /// What overflowed, in words.
        quantity: &'static str,
    },
    /// A request would allocate more than the memory budget allows (see
    /// [`crate::MemoryBudget`]).
    #[error(
        "{what} would need about {estimate} bytes, above the memory budget of {budget} bytes \
         (lower the resolution, or raise the budget with MemoryBudget)"
    )]
    OverBudget {
        /// What would be allocated.
        what: &'static str,
        /// The estimate, in bytes.
        estimate: u64,
        /// The budget in force, in bytes.
        budget: u64,
    },
}

/// The largest coordinate magnitude (m) a shape accepts. The exact predicates multiply three
/// coordinate differences and the measures square and cube lengths; within ±10⁵⁰ none of that
/// can overflow `f64` (10¹⁵⁰ ≪ 1.8·10³⁰⁸), nor, downstream, a body's energies.
pub const MAX_COORDINATE: Real = 1e50;

/// The smallest length (m) a shape accepts for a radius, a half extent or its overall extent,
/// and the smallest cell size: cubes of lengths above 10⁻⁵⁰ stay far from `f64` underflow, so
/// inside tests and predicates keep their meaning (a radius of 10⁻³⁰⁰ would square to zero
/// and rasterise to no cell at all).
pub const MIN_LENGTH: Real = 1e-50;

impl ShapeError {
    /// Maps the triangle indices of a topology error to the faces they were cut from.
    pub(crate) fn on_faces(self, face_of: &[usize]) -> Self {
        let f = |t: usize| face_of.get(t).copied().unwrap_or(t);
        match self {
            ShapeError::OpenMesh { edge, face } => ShapeError::OpenMesh {
                edge,
                face: f(face),
            },
            ShapeError::InconsistentOrientation { edge, faces } => {
                ShapeError::InconsistentOrientation {
                    edge,
                    faces: faces.map(f),
                }
            }
            ShapeError::NonManifold { what, faces } => {
                let mut faces: Vec<usize> = faces.into_iter().map(f).collect();
                faces.dedup();
                ShapeError::NonManifold { what, faces }
            }
            e => e,
        }
    }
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

/// Rejects a NaN, infinite or non-positive length, and one outside
/// [[`MIN_LENGTH`], [`MAX_COORDINATE`]].
pub(crate) fn check_length(field: &'static str, value: f64) -> Result<(), ShapeError> {
    check_positive(field, value)?;
    if value < MIN_LENGTH {
        return Err(invalid(
            field,
            format!("{value} is below MIN_LENGTH = {MIN_LENGTH:e} (its square would underflow)"),
        ));
    }
    if value > MAX_COORDINATE {
        return Err(invalid(
            field,
            format!(
                "{value} is above MAX_COORDINATE = {MAX_COORDINATE:e} (its cube would overflow)"
            ),
        ));
    }
    Ok(())
}

/// Rejects a point with a NaN or infinite coordinate, or one beyond ±[`MAX_COORDINATE`].
pub(crate) fn check_finite(field: &'static str, coords: &[f64]) -> Result<(), ShapeError> {
    if !coords.iter().all(|c| c.is_finite()) {
        return Err(invalid(
            field,
            format!("coordinates must be finite, got {coords:?}"),
        ));
    }
    if coords.iter().any(|c| c.abs() > MAX_COORDINATE) {
        return Err(invalid(
            field,
            format!(
                "coordinates must lie within ±MAX_COORDINATE = {MAX_COORDINATE:e}, got {coords:?}"
            ),
        ));
    }
    Ok(())
}

/// Rejects a derived quantity that overflowed (or became NaN) from finite input.
pub(crate) fn check_derived(
    field: &'static str,
    quantity: &'static str,
    value: f64,
) -> Result<(), ShapeError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ShapeError::Overflow { field, quantity })
    }
}
