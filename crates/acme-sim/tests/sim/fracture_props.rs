//! Property tests of denting, fracture and splitting (docs/fracture.md): random small blocks
//! with random particle velocities and thresholds, stepped a few times.
//!
//! - particles are never created or lost (the multiset of lattice sites over all bodies is
//!   the block's);
//! - no spring joins two bodies: every body's springs join its own particles, and every body
//!   is one connected component (a body that fell apart was split);
//! - a body with no broken spring is never split: every `Split` follows `Fractured` events of
//!   the same body in the same step, and a body that cannot break never splits.

use std::collections::HashSet;

use acme_core::statics::block_grid;
use acme_core::{
    Body, DentThreshold, Dim, FractureThreshold, LatticeOptions, Material, Scene, SpringTable,
    Vector,
};
use acme_sim::damage::components;
use acme_sim::{ContactModel, Event, SimConfig, Simulation};
use proptest::prelude::*;

#[derive(Clone, Debug)]
struct Setup {
    dim: Dim,
    cells: [usize; 3],
    classic_lattice: bool,
    dent: Option<f64>,
    fracture: Option<f64>,
    skip_unaffected: bool,
    /// Particle velocities, m/s (cycled over the particles).
    velocities: Vec<[f64; 3]>,
}

fn setup() -> impl Strategy<Value = Setup> {
    (
        prop_oneof![Just(Dim::Two), Just(Dim::Three)],
        2usize..6,
        1usize..4,
        1usize..3,
        any::<bool>(),
        prop::option::of(0.002f64..0.02),
        prop::option::of(0.025f64..0.1),
        any::<bool>(),
        prop::collection::vec(prop::array::uniform3(-2.0f64..2.0), 1..16),
    )
        .prop_map(
            |(dim, nx, ny, nz, classic_lattice, dent, fracture, skip_unaffected, velocities)| {
                Setup {
                    dim,
                    cells: [nx, ny, if dim == Dim::Two { 1 } else { nz }],
                    classic_lattice,
                    dent,
                    fracture,
                    skip_unaffected,
                    velocities,
                }
            },
        )
}

fn build(s: &Setup) -> Simulation {
    let mut m = Material::builder("block")
        .density(1000.0)
        .young_modulus(1e5);
    if let Some(d) = s.dent {
        m = m.dent(DentThreshold::Strain(d));
    }
    if let Some(f) = s.fracture {
        m = m.fracture(FractureThreshold::Strain(f));
    }
    let m = m.build().unwrap();
    let options = if s.classic_lattice {
        LatticeOptions::classic()
    } else {
        LatticeOptions::modern()
    };
    let mut body = Body::from_grid(&block_grid(s.dim, s.cells, 0.01), &m, &options).unwrap();
    for (i, v) in body.particles.velocity.iter_mut().enumerate() {
        let [x, y, z] = s.velocities[i % s.velocities.len()];
        *v = Vector::new(x, y, if s.dim == Dim::Two { 0.0 } else { z });
    }
    let mut scene = Scene::with_extents(s.dim, (Vector::splat(-1.0), Vector::splat(1.0))).unwrap();
    scene.insert(body).unwrap();
    // The mode is the body's (its damage rules); a block has no exact surface to embed, so
    // its particles meet through bumper springs.
    let mut config = SimConfig::modern();
    config.mode = options.mode;
    config.contact = ContactModel::Bumper { tolerance: None };
    config.skip_unaffected = s.skip_unaffected;
    // Random velocities load the springs hard: a generous watchdog, and no energy balance
    // (grid-scale noise at the stable step carries an integration error of tens of per cent
    // of its energy, which the balance would rightly flag; this test is about the particles).
    config.energy_blowup = 1e6;
    config.energy_balance = None;
    Simulation::new(scene, config).unwrap()
}

fn sites(sim: &Simulation) -> Vec<[i32; 3]> {
    let mut all: Vec<[i32; 3]> = sim
        .scene()
        .iter()
        .flat_map(|(_, b)| b.particles.site.iter().copied())
        .collect();
    all.sort_unstable();
    all
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn damage_keeps_particles_and_splits_only_what_broke(s in setup()) {
        let mut sim = build(&s);
        let initial = sites(&sim);
        let mass0: f64 = sim.scene().iter().map(|(_, b)| b.total_mass()).sum();
        for _ in 0..25 {
            sim.step().unwrap();
            let events = sim.drain_events();
            // Never created or lost.
            prop_assert_eq!(sites(&sim), initial.clone());
            let mass: f64 = sim.scene().iter().map(|(_, b)| b.total_mass()).sum();
            prop_assert!((mass - mass0).abs() <= 1e-12 * mass0);
            for (_, b) in sim.scene().iter() {
                let n = b.particle_count() as u32;
                for &[p, q] in &b.springs.ends {
                    prop_assert!(p < n && q < n && p != q);
                }
                prop_assert_eq!(&b.spring_table, &SpringTable::build(b.particle_count(), &b.springs.ends).unwrap());
                // One body, one component: nothing joins two bodies, nothing apart stays one.
                prop_assert_eq!(components(b).count, 1, "body {} is not connected", b.name);
            }
            let fractured: HashSet<_> = events
                .iter()
                .filter_map(|e| match e {
                    Event::Fractured { body, .. } => Some(*body),
                    _ => None,
                })
                .collect();
            for e in &events {
                if let Event::Split { parent, pieces, .. } = e {
                    prop_assert!(fractured.contains(parent), "split without a broken spring");
                    prop_assert!(pieces.len() >= 2);
                    prop_assert!(!sim.scene().contains(*parent));
                }
            }
            if s.fracture.is_none() {
                prop_assert!(fractured.is_empty());
                prop_assert_eq!(sim.scene().len(), 1);
            }
        }
    }
}
