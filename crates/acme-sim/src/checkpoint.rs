//! Checkpoints: the whole state of a [`Simulation`] as bytes, and a simulation again from them,
//! so that a run saved after N steps and resumed for M more ends bit for bit where a run of
//! N + M steps ends.
//!
//! What is saved is everything a step reads from the steps before it: the scene (particles,
//! springs with rest lengths and broken flags, damage), the configuration, the obstacles with
//! their motions, the holds, the per-body state (accelerations, contact stiffness, the classic
//! affected front, the current patches, the rigid flight of a sleeping body), the contact histories and overlap offsets, friction
//! sliders, the contact ledger, the held step, the watchdog's account, the piece names and the
//! events not yet drained. The broadphases' scratch is not: the pairs they find never depend on
//! it. A closure [`PrescribedMotion::Path`](crate::PrescribedMotion::Path) cannot be saved
//! ([`CheckpointError::Unsavable`]); [`Keyframes`](crate::PrescribedMotion::Keyframes) can.
//!
//! ## The format (version [`CHECKPOINT_VERSION`])
//! | bytes | what |
//! |---|---|
//! | 8 | the magic `ACMECKPT` |
//! | 4 | the format version, u32 little-endian |
//! | 8 | the length of the state that follows, u64 little-endian |
//! | 8 | its FNV-1a 64-bit hash, u64 little-endian |
//! | … | the state, [postcard](https://docs.rs/postcard) (serde), every f64 as its 8 bytes |
//!
//! The state begins with the acme-sim version that wrote it; another version is refused. A
//! short file is [`CheckpointError::Truncated`], a changed byte [`CheckpointError::Corrupted`],
//! and a state that decodes but breaks an invariant of the step (a crafted file)
//! [`CheckpointError::Inconsistent`]: reading a checkpoint never gives a simulation that
//! would panic or step garbage.

use std::borrow::Cow;
use std::collections::HashMap;

use acme_collide::SceneExtents;
use acme_core::{Mode, Scene};
use acme_shape::{Dim, Real};
use serde::{Deserialize, Serialize};

use crate::config::SimConfig;
use crate::events::{Event, Partner};
use crate::kinematics::{Holds, Obstacles};
use crate::pipeline::Pipeline;
use crate::pipeline::timestep::StepHold;
use crate::pipeline::watchdog::Watchdog;
use crate::state::{BodyStates, ContactState};
use crate::{SimError, Simulation};

/// The checkpoint format version this build writes and reads. Version 2: each body's
/// particles carry the springs they were built with (`Particles::built_springs`). Version 3:
/// each body's state carries its rigid flight (pipeline/sleep.rs). Version 4: each body's
/// springs carry their damage (`Springs::damage`, softening springs). An earlier version is
/// refused with [`CheckpointError::Version`].
pub const CHECKPOINT_VERSION: u32 = 4;

/// The first bytes of every checkpoint.
const MAGIC: &[u8; 8] = b"ACMECKPT";
/// Magic, version, length, hash.
const HEADER_LEN: usize = 8 + 4 + 8 + 8;

/// Why a simulation could not be saved, or a checkpoint not read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CheckpointError {
    /// The bytes do not start as a checkpoint does.
    #[error("not an acme checkpoint: {reason}")]
    NotACheckpoint {
        /// What was found instead.
        reason: String,
    },
    /// Written in another format version, or by another acme-sim version.
    #[error("checkpoint written by {found}; this build reads {supported}")]
    Version {
        /// The version in the file.
        found: String,
        /// The version this build reads.
        supported: String,
    },
    /// Fewer bytes than the header says.
    #[error("truncated checkpoint: the header promises {expected} bytes of state, {found} follow")]
    Truncated {
        /// Bytes of state the header gives.
        expected: u64,
        /// Bytes present.
        found: u64,
    },
    /// The state's hash is not the header's: the file was changed or damaged.
    #[error(
        "corrupted checkpoint: the state hashes to {found:016x}, the header says {expected:016x}"
    )]
    Corrupted {
        /// The hash in the header.
        expected: u64,
        /// The hash of the bytes present.
        found: u64,
    },
    /// The state does not decode (a bug, or a file made to match the hash).
    #[error("the checkpoint's state does not decode: {reason}")]
    Decode {
        /// The decoder's message.
        reason: String,
    },
    /// The state decodes but breaks an invariant of the step.
    #[error("the checkpoint's state is inconsistent: `{field}`: {reason}")]
    Inconsistent {
        /// The part of the state, as a path.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The simulation holds something that cannot be saved (a closure path).
    #[error("this simulation cannot be saved: {reason}")]
    Unsavable {
        /// What, and what to use instead.
        reason: String,
    },
}

/// The saved state: every field of [`Simulation`] that a later step reads.
#[derive(Serialize, Deserialize)]
struct Saved<'a> {
    /// The acme-sim version that wrote it.
    writer: Cow<'a, str>,
    scene: Cow<'a, Scene>,
    config: Cow<'a, SimConfig>,
    obstacles: Cow<'a, Obstacles>,
    dim: Dim,
    time: Real,
    step: u64,
    started: bool,
    checked: bool,
    states: Cow<'a, BodyStates>,
    contacts: Cow<'a, ContactState>,
    #[serde(serialize_with = "crate::state::sorted")]
    pieces_named: Cow<'a, HashMap<String, u32>>,
    hold: StepHold,
    watchdog: Watchdog,
    dashpot_power: Real,
    holds: Cow<'a, Holds>,
    hold_power: Real,
    events: Cow<'a, [Event]>,
}

/// FNV-1a, 64 bits: enough to tell a damaged file (not a defence against a forger, which the
/// consistency checks after decoding are for).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

impl Simulation {
    /// The whole state as a checkpoint's bytes (see the [`checkpoint`](crate::checkpoint)
    /// module for what is saved and the format). [`Simulation::restore`] reads them back;
    /// acme-io writes them to a file atomically.
    ///
    /// ```
    /// use acme_core::{Body, Material, Scene};
    /// use acme_shape::{Circle, Dim, Solid, Vector};
    /// use acme_sim::{SimConfig, Simulation};
    ///
    /// let rubber = Material::builder("rubber").density(1100.0).young_modulus(1e7).build()?;
    /// let disc = Solid::from_shell(Circle::new(glam::DVec2::ZERO, 0.01)?);
    /// let mut sim = Simulation::new(Scene::new(Dim::Two), SimConfig::modern())?;
    /// let h = sim.add_body(&Body::builder(&disc, &rubber).cells(6).velocity(Vector::X))?;
    /// sim.run_until(1e-4)?;
    ///
    /// let saved = sim.save()?;
    /// let mut resumed = Simulation::restore(&saved)?;
    /// sim.run_until(2e-4)?;
    /// resumed.run_until(2e-4)?;
    /// let (a, b) = (sim.scene().get(h).unwrap(), resumed.scene().get(h).unwrap());
    /// assert_eq!(a.particles.position, b.particles.position); // bit for bit
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`CheckpointError::Unsavable`] when an obstacle or a hold moves on a closure
    /// [`PrescribedMotion::Path`](crate::PrescribedMotion::Path).
    pub fn save(&self) -> Result<Vec<u8>, CheckpointError> {
        let path = |what: &str, i: usize| CheckpointError::Unsavable {
            reason: format!(
                "{what} {i} moves on a PrescribedMotion::Path, a closure, which cannot be \
                 saved: give the path as PrescribedMotion::Keyframes"
            ),
        };
        if let Some(i) = self.obstacles.closure_path() {
            return Err(path("obstacle", i));
        }
        if let Some(i) = self.holds.closure_path() {
            return Err(path("hold", i));
        }
        let saved = Saved {
            writer: Cow::Borrowed(concat!("acme-sim ", env!("CARGO_PKG_VERSION"))),
            scene: Cow::Borrowed(&self.scene),
            config: Cow::Borrowed(&self.config),
            obstacles: Cow::Borrowed(&self.obstacles),
            dim: self.dim,
            time: self.time,
            step: self.step,
            started: self.started,
            checked: self.checked,
            states: Cow::Borrowed(&self.states),
            contacts: Cow::Borrowed(&self.contacts),
            pieces_named: Cow::Borrowed(&self.pieces_named),
            hold: self.pipeline.hold,
            watchdog: self.watchdog,
            dashpot_power: self.dashpot_power,
            holds: Cow::Borrowed(&self.holds),
            hold_power: self.hold_power,
            events: Cow::Borrowed(&self.events),
        };
        let state = postcard::to_stdvec(&saved).map_err(|e| CheckpointError::Unsavable {
            reason: e.to_string(),
        })?;
        let mut bytes = Vec::with_capacity(HEADER_LEN + state.len());
        bytes.extend_from_slice(MAGIC);
        bytes.extend_from_slice(&CHECKPOINT_VERSION.to_le_bytes());
        bytes.extend_from_slice(&(state.len() as u64).to_le_bytes());
        bytes.extend_from_slice(&fnv1a(&state).to_le_bytes());
        bytes.extend_from_slice(&state);
        Ok(bytes)
    }

    /// A simulation from a checkpoint's bytes ([`Simulation::save`]): it continues exactly as
    /// the saved one would have.
    ///
    /// # Errors
    /// [`CheckpointError::NotACheckpoint`], [`Version`](CheckpointError::Version),
    /// [`Truncated`](CheckpointError::Truncated), [`Corrupted`](CheckpointError::Corrupted),
    /// [`Decode`](CheckpointError::Decode) and [`Inconsistent`](CheckpointError::Inconsistent)
    /// as the module docs say; never a simulation that breaks the step's invariants.
    pub fn restore(bytes: &[u8]) -> Result<Self, CheckpointError> {
        let state = open(bytes)?;
        let saved: Saved<'_> =
            postcard::from_bytes(state).map_err(|e| CheckpointError::Decode {
                reason: e.to_string(),
            })?;
        let supported = concat!("acme-sim ", env!("CARGO_PKG_VERSION"));
        if saved.writer != supported {
            return Err(CheckpointError::Version {
                found: saved.writer.into_owned(),
                supported: supported.into(),
            });
        }
        check_restored(&saved)?;
        let scene = saved.scene.into_owned();
        let config = saved.config.into_owned();
        let voxels = if config.mode == Mode::Classic {
            let (min, max) =
                crate::world::classic_extents(&scene).map_err(|e| inconsistent("scene", e))?;
            Some((SceneExtents { min, max }, config.voxels_per_axis))
        } else {
            None
        };
        let mut pipeline =
            Pipeline::new(saved.dim, voxels).map_err(|e| inconsistent("config", e))?;
        pipeline.hold = saved.hold;
        Ok(Self {
            scene,
            config,
            obstacles: saved.obstacles.into_owned(),
            dim: saved.dim,
            time: saved.time,
            step: saved.step,
            started: saved.started,
            checked: saved.checked,
            states: saved.states.into_owned(),
            contacts: saved.contacts.into_owned(),
            pieces_named: saved.pieces_named.into_owned(),
            pipeline,
            watchdog: saved.watchdog,
            dashpot_power: saved.dashpot_power,
            holds: saved.holds.into_owned(),
            hold_power: saved.hold_power,
            splits: Vec::new(),
            events: saved.events.into_owned(),
        })
    }
}

/// The state bytes of a checkpoint, after its header is checked.
fn open(bytes: &[u8]) -> Result<&[u8], CheckpointError> {
    if bytes.len() < HEADER_LEN || &bytes[..8] != MAGIC {
        let start = &bytes[..bytes.len().min(8)];
        return Err(CheckpointError::NotACheckpoint {
            reason: if start == &MAGIC[..start.len()] {
                format!(
                    "{} bytes, shorter than the {HEADER_LEN}-byte header",
                    bytes.len()
                )
            } else {
                format!("it starts with {start:?}, not {MAGIC:?}")
            },
        });
    }
    let word = |at: usize, n: usize| -> u64 {
        let mut b = [0u8; 8];
        b[..n].copy_from_slice(&bytes[at..at + n]);
        u64::from_le_bytes(b)
    };
    let version = word(8, 4);
    if version != u64::from(CHECKPOINT_VERSION) {
        return Err(CheckpointError::Version {
            found: format!("checkpoint format {version}"),
            supported: format!("checkpoint format {CHECKPOINT_VERSION}"),
        });
    }
    let (expected, hash) = (word(12, 8), word(20, 8));
    let state = &bytes[HEADER_LEN..];
    if state.len() as u64 != expected {
        return Err(CheckpointError::Truncated {
            expected,
            found: state.len() as u64,
        });
    }
    let found = fnv1a(state);
    if found != hash {
        return Err(CheckpointError::Corrupted {
            expected: hash,
            found,
        });
    }
    Ok(state)
}

fn inconsistent(field: &str, reason: impl std::fmt::Display) -> CheckpointError {
    CheckpointError::Inconsistent {
        field: field.into(),
        reason: reason.to_string(),
    }
}

/// Every invariant the step relies on that a decoded state could break: the checks of
/// [`Simulation::new`] and [`Simulation::validate`], and every index the saved state holds
/// (states sized to their bodies, contact keys naming particles, patches and obstacles that
/// exist).
fn check_restored(s: &Saved<'_>) -> Result<(), CheckpointError> {
    let sim_err = |field: &str, e: SimError| inconsistent(field, e);
    crate::world::validate_config(&s.config).map_err(|e| sim_err("config", e))?;
    crate::validate::check_scene(&s.scene, s.dim).map_err(|e| sim_err("scene", e))?;
    // As `Simulation::validate`: a body with a step state is no longer new (a fracture piece
    // without a surface keeps its parent's standing), the others are checked as at `new`.
    crate::validate::check_modes(&s.scene, &s.config, |h| !s.states.contains(h))
        .map_err(|e| sim_err("scene", e))?;
    if !(s.time.is_finite() && s.time >= 0.0) {
        return Err(inconsistent("time", format!("{} is not a time", s.time)));
    }
    let obstacles = s.obstacles.check().map_err(|e| sim_err("obstacles", e))?;
    s.holds.check(&s.scene).map_err(|e| sim_err("holds", e))?;
    s.holds.check_own().map_err(|e| sim_err("holds", e))?;
    let bodies = s.scene.bodies();
    for (h, st) in s.states.iter() {
        let Some(body) = bodies.get(h) else {
            return Err(inconsistent(
                "states",
                format!("a state for {h:?}, which is not in the scene"),
            ));
        };
        let n = body.particle_count();
        let sized = [
            st.accel.len(),
            st.accel_old.len(),
            st.force.len(),
            st.contact_k.len(),
        ];
        if s.started && sized.iter().any(|&l| l != n) {
            return Err(inconsistent(
                &format!("states[{h:?}]"),
                format!("arrays of {sized:?} entries for {n} particles"),
            ));
        }
        if !st.affected.is_empty() && st.affected.len() != n {
            return Err(inconsistent(
                &format!("states[{h:?}].affected"),
                format!("{} flags for {n} particles", st.affected.len()),
            ));
        }
        if let Some(flight) = &st.rigid_flight
            && (flight.len() != n || !s.started)
        {
            return Err(inconsistent(
                &format!("states[{h:?}].rigid_flight"),
                format!(
                    "a rigid flight of {} particles for {n} particles (started: {})",
                    flight.len(),
                    s.started
                ),
            ));
        }
        if let Some(p) = st.peripheral.iter().find(|&&p| p as usize >= n) {
            return Err(inconsistent(
                &format!("states[{h:?}].peripheral"),
                format!("particle {p} of {n}"),
            ));
        }
        let m = st.patches.len();
        if st.patch_pos.len() != m
            || st.patch_ids.len() != m
            || st
                .patch_ids
                .iter()
                .enumerate()
                .any(|(i, &id)| id as usize != i)
        {
            return Err(inconsistent(
                &format!("states[{h:?}].patches"),
                "patch positions and ids do not match the patches".to_string(),
            ));
        }
    }
    if s.started && bodies.iter().any(|(h, _)| !s.states.contains(h)) {
        return Err(inconsistent(
            "states",
            "a body of a started run has no state",
        ));
    }
    check_contacts(s, obstacles)
}

/// The contact histories' keys name particles, patches and obstacles that exist.
fn check_contacts(s: &Saved<'_>, obstacles: usize) -> Result<(), CheckpointError> {
    let bodies = s.scene.bodies();
    let particles = |h| bodies.get(h).map_or(0, |b| b.particle_count());
    let patches = |h| s.states.get(h).map_or(0, |st| st.patches.len());
    let partner_ok = |p: Partner| match p {
        Partner::Obstacle(i) => i < obstacles,
        Partner::Body(_) => true,
    };
    let c = &s.contacts;
    let bad = |field: &str| {
        Err(inconsistent(
            &format!("contacts.{field}"),
            "a key names a particle, patch or obstacle that does not exist",
        ))
    };
    for &(a, i, b, j) in c.bumpers.history.keys().chain(c.bumpers.offsets.keys()) {
        if i as usize >= particles(a) || j as usize >= particles(b) {
            return bad("bumpers");
        }
    }
    for &(a, i, o) in c
        .obstacle_bumpers
        .history
        .keys()
        .chain(c.obstacle_bumpers.offsets.keys())
    {
        if i as usize >= particles(a) || o >= obstacles {
            return bad("obstacle_bumpers");
        }
    }
    for &(a, _, p) in c.patch_offsets.keys() {
        if p as usize >= patches(a) {
            return bad("patch_offsets");
        }
    }
    for (&(host, guest, j), e) in &c.deep_entries {
        if j as usize >= particles(guest) || e.patch as usize >= patches(host) {
            return bad("deep_entries");
        }
    }
    for &(a, o, p) in c.obstacle_entries.patches.keys() {
        if p as usize >= patches(a) || o >= obstacles {
            return bad("obstacle_entries.patches");
        }
    }
    for &(a, o, p) in c.obstacle_entries.particles.keys() {
        if p as usize >= particles(a) || o >= obstacles {
            return bad("obstacle_entries.particles");
        }
    }
    for &(a, partner, p) in c.sliders.keys() {
        if p as usize >= patches(a) || !partner_ok(partner) {
            return bad("sliders");
        }
    }
    for &(_, partner) in c.pair_history.keys().chain(c.touching.iter()) {
        if !partner_ok(partner) {
            return bad("pair_history");
        }
    }
    c.ledger
        .check(obstacles)
        .map_err(|reason| inconsistent("contacts.ledger", reason))
}
