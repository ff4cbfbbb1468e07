//! The crate's one error type.

use acme_shape::{Real, Vector};
use thiserror::Error;

/// Why a contact query, an obstacle or a rasterisation was refused. Each variant names the
/// offending field and the reason; nothing in this crate panics on bad input.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum CollideError {
    /// The collision tolerance is not a finite positive number.
    #[error("collision tolerance d_t = {value}: must be finite and > 0")]
    InvalidTolerance {
        /// The value given.
        value: Real,
    },
    /// A position taking part in contact is NaN or infinite.
    #[error("body {body}, point {point}: position {position} is not finite")]
    NonFinitePosition {
        /// The caller's body id.
        body: u32,
        /// Index of the point in the body's positions.
        point: u32,
        /// The position found.
        position: Vector,
    },
    /// A 2D query got a point off the plane z = 0.
    #[error("body {body}, point {point}: z = {z} in a 2D query (2D points lie in z = 0)")]
    OffPlane {
        /// The caller's body id.
        body: u32,
        /// Index of the point in the body's positions.
        point: u32,
        /// Its z coordinate.
        z: Real,
    },
    /// An entry of a point cloud's `active` list indexes past its `positions`.
    #[error("body {body}: active index {index} is out of range (positions has {len} entries)")]
    ActiveOutOfRange {
        /// The caller's body id.
        body: u32,
        /// The bad index.
        index: u32,
        /// Length of `positions`.
        len: usize,
    },
    /// An index appears twice in a point cloud's `active` list (it would report pairs twice).
    #[error("body {body}: point {point} appears more than once in active")]
    DuplicateActive {
        /// The caller's body id.
        body: u32,
        /// The repeated index.
        point: u32,
    },
    /// Two point clouds carry the same body id.
    #[error("body id {body} is given to more than one point cloud")]
    DuplicateBody {
        /// The repeated id.
        body: u32,
    },
    /// The classic broadphase was asked for zero voxels along an axis.
    #[error("voxels_per_axis = 0: the scene must be cut into at least one voxel per axis")]
    ZeroVoxels,
    /// The classic broadphase was asked for more voxels than it keeps counters for.
    #[error(
        "voxels_per_axis = {voxels_per_axis} gives {total} voxels, more than the limit {limit}"
    )]
    TooManyVoxels {
        /// The value given.
        voxels_per_axis: usize,
        /// Voxels in the scene (per axis to the power 2 or 3).
        total: u128,
        /// The largest total accepted.
        limit: usize,
    },
    /// Scene extents that are not finite or have no positive length along a used axis.
    #[error(
        "scene extents min {min} .. max {max}: must be finite with max > min on every used axis"
    )]
    InvalidExtents {
        /// Lower corner given.
        min: Vector,
        /// Upper corner given.
        max: Vector,
    },
    /// The points near contact span more grid cells of size d_t than coordinates stay exact
    /// for (cell indices are computed in f64).
    #[error(
        "points near contact span {cells} cells of size d_t along one axis, more than the limit {limit}: d_t is too small for the scene's size"
    )]
    GridSpanTooLarge {
        /// Cells spanned.
        cells: Real,
        /// The largest span accepted.
        limit: Real,
    },
    /// No cell sizes were given to the classic tolerance rule.
    #[error("cell_sizes is empty: the classic tolerance needs at least one object")]
    NoCellSizes,
    /// A cell size given to the classic tolerance rule is not finite and positive.
    #[error("cell_sizes[{index}] = {value}: must be finite and > 0")]
    InvalidCellSize {
        /// Position in the list.
        index: usize,
        /// The value given.
        value: Real,
    },
    /// An obstacle's parameter is invalid.
    #[error("obstacle {field}: {reason}")]
    InvalidObstacle {
        /// The offending field.
        field: &'static str,
        /// Why it is refused.
        reason: String,
    },
    /// acme-shape refused a shape or a rasterisation.
    #[error(transparent)]
    Shape(#[from] acme_shape::ShapeError),
    /// A mesh (obstacle or object to rasterise) is not usable.
    #[error("mesh {field}: {reason}")]
    InvalidMesh {
        /// The offending part of the mesh.
        field: &'static str,
        /// Why it is refused.
        reason: String,
    },
}
