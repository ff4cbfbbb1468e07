//! The collision list (thesis ch. 3): one entry per colliding pair of bodies, each with its
//! colliding point pairs, and the marks derived from it.

use acme_shape::{Real, Vector};
use serde::{Deserialize, Serialize};

use crate::cloud::RawPair;

/// Two points of different bodies within the collision tolerance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactPair {
    /// Index of the point in body `a`'s positions.
    pub a: u32,
    /// Index of the point in body `b`'s positions.
    pub b: u32,
    /// Distance between the two points (≤ d_t).
    pub distance: Real,
    /// Unit vector from point `a` to point `b`; zero when the two points coincide (distance 0),
    /// where no direction is defined.
    pub normal: Vector,
}

/// Two bodies in contact and their colliding point pairs (a thesis "collision pair list").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyContact {
    /// The lower of the two body ids.
    pub a: u32,
    /// The higher of the two body ids (`a < b`).
    pub b: u32,
    /// The colliding pairs, sorted by (`a`, `b`) point index; never empty.
    pub pairs: Vec<ContactPair>,
}

/// The result of a broadphase query: every pair of bodies in contact, sorted by body ids, each
/// with its pairs sorted by point indices. The order depends only on the input, not on the
/// method or the thread count.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CollisionList {
    /// One entry per colliding pair of bodies, sorted by (`a`, `b`).
    pub contacts: Vec<BodyContact>,
}

impl CollisionList {
    /// Builds the sorted list from unsorted pairs found by a search.
    pub(crate) fn from_raw(mut raw: Vec<RawPair>) -> Self {
        // Keys are unique (no repeated active indices, unique body ids), so an unstable sort is
        // deterministic.
        raw.sort_unstable_by_key(|p| (p.body_a, p.body_b, p.a, p.b));
        let mut contacts: Vec<BodyContact> = Vec::new();
        for p in raw {
            let pair = ContactPair {
                a: p.a,
                b: p.b,
                distance: p.distance,
                normal: p.normal,
            };
            match contacts.last_mut() {
                Some(c) if c.a == p.body_a && c.b == p.body_b => c.pairs.push(pair),
                _ => contacts.push(BodyContact {
                    a: p.body_a,
                    b: p.body_b,
                    pairs: vec![pair],
                }),
            }
        }
        Self { contacts }
    }

    /// Refills this list from unsorted pairs (sorted in place), reusing its memory: the body
    /// contacts and their pair buffers of the last query are kept, so a query of the same
    /// shape allocates nothing.
    pub(crate) fn refill(&mut self, raw: &mut [RawPair]) {
        raw.sort_unstable_by_key(|p| (p.body_a, p.body_b, p.a, p.b));
        let mut used = 0;
        for p in raw.iter() {
            let pair = ContactPair {
                a: p.a,
                b: p.b,
                distance: p.distance,
                normal: p.normal,
            };
            let same = used > 0 && {
                let c = &self.contacts[used - 1];
                c.a == p.body_a && c.b == p.body_b
            };
            if !same {
                if used == self.contacts.len() {
                    self.contacts.push(BodyContact {
                        a: p.body_a,
                        b: p.body_b,
                        pairs: Vec::new(),
                    });
                }
                let c = &mut self.contacts[used];
                c.a = p.body_a;
                c.b = p.body_b;
                c.pairs.clear();
                used += 1;
            }
            self.contacts[used - 1].pairs.push(pair);
        }
        self.contacts.truncate(used);
    }

    /// True when no bodies are in contact.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.contacts.is_empty()
    }

    /// Total number of colliding point pairs over all body pairs.
    #[must_use]
    pub fn pair_count(&self) -> usize {
        self.contacts.iter().map(|c| c.pairs.len()).sum()
    }

    /// The contact between bodies `x` and `y` (in either order), if they collide.
    #[must_use]
    pub fn contact(&self, x: u32, y: u32) -> Option<&BodyContact> {
        let key = (x.min(y), x.max(y));
        self.contacts
            .binary_search_by_key(&key, |c| (c.a, c.b))
            .ok()
            .map(|i| &self.contacts[i])
    }

    /// The bodies marked *colliding* (thesis): every body in at least one contact, ascending,
    /// each once.
    pub fn colliding_bodies(&self) -> impl Iterator<Item = u32> + use<> {
        let mut ids: Vec<u32> = self.contacts.iter().flat_map(|c| [c.a, c.b]).collect();
        ids.sort_unstable();
        ids.dedup();
        ids.into_iter()
    }

    /// The points of `body` marked *colliding peripheral* (thesis): every index of that body
    /// in at least one pair, ascending, each once.
    pub fn colliding_points(&self, body: u32) -> impl Iterator<Item = u32> + use<> {
        let mut points: Vec<u32> = Vec::new();
        for c in &self.contacts {
            if c.a == body {
                points.extend(c.pairs.iter().map(|p| p.a));
            } else if c.b == body {
                points.extend(c.pairs.iter().map(|p| p.b));
            }
        }
        points.sort_unstable();
        points.dedup();
        points.into_iter()
    }
}
