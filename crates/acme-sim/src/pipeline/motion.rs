//! Stages: the two halves of the integrator — the drift of the positions before the force
//! pass and the kick of the velocities after it.

use acme_core::Scene;
use acme_shape::Real;

use acme_shape::Vector;

use crate::integrate::{
    Integrator, accelerate_and_kick as accelerate_and_kick_particles, drift as drift_positions,
    kick_classic, kick_verlet,
};
use crate::state::BodyStates;

/// Stage: moves every particle by `v·dt + ½·a·dt²` and keeps its acceleration as the step's
/// starting one (`accel_old`). Writes the positions and the states' accelerations.
pub(crate) fn drift(bodies: &mut Scene, states: &mut BodyStates, dt: Real) {
    for (h, body) in bodies.iter_mut() {
        let st = states.get_mut(h).expect("state of a live body");
        let p = &mut body.particles;
        drift_positions(&mut p.position, &p.velocity, &st.accel, dt);
        std::mem::swap(&mut st.accel, &mut st.accel_old);
    }
}

/// Stage: the velocity update with the accelerations of the start (and, for velocity
/// Verlet, the end) of the step. Reads the states; writes the velocities.
pub(crate) fn kick(bodies: &mut Scene, states: &BodyStates, integrator: Integrator, dt: Real) {
    for (h, body) in bodies.iter_mut() {
        let st = states.get(h).expect("state of a live body");
        let v = &mut body.particles.velocity;
        match integrator {
            Integrator::Classic => kick_classic(v, &st.accel_old, dt),
            Integrator::VelocityVerlet => kick_verlet(v, &st.accel_old, &st.accel, dt),
        }
    }
}

/// Stage, in place of the accelerations stage and [`kick`] when nothing reads or changes the
/// accelerations between them (no hold is live): `a = f/m + g` and the velocity update in one
/// pass over the particles, bit for bit the two stages' result. Reads the masses and the
/// states' forces; writes the states' accelerations and the velocities.
pub(crate) fn accelerate_and_kick(
    bodies: &mut Scene,
    states: &mut BodyStates,
    gravity: Vector,
    integrator: Integrator,
    dt: Real,
) {
    for (h, body) in bodies.iter_mut() {
        let st = states.get_mut(h).expect("state of a live body");
        let p = &mut body.particles;
        accelerate_and_kick_particles(
            &mut p.velocity,
            &mut st.accel,
            &st.accel_old,
            &st.force,
            &p.mass,
            gravity,
            integrator,
            dt,
        );
    }
}
