//! Stage (classic, `skip_unaffected`): the thesis's affected front.

use acme_core::BodySet;

use crate::state::BodyStates;

/// Stage: the neighbours (by spring) of affected particles become affected. Runs before the
/// forces: a particle next to one that just moved may feel it now, so the front takes in the
/// neighbours first and the skipping is exact (tests/affected.rs). Reads the springs; writes
/// the states' masks.
pub(crate) fn advance_front(bodies: &BodySet, states: &mut BodyStates) {
    for (h, body) in bodies.iter() {
        let st = states.get_mut(h).expect("state of a live body");
        if st.asleep() {
            continue;
        }
        let before = st.affected.clone();
        for &[a, b] in &body.springs.ends {
            if before[a as usize] || before[b as usize] {
                st.affected[a as usize] = true;
                st.affected[b as usize] = true;
            }
        }
    }
}
