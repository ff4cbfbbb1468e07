//! Stage: dents, fractures and splits on the positions at the end of the step (the rules
//! are in the [`damage`](crate::damage) module, whose docs give the order within the stage).

use std::collections::HashMap;

use acme_core::{BodyHandle, Scene};
use acme_shape::Real;

use crate::SimError;
use crate::damage::{Piece, Thresholds, components, damage_body, split_body};
use crate::events::Event;
use crate::state::{BodyState, BodyStates, ContactState, forget};

/// A body that fell apart in the stage: its handle, and each piece's handle with the parent's
/// index of each of its particles (ascending).
pub(crate) type Split = (BodyHandle, Vec<(BodyHandle, Vec<u32>)>);

/// Pieces named so far per root name ("plate" → 7 after "plate/1" … "plate/7").
pub(crate) type PieceNames = HashMap<String, u32>;

/// Stage: every body whose material sets a dent or fracture threshold is judged spring by
/// spring; a body that lost springs and fell apart is replaced by its pieces, which inherit
/// its state particle by particle (everything else it owned is forgotten). Writes the bodies,
/// the states, the contact histories of split bodies, the piece names and the events. Returns
/// the change of the springs' elastic energy the dents and fractures made (J), and the bodies
/// that split (`splits`, cleared first).
#[allow(clippy::too_many_arguments)]
pub(crate) fn damage_and_split(
    bodies: &mut Scene,
    states: &mut BodyStates,
    contacts: &mut ContactState,
    names: &mut PieceNames,
    events: &mut Vec<Event>,
    step: u64,
    skip_unaffected: bool,
    splits: &mut Vec<Split>,
) -> Result<Real, SimError> {
    splits.clear();
    let mut cracked: Vec<BodyHandle> = Vec::new();
    let mut energy_change = 0.0;
    for (h, body) in bodies.iter_mut() {
        let Some(th) = Thresholds::for_body(body)? else {
            continue;
        };
        let Some(st) = states.get_mut(h) else {
            continue;
        };
        // In rigid flight every spring is at its rest length to round-off: nothing to judge.
        if st.asleep() {
            continue;
        }
        let affected = skip_unaffected.then_some(st.affected.as_slice());
        let report = damage_body(body, &th, affected)?;
        energy_change += report.spring_energy_change;
        if report.dented > 0 {
            events.push(Event::Dented {
                body: h,
                springs: report.dented,
                step,
            });
        }
        for (&spring, &particles) in report.broken.iter().zip(&report.broken_ends) {
            events.push(Event::Fractured {
                body: h,
                spring,
                particles,
                step,
            });
        }
        if !report.exposed.is_empty() {
            st.peripheral = body.peripheral_indices();
        }
        if !report.broken.is_empty() {
            cracked.push(h);
        }
    }
    for h in cracked {
        if let Some(split) = split_if_apart(bodies, states, contacts, names, events, step, h)? {
            splits.push(split);
        }
    }
    Ok(energy_change)
}

/// Replaces body `h` by its pieces if it has fallen apart; returns the split.
fn split_if_apart(
    bodies: &mut Scene,
    states: &mut BodyStates,
    contacts: &mut ContactState,
    names: &mut PieceNames,
    events: &mut Vec<Event>,
    step: u64,
    h: BodyHandle,
) -> Result<Option<Split>, SimError> {
    let Some(body) = bodies.get(h) else {
        return Ok(None);
    };
    let parts = components(body);
    if parts.count < 2 {
        return Ok(None);
    }
    let pieces = split_body(body, &parts)?;
    let body_name = body.name.clone();
    bodies.remove(h);
    let parent_state = forget(states, contacts, h);
    let sizes: Vec<usize> = pieces.iter().map(|p| p.body.particle_count()).collect();
    let piece_names = piece_names(names, &body_name, &sizes);
    let mut handles = Vec::with_capacity(pieces.len());
    let mut mapping = Vec::with_capacity(pieces.len());
    for (mut piece, name) in pieces.into_iter().zip(piece_names) {
        piece.body.name = name;
        let state = parent_state
            .as_ref()
            .map(|st| piece_state(st, &piece))
            .unwrap_or_default();
        let ids = piece.parent_particles.clone();
        let hp = bodies.insert(piece.body)?;
        states.insert(hp, state);
        handles.push(hp);
        mapping.push((hp, ids));
    }
    events.push(Event::Split {
        parent: h,
        pieces: handles,
        step,
    });
    Ok(Some((h, mapping)))
}

/// Names for the pieces (of `sizes` particles) of body `parent`, flat and unique: a whole
/// body "plate" splits into "plate/1" … "plate/n"; a piece ("plate/1") that splits again
/// keeps its name for its largest piece and its others take the next free numbers of the
/// root ("plate/n+1", …). So a plate that crumbles into hundreds of pieces has names
/// "plate/1" … "plate/452", not paths of ancestry, and the main body keeps one name.
fn piece_names(counters: &mut PieceNames, parent: &str, sizes: &[usize]) -> Vec<String> {
    let (root, is_piece) = match parent.rsplit_once('/') {
        Some((root, k)) if k.parse::<u32>().is_ok() => (root, true),
        _ => (parent, false),
    };
    // The largest piece (the first of equals) keeps a piece's name.
    let keeper = is_piece.then(|| {
        (0..sizes.len())
            .max_by(|&a, &b| sizes[a].cmp(&sizes[b]).then(b.cmp(&a)))
            .unwrap_or(0)
    });
    let next = counters.entry(root.to_owned()).or_insert(0);
    (0..sizes.len())
        .map(|i| {
            if Some(i) == keeper {
                parent.to_owned()
            } else {
                *next += 1;
                format!("{root}/{next}")
            }
        })
        .collect()
}

/// A piece's state: the parent's per-particle entries of its particles. The lattice's ω² of
/// the parent bounds the piece's (it has a subset of the springs on the same masses).
fn piece_state(parent: &BodyState, piece: &Piece) -> BodyState {
    let ids = &piece.parent_particles;
    let pick = |v: &[acme_shape::Vector]| ids.iter().map(|&p| v[p as usize]).collect();
    BodyState {
        accel: pick(&parent.accel),
        accel_old: pick(&parent.accel_old),
        force: pick(&parent.force),
        contact_k: ids.iter().map(|&p| parent.contact_k[p as usize]).collect(),
        affected: ids.iter().map(|&p| parent.affected[p as usize]).collect(),
        lattice_omega_sq: parent.lattice_omega_sq,
        dashpot_zeta_per_zeta: parent.dashpot_zeta_per_zeta,
        peripheral: piece.body.peripheral_indices(),
        extremes: parent.extremes,
        // Patches and scratch are rebuilt by the next force pass.
        ..BodyState::default()
    }
}

#[cfg(test)]
mod tests {
    use super::piece_names;

    #[test]
    fn pieces_get_flat_unique_names_and_the_largest_keeps_its_name() {
        let mut counters = std::collections::HashMap::new();
        assert_eq!(
            piece_names(&mut counters, "plate", &[5, 3]),
            ["plate/1", "plate/2"]
        );
        // plate/1 breaks into three; its largest piece (the second) keeps the name.
        assert_eq!(
            piece_names(&mut counters, "plate/1", &[1, 4, 1]),
            ["plate/3", "plate/1", "plate/4"]
        );
        assert_eq!(
            piece_names(&mut counters, "plate/4", &[2, 2]),
            ["plate/4", "plate/5"]
        );
        // A name that only looks like a path is a root of its own.
        assert_eq!(
            piece_names(&mut counters, "a/b", &[1, 1]),
            ["a/b/1", "a/b/2"]
        );
    }
}
