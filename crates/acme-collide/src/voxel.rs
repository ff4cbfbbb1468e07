//! The classic broadphase (thesis ch. 3): the scene's extents cut into a fixed number of voxels
//! per axis, one list of points per body in each voxel, and distances compared only around
//! voxels whose neighbourhood holds more than one body.

use acme_shape::{Dim, Real, Vector};

use crate::cloud::{Box64, PointCloud, RawPair, Validator, test_pair};
use crate::par::gather_pairs;
use crate::{Broadphase, CollideError, CollisionList};

/// The thesis's voxel count per axis.
pub const DEFAULT_VOXELS_PER_AXIS: usize = 8;

/// The most voxels the classic broadphase keeps counters for (2²⁴).
pub const MAX_VOXELS: usize = 1 << 24;

/// The box a scene lives in (thesis: the user's scene extents).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SceneExtents {
    /// Lower corner.
    pub min: Vector,
    /// Upper corner.
    pub max: Vector,
}

/// What is in one voxel: nothing, the points of one body, or points of several.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Occupant {
    Empty,
    One(u32),
    Mixed,
}

/// One active point, sorted into its voxel.
#[derive(Clone, Copy, Debug)]
struct Entry {
    body: u32,
    point: u32,
    position: Vector,
}

/// The classic voxel broadphase.
///
/// The scene extents are cut into `voxels_per_axis` voxels along each axis (x, y in 2D; x, y, z
/// in 3D); voxels need not be cubes when the extents are not. Each query sorts the active
/// points into voxels by a counting sort into flat arrays (the points of one voxel stay grouped
/// by body: the thesis's per-body lists), marks each voxel whose neighbourhood holds points of
/// more than one body, and compares distances only from marked voxels.
///
/// **Neighbourhood.** The thesis's 26 neighbours (8 in 2D) suffice when a voxel is longer than
/// `d_t` along every axis, which is the case the thesis has in mind. When a voxel is not
/// (fine voxels, large tolerance), the neighbourhood grows to `⌈d_t / voxel⌉` rings so that no
/// pair within `d_t` is missed; a voxel exactly `d_t` long also takes two rings, as a margin
/// for rounding.
///
/// **Points outside the extents** are sorted into the border voxels (their voxel index is
/// clamped per axis). Clamping never moves two points' voxel indices further apart, so no pair
/// is missed: only the border voxels get crowded. How many points were outside in the last
/// query is reported by [`VoxelBroadphase::outside_count`], so a caller can grow the extents.
#[derive(Clone, Debug)]
pub struct VoxelBroadphase {
    dim: Dim,
    extents: SceneExtents,
    voxels_per_axis: usize,
    dims: [usize; 3],
    voxel_size: Vector,
    outside: usize,
    validator: Validator,
    boxes: Vec<Box64>,
    keys: Vec<u32>,
    starts: Vec<u32>,
    entries: Vec<Entry>,
    occupants: Vec<Occupant>,
    examined: Vec<u32>,
    fill: Vec<u32>,
}

impl VoxelBroadphase {
    /// A classic broadphase over `extents`, cut into `voxels_per_axis` voxels per axis
    /// ([`DEFAULT_VOXELS_PER_AXIS`] in the thesis). In 2D only x and y of the extents are used.
    ///
    /// # Errors
    /// [`CollideError::ZeroVoxels`], [`CollideError::TooManyVoxels`] (more than
    /// [`MAX_VOXELS`]), [`CollideError::InvalidExtents`] (not finite, or max ≤ min on a used
    /// axis).
    pub fn new(
        dim: Dim,
        extents: SceneExtents,
        voxels_per_axis: usize,
    ) -> Result<Self, CollideError> {
        if voxels_per_axis == 0 {
            return Err(CollideError::ZeroVoxels);
        }
        let axes = dim.count();
        let total = (voxels_per_axis as u128).pow(axes as u32);
        if total > MAX_VOXELS as u128 {
            return Err(CollideError::TooManyVoxels {
                voxels_per_axis,
                total,
                limit: MAX_VOXELS,
            });
        }
        let span = extents.max - extents.min;
        let bad = (0..axes)
            .any(|a| !(extents.min[a].is_finite() && extents.max[a].is_finite() && span[a] > 0.0));
        if bad {
            return Err(CollideError::InvalidExtents {
                min: extents.min,
                max: extents.max,
            });
        }
        let dims = match dim {
            Dim::Two => [voxels_per_axis, voxels_per_axis, 1],
            Dim::Three => [voxels_per_axis; 3],
        };
        let mut voxel_size = span / voxels_per_axis as Real;
        if dim == Dim::Two {
            voxel_size.z = Real::INFINITY;
        }
        Ok(Self {
            dim,
            extents,
            voxels_per_axis,
            dims,
            voxel_size,
            outside: 0,
            validator: Validator::default(),
            boxes: Vec::new(),
            keys: Vec::new(),
            starts: Vec::new(),
            entries: Vec::new(),
            occupants: Vec::new(),
            examined: Vec::new(),
            fill: Vec::new(),
        })
    }

    /// The scene extents.
    #[must_use]
    pub fn extents(&self) -> SceneExtents {
        self.extents
    }

    /// Voxels per axis.
    #[must_use]
    pub fn voxels_per_axis(&self) -> usize {
        self.voxels_per_axis
    }

    /// Number of active points that lay outside the scene extents in the last query (they
    /// were sorted into border voxels and still took part; see the type's docs).
    #[must_use]
    pub fn outside_count(&self) -> usize {
        self.outside
    }

    /// Neighbourhood rings per axis for tolerance `d_t` (1 in the thesis's case).
    fn reach(&self, d_t: Real) -> [usize; 3] {
        let mut r = [0usize; 3];
        for (a, ra) in r.iter_mut().enumerate().take(self.dim.count()) {
            // A computed distance ≤ d_t can hide a true one a few ulps longer, and voxel
            // indices carry rounding of a few ulps of n: the margin covers both.
            let rings = (d_t / self.voxel_size[a] * (1.0 + 1e-12) + 1e-7).ceil();
            *ra = (rings as usize).clamp(1, self.dims[a]);
        }
        r
    }

    /// Voxel coordinate along axis `a`, clamped into the grid; `true` when it was outside.
    #[inline]
    fn coord(&self, x: Real, a: usize) -> (usize, bool) {
        let q = ((x - self.extents.min[a]) / self.voxel_size[a]).floor();
        let n = self.dims[a];
        if q < 0.0 {
            (0, true)
        } else if q >= n as Real {
            // x == max lands here too (it is inside): it belongs to the last voxel.
            (n - 1, x > self.extents.max[a])
        } else {
            (q as usize, false)
        }
    }

    #[inline]
    fn linear(&self, c: [usize; 3]) -> usize {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }
}

impl Broadphase for VoxelBroadphase {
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
        let axes = self.dim.count();
        let n_voxels = self.dims[0] * self.dims[1] * self.dims[2];

        // Counting sort of the active points into voxels; stable, so each voxel's points stay
        // grouped by body in cloud order.
        self.keys.clear();
        self.starts.clear();
        self.starts.resize(n_voxels + 1, 0);
        self.outside = 0;
        for cloud in clouds {
            for (_, p) in cloud.active_points() {
                let mut c = [0usize; 3];
                let mut out = false;
                for (a, ca) in c.iter_mut().enumerate().take(axes) {
                    let (v, o) = self.coord(p[a], a);
                    *ca = v;
                    out |= o;
                }
                self.outside += usize::from(out);
                let key = self.linear(c);
                self.keys.push(key as u32);
                self.starts[key + 1] += 1;
            }
        }
        for v in 0..n_voxels {
            self.starts[v + 1] += self.starts[v];
        }
        let total = self.keys.len();
        self.entries.clear();
        self.entries.resize(
            total,
            Entry {
                body: 0,
                point: 0,
                position: Vector::ZERO,
            },
        );
        {
            // `fill` walks each voxel's next free slot; `starts` stays the prefix sum.
            let fill = &mut self.fill;
            fill.clear();
            fill.extend_from_slice(&self.starts[..n_voxels]);
            let mut k = 0;
            for cloud in clouds {
                for (point, position) in cloud.active_points() {
                    let key = self.keys[k] as usize;
                    k += 1;
                    self.entries[fill[key] as usize] = Entry {
                        body: cloud.body,
                        point,
                        position,
                    };
                    fill[key] += 1;
                }
            }
        }

        // Which body lives in each voxel: the existence of a list is all the thesis checks.
        self.occupants.clear();
        self.occupants.extend((0..n_voxels).map(|v| {
            let slice = &self.entries[self.starts[v] as usize..self.starts[v + 1] as usize];
            match slice.first() {
                None => Occupant::Empty,
                Some(first) if slice.iter().all(|e| e.body == first.body) => {
                    Occupant::One(first.body)
                }
                Some(_) => Occupant::Mixed,
            }
        }));

        let reach = self.reach(d_t);
        let dims = self.dims;
        let range =
            |c: usize, a: usize| c.saturating_sub(reach[a])..=(c + reach[a]).min(dims[a] - 1);

        // A voxel is examined when it and its neighbours hold lists of different bodies.
        self.examined.clear();
        for v in 0..n_voxels {
            let here = self.occupants[v];
            if here == Occupant::Empty {
                continue;
            }
            let c = [
                v % dims[0],
                (v / dims[0]) % dims[1],
                v / (dims[0] * dims[1]),
            ];
            let mut seen: Option<u32> = None;
            let mut mixed = false;
            'search: for k in range(c[2], 2) {
                for j in range(c[1], 1) {
                    for i in range(c[0], 0) {
                        match self.occupants[self.linear([i, j, k])] {
                            Occupant::Empty => {}
                            Occupant::Mixed => {
                                mixed = true;
                                break 'search;
                            }
                            Occupant::One(b) => match seen {
                                None => seen = Some(b),
                                Some(s) if s != b => {
                                    mixed = true;
                                    break 'search;
                                }
                                Some(_) => {}
                            },
                        }
                    }
                }
            }
            if mixed {
                self.examined.push(v as u32);
            }
        }

        let this = &*self;
        // Voxels are heavy work items: split as soon as there are two.
        let raw = gather_pairs(&this.examined, 2, |&v, out: &mut Vec<RawPair>| {
            let v = v as usize;
            let c = [
                v % dims[0],
                (v / dims[0]) % dims[1],
                v / (dims[0] * dims[1]),
            ];
            let mine = &this.entries[this.starts[v] as usize..this.starts[v + 1] as usize];
            for k in range(c[2], 2) {
                for j in range(c[1], 1) {
                    for i in range(c[0], 0) {
                        let w = this.linear([i, j, k]);
                        // Each unordered voxel pair once: the lower index looks at the higher.
                        if w < v {
                            continue;
                        }
                        match (this.occupants[v], this.occupants[w]) {
                            (_, Occupant::Empty) => continue,
                            (Occupant::One(x), Occupant::One(y)) if x == y => continue,
                            _ => {}
                        }
                        let theirs =
                            &this.entries[this.starts[w] as usize..this.starts[w + 1] as usize];
                        for (s, p) in mine.iter().enumerate() {
                            let rest = if w == v { &theirs[s + 1..] } else { theirs };
                            for q in rest {
                                if q.body != p.body
                                    && let Some(pair) = test_pair(
                                        p.body, p.point, p.position, q.body, q.point, q.position,
                                        d_t,
                                    )
                                {
                                    out.push(pair);
                                }
                            }
                        }
                    }
                }
            }
        });
        Ok(CollisionList::from_raw(raw))
    }
}
