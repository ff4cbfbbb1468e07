//! Dent and fracture cases (VALIDATION.md §5; docs/fracture.md).
//!
//! - `dent-classic`: a thesis (6-spring) bar pulled quasi-statically with the classic dent
//!   rule; the force must drop to zero at every dent event.
//! - `yield-plateau`: a 6 + 12 bar with a yield stress and the modern return map; the force
//!   must level off at σ_y·A (±2 %).
//! - `fracture-energy`: a block with an edge pre-crack pulled apart in mode I quasi-statically;
//!   the energy the springs' softening law dissipated, per new crack area, against G_c
//!   (±10 %), at two resolutions.
//! - `griffith`, `griffith-refinement`: a 2D plate 4a × 8a with a central crack 2a under
//!   rising remote tension fails at σ_c = √(E'·G_c/(π·a)) (plane stress, E' the lattice's;
//!   with Feddersen's finite-width factor) within 15 % at a/l = 20 and 40, and σ_c moves by
//!   less than 10 % when l is halved. Snapping springs failed at ≈ 1.57 × the reference
//!   (lattice trapping); the softening law (acme_sim::damage::Softening) removes it
//!   (docs/fracture.md §6).
//! - `fracture-classic-mesh-dependence` (EXPECTED-FAIL): the same with a fixed breaking
//!   strain; σ_c falls with l as the toughness ∝ l predicts (√½ per halving).
//! - `split-conservation`: a spinning block whose ligament breaks: particle count, mass,
//!   linear and angular momentum kept to round-off, and the pieces are exactly the connected
//!   components a naive oracle finds.
//!
//! The quasi-static cases solve linear statics ([`acme_core::statics`]) about the reference
//! configuration, the rest lengths left by denting entering as pre-stress, and call the
//! simulation's own damage pass ([`acme_sim::damage::damage_body`]) on the deformed positions
//! after every solve, until nothing changes. The fracture cases go one event at a time
//! instead (the load scaled to the next spring's strain, a sequentially linear analysis),
//! softening springs as a saw-tooth of their law's secants.

use std::collections::HashMap;

use acme_core::statics::{self, CgOptions, LoadCase, Prescribed, block_grid};
use acme_core::{Body, DentThreshold, FractureThreshold, LatticeOptions, Material, Mode, Stencil};
use acme_shape::{Dim, Real, Vector};
use acme_sim::damage::{DamageReport, Thresholds, damage_body};
use acme_sim::{ContactModel, Event, SimConfig, Simulation};

use crate::{CaseResult, Check, Fallible, Size};

/// Every case of the group.
#[must_use]
pub fn cases(size: Size) -> Vec<CaseResult> {
    let mut out = vec![dent_classic(size), yield_plateau(size)];
    out.extend(fracture_energy(size));
    out.extend(griffith(size));
    out.push(fracture_classic_mesh_dependence(size));
    out.push(split_conservation(size));
    out.push(crate::fracture_energy::case(size));
    out.extend(crate::kalthoff::cases(size));
    out
}

/// A failed run as a FAIL line that says why.
fn failed(
    case: &str,
    mode: Mode,
    reference: Real,
    check: Check,
    why: impl std::fmt::Display,
) -> CaseResult {
    CaseResult::new(case, mode, Real::NAN, reference, check).with_note(format!("error: {why}"))
}

/// Teeth of the saw-tooth that stands for a softening spring's law in the quasi-static
/// cases: the falling branch from the peak to the failure strain in equal steps of strain.
const SOFTENING_TEETH: Real = 10.0;

/// A body under linear quasi-static loading with the damage pass between solves.
struct QuasiStatic {
    body: Body,
    reference: Vec<Vector>,
    thresholds: Thresholds,
    cg: CgOptions,
}

impl QuasiStatic {
    fn new(body: Body) -> Fallible<Self> {
        let thresholds = Thresholds::for_body(&body)?.ok_or("the material sets no threshold")?;
        let reference = body.particles.position.clone();
        Ok(Self {
            body,
            reference,
            thresholds,
            cg: CgOptions {
                relative_tolerance: 1e-9,
                max_iterations: 0,
            },
        })
    }

    /// The as-built direction and length of spring `s`.
    fn built(&self, s: usize) -> (Vector, Real) {
        let [a, b] = self.body.springs.ends[s];
        let d = self.reference[b as usize] - self.reference[a as usize];
        let len = d.length();
        (d / len, len)
    }

    /// Equilibrium displacement under `prescribed` and `loads`: `K u = f + f_pre`, with the
    /// pre-stress `f_pre` of springs whose rest length differs from their as-built length.
    fn solve(&self, prescribed: &[Prescribed], loads: &[(u32, Vector)]) -> Fallible<Vec<Vector>> {
        let mut all = loads.to_vec();
        for (s, &[a, b]) in self.body.springs.ends.iter().enumerate() {
            let (n, r0) = self.built(s);
            let excess = r0 - self.body.springs.rest_length[s];
            if excess != 0.0 {
                let f = self.body.springs.stiffness[s] * excess * n;
                all.push((a, f));
                all.push((b, -f));
            }
        }
        let case = LoadCase {
            prescribed: prescribed.to_vec(),
            loads: all,
        };
        Ok(statics::solve(&self.body, &case, &self.cg)?.displacement)
    }

    /// Runs the damage pass at the positions `X + scale·u`.
    fn judge(&mut self, u: &[Vector], scale: Real) -> Fallible<DamageReport> {
        for ((x, x0), u) in self
            .body
            .particles
            .position
            .iter_mut()
            .zip(&self.reference)
            .zip(u)
        {
            *x = *x0 + scale * *u;
        }
        let r = damage_body(&mut self.body, &self.thresholds, None);
        self.body.particles.position.clone_from(&self.reference);
        Ok(r?)
    }

    /// The as-built length between particles `a` and `b`.
    fn built_length(&self, a: u32, b: u32) -> Real {
        (self.reference[b as usize] - self.reference[a as usize]).length()
    }

    /// Linear stretch of every spring under the small-strain solution `u`: `n·Δu / r0`.
    fn linear_stretches(&self, u: &[Vector]) -> Vec<Real> {
        (0..self.body.spring_count())
            .map(|s| {
                let [a, b] = self.body.springs.ends[s];
                let (n, r0) = self.built(s);
                n.dot(u[b as usize] - u[a as usize]) / r0
            })
            .collect()
    }

    /// The strain at which every spring next changes: one breaking strain for all (snapping
    /// springs), or, for softening springs, the largest strain each has reached (the peak
    /// strain while undamaged), past which its damage grows.
    fn breaking_strains(&self) -> Fallible<Vec<Real>> {
        let f = self.thresholds.fracture.ok_or("no breaking strain")?;
        let sp = &self.body.springs;
        Ok(match self.thresholds.softening {
            Some(law) if !sp.damage.is_empty() => {
                sp.damage.iter().map(|&d| law.strain_of_damage(d)).collect()
            }
            Some(law) => vec![law.peak; sp.len()],
            None => vec![f; sp.len()],
        })
    }

    /// The smallest amplitude of `u` at which a spring reaches its breaking strain.
    fn critical_scale(&self, u: &[Vector]) -> Fallible<Real> {
        let th = self.breaking_strains()?;
        Ok(self
            .linear_stretches(u)
            .iter()
            .zip(&th)
            .filter(|(e, _)| **e > 0.0)
            .map(|(e, t)| t / e)
            .fold(Real::INFINITY, Real::min))
    }

    /// Breaks the springs whose linear stretch at amplitude `scale` reaches the breaking
    /// strain to within the relative `tie` (a linear solve is judged on its linear stretches: at a finite
    /// amplitude the squares of rotations, which a linear solve gets wrong near loose
    /// particles, would count too). Softening springs instead move one tooth of
    /// [`SOFTENING_TEETH`] down their law (the sequentially linear analysis of Rots et al.
    /// 2008: the law as a saw-tooth of secant stiffnesses, each drop at the strain reached),
    /// and break at its last. Returns the broken springs (indices before removal) and each
    /// changed spring with the energy it dissipated: a snapping spring what it held,
    /// ½·k·(s0·r0)²; a softening one what its law dissipates from the strain it had reached to
    /// the new one ([`acme_sim::damage::Softening::dissipated`]; the saw-tooth itself, lying under the law,
    /// dissipates less, and the relaxation at each drop releases more).
    #[allow(clippy::type_complexity)]
    fn break_linear(
        &mut self,
        u: &[Vector],
        scale: Real,
        tie: Real,
    ) -> Fallible<(Vec<u32>, Vec<(u32, Real)>)> {
        let th = self.breaking_strains()?;
        let hit: Vec<usize> = self
            .linear_stretches(u)
            .iter()
            .enumerate()
            .filter(|(s, e)| scale * **e >= th[*s] * (1.0 - tie))
            .map(|(s, _)| s)
            .collect();
        let mut dissipated = Vec::with_capacity(hit.len());
        let mut broken = Vec::new();
        let law = self.thresholds.softening;
        let n = self.body.springs.len();
        if law.is_some() && self.body.springs.damage.len() != n {
            self.body.springs.damage = vec![0.0; n];
        }
        for s in hit {
            let [a, b] = self.body.springs.ends[s];
            let r0 = self.built_length(a, b);
            let t = th[s];
            let k = self.body.springs.stiffness[s];
            let held = 0.5 * k * (t * r0) * (t * r0);
            match law {
                Some(law) => {
                    let step = (law.failure - law.peak) / SOFTENING_TEETH;
                    let next = t + step;
                    let d = self.body.springs.damage[s];
                    // What the law dissipates from the strain reached to the next tooth's.
                    let k0 = k / (1.0 - d);
                    let law_loss = k0 * r0 * r0 * (law.dissipated(next) - law.dissipated(t));
                    dissipated.push((s as u32, law_loss));
                    if next >= law.failure * (1.0 - 1e-9) {
                        broken.push(s as u32);
                    } else {
                        let new = law.damage(next);
                        self.body.springs.stiffness[s] = k * (1.0 - new) / (1.0 - d);
                        self.body.springs.damage[s] = new;
                    }
                }
                None => {
                    dissipated.push((s as u32, held));
                    broken.push(s as u32);
                }
            }
        }
        self.body.remove_springs(&broken)?;
        self.body.reclassify_exposed();
        Ok((broken, dissipated))
    }

    /// Linear spring force through the plane between sites `cut − 1` and `cut` of `axis` under
    /// the small-strain solution `u`, along the axis: `Σ k·(n·Δu)·n_axis` (N).
    fn linear_section_force(&self, u: &[Vector], axis: usize, cut: i32) -> Real {
        let (site, sp) = (&self.body.particles.site, &self.body.springs);
        let mut f = 0.0;
        for (s, &[a, b]) in sp.ends.iter().enumerate() {
            let (sa, sb) = (site[a as usize][axis], site[b as usize][axis]);
            if sa.min(sb) < cut && sa.max(sb) >= cut {
                let (n, _) = self.built(s);
                let t = sp.stiffness[s] * n.dot(u[b as usize] - u[a as usize]);
                let sign = if sb > sa { 1.0 } else { -1.0 };
                f += sign * t * n[axis];
            }
        }
        f
    }

    /// Spring force through the plane between sites `cut − 1` and `cut` of `axis`, at the
    /// positions `X + u`, along the axis (N).
    fn section_force(&self, u: &[Vector], axis: usize, cut: i32) -> Real {
        let (site, sp) = (&self.body.particles.site, &self.body.springs);
        let mut f = 0.0;
        for (s, &[a, b]) in sp.ends.iter().enumerate() {
            let (a, b) = (a as usize, b as usize);
            let (sa, sb) = (site[a][axis], site[b][axis]);
            if sa.min(sb) < cut && sa.max(sb) >= cut {
                let d = (self.reference[b] + u[b]) - (self.reference[a] + u[a]);
                let len = d.length();
                let t = sp.stiffness[s] * (len - sp.rest_length[s]);
                // Component along +axis of the pull on the upper side.
                let sign = if sb > sa { 1.0 } else { -1.0 };
                f += sign * t * d[axis] / len;
            }
        }
        f
    }
}

fn material(name: &str, young: Real, dent: DentThreshold, fracture: FractureThreshold) -> Material {
    Material::builder(name)
        .density(1000.0)
        .young_modulus(young)
        .dent(dent)
        .fracture(fracture)
        .build()
        .unwrap_or_else(|e| unreachable!("the validation materials are valid: {e}"))
}

fn particles_at(body: &Body, axis: usize, site: i32) -> Vec<u32> {
    (0..body.particle_count() as u32)
        .filter(|&p| body.particles.site[p as usize][axis] == site)
        .collect()
}

/// A bar along x, its ends gripped in x (0 and δ), pinned against rigid motion.
struct Bar {
    qs: QuasiStatic,
    nx: i32,
    area: Real,
    length: Real,
}

impl Bar {
    fn new(cells: [usize; 3], l: Real, m: &Material, options: LatticeOptions) -> Fallible<Self> {
        let body = Body::from_grid(&block_grid(Dim::Three, cells, l), m, &options)?;
        Ok(Self {
            qs: QuasiStatic::new(body)?,
            nx: cells[0] as i32,
            area: (cells[1] * cells[2]) as Real * l * l,
            length: (cells[0] - 1) as Real * l,
        })
    }

    fn grips(&self, delta: Real) -> Vec<Prescribed> {
        let b = &self.qs.body;
        let mut out = Vec::new();
        for (site, d) in [(0, 0.0), (self.nx - 1, delta)] {
            for p in particles_at(b, 0, site) {
                out.push(Prescribed {
                    particle: p,
                    axis: 0,
                    displacement: d,
                });
            }
        }
        // Particle 0 (site 0, 0, 0) in y and z; the one above it in z: no rigid motion.
        out.push(Prescribed {
            particle: 0,
            axis: 1,
            displacement: 0.0,
        });
        out.push(Prescribed {
            particle: 0,
            axis: 2,
            displacement: 0.0,
        });
        if let Some(p) =
            (0..b.particle_count() as u32).find(|&p| b.particles.site[p as usize] == [0, 1, 0])
        {
            out.push(Prescribed {
                particle: p,
                axis: 2,
                displacement: 0.0,
            });
        }
        out
    }

    /// Solves at grip displacement δ and runs the damage pass until no spring changes
    /// (rest lengths stable to 1e-12·l). Returns (force before the first change, force
    /// after, number of springs that dented or broke).
    fn load(&mut self, delta: Real) -> Fallible<(Real, Real, usize)> {
        let grips = self.grips(delta);
        let mid = self.nx / 2;
        let mut u = self.qs.solve(&grips, &[])?;
        let before = self.qs.section_force(&u, 0, mid);
        let mut changed = 0;
        for _ in 0..60 {
            let rest = self.qs.body.springs.rest_length.clone();
            let r = self.qs.judge(&u, 1.0)?;
            let moved = rest
                .iter()
                .zip(&self.qs.body.springs.rest_length)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, Real::max);
            if r.broken.is_empty() && moved <= 1e-12 * self.qs.body.cell_size {
                break;
            }
            changed += r.dented + r.broken.len();
            u = self.qs.solve(&grips, &[])?;
        }
        Ok((before, self.qs.section_force(&u, 0, mid), changed))
    }
}

/// A quasi-static stress–strain curve of a bar pulled by its ends.
#[derive(Clone, Debug, PartialEq)]
pub struct BarCurve {
    /// Bar cells (x along the bar).
    pub cells: [usize; 3],
    /// (grip strain δ/L, stress F/A in Pa) after every load step with its dents done; at a
    /// step where springs dented, the point just before them comes first.
    pub points: Vec<(Real, Real)>,
    /// Grip strain of the first load step with a dent.
    pub onset: Option<Real>,
    /// Load steps with dents.
    pub events: usize,
    /// Largest ratio of the stress after a step's dents to the stress before them.
    pub worst_drop: Real,
    /// The dent strain of the axis springs (σ_y/Y or the given strain).
    pub dent_strain: Real,
    /// Y (Pa).
    pub young: Real,
}

/// The bar of `dent-classic` ([`Mode::Classic`]: a 6-spring bar, dent strain 1 %, the reset
/// rule, pulled to 3.5 %) or of `yield-plateau` ([`Mode::Modern`]: a 6 + 12 bar with
/// σ_y/Y = 1 % and the return map, pulled to 3 ε_y); the curve of docs/fracture.md.
///
/// # Errors
/// A message when the bar cannot be built or a solve fails.
pub fn bar_curve(mode: Mode, size: Size) -> Fallible<BarCurve> {
    let (l, y) = (0.01, 1e6);
    let (fast, options, dent, end, steps) = match mode {
        Mode::Classic => (
            [12, 2, 2],
            LatticeOptions::classic(),
            DentThreshold::Strain(0.01),
            0.035,
            40,
        ),
        Mode::Modern => (
            [12, 4, 4],
            LatticeOptions::modern(),
            DentThreshold::YieldStress(1e4),
            0.03,
            30,
        ),
    };
    // The full size is the fast bar with every side doubled.
    let cells = match size {
        Size::Fast => fast,
        Size::Full => fast.map(|n| 2 * n),
    };
    let m = material("bar", y, dent, FractureThreshold::None);
    let mut bar = Bar::new(cells, l, &m, options)?;
    let mut curve = BarCurve {
        cells,
        points: Vec::with_capacity(2 * steps),
        onset: None,
        events: 0,
        worst_drop: 0.0,
        dent_strain: m.dent_strain().unwrap_or(Real::NAN),
        young: y,
    };
    for k in 1..=steps {
        let strain = end * k as Real / steps as Real;
        let (before, after, changed) = bar.load(strain * bar.length)?;
        if changed > 0 {
            curve.onset.get_or_insert(strain);
            curve.events += 1;
            curve.worst_drop = curve.worst_drop.max(after / before);
            curve.points.push((strain, before / bar.area));
        }
        curve.points.push((strain, after / bar.area));
    }
    Ok(curve)
}

/// `dent-classic`: the thesis's bar with the thesis's dent rule.
#[must_use]
pub fn dent_classic(size: Size) -> CaseResult {
    const CASE: &str = "dent-classic";
    let check = Check::Absolute(0.01);
    let run = || -> Fallible<CaseResult> {
        let c = bar_curve(Mode::Classic, size)?;
        if c.events < 2 {
            return Err(format!("{} dent events", c.events).into());
        }
        // At a dent every chain carries k·s·l (k = Y·l) on a cell l²: stress Y·s.
        let peak = c.points.iter().map(|p| p.1).fold(0.0, Real::max);
        Ok(
            CaseResult::new(CASE, Mode::Classic, c.worst_drop, 0.0, check).with_note(format!(
                "6-spring bar {}×{}×{} cells, dent 1 %, quasi-static: {} dent events; \
             largest force after a dent / before = {:.2e}; peak stress {:.4} Y·s",
                c.cells[0],
                c.cells[1],
                c.cells[2],
                c.events,
                c.worst_drop,
                peak / (c.young * c.dent_strain)
            )),
        )
    };
    run().unwrap_or_else(|e| failed(CASE, Mode::Classic, 0.0, check, &e))
}

/// `yield-plateau`: a 6 + 12 bar with a yield stress and the modern return map.
#[must_use]
pub fn yield_plateau(size: Size) -> CaseResult {
    const CASE: &str = "yield-plateau";
    let check = Check::Relative(0.02);
    let sy = 1e4;
    let run = || -> Fallible<CaseResult> {
        let c = bar_curve(Mode::Modern, size)?;
        let eps = c.dent_strain;
        let after: Vec<Real> = {
            // The settled point of every step (the last point at each strain).
            let mut v: Vec<(Real, Real)> = Vec::new();
            for &p in &c.points {
                match v.last_mut() {
                    Some(last) if last.0 == p.0 => *last = p,
                    _ => v.push(p),
                }
            }
            v.into_iter().map(|p| p.1).collect()
        };
        let tail = &after[2 * after.len() / 3..];
        let plateau = tail.iter().sum::<Real>() / tail.len() as Real;
        let spread = tail
            .iter()
            .fold(0.0 as Real, |a, &s| a.max((s / plateau - 1.0).abs()));
        let onset = c.onset.ok_or("nothing dented")?;
        Ok(
            CaseResult::new(CASE, Mode::Modern, plateau, sy, check).with_note(format!(
                "6 + 12 bar {}×{}×{} cells, σ_y/Y = 1 %, pulled to 3 ε_y quasi-statically: \
             first dent at strain {:.3} ε_y, mean stress over the last third {:.4} σ_y \
             (flat to {:.1e})",
                c.cells[0],
                c.cells[1],
                c.cells[2],
                onset / eps,
                plateau / sy,
                spread
            )),
        )
    };
    run().unwrap_or_else(|e| failed(CASE, Mode::Modern, sy, check, &e))
}

/// One pull-apart run of `fracture-energy`.
struct PullApart {
    /// Energy the springs dissipated, per ligament area (J/m²): snapping springs, what the
    /// broken ones held at the breaking strain; softening springs, what their law dissipated
    /// up to the strain each reached (broken or not).
    energy: Real,
    /// Work of the grips per ligament area (J/m²): everything released (the pieces end
    /// unstressed); for softening springs the saw-tooth's path, whose teeth lie under the law
    /// and whose drops release a little more than the spring's own energy.
    work: Real,
    /// The share of `energy` in springs that crossed the crack plane.
    in_plane: Real,
    /// Springs broken off the crack plane.
    off_plane: usize,
    /// Springs broken.
    broken: usize,
    /// Particles.
    particles: usize,
    /// Static solves.
    solves: usize,
}

/// A block `cells` (x, y, z) on cells of `l`, with a pre-crack on its mid z-plane over
/// x < width/2, pulled apart quasi-statically in z by its clamped top and bottom layers: the
/// grip opening is set just where the next spring changes (linear elasticity: the stretches
/// scale with it), that spring breaks or moves one tooth down its softening law, the block is
/// solved again, and so on until the two halves are apart.
fn pull_apart(cells: [usize; 3], l: Real, gc: Real) -> Fallible<PullApart> {
    let [nx, ny, nz] = cells;
    let m = material(
        "block",
        1e7,
        DentThreshold::None,
        FractureThreshold::Cohesive(gc),
    );
    let mut body = Body::from_grid(
        &block_grid(Dim::Three, cells, l),
        &m,
        &LatticeOptions::modern(),
    )?;
    // Crack plane between z sites zc − 1 and zc; the pre-crack covers x < nx/2.
    let (zc, xc, top) = (nz as i32 / 2, nx as i32 / 2, nz as i32 - 1);
    let crosses = |site: &[[i32; 3]], [a, b]: [u32; 2]| {
        let (sa, sb) = (site[a as usize], site[b as usize]);
        sa[2].min(sb[2]) < zc && sa[2].max(sb[2]) >= zc
    };
    let precrack: Vec<u32> = (0..body.spring_count())
        .filter(|&s| {
            let [a, b] = body.springs.ends[s];
            let (sa, sb) = (
                body.particles.site[a as usize],
                body.particles.site[b as usize],
            );
            crosses(&body.particles.site, [a, b]) && sa[0].min(sb[0]) < xc
        })
        .map(|s| s as u32)
        .collect();
    body.remove_springs(&precrack)?;
    body.reclassify_exposed();
    let ligament = ((nx as i32 - xc) as Real) * ny as Real * l * l;
    let mut qs = QuasiStatic::new(body)?;
    // Which spring is the most stretched decides the crack path: solve tightly.
    qs.cg.relative_tolerance = 1e-12;
    let softening = qs.thresholds.softening.is_some();
    let teeth = if softening {
        SOFTENING_TEETH as usize
    } else {
        1
    };
    // Unit grip opening: bottom layer held, top layer moved by 1 in z, both clamped.
    let mut grips = Vec::new();
    for p in 0..qs.body.particle_count() as u32 {
        let z = qs.body.particles.site[p as usize][2];
        if z == 0 || z == top {
            for axis in 0..3 {
                let d = if z == top && axis == 2 { 1.0 } else { 0.0 };
                grips.push(Prescribed {
                    particle: p,
                    axis,
                    displacement: d,
                });
            }
        }
    }
    let (mut delta, mut work, mut energy, mut plane_energy) = (0.0 as Real, 0.0, 0.0, 0.0);
    let (mut broken, mut off_plane, mut solves) = (0, 0, 0);
    let mut scale = None;
    loop {
        let u = qs.solve(&grips, &[])?;
        solves += 1;
        // Force per unit opening through a plane between the grips and the crack.
        let force = qs.linear_section_force(&u, 2, top);
        let initial = *scale.get_or_insert(force);
        if force <= 1e-9 * initial {
            break;
        }
        let critical = qs.critical_scale(&u)?;
        // Snapping springs: the opening is never lowered. Softening springs: the opening
        // follows the critical one down as well (the sequentially linear path, on which the
        // grip work is exactly what the springs dissipated plus what they store).
        let next = if softening {
            critical
        } else {
            delta.max(critical)
        };
        // The elastic segment from δ to the next break: F = force·δ.
        work += 0.5 * force * (next * next - delta * delta);
        delta = next;
        let ends = qs.body.springs.ends.clone();
        // One event at a time: the most stretched spring, with its symmetric twins. A spring
        // stretched slowly changes as it reaches its strain, whatever the cascade of one solve
        // shows: a snapping spring then holds ½·k·(s0·r0)².
        let (broken_now, hits) = qs.break_linear(&u, critical, 1e-9)?;
        broken += broken_now.len();
        for (s, e) in hits {
            let [a, b] = ends[s as usize];
            energy += e;
            if crosses(&qs.body.particles.site, [a, b]) {
                plane_energy += e;
            } else if broken_now.contains(&s) {
                off_plane += 1;
            }
        }
        if solves > 40 * nx * ny * teeth {
            return Err(format!("still joined after {solves} solves").into());
        }
    }
    Ok(PullApart {
        energy: energy / ligament,
        work: work / ligament,
        in_plane: plane_energy / energy,
        off_plane,
        broken,
        particles: nx * ny * nz,
        solves,
    })
}

/// `fracture-energy`: energy of the broken springs per new crack area, against G_c.
#[must_use]
pub fn fracture_energy(size: Size) -> Vec<CaseResult> {
    const CASE: &str = "fracture-energy";
    let check = Check::Relative(0.10);
    let gc = 20.0;
    // The same block at l and l/2.
    let runs: &[([usize; 3], Real)] = match size {
        Size::Fast => &[([8, 4, 12], 0.01)],
        Size::Full => &[([8, 4, 12], 0.01), ([16, 8, 24], 0.005)],
    };
    runs.iter()
        .map(|&(cells, l)| match pull_apart(cells, l, gc) {
            Ok(r) => CaseResult::new(CASE, Mode::Modern, r.energy, gc, check).with_note(format!(
                "6 + 12 block {}×{}×{} ({} particles), edge pre-crack over half the width, pulled apart \
                 quasi-statically ({} solves); the energy the springs' softening law dissipated per ligament \
                 area, {} springs broken ({} off the crack plane, {:.1} % of the energy in it); grip work per \
                 area {:.3} G_c",
                cells[0],
                cells[1],
                cells[2],
                r.particles,
                r.solves,
                r.broken,
                r.off_plane,
                100.0 * r.in_plane,
                r.work / gc
            )),
            Err(e) => failed(CASE, Mode::Modern, gc, check, &e),
        })
        .collect()
}

/// How a Griffith plate is loaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Control {
    /// Uniform tension on the top and bottom rows (dead loads): the setting of Griffith's
    /// formula and of Feddersen's factor.
    Load,
    /// The top row moved away from the bottom row in y (both free in x but for the centre
    /// column); the remote stress is the rows' reaction over the width.
    Displacement,
}

/// Result of one Griffith plate.
struct PlateRun {
    /// Largest remote stress reached before the crack had run 3 cells at each tip (Pa).
    sigma_c: Real,
    /// Remote stress at the first break (Pa).
    first: Real,
    /// Whether the first springs to break were the two tip axis springs.
    first_at_tip: bool,
    /// √(E'·G/(π·a)) / √sec(π·a/W), E' the lattice's own plane-stress modulus (Pa).
    reference: Real,
    /// The remote stress at which the plate's own energy release rate, from its compliance
    /// (cracks a − l and a + l), equals G (Pa).
    griffith_lattice: Real,
    /// Breaking strain of the library (from G_c) and of the hand derivation
    /// `s0 = √(8·G_c/(9·E·l))`.
    s0: (Real, Real),
    /// (crack advance in cells at the shorter tip, remote stress the most stretched spring
    /// needs) of every state the crack passed through: its resistance curve.
    resistance: Vec<(Real, Real)>,
    /// Springs broken off the mid-line.
    off_line: usize,
    /// The softening law's cohesive length in cells (NaN for snapping springs).
    cohesive_cells: Real,
    particles: usize,
    solves: usize,
}

/// In-plane Young's modulus and Poisson's ratio of the 4 + 4 lattice from its spring
/// constants: `E' = (C11² − C12²)/C11`, `ν = C12/C11` (a sheet one cell thick: plane stress).
fn plate_moduli(y: Real) -> Fallible<(Real, Real)> {
    let (c11, c12, _) = Stencil::FaceDiagonal.effective_constants(Dim::Two, y, 1.0)?;
    Ok(((c11 * c11 - c12 * c12) / c11, c12 / c11))
}

/// Half-width `w` (columns `2w + 1`, centre column `w`) and height `h` (rows) of the plate for
/// a/l = `a_cells`: `span[0]`·a wide and `span[1]`·a tall (both even).
fn plate_shape(a_cells: usize, span: [usize; 2]) -> (usize, usize) {
    (span[0] / 2 * a_cells, span[1] * a_cells)
}

/// Width and height of the case's plates in units of a: a plate twice as tall as wide, for
/// which Feddersen's factor (an infinitely tall strip) holds to 0.3 % (measured by the plate's
/// compliance; 6a × 6a is 7 % off).
const GRIFFITH_SPAN: [usize; 2] = [4, 8];

/// The shape of a Griffith plate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Plate {
    /// a/l.
    a_cells: usize,
    /// Width and height in units of a (both even).
    span: [usize; 2],
    /// 0 for the 2D 4 + 4 plate; otherwise the particle layers of a 6 + 12 slab.
    layers: usize,
}

/// A 4 + 4 plate `2w + 1` × `h` particles on cells of `l` (or, with `layers` > 0, a 6 + 12
/// slab `layers` particles thick with a through crack) with a central crack: every spring
/// across the mid-line (between rows h/2 − 1 and h/2) whose midpoint lies within
/// `crack_cells`·l of the centre column is removed.
fn plate_body(
    plate: Plate,
    crack_cells: usize,
    l: Real,
    y: Real,
    fracture: FractureThreshold,
) -> Fallible<Body> {
    let (half, h) = plate_shape(plate.a_cells, plate.span);
    let layers = plate.layers;
    let m = Material::builder("plate")
        .density(1000.0)
        .young_modulus(y)
        .fracture(fracture)
        .build()?;
    let mut body = Body::from_grid(
        &if layers == 0 {
            block_grid(Dim::Two, [2 * half + 1, h, 1], l)
        } else {
            block_grid(Dim::Three, [2 * half + 1, h, layers], l)
        },
        &m,
        &LatticeOptions::modern(),
    )?;
    let crack: Vec<u32> = (0..body.spring_count())
        .filter(|&s| {
            mid_line_offset(&body, half, h, body.springs.ends[s])
                .is_some_and(|x| x.abs() < crack_cells as Real)
        })
        .map(|s| s as u32)
        .collect();
    body.remove_springs(&crack)?;
    Ok(body)
}

/// For a spring across the plate's mid-line, its midpoint's x offset from the centre column
/// in cells.
fn mid_line_offset(body: &Body, half: usize, h: usize, [p, q]: [u32; 2]) -> Option<Real> {
    let jc = (h / 2) as i32;
    let (sp, sq) = (
        body.particles.site[p as usize],
        body.particles.site[q as usize],
    );
    (sp[1].min(sq[1]) < jc && sp[1].max(sq[1]) >= jc)
        .then(|| 0.5 * (sp[0] + sq[0]) as Real - half as Real)
}

/// Constraints and loads of a plate for unit remote stress (load control) or a unit opening
/// of the rows (displacement control). The centre column is held in x at the top and bottom
/// rows and the bottom centre in y: no rigid motion, and the symmetric field is not
/// constrained.
fn plate_case(body: &Body, control: Control) -> (Vec<Prescribed>, Vec<(u32, Vector)>) {
    let (lo, hi) = (0..body.particle_count()).fold((i32::MAX, i32::MIN), |(lo, hi), p| {
        let j = body.particles.site[p][1];
        (lo.min(j), hi.max(j))
    });
    let ic = (0..body.particle_count())
        .map(|p| body.particles.site[p][0])
        .max()
        .unwrap_or(0)
        / 2;
    let l = body.cell_size;
    let (mut prescribed, mut loads) = (Vec::new(), Vec::new());
    for p in 0..body.particle_count() as u32 {
        let s = body.particles.site[p as usize];
        let edge = s[1] == lo || s[1] == hi;
        if !edge {
            continue;
        }
        match control {
            // Each edge particle carries its cell's width l of a plate l thick.
            Control::Load => {
                let f = if s[1] == hi { l * l } else { -l * l };
                loads.push((p, Vector::new(0.0, f, 0.0)));
                if s[1] == lo && s[0] == ic {
                    prescribed.push(Prescribed {
                        particle: p,
                        axis: 1,
                        displacement: 0.0,
                    });
                }
            }
            Control::Displacement => prescribed.push(Prescribed {
                particle: p,
                axis: 1,
                displacement: if s[1] == hi { 1.0 } else { 0.0 },
            }),
        }
        if s[0] == ic {
            prescribed.push(Prescribed {
                particle: p,
                axis: 0,
                displacement: 0.0,
            });
            // A slab: one particle held in z as well.
            if body.dim == Dim::Three && s[1] == lo && s[2] == 0 {
                prescribed.push(Prescribed {
                    particle: p,
                    axis: 2,
                    displacement: 0.0,
                });
            }
        }
    }
    (prescribed, loads)
}

/// Thickness of a plate: l in 2D, its layers times l for a slab.
fn thickness(body: &Body) -> Real {
    match body.dim {
        Dim::Two => body.cell_size,
        Dim::Three => {
            let layers = body.particles.site.iter().map(|s| s[2]).max().unwrap_or(0) + 1;
            layers as Real * body.cell_size
        }
    }
}

/// Remote stress of the solution `u` of [`plate_case`]: 1 under load control, the linear
/// force through the plane below the top row over the plate's section under displacement
/// control.
fn remote_stress(qs: &QuasiStatic, u: &[Vector], control: Control, top: i32, width: Real) -> Real {
    match control {
        Control::Load => 1.0,
        Control::Displacement => qs.linear_section_force(u, 1, top) / (width * thickness(&qs.body)),
    }
}

/// A 2D plate (4 + 4 lattice, plane stress) `span`·a in size with a central crack 2a along x
/// on the plate's mid-line, `a_cells` = a/l, under remote tension along y, raised just enough
/// for the next spring to break (linear elasticity: the stretches scale with the load, which
/// is never lowered); the most stretched spring breaks, with its mirror twins, and the plate
/// is solved again. The
/// crack has run when each tip has advanced 3 cells; σ_c is the largest remote stress needed
/// until then. The plates with cracks a ± l are solved too, giving the
/// lattice's own energy release rate at a by central difference of the strain energy.
fn griffith_plate(
    plate: Plate,
    a: Real,
    fracture: FractureThreshold,
    g_ref: Real,
    control: Control,
) -> Fallible<PlateRun> {
    let Plate {
        a_cells,
        span,
        layers,
    } = plate;
    let l = a / a_cells as Real;
    let y = 1e9;
    let (half, h) = plate_shape(a_cells, span);
    let width = (2 * half + 1) as Real * l;
    let top = h as i32 - 1;
    let mut qs = QuasiStatic::new(plate_body(plate, a_cells, l, y, fracture)?)?;
    let s0_library = qs.thresholds.fracture.ok_or("no breaking strain")?;
    let teeth = if qs.thresholds.softening.is_some() {
        SOFTENING_TEETH as usize
    } else {
        1
    };
    let cohesive_cells = match qs.thresholds.softening {
        Some(law) => law.cohesive_cells(qs.body.options.stencil, qs.body.dim)?,
        None => Real::NAN,
    };
    // Σ ½·k·(s0·r0)² over the springs of one site crossing a row plane (1 axis spring,
    // k = 3Yl/4, r0 = l; 2 diagonals, k = 3Yl/8, r0 = √2·l) per area l²: G = 9/8·Y·l·s0².
    let s0_hand = match fracture {
        FractureThreshold::Energy(g) | FractureThreshold::Cohesive(g) if layers == 0 => {
            (8.0 * g / (9.0 * y * l)).sqrt()
        }
        // 6 + 12: G = 1.8·Y·l·s0² (VALIDATION.md §5).
        FractureThreshold::Energy(g) | FractureThreshold::Cohesive(g) => (g / (1.8 * y * l)).sqrt(),
        _ => s0_library,
    };
    let (prescribed, loads) = plate_case(&qs.body, control);
    // The mirror twins of a break (about the mid-line and the centre column) reach the
    // breaking strain together; the solver's round-off must not order them.
    qs.cg.relative_tolerance = 1e-10;
    let tie = 1e-6;
    let (mut scale, mut sigma_c, mut first, mut first_at_tip) =
        (0.0 as Real, 0.0 as Real, None, false);
    let (mut sigma_at_a, mut resistance, mut off_line) = (None, Vec::new(), 0);
    let mut solves = 0;
    let mut reach = [a_cells as Real - 0.5; 2];
    loop {
        let u = qs.solve(&prescribed, &loads)?;
        solves += 1;
        let s1 = remote_stress(&qs, &u, control, top, width);
        sigma_at_a.get_or_insert(s1);
        let critical = qs.critical_scale(&u)?;
        if !critical.is_finite() {
            return Err("no spring in tension".into());
        }
        let advanced =
            reach.iter().fold(Real::INFINITY, |m, &r| m.min(r)) - (a_cells as Real - 0.5);
        resistance.push((advanced, critical * s1));
        // The load rises to what the most stretched spring needs, or stays where it is.
        scale = scale.max(critical);
        sigma_c = sigma_c.max(scale * s1);
        let ends: Vec<[u32; 2]> = qs.body.springs.ends.clone();
        // One break (with its twins) per solve: at a held load the others are judged again.
        let (broken, hits) = qs.break_linear(&u, critical, tie)?;
        if hits.is_empty() {
            return Err(format!("nothing broke at scale {critical:e}").into());
        }
        let offset = |s: u32| mid_line_offset(&qs.body, half, h, ends[s as usize]);
        if first.is_none() {
            first = Some(critical * s1);
            first_at_tip = hits.len() == 2
                && hits
                    .iter()
                    .all(|&(s, _)| offset(s).is_some_and(|x| x.abs() == a_cells as Real));
        }
        let offsets: Vec<Option<Real>> = broken.iter().map(|&s| offset(s)).collect();
        off_line += offsets.iter().filter(|x| x.is_none()).count();
        for x in offsets.into_iter().flatten() {
            let side = usize::from(x > 0.0);
            reach[side] = reach[side].max(x.abs());
        }
        let advanced =
            reach.iter().fold(Real::INFINITY, |m, &r| m.min(r)) - (a_cells as Real - 0.5);
        if advanced >= 3.0 {
            break;
        }
        if solves > 400 * teeth {
            return Err(format!("crack still stable after {solves} solves").into());
        }
    }
    let griffith_lattice = {
        // G = ±∂U/∂A (+ at fixed load, − at fixed grips), A = 2·a·l: the cracks a ± l differ
        // by 4·l² of crack area.
        let mut energy = [0.0; 2];
        for (e, cells) in energy.iter_mut().zip([a_cells - 1, a_cells + 1]) {
            let body = plate_body(plate, cells, l, y, fracture)?;
            let (p, f) = plate_case(&body, control);
            let u = statics::solve(
                &body,
                &LoadCase {
                    prescribed: p,
                    loads: f,
                },
                &qs.cg,
            )?
            .displacement;
            *e = statics::strain_energy(&body, &u)?;
            solves += 1;
        }
        let g_unit = (energy[1] - energy[0]).abs() / (4.0 * l * thickness(&qs.body));
        sigma_at_a.unwrap_or(1.0) * (g_ref / g_unit).sqrt()
    };
    let (e_plate, _) = plate_moduli(y)?;
    let feddersen = (1.0 / (std::f64::consts::PI * a / width).cos()).sqrt();
    let reference = (e_plate * g_ref / (std::f64::consts::PI * a)).sqrt() / feddersen;
    Ok(PlateRun {
        sigma_c,
        first: first.unwrap_or(Real::NAN),
        first_at_tip,
        reference,
        griffith_lattice,
        s0: (s0_library, s0_hand),
        resistance,
        off_line,
        cohesive_cells,
        particles: qs.body.particle_count(),
        solves,
    })
}

/// Half-crack length of the Griffith plates (m) and their fracture energy (J/m²).
const GRIFFITH_A: Real = 0.1;
const GRIFFITH_G: Real = 100.0;

/// a/l of the coarse and the fine plate.
fn griffith_sizes(size: Size) -> [usize; 2] {
    match size {
        Size::Fast => [5, 10],
        Size::Full => [20, 40],
    }
}

/// The breaking strain of the Griffith plate at a/l = `a_cells` from the library
/// ([`Thresholds::for_body`], G_c through the stencil's crossing stiffness) and from the
/// hand derivation `s0 = √(8·G_c/(9·Y·l))` of docs/fracture.md.
///
/// # Errors
/// A message when the plate cannot be built.
pub fn griffith_breaking_strain(a_cells: usize) -> Fallible<(Real, Real)> {
    let l = GRIFFITH_A / a_cells as Real;
    let y = 1e9;
    let body = plate_body(
        Plate {
            a_cells,
            span: GRIFFITH_SPAN,
            layers: 0,
        },
        0,
        l,
        y,
        FractureThreshold::Energy(GRIFFITH_G),
    )?;
    let library = Thresholds::for_body(&body)?
        .and_then(|t| t.fracture)
        .ok_or("no breaking strain")?;
    Ok((library, (8.0 * GRIFFITH_G / (9.0 * y * l)).sqrt()))
}

/// One Griffith plate of [`griffith_probe`] (stresses in Pa).
#[derive(Clone, Debug, PartialEq)]
pub struct GriffithProbe {
    /// Largest remote stress reached before the crack had run 3 cells at each tip.
    pub sigma_c: Real,
    /// √(E'·G_c/(π·a)) / √sec(π·a/W).
    pub reference: Real,
    /// The remote stress at which the plate's energy release rate (from its compliance,
    /// cracks a ± l) equals G_c.
    pub own: Real,
    /// Remote stress at the first break.
    pub first: Real,
    /// (crack advance in cells at the shorter tip, remote stress the most stretched spring
    /// needs) of every state the crack passed through.
    pub resistance: Vec<(Real, Real)>,
    /// Springs broken off the mid-line.
    pub off_line: usize,
    /// Particles of the plate.
    pub particles: usize,
    /// Static solves.
    pub solves: usize,
}

/// One Griffith plate outside the case, for the studies of docs/fracture.md: a/l =
/// `a_cells`, `span` = [width, height] in units of a, load or displacement control; with
/// `layers` > 0 a 6 + 12 slab that many particles thick with a through crack (its reference is
/// the 2D one, E' = Y: only `own` and `sigma_c / own` mean something there). With `snapping`
/// the springs snap at the breaking strain that G_c gives ([`FractureThreshold::Energy`]);
/// otherwise they soften ([`FractureThreshold::Cohesive`], [`acme_sim::damage::Softening`]).
///
/// # Errors
/// A message when a plate cannot be built or solved.
pub fn griffith_probe(
    a_cells: usize,
    span: [usize; 2],
    layers: usize,
    displacement: bool,
    snapping: bool,
) -> Fallible<GriffithProbe> {
    let control = if displacement {
        Control::Displacement
    } else {
        Control::Load
    };
    let fracture = if snapping {
        FractureThreshold::Energy(GRIFFITH_G)
    } else {
        FractureThreshold::Cohesive(GRIFFITH_G)
    };
    let r = griffith_plate(
        Plate {
            a_cells,
            span,
            layers,
        },
        GRIFFITH_A,
        fracture,
        GRIFFITH_G,
        control,
    )?;
    Ok(GriffithProbe {
        sigma_c: r.sigma_c,
        reference: r.reference,
        own: r.griffith_lattice,
        first: r.first,
        resistance: r.resistance,
        off_line: r.off_line,
        particles: r.particles,
        solves: r.solves,
    })
}

/// `griffith` and `griffith-refinement` (modern, softening springs of G_c,
/// [`FractureThreshold::Cohesive`]).
///
/// Besides σ_c against the Griffith stress, each note gives the plate's own Griffith stress
/// (where the energy release rate from its compliance reaches G_c, which checks E', the
/// finite-width factor and the crack length of the reference) and σ_c over it: the lattice
/// trapping factor of the 4 + 4 lattice, which does not fall with a/l. The coarse plate is
/// also run under displacement control.
#[must_use]
pub fn griffith(size: Size) -> Vec<CaseResult> {
    let [coarse, fine] = griffith_sizes(size);
    let fracture = FractureThreshold::Cohesive(GRIFFITH_G);
    let check = Check::Relative(0.15);
    let runs = [coarse, fine].map(|n| {
        griffith_plate(
            Plate {
                a_cells: n,
                span: GRIFFITH_SPAN,
                layers: 0,
            },
            GRIFFITH_A,
            fracture,
            GRIFFITH_G,
            Control::Load,
        )
    });
    let grips = griffith_plate(
        Plate {
            a_cells: coarse,
            span: GRIFFITH_SPAN,
            layers: 0,
        },
        GRIFFITH_A,
        fracture,
        GRIFFITH_G,
        Control::Displacement,
    );
    let (e_plate, nu) = plate_moduli(1.0).unwrap_or((Real::NAN, Real::NAN));
    let mut out = Vec::new();
    for (i, (n, r)) in [coarse, fine].iter().zip(&runs).enumerate() {
        out.push(match r {
            Ok(r) => {
                let gl = r.griffith_lattice;
                let grips = match (&grips, i) {
                    (Ok(d), 0) => format!(
                        "; under displacement control σ_c = {:.4} × its own Griffith stress \
                         (other sizes and shapes: docs/fracture.md)",
                        d.sigma_c / d.griffith_lattice
                    ),
                    (Err(e), 0) => format!("; displacement control failed: {e}"),
                    _ => String::new(),
                };
                let note = format!(
                    "4 + 4 plate (lattice E' = {e_plate:.4} Y, ν = {nu:.4}, plane stress), a/l = {n}, {}a × {}a \
                     ({} particles), load control, {} solves; s0 = {:.5e} (hand 9/8 derivation {:.5e}); \
                     reference √(E'·G_c/(π·a))/√sec(π·a/W); first damage ({}) at {:.4} × reference; \
                     the plate's own Griffith stress (its compliance gives G = G_c) {:.4} × reference; \
                     σ_c = {:.4} × it (softening springs, cohesive length {:.1} cells; {} breaks off the mid-line){grips}",
                    GRIFFITH_SPAN[0],
                    GRIFFITH_SPAN[1],
                    r.particles,
                    r.solves,
                    r.s0.0,
                    r.s0.1,
                    if r.first_at_tip { "the tip axis springs" } else { "not the tip axis springs" },
                    r.first / r.reference,
                    gl / r.reference,
                    r.sigma_c / gl,
                    r.cohesive_cells,
                    r.off_line,
                );
                CaseResult::new("griffith", Mode::Modern, r.sigma_c, r.reference, check)
                    .with_note(note)
            }
            Err(e) => failed("griffith", Mode::Modern, Real::NAN, check, e),
        });
    }
    let check = Check::Relative(0.10);
    out.push(match &runs {
        [Ok(c), Ok(f)] => CaseResult::new(
            "griffith-refinement",
            Mode::Modern,
            f.sigma_c / c.sigma_c,
            1.0,
            check,
        )
        .with_note(format!(
            "σ_c(a/l = {fine}) / σ_c(a/l = {coarse}) at fixed a"
        )),
        _ => failed(
            "griffith-refinement",
            Mode::Modern,
            1.0,
            check,
            "a plate run failed",
        ),
    });
    out
}

/// `fracture-classic-mesh-dependence`: a fixed breaking strain (the strain the fracture
/// energy gives at the coarse cell size), plates at l and l/2.
#[must_use]
pub fn fracture_classic_mesh_dependence(size: Size) -> CaseResult {
    const CASE: &str = "fracture-classic-mesh-dependence";
    let check = Check::Relative(0.10);
    let [coarse, fine] = griffith_sizes(size);
    let l = GRIFFITH_A / coarse as Real;
    // 4 + 4: G = 9/8·Y·l·s², so s = √(8G/(9Yl)) matches G_c at the coarse size.
    let s = (8.0 * GRIFFITH_G / (9.0 * 1e9 * l)).sqrt();
    let fracture = FractureThreshold::Strain(s);
    let runs = [coarse, fine].map(|n| {
        griffith_plate(
            Plate {
                a_cells: n,
                span: GRIFFITH_SPAN,
                layers: 0,
            },
            GRIFFITH_A,
            fracture,
            GRIFFITH_G,
            Control::Load,
        )
    });
    match &runs {
        [Ok(c), Ok(f)] => CaseResult::expected_fail(CASE, Mode::Classic, f.sigma_c / c.sigma_c, 1.0, check)
            .with_note(format!(
                "fixed breaking strain {s:.3e}: σ_c(a/l = {fine}) / σ_c(a/l = {coarse}); toughness ∝ l predicts √½ = 0.707 \
                 (σ_c/reference {:.3} and {:.3})",
                c.sigma_c / c.reference,
                f.sigma_c / f.reference
            )),
        _ => failed(CASE, Mode::Classic, 1.0, check, "a plate run failed"),
    }
}

/// Connected components by repeated relaxation of labels over the springs: the naive oracle.
fn naive_components(n: usize, ends: &[[u32; 2]]) -> Vec<u32> {
    let mut label: Vec<u32> = (0..n as u32).collect();
    loop {
        let mut changed = false;
        for &[a, b] in ends {
            let m = label[a as usize].min(label[b as usize]);
            for p in [a, b] {
                if label[p as usize] != m {
                    label[p as usize] = m;
                    changed = true;
                }
            }
        }
        if !changed {
            return label;
        }
    }
}

/// `split-conservation`: a spinning, translating block whose halves fly apart.
#[must_use]
pub fn split_conservation(size: Size) -> CaseResult {
    const CASE: &str = "split-conservation";
    let check = Check::Absolute(1e-12);
    let cells = match size {
        Size::Fast => [8, 4, 4],
        Size::Full => [16, 8, 8],
    };
    let run = || -> Fallible<CaseResult> {
        let l = 0.01;
        let m = material(
            "block",
            1e6,
            DentThreshold::None,
            FractureThreshold::Strain(0.02),
        );
        let mut body = Body::from_grid(
            &block_grid(Dim::Three, cells, l),
            &m,
            &LatticeOptions::modern(),
        )?;
        // Cut across x at the middle, except the springs of one particle column (a ligament).
        let xc = cells[0] as i32 / 2;
        let cut: Vec<u32> = (0..body.spring_count())
            .filter(|&s| {
                let [a, b] = body.springs.ends[s];
                let (sa, sb) = (
                    body.particles.site[a as usize],
                    body.particles.site[b as usize],
                );
                let crosses = sa[0].min(sb[0]) < xc && sa[0].max(sb[0]) >= xc;
                let ligament = [sa, sb].iter().all(|s| s[1] == 1 && s[2] == 1);
                crosses && !ligament
            })
            .map(|s| s as u32)
            .collect();
        body.remove_springs(&cut)?;
        body.reclassify_exposed();
        body.set_velocity(Vector::new(0.3, -0.2, 0.1), Vector::new(2.0, -1.0, 3.0))?;
        // Halves pulled apart at 1 m/s on top of the rigid motion.
        for (v, s) in body.particles.velocity.iter_mut().zip(&body.particles.site) {
            v.x += if s[0] < xc { -0.5 } else { 0.5 };
        }
        let totals = |sim: &Simulation| {
            let (mut n, mut mass, mut p, mut ang, mut scale_p, mut scale_l) =
                (0usize, 0.0, Vector::ZERO, Vector::ZERO, 0.0, 0.0);
            for (_, b) in sim.scene().iter() {
                n += b.particle_count();
                mass += b.total_mass();
                p += b.momentum();
                ang += b.angular_momentum_about(Vector::ZERO);
                for ((x, v), m) in b
                    .particles
                    .position
                    .iter()
                    .zip(&b.particles.velocity)
                    .zip(&b.particles.mass)
                {
                    scale_p += m * v.length();
                    scale_l += m * x.length() * v.length();
                }
            }
            (n, mass, p, ang, scale_p, scale_l)
        };
        let mut scene =
            acme_core::Scene::with_extents(Dim::Three, (Vector::splat(-1.0), Vector::splat(1.0)))?;
        scene.insert(body)?;
        let mut sim = Simulation::new(
            scene,
            SimConfig {
                contact: ContactModel::Bumper { tolerance: None },
                ..SimConfig::modern()
            },
        )?;
        let (n0, m0, p0, l0, sp, sl) = totals(&sim);
        for _ in 0..5000 {
            let parents: HashMap<_, Body> =
                sim.scene().iter().map(|(h, b)| (h, b.clone())).collect();
            sim.step()?;
            let events = sim.drain_events();
            let Some((parent, pieces)) = events.iter().find_map(|e| match e {
                Event::Split { parent, pieces, .. } => Some((*parent, pieces.clone())),
                _ => None,
            }) else {
                continue;
            };
            // The oracle: the parent's springs less those that broke this step.
            let before = &parents[&parent];
            let broken: Vec<u32> = events
                .iter()
                .filter_map(|e| match e {
                    Event::Fractured { body, spring, .. } if *body == parent => Some(*spring),
                    _ => None,
                })
                .collect();
            let mut oracle_body = before.clone();
            oracle_body.remove_springs(&broken)?;
            let label = naive_components(oracle_body.particle_count(), &oracle_body.springs.ends);
            let mut oracle: HashMap<u32, Vec<[i32; 3]>> = HashMap::new();
            for (p, &c) in label.iter().enumerate() {
                oracle.entry(c).or_default().push(before.particles.site[p]);
            }
            let mut want: Vec<Vec<[i32; 3]>> = oracle.into_values().collect();
            let mut got: Vec<Vec<[i32; 3]>> = pieces
                .iter()
                .map(|h| {
                    sim.scene()
                        .get(*h)
                        .map(|b| b.particles.site.clone())
                        .unwrap_or_default()
                })
                .collect();
            for v in want.iter_mut().chain(got.iter_mut()) {
                v.sort_unstable();
            }
            want.sort();
            got.sort();
            let (n1, m1, p1, l1, _, _) = totals(&sim);
            let same = want == got && n1 == n0;
            let err = [
                (m1 - m0).abs() / m0,
                (p1 - p0).length() / sp,
                (l1 - l0).length() / sl,
            ]
            .into_iter()
            .fold(0.0, Real::max);
            let measured = if same { err } else { 1.0 };
            return Ok(CaseResult::new(CASE, Mode::Modern, measured, 0.0, check).with_note(format!(
                "6 + 12 block {}×{}×{} spinning, halves pulled apart, ligament breaks at step {}: \
                 {} pieces ({}), particle count {} → {}, pieces {} the naive components; \
                 largest relative error of mass, momentum, angular momentum shown",
                cells[0],
                cells[1],
                cells[2],
                sim.steps(),
                pieces.len(),
                got.iter().map(|v| v.len().to_string()).collect::<Vec<_>>().join(" + "),
                n0,
                n1,
                if want == got { "equal" } else { "differ from" }
            )));
        }
        Err("the block never split".into())
    };
    run().unwrap_or_else(|e| failed(CASE, Mode::Modern, 0.0, check, &e))
}
