//! Particles and springs in struct-of-arrays form, and the particle → spring table.

use acme_shape::{Real, Vector};
use serde::{Deserialize, Serialize};

use crate::CoreError;

/// Whether a particle lies on the body's surface (MODEL.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(u8)]
pub enum ParticleClass {
    /// On the surface: it lacks a spring toward at least one axis neighbour (the thesis's
    /// definition). Only peripheral particles take part in contact.
    Peripheral,
    /// Joined to all its axis neighbours.
    Interior,
}

/// The particles of a body, one entry per particle in every array.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Particles {
    /// Current positions (m).
    pub position: Vec<Vector>,
    /// Current velocities (m/s).
    pub velocity: Vec<Vector>,
    /// Masses (kg).
    pub mass: Vec<Real>,
    /// Peripheral or interior.
    pub class: Vec<ParticleClass>,
    /// Lattice coordinates: the grid cell the particle came from. The reference position is
    /// `Body::lattice_origin + site · l`.
    pub site: Vec<[i32; 3]>,
    /// How many springs the particle had when its body was built: the count the damage of
    /// frames is measured against (1 − intact/built). Fracture removes springs, never changes
    /// this; a piece of a split body keeps its particles' counts.
    pub built_springs: Vec<u32>,
}

impl Particles {
    /// Number of particles.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when there are none.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
}

/// The springs of a body, one entry per spring in every array.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Springs {
    /// The two particles joined, lower index first as built.
    pub ends: Vec<[u32; 2]>,
    /// Rest (equilibrium) length (m): l, √2·l or √3·l as built; denting changes it.
    pub rest_length: Vec<Real>,
    /// Spring constant (N/m), surface correction included; a softening spring's is its
    /// damaged (secant) constant, `(1 − D)` times the undamaged one.
    pub stiffness: Vec<Real>,
    /// Damage D ∈ [0, 1) of each spring (the fraction of its stiffness a softening spring has
    /// lost, docs/fracture.md §3), or empty while no spring of the body has softened (then
    /// every D is 0). Only the modern cohesive law writes it
    /// ([`FractureThreshold::Cohesive`](crate::FractureThreshold::Cohesive)).
    #[serde(default)]
    pub damage: Vec<Real>,
}

impl Springs {
    /// Number of springs.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// True when there are none.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }
}

/// Compressed particle → spring table (CSR): the springs of particle `p` are
/// `springs[offsets[p]..offsets[p + 1]]`, ascending. Forces can then be gathered per particle
/// (each particle sums its own springs), so a parallel force loop writes no shared memory.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SpringTable {
    /// `particle count + 1` offsets into `springs`, starting at 0.
    pub offsets: Vec<u32>,
    /// Spring indices, grouped by particle; every spring appears twice (once per end).
    pub springs: Vec<u32>,
}

impl SpringTable {
    /// Builds the table for `particle_count` particles (counting sort: deterministic, each
    /// particle's list ascending).
    ///
    /// # Errors
    /// [`CoreError::IndexOutOfRange`] (`springs.ends`) for an end that is not a particle.
    pub fn build(particle_count: usize, ends: &[[u32; 2]]) -> Result<Self, CoreError> {
        if let Some(&end) = ends
            .iter()
            .flatten()
            .find(|&&p| p as usize >= particle_count)
        {
            return Err(CoreError::IndexOutOfRange {
                field: "springs.ends",
                index: end as usize,
                len: particle_count,
            });
        }
        let mut offsets = vec![0u32; particle_count + 1];
        for e in ends {
            offsets[e[0] as usize + 1] += 1;
            offsets[e[1] as usize + 1] += 1;
        }
        for p in 0..particle_count {
            offsets[p + 1] += offsets[p];
        }
        let mut fill: Vec<u32> = offsets[..particle_count].to_vec();
        let mut springs = vec![0u32; 2 * ends.len()];
        for (s, e) in ends.iter().enumerate() {
            for &p in e {
                let slot = &mut fill[p as usize];
                springs[*slot as usize] = s as u32;
                *slot += 1;
            }
        }
        Ok(Self { offsets, springs })
    }

    /// The springs of particle `particle`; empty for a particle the table does not cover (or a
    /// table whose offsets were edited out of range).
    #[inline]
    #[must_use]
    pub fn of(&self, particle: u32) -> &[u32] {
        // Checked: the fields are public, and a table edited out of shape yields no springs
        // rather than a panic (the simulation refuses such a body by name).
        let p = particle as usize;
        match (self.offsets.get(p), self.offsets.get(p + 1)) {
            (Some(&a), Some(&b)) => self.springs.get(a as usize..b as usize).unwrap_or(&[]),
            _ => &[],
        }
    }

    /// Number of particles the table covers.
    #[inline]
    #[must_use]
    pub fn particle_count(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }
}

/// Lookup from lattice site to particle over the sites' bounding box.
pub(crate) struct SiteIndex {
    min: [i32; 3],
    dims: [usize; 3],
    map: Vec<u32>,
}

impl SiteIndex {
    pub(crate) const NONE: u32 = u32::MAX;

    pub(crate) fn new(sites: &[[i32; 3]]) -> Self {
        let mut min = [i32::MAX; 3];
        let mut max = [i32::MIN; 3];
        for s in sites {
            for a in 0..3 {
                min[a] = min[a].min(s[a]);
                max[a] = max[a].max(s[a]);
            }
        }
        if sites.is_empty() {
            return Self {
                min: [0; 3],
                dims: [0; 3],
                map: Vec::new(),
            };
        }
        let dims = [0, 1, 2].map(|a| (max[a] as i64 - min[a] as i64 + 1) as usize);
        let mut map = vec![Self::NONE; dims[0] * dims[1] * dims[2]];
        let mut index = Self {
            min,
            dims,
            map: Vec::new(),
        };
        for (p, &s) in sites.iter().enumerate() {
            if let Some(i) = index.linear(s) {
                map[i] = p as u32;
            }
        }
        index.map = map;
        index
    }

    #[inline]
    fn linear(&self, s: [i32; 3]) -> Option<usize> {
        let mut i = [0usize; 3];
        for a in 0..3 {
            let d = s[a] as i64 - self.min[a] as i64;
            if d < 0 || d >= self.dims[a] as i64 {
                return None;
            }
            i[a] = d as usize;
        }
        Some(i[0] + self.dims[0] * (i[1] + self.dims[1] * i[2]))
    }

    /// The particle at site `s`, if any.
    #[inline]
    pub(crate) fn get(&self, s: [i32; 3]) -> Option<u32> {
        self.linear(s)
            .map(|i| self.map[i])
            .filter(|&p| p != Self::NONE)
    }

    #[inline]
    pub(crate) fn contains(&self, s: [i32; 3]) -> bool {
        self.get(s).is_some()
    }
}

#[inline]
pub(crate) fn add(a: [i32; 3], b: [i32; 3]) -> [i32; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_lists_each_spring_at_both_ends() {
        let ends = [[0, 1], [1, 2], [0, 2], [2, 3]];
        let t = SpringTable::build(5, &ends).unwrap();
        assert_eq!(t.offsets, vec![0, 2, 4, 7, 8, 8]);
        assert_eq!(t.of(0), &[0, 2]);
        assert_eq!(t.of(1), &[0, 1]);
        assert_eq!(t.of(2), &[1, 2, 3]);
        assert_eq!(t.of(3), &[3]);
        assert!(t.of(4).is_empty());
        assert_eq!(t.particle_count(), 5);
    }

    #[test]
    fn site_index_finds_sites() {
        let sites = [[0, 0, 0], [2, -1, 0], [1, 1, 3]];
        let idx = SiteIndex::new(&sites);
        for (p, &s) in sites.iter().enumerate() {
            assert_eq!(idx.get(s), Some(p as u32));
        }
        assert_eq!(idx.get([1, 0, 0]), None);
        assert_eq!(idx.get([9, 9, 9]), None);
        assert!(!SiteIndex::new(&[]).contains([0, 0, 0]));
    }
}
