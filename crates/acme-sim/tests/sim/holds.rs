//! Issue 11 item 5: held particles (displacement boundary conditions). A bar clamped at one end
//! and pulled slowly at the other is a tensile test: the grip's load is Hooke's `E·A·ε`
//! (the lattice's Young's modulus is exact, VALIDATION.md §2), the clamp carries the opposite,
//! and the work the grip did is the spring energy stored plus what the dashpots took.

use acme_core::statics::block_grid;
use acme_core::{Body, Dim, FractureThreshold, LatticeOptions, Material, Scene, Vector};
use acme_sim::{ContactModel, InternalDamping, PrescribedMotion, SimConfig, SimError, Simulation};

const L: f64 = 0.01;
const E: f64 = 1e6;

fn bar(fracture: Option<f64>) -> (Simulation, acme_core::BodyHandle, Vec<u32>, Vec<u32>) {
    let mut m = Material::builder("bar").density(1000.0).young_modulus(E);
    if let Some(f) = fracture {
        m = m.fracture(FractureThreshold::Strain(f));
    }
    let body = Body::from_grid(
        &block_grid(Dim::Three, [12, 3, 3], L),
        &m.build().unwrap(),
        &LatticeOptions::modern(),
    )
    .unwrap();
    let sites = &body.particles.site;
    let (lo, hi) = (
        sites.iter().map(|s| s[0]).min().unwrap(),
        sites.iter().map(|s| s[0]).max().unwrap(),
    );
    let end = |x: i32| -> Vec<u32> {
        (0..sites.len() as u32)
            .filter(|&i| sites[i as usize][0] == x)
            .collect()
    };
    let (clamp, grip) = (end(lo), end(hi));
    let mut scene = Scene::new(Dim::Three);
    let h = scene.insert(body).unwrap();
    // A block has no exact surface to embed: it meets nothing here, bumpers are the model.
    let config = SimConfig {
        internal_damping: InternalDamping::Ratio(0.3),
        contact: ContactModel::Bumper { tolerance: None },
        ..SimConfig::modern()
    };
    (Simulation::new(scene, config).unwrap(), h, clamp, grip)
}

#[test]
fn a_clamped_bar_pulled_slowly_obeys_hooke() {
    let (mut sim, h, clamp, grip) = bar(None);
    let length = {
        let p = &sim.scene().get(h).unwrap().particles.position;
        p[grip[0] as usize].x - p[clamp[0] as usize].x
    };
    let c = sim.hold(h, &clamp, PrescribedMotion::Static).unwrap();
    let speed = 0.01; // m/s, ≪ the bar's wave speed √(E/ρ) = 31.6 m/s
    let g = sim
        .hold(
            h,
            &grip,
            PrescribedMotion::Velocity(Vector::new(speed, 0.0, 0.0)),
        )
        .unwrap();
    let strain = 0.01;
    let until = strain * length / speed;
    sim.run_until(until).unwrap();
    // Stop the grip and let the bar settle.
    sim.set_hold_motion(g, PrescribedMotion::Static).unwrap();
    sim.run_until(until + 0.05).unwrap();
    let p = &sim.scene().get(h).unwrap().particles.position;
    let stretch = p[grip[0] as usize].x - p[clamp[0] as usize].x - length;
    let eps = stretch / length;
    let area = (3.0 * L) * (3.0 * L);
    let hooke = E * area * eps;
    let (fc, fg) = (
        sim.hold_reactions()[c.index()],
        sim.hold_reactions()[g.index()],
    );
    println!(
        "ε = {eps}, grip {:?}, clamp {:?}, Hooke {hooke} N",
        fg.force, fc.force
    );
    assert!((eps - strain).abs() < 1e-3 * strain, "{eps}");
    // The bar pulls the grip back and the clamp forward.
    assert!(
        (-fg.force.x / hooke - 1.0).abs() < 0.05,
        "{} against {hooke}",
        fg.force.x
    );
    assert!(
        (fc.force.x + fg.force.x).abs() < 0.01 * hooke,
        "{fc:?} {fg:?}"
    );
    assert!(fg.force.y.abs() < 1e-6 * hooke && fg.force.z.abs() < 1e-6 * hooke);
    let w = sim.work();
    println!("{w:?}, residual {:e}", w.residual());
    assert!(w.external > 0.0);
    assert!(w.residual().abs() < 0.01 * w.scale, "{w:?}");
}

#[test]
fn a_hold_follows_its_particles_into_the_pieces() {
    let (mut sim, h, clamp, grip) = bar(Some(0.02));
    let c = sim.hold(h, &clamp, PrescribedMotion::Static).unwrap();
    let g = sim
        .hold(
            h,
            &grip,
            PrescribedMotion::Velocity(Vector::new(2.0, 0.0, 0.0)),
        )
        .unwrap();
    let mut split = false;
    let mut broken = 0;
    while sim.time() < 0.02 {
        sim.step().unwrap();
        for e in sim.drain_events() {
            split |= matches!(e, acme_sim::Event::Split { .. });
            broken += usize::from(matches!(e, acme_sim::Event::Fractured { .. }));
        }
    }
    println!("{broken} springs broke, {} bodies", sim.scene().len());
    assert!(split, "the bar never broke");
    // The grip still moves its particles, now on a piece of the bar, and the broken bar
    // no longer pulls it back (the pieces are free).
    let v = Vector::new(2.0, 0.0, 0.0);
    let moving = sim
        .scene()
        .iter()
        .filter(|(_, b)| {
            b.particles
                .velocity
                .iter()
                .any(|u| (*u - v).length() < 1e-12)
        })
        .count();
    assert!(moving >= 1);
    let _ = (c, g);
}

#[test]
fn hold_errors_name_the_field() {
    let (mut sim, h, clamp, _) = bar(None);
    let field = |r: Result<acme_sim::HoldId, SimError>| match r {
        Err(SimError::InvalidParameter { field, .. }) => field,
        Err(other) => panic!("{other}"),
        Ok(_) => panic!("accepted"),
    };
    assert_eq!(field(sim.hold(h, &[], PrescribedMotion::Static)), "hold");
    assert_eq!(
        field(sim.hold(h, &[1_000_000], PrescribedMotion::Static)),
        "hold"
    );
    assert_eq!(
        field(sim.hold(
            h,
            &clamp,
            PrescribedMotion::Velocity(Vector::splat(f64::INFINITY))
        )),
        "hold motion"
    );
    let id = sim.hold(h, &clamp, PrescribedMotion::Static).unwrap();
    sim.release(id).unwrap();
    assert!(matches!(
        sim.release(id),
        Err(SimError::InvalidParameter { field: "hold", .. })
    ));
}
