//! The pair search: the [`Broadphase`] trait and the O(N²) oracle [`NaiveBroadphase`].

use acme_shape::{Dim, Real};

use crate::cloud::{Box64, PointCloud, RawPair, Validator, test_pair};
use crate::{CollideError, CollisionList};

/// A search for the point pairs of different bodies within the collision tolerance.
///
/// The contact criterion is inclusive: two points of different bodies are in contact when
/// [`point_distance`](crate::point_distance) `≤ d_t`. Every implementation returns exactly the
/// same [`CollisionList`] (same pairs, same bits, same order) for the same input.
pub trait Broadphase {
    /// Planar or spatial: in 2D every point must lie in z = 0.
    fn dim(&self) -> Dim;

    /// All pairs of active points of different clouds within `d_t`.
    ///
    /// # Errors
    /// [`CollideError`] for a tolerance that is not finite and positive, repeated body ids,
    /// active indices out of range or repeated, non-finite positions, points off z = 0 in 2D,
    /// and errors particular to the method.
    fn find_contacts(
        &mut self,
        clouds: &[PointCloud<'_>],
        d_t: Real,
    ) -> Result<CollisionList, CollideError>;

    /// As [`find_contacts`](Self::find_contacts), into `out` (its contents replaced): a
    /// method that keeps its scratch memory reuses `out`'s too, so that a query like the last
    /// one allocates nothing.
    ///
    /// # Errors
    /// As [`find_contacts`](Self::find_contacts); `out` is then empty.
    fn find_contacts_into(
        &mut self,
        clouds: &[PointCloud<'_>],
        d_t: Real,
        out: &mut CollisionList,
    ) -> Result<(), CollideError> {
        out.contacts.clear();
        *out = self.find_contacts(clouds, d_t)?;
        Ok(())
    }
}

/// The oracle: every active point against every active point of every other body, O(N²).
/// Serial by design; use it to check the others, or for a handful of points.
#[derive(Clone, Debug)]
pub struct NaiveBroadphase {
    dim: Dim,
    validator: Validator,
    boxes: Vec<Box64>,
}

impl NaiveBroadphase {
    /// A naive search in 2D or 3D.
    #[must_use]
    pub fn new(dim: Dim) -> Self {
        Self {
            dim,
            validator: Validator::default(),
            boxes: Vec::new(),
        }
    }
}

impl Broadphase for NaiveBroadphase {
    fn dim(&self) -> Dim {
        self.dim
    }

    fn find_contacts(
        &mut self,
        clouds: &[PointCloud<'_>],
        d_t: Real,
    ) -> Result<CollisionList, CollideError> {
        self.validator
            .validate(self.dim, clouds, d_t, &mut self.boxes)?;
        let mut raw: Vec<RawPair> = Vec::new();
        for (i, ci) in clouds.iter().enumerate() {
            for cj in &clouds[i + 1..] {
                for (p, pos_p) in ci.active_points() {
                    for (q, pos_q) in cj.active_points() {
                        if let Some(pair) = test_pair(ci.body, p, pos_p, cj.body, q, pos_q, d_t) {
                            raw.push(pair);
                        }
                    }
                }
            }
        }
        Ok(CollisionList::from_raw(raw))
    }
}
