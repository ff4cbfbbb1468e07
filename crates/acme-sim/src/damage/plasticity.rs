//! Denting: how a spring's rest length moves past the dent threshold.

use acme_core::Mode;
use acme_shape::Real;

/// How a dented spring's rest length moves (MODEL.md §9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DentRule {
    /// The thesis: when `|l − l0| > s·l0` the rest length becomes the current length,
    /// `l0 ← l`. The spring's force drops to zero at every dent.
    Reset,
    /// Elastic–perfectly-plastic return map: when the elastic stretch `|l − l0|` exceeds
    /// `s·r0` (r0 the spring's as-built length), `l0 ← l − sign(l − l0)·s·r0`. The force
    /// stays at the yield value `k·s·r0`.
    ReturnMap,
}

impl DentRule {
    /// [`Reset`](Self::Reset) for classic bodies, [`ReturnMap`](Self::ReturnMap) for modern
    /// ones.
    #[must_use]
    pub fn for_mode(mode: Mode) -> Self {
        match mode {
            Mode::Classic => Self::Reset,
            Mode::Modern => Self::ReturnMap,
        }
    }

    /// The new rest length of a spring of current length `length`, rest length `rest` and
    /// as-built length `built` whose dent strain is `strain`, or `None` when it does not dent.
    #[inline]
    #[must_use]
    pub fn dented_rest_length(
        self,
        length: Real,
        rest: Real,
        built: Real,
        strain: Real,
    ) -> Option<Real> {
        let stretch = length - rest;
        match self {
            Self::Reset => (stretch.abs() > strain * rest).then_some(length),
            Self::ReturnMap => {
                let limit = strain * built;
                (stretch.abs() > limit).then(|| length - stretch.signum() * limit)
            }
        }
    }
}

/// The fraction of the uniaxial yield strain ε_y = σ_y / Y at which a spring along the site
/// offset `o` dents when the threshold comes from a yield stress.
///
/// Under uniaxial stress along a lattice axis, the lattice strain is `ε·diag(1, −ν, −ν)`, so a
/// spring of unit direction n carries the strain `ε·(n_a²·(1 + ν) − ν)` (a the loaded axis).
/// The factor is the largest of these over the axes: 1 for the axis springs, `(1 − ν)/2` for
/// face diagonals (3/8 at ν = 1/4, 1/3 in the 2D lattice) and `(1 − 2ν)/3` for body diagonals.
/// Every spring that carries a bar's load then yields at the same strain ε_y, so the bar's
/// force rises to `σ_y·A` and stays there (docs/fracture.md derives it).
#[must_use]
pub fn yield_strain_factor(o: [i32; 3], poisson: Real) -> Real {
    let n2 = (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) as Real;
    let largest = o.iter().map(|&c| (c * c) as Real).fold(0.0, Real::max) / n2;
    largest * (1.0 + poisson) - poisson
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reset_drops_the_force_to_zero() {
        // 6 % stretch past a 5 % threshold: rest becomes the length.
        assert_eq!(
            DentRule::Reset.dented_rest_length(1.06, 1.0, 1.0, 0.05),
            Some(1.06)
        );
        assert_eq!(
            DentRule::Reset.dented_rest_length(1.04, 1.0, 1.0, 0.05),
            None
        );
        // Compression dents too.
        assert_eq!(
            DentRule::Reset.dented_rest_length(0.9, 1.0, 1.0, 0.05),
            Some(0.9)
        );
    }

    #[test]
    fn return_map_keeps_the_yield_stretch() {
        let (built, s) = (2.0, 0.01);
        for (length, rest) in [(2.05, 2.0), (1.9, 2.0), (2.2, 2.1)] {
            let new = DentRule::ReturnMap
                .dented_rest_length(length, rest, built, s)
                .unwrap();
            // The elastic stretch left is exactly the limit s·r0, with the sign it had.
            let left: Real = length - new;
            assert!((left.abs() - s * built).abs() < 1e-15, "{length} {rest}");
            assert_eq!(left.signum(), (length - rest).signum());
        }
        assert_eq!(
            DentRule::ReturnMap.dented_rest_length(2.019, 2.0, built, s),
            None
        );
    }

    #[test]
    fn yield_factors() {
        assert_eq!(yield_strain_factor([1, 0, 0], 0.25), 1.0);
        assert!((yield_strain_factor([1, -1, 0], 0.25) - 0.375).abs() < 1e-15);
        assert!((yield_strain_factor([1, 1, 0], 1.0 / 3.0) - 1.0 / 3.0).abs() < 1e-15);
        assert!((yield_strain_factor([1, 1, -1], 0.25) - 1.0 / 6.0).abs() < 1e-15);
        // ν = 0 (axis stencil): a diagonal would carry half.
        assert_eq!(yield_strain_factor([0, 1, 1], 0.0), 0.5);
    }
}
