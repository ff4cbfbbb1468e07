//! # acme
//!
//! Colliding deformable objects as particle–spring lattices, after the ACME thesis
//! ("Modeling the deformation of colliding objects"), with a faithful **classic** mode and a
//! corrected **modern** mode (the default).
//!
//! This crate only re-exports the workspace's crates and a prelude:
//!
//! | module | crate | what lives there |
//! |---|---|---|
//! | [`shape`] | `acme-shape` | shapes, NURBS, shells, the cookie-cutter grid |
//! | [`core`] | `acme-core` | materials, particles, springs, stencils, bodies, the scene |
//! | [`collide`] | `acme-collide` | broadphase, collision lists, obstacles |
//! | [`sim`] | `acme-sim` | timestep, forces, integrators, damping, fracture |
//! | `io` | `acme-io` | frames (plain text, VTK, PNG, GIF), schedules, the recorder, the progress bar (feature `io`) |
//!
//! ## Feature flags
//! - `parallel` (default): rayon in the force loop and the pair search; results are identical
//!   with and without it.
//! - `io`: the `io` module (acme-io without its heavy parts): plain-text frames, schedules,
//!   the recorder, atomic files.
//! - `vtk` (default): `io` with VTK frames and the ParaView `.pvd` index (vtkio).
//! - `png` (default): `io` with the PNG renderer, PNG frames and the animated GIF (image).
//! - `progress` (default): `io` with the progress bar (indicatif).
//!
//! With `default-features = false` no I/O crate is compiled: the simulation alone.

pub use acme_collide as collide;
pub use acme_core as core;
pub use acme_shape as shape;
pub use acme_sim as sim;

/// What a run writes out: the acme-io crate (feature `io`, or any of `vtk`, `png`,
/// `progress`).
#[cfg(feature = "io")]
pub use acme_io as io;

/// The names most programs need, in one `use acme::prelude::*;`.
pub mod prelude {
    pub use acme_shape::{CellGrid, CellState, Dim, Real, Vector};
}
