//! The set-up of the granular example, shared with the test that checks
//! examples/scenes/granular.ron against it (tests/scenes.rs): grains on a loose grid above the
//! floor of a box of half-spaces, and the rules that settle and squeeze them.

use std::error::Error;

use acme::prelude::*;

/// Gravity (m/s²).
pub const G: Real = 9.81;
/// A large grain's radius (m); a small one's is 0.7 of it.
pub const RADIUS: Real = 0.005;
/// The grains count as settled once their mean particle speed is below this (m/s).
pub const SETTLED_SPEED: Real = 2e-3;
/// They are squeezed at this time (s) at the latest, settled or not.
pub const SETTLE_AT_LATEST: Real = 1.5;

/// A regular hexagon of circumradius `r` about `c`, turned by `turn`.
fn hexagon(c: DVec2, r: Real, turn: Real) -> Result<Polygon, ShapeError> {
    Polygon::new(
        (0..6)
            .map(|k| {
                let a = turn + k as Real * std::f64::consts::PI / 3.0;
                c + r * DVec2::new(a.cos(), a.sin())
            })
            .collect(),
    )
}

/// The grains in their box at t = 0, with what the run needs.
#[allow(dead_code)] // tests/scenes.rs reads only some of the fields; the example reads all.
pub struct Granular {
    /// The simulation at t = 0: the grains, then the floor and the side walls.
    pub sim: Simulation,
    /// The floor's obstacle index.
    pub floor: usize,
    /// The grains.
    pub grains: usize,
    /// Their particles.
    pub particles: usize,
    /// Half the box's width (m).
    pub half: Real,
    /// The pile's weight (N).
    pub weight: Real,
    /// The grains count as settled only after this time (s): the fall from the highest
    /// particle, √(2·top/g), and 0.1 s.
    pub settle_after: Real,
    /// The lid starts this far above the settled pile's highest particle (m): 0.2 R.
    pub lid_gap: Real,
}

/// `count` rubber grains (E = 2 MPa, e = 0.5, friction `mu` static and kinetic) `cells` across
/// a large one: discs and hexagons in 2D, spheres in 3D, of two sizes, on a loose grid above
/// the floor of a box of half-spaces, under gravity.
pub fn granular(
    three: bool,
    count: usize,
    cells: usize,
    mu: Real,
) -> Result<Granular, Box<dyn Error>> {
    let dim = if three { Dim::Three } else { Dim::Two };
    // One rubber, coloured by shape in the frames (same name, so the same friction).
    let rubber = |color: [u8; 3]| {
        Material::builder("grain")
            .density(1100.0)
            .young_modulus(2e6)
            .restitution(0.5)
            .friction(mu, mu)
            .color(color)
            .build()
    };
    let (round, hexagonal) = (rubber([70, 130, 180])?, rubber([210, 120, 40])?);
    let config = SimConfig {
        gravity: Vector::new(0.0, -G, 0.0),
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(Scene::new(dim), config)?;

    // Grains on a loose grid above the floor: two sizes (r and 0.7 r), discs and hexagons.
    let r = RADIUS;
    let pitch = 2.3 * r;
    let across = if three {
        (count as f64).cbrt().ceil().max(2.0) as usize
    } else {
        ((count as f64).sqrt() * 0.8).ceil().max(2.0) as usize
    };
    let half = across as f64 * pitch / 2.0 + 0.2 * r;
    let mut particles = 0;
    let mut k = 0;
    'rows: for row in 0.. {
        for i in 0..across {
            for j in 0..if three { across } else { 1 } {
                if k == count {
                    break 'rows;
                }
                let small = (k * 7) % 3 == 0;
                let size = if small { 0.7 * r } else { r };
                let jitter = 0.1 * r * (((k * 37) % 11) as f64 / 10.0 - 0.5);
                let x = -half + 0.2 * r + (i as f64 + 0.5) * pitch + jitter;
                let y = r + 0.002 + row as f64 * pitch;
                let z = if three {
                    -half + 0.2 * r + (j as f64 + 0.5) * pitch
                } else {
                    0.0
                };
                let (solid, material) = if three {
                    (
                        Solid::from_shell(Sphere::new(Vector::new(x, y, z), size)?),
                        &round,
                    )
                } else if k % 2 == 0 {
                    (
                        Solid::from_shell(Circle::new(DVec2::new(x, y), size)?),
                        &round,
                    )
                } else {
                    (
                        Solid::from_shell(hexagon(DVec2::new(x, y), size, 0.3 * k as f64)?),
                        &hexagonal,
                    )
                };
                let cells = if small {
                    (cells as f64 * 0.7).round().max(3.0) as usize
                } else {
                    cells
                };
                let h = sim.add_body(&Body::builder(&solid, material).cells(cells))?;
                particles += sim.scene().get(h).map_or(0, |b| b.particle_count());
                k += 1;
            }
        }
    }
    let floor = sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Y,
    })?;
    let mut sides = vec![(Vector::X, -half), (-Vector::X, half)];
    if three {
        sides.extend([(Vector::Z, -half), (-Vector::Z, half)]);
    }
    for (normal, at) in sides {
        let point = if normal.x != 0.0 {
            Vector::new(at, 0.0, 0.0)
        } else {
            Vector::new(0.0, 0.0, at)
        };
        sim.add_obstacle(Obstacle::HalfSpace { point, normal })?;
    }
    let weight: f64 = sim.scene().iter().map(|(_, b)| b.total_mass()).sum::<f64>() * G;
    let fall = (2.0 * top(&sim) / G).sqrt();
    Ok(Granular {
        sim,
        floor,
        grains: k,
        particles,
        half,
        weight,
        settle_after: fall + 0.1,
        lid_gap: 0.2 * r,
    })
}

/// The highest particle (m).
pub fn top(sim: &Simulation) -> f64 {
    sim.scene()
        .iter()
        .flat_map(|(_, b)| b.particles.position.iter().map(|p| p.y))
        .fold(0.0, f64::max)
}

/// Mean particle speed (m/s).
pub fn mean_speed(sim: &Simulation) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (_, b) in sim.scene().iter() {
        sum += b.particles.velocity.iter().map(|v| v.length()).sum::<f64>();
        n += b.particle_count();
    }
    sum / n.max(1) as f64
}
