//! The modern broadphase: body-level culling with parry3d's BVH, then a hashed uniform grid of
//! cell d_t over only the points that can be near another body.

use acme_shape::{Dim, Real, Vector};
use parry3d::bounding_volume::Aabb;
use parry3d::partitioning::{Bvh, BvhBuildStrategy, BvhWorkspace};

use crate::cloud::{Box64, PointCloud, RawPair, Validator, test_pair};
use crate::par::gather_pairs_into;
use crate::{Broadphase, CollideError, CollisionList};

/// The largest span, in cells of size d_t, that the points near contact may cover along one
/// axis (2²⁶). Cell indices come from f64 quotients whose rounding grows with the span (about
/// span · 2⁻⁵¹ cells); below this limit it stays 16 times under the cell's margin of 2⁻²⁰.
pub const MAX_GRID_SPAN: Real = (1u64 << 26) as Real;

/// The grid cell is this much longer than d_t, so that rounding in cell indices never puts two
/// points within d_t two cells apart.
const CELL_MARGIN: Real = 1.0 / (1u64 << 20) as Real;

/// What the last query of a [`GridBroadphase`] looked at.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GridStats {
    /// Pairs of bodies whose boxes, inflated by d_t / 2, overlap.
    pub body_pairs: usize,
    /// Active points that went into the grid: those within d_t of an overlapping body's box.
    pub candidates: usize,
}

/// One point in the grid.
#[derive(Clone, Copy, Debug)]
struct Slot {
    body: u32,
    point: u32,
    position: Vector,
    cell: [i32; 3],
    /// The point's body overlaps a body of higher id: only such points search their cells
    /// (each pair is reported from its lower body's point).
    searches: bool,
}

/// The modern broadphase.
///
/// 1. Each body's box of active points, inflated by d_t / 2, goes into parry3d's [`Bvh`]
///    (converted to f32 with outward rounding, so the culling stays conservative); its
///    self-traversal gives the pairs of bodies that may touch. The tree is kept between
///    queries and refitted while the set of bodies stays the same, rebuilt when it changes.
/// 2. Only the active points lying within d_t of an overlapping partner's box are kept:
///    cost follows the points near contact, not the number of distant bodies or the scene's
///    size.
/// 3. Those points are put in a uniform grid of cell d_t (a hair longer, for rounding),
///    stored as a spatial hash of 2ⁿ ≥ 2·points buckets filled by a counting sort into flat
///    arrays reused from query to query (no per-cell allocation). Each point looks at its cell
///    and the 26 around it (8 in 2D; no z work), and tests the points of bodies with a higher
///    id.
///
/// Nothing persists between queries except scratch memory and the body tree (which only
/// speeds the culling up; the result never depends on it), so points appended to a cloud's
/// `active` list (exposed by a fracture) simply take part in the next query.
#[derive(Clone)]
pub struct GridBroadphase {
    dim: Dim,
    stats: GridStats,
    validator: Validator,
    boxes: Vec<Box64>,
    leaves: Vec<(usize, Aabb)>,
    leaf_cloud: Vec<u32>,
    /// The tree kept from the last query, and which cloud each of its leaves stands for.
    bvh: Bvh,
    tree_clouds: Vec<u32>,
    workspace: BvhWorkspace,
    body_pairs: Vec<(u32, u32)>,
    partner_start: Vec<u32>,
    partners: Vec<Box64>,
    searches: Vec<bool>,
    slots: Vec<Slot>,
    buckets: Vec<u32>,
    starts: Vec<u32>,
    sorted: Vec<Slot>,
    fill: Vec<u32>,
    /// The pairs found, before sorting into the list.
    raw: Vec<RawPair>,
}

impl std::fmt::Debug for GridBroadphase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GridBroadphase")
            .field("dim", &self.dim)
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

impl GridBroadphase {
    /// A modern broadphase in 2D or 3D.
    #[must_use]
    pub fn new(dim: Dim) -> Self {
        Self {
            dim,
            stats: GridStats::default(),
            validator: Validator::default(),
            boxes: Vec::new(),
            leaves: Vec::new(),
            leaf_cloud: Vec::new(),
            bvh: Bvh::new(),
            tree_clouds: Vec::new(),
            workspace: BvhWorkspace::default(),
            body_pairs: Vec::new(),
            partner_start: Vec::new(),
            partners: Vec::new(),
            searches: Vec::new(),
            slots: Vec::new(),
            buckets: Vec::new(),
            starts: Vec::new(),
            sorted: Vec::new(),
            fill: Vec::new(),
            raw: Vec::new(),
        }
    }

    /// What the last query looked at.
    #[must_use]
    pub fn stats(&self) -> GridStats {
        self.stats
    }

    /// Pairs of clouds (slice indices) whose inflated boxes overlap, sorted.
    fn overlapping_bodies(&mut self, d_t: Real) {
        // Half d_t on each box, and a relative hair for the rounding in a distance computed ≤ d_t.
        let pad = 0.5 * d_t * (1.0 + 1e-9);
        self.leaves.clear();
        self.leaf_cloud.clear();
        for (i, b) in self.boxes.iter().enumerate() {
            if b.min.x <= b.max.x {
                let b = b.inflated_safely(pad);
                let aabb = Aabb::new(
                    glam::Vec3::new(down(b.min.x), down(b.min.y), down(b.min.z)),
                    glam::Vec3::new(up(b.max.x), up(b.max.y), up(b.max.z)),
                );
                // Leaf ids must be 0..n: parry's builder assumes so for one or two leaves.
                self.leaves.push((self.leaves.len(), aabb));
                self.leaf_cloud.push(i as u32);
            }
        }
        self.body_pairs.clear();
        if self.leaves.len() < 2 {
            self.tree_clouds.clear();
            return;
        }
        if self.tree_clouds == self.leaf_cloud {
            // The same bodies as last query: move the leaves, refit, and let parry improve
            // the tree a little, instead of rebuilding it (a rebuild costs O(B log B)).
            for &(leaf, aabb) in &self.leaves {
                self.bvh.update_partially_if_present(aabb, leaf as u32, 0.0);
            }
            self.bvh.refit(&mut self.workspace);
            self.bvh.optimize_incremental(&mut self.workspace);
        } else {
            self.bvh = Bvh::from_iter(BvhBuildStrategy::Binned, self.leaves.iter().copied());
            self.tree_clouds.clone_from(&self.leaf_cloud);
        }
        let (pairs, cloud) = (&mut self.body_pairs, &self.leaf_cloud);
        self.bvh
            .traverse_bvtt_single_tree::<false>(&mut self.workspace, &mut |x, y| {
                let (x, y) = (cloud[x as usize], cloud[y as usize]);
                pairs.push((x.min(y), x.max(y)));
            });
        pairs.sort_unstable();
        pairs.dedup();
    }
}

/// Largest f32 not above `x`.
#[inline]
fn down(x: Real) -> f32 {
    let f = x as f32;
    if f as Real > x { f.next_down() } else { f }
}

/// Smallest f32 not below `x`.
#[inline]
fn up(x: Real) -> f32 {
    let f = x as f32;
    if (f as Real) < x { f.next_up() } else { f }
}

/// Bucket of a cell in a table of `mask + 1` (a power of two) buckets.
#[inline]
fn bucket(c: [i32; 3], mask: usize) -> usize {
    let k = (c[0] as u32 as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (c[1] as u32 as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ (c[2] as u32 as u64).wrapping_mul(0x1656_67B1_9E37_79F9);
    ((k ^ (k >> 29)).wrapping_mul(0xBF58_476D_1CE4_E5B9) >> 32) as usize & mask
}

impl Broadphase for GridBroadphase {
    fn dim(&self) -> Dim {
        self.dim
    }

    fn find_contacts(
        &mut self,
        clouds: &[PointCloud<'_>],
        d_t: Real,
    ) -> Result<CollisionList, CollideError> {
        let mut out = CollisionList::default();
        self.find_contacts_into(clouds, d_t, &mut out)?;
        Ok(out)
    }

    fn find_contacts_into(
        &mut self,
        clouds: &[PointCloud<'_>],
        d_t: Real,
        list: &mut CollisionList,
    ) -> Result<(), CollideError> {
        // The list's entries are refilled in place at the end (their pair buffers reused);
        // every early return empties it.
        let dim = self.dim;
        if let Err(e) = self.validator.validate(dim, clouds, d_t, &mut self.boxes) {
            list.contacts.clear();
            return Err(e);
        }
        self.stats = GridStats::default();
        self.overlapping_bodies(d_t);
        self.stats.body_pairs = self.body_pairs.len();
        if self.body_pairs.is_empty() {
            list.contacts.clear();
            return Ok(());
        }

        // Per cloud, its partners' boxes inflated by d_t (CSR): a point of the cloud outside all
        // of them has no point of another body within d_t.
        let reach = d_t * (1.0 + 1e-9);
        self.partner_start.clear();
        self.partner_start.resize(clouds.len() + 1, 0);
        for &(x, y) in &self.body_pairs {
            self.partner_start[x as usize + 1] += 1;
            self.partner_start[y as usize + 1] += 1;
        }
        for i in 0..clouds.len() {
            self.partner_start[i + 1] += self.partner_start[i];
        }
        self.partners.clear();
        self.partners.resize(
            *self.partner_start.last().unwrap_or(&0) as usize,
            Box64::EMPTY,
        );
        {
            let fill = &mut self.fill;
            fill.clear();
            fill.extend_from_slice(&self.partner_start[..clouds.len()]);
            for &(x, y) in &self.body_pairs {
                let (x, y) = (x as usize, y as usize);
                self.partners[fill[x] as usize] = self.boxes[y].inflated_safely(reach);
                fill[x] += 1;
                self.partners[fill[y] as usize] = self.boxes[x].inflated_safely(reach);
                fill[y] += 1;
            }
        }

        self.searches.clear();
        self.searches.resize(clouds.len(), false);
        for &(x, y) in &self.body_pairs {
            let (x, y) = (x as usize, y as usize);
            let lower = if clouds[x].body < clouds[y].body {
                x
            } else {
                y
            };
            self.searches[lower] = true;
        }

        self.slots.clear();
        let mut lo = Vector::splat(Real::INFINITY);
        let mut hi = Vector::splat(Real::NEG_INFINITY);
        for (i, cloud) in clouds.iter().enumerate() {
            let boxes =
                &self.partners[self.partner_start[i] as usize..self.partner_start[i + 1] as usize];
            if boxes.is_empty() {
                continue;
            }
            for (point, position) in cloud.active_points() {
                if boxes.iter().any(|b| b.contains(position)) {
                    lo = lo.min(position);
                    hi = hi.max(position);
                    self.slots.push(Slot {
                        body: cloud.body,
                        point,
                        position,
                        cell: [0; 3],
                        searches: self.searches[i],
                    });
                }
            }
        }
        self.stats.candidates = self.slots.len();
        if self.slots.is_empty() {
            list.contacts.clear();
            return Ok(());
        }

        let cell = d_t * (1.0 + CELL_MARGIN);
        let span = ((hi - lo) / cell).max_element();
        if span > MAX_GRID_SPAN {
            list.contacts.clear();
            return Err(CollideError::GridSpanTooLarge {
                cells: span,
                limit: MAX_GRID_SPAN,
            });
        }
        let axes = dim.count();
        let n = self.slots.len();
        let mask = (2 * n).next_power_of_two() - 1;
        self.buckets.clear();
        self.starts.clear();
        self.starts.resize(mask + 2, 0);
        for s in &mut self.slots {
            for a in 0..axes {
                // 0 ≤ quotient ≤ MAX_GRID_SPAN: the cast is exact.
                s.cell[a] = ((s.position[a] - lo[a]) / cell).floor() as i32;
            }
            let b = bucket(s.cell, mask);
            self.buckets.push(b as u32);
            self.starts[b + 1] += 1;
        }
        for b in 0..=mask {
            self.starts[b + 1] += self.starts[b];
        }
        self.sorted.clear();
        self.sorted.resize(
            n,
            Slot {
                body: 0,
                point: 0,
                position: Vector::ZERO,
                cell: [0; 3],
                searches: false,
            },
        );
        {
            let fill = &mut self.fill;
            fill.clear();
            fill.extend_from_slice(&self.starts[..=mask]);
            for (s, &b) in self.slots.iter().zip(&self.buckets) {
                self.sorted[fill[b as usize] as usize] = *s;
                fill[b as usize] += 1;
            }
        }

        let z_range = if dim == Dim::Three { -1..=1 } else { 0..=0 };
        let (sorted, starts) = (&self.sorted, &self.starts);
        // About a microsecond per point: below a few thousand, threads cost more than they save.
        let raw = &mut self.raw;
        gather_pairs_into(
            sorted,
            4096,
            |p: &Slot, out: &mut Vec<RawPair>| {
                if !p.searches {
                    return;
                }
                for dz in z_range.clone() {
                    for dy in -1..=1 {
                        for dx in -1..=1 {
                            let c = [p.cell[0] + dx, p.cell[1] + dy, p.cell[2] + dz];
                            let b = bucket(c, mask);
                            for q in &sorted[starts[b] as usize..starts[b + 1] as usize] {
                                // Each pair once: from the lower body's point.
                                if q.cell == c
                                    && q.body > p.body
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
            },
            raw,
        );
        list.refill(raw);
        Ok(())
    }
}
