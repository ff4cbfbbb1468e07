//! Two rubber spheres collide head-on, built and run only through the facade's module paths
//! (`acme::shape`, `acme::core`, `acme::sim`): the total momentum is conserved through the
//! impact, and the impact meter of `acme::sim::analysis` sees a Hertz-like contact.

use acme::core::{Body, BodyHandle, LatticeOptions, Material, Mode, Scene};
use acme::shape::{Dim, RasterOptions, Real, Solid, Sphere, Vector};
use acme::sim::analysis::{ElasticSphere, HertzReference, ImpactMeter};
use acme::sim::{SimConfig, Simulation};

const RADIUS: Real = 0.05;
/// 8 cells per radius, the centre on a lattice site: the resolution of the fast Hertz cases.
const CELLS: usize = 17;

/// A modern rubber sphere at `x` moving at `v` along x, `CELLS` across.
fn sphere(x: Real, v: Real) -> Body {
    let solid = Solid::from_shell(Sphere::new(Vector::new(x, 0.0, 0.0), RADIUS).unwrap());
    let grid = solid.rasterize(&RasterOptions::with_cells(CELLS)).unwrap();
    let rubber = Material::builder("rubber")
        .density(1100.0)
        .young_modulus(10e6)
        .build()
        .unwrap();
    let mut body =
        Body::from_grid(&grid, &rubber, &LatticeOptions::for_mode(Mode::Modern)).unwrap();
    body.embed_surface(&solid.surface_patches(0.5 * grid.cell_size).unwrap())
        .unwrap();
    body.set_velocity(Vector::new(v, 0.0, 0.0), Vector::ZERO)
        .unwrap();
    body
}

fn momentum(sim: &Simulation, handles: [BodyHandle; 2]) -> Vector {
    handles
        .iter()
        .map(|h| sim.scene().get(*h).unwrap().momentum())
        .sum()
}

#[test]
fn head_on_impact_conserves_momentum_and_rebounds() {
    let gap = 0.5 * 2.0 * RADIUS / CELLS as Real;
    let half = RADIUS + 0.5 * gap;
    let extent = Vector::new(3.0 * RADIUS, 1.5 * RADIUS, 1.5 * RADIUS);
    let mut scene = Scene::with_extents(Dim::Three, (-extent, extent)).unwrap();
    let a = scene.insert(sphere(-half, 0.5)).unwrap();
    let b = scene.insert(sphere(half, -0.5)).unwrap();
    let mut sim = Simulation::new(scene, SimConfig::modern()).unwrap();
    let p0 = momentum(&sim, [a, b]);
    let scale = sim.scene().get(a).unwrap().momentum().length();
    let mut meter = ImpactMeter::new(&sim, a, b, gap).unwrap();
    let hertz = HertzReference::identical_spheres(
        &ElasticSphere {
            radius: RADIUS,
            young_modulus: 10e6,
            poisson: 0.25,
            density: 1100.0,
        },
        1.0,
    )
    .unwrap();
    let end = 2.0 * hertz.contact_duration + gap;
    let mut drift: Real = 0.0;
    while sim.time() < end {
        let report = sim.step().unwrap();
        meter.observe(&sim, &report).unwrap();
        drift = drift.max((momentum(&sim, [a, b]) - p0).length());
    }
    // Pair forces are equal and opposite: the total stays at round-off of one body's momentum.
    assert!(
        drift <= 1e-12 * scale,
        "momentum drift {drift:e} of {scale:e}"
    );
    let m = meter.finish(&sim).unwrap();
    let err = m.compare(&hertz);
    println!("{m:?}\n{err:?}");
    let tc = err.contact_duration.expect("the spheres touch and part");
    assert!(tc.abs() < 0.25, "t_c off Hertz by {tc:+.3}");
    assert!(
        err.peak_force.abs() < 0.25,
        "F_max off Hertz by {:+.3}",
        err.peak_force
    );
    // Elastic material, no damping at e = 1: the spheres rebound almost fully.
    assert!(
        m.restitution > 0.9 && m.restitution <= 1.0 + 1e-9,
        "e = {}",
        m.restitution
    );
}
