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
//! whole, on its approach δ (the centres of mass approaching along the first contact normal):
//! Walton–Braun generalised to any loading curve (the unloading curve is the loading curve
//! compressed toward δ_p = δ_max·(1 − e²), which returns exactly e² of the work for any
//! shape, and is Walton–Braun for a linear spring), or a dashpot `c·δ̇` with Tsuji's
//! `c = 2·√(5/6)·ζ·√(S·m*)`, S = 1.5·F/δ (Hertz's tangent stiffness). The patch forces are
//! scaled by the factor this gives, so the dissipative force acts where the contact does.

use acme_shape::{Real, Vector};
use glam::DMat3;

use crate::dissipation::{ContactDamping, WaltonBraun, dashpot_ratio};

/// History of one body pair (or body–obstacle) contact for pair-level damping.
#[derive(Clone, Debug, Default)]
pub(crate) struct PairHistory {
    /// Unit normal from A to B (or out of the obstacle) at first touch.
    pub normal: Vector,
    /// Separation of the centres of mass along `normal` at first touch.
    pub touch: Real,
    /// Largest approach so far.
    pub delta_max: Real,
    /// The loading curve (δ, F), δ increasing.
    pub load: Vec<(Real, Real)>,
}

impl PairHistory {
    pub fn new(normal: Vector, touch: Real) -> Self {
        Self {
            normal,
            touch,
            delta_max: 0.0,
            load: vec![(0.0, 0.0)],
        }
    }

    /// The factor on the elastic patch forces (total `f_el`) at approach `delta` and approach
    /// rate `rate`.
    pub fn scale(
        &mut self,
        damping: ContactDamping,
        e: Real,
        m_star: Real,
        delta: Real,
        rate: Real,
        f_el: Real,
    ) -> Real {
        if f_el <= 0.0 {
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
                if delta <= 0.0 {
                    return 1.0;
                }
                let zeta = dashpot_ratio(e);
                let s = 1.5 * f_el / delta;
                let c = 2.0 * (5.0_f64 / 6.0).sqrt() * zeta * (s * m_star).sqrt();
                (1.0 + c * rate / f_el).max(0.0)
            }
        }
    }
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
pub(crate) fn linearised_weights(weights: &[Real; 8], gradients: &[Vector; 8], dx: Vector) -> [Real; 8] {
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
    if det.abs() > 1e-12 { f.inverse() * v } else { v }
}
