//! Internal dashpots: two equal particles joined by one spring with damping ratio ζ are a
//! damped oscillator `μ·ẍ + c·ẋ + k·x = 0` (μ = m/2, c = 2ζ·√(k·μ)), whose successive peaks
//! fall by the logarithmic decrement `δ = 2π·ζ/√(1 − ζ²)`. The dashpot needs the velocity at
//! the new positions, which a step does not have yet; how it is predicted biases δ by O(ω·dt).

use acme_core::statics::block_grid;
use acme_core::{Body, Dim, LatticeOptions, Material, Mode, Scene, Vector};
use acme_sim::{InternalDamping, SimConfig, Simulation, TimestepRule};

/// Measured ζ (from the mean log decrement over the first `periods` peaks) at ω0·dt = `wdt`.
fn measured_zeta(zeta: f64, wdt: f64, periods: usize) -> f64 {
    let l = 0.01;
    let grid = block_grid(Dim::Three, [2, 1, 1], l);
    let m = Material::builder("pair")
        .density(1000.0)
        .young_modulus(1e6)
        .build()
        .unwrap();
    // One axis spring (the classic stencil), in a modern run.
    let options = LatticeOptions {
        mode: Mode::Modern,
        ..LatticeOptions::classic()
    };
    let mut body = Body::from_grid(&grid, &m, &options).unwrap();
    assert_eq!((body.particle_count(), body.spring_count()), (2, 1));
    let k = body.springs.stiffness[0];
    let mu = 0.5 * body.particles.mass[0];
    let w0 = (k / mu).sqrt();
    body.particles.position[1].x += 1e-4;
    let mut scene =
        Scene::with_extents(Dim::Three, (Vector::splat(-0.1), Vector::splat(0.1))).unwrap();
    let h = scene.insert(body).unwrap();
    let config = SimConfig {
        gravity: Vector::ZERO,
        internal_damping: InternalDamping::Ratio(zeta),
        timestep: TimestepRule::Fixed(wdt / w0),
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(scene, config).unwrap();
    let ext = |sim: &Simulation| {
        let p = &sim.scene().get(h).unwrap().particles.position;
        (p[1] - p[0]).length() - l
    };
    // Peaks of the extension, refined by a parabola through the three samples around each.
    let (mut prev2, mut prev1) = (f64::NAN, ext(&sim));
    let mut peaks = Vec::new();
    while peaks.len() < periods + 1 {
        sim.step().unwrap();
        let x = ext(&sim);
        if prev1 > prev2 && prev1 >= x {
            let denom = prev2 - 2.0 * prev1 + x;
            let top = prev1 - 0.125 * (x - prev2).powi(2) / denom;
            peaks.push(top);
        }
        prev2 = prev1;
        prev1 = x;
    }
    let delta = (peaks[0] / peaks[periods]).ln() / periods as f64;
    // δ = 2πζ/√(1 − ζ²) → ζ = δ/√(4π² + δ²).
    delta / (4.0 * std::f64::consts::PI.powi(2) + delta * delta).sqrt()
}

#[test]
fn internal_dashpot_gives_its_damping_ratio() {
    for zeta in [0.02, 0.05, 0.1] {
        let z = measured_zeta(zeta, 0.05, 5);
        // 1 % of ζ at ω0·dt = 0.05 (the half-step velocity's bias is O(ω·dt); measured
        // +0.1 % here, +0.3 % at ω0·dt = 0.2: `internal_dashpot_bias_table`).
        assert!((z / zeta - 1.0).abs() < 0.01, "ζ = {zeta}: measured {z}");
    }
}

#[test]
#[ignore = "prints the bias against ω0·dt"]
fn internal_dashpot_bias_table() {
    for wdt in [0.02, 0.05, 0.1, 0.2, 0.5] {
        let z = measured_zeta(0.05, wdt, 5);
        println!(
            "ω0·dt = {wdt}: ζ measured {z:.5} for 0.05 ({:+.2} %)",
            100.0 * (z / 0.05 - 1.0)
        );
    }
}
