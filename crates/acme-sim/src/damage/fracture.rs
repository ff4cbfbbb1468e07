//! The per-body pass of a step: thresholds resolved for the body's lattice, then every
//! spring checked for fracture first and for a dent second.

use acme_core::{Body, DentThreshold, FractureThreshold, Mode};
use acme_shape::Real;

#[cfg(feature = "parallel")]
use rayon::prelude::*;

use super::plasticity::{DentRule, yield_strain_factor};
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
    pub fracture: Option<Real>,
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
        Ok(Some(Self {
            dent,
            rule: DentRule::for_mode(body.options.mode),
            fracture,
            fracture_in_compression: body.options.mode == Mode::Classic,
        }))
    }

    /// What happens to one spring: its new rest length if it dents, `Err(())` if it breaks.
    #[inline]
    fn judge(&self, length: Real, rest: Real, built: Real, family: usize) -> Verdict {
        if let Some(f) = self.fracture {
            let strain = (length - built) / built;
            if strain > f || (self.fracture_in_compression && -strain > f) {
                return Verdict::Break;
            }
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
    Break,
}

/// What the pass did to one body.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DamageReport {
    /// Number of springs that dented.
    pub dented: usize,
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
    /// changed (a dent moves the rest length toward the length, which releases energy).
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
    let (x, site) = (&body.particles.position, &body.particles.site);
    let ends = &body.springs.ends;
    let stiffness = &body.springs.stiffness;
    // Each spring is judged on its own, so the parallel path gives the serial result exactly.
    // A verdict carries the change of the spring's energy ½·k·(length − rest)².
    let judge = |(s, rest): (usize, &mut Real)| -> Option<(u32, bool, Real)> {
        let [a, b] = ends[s];
        let (a, b) = (a as usize, b as usize);
        if affected.is_some_and(|f| !f[a] && !f[b]) {
            return None;
        }
        let (sa, sb) = (site[a], site[b]);
        let family = (0..3).map(|i| (sb[i] - sa[i]).pow(2)).sum::<i32>() as usize;
        let built = (family as Real).sqrt() * l;
        let length = (x[b] - x[a]).length();
        let energy = |r: Real| 0.5 * stiffness[s] * (length - r) * (length - r);
        match thresholds.judge(length, *rest, built, family.clamp(1, 3) - 1) {
            Verdict::Keep => None,
            Verdict::Dent(new) => {
                let change = energy(new) - energy(*rest);
                *rest = new;
                Some((s as u32, false, change))
            }
            Verdict::Break => Some((s as u32, true, -energy(*rest))),
        }
    };
    let rest = &mut body.springs.rest_length;
    #[cfg(feature = "parallel")]
    let changed: Vec<(u32, bool, Real)> = if rest.len() >= PARALLEL_MIN_SPRINGS {
        rest.par_iter_mut().enumerate().filter_map(judge).collect()
    } else {
        rest.iter_mut().enumerate().filter_map(judge).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let changed: Vec<(u32, bool, Real)> = rest.iter_mut().enumerate().filter_map(judge).collect();

    let mut report = DamageReport::default();
    for (s, broke, change) in changed {
        report.spring_energy_change += change;
        if broke {
            report.broken.push(s);
            report.broken_ends.push(body.springs.ends[s as usize]);
        } else {
            report.dented += 1;
        }
    }
    if !report.broken.is_empty() {
        body.remove_springs(&report.broken)?;
        report.exposed = body.reclassify_exposed();
        report.retied_patches = retie_cut_patches(body, &report.broken_ends);
    }
    Ok(report)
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
}
