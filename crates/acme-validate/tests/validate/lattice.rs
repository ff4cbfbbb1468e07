//! Fast versions of the static lattice cases (acme_validate::lattice, VALIDATION.md §2, §7A).
//! The full cases run in `cargo run --release --example validate`.

use acme_core::Mode;
use acme_validate::{Size, Status, lattice};

use super::show;

#[test]
fn lattice_moduli_match_the_closed_forms() {
    // 6: E = Y, ν = 0, C44 = 0; 6 + 12: E = Y, ν = 1/4, C44 = 0.4·Y (1e-9); a corrected 10³
    // block within 2 % of Y.
    let r = lattice::lattice_moduli(Size::Fast);
    show(&r);
    assert_eq!(r.len(), 7);
    assert!(r.iter().all(|r| r.status == Status::Pass));
}

#[test]
fn six_stencil_cube_has_no_shear_resistance_six_twelve_has() {
    let r = lattice::shear_mechanism(Size::Fast);
    show(&r);
    let classic = r.iter().find(|r| r.mode == Mode::Classic).unwrap();
    assert_eq!(classic.status, Status::Pass);
    assert!(classic.measured.abs() < 1e-12, "{}", classic.measured);
    let modern = r.iter().find(|r| r.mode == Mode::Modern).unwrap();
    assert_eq!(modern.status, Status::Pass);
    // The box-shear deficit of an 8³ cube, (1 − 1/n)(1 + 3/(7n)) (lattice.rs docs).
    let n = 8.0;
    let want = 0.4 * (1.0 - 1.0 / n) * (1.0 + 3.0 / (7.0 * n));
    assert!(
        (modern.measured / want - 1.0).abs() < 1e-6,
        "{}",
        modern.measured
    );
}

#[test]
fn cantilever_six_stencil_fails_six_twelve_corrected_within_ten_percent() {
    let (r, table) = lattice::cantilever_tip(Size::Fast);
    show(&r);
    assert!(
        table.is_none(),
        "the convergence table is made at Full size only"
    );
    let classic = r.iter().find(|r| r.mode == Mode::Classic).unwrap();
    assert_eq!(classic.status, Status::ExpectedFail);
    let modern = r
        .iter()
        .find(|r| r.case == "cantilever-tip-8" && r.mode == Mode::Modern);
    assert_eq!(modern.unwrap().status, Status::Pass);
}
