//! What the simulation keeps between steps beside the scene, all of it keyed by generational
//! [`BodyHandle`]s: per-body state ([`BodyStates`]), contact histories and offsets
//! ([`ContactState`]), and the contact-force ledger ([`ContactLedger`]). A body that leaves
//! the scene is dropped from all of them by one call, [`forget`].

use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashMap};

use acme_core::{BodyHandle, Coarena};
use acme_shape::{Real, SurfacePatch, Vector};

use crate::contact::{PairHistory, Rigid};
use crate::dissipation::WaltonBraun;
use crate::events::Partner;
use crate::forces::{SpringExtremes, SpringScratch};
use crate::friction::Slider;
use crate::integrate::Integrator;
use crate::kinematics::Reaction;
use crate::pipeline::sleep::RigidFlight;
use crate::report::ContactForce;

/// Serializes a map in key order, so that the same state always gives the same checkpoint
/// bytes (a `HashMap`'s own order changes from map to map).
pub(crate) fn sorted<S, K, V>(map: &HashMap<K, V>, serializer: S) -> Result<S::Ok, S::Error>
where
    S: serde::Serializer,
    K: Serialize + Ord,
    V: Serialize,
{
    serializer.collect_map(map.iter().collect::<BTreeMap<_, _>>())
}

/// Per-body state the simulation keeps beside the body.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct BodyState {
    /// Acceleration at the current positions.
    pub(crate) accel: Vec<Vector>,
    /// Acceleration at the start of the step.
    pub(crate) accel_old: Vec<Vector>,
    /// Force scratch.
    pub(crate) force: Vec<Vector>,
    /// Contact stiffness acting on each particle this step (for ω_max).
    pub(crate) contact_k: Vec<Real>,
    /// Classic affected front.
    pub(crate) affected: Vec<bool>,
    /// Largest ω² of the lattice alone.
    pub(crate) lattice_omega_sq: Real,
    /// The body's rigid motion at this force pass, computed by the first contact stage that
    /// needs it (cleared by the spring stage).
    pub(crate) rigid: Option<Rigid>,
    /// The largest damping ratio per unit ζ the internal dashpot gives a particle's fastest
    /// motion (see `lattice_omega_sq`).
    pub(crate) dashpot_zeta_per_zeta: Real,
    /// Peripheral particles.
    pub(crate) peripheral: Vec<u32>,
    /// Current surface patches.
    pub(crate) patches: Vec<SurfacePatch>,
    /// Their centroids (for the broadphase).
    pub(crate) patch_pos: Vec<Vector>,
    /// 0..patches.len().
    pub(crate) patch_ids: Vec<u32>,
    /// Spring extremes of the last force pass.
    pub(crate) extremes: Option<SpringExtremes>,
    /// The body's rigid flight while it sleeps (pipeline/sleep.rs); `None` while awake.
    pub(crate) rigid_flight: Option<RigidFlight>,
    /// Scratch of the spring-force pass (kept so that a step allocates nothing; rebuilt
    /// after a checkpoint is read).
    #[serde(skip)]
    pub(crate) spring_scratch: SpringScratch,
    /// Scratch: the half-step velocities the spring dashpots see (spring stage).
    #[serde(skip)]
    pub(crate) half_velocity: Vec<Vector>,
}

impl BodyState {
    /// Whether the body is in rigid flight (pipeline/sleep.rs).
    pub(crate) fn asleep(&self) -> bool {
        self.rigid_flight.is_some()
    }
}

/// The state of every body, by handle.
pub(crate) type BodyStates = Coarena<BodyState>;

/// A key of a bumper contact's history: body and particle on each side.
pub(crate) type BumperKey = (BodyHandle, u32, BodyHandle, u32);

/// A key of a particle–obstacle bumper's history: body, particle, obstacle.
pub(crate) type ObstacleKey = (BodyHandle, u32, usize);

/// A patch of body `.0` in contact with body `.1`: `(own body, other body, patch)`.
pub(crate) type PatchKey = (BodyHandle, BodyHandle, u32);
/// A patch (or particle) of a body inside an obstacle: (body, obstacle index, patch).
pub(crate) type PatchEntryKey = (BodyHandle, usize, u32);

/// The faces that patches and overrun particles inside obstacles entered by.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct ObstacleEntries {
    /// Per patch inside an obstacle.
    #[serde(serialize_with = "sorted")]
    pub(crate) patches: HashMap<PatchEntryKey, Vector>,
    /// Per particle deeper than half a cell inside one (keyed by particle index).
    #[serde(serialize_with = "sorted")]
    pub(crate) particles: HashMap<PatchEntryKey, Vector>,
}

/// The histories of bumper contacts under keys `K`: Walton–Braun state and overlap offsets.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound(
    serialize = "K: Serialize + Ord",
    deserialize = "K: Deserialize<'de> + Eq + std::hash::Hash"
))]
pub(crate) struct BumperMaps<K> {
    /// Walton–Braun history per bumper in contact.
    #[serde(serialize_with = "sorted")]
    pub(crate) history: HashMap<K, WaltonBraun>,
    /// Per bumper in contact (modern mode): (offset, overlap), as for patches (contact.rs).
    #[serde(serialize_with = "sorted")]
    pub(crate) offsets: HashMap<K, (Real, Real)>,
}

impl<K> Default for BumperMaps<K> {
    fn default() -> Self {
        Self {
            history: HashMap::new(),
            offsets: HashMap::new(),
        }
    }
}

/// A particle deep inside another body: (the host body, the particle's body, the particle).
pub(crate) type DeepKey = (BodyHandle, BodyHandle, u32);

/// What the backstop keeps of a deep particle (pipeline/backstop.rs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct DeepEntry {
    /// The host's reference patch it entered by.
    pub(crate) patch: u32,
    /// The part of its depth past half a cell that no motion explains.
    pub(crate) offset: Real,
    /// Its depth past half a cell.
    pub(crate) overlap: Real,
}

/// A friction slider: the patch's body, its partner, the patch.
pub(crate) type SliderKey = (BodyHandle, Partner, u32);

/// Body–partner contacts of a pass: a list sorted when the pass closes ([`close`](Self::close)),
/// not a set, so that its memory is kept from pass to pass.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct Touching(Vec<(BodyHandle, Partner)>);

impl Touching {
    /// Records a contact of this pass (repeats are merged by [`close`](Self::close)).
    pub(crate) fn insert(&mut self, key: (BodyHandle, Partner)) {
        self.0.push(key);
    }

    /// Sorts and merges the contacts recorded.
    pub(crate) fn close(&mut self) {
        self.0.sort_unstable();
        self.0.dedup();
    }

    /// Whether a closed list holds `key`.
    pub(crate) fn contains(&self, key: &(BodyHandle, Partner)) -> bool {
        self.0.binary_search(key).is_ok()
    }

    /// The contacts, in order once closed.
    pub(crate) fn iter(&self) -> std::slice::Iter<'_, (BodyHandle, Partner)> {
        self.0.iter()
    }

    /// Empties the list, keeping its memory.
    pub(crate) fn clear(&mut self) {
        self.0.clear();
    }
}

/// What the contact stages remember from one force pass to the next.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct ContactState {
    /// Body–partner contacts of the last pass (for the began/ended events).
    pub(crate) touching: Touching,
    /// Bumper pairs between bodies.
    pub(crate) bumpers: BumperMaps<BumperKey>,
    /// Particle bumpers against obstacles.
    pub(crate) obstacle_bumpers: BumperMaps<ObstacleKey>,
    /// Per patch in contact: (offset, overlap) — the part of its overlap that no approach
    /// explains (surfaces that fracture brings together already overlapping), contact.rs.
    #[serde(serialize_with = "sorted")]
    pub(crate) patch_offsets: HashMap<PatchKey, (Real, Real)>,
    /// Per particle deeper than half a cell inside another body: the patch it entered by and
    /// its offset (pipeline/backstop.rs).
    #[serde(default, serialize_with = "sorted")]
    pub(crate) deep_entries: HashMap<DeepKey, DeepEntry>,
    /// Pair-level damping history per body pair or body–obstacle contact.
    pub(crate) pair_history: BTreeMap<(BodyHandle, Partner), PairHistory>,
    /// Friction sliders per patch in contact: (the patch's body, its partner, the patch).
    #[serde(serialize_with = "sorted")]
    pub(crate) sliders: HashMap<SliderKey, Slider>,
    /// Per patch, and per particle deeper than half a cell, inside an obstacle: the outward
    /// normal of the face it entered by (pipeline/obstacles.rs).
    pub(crate) obstacle_entries: ObstacleEntries,
    /// The contact forces of the last pass.
    pub(crate) ledger: ContactLedger,
}

impl ContactState {
    /// Drops every history and offset that body `h` takes part in. Its `touching` entries
    /// stay: the next pass ends them with a [`ContactEnded`](crate::Event::ContactEnded)
    /// event, as for any contact that stops.
    fn forget(&mut self, h: BodyHandle) {
        self.bumpers
            .history
            .retain(|&(a, _, b, _), _| a != h && b != h);
        self.bumpers
            .offsets
            .retain(|&(a, _, b, _), _| a != h && b != h);
        self.obstacle_bumpers.history.retain(|&(a, _, _), _| a != h);
        self.obstacle_bumpers.offsets.retain(|&(a, _, _), _| a != h);
        self.patch_offsets.retain(|&(a, b, _), _| a != h && b != h);
        self.deep_entries.retain(|&(a, b, _), _| a != h && b != h);
        self.obstacle_entries.patches.retain(|&(a, _, _), _| a != h);
        self.obstacle_entries
            .particles
            .retain(|&(a, _, _), _| a != h);
        self.sliders
            .retain(|&(a, p, _), _| a != h && p != Partner::Body(h));
        self.pair_history
            .retain(|&(a, p), _| a != h && p != Partner::Body(h));
    }
}

/// Drops everything the simulation keeps for body `h` (it was removed, or split into
/// pieces): its state, returned so that pieces can inherit it, and its contact histories.
pub(crate) fn forget(
    states: &mut BodyStates,
    contacts: &mut ContactState,
    h: BodyHandle,
) -> Option<BodyState> {
    contacts.forget(h);
    states.remove(h)
}

/// The contact forces of a force pass, per body pair and body–obstacle contact, with the
/// impulses of the step that ends with it. Its buffers are kept, so a warm pass allocates
/// nothing.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct ContactLedger {
    /// This pass's forces as the contact stages record them.
    now: Vec<ContactForce>,
    /// The last pass's forces, sorted by key: the forces at the start of the step.
    start: Vec<ContactForce>,
    /// This pass's records with their impulses, sorted by key.
    records: Vec<ContactForce>,
    /// Σ normal over body pairs, in the order the stages add them (StepReport.contact_force).
    pub(crate) body_total: Real,
    /// Σ normal over body–obstacle contacts (StepReport.obstacle_force).
    pub(crate) obstacle_total: Real,
    /// Work of the contact damping this pass (StepReport.damping_work, ≤ 0).
    pub(crate) damping_work: Real,
    /// Work of friction this pass (StepReport.friction_work, ≤ 0).
    pub(crate) friction_work: Real,
    /// Elastic energy of the contact layers at this pass (Energy.contact).
    pub(crate) contact_energy: Real,
    /// The bodies' load on each obstacle at this pass, by obstacle index.
    pub(crate) obstacle_loads: Vec<Reaction>,
}

impl ContactLedger {
    /// Checks a read-back ledger (a checkpoint) against the number of obstacles.
    pub(crate) fn check(&self, obstacles: usize) -> Result<(), String> {
        if self.obstacle_loads.len() > obstacles {
            return Err(format!(
                "loads on {} obstacles, there are {obstacles}",
                self.obstacle_loads.len()
            ));
        }
        Ok(())
    }

    /// Starts a force pass.
    pub(crate) fn begin(&mut self) {
        self.now.clear();
        self.body_total = 0.0;
        self.obstacle_total = 0.0;
        self.damping_work = 0.0;
        self.friction_work = 0.0;
        self.contact_energy = 0.0;
        self.obstacle_loads
            .iter_mut()
            .for_each(|l| *l = Reaction::default());
    }

    /// The force `force` (and normal magnitude `normal`) on `body` from `partner` this pass.
    /// A body pair is stored under its lower handle.
    pub(crate) fn record(
        &mut self,
        body: BodyHandle,
        partner: Partner,
        force: Vector,
        normal: Real,
    ) {
        let (body, partner, force) = match partner {
            Partner::Body(other) if other < body => (other, Partner::Body(body), -force),
            _ => (body, partner, force),
        };
        self.now.push(ContactForce {
            body,
            partner,
            force,
            normal,
            impulse: Vector::ZERO,
        });
    }

    /// Ends a force pass of a step of length `dt` (0 for the pass before the first step):
    /// the records get their impulses from this pass's forces and the last pass's, and a
    /// contact of the last pass that ended now gets a record of zero force (its impulse is
    /// the last half-step's).
    pub(crate) fn close(&mut self, dt: Real, integrator: Integrator) {
        let key = |c: &ContactForce| (c.body, c.partner);
        self.now.sort_unstable_by_key(key);
        // One record per key: a pair met by more than one pass is summed.
        self.now.dedup_by(|later, kept| {
            let same = key(later) == key(kept);
            if same {
                kept.force += later.force;
                kept.normal += later.normal;
            }
            same
        });
        let impulse = |f0: Vector, f1: Vector| match integrator {
            Integrator::VelocityVerlet => 0.5 * dt * (f0 + f1),
            Integrator::Classic => dt * f0,
        };
        self.records.clear();
        let (mut i, mut j) = (0, 0);
        while i < self.now.len() || j < self.start.len() {
            let order = match (self.now.get(i), self.start.get(j)) {
                (Some(a), Some(b)) => key(a).cmp(&key(b)),
                (Some(_), None) => std::cmp::Ordering::Less,
                _ => std::cmp::Ordering::Greater,
            };
            let record = match order {
                std::cmp::Ordering::Less => {
                    let c = self.now[i];
                    i += 1;
                    ContactForce {
                        impulse: impulse(Vector::ZERO, c.force),
                        ..c
                    }
                }
                std::cmp::Ordering::Greater => {
                    let c = self.start[j];
                    j += 1;
                    ContactForce {
                        force: Vector::ZERO,
                        normal: 0.0,
                        impulse: impulse(c.force, Vector::ZERO),
                        ..c
                    }
                }
                std::cmp::Ordering::Equal => {
                    let (c, s) = (self.now[i], self.start[j]);
                    i += 1;
                    j += 1;
                    ContactForce {
                        impulse: impulse(s.force, c.force),
                        ..c
                    }
                }
            };
            self.records.push(record);
        }
        std::mem::swap(&mut self.start, &mut self.now);
    }

    /// The records of the last pass.
    pub(crate) fn records(&self) -> &[ContactForce] {
        &self.records
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn h(index: u32) -> BodyHandle {
        BodyHandle {
            index,
            generation: 0,
        }
    }

    #[test]
    fn ledger_pairs_forces_of_two_passes_into_impulses() {
        let mut l = ContactLedger::default();
        let obstacle = Partner::Obstacle(0);
        l.begin();
        // Recorded from the higher body: stored under the lower, with the force reversed.
        l.record(h(2), Partner::Body(h(1)), Vector::X, 1.0);
        l.record(h(1), obstacle, Vector::Z, 2.0);
        l.close(0.0, Integrator::VelocityVerlet);
        assert_eq!(l.records().len(), 2);
        assert_eq!(l.records()[0].body, h(1));
        assert_eq!(l.records()[0].partner, Partner::Body(h(2)));
        assert_eq!(l.records()[0].force, -Vector::X);
        assert!(l.records().iter().all(|r| r.impulse == Vector::ZERO));

        l.begin();
        // The pair twice (two passes met it), the obstacle contact ended, a new one began.
        l.record(h(1), Partner::Body(h(2)), -Vector::X, 0.5);
        l.record(h(1), Partner::Body(h(2)), -Vector::X, 0.5);
        l.record(h(3), obstacle, Vector::Y, 4.0);
        l.close(0.1, Integrator::VelocityVerlet);
        let r = l.records();
        assert_eq!(r.len(), 3);
        assert_eq!((r[0].force, r[0].normal), (-2.0 * Vector::X, 1.0));
        assert!((r[0].impulse - 0.05 * (-3.0 * Vector::X)).length() < 1e-15);
        assert_eq!(
            (r[1].body, r[1].force, r[1].normal),
            (h(1), Vector::ZERO, 0.0)
        );
        assert!((r[1].impulse - 0.05 * Vector::Z).length() < 1e-15);
        assert_eq!(r[2].body, h(3));
        assert!((r[2].impulse - 0.05 * Vector::Y).length() < 1e-15);

        // The thesis's update kicks with the force at the start of the step only.
        l.begin();
        l.close(0.1, Integrator::Classic);
        let r = l.records();
        assert_eq!(r.len(), 2);
        assert!((r[0].impulse - 0.1 * (-2.0 * Vector::X)).length() < 1e-15);
        assert!((r[1].impulse - 0.1 * Vector::Y).length() < 1e-15);
    }

    #[test]
    fn a_warm_ledger_reuses_its_buffers() {
        let mut l = ContactLedger::default();
        let pass = |l: &mut ContactLedger, n: u32| {
            l.begin();
            for i in 0..n {
                l.record(h(i), Partner::Obstacle(0), Vector::Z, 1.0);
            }
            l.close(1e-3, Integrator::VelocityVerlet);
        };
        // Two passes warm all three buffers (they rotate between `now` and `start`).
        pass(&mut l, 8);
        pass(&mut l, 8);
        let buffers = |l: &ContactLedger| {
            let mut b = [l.now.as_ptr(), l.start.as_ptr(), l.records.as_ptr()];
            b[..2].sort();
            b
        };
        let warm = buffers(&l);
        for n in [8, 3, 0, 8] {
            pass(&mut l, n);
            assert_eq!(buffers(&l), warm, "a pass of {n} contacts allocated");
        }
    }
}
