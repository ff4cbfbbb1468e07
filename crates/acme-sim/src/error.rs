//! The simulation's error type.

use std::fmt;

use acme_core::BodyHandle;
use acme_shape::Real;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The part of a body that an [`SimError::InvalidBody`] is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BodyItem {
    /// The body as a whole (a field of the body, or the lengths of its arrays).
    Body,
    /// A particle, by index.
    Particle(usize),
    /// A spring, by index.
    Spring(usize),
    /// A surface patch, by index.
    Patch(usize),
}

impl fmt::Display for BodyItem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Body => Ok(()),
            Self::Particle(i) => write!(f, ", particle {i}"),
            Self::Spring(i) => write!(f, ", spring {i}"),
            Self::Patch(i) => write!(f, ", patch {i}"),
        }
    }
}

/// Everything that can go wrong in acme-sim, naming the field or the body, particle and step.
#[derive(Debug, Error)]
pub enum SimError {
    /// A configuration value is invalid.
    #[error("invalid `{field}`: {reason}")]
    InvalidParameter {
        /// The field, as a dotted path in the configuration.
        field: &'static str,
        /// Why it was rejected.
        reason: String,
    },
    /// A user-fixed timestep is above the explicit integrator's stability bound.
    #[error(
        "fixed timestep {dt:e} s is above the stability bound {bound:e} s (2/ω_max); the run would blow up"
    )]
    UnstableTimestep {
        /// The requested step.
        dt: Real,
        /// The bound 2/ω_max.
        bound: Real,
    },
    /// The instability watchdog stopped the run.
    #[error(
        "instability at step {step} (t = {time:e} s): body `{body}`, particle {particle}: {reason}"
    )]
    Unstable {
        /// The body's name.
        body: String,
        /// The particle's index in that body.
        particle: usize,
        /// The step number.
        step: u64,
        /// Simulated time.
        time: Real,
        /// What was seen (NaN, energy blow-up).
        reason: String,
    },
    /// The energy balance broke: a stage made energy (see [`WorkAccount`](crate::WorkAccount)).
    #[error(
        "energy made at step {step} (t = {time:e} s) by {stage}: {gained:e} J, against {scale:e} J \
         in play (limit {limit} of it)"
    )]
    EnergyGain {
        /// What made it.
        stage: EnergySource,
        /// The energy made (J): the positive work of a dissipative force in the step, or the
        /// account's residual (or its damage term) since the start.
        gained: Real,
        /// The energy in play so far ([`WorkAccount::scale`](crate::WorkAccount::scale)).
        scale: Real,
        /// The limit as a fraction of the scale ([`SimConfig::energy_balance`](
        /// crate::SimConfig::energy_balance); 0 for a dissipative force).
        limit: Real,
        /// The step number.
        step: u64,
        /// Simulated time.
        time: Real,
    },
    /// A body breaks an invariant the step relies on (checked at
    /// [`Simulation::new`](crate::Simulation::new) and at the first step after
    /// [`Simulation::scene_mut`](crate::Simulation::scene_mut)).
    #[error(
        "body `{body}` (slot {}, generation {}){item}: `{field}` {reason}",
        .handle.index,
        .handle.generation
    )]
    InvalidBody {
        /// The body's name.
        body: String,
        /// Its handle.
        handle: BodyHandle,
        /// The particle, spring or patch concerned, or the body as a whole.
        item: BodyItem,
        /// The field, as a path in [`acme_core::Body`] (`particles.mass`, `springs.ends`, ...).
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A body built for one run mode in a simulation of the other (the mode is chosen once, in
    /// [`SimConfig::mode`](crate::SimConfig::mode); build bodies for it with
    /// [`Simulation::add_body`](crate::Simulation::add_body) or
    /// [`BodyBuilder::build`](acme_core::BodyBuilder::build)).
    #[error(
        "body `{body}` ({handle:?}) was built for {body_mode:?} mode, the simulation runs in \
         {config_mode:?} mode"
    )]
    ModeMismatch {
        /// The body's name.
        body: String,
        /// Its handle.
        handle: BodyHandle,
        /// The mode its lattice options say it was built for.
        body_mode: acme_core::Mode,
        /// The configuration's mode.
        config_mode: acme_core::Mode,
    },
    /// A body without an embedded surface under the modern surface contact, which needs one
    /// (build it with [`Body::builder`](acme_core::Body::builder), or embed one with
    /// [`Body::embed_surface`](acme_core::Body::embed_surface); for bumper springs in modern
    /// mode choose [`ContactModel::Bumper`](crate::ContactModel::Bumper)).
    #[error(
        "body `{body}` ({handle:?}) has no embedded surface, which the surface contact needs: \
         embed one, or choose ContactModel::Bumper"
    )]
    MissingSurface {
        /// The body's name.
        body: String,
        /// Its handle.
        handle: BodyHandle,
    },
    /// A contact-detection error.
    #[error(transparent)]
    Collide(#[from] acme_collide::CollideError),
    /// A model error (bodies, materials).
    #[error(transparent)]
    Core(#[from] acme_core::CoreError),
}

/// What made energy, in a [`SimError::EnergyGain`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum EnergySource {
    /// The contact damping did positive work in a step.
    ContactDamping,
    /// Friction did positive work in a step.
    Friction,
    /// The internal springs' dashpots did positive work in a step.
    InternalDamping,
    /// Dents and fractures raised the springs' energy.
    Damage,
    /// The elastic forces (springs and contact layers) as integrated: energy no force accounts
    /// for. A step too long for the stiffest spring or contact, or a contact force that jumps.
    Integration,
}

impl std::fmt::Display for EnergySource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::ContactDamping => "the contact damping",
            Self::Friction => "friction",
            Self::InternalDamping => "the internal springs' dashpots",
            Self::Damage => "dents and fractures",
            Self::Integration => {
                "the integration of the elastic forces (springs and contact layers: a step too \
                 long for them, or a contact force that jumps)"
            }
        })
    }
}
