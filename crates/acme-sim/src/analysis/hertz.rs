//! Hertz's impact of elastic spheres (VALIDATION.md §1.1).
//!
//! Two spheres 1 and 2 meeting head-on at relative speed v behave as one mass m* on a
//! nonlinear spring, with
//!
//! ```text
//! 1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2,   1/R* = 1/R1 + 1/R2,   1/m* = 1/m1 + 1/m2
//! F(δ) = (4/3) E* √R* δ^(3/2)
//! δ_max = (15 m* v² / (16 E* √R*))^(2/5),   F_max = F(δ_max),   a_max = √(R* δ_max)
//! t_c = C δ_max / v,   C = 2∫₀¹ dx/√(1 − x^(5/2)) = 2.94328
//! ```
//!
//! A sphere on a rigid, immovable half-space is the limit E2, R2, m2 → ∞: E* = E/(1 − ν²),
//! R* = R, m* = m. Hertz is quasi-static: it holds for v/c ≪ 1, δ_max/R ≪ 1 and a contact time
//! well above the spheres' lowest vibration period (VALIDATION.md §1.2).
//!
//! ```
//! use acme_sim::analysis::{ElasticSphere, HertzReference};
//!
//! let steel = ElasticSphere { radius: 0.0125, young_modulus: 210e9, poisson: 0.3, density: 7850.0 };
//! let pair = HertzReference::identical_spheres(&steel, 1.0)?;
//! assert!((pair.contact_duration / 75.2e-6 - 1.0).abs() < 1e-3);
//! // The force–time curve peaks at F_max halfway through the contact.
//! let f = pair.force_at(0.5 * pair.contact_duration);
//! assert!((f / pair.peak_force - 1.0).abs() < 1e-6);
//! # Ok::<(), acme_sim::analysis::AnalysisError>(())
//! ```

use acme_shape::Real;

use super::{AnalysisError, positive};

/// `C` of `t_c = C·δ_max/v`: `2·(2/5)·B(2/5, 1/2)` (VALIDATION.md §1.1, checked there).
pub const HERTZ_TIME_CONSTANT: Real = 2.94328;

/// A homogeneous elastic sphere.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ElasticSphere {
    /// Radius R (m).
    pub radius: Real,
    /// Young's modulus E (Pa).
    pub young_modulus: Real,
    /// Poisson's ratio ν, in (−1, 0.5].
    pub poisson: Real,
    /// Density ρ (kg/m³).
    pub density: Real,
}

impl ElasticSphere {
    /// Mass (4/3) π R³ ρ (kg).
    #[must_use]
    pub fn mass(&self) -> Real {
        4.0 / 3.0 * std::f64::consts::PI * self.radius.powi(3) * self.density
    }

    /// The plane-strain modulus E/(1 − ν²) (Pa), after checking every field; `names` are the
    /// field names to report (radius, young_modulus, poisson, density).
    fn checked_modulus(&self, names: [&'static str; 4]) -> Result<Real, AnalysisError> {
        positive(names[0], self.radius)?;
        positive(names[1], self.young_modulus)?;
        positive(names[3], self.density)?;
        let nu = self.poisson;
        if !(nu > -1.0 && nu <= 0.5) {
            return Err(AnalysisError::InvalidParameter {
                field: names[2],
                reason: format!("must be in (-1, 0.5], got {nu}"),
            });
        }
        Ok(self.young_modulus / (1.0 - nu * nu))
    }
}

const A: [&str; 4] = ["a.radius", "a.young_modulus", "a.poisson", "a.density"];
const B: [&str; 4] = ["b.radius", "b.young_modulus", "b.poisson", "b.density"];

/// `x1 x2 / (x1 + x2)`, exactly `x/2` for equal values (so identical spheres give the halves
/// of VALIDATION.md §1.1 to the last bit).
fn series(x1: Real, x2: Real) -> Real {
    if x1 == x2 {
        0.5 * x1
    } else {
        x1 * x2 / (x1 + x2)
    }
}

/// Hertz's values for one impact.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HertzReference {
    /// Contact time t_c (s).
    pub contact_duration: Real,
    /// Peak force F_max (N).
    pub peak_force: Real,
    /// Largest approach δ_max of the centres (m).
    pub largest_approach: Real,
    /// Largest contact radius a_max (m).
    pub contact_radius: Real,
    /// Effective mass m* (kg).
    pub effective_mass: Real,
    /// Effective radius R* (m).
    pub effective_radius: Real,
    /// Effective modulus E* (Pa).
    pub effective_modulus: Real,
    /// Relative approach speed v (m/s).
    pub speed: Real,
}

impl HertzReference {
    /// Two elastic spheres `a` and `b` meeting head-on at relative speed `speed` (m/s).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidParameter`] naming the field (`a.radius`, `b.poisson`, `speed`,
    /// …) for a radius, modulus, density or speed that is not positive and finite, or a ν
    /// outside (−1, 0.5].
    pub fn two_spheres(
        a: &ElasticSphere,
        b: &ElasticSphere,
        speed: Real,
    ) -> Result<Self, AnalysisError> {
        let ca = a.checked_modulus(A)?;
        let cb = b.checked_modulus(B)?;
        positive("speed", speed)?;
        Self::from_effective(
            series(a.mass(), b.mass()),
            series(a.radius, b.radius),
            series(ca, cb),
            speed,
        )
    }

    /// Two identical spheres at relative speed `speed` (m/s): m* = m/2, R* = R/2,
    /// E* = E/(2(1 − ν²)).
    ///
    /// # Errors
    /// As [`two_spheres`](Self::two_spheres).
    pub fn identical_spheres(sphere: &ElasticSphere, speed: Real) -> Result<Self, AnalysisError> {
        Self::two_spheres(sphere, sphere, speed)
    }

    /// A sphere hitting a rigid, immovable half-space at `speed` (m/s): m* = m, R* = R,
    /// E* = E/(1 − ν²).
    ///
    /// # Errors
    /// As [`two_spheres`](Self::two_spheres).
    pub fn sphere_on_half_space(
        sphere: &ElasticSphere,
        speed: Real,
    ) -> Result<Self, AnalysisError> {
        let c = sphere.checked_modulus(A)?;
        positive("speed", speed)?;
        Self::from_effective(sphere.mass(), sphere.radius, c, speed)
    }

    /// Hertz from the effective mass m* (kg), radius R* (m) and modulus E* (Pa) at relative
    /// speed `speed` (m/s).
    ///
    /// # Errors
    /// [`AnalysisError::InvalidParameter`] for a value that is not positive and finite.
    pub fn from_effective(
        mass: Real,
        radius: Real,
        modulus: Real,
        speed: Real,
    ) -> Result<Self, AnalysisError> {
        let m_star = positive("effective_mass", mass)?;
        let r_star = positive("effective_radius", radius)?;
        let e_star = positive("effective_modulus", modulus)?;
        positive("speed", speed)?;
        let approach = (15.0 * m_star * speed * speed / (16.0 * e_star * r_star.sqrt())).powf(0.4);
        Ok(Self {
            contact_duration: HERTZ_TIME_CONSTANT * approach / speed,
            peak_force: 4.0 / 3.0 * e_star * r_star.sqrt() * approach.powf(1.5),
            largest_approach: approach,
            contact_radius: (r_star * approach).sqrt(),
            effective_mass: m_star,
            effective_radius: r_star,
            effective_modulus: e_star,
            speed,
        })
    }

    /// Hertz's force at approach `delta` (m): (4/3) E* √R* δ^(3/2), zero for δ ≤ 0.
    #[must_use]
    pub fn force_at_approach(&self, delta: Real) -> Real {
        if delta > 0.0 {
            4.0 / 3.0 * self.effective_modulus * self.effective_radius.sqrt() * delta.powf(1.5)
        } else {
            0.0
        }
    }

    /// The contact force at time `t` (s) after first touch: zero before 0 and after t_c. Hertz
    /// gives F(t) only implicitly; it is integrated here in the scaled form x'' = −(5/4)x^(3/2),
    /// x = δ/δ_max, τ = t·v/δ_max (fourth-order Runge–Kutta, steps of at most 10⁻³ in τ,
    /// relative error about 10⁻⁹).
    #[must_use]
    pub fn force_at(&self, t: Real) -> Real {
        let tau = t * self.speed / self.largest_approach;
        if !(tau > 0.0 && tau < HERTZ_TIME_CONSTANT) {
            return 0.0;
        }
        let n = (tau / MAX_SCALED_STEP).ceil().max(1.0) as usize;
        let (x, _) = (0..n).fold((0.0, 1.0), |s, _| rk4(s, tau / n as Real));
        self.peak_force * x.max(0.0).powf(1.5)
    }

    /// `samples` points (t, F) of the force–time curve, evenly spaced from 0 to t_c (both
    /// included; at least two). See [`force_at`](Self::force_at) for the method.
    #[must_use]
    pub fn force_curve(&self, samples: usize) -> Vec<(Real, Real)> {
        let samples = samples.max(2);
        let dtau = HERTZ_TIME_CONSTANT / (samples - 1) as Real;
        let sub = (dtau / MAX_SCALED_STEP).ceil().max(1.0) as usize;
        let scale = self.largest_approach / self.speed;
        let mut state = (0.0, 1.0);
        let mut out = Vec::with_capacity(samples);
        for i in 0..samples {
            if i > 0 {
                for _ in 0..sub {
                    state = rk4(state, dtau / sub as Real);
                }
            }
            let f = if i + 1 == samples {
                0.0
            } else {
                self.peak_force * state.0.max(0.0).powf(1.5)
            };
            out.push((i as Real * dtau * scale, f));
        }
        out
    }
}

/// Largest step in scaled time of the force–time integration.
const MAX_SCALED_STEP: Real = 1e-3;

/// One RK4 step of x'' = −(5/4) max(x, 0)^(3/2) for (x, x').
fn rk4((x, y): (Real, Real), h: Real) -> (Real, Real) {
    let acc = |x: Real| -1.25 * x.max(0.0).powf(1.5);
    let (k1x, k1y) = (y, acc(x));
    let (k2x, k2y) = (y + 0.5 * h * k1y, acc(x + 0.5 * h * k1x));
    let (k3x, k3y) = (y + 0.5 * h * k2y, acc(x + 0.5 * h * k2x));
    let (k4x, k4y) = (y + h * k3y, acc(x + h * k3x));
    (
        x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
        y + h / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    const RUBBER: ElasticSphere = ElasticSphere {
        radius: 0.05,
        young_modulus: 10e6,
        poisson: 0.25,
        density: 1100.0,
    };

    fn close(a: Real, b: Real, tol: Real) -> bool {
        (a / b - 1.0).abs() < tol
    }

    /// VALIDATION.md §1.2: R = 5 cm, E = 10 MPa, ρ = 1100, ν = 0.25, v = 1 m/s gives
    /// t_c = 7.430 ms, F_max = 142.6 N, δ_max = 2.524 mm, a_max = 7.94 mm; ν = 0.49 gives
    /// 6.831 ms, 155.1 N, 2.321 mm.
    #[test]
    fn identical_spheres_match_validation_tables() {
        let h = HertzReference::identical_spheres(&RUBBER, 1.0).unwrap();
        assert!(close(h.contact_duration, 7.430e-3, 1e-4), "{h:?}");
        assert!(close(h.peak_force, 142.6, 1e-3), "{h:?}");
        assert!(close(h.largest_approach, 2.524e-3, 2e-4), "{h:?}");
        assert!(close(h.contact_radius, 7.94e-3, 1e-3), "{h:?}");
        assert!(close(h.effective_mass, 0.28798, 1e-4), "{h:?}");
        assert!(close(h.effective_modulus, 5.333e6, 1e-4), "{h:?}");
        let soft = ElasticSphere {
            poisson: 0.49,
            ..RUBBER
        };
        let h = HertzReference::identical_spheres(&soft, 1.0).unwrap();
        assert!(close(h.contact_duration, 6.831e-3, 2e-4), "{h:?}");
        assert!(close(h.peak_force, 155.1, 1e-3), "{h:?}");
        assert!(close(h.largest_approach, 2.321e-3, 2e-4), "{h:?}");
    }

    /// The halves of identical spheres are exact: the same bits as writing m/2, R/2 and
    /// E/(2(1 − ν²)) out.
    #[test]
    fn identical_spheres_use_exact_halves() {
        let h = HertzReference::identical_spheres(&RUBBER, 1.0).unwrap();
        let m = 4.0 / 3.0 * std::f64::consts::PI * 0.05_f64.powi(3) * 1100.0;
        assert_eq!(h.effective_mass, 0.5 * m);
        assert_eq!(h.effective_radius, 0.025);
        assert_eq!(h.effective_modulus, 10e6 / (2.0 * (1.0 - 0.0625)));
    }

    /// A sphere on a mirror plane is half of a symmetric pair: a sphere of R/2, E/2 and half
    /// the pair's mass on a rigid half-space has the pair's m*, R*, E*.
    #[test]
    fn half_space_is_the_mirror_of_a_pair() {
        let pair = HertzReference::identical_spheres(&RUBBER, 1.0).unwrap();
        let half = ElasticSphere {
            radius: 0.5 * RUBBER.radius,
            young_modulus: 0.5 * RUBBER.young_modulus,
            density: 4.0 * RUBBER.density,
            ..RUBBER
        };
        let wall = HertzReference::sphere_on_half_space(&half, 1.0).unwrap();
        assert!(close(wall.contact_duration, pair.contact_duration, 1e-12));
        assert!(close(wall.peak_force, pair.peak_force, 1e-12));
        assert!(close(wall.largest_approach, pair.largest_approach, 1e-12));
        // A huge, stiff, dense partner tends to the half-space.
        let anvil = ElasticSphere {
            radius: 1e6,
            young_modulus: 1e18,
            poisson: 0.3,
            density: 1e9,
        };
        let near = HertzReference::two_spheres(&RUBBER, &anvil, 1.0).unwrap();
        let wall = HertzReference::sphere_on_half_space(&RUBBER, 1.0).unwrap();
        assert!(close(near.contact_duration, wall.contact_duration, 1e-6));
        // And the order of the spheres does not matter.
        let swapped = HertzReference::two_spheres(&anvil, &RUBBER, 1.0).unwrap();
        assert_eq!(near.contact_duration, swapped.contact_duration);
    }

    /// F(t) rises from 0 to F_max at t_c/2 and returns to 0 at t_c; its impulse ∫F dt is the
    /// reversal of the relative momentum, 2 m* v.
    #[test]
    fn force_curve_peaks_midway_and_carries_the_impulse() {
        let h = HertzReference::identical_spheres(&RUBBER, 1.0).unwrap();
        assert!(close(
            h.force_at(0.5 * h.contact_duration),
            h.peak_force,
            1e-6
        ));
        assert!(h.force_at(0.999_999 * h.contact_duration) < 1e-6 * h.peak_force);
        assert_eq!(h.force_at(-1e-3), 0.0);
        assert_eq!(h.force_at(2.0 * h.contact_duration), 0.0);
        let curve = h.force_curve(2001);
        assert_eq!(curve.len(), 2001);
        assert!(close(curve[2000].0, h.contact_duration, 1e-12));
        let impulse: Real = curve
            .windows(2)
            .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
            .sum();
        assert!(
            close(impulse, 2.0 * h.effective_mass * h.speed, 1e-4),
            "{impulse}"
        );
        // The curve and the pointwise force agree, and F(δ) is the force law.
        assert!(close(curve[700].1, h.force_at(curve[700].0), 1e-8));
        assert!(close(
            h.force_at_approach(h.largest_approach),
            h.peak_force,
            1e-12
        ));
    }

    #[test]
    fn bad_input_names_the_field() {
        let bad = |r: Result<HertzReference, AnalysisError>| match r {
            Err(AnalysisError::InvalidParameter { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            bad(HertzReference::identical_spheres(&RUBBER, -1.0)),
            "speed"
        );
        let flat = ElasticSphere {
            radius: 0.0,
            ..RUBBER
        };
        assert_eq!(
            bad(HertzReference::two_spheres(&RUBBER, &flat, 1.0)),
            "b.radius"
        );
        let auxetic = ElasticSphere {
            poisson: -1.0,
            ..RUBBER
        };
        assert_eq!(
            bad(HertzReference::sphere_on_half_space(&auxetic, 1.0)),
            "a.poisson"
        );
        assert_eq!(
            bad(HertzReference::from_effective(1.0, 1.0, Real::NAN, 1.0)),
            "effective_modulus"
        );
    }
}
