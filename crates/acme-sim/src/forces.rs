//! Internal spring forces, gathered per particle through the body's spring table so that every
//! particle's sum is written by one thread and is the same whatever the thread count.

use acme_core::Body;
use acme_shape::{Real, Vector};

#[cfg(feature = "parallel")]
use rayon::prelude::*;

/// Bodies with fewer particles than this are summed serially (rayon's overhead dominates).
#[cfg(feature = "parallel")]
const PARALLEL_MIN_PARTICLES: usize = 4096;

/// How the internal springs behave in one force pass.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SpringLaw {
    /// The thesis's rule: `k/e²` while a spring is longer than its rest length.
    pub classic_extension: Option<Real>,
    /// Damping ratio of a dashpot on every spring.
    pub dashpot: Option<Real>,
}

/// Smallest and largest current spring length, and largest spring constant in use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SpringExtremes {
    pub d_min: Real,
    pub d_max: Real,
    pub k_max: Real,
}

impl SpringExtremes {
    pub const EMPTY: Self = Self {
        d_min: Real::INFINITY,
        d_max: 0.0,
        k_max: 0.0,
    };

    fn merge(self, o: Self) -> Self {
        Self {
            d_min: self.d_min.min(o.d_min),
            d_max: self.d_max.max(o.d_max),
            k_max: self.k_max.max(o.k_max),
        }
    }
}

/// The force of particle `i`'s springs on it.
#[inline]
fn particle_force(
    body: &Body,
    velocity: &[Vector],
    law: SpringLaw,
    i: usize,
) -> (Vector, SpringExtremes) {
    let p = &body.particles;
    let s = &body.springs;
    let xi = p.position[i];
    let mut f = Vector::ZERO;
    let mut ext = SpringExtremes::EMPTY;
    for &sp in body.spring_table.of(i as u32) {
        let sp = sp as usize;
        let [a, b] = s.ends[sp];
        let j = if a as usize == i { b } else { a } as usize;
        let d = p.position[j] - xi;
        let len = d.length();
        let rest = s.rest_length[sp];
        let mut k = s.stiffness[sp];
        if let Some(e) = law.classic_extension
            && len > rest
        {
            k /= e * e;
        }
        ext.d_min = ext.d_min.min(len);
        ext.d_max = ext.d_max.max(len);
        ext.k_max = ext.k_max.max(k);
        if len > 0.0 {
            let n = d / len;
            let mut mag = k * (len - rest);
            if let Some(zeta) = law.dashpot {
                // c = 2ζ·√(k·m/2): the reduced mass of two equal particles.
                let m = 0.5 * (p.mass[i] + p.mass[j]);
                let c = 2.0 * zeta * (s.stiffness[sp] * 0.5 * m).sqrt();
                mag += c * (velocity[j] - velocity[i]).dot(n);
            }
            f += n * mag;
        }
    }
    (f, ext)
}

/// Writes each particle's spring force into `out` (overwriting it) and returns the extremes.
/// With `affected`, particles not marked skip evaluation and get zero force (the classic
/// affected front).
pub(crate) fn spring_forces(
    body: &Body,
    velocity: &[Vector],
    law: SpringLaw,
    affected: Option<&[bool]>,
    out: &mut [Vector],
) -> SpringExtremes {
    let eval = |(i, f): (usize, &mut Vector)| -> SpringExtremes {
        if affected.is_some_and(|a| !a[i]) {
            *f = Vector::ZERO;
            return SpringExtremes::EMPTY;
        }
        let (force, ext) = particle_force(body, velocity, law, i);
        *f = force;
        ext
    };
    #[cfg(feature = "parallel")]
    if out.len() >= PARALLEL_MIN_PARTICLES {
        return out
            .par_iter_mut()
            .enumerate()
            .map(eval)
            .reduce(|| SpringExtremes::EMPTY, SpringExtremes::merge);
    }
    out.iter_mut()
        .enumerate()
        .map(eval)
        .fold(SpringExtremes::EMPTY, SpringExtremes::merge)
}

/// Elastic energy of a body's springs (the classic rule's energy uses `k/e²` in extension:
/// the bilinear spring is conservative, with this potential).
pub(crate) fn spring_energy(body: &Body, classic_extension: Option<Real>) -> f64 {
    let p = &body.particles;
    let s = &body.springs;
    let mut e = 0.0;
    for (sp, &[a, b]) in s.ends.iter().enumerate() {
        let len = (p.position[b as usize] - p.position[a as usize]).length();
        let rest = s.rest_length[sp];
        let mut k = s.stiffness[sp];
        if let Some(r) = classic_extension
            && len > rest
        {
            k /= r * r;
        }
        e += 0.5 * k * (len - rest) * (len - rest);
    }
    e
}
