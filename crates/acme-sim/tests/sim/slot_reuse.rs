//! A body removed through `scene_mut` leaves nothing behind: a body inserted into its freed
//! slot starts as it would in a fresh simulation. The simulation's per-body tables (states,
//! affected masks, contact histories and offsets) are keyed by generational handles, so the
//! new body (same slot, next generation) cannot inherit the old one's, as it did when they
//! were keyed by slot index.

use acme_core::{Body, LatticeOptions, Material, Mode, Scene};
use acme_shape::{Dim, RasterOptions, Solid, Sphere, Vector};
use acme_sim::{Event, Integrator, SimConfig, Simulation};

fn ball(centre: Vector, mode: Mode) -> Body {
    let solid = Solid::from_shell(Sphere::new(centre, 0.05).unwrap());
    let grid = solid
        .rasterize(&RasterOptions {
            cells: 8,
            ..Default::default()
        })
        .unwrap();
    let rubber = Material::builder("rubber")
        .density(1100.0)
        .young_modulus(1e7)
        .restitution(0.6)
        .build()
        .unwrap();
    let mut body = Body::from_grid(&grid, &rubber, &LatticeOptions::for_mode(mode)).unwrap();
    if mode == Mode::Modern {
        body.embed_surface(&solid.surface_patches(grid.cell_size / 2.0).unwrap())
            .unwrap();
    }
    body
}

fn config(mode: Mode) -> SimConfig {
    match mode {
        // The thesis's contact and affected front with a stable integrator and step.
        Mode::Classic => SimConfig {
            integrator: Integrator::VelocityVerlet,
            timestep: SimConfig::modern().timestep,
            ..SimConfig::classic()
        },
        Mode::Modern => SimConfig::modern(),
    }
}

fn scene(bodies: Vec<Body>) -> Scene {
    let mut scene =
        Scene::with_extents(Dim::Three, (Vector::splat(-0.3), Vector::splat(0.3))).unwrap();
    for b in bodies {
        scene.insert(b).unwrap();
    }
    scene
}

/// Every position and velocity, as bits, in slot then particle order.
fn bits(sim: &Simulation) -> Vec<u64> {
    sim.scene()
        .iter()
        .flat_map(|(_, b)| {
            b.particles
                .position
                .iter()
                .chain(&b.particles.velocity)
                .flat_map(|x| x.to_array())
                .map(f64::to_bits)
                .collect::<Vec<_>>()
        })
        .collect()
}

/// Body A moves right; body B (spinning, so it is affected from the start in classic mode, or
/// already hit by A in modern mode) is removed after `before` steps and body C, with as many
/// particles, goes into B's slot and flies at A. Returns the edited run and a fresh
/// simulation of A (as it was at the edit) and C, both stepped `after` more steps.
fn edited_and_fresh(mode: Mode, before: usize, after: usize) -> (Simulation, Simulation) {
    let mut a = ball(Vector::new(-0.053, 0.0, 0.0), mode);
    a.set_velocity(Vector::new(1.0, 0.0, 0.0), Vector::ZERO)
        .unwrap();
    let mut b = ball(Vector::new(0.06, 0.01, 0.0), mode);
    b.set_velocity(Vector::new(-1.5, 0.0, 0.0), Vector::new(0.0, 20.0, 5.0))
        .unwrap();
    let mut sim = Simulation::new(scene(vec![a, b]), config(mode)).unwrap();
    let mut b_met_a = false;
    for _ in 0..before {
        sim.step().unwrap();
        b_met_a |= sim
            .drain_events()
            .iter()
            .any(|e| matches!(e, Event::ContactBegan { .. }));
    }
    // In modern mode B has hit A (pair history, patch offsets); in classic it has not (A's
    // affected mask stays clear, as a fresh simulation's would).
    assert_eq!(b_met_a, mode == Mode::Modern);
    let handles = sim.scene().bodies().handles();
    let (ha, hb) = (handles[0], handles[1]);
    let a_now = sim.scene().get(ha).unwrap().clone();
    let b_now = sim.scene().get(hb).unwrap();
    let at = b_now.centre_of_mass() + Vector::new(0.04, 0.0, 0.0);
    let mut c = ball(Vector::new(at.x, 0.005, 0.0), mode);
    assert_eq!(c.particle_count(), b_now.particle_count());
    c.set_velocity(Vector::new(-2.0, 0.0, 0.0), Vector::ZERO)
        .unwrap();
    sim.scene_mut().remove(hb).unwrap();
    let hc = sim.scene_mut().insert(c.clone()).unwrap();
    assert_eq!(hc.index, hb.index, "C takes B's slot");
    assert_ne!(hc, hb);
    let mut fresh = Simulation::new(scene(vec![a_now, c]), config(mode)).unwrap();
    sim.drain_events();
    let mut met = false;
    for _ in 0..after {
        sim.step().unwrap();
        fresh.step().unwrap();
        met |= sim.drain_events().iter().any(|e| {
            matches!(e, Event::ContactBegan { body, partner, .. }
                if *body == ha && *partner == acme_sim::Partner::Body(hc))
        });
    }
    assert!(met, "A and C must meet to test the contact tables");
    (sim, fresh)
}

#[test]
fn a_body_in_a_freed_slot_starts_fresh_in_classic_mode() {
    let (edited, fresh) = edited_and_fresh(Mode::Classic, 20, 500);
    assert!(
        bits(&edited) == bits(&fresh),
        "the edited run differs from a fresh one"
    );
}

#[test]
fn a_body_in_a_freed_slot_starts_fresh_in_modern_mode() {
    let (edited, fresh) = edited_and_fresh(Mode::Modern, 150, 500);
    assert!(
        bits(&edited) == bits(&fresh),
        "the edited run differs from a fresh one"
    );
}
