//! The finite-block measurements of acme_validate::statics (VALIDATION.md §2, §7A): uniaxial
//! stress on blocks with and without the surface correction, and the cantilever. They were
//! acme-core's tests while the measurements lived in acme_core::statics.

use acme_core::statics::{CgOptions, block_grid};
use acme_core::{Body, Dim, LatticeOptions, Material, Mode, Real, Stencil, SurfaceFactors};
use acme_validate::Fallible;
use acme_validate::statics::{cantilever, uniaxial_stress};

const Y: Real = 1e7;

/// A filled block of rubber (E = Y), modern lattice with `stencil`.
fn block(dim: Dim, cells: [usize; 3], stencil: Stencil, corrected: bool) -> Body {
    let rubber = Material::builder("rubber")
        .density(1100.0)
        .young_modulus(Y)
        .build()
        .unwrap();
    let options = LatticeOptions {
        stencil,
        surface_correction: corrected,
        mode: Mode::Modern,
    };
    Body::from_grid(&block_grid(dim, cells, 0.01), &rubber, &options).unwrap()
}

// ---------------------------------------------------------------------------------------------
// Finite blocks under uniaxial stress.

fn young_ratio(dim: Dim, n: usize, stencil: Stencil, corrected: bool) -> (Real, Real) {
    let cells = match dim {
        Dim::Two => [n, n, 1],
        Dim::Three => [n, n, n],
    };
    let b = block(dim, cells, stencil, corrected);
    let m = uniaxial_stress(&b, 1e-3, &CgOptions::default()).unwrap();
    if let Some(nz) = m.poisson_z {
        assert!(
            (nz - m.poisson_y).abs() < 1e-6,
            "a cube contracts equally: {m:?}"
        );
    }
    (m.young_modulus / Y, m.poisson_y)
}

#[test]
fn uncorrected_blocks_reproduce_the_reference_and_converge_like_one_over_n() {
    // VALIDATION.md §2: 0.941·Y, ν = 0.254 (10³); 0.971·Y, ν = 0.252 (20³), from an
    // independent solve with the same conventions (statics module docs). 0.5 % on E,
    // 0.002 on ν.
    let (e10, nu10) = young_ratio(Dim::Three, 10, Stencil::FaceDiagonal, false);
    let (e20, nu20) = young_ratio(Dim::Three, 20, Stencil::FaceDiagonal, false);
    assert!((e10 / 0.941 - 1.0).abs() < 0.005, "{e10}");
    assert!((e20 / 0.971 - 1.0).abs() < 0.005, "{e20}");
    assert!(
        (nu10 - 0.254).abs() < 0.002 && (nu20 - 0.252).abs() < 0.002,
        "{nu10} {nu20}"
    );
    // ~1/n: the deficit times n stays near the uniform-strain estimate 0.6 (docs/lattice.md).
    for (n, e) in [(10.0, e10), (20.0, e20)] {
        assert!(((1.0 - e) * n - 0.6).abs() < 0.05, "n = {n}: {e}");
    }
    // ν = 1/4 ± 0.01 for 6 + 12.
    assert!((nu10 - 0.25).abs() < 0.01 && (nu20 - 0.25).abs() < 0.01);
}

#[test]
fn corrected_blocks_have_the_material_modulus() {
    // The target: within 2 % of Y at 10³ (the derivation predicts ~0.1 %).
    let (e, nu) = young_ratio(Dim::Three, 10, Stencil::FaceDiagonal, true);
    assert!((e - 1.0).abs() < 0.02, "{e}");
    assert!((nu - 0.25).abs() < 0.01, "{nu}");
    let (e, nu) = young_ratio(Dim::Three, 10, Stencil::BodyDiagonal, true);
    assert!((e - 1.0).abs() < 0.02, "6+12+8: {e}");
    assert!((nu - 0.25).abs() < 0.01, "6+12+8: {nu}");
    // 2D 4 + 4 (plane stress, ν = 1/3).
    let (e, nu) = young_ratio(Dim::Two, 10, Stencil::FaceDiagonal, true);
    assert!((e - 1.0).abs() < 0.02, "2D: {e}");
    assert!((nu - 1.0 / 3.0).abs() < 0.01, "2D: {nu}");
    let (e_raw, _) = young_ratio(Dim::Two, 10, Stencil::FaceDiagonal, false);
    assert!(e_raw < 0.99, "2D uncorrected is softer: {e_raw}");
    println!("2D 10²: corrected {e} (ν {nu}), uncorrected {e_raw}");
}

#[test]
fn axis_stencil_is_exact_along_an_axis_with_zero_poisson() {
    // k = Y·l: every column is a chain of axis springs, so E = Y exactly and nothing contracts.
    for dim in [Dim::Two, Dim::Three] {
        let (e, nu) = young_ratio(dim, 8, Stencil::Axis, false);
        assert!(
            (e - 1.0).abs() < 1e-8 && nu.abs() < 1e-8,
            "{dim:?}: {e} {nu}"
        );
    }
}

#[test]
#[ignore = "about 10 s: the 40³ blocks"]
fn blocks_of_forty_cells() {
    let (e, nu) = young_ratio(Dim::Three, 40, Stencil::FaceDiagonal, false);
    println!("40³ uncorrected: E/Y = {e:.5}, ν = {nu:.4}");
    assert!(((1.0 - e) * 40.0 - 0.6).abs() < 0.05, "{e}");
    assert!((nu - 0.25).abs() < 0.01);
    let (e, nu) = young_ratio(Dim::Three, 40, Stencil::FaceDiagonal, true);
    println!("40³ corrected: E/Y = {e:.5}, ν = {nu:.4}");
    assert!((e - 1.0).abs() < 0.005, "{e}");
    assert!((nu - 0.25).abs() < 0.01);
}

// ---------------------------------------------------------------------------------------------
// Cantilever (VALIDATION.md §7A).

fn cantilever_ratio(h: usize, stencil: Stencil, corrected: bool) -> Fallible<Real> {
    let b = block(Dim::Three, [10 * h + 1, h, h], stencil, corrected);
    let c = cantilever(&b, 0.1, &CgOptions::default())?;
    Ok(c.tip_deflection / c.reference_deflection)
}

#[test]
fn cantilever_at_h_over_l_eight() {
    // Uncorrected 6 + 12 bends 1.20× too far at h/l = 8 (VALIDATION.md §7A, ±2 %); with the
    // correction within the 10 % tolerance.
    let raw = cantilever_ratio(8, Stencil::FaceDiagonal, false).unwrap();
    assert!((raw / 1.20 - 1.0).abs() < 0.02, "{raw}");
    let corrected = cantilever_ratio(8, Stencil::FaceDiagonal, true).unwrap();
    assert!((corrected - 1.0).abs() < 0.10, "{corrected}");
    // The 6-stencil must fail: it cannot bend.
    assert!(cantilever_ratio(4, Stencil::Axis, false).is_err());
}

#[test]
#[ignore = "about a minute: h/l = 16"]
fn cantilever_at_h_over_l_sixteen() {
    let corrected = cantilever_ratio(16, Stencil::FaceDiagonal, true).unwrap();
    let raw = cantilever_ratio(16, Stencil::FaceDiagonal, false).unwrap();
    println!("h/l = 16: tip / reference {corrected:.4} corrected, {raw:.4} uncorrected");
    assert!((corrected - 1.0).abs() < 0.05, "{corrected}");
}

/// Prints the side-by-side table of docs/lattice.md §4:
/// `cargo test -p acme-validate --test validate -- --ignored --nocapture surface_correction_table`.
#[test]
#[ignore = "prints the comparison table (about 20 s)"]
fn surface_correction_table() {
    let s: Real = 17.0 / 14.0;
    let t: Real = 89.0 / 56.0;
    type Rule = Box<dyn Fn(u32, u32) -> Real>;
    let rules: Vec<(&str, Rule)> = vec![
        ("none", Box::new(|_, _| 1.0)),
        (
            "C11 hint s = 5/4, s^2",
            Box::new(|p, _| 1.25f64.powi(p as i32)),
        ),
        (
            "empirical 1.21, s^2",
            Box::new(|p, _| 1.21f64.powi(p as i32)),
        ),
        ("derived 17/14, s^2", Box::new(move |p, _| s.powi(p as i32))),
        (
            "derived 17/14, 89/56 (acme)",
            Box::new(move |p, a| SurfaceFactors { plane: s, edge: t }.factor(p, a)),
        ),
    ];
    println!(
        "| factors | E/Y 10³ | ν 10³ | E/Y 20³ | ν 20³ | E/Y 40×10² | tip h/l=4 | tip h/l=8 |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (name, rule) in &rules {
        let make = |cells: [usize; 3]| {
            let mut b = block(Dim::Three, cells, Stencil::FaceDiagonal, false);
            for (sp, (p, a)) in b.boundary_planes().into_iter().enumerate() {
                b.springs.stiffness[sp] *= rule(p, a);
            }
            b
        };
        let mut row = format!("| {name} |");
        for n in [10, 20] {
            let m = uniaxial_stress(&make([n, n, n]), 1e-3, &CgOptions::default()).unwrap();
            row += &format!(" {:.4} | {:.4} |", m.young_modulus / Y, m.poisson_y);
        }
        let m = uniaxial_stress(&make([40, 10, 10]), 1e-3, &CgOptions::default()).unwrap();
        row += &format!(" {:.4} |", m.young_modulus / Y);
        for h in [4, 8] {
            let c = cantilever(&make([10 * h + 1, h, h]), 0.1, &CgOptions::default()).unwrap();
            row += &format!(" {:.3} |", c.tip_deflection / c.reference_deflection);
        }
        println!("{row}");
    }

    // Every diagonal stencil, without and with its derived correction.
    println!();
    println!("| stencil | correction | E/Y n=10 | E/Y n=20 | E/Y 40×10 | tip h/l=8 |");
    println!("|---|---|---|---|---|---|");
    for (stencil, dim) in [
        (Stencil::FaceDiagonal, Dim::Two),
        (Stencil::FaceDiagonal, Dim::Three),
        (Stencil::BodyDiagonal, Dim::Three),
    ] {
        let cells = |n: usize, m: usize| match dim {
            Dim::Two => [n, m, 1],
            Dim::Three => [n, m, m],
        };
        for corrected in [false, true] {
            let mut row = format!("| {stencil:?} {dim:?} | {corrected} |");
            for c in [cells(10, 10), cells(20, 20), cells(40, 10)] {
                let m = uniaxial_stress(
                    &block(dim, c, stencil, corrected),
                    1e-3,
                    &CgOptions::default(),
                )
                .unwrap();
                row += &format!(" {:.4} |", m.young_modulus / Y);
            }
            let c = cantilever(
                &block(dim, cells(81, 8), stencil, corrected),
                0.1,
                &CgOptions::default(),
            )
            .unwrap();
            row += &format!(" {:.3} |", c.tip_deflection / c.reference_deflection);
            println!("{row}");
        }
    }
}
