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

/// The heaviest `shown` of `pieces`, one line each (name, grams, particles, indented by four
/// spaces), then a line counting the rest and how many of them are single particles.
///
/// ```
/// use acme_sim::analysis::{Piece, pieces_table};
/// # use acme_core::BodyHandle;
/// # let handle = BodyHandle { index: 0, generation: 0 };
/// let piece = |name: &str, particles| Piece {
///     handle, name: name.into(), mass: 1e-3, mass_fraction: 0.5, particles,
/// };
/// let text = pieces_table(&[piece("egg/1", 900), piece("egg/2", 1)], 1).to_string();
/// assert!(text.contains("egg/1") && text.contains("1 more (1 of them single particles)"));
/// ```
#[must_use]
pub fn pieces_table(pieces: &[Piece], shown: usize) -> PiecesTable<'_> {
    PiecesTable { pieces, shown }
}

/// A list of pieces printed as a table; see [`pieces_table`].
#[derive(Clone, Copy, Debug)]
pub struct PiecesTable<'a> {
    pieces: &'a [Piece],
    shown: usize,
}

impl std::fmt::Display for PiecesTable<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut first = true;
        let mut line = |f: &mut std::fmt::Formatter<'_>, text: String| {
            let sep = if std::mem::take(&mut first) { "" } else { "\n" };
            write!(f, "{sep}{text}")
        };
        for p in self.pieces.iter().take(self.shown) {
            line(
                f,
                format!(
                    "    {:<24} {:>8.3} g  {:>5} particles",
                    p.name,
                    1e3 * p.mass,
                    p.particles
                ),
            )?;
        }
        if let Some(rest) = self.pieces.get(self.shown..).filter(|r| !r.is_empty()) {
            let singles = rest.iter().filter(|p| p.particles == 1).count();
            line(
                f,
                format!(
                    "    ... {} more ({singles} of them single particles)",
                    rest.len()
                ),
            )?;
        }
        Ok(())
    }
}
