//! Fast versions of the dent and fracture cases (acme_validate::fracture, VALIDATION.md §5).
//!
//! The full cases run in the validation runner at `Size::Full`; `full_cases` below prints them
//! (`cargo test --release -p acme-validate --test fracture -- --ignored --nocapture full_cases`).

use acme_validate::fracture;
use acme_validate::{CaseResult, Size, Status};

fn show(r: &CaseResult) {
    println!("{} | {}", r.line(), r.note);
}

/// The classic rule resets the rest length: a thesis bar's force is zero after every dent
/// (reference 0, tolerance 1 % of the force before).
#[test]
fn dent_classic_drops_to_zero() {
    let r = fracture::dent_classic(Size::Fast);
    show(&r);
    assert_eq!(r.status, Status::Pass);
}

/// The modern return map with family yield strains: plateau at σ_y·A within 2 %.
#[test]
fn yield_plateau_at_the_yield_stress() {
    let r = fracture::yield_plateau(Size::Fast);
    show(&r);
    assert_eq!(r.status, Status::Pass);
}

/// Energy of the broken springs per ligament area within 10 % of G_c on the small block (the
/// l/2 block of the full case fails: the crack leaves the plane, docs/fracture.md).
#[test]
fn fracture_energy_small_block() {
    let rs = fracture::fracture_energy(Size::Fast);
    for r in &rs {
        show(r);
    }
    assert!(rs.iter().all(|r| r.status == Status::Pass));
}

/// Griffith: σ_c does not depend on l at fixed a (10 %), and a fixed breaking strain makes it
/// fall as √l (EXPECTED-FAIL). σ_c itself is above √(E·G_c/(π·a)) by the lattice-trapping
/// factor of the nearest-neighbour lattice (1.43–1.53 measured from a/l = 5 to 20): it is
/// checked to stay in [1.2, 1.7] so that a change in the threshold or the crack set shows.
#[test]
fn griffith_is_mesh_objective_and_the_fixed_strain_is_not() {
    let rs = fracture::griffith(Size::Fast);
    for r in &rs {
        show(r);
    }
    let refinement = rs.iter().find(|r| r.case == "griffith-refinement").unwrap();
    assert_eq!(refinement.status, Status::Pass);
    for r in rs.iter().filter(|r| r.case == "griffith") {
        let ratio = r.measured / r.reference;
        assert!((1.2..=1.7).contains(&ratio), "σ_c / Griffith = {ratio}");
    }
    let classic = fracture::fracture_classic_mesh_dependence(Size::Fast);
    show(&classic);
    assert_eq!(classic.status, Status::ExpectedFail);
}

/// A split keeps particles, mass and momenta to round-off, and the pieces are the naive
/// components.
#[test]
fn split_conserves_and_matches_the_oracle() {
    let r = fracture::split_conservation(Size::Fast);
    show(&r);
    assert_eq!(r.status, Status::Pass);
}

/// The full cases, for the report.
#[test]
#[ignore = "full size: run in release"]
fn full_cases() {
    for r in fracture::cases(Size::Full) {
        show(&r);
    }
}

/// The stress–strain curves of the two bars (docs/fracture.md), in units of the dent strain
/// and of Y times it: `cargo test --release -p acme-validate --test fracture -- --ignored
/// --nocapture bar_curves`.
#[test]
#[ignore = "prints the curves of docs/fracture.md"]
fn bar_curves() {
    for mode in [acme_core::Mode::Classic, acme_core::Mode::Modern] {
        let c = fracture::bar_curve(mode, Size::Full).unwrap();
        for (e, s) in &c.points {
            println!(
                "CURVE {mode:?} {:.3} {:.4}",
                e / c.dent_strain,
                s / (c.young * c.dent_strain)
            );
        }
    }
}
