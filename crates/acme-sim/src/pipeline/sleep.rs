//! Stages: rigid flight ([`SimConfig::rigid_flight`]) — a body with nothing but a translation to
//! round-off advances as a rigid body, and wakes when something can touch it.
//!
//! ## What "rigid motion" is under leapfrog
//! A lattice whose every particle has the same velocity `V` and no net force translates: the
//! drift moves each particle by `V·dt + ½·g·dt²` and the kick adds `g·dt`, the full evaluation
//! to round-off. Both steps are exact for a translation with gravity, so rigid flight is a
//! translation. A **spinning** body is not at rest in its own frame under leapfrog: a particle
//! that drifts in a straight line leaves its circle, the springs stretch and carry the
//! centripetal force, and the lattice settles at the centrifugal strain `ρ·ω²·R²/E`; its
//! particles' velocities differ by `ω × r`. Rigid flight would drop that strain and that spread,
//! so a spinning body never sleeps (its velocities fail the spread test below by far: any spin
//! above `ω_max·τ/R` keeps it awake).
//!
//! ## The rule
//! A body falls asleep at the end of a step ([`settle`]) when rigid flight is on and
//! - no hold has its particles, no body split in the step;
//! - its box is farther than twice the wake margin `M` from every other body's box and from
//!   every obstacle (`M = 3·l_max + d_t`, the largest cell size and the bumpers' tolerance:
//!   more than any contact stage can reach, the patches lying within a cell of the particles);
//! - every particle's velocity is within `ω_max·τ` of the first one's and every particle's
//!   net force within `m·ω_max²·τ` of zero, with `τ = strain·l + 16·ε·X` (`strain` the
//!   configured threshold, [`RIGID_FLIGHT_STRAIN`](crate::config::RIGID_FLIGHT_STRAIN) by
//!   default; `l` the cell size, `X` the largest coordinate of the body, so `16·ε·X` is the
//!   positions' own round-off; `ω_max` the lattice's fastest frequency): the velocity and the
//!   force of a vibration of amplitude `τ`. A spring off its rest length by more than `τ` puts
//!   a net force above that on its ends (a self-equilibrated body — residual stresses with no
//!   net force anywhere — is at rest as it is and translates exactly).
//!
//! Its particles then take the body's mass-weighted mean velocity (what is dropped is a
//! vibration below `τ`: kinetic energy below `½·M·ω_max²·τ²`), or zero when that mean is itself
//! below `ω_max·τ` (a body at rest in free space, whose full evaluation leaves it a round-off
//! drift: at rest it costs nothing per step), and their positions are kept as
//! `origin + shift`, one rounding from where they fell asleep (no random walk of round-off).
//! It wakes ([`wake`]), after the drift of a step and before its force pass, as soon as its box
//! comes within `M` of another body's box or of an obstacle; at every edit through
//! [`Simulation::scene_mut`](crate::Simulation::scene_mut) and at every change of a hold
//! ([`wake_all`]). Woken, it carries on from the state rigid flight gave it (its accelerations
//! `g`), which is the full evaluation's to round-off.
//!
//! ## What is exact
//! Rigid flight leaves out internal motion of amplitude below `τ`. For the default threshold
//! that is below 1e-13 of a cell plus the round-off of the positions, so positions stay within
//! 1e-12 of the body's size of the full evaluation and velocities within 1e-12 of the
//! lattice's wave speed `√(E/ρ)`. The full evaluation itself carries a round-off vibration of
//! about `ω_max·ε·X` in its particles' velocities (`X` the distance from the origin), which
//! rigid flight does not have: tests/sim/sleep.rs measures, over 500 steps of a rubber sphere
//! at 1.6 m/s, positions within 5e-15 of its size, the centre of mass's velocity within
//! 1.5e-14 of its speed, and particle velocities within 1.9e-12 m/s, the full evaluation's own
//! spread (1.2e-12 of the speed; for steel at 30 cells across that spread is 2.3e-10 m/s,
//! 4e-14 of the wave speed). The test asserts 1e-12 of the size, of the speed (centre of mass)
//! and of the wave speed (every particle).
//!
//! ## What it costs
//! A sleeping body skips the spring pass, the contact stages, the accelerations, the damage
//! pass, the watchdog's particle scans and energy sums, and the step rule's scans of its
//! particles: per step it costs one write of its positions when it moves (none at rest) and
//! one of its velocities under gravity (benches/skip.rs).

use acme_collide::Obstacle;
use acme_core::{Body, BodyHandle, BodySet, Scene};
use acme_shape::{Real, Vector};
use serde::{Deserialize, Serialize};

use crate::config::SimConfig;
use crate::integrate::Integrator;
use crate::kinematics::Holds;
use crate::state::{BodyState, BodyStates};

/// Multiple of `ε·X` in the round-off part of the threshold `τ`.
const ROUNDOFF: Real = 16.0;

/// The state of a body in rigid flight (kept in its [`BodyState`], saved in checkpoints).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct RigidFlight {
    /// The positions when it fell asleep.
    origin: Vec<Vector>,
    /// Its translation since then: the positions are `origin + shift`.
    shift: Vector,
    /// The velocity of every particle.
    pub(crate) velocity: Vector,
    /// The box of `origin`.
    lo: Vector,
    hi: Vector,
    /// Σ m, and Σ m·x of `origin` (the gravity energy), the least particle mass.
    mass: Real,
    moment: Vector,
    pub(crate) m_min: Real,
    /// The springs' elastic energy when it fell asleep (it does not change in a translation).
    spring_energy: Real,
}

impl RigidFlight {
    /// The body's box now.
    pub(crate) fn bounds(&self) -> (Vector, Vector) {
        (self.lo + self.shift, self.hi + self.shift)
    }

    /// Its particles.
    pub(crate) fn len(&self) -> usize {
        self.origin.len()
    }

    /// Kinetic energy `½·M·V²` and gravity energy `−g·Σ m·x` now.
    pub(crate) fn energies(&self, gravity: Vector) -> (Real, Real, Real) {
        (
            0.5 * self.mass * self.velocity.length_squared(),
            self.spring_energy,
            -gravity.dot(self.moment + self.mass * self.shift),
        )
    }

    /// Whether its box and velocity are finite and the box within ±`MAX_COORDINATE` (the
    /// watchdog's test, which holds for every particle when it holds for the box).
    pub(crate) fn sane(&self) -> bool {
        let (lo, hi) = self.bounds();
        let limit = acme_shape::MAX_COORDINATE;
        self.velocity.is_finite()
            && lo.abs().max_element() <= limit
            && hi.abs().max_element() <= limit
    }
}

/// The wake margin `M = 3·l_max + d_t`: farther than any contact stage reaches (see the
/// module docs). Sleeping needs `2·M`.
pub(crate) fn margin(config: &SimConfig, bodies: &BodySet) -> Real {
    let l_max = bodies.iter().map(|(_, b)| b.cell_size).fold(0.0, Real::max);
    let d_t = super::contact::tolerance(config, bodies).unwrap_or(l_max);
    3.0 * l_max + d_t
}

/// The box of each body at its current positions, by handle order (the stages' scratch).
#[derive(Default)]
pub(crate) struct Boxes(Vec<(BodyHandle, Vector, Vector)>);

impl Boxes {
    /// Every body's box: a sleeping body's from its rigid flight, an awake one's from its
    /// particles.
    fn refresh(&mut self, bodies: &BodySet, states: &BodyStates) {
        self.0.clear();
        for (h, body) in bodies.iter() {
            let (lo, hi) = match states.get(h).and_then(|s| s.rigid_flight.as_ref()) {
                Some(r) => r.bounds(),
                None => bounds(&body.particles.position),
            };
            self.0.push((h, lo, hi));
        }
    }

    /// Whether the boxes are those of `bodies` (refreshed this step, no body added or split
    /// since).
    pub(crate) fn current(&self, bodies: &BodySet) -> bool {
        self.0.len() == bodies.len() && self.0.iter().all(|(h, _, _)| bodies.contains(*h))
    }

    /// Whether body `h`'s box is farther than `reach` from every other body's (false when
    /// `h` has no box).
    pub(crate) fn isolated(&self, h: BodyHandle, reach: Real) -> bool {
        let Some((_, lo, hi)) = self.0.iter().find(|(o, _, _)| *o == h) else {
            return false;
        };
        let (lo, hi) = (*lo - Vector::splat(reach), *hi + Vector::splat(reach));
        !self
            .0
            .iter()
            .any(|&(o, olo, ohi)| o != h && lo.cmple(ohi).all() && olo.cmple(hi).all())
    }

    /// Whether body `i` (an index into the list) is within `reach` of another body or of an
    /// obstacle.
    fn near(&self, i: usize, obstacles: &[Obstacle], reach: Real) -> bool {
        let (h, lo, hi) = self.0[i];
        let (lo, hi) = (lo - Vector::splat(reach), hi + Vector::splat(reach));
        self.0
            .iter()
            .any(|&(o, olo, ohi)| o != h && lo.cmple(ohi).all() && olo.cmple(hi).all())
            || obstacles.iter().any(|ob| !ob.is_beyond(lo, hi, 0.0))
    }
}

fn bounds(x: &[Vector]) -> (Vector, Vector) {
    x.iter().fold(
        (
            Vector::splat(Real::INFINITY),
            Vector::splat(Real::NEG_INFINITY),
        ),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    )
}

/// Ends a body's rigid flight: its accelerations are gravity's, as rigid flight assumed
/// (its positions and velocities are current already).
fn wake_body(st: &mut BodyState, gravity: Vector) {
    if st.rigid_flight.take().is_some() {
        st.accel.iter_mut().for_each(|a| *a = gravity);
        st.accel_old.iter_mut().for_each(|a| *a = gravity);
    }
}

/// Stage: after the drift (bodies, obstacles and holds moved), every body's box, and every
/// sleeping body whose box is within the wake margin of another body's box or of an obstacle
/// wakes, so this step's force pass sees it. Reads the bodies and obstacles; writes the states
/// (rigid flights ended) and the boxes, which the body-contact stage (a body whose box is
/// farther than the margin from every other's meets none) and [`settle`] read.
pub(crate) fn wake(
    bodies: &BodySet,
    states: &mut BodyStates,
    obstacles: &[Obstacle],
    config: &SimConfig,
    boxes: &mut Boxes,
) {
    // The boxes serve the contact stages too (a body far from all others skips them), so they
    // are kept whenever two bodies may meet.
    if config.rigid_flight.is_none() {
        if bodies.len() >= 2 {
            boxes.refresh(bodies, states);
        } else {
            boxes.0.clear();
        }
        return;
    }
    boxes.refresh(bodies, states);
    let reach = margin(config, bodies);
    for i in 0..boxes.0.len() {
        let h = boxes.0[i].0;
        let st = states.get_mut(h).expect("state of a live body");
        if st.rigid_flight.is_some() && boxes.near(i, obstacles, reach) {
            wake_body(st, config.gravity);
        }
    }
}

/// Every body's box afresh (a run that starts or restarts: the force pass before the first
/// step reads them). Reads the bodies; writes the boxes.
pub(crate) fn refresh_boxes(bodies: &BodySet, states: &BodyStates, boxes: &mut Boxes) {
    boxes.refresh(bodies, states);
}

/// Wakes every sleeping body (an edit, a hold set or changed).
pub(crate) fn wake_all(states: &mut BodyStates, gravity: Vector) {
    for (_, st) in states.iter_mut() {
        wake_body(st, gravity);
    }
}

/// Stage: at the end of a step, every awake body that meets the rule of the module docs falls
/// asleep: its velocities become their mass-weighted mean and its rigid flight starts from its
/// positions. Reads the bodies, obstacles, holds and the boxes of [`wake`] (no body split in
/// the step, so they are the current ones); writes the velocities and the states.
pub(crate) fn settle(
    bodies: &mut Scene,
    states: &mut BodyStates,
    obstacles: &[Obstacle],
    holds: &Holds,
    config: &SimConfig,
    boxes: &Boxes,
) {
    let Some(strain) = config.rigid_flight else {
        return;
    };
    if boxes.0.len() != bodies.len() {
        return;
    }
    let reach = 2.0 * margin(config, bodies.bodies());
    let classic = config.damping == crate::dissipation::ContactDamping::ClassicSpring;
    for (i, &(h, lo, hi)) in boxes.0.iter().enumerate() {
        let Some(st) = states.get_mut(h) else {
            continue;
        };
        if st.rigid_flight.is_some() || holds.holds_body(h) || boxes.near(i, obstacles, reach) {
            continue;
        }
        let Some(body) = bodies.get_mut(h) else {
            continue;
        };
        if body.particle_count() == 0 || st.force.len() != body.particle_count() {
            continue;
        }
        let x_max = lo.abs().max(hi.abs()).max_element();
        let tau = strain * body.cell_size + ROUNDOFF * Real::EPSILON * x_max;
        let omega_sq = st.lattice_omega_sq;
        let dv = omega_sq.sqrt() * tau;
        if !at_rest(body, st, dv, omega_sq * tau) {
            continue;
        }
        let law = classic.then(|| body.material.restitution());
        st.rigid_flight = Some(fall_asleep(body, lo, hi, law, dv));
    }
}

/// Whether every particle's velocity is within `dv` of the first one's and every net force
/// within `m·da` of zero (stops at the first that is not).
fn at_rest(body: &Body, st: &BodyState, dv: Real, da: Real) -> bool {
    let p = &body.particles;
    let v0 = p.velocity[0];
    p.velocity.iter().all(|v| (*v - v0).length() <= dv)
        && st
            .force
            .iter()
            .zip(&p.mass)
            .all(|(f, m)| f.length() <= m * da)
}

/// The rigid flight of `body` from now: its velocities set to their mass-weighted mean, or to
/// zero where that mean is itself below the velocity threshold `dv` (a body at rest stays
/// exactly at rest, and its positions are not written again).
fn fall_asleep(
    body: &mut Body,
    lo: Vector,
    hi: Vector,
    law: Option<Real>,
    dv: Real,
) -> RigidFlight {
    let p = &mut body.particles;
    let (mut mass, mut momentum, mut moment) = (0.0, Vector::ZERO, Vector::ZERO);
    let mut m_min = Real::INFINITY;
    for ((m, v), x) in p.mass.iter().zip(&p.velocity).zip(&p.position) {
        mass += m;
        momentum += *m * *v;
        moment += *m * *x;
        m_min = m_min.min(*m);
    }
    let mut velocity = momentum / mass;
    if velocity.length() <= dv {
        velocity = Vector::ZERO;
    }
    p.velocity.iter_mut().for_each(|v| *v = velocity);
    let origin = p.position.clone();
    RigidFlight {
        origin,
        shift: Vector::ZERO,
        velocity,
        lo,
        hi,
        mass,
        moment,
        m_min,
        spring_energy: crate::forces::spring_energy(body, law),
    }
}

/// The drift of a sleeping body: its shift grows by `V·dt + ½·g·dt²` (the full drift with
/// `a = g`) and its positions are written as `origin + shift` (not at all at rest).
pub(crate) fn drift(body: &mut Body, flight: &mut RigidFlight, gravity: Vector, dt: Real) {
    let step = flight.velocity * dt + gravity * (0.5 * dt * dt);
    if step == Vector::ZERO {
        return;
    }
    flight.shift += step;
    let shift = flight.shift;
    let write = |x: &mut [Vector], o: &[Vector]| {
        for (x, o) in x.iter_mut().zip(o) {
            *x = *o + shift;
        }
    };
    let x = &mut body.particles.position;
    #[cfg(feature = "parallel")]
    if x.len() > 8192 {
        use rayon::prelude::*;
        x.par_chunks_mut(4096)
            .zip(flight.origin.par_chunks(4096))
            .for_each(|(x, o)| write(x, o));
        return;
    }
    write(x, &flight.origin);
}

/// The kick of a sleeping body: `V += ½(g + g)·dt` (velocity Verlet) or `g·dt` (classic), the
/// full kick with `a = g`, written to its particles when it changes.
pub(crate) fn kick(
    body: &mut Body,
    flight: &mut RigidFlight,
    gravity: Vector,
    integrator: Integrator,
    dt: Real,
) {
    let v = match integrator {
        Integrator::Classic => flight.velocity + gravity * dt,
        Integrator::VelocityVerlet => flight.velocity + (gravity + gravity) * (0.5 * dt),
    };
    if v != flight.velocity {
        flight.velocity = v;
        body.particles.velocity.iter_mut().for_each(|u| *u = v);
    }
}
