//! Hertz impact of two identical spheres (VALIDATION.md §1, §4, §9.7): contact time, peak force
//! and largest approach against Hertz's formulas, the classic staircase defect, the restitution
//! of lattice spheres with the pair-level damping, and the f32 / f64 study.
//!
//! # The scene
//! Two equal rasterised spheres (the rubber case of VALIDATION.md §1.2 unless told otherwise)
//! start half a cell apart, their exact surfaces not yet touching, and approach head-on along x
//! at relative speed v. An odd number of cells across puts each sphere's centre on a lattice
//! site ([`Align::Site`]), an even number on a cell corner ([`Align::Corner`]).
//!
//! # What is measured
//! t_c, F_max, δ_max and e as [`acme_sim::analysis::ImpactMeter`] measures them (the run ends a
//! quarter of Hertz's contact time after the last contact, so a vibrating surface that touches
//! again is seen), and the energy drift (E_end − E_0)/E_0 of the kinetic plus spring energy,
//! the bodies apart at both ends (meaningful with damping off). The Hertz reference is
//! [`acme_sim::analysis::HertzReference`], with the lattice's ν = 1/4 ([`lattice_reference`]).
//!
//! ```no_run
//! use acme_validate::hertz::{Align, ImpactSetup, lattice_reference, run_impact, RUBBER};
//! use acme_core::Mode;
//!
//! let run = run_impact(&ImpactSetup::rubber(8, Align::Site, Mode::Modern))?;
//! let hertz = lattice_reference(&RUBBER, 1.0)?;
//! println!("t_c error {:+.1} %", 100.0 * (run.contact_time / hertz.contact_duration - 1.0));
//! # Ok::<(), acme_validate::ValidateError>(())
//! ```

use std::time::Instant;

use acme_core::{Body, LatticeOptions, Material, Mode, Scene};
use acme_shape::{Dim, RasterOptions, Real, Solid, Sphere, Vector};
use acme_sim::analysis::ImpactMeter;
pub use acme_sim::analysis::hertz::{ElasticSphere, HERTZ_TIME_CONSTANT, HertzReference};
use acme_sim::{ContactDamping, ContactModel, Integrator, SimConfig, Simulation};

use crate::{CaseResult, Check, Fallible, Size, ValidateError};

/// Poisson's ratio of the isotropic 6+12 lattice (VALIDATION.md §2): the references of the
/// lattice cases use it whatever ν the material has.
pub const LATTICE_POISSON: Real = 0.25;

fn positive(field: &'static str, x: Real) -> Fallible<()> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(ValidateError::InvalidParameter {
            field,
            reason: format!("must be positive and finite, got {x}"),
        })
    }
}

/// The rubber-like case of VALIDATION.md §1.2: R = 5 cm, E = 10 MPa, ν = 0.25, ρ = 1100 kg/m³.
pub const RUBBER: ElasticSphere = ElasticSphere {
    radius: 0.05,
    young_modulus: 10e6,
    poisson: 0.25,
    density: 1100.0,
};

/// The stiff case of VALIDATION.md §1.2: steel, R = 12.5 mm, E = 210 GPa, ν = 0.3,
/// ρ = 7850 kg/m³.
pub const STEEL: ElasticSphere = ElasticSphere {
    radius: 0.0125,
    young_modulus: 210e9,
    poisson: 0.3,
    density: 7850.0,
};

/// Hertz for two spheres of `material` at relative speed `speed` (m/s), with the lattice's
/// ν = 1/4 in place of the material's.
///
/// # Errors
/// As [`HertzReference::identical_spheres`].
pub fn lattice_reference(material: &ElasticSphere, speed: Real) -> Fallible<HertzReference> {
    Ok(HertzReference::identical_spheres(
        &ElasticSphere {
            poisson: LATTICE_POISSON,
            ..*material
        },
        speed,
    )?)
}

/// Where each sphere's centre sits on its lattice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Align {
    /// On a lattice site: an odd number of cells across (a one-particle pole in classic mode).
    Site,
    /// On a cell corner: an even number of cells across (a flat terrace at the pole).
    Corner,
}

impl Align {
    /// Cells across a sphere of `cells_per_radius`.
    #[must_use]
    pub fn cells_across(self, cells_per_radius: usize) -> usize {
        2 * cells_per_radius + usize::from(self == Align::Site)
    }

    /// "site" or "corner".
    #[must_use]
    pub fn word(self) -> &'static str {
        match self {
            Align::Site => "site",
            Align::Corner => "corner",
        }
    }
}

/// How the particle state is stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StatePrecision {
    /// f64 throughout (acme's `Real`).
    F64,
    /// Positions and velocities rounded to f32 after every step (arithmetic in f64): the error
    /// of storing the particle state in f32.
    F32Storage,
}

/// One two-sphere impact.
#[derive(Clone, Debug, PartialEq)]
pub struct ImpactSetup {
    /// Cells per radius; the cells across follow from `align`.
    pub cells_per_radius: usize,
    /// Sphere centres on a lattice site or a cell corner.
    pub align: Align,
    /// Size and material of both spheres.
    pub material: ElasticSphere,
    /// Relative approach speed (m/s). Default 1.
    pub speed: Real,
    /// The material's coefficient of restitution. Default 1.
    pub restitution: Real,
    /// How the grid becomes a lattice. Default [`LatticeOptions::for_mode`].
    pub lattice: LatticeOptions,
    /// The run's configuration (contact model, damping, integrator, timestep). Default
    /// [`SimConfig::for_mode`]. The exact surface is embedded when the contact model is
    /// [`ContactModel::Surface`].
    pub config: SimConfig,
    /// Midpoint of the pair at the start (m). Default the origin.
    pub offset: Vector,
    /// How the particle state is stored. Default f64.
    pub precision: StatePrecision,
    /// The gap between the exact surfaces at the start (m). Default (`None`) half a cell; a
    /// stiff material whose approach δ_max is a small fraction of a cell may start closer, so
    /// the run is not mostly free flight.
    pub gap: Option<Real>,
}

impl ImpactSetup {
    /// The rubber case at 1 m/s, elastic, at the origin, with the mode's lattice and
    /// configuration.
    #[must_use]
    pub fn rubber(cells_per_radius: usize, align: Align, mode: Mode) -> Self {
        Self {
            cells_per_radius,
            align,
            material: RUBBER,
            speed: 1.0,
            restitution: 1.0,
            lattice: LatticeOptions::for_mode(mode),
            config: SimConfig::for_mode(mode),
            offset: Vector::ZERO,
            precision: StatePrecision::F64,
            gap: None,
        }
    }

    /// The classic contact on the classic lattice: bumper springs (d_t = l, series k = Y·l per
    /// body), the 6-stencil without surface correction and the thesis's k_comp / k_extn rule,
    /// but stepped with velocity Verlet and the stable timestep: the thesis's own integrator and
    /// halving rule blow up within a few steps here (VALIDATION.md §9.3, §9.4), so they would
    /// hide the contact defect this setup is for.
    #[must_use]
    pub fn classic_contact(cells_per_radius: usize, align: Align) -> Self {
        let mut s = Self::rubber(cells_per_radius, align, Mode::Classic);
        s.config.integrator = Integrator::VelocityVerlet;
        s.config.timestep = SimConfig::modern().timestep;
        s
    }

    /// The same setup with the pair damping `damping`.
    #[must_use]
    pub fn with_damping(mut self, damping: ContactDamping) -> Self {
        self.config.damping = damping;
        self
    }

    fn validate(&self) -> Fallible<()> {
        if self.cells_per_radius < 2 {
            return Err(ValidateError::InvalidParameter {
                field: "cells_per_radius",
                reason: format!("must be at least 2, got {}", self.cells_per_radius),
            });
        }
        positive("speed", self.speed)?;
        if !(self.restitution > 0.0 && self.restitution <= 1.0) {
            return Err(ValidateError::InvalidParameter {
                field: "restitution",
                reason: format!("must be in (0, 1], got {}", self.restitution),
            });
        }
        if let Some(gap) = self.gap {
            positive("gap", gap)?;
        }
        if !self.offset.is_finite() {
            return Err(ValidateError::InvalidParameter {
                field: "offset",
                reason: "must be finite".into(),
            });
        }
        Ok(())
    }
}

/// What one impact measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactResult {
    /// Contact time t_c (s).
    pub contact_time: Real,
    /// Peak total normal contact force (N).
    pub peak_force: Real,
    /// Largest approach of the centres of mass from first touch (m).
    pub approach: Real,
    /// Coefficient of restitution of the centres of mass.
    pub restitution: Real,
    /// (E_end − E_0)/E_0, kinetic plus spring energy, bodies apart.
    pub energy_drift: Real,
    /// Share of the initial energy left in vibration after the impact.
    pub vibration_share: Real,
    /// Both bodies' mass over that of two exact spheres.
    pub mass_ratio: Real,
    /// Cells across each sphere.
    pub cells_across: usize,
    /// Particles in both bodies.
    pub particles: usize,
    /// Steps run.
    pub steps: u64,
    /// Wall time of the stepping (s).
    pub wall_seconds: f64,
}

/// A rasterised sphere body, with its surface embedded in modern mode.
fn sphere_body(setup: &ImpactSetup, centre: Vector, name: &str) -> Fallible<Body> {
    let m = &setup.material;
    let solid = Solid::from_shell(Sphere::new(centre, m.radius)?);
    let grid = solid.rasterize(&RasterOptions {
        cells: setup.align.cells_across(setup.cells_per_radius),
        ..Default::default()
    })?;
    let material = Material::builder(name)
        .density(m.density)
        .young_modulus(m.young_modulus)
        .restitution(setup.restitution)
        .build()?;
    let mut body = Body::from_grid(&grid, &material, &setup.lattice)?;
    if matches!(setup.config.contact, ContactModel::Surface { .. }) {
        body.embed_surface(&solid.surface_patches(0.5 * grid.cell_size)?)?;
    }
    Ok(body)
}

#[inline]
fn round_f32(v: Vector) -> Vector {
    Vector::new(
        Real::from(v.x as f32),
        Real::from(v.y as f32),
        Real::from(v.z as f32),
    )
}

/// Runs one impact and measures it (see the module docs).
///
/// # Errors
/// [`ValidateError::InvalidParameter`] for a bad setup; the shape, body and simulation errors;
/// [`ValidateError::NoContact`] when the bodies have not touched and separated by five Hertz
/// contact times after the start.
pub fn run_impact(setup: &ImpactSetup) -> Fallible<ImpactResult> {
    setup.validate()?;
    let hertz = lattice_reference(&setup.material, setup.speed)?;
    let r = setup.material.radius;
    let cells = setup.align.cells_across(setup.cells_per_radius);
    let l = 2.0 * r / cells as Real;
    let gap = setup.gap.unwrap_or(0.5 * l);
    let half = Vector::new(r + 0.5 * gap, 0.0, 0.0);
    let mut a = sphere_body(setup, setup.offset - half, "left")?;
    let mut b = sphere_body(setup, setup.offset + half, "right")?;
    let v = setup.speed;
    a.set_velocity(Vector::new(0.5 * v, 0.0, 0.0), Vector::ZERO)?;
    b.set_velocity(Vector::new(-0.5 * v, 0.0, 0.0), Vector::ZERO)?;
    let exact_mass = 2.0 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * setup.material.density;
    let mass_ratio = (a.total_mass() + b.total_mass()) / exact_mass;
    let particles = a.particle_count() + b.particle_count();
    let extent = Vector::new(3.0 * r, 1.5 * r, 1.5 * r);
    let mut scene =
        Scene::with_extents(Dim::Three, (setup.offset - extent, setup.offset + extent))?;
    let ha = scene.insert(a)?;
    let hb = scene.insert(b)?;
    let mut sim = Simulation::new(scene, setup.config.clone())?;

    // Velocities of the centres of mass along x, for the energy left in vibration.
    let com_velocity = |sim: &Simulation| -> Fallible<(Real, Real)> {
        let s = sim.scene();
        let a = s.get(ha).ok_or("body a vanished")?;
        let b = s.get(hb).ok_or("body b vanished")?;
        Ok((
            a.momentum().x / a.total_mass(),
            b.momentum().x / b.total_mass(),
        ))
    };
    let mut meter = ImpactMeter::new(&sim, ha, hb, gap)?;
    let e0 = sim.energy().total();
    // Long enough for a classic contact several times Hertz's; the bodies must stay apart for
    // a quarter of Hertz's time after the last contact, so a vibrating surface that touches
    // again is seen.
    let limit = 5.0 * hertz.contact_duration + gap / v;
    let settle = 0.25 * hertz.contact_duration;
    let started = Instant::now();
    loop {
        let rep = sim.step()?;
        meter.observe(&sim, &rep)?;
        if setup.precision == StatePrecision::F32Storage {
            for (_, body) in sim.scene_mut().iter_mut() {
                let p = &mut body.particles;
                p.position.iter_mut().for_each(|x| *x = round_f32(*x));
                p.velocity.iter_mut().for_each(|x| *x = round_f32(*x));
            }
        }
        if let Some(off) = meter.contact_end()
            && rep.time - off >= settle
        {
            break;
        }
        if rep.time >= limit {
            return Err(ValidateError::NoContact {
                time: rep.time,
                steps: rep.step,
            });
        }
    }
    let wall_seconds = started.elapsed().as_secs_f64();
    let m = meter.finish(&sim)?;
    let (va1, vb1) = com_velocity(&sim)?;
    let energy = sim.energy();
    let e1 = energy.total();
    let (ma, mb) = {
        let s = sim.scene();
        (
            s.get(ha).ok_or("body a vanished")?.total_mass(),
            s.get(hb).ok_or("body b vanished")?.total_mass(),
        )
    };
    let ke_com = 0.5 * (ma * va1 * va1 + mb * vb1 * vb1);
    Ok(ImpactResult {
        contact_time: m.contact_duration.unwrap_or(Real::NAN),
        peak_force: m.peak_force,
        approach: m.largest_approach,
        restitution: m.restitution,
        energy_drift: (e1 - e0) / e0,
        vibration_share: (e1 - ke_com) / e0,
        mass_ratio,
        cells_across: cells,
        particles,
        steps: sim.steps(),
        wall_seconds,
    })
}

/// Cells per radius of the Hertz cases: 20 (VALIDATION.md §1.5's target) in the runner, 8 in
/// the test suite.
#[must_use]
pub fn cells_per_radius(size: Size) -> usize {
    match size {
        Size::Full => 20,
        Size::Fast => 8,
    }
}

/// Relative tolerances (t_c, F_max, δ_max) of the modern Hertz cases. Full: VALIDATION.md §1.3.
/// Fast (8 cells per radius, a_max ≈ 1.3 l, below §1.4's a_max ≥ 4 l): loosened to 12 / 15 /
/// 20 %, still far inside the classic staircase errors (−37 % to +181 % on t_c at 10 cells per
/// radius, VALIDATION.md §1.5).
#[must_use]
pub fn hertz_tolerances(size: Size) -> (Real, Real, Real) {
    match size {
        Size::Full => (0.05, 0.10, 0.10),
        Size::Fast => (0.12, 0.15, 0.20),
    }
}

/// Tolerance of `restitution-spheres` on e: ±5 % (VALIDATION.md §4) in full, ±10 % in the fast
/// version at 8 cells per radius (below §4's R/l ≥ 20).
#[must_use]
pub fn restitution_tolerance(size: Size) -> Real {
    match size {
        Size::Full => 0.05,
        Size::Fast => 0.10,
    }
}

fn failed(case: &str, mode: Mode, reference: Real, check: Check, note: String) -> CaseResult {
    CaseResult::new(case, mode, Real::NAN, reference, check).with_note(note)
}

/// The three modern Hertz lines of one run (or of its error).
fn hertz_lines(
    size: Size,
    cpr: usize,
    align: Align,
    run: &Fallible<ImpactResult>,
) -> Vec<CaseResult> {
    let (tol_t, tol_f, tol_d) = hertz_tolerances(size);
    let hertz = lattice_reference(&RUBBER, 1.0).expect("the rubber case is valid");
    let where_ = format!(
        "{cpr} cells/radius, centre on a {} ({} across)",
        if align == Align::Site {
            "lattice site"
        } else {
            "cell corner"
        },
        align.cells_across(cpr)
    );
    let rows = [
        ("hertz-tc", hertz.contact_duration, tol_t),
        ("hertz-fmax", hertz.peak_force, tol_f),
        ("hertz-delta", hertz.largest_approach, tol_d),
    ];
    match run {
        Ok(run) => {
            let measured = [run.contact_time, run.peak_force, run.approach];
            rows.into_iter()
                .zip(measured)
                .map(|((case, reference, tol), m)| {
                    CaseResult::new(case, Mode::Modern, m, reference, Check::Relative(tol))
                        .with_note(format!(
                            "{where_}; {} particles; e = {:.4}",
                            run.particles, run.restitution
                        ))
                })
                .collect()
        }
        Err(err) => rows
            .into_iter()
            .map(|(case, reference, tol)| {
                failed(
                    case,
                    Mode::Modern,
                    reference,
                    Check::Relative(tol),
                    format!("{where_}: {err}"),
                )
            })
            .collect(),
    }
}

/// The modern `hertz-tc`, `hertz-fmax`, `hertz-delta` lines for both alignments.
#[must_use]
pub fn hertz_cases(size: Size) -> Vec<CaseResult> {
    let cpr = cells_per_radius(size);
    [Align::Site, Align::Corner]
        .into_iter()
        .flat_map(|align| {
            let run = run_impact(&ImpactSetup::rubber(cpr, align, Mode::Modern));
            hertz_lines(size, cpr, align, &run)
        })
        .collect()
}

/// The classic `hertz-tc` (bumper springs, 6-stencil, the thesis's integrator and timestep),
/// both alignments: EXPECTED-FAIL, the staircase defect (VALIDATION.md §1.5, §9.7).
#[must_use]
pub fn classic_cases(size: Size) -> Vec<CaseResult> {
    let cpr = cells_per_radius(size);
    let (tol_t, _, _) = hertz_tolerances(size);
    let hertz = lattice_reference(&RUBBER, 1.0).expect("the rubber case is valid");
    let check = Check::Relative(tol_t);
    [Align::Site, Align::Corner]
        .into_iter()
        .map(|align| {
            let setup = ImpactSetup::classic_contact(cpr, align);
            let where_ = format!("{cpr} cells/radius, {} alignment", align.word());
            match run_impact(&setup) {
                Ok(run) => CaseResult::expected_fail(
                    "hertz-tc",
                    Mode::Classic,
                    run.contact_time,
                    hertz.contact_duration,
                    check,
                )
                .with_note(format!(
                    "{where_}: bumper springs on the staircase (Verlet, stable step), \
                     t_c/t_Hertz = {:.3}, e = {:.3}{}",
                    run.contact_time / hertz.contact_duration,
                    run.restitution,
                    if run.restitution < 0.0 {
                        " (e < 0: the spheres pushed into each other)"
                    } else {
                        ""
                    }
                )),
                Err(err) => CaseResult::expected_fail(
                    "hertz-tc",
                    Mode::Classic,
                    Real::NAN,
                    hertz.contact_duration,
                    check,
                )
                .with_note(format!("{where_}: {err}")),
            }
        })
        .collect()
}

/// `restitution-spheres`: two lattice spheres, material e = 0.5, the modern default damping,
/// both alignments.
#[must_use]
pub fn restitution_cases(size: Size) -> Vec<CaseResult> {
    let cpr = cells_per_radius(size);
    let target = 0.5;
    let check = Check::Relative(restitution_tolerance(size));
    [Align::Site, Align::Corner]
        .into_iter()
        .map(|align| {
            let setup = ImpactSetup {
                restitution: target,
                ..ImpactSetup::rubber(cpr, align, Mode::Modern)
            };
            let damping = SimConfig::modern().damping;
            let where_ = format!(
                "{cpr} cells/radius, {} alignment, {damping:?} pair damping",
                align.word()
            );
            match run_impact(&setup) {
                Ok(run) => CaseResult::new(
                    "restitution-spheres",
                    Mode::Modern,
                    run.restitution,
                    target,
                    check,
                )
                .with_note(where_),
                Err(err) => failed(
                    "restitution-spheres",
                    Mode::Modern,
                    target,
                    check,
                    format!("{where_}: {err}"),
                ),
            }
        })
        .collect()
}

/// Every case of this group: the modern Hertz lines, the classic `hertz-tc` and
/// `restitution-spheres`.
#[must_use]
pub fn cases(size: Size) -> Vec<CaseResult> {
    let mut out = hertz_cases(size);
    out.extend(classic_cases(size));
    out.extend(restitution_cases(size));
    out
}

/// The group for the validation runner: the cases of [`cases`] and, as a markdown section for
/// docs/validation.md, the convergence table of [`convergence_table`]. The modern Hertz lines
/// come from the convergence runs at the cases' resolution, so nothing runs twice.
#[must_use]
pub fn group(size: Size) -> (Vec<CaseResult>, Vec<String>) {
    let runs = convergence_runs(size);
    let cpr = cells_per_radius(size);
    let mut out: Vec<CaseResult> = runs
        .iter()
        .filter(|(c, _, _)| *c == cpr)
        .flat_map(|(c, align, run)| hertz_lines(size, *c, *align, run))
        .collect();
    out.extend(classic_cases(size));
    out.extend(restitution_cases(size));
    let section = format!(
        "## Hertz convergence (modern contact)\n\n{}",
        convergence_markdown(&runs)
    );
    (out, vec![section])
}

fn pct(m: Real, r: Real) -> String {
    if m.is_finite() {
        format!("{:+.1} %", 100.0 * (m / r - 1.0))
    } else {
        "–".into()
    }
}

type ConvergenceRun = (usize, Align, Fallible<ImpactResult>);

/// Cells per radius of the convergence table: 10, 20, 40 in the runner, 4, 6, 8 in the fast
/// version.
fn convergence_resolutions(size: Size) -> &'static [usize] {
    match size {
        Size::Full => &[10, 20, 40],
        Size::Fast => &[4, 6, 8],
    }
}

fn convergence_runs(size: Size) -> Vec<ConvergenceRun> {
    let mut out = Vec::new();
    for &cpr in convergence_resolutions(size) {
        for align in [Align::Site, Align::Corner] {
            out.push((
                cpr,
                align,
                run_impact(&ImpactSetup::rubber(cpr, align, Mode::Modern)),
            ));
        }
    }
    out
}

fn convergence_markdown(runs: &[ConvergenceRun]) -> String {
    let hertz = lattice_reference(&RUBBER, 1.0).expect("the rubber case is valid");
    let beta = match SimConfig::modern().contact {
        ContactModel::Surface { beta } => format!("β = {beta}"),
        ContactModel::Bumper { .. } => "bumper springs".into(),
    };
    let mut s = format!(
        "Rubber case (VALIDATION.md §1.2), v = 1 m/s, modern contact ({beta}), elastic. Hertz: \
         t_c = {:.3} ms, F_max = {:.1} N, δ_max = {:.3} mm. Wall time of the stepping on the \
         machine that wrote this page.\n\n\
         | cells/radius | centre on | particles | mass/exact | steps | t_c | F_max | δ_max | e (damping off) | energy drift | wall (s) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
        hertz.contact_duration * 1e3,
        hertz.peak_force,
        hertz.largest_approach * 1e3
    );
    for (cpr, align, run) in runs {
        match run {
            Ok(r) => s.push_str(&format!(
                "| {cpr} | {} | {} | {:.4} | {} | {} | {} | {} | {:.4} | {:.1e} | {:.1} |\n",
                align.word(),
                r.particles,
                r.mass_ratio,
                r.steps,
                pct(r.contact_time, hertz.contact_duration),
                pct(r.peak_force, hertz.peak_force),
                pct(r.approach, hertz.largest_approach),
                r.restitution,
                r.energy_drift,
                r.wall_seconds
            )),
            Err(e) => s.push_str(&format!(
                "| {cpr} | {} | – | – | – | {e} | | | | | |\n",
                align.word()
            )),
        }
    }
    s
}

/// The convergence table (markdown) of the modern Hertz case: 10, 20 and 40 cells per radius in
/// the runner (4, 6, 8 in the fast version), both alignments, errors against Hertz (ν = 1/4),
/// e with damping off and the energy drift.
#[must_use]
pub fn convergence_table(size: Size) -> String {
    convergence_markdown(&convergence_runs(size))
}

/// The Hertz errors with the lattice's surface correction on and off (markdown), at the Hertz
/// cases' resolution, both alignments.
#[must_use]
pub fn surface_correction_table(size: Size) -> String {
    let cpr = cells_per_radius(size);
    let hertz = lattice_reference(&RUBBER, 1.0).expect("the rubber case is valid");
    let mut s = String::from(
        "| surface correction | centre on | t_c | F_max | δ_max | e (damping off) |\n|---|---|---|---|---|---|\n",
    );
    for correction in [true, false] {
        for align in [Align::Site, Align::Corner] {
            let mut setup = ImpactSetup::rubber(cpr, align, Mode::Modern);
            setup.lattice.surface_correction = correction;
            let word = if correction { "on" } else { "off" };
            match run_impact(&setup) {
                Ok(r) => s.push_str(&format!(
                    "| {word} | {} | {} | {} | {} | {:.4} |\n",
                    align.word(),
                    pct(r.contact_time, hertz.contact_duration),
                    pct(r.peak_force, hertz.peak_force),
                    pct(r.approach, hertz.largest_approach),
                    r.restitution
                )),
                Err(e) => s.push_str(&format!("| {word} | {} | {e} | | | |\n", align.word())),
            }
        }
    }
    s
}

/// The Hertz errors for contact stiffness β = 1, 2, 3 (markdown), at the Hertz cases'
/// resolution, both alignments, with the number of steps (a stiffer layer lowers the stable
/// step).
#[must_use]
pub fn beta_table(size: Size) -> String {
    let cpr = cells_per_radius(size);
    let hertz = lattice_reference(&RUBBER, 1.0).expect("the rubber case is valid");
    let mut s = String::from(
        "| β | centre on | t_c | F_max | δ_max | e (damping off) | steps |\n|---|---|---|---|---|---|---|\n",
    );
    for beta in [1.0, 2.0, 3.0] {
        for align in [Align::Site, Align::Corner] {
            let mut setup = ImpactSetup::rubber(cpr, align, Mode::Modern);
            setup.config.contact = ContactModel::Surface { beta };
            match run_impact(&setup) {
                Ok(r) => s.push_str(&format!(
                    "| {beta} | {} | {} | {} | {} | {:.4} | {} |\n",
                    align.word(),
                    pct(r.contact_time, hertz.contact_duration),
                    pct(r.peak_force, hertz.peak_force),
                    pct(r.approach, hertz.largest_approach),
                    r.restitution,
                    r.steps
                )),
                Err(e) => s.push_str(&format!("| {beta} | {} | {e} | | | | |\n", align.word())),
            }
        }
    }
    s
}

/// Measured restitution of two lattice spheres for targets 0.9, 0.7, 0.5 with the
/// Walton–Braun and dashpot pair damping (markdown), site alignment, plus damping off.
#[must_use]
pub fn restitution_table(size: Size) -> String {
    let cpr = cells_per_radius(size);
    let hertz = lattice_reference(&RUBBER, 1.0).expect("the rubber case is valid");
    let mut s = format!(
        "{cpr} cells per radius, rubber case, v = 1 m/s.\n\n\
         | damping | centre on | target e | measured e | error | t_c/t_Hertz | F_max/F_Hertz |\n\
         |---|---|---|---|---|---|---|\n"
    );
    let mut row = |damping: ContactDamping, align: Align, target: Real| {
        let setup = ImpactSetup {
            restitution: target,
            ..ImpactSetup::rubber(cpr, align, Mode::Modern).with_damping(damping)
        };
        match run_impact(&setup) {
            Ok(r) => s.push_str(&format!(
                "| {damping:?} | {} | {target} | {:.4} | {} | {:.3} | {:.3} |\n",
                align.word(),
                r.restitution,
                pct(r.restitution, target),
                r.contact_time / hertz.contact_duration,
                r.peak_force / hertz.peak_force
            )),
            Err(e) => s.push_str(&format!(
                "| {damping:?} | {} | {target} | {e} | | | |\n",
                align.word()
            )),
        }
    };
    row(ContactDamping::None, Align::Site, 1.0);
    for damping in [ContactDamping::WaltonBraun, ContactDamping::Dashpot] {
        for target in [0.9, 0.7, 0.5] {
            for align in [Align::Site, Align::Corner] {
                row(damping, align, target);
            }
        }
    }
    s
}

/// Power-law exponents fitted to runs at several speeds (least squares in log–log).
/// Hertz (VALIDATION.md §1.1): t_c ∝ v^(−1/5), F_max ∝ v^(6/5), δ_max ∝ v^(4/5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScalingFit {
    /// Exponent of the contact time.
    pub contact_time: Real,
    /// Exponent of the peak force.
    pub peak_force: Real,
    /// Exponent of the largest approach.
    pub approach: Real,
}

fn slope(pts: &[(Real, Real)]) -> Real {
    let n = pts.len() as Real;
    let mx = pts.iter().map(|p| p.0).sum::<Real>() / n;
    let my = pts.iter().map(|p| p.1).sum::<Real>() / n;
    let sxy: Real = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: Real = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    sxy / sxx
}

/// Fits the exponents of t_c, F_max and δ_max against v over `speeds`, each run being `base`
/// at that speed. Returns the fit and the runs.
///
/// # Errors
/// As [`run_impact`]; [`ValidateError::InvalidParameter`] for fewer than two distinct speeds.
pub fn scaling_fit(
    base: &ImpactSetup,
    speeds: &[Real],
) -> Fallible<(ScalingFit, Vec<ImpactResult>)> {
    let distinct = speeds.iter().any(|v| *v != speeds[0]);
    if speeds.len() < 2 || !distinct {
        return Err(ValidateError::InvalidParameter {
            field: "speeds",
            reason: format!("need at least two distinct speeds, got {speeds:?}"),
        });
    }
    let mut runs = Vec::with_capacity(speeds.len());
    for &v in speeds {
        runs.push(run_impact(&ImpactSetup {
            speed: v,
            ..base.clone()
        })?);
    }
    let fit = |f: &dyn Fn(&ImpactResult) -> Real| -> Real {
        let pts: Vec<(Real, Real)> = speeds
            .iter()
            .zip(&runs)
            .map(|(v, r)| (v.ln(), f(r).ln()))
            .collect();
        slope(&pts)
    };
    let out = ScalingFit {
        contact_time: fit(&|r| r.contact_time),
        peak_force: fit(&|r| r.peak_force),
        approach: fit(&|r| r.approach),
    };
    Ok((out, runs))
}

/// The scaling study (markdown): t_c, F_max, δ_max against Hertz at each speed and the fitted
/// exponents, both alignments. Full: 20 cells per radius, v = 0.1 … 2 m/s (VALIDATION.md §1.3);
/// fast: 8 cells per radius, v = 0.5 … 2 m/s.
#[must_use]
pub fn scaling_table(size: Size) -> String {
    let cpr = cells_per_radius(size);
    let speeds: &[Real] = match size {
        Size::Full => &[0.1, 0.2, 0.5, 1.0, 2.0],
        Size::Fast => &SCALING_SPEEDS,
    };
    let mut s = format!(
        "{cpr} cells per radius, modern contact, elastic. Errors against Hertz at each speed; \
         exponents fitted over v = {} … {} m/s (Hertz: −0.2, 1.2, 0.8).\n\n\
         | centre on | v (m/s) | t_c | F_max | δ_max | e |\n|---|---|---|---|---|---|\n",
        speeds[0],
        speeds[speeds.len() - 1]
    );
    let mut fits = String::new();
    for align in [Align::Site, Align::Corner] {
        match scaling_fit(&ImpactSetup::rubber(cpr, align, Mode::Modern), speeds) {
            Ok((fit, runs)) => {
                for (v, r) in speeds.iter().zip(&runs) {
                    let h = lattice_reference(&RUBBER, *v).expect("valid speed");
                    s.push_str(&format!(
                        "| {} | {v} | {} | {} | {} | {:.4} |\n",
                        align.word(),
                        pct(r.contact_time, h.contact_duration),
                        pct(r.peak_force, h.peak_force),
                        pct(r.approach, h.largest_approach),
                        r.restitution
                    ));
                }
                fits.push_str(&format!(
                    "| {} | {:.4} | {:.4} | {:.4} |\n",
                    align.word(),
                    fit.contact_time,
                    fit.peak_force,
                    fit.approach
                ));
            }
            Err(e) => fits.push_str(&format!("| {} | {e} | | |\n", align.word())),
        }
    }
    s.push_str(
        "\n| centre on | t_c exponent | F_max exponent | δ_max exponent |\n|---|---|---|---|\n",
    );
    s.push_str(&fits);
    s
}

/// Speeds of the scaling fit: v = 0.5 … 2 m/s, evenly in ln v.
pub const SCALING_SPEEDS: [Real; 5] = [
    0.5,
    std::f64::consts::FRAC_1_SQRT_2,
    1.0,
    std::f64::consts::SQRT_2,
    2.0,
];

// ---------------------------------------------------------------------------------------------
// f32 against f64.

/// Timing and error of the spring-lattice step in f32 and f64 (see [`lattice_kernel_study`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelStudy {
    /// Particles of the lattice.
    pub particles: usize,
    /// Springs of the lattice.
    pub springs: usize,
    /// Steps run.
    pub steps: usize,
    /// Milliseconds per step in f64.
    pub f64_ms_per_step: f64,
    /// Milliseconds per step in f32.
    pub f32_ms_per_step: f64,
    /// Largest |x_f32 − x_f64| over the largest displacement |x_f64 − x_0| after the steps.
    pub f32_relative_error: f64,
}

/// A lattice in the harness's own layout: per particle, its (neighbour, spring) pairs.
struct KernelLattice {
    start: Vec<usize>,
    pairs: Vec<(u32, u32)>,
    stiffness: Vec<f64>,
    rest: Vec<f64>,
    inv_mass: Vec<f64>,
}

impl KernelLattice {
    fn new(body: &Body) -> Self {
        let n = body.particle_count();
        let mut start = Vec::with_capacity(n + 1);
        let mut pairs = Vec::new();
        start.push(0);
        for i in 0..n {
            for &sp in body.spring_table.of(i as u32) {
                let [a, b] = body.springs.ends[sp as usize];
                let j = if a as usize == i { b } else { a };
                pairs.push((j, sp));
            }
            start.push(pairs.len());
        }
        Self {
            start,
            pairs,
            stiffness: body.springs.stiffness.clone(),
            rest: body.springs.rest_length.clone(),
            inv_mass: body.particles.mass.iter().map(|m| 1.0 / m).collect(),
        }
    }
}

/// One precision's velocity-Verlet spring lattice (the same loop as acme-sim's gathered spring
/// forces, serial), returning the final positions in f64 and the seconds of the stepping.
macro_rules! lattice_kernel {
    ($name:ident, $t:ty, $v:ty) => {
        fn $name(
            lat: &KernelLattice,
            x0: &[Vector],
            v0: &[Vector],
            dt: f64,
            steps: usize,
        ) -> (Vec<Vector>, f64) {
            let conv = |p: &Vector| <$v>::new(p.x as $t, p.y as $t, p.z as $t);
            let mut x: Vec<$v> = x0.iter().map(conv).collect();
            let mut v: Vec<$v> = v0.iter().map(conv).collect();
            let k: Vec<$t> = lat.stiffness.iter().map(|&s| s as $t).collect();
            let rest: Vec<$t> = lat.rest.iter().map(|&s| s as $t).collect();
            let inv_m: Vec<$t> = lat.inv_mass.iter().map(|&s| s as $t).collect();
            let mut a: Vec<$v> = vec![<$v>::ZERO; x.len()];
            let accel = |x: &[$v], a: &mut [$v]| {
                for (i, ai) in a.iter_mut().enumerate() {
                    let xi = x[i];
                    let mut f = <$v>::ZERO;
                    for &(j, sp) in &lat.pairs[lat.start[i]..lat.start[i + 1]] {
                        let d = x[j as usize] - xi;
                        let len = d.length();
                        if len > 0.0 {
                            let sp = sp as usize;
                            f += d * (k[sp] * (len - rest[sp]) / len);
                        }
                    }
                    *ai = f * inv_m[i];
                }
            };
            accel(&x, &mut a);
            let h = dt as $t;
            let started = Instant::now();
            for _ in 0..steps {
                for ((xi, vi), ai) in x.iter_mut().zip(v.iter_mut()).zip(&a) {
                    *vi += *ai * (0.5 * h);
                    *xi += *vi * h;
                }
                accel(&x, &mut a);
                for (vi, ai) in v.iter_mut().zip(&a) {
                    *vi += *ai * (0.5 * h);
                }
            }
            let secs = started.elapsed().as_secs_f64();
            let out = x
                .iter()
                .map(|p| Vector::new(f64::from(p.x), f64::from(p.y), f64::from(p.z)))
                .collect();
            (out, secs)
        }
    };
}

lattice_kernel!(kernel_f64, f64, glam::DVec3);
lattice_kernel!(kernel_f32, f32, glam::Vec3);

/// Runs one sphere's 6+12 lattice (`material`, `cells_per_radius`, site alignment, centred at
/// `centre`) for `steps` steps of 0.5 × its stability bound in f32 and in f64, from a rigid
/// velocity of 0.5 m/s along x plus a breathing motion of 1 % strain rate per R/c0, and compares
/// time and final positions. The kernel is serial in both precisions (acme-sim's spring pass
/// uses rayon above 4096 particles).
///
/// # Errors
/// As the body build; [`ValidateError::InvalidParameter`] for zero steps.
pub fn lattice_kernel_study(
    material: &ElasticSphere,
    cells_per_radius: usize,
    centre: Vector,
    steps: usize,
) -> Fallible<KernelStudy> {
    if steps == 0 {
        return Err(ValidateError::InvalidParameter {
            field: "steps",
            reason: "must be at least 1".into(),
        });
    }
    let setup = ImpactSetup {
        material: *material,
        ..ImpactSetup::rubber(cells_per_radius, Align::Site, Mode::Modern)
    };
    let body = sphere_body(&setup, centre, "ball")?;
    let c0 = (material.young_modulus / material.density).sqrt();
    let rate = 0.01 * c0 / material.radius;
    let x0 = body.particles.position.clone();
    let v0: Vec<Vector> = x0
        .iter()
        .map(|x| Vector::new(0.5, 0.0, 0.0) + (*x - centre) * rate)
        .collect();
    let lattice = KernelLattice::new(&body);
    let springs = body.spring_count();
    let particles = body.particle_count();
    let mut scene = Scene::with_extents(
        Dim::Three,
        (
            centre - Vector::splat(2.0 * material.radius),
            centre + Vector::splat(2.0 * material.radius),
        ),
    )?;
    scene.insert(body)?;
    let sim = Simulation::new(scene, SimConfig::modern())?;
    let dt = 0.5 * sim.stability_bound();
    let (x64, t64) = kernel_f64(&lattice, &x0, &v0, dt, steps);
    let (x32, t32) = kernel_f32(&lattice, &x0, &v0, dt, steps);
    let moved = x64
        .iter()
        .zip(&x0)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, Real::max);
    let err = x64
        .iter()
        .zip(&x32)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, Real::max);
    Ok(KernelStudy {
        particles,
        springs,
        steps,
        f64_ms_per_step: 1e3 * t64 / steps as f64,
        f32_ms_per_step: 1e3 * t32 / steps as f64,
        f32_relative_error: err / moved,
    })
}

/// The precision study (markdown): the Hertz quantities with the particle state in f64 and
/// stored in f32, for the rubber case at the origin and 1 m from it and the steel case 1 m from
/// it (references with the lattice's ν = 1/4), plus the lattice kernel's time per step.
#[must_use]
pub fn precision_table(size: Size) -> String {
    let cpr = cells_per_radius(size);
    let far = Vector::new(1.0, 0.0, 0.0);
    let scenes = [
        ("rubber, at the origin", RUBBER, Vector::ZERO),
        ("rubber, 1 m from the origin", RUBBER, far),
        ("steel, at the origin", STEEL, Vector::ZERO),
        ("steel, 1 m from the origin", STEEL, far),
    ];
    let mut s = format!(
        "{cpr} cells per radius, site alignment, modern contact, elastic, v = 1 m/s; errors \
         against Hertz with ν = 1/4.\n\n\
         | scene | state | t_c | F_max | δ_max | e | steps | wall (s) |\n|---|---|---|---|---|---|---|---|\n"
    );
    for (name, material, offset) in scenes {
        let hertz = lattice_reference(&material, 1.0).expect("valid material");
        for precision in [StatePrecision::F64, StatePrecision::F32Storage] {
            let setup = ImpactSetup {
                material,
                offset,
                precision,
                ..ImpactSetup::rubber(cpr, Align::Site, Mode::Modern)
                    .with_damping(ContactDamping::None)
            };
            let word = match precision {
                StatePrecision::F64 => "f64",
                StatePrecision::F32Storage => "f32 storage",
            };
            match run_impact(&setup) {
                Ok(r) => s.push_str(&format!(
                    "| {name} | {word} | {} | {} | {} | {:.4} | {} | {:.1} |\n",
                    pct(r.contact_time, hertz.contact_duration),
                    pct(r.peak_force, hertz.peak_force),
                    pct(r.approach, hertz.largest_approach),
                    r.restitution,
                    r.steps,
                    r.wall_seconds
                )),
                Err(e) => s.push_str(&format!("| {name} | {word} | {e} | | | | | |\n")),
            }
        }
    }
    s.push_str(
        "\nSpring-lattice step alone (one sphere, serial velocity Verlet, same loop in both \
         precisions):\n\n\
         | scene | particles | springs | steps | f64 ms/step | f32 ms/step | f32 max error / max displacement |\n\
         |---|---|---|---|---|---|---|\n",
    );
    let steps = match size {
        Size::Full => 200,
        Size::Fast => 20,
    };
    for (name, material, offset) in scenes {
        match lattice_kernel_study(&material, cpr, offset, steps) {
            Ok(k) => s.push_str(&format!(
                "| {name} | {} | {} | {} | {:.2} | {:.2} | {:.1e} |\n",
                k.particles,
                k.springs,
                k.steps,
                k.f64_ms_per_step,
                k.f32_ms_per_step,
                k.f32_relative_error
            )),
            Err(e) => s.push_str(&format!("| {name} | {e} | | | | | |\n")),
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alignment_sets_the_parity() {
        assert_eq!(Align::Site.cells_across(20), 41);
        assert_eq!(Align::Corner.cells_across(20), 40);
    }

    #[test]
    fn bad_setup_is_named() {
        let mut s = ImpactSetup::rubber(8, Align::Site, Mode::Modern);
        s.speed = -1.0;
        match run_impact(&s) {
            Err(ValidateError::InvalidParameter { field, .. }) => assert_eq!(field, "speed"),
            other => panic!("{other:?}"),
        }
        s.speed = 1.0;
        s.cells_per_radius = 1;
        assert!(matches!(
            run_impact(&s),
            Err(ValidateError::InvalidParameter {
                field: "cells_per_radius",
                ..
            })
        ));
    }
}
