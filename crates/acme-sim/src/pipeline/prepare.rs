//! Stage (before the first step and after every edit of the scene): the per-body states
//! brought in line with the scene's bodies.

use acme_core::{BodyHandle, BodySet};
use acme_shape::Vector;

use super::timestep::lattice_omega_sq;
use crate::state::{BodyState, BodyStates, ContactState, forget};

/// Stage: drops everything kept for bodies that left the scene, gives every body a state
/// sized to its particles (a new or resized body starts with zero accelerations and its
/// affected mask), and recomputes what an edit may have changed (peripheral list, spring
/// neighbour table, lattice ω²). Reads the bodies; writes the states and, for removed bodies,
/// the contact histories.
pub(crate) fn sync_states(
    bodies: &BodySet,
    states: &mut BodyStates,
    contacts: &mut ContactState,
    classic: bool,
) {
    let gone: Vec<BodyHandle> = states
        .iter()
        .map(|(h, _)| h)
        .filter(|h| !bodies.contains(*h))
        .collect();
    for h in gone {
        forget(states, contacts, h);
    }
    for (h, body) in bodies.iter() {
        let st = states.get_or_insert_with(h, BodyState::default);
        let n = body.particle_count();
        if st.accel.len() != n {
            st.accel = vec![Vector::ZERO; n];
            st.accel_old = vec![Vector::ZERO; n];
            st.force = vec![Vector::ZERO; n];
            st.contact_k = vec![0.0; n];
            // A body whose particles all move alike is undisturbed; any other is affected
            // from the start (a spin or an initial strain already loads its springs).
            let v0 = body
                .particles
                .velocity
                .first()
                .copied()
                .unwrap_or(Vector::ZERO);
            let uniform = body.particles.velocity.iter().all(|v| *v == v0);
            st.affected = vec![!uniform; n];
            if uniform {
                // A body at rest may still start strained (a pre-stressed part): the ends
                // of every spring off its rest length carry force from the first step.
                let p = &body.particles.position;
                let s = &body.springs;
                for (&[a, b], &l0) in s.ends.iter().zip(&s.rest_length) {
                    let l = (p[b as usize] - p[a as usize]).length();
                    if (l - l0).abs() > 1e-12 * l0 {
                        st.affected[a as usize] = true;
                        st.affected[b as usize] = true;
                    }
                }
            }
        }
        st.peripheral = body.peripheral_indices();
        // The scene may have been edited: derive the neighbour table afresh.
        st.spring_scratch.invalidate();
        let e = body.material.restitution();
        (st.lattice_omega_sq, st.dashpot_zeta_per_zeta) =
            lattice_omega_sq(body, classic.then_some(e));
    }
}
