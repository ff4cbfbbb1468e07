//! The set-up of the shatter example, shared with the test that checks
//! examples/scenes/shatter.ron against it (tests/scenes.rs).

use std::error::Error;

use acme::prelude::*;

// Each set-up stands alone for its example; tests/scenes.rs includes both that load this.
#[allow(clippy::duplicate_mod)]
#[path = "plate_and_ball.rs"]
mod plate_and_ball;
use plate_and_ball::plate_and_ball;

/// The plate on its two bars and the ball above it, ready to run.
pub struct Shatter {
    /// The simulation at t = 0.
    pub sim: Simulation,
    /// The plate.
    pub plate: BodyHandle,
    /// The ball.
    pub ball: BodyHandle,
    /// The plate's material.
    pub glass: Material,
    /// The plate's thickness (m).
    pub thick: f64,
}

/// A brittle plate (10 × 10 cm, three cells thick, `cells` across, E = 2 GPa, fracture energy
/// `gc` J/m²) on two bars 1 cm in from its edges, and a ball (r = 1.5 cm, E = 5 GPa) on the
/// same spacing half a cell above it, moving down at `speed` (m/s).
pub fn shatter(cells: usize, speed: f64, gc: f64) -> Result<Shatter, Box<dyn Error>> {
    let (side, r) = (0.10, 0.015);
    let l = side / cells as f64;
    let thick = 3.0 * l;
    let glass = Material::builder("plate")
        .color([90, 160, 210])
        .density(2500.0)
        .young_modulus(2e9)
        .fracture(FractureThreshold::Energy(gc))
        .build()?;
    let steel = Material::builder("ball")
        .color([200, 60, 40])
        .density(7800.0)
        .young_modulus(5e9)
        .build()?;
    let (mut sim, hp, hb) = plate_and_ball(
        &glass,
        &steel,
        (side, thick, r),
        cells,
        speed,
        (
            Vector::new(-0.07, -0.07, -0.03),
            Vector::new(0.07, 0.07, 0.05),
        ),
    )?;
    for x in [-0.04, 0.04] {
        sim.add_obstacle(Obstacle::aabb(
            Vector::new(x, 0.0, -0.005),
            Vector::new(0.005, 0.06, 0.005),
        ))?;
    }
    Ok(Shatter {
        sim,
        plate: hp,
        ball: hb,
        glass,
        thick,
    })
}
