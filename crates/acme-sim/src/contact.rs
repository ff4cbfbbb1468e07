//! Contact forces: the thesis's bumper springs, the modern embedded-surface traction, and
//! static obstacles.
//!
//! # Bumper springs (classic)
//! For a colliding pair of peripheral particles a ∈ A, b ∈ B within the tolerance d_t:
//! `k_new = k_A·k_B/(k_A + k_B)` with `k = Y·l` per body (thesis eq. 5.1–5.3), force
//! `k_new·(d_t − d)` along the line between them, repulsive only. A particle meets an obstacle
//! through its own bumper alone: stiffness `k_A`, rest length `d_t/2`, so a lattice's cell faces
//! touch the obstacle.
//!
//! # Embedded surface (modern)
//! Each patch p of body A (current centroid x_p, area A_p) finds the nearest patch q of body B
//! facing it; the overlap is `g = −(x_p − x_q)·n_q` when positive. The traction `κ·g` with
//! `κ = κ_A·κ_B/(κ_A + κ_B)`, `κ = β·E/l`, acts on p along n_q with force `½·κ·A_p·g` (both
//! bodies' patches do this, so each contact area is counted once). The reaction acts on B at
//! the same point x_p, spread with q's weights linearised to x_p, so the pair of forces has no
//! moment and angular momentum is kept to round-off.
//!
//! # Damping of a body pair
//! Penalty layers are much stiffer than the bulk, so a dashpot or hysteresis per patch would
//! see almost no motion and remove almost no energy. The modern models act on the pair as a
//! whole, on its approach δ (the centres of mass approaching along the first contact normal)
//! and its rate δ̇, by scaling the elastic patch forces (total `F_el`) by a factor λ ≥ 0, so the
//! dissipative force acts where the contact does. The rebound speed of the centres of mass
//! follows from the work of the total force along δ alone, so these models set e directly.
//! - **Walton–Braun**, generalised to any loading curve: the unloading curve is the recorded
//!   loading curve compressed toward δ_p = δ_max·(1 − e²), which returns exactly e² of the
//!   work for any shape, and is Walton–Braun for a linear spring.
//! - **Dashpot**, viscous unloading in Hunt–Crossley form: loading follows the elastic patch
//!   forces (and is recorded, as for Walton–Braun); unloading follows the recorded loading
//!   curve times `1 − ĉ·|δ̇|/v_in`, v_in the largest approach rate of the contact (the impact
//!   speed). The force is proportional to the elastic one, so it vanishes where that does and
//!   never pulls. The centres of mass then obey `m*·v·dv = −F_load(δ)·(1 − ĉ·v/v_in)·dδ`,
//!   whose integral fixes e for any loading curve: with x = ĉ·e,
//!   `(−x − ln(1 − x))/x² = 1/(2e²)`, solved by [`dashpot_factor`].
//!
//!   Why only on unloading, and on the recorded curve rather than as a factor on the current
//!   patch forces: the stiff penalty layer sits in series with the much softer bulk, so a
//!   factor on the layer's force is absorbed by the layer's overlap (the layer compresses a
//!   little more or less and the bulk carries its own elastic force), and no contact-level
//!   force can exceed the bulk's elastic force at δ. Measured at 8 cells per radius, targets
//!   0.9 / 0.7 / 0.5: Tsuji's dashpot `c = 2·√(5/6)·ζ·√(S·m*)`, `S = 1.5·F_el/δ`, gave
//!   e = 0.959 / 0.840 / 0.765 and injected energy (S sees the penalty layer at first touch,
//!   so the damping force jumps); a Hunt–Crossley factor `1 + χ·δ̇` on the patch forces gave
//!   0.963 / 0.864 / 0.651 (docs/contact.md). Prescribing the force, as Walton–Braun does,
//!   removes the dependence on the layer.
//!
//! With e = 1 both models are elastic (λ = 1).

//!
//! This module holds the contact laws; the stages that find contacts and apply them are in
//! `pipeline/contact.rs` and `pipeline/obstacles.rs`.

use acme_shape::{Real, Vector};
use glam::DMat3;
use serde::{Deserialize, Serialize};

use crate::dissipation::{ContactDamping, WaltonBraun, dashpot_ratio};

/// History of one body pair (or body–obstacle) contact for pair-level damping.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(crate) struct PairHistory {
    /// The approach δ so far: the shortening of the centres' separation along the contact
    /// normal, summed pass by pass since first touch (so motion along the contact, a slide or
    /// a roll, is no approach).
    pub approach: Real,
    /// The centres' separation at the last pass (B's centre less A's; for an obstacle, the
    /// wall's travel less the body's centre).
    pub separation: Option<Vector>,
    /// Largest approach so far.
    pub delta_max: Real,
    /// The loading curve (δ, F), δ increasing.
    pub load: Vec<(Real, Real)>,
    /// Largest approach rate so far (the impact speed).
    pub speed_in: Real,
    /// The dashpot's factor ĉ for the restitution it was computed for: (e, ĉ).
    pub dashpot: Option<(Real, Real)>,
}

impl Default for PairHistory {
    /// A contact that has just begun: the loading curve starts at (0, 0).
    fn default() -> Self {
        Self::new()
    }
}

impl PairHistory {
    /// Adds the step's approach along `normal` for the centres' separation `now`; returns δ.
    pub fn advance(&mut self, now: Vector, normal: Vector) -> Real {
        if let Some(before) = self.separation {
            self.approach -= (now - before).dot(normal);
        }
        self.separation = Some(now);
        self.approach
    }

    pub fn new() -> Self {
        Self {
            approach: 0.0,
            separation: None,
            delta_max: 0.0,
            load: vec![(0.0, 0.0)],
            speed_in: 0.0,
            dashpot: None,
        }
    }

    /// The factor on the elastic patch forces (total `f_el`) at approach `delta` and approach
    /// rate `rate`. `_m_star` (the pair's reduced mass) is kept for models that need it.
    pub fn scale(
        &mut self,
        damping: ContactDamping,
        e: Real,
        _m_star: Real,
        delta: Real,
        rate: Real,
        f_el: Real,
    ) -> Real {
        if f_el <= 0.0 || e >= 1.0 {
            return 1.0;
        }
        match damping {
            ContactDamping::None | ContactDamping::ClassicSpring => 1.0,
            ContactDamping::WaltonBraun => {
                if delta >= self.delta_max {
                    self.delta_max = delta;
                    self.load.push((delta, f_el));
                    return 1.0;
                }
                let dp = self.delta_max * (1.0 - e * e);
                if delta <= dp {
                    return 0.0;
                }
                let equiv = self.delta_max * (delta - dp) / (self.delta_max - dp);
                (interpolate(&self.load, equiv) / f_el).clamp(0.0, 1.0)
            }
            ContactDamping::Dashpot => {
                self.speed_in = self.speed_in.max(rate);
                if delta >= self.delta_max {
                    self.delta_max = delta;
                    self.load.push((delta, f_el));
                    return 1.0;
                }
                if self.speed_in <= 0.0 {
                    return 1.0;
                }
                let c_hat = match self.dashpot {
                    Some((e0, c)) if e0 == e => c,
                    _ => {
                        let c = dashpot_factor(e);
                        self.dashpot = Some((e, c));
                        c
                    }
                };
                // Approaching again below δ_max: the recorded (elastic) curve, undamped.
                let viscous = (1.0 + c_hat * rate.min(0.0) / self.speed_in).max(0.0);
                (interpolate(&self.load, delta) * viscous / f_el).clamp(0.0, 1.0)
            }
        }
    }
}

/// The factor ĉ of the viscous unloading `F = F_load(δ)·(1 − ĉ·|δ̇|/v_in)` that gives
/// restitution `e` ∈ (0, 1]: x = ĉ·e solves `(−x − ln(1 − x))/x² = 1/(2e²)` (left side
/// rising from ½ at x = 0 to ∞ at x = 1), by bisection on x. For small e the root is
/// 1 − O(exp(−1/(2e²))): below e ≈ 0.2 it is x = 1 to f64 precision, ĉ = 1/e, and the unloading
/// force vanishes as the rebound speed reaches e·v_in (Walton–Braun suits such low e better).
pub(crate) fn dashpot_factor(e: Real) -> Real {
    if e >= 1.0 {
        return 0.0;
    }
    let target = 0.5 / (e * e);
    let h = |x: Real| (-x - (-x).ln_1p()) / (x * x);
    let (mut lo, mut hi): (Real, Real) = (0.0, 1.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if h(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi) / e
}

/// Linear interpolation in a table sorted by its first column.
fn interpolate(table: &[(Real, Real)], x: Real) -> Real {
    match table.binary_search_by(|(d, _)| d.total_cmp(&x)) {
        Ok(i) => table[i].1,
        Err(0) => table[0].1,
        Err(i) if i == table.len() => table[i - 1].1,
        Err(i) => {
            let (x0, y0) = table[i - 1];
            let (x1, y1) = table[i];
            y0 + (y1 - y0) * (x - x0) / (x1 - x0)
        }
    }
}

/// Force magnitude (≥ 0 or, for the unclipped dashpot, any sign) of a bumper-spring contact.
///
/// `overlap` = d_t − d (> 0), `rate` its time derivative, `k` the series stiffness, `m_star`
/// the reduced mass of the two particles (the particle's mass against an obstacle).
pub(crate) fn bumper_force(
    damping: ContactDamping,
    history: &mut WaltonBraun,
    k: Real,
    e: Real,
    m_star: Real,
    overlap: Real,
    rate: Real,
) -> Real {
    match damping {
        // A bumper is always compressed, so the thesis's rule always uses k_comp = k.
        ContactDamping::None | ContactDamping::ClassicSpring => k * overlap,
        ContactDamping::WaltonBraun => history.force(k, e, overlap),
        ContactDamping::Dashpot => {
            let c = 2.0 * dashpot_ratio(e) * (k * m_star).sqrt();
            k * overlap + c * rate
        }
    }
}

/// Weights of patch `weights`/`gradients` linearised to a reference offset `dx`:
/// `w_i + ∇w_i·dx`. They sum to 1 and reproduce affine fields exactly.
#[inline]
pub(crate) fn linearised_weights(
    weights: &[Real; 8],
    gradients: &[Vector; 8],
    dx: Vector,
) -> [Real; 8] {
    let mut w = *weights;
    for (wi, g) in w.iter_mut().zip(gradients) {
        *wi += g.dot(dx);
    }
    w
}

/// `F⁻¹·v`, or `v` when F is singular.
#[inline]
pub(crate) fn solve(f: DMat3, v: Vector) -> Vector {
    let det = f.determinant();
    if det.abs() > 1e-12 {
        f.inverse() * v
    } else {
        v
    }
}

/// The offset of a contact's overlap after a step. Growth within `allowed` (what motion can
/// explain) pushes; growth beyond it did not come from motion (fracture opened the surface, a
/// patch found a partner it was already behind), and the *whole* of that step's growth is
/// added to the last offset: keeping the allowance of it would let every such contact start
/// with `½·k·allowed²` of penalty energy from nowhere (issue 12: the 6 m egg, breaking into
/// 621 pieces, gained 1 % that way, 7 new patch contacts of 2–3·10⁻⁴ J each in one step).
/// The motion that step did toward the overlap is then lost with it, a loss of at most
/// `½·k·(allowed/2)²` per such contact. The offset never exceeds the overlap, so it shrinks as
/// the surfaces separate. The penalty acts on `overlap − offset` and an offset never does
/// work: energy can only be lost by it, never made.
pub(crate) fn grown_offset(
    last_offset: Real,
    last_overlap: Real,
    overlap: Real,
    allowed: Real,
) -> Real {
    let growth = overlap - last_overlap;
    let jump = if growth > allowed { growth } else { 0.0 };
    (last_offset + jump).min(overlap)
}

/// How much an overlap along `normal` may grow in one step by motion: twice the relative
/// displacement `|v·n|·dt + ½·|a|·dt²` of the drift that just happened, plus 10⁻⁶ of a cell.
/// Growth beyond it is an overlap that no motion explains (see `collect_pushes`, pipeline/contact.rs). The first
/// force pass (`dt = 0`, before any step) allows everything: bodies placed overlapping are
/// pushed apart, as the user set them up.
pub(crate) fn step_allowance(v: Vector, a: Vector, normal: Vector, dt: Real, l: Real) -> Real {
    if dt == 0.0 {
        return Real::INFINITY;
    }
    2.0 * (v.dot(normal).abs() * dt + 0.5 * a.length() * dt * dt) + 1e-6 * l
}

/// The damping force of a pair along its contact normal, on the body whose elastic contact
/// force along the normal is `f_line`: `(λ − 1)·f_line`, the part of the contact force the pair
/// model takes away. It acts as a rigid wrench at the contact point ([`spread_rigid`]: every
/// particle accelerated as the body would be, rigid, under that force there), and only while
/// the pair separates (`rate` < 0, the rigid approach rate at the contact point); zero in the
/// first force pass (`dt` = 0).
///
/// Why not on the patches: the pair model's λ follows the approach of the bodies, but the
/// surfaces in contact do not move with them. At the start of every rebound the bulk behind
/// the contact still compresses it, and a body resting on a support vibrates against it while
/// it stands still. A factor λ < 1 on the patch forces while the surfaces close in brakes them
/// less than the elastic force would, and pumps energy into the vibration (issue 11: a disc
/// dropped on the floor climbed back above its drop energy while resting, a pile of 25 discs
/// to +1405 %). As a rigid wrench the damping force sees exactly the motion it opposes, so its
/// power `(λ − 1)·f_line·rate` is never positive, it excites no vibration, and, applied to both
/// bodies at the same point, it keeps momentum and angular momentum.
///
/// Why at the contact point along the contact normal, not along the line of the centres: a
/// block sliding on a long slab moves its centre along the slab, and the line of the centres
/// turns; damping along it acted as friction on a frictionless pair (measured: a block
/// launched at 0.2 m/s stopped within 11 mm).
pub(crate) fn centre_damping(lambda: Real, f_line: Real, rate: Real, dt: Real) -> Real {
    if lambda >= 1.0 || rate >= 0.0 || dt <= 0.0 {
        return 0.0;
    }
    (lambda - 1.0) * f_line
}

/// A body's rigid motion: its mass, centre of mass, velocity and the angular velocity
/// `ω = I⁻¹·L` about the centre (I the inertia tensor there, L the angular momentum). A force
/// spread over the body as a rigid wrench ([`spread_rigid`]) does the power `F·u(P)` on it,
/// `u(P) = v + ω × (P − c)` the rigid velocity at its point P.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub(crate) struct Rigid {
    pub mass: Real,
    pub com: Vector,
    pub velocity: Vector,
    pub omega: Vector,
    /// I⁻¹, or `None` when I is singular (one particle, or all on a line).
    pub inertia_inv: Option<DMat3>,
}

impl Rigid {
    /// Two passes over `body`'s particles.
    pub(crate) fn of(body: &acme_core::Body) -> Self {
        let p = &body.particles;
        let (mut m, mut moment, mut momentum) = (0.0, Vector::ZERO, Vector::ZERO);
        for ((&x, &v), &mi) in p.position.iter().zip(&p.velocity).zip(&p.mass) {
            m += mi;
            moment += mi * x;
            momentum += mi * v;
        }
        let (com, velocity) = (moment / m, momentum / m);
        let mut inertia = DMat3::ZERO;
        let mut l = Vector::ZERO;
        for ((&x, &v), &mi) in p.position.iter().zip(&p.velocity).zip(&p.mass) {
            let r = x - com;
            inertia += mi
                * (DMat3::from_diagonal(Vector::splat(r.length_squared()))
                    - DMat3::from_cols(r * r.x, r * r.y, r * r.z));
            l += mi * r.cross(v - velocity);
        }
        let scale = inertia.x_axis.x + inertia.y_axis.y + inertia.z_axis.z;
        let det = inertia.determinant();
        let inertia_inv =
            (scale > 0.0 && det.abs() > 1e-12 * scale.powi(3)).then(|| inertia.inverse());
        let omega = inertia_inv.map_or(Vector::ZERO, |inv| inv * l);
        Self {
            mass: m,
            com,
            velocity,
            omega,
            inertia_inv,
        }
    }

    /// The rigid motion of `body` kept in `slot` for this force pass, computed on first use:
    /// a body in several contacts walks its particles once.
    pub(crate) fn cached(slot: &mut Option<Self>, body: &acme_core::Body) -> Self {
        *slot.get_or_insert_with(|| Self::of(body))
    }

    /// The rigid velocity at `point`.
    pub(crate) fn velocity_at(&self, point: Vector) -> Vector {
        self.velocity + self.omega.cross(point - self.com)
    }
}

/// Adds `force`, acting at `point`, to `body`'s particle forces as a rigid wrench: each particle
/// gets `mᵢ·(F/M + α × (xᵢ − c))` with `α = I⁻¹·((P − c) × F)`, so the body's momentum and
/// angular momentum change as under the force at P, and the distribution excites no vibration.
pub(crate) fn spread_rigid(
    body: &acme_core::Body,
    rigid: &Rigid,
    point: Vector,
    force: Vector,
    into: &mut [Vector],
) {
    let a = force / rigid.mass;
    let alpha = rigid
        .inertia_inv
        .map_or(Vector::ZERO, |inv| inv * (point - rigid.com).cross(force));
    for ((f, mi), x) in into
        .iter_mut()
        .zip(&body.particles.mass)
        .zip(&body.particles.position)
    {
        *f += *mi * (a + alpha.cross(*x - rigid.com));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An independent integration (RK4) of a pair on the loading curve `f(δ)`, elastic while
    /// approaching, unloading on `f(δ)·(1 − ĉ·|δ̇|/v_in)`: the rebound speed over the impact
    /// speed.
    fn rk4_restitution(f: impl Fn(Real) -> Real, c: Real, v_in: Real, h: Real) -> Real {
        let accel = |x: Real, v: Real| -> Real {
            if x <= 0.0 {
                0.0
            } else {
                -f(x) * (1.0 + c * v.min(0.0) / v_in).max(0.0)
            }
        };
        let (mut x, mut v) = (0.0_f64, v_in);
        loop {
            let (k1x, k1v) = (v, accel(x, v));
            let (k2x, k2v) = (
                v + 0.5 * h * k1v,
                accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v),
            );
            let (k3x, k3v) = (
                v + 0.5 * h * k2v,
                accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v),
            );
            let (k4x, k4v) = (v + h * k3v, accel(x + h * k3x, v + h * k3v));
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            if x <= 0.0 {
                return -v / v_in;
            }
        }
    }

    #[test]
    fn dashpot_factor_gives_the_restitution_for_any_loading_curve() {
        // Below e ≈ 0.2, 1 − ĉ·e falls under e^(−1/(2e²)) and ĉ is 1/e to f64 precision (the
        // force vanishes at rebound speed e·v_in): the model degenerates, see the docs.
        for e in [0.95, 0.9, 0.7, 0.5, 0.3] {
            let c = dashpot_factor(e);
            assert!(c > 0.0 && c * e < 1.0, "e = {e}: ĉ = {c}");
            // Hertz (δ^{3/2}) at 1 m/s, a linear spring at 3 m/s, a stiffening cubic.
            let hertz = rk4_restitution(|x| x * x.sqrt(), c, 1.0, 1e-4);
            let linear = rk4_restitution(|x| 40.0 * x, c, 3.0, 1e-4);
            let cubic = rk4_restitution(|x| 5.0 * x * x * x, c, 0.5, 1e-3);
            for got in [hertz, linear, cubic] {
                assert!((got - e).abs() < 1e-4, "e = {e}: ĉ = {c}, got {got}");
            }
        }
        assert_eq!(dashpot_factor(1.0), 0.0);
        // Small loss: h(x) ≈ ½ + x/3 and 1/(2e²) ≈ ½ + (1 − e), so ĉ ≈ 3(1 − e) to first
        // order (twice Hunt and Crossley's 3(1 − e)/2, which damps loading too), within 2 % at
        // e = 0.99.
        let c = dashpot_factor(0.99);
        assert!((c / 0.03 - 1.0).abs() < 0.02, "{c}");
    }

    #[test]
    fn overlap_that_motion_explains_gets_no_offset_and_a_jump_is_absorbed() {
        // Growth within the allowance: no offset, the whole overlap pushes.
        assert_eq!(grown_offset(0.0, 0.0, 1e-4, 2e-4), 0.0);
        assert_eq!(grown_offset(0.0, 1e-4, 2.5e-4, 2e-4), 0.0);
        // A new contact already 3 mm deep with 1 µm allowed: all of it is offset (the push
        // starts from zero, no energy appears).
        let g0 = grown_offset(0.0, 0.0, 3e-3, 1e-6);
        assert_eq!(g0, 3e-3);
        // An old contact whose overlap jumps: the whole jump is added.
        assert_eq!(grown_offset(1e-4, 2e-4, 9e-4, 1e-5), 1e-4 + (9e-4 - 2e-4));
        // Pressing further by motion keeps the offset; the push grows.
        assert_eq!(grown_offset(g0, 3e-3, 3.1e-3, 2e-4), g0);
        // Separating shrinks it with the overlap, so the push never jumps up.
        assert_eq!(grown_offset(g0, 3e-3, 1e-3, 2e-4), 1e-3);
        // An infinite allowance (the first force pass) never offsets.
        assert_eq!(grown_offset(0.0, 0.0, 5e-3, Real::INFINITY), 0.0);
    }

    #[test]
    fn elastic_pair_is_not_scaled() {
        let mut h = PairHistory::new();
        for damping in [ContactDamping::WaltonBraun, ContactDamping::Dashpot] {
            assert_eq!(h.scale(damping, 1.0, 1.0, 0.1, 1.0, 5.0), 1.0);
            assert_eq!(h.scale(damping, 1.0, 1.0, 0.05, -1.0, 2.0), 1.0);
        }
    }

    #[test]
    fn dashpot_loads_elastically_and_never_pulls() {
        let mut h = PairHistory::new();
        let d = ContactDamping::Dashpot;
        // Loading at 2 m/s records the curve F = 10⁴ N/m · δ and is not scaled.
        for i in 1..=10 {
            let delta = 1e-3 * i as Real;
            assert_eq!(h.scale(d, 0.5, 1.0, delta, 2.0, 1e4 * delta), 1.0);
        }
        let c = dashpot_factor(0.5);
        // Unloading at 0.5 m/s through δ = 5e-3: the curve's 50 N times 1 − ĉ/4, over the
        // layer's 80 N.
        let l = h.scale(d, 0.5, 1.0, 5e-3, -0.5, 80.0);
        assert!((l - 50.0 * (1.0 - 0.25 * c) / 80.0).abs() < 1e-12, "{l}");
        // Separating faster than v_in/ĉ: zero, never attractive.
        assert_eq!(h.scale(d, 0.5, 1.0, 4e-3, -20.0, 40.0), 0.0);
    }
}
