//! # acme-sim
//!
//! Time for acme: timestep rules, forces, integrators, damping, denting, fracture, and what a
//! run writes out. Implemented so far:
//!
//! - [`frames`]: frame schedules, the frame writer (plain text, VTK with a ParaView `.pvd`
//!   index, PNG, animated GIF; every file written atomically), a PNG renderer and the run's
//!   progress bar.
//!
//! ```
//! use acme_sim::frames::{Frame, FrameBody, FrameSchedule, PngOptions, render_png};
//! use acme_shape::{Dim, Vector};
//!
//! // A frame every 1 ms of simulated time, at most 100 frames.
//! let mut clock = FrameSchedule::every_time(1e-3).with_max_frames(100).clock()?;
//! assert_eq!(clock.poll(0, 0.0), Some(0));
//! assert_eq!(clock.poll(1, 4e-4), None);
//! assert_eq!(clock.poll(3, 1.2e-3), Some(1));
//!
//! let frame = Frame {
//!     index: 1,
//!     step: 3,
//!     time: 1.2e-3,
//!     dim: Dim::Two,
//!     extents: (Vector::new(-1.0, -1.0, 0.0), Vector::new(1.0, 1.0, 0.0)),
//!     bodies: vec![FrameBody::new("disc", [200, 40, 40], vec![Vector::ZERO])],
//! };
//! let image = render_png(&frame, &PngOptions { width: 64, height: 64, ..Default::default() })?;
//! assert_eq!(image.get_pixel(32, 32).0, [200, 40, 40]);
//! # Ok::<(), acme_sim::frames::FrameError>(())
//! ```

pub mod analysis;
mod config;
mod contact;
pub mod damage;
pub mod dissipation;
mod error;
mod events;
mod forces;
pub mod frames;
pub mod integrate;
pub mod timestep;
mod world;

pub use analysis::AnalysisError;
pub use config::{ContactModel, SimConfig, TimestepRule};
pub use dissipation::ContactDamping;
pub use error::SimError;
pub use events::{Event, Partner};
pub use frames::{Frame, FrameBody, FrameError, FrameSchedule, FrameWriter};
pub use integrate::Integrator;
pub use world::{Energy, Simulation, StepReport};
