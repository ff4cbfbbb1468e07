//! The set-up of the two_circles example, shared with the test that checks
//! examples/scenes/two_circles.ron and two_circles_4stencil.ron against it (tests/scenes.rs).

use std::error::Error;

use acme::prelude::*;

/// The discs' radius (m).
pub const RADIUS: Real = 0.05;
/// Young's modulus (Pa).
pub const YOUNG: Real = 1e6;
/// Density (kg/m³).
pub const DENSITY: Real = 1100.0;

/// The two discs ready to run, with the times that size the run.
pub struct TwoCircles {
    /// The simulation at t = 0.
    pub sim: Simulation,
    /// The left and the right disc.
    pub handles: [BodyHandle; 2],
    /// The gap between their surfaces (m): half a cell.
    pub gap: Real,
    /// The longest the run goes (s): a few sound transits across a diameter and the gap's
    /// closing; the frames are spread over it.
    pub end: Real,
    /// How long the run goes on after the contact ends (s): a fifth of `end`.
    pub after_contact: Real,
}

/// A disc of `stencil` (modern mode embeds its surface at half a cell: a curve's patches carry
/// their length, the contact gives them the plate's thickness l).
fn disc(
    name: &str,
    color: [u8; 3],
    centre: DVec2,
    v: Real,
    cells: usize,
    stencil: Stencil,
) -> Result<BodyBuilder, Box<dyn Error>> {
    let material = Material::builder(name)
        .color(color)
        .density(DENSITY)
        .young_modulus(YOUNG)
        .restitution(1.0)
        .build()?;
    Ok(
        Body::builder(&Solid::from_shell(Circle::new(centre, RADIUS)?), &material)
            .cells(cells)
            .stencil(stencil)
            .velocity(Vector::new(v, 0.0, 0.0)),
    )
}

/// Two equal discs (R = 5 cm, E = 1 MPa, ρ = 1100 kg/m³, e = 1) `cells` across, half a cell
/// apart, closing at `speed` (m/s), springs of `stencil`.
pub fn two_circles(
    cells: usize,
    speed: Real,
    stencil: Stencil,
) -> Result<TwoCircles, Box<dyn Error>> {
    let l = 2.0 * RADIUS / cells as Real;
    let gap = 0.5 * l;
    let ca = DVec2::new(-(RADIUS + 0.5 * gap), 0.0);
    let cb = DVec2::new(RADIUS + 0.5 * gap, 0.0);
    let extent = Vector::new(3.0 * RADIUS, 1.5 * RADIUS, 0.0);
    let mut sim = Simulation::new(
        Scene::with_extents(Dim::Two, (-extent, extent))?,
        SimConfig::modern(),
    )?;
    let ha = sim.add_body(&disc(
        "left",
        [220, 60, 50],
        ca,
        0.5 * speed,
        cells,
        stencil,
    )?)?;
    let hb = sim.add_body(&disc(
        "right",
        [50, 110, 220],
        cb,
        -0.5 * speed,
        cells,
        stencil,
    )?)?;
    // Only to size the run: 2D discs ring for a few transits of the sound speed across a
    // diameter.
    let c0 = (YOUNG / DENSITY).sqrt();
    let end = 12.0 * RADIUS / c0 + gap / speed;
    Ok(TwoCircles {
        sim,
        handles: [ha, hb],
        gap,
        end,
        after_contact: 0.2 * end,
    })
}
