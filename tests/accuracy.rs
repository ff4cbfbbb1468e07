//! The grid from an accuracy target (issue 10): the library's error laws are the committed
//! sweep's (docs/accuracy.csv, written by `cargo run --release --example accuracy`), and a
//! resolution chosen for a case outside the sweep meets its target when run.

use acme::sim::analysis::accuracy::{AccuracyTarget, ErrorModel, ImpactQuantity};
use acme_validate::accuracy::{fit_laws, library_mismatches, modern_setup, read_csv};
use acme_validate::hertz::{Align, RUBBER, lattice_reference, run_impact};

#[test]
fn the_library_carries_the_laws_of_the_committed_sweep() {
    let csv = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/accuracy.csv");
    let runs = read_csv(&csv).expect("docs/accuracy.csv parses");
    let laws = fit_laws(&runs);
    assert_eq!(laws.len(), 6, "a law per case and quantity");
    let mismatches = library_mismatches(&laws);
    assert!(
        mismatches.is_empty(),
        "ErrorModel::measured() is not the committed sweep's fit: {mismatches:?}"
    );
}

/// Rubber spheres at `speed` m/s (the sweep ran 1 m/s only): the resolution the model picks
/// for `tolerance` on `quantity`, run at both alignments, must meet it. Returns the errors.
fn chosen_resolution_meets(quantity: ImpactQuantity, tolerance: f64, speed: f64) -> Vec<f64> {
    let hertz = lattice_reference(&RUBBER, speed).unwrap();
    let target = AccuracyTarget::new(quantity, tolerance).unwrap();
    let choice = ErrorModel::measured()
        .resolution_for(&target, &hertz, RUBBER.radius)
        .unwrap();
    assert!(choice.expected_error <= tolerance, "{choice}");
    assert!(
        !choice.extrapolated,
        "{choice}: the case lies inside the sweep's strains"
    );
    let mut errors = Vec::new();
    for align in [Align::Site, Align::Corner] {
        let run = run_impact(&modern_setup(RUBBER, speed, choice.cells_per_radius, align)).unwrap();
        let error = match quantity {
            ImpactQuantity::ContactDuration => run.contact_time / hertz.contact_duration,
            ImpactQuantity::PeakForce => run.peak_force / hertz.peak_force,
            ImpactQuantity::Approach => run.approach / hertz.largest_approach,
        } - 1.0;
        assert!(
            error.abs() <= tolerance,
            "{choice}: measured {quantity} error {:+.2} % at the {} alignment",
            100.0 * error,
            align.word()
        );
        errors.push(error);
    }
    errors
}

/// Rubber at 0.3 m/s: contact strain a/R* = 0.196, between the sweep's steel (0.064) and
/// rubber (0.318); the law is interpolated there.
#[test]
fn a_resolution_chosen_for_a_slower_impact_meets_a_twenty_percent_target() {
    chosen_resolution_meets(ImpactQuantity::ContactDuration, 0.20, 0.3);
    chosen_resolution_meets(ImpactQuantity::PeakForce, 0.20, 0.3);
}

/// The same at tighter targets (release: `cargo test --release -p acme --test acme accuracy --
/// --ignored --nocapture`).
#[test]
#[ignore = "runs lattices of up to ~45 cells per radius: release build, several minutes"]
fn a_resolution_chosen_for_a_slower_impact_meets_ten_and_five_percent_targets() {
    for q in [ImpactQuantity::ContactDuration, ImpactQuantity::PeakForce] {
        for tol in [0.10, 0.05] {
            let e = chosen_resolution_meets(q, tol, 0.3);
            println!("{q} within {tol}: errors {e:?}");
        }
    }
}
