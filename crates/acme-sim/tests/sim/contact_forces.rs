//! `Simulation::contact_forces`: one record per touching body pair and body–obstacle contact,
//! whose impulses are the momentum the contacts give (as the integrator applies them) and
//! whose forces balance the load on a body at rest.

use acme_collide::Obstacle;
use acme_core::statics::block_grid;
use acme_core::{Body, BodyHandle, LatticeOptions, Material, Mode, Scene};
use acme_shape::{Dim, PolyMesh, RasterOptions, Solid, Sphere, Vector};
use acme_sim::{
    ContactDamping, Integrator, InternalDamping, Partner, SimConfig, Simulation, TimestepRule,
};

fn rubber(e: f64) -> Material {
    Material::builder("rubber")
        .density(1100.0)
        .young_modulus(1e7)
        .restitution(e)
        .build()
        .unwrap()
}

fn ball(x: f64, mode: Mode) -> Body {
    let solid =
        Solid::from_shell(Sphere::new(Vector::new(x, 0.004 * x.signum(), 0.0), 0.05).unwrap());
    let grid = solid
        .rasterize(&RasterOptions {
            cells: 8,
            ..Default::default()
        })
        .unwrap();
    let mut b = Body::from_grid(&grid, &rubber(0.7), &LatticeOptions::for_mode(mode)).unwrap();
    if mode == Mode::Modern {
        b.embed_surface(&solid.surface_patches(grid.cell_size / 2.0).unwrap())
            .unwrap();
    }
    b
}

/// Two spheres meet at 2 m/s (off-centre, spinning); returns the sum of the pair's impulses
/// on each body and each body's change of momentum.
fn impact(config: SimConfig, mode: Mode) -> [(Vector, Vector); 2] {
    let mut scene =
        Scene::with_extents(Dim::Three, (Vector::splat(-0.3), Vector::splat(0.3))).unwrap();
    let mut a = ball(-0.052, mode);
    a.set_velocity(Vector::new(1.0, 0.0, 0.0), Vector::new(0.0, 0.0, 3.0))
        .unwrap();
    let mut b = ball(0.052, mode);
    b.set_velocity(Vector::new(-1.0, 0.0, 0.0), Vector::ZERO)
        .unwrap();
    let ha = scene.insert(a).unwrap();
    let hb = scene.insert(b).unwrap();
    let mut sim = Simulation::new(scene, config).unwrap();
    let momentum = |sim: &Simulation, h: BodyHandle| sim.scene().get(h).unwrap().momentum();
    let (pa0, pb0) = (momentum(&sim, ha), momentum(&sim, hb));
    let mut impulse = Vector::ZERO;
    let (mut met, mut touching) = (false, false);
    for _ in 0..3000 {
        let report = sim.step().unwrap();
        let records = sim.contact_forces();
        assert!(records.len() <= 1, "{records:?}");
        if let Some(r) = records.first() {
            assert_eq!((r.body, r.partner), (ha, Partner::Body(hb)));
            impulse += r.impulse;
            // One pair: its normal sum is the step's total, bit for bit.
            assert_eq!(r.normal, report.contact_force);
            assert_eq!(report.obstacle_force, 0.0);
        } else {
            assert_eq!(report.contact_force, 0.0);
        }
        touching = records.first().is_some_and(|r| r.force != Vector::ZERO);
        met |= touching;
        if met && !touching && records.is_empty() {
            break;
        }
    }
    assert!(met && !touching, "the spheres must meet and part");
    [
        (impulse, momentum(&sim, ha) - pa0),
        (-impulse, momentum(&sim, hb) - pb0),
    ]
}

/// Σ impulse against Δp: the spring forces cancel to round-off only, so the two agree to the
/// round-off of the particles' momenta: within 10⁻¹² of |Δp| (measured: 2·10⁻¹⁶ in modern
/// mode, 1.5·10⁻¹⁵ in classic).
fn assert_impulses_match(result: [(Vector, Vector); 2], what: &str) {
    for (impulse, dp) in result {
        let err = (impulse - dp).length() / dp.length();
        println!("{what}: Σ impulse {impulse}, Δp {dp}, relative difference {err:e}");
        assert!(dp.length() > 0.1, "{what}: the impact changed little: {dp}");
        assert!(
            err < 1e-12,
            "{what}: Σ impulse {impulse} against Δp {dp} ({err:e})"
        );
    }
}

#[test]
fn pair_impulses_sum_to_the_change_of_momentum() {
    assert_impulses_match(impact(SimConfig::modern(), Mode::Modern), "modern, Verlet");
    // The thesis's bumper contact and update: the impulse is dt·F_start.
    let classic = SimConfig {
        timestep: TimestepRule::Stable {
            rho: 0.5,
            safety: 0.2,
        },
        skip_unaffected: false,
        ..SimConfig::classic()
    };
    assert_eq!(classic.integrator, Integrator::Classic);
    assert_impulses_match(impact(classic, Mode::Classic), "classic update");
}

/// A 4³-particle block with an embedded surface, or a lone particle (no surface: its
/// bumper), set on the ground at rest under gravity with a dashpot on the contact and on the
/// springs, stepped `steps` × 20 µs; returns (its weight, the obstacle's force on it at the
/// end, Σ impulse + M·g·t, its change of momentum).
fn resting(block: bool, steps: usize) -> (f64, Vector, Vector, Vector) {
    let g = Vector::new(0.0, 0.0, -9.81);
    let m = Material::builder("block")
        .density(1000.0)
        .young_modulus(1e6)
        .restitution(0.3)
        .build()
        .unwrap();
    let l = 0.01;
    let body = if block {
        let half = Vector::splat(2.0 * l);
        let solid =
            Solid::from_shell(PolyMesh::cuboid(Vector::new(0.0, 0.0, 2.0 * l), half).unwrap());
        Body::from_solid(
            &solid,
            &RasterOptions {
                cells: 4,
                ..Default::default()
            },
            &m,
            &LatticeOptions::modern(),
        )
        .unwrap()
    } else {
        let mut b = Body::from_grid(
            &block_grid(Dim::Three, [1, 1, 1], l),
            &m,
            &LatticeOptions::modern(),
        )
        .unwrap();
        // At the contact distance (half the tolerance, l/2), at rest.
        b.particles.position[0] = Vector::new(0.0, 0.0, 0.5 * l);
        b
    };
    let mut scene =
        Scene::with_extents(Dim::Three, (Vector::splat(-0.1), Vector::splat(0.1))).unwrap();
    let h = scene.insert(body).unwrap();
    let config = SimConfig {
        gravity: g,
        damping: ContactDamping::Dashpot,
        internal_damping: InternalDamping::Ratio(0.2),
        timestep: TimestepRule::Fixed(2e-5),
        // At rest the energy is tiny, and gravity does the work: no blow-up to watch for.
        energy_blowup: 1e300,
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(scene, config).unwrap();
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Z,
    })
    .unwrap();
    let mass = sim.scene().get(h).unwrap().total_mass();
    let p0 = sim.scene().get(h).unwrap().momentum();
    let mut impulse = Vector::ZERO;
    let mut force = Vector::ZERO;
    for _ in 0..steps {
        let report = sim.step().unwrap();
        let records = sim.contact_forces();
        assert!(records.len() <= 1);
        if let Some(r) = records.first() {
            assert_eq!((r.body, r.partner), (h, Partner::Obstacle(0)));
            assert_eq!(r.normal, report.obstacle_force);
            impulse += r.impulse + mass * g * report.dt;
            force = r.force;
        } else {
            impulse += mass * g * report.dt;
            force = Vector::ZERO;
        }
    }
    let dp = sim.scene().get(h).unwrap().momentum() - p0;
    (mass * 9.81, force, impulse, dp)
}

#[test]
fn an_obstacle_carries_the_weight_of_a_body_at_rest() {
    // The particle settles within ~20 of its 2 ms periods; the block's lattice and contact
    // vibrations take ~0.5 s to die down to round-off (measured: 6e-4 of the weight left
    // after 0.1 s, 2e-10 after 0.5 s, 1e-14 after 0.6 s).
    for (block, steps) in [(false, 5_000), (true, 30_000)] {
        let (weight, force, impulse, dp) = resting(block, steps);
        println!(
            "block {block}: weight {weight} N, force {force}, Σ impulse + M·g·t {impulse}, Δp {dp}"
        );
        assert!(
            (force.z / weight - 1.0).abs() < 1e-9,
            "block {block}: {force} against {weight}"
        );
        assert!(force.x.abs() + force.y.abs() < 1e-12 * weight, "{force}");
        // Gravity's impulse over the run is weight·t, up to 0.6 N·s.
        let t = steps as f64 * 2e-5;
        assert!(
            (impulse - dp).length() < 1e-12 * weight * t,
            "{impulse} against {dp}"
        );
    }
}
