//! Dynamic cases (VALIDATION.md §3, §6, §7B): the wave speed of a chain and of a bar, two bars
//! end-on, the stability bound, energy under velocity Verlet and under the thesis's update, and
//! momentum through an off-centre impact.
//!
//! Every case runs [`acme_sim::Simulation`] on the rubber-like material of VALIDATION.md §1.2
//! (E = 10 MPa, ρ = 1100 kg/m³, so `c0 = √(E/ρ) = 95.35 m/s`). A case that cannot run (an error
//! from the simulation) is reported as a FAIL line whose note carries the error.

use std::f64::consts::PI;

use acme_core::statics::CgOptions;
use acme_core::{Body, Dim, LatticeOptions, Material, Mode, Real, Scene, Vector};
use acme_shape::{CellGrid, CellState, RasterOptions, Solid, Sphere};
use acme_sim::{ContactModel, Event, Integrator, SimConfig, SimError, Simulation, TimestepRule};

use crate::statics::uniaxial_stress;
use crate::{CaseResult, Check, Fallible, Size};

/// Young's modulus of the cases (Pa), VALIDATION.md §1.2.
pub const YOUNG: Real = 10e6;
/// Density of the cases (kg/m³), VALIDATION.md §1.2.
pub const DENSITY: Real = 1100.0;

/// The bar speed `c0 = √(E/ρ)` of the cases' material (m/s).
#[must_use]
pub fn bar_speed() -> Real {
    (YOUNG / DENSITY).sqrt()
}

/// The cases' material with restitution `e`.
pub(crate) fn rubber(e: Real) -> Fallible<Material> {
    Ok(Material::builder("rubber")
        .density(DENSITY)
        .young_modulus(YOUNG)
        .restitution(e)
        .build()?)
}

/// A completely filled box of `cells` cells of size `l` whose lower corner is `corner`.
pub(crate) fn block(
    name: &str,
    cells: [usize; 3],
    l: Real,
    corner: Vector,
    options: LatticeOptions,
    material: &Material,
) -> Fallible<Body> {
    block_in(Dim::Three, name, cells, l, corner, options, material)
}

/// [`block`] in `dim` (2D: `cells[2]` is ignored, the plate is one cell thick).
pub(crate) fn block_in(
    dim: Dim,
    name: &str,
    cells: [usize; 3],
    l: Real,
    corner: Vector,
    options: LatticeOptions,
    material: &Material,
) -> Fallible<Body> {
    let mut grid = CellGrid::new(dim, corner, l, cells);
    let dims = grid.dims;
    for n in 0..grid.len() {
        let c = grid.coords(n);
        let boundary = (0..dim.count()).any(|a| c[a] == 0 || c[a] + 1 == dims[a]);
        grid.states[n] = if boundary {
            CellState::Peripheral
        } else {
            CellState::Interior
        };
    }
    let mut body = Body::from_grid(&grid, material, &options)?;
    body.name = name.into();
    Ok(body)
}

/// A scene box from `lo` to `hi`, of the bodies' dimension.
pub(crate) fn scene(lo: Vector, hi: Vector, bodies: Vec<Body>) -> Fallible<Scene> {
    let dim = bodies.first().map_or(Dim::Three, |b| b.dim);
    let mut s = Scene::with_extents(dim, (lo, hi))?;
    for b in bodies {
        s.insert(b)?;
    }
    Ok(s)
}

/// Runs a case body; an error becomes one FAIL line naming it.
pub(crate) fn guard(
    case: &str,
    mode: Mode,
    run: impl FnOnce() -> Fallible<Vec<CaseResult>>,
) -> Vec<CaseResult> {
    run().unwrap_or_else(|e| {
        vec![
            CaseResult::new(case, mode, Real::NAN, Real::NAN, Check::Relative(0.0))
                .with_note(format!("did not run: {e}")),
        ]
    })
}

/// A deterministic uniform generator in [0, 1) (64-bit LCG, Knuth's constants), so that every
/// run of a case is the same.
pub(crate) struct Lcg(u64);

impl Lcg {
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub(crate) fn next(&mut self) -> Real {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as Real / (1u64 << 53) as Real
    }

    /// A vector with components in [−1, 1).
    pub(crate) fn vector(&mut self) -> Vector {
        Vector::new(
            2.0 * self.next() - 1.0,
            2.0 * self.next() - 1.0,
            2.0 * self.next() - 1.0,
        )
    }
}

/// Least-squares slope of `y` against `x`.
pub(crate) fn slope(x: &[Real], y: &[Real]) -> Real {
    let n = x.len() as Real;
    let (mx, my) = (x.iter().sum::<Real>() / n, y.iter().sum::<Real>() / n);
    let sxy: Real = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: Real = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// The time at which a sampled signal first crosses `level` going up (`rising`) or down,
/// interpolated linearly between samples.
fn crossing(t: &[Real], y: &[Real], level: Real, rising: bool) -> Option<Real> {
    (1..t.len()).find_map(|i| {
        let (a, b) = (y[i - 1] - level, y[i] - level);
        let hit = if rising {
            a < 0.0 && b >= 0.0
        } else {
            a > 0.0 && b <= 0.0
        };
        hit.then(|| t[i - 1] + (t[i] - t[i - 1]) * a / (a - b))
    })
}

/// Every time a sampled signal crosses zero going up (`rising`) or down, interpolated.
fn crossings(t: &[Real], y: &[Real], rising: bool) -> Vec<Real> {
    (1..t.len())
        .filter_map(|i| {
            let (a, b) = (y[i - 1], y[i]);
            let hit = if rising {
                a < 0.0 && b >= 0.0
            } else {
                a > 0.0 && b <= 0.0
            };
            hit.then(|| t[i - 1] + (t[i] - t[i - 1]) * a / (a - b))
        })
        .collect()
}

/// Every case of this group and, at Full size, the bars' convergence table (markdown).
#[must_use]
pub fn cases(size: Size) -> (Vec<CaseResult>, Vec<String>) {
    let mut out = Vec::new();
    out.extend(chain_wave_speed(size));
    out.extend(bars_contact_time(size));
    out.extend(stability_bound(size));
    out.extend(energy_verlet(size));
    out.extend(energy_classic_growth(size));
    out.extend(momentum_impact(size));
    let tables = match size {
        Size::Fast => Vec::new(),
        Size::Full => vec![bars_table(&[25, 50, 100, 200, 400])],
    };
    (out, tables)
}

// ---------------------------------------------------------------------------------------------
// chain-wave-speed

/// `chain-wave-speed` (VALIDATION.md §3 test 1): a Gaussian displacement pulse (σ = 8 l,
/// right-going) runs along a chain of 200 particles; the front speed is the distance between
/// two probe planes over the difference of the times at which the pulse's leading half-maximum
/// reaches them (interpolated between steps). Reference `c0 = √(E/ρ)`, ±1 %.
///
/// - classic: a 1×1×200 block of the thesis's lattice (axis springs, k = E·l) with the
///   thesis's update, at a fixed step of 0.1 × 2/ω_max;
/// - modern: a 200×1 strip of the 2D modern lattice (its surface correction makes the one-row
///   strip exactly k = E·l), velocity Verlet, the modern timestep rule;
/// - `chain-wave-speed-bar`, modern: a square bar of the default 3D lattice (6 + 12,
///   surface-corrected; 6×6×200, Fast 4×4×120) against `c0`, 1 % (it fails: the bar's static
///   modulus E_eff is below E);
/// - `chain-wave-speed-bar-static`: the same speed against `√(E_eff/ρ)` with the bar's
///   measured static modulus, 1 % (the dynamics consistent with the statics).
#[must_use]
pub fn chain_wave_speed(size: Size) -> Vec<CaseResult> {
    let mut out = guard("chain-wave-speed", Mode::Classic, || {
        // The thesis's displacement rule picks an unstable step for a nearly resting chain
        // (VALIDATION.md §6), and its update gains energy in the highest modes: a small fixed
        // step keeps both away from the wave.
        let run = pulse_speed(
            Dim::Three,
            [200, 1, 1],
            LatticeOptions::classic(),
            SimConfig::classic(),
            0.1,
        )?;
        Ok(vec![
            CaseResult::new(
                "chain-wave-speed",
                Mode::Classic,
                run.speed,
                bar_speed(),
                Check::Relative(0.01),
            )
            .with_note(format!(
                "1×1×200 chain of axis springs (k = E·l), {}",
                run.note
            )),
        ])
    });
    out.extend(guard("chain-wave-speed", Mode::Modern, || {
        let run = pulse_speed(
            Dim::Two,
            [200, 1, 1],
            LatticeOptions::modern(),
            block_config(Mode::Modern),
            0.0,
        )?;
        Ok(vec![
            CaseResult::new(
                "chain-wave-speed",
                Mode::Modern,
                run.speed,
                bar_speed(),
                Check::Relative(0.01),
            )
            .with_note(format!("200×1 strip of the 2D 4 + 4 lattice, {}", run.note)),
        ])
    }));
    out.extend(chain_wave_speed_bar(size));
    out
}

/// `chain-wave-speed-bar` and `chain-wave-speed-bar-static` (see [`chain_wave_speed`]).
#[must_use]
pub fn chain_wave_speed_bar(size: Size) -> Vec<CaseResult> {
    let (bar_n, bar_section) = match size {
        Size::Fast => (120, 4),
        Size::Full => (200, 6),
    };
    guard("chain-wave-speed-bar", Mode::Modern, || {
        let cells = [bar_n, bar_section, bar_section];
        let run = pulse_speed(
            Dim::Three,
            cells,
            LatticeOptions::modern(),
            block_config(Mode::Modern),
            0.0,
        )?;
        let e_eff = bar_modulus(cells)?;
        let c_eff = (e_eff / DENSITY).sqrt();
        Ok(vec![
            CaseResult::new(
                "chain-wave-speed-bar",
                Mode::Modern,
                run.speed,
                bar_speed(),
                Check::Relative(0.01),
            )
            .with_note(format!(
                "{bar_section}×{bar_section}×{bar_n} bar, 6 + 12 surface-corrected, {}, against \
                 √(E/ρ): the bar is soft, static E_eff/E = {:.4} (the surface correction leaves \
                 thin bars soft: 4×4 0.966, 10×10 0.988, 16×16 0.993), so √(E_eff/ρ) = {:.2} m/s",
                run.note,
                e_eff / YOUNG,
                c_eff
            )),
            CaseResult::new(
                "chain-wave-speed-bar-static",
                Mode::Modern,
                run.speed,
                c_eff,
                Check::Relative(0.01),
            )
            .with_note(format!(
                "the same pulse against √(E_eff/ρ) with E_eff = {:.4}·E this bar's static \
                 modulus (uniaxial stress, acme_core::statics): a long wave in a thin bar runs \
                 at its static bar speed (Pochhammer's long-wave limit); a consistency check \
                 of the dynamics with the statics, not the √(E/ρ) case",
                e_eff / YOUNG
            )),
        ])
    })
}

/// Static Young's modulus (Pa) of a surface-corrected 6 + 12 bar of `cells` (uniaxial stress
/// along x, acme_core::statics conventions).
///
/// # Errors
/// Errors of the body builder or of the static solve.
pub fn bar_modulus(cells: [usize; 3]) -> Fallible<Real> {
    let body = block(
        "bar",
        cells,
        1e-3,
        Vector::ZERO,
        LatticeOptions::modern(),
        &rubber(1.0)?,
    )?;
    let m = uniaxial_stress(&body, 1e-3, &CgOptions::default())?;
    Ok(m.young_modulus)
}

/// What [`pulse_speed`] measured.
struct Pulse {
    speed: Real,
    note: String,
}

/// Front speed of a right-going Gaussian pulse along x in an `n × section × section` block.
/// `fixed_fraction` > 0 fixes the step at that fraction of the stability bound.
fn pulse_speed(
    dim: Dim,
    cells: [usize; 3],
    options: LatticeOptions,
    mut config: SimConfig,
    fixed_fraction: Real,
) -> Fallible<Pulse> {
    let l = 1e-3;
    let n = cells[0];
    let c0 = bar_speed();
    let sigma = 8.0 * l;
    let amplitude = 1e-3 * l;
    let length = n as Real * l;
    let x0 = 0.2 * length;
    let mut body = block_in(dim, "chain", cells, l, Vector::ZERO, options, &rubber(1.0)?)?;
    for p in 0..body.particle_count() {
        let x = body.reference_position(p).x - x0;
        let g = (-0.5 * x * x / (sigma * sigma)).exp();
        body.particles.position[p].x += amplitude * g;
        // u(x − c0 t): v = −c0 u'.
        body.particles.velocity[p].x = c0 * amplitude * x / (sigma * sigma) * g;
    }
    let probes = [(0.45 * length / l) as i32, (0.8 * length / l) as i32];
    let members: Vec<Vec<usize>> = probes
        .iter()
        .map(|&s| {
            (0..body.particle_count())
                .filter(|&p| body.particles.site[p][0] == s)
                .collect()
        })
        .collect();
    let probe_x: Vec<Real> = members
        .iter()
        .map(|m| body.reference_position(m[0]).x)
        .collect();
    let extent = Vector::new(length, cells[1] as Real * l, cells[2] as Real * l);
    let scene = scene(-extent, 2.0 * extent, vec![body])?;
    if fixed_fraction > 0.0 {
        // Any finite step passes `new`; the real one is set from the bound below.
        config.timestep = TimestepRule::FixedUnchecked(1.0);
    }
    let mut sim = Simulation::new(scene, config.clone())?;
    let mut dt_note = String::from("the mode's timestep rule");
    if fixed_fraction > 0.0 {
        let bound = sim.stability_bound();
        let mut c = config;
        c.timestep = TimestepRule::Fixed(fixed_fraction * bound);
        let scene = sim.scene().clone();
        sim = Simulation::new(scene, c)?;
        dt_note = format!("fixed step {fixed_fraction} × 2/ω_max");
    }
    let handle = sim.scene().bodies().handles()[0];
    let t_end = (probe_x[1] - x0 + 3.0 * sigma) / c0;
    let (mut t, mut u1, mut u2) = (vec![0.0], vec![0.0], vec![0.0]);
    while sim.time() < t_end {
        sim.step()?;
        let b = sim.scene().get(handle).ok_or("body vanished")?;
        let mean_u = |m: &[usize]| {
            m.iter()
                .map(|&p| b.particles.position[p].x - b.reference_position(p).x)
                .sum::<Real>()
                / m.len() as Real
        };
        t.push(sim.time());
        u1.push(mean_u(&members[0]));
        u2.push(mean_u(&members[1]));
    }
    let half = 0.5 * amplitude;
    let t1 = crossing(&t, &u1, half, true).ok_or("the pulse never reached the first probe")?;
    let t2 = crossing(&t, &u2, half, true).ok_or("the pulse never reached the second probe")?;
    Ok(Pulse {
        speed: (probe_x[1] - probe_x[0]) / (t2 - t1),
        note: format!(
            "σ = 8 l, probes at {} and {} l, {dt_note}, {} steps",
            probes[0],
            probes[1],
            sim.steps()
        ),
    })
}

// ---------------------------------------------------------------------------------------------
// bars-contact-time

/// How two bars end-on meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BarsJoint {
    /// Classic bumper springs between the end particles (`k_new = k/2` for two equal
    /// chains, `d_t = l`).
    Bumper,
    /// The embedded-surface contact: each bar carries its box's faces as patches (one per
    /// cell face, half a cell beyond the outer particles); traction `κ·overlap`,
    /// `κ = β·E/l` per bar in series, so a 1×1 chain meets through `κ·l² = β·E·l/2`: β = 2
    /// makes the joint one lattice spring.
    Surface {
        /// β of [`ContactModel::Surface`].
        beta: Real,
    },
}

/// Two equal bars (L = 0.1 m each, 1 m/s relative, e = 1) end-on: the lattice, the joint and
/// the resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BarsSetup {
    /// Cells along each bar, L/l.
    pub cells: usize,
    /// Cells across (1: a single row of particles).
    pub section: usize,
    /// The bars' lattice.
    pub lattice: LatticeOptions,
    /// How they meet.
    pub joint: BarsJoint,
    /// A fixed step of this fraction of a grid transit `l/c0` (ω·dt for the chain), or the
    /// modern step rule (`None`).
    pub step: Option<Real>,
}

impl BarsSetup {
    /// Two 1×1×`cells` chains of the thesis's lattice (axis springs, k = E·l, whose
    /// long-wavelength speed is exactly `√(E/ρ)`), meeting through `joint`.
    #[must_use]
    pub fn chain(cells: usize, joint: BarsJoint) -> Self {
        Self {
            cells,
            section: 1,
            lattice: LatticeOptions {
                mode: Mode::Modern,
                ..LatticeOptions::classic()
            },
            joint,
            step: None,
        }
    }
}

/// The joint of the runner's case: the embedded surface at β = 2, as stiff as the chain.
pub const BARS_JOINT: BarsJoint = BarsJoint::Surface { beta: 2.0 };

/// The fixed step (fraction of l/c0) of the lattice-exact bars lines: small enough that
/// velocity Verlet's O(dt²) error (measured: a quarter per halving) is a few hundredths of a
/// transit.
pub const BARS_EXACT_STEP: Real = 0.05;

/// `bars-contact-time` (VALIDATION.md §3 test 2, §7B): two equal bars of the thesis's lattice
/// (1×1×N axis-spring chains, L = 0.1 m, N = L/l = 50) meet end-on at 1 m/s through the
/// embedded-surface contact at β = 2 ([`BARS_JOINT`]), velocity Verlet and the modern timestep
/// rule. β = 2 is not fitted: the material between the two end particles is half a cell of
/// each bar, stiffness `2E·A/l` each, `E·A/l = E·l` in series, which is what β = 2 gives
/// (`κ·A = β·E·l/2`); the joined bars are then one uniform chain. Contact lasts from the end
/// faces' first touch to their last separation (crossings interpolated between steps).
/// Lines:
/// - `bars-contact-time`: Saint-Venant `t_c = 2L/c0 = 2.098 ms`, `c0 = √(E/ρ)`, which is the
///   chain's own long-wavelength speed (k = E·l, m = ρ·l³); tolerance exactly one grid transit
///   `l/c0` (20.98 µs at L/l = 50);
/// - `bars-restitution`: the velocities exchange, `e = 1 ± 0.01` (centres of mass after
///   separation);
/// - `bars-contact-time-lattice`, `bars-restitution-lattice`: the same chains at a fixed step
///   of [`BARS_EXACT_STEP`]·l/c0 against the exact solution of the uniform chain
///   ([`chain_impact_exact`]), ±0.05 transits and ±1e-3: the simulation against the lattice's
///   own answer, which separates the contact and the integrator from the lattice's
///   dispersion.
#[must_use]
pub fn bars_contact_time(size: Size) -> Vec<CaseResult> {
    let _ = size;
    let n = 50;
    let mut out = guard("bars-contact-time", Mode::Modern, || {
        let run = bars_run_with(BarsSetup::chain(n, BARS_JOINT))?;
        let bumper = bars_run_with(BarsSetup::chain(n, BarsJoint::Bumper))?;
        let (exact_tc, exact_e) = chain_impact_exact(n);
        Ok(vec![
            CaseResult::new(
                "bars-contact-time",
                Mode::Modern,
                run.contact_time,
                run.reference,
                Check::Absolute(run.transit),
            )
            .with_note(format!(
                "2L/c0, L/l = {n}, axis-stencil chains, {}, Verlet, modern step rule; tol = l/c0; \
                 excess {:+.3} transits ({} steps). The uniform chain's exact excess is {:+.3} \
                 (lattice dispersion: the tension front's Airy \
                 tail, → 0.258·N^(1/3); 0.9–1.25 transits for L/l = 50–100, so this passes \
                 at the edge: L/l = 55 gives 1.04, docs table); bumper joint (k/2): {:+.3}",
                joint_name(BARS_JOINT),
                (run.contact_time - run.reference) / run.transit,
                run.steps,
                exact_tc - 2.0 * n as Real,
                (bumper.contact_time - bumper.reference) / bumper.transit,
            )),
            CaseResult::new(
                "bars-restitution",
                Mode::Modern,
                run.restitution,
                1.0,
                Check::Absolute(0.01),
            )
            .with_note(format!(
                "velocities exchange: e from the centres of mass after separation. The uniform \
                 chain's exact e at L/l = {n} is {exact_e:.5} (energy left in the dispersed \
                 wave, 1 − e ≈ 0.28·N^(−2/3)), so the lattice itself misses ±0.01 below L/l ≈ \
                 150; bumper joint (k/2, which filters the high modes but adds 0.93 transits): \
                 {:.5}",
                bumper.restitution
            )),
        ])
    });
    out.extend(guard("bars-contact-time-lattice", Mode::Modern, || {
        let mut setup = BarsSetup::chain(n, BARS_JOINT);
        setup.step = Some(BARS_EXACT_STEP);
        let run = bars_run_with(setup)?;
        let (exact_tc, exact_e) = chain_impact_exact(n);
        Ok(vec![
            CaseResult::new(
                "bars-contact-time-lattice",
                Mode::Modern,
                run.contact_time / run.transit,
                exact_tc,
                Check::Absolute(0.05),
            )
            .with_note(format!(
                "t_c in transits l/c0, L/l = {n}, {}, fixed step {BARS_EXACT_STEP}·l/c0, \
                 against the exact uniform chain (Schrödinger's Bessel solution with images)",
                joint_name(BARS_JOINT)
            )),
            CaseResult::new(
                "bars-restitution-lattice",
                Mode::Modern,
                run.restitution,
                exact_e,
                Check::Absolute(1e-3),
            )
            .with_note("e of the same run against the exact uniform chain's"),
        ])
    }));
    out
}

fn joint_name(joint: BarsJoint) -> String {
    match joint {
        BarsJoint::Bumper => "bumper contact (k/2, d_t = l)".into(),
        BarsJoint::Surface { beta } => format!("embedded-surface contact β = {beta}"),
    }
}

/// The bars' contact time and restitution over L/l (markdown): both joints against
/// Saint-Venant and the exact uniform chain, then square 3D bars of the default lattice.
#[must_use]
pub fn bars_table(cells: &[usize]) -> String {
    let mut t = String::from(
        "### Two bars end-on: convergence (VALIDATION.md §3 test 2)\n\n\
         L = 0.1 m each, E = 10 MPa, ρ = 1100 kg/m³, 1 m/s, 1×1×N axis-spring chains, velocity \
         Verlet, modern step rule. Saint-Venant: t_c = 2L/c0 = 2.098 ms, e = 1. Excess = \
         (t_c − 2L/c0)/(l/c0), in grid transits (the case's tolerance is 1). Exact chain: the \
         uniform chain of 2N masses whose middle spring acts in compression only (the β = 2 \
         joint), solved with Schrödinger's Bessel functions (`chain_impact_exact`, no time \
         step). Its excess is the chain's dispersion: the reflected tension front is an Airy \
         front of width ∝ N^(1/3), and the joint lets go where ∫_w^∞ Ai = ½ (w = −0.4096), \
         so the excess tends to 0.258·N^(1/3) (exact: 0.244–0.270 × N^(1/3) from N = 50 to \
         3200, the spread from J_0's tail) and 1 − e ≈ 0.28·N^(−2/3). The bumper (k/2) adds \
         0.93 transits to it. A much stiffer joint (β = 10) makes the end particles chatter \
         (touches: separate contacts within the impact; the time actually in contact is 4–5 \
         transits short) while its first-touch-to-last-separation span stays near 2L/c0, and \
         keeps less of the energy (lower e). The simulation converges to the exact chain as \
         O(dt²) (0.994 vs 0.979 transits at ω·dt = 0.05, L/l = 50); the modern step rule \
         (ω·dt ≤ 0.5) moves it by −0.3 to +0.15 transit. Between L/l = 50 and 100 the β = 2 \
         excess rings between 0.9 and 1.25 transits (simulated: 55 → 1.04, 60 → 0.94, 70 → \
         1.09, 80 → 0.96, 90 → 1.19; exact chain 1.13, 1.09, 0.94, 1.25, 1.14): the case's \
         pass at L/l = 50 is at the edge of what the lattice gives.\n\n\
         | L/l | bumper (k/2) excess | bumper e | surface β = 2 excess | β = 2 e | β = 10 \
         excess | β = 10 e | β = 10 touches | exact chain excess | exact e |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    let cell = |r: &Fallible<BarsRun>| match r {
        Ok(r) => format!(
            "{:+.3} | {:.5}",
            (r.contact_time - r.reference) / r.transit,
            r.restitution
        ),
        Err(e) => format!("failed: {e} | "),
    };
    for &n in cells {
        let bumper = bars_run_with(BarsSetup::chain(n, BarsJoint::Bumper));
        let surface = bars_run_with(BarsSetup::chain(n, BARS_JOINT));
        let stiff = bars_run_with(BarsSetup::chain(n, BarsJoint::Surface { beta: 10.0 }));
        let touches = stiff.as_ref().map_or(0, |r| r.episodes);
        let (tc, e) = chain_impact_exact(n);
        t.push_str(&format!(
            "| {n} | {} | {} | {} | {touches} | {:+.3} | {e:.5} |\n",
            cell(&bumper),
            cell(&surface),
            cell(&stiff),
            tc - 2.0 * n as Real
        ));
    }
    t.push_str(
        "\nSquare bars of the default 3D lattice (6 + 12, surface-corrected), the same \
         surface contact (patches on the box faces), modern step rule. E_bar: the bar's \
         static modulus (uniaxial stress); 2L/c_bar uses c_bar = √(E_bar/ρ). Lateral modes \
         (Poisson's ratio 1/4, the section a few cells across) lengthen the contact by several \
         transits: the 1D chain above is the case's lattice.\n\n\
         | section | L/l | E_bar/E | t_c (ms) | excess vs 2L/c0 | excess vs 2L/c_bar | e |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for (section, n) in [(4, 50), (6, 50), (6, 100)] {
        let run = bars_run_with(BarsSetup {
            cells: n,
            section,
            lattice: LatticeOptions::modern(),
            joint: BARS_JOINT,
            step: None,
        });
        let e_bar = bar_modulus([n, section, section]);
        match (run, e_bar) {
            (Ok(r), Ok(eb)) => {
                let ratio = eb / YOUNG;
                let t_bar = r.reference / ratio.sqrt();
                t.push_str(&format!(
                    "| {section}×{section} | {n} | {ratio:.4} | {:.4} | {:+.3} | {:+.3} | {:.5} |\n",
                    r.contact_time * 1e3,
                    (r.contact_time - r.reference) / r.transit,
                    (r.contact_time - t_bar) / r.transit,
                    r.restitution
                ));
            }
            (r, eb) => t.push_str(&format!(
                "| {section}×{section} | {n} | failed: {:?} {:?} | | | | |\n",
                r.err().map(|e| e.to_string()),
                eb.err().map(|e| e.to_string())
            )),
        }
    }
    t
}

/// What one run of two bars end-on gives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BarsRun {
    /// Measured contact duration (s): from the end faces' first touch to their last
    /// separation (their signed gap crossing zero, interpolated between steps).
    pub contact_time: Real,
    /// Sum of the lengths of the steps that ended with a nonzero contact force (s): the
    /// step-resolved time in contact, a check on `contact_time` (shorter when the ends chatter).
    pub force_time: Real,
    /// Saint-Venant's 2L/c0 (s), `c0 = √(E/ρ)`.
    pub reference: Real,
    /// One grid transit l/c0 (s).
    pub transit: Real,
    /// Relative speed after over before.
    pub restitution: Real,
    /// Largest total contact force (N).
    pub peak_force: Real,
    /// Separate touches within the impact (1 without chatter).
    pub episodes: usize,
    /// Steps run.
    pub steps: u64,
}

/// Two 1×1×`n` chains with bumper contact; see [`bars_run_with`].
///
/// # Errors
/// As [`bars_run_with`].
pub fn bars_run(n: usize) -> Fallible<BarsRun> {
    bars_run_with(BarsSetup::chain(n, BarsJoint::Bumper))
}

/// The faces of a box of cells (one patch per cell face), outward normals: the exact surface
/// of a block built by [`block`].
fn box_patches(cells: [usize; 3], l: Real, corner: Vector) -> Vec<acme_shape::SurfacePatch> {
    let mut out = Vec::new();
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for side in [0.0, 1.0] {
            let mut normal = Vector::ZERO;
            normal[axis] = 2.0 * side - 1.0;
            for i in 0..cells[u] {
                for j in 0..cells[v] {
                    let mut c = corner;
                    c[axis] += side * cells[axis] as Real * l;
                    c[u] += (i as Real + 0.5) * l;
                    c[v] += (j as Real + 0.5) * l;
                    out.push(acme_shape::SurfacePatch {
                        centroid: c,
                        normal,
                        area: l * l,
                    });
                }
            }
        }
    }
    out
}

/// Two equal bars end-on at 1 m/s, velocity Verlet, the modern step rule or the setup's fixed
/// step. The contact time
/// is the time the end faces overlap: the signed gap (bumper: the end particles' least x
/// distance less d_t = l; surface: the right bar's least end-patch x less the left bar's
/// largest) crossing zero going down and then up, each crossing interpolated between steps.
///
/// # Errors
/// Errors of the simulation, or when the bars never touch or never separate.
pub fn bars_run_with(setup: BarsSetup) -> Fallible<BarsRun> {
    let n = setup.cells;
    let s = setup.section;
    let length = 0.1;
    let l = length / n as Real;
    let v = 1.0;
    let gap = 0.25 * l;
    let material = rubber(1.0)?;
    let cells = [n, s, s];
    let corners = [
        Vector::new(-length - 0.5 * gap, 0.0, 0.0),
        Vector::new(0.5 * gap, 0.0, 0.0),
    ];
    let mut bars = Vec::new();
    for (name, corner, vx) in [
        ("left", corners[0], 0.5 * v),
        ("right", corners[1], -0.5 * v),
    ] {
        let mut bar = block(name, cells, l, corner, setup.lattice, &material)?;
        if let BarsJoint::Surface { .. } = setup.joint {
            bar.embed_surface(&box_patches(cells, l, corner))?;
        }
        bar.set_velocity(Vector::new(vx, 0.0, 0.0), Vector::ZERO)?;
        bars.push(bar);
    }
    // The touching ends: particles at the end site, or the end faces' patches.
    let ends: Vec<Vec<usize>> = bars
        .iter()
        .zip([n as i32 - 1, 0])
        .zip([1.0, -1.0])
        .map(|((b, site), sign)| match setup.joint {
            BarsJoint::Bumper => (0..b.particle_count())
                .filter(|&p| b.particles.site[p][0] == site)
                .collect(),
            BarsJoint::Surface { .. } => (0..b.surface.len())
                .filter(|&q| b.surface.reference[q].normal.x * sign > 0.5)
                .collect(),
        })
        .collect();
    let ext = Vector::new(3.0 * length, 0.05 + s as Real * l, 0.05 + s as Real * l);
    let mut config = SimConfig::modern();
    config.contact = match setup.joint {
        BarsJoint::Bumper => ContactModel::Bumper { tolerance: None },
        BarsJoint::Surface { beta } => ContactModel::Surface { beta },
    };
    if let Some(f) = setup.step {
        config.timestep = TimestepRule::Fixed(f * l / bar_speed());
    }
    let mut sim = Simulation::new(scene(-ext, ext, bars)?, config)?;
    let hs = sim.scene().bodies().handles();
    let (ha, hb) = (hs[0], hs[1]);
    let c0 = bar_speed();
    let t_ref = 2.0 * length / c0;
    let signed_gap = |sim: &Simulation| -> Fallible<Real> {
        let a = sim.scene().get(ha).ok_or("left")?;
        let b = sim.scene().get(hb).ok_or("right")?;
        let xs = |body: &Body, idx: &[usize]| -> Vec<Real> {
            match setup.joint {
                BarsJoint::Bumper => idx.iter().map(|&p| body.particles.position[p].x).collect(),
                BarsJoint::Surface { .. } => idx
                    .iter()
                    .map(|&q| body.surface.current_position(q, &body.particles).x)
                    .collect(),
            }
        };
        let left = xs(a, &ends[0])
            .into_iter()
            .fold(Real::NEG_INFINITY, Real::max);
        let right = xs(b, &ends[1]).into_iter().fold(Real::INFINITY, Real::min);
        Ok(match setup.joint {
            BarsJoint::Bumper => right - left - l,
            BarsJoint::Surface { .. } => right - left,
        })
    };
    let (mut t, mut d) = (vec![0.0], vec![signed_gap(&sim)?]);
    let (mut loaded_time, mut peak) = (0.0, 0.0);
    // A stiff joint lets the end particles chatter (touch, part, touch again) within one
    // impact: the run goes on until the ends are half a cell apart after the last touch.
    while sim.time() < 3.0 * t_ref {
        let rep = sim.step()?;
        t.push(sim.time());
        let g = signed_gap(&sim)?;
        d.push(g);
        if rep.contact_force > 0.0 {
            loaded_time += rep.dt;
            peak = rep.contact_force.max(peak);
        }
        if peak > 0.0 && g > 0.5 * l {
            break;
        }
    }
    let _ = sim.drain_events();
    let downs: Vec<Real> = crossings(&t, &d, false);
    let ups: Vec<Real> = crossings(&t, &d, true);
    let begin = *downs.first().ok_or("the bars never touched")?;
    let end = *ups
        .last()
        .filter(|&&u| u > begin)
        .ok_or("the bars never separated")?;
    let a = sim.scene().get(ha).ok_or("left")?;
    let b = sim.scene().get(hb).ok_or("right")?;
    let va = a.momentum().x / a.total_mass();
    let vb = b.momentum().x / b.total_mass();
    Ok(BarsRun {
        contact_time: end - begin,
        force_time: loaded_time,
        reference: t_ref,
        transit: l / c0,
        restitution: (vb - va) / v,
        peak_force: peak,
        episodes: downs.len(),
        steps: sim.steps(),
    })
}

/// The exact answer for two uniform chains end-on, a lattice reference independent of the
/// simulation: two 1×1×`n` chains (masses m, springs k, ω = √(k/m) = c0/l) whose joint is one
/// more spring k acting in compression only (the embedded surface at β = 2), free far ends,
/// meeting at relative speed v. While the joint is compressed the two chains are one uniform
/// chain of 2n masses, and the spring strains obey `ε̈_j = ω²(ε_{j+1} − 2ε_j + ε_{j−1})`, whose
/// response to a unit rate at spring 0 is Schrödinger's `ε̇_j = J_{2j}(2ωt)`. The free ends
/// (zero strain beyond them) are odd images of the joint's source 2n springs away, repeating
/// every 4n, so the joint's compression is
/// `v/(2ω)·B(x)`, `B(x) = S_0(x) + 2Σ_{i≥1} (−1)^i S_{4ni}(x)`, x = 2ωt,
/// with `S_ν(x) = ∫_0^x J_ν = 2Σ_{k≥0} J_{ν+2k+1}(x)`. Contact ends at the first root x* of B:
/// `t_c = x*/(2ω)`; the impulse `k·∫c dt` gives `e = ∫_0^{x*} B dx / (2n) − 1`. In the continuum
/// limit B is 1 up to x = 4n and −1 after: `t_c = 2n·l/c0 = 2L/c0`, e = 1.
///
/// Returns (t_c in transits l/c0, e); Bessel functions by Miller's backward recurrence.
#[must_use]
pub fn chain_impact_exact(n: usize) -> (Real, Real) {
    let period = 4 * n;
    let b = |x: Real| -> Real {
        let j = bessel_j_all(x, 0);
        let s = |nu: usize| -> Real { 2.0 * j.iter().skip(nu + 1).step_by(2).sum::<Real>() };
        let mut total = s(0);
        let mut sign = -2.0;
        let mut nu = period;
        while nu < j.len() {
            total += sign * s(nu);
            sign = -sign;
            nu += period;
        }
        total
    };
    // B > 0 from the start (S_0 > 0 for x > 0) until the reflected tension arrives near
    // x = 4n: scan on a grid finer than J's oscillation, then bisect the first sign change.
    let h = 0.25;
    let (mut x, mut bx) = (h, b(h));
    while bx > 0.0 {
        x += h;
        bx = b(x);
    }
    let (mut lo, mut hi) = (x - h, x);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if b(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let root = 0.5 * (lo + hi);
    // ∫_0^{x*} B by Simpson's rule, intervals of at most 0.1 (J oscillates on 2π).
    let m = 2 * ((root / 0.2).ceil() as usize).max(1);
    let step = root / m as Real;
    let integral = step / 3.0
        * (0..=m)
            .map(|i| {
                let w = if i == 0 || i == m {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * b(i as Real * step)
            })
            .sum::<Real>();
    (0.5 * root, integral / (2.0 * n as Real) - 1.0)
}

/// `J_0(x) … J_M(x)` for x ≥ 0, M past where they vanish (at least `m`), by Miller's
/// backward recurrence `J_{ν−1} = (2ν/x)·J_ν − J_{ν+1}`, normalised by
/// `J_0 + 2Σ_k J_{2k} = 1`.
fn bessel_j_all(x: Real, m: usize) -> Vec<Real> {
    if x == 0.0 {
        let mut j = vec![0.0; m + 1];
        j[0] = 1.0;
        return j;
    }
    let top = (x.max(m as Real) + 20.0 + 12.0 * x.sqrt()) as usize | 1;
    let mut j = vec![0.0; top + 2];
    j[top] = 1e-300;
    for nu in (1..=top).rev() {
        j[nu - 1] = 2.0 * nu as Real / x * j[nu] - j[nu + 1];
        if j[nu - 1].abs() > 1e250 {
            for v in &mut j[nu - 1..] {
                *v *= 1e-250;
            }
        }
    }
    let norm = j[0] + 2.0 * j.iter().skip(2).step_by(2).sum::<Real>();
    for v in &mut j {
        *v /= norm;
    }
    j
}

// ---------------------------------------------------------------------------------------------
// stability-bound

/// `stability-bound` (VALIDATION.md §3 test 3, §8): the bound 2/ω_max that the simulation
/// computes, against the closed forms `l/c0` (thesis lattice, k = E·l) and `0.9129·l/c0`
/// (6 + 12, k = 2El/5), 1e-6; then a surface-corrected 6 + 12 block (24×12×12) with random
/// displacements under velocity Verlet: at 0.99 × bound the energy never exceeds its start
/// (Verlet's invariant bounds it, within 1 %), at 1.01 × bound a checked fixed step
/// ([`TimestepRule::Fixed`]) is refused before the first step and an unchecked one
/// ([`TimestepRule::FixedUnchecked`]) is stopped by the watchdog, which names the body, the
/// particle and the step, within the run's steps.
#[must_use]
pub fn stability_bound(size: Size) -> Vec<CaseResult> {
    let steps = match size {
        Size::Fast => 600,
        Size::Full => 6000,
    };
    let mut out = Vec::new();
    for (mode, options, factor) in [
        (Mode::Classic, LatticeOptions::classic(), 1.0),
        (
            Mode::Modern,
            LatticeOptions::modern(),
            1.0 / (3.0f64 * 0.4).sqrt(),
        ),
    ] {
        out.extend(guard("stability-bound-omega", mode, || {
            let l = 0.01;
            let body = block("block", [8, 8, 8], l, Vector::ZERO, options, &rubber(1.0)?)?;
            let ext = Vector::splat(0.2);
            let sim = Simulation::new(scene(-ext, ext, vec![body])?, block_config(mode))?;
            let reference = factor * l / bar_speed();
            Ok(vec![
                CaseResult::new(
                    "stability-bound-omega",
                    mode,
                    sim.stability_bound(),
                    reference,
                    Check::Relative(1e-6),
                )
                .with_note(format!(
                    "2/ω_max of an 8³ block ({:?} stencil) against {factor:.4}·l/c0",
                    options.stencil
                )),
            ])
        }));
    }
    out.extend(guard("stability-bound", Mode::Modern, || bound_runs(steps)));
    out
}

/// The 24×12×12 block with random displacements (1e-4·l), at rest.
fn shaken_bar() -> Fallible<Scene> {
    shaken_block([24, 12, 12])
}

/// A surface-corrected 6 + 12 block with random displacements (1e-4·l), at rest.
pub fn shaken_block(cells: [usize; 3]) -> Fallible<Scene> {
    let l = 0.01;
    let mut body = block(
        "bar",
        cells,
        l,
        Vector::ZERO,
        LatticeOptions::modern(),
        &rubber(1.0)?,
    )?;
    let mut rng = Lcg::new(7);
    for x in &mut body.particles.position {
        *x += 1e-4 * l * rng.vector();
    }
    let ext = Vector::splat(0.5);
    scene(-ext, ext, vec![body])
}

fn bound_runs(steps: u64) -> Fallible<Vec<CaseResult>> {
    let mut config = block_config(Mode::Modern);
    config.timestep = TimestepRule::FixedUnchecked(1.0);
    let bound = Simulation::new(shaken_bar()?, config.clone())?.stability_bound();
    let mut out = Vec::new();

    // 0.99 × bound: bounded.
    config.timestep = TimestepRule::FixedUnchecked(0.99 * bound);
    let mut sim = Simulation::new(shaken_bar()?, config.clone())?;
    let e0 = sim.energy().total();
    let mut worst: Real = 1.0;
    for _ in 0..steps {
        sim.step()?;
        worst = worst.max(sim.energy().total() / e0);
    }
    out.push(
        CaseResult::new(
            "stability-bound-0.99",
            Mode::Modern,
            worst,
            1.01,
            Check::AtMost,
        )
        .with_note(format!(
            "largest E/E0 over {steps} steps at 0.99 × 2/ω_max (24×12×12 block, random displacements)"
        )),
    );

    // 1.01 × bound, checked: refused before the run.
    config.timestep = TimestepRule::Fixed(1.01 * bound);
    let mut sim = Simulation::new(shaken_bar()?, config.clone())?;
    let (done, note) = match sim.step() {
        Err(e @ SimError::UnstableTimestep { .. }) => {
            (sim.steps() as Real, format!("refused: {e}"))
        }
        Err(e) => (Real::NAN, format!("wrong error: {e}")),
        Ok(_) => (
            Real::NAN,
            "a fixed step above the bound was accepted".into(),
        ),
    };
    out.push(
        CaseResult::new(
            "stability-bound-1.01-fixed",
            Mode::Modern,
            done,
            0.0,
            Check::Absolute(0.0),
        )
        .with_note(format!("steps done; {note}")),
    );

    // 1.01 × bound, unchecked: the watchdog stops it.
    config.timestep = TimestepRule::FixedUnchecked(1.01 * bound);
    let mut sim = Simulation::new(shaken_bar()?, config)?;
    let mut caught = None;
    for _ in 0..steps {
        match sim.step() {
            Ok(_) => {}
            Err(e @ SimError::Unstable { .. }) => {
                caught = Some(e);
                break;
            }
            Err(e) => return Err(e.into()),
        }
    }
    let (at, note) = match &caught {
        Some(SimError::Unstable { step, .. }) => (
            *step as Real,
            format!("{}", caught.as_ref().expect("caught")),
        ),
        _ => (Real::NAN, format!("not caught within {steps} steps")),
    };
    out.push(
        CaseResult::new(
            "stability-bound-1.01-unchecked",
            Mode::Modern,
            at,
            steps as Real,
            Check::AtMost,
        )
        .with_note(format!("step the watchdog stopped at: {note}")),
    );
    Ok(out)
}

// ---------------------------------------------------------------------------------------------
// energy-verlet

/// `energy-verlet` (VALIDATION.md §6): a free 6 + 12 block (6×5×4, surface-corrected), spinning
/// and vibrating, no dissipation, velocity Verlet at a fixed 0.3 × 2/ω_max for 10⁵ steps
/// (Fast: 10⁴). Lines: the largest |ΔE/E0| (at most 1e-3) and the least-squares drift slope of
/// ΔE/E0 per step (at most 1e-8 in magnitude).
#[must_use]
pub fn energy_verlet(size: Size) -> Vec<CaseResult> {
    let steps: u64 = match size {
        Size::Fast => 10_000,
        Size::Full => 100_000,
    };
    guard("energy-verlet", Mode::Modern, || {
        let l = 0.01;
        let mut body = block(
            "block",
            [6, 5, 4],
            l,
            Vector::ZERO,
            LatticeOptions::modern(),
            &rubber(1.0)?,
        )?;
        // A spin (nonlinear: the springs turn) and a smooth affine velocity field that sets
        // the body vibrating in its low modes, strains about 1e-3.
        body.set_velocity(Vector::ZERO, Vector::new(6.0, 10.0, 16.0))?;
        let c = body.centre_of_mass();
        for (v, x) in body
            .particles
            .velocity
            .iter_mut()
            .zip(&body.particles.position)
        {
            let r = *x - c;
            *v += 4.0
                * Vector::new(
                    r.x + 0.3 * r.y,
                    -0.5 * r.y + 0.2 * r.z,
                    0.4 * r.z - 0.3 * r.x,
                );
        }
        let ext = Vector::splat(0.5);
        let mut config = block_config(Mode::Modern);
        config.timestep = TimestepRule::FixedUnchecked(1.0);
        let bound = Simulation::new(scene(-ext, ext, vec![body.clone()])?, config.clone())?
            .stability_bound();
        config.timestep = TimestepRule::Fixed(0.3 * bound);
        let mut sim = Simulation::new(scene(-ext, ext, vec![body])?, config)?;
        let e0 = sim.energy().total();
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        let mut worst: Real = 0.0;
        for _ in 0..steps {
            sim.step()?;
            let rel = sim.energy().total() / e0 - 1.0;
            worst = worst.max(rel.abs());
            if sim.steps() % 10 == 0 {
                xs.push(sim.steps() as Real);
                ys.push(rel);
            }
        }
        let drift = slope(&xs, &ys);
        Ok(vec![
            CaseResult::new("energy-verlet", Mode::Modern, worst, 1e-3, Check::AtMost)
                .with_note(format!(
                    "largest |ΔE/E0| over {steps} steps, 0.3 × 2/ω_max, spinning vibrating 6×5×4 block"
                )),
            CaseResult::new(
                "energy-verlet-drift",
                Mode::Modern,
                drift.abs(),
                1e-8,
                Check::AtMost,
            )
            .with_note(format!("|least-squares slope of ΔE/E0| per step ({drift:.3e})")),
        ])
    })
}

// ---------------------------------------------------------------------------------------------
// energy-classic-growth

/// `energy-classic-growth` (VALIDATION.md §6): the thesis's update `p += v·t + ½·a·t²;
/// v += a·t` on a lattice, not a lone oscillator: a 24×3×3 block of the thesis's stencil set
/// vibrating in the highest longitudinal mode of its x-chains (`v_x ∝ cos(nπ(i + ½)/N)`,
/// n = N − 1, every row alike, which is an exact normal mode of the axis lattice with
/// `ω = 2√(k/m)·sin(nπ/2N)`), fixed step with ω·t = 0.1, over 20 periods (Fast: 10). The
/// growth per period, from a least-squares fit of ln E against time, must be `exp(π·ω·t)`
/// within 2 %. The same block and mode under velocity Verlet must keep its energy (1 ± 1e-3
/// per period).
#[must_use]
pub fn energy_classic_growth(size: Size) -> Vec<CaseResult> {
    let periods = match size {
        Size::Fast => 10.0,
        Size::Full => 20.0,
    };
    let mut out = Vec::new();
    for (mode, integrator) in [
        (Mode::Classic, Integrator::Classic),
        (Mode::Modern, Integrator::VelocityVerlet),
    ] {
        out.extend(guard("energy-classic-growth", mode, || {
            let (growth, omega_t) = mode_growth(integrator, periods)?;
            let expected = match mode {
                Mode::Classic => (PI * omega_t).exp(),
                Mode::Modern => 1.0,
            };
            let (check, note) = match mode {
                Mode::Classic => (
                    Check::Relative(0.02),
                    format!(
                        "thesis update, highest chain mode of a 24×3×3 axis lattice, ω·t = {omega_t}; \
                         exponent ratio ln(G)/(π ω t) = {:.4}",
                        growth.ln() / (PI * omega_t)
                    ),
                ),
                Mode::Modern => (
                    Check::Absolute(1e-3),
                    format!("same lattice and mode under velocity Verlet, ω·t = {omega_t}"),
                ),
            };
            Ok(vec![
                CaseResult::new("energy-classic-growth", mode, growth, expected, check)
                    .with_note(note),
            ])
        }));
    }
    out
}

/// Energy growth per period of the highest x-chain mode of a 24×3×3 axis block, and ω·t.
fn mode_growth(integrator: Integrator, periods: Real) -> Fallible<(Real, Real)> {
    let n = 24usize;
    let l = 0.01;
    let mut body = block(
        "block",
        [n, 3, 3],
        l,
        Vector::ZERO,
        LatticeOptions::classic(),
        &rubber(1.0)?,
    )?;
    let k = YOUNG * l;
    let m = DENSITY * l * l * l;
    let mode = (n - 1) as Real;
    let omega = 2.0 * (k / m).sqrt() * (mode * PI / (2.0 * n as Real)).sin();
    for p in 0..body.particle_count() {
        let i = body.particles.site[p][0] as Real;
        body.particles.velocity[p].x = 1e-3 * (mode * PI * (i + 0.5) / n as Real).cos();
    }
    let omega_t = 0.1;
    let dt = omega_t / omega;
    let mut config = SimConfig::classic();
    config.integrator = integrator;
    config.timestep = TimestepRule::Fixed(dt);
    let ext = Vector::splat(0.5);
    let mut sim = Simulation::new(scene(-ext, ext, vec![body])?, config)?;
    let period = 2.0 * PI / omega;
    let (mut ts, mut lns) = (Vec::new(), Vec::new());
    while sim.time() < periods * period {
        sim.step()?;
        ts.push(sim.time());
        lns.push(sim.energy().total().ln());
    }
    Ok(((slope(&ts, &lns) * period).exp(), omega_t))
}

// ---------------------------------------------------------------------------------------------
// momentum-impact

/// `momentum-impact` (VALIDATION.md §6): two 6 + 12 lattice spheres (R = 5 cm, 11 cells across;
/// Fast: 9) meet off-centre (offset 0.5 R sideways and 0.1 R up) at 1 m/s, both spinning,
/// e = 0.7 (so the damping path runs too), velocity Verlet; once with the embedded-surface
/// contact and once with bumper springs. Over the whole run, |ΔP|/(M·v) and |ΔL|/(M·v·R) (L
/// about the origin) must stay below 1e-12 × steps (round-off: every contact force has an
/// equal and opposite partner at the same point).
#[must_use]
pub fn momentum_impact(size: Size) -> Vec<CaseResult> {
    let cells = match size {
        Size::Fast => 9,
        Size::Full => 11,
    };
    let mut out = Vec::new();
    for (name, mode, contact) in [
        ("surface", Mode::Modern, ContactModel::Surface { beta: 1.0 }),
        (
            "bumper",
            Mode::Modern,
            ContactModel::Bumper { tolerance: None },
        ),
        (
            "bumper",
            Mode::Classic,
            ContactModel::Bumper { tolerance: None },
        ),
    ] {
        let case = format!("momentum-impact-{name}");
        out.extend(guard(&case, mode, || {
            let mut config = SimConfig::for_mode(mode);
            config.contact = contact;
            if mode == Mode::Classic {
                // The thesis's step rule and update blow this impact up (the update gains
                // exp(π·ω·t) per period in the highest modes): 0.05 × the bound.
                config.timestep = TimestepRule::Stable {
                    rho: 0.5,
                    safety: 0.05,
                };
            }
            impact_momenta(&case, mode, config, cells)
        }));
    }
    out
}

fn impact_momenta(
    case: &str,
    mode: Mode,
    config: SimConfig,
    cells: usize,
) -> Fallible<Vec<CaseResult>> {
    let r = 0.05;
    let v = 1.0;
    let l = 2.0 * r / cells as Real;
    let material = rubber(0.7)?;
    let sphere = |name: &str, centre: Vector| -> Fallible<Body> {
        let solid = Solid::from_shell(Sphere::new(centre, r)?);
        let mut b = Body::from_solid(
            &solid,
            &RasterOptions::with_cells(cells),
            &material,
            &LatticeOptions::for_mode(mode),
        )?;
        b.name = name.into();
        Ok(b)
    };
    let off = Vector::new(r + 0.5 * l, 0.25 * r, 0.05 * r);
    let mut a = sphere("a", -off)?;
    let mut b = sphere("b", off)?;
    a.set_velocity(Vector::new(0.5 * v, 0.0, 0.0), Vector::new(0.0, 0.0, 4.0))?;
    b.set_velocity(Vector::new(-0.5 * v, 0.0, 0.0), Vector::new(3.0, 0.0, 0.0))?;
    let ext = Vector::splat(4.0 * r);
    let mut sim = Simulation::new(scene(-ext, ext, vec![a, b])?, config)?;
    let totals = |sim: &Simulation| {
        let (mut p, mut lm, mut m) = (Vector::ZERO, Vector::ZERO, 0.0);
        for (_, b) in sim.scene().iter() {
            p += b.momentum();
            lm += b.angular_momentum_about(Vector::ZERO);
            m += b.total_mass();
        }
        (p, lm, m)
    };
    let (p0, l0, mass) = totals(&sim);
    let ha = sim.scene().bodies().handles()[0];
    let body_a = |sim: &Simulation| -> Fallible<(Vector, Real)> {
        let b = sim.scene().get(ha).ok_or("body a")?;
        Ok((b.momentum(), b.total_mass()))
    };
    let (pa0, ma) = body_a(&sim)?;
    let (mut dp, mut dl): (Real, Real) = (0.0, 0.0);
    let mut ended = None;
    let mut touched = false;
    while sim.time() < 0.03 {
        sim.step()?;
        let (p, lm, _) = totals(&sim);
        dp = dp.max((p - p0).length());
        dl = dl.max((lm - l0).length());
        for e in sim.drain_events() {
            match e {
                Event::ContactBegan { .. } => touched = true,
                Event::ContactEnded { .. } if ended.is_none() => ended = Some(sim.steps()),
                _ => {}
            }
        }
        if ended.is_some_and(|s| sim.steps() > s + 50) {
            break;
        }
    }
    if !touched {
        return Err("the spheres never touched".into());
    }
    let steps = sim.steps() as Real;
    let bound = 1e-12 * steps;
    let impulse = (body_a(&sim)?.0 - pa0).length() / (ma * v);
    let what = match sim.config().contact {
        ContactModel::Surface { .. } => "embedded-surface contact",
        ContactModel::Bumper { .. } => "bumper springs",
    };
    Ok(vec![
        CaseResult::new(
            &format!("{case}-linear"),
            mode,
            dp / (mass * v),
            bound,
            Check::AtMost,
        )
        .with_note(format!(
            "max |ΔP|/(M v) over {steps} steps, {what}, off-centre, spinning, e = 0.7; bound \
             1e-12 × steps; impulse on one body |Δp|/(m v) = {impulse:.3}"
        )),
        // The thesis's update changes L by ½·t²·Σ v_i × F_i per step (docs/time-stepping.md):
        // a classic defect, shown here.
        if mode == Mode::Classic {
            CaseResult::expected_fail
        } else {
            CaseResult::new
        }(
            &format!("{case}-angular"),
            mode,
            dl / (mass * v * r),
            bound,
            Check::AtMost,
        )
        .with_note(format!(
            "max |ΔL|/(M v R) about the origin over {steps} steps, {what}; bound 1e-12 × steps"
        )),
    ])
}

/// The configuration of `mode` for blocks and chains made from grids: they carry no exact
/// surface, so their particles meet through the thesis's bumper springs, said here (a
/// simulation refuses a surface-less body under the surface contact).
fn block_config(mode: Mode) -> SimConfig {
    SimConfig {
        contact: ContactModel::Bumper { tolerance: None },
        ..SimConfig::for_mode(mode)
    }
}
