//! The modern fracture-energy law: a softening spring (a bilinear cohesive law) whose
//! dissipated energy, summed over the springs that cross a crack, is G_c per crack area
//! (docs/fracture.md §3).
//!
//! A spring is elastic up to the peak strain s_p; past it its force falls linearly to zero at
//! the failure strain s_f = m·s_p, where it is removed. The damage is irreversible: the largest
//! strain κ reached fixes a secant stiffness `(1 − D(κ))·k0`, along which the spring unloads and
//! reloads. The area of the triangle is `½·k0·r0²·s_p·s_f`, so with `s_p·s_f = s0²` (s0 the
//! snapping spring's breaking strain from G_c) a crack dissipates exactly what the snapping
//! lattice's springs held when they broke: G_c per area, by the crossing-spring sum of §3.

use acme_core::Stencil;
use acme_shape::{Dim, Real};

use crate::SimError;

/// Failure strain over peak strain, m = s_f/s_p, of every modern fracture-energy spring. With
/// `s_p·s_f = s0²` the peak strain is s0/√8 and the failure strain √8·s0. The cohesive length
/// `Y·G_c/σ_t²` is then `c·m` cells (`G_c = c·Y·l·s0²`, σ_t = Y·s_p): 9 cells in the 2D 4 + 4
/// lattice, 14.4 in 3D 6 + 12. Chosen from the measured sweeps of docs/fracture.md §6: the
/// smallest ductility at which the 2D Griffith plates are no longer trapped (m ≥ 5.3) and the
/// 3D mode-I block's crack stays in its plane (m ≥ 8); a larger m only lengthens the process
/// zone, which lowers σ_c at a finite crack (the cohesive size effect) and vanishes as l → 0.
pub const DUCTILITY: Real = 8.0;

/// A bilinear softening law in strain (fractions of the as-built length r0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Softening {
    /// Strain at the peak force, s_p.
    pub peak: Real,
    /// Strain at which the force has fallen to zero and the spring is removed, s_f > s_p.
    pub failure: Real,
}

impl Softening {
    /// The law that dissipates what a spring snapping at `s0` held, `½·k0·(s0·r0)²`, with the
    /// failure strain `ductility` times the peak strain: `s_p = s0/√m`, `s_f = s0·√m`.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] (field `softening`) unless `s0` is finite and positive
    /// and `ductility` finite and above 1.
    pub fn from_breaking_strain(s0: Real, ductility: Real) -> Result<Self, SimError> {
        if !(s0.is_finite() && s0 > 0.0 && ductility.is_finite() && ductility > 1.0) {
            return Err(SimError::InvalidParameter {
                field: "softening",
                reason: format!(
                    "needs a finite breaking strain > 0 and a ductility > 1, got {s0:e} and {ductility}"
                ),
            });
        }
        let r = ductility.sqrt();
        Ok(Self {
            peak: s0 / r,
            failure: s0 * r,
        })
    }

    /// The law of a modern lattice spring that snaps at `s0` in the snapping rule: ductility
    /// [`DUCTILITY`], so it dissipates what that spring held.
    ///
    /// # Errors
    /// The errors of [`from_breaking_strain`](Self::from_breaking_strain).
    pub fn for_breaking_strain(s0: Real) -> Result<Self, SimError> {
        Self::from_breaking_strain(s0, DUCTILITY)
    }

    /// The cohesive length `Y·G_c/σ_t²` of the law in cells of a lattice of `stencil` in
    /// `dim`: `c·s0²/s_p²` with `G_c = c·Y·l·s0²` (c = Σ k·r0² / (2·Y·l³) over the springs of
    /// one site crossing a lattice plane) and σ_t = Y·s_p, the stress of uniaxial tension
    /// along an axis at which the axis springs reach the peak first.
    ///
    /// # Errors
    /// [`SimError::Core`] for a stencil that has no form in `dim`.
    pub fn cohesive_cells(&self, stencil: Stencil, dim: Dim) -> Result<Real, SimError> {
        let c = 0.5 * stencil.crossing_stiffness(dim, 1.0, 1.0)?;
        Ok(c * self.failure / self.peak)
    }

    /// Damage D at the largest strain `kappa` reached: 0 up to the peak, `1 − (s_p/κ)·(s_f −
    /// κ)/(s_f − s_p)` on the falling branch, 1 from the failure strain on.
    #[must_use]
    pub fn damage(&self, kappa: Real) -> Real {
        let (p, f) = (self.peak, self.failure);
        if kappa <= p {
            0.0
        } else if kappa >= f {
            1.0
        } else {
            1.0 - (p / kappa) * (f - kappa) / (f - p)
        }
    }

    /// The largest strain reached by a spring of damage `d` (the inverse of
    /// [`damage`](Self::damage) on the falling branch; the peak strain for d = 0).
    #[must_use]
    pub fn strain_of_damage(&self, d: Real) -> Real {
        let (p, f) = (self.peak, self.failure);
        let kept = 1.0 - d;
        p * f / (kept * (f - p) + p)
    }

    /// Energy dissipated by a spring that has reached `kappa`, in units of `k0·r0²`: the work
    /// done on it along the law up to κ minus what its secant still stores there. `½·s_p·s_f`
    /// from the failure strain on.
    #[must_use]
    pub fn dissipated(&self, kappa: Real) -> Real {
        let (p, f) = (self.peak, self.failure);
        let k = kappa.clamp(p, f);
        let work = 0.5 * p * p + p / (f - p) * (f * (k - p) - 0.5 * (k * k - p * p));
        let stored = 0.5 * p * (f - k) / (f - p) * k;
        work - stored
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_triangle_is_what_the_snapping_spring_held() {
        let law = Softening::from_breaking_strain(2e-3, 9.0).unwrap();
        assert!((law.peak * law.failure / 4e-6 - 1.0).abs() < 1e-14);
        assert!((law.dissipated(law.failure) / (0.5 * 4e-6) - 1.0).abs() < 1e-14);
        assert_eq!(law.dissipated(0.5 * law.peak), 0.0);
        assert_eq!(law.damage(law.peak), 0.0);
        assert_eq!(law.damage(law.failure), 1.0);
        // The inverse on the falling branch.
        for t in [0.1, 0.5, 0.9] {
            let k = law.peak + t * (law.failure - law.peak);
            let back = law.strain_of_damage(law.damage(k));
            assert!((back / k - 1.0).abs() < 1e-13, "{back} vs {k}");
        }
        assert!(Softening::from_breaking_strain(1e-3, 1.0).is_err());
        assert!(Softening::from_breaking_strain(Real::NAN, 4.0).is_err());
    }

    #[test]
    fn the_cohesive_length_follows_the_crossing_springs() {
        // 4 + 4: G_c = 9/8·Y·l·s0², 6 + 12: 1.8·Y·l·s0².
        let law = Softening::for_breaking_strain(1e-3).unwrap();
        assert!((law.failure / law.peak / DUCTILITY - 1.0).abs() < 1e-14);
        for (stencil, dim, c) in [
            (Stencil::FaceDiagonal, Dim::Two, 9.0 / 8.0),
            (Stencil::FaceDiagonal, Dim::Three, 1.8),
        ] {
            let n = law.cohesive_cells(stencil, dim).unwrap();
            assert!((n / (c * DUCTILITY) - 1.0).abs() < 1e-12, "{n}");
        }
    }
}
