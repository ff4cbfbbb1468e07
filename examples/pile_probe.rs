//! A probe of issue 11: N rubber discs (or spheres) dropped into a box under the default
//! modern configuration, printing the energy, its account and the kinetic energy (total,
//! centres of mass, rotation) as the pile settles.
//!
//! `cargo run --release -p acme --example pile_probe -- N UNTIL [ZETA] [2d|3d] [MU]`: N bodies,
//! simulated seconds, the springs' damping ratio (0 keeps the default `FromRestitution`, a
//! negative value turns it off), `3d` for spheres, the friction coefficient (default 0).
use acme::prelude::*;
use std::env;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = env::args().collect();
    let n: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(25);
    let until: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(0.5);
    let zeta: f64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(0.0);
    let dim3 = args.get(4).map(|s| s == "3d").unwrap_or(false);
    let mu: f64 = args.get(5).map(|s| s.parse().unwrap()).unwrap_or(0.0);
    let r = 0.01;
    let rubber = Material::builder("disc")
        .density(1100.0)
        .young_modulus(10e6)
        .restitution(0.5)
        .friction(mu, mu)
        .build()?;
    let mut config = SimConfig {
        gravity: Vector::new(0.0, -9.81, 0.0),
        ..SimConfig::modern()
    };
    if zeta != 0.0 {
        config.internal_damping = if zeta < 0.0 {
            InternalDamping::None
        } else {
            InternalDamping::Ratio(zeta)
        };
    }
    let dim = if dim3 { Dim::Three } else { Dim::Two };
    let mut sim = Simulation::new(Scene::new(dim), config)?;
    let side = (n as f64).powf(if dim3 { 1.0 / 3.0 } else { 0.5 }).ceil() as usize;
    let pitch = 2.3 * r;
    let mut mass = 0.0;
    let mut k = 0;
    'outer: for j in 0..100 {
        for i in 0..side {
            for kk in 0..(if dim3 { side } else { 1 }) {
                if k == n {
                    break 'outer;
                }
                let x = (i as f64 - (side as f64 - 1.0) / 2.0) * pitch + 0.001 * (j % 2) as f64;
                let z = if dim3 {
                    (kk as f64 - (side as f64 - 1.0) / 2.0) * pitch
                } else {
                    0.0
                };
                let y = r + 0.002 + j as f64 * pitch;
                let solid = if dim3 {
                    Solid::from_shell(Sphere::new(Vector::new(x, y, z), r)?)
                } else {
                    Solid::from_shell(Circle::new(DVec2::new(x, y), r)?)
                };
                let cells = if dim3 { 9 } else { 17 };
                let h = sim.add_body(&Body::builder(&solid, &rubber).cells(cells))?;
                mass += sim.scene().get(h).unwrap().total_mass();
                k += 1;
            }
        }
    }
    let half = side as f64 * pitch / 2.0 + 0.002;
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Y,
    })?;
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::new(-half, 0.0, 0.0),
        normal: Vector::X,
    })?;
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::new(half, 0.0, 0.0),
        normal: -Vector::X,
    })?;
    if dim3 {
        sim.add_obstacle(Obstacle::HalfSpace {
            point: Vector::new(0.0, 0.0, -half),
            normal: Vector::Z,
        })?;
        sim.add_obstacle(Obstacle::HalfSpace {
            point: Vector::new(0.0, 0.0, half),
            normal: -Vector::Z,
        })?;
    }
    let e0 = sim.energy().total();
    let (mut low, mut worst) = (e0, 0.0f64);
    let mut next = 0.0;
    let t0 = std::time::Instant::now();
    let mut began = 0usize;
    let mut kmax = 0.0f64;
    while sim.time() < until {
        let rep = sim.step()?;
        began += sim
            .drain_events()
            .iter()
            .filter(|e| format!("{e:?}").contains("Began"))
            .count();
        let en = sim.energy();
        let e = en.total();
        low = low.min(e);
        kmax = kmax.max(en.kinetic);
        worst = worst.max(e - low);
        if sim.time() >= next {
            // centre-of-mass kinetic energy
            let mut kcom = 0.0;
            let mut krot = 0.0;
            for (_, b) in sim.scene().iter() {
                let m = b.total_mass();
                let p: Vector = b
                    .particles
                    .velocity
                    .iter()
                    .zip(&b.particles.mass)
                    .map(|(v, m)| *v * *m)
                    .sum();
                kcom += 0.5 * p.length_squared() / m;
                let x: Vector = b
                    .particles
                    .position
                    .iter()
                    .zip(&b.particles.mass)
                    .map(|(x, m)| *x * *m)
                    .sum::<Vector>()
                    / m;
                let (mut l, mut i) = (Vector::ZERO, 0.0);
                for ((xi, vi), mi) in b
                    .particles
                    .position
                    .iter()
                    .zip(&b.particles.velocity)
                    .zip(&b.particles.mass)
                {
                    l += *mi * (*xi - x).cross(*vi - p / m);
                    i += *mi * (*xi - x).length_squared();
                }
                krot += 0.5 * l.length_squared() / i;
            }
            let w = sim.work();
            println!(
                "  work: start {:.4e} now {:.4e} cd {:.3e} id {:.3e} dmg {:.3e} resid {:.3e} scale {:.3e}",
                w.start,
                w.now,
                w.contact_damping,
                w.internal_damping,
                w.damage,
                w.residual(),
                w.scale
            );
            println!(
                "t {:.3} E {:.4e} ({:+.1}%) KE {:.3e} KEcom {:.3e} worst_rise {:.3e} dmp {:.2e} began {} dt {:.2e}",
                sim.time(),
                e,
                100.0 * (e / e0 - 1.0),
                en.kinetic,
                kcom,
                worst,
                rep.damping_work,
                began,
                rep.dt
            );
            println!(
                "   window KE max {:.3e} krot(approx) {:.3e} /released {:.3e}",
                kmax,
                krot,
                kmax / (e0 - e).max(1e-30)
            );
            kmax = 0.0;
            next += until / 20.0;
        }
    }
    println!(
        "mass {mass} wall {:.1}s steps {}",
        t0.elapsed().as_secs_f64(),
        sim.steps()
    );
    Ok(())
}
