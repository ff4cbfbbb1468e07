//! Data kept beside a [`BodySet`](crate::BodySet) under the same generational handles.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::BodyHandle;

/// Values keyed by [`BodyHandle`], one slot per body slot: a `Vec` of (generation, value).
///
/// A handle finds its value only while the slot holds that handle's generation, so a value
/// left by a body that was removed is never seen through the handle of a body inserted into
/// the freed slot afterwards (rapier's `Coarena` is the pattern).
///
/// ```
/// use acme_core::{BodyHandle, Coarena};
///
/// let old = BodyHandle { index: 0, generation: 0 };
/// let new = BodyHandle { index: 0, generation: 1 };
/// let mut table = Coarena::new();
/// table.insert(old, "history of the removed body");
/// // The slot was freed and reused: the new body sees nothing of the old one.
/// assert_eq!(table.get(new), None);
/// table.insert(new, "fresh");
/// assert_eq!(table.get(new), Some(&"fresh"));
/// assert_eq!(table.get(old), None);
/// assert_eq!(table.len(), 1);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Coarena<T> {
    slots: Vec<(u32, Option<T>)>,
    len: usize,
}

/// Serialized as its slots, (generation, value) in slot order; the count is recomputed when read.
impl<T: Serialize> Serialize for Coarena<T> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.slots.serialize(serializer)
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Coarena<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let slots: Vec<(u32, Option<T>)> = Vec::deserialize(deserializer)?;
        let len = slots.iter().filter(|(_, v)| v.is_some()).count();
        Ok(Self { slots, len })
    }
}

impl<T> Default for Coarena<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T> Coarena<T> {
    /// An empty table.
    #[must_use]
    pub const fn new() -> Self {
        Self {
            slots: Vec::new(),
            len: 0,
        }
    }

    /// Number of values.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there are no values.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The value of `handle`; `None` when it has none or the slot holds another generation.
    #[must_use]
    pub fn get(&self, handle: BodyHandle) -> Option<&T> {
        match self.slots.get(handle.index as usize) {
            Some((g, value)) if *g == handle.generation => value.as_ref(),
            _ => None,
        }
    }

    /// The value of `handle`, mutably; `None` as for [`get`](Self::get).
    pub fn get_mut(&mut self, handle: BodyHandle) -> Option<&mut T> {
        match self.slots.get_mut(handle.index as usize) {
            Some((g, value)) if *g == handle.generation => value.as_mut(),
            _ => None,
        }
    }

    /// The values of two handles of different slots, mutably; `None` when the slots are the
    /// same or either handle has no value.
    pub fn get2_mut(&mut self, a: BodyHandle, b: BodyHandle) -> Option<(&mut T, &mut T)> {
        let (i, j) = (a.index as usize, b.index as usize);
        if i == j || i.max(j) >= self.slots.len() {
            return None;
        }
        let (first, second) = if i < j {
            let (lo, hi) = self.slots.split_at_mut(j);
            (&mut lo[i], &mut hi[0])
        } else {
            let (lo, hi) = self.slots.split_at_mut(i);
            (&mut hi[0], &mut lo[j])
        };
        match (first, second) {
            ((ga, Some(va)), (gb, Some(vb))) if *ga == a.generation && *gb == b.generation => {
                Some((va, vb))
            }
            _ => None,
        }
    }

    /// True when `handle` has a value.
    #[must_use]
    pub fn contains(&self, handle: BodyHandle) -> bool {
        self.get(handle).is_some()
    }

    /// Sets the value of `handle`, dropping whatever an earlier generation of its slot left.
    /// Returns the value it replaces when that was `handle`'s own.
    pub fn insert(&mut self, handle: BodyHandle, value: T) -> Option<T> {
        let i = handle.index as usize;
        if self.slots.len() <= i {
            self.slots.resize_with(i + 1, || (0, None));
        }
        let (g, slot) = &mut self.slots[i];
        let old = slot.replace(value);
        let same = *g == handle.generation;
        *g = handle.generation;
        match old {
            Some(v) if same => Some(v),
            Some(_) => None,
            None => {
                self.len += 1;
                None
            }
        }
    }

    /// The value of `handle`, inserting `make()` first when it has none (a value of another
    /// generation is dropped).
    pub fn get_or_insert_with(&mut self, handle: BodyHandle, make: impl FnOnce() -> T) -> &mut T {
        if !self.contains(handle) {
            self.insert(handle, make());
        }
        let (_, value) = &mut self.slots[handle.index as usize];
        value.get_or_insert_with(|| unreachable!("inserted above"))
    }

    /// Removes and returns the value of `handle`; `None` (and nothing removed) when the slot
    /// holds another generation.
    pub fn remove(&mut self, handle: BodyHandle) -> Option<T> {
        match self.slots.get_mut(handle.index as usize) {
            Some((g, value)) if *g == handle.generation => {
                let v = value.take();
                if v.is_some() {
                    self.len -= 1;
                }
                v
            }
            _ => None,
        }
    }

    /// Keeps only the values for which `keep` is true.
    pub fn retain(&mut self, mut keep: impl FnMut(BodyHandle, &mut T) -> bool) {
        for (index, (generation, value)) in self.slots.iter_mut().enumerate() {
            if let Some(v) = value {
                let handle = BodyHandle {
                    index: index as u32,
                    generation: *generation,
                };
                if !keep(handle, v) {
                    *value = None;
                    self.len -= 1;
                }
            }
        }
    }

    /// Removes every value (the slots' memory is kept).
    pub fn clear(&mut self) {
        for (_, value) in &mut self.slots {
            *value = None;
        }
        self.len = 0;
    }

    /// Handles and values, in slot order.
    pub fn iter(&self) -> impl Iterator<Item = (BodyHandle, &T)> {
        self.slots
            .iter()
            .enumerate()
            .filter_map(|(index, (generation, value))| {
                value.as_ref().map(|v| {
                    (
                        BodyHandle {
                            index: index as u32,
                            generation: *generation,
                        },
                        v,
                    )
                })
            })
    }

    /// Handles and values, mutably, in slot order.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = (BodyHandle, &mut T)> {
        self.slots
            .iter_mut()
            .enumerate()
            .filter_map(|(index, (generation, value))| {
                let generation = *generation;
                value.as_mut().map(|v| {
                    (
                        BodyHandle {
                            index: index as u32,
                            generation,
                        },
                        v,
                    )
                })
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn h(index: u32, generation: u32) -> BodyHandle {
        BodyHandle { index, generation }
    }

    #[test]
    fn a_stale_generation_sees_nothing_and_is_replaced() {
        let mut c = Coarena::new();
        assert_eq!(c.insert(h(2, 0), 'a'), None);
        assert_eq!(c.len(), 1);
        assert_eq!(c.get(h(2, 1)), None);
        assert_eq!(c.get_mut(h(2, 1)), None);
        assert_eq!(c.remove(h(2, 1)), None, "a stale handle removes nothing");
        assert_eq!(c.get(h(2, 0)), Some(&'a'));
        // The next generation replaces what the old one left; the old value is not returned.
        assert_eq!(c.insert(h(2, 1), 'b'), None);
        assert_eq!(c.len(), 1);
        assert_eq!(c.get(h(2, 0)), None);
        assert_eq!(c.insert(h(2, 1), 'c'), Some('b'));
        assert_eq!(c.get(h(7, 0)), None, "past the end");
        assert_eq!(c.remove(h(2, 1)), Some('c'));
        assert!(c.is_empty());
    }

    #[test]
    fn get_or_insert_with_drops_an_old_generation() {
        let mut c = Coarena::new();
        c.insert(h(0, 3), 10);
        *c.get_or_insert_with(h(0, 4), || 1) += 1;
        assert_eq!(c.get(h(0, 4)), Some(&2));
        *c.get_or_insert_with(h(0, 4), || 100) += 1;
        assert_eq!(c.get(h(0, 4)), Some(&3));
        assert_eq!(c.len(), 1);
    }

    #[test]
    fn two_values_at_once() {
        let mut c = Coarena::new();
        c.insert(h(0, 0), 1);
        c.insert(h(3, 2), 2);
        let (a, b) = c.get2_mut(h(3, 2), h(0, 0)).unwrap();
        std::mem::swap(a, b);
        assert_eq!(c.get(h(0, 0)), Some(&2));
        assert_eq!(c.get(h(3, 2)), Some(&1));
        assert!(c.get2_mut(h(0, 0), h(0, 0)).is_none());
        assert!(c.get2_mut(h(0, 0), h(3, 1)).is_none());
        assert!(c.get2_mut(h(0, 0), h(9, 0)).is_none());
    }

    #[test]
    fn iteration_retain_and_clear() {
        let mut c = Coarena::new();
        for (i, g) in [(4, 1), (1, 0), (2, 5)] {
            c.insert(h(i, g), i * 10);
        }
        let all: Vec<_> = c.iter().map(|(k, v)| (k, *v)).collect();
        assert_eq!(all, [(h(1, 0), 10), (h(2, 5), 20), (h(4, 1), 40)]);
        for (_, v) in c.iter_mut() {
            *v += 1;
        }
        c.retain(|k, _| k.index != 2);
        assert_eq!(c.len(), 2);
        assert_eq!(c.get(h(4, 1)), Some(&41));
        c.clear();
        assert!(c.is_empty() && c.iter().next().is_none());
    }
}
