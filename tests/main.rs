//! acme's cross-crate integration tests, one binary registered by the facade
//! (crates/acme/Cargo.toml, `cargo test -p acme --test acme`): what only shows when the
//! workspace's crates work together.
//!
//! - `accuracy`: the library's error laws are the committed accuracy sweep's, and a
//!   resolution chosen from them for a case outside the sweep meets its target.
//! - `two_spheres`: a whole impact through the facade's paths (shape → body → scene →
//!   simulation → analysis), checked for momentum conservation and against Hertz.
//! - `glam_parry`: the workspace's glam is the one parry3d re-exports.
//! - `scenes` (feature `scene`): examples/scenes/*.ron build the examples' scenes (examples/setup/).
//! - `stress`: fast versions of the stress table's scenes (examples/stress.rs,
//!   docs/reliability.md).
//!
//! Each crate's own integration tests stay with it (`crates/*/tests`).

mod accuracy;
mod glam_parry;
#[cfg(feature = "scene")]
mod scenes;
mod stress;
mod two_spheres;
