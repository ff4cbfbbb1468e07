//! Fast versions of the Hertz group (VALIDATION.md §1, §4): Size::Fast, 8 cells per radius.
//!
//! The full cases run in `cargo run --release --example validate`; the studies behind
//! docs/contact.md and docs/precision.md are the ignored tests at the end:
//! `cargo test --release -p acme-validate --test validate -- --ignored --nocapture hertz::<name>`.

use acme_core::Mode;
use acme_sim::ContactDamping;
use acme_validate::hertz::{
    Align, HertzReference, ImpactSetup, RUBBER, SCALING_SPEEDS, STEEL, classic_cases, hertz_cases,
    lattice_reference, restitution_cases, run_impact, scaling_fit,
};
use acme_validate::{Size, Status};

/// The formulas of §1.1 against the table of §1.2 (computed there independently).
#[test]
fn hertz_formulas_reproduce_validation_tables() {
    let close = |a: f64, b: f64, tol: f64| (a / b - 1.0).abs() < tol;
    // Rubber, ν = 0.25: t_c, δ_max, F_max, a_max at v = 0.1, 0.5, 1, 2 m/s (3–4 digits given).
    for (v, tc, d, f, a) in [
        (0.1, 11.78e-3, 0.400e-3, 9.0, 3.16e-3),
        (0.5, 8.54e-3, 1.450e-3, 62.1, 6.02e-3),
        (1.0, 7.430e-3, 2.524e-3, 142.6, 7.94e-3),
        (2.0, 6.47e-3, 4.395e-3, 327.6, 10.48e-3),
    ] {
        let h = HertzReference::identical_spheres(&RUBBER, v).unwrap();
        assert!(
            close(h.contact_duration, tc, 2e-3),
            "t_c at {v}: {}",
            h.contact_duration
        );
        assert!(
            close(h.largest_approach, d, 2e-3),
            "δ at {v}: {}",
            h.largest_approach
        );
        assert!(close(h.peak_force, f, 6e-3), "F at {v}: {}", h.peak_force);
        assert!(
            close(h.contact_radius, a, 2e-3),
            "a at {v}: {}",
            h.contact_radius
        );
    }
    // Steel with its own ν = 0.3: 75.2 µs, 25.6 µm, 1571 N.
    let s = HertzReference::identical_spheres(&STEEL, 1.0).unwrap();
    assert!(close(s.contact_duration, 75.2e-6, 1e-3));
    assert!(close(s.largest_approach, 25.6e-6, 2e-3));
    assert!(close(s.peak_force, 1571.0, 1e-3));
    // The lattice's ν = 1/4 makes E* smaller by (1 − 0.25²)/(1 − 0.3²): t_c longer by that
    // ratio to the power 2/5 (t_c ∝ E*^(−2/5)).
    let l = lattice_reference(&STEEL, 1.0).unwrap();
    let ratio = ((1.0 - 0.0625) / (1.0 - 0.09_f64)).powf(0.4);
    assert!(close(l.contact_duration / s.contact_duration, ratio, 1e-12));
}

/// Modern contact at 8 cells per radius, both alignments: t_c within 12 %, F_max within 15 %
/// and δ_max within 20 % of Hertz (the fast tolerances of `hertz_tolerances`).
#[test]
fn hertz_fast_cases_pass() {
    let results = hertz_cases(Size::Fast);
    assert_eq!(results.len(), 6);
    for r in &results {
        println!("{} | {}", r.line(), r.note);
        assert_eq!(r.status, Status::Pass, "{} {}", r.line(), r.note);
    }
}

/// Classic bumper springs on the staircase miss Hertz's contact time (EXPECTED-FAIL).
#[test]
fn classic_hertz_is_expected_fail() {
    for r in classic_cases(Size::Fast) {
        println!("{} | {}", r.line(), r.note);
        assert_eq!(r.status, Status::ExpectedFail, "{} {}", r.line(), r.note);
    }
}

/// Two lattice spheres with e = 0.5 rebound with e within 10 % (fast tolerance).
#[test]
fn restitution_spheres_fast() {
    for r in restitution_cases(Size::Fast) {
        println!("{} | {}", r.line(), r.note);
        assert_eq!(r.status, Status::Pass, "{} {}", r.line(), r.note);
    }
}

/// Hertz's scaling law t_c ∝ v^(−1/5), fitted over v = 0.5 … 2 m/s at 8 cells per radius.
/// VALIDATION.md §1.3 asks for an exponent in [−0.25, −0.15] (the runner's scaling study checks
/// it at 20 cells per radius). At 8 cells per radius the contact radius is about one cell, and
/// each alignment's fit moves by up to ±0.05 with the lattice's discreteness (measured, β = 1:
/// −0.152 site, −0.246 corner; β = 2: −0.108, −0.253), in opposite directions: so the mean of
/// the two alignments (the exponent of the geometric-mean t_c) must lie in §1.3's band, and each
/// alignment in [−0.3, −0.1]. A linear spring or a flat punch would give 0.
#[test]
fn contact_time_follows_hertz_scaling() {
    let mut sum = 0.0;
    for align in [Align::Site, Align::Corner] {
        let base = ImpactSetup::rubber(8, align, Mode::Modern);
        let p = scaling_fit(&base, &SCALING_SPEEDS).unwrap().0.contact_time;
        println!("{align:?}: t_c ∝ v^{p:.4}");
        assert!((-0.3..=-0.1).contains(&p), "{align:?}: exponent {p}");
        sum += p;
    }
    let mean = 0.5 * sum;
    assert!((-0.25..=-0.15).contains(&mean), "mean exponent {mean}");
}

/// Damping off: e ≥ 0.95 and |energy drift| < 1e-3 through the impact (VALIDATION.md §1.3).
#[test]
fn elastic_impact_keeps_energy() {
    for align in [Align::Site, Align::Corner] {
        let run = run_impact(
            &ImpactSetup::rubber(8, align, Mode::Modern).with_damping(ContactDamping::None),
        )
        .unwrap();
        println!(
            "{align:?}: e = {:.4}, drift = {:.2e}, vibration {:.4}",
            run.restitution, run.energy_drift, run.vibration_share
        );
        assert!(run.restitution >= 0.95, "e = {}", run.restitution);
        assert!(
            run.energy_drift.abs() < 1e-3,
            "drift = {}",
            run.energy_drift
        );
    }
}

/// Material e = 1 with the default Walton–Braun damping is elastic: the same run as damping off.
#[test]
fn walton_braun_at_e_one_is_elastic() {
    let base = ImpactSetup::rubber(6, Align::Site, Mode::Modern);
    let wb = run_impact(&base.clone().with_damping(ContactDamping::WaltonBraun)).unwrap();
    let off = run_impact(&base.with_damping(ContactDamping::None)).unwrap();
    assert_eq!(wb.restitution, off.restitution);
    assert_eq!(wb.contact_time, off.contact_time);
}

/// Exploration: one run from environment variables (HZ_CPR, HZ_ALIGN=site|corner,
/// HZ_CLASSIC=1, HZ_LAT=modern, HZ_E, HZ_DAMP=none|wb|dashpot, HZ_SC=0|1, HZ_V, HZ_BETA).
#[test]
#[ignore = "exploration"]
fn probe() {
    let get = |k: &str| std::env::var(k).ok();
    let cpr: usize = get("HZ_CPR").map_or(8, |s| s.parse().unwrap());
    let align = if get("HZ_ALIGN").as_deref() == Some("corner") {
        Align::Corner
    } else {
        Align::Site
    };
    let mut s = if get("HZ_CLASSIC").is_some() {
        ImpactSetup::classic_contact(cpr, align)
    } else {
        ImpactSetup::rubber(cpr, align, Mode::Modern)
    };
    if let Some(e) = get("HZ_E") {
        s.restitution = e.parse().unwrap();
    }
    match get("HZ_DAMP").as_deref() {
        Some("none") => s.config.damping = ContactDamping::None,
        Some("wb") => s.config.damping = ContactDamping::WaltonBraun,
        Some("dashpot") => s.config.damping = ContactDamping::Dashpot,
        _ => {}
    }
    if get("HZ_LAT").as_deref() == Some("modern") {
        s.lattice = acme_core::LatticeOptions::modern();
    }
    if let Some(c) = get("HZ_SC") {
        s.lattice.surface_correction = c == "1";
    }
    if let Some(v) = get("HZ_V") {
        s.speed = v.parse().unwrap();
    }
    if let Some(b) = get("HZ_BETA") {
        s.config.contact = acme_sim::ContactModel::Surface {
            beta: b.parse().unwrap(),
        };
    }
    if let Some(list) = get("HZ_SPEEDS") {
        let speeds: Vec<f64> = list.split(',').map(|v| v.parse().unwrap()).collect();
        let (fit, _) = scaling_fit(&s, &speeds).unwrap();
        println!("PROBE cpr={cpr} {align:?} speeds={list} {fit:?}");
        return;
    }
    let h = lattice_reference(&s.material, s.speed).unwrap();
    let r = run_impact(&s).unwrap();
    println!(
        "PROBE cpr={cpr} {align:?} n={} steps={} tc={:+.2}% F={:+.2}% d={:+.2}% e={:.4} drift={:.2e} vib={:.4} mass={:.4} wall={:.1}s",
        r.particles,
        r.steps,
        100.0 * (r.contact_time / h.contact_duration - 1.0),
        100.0 * (r.peak_force / h.peak_force - 1.0),
        100.0 * (r.approach / h.largest_approach - 1.0),
        r.restitution,
        r.energy_drift,
        r.vibration_share,
        r.mass_ratio,
        r.wall_seconds
    );
}

// The studies behind docs/contact.md and docs/precision.md (full size, release build: minutes
// each). `cargo test --release -p acme-validate --test validate -- --ignored --nocapture hertz::study_`

/// The group's lines at full size, as the runner prints them (without the convergence table).
#[test]
#[ignore = "study: ~5 min in release"]
fn study_cases() {
    for r in acme_validate::hertz::cases(Size::Full) {
        println!("{} | {}", r.line(), r.note);
    }
}

/// The convergence table over 10, 20, 40 cells per radius (also written by the runner).
#[test]
#[ignore = "study: ~30 min in release on 2 cores"]
fn study_convergence() {
    println!("{}", acme_validate::hertz::convergence_table(Size::Full));
}

/// The Hertz errors with and without the lattice's surface correction.
#[test]
#[ignore = "study: minutes in release"]
fn study_surface_correction() {
    println!(
        "{}",
        acme_validate::hertz::surface_correction_table(Size::Full)
    );
}

/// Measured e for targets 0.9, 0.7, 0.5 with both pair damping models.
#[test]
#[ignore = "study: ~10 min in release"]
fn study_restitution() {
    println!("{}", acme_validate::hertz::restitution_table(Size::Full));
}

/// t_c, F_max, δ_max against v and the fitted exponents.
#[test]
#[ignore = "study: ~10 min in release"]
fn study_scaling() {
    println!("{}", acme_validate::hertz::scaling_table(Size::Full));
}

/// f32 storage against f64, rubber and steel, at the origin and 1 m from it.
#[test]
#[ignore = "study: ~15 min in release"]
fn study_precision() {
    println!("{}", acme_validate::hertz::precision_table(Size::Full));
}

/// The contact stiffness β of the embedded surface.
#[test]
#[ignore = "study: minutes in release"]
fn study_beta() {
    println!("{}", acme_validate::hertz::beta_table(Size::Full));
}
