//! The scene the dent and shatter set-ups share: a square plate resting at z = 0 and a ball on
//! the same lattice spacing half a cell above it, falling.

use std::error::Error;

use acme::prelude::*;

/// A plate of `plate`, `side` square and `thick` thick with its base at z = 0, `cells` across,
/// and a ball of `ball` of radius `r` on the same spacing (at least 3 cells across), half a
/// cell above the plate, moving down at `speed` (m/s): in a modern simulation of the box
/// `extents`. Returns the simulation and the plate's and the ball's handles.
pub fn plate_and_ball(
    plate: &Material,
    ball: &Material,
    (side, thick, r): (f64, f64, f64),
    cells: usize,
    speed: f64,
    extents: (Vector, Vector),
) -> Result<(Simulation, BodyHandle, BodyHandle), Box<dyn Error>> {
    let l = side / cells as f64;
    let mut sim = Simulation::new(
        Scene::with_extents(Dim::Three, extents)?,
        SimConfig::modern(),
    )?;
    let slab = PolyMesh::cuboid(
        Vector::new(0.0, 0.0, 0.5 * thick),
        Vector::new(0.5 * side, 0.5 * side, 0.5 * thick),
    )?;
    let hp = sim.add_body(&Body::builder(&Solid::from_shell(slab), plate).cells(cells))?;
    let sphere = Sphere::new(Vector::new(0.0, 0.0, thick + r + 0.5 * l), r)?;
    let hb = sim.add_body(
        &Body::builder(&Solid::from_shell(sphere), ball)
            .cells(((2.0 * r / l).round() as usize).max(3))
            .velocity(Vector::new(0.0, 0.0, -speed)),
    )?;
    Ok((sim, hp, hb))
}
