//! # acme-fuzz
//!
//! A fuzz harness for acme that runs on the stable toolchain (docs/reliability.md). Inputs are
//! drawn from a byte stream ([`source::Source`]): a seeded generator in the driver, proptest's
//! bytes in the tests. Each [`targets`] entry turns one input into calls of the public API of
//! acme-shape and acme-core, and scene files through acme-scene, with non-finite, zero, huge
//! and tiny numbers, random vertex lists and extreme weights and knots among them.
//!
//! The driver (`cargo run --release -p acme-fuzz -- run`) runs every input in a child process
//! under an address-space limit (`ulimit -v`, 1 GiB) and a watchdog (1 s per input), and
//! classifies each as Ok, a typed error, a panic, an abort or a hang.

pub mod alloc;
mod scene_file;
pub mod source;
pub mod targets;

pub use source::Source;
pub use targets::{Outcome, TARGETS, Target, by_name, variant};

/// The memory budget the driver and the tests run under (16 MiB): far below the 1 GiB limit,
/// so an estimate that is badly off shows as an abort, and small enough that whatever it lets
/// through finishes well within the time limit (the 300 000 NURBS surface pieces it admits
/// take about 0.4 s), yet large enough for the tessellation a NURBS sphere keeps.
pub const FUZZ_BUDGET_BYTES: u64 = 16 << 20;

/// The seed of input `index` of target number `target` in a run seeded with `seed`.
#[must_use]
pub fn input_seed(seed: u64, target: usize, index: u64) -> u64 {
    let mut z = seed ^ (target as u64).rotate_left(48) ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 33)).wrapping_mul(0xFF51_AFD7_ED55_8CCD);
    z = (z ^ (z >> 33)).wrapping_mul(0xC4CE_B9FE_1A85_EC53);
    z ^ (z >> 33)
}
