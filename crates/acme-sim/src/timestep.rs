//! Timestep rules: the thesis's displacement rule and the explicit integrator's stability bound.
//!
//! The classic rule (thesis ch. 4) halves a trial step until no particle can move more than a
//! fraction ρ of the smallest separation. It bounds displacement, not stability: a resting,
//! undeformed body has no speed and no acceleration, so every trial step passes. Modern mode
//! takes the minimum with `safety · 2/ω_max`, where ω_max is estimated per particle from the
//! springs (and contacts) that act on it (VALIDATION.md §3).

use acme_shape::{Real, Vector};

use crate::SimError;

/// The inputs of the thesis's rule, gathered over the whole scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplacementBound {
    /// Largest relative speed between two particles, s_max (m/s).
    pub s_max: Real,
    /// Largest spring constant, k_max (N/m).
    pub k_max: Real,
    /// Largest particle separation, d_max (m).
    pub d_max: Real,
    /// Smallest particle separation, d_min (m).
    pub d_min: Real,
    /// Smallest particle mass, m_min (kg).
    pub m_min: Real,
}

impl DisplacementBound {
    /// a_max = k_max·(d_max − d_min)/m_min (thesis eq. 4.1–4.4).
    #[inline]
    #[must_use]
    pub fn a_max(&self) -> Real {
        self.k_max * (self.d_max - self.d_min) / self.m_min
    }

    /// The thesis's rule: start from `trial` and halve until
    /// `s_max·t + ½·a_max·t² < ρ·d_min`.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-positive or non-finite `trial`, `rho` or `d_min`,
    /// or when 200 halvings do not satisfy the rule (a NaN speed, say).
    pub fn classic_step(&self, trial: Real, rho: Real) -> Result<Real, SimError> {
        positive("timestep.trial", trial)?;
        positive("timestep.rho", rho)?;
        positive("d_min", self.d_min)?;
        let a_max = self.a_max();
        let limit = rho * self.d_min;
        let mut t = trial;
        for _ in 0..200 {
            let travel = self.s_max * t + 0.5 * a_max * t * t;
            if travel < limit {
                return Ok(t);
            }
            t *= 0.5;
        }
        Err(SimError::InvalidParameter {
            field: "timestep",
            reason: format!(
                "the displacement rule found no step: s_max = {}, a_max = {a_max}, d_min = {}",
                self.s_max, self.d_min
            ),
        })
    }
}

/// Largest relative speed between any two of the given velocities, bounded above by the diagonal
/// of their bounding box (exact for two velocities, never an underestimate).
#[must_use]
pub fn max_relative_speed<'a>(velocities: impl IntoIterator<Item = &'a Vector>) -> Real {
    let mut b = VelocityBox::EMPTY;
    for v in velocities {
        b.add(*v);
    }
    b.max_relative_speed()
}

/// The bounding box of velocities, gathered slice by slice (one per body) without collecting
/// them: the input of [`max_relative_speed`] at no allocation. Large slices are scanned in
/// parallel; min / max are exact, so the box is the same for any thread count.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityBox {
    lo: Vector,
    hi: Vector,
}

impl VelocityBox {
    /// No velocity yet (relative speed 0).
    pub const EMPTY: Self = Self {
        lo: Vector::splat(Real::INFINITY),
        hi: Vector::splat(Real::NEG_INFINITY),
    };

    /// Adds one velocity.
    #[inline]
    pub fn add(&mut self, v: Vector) {
        self.lo = self.lo.min(v);
        self.hi = self.hi.max(v);
    }

    /// Adds every velocity of a slice.
    pub fn extend(&mut self, velocities: &[Vector]) {
        let scan = |c: &[Vector]| {
            let mut b = Self::EMPTY;
            c.iter().for_each(|v| b.add(*v));
            b
        };
        #[cfg(feature = "parallel")]
        let b = {
            use rayon::prelude::*;
            velocities
                .par_chunks(1 << 14)
                .map(scan)
                .reduce(|| Self::EMPTY, Self::merge)
        };
        #[cfg(not(feature = "parallel"))]
        let b = scan(velocities);
        *self = self.merge(b);
    }

    fn merge(self, o: Self) -> Self {
        Self {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }

    /// The diagonal of the box: an upper bound of every pairwise relative speed, exact for two
    /// velocities; 0 for an empty box.
    #[must_use]
    pub fn max_relative_speed(&self) -> Real {
        if self.lo.x <= self.hi.x {
            (self.hi - self.lo).length()
        } else {
            0.0
        }
    }
}

/// The square of one particle's highest natural frequency estimate,
/// `ω² = 2·λ_max(Σ_b k_b n_b n_bᵀ)/m`: exact for a uniform lattice (attained at the zone
/// boundary, VALIDATION.md §3) and the quantity the stability bound `2/ω_max` is built from.
///
/// `stiffness` holds the symmetric matrix `Σ_b k_b n_b n_bᵀ` as `[xx, yy, zz, xy, xz, yz]`.
#[must_use]
pub fn omega_sq(stiffness: [Real; 6], mass: Real) -> Real {
    2.0 * largest_eigenvalue_sym3(stiffness) / mass
}

/// Largest eigenvalue of a symmetric positive semi-definite 3×3 matrix `[xx, yy, zz, xy, xz, yz]`
/// (closed form, Smith 1961).
#[must_use]
pub fn largest_eigenvalue_sym3(m: [Real; 6]) -> Real {
    let [a, b, c, d, e, f] = m;
    let p1 = d * d + e * e + f * f;
    if p1 <= 1e-30 * (a * a + b * b + c * c) {
        return a.max(b).max(c);
    }
    let q = (a + b + c) / 3.0;
    let p2 = (a - q).powi(2) + (b - q).powi(2) + (c - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    let (ba, bb, bc) = ((a - q) / p, (b - q) / p, (c - q) / p);
    let (bd, be, bf) = (d / p, e / p, f / p);
    let det = ba * (bb * bc - bf * bf) - bd * (bd * bc - bf * be) + be * (bd * bf - bb * be);
    let r = (det / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    q + 2.0 * p * phi.cos()
}

/// Adds `k·n nᵀ` to a packed symmetric matrix.
#[inline]
pub fn add_outer(m: &mut [Real; 6], k: Real, n: Vector) {
    m[0] += k * n.x * n.x;
    m[1] += k * n.y * n.y;
    m[2] += k * n.z * n.z;
    m[3] += k * n.x * n.y;
    m[4] += k * n.x * n.z;
    m[5] += k * n.y * n.z;
}

fn positive(field: &'static str, x: Real) -> Result<(), SimError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(SimError::InvalidParameter {
            field,
            reason: format!("must be positive and finite, got {x}"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resting_undeformed_axis_lattice_passes_any_trial() {
        // The documented defect of the thesis's rule: no speed, no stretch, so the trial passes.
        let b = DisplacementBound {
            s_max: 0.0,
            k_max: 1.0,
            d_max: 1.0,
            d_min: 1.0,
            m_min: 1.0,
        };
        assert_eq!(b.classic_step(1e6, 0.5).unwrap(), 1e6);
    }

    #[test]
    fn halving_meets_the_displacement_rule() {
        let b = DisplacementBound {
            s_max: 2.0,
            k_max: 10.0,
            d_max: 1.1,
            d_min: 0.9,
            m_min: 0.5,
        };
        let t = b.classic_step(1.0, 0.5).unwrap();
        let travel = |t: Real| b.s_max * t + 0.5 * b.a_max() * t * t;
        assert!(travel(t) < 0.45);
        assert!(
            travel(2.0 * t) >= 0.45,
            "the step before the last halving failed the rule"
        );
    }

    #[test]
    fn cubic_lattice_frequencies_match_the_closed_forms() {
        // 6 + 12 with one k: Σ k n nᵀ = 6k·I, so ω_max = 2√3·√(k/m) (VALIDATION.md §3).
        let mut s = [0.0; 6];
        for d in [Vector::X, Vector::Y, Vector::Z] {
            add_outer(&mut s, 1.0, d);
            add_outer(&mut s, 1.0, -d);
        }
        for (a, b) in [
            (Vector::X, Vector::Y),
            (Vector::X, Vector::Z),
            (Vector::Y, Vector::Z),
        ] {
            for (sa, sb) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                add_outer(&mut s, 1.0, (a * sa + b * sb).normalize());
            }
        }
        let w = omega_sq(s, 1.0).sqrt();
        assert!((w - 2.0 * 3.0_f64.sqrt()).abs() < 1e-12, "{w}");
    }

    #[test]
    fn eigenvalue_of_a_rotated_diagonal_matrix() {
        let n = Vector::new(1.0, 2.0, 2.0) / 3.0;
        let mut s = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
        add_outer(&mut s, 4.0, n);
        assert!((largest_eigenvalue_sym3(s) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn bad_parameters_are_rejected_by_name() {
        let b = DisplacementBound {
            s_max: 0.0,
            k_max: 1.0,
            d_max: 1.0,
            d_min: 1.0,
            m_min: 1.0,
        };
        let err = b.classic_step(Real::NAN, 0.5).unwrap_err();
        assert!(err.to_string().contains("timestep.trial"), "{err}");
    }

    #[test]
    fn relative_speed_of_two_opposite_velocities() {
        let v = [Vector::X, -Vector::X];
        assert_eq!(max_relative_speed(&v), 2.0);
        assert_eq!(max_relative_speed(&[]), 0.0);
    }

    #[test]
    fn velocity_box_gathered_by_slices_equals_the_whole() {
        // Two bodies moving apart at 1 m/s along x and 2 m/s along y: diagonal √5 (exact for
        // the two extreme velocities), whatever the slicing; a large slice goes through the
        // parallel scan.
        let a: Vec<Vector> = (0..40_000)
            .map(|i| Vector::new(0.5, 1.0, 0.0) * (i as Real / 39_999.0))
            .collect();
        let b = [Vector::new(-0.5, -1.0, 0.0)];
        let mut boxed = VelocityBox::EMPTY;
        boxed.extend(&a);
        boxed.extend(&b);
        let whole = max_relative_speed(a.iter().chain(&b));
        assert_eq!(boxed.max_relative_speed(), whole);
        assert!((whole - 5.0_f64.sqrt()).abs() < 1e-15);
        assert_eq!(VelocityBox::EMPTY.max_relative_speed(), 0.0);
    }
}
