//! Issue 11 item 4: friction between two bodies. A square block slides on a slab (a body,
//! clamped at its base by a hold) and stops at `v0²/(2·μ·g)`: the pair's friction is a
//! configured `FrictionPair` that overrides the materials' mix, so the test also checks the
//! override. Without friction the block keeps its speed.

use acme_core::{Body, Friction, Material, Scene};
use acme_shape::{Dim, Polygon, Solid, Vector};
use acme_sim::{FrictionPair, PrescribedMotion, SimConfig, Simulation};
use glam::DVec2;

const G: f64 = 9.81;

fn material(name: &str, mu: f64) -> Material {
    Material::builder(name)
        .density(1000.0)
        .young_modulus(1e6)
        .restitution(0.5)
        .friction(mu, mu)
        .build()
        .unwrap()
}

fn rectangle(x0: f64, y0: f64, x1: f64, y1: f64) -> Solid {
    Solid::from_shell(
        Polygon::new(vec![
            DVec2::new(x0, y0),
            DVec2::new(x1, y0),
            DVec2::new(x1, y1),
            DVec2::new(x0, y1),
        ])
        .unwrap(),
    )
}

/// The block's travel from launch at `v0` until it stops (or 0.3 s), and its final speed.
fn slide(pairs: Vec<FrictionPair>, block_mu: f64, v0: f64) -> (f64, f64) {
    let config = SimConfig {
        gravity: Vector::new(0.0, -G, 0.0),
        friction_pairs: pairs,
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(Scene::new(Dim::Two), config).unwrap();
    let l = 0.01 / 16.0;
    let slab = sim
        .add_body(
            &Body::builder(&rectangle(-0.03, -0.004, 0.05, 0.0), &material("slab", 0.1))
                .cell_size(l),
        )
        .unwrap();
    let block = sim
        .add_body(
            &Body::builder(
                &rectangle(-0.005, 1e-4, 0.005, 0.0101),
                &material("block", block_mu),
            )
            .cell_size(l),
        )
        .unwrap();
    let base: Vec<u32> = {
        let s = sim.scene().get(slab).unwrap();
        let y_min = s
            .particles
            .position
            .iter()
            .map(|p| p.y)
            .fold(f64::INFINITY, f64::min);
        (0..s.particle_count() as u32)
            .filter(|&i| s.particles.position[i as usize].y < y_min + 0.5 * l)
            .collect()
    };
    sim.hold(slab, &base, PrescribedMotion::Static).unwrap();
    sim.run_until(0.03).unwrap();
    let x = |sim: &Simulation| {
        let b = sim.scene().get(block).unwrap();
        (b.centre_of_mass(), b.momentum() / b.total_mass())
    };
    let x0 = x(&sim).0;
    sim.scene_mut()
        .get_mut(block)
        .unwrap()
        .set_velocity(Vector::new(v0, 0.0, 0.0), Vector::ZERO)
        .unwrap();
    let t0 = sim.time();
    while sim.time() < t0 + 0.3 {
        let r = sim.step().unwrap();
        assert!(r.friction_work <= 0.0, "{r:?}");
        if x(&sim).1.x <= 0.0 && sim.time() > t0 + 0.01 {
            break;
        }
    }
    let (c, v) = x(&sim);
    (c.x - x0.x, v.x)
}

#[test]
fn a_block_slides_to_rest_on_a_body_at_the_configured_pair_friction() {
    let mu = 0.3;
    let v0 = 0.2;
    // The mix of 0.5 (block) and 0.1 (slab) would be √0.05 = 0.224; the pair sets 0.3.
    let pair = FrictionPair {
        a: "slab".into(),
        b: "block".into(),
        friction: Friction::new(mu, mu),
    };
    let (d, v) = slide(vec![pair], 0.5, v0);
    let expected = v0 * v0 / (2.0 * mu * G);
    println!("slid {d} m (expected {expected}), end speed {v}");
    // 3 %: the slab is a deformable body of the same stiffness as the block.
    assert!((d / expected - 1.0).abs() < 0.03, "{d} against {expected}");
}

#[test]
fn a_frictionless_pair_keeps_its_speed() {
    let (d, v) = slide(Vec::new(), 0.0, 0.2);
    println!("slid {d} m, end speed {v}");
    // Frictionless (a zero coefficient mixes to zero): after 0.3 s still at 0.2 m/s.
    assert!((v - 0.2).abs() < 0.002, "{v}");
    assert!(d > 0.059, "{d}");
}
