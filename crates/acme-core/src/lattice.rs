//! Springs of a lattice: the stencil's neighbours that exist, with their constants and the
//! surface correction.

use acme_shape::{Dim, Real};

use crate::particles::{SiteIndex, add};
use crate::{SpringConstants, Springs, SurfaceFactors};

/// Particle counts from which the springs are built in parallel (below it the thread
/// hand-off costs more than it saves).
#[cfg(feature = "parallel")]
const PARALLEL_FROM: usize = 32_768;
/// Particles per parallel work item; fixed, so the output order never depends on threads.
#[cfg(feature = "parallel")]
const CHUNK: usize = 4096;

/// Bit of the axis-neighbour mask for the neighbour at `sign` (+1 / −1) along `axis`.
#[inline]
pub(crate) fn neighbour_bit(axis: usize, sign: i32) -> u8 {
    1 << (2 * axis + usize::from(sign < 0))
}

/// The axis-neighbour masks of the particles at `sites`.
pub(crate) fn neighbour_masks(sites: &[[i32; 3]], dim: Dim, index: &SiteIndex) -> Vec<u8> {
    sites
        .iter()
        .map(|&s| {
            let mut mask = 0;
            for axis in 0..dim.count() {
                for sign in [1, -1] {
                    let mut e = [0; 3];
                    e[axis] = sign;
                    if index.contains(add(s, e)) {
                        mask |= neighbour_bit(axis, sign);
                    }
                }
            }
            mask
        })
        .collect()
}

/// How many free boundary planes a spring along site offset `o` lies in, and across how many
/// distinct axes, from its ends' axis-neighbour masks: it lies in the plane with outward axis
/// ±m (m perpendicular to it) when neither end has a neighbour site at ±m.
#[inline]
pub(crate) fn boundary_planes(o: [i32; 3], mask_p: u8, mask_q: u8, dim: Dim) -> (u32, u32) {
    let either = mask_p | mask_q;
    let mut planes = 0;
    let mut axes = 0;
    for (m, &along) in o.iter().enumerate().take(dim.count()) {
        if along != 0 {
            continue;
        }
        let plus = u32::from(either & neighbour_bit(m, 1) == 0);
        let minus = u32::from(either & neighbour_bit(m, -1) == 0);
        planes += plus + minus;
        axes += u32::from(plus + minus > 0);
    }
    (planes, axes)
}

/// The particles of a grid: where each sits and who its neighbours are.
pub(crate) struct GridLattice {
    pub dims: [usize; 3],
    /// Site of every particle (its cell's coordinates).
    pub sites: Vec<[i32; 3]>,
    /// Particle of every cell, `u32::MAX` for none.
    pub particle_of: Vec<u32>,
    /// Axis-neighbour mask of every particle.
    pub masks: Vec<u8>,
}

impl GridLattice {
    #[inline]
    fn particle_at(&self, s: [i32; 3]) -> Option<u32> {
        let [nx, ny, nz] = self.dims;
        let (i, j, k) = (s[0] as usize, s[1] as usize, s[2] as usize);
        // Negative coordinates wrap to huge values and fail the bounds test.
        if i >= nx || j >= ny || k >= nz {
            return None;
        }
        let p = self.particle_of[i + nx * (j + ny * k)];
        (p != u32::MAX).then_some(p)
    }

    pub(crate) fn new(dims: [usize; 3], dim: Dim, filled: impl Iterator<Item = usize>) -> Self {
        let [nx, ny, _] = dims;
        let mut particle_of = vec![u32::MAX; dims[0] * dims[1] * dims[2]];
        let mut sites = Vec::new();
        for (p, n) in filled.enumerate() {
            particle_of[n] = p as u32;
            sites.push([
                (n % nx) as i32,
                ((n / nx) % ny) as i32,
                (n / (nx * ny)) as i32,
            ]);
        }
        let mut lattice = Self {
            dims,
            sites,
            particle_of,
            masks: Vec::new(),
        };
        lattice.masks = lattice
            .sites
            .iter()
            .map(|&s| {
                let mut mask = 0;
                for axis in 0..dim.count() {
                    for sign in [1, -1] {
                        let mut e = [0; 3];
                        e[axis] = sign;
                        if lattice.particle_at(add(s, e)).is_some() {
                            mask |= neighbour_bit(axis, sign);
                        }
                    }
                }
                mask
            })
            .collect();
        lattice
    }
}

pub(crate) struct SpringRecipe<'a> {
    pub dim: Dim,
    pub offsets: &'a [[i32; 3]],
    pub constants: SpringConstants,
    /// `None`: no surface correction.
    pub factors: Option<SurfaceFactors>,
    pub cell_size: Real,
}

impl SpringRecipe<'_> {
    /// Rest length and base constant per offset.
    fn base(&self) -> Vec<(Real, Real)> {
        self.offsets
            .iter()
            .map(|&o| {
                let norm2 = (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) as Real;
                (self.cell_size * norm2.sqrt(), self.constants.for_offset(o))
            })
            .collect()
    }

    /// Calls `emit(p, q, rest, stiffness)` for every spring from the particles `from..to`, in
    /// particle order then offset order.
    #[inline]
    fn each(
        &self,
        from: usize,
        to: usize,
        lattice: &GridLattice,
        base: &[(Real, Real)],
        mut emit: impl FnMut(u32, u32, Real, Real),
    ) {
        for p in from..to {
            let sp = lattice.sites[p];
            for (&o, &(rest, k)) in self.offsets.iter().zip(base) {
                let Some(q) = lattice.particle_at(add(sp, o)) else {
                    continue;
                };
                let stiffness = match self.factors {
                    Some(f) => {
                        let (planes, axes) = boundary_planes(
                            o,
                            lattice.masks[p],
                            lattice.masks[q as usize],
                            self.dim,
                        );
                        k * f.factor(planes, axes)
                    }
                    None => k,
                };
                emit(p as u32, q, rest, stiffness);
            }
        }
    }

    /// All springs, in particle order then offset order; `parallel` only changes who computes
    /// them, never the result.
    pub(crate) fn build(&self, lattice: &GridLattice, parallel: bool) -> Springs {
        let n = lattice.sites.len();
        let base = self.base();
        #[cfg(feature = "parallel")]
        if parallel && n >= PARALLEL_FROM {
            return self.build_parallel(lattice, &base);
        }
        let _ = parallel;
        let mut out = Springs::default();
        let cap = n * self.offsets.len();
        out.ends.reserve(cap);
        out.rest_length.reserve(cap);
        out.stiffness.reserve(cap);
        self.each(0, n, lattice, &base, |p, q, rest, k| {
            out.ends.push([p, q]);
            out.rest_length.push(rest);
            out.stiffness.push(k);
        });
        out
    }

    /// Two passes over fixed chunks: count each chunk's springs, then fill each chunk's slice
    /// of the final arrays (no copy, same order as the serial build).
    #[cfg(feature = "parallel")]
    fn build_parallel(&self, lattice: &GridLattice, base: &[(Real, Real)]) -> Springs {
        use rayon::prelude::*;
        let n = lattice.sites.len();
        let chunks = n.div_ceil(CHUNK);
        let range = |c: usize| (c * CHUNK, ((c + 1) * CHUNK).min(n));
        let counts: Vec<usize> = (0..chunks)
            .into_par_iter()
            .map(|c| {
                let (from, to) = range(c);
                (from..to)
                    .map(|p| {
                        let sp = lattice.sites[p];
                        self.offsets
                            .iter()
                            .filter(|&&o| lattice.particle_at(add(sp, o)).is_some())
                            .count()
                    })
                    .sum::<usize>()
            })
            .collect();
        let total = counts.iter().sum();
        let mut out = Springs {
            ends: vec![[0; 2]; total],
            rest_length: vec![0.0; total],
            stiffness: vec![0.0; total],
            damage: Vec::new(),
        };
        let mut pieces = Vec::with_capacity(chunks);
        let (mut ends, mut rest, mut stiff) = (
            out.ends.as_mut_slice(),
            out.rest_length.as_mut_slice(),
            out.stiffness.as_mut_slice(),
        );
        for (c, &count) in counts.iter().enumerate() {
            let (e, e_rest) = ends.split_at_mut(count);
            let (r, r_rest) = rest.split_at_mut(count);
            let (k, k_rest) = stiff.split_at_mut(count);
            pieces.push((c, e, r, k));
            (ends, rest, stiff) = (e_rest, r_rest, k_rest);
        }
        pieces.into_par_iter().for_each(|(c, e, r, k)| {
            let (from, to) = range(c);
            let mut i = 0;
            self.each(from, to, lattice, base, |p, q, rest, stiffness| {
                e[i] = [p, q];
                r[i] = rest;
                k[i] = stiffness;
                i += 1;
            });
        });
        out
    }
}
