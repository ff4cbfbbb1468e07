//! # acme-core
//!
//! The acme model without time (MODEL.md §1, §3, §4): materials, stencils, particles and
//! springs, bodies built from rasterised grids, the exact surface a body carries, and the scene
//! with its generational handles.
//!
//! - [`Material`]: validated material parameters (mass or density, Young's modulus,
//!   restitution, dent and fracture thresholds).
//! - [`Stencil`] and [`LatticeOptions`]: the thesis's axis-only lattice (classic) and the
//!   shear-stable, surface-corrected lattices (modern, the default), with their elastic
//!   constants and Poisson's ratios.
//! - [`Body`]: particles ([`Particles`]) and springs ([`Springs`]) in struct-of-arrays form,
//!   the particle → spring table ([`SpringTable`]) and the [`EmbeddedSurface`].
//! - [`Body::builder`] ([`BodyBuilder`]): the one way to cut a body from a solid for a run mode.
//! - [`Scene`], [`BodySet`], [`BodyHandle`], and [`Coarena`] for data kept beside the bodies
//!   under the same handles.
//! - [`Body::estimate`] and [`Body::check_grid`]: a body's size ([`BodyEstimate`]) and every
//!   check before it is built, the memory budget ([`acme_shape::MemoryBudget`]) included.
//! - [`statics`]: a linear static solver for spring networks (the static response of a body
//!   to prescribed displacements and loads), and [`statics::block_grid`], a filled box of cells.
//! - [`CellLocator`]: where a point lies in a body's deformed lattice, and the reference
//!   (undeformed) point it maps back to ([`CellPoint`]).
//! - [`Mode`]: classic or modern, shared by every crate.
//!
//! ```
//! use acme_core::{Body, LatticeOptions, Material, Mode, Vector};
//! use acme_core::statics::block_grid;
//! use acme_shape::Dim;
//!
//! let rubber = Material::builder("rubber")
//!     .density(1100.0)
//!     .young_modulus(1e7)
//!     .restitution(0.9)
//!     .build()?;
//! let grid = block_grid(Dim::Three, [4, 4, 4], 0.01);
//! let mut body = Body::from_grid(&grid, &rubber, &LatticeOptions::modern())?;
//! body.set_velocity(Vector::new(1.0, 0.0, 0.0), Vector::ZERO)?;
//! assert_eq!(body.particle_count(), 64);
//! assert_eq!(body.options.mode, Mode::Modern);
//! // ρ·N·l³ = 1100 · 64 · 1e-6 kg, moving at 1 m/s.
//! assert!((body.momentum().x - 1100.0 * 64.0 * 1e-6).abs() < 1e-12);
//! # Ok::<(), acme_core::CoreError>(())
//! ```
//!
//! ## Feature flags
//! - `parallel` (default): large lattices build their springs, and the static solver applies
//!   its stiffness, with rayon; the results are bit-for-bit those of the serial path.

mod body;
mod builder;
mod coarena;
mod error;
mod lattice;
mod locate;
mod material;
mod options;
mod particles;
mod scene;
mod sizing;
pub mod statics;
mod stencil;
mod surface;

pub use acme_shape::{Dim, Real, SurfacePatch, Vector};
pub use body::Body;
pub use builder::{BodyBuilder, PATCH_SPACING, Resolution};
pub use coarena::Coarena;
pub use error::CoreError;
pub use locate::{CellLocator, CellPoint};
pub use material::{
    DentThreshold, FractureThreshold, Friction, MassSpec, Material, MaterialBuilder,
};
pub use options::{LatticeOptions, Mode, UnknownName};
pub use particles::{ParticleClass, Particles, SpringTable, Springs};
pub use scene::{BodyHandle, BodySet, Scene};
pub use sizing::BodyEstimate;
pub use stencil::{SpringConstants, Stencil, SurfaceFactors};
pub use surface::{EmbeddedSurface, PatchBinding, corner_offsets, trilinear};
