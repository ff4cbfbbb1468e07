//! Editing a running simulation between steps (issue 13 item 5): add, move, set moving and
//! delete bodies, add obstacles and change how they move, by name, through acme's public API
//! ([`Simulation::scene_mut`], [`Simulation::add_obstacle`], ...). The simulation keys its
//! state by handle, so an edited body keeps its contacts' history, a deleted one takes its own
//! along and an added one starts afresh.

use acme_collide::Obstacle;
use acme_core::{Body, BodyHandle, Friction};
use acme_shape::{Real, Vector};
use acme_sim::{PrescribedMotion, Simulation};

use crate::error::Cause;

/// Bodies and obstacles by name. A name several bodies share (grains of one material) is
/// fine until something refers to it.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Names {
    bodies: Vec<(String, BodyHandle)>,
    obstacles: Vec<(String, usize)>,
}

impl Names {
    /// Records that body `handle` is called `name`.
    pub fn add_body(&mut self, name: &str, handle: BodyHandle) {
        self.bodies.push((name.to_owned(), handle));
    }

    /// Records that obstacle `index` is called `name`.
    pub fn add_obstacle(&mut self, name: &str, index: usize) {
        self.obstacles.push((name.to_owned(), index));
    }

    /// Forgets the body `handle`.
    pub fn remove_body(&mut self, handle: BodyHandle) {
        self.bodies.retain(|(_, h)| *h != handle);
    }

    /// The bodies with their names, in the order they were added.
    #[must_use]
    pub fn bodies(&self) -> &[(String, BodyHandle)] {
        &self.bodies
    }

    /// The named obstacles with their indices.
    #[must_use]
    pub fn obstacles(&self) -> &[(String, usize)] {
        &self.obstacles
    }

    /// The one body called `name`.
    ///
    /// # Errors
    /// A sentence saying that no body or several have the name (and which names there are).
    pub fn body(&self, name: &str) -> Result<BodyHandle, String> {
        let mut found = self.bodies.iter().filter(|(n, _)| n == name);
        match (found.next(), found.count()) {
            (Some((_, h)), 0) => Ok(*h),
            (Some(_), more) => Err(format!(
                "{} bodies are named `{name}`: give the one meant a `name` of its own",
                more + 1
            )),
            (None, _) => Err(format!(
                "no body is named `{name}`: expected one of {}",
                list(self.bodies.iter().map(|(n, _)| n.as_str()))
            )),
        }
    }

    /// The one obstacle called `name`.
    ///
    /// # Errors
    /// A sentence saying that no obstacle or several have the name.
    pub fn obstacle(&self, name: &str) -> Result<usize, String> {
        let mut found = self.obstacles.iter().filter(|(n, _)| n == name);
        match (found.next(), found.count()) {
            (Some((_, i)), 0) => Ok(*i),
            (Some(_), more) => Err(format!("{} obstacles are named `{name}`", more + 1)),
            (None, _) => Err(format!(
                "no obstacle is named `{name}`: expected one of {}",
                list(self.obstacles.iter().map(|(n, _)| n.as_str()))
            )),
        }
    }
}

/// Names in backquotes, each once, or "none".
fn list<'a>(names: impl Iterator<Item = &'a str>) -> String {
    let mut seen: Vec<&str> = Vec::new();
    for n in names {
        if !seen.contains(&n) {
            seen.push(n);
        }
    }
    if seen.is_empty() {
        "none (there are no named ones)".into()
    } else {
        seen.iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// One change to a simulation between steps.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub enum Edit {
    /// Inserts a body, built for the simulation's mode (it takes part from the next step).
    AddBody(Box<Body>),
    /// Moves a body's particles by `by` (m).
    MoveBy {
        /// The body's name.
        body: String,
        /// The displacement.
        by: Vector,
    },
    /// Moves a body so that its centre of mass is at `centre` (m).
    MoveTo {
        /// The body's name.
        body: String,
        /// Where its centre of mass goes.
        centre: Vector,
    },
    /// Sets every particle of a body moving rigidly ([`Body::set_velocity`]).
    SetVelocity {
        /// The body's name.
        body: String,
        /// Velocity of the centre of mass (m/s).
        velocity: Vector,
        /// Angular velocity about it (rad/s).
        spin: Vector,
    },
    /// Removes a body from the scene.
    Delete {
        /// The body's name.
        body: String,
    },
    /// Adds an obstacle on a motion, with its friction, placed relative to the bodies when
    /// `place` says so.
    AddObstacle {
        /// Its name, if any.
        name: Option<String>,
        /// The obstacle.
        obstacle: Box<Obstacle>,
        /// How it moves from now.
        motion: PrescribedMotion,
        /// Its friction with every body (default: each body's material's).
        friction: Option<Friction>,
        /// Where it goes relative to the bodies when added (default: where it is).
        place: Option<Place>,
    },
    /// Sets how a named obstacle moves from now on.
    SetObstacleMotion {
        /// The obstacle's name.
        obstacle: String,
        /// Its motion.
        motion: PrescribedMotion,
    },
}

/// Why an edit could not be applied.
#[derive(Debug, thiserror::Error)]
pub enum EditError {
    /// A name that matches no live body (or obstacle), or several.
    #[error("{0}")]
    Name(String),
    /// An obstacle cannot be placed relative to the bodies (there are none, a half-space that
    /// does not face them, a gap that is not finite).
    #[error("{0}")]
    Placement(String),
    /// The acme API refused the change.
    #[error(transparent)]
    Refused(#[from] Cause),
}

impl Edit {
    /// Applies the edit to `sim` now, resolving names through `names` (and recording a body
    /// added or deleted).
    ///
    /// Moving a body whose particles are held moves them off their hold's path: the hold
    /// pulls them back at the next step.
    ///
    /// # Errors
    /// [`EditError::Name`] for a name no live body has (one that broke into pieces or was
    /// deleted included) or several have; [`EditError::Refused`] when the API refuses (a
    /// velocity that is not finite, an invalid obstacle, ...).
    pub fn apply(&self, sim: &mut Simulation, names: &mut Names) -> Result<(), EditError> {
        let live = |sim: &Simulation, names: &Names, name: &str| -> Result<BodyHandle, EditError> {
            let h = names.body(name).map_err(EditError::Name)?;
            if sim.scene().contains(h) {
                Ok(h)
            } else {
                Err(EditError::Name(format!(
                    "body `{name}` is no longer in the scene (it broke into pieces or was \
                     deleted)"
                )))
            }
        };
        match self {
            Self::AddBody(body) => {
                let name = body.name.clone();
                let h = sim
                    .scene_mut()
                    .insert((**body).clone())
                    .map_err(Cause::from)?;
                names.add_body(&name, h);
            }
            Self::MoveBy { body, by } => {
                let h = live(sim, names, body)?;
                translate(sim, h, *by);
            }
            Self::MoveTo { body, centre } => {
                let h = live(sim, names, body)?;
                let now = sim.scene().get(h).map_or(*centre, Body::centre_of_mass);
                translate(sim, h, *centre - now);
            }
            Self::SetVelocity {
                body,
                velocity,
                spin,
            } => {
                let h = live(sim, names, body)?;
                if let Some(b) = sim.scene_mut().get_mut(h) {
                    b.set_velocity(*velocity, *spin).map_err(Cause::from)?;
                }
            }
            Self::Delete { body } => {
                let h = live(sim, names, body)?;
                sim.scene_mut().remove(h);
                names.remove_body(h);
            }
            Self::AddObstacle {
                name,
                obstacle,
                motion,
                friction,
                place,
            } => {
                let obstacle = match place {
                    Some(p) => p.apply(obstacle, sim).map_err(EditError::Placement)?,
                    None => (**obstacle).clone(),
                };
                let parts = (name.clone(), obstacle, motion.clone(), *friction);
                let i = crate::build::add_obstacle(sim, parts)?;
                if let Some(n) = name {
                    names.add_obstacle(n, i);
                }
            }
            Self::SetObstacleMotion { obstacle, motion } => {
                let i = names.obstacle(obstacle).map_err(EditError::Name)?;
                sim.set_obstacle_motion(i, motion.clone())
                    .map_err(Cause::from)?;
            }
        }
        Ok(())
    }
}

/// Moves every particle of body `h` by `by` (its reference configuration stays).
fn translate(sim: &mut Simulation, h: BodyHandle, by: Vector) {
    if let Some(b) = sim.scene_mut().get_mut(h) {
        for x in &mut b.particles.position {
            *x += by;
        }
    }
}

/// An edit with when it is due and its place in the scene file.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct ScheduledEdit {
    /// When.
    pub due: Due,
    /// What.
    pub edit: Edit,
    /// Its name in the scene file, if it has one (`end_after` refers to it).
    pub name: Option<String>,
    /// Its field path in the scene file (`edits[2]`), for errors.
    pub path: String,
}

/// When an edit is applied.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Due {
    /// Before the first step that starts at or after this time (s).
    At(Real),
    /// Before the first step at which the condition holds (checked before every step, after
    /// the timed edits of that step).
    When(Trigger),
}

/// A condition on a running simulation that triggers an edit.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Trigger {
    /// The bodies have settled: the time is past `after` (s) and the mean particle speed
    /// ([`mean_particle_speed`]) is below `speed` (m/s); or the time has reached `latest` (s).
    Settled {
        /// The mean particle speed below which the bodies count as settled (m/s).
        speed: Real,
        /// The condition holds only once the time is past this (s).
        after: Real,
        /// At this time (s) it holds, settled or not; `None`: only when settled.
        latest: Option<Real>,
    },
}

impl Trigger {
    /// Whether the condition holds for `sim` now.
    #[must_use]
    pub fn holds(&self, sim: &Simulation) -> bool {
        match *self {
            Self::Settled {
                speed,
                after,
                latest,
            } => {
                let t = sim.time();
                latest.is_some_and(|l| t >= l) || (t > after && mean_particle_speed(sim) < speed)
            }
        }
    }
}

/// The mean speed of every particle of every body (m/s): Σ|v| over the bodies in scene
/// order, each body's sum in particle order, over the particle count (0 without particles).
#[must_use]
pub fn mean_particle_speed(sim: &Simulation) -> Real {
    let (mut sum, mut n) = (0.0, 0usize);
    for (_, b) in sim.scene().iter() {
        sum += b
            .particles
            .velocity
            .iter()
            .map(|v| v.length())
            .sum::<Real>();
        n += b.particle_count();
    }
    sum / n.max(1) as Real
}

/// Where an obstacle goes relative to the bodies when it is added: moved along `axis` so that
/// its side facing the bodies lies `gap` beyond their farthest particle (its centre).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Place {
    /// Above the bodies (`true`: its lowest point at the highest particle plus `gap`) or below
    /// them (`false`: its highest point at the lowest particle minus `gap`).
    pub above: bool,
    /// 0, 1 or 2: x, y or z.
    pub axis: usize,
    /// How far from the bodies (m).
    pub gap: Real,
}

impl Place {
    /// `obstacle` moved to its place beside the bodies of `sim` now: a half-space's plane is
    /// set to the place (its normal must face the bodies along the axis), any other obstacle is
    /// moved along the axis by the difference.
    ///
    /// # Errors
    /// A sentence saying why: no particle to place it against, an axis that is not 0, 1 or 2,
    /// a gap that is not finite, a half-space whose normal does not face the bodies.
    pub fn apply(&self, obstacle: &Obstacle, sim: &Simulation) -> Result<Obstacle, String> {
        let (k, s) = (self.axis, if self.above { 1.0 } else { -1.0 });
        if k > 2 {
            return Err(format!("axis {k}: expected 0, 1 or 2 (x, y, z)"));
        }
        if !self.gap.is_finite() {
            return Err(format!("the gap must be finite (m), got {}", self.gap));
        }
        let axis_name = ["x", "y", "z"][k];
        // The bodies' farthest particle along s·axis.
        let far = sim
            .scene()
            .iter()
            .flat_map(|(_, b)| b.particles.position.iter().map(move |p| s * p[k]))
            .fold(None, |m: Option<Real>, x| Some(m.map_or(x, |m| m.max(x))))
            .ok_or_else(|| "there are no particles to place it against".to_string())?;
        let target = s * far + s * self.gap;
        let e = Vector::AXES[k];
        // The obstacle's coordinate on the side facing the bodies.
        let facing = match obstacle {
            Obstacle::HalfSpace { point, normal } => {
                let n = normal.normalize_or_zero();
                let across = n - n[k] * e;
                if !(n[k] * s < 0.0 && across.length() <= 1e-12) {
                    return Err(format!(
                        "a half-space placed {} the bodies along {axis_name} needs its normal along {}{axis_name}, got {normal}",
                        if self.above { "above" } else { "below" },
                        if self.above { "-" } else { "+" }
                    ));
                }
                let mut point = *point;
                point[k] = target;
                return Ok(Obstacle::HalfSpace {
                    point,
                    normal: *normal,
                });
            }
            Obstacle::Cuboid {
                centre,
                half_extents,
                rotation,
            } => {
                let reach: Real = (0..3)
                    .map(|j| (*rotation * Vector::AXES[j])[k].abs() * half_extents[j])
                    .sum();
                centre[k] - s * reach
            }
            Obstacle::Ball { centre, radius } => centre[k] - s * radius,
            Obstacle::TriMesh(mesh) => {
                mesh.parry_mesh()
                    .vertices()
                    .iter()
                    .map(|v| -s * Real::from(v[k]))
                    .fold(Real::NEG_INFINITY, Real::max)
                    * -s
            }
        };
        Ok(obstacle.translated(e * (target - facing)))
    }
}
