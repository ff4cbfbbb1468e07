//! The simulation: a scene, obstacles and a configuration, stepped in time. [`Simulation::step`]
//! calls the stages of `pipeline/` in order (the crate docs list them with what each reads
//! and writes); the state they carry from step to step lives in `state.rs`.

use acme_collide::{Obstacle, SceneExtents, VoxelBroadphase};
use acme_core::{BodyBuilder, BodyHandle, Friction, Mode, Scene};
use acme_shape::{Dim, Real, Vector};

use crate::SimError;
use crate::config::{ContactModel, InternalDamping, SimConfig, TimestepRule};
use crate::dissipation::ContactDamping;
use crate::events::Event;
use crate::kinematics::{HoldId, Holds, Obstacles, PrescribedMotion, Reaction};
use crate::pipeline::damage::PieceNames;
use crate::pipeline::damage::Split;
use crate::pipeline::timestep::Lattice;
use crate::pipeline::watchdog::{Watchdog, scene_energy};
use crate::pipeline::{
    Pipeline, affected, backstop, contact, damage, events, motion, obstacles, prepare, sleep,
    springs, timestep,
};
use crate::report::{ContactForce, Energy, StepReport, WorkAccount};
use crate::state::{BodyStates, ContactState};
use crate::validate;

/// A scene stepped in time. See the crate docs for an example and the order of a step.
pub struct Simulation {
    pub(crate) scene: Scene,
    pub(crate) config: SimConfig,
    pub(crate) obstacles: Obstacles,
    /// The dimension the broadphases were made for.
    pub(crate) dim: Dim,
    pub(crate) time: Real,
    pub(crate) step: u64,
    /// The states and forces match the scene (false before the first step and after an edit).
    pub(crate) started: bool,
    /// The scene passed the invariants of the step (false after an edit until the next step).
    pub(crate) checked: bool,
    pub(crate) states: BodyStates,
    pub(crate) contacts: ContactState,
    pub(crate) pieces_named: PieceNames,
    pub(crate) pipeline: Pipeline,
    pub(crate) watchdog: Watchdog,
    /// The springs' dashpot power of the last force pass (W, ≤ 0).
    pub(crate) dashpot_power: Real,
    pub(crate) holds: Holds,
    /// The holds' power on the bodies at the last force pass (W).
    pub(crate) hold_power: Real,
    /// Scratch: the bodies that split in the last step.
    pub(crate) splits: Vec<Split>,
    pub(crate) events: Vec<Event>,
}

impl Simulation {
    /// A simulation of `scene` under `config`.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a bad configuration value (named),
    /// [`SimError::InvalidBody`] for a body that breaks an invariant of the step (see
    /// [`validate`](Self::validate)), [`SimError::ModeMismatch`] for a body built for the
    /// other mode, [`SimError::MissingSurface`] for a body without the embedded surface that
    /// the surface contact needs, and [`SimError::Collide`] for bad scene extents with the
    /// classic broadphase.
    pub fn new(scene: Scene, config: SimConfig) -> Result<Self, SimError> {
        validate_config(&config)?;
        let dim = scene.dim();
        validate::check_scene(&scene, dim)?;
        validate::check_modes(&scene, &config, |_| true)?;
        let voxels = if config.mode == Mode::Classic {
            let (min, max) = classic_extents(&scene)?;
            Some((SceneExtents { min, max }, config.voxels_per_axis))
        } else {
            None
        };
        Ok(Self {
            pipeline: Pipeline::new(dim, voxels)?,
            scene,
            config,
            obstacles: Obstacles::default(),
            dim,
            time: 0.0,
            step: 0,
            started: false,
            checked: true,
            states: BodyStates::new(),
            contacts: ContactState::default(),
            pieces_named: PieceNames::new(),
            watchdog: Watchdog::default(),
            dashpot_power: 0.0,
            holds: Holds::default(),
            hold_power: 0.0,
            splits: Vec::new(),
            events: Vec::new(),
        })
    }

    /// Adds a static obstacle; returns its index (as in [`Partner::Obstacle`](crate::Partner)).
    ///
    /// # Errors
    /// [`SimError::Collide`] when the obstacle is invalid (named field).
    pub fn add_obstacle(&mut self, obstacle: Obstacle) -> Result<usize, SimError> {
        obstacle.validate()?;
        Ok(self.obstacles.push(obstacle))
    }

    /// Adds an obstacle that moves on a prescribed path from now; returns its index.
    ///
    /// # Errors
    /// As [`add_obstacle`](Self::add_obstacle), and [`SimError::InvalidParameter`] for a
    /// velocity that is not finite.
    pub fn add_moving_obstacle(
        &mut self,
        obstacle: Obstacle,
        motion: PrescribedMotion,
    ) -> Result<usize, SimError> {
        let i = self.add_obstacle(obstacle)?;
        self.obstacles.set_motion(i, motion, self.time)?;
        Ok(i)
    }

    /// Sets how obstacle `i` moves from now on, from where it is now (a wall can stop, reverse
    /// or start moving mid-run).
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for no obstacle `i` or a velocity that is not finite.
    pub fn set_obstacle_motion(
        &mut self,
        i: usize,
        motion: PrescribedMotion,
    ) -> Result<(), SimError> {
        self.obstacles.set_motion(i, motion, self.time)
    }

    /// Sets the friction between obstacle `i` and every body (by default a body meets an
    /// obstacle with its own material's friction; friction acts in modern mode only).
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for no obstacle `i`; [`SimError::Core`] for a bad
    /// coefficient (named).
    pub fn set_obstacle_friction(&mut self, i: usize, friction: Friction) -> Result<(), SimError> {
        self.obstacles.set_friction(i, friction)
    }

    /// How obstacle `i` moves (`None` for no such obstacle).
    #[must_use]
    pub fn obstacle_motion(&self, i: usize) -> Option<&PrescribedMotion> {
        self.obstacles.motion(i)
    }

    /// How far obstacle `i` has travelled since it was added (m), and its velocity over the
    /// last step (m/s); `None` for no such obstacle.
    #[must_use]
    pub fn obstacle_travel(&self, i: usize) -> Option<(Vector, Vector)> {
        (i < self.obstacles.len()).then(|| (self.obstacles.travel(i), self.obstacles.velocity(i)))
    }

    /// Holds `particles` of body `body` on a prescribed motion from now (a clamp with
    /// [`PrescribedMotion::Static`], a grip moving at a velocity or on a path): they follow it
    /// from where they are, whatever the forces on them, and the hold takes those forces (see
    /// [`hold_reactions`](Self::hold_reactions)). They take the motion's velocity at once. A
    /// hold follows its particles into the pieces when the body breaks.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] (field `hold`) for no such body, no particle or one out
    /// of range; (field `hold motion`) for a velocity that is not finite.
    pub fn hold(
        &mut self,
        body: BodyHandle,
        particles: &[u32],
        motion: PrescribedMotion,
    ) -> Result<HoldId, SimError> {
        // A hold is an edit: bodies in rigid flight wake (pipeline/sleep.rs).
        sleep::wake_all(&mut self.states, self.config.gravity);
        let id = self
            .holds
            .add(&mut self.scene, body, particles, motion, self.time)?;
        self.rehold();
        Ok(id)
    }

    /// Sets how hold `id` moves from now on, from where its particles are.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for no such hold (or a released one) and a velocity that
    /// is not finite.
    pub fn set_hold_motion(
        &mut self,
        id: HoldId,
        motion: PrescribedMotion,
    ) -> Result<(), SimError> {
        sleep::wake_all(&mut self.states, self.config.gravity);
        self.holds
            .set_motion(&mut self.scene, id, motion, self.time)?;
        self.rehold();
        Ok(())
    }

    /// Lets hold `id`'s particles go.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for no such hold or one released already.
    pub fn release(&mut self, id: HoldId) -> Result<(), SimError> {
        self.holds.release(id)?;
        Ok(())
    }

    /// After a hold changed mid-run: its reactions from the last forces, its particles'
    /// accelerations cancelled (before the first step, the first force pass does it).
    fn rehold(&mut self) {
        if self.started {
            self.hold_power = self.holds.react(&self.scene, &mut self.states);
        }
    }

    /// Each hold's load from the bodies at the last force evaluation (force on the grip, and
    /// torque about its particles' centroid), by [`HoldId`] (zero for a released hold).
    #[must_use]
    pub fn hold_reactions(&self) -> &[Reaction] {
        &self.holds.reactions
    }

    /// The load of the bodies on each obstacle at the last force evaluation (force, and torque
    /// about its [`reference_point`](Obstacle::reference_point)), by obstacle index.
    #[must_use]
    pub fn obstacle_loads(&self) -> &[Reaction] {
        &self.contacts.ledger.obstacle_loads
    }

    /// The scene.
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The scene, to move or edit bodies between steps. Forces are recomputed at the next
    /// step, which first checks every body as [`validate`](Self::validate) does: an edit that
    /// breaks an invariant makes that step fail with [`SimError::InvalidBody`] (and
    /// [`energy`](Self::energy) and [`stability_bound`](Self::stability_bound) read NaN until
    /// it is undone). A body removed here takes everything the simulation kept for it along;
    /// one inserted starts afresh, even in a reused slot.
    pub fn scene_mut(&mut self) -> &mut Scene {
        self.started = false;
        self.checked = false;
        // An edit wakes every body in rigid flight (pipeline/sleep.rs).
        sleep::wake_all(&mut self.states, self.config.gravity);
        &mut self.scene
    }

    /// Whether body `h` is in rigid flight now ([`SimConfig::rigid_flight`]): asleep, it
    /// advances as a rigid translation, skipping every force and contact stage, until something
    /// comes within reach of it or an edit wakes it (false for no such body).
    #[must_use]
    pub fn in_rigid_flight(&self, h: BodyHandle) -> bool {
        self.states.get(h).is_some_and(|s| s.asleep())
    }

    /// The bodies in rigid flight now, in handle order (see
    /// [`in_rigid_flight`](Self::in_rigid_flight)).
    pub fn bodies_in_rigid_flight(&self) -> impl Iterator<Item = BodyHandle> + '_ {
        self.scene
            .iter()
            .map(|(h, _)| h)
            .filter(|h| self.in_rigid_flight(*h))
    }

    /// Checks every body against the invariants the step relies on: one entry per particle
    /// in every particle array, finite positions and velocities, positive finite masses;
    /// springs between two distinct particles at neighbouring lattice sites, with positive
    /// finite rest lengths and stiffnesses, and a spring table that matches them
    /// ([`acme_core::Body::rebuild_spring_table`]); surface patches tied to particles of the
    /// body, with finite weights; the body's dimension that of the scene (and the scene's that
    /// of this simulation); a positive finite cell size.
    ///
    /// # Errors
    /// [`SimError::InvalidBody`] naming the body (name and handle), the particle, spring or
    /// patch, the field and the reason; [`SimError::InvalidParameter`] (`scene.dim()`) when the
    /// scene's dimension was changed; [`SimError::ModeMismatch`] and
    /// [`SimError::MissingSurface`] for a body inserted since the last step that was built
    /// for the other mode or lacks the surface the contact model needs.
    pub fn validate(&self) -> Result<(), SimError> {
        validate::check_scene(&self.scene, self.dim)?;
        validate::check_modes(&self.scene, &self.config, |h| !self.states.contains(h))
    }

    /// Builds a body for this simulation's mode (see [`BodyBuilder::build`]) and inserts it:
    /// the one way to add a body that is sure to have what the mode needs. It takes part from
    /// the next step on, as an edit through [`scene_mut`](Self::scene_mut) does.
    ///
    /// # Errors
    /// [`SimError::Core`] when the body cannot be built (the builder's errors) or its
    /// dimension is not the scene's.
    pub fn add_body(&mut self, builder: &BodyBuilder) -> Result<BodyHandle, SimError> {
        let body = builder.build(self.config.mode)?;
        let handle = self.scene_mut().insert(body)?;
        Ok(handle)
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The obstacles.
    #[must_use]
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles.current
    }

    /// Simulated time (s).
    #[must_use]
    pub fn time(&self) -> Real {
        self.time
    }

    /// Steps done.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// Takes the events of the steps since the last call.
    pub fn drain_events(&mut self) -> Vec<Event> {
        std::mem::take(&mut self.events)
    }

    /// The contact forces of the last step: one record per body pair (under the lower
    /// handle) and per body–obstacle contact that touched at the end of the step, and one of
    /// zero force for each that touched at its start only (its impulse is the step's first
    /// half), sorted by body and partner. Empty before the first step. Together the
    /// impulses of a body are the momentum its contacts gave it in the step (see
    /// [`ContactForce::impulse`]); after a body splits, the next step's records of the parent
    /// (a dead handle) carry the first half-step and the pieces' the second.
    #[must_use]
    pub fn contact_forces(&self) -> &[ContactForce] {
        self.contacts.ledger.records()
    }

    /// Energy of the scene now (NaN in every field while an edit through
    /// [`scene_mut`](Self::scene_mut) breaks an invariant, see [`validate`](Self::validate)).
    #[must_use]
    pub fn energy(&self) -> Energy {
        if !self.checked && self.validate().is_err() {
            return Energy {
                kinetic: Real::NAN,
                spring: Real::NAN,
                gravity: Real::NAN,
                contact: Real::NAN,
            };
        }
        Energy {
            contact: self.contacts.ledger.contact_energy,
            ..scene_energy(self.scene.bodies(), &self.states, &self.config)
        }
    }

    /// The stability bound now: 2/ω_max, with the contacts of the last force evaluation, and
    /// shortened by `√(1 + ζ²) − ζ` for the damping ratio ζ the internal dashpot gives ω_max
    /// (NaN while an edit breaks an invariant, as for [`energy`](Self::energy)).
    #[must_use]
    pub fn stability_bound(&self) -> Real {
        let lattice = if self.started {
            Lattice::Stored
        } else {
            if !self.checked && self.validate().is_err() {
                return Real::NAN;
            }
            Lattice::Fresh {
                classic: self.classic_extension_law(),
            }
        };
        timestep::stability_bound(self.scene.bodies(), &self.states, lattice, &self.config)
    }

    fn classic_extension_law(&self) -> bool {
        self.config.damping == ContactDamping::ClassicSpring
    }

    /// One step: the stages in the order of the crate docs. Returns what it did.
    ///
    /// # Errors
    /// [`SimError::InvalidBody`] when an edit through [`scene_mut`](Self::scene_mut) broke an
    /// invariant, [`SimError::UnstableTimestep`] for a fixed step above the bound,
    /// [`SimError::Unstable`] when the watchdog sees a NaN or an energy blow-up (naming the
    /// body, the particle and the step), and contact-detection errors.
    pub fn step(&mut self) -> Result<StepReport, SimError> {
        if !self.started {
            self.start()?;
        }
        let dt = timestep::choose_dt(
            &self.config,
            self.scene.bodies(),
            &self.states,
            self.obstacles.velocities(),
            &mut self.pipeline.hold,
        )?;
        motion::drift(&mut self.scene, &mut self.states, self.config.gravity, dt);
        self.obstacles.advance(self.time + dt, dt)?;
        let hold_start = self.hold_power;
        self.holds.advance(&mut self.scene, self.time + dt, dt)?;
        sleep::wake(
            self.scene.bodies(),
            &mut self.states,
            &self.obstacles.current,
            &self.config,
            &mut self.pipeline.boxes,
        );
        // The walls' power with the loads of the step's start, at this step's velocities.
        let external_start = self.external_power();
        if self.config.skip_unaffected {
            affected::advance_front(self.scene.bodies(), &mut self.states);
        }
        // Without a live hold nothing touches the accelerations between the force pass and the
        // kick: they are computed in the kick's pass (the same bits, one pass fewer).
        let fuse = !self.holds.any();
        self.force_pass(dt, !fuse)?;
        if fuse {
            motion::accelerate_and_kick(
                &mut self.scene,
                &mut self.states,
                self.config.gravity,
                self.config.integrator,
                dt,
            );
        } else {
            motion::kick(
                &mut self.scene,
                &mut self.states,
                self.config.gravity,
                self.config.integrator,
                dt,
            );
        }
        self.time += dt;
        self.step += 1;
        let damage_work = damage::damage_and_split(
            &mut self.scene,
            &mut self.states,
            &mut self.contacts,
            &mut self.pieces_named,
            &mut self.events,
            self.step,
            self.config.skip_unaffected,
            &mut self.splits,
        )?;
        for (parent, pieces) in &self.splits {
            self.holds.follow_split(*parent, pieces);
        }
        if self.splits.is_empty() {
            sleep::settle(
                &mut self.scene,
                &mut self.states,
                &self.obstacles.current,
                &self.holds,
                &self.config,
                &self.pipeline.boxes,
            );
        }
        let hold_work = 0.5 * (hold_start + self.hold_power) * dt
            + std::mem::take(&mut self.holds.pending_work);
        let report = StepReport {
            dt,
            time: self.time,
            step: self.step,
            contact_force: self.contacts.ledger.body_total,
            obstacle_force: self.contacts.ledger.obstacle_total,
            damping_work: self.contacts.ledger.damping_work,
            friction_work: self.contacts.ledger.friction_work,
            internal_damping_work: self.dashpot_power * dt,
            external_work: 0.5 * (external_start + self.external_power()) * dt + hold_work,
            damage_work,
            rigid_flight: self.states.iter().filter(|(_, s)| s.asleep()).count(),
        };
        let mut checked = self.watchdog.check(
            self.scene.bodies(),
            &self.states,
            &self.config,
            &report,
            self.contacts.ledger.contact_energy,
        );
        if let (Err(SimError::Unstable { reason, .. }), TimestepRule::FixedUnchecked(_)) =
            (&mut checked, self.config.timestep)
        {
            // An unchecked fixed step is the usual cause: say how far past the bound it is.
            let bound = self.stability_bound();
            *reason = format!(
                "{reason}; the fixed unchecked step {dt:e} s is {:.3} × the stability bound \
                 {bound:e} s",
                dt / bound
            );
        }
        checked?;
        Ok(report)
    }

    /// The energy account since the first step: the energy then and now, the work of the
    /// contact damping, the springs' dashpots and damage, and the residual no force accounts
    /// for ([`WorkAccount::residual`]). Before the first step, every work is zero. NaN while an
    /// edit breaks an invariant, as for [`energy`](Self::energy).
    #[must_use]
    pub fn work(&self) -> WorkAccount {
        let now = self.energy();
        if !self.started {
            return WorkAccount {
                start: now.total(),
                now: now.total(),
                scale: now.kinetic + now.spring + now.contact,
                ..WorkAccount::default()
            };
        }
        self.watchdog.account(now)
    }

    /// The power of the moving obstacles on the bodies at the last force evaluation (W): each
    /// obstacle's force on the bodies times its velocity.
    fn external_power(&self) -> Real {
        self.contacts
            .ledger
            .obstacle_loads
            .iter()
            .enumerate()
            .map(|(i, load)| -load.force.dot(self.obstacles.velocity(i)))
            .sum()
    }

    /// Steps until `time` is reached or passed; returns the number of steps.
    ///
    /// # Errors
    /// As [`step`](Self::step).
    pub fn run_until(&mut self, time: Real) -> Result<u64, SimError> {
        let start = self.step;
        while self.time < time {
            self.step()?;
        }
        Ok(self.step - start)
    }

    /// Before the first step and after an edit: the invariants, the states brought in line
    /// with the bodies, the forces at the current positions and the watchdog's account.
    fn start(&mut self) -> Result<(), SimError> {
        // A (re)started run holds no step from before: it starts as a fresh one would.
        self.pipeline.hold = Default::default();
        if !self.checked {
            self.validate()?;
            self.holds.check(&self.scene)?;
            self.match_extents()?;
            self.checked = true;
        }
        let classic = self.classic_extension_law();
        prepare::sync_states(
            self.scene.bodies(),
            &mut self.states,
            &mut self.contacts,
            classic,
        );
        if self.config.skip_unaffected {
            affected::advance_front(self.scene.bodies(), &mut self.states);
        }
        sleep::refresh_boxes(self.scene.bodies(), &self.states, &mut self.pipeline.boxes);
        self.force_pass(0.0, true)?;
        self.watchdog.reset(
            Energy {
                contact: self.contacts.ledger.contact_energy,
                ..scene_energy(self.scene.bodies(), &self.states, &self.config)
            },
            self.scene.bodies(),
        );
        self.started = true;
        Ok(())
    }

    /// The classic voxel grid follows edited scene extents (the pairs it finds do not depend
    /// on the grid, only the work does).
    fn match_extents(&mut self) -> Result<(), SimError> {
        let voxel = &mut self.pipeline.broadphase.voxel;
        let Some(current) = voxel.as_ref().map(|v| v.extents()) else {
            return Ok(());
        };
        let (min, max) = classic_extents(&self.scene)?;
        let extents = SceneExtents { min, max };
        if current != extents {
            *voxel = Some(VoxelBroadphase::new(
                self.dim,
                extents,
                self.config.voxels_per_axis,
            )?);
        }
        Ok(())
    }

    /// The force pass: forces and accelerations at the current positions. `dt` > 0 inside a
    /// step: velocity-dependent forces then use the half-step velocity `v + ½·a·dt`. Without
    /// `accelerations` the forces alone: the caller computes the accelerations with the kick.
    fn force_pass(&mut self, dt: Real, accelerations: bool) -> Result<(), SimError> {
        let bodies = self.scene.bodies();
        let c = &mut self.contacts;
        self.dashpot_power = springs::spring_pass(bodies, &mut self.states, &self.config, dt);
        c.ledger.begin();
        let mut touching = std::mem::take(&mut self.pipeline.touching);
        // The sliders of the last pass are read while this pass's are written into the spare
        // map (its memory kept from pass to pass).
        let sliders_then = std::mem::replace(
            &mut c.sliders,
            std::mem::take(&mut self.pipeline.spare_sliders),
        );
        contact::body_contacts(
            bodies,
            &mut self.states,
            &mut c.bumpers,
            &mut c.patch_offsets,
            &mut c.pair_history,
            (&sliders_then, &mut c.sliders),
            &mut c.ledger,
            &mut self.pipeline.broadphase,
            &self.pipeline.boxes,
            &self.config,
            dt,
            &mut touching,
        )?;
        backstop::backstop(
            bodies,
            &mut self.states,
            &mut c.deep_entries,
            &mut c.ledger,
            &mut self.pipeline.backstop_scratch,
            &self.config,
            dt,
            &mut touching,
        )?;
        obstacles::obstacle_contacts(
            bodies,
            &self.obstacles,
            &mut self.states,
            &mut c.obstacle_bumpers,
            &mut c.pair_history,
            (&sliders_then, &mut c.sliders),
            &mut c.obstacle_entries,
            &mut c.ledger,
            &mut self.pipeline.obstacle_scratch,
            &self.config,
            dt,
            &mut touching,
        )?;
        events::update_touching(
            &mut c.touching,
            &mut touching,
            &mut c.pair_history,
            &mut self.events,
            self.step,
        );
        self.pipeline.touching = touching;
        let mut spare = sliders_then;
        spare.clear();
        self.pipeline.spare_sliders = spare;
        c.ledger.close(dt, self.config.integrator);
        if accelerations {
            springs::accelerations(bodies, &mut self.states, self.config.gravity);
        }
        self.hold_power = self.holds.react(&self.scene, &mut self.states);
        Ok(())
    }
}

pub(crate) fn validate_config(c: &SimConfig) -> Result<(), SimError> {
    let bad =
        |field: &'static str, reason: String| Err(SimError::InvalidParameter { field, reason });
    match c.timestep {
        TimestepRule::Displacement { trial, rho } => {
            if !(trial.is_finite() && trial > 0.0) {
                return bad(
                    "timestep.trial",
                    format!("must be positive and finite, got {trial}"),
                );
            }
            if !(rho.is_finite() && rho > 0.0 && rho <= 1.0) {
                return bad("timestep.rho", format!("must be in (0, 1], got {rho}"));
            }
        }
        TimestepRule::Stable { rho, safety } => {
            if !(rho.is_finite() && rho > 0.0 && rho <= 1.0) {
                return bad("timestep.rho", format!("must be in (0, 1], got {rho}"));
            }
            if !(safety.is_finite() && safety > 0.0 && safety < 1.0) {
                return bad(
                    "timestep.safety",
                    format!("must be in (0, 1), got {safety}"),
                );
            }
        }
        TimestepRule::Fixed(dt) | TimestepRule::FixedUnchecked(dt) => {
            if !(dt.is_finite() && dt > 0.0) {
                return bad(
                    "timestep",
                    format!("a fixed step must be positive and finite, got {dt}"),
                );
            }
        }
    }
    match c.contact {
        ContactModel::Bumper { tolerance: Some(t) } if !(t.is_finite() && t > 0.0) => {
            return bad(
                "contact.tolerance",
                format!("must be positive and finite, got {t}"),
            );
        }
        ContactModel::Surface { beta } if !(beta.is_finite() && beta > 0.0) => {
            return bad(
                "contact.beta",
                format!("must be positive and finite, got {beta}"),
            );
        }
        _ => {}
    }
    if let InternalDamping::Ratio(z) = c.internal_damping
        && !(z.is_finite() && z >= 0.0)
    {
        return bad(
            "internal_damping",
            format!("the ratio must be ≥ 0 and finite, got {z}"),
        );
    }
    for pair in &c.friction_pairs {
        pair.friction.validate()?;
    }
    if !c.gravity.is_finite() {
        return bad("gravity", "must be finite".into());
    }
    if !(c.energy_blowup.is_finite() && c.energy_blowup > 1.0) {
        return bad(
            "energy_blowup",
            format!("must be > 1, got {}", c.energy_blowup),
        );
    }
    if let Some(b) = c.energy_balance
        && !(b.is_finite() && b > 0.0)
    {
        return bad(
            "energy_balance",
            format!("must be positive and finite, got {b}"),
        );
    }
    if let Some(s) = c.rigid_flight
        && !(s.is_finite() && s >= 0.0)
    {
        return bad(
            "rigid_flight",
            format!("the strain threshold must be ≥ 0 and finite, got {s}"),
        );
    }
    if c.voxels_per_axis == 0 {
        return bad("voxels_per_axis", "must be at least 1".into());
    }
    Ok(())
}

/// The scene box that classic mode's voxel broadphase divides into voxels.
pub(crate) fn classic_extents(
    scene: &Scene,
) -> Result<(acme_shape::Vector, acme_shape::Vector), SimError> {
    scene.extents().ok_or(SimError::InvalidParameter {
        field: "scene.extents",
        reason: "classic mode divides the scene box into voxels: give the scene extents \
                 (Scene::with_extents)"
            .into(),
    })
}
