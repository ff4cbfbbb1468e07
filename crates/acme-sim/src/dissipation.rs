//! Energy loss in contact: the thesis's rule, which removes none, and two that do.
//!
//! - **Classic** (thesis ch. 5): `k_comp = k` while a spring is shorter than its rest length,
//!   `k_extn = k/e²` while longer. The force is a function of length alone, so the spring is
//!   conservative: it changes the oscillation's shape and removes no energy (VALIDATION.md §4).
//!   A bumper spring is always compressed, so it always uses `k` and rebounds with e = 1.
//! - **Walton–Braun** hysteresis: loading with `k`, unloading with `k/e²` from the largest
//!   overlap, with the residual offset `δ_res = δ_max·(1 − e²)`, so the force returns to zero
//!   before the overlap does and the rebound keeps exactly e² of the energy.
//! - **Dashpot**: `f = k·δ + c·δ̇` with `c = 2ζ·√(k·m*)` and `ζ = −ln e/√(π² + ln² e)`. The
//!   contact ends when the overlap returns to zero (the force is not clipped at zero: clipping
//!   gives e = 0.5503 for a 0.5 target; VALIDATION.md §4).

use acme_shape::Real;
use serde::{Deserialize, Serialize};

/// How contacts lose energy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ContactDamping {
    /// No loss at all.
    None,
    /// The thesis's k_comp / k_extn rule (removes no energy; kept to show it).
    ClassicSpring,
    /// Walton–Braun loading/unloading hysteresis (modern default).
    #[default]
    WaltonBraun,
    /// A linear dashpot in parallel with the contact spring, ζ from e.
    Dashpot,
}

/// `"none"`, `"classic-spring"`, `"walton-braun"` (or `"wb"`) or `"dashpot"` (any case).
///
/// ```
/// use acme_sim::ContactDamping;
/// assert_eq!("wb".parse::<ContactDamping>(), Ok(ContactDamping::WaltonBraun));
/// assert!("viscous".parse::<ContactDamping>().is_err());
/// ```
impl std::str::FromStr for ContactDamping {
    type Err = acme_core::UnknownName;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        acme_core::UnknownName::lookup(
            "contact damping",
            s,
            &["none", "classic-spring", "walton-braun", "wb", "dashpot"],
            &[
                Self::None,
                Self::ClassicSpring,
                Self::WaltonBraun,
                Self::WaltonBraun,
                Self::Dashpot,
            ],
        )
    }
}

/// ζ of a linear spring–dashpot that gives restitution `e`: `−ln e/√(π² + ln² e)`.
#[inline]
#[must_use]
pub fn dashpot_ratio(e: Real) -> Real {
    let l = e.ln();
    -l / (std::f64::consts::PI * std::f64::consts::PI + l * l).sqrt()
}

/// The restitution a linear spring–dashpot of damping ratio ζ gives:
/// `exp(−π·ζ/√(1 − ζ²))`.
#[inline]
#[must_use]
pub fn dashpot_restitution(zeta: Real) -> Real {
    (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp()
}

/// The classic rule's spring constant for a spring of stiffness `k` at `length` against `rest`.
#[inline]
#[must_use]
pub fn classic_spring_constant(k: Real, length: Real, rest: Real, e: Real) -> Real {
    if length > rest { k / (e * e) } else { k }
}

/// History of one Walton–Braun contact: the largest overlap and the force reached there.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WaltonBraun {
    /// Largest overlap so far in this contact.
    pub overlap_max: Real,
}

impl WaltonBraun {
    /// The force magnitude (≥ 0) at `overlap` (> 0 is overlapping) for loading stiffness `k` and
    /// restitution `e`, updating the history. Loading follows `k·δ`; unloading follows
    /// `(k/e²)·(δ − δ_res)` with `δ_res = δ_max·(1 − e²)`, clipped at zero.
    #[inline]
    pub fn force(&mut self, k: Real, e: Real, overlap: Real) -> Real {
        if overlap >= self.overlap_max {
            self.overlap_max = overlap;
            return k * overlap;
        }
        let k_unload = k / (e * e);
        let residual = self.overlap_max * (1.0 - e * e);
        (k_unload * (overlap - residual)).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeta_table_of_validation_md() {
        // VALIDATION.md §4: e = 0.9, 0.7, 0.5 give ζ = 0.03352, 0.11281, 0.21545.
        for (e, z) in [(0.9, 0.03352), (0.7, 0.11281), (0.5, 0.21545)] {
            assert!((dashpot_ratio(e) - z).abs() < 5e-6, "e = {e}");
            assert!((dashpot_restitution(dashpot_ratio(e)) - e).abs() < 1e-12);
        }
    }

    #[test]
    fn walton_braun_returns_e_squared_of_the_work() {
        // Quasi-static loop: work in = ½kδ², work out = ½(k/e²)(δ − δ_res)² = e²·work in.
        let (k, e) = (3.0, 0.6);
        let mut wb = WaltonBraun::default();
        let n = 100_000;
        let dmax = 0.01;
        let (mut w_in, mut w_out) = (0.0, 0.0);
        let mut prev = 0.0;
        for i in 1..=n {
            let d = dmax * i as Real / n as Real;
            let f = wb.force(k, e, d);
            w_in += f * (d - prev);
            prev = d;
        }
        for i in (0..n).rev() {
            let d = dmax * i as Real / n as Real;
            let f = wb.force(k, e, d);
            w_out += f * (prev - d);
            prev = d;
        }
        assert!((w_out / w_in - e * e).abs() < 1e-3, "{}", w_out / w_in);
    }

    #[test]
    fn classic_rule_is_stiffer_in_extension() {
        assert_eq!(classic_spring_constant(1.0, 0.9, 1.0, 0.5), 1.0);
        assert_eq!(classic_spring_constant(1.0, 1.1, 1.0, 0.5), 4.0);
    }
}
