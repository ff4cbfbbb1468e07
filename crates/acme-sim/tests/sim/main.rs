//! acme-sim's integration tests, one binary with a module per topic. proptest keeps the
//! regressions of a binary with a `main.rs` in `tests/proptest-regressions/<module>.txt`.

mod affected;
mod checkpoints;
mod contact_2d;
mod contact_forces;
mod energy_account;
mod fracture_energy;
mod fracture_props;
mod friction;
mod golden;
mod holds;
mod internal_damping;
mod invariants;
mod misreports;
mod moving_walls;
mod overlap_offsets;
#[cfg(feature = "parallel")]
mod parallel;
mod resting_energy;
mod single_body_wall;
mod sleep;
mod slot_reuse;
