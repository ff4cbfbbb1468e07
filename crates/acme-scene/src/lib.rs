//! # acme-scene
//!
//! Scenes as data: a RON scene file says everything the acme API can build — shapes (all six
//! kinds, several shells, NURBS by control points, knots and weights, meshes inline or from
//! OBJ/STL files), materials, bodies (placement, velocity, spin, resolution), obstacles (fixed
//! and moving), held particles, the configuration, the frames to write, what to report, and
//! edits made while the run goes. docs/scenes.md is the reference, with each field's unit and
//! default; `examples/scenes/*.ron` has one scene per example.
//!
//! - [`SceneFile`]: the document ([`SceneFile::from_path`], [`SceneFile::from_str`]). Every
//!   struct refuses unknown fields; every error ([`SceneError`]) names the file, the line and
//!   column, the field path (`bodies[1].shape.radius`) and what was expected — the acme API's
//!   own errors too, for entries it refuses.
//! - [`SceneFile::build`] → [`Setup`]: the [`Simulation`](acme_sim::Simulation) with its
//!   bodies inserted by name, obstacles and holds; the end time (and `stop_after_contact`,
//!   to stop a fixed time after the contact ends); the frame options; the
//!   reports; the edits.
//! - [`Run`]: steps a setup one step at a time (a caller can draw progress or save between
//!   steps), applying the edits when their time comes, recording frames and gathering the
//!   reports; [`Run::finish`] gives the [`RunSummary`], whose `Display` prints them with the
//!   library's tables.
//! - [`Edit`]: adding, moving, setting moving and deleting bodies (and adding or moving
//!   obstacles, placed relative to the bodies with [`Place`]) between steps, by name
//!   ([`Names`]); each due at a time or when a [`Trigger`] holds (the grains have settled), and
//!   the run may end a time after a named one (`end_after`).
//! - [`Setup::estimate_end`]: when a run is expected to end, and why.
//!
//! ```
//! use acme_scene::{Run, SceneFile};
//!
//! let text = r#"
//! Scene(
//!     materials: [(name: "rubber", density: 1100, young_modulus: 1e7, restitution: 0.5)],
//!     bodies: [(
//!         material: "rubber",
//!         shape: Circle(centre: (0, 0.0101), radius: 0.01),
//!         resolution: Cells(7),
//!         velocity: (0, -0.5, 0),
//!     )],
//!     obstacles: [(name: "floor", shape: HalfSpace(point: (0, 0, 0), normal: (0, 1, 0)))],
//!     config: (gravity: (0, -9.81, 0)),
//!     end: 5e-3,
//!     report: [Energy, Events],
//! )"#;
//! let scene = SceneFile::from_str(text, "disc.ron")?;
//! let setup = scene.build()?;
//! assert_eq!(setup.simulation.scene().len(), 1);
//! let mut run = Run::new(setup, None, false)?;
//! while !run.is_done() {
//!     run.step()?;
//! }
//! let summary = run.finish()?;
//! assert!(summary.steps > 0 && summary.to_string().contains("energy account"));
//!
//! // A typo is an error naming the place and what was expected.
//! let bad = SceneFile::from_str("Scene(end: 1.0, bodys: [])", "bad.ron").unwrap_err();
//! assert!(bad.to_string().starts_with("bad.ron:1:17: "), "{bad}");
//! assert!(bad.to_string().contains("bodies"), "{bad}");
//! # Ok::<(), acme_scene::SceneError>(())
//! ```
//!
//! ## Feature flags
//! - `vtk` (default): the VTK frames a scene may ask for (acme-io's `vtk`).
//! - `png` (default): PNG frames, the GIF and the end pictures (acme-io's `png`).
//!
//! A scene asking for a format whose feature is off is refused when its run opens the frames.

mod build;
mod document;
mod edit;
mod error;
mod estimate;
mod mesh_file;
mod parse;
mod path;
mod run;
mod shape;

pub use build::{EndAfter, FrameSetup, Setup};
pub use document::{
    AxisEntry, BodyEntry, ConfigEntry, ContactEntry, EditAction, EditEntry, EndAfterEntry,
    EveryEntry, FieldEntry, FillEntry, FormatsEntry, FramesEntry, FrictionEntry, FrictionPairEntry,
    GifEntry, HertzEntry, HoldEntry, ImageEntry, MaterialEntry, MotionEntry, ObstacleEntry,
    ObstacleShapeEntry, ParticlesEntry, PictureEntry, PlaceEntry, QuantityEntry, ReportEntry,
    ResolutionEntry, SceneFile, TimestepEntry, TriggerEntry,
};
pub use edit::{Due, Edit, EditError, Names, Place, ScheduledEdit, Trigger, mean_particle_speed};
pub use error::{Cause, Location, SceneError};
pub use estimate::{ContactEstimate, ContactModel, EndBasis, EndEstimate};
pub use run::{Report, ReportOutcome, Run, RunSummary};
pub use shape::{PatchEntry, ProfileEntry, ShapeEntry, Vec2, Vec3};
