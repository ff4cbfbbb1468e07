//! acme-validate's integration tests, one binary: the fast versions (`Size::Fast`) of every
//! group's cases, the measurements behind them, and, ignored, the studies behind the docs.
//!
//! ```text
//! cargo test -p acme-validate --test validate hertz::              # one module
//! cargo test --release -p acme-validate --test validate -- --ignored --nocapture study_
//! ```
//!
//! The full cases run in the runner, `cargo run --release -p acme-validate`.

use acme_validate::CaseResult;

mod bars_study;
mod damping;
mod dynamics;
mod fracture;
mod friction;
mod hertz;
mod kalthoff;
mod lattice;
mod statics;
mod tunnel;

/// Prints each line with its note (seen with `--nocapture`, or when a test fails).
fn show(results: &[CaseResult]) {
    for r in results {
        println!("{} | {}", r.line(), r.note);
    }
}
