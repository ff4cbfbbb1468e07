//! What a step reports: its length and contact totals, the energy account, and the contact
//! force of every body pair and body–obstacle contact.

use acme_core::BodyHandle;
use acme_shape::{Real, Vector};
use serde::{Deserialize, Serialize};

use crate::events::Partner;

/// Totals of one energy account (J).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// Σ ½ m v².
    pub kinetic: f64,
    /// Elastic energy of the internal springs.
    pub spring: f64,
    /// −Σ m g·x.
    pub gravity: f64,
    /// Elastic energy held in the contact layers (penalty patches and bumper springs) at the
    /// last force pass: ½·k·g² per contact.
    pub contact: f64,
}

impl Energy {
    /// Kinetic + spring + gravity + contact: the mechanical energy, conserved by an elastic
    /// run up to the integrator's error.
    #[must_use]
    pub fn total(&self) -> f64 {
        self.kinetic + self.spring + self.gravity + self.contact
    }
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// The step length used (s).
    pub dt: Real,
    /// Simulated time after the step (s).
    pub time: Real,
    /// Number of steps done.
    pub step: u64,
    /// Sum of the normal contact forces between bodies this step (N): the sum of
    /// [`ContactForce::normal`] over the body pairs.
    pub contact_force: Real,
    /// Sum of the normal contact forces on obstacles this step (N): the sum of
    /// [`ContactForce::normal`] over the body–obstacle contacts.
    pub obstacle_force: Real,
    /// Work of the contact damping in this step (J), never positive: the pair models' force
    /// on the centres of mass times their approach over the step (see
    /// [`ContactDamping`](crate::ContactDamping)).
    pub damping_work: Real,
}

/// The contact force between one body and one partner (another body or an obstacle) in a
/// step; see [`Simulation::contact_forces`](crate::Simulation::contact_forces).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactForce {
    /// The body the force acts on: for a body pair, the lower handle of the two.
    pub body: BodyHandle,
    /// What pushes it: the other body (the higher handle) or an obstacle.
    pub partner: Partner,
    /// Total contact force on `body` from `partner` at the end of the step (N); the partner
    /// body feels `−force`.
    pub force: Vector,
    /// Sum of the magnitudes of the normal contact forces (N), counted as
    /// [`StepReport::contact_force`] counts them: per bumper pair its spring force, per
    /// surface contact the pair's elastic patch forces along its normal times the damping
    /// factor.
    pub normal: Real,
    /// Momentum the contact gave `body` over the step (N·s), as the integrator applies it:
    /// `½·dt·(F_start + F_end)` under velocity Verlet, `dt·F_start` under the thesis's
    /// update, where `F_start` is the force of the last evaluation before the step. So with no
    /// other force, the impulses of a body sum to its change of momentum.
    pub impulse: Vector,
}
