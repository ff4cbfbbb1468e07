//! acme-collide's integration tests, one binary: the broadphases against each other and a naive
//! oracle (`broadphase`), static obstacles (`obstacles`), and parry-assisted rasterisation
//! (`raster`). proptest keeps the regressions of a binary with a `main.rs` in
//! `tests/proptest-regressions/<module>.txt` (committed: they re-run first).
//!
//! ```text
//! cargo test -p acme-collide --test collide broadphase::
//! ```

mod broadphase;
mod obstacles;
mod raster;
