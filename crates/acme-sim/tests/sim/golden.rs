//! Golden hashes: every particle's position and velocity, bit for bit, after a fixed number of
//! steps of a two-body impact with fracture (modern) and of a classic bumper impact. Written
//! before the API and pipeline redesign (issue 9) so that the redesign can prove it changed no
//! result; a change to the physics that is meant must update the hashes in the same commit and
//! say why.

use acme_core::{Body, FractureThreshold, LatticeOptions, Material, Mode, Scene};
use acme_shape::{Dim, PolyMesh, RasterOptions, Solid, Sphere, Vector};
use acme_sim::{Event, Integrator, InternalDamping, SimConfig, Simulation};

/// FNV-1a over the bits of every position and velocity, in body then particle order.
pub(crate) fn state_hash(sim: &Simulation) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: f64| {
        for b in x.to_bits().to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    for (_, body) in sim.scene().iter() {
        for (p, v) in body.particles.position.iter().zip(&body.particles.velocity) {
            for x in p.to_array().into_iter().chain(v.to_array()) {
                eat(x);
            }
        }
    }
    h
}

fn body(solid: &Solid, cells: usize, material: &Material, mode: Mode) -> Body {
    let grid = solid
        .rasterize(&RasterOptions {
            cells,
            ..Default::default()
        })
        .unwrap();
    let mut b = Body::from_grid(&grid, material, &LatticeOptions::for_mode(mode)).unwrap();
    if mode == Mode::Modern {
        b.embed_surface(&solid.surface_patches(grid.cell_size / 2.0).unwrap())
            .unwrap();
    }
    b
}

/// A spinning steel ball at `speed` onto a brittle plate (the `shatter` scene, coarse).
pub(crate) fn impact(mode: Mode, speed: f64, spin: f64, steps: usize) -> (Simulation, usize) {
    let (side, cells) = (0.10, 12);
    let l = side / cells as f64;
    let thick = 2.0 * l;
    let glass = Material::builder("plate")
        .density(2500.0)
        .young_modulus(2e9)
        .fracture(FractureThreshold::Energy(2.0))
        .build()
        .unwrap();
    let steel = Material::builder("ball")
        .density(7800.0)
        .young_modulus(5e9)
        .build()
        .unwrap();
    let plate = body(
        &Solid::from_shell(
            PolyMesh::cuboid(
                Vector::new(0.0, 0.0, 0.5 * thick),
                Vector::new(0.5 * side, 0.5 * side, 0.5 * thick),
            )
            .unwrap(),
        ),
        cells,
        &glass,
        mode,
    );
    let r = 0.025;
    let mut ball = body(
        &Solid::from_shell(Sphere::new(Vector::new(0.0, 0.0, thick + r + 0.5 * l), r).unwrap()),
        7,
        &steel,
        mode,
    );
    ball.set_velocity(
        Vector::new(0.0, 0.0, -speed),
        Vector::new(0.0, spin * speed, 0.0),
    )
    .unwrap();
    let mut scene = Scene::with_extents(
        Dim::Three,
        (Vector::new(-0.1, -0.1, -0.1), Vector::new(0.1, 0.1, 0.1)),
    )
    .unwrap();
    scene.insert(plate).unwrap();
    scene.insert(ball).unwrap();
    let mut sim = Simulation::new(scene, SimConfig::for_mode(mode)).unwrap();
    let mut broken = 0;
    for _ in 0..steps {
        sim.step().unwrap();
        broken += sim
            .drain_events()
            .iter()
            .filter(|e| matches!(e, Event::Fractured { .. }))
            .count();
    }
    (sim, broken)
}

#[test]
fn modern_impact_with_fracture_is_unchanged() {
    let (sim, broken) = impact(Mode::Modern, 20.0, 1.5, 400);
    let h = state_hash(&sim);
    println!("modern: {broken} springs broken, hash {h:#018x}");
    assert!(
        broken > 0,
        "the scene must fracture to guard the damage stages"
    );
    assert_eq!(h, GOLDEN_MODERN, "hash {h:#018x}");
}

/// Two spinning rubber spheres, slightly off-centre, in classic mode (bumper springs, the
/// 6-stencil, the affected front), `steps` steps.
pub(crate) fn classic_pair(steps: usize) -> Simulation {
    let rubber = Material::builder("rubber")
        .density(1100.0)
        .young_modulus(10e6)
        .build()
        .unwrap();
    let (r, cells) = (0.05, 11);
    let l = 2.0 * r / cells as f64;
    let mut scene = Scene::with_extents(
        Dim::Three,
        (Vector::new(-0.2, -0.1, -0.1), Vector::new(0.2, 0.1, 0.1)),
    )
    .unwrap();
    for (x, v) in [(-1.0, 0.5), (1.0, -0.5)] {
        let c = Vector::new(x * (r + 0.25 * l), 0.02 * x, 0.0);
        let mut b = body(
            &Solid::from_shell(Sphere::new(c, r).unwrap()),
            cells,
            &rubber,
            Mode::Classic,
        );
        b.set_velocity(Vector::new(v, 0.0, 0.0), Vector::new(0.0, 0.0, 3.0 * v))
            .unwrap();
        scene.insert(b).unwrap();
    }
    // The thesis's own integrator and halving rule blow up within a few steps (VALIDATION.md
    // §9.3, §9.4); the validation's classic contact steps with velocity Verlet instead.
    let config = SimConfig {
        integrator: Integrator::VelocityVerlet,
        timestep: SimConfig::modern().timestep,
        ..SimConfig::classic()
    };
    let mut sim = Simulation::new(scene, config).unwrap();
    let mut touched = false;
    for _ in 0..steps {
        sim.step().unwrap();
        touched |= sim
            .drain_events()
            .iter()
            .any(|e| matches!(e, Event::ContactBegan { .. }));
    }
    assert!(touched, "the spheres must meet to guard the contact stages");
    sim
}

#[test]
fn classic_impact_is_unchanged() {
    let sim = classic_pair(400);
    let h = state_hash(&sim);
    println!("classic: hash {h:#018x}");
    assert_eq!(h, GOLDEN_CLASSIC, "hash {h:#018x}");
}

/// Two rubber spheres 21 cells across in modern mode with e = 0.5 (Walton–Braun), large enough
/// (9,890 particles, over 2,048 patches a body) that the parallel stages run.
#[test]
fn modern_pair_on_the_parallel_paths_is_unchanged() {
    let rubber = Material::builder("rubber")
        .density(1100.0)
        .young_modulus(10e6)
        .restitution(0.5)
        .build()
        .unwrap();
    let (r, cells) = (0.05, 21);
    let l = 2.0 * r / cells as f64;
    let mut scene = Scene::with_extents(
        Dim::Three,
        (Vector::new(-0.2, -0.1, -0.1), Vector::new(0.2, 0.1, 0.1)),
    )
    .unwrap();
    for (x, v) in [(-1.0, 2.0), (1.0, -2.0)] {
        let c = Vector::new(x * (r + 0.25 * l), 0.01 * x, 0.0);
        let mut b = body(
            &Solid::from_shell(Sphere::new(c, r).unwrap()),
            cells,
            &rubber,
            Mode::Modern,
        );
        b.set_velocity(Vector::new(v, 0.0, 0.0), Vector::new(0.0, 0.0, v))
            .unwrap();
        scene.insert(b).unwrap();
    }
    // Pinned before the springs' dashpot became the modern default (issue 11): the hash is of
    // the undamped lattice, which this configuration still runs.
    let config = SimConfig {
        internal_damping: InternalDamping::None,
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(scene, config).unwrap();
    let mut force: f64 = 0.0;
    for _ in 0..150 {
        force = force.max(sim.step().unwrap().contact_force);
    }
    assert!(force > 0.0, "the spheres must meet");
    let h = state_hash(&sim);
    println!(
        "modern pair: {} particles, hash {h:#018x}",
        sim.scene()
            .iter()
            .map(|(_, b)| b.particle_count())
            .sum::<usize>()
    );
    assert_eq!(h, GOLDEN_PAIR, "hash {h:#018x}");
}

// Updated in session 5, meant: the modern step rule holds its step (pipeline/timestep.rs,
// `StepHold`: it shrinks at once but grows only by 1.25 after 64 steps with room), because a
// step that changed every step made leapfrog walk in energy (a resting disc gained a third of
// its energy in 2.75 s with dissipation off). Before: pair 0xb86c_2bc1_4847_2819, modern
// 0x75d3_feac_d4a5_4076, classic 0xcf60_087e_f35a_2b98 (this classic impact runs the modern
// rule's `TimestepRule::Stable`).
//
// Updated in session 8, meant (issue 12, fracture that gains energy): the stability bound reads
// a contact's stiffness with the Gershgorin factor of its weights (`Push::stiffness_scale` in
// pipeline/contact.rs: weights linearised or extrapolated past a partition of unity sum to more
// than 1 in magnitude), so the pair's step is slightly shorter where such weights touch; and a
// patch re-tied outside an intact cell after fracture moves with the cell's affine part
// (`affine_weights` in damage/split.rs). Before: pair 0xe095_96f9_1569_0b2d, modern
// 0xce05_ed40_3537_527c (the classic impact is unchanged).
//
// Updated in session 9, meant (issue 11 item 3, symmetry): a sphere's bands of surface pieces
// have a multiple of four sectors, and a mesh's quad faces
// are cut into a grid of parallelograms instead of the triangles of their diagonal, so that the
// pieces of a mirror-symmetric body are mirror-symmetric: both spheres of the pair carry other
// patches. Before: pair 0x324a_3e4c_828f_2dbc, modern 0x7c99_6931_77c2_278a (the ball is a
// sphere, the plate a box); the classic impact is unchanged (its bumpers carry no patches).
//
// Updated in session 10, meant (issue 12 item 1, fracture-energy-balance): an overlap that
// grows in one step beyond what motion explains now goes into the offset whole, not less the
// allowance (`grown_offset`, contact.rs), so a contact made by fracture starts with no penalty
// energy. The spinning pair reaches it where a patch's nearest partner changes; the fast
// runner's contact lines (hertz, dynamics, damping, friction) are unchanged to every digit.
// Before: pair 0x5b6e_238e_e1bc_2718, modern 0x65d3_6031_af3c_e9ce; the classic impact is
// unchanged.
//
// Updated again in session 10, meant (issue 11 item 3, energy): a patch's contact stiffness
// follows its reference area, not its current one, so that the push is the gradient of its
// energy (`contact_area`, pipeline/contact.rs). Before: pair 0xe739_43c7_4cd5_b4ef, modern
// 0x21f8_c884_41ed_cbb4; the classic impact is unchanged.
//
// And once more in session 10, meant (issue 11 item 3, symmetry): a patch at equal distances
// (to a relative 1e-9) from several partners shares its push among them instead of taking
// the first in the broadphase's order (`collect_pushes`, pipeline/contact.rs). The ball and
// plate of the modern impact have such ties; the pair has none (its hash is unchanged).
// Before: modern 0x573e_8a68_5ade_9812.
const GOLDEN_PAIR: u64 = 0x51b6_d07c_0cfb_dd45;
//
// Updated in session 8 (issue 11 item 2), meant: the deep-particle backstop
// (pipeline/backstop.rs) pushes out single-particle grit of the shattering plate that came
// more than half a cell inside the steel ball (0.50–0.53 cell deep, logged before the rebase
// on session 8's fracture-energy commit; before, nothing met a
// particle without a surface inside a body that has one). It engages in no other golden scene:
// the pair and classic hashes are unchanged. Before: modern 0xd001_b247_fa60_9037.
const GOLDEN_MODERN: u64 = 0xac67_4c94_db78_44e0;
const GOLDEN_CLASSIC: u64 = 0x0849_e05f_9d41_5726;
