//! The set-up of the dent example, shared with the test that checks examples/scenes/dent.ron
//! against it (tests/scenes.rs).

use std::error::Error;

use acme::prelude::*;

// Each set-up stands alone for its example; tests/scenes.rs includes both that load this.
#[allow(clippy::duplicate_mod)]
#[path = "plate_and_ball.rs"]
mod plate_and_ball;
use plate_and_ball::plate_and_ball;

/// The plate on the ground and the ball above it, ready to run.
pub struct Dent {
    /// The simulation at t = 0.
    pub sim: Simulation,
    /// The plate.
    pub plate: BodyHandle,
    /// The ball.
    pub ball: BodyHandle,
    /// The plate's cell size (m).
    pub cell: f64,
}

/// A ductile plate (8 × 8 × 2 cm, E = 200 MPa, σ_y = 2 MPa) `cells` across on a half-space,
/// and a hard ball (r = 1.5 cm, E = 2 GPa) on the same spacing half a cell above it, moving
/// down at `speed` (m/s).
pub fn dent(cells: usize, speed: f64) -> Result<Dent, Box<dyn Error>> {
    let (side, thick, r) = (0.08, 0.02, 0.015);
    let l = side / cells as f64;
    let plate = Material::builder("plate")
        .color([170, 170, 180])
        .density(2700.0)
        .young_modulus(2e8)
        .dent(DentThreshold::YieldStress(2e6))
        .build()?;
    let steel = Material::builder("ball")
        .color([200, 60, 40])
        .density(7800.0)
        .young_modulus(2e9)
        .build()?;
    let (mut sim, hp, hb) = plate_and_ball(
        &plate,
        &steel,
        (side, thick, r),
        cells,
        speed,
        (
            Vector::new(-0.06, -0.06, -0.01),
            Vector::new(0.06, 0.06, 0.06),
        ),
    )?;
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Z,
    })?;
    Ok(Dent {
        sim,
        plate: hp,
        ball: hb,
        cell: l,
    })
}
