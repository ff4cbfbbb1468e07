//! Stages: the two halves of the integrator — the drift of the positions before the force
//! pass and the kick of the velocities after it.

use acme_core::Scene;
use acme_shape::Real;

use acme_shape::Vector;

use super::sleep;
use crate::integrate::{
    Integrator, accelerate_and_kick as accelerate_and_kick_particles, drift as drift_positions,
    kick_classic, kick_verlet,
};
use crate::state::BodyStates;

/// Stage: moves every particle by `v·dt + ½·a·dt²` and keeps its acceleration as the step's
/// starting one (`accel_old`); a body in rigid flight moves by `V·dt + ½·g·dt²`
/// ([`sleep::drift`]). Writes the positions and the states' accelerations.
pub(crate) fn drift(bodies: &mut Scene, states: &mut BodyStates, gravity: Vector, dt: Real) {
    for (h, body) in bodies.iter_mut() {
        let st = states.get_mut(h).expect("state of a live body");
        if let Some(flight) = st.rigid_flight.as_mut() {
            sleep::drift(body, flight, gravity, dt);
            continue;
        }
        let p = &mut body.particles;
        drift_positions(&mut p.position, &p.velocity, &st.accel, dt);
        std::mem::swap(&mut st.accel, &mut st.accel_old);
    }
}

/// Stage: the velocity update with the accelerations of the start (and, for velocity
/// Verlet, the end) of the step; a body in rigid flight gains `g·dt` ([`sleep::kick`]). Reads
/// the states; writes the velocities (and the rigid flights' velocity).
pub(crate) fn kick(
    bodies: &mut Scene,
    states: &mut BodyStates,
    gravity: Vector,
    integrator: Integrator,
    dt: Real,
) {
    for (h, body) in bodies.iter_mut() {
        let st = states.get_mut(h).expect("state of a live body");
        if let Some(flight) = st.rigid_flight.as_mut() {
            sleep::kick(body, flight, gravity, integrator, dt);
            continue;
        }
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
        if let Some(flight) = st.rigid_flight.as_mut() {
            sleep::kick(body, flight, gravity, integrator, dt);
            continue;
        }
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
