//! The grid from an accuracy target: how fine a lattice must be for an impact's contact time,
//! peak force or approach to be within a tolerance of Hertz's, from the error laws measured by
//! the accuracy sweep (`cargo run --release --example accuracy`, docs/accuracy.md).
//!
//! # The error law
//! The sweep runs the Hertz impact of two identical spheres (rubber and steel, VALIDATION.md
//! §1) at 5 to 40 cells per radius, with the sphere centres on a lattice site and on a cell
//! corner, in the default configuration. The error of each quantity is governed by how many
//! cells span the Hertz contact radius, x = a_max / l, and by how strained the contact is,
//! s = a_max / R* (R* the effective radius): the rubber case is s = 0.318, the steel one
//! s = 0.064. At each s the worse alignment's |error| is bounded by a power law
//!
//! ```text
//! |error| ≤ C · x^(−p)
//! ```
//!
//! fitted by least squares in log–log and then raised until every measured point lies on or
//! under it ([`ErrorLaw::fit`]), so the law is an upper bound over the sweep, not a mean.
//! Between the measured contact strains ln C and p are interpolated linearly in ln s; outside
//! them, or past the fitted range of x, the nearest law is used and the prediction says it is
//! an extrapolation ([`Prediction::extrapolated`]).
//!
//! ```
//! use acme_sim::analysis::accuracy::{AccuracyTarget, ErrorModel, ImpactQuantity};
//! use acme_sim::analysis::{ElasticSphere, HertzReference};
//!
//! // Rubber spheres of 5 cm meeting at 0.3 m/s, contact time within 5 %.
//! let rubber = ElasticSphere { radius: 0.05, young_modulus: 10e6, poisson: 0.25, density: 1100.0 };
//! let hertz = HertzReference::identical_spheres(&rubber, 0.3)?;
//! let target = AccuracyTarget::new(ImpactQuantity::ContactDuration, 0.05)?;
//! let choice = ErrorModel::measured().resolution_for(&target, &hertz, rubber.radius)?;
//! assert!(choice.expected_error <= 0.05);
//! println!("{choice}");
//! # Ok::<(), acme_sim::analysis::AnalysisError>(())
//! ```

use std::fmt;

use acme_shape::Real;
use serde::{Deserialize, Serialize};

use super::{AnalysisError, HertzReference, positive};

/// A quantity of an impact that an accuracy target names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ImpactQuantity {
    /// The contact time t_c.
    ContactDuration,
    /// The peak contact force F_max.
    PeakForce,
    /// The largest approach of the centres δ_max.
    Approach,
}

impl ImpactQuantity {
    /// The three, in the order of the accuracy tables.
    pub const ALL: [ImpactQuantity; 3] = [
        ImpactQuantity::ContactDuration,
        ImpactQuantity::PeakForce,
        ImpactQuantity::Approach,
    ];

    /// The symbol of the tables: `t_c`, `F_max`, `δ_max`.
    #[must_use]
    pub fn symbol(self) -> &'static str {
        match self {
            ImpactQuantity::ContactDuration => "t_c",
            ImpactQuantity::PeakForce => "F_max",
            ImpactQuantity::Approach => "δ_max",
        }
    }
}

impl fmt::Display for ImpactQuantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

/// One measured error: a run at `cells_across_contact` = a_max / l and contact strain
/// `contact_strain` = a_max / R* whose quantity was off by `error` (relative, either sign).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation {
    /// Cells across the Hertz contact radius, a_max / l.
    pub cells_across_contact: Real,
    /// The contact's strain a_max / R*.
    pub contact_strain: Real,
    /// The relative error (measured / Hertz − 1).
    pub error: Real,
}

/// |error| ≤ `coefficient` · x^(−`exponent`), x = a_max / l, at one contact strain.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ErrorLaw {
    /// The quantity whose error it bounds.
    pub quantity: ImpactQuantity,
    /// The contact strain a_max / R* it was measured at.
    pub contact_strain: Real,
    /// C.
    pub coefficient: Real,
    /// p (positive: the error falls as the lattice is refined).
    pub exponent: Real,
    /// The smallest and largest x of the runs it was fitted to.
    pub fitted_range: (Real, Real),
}

impl ErrorLaw {
    /// Fits the law to `observations` of `quantity`, all at one contact strain: the exponent by
    /// least squares of ln |error| on ln x, then the coefficient raised until no observation
    /// lies above the law.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidParameter`] (`observations`) for fewer than three usable points
    /// (positive finite x and a finite non-zero error), for points at different contact
    /// strains (beyond 1e-9 relative), or for errors that do not fall with refinement (a
    /// fitted exponent that is not positive).
    pub fn fit(
        quantity: ImpactQuantity,
        observations: &[Observation],
    ) -> Result<Self, AnalysisError> {
        let bad = |reason: String| AnalysisError::InvalidParameter {
            field: "observations",
            reason,
        };
        let usable: Vec<&Observation> = observations
            .iter()
            .filter(|o| {
                o.cells_across_contact.is_finite()
                    && o.cells_across_contact > 0.0
                    && o.error.is_finite()
                    && o.error != 0.0
            })
            .collect();
        if usable.len() < 3 {
            return Err(bad(format!(
                "{} usable points of {quantity} (at least 3 needed)",
                usable.len()
            )));
        }
        let strain = positive("observations.contact_strain", usable[0].contact_strain)?;
        if let Some(o) = usable
            .iter()
            .find(|o| ((o.contact_strain - strain) / strain).abs() > 1e-9)
        {
            return Err(bad(format!(
                "points at contact strains {strain} and {}: fit one strain at a time",
                o.contact_strain
            )));
        }
        let pts: Vec<(Real, Real)> = usable
            .iter()
            .map(|o| (o.cells_across_contact.ln(), o.error.abs().ln()))
            .collect();
        let n = pts.len() as Real;
        let (mx, my) = pts
            .iter()
            .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x / n, b + y / n));
        let sxx: Real = pts.iter().map(|&(x, _)| (x - mx) * (x - mx)).sum();
        let sxy: Real = pts.iter().map(|&(x, y)| (x - mx) * (y - my)).sum();
        if sxx <= 0.0 {
            return Err(bad("every point is at the same resolution".into()));
        }
        let exponent = -sxy / sxx;
        if exponent.is_nan() || exponent <= 0.0 {
            return Err(bad(format!(
                "the {quantity} error does not fall with refinement (fitted exponent {exponent:.3})"
            )));
        }
        // The envelope: the smallest C with every point on or under C·x^(−p).
        let ln_c = pts
            .iter()
            .map(|&(x, y)| y + exponent * x)
            .fold(Real::NEG_INFINITY, Real::max);
        let (lo, hi) = usable
            .iter()
            .fold((Real::INFINITY, 0.0), |(a, b): (Real, Real), o| {
                (a.min(o.cells_across_contact), b.max(o.cells_across_contact))
            });
        Ok(Self {
            quantity,
            contact_strain: strain,
            coefficient: ln_c.exp(),
            exponent,
            fitted_range: (lo, hi),
        })
    }

    /// The law's bound on |error| at `cells_across_contact` cells across the contact radius.
    #[must_use]
    pub fn error_at(&self, cells_across_contact: Real) -> Real {
        self.coefficient * cells_across_contact.powf(-self.exponent)
    }
}

impl fmt::Display for ErrorLaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: |error| ≤ {:.4}·(a/l)^(−{:.3}) at a/R* = {:.4}, fitted over a/l = {:.2}…{:.2}",
            self.quantity,
            self.coefficient,
            self.exponent,
            self.contact_strain,
            self.fitted_range.0,
            self.fitted_range.1
        )
    }
}

/// A tolerance on a named quantity of an impact.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AccuracyTarget {
    /// The quantity.
    pub quantity: ImpactQuantity,
    /// The largest relative error allowed, in (0, 1).
    pub tolerance: Real,
}

impl AccuracyTarget {
    /// `quantity` within `tolerance` (relative) of Hertz's.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidParameter`] (`tolerance`) unless 0 < tolerance < 1.
    pub fn new(quantity: ImpactQuantity, tolerance: Real) -> Result<Self, AnalysisError> {
        let target = Self {
            quantity,
            tolerance,
        };
        target.check()?;
        Ok(target)
    }

    fn check(&self) -> Result<(), AnalysisError> {
        if self.tolerance > 0.0 && self.tolerance < 1.0 {
            Ok(())
        } else {
            Err(AnalysisError::InvalidParameter {
                field: "tolerance",
                reason: format!("a relative error must be in (0, 1), got {}", self.tolerance),
            })
        }
    }
}

/// What the error model expects at one resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prediction {
    /// The bound on |error|.
    pub error: Real,
    /// The law used: interpolated between the measured contact strains, or the nearest one.
    pub law: ErrorLaw,
    /// True when the contact strain lies outside the measured ones, or x outside the fitted
    /// range: the bound is then an extrapolation of the sweep.
    pub extrapolated: bool,
}

/// The resolution an [`ErrorModel`] chose for a target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResolutionChoice {
    /// The target it meets.
    pub target: AccuracyTarget,
    /// Cells per radius of the sphere (the lattice's cell size is radius / this).
    pub cells_per_radius: usize,
    /// The cell size l (m).
    pub cell_size: Real,
    /// Cells across the Hertz contact radius at that size, a_max / l.
    pub cells_across_contact: Real,
    /// The contact strain a_max / R*.
    pub contact_strain: Real,
    /// The law's bound on |error| at the chosen resolution.
    pub expected_error: Real,
    /// True when the choice extrapolates the sweep (see [`Prediction::extrapolated`]).
    pub extrapolated: bool,
}

impl fmt::Display for ResolutionChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} within {:.1} %: {} cells per radius (cell {:.4e} m, {:.2} cells across the \
             contact radius, a/R* = {:.4}); expected |error| ≤ {:.2} %{}",
            self.target.quantity,
            100.0 * self.target.tolerance,
            self.cells_per_radius,
            self.cell_size,
            self.cells_across_contact,
            self.contact_strain,
            100.0 * self.expected_error,
            if self.extrapolated {
                " (extrapolated beyond the measured sweep)"
            } else {
                ""
            }
        )
    }
}

/// Error laws at several contact strains, for each quantity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ErrorModel {
    /// The laws, any order.
    pub laws: Vec<ErrorLaw>,
}

/// The laws docs/accuracy.md's sweep measured (default configuration: modern, β = 1, safety
/// 0.5), as its report prints them; tests/accuracy.rs refits them from docs/accuracy.csv and
/// checks that these are the same.
#[rustfmt::skip]
const MEASURED: [ErrorLaw; 6] = [
    law(ImpactQuantity::ContactDuration, 3.177626e-1, 1.770589e-1, 9.424851e-1, (7.944065e-1, 6.434692e0)),
    law(ImpactQuantity::PeakForce, 3.177626e-1, 1.758113e-1, 1.648929e0, (7.944065e-1, 6.434692e0)),
    law(ImpactQuantity::Approach, 3.177626e-1, 2.969694e-1, 1.347056e0, (7.944065e-1, 6.434692e0)),
    law(ImpactQuantity::ContactDuration, 6.432122e-2, 2.149475e-1, 6.726230e-1, (1.608031e-1, 1.302505e0)),
    law(ImpactQuantity::PeakForce, 6.432122e-2, 2.308597e-1, 8.488135e-1, (1.608031e-1, 1.302505e0)),
    law(ImpactQuantity::Approach, 6.432122e-2, 6.495654e-1, 1.567059e0, (1.608031e-1, 1.302505e0)),
];

const fn law(
    quantity: ImpactQuantity,
    contact_strain: Real,
    coefficient: Real,
    exponent: Real,
    fitted_range: (Real, Real),
) -> ErrorLaw {
    ErrorLaw {
        quantity,
        contact_strain,
        coefficient,
        exponent,
        fitted_range,
    }
}

impl ErrorModel {
    /// The laws measured by the accuracy sweep (docs/accuracy.md).
    #[must_use]
    pub fn measured() -> Self {
        Self {
            laws: MEASURED.to_vec(),
        }
    }

    /// The bound on |error| of `quantity` at contact strain `contact_strain` (a_max / R*) with
    /// `cells_across_contact` (a_max / l) cells across the contact radius.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidParameter`] for a strain or x that is not positive and finite,
    /// or (`laws`) when the model has no law for `quantity`.
    pub fn predict(
        &self,
        quantity: ImpactQuantity,
        contact_strain: Real,
        cells_across_contact: Real,
    ) -> Result<Prediction, AnalysisError> {
        positive("contact_strain", contact_strain)?;
        positive("cells_across_contact", cells_across_contact)?;
        let (law, outside) = self.law_at(quantity, contact_strain)?;
        let (lo, hi) = law.fitted_range;
        Ok(Prediction {
            error: law.error_at(cells_across_contact),
            law,
            extrapolated: outside || cells_across_contact < lo || cells_across_contact > hi,
        })
    }

    /// The law of `quantity` at `s`: interpolated between the two measured strains around it
    /// (ln C and p linear in ln s), or the nearest one (then `true`: outside).
    fn law_at(&self, quantity: ImpactQuantity, s: Real) -> Result<(ErrorLaw, bool), AnalysisError> {
        let mut laws: Vec<&ErrorLaw> = self
            .laws
            .iter()
            .filter(|l| l.quantity == quantity)
            .collect();
        laws.sort_by(|a, b| a.contact_strain.total_cmp(&b.contact_strain));
        let (Some(first), Some(last)) = (laws.first(), laws.last()) else {
            return Err(AnalysisError::InvalidParameter {
                field: "laws",
                reason: format!("the model has no law for {quantity}"),
            });
        };
        if s <= first.contact_strain {
            return Ok((**first, s < first.contact_strain));
        }
        if s >= last.contact_strain {
            return Ok((**last, s > last.contact_strain));
        }
        let i = laws
            .windows(2)
            .position(|w| s >= w[0].contact_strain && s <= w[1].contact_strain)
            .unwrap_or(0);
        let (a, b) = (laws[i], laws[i + 1]);
        let t = (s.ln() - a.contact_strain.ln()) / (b.contact_strain.ln() - a.contact_strain.ln());
        let mix = |x: Real, y: Real| x + t * (y - x);
        Ok((
            ErrorLaw {
                quantity,
                contact_strain: s,
                coefficient: mix(a.coefficient.ln(), b.coefficient.ln()).exp(),
                exponent: mix(a.exponent, b.exponent),
                fitted_range: (
                    mix(a.fitted_range.0, b.fitted_range.0),
                    mix(a.fitted_range.1, b.fitted_range.1),
                ),
            },
            false,
        ))
    }

    /// The coarsest lattice for a sphere of `radius` (m) in the impact `hertz` that meets
    /// `target`: the cells per radius whose predicted error is within the tolerance.
    ///
    /// # Errors
    /// [`AnalysisError::InvalidParameter`] for a radius that is not positive and finite, a
    /// target whose tolerance is not in (0, 1), a model without a law for the quantity, or a
    /// resolution beyond 10⁶ cells per radius.
    pub fn resolution_for(
        &self,
        target: &AccuracyTarget,
        hertz: &HertzReference,
        radius: Real,
    ) -> Result<ResolutionChoice, AnalysisError> {
        target.check()?;
        let radius = positive("radius", radius)?;
        let a = positive("hertz.contact_radius", hertz.contact_radius)?;
        let s = a / positive("hertz.effective_radius", hertz.effective_radius)?;
        let (law, _) = self.law_at(target.quantity, s)?;
        // x with C·x^(−p) = tolerance, then whole cells per radius at or above it.
        let x = (law.coefficient / target.tolerance).powf(1.0 / law.exponent);
        let cells = (radius * x / a).ceil();
        if cells.is_nan() || cells > 1e6 {
            return Err(AnalysisError::InvalidParameter {
                field: "tolerance",
                reason: format!(
                    "{} within {} needs {cells:.3e} cells per radius (above 10⁶)",
                    target.quantity, target.tolerance
                ),
            });
        }
        let cells = (cells as usize).max(2);
        let cell_size = radius / cells as Real;
        let prediction = self.predict(target.quantity, s, a / cell_size)?;
        Ok(ResolutionChoice {
            target: *target,
            cells_per_radius: cells,
            cell_size,
            cells_across_contact: a / cell_size,
            contact_strain: s,
            expected_error: prediction.error,
            extrapolated: prediction.extrapolated,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obs(x: Real, e: Real) -> Observation {
        Observation {
            cells_across_contact: x,
            contact_strain: 0.2,
            error: e,
        }
    }

    #[test]
    fn an_exact_power_law_is_fitted_exactly() {
        let pts: Vec<Observation> = [1.0, 2.0, 4.0, 8.0]
            .iter()
            .map(|&x: &Real| obs(x, -0.1 * x.powf(-1.5)))
            .collect();
        let law = ErrorLaw::fit(ImpactQuantity::PeakForce, &pts).unwrap();
        assert!((law.exponent - 1.5).abs() < 1e-12, "{law}");
        assert!((law.coefficient - 0.1).abs() < 1e-12, "{law}");
        assert_eq!(law.fitted_range, (1.0, 8.0));
    }

    #[test]
    fn the_fit_is_an_envelope_of_scattered_points() {
        let pts = [
            obs(1.0, 0.2),
            obs(2.0, -0.02),
            obs(4.0, 0.04),
            obs(8.0, 0.005),
        ];
        let law = ErrorLaw::fit(ImpactQuantity::ContactDuration, &pts).unwrap();
        for p in &pts {
            assert!(p.error.abs() <= law.error_at(p.cells_across_contact) * (1.0 + 1e-12));
        }
        assert!(
            pts.iter().any(
                |p| (p.error.abs() / law.error_at(p.cells_across_contact) - 1.0).abs() < 1e-12
            ),
            "one point lies on the envelope"
        );
    }

    #[test]
    fn bad_observations_are_refused_naming_the_field() {
        let few = [obs(1.0, 0.1), obs(2.0, 0.05)];
        let growing = [obs(1.0, 0.01), obs(2.0, 0.02), obs(4.0, 0.04)];
        let mixed = [
            obs(1.0, 0.1),
            obs(2.0, 0.05),
            Observation {
                contact_strain: 0.3,
                ..obs(4.0, 0.02)
            },
        ];
        for bad in [&few[..], &growing[..], &mixed[..]] {
            match ErrorLaw::fit(ImpactQuantity::Approach, bad) {
                Err(AnalysisError::InvalidParameter { field, .. }) => {
                    assert_eq!(field, "observations");
                }
                other => panic!("expected a refusal, got {other:?}"),
            }
        }
    }

    #[test]
    fn laws_are_interpolated_between_strains_and_flagged_outside() {
        let model = ErrorModel {
            laws: vec![
                law(ImpactQuantity::ContactDuration, 0.1, 0.4, 1.0, (0.5, 2.0)),
                law(ImpactQuantity::ContactDuration, 0.4, 0.1, 2.0, (1.0, 8.0)),
            ],
        };
        let mid = model
            .predict(ImpactQuantity::ContactDuration, 0.2, 1.0)
            .unwrap();
        assert!((mid.law.exponent - 1.5).abs() < 1e-12);
        assert!((mid.law.coefficient - 0.2).abs() < 1e-12);
        assert!(!mid.extrapolated);
        let low = model
            .predict(ImpactQuantity::ContactDuration, 0.05, 1.0)
            .unwrap();
        assert!(low.extrapolated && low.law.contact_strain == 0.1);
        let far = model
            .predict(ImpactQuantity::ContactDuration, 0.4, 100.0)
            .unwrap();
        assert!(far.extrapolated);
        assert!(model.predict(ImpactQuantity::PeakForce, 0.2, 1.0).is_err());
    }

    #[test]
    fn the_chosen_resolution_meets_the_target_and_one_cell_less_does_not() {
        let hertz = HertzReference::from_effective(0.29, 0.025, 5.333e6, 1.0).unwrap();
        let model = ErrorModel::measured();
        for q in ImpactQuantity::ALL {
            for tol in [0.01, 0.02, 0.05, 0.1] {
                let target = AccuracyTarget::new(q, tol).unwrap();
                let c = model.resolution_for(&target, &hertz, 0.05).unwrap();
                assert!(c.expected_error <= tol, "{c}");
                if c.cells_per_radius > 2 {
                    let coarser = hertz.contact_radius / (0.05 / (c.cells_per_radius - 1) as Real);
                    let p = model.predict(q, c.contact_strain, coarser).unwrap();
                    assert!(p.error > tol, "{c}: one cell per radius less also meets it");
                }
            }
        }
    }

    #[test]
    fn bad_targets_are_refused() {
        for tol in [0.0, -0.1, 1.0, Real::NAN] {
            assert!(matches!(
                AccuracyTarget::new(ImpactQuantity::PeakForce, tol),
                Err(AnalysisError::InvalidParameter {
                    field: "tolerance",
                    ..
                })
            ));
        }
        let hertz = HertzReference::from_effective(0.29, 0.025, 5.333e6, 1.0).unwrap();
        let target = AccuracyTarget::new(ImpactQuantity::PeakForce, 1e-12).unwrap();
        assert!(
            ErrorModel::measured()
                .resolution_for(&target, &hertz, 0.05)
                .is_err()
        );
        let target = AccuracyTarget::new(ImpactQuantity::PeakForce, 0.1).unwrap();
        assert!(
            ErrorModel::measured()
                .resolution_for(&target, &hertz, Real::NAN)
                .is_err()
        );
    }
}
