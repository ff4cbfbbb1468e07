//! Integrators: the thesis's update and velocity Verlet.
//!
//! Both need one force evaluation per step and compute every acceleration before any particle
//! moves. On the oscillator ẍ = −ω²x the classic update's step matrix has determinant
//! 1 + ω²t²/2 > 1: it is not symplectic and its energy grows by about exp(π·ω·t) per period
//! (VALIDATION.md §6). Velocity Verlet is symplectic and second order; its energy stays bounded.

use acme_shape::{Real, Vector};
use serde::{Deserialize, Serialize};

/// The position/velocity update.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Integrator {
    /// Thesis eqs. 5.5–5.6: p ← p + v·t + ½·a·t², then v ← v + a·t with the old a.
    Classic,
    /// Velocity Verlet (default): p ← p + v·t + ½·a·t²; a' = a(p); v ← v + ½(a + a')·t.
    #[default]
    VelocityVerlet,
}

/// Moves positions by `v·t + ½·a·t²` (the first half of both integrators).
#[inline]
pub fn drift(position: &mut [Vector], velocity: &[Vector], accel: &[Vector], t: Real) {
    let h = 0.5 * t * t;
    #[cfg(feature = "parallel")]
    if position.len() > PARALLEL_ABOVE {
        use rayon::prelude::*;
        position
            .par_chunks_mut(CHUNK)
            .zip(velocity.par_chunks(CHUNK))
            .zip(accel.par_chunks(CHUNK))
            .for_each(|((p, v), a)| drift_serial(p, v, a, t, h));
        return;
    }
    drift_serial(position, velocity, accel, t, h);
}

/// Particles above which the updates run on rayon, in chunks of [`CHUNK`]; each particle is
/// updated alone, so the result is the serial one bit for bit.
#[cfg(feature = "parallel")]
const PARALLEL_ABOVE: usize = 8192;
/// Particles per rayon task.
#[cfg(feature = "parallel")]
const CHUNK: usize = 4096;

#[inline]
fn drift_serial(position: &mut [Vector], velocity: &[Vector], accel: &[Vector], t: Real, h: Real) {
    for ((p, v), a) in position.iter_mut().zip(velocity).zip(accel) {
        *p += *v * t + *a * h;
    }
}

/// Classic velocity update `v ← v + a·t` with the acceleration of the start of the step.
#[inline]
pub fn kick_classic(velocity: &mut [Vector], accel_old: &[Vector], t: Real) {
    for (v, a) in velocity.iter_mut().zip(accel_old) {
        *v += *a * t;
    }
}

/// Velocity Verlet's velocity update `v ← v + ½(a + a')·t`.
#[inline]
pub fn kick_verlet(velocity: &mut [Vector], accel_old: &[Vector], accel_new: &[Vector], t: Real) {
    let h = 0.5 * t;
    let kick = |v: &mut [Vector], a0: &[Vector], a1: &[Vector]| {
        for ((v, a0), a1) in v.iter_mut().zip(a0).zip(a1) {
            *v += (*a0 + *a1) * h;
        }
    };
    #[cfg(feature = "parallel")]
    if velocity.len() > PARALLEL_ABOVE {
        use rayon::prelude::*;
        velocity
            .par_chunks_mut(CHUNK)
            .zip(accel_old.par_chunks(CHUNK))
            .zip(accel_new.par_chunks(CHUNK))
            .for_each(|((v, a0), a1)| kick(v, a0, a1));
        return;
    }
    kick(velocity, accel_old, accel_new);
}

/// `a = f/m + g` into `accel`, then the velocity update of `integrator` with `accel_old` (and,
/// for velocity Verlet, the new `accel`): the accelerations stage and the kick fused in one
/// pass, with the same operations in the same order as the two apart.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn accelerate_and_kick(
    velocity: &mut [Vector],
    accel: &mut [Vector],
    accel_old: &[Vector],
    force: &[Vector],
    mass: &[Real],
    gravity: Vector,
    integrator: Integrator,
    t: Real,
) {
    let run = |v: &mut [Vector], a: &mut [Vector], a0: &[Vector], f: &[Vector], m: &[Real]| {
        let h = 0.5 * t;
        for ((((v, a), a0), f), m) in v.iter_mut().zip(a).zip(a0).zip(f).zip(m) {
            *a = *f / *m + gravity;
            match integrator {
                Integrator::Classic => *v += *a0 * t,
                Integrator::VelocityVerlet => *v += (*a0 + *a) * h,
            }
        }
    };
    #[cfg(feature = "parallel")]
    if velocity.len() > PARALLEL_ABOVE {
        use rayon::prelude::*;
        velocity
            .par_chunks_mut(CHUNK)
            .zip(accel.par_chunks_mut(CHUNK))
            .zip(accel_old.par_chunks(CHUNK))
            .zip(force.par_chunks(CHUNK))
            .zip(mass.par_chunks(CHUNK))
            .for_each(|((((v, a), a0), f), m)| run(v, a, a0, f, m));
        return;
    }
    run(velocity, accel, accel_old, force, mass);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One oscillator ẍ = −ω²x over `periods`, returning E/E0.
    fn energy_ratio(integrator: Integrator, omega: Real, h: Real, periods: usize) -> Real {
        let mut p = [Vector::X];
        let mut v = [Vector::ZERO];
        let mut a = [-omega * omega * p[0]];
        let e0 = 0.5 * omega * omega;
        let steps = (periods as Real * 2.0 * std::f64::consts::PI / (omega * h)).round() as usize;
        for _ in 0..steps {
            drift(&mut p, &v, &a, h);
            let a_new = [-omega * omega * p[0]];
            match integrator {
                Integrator::Classic => kick_classic(&mut v, &a, h),
                Integrator::VelocityVerlet => kick_verlet(&mut v, &a, &a_new, h),
            }
            a = a_new;
        }
        (0.5 * v[0].length_squared() + 0.5 * omega * omega * p[0].length_squared()) / e0
    }

    #[test]
    fn classic_update_gains_exp_pi_omega_t_per_period() {
        // VALIDATION.md §6: ωh = 0.01 gives 1.0319 per period; tolerance 2 % of the growth.
        let r = energy_ratio(Integrator::Classic, 1.0, 0.01, 10);
        let per_period = r.powf(0.1);
        let expected = (std::f64::consts::PI * 0.01_f64).exp();
        assert!(
            ((per_period - 1.0) / (expected - 1.0) - 1.0).abs() < 0.02,
            "{per_period}"
        );
    }

    #[test]
    fn velocity_verlet_stays_bounded() {
        let r = energy_ratio(Integrator::VelocityVerlet, 1.0, 0.1, 100);
        assert!((r - 1.0).abs() < 3e-3, "{r}");
    }
}
