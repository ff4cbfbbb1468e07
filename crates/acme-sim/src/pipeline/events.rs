//! Stage: the contacts of a pass compared with the last pass's, as events.

use std::collections::BTreeMap;

use acme_core::BodyHandle;

use super::contact::Touching;
use crate::contact::PairHistory;
use crate::events::{Event, Partner};

/// Stage: a [`Event::ContactBegan`] for each contact in `now` and not in `last`, a
/// [`Event::ContactEnded`] for each the other way round (whose pair history is dropped), then
/// `last` becomes `now` (and `now` is emptied for the next pass). Writes the events, the pair
/// histories and both lists.
pub(crate) fn update_touching(
    last: &mut Touching,
    now: &mut Touching,
    pair_history: &mut BTreeMap<(BodyHandle, Partner), PairHistory>,
    events: &mut Vec<Event>,
    step: u64,
) {
    now.close();
    for key in now.iter().filter(|k| !last.contains(k)) {
        events.push(Event::ContactBegan {
            body: key.0,
            partner: key.1,
            step,
        });
    }
    for key in last.iter().filter(|k| !now.contains(k)) {
        events.push(Event::ContactEnded {
            body: key.0,
            partner: key.1,
            step,
        });
        pair_history.remove(key);
    }
    // `now` keeps the last list's memory for the next pass.
    std::mem::swap(last, now);
    now.clear();
}
