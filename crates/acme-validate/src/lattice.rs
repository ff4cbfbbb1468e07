//! Static lattice cases (VALIDATION.md §2, §7A): elastic constants of the thesis's 6-stencil
//! and of the 6 + 12 stencil, the shear mechanism, and the cantilever's tip deflection with its
//! convergence over h/l. Everything is a linear static computation with
//! [`acme_core::statics`] and the measurements of [`crate::statics`]: the cases are exact linear
//! algebra up to the solver's tolerance.
//!
//! The 6-stencil lines are classic (the thesis's lattice, k = E·l), the 6 + 12 lines modern
//! (k = 2El/5 on all 18 springs, surface correction on where a finite body is measured).

use acme_core::statics::{CgOptions, LoadCase, Prescribed, particle_stress, solve};
use acme_core::{Body, CoreError, LatticeOptions, Mode, Real, Stencil, Vector};
use glam::DMat3;

use crate::dynamics::{YOUNG, block, guard, rubber};
use crate::statics::{cantilever, uniaxial_stress};
use crate::{CaseResult, Check, Fallible, Size};

/// Every case of this group, and the cantilever's convergence table (markdown).
#[must_use]
pub fn cases(size: Size) -> (Vec<CaseResult>, Vec<String>) {
    let mut out = lattice_moduli(size);
    out.extend(shear_mechanism(size));
    let (cantilever, table) = cantilever_tip(size);
    out.extend(cantilever);
    (out, table.into_iter().collect())
}

/// The lattice options of a stencil, with or without the surface correction.
fn options(stencil: Stencil, surface_correction: bool) -> LatticeOptions {
    LatticeOptions {
        stencil,
        surface_correction,
        mode: match stencil {
            Stencil::Axis => Mode::Classic,
            _ => Mode::Modern,
        },
    }
}

/// The stencil's name in the table.
fn stencil_name(stencil: Stencil) -> &'static str {
    match stencil {
        Stencil::Axis => "6",
        Stencil::FaceDiagonal => "6+12",
        Stencil::BodyDiagonal => "6+12+8",
    }
}

// ---------------------------------------------------------------------------------------------
// lattice-moduli

/// `lattice-moduli` (VALIDATION.md §2, §8). The stiffness constants are measured, not taken
/// from the closed forms: two affine strains (uniaxial ε_xx, and simple shear γ_xy) are put on
/// a 5³ block built by acme-core and the virial stress of its centre particle (whose stencil is
/// complete) gives C11 = σ_xx/ε, C12 = σ_yy/ε and C44 = σ_xy/γ; then
/// `E = (C11 − C12)(C11 + 2C12)/(C11 + C12)` and `ν = C12/(C11 + C12)` along an axis.
/// References: 6-stencil E = Y, ν = 0, C44 = 0; 6 + 12 E = Y, ν = 1/4, C44 = 0.4·Y; 1e-9
/// (exact linear algebra). A finite 10³ block of the 6 + 12 lattice under uniaxial stress with
/// free lateral faces (acme-core's conventions) must have E within 2 % of Y with the surface
/// correction (`lattice-moduli-E-block10`); the note gives the uncorrected value
/// (VALIDATION.md: 0.941·Y).
#[must_use]
pub fn lattice_moduli(size: Size) -> Vec<CaseResult> {
    let _ = size;
    let mut out = Vec::new();
    for stencil in [Stencil::Axis, Stencil::FaceDiagonal] {
        let opts = options(stencil, false);
        let mode = opts.mode;
        out.extend(guard("lattice-moduli", mode, || {
            let (c11, c12, c44) = measured_constants(opts)?;
            let e = (c11 - c12) * (c11 + 2.0 * c12) / (c11 + c12);
            let nu = c12 / (c11 + c12);
            let name = stencil_name(stencil);
            let (nu_ref, c44_ref) = match stencil {
                Stencil::Axis => (0.0, 0.0),
                _ => (0.25, 0.4),
            };
            let cauchy = format!("Cauchy relation C12/C44 − 1 = {:.1e}", c12 / c44 - 1.0);
            Ok(vec![
                CaseResult::new(
                    &format!("lattice-moduli-E-{name}"),
                    mode,
                    e / YOUNG,
                    1.0,
                    Check::Relative(1e-9),
                )
                .with_note(format!("E/Y along an axis, {name}-stencil, affine strain")),
                CaseResult::new(
                    &format!("lattice-moduli-nu-{name}"),
                    mode,
                    nu,
                    nu_ref,
                    Check::Absolute(1e-9),
                )
                .with_note(format!("ν along an axis, {name}-stencil")),
                CaseResult::new(
                    &format!("lattice-moduli-C44-{name}"),
                    mode,
                    c44 / YOUNG,
                    c44_ref,
                    Check::Absolute(1e-9),
                )
                .with_note(match stencil {
                    Stencil::Axis => format!("C44/Y, {name}-stencil: no shear stiffness"),
                    _ => format!("C44/Y, {name}-stencil; {cauchy}"),
                }),
            ])
        }));
    }
    out.extend(guard("lattice-moduli-E-block10", Mode::Modern, || {
        let young = |corrected: bool| -> Fallible<(Real, Real)> {
            let b = block(
                "block",
                [10, 10, 10],
                0.01,
                Vector::ZERO,
                options(Stencil::FaceDiagonal, corrected),
                &rubber(1.0)?,
            )?;
            let m = uniaxial_stress(&b, 1e-3, &CgOptions::default())?;
            Ok((m.young_modulus / YOUNG, m.poisson_y))
        };
        let (e, nu) = young(true)?;
        let (e_raw, nu_raw) = young(false)?;
        Ok(vec![
            CaseResult::new(
                "lattice-moduli-E-block10",
                Mode::Modern,
                e,
                1.0,
                Check::Relative(0.02),
            )
            .with_note(format!(
                "E/Y of a surface-corrected 6+12 10³ block under uniaxial stress (ν = {nu:.4}); \
                 uncorrected {e_raw:.4} (ν = {nu_raw:.4}), VALIDATION.md 0.941"
            )),
        ])
    }));
    out
}

/// (C11, C12, C44) in Pa measured on the centre particle of a 5³ block.
fn measured_constants(opts: LatticeOptions) -> Fallible<(Real, Real, Real)> {
    let b = block("block", [5, 5, 5], 0.01, Vector::ZERO, opts, &rubber(1.0)?)?;
    let centre = b
        .particles
        .site
        .iter()
        .position(|s| *s == [2, 2, 2])
        .ok_or("no centre particle")? as u32;
    let eps = 1e-4;
    let stress = |strain: DMat3| -> Result<DMat3, CoreError> {
        let u: Vec<Vector> = (0..b.particle_count())
            .map(|p| strain * b.reference_position(p))
            .collect();
        particle_stress(&b, &u, centre)
    };
    let uniaxial = stress(DMat3::from_cols(
        Vector::new(eps, 0.0, 0.0),
        Vector::ZERO,
        Vector::ZERO,
    ))?;
    // Engineering shear γ = eps: ε_xy = ε_yx = γ/2.
    let shear = stress(DMat3::from_cols(
        Vector::new(0.0, 0.5 * eps, 0.0),
        Vector::new(0.5 * eps, 0.0, 0.0),
        Vector::ZERO,
    ))?;
    Ok((
        uniaxial.x_axis.x / eps,
        uniaxial.y_axis.y / eps,
        shear.y_axis.x / eps,
    ))
}

// ---------------------------------------------------------------------------------------------
// shear-mechanism

/// `shear-mechanism` (VALIDATION.md §2, §9.1): a box shear test. Every boundary particle of a
/// cube (10³; Fast 8³) is held at the simple-shear displacement `u = γ·y·x̂` (γ = 1e-3), the
/// interior is free, and a linear static solve gives the reaction on the top plane;
/// `G_eff = F/(A·γ)` with A = n_x·n_z·l². The 6-stencil must give no resistance at all
/// (G_eff = 0 to 1e-9·Y: the mechanism); the surface-corrected 6 + 12 cube must resist with
/// the material's G = E/(2(1 + ν)) = 0.4·Y (= the lattice's C44), within 10 %. The finite
/// cube differs by O(1/n): the top plane's x-edge cells keep one of their two shearing
/// diagonals and its z-face cells have them stiffened by the correction's 17/14, so
/// `G_eff/G = (1 − 1/n)(1 + 3/(7n))` (0.922 at 8³, 0.939 at 10³).
#[must_use]
pub fn shear_mechanism(size: Size) -> Vec<CaseResult> {
    let n = match size {
        Size::Fast => 8,
        Size::Full => 10,
    };
    let mut out = Vec::new();
    for stencil in [Stencil::Axis, Stencil::FaceDiagonal] {
        let opts = options(stencil, stencil != Stencil::Axis);
        out.extend(guard("shear-mechanism", opts.mode, || {
            let b = block("cube", [n, n, n], 0.01, Vector::ZERO, opts, &rubber(1.0)?)?;
            let g = shear_modulus(&b, 1e-3)?;
            let name = stencil_name(stencil);
            Ok(vec![match stencil {
                Stencil::Axis => CaseResult::new(
                    "shear-mechanism",
                    opts.mode,
                    g / YOUNG,
                    0.0,
                    Check::Absolute(1e-9),
                )
                .with_note(format!(
                    "G_eff/Y of a {n}³ {name}-stencil cube in simple shear: zero resistance"
                )),
                _ => CaseResult::new(
                    "shear-mechanism",
                    opts.mode,
                    g / YOUNG,
                    0.4,
                    Check::Relative(0.10),
                )
                .with_note(format!(
                    "G_eff/Y of a {n}³ {name}-stencil cube (surface-corrected) in simple shear"
                )),
            }])
        }));
    }
    out
}

/// Top-plane reaction over area and shear for the box shear test (see [`shear_mechanism`]).
fn shear_modulus(b: &Body, gamma: Real) -> Fallible<Real> {
    let sites = &b.particles.site;
    let mut lo = [i32::MAX; 3];
    let mut hi = [i32::MIN; 3];
    for s in sites {
        for a in 0..3 {
            lo[a] = lo[a].min(s[a]);
            hi[a] = hi[a].max(s[a]);
        }
    }
    let mut case = LoadCase::default();
    let mut top_plane = Vec::new();
    for (p, s) in sites.iter().enumerate() {
        if s[1] == hi[1] {
            top_plane.push(p);
        }
        if (0..3).any(|a| s[a] == lo[a] || s[a] == hi[a]) {
            let y = (s[1] - lo[1]) as Real * b.cell_size;
            for axis in 0..3 {
                case.prescribed.push(Prescribed {
                    particle: p as u32,
                    axis,
                    displacement: if axis == 0 { gamma * y } else { 0.0 },
                });
            }
        }
    }
    let sol = solve(b, &case, &CgOptions::default())?;
    let force: Real = top_plane.iter().map(|&p| sol.internal_force[p].x).sum();
    let l = b.cell_size;
    let cells = |a: usize| (hi[a] - lo[a] + 1) as Real;
    Ok(force / (cells(0) * cells(2) * l * l) / gamma)
}

// ---------------------------------------------------------------------------------------------
// cantilever-tip

/// The cantilever of VALIDATION.md §7A: L = 0.2 m, b = h = 0.02 m, E = 10 MPa, F = 0.1 N;
/// Euler–Bernoulli with Timoshenko's shear term (κ = 5/6, ν of the stencil) gives 2.015 mm.
const BEAM_HEIGHT: Real = 0.02;
const BEAM_LOAD: Real = 0.1;

/// Tip deflection and reference (m) of the beam at `h_cells` cells across.
fn beam(h_cells: usize, stencil: Stencil, corrected: bool) -> Fallible<(Real, Real, usize)> {
    let l = BEAM_HEIGHT / h_cells as Real;
    let b = block(
        "beam",
        [10 * h_cells + 1, h_cells, h_cells],
        l,
        Vector::ZERO,
        options(stencil, corrected),
        &rubber(1.0)?,
    )?;
    let cg = CgOptions {
        max_iterations: if stencil == Stencil::Axis { 5000 } else { 0 },
        ..CgOptions::default()
    };
    let m = cantilever(&b, BEAM_LOAD, &cg)?;
    Ok((m.tip_deflection, m.reference_deflection, b.particle_count()))
}

/// `cantilever-tip` (VALIDATION.md §7A): static tip deflection of the clamped beam, loaded
/// over its end plane, against Euler–Bernoulli plus the Timoshenko shear term (2.015 mm).
///
/// - classic, 6-stencil at h/l = 8: no static solution (the shear mechanism: the tip sags
///   without limit), EXPECTED-FAIL against the 10 % tolerance;
/// - modern, 6 + 12 with the surface correction: within 10 % at h/l = 8
///   (`cantilever-tip-8`) and within 5 % at h/l = 16 (`cantilever-tip-16`; Fast runs h/l = 8
///   only).
///
/// Returns the lines and, at Full size, the convergence table over h/l = 8, 12, 16 with and
/// without the correction (VALIDATION.md: uncorrected 1.20 at h/l = 8, 1.13 at 12).
#[must_use]
pub fn cantilever_tip(size: Size) -> (Vec<CaseResult>, Option<String>) {
    let mut out = guard("cantilever-tip-8", Mode::Classic, || {
        let note = "6-stencil beam, h/l = 8";
        Ok(vec![match beam(8, Stencil::Axis, false) {
            Ok((tip, reference, _)) => CaseResult::expected_fail(
                "cantilever-tip-8",
                Mode::Classic,
                tip,
                reference,
                Check::Relative(0.10),
            )
            .with_note(note),
            Err(e) => CaseResult::expected_fail(
                "cantilever-tip-8",
                Mode::Classic,
                Real::INFINITY,
                2.015e-3,
                Check::Relative(0.10),
            )
            .with_note(format!(
                "{note}: no static solution, the shear mechanism ({e})"
            )),
        }])
    });
    let heights: &[usize] = match size {
        Size::Fast => &[8],
        Size::Full => &[8, 12, 16],
    };
    let mut rows = Vec::new();
    for &h in heights {
        let tol = match h {
            8 => Some(0.10),
            16 => Some(0.05),
            _ => None,
        };
        let case = format!("cantilever-tip-{h}");
        let run = beam(h, Stencil::FaceDiagonal, true);
        if let Ok((tip, reference, particles)) = &run {
            let raw = match size {
                Size::Full => beam(h, Stencil::FaceDiagonal, false).ok(),
                Size::Fast => None,
            };
            rows.push((h, *particles, tip / reference, raw.map(|r| r.0 / r.1)));
        }
        if let Some(tol) = tol {
            out.extend(guard(&case, Mode::Modern, || {
                let (tip, reference, particles) = run?;
                Ok(vec![
                    CaseResult::new(&case, Mode::Modern, tip, reference, Check::Relative(tol))
                        .with_note(format!(
                            "6+12 surface-corrected, h/l = {h}, {particles} particles; tip/ref = {:.4}",
                            tip / reference
                        )),
                ])
            }));
        }
    }
    let table = (size == Size::Full).then(|| {
        let mut t = String::from(
            "### Cantilever tip deflection: convergence (VALIDATION.md §7A)\n\n\
             L = 0.2 m, b = h = 0.02 m, E = 10 MPa, F = 0.1 N; reference Euler–Bernoulli + \
             Timoshenko shear (κ = 5/6, ν = 1/4) = 2.015 mm. 6 + 12 stencil, clamped first \
             plane, load spread over the last plane.\n\n\
             | h/l | particles | tip/ref, surface-corrected | tip/ref, uncorrected |\n\
             |---|---|---|---|\n",
        );
        for (h, n, corrected, raw) in &rows {
            let raw = raw.map_or("–".into(), |r| format!("{r:.4}"));
            t.push_str(&format!("| {h} | {n} | {corrected:.4} | {raw} |\n"));
        }
        t
    });
    (out, table)
}
