//! Fast versions of the numerical-stability stress table (examples/stress.rs,
//! docs/reliability.md): dissipation off, no NaN, the energy never gained, and a body far from
//! the origin behaving as at the origin.

use acme::prelude::*;

fn elastic() -> SimConfig {
    SimConfig {
        gravity: Vector::ZERO,
        ..SimConfig::modern().without_dissipation()
    }
}

/// Two spheres of radius 1 cm, 7 cells across, meeting head-on at 1 m/s around `at`; the
/// second `density_ratio` times denser. Returns the energies at the start and at the end.
fn impact(at: Vector, density_ratio: f64) -> (f64, f64) {
    let mut sim = Simulation::new(Scene::new(Dim::Three), elastic()).unwrap();
    let (r, gap) = (0.01, 0.0015);
    for (ratio, side) in [(1.0, -1.0), (density_ratio, 1.0)] {
        let m = Material::builder("m")
            .density(1100.0 * ratio)
            .young_modulus(10e6)
            .build()
            .unwrap();
        let centre = at + Vector::new(side * (r + 0.5 * gap), 0.0, 0.0);
        let body = Body::builder(&Solid::from_shell(Sphere::new(centre, r).unwrap()), &m)
            .cells(7)
            .velocity(Vector::new(-side * 0.5, 0.0, 0.0));
        sim.add_body(&body).unwrap();
    }
    let e0 = sim.energy().total();
    sim.run_until(0.004).unwrap();
    let e = sim.energy().total();
    assert!(e.is_finite());
    (e0, e)
}

#[test]
fn a_mass_ratio_of_ten_thousand_keeps_its_energy() {
    let (e0, e) = impact(Vector::ZERO, 1e4);
    // Dissipation off: the energy may only be lost to integration error, 1e-3 at most.
    assert!(
        e <= e0 * (1.0 + 1e-6) && e >= e0 * (1.0 - 1e-3),
        "{e0} -> {e}"
    );
}

#[test]
fn a_body_far_from_the_origin_behaves_as_at_the_origin() {
    let (a0, a) = impact(Vector::ZERO, 1.0);
    let (b0, b) = impact(Vector::new(1e4, 0.0, 0.0), 1.0);
    // f64 positions 10⁴ m out resolve 2e-12 m, a millionth of a cell: the same run.
    assert!(
        ((a - a0) / a0 - (b - b0) / b0).abs() < 1e-6,
        "{a0} -> {a}, {b0} -> {b}"
    );
    assert!(a <= a0 * (1.0 + 1e-6), "{a0} -> {a}");
}
