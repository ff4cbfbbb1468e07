//! Fast versions of the dynamic cases (acme_validate::dynamics, VALIDATION.md §3, §6, §7B).
//! The full cases run in `cargo run --release --example validate`.

use acme_core::Mode;
use acme_validate::dynamics::{self, BarsSetup};
use acme_validate::{CaseResult, Size, Status};

use super::show;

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
    // The 3D bar is as slow as its static modulus says (the `chain-wave-speed-bar` line
    // checks it against √(E/ρ) and fails at full size: the thin bar is soft).
    assert_eq!(
        find(&r, "chain-wave-speed-bar-static", Mode::Modern).status,
        Status::Pass
    );
}

/// Two uniform free chains of n masses (k, m, ω = √(k/m) = 1) joined by one more spring k,
/// relative speed 1, by their free-free normal modes (ω_j = 2 sin(jπ/2M), φ_j(i) =
/// cos(jπ(i + ½)/M), M = 2n): the first time the joint's compression returns to zero.
/// Independent of the Bessel solution in the library. Returns (t_c, e), e from the joint's
/// impulse `∫c dt` (each chain's velocity changes by impulse/n).
fn chain_impact_by_modes(n: usize) -> (f64, f64) {
    use std::f64::consts::PI;
    let m = 2 * n;
    let modes: Vec<(f64, f64)> = (1..m)
        .map(|j| {
            let phi = |i: usize| (j as f64 * PI * (i as f64 + 0.5) / m as f64).cos();
            let w = 2.0 * (j as f64 * PI / (2.0 * m as f64)).sin();
            let v0: f64 = (0..m)
                .map(|i| if i < n { 0.5 } else { -0.5 } * phi(i))
                .sum();
            let a = v0 / (m as f64 / 2.0);
            (w, a * (phi(n - 1) - phi(n)))
        })
        .collect();
    let c = |t: f64| -> f64 { modes.iter().map(|(w, a)| a * (w * t).sin() / w).sum() };
    let h = 0.01;
    let mut t = h;
    while c(t) > 0.0 {
        t += h;
    }
    let (mut lo, mut hi) = (t - h, t);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if c(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    let tc = 0.5 * (lo + hi);
    let impulse: f64 = modes
        .iter()
        .map(|(w, a)| a * (1.0 - (w * tc).cos()) / (w * w))
        .sum();
    (tc, 2.0 * impulse / n as f64 - 1.0)
}

#[test]
fn exact_chain_impact_matches_the_normal_modes() {
    // One mass each: a two-mass oscillator, half a period π/√(2k/m), elastic.
    let (tc, e) = dynamics::chain_impact_exact(1);
    assert!(
        (tc - std::f64::consts::PI / 2f64.sqrt()).abs() < 1e-9,
        "{tc}"
    );
    // e by Simpson's rule (intervals ≤ 0.1): quadrature error.
    assert!((e - 1.0).abs() < 1e-6, "{e}");
    for n in [2, 3, 7, 25] {
        let (tc, e) = dynamics::chain_impact_exact(n);
        let (modal_tc, modal_e) = chain_impact_by_modes(n);
        assert!((tc - modal_tc).abs() < 1e-6, "n = {n}: {tc} vs {modal_tc}");
        assert!((e - modal_e).abs() < 1e-5, "n = {n}: {e} vs {modal_e}");
    }
    // Toward the continuum: t_c → 2N transits, e → 1.
    let (t50, e50) = dynamics::chain_impact_exact(50);
    let (t200, e200) = dynamics::chain_impact_exact(200);
    assert!(t50 / 100.0 - 1.0 > t200 / 400.0 - 1.0 && t200 / 400.0 - 1.0 > 0.0);
    assert!(e50 < e200 && e200 < 1.0);
}

#[test]
fn bars_meet_for_two_transits_of_the_lattice() {
    let r = dynamics::bars_contact_time(Size::Fast);
    show(&r);
    assert_eq!(
        find(&r, "bars-contact-time", Mode::Modern).status,
        Status::Pass
    );
    assert_eq!(
        find(&r, "bars-contact-time-lattice", Mode::Modern).status,
        Status::Pass
    );
    assert_eq!(
        find(&r, "bars-restitution-lattice", Mode::Modern).status,
        Status::Pass
    );
    // e = 1 ± 0.01 fails at L/l = 50: the exact chain itself keeps 2 % of the energy in
    // vibration (e = 0.979). What holds at the modern step rule is e within 0.005 of the
    // exact chain's; the runner's table has the trend in L/l.
    let e = find(&r, "bars-restitution", Mode::Modern);
    let (_, exact_e) = dynamics::chain_impact_exact(50);
    assert!(
        (e.measured - exact_e).abs() < 0.005,
        "{} vs {exact_e}",
        e.measured
    );
    assert_eq!(e.status, Status::Fail);
    let (coarse, fine) = (
        dynamics::bars_run_with(BarsSetup::chain(25, dynamics::BARS_JOINT)).unwrap(),
        dynamics::bars_run_with(BarsSetup::chain(100, dynamics::BARS_JOINT)).unwrap(),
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
