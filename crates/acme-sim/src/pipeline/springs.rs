//! Stages of the force pass that act on each body alone: the internal springs, and the
//! accelerations from the summed forces.

use acme_core::BodySet;
use acme_shape::{Real, Vector};

use crate::config::SimConfig;
use crate::dissipation::ContactDamping;
use crate::forces::{SpringLaw, spring_forces};
use crate::state::BodyStates;

/// Stage: every awake body's spring forces at the current positions (overwriting the states'
/// forces), with the spring dashpot on the half-step velocity `v + ½·a·dt` when `dt` > 0.
/// Clears the contact stiffnesses and the patches of the last pass. Reads the bodies and
/// the configuration; writes the states (forces, spring extremes, scratch). Returns the
/// dashpots' power `−Σ c·ḋ²` (W, ≤ 0), summed body by body in handle order.
pub(crate) fn spring_pass(
    bodies: &BodySet,
    states: &mut BodyStates,
    config: &SimConfig,
    dt: Real,
) -> Real {
    let mut power = 0.0;
    let classic = config.damping == ContactDamping::ClassicSpring;
    let skip = config.skip_unaffected;
    for (h, body) in bodies.iter() {
        let st = states.get_mut(h).expect("state of a live body");
        // A body in rigid flight has no spring force to round-off (pipeline/sleep.rs).
        if st.asleep() {
            continue;
        }
        let zeta = config
            .internal_damping
            .ratio(body.material.restitution(), config.damping);
        let law = SpringLaw {
            classic_extension: classic.then(|| body.material.restitution()),
            dashpot: zeta,
        };
        // The half-step velocities live in the state's buffer (a steady step allocates
        // nothing); taken out while the forces are written into the state.
        let mut half_v = std::mem::take(&mut st.half_velocity);
        let dashpot_on = zeta.is_some() && dt > 0.0;
        if dashpot_on {
            half_v.clear();
            half_v.extend(
                body.particles
                    .velocity
                    .iter()
                    .zip(&st.accel_old)
                    .map(|(v, a)| *v + *a * (0.5 * dt)),
            );
        }
        let velocity: &[Vector] = if dashpot_on {
            &half_v
        } else {
            &body.particles.velocity
        };
        let affected = skip.then_some(st.affected.as_slice());
        let extremes = spring_forces(
            body,
            velocity,
            law,
            affected,
            &mut st.spring_scratch,
            &mut st.force,
        );
        st.half_velocity = half_v;
        power += extremes.dashpot_power;
        st.extremes = Some(extremes);
        st.contact_k.iter_mut().for_each(|k| *k = 0.0);
        // The patches of the last pass are stale: the body-pair stage or the obstacle stage
        // (for a body that meets no other) computes them afresh (tests/single_body_wall.rs).
        st.patch_pos.clear();
        st.rigid = None;
    }
    power
}

/// Stage: `a = f/m + g` for every particle. Reads the masses and the states' forces; writes
/// the states' accelerations.
pub(crate) fn accelerations(bodies: &BodySet, states: &mut BodyStates, gravity: Vector) {
    for (h, body) in bodies.iter() {
        let st = states.get_mut(h).expect("state of a live body");
        if st.asleep() {
            continue;
        }
        for ((a, f), m) in st.accel.iter_mut().zip(&st.force).zip(&body.particles.mass) {
            *a = *f / *m + gravity;
        }
    }
}
