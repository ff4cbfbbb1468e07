//! # acme-sim
//!
//! Time for acme: timestep rules, forces, integrators, damping, denting and fracture. What a
//! run writes out (frames, the progress bar) lives in the `acme-io` crate.

pub mod analysis;
mod config;
mod contact;
pub mod damage;
pub mod dissipation;
mod error;
mod events;
mod forces;
pub mod integrate;
pub mod timestep;
mod world;

pub use analysis::AnalysisError;
pub use config::{ContactModel, SimConfig, TimestepRule};
pub use dissipation::ContactDamping;
pub use error::SimError;
pub use events::{Event, Partner};
pub use integrate::Integrator;
pub use world::{Energy, Simulation, StepReport};
