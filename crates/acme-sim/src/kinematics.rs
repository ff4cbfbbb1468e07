//! Prescribed motion: obstacles that move on a path (a piston, a moving wall), particles held
//! fixed or moved (a clamp, a grip: displacement boundary conditions), and the reactions the
//! bodies put on each.
//!
//! The bodies push on an obstacle or a hold but do not move it. An obstacle at time t is where
//! it was placed translated by its motion's displacement; its velocity enters the contact (the
//! approach of a body and a moving wall is their relative motion). Held particles follow their
//! hold's displacement from where they were when it was set, whatever the forces on them. The
//! work either does on the bodies is booked as external work in the energy account
//! ([`WorkAccount::external`](crate::WorkAccount::external)).

use std::fmt;
use std::sync::Arc;

use acme_collide::Obstacle;
use acme_shape::{Real, Vector};
use serde::{Deserialize, Serialize};

use crate::SimError;

/// How an obstacle or a set of held particles moves, from where it is when the motion is set
/// ([`Simulation::set_obstacle_motion`](crate::Simulation::set_obstacle_motion),
/// [`Simulation::hold`](crate::Simulation::hold)).
#[derive(Clone, Default)]
pub enum PrescribedMotion {
    /// It stays where it is (the default).
    #[default]
    Static,
    /// It translates at this constant velocity (m/s).
    Velocity(Vector),
    /// It translates by `path(τ) − path(0)` (m), τ the simulated time since the motion was set;
    /// its velocity over a step is the displacement over the step divided by its length.
    Path(Arc<dyn Fn(Real) -> Vector + Send + Sync>),
    /// It translates by a piecewise-linear displacement through `(τ, d)` points (s, m), τ the
    /// simulated time since the motion was set: `d(τ) − d(0)`, linear between points, the
    /// first point's before it and the last point's after it (the motion stops there). Times
    /// strictly increasing, everything finite, at least one point. Unlike a
    /// [`Path`](Self::Path) it is plain data: a scene file can give it and a checkpoint can
    /// save it.
    Keyframes(Vec<(Real, Vector)>),
}

impl fmt::Debug for PrescribedMotion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Static => f.write_str("Static"),
            Self::Velocity(v) => f.debug_tuple("Velocity").field(v).finish(),
            Self::Path(_) => f.write_str("Path(..)"),
            Self::Keyframes(k) => f.debug_tuple("Keyframes").field(k).finish(),
        }
    }
}

/// The data a [`PrescribedMotion`] is saved as: every variant but a closure
/// [`Path`](PrescribedMotion::Path), which cannot be written (saving one is an error that says
/// so; give the path as [`Keyframes`](PrescribedMotion::Keyframes) to save it).
#[derive(Serialize, Deserialize)]
enum MotionData {
    Static,
    Velocity(Vector),
    Keyframes(Vec<(Real, Vector)>),
}

impl Serialize for PrescribedMotion {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let data = match self {
            Self::Static => MotionData::Static,
            Self::Velocity(v) => MotionData::Velocity(*v),
            Self::Keyframes(k) => MotionData::Keyframes(k.clone()),
            Self::Path(_) => {
                return Err(serde::ser::Error::custom(
                    "a PrescribedMotion::Path is a closure and cannot be saved: give the path \
                     as PrescribedMotion::Keyframes",
                ));
            }
        };
        data.serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for PrescribedMotion {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let motion = match MotionData::deserialize(deserializer)? {
            MotionData::Static => Self::Static,
            MotionData::Velocity(v) => Self::Velocity(v),
            MotionData::Keyframes(k) => Self::Keyframes(k),
        };
        motion
            .checked_velocity("motion")
            .map_err(|e| serde::de::Error::custom(e.to_string()))?;
        Ok(motion)
    }
}

impl PrescribedMotion {
    /// The displacement τ seconds after the motion was set.
    pub(crate) fn displacement(&self, tau: Real) -> Vector {
        match self {
            Self::Static => Vector::ZERO,
            Self::Velocity(v) => *v * tau,
            Self::Path(path) => path(tau) - path(0.0),
            Self::Keyframes(points) => interpolate(points, tau) - interpolate(points, 0.0),
        }
    }

    /// The velocity it starts with: a constant one's, zero otherwise (a path's is known only
    /// after a step).
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming `field` for a velocity that is not finite.
    fn checked_velocity(&self, field: &'static str) -> Result<Vector, SimError> {
        match self {
            Self::Velocity(v) if !v.is_finite() => Err(SimError::InvalidParameter {
                field,
                reason: format!("the velocity {v} is not finite"),
            }),
            Self::Velocity(v) => Ok(*v),
            Self::Keyframes(points) => check_keyframes(points, field).map(|()| Vector::ZERO),
            _ => Ok(Vector::ZERO),
        }
    }

    /// One step of length `dt` ending at `t`, for a motion set at `since` and displaced by
    /// `offset` at the step's start: the new displacement and the velocity over the step
    /// (a constant velocity exactly).
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming `field` when a path gives a value that is not
    /// finite.
    fn advance(
        &self,
        since: Real,
        offset: Vector,
        t: Real,
        dt: Real,
        field: &'static str,
    ) -> Result<(Vector, Vector), SimError> {
        let next = self.displacement(t - since);
        if !next.is_finite() {
            return Err(SimError::InvalidParameter {
                field,
                reason: format!("the path gives {next} at t = {t:e} s"),
            });
        }
        let velocity = match self {
            Self::Velocity(v) => *v,
            _ => (next - offset) / dt,
        };
        Ok((next, velocity))
    }
}

/// The displacement of piecewise-linear `points` at τ (the end points' outside them).
fn interpolate(points: &[(Real, Vector)], tau: Real) -> Vector {
    let Some(&(t0, d0)) = points.first() else {
        return Vector::ZERO;
    };
    if tau <= t0 {
        return d0;
    }
    // The first point at or after τ; the segment before it holds τ.
    let k = points.partition_point(|&(t, _)| t < tau);
    match (points.get(k.wrapping_sub(1)), points.get(k)) {
        (Some(&(ta, da)), Some(&(tb, db))) => {
            let s = (tau - ta) / (tb - ta);
            da + (db - da) * s
        }
        _ => points[points.len() - 1].1,
    }
}

/// Checks keyframes: at least one point, all finite, times strictly increasing.
fn check_keyframes(points: &[(Real, Vector)], field: &'static str) -> Result<(), SimError> {
    let bad = |reason: String| Err(SimError::InvalidParameter { field, reason });
    if points.is_empty() {
        return bad("the keyframes are empty: give at least one (time, displacement)".into());
    }
    for (k, &(t, d)) in points.iter().enumerate() {
        if !t.is_finite() || !d.is_finite() {
            return bad(format!("keyframe {k} ({t:e} s, {d}) is not finite"));
        }
        if k > 0 && t <= points[k - 1].0 {
            return bad(format!(
                "keyframe {k}'s time {t:e} s does not come after keyframe {}'s {:e} s",
                k - 1,
                points[k - 1].0
            ));
        }
    }
    Ok(())
}

/// The load the bodies put on one obstacle or hold in the last force evaluation: the force (N)
/// and the torque (N·m) — about the obstacle's [`reference_point`](Obstacle::reference_point),
/// or about the held particles' centroid. To keep it on its path, whatever moves it must apply
/// the opposite.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Reaction {
    /// Force on the obstacle (N).
    pub force: Vector,
    /// Torque on the obstacle about its reference point (N·m).
    pub torque: Vector,
}

impl Reaction {
    /// Adds the reaction of a force `on_body` that acts on a body at `point`, for an obstacle
    /// whose reference point is `reference`.
    pub(crate) fn react(&mut self, on_body: Vector, point: Vector, reference: Vector) {
        self.force -= on_body;
        self.torque -= (point - reference).cross(on_body);
    }

    /// Adds another load on the same obstacle.
    pub(crate) fn add(&mut self, other: Self) {
        self.force += other.force;
        self.torque += other.torque;
    }
}

/// One obstacle: where it was placed, how it moves, where it is now.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Placed {
    /// Where it was when its motion was last set.
    base: Obstacle,
    motion: PrescribedMotion,
    /// When its motion was last set (s).
    since: Real,
    /// Its displacement from `base` now (m).
    offset: Vector,
    /// Its displacement from where it was added to `base` (m).
    travel_to_base: Vector,
    /// Its velocity over the last step (m/s).
    velocity: Vector,
}

/// The scene's obstacles: what the contact stage reads (`current`, `velocity`, `offset`).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct Obstacles {
    placed: Vec<Placed>,
    /// Friction set for an obstacle (else a body's own material's against it).
    friction: Vec<Option<acme_core::Friction>>,
    /// Each obstacle where it is now.
    pub(crate) current: Vec<Obstacle>,
}

impl Obstacles {
    /// Adds a static obstacle; returns its index.
    pub(crate) fn push(&mut self, obstacle: Obstacle) -> usize {
        self.placed.push(Placed {
            base: obstacle.clone(),
            motion: PrescribedMotion::Static,
            since: 0.0,
            offset: Vector::ZERO,
            travel_to_base: Vector::ZERO,
            velocity: Vector::ZERO,
        });
        self.current.push(obstacle);
        self.friction.push(None);
        self.current.len() - 1
    }

    pub(crate) fn len(&self) -> usize {
        self.current.len()
    }

    pub(crate) fn is_empty(&self) -> bool {
        self.current.is_empty()
    }

    /// Sets obstacle `i`'s motion from where it is at time `now`.
    pub(crate) fn set_motion(
        &mut self,
        i: usize,
        motion: PrescribedMotion,
        now: Real,
    ) -> Result<(), SimError> {
        let count = self.len();
        let p = self
            .placed
            .get_mut(i)
            .ok_or_else(|| SimError::InvalidParameter {
                field: "obstacle",
                reason: format!("no obstacle {i} (there are {count})"),
            })?;
        let velocity = motion.checked_velocity("obstacle motion")?;
        p.base = self.current[i].clone();
        p.travel_to_base += p.offset;
        p.offset = Vector::ZERO;
        p.since = now;
        p.velocity = velocity;
        p.motion = motion;
        Ok(())
    }

    /// Moves every moving obstacle to time `t` (the end of a step of length `dt`).
    pub(crate) fn advance(&mut self, t: Real, dt: Real) -> Result<(), SimError> {
        for (p, current) in self.placed.iter_mut().zip(&mut self.current) {
            if matches!(p.motion, PrescribedMotion::Static) {
                continue;
            }
            let (offset, velocity) =
                p.motion
                    .advance(p.since, p.offset, t, dt, "obstacle motion")?;
            p.velocity = velocity;
            p.offset = offset;
            *current = p.base.translated(offset);
        }
        Ok(())
    }

    /// Every obstacle's velocity over the last step (m/s). The step after a motion changes
    /// uses the new velocity for a constant one (a path's is known only after the step).
    pub(crate) fn velocities(&self) -> impl Iterator<Item = Vector> + '_ {
        self.placed.iter().map(|p| p.velocity)
    }

    /// Velocity of obstacle `i` over the last step (m/s).
    pub(crate) fn velocity(&self, i: usize) -> Vector {
        self.placed[i].velocity
    }

    /// Displacement of obstacle `i` from where it was added (m): contact histories measure a
    /// body's approach to the obstacle relative to it.
    pub(crate) fn travel(&self, i: usize) -> Vector {
        self.placed[i].travel_to_base + self.placed[i].offset
    }

    /// The friction set for obstacle `i`, if any.
    pub(crate) fn friction(&self, i: usize) -> Option<acme_core::Friction> {
        self.friction.get(i).copied().flatten()
    }

    /// Sets obstacle `i`'s friction against every body.
    pub(crate) fn set_friction(
        &mut self,
        i: usize,
        friction: acme_core::Friction,
    ) -> Result<(), SimError> {
        friction.validate()?;
        let count = self.len();
        let slot = self
            .friction
            .get_mut(i)
            .ok_or_else(|| SimError::InvalidParameter {
                field: "obstacle",
                reason: format!("no obstacle {i} (there are {count})"),
            })?;
        *slot = Some(friction);
        Ok(())
    }

    /// Checks a read-back set (a checkpoint): one placement, friction and current shape per
    /// obstacle, each valid; returns the count.
    pub(crate) fn check(&self) -> Result<usize, SimError> {
        let n = self.current.len();
        if self.placed.len() != n || self.friction.len() != n {
            return Err(SimError::InvalidParameter {
                field: "obstacles",
                reason: format!(
                    "{} placements and {} frictions for {n} obstacles",
                    self.placed.len(),
                    self.friction.len()
                ),
            });
        }
        for f in self.friction.iter().flatten() {
            f.validate()?;
        }
        for (p, current) in self.placed.iter().zip(&self.current) {
            p.base.validate()?;
            current.validate()?;
            p.motion.checked_velocity("obstacle motion")?;
            let finite = p.since.is_finite()
                && p.offset.is_finite()
                && p.travel_to_base.is_finite()
                && p.velocity.is_finite();
            if !finite {
                return Err(SimError::InvalidParameter {
                    field: "obstacles",
                    reason: "a placement that is not finite".into(),
                });
            }
        }
        Ok(n)
    }

    /// The first obstacle that moves on a closure path (which a checkpoint cannot save).
    pub(crate) fn closure_path(&self) -> Option<usize> {
        self.placed
            .iter()
            .position(|p| matches!(p.motion, PrescribedMotion::Path(_)))
    }

    /// Motion of obstacle `i`.
    pub(crate) fn motion(&self, i: usize) -> Option<&PrescribedMotion> {
        self.placed.get(i).map(|p| &p.motion)
    }
}

/// Names a hold made by [`Simulation::hold`](crate::Simulation::hold).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct HoldId(pub(crate) usize);

impl HoldId {
    /// Its index in [`Simulation::hold_reactions`](crate::Simulation::hold_reactions).
    #[must_use]
    pub fn index(self) -> usize {
        self.0
    }
}

/// Particles of one body held on a prescribed motion.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Held {
    body: acme_core::BodyHandle,
    /// The held particles and where each was when the motion was set.
    particles: Vec<(u32, Vector)>,
}

/// One hold: its particles (on one body, or on the pieces it broke into) and its motion.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Hold {
    parts: Vec<Held>,
    motion: PrescribedMotion,
    since: Real,
    offset: Vector,
    velocity: Vector,
    reaction: Reaction,
}

/// Every hold of a simulation, by id (a released hold leaves a gap).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct Holds {
    list: Vec<Option<Hold>>,
    /// Reactions by id, refreshed at every force pass (zero for a released hold).
    pub(crate) reactions: Vec<Reaction>,
    /// Energy the holds put in by setting velocities since the last step (J).
    pub(crate) pending_work: Real,
}

impl Holds {
    /// Holds `particles` of `body` on `motion` from now: the particles take the motion's
    /// velocity at once (the change of their kinetic energy is booked as external work).
    pub(crate) fn add(
        &mut self,
        bodies: &mut acme_core::Scene,
        body: acme_core::BodyHandle,
        particles: &[u32],
        motion: PrescribedMotion,
        now: Real,
    ) -> Result<HoldId, SimError> {
        let bad = |reason: String| SimError::InvalidParameter {
            field: "hold",
            reason,
        };
        let b = bodies
            .get_mut(body)
            .ok_or_else(|| bad(format!("no body with handle {body:?}")))?;
        if particles.is_empty() {
            return Err(bad("no particle to hold".into()));
        }
        let n = b.particle_count();
        if let Some(&p) = particles.iter().find(|&&p| p as usize >= n) {
            return Err(bad(format!(
                "particle {p} is out of range: body `{}` has {n}",
                b.name
            )));
        }
        let velocity = motion.checked_velocity("hold motion")?;
        let mut list: Vec<u32> = particles.to_vec();
        list.sort_unstable();
        list.dedup();
        let held = Held {
            body,
            particles: list
                .iter()
                .map(|&p| (p, b.particles.position[p as usize]))
                .collect(),
        };
        let mut hold = Hold {
            parts: vec![held],
            motion,
            since: now,
            offset: Vector::ZERO,
            velocity,
            reaction: Reaction::default(),
        };
        self.pending_work += set_velocities(bodies, &mut hold);
        self.list.push(Some(hold));
        self.reactions.push(Reaction::default());
        Ok(HoldId(self.list.len() - 1))
    }

    /// Sets hold `id`'s motion from now, from where its particles are.
    pub(crate) fn set_motion(
        &mut self,
        bodies: &mut acme_core::Scene,
        id: HoldId,
        motion: PrescribedMotion,
        now: Real,
    ) -> Result<(), SimError> {
        let velocity = motion.checked_velocity("hold motion")?;
        let hold = self.get_mut(id)?;
        for part in &mut hold.parts {
            if let Some(b) = bodies.get(part.body) {
                for (p, x0) in &mut part.particles {
                    *x0 = b.particles.position[*p as usize];
                }
            }
        }
        hold.motion = motion;
        hold.since = now;
        hold.offset = Vector::ZERO;
        hold.velocity = velocity;
        let work = set_velocities(bodies, hold);
        self.pending_work += work;
        Ok(())
    }

    /// Lets hold `id`'s particles go.
    pub(crate) fn release(&mut self, id: HoldId) -> Result<(), SimError> {
        self.get_mut(id)?;
        self.list[id.0] = None;
        self.reactions[id.0] = Reaction::default();
        Ok(())
    }

    fn get_mut(&mut self, id: HoldId) -> Result<&mut Hold, SimError> {
        let count = self.list.len();
        self.list
            .get_mut(id.0)
            .and_then(Option::as_mut)
            .ok_or_else(|| SimError::InvalidParameter {
                field: "hold",
                reason: format!("no hold {} (made {count}, released ones included)", id.0),
            })
    }

    /// The holds' motion over a step ending at `t`: held particles go where their motion
    /// puts them, at its velocity over the step.
    pub(crate) fn advance(
        &mut self,
        bodies: &mut acme_core::Scene,
        t: Real,
        dt: Real,
    ) -> Result<(), SimError> {
        for hold in self.list.iter_mut().flatten() {
            let (offset, velocity) =
                hold.motion
                    .advance(hold.since, hold.offset, t, dt, "hold motion")?;
            hold.velocity = velocity;
            hold.offset = offset;
            for part in &hold.parts {
                if let Some(b) = bodies.get_mut(part.body) {
                    for (p, x0) in &part.particles {
                        b.particles.position[*p as usize] = *x0 + offset;
                        b.particles.velocity[*p as usize] = hold.velocity;
                    }
                }
            }
        }
        Ok(())
    }

    /// After the force pass: each hold's reaction from the forces on its particles, and their
    /// accelerations cancelled (the hold takes the force). Returns the holds' power on the
    /// bodies, `−Σ f·v` (W).
    pub(crate) fn react(
        &mut self,
        bodies: &acme_core::Scene,
        states: &mut crate::state::BodyStates,
    ) -> Real {
        let mut power = 0.0;
        for (hold, reaction) in self.list.iter_mut().zip(&mut self.reactions) {
            let Some(hold) = hold else {
                continue;
            };
            let (mut centroid, mut count) = (Vector::ZERO, 0.0_f64);
            for part in &hold.parts {
                if let Some(b) = bodies.get(part.body) {
                    for (p, _) in &part.particles {
                        centroid += b.particles.position[*p as usize];
                        count += 1.0;
                    }
                }
            }
            let centroid = centroid / count.max(1.0);
            let mut r = Reaction::default();
            for part in &hold.parts {
                let (Some(b), Some(st)) = (bodies.get(part.body), states.get_mut(part.body)) else {
                    continue;
                };
                for (p, _) in &part.particles {
                    let i = *p as usize;
                    let f = st.force[i];
                    // The bodies' load on the grip is the force on its particles.
                    r.force += f;
                    r.torque += (b.particles.position[i] - centroid).cross(f);
                    power -= f.dot(hold.velocity);
                    st.accel[i] = Vector::ZERO;
                }
            }
            hold.reaction = r;
            *reaction = r;
        }
        power
    }

    /// Whether any hold is live (a released one is not): without one, nothing changes the
    /// accelerations between the force pass and the kick, which may then be fused.
    pub(crate) fn any(&self) -> bool {
        self.list.iter().any(Option::is_some)
    }

    /// Whether a live hold has particles of `body`.
    pub(crate) fn holds_body(&self, body: acme_core::BodyHandle) -> bool {
        self.list
            .iter()
            .flatten()
            .any(|h| h.parts.iter().any(|p| p.body == body))
    }

    /// The first hold that moves on a closure path (which a checkpoint cannot save).
    pub(crate) fn closure_path(&self) -> Option<usize> {
        self.list
            .iter()
            .position(|h| matches!(h, Some(h) if matches!(h.motion, PrescribedMotion::Path(_))))
    }

    /// Checks a read-back set (a checkpoint): one reaction per hold, motions valid.
    pub(crate) fn check_own(&self) -> Result<(), SimError> {
        if self.reactions.len() != self.list.len() {
            return Err(SimError::InvalidParameter {
                field: "hold",
                reason: format!(
                    "{} reactions for {} holds",
                    self.reactions.len(),
                    self.list.len()
                ),
            });
        }
        for hold in self.list.iter().flatten() {
            hold.motion.checked_velocity("hold motion")?;
        }
        Ok(())
    }

    /// Checks that every held particle exists (after an edit of the scene).
    pub(crate) fn check(&self, bodies: &acme_core::Scene) -> Result<(), SimError> {
        for (id, hold) in self.list.iter().enumerate() {
            for part in hold.iter().flat_map(|h| &h.parts) {
                let n = bodies.get(part.body).map_or(0, |b| b.particle_count());
                if let Some((p, _)) = part.particles.iter().find(|(p, _)| *p as usize >= n) {
                    return Err(SimError::InvalidParameter {
                        field: "hold",
                        reason: format!(
                            "hold {id} holds particle {p} of body {:?}, which has {n} now \
                             (the scene was edited): release it or hold again",
                            part.body
                        ),
                    });
                }
            }
        }
        Ok(())
    }

    /// After a body split into pieces (`pieces`: each piece's handle and the parent's index of
    /// each of its particles), the holds on `parent` follow their particles into the pieces.
    pub(crate) fn follow_split(
        &mut self,
        parent: acme_core::BodyHandle,
        pieces: &[(acme_core::BodyHandle, Vec<u32>)],
    ) {
        for hold in self.list.iter_mut().flatten() {
            let mut parts = Vec::new();
            for part in hold.parts.drain(..) {
                if part.body != parent {
                    parts.push(part);
                    continue;
                }
                for (handle, parent_ids) in pieces {
                    let index: std::collections::HashMap<u32, u32> = parent_ids
                        .iter()
                        .enumerate()
                        .map(|(j, p)| (*p, j as u32))
                        .collect();
                    let held: Vec<(u32, Vector)> = part
                        .particles
                        .iter()
                        .filter_map(|(p, x0)| index.get(p).map(|j| (*j, *x0)))
                        .collect();
                    if !held.is_empty() {
                        parts.push(Held {
                            body: *handle,
                            particles: held,
                        });
                    }
                }
            }
            hold.parts = parts;
        }
    }
}

/// Gives a hold's particles its velocity; returns the change of their kinetic energy (J).
fn set_velocities(bodies: &mut acme_core::Scene, hold: &mut Hold) -> Real {
    let mut work = 0.0;
    for part in &hold.parts {
        if let Some(b) = bodies.get_mut(part.body) {
            for (p, _) in &part.particles {
                let i = *p as usize;
                let m = b.particles.mass[i];
                let v = &mut b.particles.velocity[i];
                work += 0.5 * m * (hold.velocity.length_squared() - v.length_squared());
                *v = hold.velocity;
            }
        }
    }
    work
}
