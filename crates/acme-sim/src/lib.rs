//! # acme-sim
//!
//! Time for acme: a [`Simulation`] steps a scene of bodies (and obstacles, static or on a
//! [`PrescribedMotion`], and held particles) through timestep rules, spring and contact
//! forces, integrators, contact and internal damping, denting and fracture, and reports what
//! each step did (its [`StepReport`], the [`Event`]s, the per-contact [`ContactForce`]s, the
//! [`Reaction`]s on obstacles and holds, the [`Energy`] and its [`WorkAccount`]); [`analysis`] measures runs
//! (Hertz's reference, impacts, pieces). What a run writes out (frames, the progress bar)
//! lives in the `acme-io` crate.
//!
//! ```
//! use acme_core::{Body, LatticeOptions, Material, Scene};
//! use acme_shape::{Dim, RasterOptions, Solid, Sphere, Vector};
//! use acme_sim::{Partner, SimConfig, Simulation};
//!
//! let rubber = Material::builder("rubber")
//!     .density(1100.0)
//!     .young_modulus(1e7)
//!     .restitution(0.8)
//!     .build()?;
//! let raster = RasterOptions { cells: 6, ..Default::default() };
//! let ball = |x: f64| Solid::from_shell(Sphere::new(Vector::new(x, 0.0, 0.0), 0.05).unwrap());
//! let mut scene = Scene::with_extents(Dim::Three, (Vector::splat(-0.2), Vector::splat(0.2)))?;
//! let mut left = Body::from_solid(&ball(-0.051), &raster, &rubber, &LatticeOptions::modern())?;
//! left.set_velocity(Vector::new(2.0, 0.0, 0.0), Vector::ZERO)?;
//! let right = Body::from_solid(&ball(0.051), &raster, &rubber, &LatticeOptions::modern())?;
//! let a = scene.insert(left)?;
//! let b = scene.insert(right)?;
//!
//! let mut sim = Simulation::new(scene, SimConfig::modern())?;
//! let (mut peak, mut impulse) = (0.0_f64, Vector::ZERO);
//! while sim.time() < 4e-3 {
//!     peak = peak.max(sim.step()?.contact_force);
//!     // One record per touching pair, on the lower handle, with this step's impulse.
//!     for c in sim.contact_forces() {
//!         assert_eq!((c.body, c.partner), (a, Partner::Body(b)));
//!         impulse += c.impulse;
//!     }
//! }
//! assert!(peak > 0.0, "the balls met");
//! // The impulses on the left ball are the momentum it lost.
//! let p = sim.scene().get(a).unwrap().momentum();
//! let p0 = 2.0 * sim.scene().get(a).unwrap().total_mass();
//! assert!((p.x - p0 - impulse.x).abs() < 1e-9 * p0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## The step
//! [`Simulation::step`] runs these stages in order (pipeline/ in the sources; each is a
//! function of exactly the state it reads and writes). Per-body state and contact histories
//! are keyed by generational [`BodyHandle`](acme_core::BodyHandle)s.
//! A body in rigid flight (asleep) skips stages 3–7 and 9: its drift and kick are a rigid
//! translation under gravity, and the step rule and the watchdog read its rigid state instead
//! of its particles ([`Simulation::in_rigid_flight`]).
//!
//! | # | stage | reads | writes |
//! |---|---|---|---|
//! | 0 | **start** (first step, and the first after [`Simulation::scene_mut`]): check the invariants ([`Simulation::validate`]), bring the states in line with the bodies (forget removed ones), run stages 2a–7 with `dt = 0`, reset the watchdog | bodies | states, contact histories, forces, accelerations |
//! | 1 | **timestep**: the configured rule against 2/ω_max of the lattices and the last pass's contacts | config, bodies (velocities, masses), states (ω², contact stiffness, spring extremes) | — |
//! | 2 | **drift**: `x += v·dt + ½·a·dt²`, the accelerations kept as the step's start; moving obstacles and held particles go where their motion puts them | velocities, accelerations, motions | positions, `accel_old`, obstacles |
//! | 2a | **affected front** (classic `skip_unaffected`): neighbours of affected particles join | springs | affected masks |
//! | 2b | **wake** ([`SimConfig::rigid_flight`]): a body in rigid flight whose box comes within reach of another body or an obstacle wakes | boxes, obstacles | rigid flights, accelerations of the woken |
//! | 3 | **springs**: internal forces (spring dashpot on the half-step velocity) | positions, velocities, springs, masks | forces, spring extremes; clears contact stiffness and patches |
//! | 4 | **body contacts**: bumper springs between peripheral particles, then the embedded-surface traction with pair damping | positions, velocities, `accel_old`, surfaces | forces, contact stiffness, bumper histories and offsets, patch offsets, pair histories, contact ledger |
//! | 5 | **obstacle contacts**: every body against every obstacle (patches or bumpers) | as 4, obstacles | as 4 (obstacle histories) |
//! | 6 | **touching**: contact began/ended events; the ledger closes the pass (impulses) | contacts of the pass | events, touching set, pair histories, [`Simulation::contact_forces`] |
//! | 7 | **accelerations**: `a = f/m + g`; held particles' cancelled, the holds take their forces | forces, masses | accelerations, hold reactions |
//! | 8 | **kick**: `v += ½(a_start + a)·dt` (velocity Verlet) or `a_start·dt` (classic) | accelerations | velocities |
//! | 9 | **damage**: dents, fractures, splits into pieces (see [`damage`]) | positions, springs, masks | springs, rest lengths, classes, surfaces, bodies, states, events |
//! | 9a | **settle** ([`SimConfig::rigid_flight`]): a body far from everything, unheld, whose particles share one velocity and feel no net force to round-off, falls asleep | boxes, velocities, forces, holds | velocities, rigid flights |
//! | 10 | **watchdog**: non-finite values, dissipative work > 0; every 16 steps, energy blow-up and the energy balance ([`WorkAccount`]) | bodies, the step's report | the energy peak, the account |
//!
//! A body's fields are public: an edit through [`Simulation::scene_mut`] that breaks what the
//! stages index or divide by (a popped position, a spring end out of range, a zero or NaN
//! mass, a stale spring table…) makes the next step fail with
//! [`SimError::InvalidBody`], naming the body, the particle, spring or patch, and the field;
//! the step never panics on it. In classic mode, particles outside the scene extents are
//! sorted into the voxel broadphase's border voxels (no pair is missed, see
//! [`acme_collide::VoxelBroadphase`]).

pub mod analysis;
pub mod checkpoint;
mod config;
mod contact;
pub mod damage;
pub mod dissipation;
mod error;
mod events;
mod footprint;
mod forces;
mod friction;
pub mod integrate;
pub mod kinematics;
mod pipeline;
mod report;
mod state;
pub mod timestep;
mod validate;
mod world;

pub use analysis::AnalysisError;
pub use checkpoint::{CHECKPOINT_VERSION, CheckpointError};
pub use config::{
    ContactModel, FrictionPair, InternalDamping, RIGID_FLIGHT_STRAIN, SimConfig, TimestepRule,
};
pub use dissipation::ContactDamping;
pub use error::{BodyItem, EnergySource, SimError};
pub use events::{Event, Partner};
pub use footprint::Footprint;
pub use integrate::Integrator;
pub use kinematics::{HoldId, PrescribedMotion, Reaction};
pub use report::{ContactForce, Energy, StepReport, WorkAccount};
pub use world::Simulation;
