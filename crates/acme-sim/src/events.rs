//! What happened during a step, for the caller to read.

use acme_core::BodyHandle;
use serde::{Deserialize, Serialize};

/// The other side of a contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Partner {
    /// Another body.
    Body(BodyHandle),
    /// A static obstacle, by its index in the simulation's obstacle list.
    Obstacle(usize),
}

/// An event of one step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Event {
    /// Two bodies (or a body and an obstacle) started touching.
    ContactBegan {
        /// The body.
        body: BodyHandle,
        /// What it touches.
        partner: Partner,
        /// Step number.
        step: u64,
    },
    /// They stopped touching.
    ContactEnded {
        /// The body.
        body: BodyHandle,
        /// What it touched.
        partner: Partner,
        /// Step number.
        step: u64,
    },
}
