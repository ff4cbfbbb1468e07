//! Dents, fractures and bodies that fall apart (MODEL.md §9, thesis ch. 5; docs/fracture.md
//! has the derivations and the validation).
//!
//! # Order within a step
//! After the kick (positions and velocities at the end of the step), for every body whose
//! material sets a dent or fracture threshold (other bodies cost nothing):
//! 1. each spring is judged at its current length: past the breaking strain it breaks;
//!    otherwise, past the dent strain, it dents ([`DentRule`]). Fracture is judged first, so a
//!    spring that passes both thresholds in one step breaks;
//! 2. the broken springs are removed together, interior particles that lost an axis spring
//!    become peripheral (they join contact detection at the next step), and embedded-surface
//!    patches whose dual cell a broken spring cut are tied to an intact cell again;
//! 3. only a body that lost a spring is tested for separation ([`components`]); if it has
//!    fallen apart, each component becomes a body of its own ([`split_body`]) with a new
//!    handle and its own state (accelerations carried over particle by particle).
//!
//! The accelerations used by the next step's drift were computed before the dents and breaks
//! (as in the thesis, forces change from the next force evaluation on).
//!
//! # Thresholds
//! Strains are fractions of the spring's as-built length r0 (the lattice distance of its two
//! sites, l, √2·l or √3·l), except the classic dent test, which the thesis states against the
//! current rest length. See [`Thresholds`].

mod fracture;
mod plasticity;
mod split;

pub use fracture::{DamageReport, Thresholds, damage_body};
pub use plasticity::{DentRule, yield_strain_factor};
pub use split::{Components, Piece, components, piece_color, split_body};

use acme_core::BodyHandle;

use crate::SimError;
use crate::events::Event;
use crate::world::{BodyState, Simulation};

impl Simulation {
    /// The dent, fracture and separation passes of one step (see the module docs).
    pub(crate) fn damage_step(&mut self) -> Result<(), SimError> {
        let step = self.step;
        let skip = self.config.skip_unaffected;
        let mut cracked: Vec<BodyHandle> = Vec::new();
        for (h, body) in self.scene.bodies.iter_mut() {
            let Some(th) = Thresholds::for_body(body)? else {
                continue;
            };
            let Some(st) = self
                .states
                .get_mut(h.index as usize)
                .and_then(Option::as_mut)
            else {
                continue;
            };
            let affected = skip.then_some(st.affected.as_slice());
            let report = damage_body(body, &th, affected)?;
            if report.dented > 0 {
                self.events.push(Event::Dented {
                    body: h,
                    springs: report.dented,
                    step,
                });
            }
            for (&spring, &particles) in report.broken.iter().zip(&report.broken_ends) {
                self.events.push(Event::Fractured {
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
            self.split_if_apart(h)?;
        }
        Ok(())
    }

    /// Replaces body `h` by its pieces if it has fallen apart.
    fn split_if_apart(&mut self, h: BodyHandle) -> Result<(), SimError> {
        let Some(body) = self.scene.bodies.get(h) else {
            return Ok(());
        };
        let parts = components(body);
        if parts.count < 2 {
            return Ok(());
        }
        let pieces = split_body(body, &parts)?;
        let body_name = body.name.clone();
        let slot = h.index as usize;
        let parent_state = self.states.get_mut(slot).and_then(Option::take);
        self.scene.bodies.remove(h);
        // Contact histories are keyed by slot and particle index, which the pieces reuse.
        let s = h.index;
        self.bumper_history
            .retain(|&(a, _, b, _), _| a != s && b != s);
        self.bumper_offsets
            .retain(|&(a, _, b, _), _| a != s && b != s);
        self.patch_offsets.retain(|&(a, b, _), _| a != s && b != s);
        self.obstacle_history.retain(|&(a, _, _), _| a != s);
        self.obstacle_offsets.retain(|&(a, _, _), _| a != s);
        let sizes: Vec<usize> = pieces.iter().map(|p| p.body.particle_count()).collect();
        let names = piece_names(&mut self.pieces_named, &body_name, &sizes);
        let mut handles = Vec::with_capacity(pieces.len());
        for (mut piece, name) in pieces.into_iter().zip(names) {
            piece.body.name = name;
            let state = parent_state
                .as_ref()
                .map(|st| piece_state(st, &piece))
                .unwrap_or_default();
            let hp = self.scene.bodies.insert(piece.body);
            let i = hp.index as usize;
            if self.states.len() <= i {
                self.states.resize_with(i + 1, || None);
            }
            self.states[i] = Some(state);
            handles.push(hp);
        }
        self.events.push(Event::Split {
            parent: h,
            pieces: handles,
            step: self.step,
        });
        Ok(())
    }
}

/// Names for the pieces (of `sizes` particles) of body `parent`, flat and unique: a whole
/// body "plate" splits into "plate/1" … "plate/n"; a piece ("plate/1") that splits again
/// keeps its name for its largest piece and its others take the next free numbers of the
/// root ("plate/n+1", …). So a plate that crumbles into hundreds of pieces has names
/// "plate/1" … "plate/452", not paths of ancestry, and the main body keeps one name.
fn piece_names(
    counters: &mut std::collections::HashMap<String, u32>,
    parent: &str,
    sizes: &[usize],
) -> Vec<String> {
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
