//! Fast versions of the dent and fracture cases (acme_validate::fracture, VALIDATION.md §5).
//!
//! The full cases run in the validation runner at `Size::Full`; `full_cases` below prints them
//! (`cargo test --release -p acme-validate --test validate -- --ignored --nocapture full_cases`).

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

/// Energy the springs' softening law dissipated along the crack, per ligament area, within
/// 10 % of G_c on the small block (docs/fracture.md §5).
#[test]
fn fracture_energy_small_block() {
    let rs = fracture::fracture_energy(Size::Fast);
    for r in &rs {
        show(r);
    }
    assert!(rs.iter().all(|r| r.status == Status::Pass));
}

/// Griffith with the modern softening law at the fast sizes (a/l = 5 and 10, a cohesive length
/// of 9 cells): no lattice trapping, so σ_c stays below the 1.15 × √(E'·G_c/(π·a))
/// (the snapping lattice: 1.52–1.57 ×), and, the process zone being a fixed number of cells,
/// σ_c rises toward the Griffith stress as l falls at fixed a (a cohesive crack fails below
/// the LEFM load, by less as a/l_ch grows: Bažant & Planas 1998, ch. 7). A fixed breaking
/// strain makes σ_c fall as √l instead (EXPECTED-FAIL).
#[test]
fn griffith_softening_is_untrapped_and_converges_from_below() {
    let rs = fracture::griffith(Size::Fast);
    for r in &rs {
        show(r);
    }
    let ratios: Vec<f64> = rs
        .iter()
        .filter(|r| r.case == "griffith")
        .map(|r| r.measured / r.reference)
        .collect();
    assert_eq!(ratios.len(), 2);
    for &ratio in &ratios {
        assert!(ratio < 1.15, "σ_c / Griffith = {ratio}: trapped");
        assert!(ratio > 0.5, "σ_c / Griffith = {ratio}");
    }
    assert!(
        ratios[1] > ratios[0],
        "σ_c does not rise toward Griffith: {ratios:?}"
    );
    let classic = fracture::fracture_classic_mesh_dependence(Size::Fast);
    show(&classic);
    assert_eq!(classic.status, Status::ExpectedFail);
}

/// The reference is the plate's: where the energy release rate of the 4a × 8a plate, from its
/// own compliance (cracks a ± l), reaches G_c, the remote stress is √(E'·G_c/(π·a)) with
/// Feddersen's factor within 2 % (LEFM; E' = Y for the 4 + 4 lattice). With springs that snap
/// at the strain G_c gives (the rule before the softening law), the lattice traps the crack:
/// it cannot run below the Griffith load (Thomson 1971, K₊ ≥ K_G), and the resistance
/// alternates between the tip axis spring and the diagonal pair behind it, the pair needing
/// more in every cell (docs/fracture.md §6).
#[test]
fn griffith_reference_is_the_plates_own_and_snapping_springs_trap() {
    let r = fracture::griffith_probe(10, [4, 8], 0, false, true).unwrap();
    let own = r.own / r.reference;
    assert!(
        (own - 1.0).abs() < 0.02,
        "own Griffith stress / reference = {own}"
    );
    assert_eq!(r.off_line, 0, "the crack left the mid-line");
    let trapping = r.sigma_c / r.own;
    assert!(
        trapping >= 1.0,
        "σ_c / own = {trapping}: the lattice broke below Griffith"
    );
    // States alternate: axis spring at whole advances, diagonal pair at half ones.
    for pair in r.resistance.chunks_exact(2) {
        assert!(pair[1].1 > 1.05 * pair[0].1, "{:?}", r.resistance);
    }
}

/// The library's breaking strain of the 2D plate (G_c through the 4 + 4 stencil's crossing
/// stiffness) equals the hand derivation s0 = √(8·G_c/(9·Y·l)): one axis spring (k = 3Yl/4,
/// r0 = l) and two diagonals (k = 3Yl/8, r0 = √2·l) cross each cell width of a row plane.
#[test]
fn plate_breaking_strain_is_the_hand_derivation() {
    for n in [5, 20, 40] {
        let (library, hand) = fracture::griffith_breaking_strain(n).unwrap();
        assert!((library / hand - 1.0).abs() < 1e-12, "{library} vs {hand}");
    }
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

/// The full `fracture-energy` blocks alone, with timing:
/// `cargo test --release -p acme-validate --test validate -- --ignored --nocapture fracture_energy_full`.
#[test]
#[ignore = "full size: run in release"]
fn fracture_energy_full() {
    let t = std::time::Instant::now();
    for r in fracture::fracture_energy(Size::Full) {
        show(&r);
    }
    println!("fracture-energy full: {:.1} s", t.elapsed().as_secs_f64());
}

/// The stress–strain curves of the two bars (docs/fracture.md), in units of the dent strain
/// and of Y times it: `cargo test --release -p acme-validate --test validate -- --ignored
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

/// The full Griffith plates alone, with timing:
/// `cargo test --release -p acme-validate --test validate -- --ignored --nocapture griffith_full`.
#[test]
#[ignore = "full size: run in release"]
fn griffith_full() {
    let t = std::time::Instant::now();
    for r in fracture::griffith(Size::Full) {
        show(&r);
    }
    println!("griffith full: {:.1} s", t.elapsed().as_secs_f64());
}

/// Griffith plates of other sizes and shapes (docs/fracture.md), `GRIFFITH_STUDY="a/l:W:H:d[:t[:s]] ..."`
/// (W, H in units of a; d = 1 for displacement control; t > 0: a 6 + 12 slab t particles thick;
/// s = 1: springs that snap at the strain G_c gives instead of the softening law): `cargo test --release -p acme-validate
/// --test validate -- --ignored --nocapture griffith_study`. Stresses in units of the reference.
#[test]
#[ignore = "study: run in release"]
fn griffith_study() {
    let spec = std::env::var("GRIFFITH_STUDY").unwrap_or_else(|_| "10:6:6:0 10:6:12:0".into());
    for item in spec.split_whitespace() {
        let v: Vec<usize> = item.split(':').map(|x| x.parse().unwrap()).collect();
        let t = std::time::Instant::now();
        let r = fracture::griffith_probe(
            v[0],
            [v[1], v[2]],
            v.get(4).copied().unwrap_or(0),
            v[3] == 1,
            v.get(5) == Some(&1),
        )
        .unwrap();
        let curve: Vec<String> = r
            .resistance
            .iter()
            .map(|(a, s)| format!("{a}:{:.3}", s / r.reference))
            .collect();
        println!(
            "STUDY a/l={} W={}a H={}a layers={} control={} snapping={} particles={} solves={} sigma_c={:.4} first={:.4} own={:.4} \
             sigma_c/own={:.4} off-line={} ({:.1} s) R-curve {}",
            v[0],
            v[1],
            v[2],
            v.get(4).copied().unwrap_or(0),
            if v[3] == 1 { "displacement" } else { "load" },
            v.get(5) == Some(&1),
            r.particles,
            r.solves,
            r.sigma_c / r.reference,
            r.first / r.reference,
            r.own / r.reference,
            r.sigma_c / r.own,
            r.off_line,
            t.elapsed().as_secs_f64(),
            curve.join(" ")
        );
    }
}

/// Fracture adds no energy (issue 12 item 1): with dissipation off, the 6 m egg drop at 12 cells
/// and the plate struck at 15 m/s at 20 cells (the examples' scene files, coarser) never rise
/// more than 0.5 % above their starting energy at any step. The full case (the egg at 1–10 m
/// and the plate at 15 and 30 m/s, at the examples' lattices and finer ones) is the runner's
/// `fracture-energy-balance`.
#[test]
fn fracture_adds_no_energy() {
    use acme_validate::fracture_energy;
    for (name, scene) in fracture_energy::scenes(Size::Fast).unwrap() {
        let r = fracture_energy::run(&name, &scene).unwrap();
        println!("{r:?}");
        assert!(r.largest_rise <= 5e-3, "{name}: rose {}", r.largest_rise);
    }
    let line = fracture_energy::case(Size::Fast);
    show(&line);
    assert_eq!(line.case, "fracture-energy-balance");
    assert_eq!(line.status, Status::Pass);
}
