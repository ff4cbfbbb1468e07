//! Dents, fractures and bodies that fall apart (MODEL.md §9, thesis ch. 5; docs/fracture.md
//! has the derivations and the validation).
//!
//! # Order within a step
//! After the kick (positions and velocities at the end of the step), for every body whose
//! material sets a dent or fracture threshold (other bodies cost nothing):
//! 1. each spring is judged at its current length: past the breaking strain it breaks;
//!    otherwise, past the dent strain, it dents ([`DentRule`]). Fracture is judged first, so a
//!    spring that passes both thresholds in one step breaks;
//! 2. the broken springs are removed together, interior particles that lost an axis spring
//!    become peripheral (they join contact detection at the next step), and embedded-surface
//!    patches whose dual cell a broken spring cut are tied to an intact cell again;
//! 3. only a body that lost a spring is tested for separation ([`components`]); if it has
//!    fallen apart, each component becomes a body of its own ([`split_body`]) with a new
//!    handle and its own state (accelerations carried over particle by particle), and
//!    everything the simulation kept for the parent is forgotten.
//!
//! The simulation runs these rules as its damage stage (`pipeline/damage.rs`).
//!
//! The accelerations used by the next step's drift were computed before the dents and breaks
//! (as in the thesis, forces change from the next force evaluation on).
//!
//! # Thresholds
//! Strains are fractions of the spring's as-built length r0 (the lattice distance of its two
//! sites, l, √2·l or √3·l), except the classic dent test, which the thesis states against the
//! current rest length. See [`Thresholds`].

mod fracture;
mod plasticity;
mod softening;
mod split;
pub(crate) use split::has_complete_cell;

pub use fracture::{DamageReport, Thresholds, damage_body};
pub use plasticity::{DentRule, yield_strain_factor};
pub use softening::{DUCTILITY, Softening};
pub use split::{Components, Piece, components, piece_color, split_body};
