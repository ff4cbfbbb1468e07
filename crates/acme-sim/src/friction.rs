//! Coulomb friction on the embedded-surface contact (modern mode; classic mode stays
//! frictionless, as the thesis).
//!
//! Each patch in contact carries a spring–slider (Cundall and Strack 1979): its tangential
//! stretch ξ grows with the relative tangential motion of the two surfaces at the patch,
//! `ξ += v_t·dt` (first turned into the current tangent plane), and pushes back with
//! `F_t = −k_t·ξ`. While `|F_t| ≤ μ_s·F_n` the patch sticks, so static friction holds a body
//! on an incline without creep; beyond it the patch slides and ξ is cut back to
//! `μ_k·F_n/k_t`, the force then `μ_k·F_n` against the slip. The friction's work is that
//! force against the slip, `−μ_k·F_n·|Δξ_slip|` (never positive); what ξ holds, `½·k_t·ξ²`, is
//! elastic energy of the contact layer. `k_t = k_n·2(1 − ν)/(2 − ν)` (Mindlin's ratio, ν = ¼ as the lattice's) with
//! k_n the patch's normal penalty stiffness. The normal force is the patch's elastic one.

use acme_core::Friction;
use acme_shape::{Real, Vector};
use serde::{Deserialize, Serialize};

/// Mindlin's tangential-to-normal stiffness ratio `2(1 − ν)/(2 − ν)` at ν = ¼.
pub(crate) const TANGENTIAL_RATIO: Real = 6.0 / 7.0;

/// One patch contact's tangential history.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct Slider {
    /// The tangential stretch ξ (m).
    pub xi: Vector,
    /// Sliding in the last step (the kinetic coefficient holds until it sticks again).
    pub sliding: bool,
}

/// What a slider did in one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SliderStep {
    /// The tangential force on the patch (N).
    pub force: Vector,
    /// The energy the slip removed (J, ≤ 0).
    pub work: Real,
    /// The elastic energy ξ holds now (J).
    pub stored: Real,
}

/// Advances `slider` by a step of length `dt` with relative velocity `v_rel` of the patch
/// against its partner (at the new positions), contact normal `n`, tangential stiffness `k_t`
/// and normal force `f_n` (≥ 0).
pub(crate) fn slide(
    slider: &mut Slider,
    v_rel: Vector,
    n: Vector,
    dt: Real,
    k_t: Real,
    f_n: Real,
    friction: Friction,
) -> SliderStep {
    let v_t = v_rel - v_rel.dot(n) * n;
    // Turned into the current tangent plane, keeping its length.
    let old = slider.xi;
    let mut xi = old - old.dot(n) * n;
    let len = xi.length();
    if len > 0.0 {
        xi *= old.length() / len;
    }
    xi += v_t * dt;
    let trial = k_t * xi.length();
    let mu = if slider.sliding {
        friction.kinetic_coefficient
    } else {
        friction.static_coefficient
    };
    let mut work = 0.0;
    slider.sliding = trial > mu * f_n;
    if slider.sliding {
        let keep = if trial > 0.0 {
            friction.kinetic_coefficient * f_n / trial
        } else {
            0.0
        };
        let cut = xi * keep;
        // The slip `ξ − cut` against the force that slides, `k_t·|cut|` = μ_k·F_n: the
        // dissipation of the return map, never positive. (Booking the cut's drop of ½·k_t·ξ²
        // instead counts the predictor's ½·k_t·(v·dt)², which no force paid for: measured 20×
        // the real loss when a patch saturates within a step.)
        work = -k_t * cut.length() * (xi - cut).length();
        xi = cut;
    }
    slider.xi = xi;
    SliderStep {
        force: -k_t * xi,
        work,
        stored: 0.5 * k_t * xi.length_squared(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const N: Vector = Vector::Y;

    #[test]
    fn sticks_below_the_static_limit_and_slides_at_the_kinetic_one() {
        let f = Friction::new(0.5, 0.3);
        let mut s = Slider::default();
        // 1 mm of tangential motion on k_t = 100 N/m: 0.1 N against 0.5 × 1 N: sticks.
        let r = slide(&mut s, Vector::new(1.0, 0.0, 0.0), N, 1e-3, 100.0, 1.0, f);
        assert!(!s.sliding);
        assert!((r.force - Vector::new(-0.1, 0.0, 0.0)).length() < 1e-15);
        assert_eq!(r.work, 0.0);
        assert!((r.stored - 0.5 * 100.0 * 1e-6).abs() < 1e-18);
        // 10 mm more: 1.1 N trial > 0.5 N: slides, at 0.3 N, and the cut is the work.
        let r = slide(&mut s, Vector::new(10.0, 0.0, 0.0), N, 1e-3, 100.0, 1.0, f);
        assert!(s.sliding);
        assert!((r.force.length() - 0.3).abs() < 1e-12);
        // The slip is 11 mm − 3 mm against 0.3 N.
        let expected = -0.3 * 0.008;
        assert!((r.work - expected).abs() < 1e-15, "{}", r.work);
        // Still sliding the same way: kinetic.
        let r = slide(&mut s, Vector::new(1.0, 0.0, 0.0), N, 1e-3, 100.0, 1.0, f);
        assert!(s.sliding && (r.force.length() - 0.3).abs() < 1e-12);
        // Reversing: the stretch unloads and the patch sticks again.
        let r = slide(&mut s, Vector::new(-1.0, 0.0, 0.0), N, 1e-3, 100.0, 1.0, f);
        assert!(!s.sliding && r.force.length() < 0.3);
    }

    #[test]
    fn normal_motion_and_no_load_give_no_tangential_force() {
        let f = Friction::new(0.5, 0.5);
        let mut s = Slider::default();
        let r = slide(&mut s, Vector::new(0.0, -3.0, 0.0), N, 1e-3, 100.0, 1.0, f);
        assert_eq!(r.force, Vector::ZERO);
        // Without a normal force any stretch slides away at zero force.
        let r = slide(&mut s, Vector::new(2.0, 0.0, 0.0), N, 1e-3, 100.0, 0.0, f);
        assert_eq!(r.force, Vector::ZERO);
        assert!(r.work <= 0.0);
    }

    #[test]
    fn the_slider_never_makes_energy() {
        // Random relative motion and loads: every step's work is ≤ 0.
        let f = Friction::new(0.6, 0.4);
        let mut s = Slider::default();
        let mut state: u64 = 7;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for _ in 0..10_000 {
            let v = Vector::new(next(), next(), next()) * 4.0;
            let n = Vector::new(next(), 1.0, next()).normalize();
            let r = slide(&mut s, v, n, 1e-3, 50.0, next() + 0.5, f);
            assert!(r.work <= 0.0);
            assert!(r.force.length() <= 0.6 * 1.0 + 1e-12);
        }
    }
}
