//! The study behind `bars-contact-time` (VALIDATION.md §3 test 2): joint stiffness, chain vs
//! 3D bar, resolution. Slow: `cargo test --release -p acme-validate --test validate --
//! --ignored --nocapture bars_study::`.

use acme_core::LatticeOptions;
use acme_validate::dynamics::{BarsJoint, BarsSetup, bars_run_with};

fn row(label: &str, s: BarsSetup) {
    match bars_run_with(s) {
        Ok(r) => println!(
            "| {label} | {} | {}×{} | {:.4} | {:.4} | {:+.3} | {:+.3} | {:.5} | {:.3} | {} | {} |",
            s.cells,
            s.section,
            s.section,
            r.contact_time * 1e3,
            r.force_time * 1e3,
            (r.contact_time - r.reference) / r.transit,
            (r.force_time - r.reference) / r.transit,
            r.restitution,
            r.peak_force,
            r.episodes,
            r.steps
        ),
        Err(e) => println!("| {label} | {} | failed: {e} |", s.cells),
    }
}

fn header() {
    println!(
        "| joint | L/l | section | t_c gap (ms) | t_c force (ms) | excess gap (transits) | excess force | e | F_max (N) | touches | steps |"
    );
}

#[test]
#[ignore = "study, release: minutes"]
fn chain_joint_stiffness() {
    header();
    for n in [25, 50, 100, 200, 400] {
        row("bumper", BarsSetup::chain(n, BarsJoint::Bumper));
        for beta in [1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0, 10.0] {
            row(
                &format!("surface β={beta}"),
                BarsSetup::chain(n, BarsJoint::Surface { beta }),
            );
        }
    }
}

#[test]
#[ignore = "study, release: minutes"]
fn bar_3d_vs_chain() {
    header();
    for n in [50, 100] {
        for section in [4, 6] {
            for beta in [1.0, 2.0, 3.0] {
                row(
                    &format!("3D 6+12 surface β={beta}"),
                    BarsSetup {
                        cells: n,
                        section,
                        lattice: LatticeOptions::modern(),
                        joint: BarsJoint::Surface { beta },
                        step: None,
                    },
                );
            }
        }
    }
}

#[test]
#[ignore = "study"]
fn exact_chain() {
    for n in [25, 50, 100, 200, 400] {
        let (tc, e) = acme_validate::dynamics::chain_impact_exact(n);
        println!(
            "exact uniform chain N = {n}: t_c = {tc:.4} transits, excess {:+.4}, e = {e:.5}",
            tc - 2.0 * n as f64
        );
    }
}

#[test]
#[ignore = "study"]
fn chain_step_convergence() {
    header();
    for n in [25, 50, 100] {
        let (tc, e) = acme_validate::dynamics::chain_impact_exact(n);
        println!(
            "exact N = {n}: excess {:+.4}, e = {e:.5}",
            tc - 2.0 * n as f64
        );
        for f in [0.5, 0.2, 0.1, 0.05] {
            let mut s = BarsSetup::chain(n, BarsJoint::Surface { beta: 2.0 });
            s.step = Some(f);
            row(&format!("β=2 ωdt={f}"), s);
        }
    }
}

#[test]
#[ignore = "study"]
fn exact_chain_asymptotics() {
    for n in [50, 100, 200, 400, 800, 1600, 3200] {
        let (tc, _) = acme_validate::dynamics::chain_impact_exact(n);
        let excess = tc - 2.0 * n as f64;
        println!(
            "N = {n}: excess {excess:+.4}, excess/N^(1/3) = {:.4}",
            excess / (n as f64).cbrt()
        );
    }
}

#[test]
#[ignore = "runner group, release: about a minute"]
fn full_group() {
    let t0 = std::time::Instant::now();
    let (lines, tables) = acme_validate::dynamics::cases(acme_validate::Size::Full);
    for r in &lines {
        println!("{} | {}", r.line(), r.note);
    }
    for t in &tables {
        println!("{t}");
    }
    println!(
        "dynamics group at Full: {:.1} s",
        t0.elapsed().as_secs_f64()
    );
}

#[test]
#[ignore = "study"]
fn one_transit_crossover() {
    for n in [55, 60, 70, 80, 90] {
        let (tc, _) = acme_validate::dynamics::chain_impact_exact(n);
        let r = bars_run_with(BarsSetup::chain(n, BarsJoint::Surface { beta: 2.0 })).unwrap();
        println!(
            "N = {n}: exact excess {:+.3}, simulated (step rule) {:+.3}",
            tc - 2.0 * n as f64,
            (r.contact_time - r.reference) / r.transit
        );
    }
}
