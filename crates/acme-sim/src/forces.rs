//! Internal spring forces: the hot loop of every step.
//!
//! # Layout
//! Two passes, both over flat arrays, neither writing memory that another thread writes:
//! 1. **Per spring**, in spring order: the length (the one square root of the spring), then the
//!    scalar `s = f/len` (the force magnitude per unit of current length, classic
//!    extension rule and dashpot included) into a scratch array kept between steps. Each spring's
//!    square root and division happen once, not once per end. Without dashpots and without
//!    an affected mask (the common case), a block of 32 spring vectors is gathered first and the
//!    lengths and scales are then computed lane by lane with selects, which the compiler turns
//!    into packed square roots and divisions.
//! 2. **Per particle**, through the CSR spring table: `f_i = Σ s·(x_j − x_i)`, with the other end
//!    j of each table entry read from a neighbour table derived once from the spring table. The
//!    two ends of a spring get exactly opposite forces (IEEE subtraction is sign-symmetric), and
//!    each sum is written by one thread in a fixed order, so the result is bit-identical for any
//!    thread count.
//!
//! # Planar bodies
//! A 2D body lies in one plane z = const and has no depth neighbours (its stencil has none). Its
//! kernels read and write x and y only; since every z difference is exactly 0 there, this gives
//! bit for bit what the 3D kernels would give (a test compares them on a one-cell-thick slab),
//! without the third component's work.

use acme_core::Body;
use acme_shape::{Dim, Real, Vector};
use serde::{Deserialize, Serialize};

#[cfg(feature = "parallel")]
use rayon::prelude::*;

/// Work is split into chunks of this many particles or springs. Fixed chunks keep every
/// reduction (the energy sum) in the same order whatever the thread count, and below one chunk
/// the loop runs serially (rayon's overhead would dominate).
const CHUNK: usize = 4096;

/// How the internal springs behave in one force pass.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SpringLaw {
    /// The thesis's rule: `k/e²` while a spring is longer than its rest length.
    pub classic_extension: Option<Real>,
    /// Damping ratio of a dashpot on every spring.
    pub dashpot: Option<Real>,
}

/// Smallest and largest current spring length, largest spring constant in use, and the power
/// of the spring dashpots.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct SpringExtremes {
    pub d_min: Real,
    pub d_max: Real,
    pub k_max: Real,
    /// `−Σ c·ḋ²` over the springs (W, never positive): the dashpots' power at the velocities
    /// they were evaluated with.
    pub dashpot_power: Real,
}

impl SpringExtremes {
    pub const EMPTY: Self = Self {
        d_min: Real::INFINITY,
        d_max: 0.0,
        k_max: 0.0,
        dashpot_power: 0.0,
    };

    /// min / max are exact and order-free; the power is a sum, merged chunk by chunk in spring
    /// order (see `spring_forces_in`), so nothing depends on how the springs were split
    /// between threads.
    fn merge(self, o: Self) -> Self {
        Self {
            d_min: self.d_min.min(o.d_min),
            d_max: self.d_max.max(o.d_max),
            k_max: self.k_max.max(o.k_max),
            dashpot_power: self.dashpot_power + o.dashpot_power,
        }
    }

    #[inline(always)]
    fn add(&mut self, len: Real, k: Real) {
        self.d_min = self.d_min.min(len);
        self.d_max = self.d_max.max(len);
        self.k_max = self.k_max.max(k);
    }
}

/// Scratch memory of the force pass, kept per body between steps so that a step allocates
/// nothing, and the neighbour table derived from the body's spring table.
#[derive(Clone, Debug, Default)]
pub(crate) struct SpringScratch {
    /// `s = f/len` per spring (0 for a spring skipped or of zero length).
    scale: Vec<Real>,
    /// Per entry of the body's spring table, the particle at the other end of that spring: pass
    /// 2 then reads one `u32` in table order instead of looking up both ends of each spring.
    neighbours: Vec<u32>,
    /// The table `neighbours` was derived from.
    built_for: Option<TableKey>,
    /// Pass 1's result per chunk, merged in chunk order.
    chunks: Vec<SpringExtremes>,
    /// Per run of [`RUN`] particles, the smallest spring index their table entries name
    /// (`u32::MAX` for a run without springs).
    run_lo: Vec<u32>,
    /// Per run of [`RUN`] particles, one past the largest spring index the entries of this run
    /// and of every run before it name: once pass 1 has done the springs below it, pass 2 can
    /// sum the run's forces.
    run_hi: Vec<u32>,
}

/// Identifies a spring table and the spring ends it indexes: their buffers' addresses and
/// lengths. Any rebuild of the table ([`Body::rebuild_spring_table`], which every change of the
/// springs must be followed by) allocates a new buffer while the old one is alive, so the key
/// changes; [`SpringScratch::invalidate`] covers edits made between steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct TableKey {
    entries: (usize, usize),
    offsets: (usize, usize),
    ends: (usize, usize),
}

impl TableKey {
    fn of(body: &Body) -> Self {
        let t = &body.spring_table;
        let e = &body.springs.ends;
        Self {
            entries: (t.springs.as_ptr() as usize, t.springs.len()),
            offsets: (t.offsets.as_ptr() as usize, t.offsets.len()),
            ends: (e.as_ptr() as usize, e.len()),
        }
    }
}

impl SpringScratch {
    /// Forgets the neighbour table (after the scene was edited from outside).
    pub(crate) fn invalidate(&mut self) {
        self.built_for = None;
    }

    /// Rebuilds the neighbour table when `body`'s spring table changed.
    fn refresh_neighbours(&mut self, body: &Body) {
        let key = TableKey::of(body);
        if self.built_for != Some(key) {
            let table = &body.spring_table;
            let ends = &body.springs.ends;
            self.neighbours.clear();
            self.neighbours.reserve(table.springs.len());
            for i in 0..table.particle_count() {
                self.neighbours.extend(table.of(i as u32).iter().map(|&sp| {
                    let [a, b] = ends[sp as usize];
                    // The other end, without a branch.
                    a ^ b ^ i as u32
                }));
            }
            self.run_lo.clear();
            self.run_hi.clear();
            let mut hi = 0;
            for first in (0..table.particle_count()).step_by(RUN) {
                let last = (first + RUN).min(table.particle_count());
                let entries = table.offsets[first] as usize..table.offsets[last] as usize;
                let springs = &table.springs[entries];
                self.run_lo
                    .push(springs.iter().copied().min().unwrap_or(u32::MAX));
                hi = springs.iter().map(|&sp| sp + 1).fold(hi, u32::max);
                self.run_hi.push(hi);
            }
            self.built_for = Some(key);
        }
        #[cfg(debug_assertions)]
        self.check_neighbours(body);
    }

    /// Debug builds re-derive a sixteenth of the table on every pass (a different sixteenth each
    /// time), so a table changed without a rebuild shows up within 16 steps of any test.
    #[cfg(debug_assertions)]
    fn check_neighbours(&self, body: &Body) {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static ROUND: AtomicUsize = AtomicUsize::new(0);
        let round = ROUND.fetch_add(1, Ordering::Relaxed) % 16;
        let table = &body.spring_table;
        for i in (round..table.particle_count()).step_by(16) {
            let start = table.offsets[i] as usize;
            for (e, &sp) in table.of(i as u32).iter().enumerate() {
                let [a, b] = body.springs.ends[sp as usize];
                assert_eq!(
                    self.neighbours[start + e],
                    a ^ b ^ i as u32,
                    "the spring table changed without Body::rebuild_spring_table"
                );
            }
        }
    }
}

/// `b − a`, with z exactly 0 for a planar body.
#[inline(always)]
fn diff<const PLANAR: bool>(a: Vector, b: Vector) -> Vector {
    if PLANAR {
        Vector::new(b.x - a.x, b.y - a.y, 0.0)
    } else {
        b - a
    }
}

#[inline(always)]
fn dot<const PLANAR: bool>(a: Vector, b: Vector) -> Real {
    if PLANAR {
        a.x * b.x + a.y * b.y
    } else {
        a.x * b.x + a.y * b.y + a.z * b.z
    }
}

/// Pass 1 for springs `first..first + out.len()`: writes `s` per spring, returns the extremes.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn spring_scales<const PLANAR: bool>(
    body: &Body,
    velocity: &[Vector],
    law: SpringLaw,
    affected: Option<&[bool]>,
    first: usize,
    out: &mut [Real],
) -> SpringExtremes {
    let pos = &body.particles.position;
    let mass = &body.particles.mass;
    let s = &body.springs;
    let range = first..first + out.len();
    let mut ext = SpringExtremes::EMPTY;
    for (((slot, &[a, b]), &rest), &k0) in out
        .iter_mut()
        .zip(&s.ends[range.clone()])
        .zip(&s.rest_length[range.clone()])
        .zip(&s.stiffness[range])
    {
        let (a, b) = (a as usize, b as usize);
        if affected.is_some_and(|m| !(m[a] || m[b])) {
            *slot = 0.0;
            continue;
        }
        let d = diff::<PLANAR>(pos[a], pos[b]);
        let len = dot::<PLANAR>(d, d).sqrt();
        let mut k = k0;
        if let Some(e) = law.classic_extension
            && len > rest
        {
            k /= e * e;
        }
        ext.add(len, k);
        *slot = if len > 0.0 {
            let mut mag = k * (len - rest);
            if let Some(zeta) = law.dashpot {
                // c = 2ζ·√(k·m/2): the reduced mass of two equal particles.
                let m = 0.5 * (mass[a] + mass[b]);
                let c = 2.0 * zeta * (k0 * 0.5 * m).sqrt();
                let rate = dot::<PLANAR>(velocity[b] - velocity[a], d) / len;
                mag += c * rate;
                ext.dashpot_power -= c * rate * rate;
            }
            mag / len
        } else {
            0.0
        };
    }
    ext
}

/// Springs per block of the fast pass 1: gathered first, then computed lane by lane on
/// fixed-size arrays so that the square roots and divisions run as packed SIMD instructions.
const BLOCK: usize = 32;

/// Pass 1 without dashpots and without an affected mask, bit for bit the result of
/// [`spring_scales`]: the spring vectors of a block are gathered, then each lane computes
/// `len`, the (classic) spring constant and `s` with selects instead of branches.
#[inline(always)]
fn spring_scales_fast<const PLANAR: bool, const CLASSIC: bool>(
    body: &Body,
    e2: Real,
    first: usize,
    out: &mut [Real],
) -> SpringExtremes {
    let pos = &body.particles.position;
    let s = &body.springs;
    let range = first..first + out.len();
    let mut lo = [Real::INFINITY; BLOCK];
    let mut hi = [0.0; BLOCK];
    let mut k_hi = [0.0; BLOCK];
    #[inline(always)]
    fn lane<const CLASSIC: bool>(
        len2: Real,
        rest: Real,
        k0: Real,
        e2: Real,
        lo: &mut Real,
        hi: &mut Real,
        k_hi: &mut Real,
    ) -> Real {
        let len = len2.sqrt();
        let k = if CLASSIC && len > rest { k0 / e2 } else { k0 };
        *lo = lo.min(len);
        *hi = hi.max(len);
        *k_hi = k_hi.max(k);
        let scale = k * (len - rest) / len;
        if len > 0.0 { scale } else { 0.0 }
    }
    for (((o, ends), rest), k) in out
        .chunks_mut(BLOCK)
        .zip(s.ends[range.clone()].chunks(BLOCK))
        .zip(s.rest_length[range.clone()].chunks(BLOCK))
        .zip(s.stiffness[range].chunks(BLOCK))
    {
        let mut len2 = [0.0; BLOCK];
        for (l2, &[a, b]) in len2.iter_mut().zip(ends) {
            let d = diff::<PLANAR>(pos[a as usize], pos[b as usize]);
            *l2 = dot::<PLANAR>(d, d);
        }
        if let (Ok(o), Ok(rest), Ok(k)) = (
            <&mut [Real; BLOCK]>::try_from(&mut *o),
            <&[Real; BLOCK]>::try_from(rest),
            <&[Real; BLOCK]>::try_from(k),
        ) {
            for t in 0..BLOCK {
                o[t] = lane::<CLASSIC>(
                    len2[t],
                    rest[t],
                    k[t],
                    e2,
                    &mut lo[t],
                    &mut hi[t],
                    &mut k_hi[t],
                );
            }
        } else {
            for t in 0..o.len() {
                o[t] = lane::<CLASSIC>(
                    len2[t],
                    rest[t],
                    k[t],
                    e2,
                    &mut lo[t],
                    &mut hi[t],
                    &mut k_hi[t],
                );
            }
        }
    }
    SpringExtremes {
        d_min: lo.iter().copied().fold(Real::INFINITY, Real::min),
        d_max: hi.iter().copied().fold(0.0, Real::max),
        k_max: k_hi.iter().copied().fold(0.0, Real::max),
        dashpot_power: 0.0,
    }
}

/// Pass 2 for particles `first..first + out.len()`: `f_i = Σ s·(x_j − x_i)`;
/// `scale` holds the scales of springs `scale_first..`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn gather<const PLANAR: bool>(
    body: &Body,
    neighbours: &[u32],
    scale: &[Real],
    scale_first: usize,
    affected: Option<&[bool]>,
    first: usize,
    out: &mut [Vector],
) {
    let pos = &body.particles.position;
    let table = &body.spring_table;
    for (n, f) in out.iter_mut().enumerate() {
        let i = first + n;
        if affected.is_some_and(|m| !m[i]) {
            *f = Vector::ZERO;
            continue;
        }
        let entries = table.offsets[i] as usize..table.offsets[i + 1] as usize;
        let pairs = table.springs[entries.clone()]
            .iter()
            .zip(&neighbours[entries]);
        let xi = pos[i];
        *f = if PLANAR {
            // The same x and y sums as below, without a z lane of zeros.
            let (mut fx, mut fy) = (0.0, 0.0);
            for (&sp, &j) in pairs {
                let (xj, s) = (pos[j as usize], scale[sp as usize - scale_first]);
                fx += (xj.x - xi.x) * s;
                fy += (xj.y - xi.y) * s;
            }
            Vector::new(fx, fy, 0.0)
        } else {
            let mut sum = Vector::ZERO;
            for (&sp, &j) in pairs {
                sum += (pos[j as usize] - xi) * scale[sp as usize - scale_first];
            }
            sum
        };
    }
}

/// Particles per run of the interleaved passes: pass 1 does the springs a run needs, then
/// pass 2 sums the run's forces while those scales and positions are still in cache.
const RUN: usize = 2048;

/// Both passes of the common case (no dashpot, no affected mask) interleaved run by run, where
/// the spring order allows it: the springs of the lattice builder are ordered by their first
/// particle, so a run's forces need only the springs of the runs before it and its own. Each
/// thread takes one contiguous block of runs and does the springs its block names into its own
/// part of the scratch; a spring named by two blocks is done by both (the same value: the
/// springs at a block boundary, about one lattice plane of them). The forces are those of the
/// two separate passes bit for bit (the same scale per spring, the same sums in the same
/// order), for any thread count. `None` (nothing written) when the blocks would redo more than
/// a quarter of the springs: the caller then runs the passes one after the other.
fn interleaved<const PLANAR: bool, const CLASSIC: bool>(
    body: &Body,
    e2: Real,
    scratch: &mut SpringScratch,
    out: &mut [Vector],
) -> Option<SpringExtremes> {
    let runs = scratch.run_hi.len();
    if runs == 0 {
        out.iter_mut().for_each(|f| *f = Vector::ZERO);
        return Some(SpringExtremes::EMPTY);
    }
    #[cfg(feature = "parallel")]
    let threads = if out.len() > CHUNK {
        rayon::current_num_threads().max(1)
    } else {
        1
    };
    #[cfg(not(feature = "parallel"))]
    let threads = 1;
    let per_block = runs.div_ceil(threads);
    let blocks = runs.div_ceil(per_block);
    let SpringScratch {
        scale,
        neighbours,
        run_lo,
        run_hi,
        ..
    } = scratch;
    let (neighbours, run_lo, run_hi) = (&neighbours[..], &run_lo[..], &run_hi[..]);
    // Each block's spring range: from the smallest spring its runs name to its last run's
    // prefix maximum.
    let range = |b: usize| {
        let first = b * per_block;
        let last = (first + per_block).min(runs) - 1;
        let lo = run_lo[first..=last]
            .iter()
            .copied()
            .min()
            .unwrap_or(u32::MAX);
        let hi = run_hi[last];
        (lo.min(hi) as usize, hi as usize)
    };
    let total: usize = (0..blocks).map(|b| range(b).1 - range(b).0).sum();
    if total > body.springs.len() + body.springs.len() / 4 {
        return None;
    }
    if scale.len() < total {
        scale.resize(total, 0.0);
    }
    // The work of one block: its springs' scales into `seg` (springs `lo..hi`), its particles'
    // forces into `forces`.
    let block = |b: usize, seg: &mut [Real], forces: &mut [Vector]| {
        let (lo, hi) = range(b);
        let first_run = b * per_block;
        let mut ext = SpringExtremes::EMPTY;
        let mut done = lo;
        for (r, f) in forces.chunks_mut(RUN).enumerate() {
            let need = (run_hi[first_run + r] as usize).min(hi);
            if need > done {
                ext = ext.merge(spring_scales_fast::<PLANAR, CLASSIC>(
                    body,
                    e2,
                    done,
                    &mut seg[done - lo..need - lo],
                ));
                done = need;
            }
            gather::<PLANAR>(body, neighbours, seg, lo, None, (first_run + r) * RUN, f);
        }
        ext
    };
    Some(blocks_of(
        &block,
        &range,
        0..blocks,
        per_block * RUN,
        scale,
        out,
    ))
}

/// Runs `block` on blocks `blocks`, halving the range on rayon until one block is left: each
/// gets its own segment of `scale` (as long as its spring range) and of `out` (`particles` per
/// block). No allocation; the extremes are merged by min / max only, so the order is free.
fn blocks_of<B, R>(
    block: &B,
    range: &R,
    blocks: std::ops::Range<usize>,
    particles: usize,
    scale: &mut [Real],
    out: &mut [Vector],
) -> SpringExtremes
where
    B: Fn(usize, &mut [Real], &mut [Vector]) -> SpringExtremes + Sync,
    R: Fn(usize) -> (usize, usize) + Sync,
{
    if blocks.len() == 1 {
        let (lo, hi) = range(blocks.start);
        return block(blocks.start, &mut scale[..hi - lo], out);
    }
    let mid = blocks.start + blocks.len() / 2;
    let springs: usize = (blocks.start..mid).map(|b| range(b).1 - range(b).0).sum();
    let (s0, s1) = scale.split_at_mut(springs);
    let (f0, f1) = out.split_at_mut(((mid - blocks.start) * particles).min(out.len()));
    let (left, right) = (blocks.start..mid, mid..blocks.end);
    #[cfg(feature = "parallel")]
    let (a, b) = rayon::join(
        || blocks_of(block, range, left, particles, s0, f0),
        || blocks_of(block, range, right, particles, s1, f1),
    );
    #[cfg(not(feature = "parallel"))]
    let (a, b) = (
        blocks_of(block, range, left, particles, s0, f0),
        blocks_of(block, range, right, particles, s1, f1),
    );
    a.merge(b)
}

fn spring_forces_in<const PLANAR: bool>(
    body: &Body,
    velocity: &[Vector],
    law: SpringLaw,
    affected: Option<&[bool]>,
    scratch: &mut SpringScratch,
    out: &mut [Vector],
) -> SpringExtremes {
    let fast = affected.is_none() && law.dashpot.is_none();
    let e2 = law.classic_extension.map_or(1.0, |e| e * e);
    if fast {
        scratch.refresh_neighbours(body);
        let done = match law.classic_extension {
            None => interleaved::<PLANAR, false>(body, e2, scratch, out),
            Some(_) => interleaved::<PLANAR, true>(body, e2, scratch, out),
        };
        if let Some(ext) = done {
            return ext;
        }
    }
    let scale = &mut scratch.scale;
    scale.resize(body.springs.len(), 0.0);
    let pass1 = |(c, chunk): (usize, &mut [Real])| match (fast, law.classic_extension) {
        (true, None) => spring_scales_fast::<PLANAR, false>(body, e2, c * CHUNK, chunk),
        (true, Some(_)) => spring_scales_fast::<PLANAR, true>(body, e2, c * CHUNK, chunk),
        (false, _) => spring_scales::<PLANAR>(body, velocity, law, affected, c * CHUNK, chunk),
    };
    let chunks = &mut scratch.chunks;
    #[cfg(feature = "parallel")]
    if scale.len() > CHUNK {
        scale
            .par_chunks_mut(CHUNK)
            .enumerate()
            .map(pass1)
            .collect_into_vec(chunks);
    } else {
        chunks.clear();
        chunks.extend(scale.chunks_mut(CHUNK).enumerate().map(pass1));
    }
    #[cfg(not(feature = "parallel"))]
    {
        chunks.clear();
        chunks.extend(scale.chunks_mut(CHUNK).enumerate().map(pass1));
    }
    let ext = chunks
        .iter()
        .fold(SpringExtremes::EMPTY, |a, b| a.merge(*b));

    scratch.refresh_neighbours(body);
    let (scale, neighbours) = (&scratch.scale[..], &scratch.neighbours[..]);
    let pass2 = |(c, chunk): (usize, &mut [Vector])| {
        gather::<PLANAR>(body, neighbours, scale, 0, affected, c * CHUNK, chunk)
    };
    #[cfg(feature = "parallel")]
    if out.len() > CHUNK {
        out.par_chunks_mut(CHUNK).enumerate().for_each(pass2);
        return ext;
    }
    out.chunks_mut(CHUNK).enumerate().for_each(pass2);
    ext
}

/// Writes each particle's spring force into `out` (overwriting it) and returns the extremes.
/// With `affected`, particles not marked skip evaluation and get zero force (the classic
/// affected front); a spring is evaluated when either of its ends is affected.
pub(crate) fn spring_forces(
    body: &Body,
    velocity: &[Vector],
    law: SpringLaw,
    affected: Option<&[bool]>,
    scratch: &mut SpringScratch,
    out: &mut [Vector],
) -> SpringExtremes {
    match body.dim {
        Dim::Two => spring_forces_in::<true>(body, velocity, law, affected, scratch, out),
        Dim::Three => spring_forces_in::<false>(body, velocity, law, affected, scratch, out),
    }
}

/// Elastic energy of springs `first..first + len`: blocks of springs gathered as in pass 1,
/// summed in per-lane partial sums (so that the square roots vectorise), the lanes added in a
/// fixed order.
fn energy_of<const PLANAR: bool, const CLASSIC: bool>(
    body: &Body,
    e2: Real,
    first: usize,
    len: usize,
) -> f64 {
    let p = &body.particles.position;
    let s = &body.springs;
    let range = first..first + len;
    let mut acc = [0.0; BLOCK];
    for ((ends, rest), k) in s.ends[range.clone()]
        .chunks(BLOCK)
        .zip(s.rest_length[range.clone()].chunks(BLOCK))
        .zip(s.stiffness[range].chunks(BLOCK))
    {
        let mut len2 = [0.0; BLOCK];
        for (l2, &[a, b]) in len2.iter_mut().zip(ends) {
            let d = diff::<PLANAR>(p[a as usize], p[b as usize]);
            *l2 = dot::<PLANAR>(d, d);
        }
        for t in 0..ends.len() {
            let len = len2[t].sqrt();
            let k = if CLASSIC && len > rest[t] {
                k[t] / e2
            } else {
                k[t]
            };
            acc[t] += 0.5 * k * (len - rest[t]) * (len - rest[t]);
        }
    }
    acc.iter().sum()
}

/// Elastic energy of a body's springs (the classic rule's energy uses `k/e²` in extension:
/// the bilinear spring is conservative, with this potential). Summed in fixed chunks in a
/// fixed order: the same value for any thread count.
pub(crate) fn spring_energy(body: &Body, classic_extension: Option<Real>) -> f64 {
    let n = body.springs.len();
    let chunk = |c: usize| {
        let first = c * CHUNK;
        let len = CHUNK.min(n - first);
        let e2 = classic_extension.map_or(1.0, |e| e * e);
        match (body.dim, classic_extension.is_some()) {
            (Dim::Two, false) => energy_of::<true, false>(body, e2, first, len),
            (Dim::Two, true) => energy_of::<true, true>(body, e2, first, len),
            (Dim::Three, false) => energy_of::<false, false>(body, e2, first, len),
            (Dim::Three, true) => energy_of::<false, true>(body, e2, first, len),
        }
    };
    let chunks = n.div_ceil(CHUNK);
    #[cfg(feature = "parallel")]
    if chunks > 1 {
        let parts: Vec<f64> = (0..chunks).into_par_iter().map(chunk).collect();
        return parts.iter().sum();
    }
    (0..chunks).map(chunk).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use acme_core::statics::block_grid;
    use acme_core::{LatticeOptions, Material, Stencil};

    fn block(dim: Dim, cells: [usize; 3], stencil: Stencil) -> Body {
        let grid = block_grid(dim, cells, 0.01);
        let material = Material::builder("m")
            .density(1000.0)
            .young_modulus(1e6)
            .build()
            .unwrap();
        let options = LatticeOptions {
            stencil,
            ..LatticeOptions::modern()
        };
        Body::from_grid(&grid, &material, &options).unwrap()
    }

    /// A deterministic, smooth-ish disturbance of positions and velocities (z kept 0 in 2D).
    fn disturb(body: &mut Body) {
        let planar = body.dim == Dim::Two;
        let l = body.cell_size;
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for (x, v) in body
            .particles
            .position
            .iter_mut()
            .zip(body.particles.velocity.iter_mut())
        {
            let z = if planar { 0.0 } else { 1.0 };
            *x += Vector::new(next(), next(), z * next()) * (0.1 * l);
            *v = Vector::new(next(), next(), z * next());
        }
    }

    /// The naive oracle: every spring once, its force added to both ends.
    fn scatter_oracle(body: &Body, velocity: &[Vector], law: SpringLaw) -> Vec<Vector> {
        let p = &body.particles;
        let s = &body.springs;
        let mut f = vec![Vector::ZERO; p.len()];
        for (sp, &[a, b]) in s.ends.iter().enumerate() {
            let (a, b) = (a as usize, b as usize);
            let d = p.position[b] - p.position[a];
            let len = d.length();
            let n = d / len;
            let rest = s.rest_length[sp];
            let k = match law.classic_extension {
                Some(e) if len > rest => s.stiffness[sp] / (e * e),
                _ => s.stiffness[sp],
            };
            let mut mag = k * (len - rest);
            if let Some(zeta) = law.dashpot {
                let m = 0.5 * (p.mass[a] + p.mass[b]);
                let c = 2.0 * zeta * (s.stiffness[sp] * 0.5 * m).sqrt();
                mag += c * (velocity[b] - velocity[a]).dot(n);
            }
            f[a] += n * mag;
            f[b] -= n * mag;
        }
        f
    }

    fn laws() -> [SpringLaw; 3] {
        [
            SpringLaw {
                classic_extension: None,
                dashpot: None,
            },
            SpringLaw {
                classic_extension: Some(0.7),
                dashpot: None,
            },
            SpringLaw {
                classic_extension: None,
                dashpot: Some(0.3),
            },
        ]
    }

    #[test]
    fn two_passes_match_the_per_spring_oracle() {
        // More than one chunk of springs and of particles, so the chunked paths run.
        for (dim, cells) in [(Dim::Three, [17, 17, 17]), (Dim::Two, [70, 70, 1])] {
            let mut body = block(dim, cells, Stencil::FaceDiagonal);
            disturb(&mut body);
            let v = body.particles.velocity.clone();
            for law in laws() {
                let mut out = vec![Vector::ZERO; body.particle_count()];
                let mut scratch = SpringScratch::default();
                let ext = spring_forces(&body, &v, law, None, &mut scratch, &mut out);
                let oracle = scatter_oracle(&body, &v, law);
                // Forces are O(k·0.1·l) = O(40) N per spring; the two sums differ only by
                // round-off (a few ulps of each term).
                let scale = body.springs.stiffness[0] * body.cell_size;
                for (i, (a, b)) in out.iter().zip(&oracle).enumerate() {
                    assert!(
                        (*a - *b).length() < 1e-12 * scale,
                        "{dim:?} {law:?} particle {i}: {a} vs {b}"
                    );
                }
                // Extremes over all springs.
                let lens: Vec<Real> = body
                    .springs
                    .ends
                    .iter()
                    .map(|&[a, b]| {
                        (body.particles.position[b as usize] - body.particles.position[a as usize])
                            .length()
                    })
                    .collect();
                let min = lens.iter().copied().fold(Real::INFINITY, Real::min);
                let max = lens.iter().copied().fold(0.0, Real::max);
                assert_eq!(ext.d_min, min);
                assert_eq!(ext.d_max, max);
            }
        }
    }

    #[test]
    fn momentum_is_kept_exactly_per_spring() {
        // Both ends get exactly opposite forces, so with one spring per particle pair the
        // total is zero up to the round-off of the per-particle sums only.
        let mut body = block(Dim::Three, [6, 5, 4], Stencil::BodyDiagonal);
        disturb(&mut body);
        let v = body.particles.velocity.clone();
        let mut out = vec![Vector::ZERO; body.particle_count()];
        let law = laws()[0];
        spring_forces(
            &body,
            &v,
            law,
            None,
            &mut SpringScratch::default(),
            &mut out,
        );
        let total: Vector = out.iter().copied().sum();
        let largest = out.iter().map(|f| f.length()).fold(0.0, Real::max);
        assert!(
            total.length() < 1e-12 * largest * out.len() as Real,
            "{total}"
        );
    }

    #[test]
    fn planar_kernel_equals_the_spatial_one_on_a_slab() {
        // A 2D body and a one-cell-thick 3D slab with the axis stencil have the same particles,
        // springs, masses and constants; the planar kernel must give the slab's forces bit for
        // bit in x and y.
        let mut flat = block(Dim::Two, [40, 30, 1], Stencil::Axis);
        let mut slab = block(Dim::Three, [40, 30, 1], Stencil::Axis);
        assert_eq!(flat.springs.ends, slab.springs.ends);
        assert_eq!(flat.springs.stiffness, slab.springs.stiffness);
        disturb(&mut flat);
        slab.particles.position = flat
            .particles
            .position
            .iter()
            .map(|x| Vector::new(x.x, x.y, slab.particles.position[0].z))
            .collect();
        slab.particles.velocity = flat.particles.velocity.clone();
        for law in laws() {
            let n = flat.particle_count();
            let (mut f2, mut f3) = (vec![Vector::ZERO; n], vec![Vector::ZERO; n]);
            let v = flat.particles.velocity.clone();
            let e2 = spring_forces(&flat, &v, law, None, &mut SpringScratch::default(), &mut f2);
            let e3 = spring_forces(&slab, &v, law, None, &mut SpringScratch::default(), &mut f3);
            assert_eq!(e2, e3);
            for (a, b) in f2.iter().zip(&f3) {
                assert_eq!(
                    (a.x.to_bits(), a.y.to_bits()),
                    (b.x.to_bits(), b.y.to_bits())
                );
                assert_eq!(a.z, 0.0);
                assert_eq!(b.z, 0.0);
            }
            assert_eq!(
                spring_energy(&flat, law.classic_extension).to_bits(),
                spring_energy(&slab, law.classic_extension).to_bits()
            );
        }
    }

    #[test]
    fn unaffected_particles_get_no_force_and_their_springs_are_skipped() {
        let mut body = block(Dim::Two, [8, 8, 1], Stencil::FaceDiagonal);
        disturb(&mut body);
        let v = body.particles.velocity.clone();
        let mut affected = vec![false; body.particle_count()];
        affected[0] = true;
        let mut out = vec![Vector::splat(1.0); body.particle_count()];
        let law = laws()[0];
        let mut scratch = SpringScratch::default();
        spring_forces(&body, &v, law, Some(&affected), &mut scratch, &mut out);
        let mut all = vec![Vector::ZERO; body.particle_count()];
        spring_forces(&body, &v, law, None, &mut scratch, &mut all);
        assert_eq!(out[0], all[0]);
        assert!(out[1..].iter().all(|f| *f == Vector::ZERO));
    }

    #[test]
    fn fast_and_general_pass_agree_bit_for_bit() {
        // An all-true affected mask takes the general per-spring loop; no mask the blocked one.
        for dim in [Dim::Two, Dim::Three] {
            let cells = if dim == Dim::Two {
                [23, 19, 1]
            } else {
                [9, 8, 7]
            };
            let mut body = block(dim, cells, Stencil::FaceDiagonal);
            disturb(&mut body);
            let v = body.particles.velocity.clone();
            let all = vec![true; body.particle_count()];
            for law in &laws()[..2] {
                let n = body.particle_count();
                let (mut f1, mut f2) = (vec![Vector::ZERO; n], vec![Vector::ZERO; n]);
                let mut scratch = SpringScratch::default();
                let e1 = spring_forces(&body, &v, *law, None, &mut scratch, &mut f1);
                let e2 = spring_forces(&body, &v, *law, Some(&all), &mut scratch, &mut f2);
                assert_eq!(e1, e2);
                assert!(
                    f1.iter()
                        .zip(&f2)
                        .all(|(a, b)| a.to_array().map(f64::to_bits)
                            == b.to_array().map(f64::to_bits))
                );
            }
        }
    }

    #[cfg(feature = "parallel")]
    #[test]
    fn interleaved_passes_equal_the_separate_ones_for_any_split() {
        // Several runs of particles, in pools of 1 to 3 threads; then the same springs in
        // reverse order (every block then names nearly every spring: the separate passes run).
        let mut body = block(Dim::Three, [19, 17, 16], Stencil::FaceDiagonal);
        assert!(body.particle_count() > 2 * RUN);
        disturb(&mut body);
        let mut reversed = body.clone();
        reversed.springs.ends.reverse();
        reversed.springs.rest_length.reverse();
        reversed.springs.stiffness.reverse();
        reversed.rebuild_spring_table().unwrap();
        let v = body.particles.velocity.clone();
        let all = vec![true; body.particle_count()];
        for b in [&body, &reversed] {
            for law in &laws()[..2] {
                let n = b.particle_count();
                let mut general = vec![Vector::ZERO; n];
                let mut scratch = SpringScratch::default();
                let e0 = spring_forces(b, &v, *law, Some(&all), &mut scratch, &mut general);
                for threads in 1..=3 {
                    let pool = rayon::ThreadPoolBuilder::new()
                        .num_threads(threads)
                        .build()
                        .unwrap();
                    let mut fused = vec![Vector::ZERO; n];
                    let e1 =
                        pool.install(|| spring_forces(b, &v, *law, None, &mut scratch, &mut fused));
                    assert_eq!(e0, e1, "{threads} threads");
                    assert!(
                        general
                            .iter()
                            .zip(&fused)
                            .all(|(a, b)| a.to_array().map(f64::to_bits)
                                == b.to_array().map(f64::to_bits)),
                        "{threads} threads"
                    );
                }
            }
        }
    }

    #[test]
    fn neighbour_table_follows_a_rebuilt_spring_table() {
        let mut body = block(Dim::Three, [6, 6, 6], Stencil::FaceDiagonal);
        disturb(&mut body);
        let v = body.particles.velocity.clone();
        let law = laws()[0];
        let mut scratch = SpringScratch::default();
        let mut out = vec![Vector::ZERO; body.particle_count()];
        spring_forces(&body, &v, law, None, &mut scratch, &mut out);
        // A fracture removes springs and rebuilds the table: the next pass must see it.
        let broken: Vec<u32> = (0..body.spring_count() as u32).step_by(3).collect();
        body.remove_springs(&broken).unwrap();
        spring_forces(&body, &v, law, None, &mut scratch, &mut out);
        let oracle = scatter_oracle(&body, &v, law);
        let scale = body.springs.stiffness[0] * body.cell_size;
        for (a, b) in out.iter().zip(&oracle) {
            assert!((*a - *b).length() < 1e-12 * scale, "{a} vs {b}");
        }
    }

    #[test]
    fn energy_of_a_stretched_spring() {
        // Two particles l apart, pulled to 1.1·l: E = ½·k·(0.1·l)² (the axis stencil in 2D).
        let mut body = block(Dim::Two, [2, 1, 1], Stencil::Axis);
        body.particles.position[1].x += 0.1 * body.cell_size;
        let k = body.springs.stiffness[0];
        let expected = 0.5 * k * (0.1 * body.cell_size).powi(2);
        let e = spring_energy(&body, None);
        assert!((e / expected - 1.0).abs() < 1e-9, "{e} vs {expected}");
        // The classic rule in extension: k/e².
        let e_classic = spring_energy(&body, Some(0.5));
        assert!((e_classic / (4.0 * expected) - 1.0).abs() < 1e-9);
    }
}
