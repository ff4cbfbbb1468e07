//! Fast versions of the dynamic cases (acme_validate::dynamics, VALIDATION.md §3, §6, §7B).
//! The full cases run in `cargo run --release --example validate`.

use acme_core::Mode;
use acme_validate::dynamics::{self, DENSITY};
use acme_validate::{CaseResult, Size, Status};

fn show(results: &[CaseResult]) {
    for r in results {
        println!("{} | {}", r.line(), r.note);
    }
}

fn find<'a>(results: &'a [CaseResult], case: &str, mode: Mode) -> &'a CaseResult {
    results
        .iter()
        .find(|r| r.case == case && r.mode == mode)
        .unwrap_or_else(|| panic!("no line {case} {mode:?}"))
}

#[test]
fn pulse_runs_at_the_bar_speed() {
    let r = dynamics::chain_wave_speed(Size::Fast);
    show(&r);
    assert_eq!(
        find(&r, "chain-wave-speed", Mode::Classic).status,
        Status::Pass
    );
    assert_eq!(
        find(&r, "chain-wave-speed", Mode::Modern).status,
        Status::Pass
    );
    // The 3D bar is as slow as its static modulus says (the runner's line checks it against
    // √(E/ρ) and records the bar's softness): within 1 % of √(E_eff/ρ).
    let bar = find(&r, "chain-wave-speed-bar", Mode::Modern);
    let e_eff = dynamics::bar_modulus([120, 4, 4]).unwrap();
    let c_eff = (e_eff / DENSITY).sqrt();
    assert!(
        (bar.measured / c_eff - 1.0).abs() < 0.01,
        "{} vs {c_eff}",
        bar.measured
    );
}

#[test]
fn bars_exchange_velocities_after_about_two_transits() {
    // The runner's line checks 2L/c0 ± l/c0 and fails by about 1.8 transits (docs/
    // time-stepping.md: lattice dispersion); what holds is 2 % on t_c and e above 0.98 at
    // L/l = 50, and convergence in L/l.
    let r = dynamics::bars_contact_time(Size::Fast);
    show(&r);
    let tc = find(&r, "bars-contact-time", Mode::Modern);
    assert!(
        (tc.measured / tc.reference - 1.0).abs() < 0.02,
        "{}",
        tc.measured
    );
    let e = find(&r, "bars-restitution", Mode::Modern);
    assert!(e.measured > 0.98 && e.measured <= 1.0, "{}", e.measured);
    let (coarse, fine) = (
        dynamics::bars_run(25).unwrap(),
        dynamics::bars_run(100).unwrap(),
    );
    let err = |b: &dynamics::BarsRun| (b.contact_time / b.reference - 1.0).abs();
    assert!(err(&fine) < 0.5 * err(&coarse), "{coarse:?} {fine:?}");
    assert!(fine.restitution > coarse.restitution);
}

#[test]
fn stability_bound_is_exact_and_enforced() {
    let r = dynamics::stability_bound(Size::Fast);
    show(&r);
    assert!(r.iter().all(|r| r.status == Status::Pass));
    let caught = find(&r, "stability-bound-1.01-unchecked", Mode::Modern);
    assert!(caught.note.contains("body `bar`") && caught.note.contains("particle"));
}

#[test]
fn verlet_keeps_energy_without_drift() {
    let r = dynamics::energy_verlet(Size::Fast);
    show(&r);
    assert!(r.iter().all(|r| r.status == Status::Pass));
}

#[test]
fn thesis_update_grows_energy_by_exp_pi_omega_t_per_period() {
    let r = dynamics::energy_classic_growth(Size::Fast);
    show(&r);
    assert_eq!(
        find(&r, "energy-classic-growth", Mode::Classic).status,
        Status::Pass
    );
    assert_eq!(
        find(&r, "energy-classic-growth", Mode::Modern).status,
        Status::Pass
    );
}

#[test]
fn impact_keeps_momenta_to_round_off() {
    let r = dynamics::momentum_impact(Size::Fast);
    show(&r);
    for case in [
        "momentum-impact-surface-linear",
        "momentum-impact-surface-angular",
        "momentum-impact-bumper-linear",
        "momentum-impact-bumper-angular",
    ] {
        assert_eq!(find(&r, case, Mode::Modern).status, Status::Pass, "{case}");
    }
    assert_eq!(
        find(&r, "momentum-impact-bumper-linear", Mode::Classic).status,
        Status::Pass
    );
    // The thesis's update does not keep angular momentum (½·t²·Σ v × F per step).
    let l = find(&r, "momentum-impact-bumper-angular", Mode::Classic);
    assert_eq!(l.status, Status::ExpectedFail);
    assert!(l.measured > 10.0 * l.reference, "{}", l.measured);
}
