//! Samples of a shape's exact surface.

use serde::{Deserialize, Serialize};

use crate::{Real, Vector};

/// A small piece of a shape's exact surface (a curve element in 2D): the carrier of modern
/// contact. The patches of a shape tile its surface: their areas sum to its surface area
/// (perimeter per unit depth in 2D).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SurfacePatch {
    /// Area centroid of the piece (on or very near the surface).
    pub centroid: Vector,
    /// Outward unit normal (z = 0 in 2D).
    pub normal: Vector,
    /// Area in 3D, length in 2D.
    pub area: Real,
}
