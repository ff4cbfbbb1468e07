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
//! | `scene` | `acme-scene` | RON scene files: read, built into a simulation, run step by step with edits and reports (feature `scene`) |
//!
//! ## Feature flags
//! - `parallel` (default): rayon in the force loop and the pair search; results are identical
//!   with and without it.
//! - `io`: the `io` module (acme-io without its heavy parts): plain-text frames, schedules,
//!   the recorder, atomic files.
//! - `vtk` (default): `io` with VTK frames and the ParaView `.pvd` index (vtkio).
//! - `png` (default): `io` with the PNG renderer, PNG frames and the animated GIF (image).
//! - `progress` (default): `io` with the progress bar (indicatif).
//! - `plot` (default): `io` with plots against time (energy, contact force beside Hertz's
//!   curve) as SVG, and PNG with `png` (plotters, SVG backend only).
//! - `scene` (default): `io` with the `scene` module (acme-scene: ron, tobj, stl_io): scene
//!   files (docs/scenes.md).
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

/// Scenes as data: the acme-scene crate (feature `scene`).
#[cfg(feature = "scene")]
pub use acme_scene as scene;

/// glam, the vector library of every acme type (`Vector` is `glam::DVec3`), at the version
/// parry3d uses: depend on it through here rather than pinning glam yourself.
pub use glam;

/// The names a program needs to build a scene, run it and measure it, in one
/// `use acme::prelude::*;`: shapes, materials, bodies and their builder, the scene, obstacles,
/// the simulation and its configuration, events, the analysis types, glam's vectors, with
/// the `io` feature the recorder, and with the `scene` feature scene files and their runner.
pub mod prelude {
    pub use acme_collide::Obstacle;
    pub use acme_core::{
        Body, BodyBuilder, BodyHandle, CellLocator, CellPoint, CoreError, DentThreshold,
        FractureThreshold, Friction, LatticeOptions, Material, MaterialBuilder, Mode, Resolution,
        Scene, Stencil, UnknownName,
    };
    pub use acme_shape::{
        CellGrid, CellState, Circle, Dim, FillMethod, NurbsCurve, NurbsSurface, PolyMesh, Polygon,
        RasterOptions, Real, ShapeError, Shell, Solid, Sphere, Vector,
    };
    pub use acme_sim::analysis::accuracy::{
        AccuracyTarget, ErrorModel, ImpactQuantity, Prediction, ResolutionChoice,
    };
    pub use acme_sim::analysis::{
        ElasticSphere, HertzReference, ImpactMeasurement, ImpactMeter, Piece, Tally, pieces,
        pieces_table,
    };
    pub use acme_sim::{
        CheckpointError, ContactDamping, ContactModel, Energy, EnergySource, Event, Footprint,
        FrictionPair, HoldId, Integrator, InternalDamping, Partner, PrescribedMotion, Reaction,
        SimConfig, SimError, Simulation, StepReport, TimestepRule, WorkAccount,
    };
    pub use glam::{DMat3, DQuat, DVec2, DVec3};

    #[cfg(feature = "io")]
    pub use acme_io::{
        ColorBy, Frame, FrameError, FrameFields, FrameFormats, FrameSchedule, PngOptions,
        ProgressOptions, Recorder, RecorderOptions, View, read_checkpoint, write_checkpoint,
    };
    #[cfg(feature = "plot")]
    pub use acme_io::{Plot, Series};

    #[cfg(feature = "scene")]
    pub use acme_scene::{Edit, Run, RunSummary, SceneError, SceneFile, Setup};
}
