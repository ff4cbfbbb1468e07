//! The collision tolerance d_t.
//!
//! **Classic** (thesis ch. 3): a point of one body can meet another body half way between two
//! of its particles, at up to half that body's particle separation from either; so d_t is set
//! to the largest particle separation (the cell size l of the coarsest object) over all
//! objects, which guarantees the meeting is seen. [`classic_tolerance`] computes it.
//!
//! **Modern**: d_t is a plain parameter of every query, chosen by the contact model of the
//! simulation (the embedded-surface contact only needs candidates near touching, so it may use
//! a smaller d_t).

use acme_shape::Real;

use crate::CollideError;

/// The thesis's tolerance: the largest particle separation (cell size) over all objects.
///
/// # Errors
/// [`CollideError::NoCellSizes`] for an empty list, [`CollideError::InvalidCellSize`] for a
/// size that is not finite and positive.
pub fn classic_tolerance(cell_sizes: &[Real]) -> Result<Real, CollideError> {
    let mut largest: Option<Real> = None;
    for (index, &value) in cell_sizes.iter().enumerate() {
        if !(value.is_finite() && value > 0.0) {
            return Err(CollideError::InvalidCellSize { index, value });
        }
        largest = Some(largest.map_or(value, |l: Real| l.max(value)));
    }
    largest.ok_or(CollideError::NoCellSizes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn largest_separation_wins() {
        assert_eq!(classic_tolerance(&[0.1, 0.25, 0.05]), Ok(0.25));
    }

    #[test]
    fn bad_sizes_are_named() {
        assert_eq!(classic_tolerance(&[]), Err(CollideError::NoCellSizes));
        assert_eq!(
            classic_tolerance(&[0.1, 0.0]),
            Err(CollideError::InvalidCellSize {
                index: 1,
                value: 0.0
            })
        );
        assert!(matches!(
            classic_tolerance(&[Real::NAN]),
            Err(CollideError::InvalidCellSize { index: 0, .. })
        ));
    }
}
