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
    /// Springs of a body dented this step: their rest lengths moved (docs/fracture.md). One
    /// event per body and step.
    Dented {
        /// The body.
        body: BodyHandle,
        /// How many of its springs dented.
        springs: usize,
        /// Step number.
        step: u64,
    },
    /// A spring broke (fracture).
    Fractured {
        /// The body it belonged to.
        body: BodyHandle,
        /// Its index in the body's spring list at the start of the step (all the springs that
        /// break in one step are removed together, after their events are recorded).
        spring: u32,
        /// The two particles it joined (indices in that body).
        particles: [u32; 2],
        /// Step number.
        step: u64,
    },
    /// A body fell apart into pieces; the parent's handle is no longer live.
    Split {
        /// The body that split.
        parent: BodyHandle,
        /// The new bodies, one per connected component, in the order of their lowest particle
        /// index in the parent (named `parent/1`, `parent/2`, ...).
        pieces: Vec<BodyHandle>,
        /// Step number.
        step: u64,
    },
}
