//! The scene: its bodies under stable generational handles, its extents and dimension.

use acme_shape::{Dim, Vector};
use serde::{Deserialize, Serialize};

use crate::{Body, CoreError};

/// A stable reference to a body in a [`BodySet`]. A handle whose body was removed never refers
/// to another body: the slot's generation changes on removal, and a slot whose generation
/// would wrap is never used again.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct BodyHandle {
    /// Slot in the set.
    pub index: u32,
    /// Generation of the slot when the body was inserted.
    pub generation: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Slot {
    generation: u32,
    body: Option<Body>,
}

/// Bodies under generational handles. Iteration is in slot order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BodySet {
    slots: Vec<Slot>,
    /// Empty slots available for reuse, most recently freed last.
    free: Vec<u32>,
    len: usize,
}

impl BodySet {
    /// An empty set.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of bodies.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there are no bodies.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Inserts a body and returns its handle (through [`Scene::insert`], which checks it).
    ///
    /// # Panics
    /// If the set already holds `u32::MAX` slots.
    pub(crate) fn insert(&mut self, body: Body) -> BodyHandle {
        self.len += 1;
        if let Some(index) = self.free.pop() {
            let slot = &mut self.slots[index as usize];
            slot.body = Some(body);
            return BodyHandle {
                index,
                generation: slot.generation,
            };
        }
        let index = u32::try_from(self.slots.len()).unwrap_or_else(|_| {
            panic!("BodySet: more than u32::MAX slots");
        });
        self.slots.push(Slot {
            generation: 0,
            body: Some(body),
        });
        BodyHandle {
            index,
            generation: 0,
        }
    }

    fn slot(&self, handle: BodyHandle) -> Option<&Slot> {
        self.slots
            .get(handle.index as usize)
            .filter(|s| s.generation == handle.generation)
    }

    /// Removes the body, returning it; `None` if the handle is stale.
    pub(crate) fn remove(&mut self, handle: BodyHandle) -> Option<Body> {
        let slot = self.slots.get_mut(handle.index as usize)?;
        if slot.generation != handle.generation {
            return None;
        }
        let body = slot.body.take()?;
        self.len -= 1;
        // A slot whose generation would wrap is retired, so old handles can never match.
        if let Some(next) = slot.generation.checked_add(1) {
            slot.generation = next;
            self.free.push(handle.index);
        }
        Some(body)
    }

    /// True when the handle refers to a body of this set.
    #[must_use]
    pub fn contains(&self, handle: BodyHandle) -> bool {
        self.get(handle).is_some()
    }

    /// The body, if the handle is live.
    #[must_use]
    pub fn get(&self, handle: BodyHandle) -> Option<&Body> {
        self.slot(handle)?.body.as_ref()
    }

    /// The body, mutably, if the handle is live.
    pub fn get_mut(&mut self, handle: BodyHandle) -> Option<&mut Body> {
        self.slots
            .get_mut(handle.index as usize)
            .filter(|s| s.generation == handle.generation)?
            .body
            .as_mut()
    }

    /// Handles and bodies, in slot order.
    pub fn iter(&self) -> impl Iterator<Item = (BodyHandle, &Body)> {
        self.slots.iter().enumerate().filter_map(|(i, s)| {
            s.body.as_ref().map(|b| {
                (
                    BodyHandle {
                        index: i as u32,
                        generation: s.generation,
                    },
                    b,
                )
            })
        })
    }

    /// Handles and bodies, mutably, in slot order.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = (BodyHandle, &mut Body)> {
        self.slots.iter_mut().enumerate().filter_map(|(i, s)| {
            let generation = s.generation;
            s.body.as_mut().map(|b| {
                (
                    BodyHandle {
                        index: i as u32,
                        generation,
                    },
                    b,
                )
            })
        })
    }

    /// The live handles, in slot order.
    #[must_use]
    pub fn handles(&self) -> Vec<BodyHandle> {
        self.iter().map(|(h, _)| h).collect()
    }
}

/// A scene: bodies, all planar or all spatial, and optionally the box they move in.
///
/// The fields are private so that every body enters through [`insert`](Self::insert), which
/// checks its dimension. The extents are needed by classic mode (the thesis's voxel
/// broadphase divides them into voxels; particles that leave them are sorted into the border
/// voxels, so no pair is missed and nothing is clamped) and by nothing in modern mode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    dim: Dim,
    extents: Option<(Vector, Vector)>,
    bodies: BodySet,
}

impl Scene {
    /// An empty scene without extents.
    #[must_use]
    pub fn new(dim: Dim) -> Self {
        Self {
            dim,
            extents: None,
            bodies: BodySet::new(),
        }
    }

    /// An empty scene in the box `extents` (lower and upper corner, m).
    ///
    /// # Errors
    /// [`CoreError::InvalidExtents`] unless both corners are finite and min < max along x and
    /// y (and z in 3D; a 2D scene needs min.z ≤ 0 ≤ max.z).
    pub fn with_extents(dim: Dim, extents: (Vector, Vector)) -> Result<Self, CoreError> {
        let mut scene = Self::new(dim);
        scene.set_extents(Some(extents))?;
        Ok(scene)
    }

    /// Planar or spatial; every body has this dimension.
    #[must_use]
    pub fn dim(&self) -> Dim {
        self.dim
    }

    /// The scene box, if one was given.
    #[must_use]
    pub fn extents(&self) -> Option<(Vector, Vector)> {
        self.extents
    }

    /// Sets (or with `None` drops) the scene box.
    ///
    /// # Errors
    /// As [`with_extents`](Self::with_extents); the scene is unchanged on error.
    pub fn set_extents(&mut self, extents: Option<(Vector, Vector)>) -> Result<(), CoreError> {
        if let Some((lo, hi)) = extents {
            let bad = |reason: String| Err(CoreError::InvalidExtents { reason });
            if !lo.is_finite() || !hi.is_finite() {
                return bad(format!("corners must be finite, got {lo} and {hi}"));
            }
            for a in 0..self.dim.count() {
                if lo[a] >= hi[a] {
                    return bad(format!(
                        "min must be below max along axis {a}: {} >= {}",
                        lo[a], hi[a]
                    ));
                }
            }
            if self.dim == Dim::Two && !(lo.z <= 0.0 && hi.z >= 0.0) {
                return bad(format!(
                    "a 2D scene's z range must contain 0, got {}..{}",
                    lo.z, hi.z
                ));
            }
        }
        self.extents = extents;
        Ok(())
    }

    /// The bodies.
    #[must_use]
    pub fn bodies(&self) -> &BodySet {
        &self.bodies
    }

    /// Adds a body.
    ///
    /// # Errors
    /// [`CoreError::DimMismatch`] if the body's dimension is not the scene's.
    pub fn insert(&mut self, body: Body) -> Result<BodyHandle, CoreError> {
        if body.dim != self.dim {
            return Err(CoreError::DimMismatch {
                body: body.dim,
                scene: self.dim,
            });
        }
        Ok(self.bodies.insert(body))
    }

    /// Removes a body; `None` if the handle is stale.
    pub fn remove(&mut self, handle: BodyHandle) -> Option<Body> {
        self.bodies.remove(handle)
    }

    /// The body, if the handle is live.
    #[must_use]
    pub fn get(&self, handle: BodyHandle) -> Option<&Body> {
        self.bodies.get(handle)
    }

    /// The body, mutably, if the handle is live (a simulation checks edited bodies before its
    /// next step).
    pub fn get_mut(&mut self, handle: BodyHandle) -> Option<&mut Body> {
        self.bodies.get_mut(handle)
    }

    /// Handles and bodies, in slot order.
    pub fn iter(&self) -> impl Iterator<Item = (BodyHandle, &Body)> {
        self.bodies.iter()
    }

    /// Handles and bodies, mutably, in slot order.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = (BodyHandle, &mut Body)> {
        self.bodies.iter_mut()
    }

    /// True when the handle refers to a body of this scene.
    #[must_use]
    pub fn contains(&self, handle: BodyHandle) -> bool {
        self.bodies.contains(handle)
    }

    /// Number of bodies.
    #[must_use]
    pub fn len(&self) -> usize {
        self.bodies.len()
    }

    /// True when there are no bodies.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.bodies.is_empty()
    }
}
