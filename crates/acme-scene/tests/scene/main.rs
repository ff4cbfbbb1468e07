//! acme-scene's integration tests, one binary (`cargo test -p acme-scene --test scene`):
//!
//! - `errors`: every error names the file, the line and column, the field path and what was
//!   expected (parse errors and entries the API refuses).
//! - `shapes`: every shape kind a scene file can give builds the body the API builds.
//! - `edits`: edits between steps keep the simulation consistent.
//! - `documents`: documents round-trip through RON; holds, moving obstacles, frames.
//! - `stop`: `stop_after_contact` ends the run a fixed time after the contact ends.
//! - `estimate`: the end a run is expected to reach, from the built scene
//!   (`Setup::estimate_end`), against the runs.

mod accuracy;
mod documents;
mod edits;
mod errors;
mod estimate;
mod resume;
mod shapes;
mod stop;

/// A scene document with these materials and bodies and `rest` (more fields), ending at
/// `end`.
pub fn scene(bodies: &str, rest: &str, end: f64) -> String {
    format!(
        "Scene(\n    materials: [(name: \"rubber\", density: 1100, young_modulus: 1e7)],\n    \
         bodies: [\n{bodies}\n    ],\n{rest}\n    end: {end:e},\n)\n"
    )
}
