//! The Kalthoff–Winkler test (acme_validate::kalthoff, docs/fracture.md §7): the plate as cut,
//! and a coarse run's cracks. The angle against 70° is the runner's `kalthoff-winkler-angle`
//! at 100 and 200 cells across (`cargo run --release -p acme-validate -- --only fracture`).

use acme_validate::kalthoff::{self, KalthoffSetup};
use acme_validate::{Size, Status};

/// The notches cut exactly the springs across their lines: at 40 cells across (l = 2.5 mm) a
/// notch is 20 cells long, crossed by 20 axis springs and by 2 diagonals at each of the 19
/// column boundaries inside it: 58 springs per notch.
#[test]
fn the_notches_cut_the_springs_across_them() {
    let l = kalthoff::WIDTH / 40.0;
    let plate = kalthoff::plate(l).unwrap();
    let uncut = acme_core::Body::from_grid(
        &acme_core::statics::block_grid(acme_shape::Dim::Two, [40, 80, 1], l),
        &plate.material,
        &acme_core::LatticeOptions::modern(),
    )
    .unwrap();
    assert_eq!(uncut.spring_count() - plate.spring_count(), 2 * 58);
    // Nothing is damaged as made: the notches count as built.
    for p in 0..plate.particle_count() {
        assert_eq!(
            plate.spring_table.of(p as u32).len() as u32,
            plate.particles.built_springs[p]
        );
    }
    assert!(
        kalthoff::plate(kalthoff::WIDTH / 30.0).is_err(),
        "30 cells put the notches inside cells"
    );
}

/// A coarse run (40 cells across): a crack leaves each notch tip and grows past the 40 mm of
/// the fit; the two are mirror images (the set-up is symmetric about y = 100 mm, and nothing in
/// the step depends on the order of the particles beyond round-off); neither runs along a
/// lattice direction (45° or 90°, within the 5° of the reference's tolerance); and breaking
/// adds no energy: the work account's residual is not a gain beyond 0.5 % of the energy in
/// play (issue 12's bound for fracture with dissipation off; this steel has e = 1).
#[test]
fn a_coarse_plate_cracks_from_both_tips_symmetrically_off_the_lattice_directions() {
    let r = kalthoff::run(KalthoffSetup::with_cells(40)).unwrap();
    let (up, down) = (
        r.upper.expect("an upper crack"),
        r.lower.expect("a lower crack"),
    );
    println!("upper {up:?}, lower {down:?}, {} broken", r.broken);
    assert!(up.length > 0.04 && down.length > 0.04);
    assert!(
        (up.angle - down.angle).abs() < 1e-6,
        "{} against {}",
        up.angle,
        down.angle
    );
    for a in [up.angle, down.angle] {
        assert!(
            (a - 45.0).abs() > 5.0 && (a - 90.0).abs() > 5.0,
            "locked at {a}°"
        );
    }
    let w = r.sim.work();
    println!("{w}");
    assert!(
        w.relative_residual() < 5e-3,
        "residual {}",
        w.relative_residual()
    );
}

/// The runner's lines: the exact case name, the reference 70° and a 5° tolerance, one per
/// resolution, each with a measured angle.
#[test]
fn the_runner_lines() {
    let rs = kalthoff::cases(Size::Fast);
    assert_eq!(rs.len(), 2);
    for r in &rs {
        println!("{} | {}", r.line(), r.note);
        assert_eq!(r.case, "kalthoff-winkler-angle");
        assert_eq!(r.reference, 70.0);
        assert!(r.measured.is_finite());
        assert!(r.line().contains("tol=5"));
        assert!(matches!(r.status, Status::Pass | Status::Fail));
    }
}
