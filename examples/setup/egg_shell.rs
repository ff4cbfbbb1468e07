//! The set-up of the egg_shell example, shared with the test that checks
//! examples/scenes/egg_shell.ron against it (tests/scenes.rs).

use std::error::Error;

use acme::prelude::*;

/// The egg above the ground, ready to run.
pub struct EggShell {
    /// The simulation at t = 0.
    pub sim: Simulation,
    /// The egg.
    pub egg: BodyHandle,
    /// The slab on the ground.
    pub slab: BodyHandle,
    /// The egg's material.
    pub material: Material,
    /// The speed it falls at (m/s).
    pub speed: f64,
}

/// The shell between two NURBS eggs (r = 2 cm, 1.3 times as tall above, wall 3 mm), `cells`
/// along its height, its lowest point half a cell above a stone slab on a half-space (z = 0),
/// falling with the speed of a drop from `height` (m) under gravity.
pub fn egg_shell(cells: usize, height: f64) -> Result<EggShell, Box<dyn Error>> {
    // The shell between two eggs (the inner one's top `wall` below the outer one's), its
    // lowest point half a cell above the ground (z = 0), falling.
    let g = 9.81;
    let (r, elongation, wall) = (0.02, 1.3, 0.003);
    let ri = r - wall;
    let egg = Material::builder("egg")
        .color([235, 215, 170])
        .density(2000.0)
        .young_modulus(5e9)
        .fracture(FractureThreshold::Energy(15.0))
        .build()?;
    let lift = 0.5 * (2.0 * r * (1.0 + elongation)) / cells as f64;
    let centre = Vector::new(0.0, 0.0, r + lift);
    let shell = Solid::new(vec![
        Shell::from(NurbsSurface::egg(centre, r, elongation)?),
        Shell::from(NurbsSurface::egg(centre, ri, (r * elongation - wall) / ri)?),
    ])?;
    let speed = (2.0 * g * height).sqrt();
    let mut config = SimConfig::modern();
    config.gravity = Vector::new(0.0, 0.0, -g);
    let (lo, hi) = (
        Vector::new(-0.05, -0.05, -0.02),
        Vector::new(0.05, 0.05, 0.07),
    );
    let mut sim = Simulation::new(Scene::with_extents(Dim::Three, (lo, hi))?, config)?;
    let he = sim.add_body(
        &Body::builder(&shell, &egg)
            .cells(cells)
            .velocity(Vector::new(0.0, 0.0, -speed)),
    )?;
    let l = sim.scene().get(he).ok_or("egg")?.cell_size;
    // The ground: a stone slab (6 × 6 cm, two cells thick, E = 20 GPa) on a half-space. Its
    // cells are no larger than the egg's: the bumper tolerance of fragments is the largest
    // cell size in the scene.
    let stone = Material::builder("ground")
        .color([120, 120, 120])
        .density(2500.0)
        .young_modulus(2e10)
        .build()?;
    let slab_cells = (0.06 / l).ceil() as usize;
    let slab_l = 0.06 / slab_cells as f64;
    let slab = PolyMesh::cuboid(
        Vector::new(0.0, 0.0, -slab_l),
        Vector::new(0.03, 0.03, slab_l),
    )?;
    let hs = sim.add_body(&Body::builder(&Solid::from_shell(slab), &stone).cells(slab_cells))?;
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::new(0.0, 0.0, -2.0 * slab_l),
        normal: Vector::Z,
    })?;
    Ok(EggShell {
        sim,
        egg: he,
        slab: hs,
        material: egg,
        speed,
    })
}
