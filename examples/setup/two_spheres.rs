//! The set-up of the two_spheres example, shared with the test that checks
//! examples/scenes/two_spheres.ron against it (tests/scenes.rs).

use std::error::Error;

use acme::prelude::*;

/// The two spheres ready to run, with what the run and its report need.
pub struct TwoSpheres {
    /// The simulation at t = 0.
    pub sim: Simulation,
    /// The left and the right sphere.
    pub handles: [BodyHandle; 2],
    /// Hertz's values for the pair.
    pub hertz: HertzReference,
    /// The gap between their surfaces (m).
    pub gap: f64,
    /// The end time: two contact durations and the gap's closing (s).
    pub end: f64,
    /// Cells across a sphere.
    pub cells: usize,
}

/// Two rubber spheres (R = 5 cm, E = 10 MPa, ρ = 1100 kg/m³) half a cell apart, closing at
/// 1 m/s, `cells_per_radius` cells per radius with the centre on a lattice site (`site`) or a
/// cell corner.
pub fn two_spheres(
    cells_per_radius: usize,
    site: bool,
    mode: Mode,
    restitution: f64,
    damping: Option<ContactDamping>,
) -> Result<TwoSpheres, Box<dyn Error>> {
    let (r, v) = (0.05, 1.0);
    let ball = ElasticSphere {
        radius: r,
        young_modulus: 10e6,
        poisson: 0.25,
        density: 1100.0,
    };
    let hertz = HertzReference::identical_spheres(&ball, v)?;
    let cells = 2 * cells_per_radius + usize::from(site);
    let gap = 0.5 * 2.0 * r / cells as f64;
    let mut config = SimConfig::for_mode(mode);
    config.damping = damping.unwrap_or(config.damping);
    let extent = Vector::new(3.0 * r, 1.5 * r, 1.5 * r);
    let mut sim = Simulation::new(Scene::with_extents(Dim::Three, (-extent, extent))?, config)?;
    let mut handles = [BodyHandle {
        index: 0,
        generation: 0,
    }; 2];
    for (k, (name, color, side)) in [
        ("left", [220, 60, 50], -1.0),
        ("right", [50, 110, 220], 1.0),
    ]
    .into_iter()
    .enumerate()
    {
        let rubber = Material::builder(name)
            .color(color)
            .density(1100.0)
            .young_modulus(10e6);
        let sphere = Sphere::new(Vector::new(side * (r + 0.5 * gap), 0.0, 0.0), r)?;
        let material = rubber.restitution(restitution).build()?;
        let body = Body::builder(&Solid::from_shell(sphere), &material)
            .cells(cells)
            .velocity(Vector::new(-side * 0.5 * v, 0.0, 0.0));
        handles[k] = sim.add_body(&body)?;
    }
    let end = 2.0 * hertz.contact_duration + gap / v;
    Ok(TwoSpheres {
        sim,
        handles,
        hertz,
        gap,
        end,
        cells,
    })
}
