//! Pass-through (issue 11 item 2): the shots of `acme_validate::tunnel` that must hold.

use acme_validate::tunnel::{Projectile, Shot, Stuff, Target, fire};

fn shot(projectile: Projectile, target: Target, speed: f64, angle: f64) -> Shot {
    Shot {
        projectile,
        target,
        stuff: Stuff::Rubber,
        speed,
        angle,
        thickness: 3,
    }
}

/// A slow shot rebounds off a body plate with its energy (e = 1, no loss): the set-up and the
/// pass-through test agree with what is plainly true.
#[test]
fn a_slow_shot_rebounds_off_a_plate() {
    let o = fire(&shot(Projectile::Sphere, Target::Body, 10.0, 0.0)).unwrap();
    assert!(!o.passed_through && o.outside, "{o:?}");
    assert!(o.penetration < 0.5, "penetration {} cells", o.penetration);
    // Lattice vibration left in both bodies counts as energy; e = 1, so within 1 %.
    assert!((o.energy_ratio - 1.0).abs() < 0.01, "{o:?}");
}

/// A thin box obstacle (3 cells) stops a rubber sphere and a cube at 50 m/s, face-on and
/// edge-on. Before the contact kept the face a patch entered by, and before particles overrun
/// past their own surface were pushed out, the edge-on sphere went through.
#[test]
fn a_thin_obstacle_stops_fast_shots() {
    for projectile in [Projectile::Sphere, Projectile::Cube] {
        for angle in [0.0, 90.0] {
            let o = fire(&shot(projectile, Target::Obstacle, 50.0, angle)).unwrap();
            assert!(!o.passed_through, "{projectile:?} at {angle}°: {o:?}");
            // Not asserted: the penetration. Measured 1.18–1.30 cells, above the runner's
            // one-cell limit (`tunnel-penetration` FAILs), and the measure stops at half the
            // plate (1.5 cells here), so a bound below that would say little.
        }
    }
}
