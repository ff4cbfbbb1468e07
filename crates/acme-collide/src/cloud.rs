//! The input of a contact query: one point cloud per body, and the checks every broadphase
//! runs on it before searching.

use acme_shape::{Dim, Real, Vector};

use crate::CollideError;

/// The contact points of one body, borrowed from the caller.
///
/// `positions` is the body's whole point array (all particles, or all surface patches'
/// centroids); `active` lists the indices that take part in contact: the peripheral particles
/// (classic) or the surface patches (modern). An interior particle exposed by a fracture enters
/// by the caller appending its index to `active`; no broadphase keeps anything between queries
/// apart from reusable scratch memory, so nothing else needs rebuilding.
#[derive(Clone, Copy, Debug)]
pub struct PointCloud<'a> {
    /// The caller's body id; unique among the clouds of one query. Results name bodies by it.
    pub body: u32,
    /// Positions of all the body's points.
    pub positions: &'a [Vector],
    /// Indices into `positions` of the points taking part in contact (no repeats).
    pub active: &'a [u32],
}

impl<'a> PointCloud<'a> {
    /// A cloud from its three parts.
    #[inline]
    #[must_use]
    pub fn new(body: u32, positions: &'a [Vector], active: &'a [u32]) -> Self {
        Self {
            body,
            positions,
            active,
        }
    }

    /// The active points with their indices, in `active` order. Indices must have been checked
    /// (see [`validate_clouds`]).
    pub(crate) fn active_points(&self) -> impl Iterator<Item = (u32, Vector)> + '_ {
        self.active.iter().map(|&i| (i, self.positions[i as usize]))
    }
}

/// An axis-aligned box in f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Box64 {
    pub min: Vector,
    pub max: Vector,
}

impl Box64 {
    pub const EMPTY: Box64 = Box64 {
        min: Vector::splat(Real::INFINITY),
        max: Vector::splat(Real::NEG_INFINITY),
    };

    #[inline]
    pub fn grow(&mut self, p: Vector) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    #[inline]
    pub fn inflated(&self, by: Real) -> Box64 {
        Box64 {
            min: self.min - Vector::splat(by),
            max: self.max + Vector::splat(by),
        }
    }

    /// Inflated by `by` and by a few ulps of the box's coordinates, so that the rounding of
    /// `min − by` and `max + by` never shrinks it below the exact inflation.
    #[inline]
    pub fn inflated_safely(&self, by: Real) -> Box64 {
        let size = self.min.abs().max(self.max.abs()).max_element();
        self.inflated(by + 4.0 * Real::EPSILON * size)
    }

    #[inline]
    pub fn contains(&self, p: Vector) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }
}

/// Reusable scratch for [`validate_clouds`]: a bit per point, to catch repeated active indices
/// without allocating per query.
#[derive(Clone, Debug, Default)]
pub(crate) struct Validator {
    seen: Vec<u64>,
    ids: Vec<u32>,
}

impl Validator {
    /// Checks `d_t` and every cloud (unique body ids, active indices in range and not repeated,
    /// finite positions, z = 0 in 2D) and returns each cloud's bounding box of active points
    /// ([`Box64::EMPTY`] for a cloud with none) in `boxes`.
    pub fn validate(
        &mut self,
        dim: Dim,
        clouds: &[PointCloud<'_>],
        d_t: Real,
        boxes: &mut Vec<Box64>,
    ) -> Result<(), CollideError> {
        check_tolerance(d_t)?;
        self.ids.clear();
        self.ids.extend(clouds.iter().map(|c| c.body));
        self.ids.sort_unstable();
        if let Some(w) = self.ids.windows(2).find(|w| w[0] == w[1]) {
            return Err(CollideError::DuplicateBody { body: w[0] });
        }
        boxes.clear();
        for cloud in clouds {
            let len = cloud.positions.len();
            let words = len.div_ceil(64);
            if self.seen.len() < words {
                self.seen.resize(words, 0);
            }
            let mut bounds = Box64::EMPTY;
            let mut result = Ok(());
            for &i in cloud.active {
                let iu = i as usize;
                if iu >= len {
                    result = Err(CollideError::ActiveOutOfRange {
                        body: cloud.body,
                        index: i,
                        len,
                    });
                    break;
                }
                let (word, bit) = (iu / 64, 1u64 << (iu % 64));
                if self.seen[word] & bit != 0 {
                    result = Err(CollideError::DuplicateActive {
                        body: cloud.body,
                        point: i,
                    });
                    break;
                }
                self.seen[word] |= bit;
                let p = cloud.positions[iu];
                if !p.is_finite() {
                    result = Err(CollideError::NonFinitePosition {
                        body: cloud.body,
                        point: i,
                        position: p,
                    });
                    break;
                }
                if dim == Dim::Two && p.z != 0.0 {
                    result = Err(CollideError::OffPlane {
                        body: cloud.body,
                        point: i,
                        z: p.z,
                    });
                    break;
                }
                bounds.grow(p);
            }
            // Clear only the bits this cloud set, so the cost follows `active`, not `positions`.
            for &i in cloud.active {
                if let Some(w) = self.seen.get_mut(i as usize / 64) {
                    *w = 0;
                }
            }
            result?;
            boxes.push(bounds);
        }
        Ok(())
    }
}

/// Checks a collision tolerance: finite and positive.
pub(crate) fn check_tolerance(d_t: Real) -> Result<(), CollideError> {
    if d_t.is_finite() && d_t > 0.0 {
        Ok(())
    } else {
        Err(CollideError::InvalidTolerance { value: d_t })
    }
}

/// Distance between two points, computed the same way by every broadphase so that they agree
/// bit for bit: the square root of the sum of squared differences, left to right, no fused
/// multiply-add.
#[inline]
#[must_use]
pub fn point_distance(a: Vector, b: Vector) -> Real {
    let d = b - a;
    (d.x * d.x + d.y * d.y + d.z * d.z).sqrt()
}

/// One contact found by a search, before sorting: clouds by their slice index.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RawPair {
    /// Body ids, `body_a < body_b`.
    pub body_a: u32,
    pub body_b: u32,
    /// Point indices in body a and body b.
    pub a: u32,
    pub b: u32,
    pub distance: Real,
    pub normal: Vector,
}

/// The contact test: `Some(pair)` when the points of two different clouds are within `d_t`
/// (distance ≤ d_t, inclusive). The pair is put in canonical order (lower body id first) before
/// the distance and normal are computed, so that every search gives the same bits.
#[inline]
pub(crate) fn test_pair(
    body_p: u32,
    p: u32,
    pos_p: Vector,
    body_q: u32,
    q: u32,
    pos_q: Vector,
    d_t: Real,
) -> Option<RawPair> {
    let (body_a, a, pa, body_b, b, pb) = if body_p < body_q {
        (body_p, p, pos_p, body_q, q, pos_q)
    } else {
        (body_q, q, pos_q, body_p, p, pos_p)
    };
    let distance = point_distance(pa, pb);
    if distance <= d_t {
        // Coincident points have no direction: the normal is then zero (documented on
        // ContactPair).
        let normal = if distance > 0.0 {
            (pb - pa) / distance
        } else {
            Vector::ZERO
        };
        Some(RawPair {
            body_a,
            body_b,
            a,
            b,
            distance,
            normal,
        })
    } else {
        None
    }
}
