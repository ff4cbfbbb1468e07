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

pub(crate) struct SpringRecipe<'a> {
    pub dim: Dim,
    pub offsets: &'a [[i32; 3]],
    pub constants: SpringConstants,
    /// `None`: no surface correction.
    pub factors: Option<SurfaceFactors>,
    pub cell_size: Real,
}

impl SpringRecipe<'_> {
    /// Springs from particle `p` along the forward offsets, appended to `out`.
    fn particle(&self, p: usize, sites: &[[i32; 3]], index: &SiteIndex, out: &mut Springs) {
        let sp = sites[p];
        for &o in self.offsets {
            let Some(q) = index.get(add(sp, o)) else {
                continue;
            };
            let norm2 = (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) as Real;
            let mut stiffness = self.constants.for_offset(o);
            if let Some(f) = self.factors {
                let (planes, axes) = boundary_planes(sp, sites[q as usize], o, self.dim, index);
                stiffness *= f.factor(planes, axes);
            }
            out.ends.push([p as u32, q]);
            out.rest_length.push(self.cell_size * norm2.sqrt());
            out.stiffness.push(stiffness);
        }
    }

    fn range(&self, from: usize, to: usize, sites: &[[i32; 3]], index: &SiteIndex) -> Springs {
        let mut out = Springs::default();
        let cap = (to - from) * self.offsets.len();
        out.ends.reserve(cap);
        out.rest_length.reserve(cap);
        out.stiffness.reserve(cap);
        for p in from..to {
            self.particle(p, sites, index, &mut out);
        }
        out
    }

    /// All springs, in particle order then offset order; `parallel` only changes who computes
    /// them, never the result.
    pub(crate) fn build(&self, sites: &[[i32; 3]], index: &SiteIndex, parallel: bool) -> Springs {
        #[cfg(feature = "parallel")]
        if parallel && sites.len() >= PARALLEL_FROM {
            use rayon::prelude::*;
            let parts: Vec<Springs> = (0..sites.len().div_ceil(CHUNK))
                .into_par_iter()
                .map(|c| self.range(c * CHUNK, ((c + 1) * CHUNK).min(sites.len()), sites, index))
                .collect();
            let total = parts.iter().map(Springs::len).sum();
            let mut out = Springs::default();
            out.ends.reserve(total);
            out.rest_length.reserve(total);
            out.stiffness.reserve(total);
            for part in parts {
                out.ends.extend(part.ends);
                out.rest_length.extend(part.rest_length);
                out.stiffness.extend(part.stiffness);
            }
            return out;
        }
        let _ = parallel;
        self.range(0, sites.len(), sites, index)
    }
}

/// How many free boundary planes the spring p → q (site offset `o`) lies in, and across how
/// many distinct axes. It lies in the plane with outward axis ±m (m perpendicular to the
/// spring) when neither end has a neighbour site at ±m.
pub(crate) fn boundary_planes(
    sp: [i32; 3],
    sq: [i32; 3],
    o: [i32; 3],
    dim: Dim,
    index: &SiteIndex,
) -> (u32, u32) {
    let mut planes = 0;
    let mut axes = 0;
    for m in 0..dim.count() {
        if o[m] != 0 {
            continue;
        }
        let mut on_axis = false;
        for sign in [1, -1] {
            let mut e = [0; 3];
            e[m] = sign;
            if !index.contains(add(sp, e)) && !index.contains(add(sq, e)) {
                planes += 1;
                on_axis = true;
            }
        }
        axes += u32::from(on_axis);
    }
    (planes, axes)
}
