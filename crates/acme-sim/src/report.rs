//! What a step reports: its length and contact totals, the energy account, and the contact
//! force of every body pair and body–obstacle contact.

use acme_core::BodyHandle;
use acme_shape::{Real, Vector};
use serde::{Deserialize, Serialize};

use crate::events::Partner;

/// Totals of one energy account (J).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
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
    /// Work of friction in this step (J), never positive: the energy the sliding contacts'
    /// spring–sliders gave up (see `Friction` in acme-core and docs/contact.md).
    pub friction_work: Real,
    /// Work of the internal springs' dashpots in this step (J), never positive: `−Σ c·ḋ²·dt`
    /// at the half-step velocities the dashpots saw (see
    /// [`InternalDamping`](crate::InternalDamping)).
    pub internal_damping_work: Real,
    /// The change of the springs' elastic energy that dents and fractures made in this step
    /// (J): minus the energy the broken springs held, plus the change the dented springs'
    /// new rest lengths made.
    pub damage_work: Real,
    /// Work the moving obstacles did on the bodies in this step (J): each one's force on the
    /// bodies times its velocity, averaged over the step's two ends.
    pub external_work: Real,
    /// Bodies in rigid flight at the end of the step ([`SimConfig::rigid_flight`](crate::SimConfig::rigid_flight);
    /// which ones: [`Simulation::bodies_in_rigid_flight`](crate::Simulation::bodies_in_rigid_flight)).
    pub rigid_flight: usize,
}

/// The energy account of a run from its first step (J): the mechanical energy then, the work
/// of each force that is not conservative since, and what is left over.
///
/// `residual = now − start − (contact_damping + friction + internal_damping + damage +
/// external)` is the energy no
/// force accounts for: the integrator's error on the elastic forces (springs and contact
/// layers), which oscillates about zero for a stable step, plus any energy a stage made. It is
/// what the watchdog checks ([`SimConfig::energy_balance`](crate::SimConfig::energy_balance)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WorkAccount {
    /// [`Energy::total`] before the first step.
    pub start: Real,
    /// [`Energy::total`] now.
    pub now: Real,
    /// Σ [`StepReport::damping_work`]: the contact damping (≤ 0).
    pub contact_damping: Real,
    /// Σ [`StepReport::internal_damping_work`]: the springs' dashpots (≤ 0).
    pub internal_damping: Real,
    /// Σ [`StepReport::friction_work`]: friction (≤ 0).
    pub friction: Real,
    /// Σ [`StepReport::damage_work`]: dents and fractures.
    pub damage: Real,
    /// Σ [`StepReport::external_work`]: the moving obstacles.
    pub external: Real,
    /// The largest mechanical energy in play so far: kinetic + springs + contact layers, plus
    /// the work gravity has done since the start (the scale the residual is judged against).
    pub scale: Real,
}

impl WorkAccount {
    /// The energy no force accounts for: `now − start − (contact_damping + friction +
    /// internal_damping + damage + external)`.
    #[must_use]
    pub fn residual(&self) -> Real {
        self.now
            - self.start
            - (self.contact_damping
                + self.friction
                + self.internal_damping
                + self.damage
                + self.external)
    }

    /// The residual as a fraction of [`scale`](Self::scale) (0 when the scale is 0).
    #[must_use]
    pub fn relative_residual(&self) -> Real {
        if self.scale > 0.0 {
            self.residual() / self.scale
        } else {
            0.0
        }
    }
}

/// Two lines for a run's summary: the energy at the start and now, then each work term and
/// the residual as a share of the energy in play; and a third, a warning, when the energy now,
/// less the work of moving walls and holds, is more than 1 % above the start.
///
/// ```
/// use acme_sim::WorkAccount;
///
/// let w = WorkAccount { start: 1.0, now: 0.7, contact_damping: -0.25, scale: 1.0, ..Default::default() };
/// let text = w.to_string();
/// assert!(text.contains("1.0000 J at the start, 0.7000 J now"));
/// assert!(text.contains("residual -5.0000e-2 J (-5.00 % of the 1.0000 J in play)"));
/// assert!(!text.contains("WARNING"));
/// let gained = WorkAccount { now: 1.2, ..w };
/// assert!(gained.to_string().contains("WARNING: the energy rose by 20.0 %"));
/// ```
impl std::fmt::Display for WorkAccount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "energy (kinetic + springs + gravity + contact): {:.4} J at the start, {:.4} J now",
            self.start, self.now
        )?;
        write!(
            f,
            "energy account: contact damping {:.4e} J, friction {:.4e} J, springs' dashpots \
             {:.4e} J, damage {:.4e} J, moving walls and holds {:+.4e} J, residual {:+.4e} J \
             ({:+.2} % of the {:.4} J in play)",
            self.contact_damping,
            self.friction,
            self.internal_damping,
            self.damage,
            self.external,
            self.residual(),
            100.0 * self.relative_residual(),
            self.scale
        )?;
        // What moving walls and holds put in is not a gain.
        let own = self.now - self.external;
        if own > 1.01 * self.start && self.start > 0.0 {
            write!(
                f,
                "\nWARNING: the energy rose by {:.1} % during the run, beyond the work of moving \
                 walls and holds (docs/fracture.md and docs/contact.md list the known gains)",
                100.0 * (own / self.start - 1.0)
            )?;
        }
        Ok(())
    }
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
