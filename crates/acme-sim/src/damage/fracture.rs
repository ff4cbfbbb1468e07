//! The per-body pass of a step: thresholds resolved for the body's lattice, then every
//! spring checked for fracture first and for a dent second.

use acme_core::{Body, DentThreshold, FractureThreshold, Mode};
use acme_shape::Real;

#[cfg(feature = "parallel")]
use rayon::prelude::*;

use super::plasticity::{DentRule, yield_strain_factor};
use super::softening::Softening;
use super::split::retie_cut_patches;
use crate::SimError;

/// Bodies with fewer springs than this are checked serially.
#[cfg(feature = "parallel")]
const PARALLEL_MIN_SPRINGS: usize = 32_768;

/// A body's dent and fracture thresholds, resolved for its lattice (stencil, cell size, mode).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    /// Dent strain of the axis, face-diagonal and body-diagonal springs (indexed by
    /// `|offset|² − 1`), or `None` when the body never dents. A given strain applies to every
    /// spring; a yield stress gives each family its [`yield_strain_factor`] of σ_y / Y.
    pub dent: Option<[Real; 3]>,
    /// How dented springs move.
    pub rule: DentRule,
    /// Breaking strain (a fraction of the as-built length), or `None` when nothing breaks.
    /// With [`softening`](Self::softening) it is the strain of the snapping spring that would
    /// hold the same energy, s0 = √(s_p·s_f); springs then break at the failure strain.
    pub fracture: Option<Real>,
    /// The softening law of a modern body whose material gives a cohesive fracture energy
    /// ([`FractureThreshold::Cohesive`]): springs soften past its peak strain and break at its
    /// failure strain. `None` for snapping springs (classic mode, a given strain or
    /// [`FractureThreshold::Energy`]).
    pub softening: Option<Softening>,
    /// Whether a spring also breaks when compressed by the breaking strain (classic: the
    /// thesis breaks on any change of separation; modern: tension only, as the fracture energy
    /// is a mode-I quantity).
    pub fracture_in_compression: bool,
}

impl Thresholds {
    /// The thresholds of `body`, or `None` when its material sets neither (the pass is then
    /// skipped). The dent rule and compression rule follow the body's lattice mode
    /// ([`acme_core::LatticeOptions::mode`]).
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] (field `material.fracture`) when the breaking strain
    /// derived from a fracture energy at this cell size is not above the largest dent strain
    /// (a material given two strains is checked when it is built); [`SimError::Core`] for a
    /// stencil the body's dimension lacks.
    pub fn for_body(body: &Body) -> Result<Option<Self>, SimError> {
        let m = &body.material;
        if m.dent() == DentThreshold::None && m.fracture() == FractureThreshold::None {
            return Ok(None);
        }
        let stencil = body.options.stencil;
        let dent = match m.dent() {
            DentThreshold::None => None,
            DentThreshold::Strain(s) => Some([s; 3]),
            DentThreshold::YieldStress(sy) => {
                let eps = sy / m.young_modulus();
                let nu = stencil.poisson_ratio(body.dim)?;
                Some([[1, 0, 0], [1, 1, 0], [1, 1, 1]].map(|o| eps * yield_strain_factor(o, nu)))
            }
        };
        let fracture = m.fracture_strain(stencil, body.dim, body.cell_size)?;
        if let (Some(d), Some(f)) = (dent, fracture) {
            let largest = d.iter().copied().fold(0.0, Real::max);
            if f <= largest {
                return Err(SimError::InvalidParameter {
                    field: "material.fracture",
                    reason: format!(
                        "body `{}`: breaking strain {f:e} (from the fracture energy at cell size {:e} m) \
                         is not above the dent strain {largest:e}",
                        body.name, body.cell_size
                    ),
                });
            }
        }
        let modern = body.options.mode == Mode::Modern;
        let softening = match (m.fracture(), fracture) {
            (FractureThreshold::Cohesive(_), Some(s0)) if modern => {
                Some(Softening::for_breaking_strain(s0)?)
            }
            _ => None,
        };
        Ok(Some(Self {
            dent,
            rule: DentRule::for_mode(body.options.mode),
            fracture,
            softening,
            fracture_in_compression: !modern,
        }))
    }

    /// What happens to one spring of damage `damage`: its new rest length if it dents, its
    /// new damage if it softens, a break.
    #[inline]
    fn judge(&self, length: Real, rest: Real, built: Real, family: usize, damage: Real) -> Verdict {
        let strain = (length - built) / built;
        if let Some(law) = self.softening {
            // Damage grows only when the strain passes the largest reached so far.
            let reached = law.strain_of_damage(damage);
            if strain >= law.failure {
                return Verdict::Break;
            }
            if strain > reached {
                return Verdict::Soften(law.damage(strain));
            }
        } else if let Some(f) = self.fracture
            && (strain > f || (self.fracture_in_compression && -strain > f))
        {
            return Verdict::Break;
        }
        if let Some(d) = self.dent
            && let Some(new) = self.rule.dented_rest_length(length, rest, built, d[family])
        {
            return Verdict::Dent(new);
        }
        Verdict::Keep
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Verdict {
    Keep,
    Dent(Real),
    Soften(Real),
    Break,
}

/// What the pass did to one body.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DamageReport {
    /// Number of springs that dented.
    pub dented: usize,
    /// Number of springs whose damage grew (softening springs past their peak, not broken).
    pub softened: usize,
    /// The springs that broke, as indices into the spring list before they were removed,
    /// ascending.
    pub broken: Vec<u32>,
    /// Their end particles, in the same order.
    pub broken_ends: Vec<[u32; 2]>,
    /// Interior particles the broken springs exposed (now peripheral), ascending.
    pub exposed: Vec<u32>,
    /// Embedded-surface patches whose dual cell the broken springs cut, tied again to an
    /// intact cell (those with none left around them keep their tie).
    pub retied_patches: usize,
    /// The change of the springs' elastic energy the pass made (J, at the current lengths):
    /// minus what the broken springs held, plus what the new rest lengths of the dented ones
    /// changed (a dent moves the rest length toward the length, which releases energy), plus
    /// what the softened springs lost with their stiffness (never a gain).
    pub spring_energy_change: Real,
}

/// Checks every spring of `body` against `thresholds` at the current positions: a spring past
/// the breaking strain is removed (fracture comes first, so a spring past both thresholds in
/// one step breaks), any other spring past the dent strain dents. Then the interior particles
/// that lost an axis spring become peripheral, and the surface patches whose dual cell a broken
/// spring cut are tied to an intact cell again where one is left.
///
/// With `affected` (the classic affected front), springs with both ends unaffected are
/// skipped: such particles have moved rigidly, so their springs cannot have changed.
///
/// # Errors
/// [`SimError::InvalidParameter`] when `affected` does not have one entry per particle.
pub fn damage_body(
    body: &mut Body,
    thresholds: &Thresholds,
    affected: Option<&[bool]>,
) -> Result<DamageReport, SimError> {
    if let Some(a) = affected
        && a.len() != body.particle_count()
    {
        return Err(SimError::InvalidParameter {
            field: "affected",
            reason: format!("{} flags for {} particles", a.len(), body.particle_count()),
        });
    }
    let l = body.cell_size;
    let n = body.springs.len();
    // The first softening spring of a body gives it a damage entry per spring.
    if thresholds.softening.is_some() && body.springs.damage.len() != n {
        body.springs.damage.clear();
        body.springs.damage.resize(n, 0.0);
    }
    let (x, site) = (&body.particles.position, &body.particles.site);
    let ends = &body.springs.ends;
    // Each spring is judged on its own, so the parallel path gives the serial result exactly.
    // A verdict carries the change of the spring's energy ½·k·(length − rest)².
    let judge = |(s, ((rest, k), damage)): (usize, ((&mut Real, &mut Real), &mut Real))| -> Option<(u32, Change, Real)> {
        let [a, b] = ends[s];
        let (a, b) = (a as usize, b as usize);
        if affected.is_some_and(|f| !f[a] && !f[b]) {
            return None;
        }
        let (sa, sb) = (site[a], site[b]);
        let family = (0..3).map(|i| (sb[i] - sa[i]).pow(2)).sum::<i32>() as usize;
        let built = (family as Real).sqrt() * l;
        let length = (x[b] - x[a]).length();
        let stretch = |r: Real| (length - r) * (length - r);
        match thresholds.judge(length, *rest, built, family.clamp(1, 3) - 1, *damage) {
            Verdict::Keep => None,
            Verdict::Dent(new) => {
                let change = 0.5 * *k * (stretch(new) - stretch(*rest));
                *rest = new;
                Some((s as u32, Change::Dent, change))
            }
            Verdict::Soften(new) => {
                // The secant stiffness at the new damage, from the undamaged one.
                let softened = *k * (1.0 - new) / (1.0 - *damage);
                let change = 0.5 * (softened - *k) * stretch(*rest);
                (*k, *damage) = (softened, new);
                Some((s as u32, Change::Soften, change))
            }
            Verdict::Break => Some((s as u32, Change::Break, -0.5 * *k * stretch(*rest))),
        }
    };
    let (rest_length, stiffness, damage) = (
        &mut body.springs.rest_length,
        &mut body.springs.stiffness,
        &mut body.springs.damage,
    );
    #[cfg(feature = "parallel")]
    let changed: Vec<(u32, Change, Real)> = if n >= PARALLEL_MIN_SPRINGS {
        judged_parallel(rest_length, stiffness, damage, judge)
    } else {
        judged_serial(rest_length, stiffness, damage, judge)
    };
    #[cfg(not(feature = "parallel"))]
    let changed: Vec<(u32, Change, Real)> = judged_serial(rest_length, stiffness, damage, judge);

    let mut report = DamageReport::default();
    for (s, what, change) in changed {
        report.spring_energy_change += change;
        match what {
            Change::Break => {
                report.broken.push(s);
                report.broken_ends.push(body.springs.ends[s as usize]);
            }
            Change::Dent => report.dented += 1,
            Change::Soften => report.softened += 1,
        }
    }
    if !report.broken.is_empty() {
        body.remove_springs(&report.broken)?;
        report.exposed = body.reclassify_exposed();
        report.retied_patches = retie_cut_patches(body, &report.broken_ends);
    }
    Ok(report)
}

/// What the pass did to one spring.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Change {
    Dent,
    Soften,
    Break,
}

type Judged = Option<(u32, Change, Real)>;

/// The verdicts of every spring in order; a body without damage entries (`damage` empty) is
/// judged at damage 0.
fn judged_serial<F>(
    rest: &mut [Real],
    k: &mut [Real],
    damage: &mut [Real],
    judge: F,
) -> Vec<(u32, Change, Real)>
where
    F: Fn((usize, ((&mut Real, &mut Real), &mut Real))) -> Judged,
{
    if damage.is_empty() {
        return rest
            .iter_mut()
            .zip(k.iter_mut())
            .enumerate()
            .filter_map(|(s, rk)| {
                let mut zero = 0.0;
                judge((s, (rk, &mut zero)))
            })
            .collect();
    }
    rest.iter_mut()
        .zip(k.iter_mut())
        .zip(damage.iter_mut())
        .enumerate()
        .filter_map(judge)
        .collect()
}

/// [`judged_serial`] over rayon: the same verdicts in the same order.
#[cfg(feature = "parallel")]
fn judged_parallel<F>(
    rest: &mut [Real],
    k: &mut [Real],
    damage: &mut [Real],
    judge: F,
) -> Vec<(u32, Change, Real)>
where
    F: Fn((usize, ((&mut Real, &mut Real), &mut Real))) -> Judged + Sync + Send,
{
    if damage.is_empty() {
        return rest
            .par_iter_mut()
            .zip(k.par_iter_mut())
            .enumerate()
            .filter_map(|(s, rk)| {
                let mut zero = 0.0;
                judge((s, (rk, &mut zero)))
            })
            .collect();
    }
    rest.par_iter_mut()
        .zip(k.par_iter_mut())
        .zip(damage.par_iter_mut())
        .enumerate()
        .filter_map(judge)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use acme_core::statics::block_grid;
    use acme_core::{LatticeOptions, Material, ParticleClass};
    use acme_shape::Dim;

    fn bar(dent: DentThreshold, fracture: FractureThreshold, options: LatticeOptions) -> Body {
        let m = Material::builder("bar")
            .density(1000.0)
            .young_modulus(1e6)
            .dent(dent)
            .fracture(fracture)
            .build()
            .unwrap();
        Body::from_grid(&block_grid(Dim::Three, [4, 3, 3], 0.01), &m, &options).unwrap()
    }

    fn stretch_x(body: &mut Body, strain: Real) {
        let (o, l) = (body.lattice_origin.x, body.cell_size);
        for (x, s) in body.particles.position.iter_mut().zip(&body.particles.site) {
            x.x = o + (1.0 + strain) * s[0] as Real * l;
        }
    }

    #[test]
    fn no_thresholds_no_pass() {
        let b = bar(
            DentThreshold::None,
            FractureThreshold::None,
            LatticeOptions::modern(),
        );
        assert_eq!(Thresholds::for_body(&b).unwrap(), None);
    }

    #[test]
    fn a_spring_past_both_thresholds_breaks() {
        let mut b = bar(
            DentThreshold::Strain(0.01),
            FractureThreshold::Strain(0.05),
            LatticeOptions::classic(),
        );
        let th = Thresholds::for_body(&b).unwrap().unwrap();
        let springs = b.spring_count();
        // 6 % along x: every x spring is past both thresholds, the others unchanged.
        stretch_x(&mut b, 0.06);
        let r = damage_body(&mut b, &th, None).unwrap();
        let x_springs = 3 * 3 * 3;
        assert_eq!(r.broken.len(), x_springs);
        assert_eq!(r.dented, 0);
        assert_eq!(b.spring_count(), springs - x_springs);
        // Every particle lost an x spring: all are peripheral now.
        assert!(
            b.particles
                .class
                .iter()
                .all(|c| *c == ParticleClass::Peripheral)
        );
    }

    #[test]
    fn yield_stress_gives_family_thresholds() {
        let b = bar(
            DentThreshold::YieldStress(1e4),
            FractureThreshold::None,
            LatticeOptions::modern(),
        );
        let th = Thresholds::for_body(&b).unwrap().unwrap();
        let d = th.dent.unwrap();
        // ε_y = 1e4 / 1e6; face diagonals 3/8 of it (ν = 1/4).
        assert!((d[0] - 0.01).abs() < 1e-15 && (d[1] - 0.00375).abs() < 1e-15);
        assert_eq!(th.rule, DentRule::ReturnMap);
        assert!(!th.fracture_in_compression);
    }

    #[test]
    fn energy_threshold_below_dent_is_rejected() {
        // s0 = sqrt(G/(1.8 Y l)) = sqrt(1/(1.8e4)) ≈ 0.0075 < 0.01: refused when the body is
        // built (the lattice fixes the strain), naming both strains.
        let m = Material::builder("bar")
            .density(1000.0)
            .young_modulus(1e6)
            .dent(DentThreshold::Strain(0.01))
            .fracture(FractureThreshold::Energy(1.0))
            .build()
            .unwrap();
        let grid = block_grid(Dim::Three, [4, 3, 3], 0.01);
        match Body::from_grid(&grid, &m, &LatticeOptions::modern()) {
            Err(acme_core::CoreError::FractureNotAboveDent { dent, fracture }) => {
                assert_eq!(dent, 0.01);
                assert!(fracture < dent, "{fracture}");
            }
            Err(other) => panic!("{other}"),
            Ok(_) => panic!("built"),
        }
        // A body edited to such a material after it was built is refused at the step.
        let mut b = bar(
            DentThreshold::Strain(0.01),
            FractureThreshold::None,
            LatticeOptions::modern(),
        );
        b.material = m;
        let e = Thresholds::for_body(&b).unwrap_err();
        assert!(
            matches!(
                e,
                SimError::InvalidParameter {
                    field: "material.fracture",
                    ..
                }
            ),
            "{e}"
        );
    }

    #[test]
    fn modern_fracture_is_tension_only() {
        let mut b = bar(
            DentThreshold::None,
            FractureThreshold::Strain(0.05),
            LatticeOptions::modern(),
        );
        let th = Thresholds::for_body(&b).unwrap().unwrap();
        stretch_x(&mut b, -0.08);
        let r = damage_body(&mut b, &th, None).unwrap();
        assert!(r.broken.is_empty());
        let mut c = bar(
            DentThreshold::None,
            FractureThreshold::Strain(0.05),
            LatticeOptions::classic(),
        );
        let th = Thresholds::for_body(&c).unwrap().unwrap();
        stretch_x(&mut c, -0.08);
        assert_eq!(damage_body(&mut c, &th, None).unwrap().broken.len(), 27);
    }

    #[test]
    fn unaffected_springs_are_skipped() {
        let mut b = bar(
            DentThreshold::Strain(0.01),
            FractureThreshold::None,
            LatticeOptions::modern(),
        );
        let th = Thresholds::for_body(&b).unwrap().unwrap();
        stretch_x(&mut b, 0.02);
        let none = vec![false; b.particle_count()];
        assert_eq!(damage_body(&mut b, &th, Some(&none)).unwrap().dented, 0);
        let all = vec![true; b.particle_count()];
        assert!(damage_body(&mut b, &th, Some(&all)).unwrap().dented > 0);
        let short = vec![true; 3];
        assert!(damage_body(&mut b, &th, Some(&short)).is_err());
    }

    /// A single modern spring pulled slowly through its law: the energy the pass books as lost
    /// (its stiffness drops, then what it holds when it breaks) converges to the triangle of
    /// the law, ½·k0·(s0·r0)², its share of G_c (§3), from above, and no pass ever adds energy.
    #[test]
    fn a_softening_spring_dissipates_its_share_of_the_fracture_energy() {
        let m = Material::builder("bar")
            .density(1000.0)
            .young_modulus(1e6)
            .fracture(FractureThreshold::Cohesive(2.0))
            .build()
            .unwrap();
        let l = 0.01;
        let grid = block_grid(Dim::Two, [2, 1, 1], l);
        for increments in [1_000, 10_000, 100_000] {
            let mut b = Body::from_grid(&grid, &m, &LatticeOptions::modern()).unwrap();
            assert_eq!(b.spring_count(), 1);
            let th = Thresholds::for_body(&b).unwrap().unwrap();
            let law = th.softening.unwrap();
            let s0 = th.fracture.unwrap();
            assert!((law.peak * law.failure / (s0 * s0) - 1.0).abs() < 1e-14);
            let k0 = b.springs.stiffness[0];
            let held = 0.5 * k0 * (s0 * l) * (s0 * l);
            let (x0, mut lost, mut step) = (b.particles.position[1].x, 0.0, 0);
            while b.spring_count() == 1 {
                step += 1;
                let strain = 1.2 * law.failure * step as Real / increments as Real;
                b.particles.position[1].x = x0 + strain * l;
                let r = damage_body(&mut b, &th, None).unwrap();
                assert!(r.spring_energy_change <= 0.0, "a pass added energy");
                lost -= r.spring_energy_change;
                if b.spring_count() == 1 && strain > law.peak {
                    // The secant stiffness is the law's at the strain reached.
                    let want = k0 * (1.0 - law.damage(strain));
                    // (The ratio of successive secants carries round-off, worst near D = 1.)
                    assert!((b.springs.stiffness[0] / want - 1.0).abs() < 1e-9);
                }
            }
            let error = lost / held - 1.0;
            println!("{increments} increments: dissipated / ½k0(s0·r0)² − 1 = {error:e}");
            // The pass drops the stiffness at the strain reached, after the spring was loaded
            // along the previous secant (above the law): an excess of order 1/increments.
            assert!(
                error >= -1e-12 && error < 5.0 / increments as Real,
                "{error}"
            );
        }
    }
}
