//! The bodies a run leaves: after fracture, the pieces.

use acme_core::BodyHandle;
use acme_shape::Real;

use crate::Simulation;

/// One body of the scene, as [`pieces`] lists it.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// Its handle.
    pub handle: BodyHandle,
    /// Its name (a piece of a split body is named `parent/1`, `parent/2`, …).
    pub name: String,
    /// Its mass (kg).
    pub mass: Real,
    /// Its share of the total mass of the listed pieces.
    pub mass_fraction: Real,
    /// Its particle count.
    pub particles: usize,
}

/// Every body of `sim` but those in `skip`, heaviest first (bodies of equal mass in slot
/// order).
#[must_use]
pub fn pieces(sim: &Simulation, skip: &[BodyHandle]) -> Vec<Piece> {
    let mut pieces: Vec<Piece> = sim
        .scene()
        .iter()
        .filter(|(h, _)| !skip.contains(h))
        .map(|(handle, b)| Piece {
            handle,
            name: b.name.clone(),
            mass: b.total_mass(),
            mass_fraction: 0.0,
            particles: b.particle_count(),
        })
        .collect();
    pieces.sort_by(|a, b| b.mass.total_cmp(&a.mass));
    let total: Real = pieces.iter().map(|p| p.mass).sum();
    for p in &mut pieces {
        p.mass_fraction = p.mass / total;
    }
    pieces
}
