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

use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet};

use acme_collide::{Broadphase, PointCloud, classic_tolerance, obstacle_contacts};
use acme_core::{Body, BodyHandle};
use acme_shape::{Real, Vector};
use glam::DMat3;

use crate::SimError;
use crate::config::ContactModel;
use crate::dissipation::{ContactDamping, WaltonBraun, dashpot_ratio};
use crate::events::Partner;
use crate::world::{
    BodyState, BumperKey, ObstacleKey, PatchKey, Simulation, bumper_stiffness, two_mut,
};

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
    /// Largest approach rate so far (the impact speed).
    pub speed_in: Real,
    /// The dashpot's factor ĉ for the restitution it was computed for: (e, ĉ).
    pub dashpot: Option<(Real, Real)>,
}

impl PairHistory {
    pub fn new(normal: Vector, touch: Real) -> Self {
        Self {
            normal,
            touch,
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

impl Simulation {
    /// The contact tolerance d_t of the bumper model.
    pub(crate) fn tolerance(&self) -> Result<Real, SimError> {
        match self.config.contact {
            ContactModel::Bumper { tolerance: Some(t) } => Ok(t),
            _ => {
                let sizes: Vec<Real> = self.scene.bodies.iter().map(|(_, b)| b.cell_size).collect();
                if sizes.is_empty() {
                    return Ok(1.0);
                }
                Ok(classic_tolerance(&sizes)?)
            }
        }
    }

    /// Whether a body meets others through its surface patches.
    pub(crate) fn uses_surface(&self, body: &Body) -> bool {
        matches!(self.config.contact, ContactModel::Surface { .. }) && !body.surface.is_empty()
    }

    pub(crate) fn body_contacts(
        &mut self,
        dt: Real,
        touching: &mut BTreeSet<(BodyHandle, Partner)>,
    ) -> Result<(), SimError> {
        if self.scene.bodies.len() < 2 {
            return Ok(());
        }
        self.bumper_contacts(dt, touching)?;
        if let ContactModel::Surface { beta } = self.config.contact {
            self.surface_contacts(beta, dt, touching)?;
        }
        Ok(())
    }

    /// Bumper springs between peripheral particles (all bodies in the bumper model; in the
    /// surface model, bodies without patches).
    pub(crate) fn bumper_contacts(
        &mut self,
        dt: Real,
        touching: &mut BTreeSet<(BodyHandle, Partner)>,
    ) -> Result<(), SimError> {
        let d_t = self.tolerance()?;
        let handles: Vec<BodyHandle> = self
            .scene
            .bodies
            .iter()
            .filter(|(_, b)| !self.uses_surface(b))
            .map(|(h, _)| h)
            .collect();
        if handles.len() < 2 {
            return Ok(());
        }
        let list = {
            let clouds: Vec<PointCloud<'_>> = handles
                .iter()
                .map(|h| {
                    let body = self.scene.bodies.get(*h).expect("body");
                    let st = self.states[h.index as usize].as_ref().expect("state");
                    PointCloud::new(h.index, &body.particles.position, &st.peripheral)
                })
                .collect();
            match self.voxel.as_mut() {
                Some(v) => v.find_contacts(&clouds, d_t)?,
                None => self.grid.find_contacts(&clouds, d_t)?,
            }
        };
        let damping = self.config.damping;
        let offsets_on = self.config.mode == acme_core::Mode::Modern;
        let by_index: HashMap<u32, BodyHandle> = handles.iter().map(|h| (h.index, *h)).collect();
        let mut live: HashMap<BumperKey, WaltonBraun> = HashMap::new();
        let mut offsets_now: HashMap<BumperKey, (Real, Real)> = HashMap::new();
        for bc in &list.contacts {
            let (ha, hb) = (by_index[&bc.a], by_index[&bc.b]);
            let ba = self.scene.bodies.get(ha).expect("body");
            let bb = self.scene.bodies.get(hb).expect("body");
            let (ka, kb) = (bumper_stiffness(ba), bumper_stiffness(bb));
            let k = ka * kb / (ka + kb);
            let e = ba.material.restitution().min(bb.material.restitution());
            let (ia, ib) = (ha.index as usize, hb.index as usize);
            let (sa, sb) = two_mut(&mut self.states, ia, ib);
            let (sa, sb) = (sa.as_mut().expect("state"), sb.as_mut().expect("state"));
            for pair in &bc.pairs {
                let (i, j) = (pair.a as usize, pair.b as usize);
                let (mi, mj) = (ba.particles.mass[i], bb.particles.mass[j]);
                // The velocity at the new positions to first order (v + a·dt): the half-step
                // velocity lags them by dt/2 and biases a dashpot's e by O(ω·dt).
                let vi = ba.particles.velocity[i] + sa.accel_old[i] * dt;
                let vj = bb.particles.velocity[j] + sb.accel_old[j] * dt;
                let rate = -(vj - vi).dot(pair.normal);
                let key = (bc.a, pair.a, bc.b, pair.b);
                let mut hist = self.bumper_history.get(&key).copied().unwrap_or_default();
                let mut overlap = d_t - pair.distance;
                if offsets_on {
                    // Particles that fracture leaves inside each other's tolerance (a crushed
                    // zone splitting into fragments) start from an offset, as patches do
                    // (collect_pushes): the overlap may grow by the step's approach only.
                    let (last_offset, last_overlap) =
                        self.bumper_offsets.get(&key).copied().unwrap_or((0.0, 0.0));
                    let a_rel = sb.accel_old[j] - sa.accel_old[i];
                    let v_rel = bb.particles.velocity[j] - ba.particles.velocity[i];
                    let allowed = step_allowance(v_rel, a_rel, pair.normal, dt, d_t);
                    let offset = grown_offset(last_offset, last_overlap, overlap, allowed);
                    offsets_now.insert(key, (offset, overlap));
                    overlap -= offset;
                }
                let mag =
                    bumper_force(damping, &mut hist, k, e, mi * mj / (mi + mj), overlap, rate);
                live.insert(key, hist);
                let f = pair.normal * mag;
                sa.force[i] -= f;
                sb.force[j] += f;
                sa.contact_k[i] += k;
                sb.contact_k[j] += k;
                sa.affected[i] = true;
                sb.affected[j] = true;
                self.contact_force += mag;
            }
            touching.insert((ha, Partner::Body(hb)));
        }
        // Histories of pairs that separated are dropped.
        self.bumper_history = live;
        self.bumper_offsets = offsets_now;
        Ok(())
    }

    /// The modern embedded-surface contact between bodies that carry patches.
    pub(crate) fn surface_contacts(
        &mut self,
        beta: Real,
        dt: Real,
        touching: &mut BTreeSet<(BodyHandle, Partner)>,
    ) -> Result<(), SimError> {
        let handles: Vec<BodyHandle> = self
            .scene
            .bodies
            .iter()
            .filter(|(_, b)| self.uses_surface(b))
            .map(|(h, _)| h)
            .collect();
        if handles.len() < 2 {
            return Ok(());
        }
        let mut search: Real = 0.0;
        for h in &handles {
            let body = self.scene.bodies.get(*h).expect("body");
            let st = self.states[h.index as usize].as_mut().expect("state");
            st.patches = body.surface.current_patches(&body.particles);
            st.patch_pos = st.patches.iter().map(|p| p.centroid).collect();
            st.patch_ids = (0..st.patches.len() as u32).collect();
            search = search.max(body.cell_size);
        }
        let list = {
            let clouds: Vec<PointCloud<'_>> = handles
                .iter()
                .map(|h| {
                    let st = self.states[h.index as usize].as_ref().expect("state");
                    PointCloud::new(h.index, &st.patch_pos, &st.patch_ids)
                })
                .collect();
            self.patch_grid.find_contacts(&clouds, search)?
        };
        let by_index: HashMap<u32, BodyHandle> = handles.iter().map(|h| (h.index, *h)).collect();
        let mut offsets_now: HashMap<PatchKey, (Real, Real)> = HashMap::new();
        for bc in &list.contacts {
            let (ha, hb) = (by_index[&bc.a], by_index[&bc.b]);
            // Nearest partner of each patch on either side.
            let mut near_a: BTreeMap<u32, (u32, Real)> = BTreeMap::new();
            let mut near_b: BTreeMap<u32, (u32, Real)> = BTreeMap::new();
            for p in &bc.pairs {
                let ea = near_a.entry(p.a).or_insert((p.b, Real::INFINITY));
                if p.distance < ea.1 {
                    *ea = (p.b, p.distance);
                }
                let eb = near_b.entry(p.b).or_insert((p.a, Real::INFINITY));
                if p.distance < eb.1 {
                    *eb = (p.a, p.distance);
                }
            }
            let ba = self.scene.bodies.get(ha).expect("body");
            let bb = self.scene.bodies.get(hb).expect("body");
            let ka = beta * ba.material.young_modulus() / ba.cell_size;
            let kb = beta * bb.material.young_modulus() / bb.cell_size;
            let kappa = ka * kb / (ka + kb);
            let (ia, ib) = (ha.index as usize, hb.index as usize);
            let (sa, sb) = two_mut(&mut self.states, ia, ib);
            let (sa, sb) = (sa.as_mut().expect("state"), sb.as_mut().expect("state"));
            // Elastic patch forces first; the pair's damping then scales them.
            let mut pushes: Vec<Push> = Vec::new();
            let offsets = &self.patch_offsets;
            let mut live_a = |p: u32| offsets.get(&(bc.a, bc.b, p)).copied();
            collect_pushes(
                ba,
                sa,
                bb,
                sb,
                &near_a,
                kappa,
                dt,
                Side::A,
                &mut live_a,
                &mut pushes,
            );
            let mut live_b = |p: u32| offsets.get(&(bc.b, bc.a, p)).copied();
            collect_pushes(
                bb,
                sb,
                ba,
                sa,
                &near_b,
                kappa,
                dt,
                Side::B,
                &mut live_b,
                &mut pushes,
            );
            for push in &pushes {
                let key = match push.side {
                    Side::A => (bc.a, bc.b, push.patch),
                    Side::B => (bc.b, bc.a, push.patch),
                };
                offsets_now.insert(key, (push.offset, push.overlap));
            }
            if pushes.is_empty() {
                continue;
            }
            let key = (ha, Partner::Body(hb));
            touching.insert(key);
            let ((ma, ca, pa), (mb, cb, pb)) = (motion(ba), motion(bb));
            let hist = self.pair_history.entry(key).or_insert_with(|| {
                let d = cb - ca;
                let n = d.normalize_or_zero();
                PairHistory::new(n, d.dot(n))
            });
            let delta = hist.touch - (cb - ca).dot(hist.normal);
            let rate = -(pb / mb - pa / ma).dot(hist.normal);
            let f_el: Real = pushes.iter().map(|p| p.force.dot(hist.normal).abs()).sum();
            let e = ba.material.restitution().min(bb.material.restitution());
            let lambda = hist.scale(
                self.config.damping,
                e,
                ma * mb / (ma + mb),
                delta,
                rate,
                f_el,
            );
            let _ = dt;
            for push in &pushes {
                let f = push.force * lambda;
                let (on, other) = match push.side {
                    Side::A => (&mut *sa, &mut *sb),
                    Side::B => (&mut *sb, &mut *sa),
                };
                for (c, w) in push.own.iter() {
                    on.force[*c as usize] += *w * f;
                    on.contact_k[*c as usize] += w.abs() * push.stiffness;
                }
                for (c, w) in push.other.iter() {
                    other.force[*c as usize] -= *w * f;
                    other.contact_k[*c as usize] += w.abs() * push.stiffness;
                }
            }
            self.contact_force += f_el * lambda;
        }
        // Offsets of patches that left contact are forgotten.
        self.patch_offsets = offsets_now;
        Ok(())
    }

    /// Obstacles against every body: patches in the surface model, peripheral particles with
    /// their bumpers otherwise.
    pub(crate) fn obstacle_contacts(
        &mut self,
        dt: Real,
        touching: &mut BTreeSet<(BodyHandle, Partner)>,
    ) -> Result<(), SimError> {
        if self.obstacles.is_empty() {
            return Ok(());
        }
        let d_t = self.tolerance()?;
        let damping = self.config.damping;
        let beta = match self.config.contact {
            ContactModel::Surface { beta } => Some(beta),
            ContactModel::Bumper { .. } => None,
        };
        let handles: Vec<BodyHandle> = self.scene.bodies.handles();
        let mut live: HashSet<ObstacleKey> = HashSet::new();
        let offsets_on = self.config.mode == acme_core::Mode::Modern;
        let mut offsets_now: HashMap<ObstacleKey, (Real, Real)> = HashMap::new();
        for h in handles {
            let body = self.scene.bodies.get(h).expect("body");
            let surface = beta.is_some() && !body.surface.is_empty();
            let st = self.states[h.index as usize].as_mut().expect("state");
            let e = body.material.restitution();
            for (oi, obstacle) in self.obstacles.iter().enumerate() {
                let key = (h, Partner::Obstacle(oi));
                if surface {
                    let kappa =
                        beta.unwrap_or(1.0) * body.material.young_modulus() / body.cell_size;
                    if st.patches.len() != body.surface.len() || st.patch_pos.is_empty() {
                        st.patches = body.surface.current_patches(&body.particles);
                        st.patch_pos = st.patches.iter().map(|p| p.centroid).collect();
                        st.patch_ids = (0..st.patches.len() as u32).collect();
                    }
                    let mut pushes: Vec<(usize, Vector, Real)> = Vec::new();
                    let mut f_el = 0.0;
                    let mut normal_sum = Vector::ZERO;
                    for (pi, patch) in st.patches.iter().enumerate() {
                        let (d, n) = obstacle.signed_distance(patch.centroid)?;
                        if d < 0.0 {
                            // No overlap offset here: obstacle patches are the surface of a
                            // body with a whole cell, and offsets on them were measured to add
                            // energy (shatter: +2.1 % against −0.5 % without).
                            let overlap = -d;
                            let area = contact_area(body, patch.area);
                            let mag = kappa * area * overlap;
                            pushes.push((pi, n * mag, kappa * area));
                            f_el += mag;
                            normal_sum += n * mag;
                        }
                    }
                    if pushes.is_empty() {
                        continue;
                    }
                    touching.insert(key);
                    let (mass, com, momentum) = motion(body);
                    let hist = self.pair_history.entry(key).or_insert_with(|| {
                        let n = normal_sum.normalize_or_zero();
                        PairHistory::new(n, com.dot(n))
                    });
                    let delta = hist.touch - com.dot(hist.normal);
                    let rate = -(momentum / mass).dot(hist.normal);
                    let lambda = hist.scale(damping, e, mass, delta, rate, f_el);
                    for (pi, f, k) in pushes {
                        body.surface.spread(pi, f * lambda, &mut st.force);
                        for (c, w) in body.surface.corners[pi]
                            .iter()
                            .zip(&body.surface.weights[pi])
                        {
                            st.contact_k[*c as usize] += w.abs() * k;
                        }
                    }
                } else {
                    let cloud = PointCloud::new(h.index, &body.particles.position, &st.peripheral);
                    let contacts = obstacle_contacts(obstacle, &cloud, 0.5 * d_t)?;
                    if contacts.is_empty() {
                        continue;
                    }
                    let k = bumper_stiffness(body);
                    let mut any = false;
                    for c in contacts {
                        let i = c.point as usize;
                        let overlap = 0.5 * d_t - c.distance;
                        // At the new positions, as for body pairs above.
                        let v = body.particles.velocity[i] + st.accel_old[i] * dt;
                        let rate = -v.dot(c.normal);
                        let hkey = (h.index, c.point, oi);
                        live.insert(hkey);
                        let hist = self.obstacle_history.entry(hkey).or_default();
                        let m = body.particles.mass[i];
                        let mut overlap = overlap;
                        if offsets_on && overlap > 0.0 {
                            let (last_offset, last_overlap) = self
                                .obstacle_offsets
                                .get(&hkey)
                                .copied()
                                .unwrap_or((0.0, 0.0));
                            let allowed =
                                step_allowance(v, st.accel_old[i], c.normal, dt, body.cell_size);
                            let offset = grown_offset(last_offset, last_overlap, overlap, allowed);
                            offsets_now.insert(hkey, (offset, overlap));
                            overlap -= offset;
                        }
                        let mag = bumper_force(damping, hist, k, e, m, overlap, rate);
                        if overlap <= 0.0 {
                            continue;
                        }
                        any = true;
                        st.force[i] += c.normal * mag;
                        st.contact_k[i] += k;
                        if self.config.skip_unaffected {
                            st.affected[i] = true;
                        }
                    }
                    if any {
                        touching.insert(key);
                    }
                }
            }
        }
        // A particle that left the obstacle starts its next contact afresh.
        self.obstacle_history.retain(|k, _| live.contains(k));
        self.obstacle_offsets = offsets_now;
        Ok(())
    }
}

/// Which body of a pair a push acts on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    A,
    B,
}

/// One patch's elastic contact force: on its own body through its weights, and the reaction on
/// the other body at the same point.
struct Push {
    side: Side,
    /// The own patch.
    patch: u32,
    /// Its overlap offset (see [`collect_pushes`]).
    offset: Real,
    /// Its overlap.
    overlap: Real,
    force: Vector,
    stiffness: Real,
    own: Vec<(u32, Real)>,
    other: Vec<(u32, Real)>,
}

/// The pushes of `own`'s patches against `other`'s surface.
///
/// A patch's overlap can grow in one step only by what the two surfaces approached in that
/// step. Where it grows more, the overlap did not come from motion: fracture opened the
/// surface (a fragment's patches dropped, a patch tied to a new cell) and the patch now finds
/// a partner it is already behind. Pushing it out at once would turn the penalty energy
/// `½·k·g²` of that overlap into kinetic energy from nowhere (measured: a brittle plate struck
/// at 15 m/s ended with 14× the impact energy, its fragments at 400 m/s). So the excess goes
/// into an offset `g₀`: the penalty acts on `g − g₀`; `g₀` only shrinks (to the current
/// overlap) as the patches separate, and is forgotten once they do, so it never does work.
/// The allowance `2·|approach rate|·dt + 10⁻⁶·l` is never reached by a contact of intact
/// bodies (their overlap grows by `approach·dt` at most), which therefore get no offset.
#[allow(clippy::too_many_arguments)]
fn collect_pushes(
    own: &Body,
    own_state: &BodyState,
    other: &Body,
    other_state: &BodyState,
    nearest: &BTreeMap<u32, (u32, Real)>,
    kappa: Real,
    dt: Real,
    side: Side,
    offset_of: &mut dyn FnMut(u32) -> Option<(Real, Real)>,
    out: &mut Vec<Push>,
) {
    for (&p, &(q, _)) in nearest {
        let (p, q) = (p as usize, q as usize);
        let pp = &own_state.patches[p];
        let pq = &other_state.patches[q];
        // Only surfaces that face each other touch (not the far wall of a thin shell).
        if pp.normal.dot(pq.normal) > -0.2 {
            continue;
        }
        let gap = (pp.centroid - pq.centroid).dot(pq.normal);
        if gap >= 0.0 {
            continue;
        }
        let overlap = -gap;
        let (last_offset, last_overlap) = offset_of(p as u32).unwrap_or((0.0, 0.0));
        let (v_own, a_own) = patch_motion(own, own_state, p);
        let (v_other, a_other) = patch_motion(other, other_state, q);
        let allowed = step_allowance(
            v_own - v_other,
            a_own - a_other,
            pq.normal,
            dt,
            own.cell_size,
        );
        let offset = grown_offset(last_offset, last_overlap, overlap, allowed);
        let stiffness = 0.5 * kappa * contact_area(own, pp.area);
        let force = pq.normal * (stiffness * (overlap - offset));
        let own_w: Vec<(u32, Real)> = own.surface.corners[p]
            .iter()
            .zip(&own.surface.weights[p])
            .filter(|(_, w)| **w != 0.0)
            .map(|(c, w)| (*c, *w))
            .collect();
        // The reaction acts at x_p: q's weights linearised to x_p's reference point.
        let f = other.surface.deformation_gradient(q, &other.particles);
        let dx = solve(f, pp.centroid - pq.centroid);
        let mut w = linearised_weights(&other.surface.weights[q], &other.surface.gradients[q], dx);
        // A crushed cell (fracture) has a near-singular F, and weights linearised through it
        // grow without bound (measured: 249 on one particle, an impulse far past the stable
        // step). There the reaction falls back to q's own weights: the pair then carries a
        // moment (x_p − x_q) × f, at most a cell's lever, instead of an unstable kick.
        let own_sum: Real = other.surface.weights[q].iter().map(|w| w.abs()).sum();
        if w.iter().map(|w| w.abs()).sum::<Real>() > 2.0 * own_sum + 1.0 {
            w = other.surface.weights[q];
        }
        let other_w: Vec<(u32, Real)> = other.surface.corners[q]
            .iter()
            .zip(&w)
            .zip(&other.surface.weights[q])
            .zip(&other.surface.gradients[q])
            .filter(|(((_, _), w0), g)| **w0 != 0.0 || **g != Vector::ZERO)
            .map(|(((c, w), _), _)| (*c, *w))
            .collect();
        out.push(Push {
            side,
            patch: p as u32,
            offset,
            overlap,
            force,
            stiffness,
            own: own_w,
            other: other_w,
        });
    }
}

/// The area a patch of `body` presses with: its area in 3D; in 2D its length times the
/// lattice's thickness l, for a 2D lattice is a plate one cell thick (its masses are ρ·l³ and
/// its springs Y·l), so the traction must act on the same plate (a length alone made 2D
/// contact 1/l times too stiff).
fn contact_area(body: &Body, area: Real) -> Real {
    match body.dim {
        acme_shape::Dim::Two => area * body.cell_size,
        acme_shape::Dim::Three => area,
    }
}

/// A body's mass, centre of mass and linear momentum in one pass over its particles (the pair
/// damping needs all three every step; separate calls walked the particles ten times a pair).
fn motion(body: &Body) -> (Real, Vector, Vector) {
    let p = &body.particles;
    let (mut m, mut moment, mut momentum) = (0.0, Vector::ZERO, Vector::ZERO);
    for ((&x, &v), &mi) in p.position.iter().zip(&p.velocity).zip(&p.mass) {
        m += mi;
        moment += mi * x;
        momentum += mi * v;
    }
    (m, moment / m, momentum)
}

/// Velocity and acceleration of patch `p` of `body` at the start of the step: its weights
/// applied to the particle velocities and to the accelerations that moved them.
fn patch_motion(body: &Body, state: &BodyState, p: usize) -> (Vector, Vector) {
    let s = &body.surface;
    let mut v = Vector::ZERO;
    let mut a = Vector::ZERO;
    for (c, w) in s.corners[p].iter().zip(&s.weights[p]) {
        if *w != 0.0 {
            v += *w * body.particles.velocity[*c as usize];
            a += *w
                * state
                    .accel_old
                    .get(*c as usize)
                    .copied()
                    .unwrap_or(Vector::ZERO);
        }
    }
    (v, a)
}

/// The offset of a contact's overlap after a step: the part of the overlap's growth beyond
/// `allowed` (what motion explains) is added to the last offset, and the offset never exceeds
/// the overlap, so it shrinks as the surfaces separate. The penalty acts on `overlap − offset`
/// and an offset never does work: energy can only be lost by it, never made.
pub(crate) fn grown_offset(
    last_offset: Real,
    last_overlap: Real,
    overlap: Real,
    allowed: Real,
) -> Real {
    let jump = (overlap - last_overlap - allowed).max(0.0);
    (last_offset + jump).min(overlap)
}

/// How much an overlap along `normal` may grow in one step by motion: twice the relative
/// displacement `|v·n|·dt + ½·|a|·dt²` of the drift that just happened, plus 10⁻⁶ of a cell.
/// Growth beyond it is an overlap that no motion explains (see [`collect_pushes`]). The first
/// force pass (`dt = 0`, before any step) allows everything: bodies placed overlapping are
/// pushed apart, as the user set them up.
pub(crate) fn step_allowance(v: Vector, a: Vector, normal: Vector, dt: Real, l: Real) -> Real {
    if dt == 0.0 {
        return Real::INFINITY;
    }
    2.0 * (v.dot(normal).abs() * dt + 0.5 * a.length() * dt * dt) + 1e-6 * l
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
        // A new contact already 3 mm deep with 1 µm allowed: all but 1 µm is offset.
        let g0 = grown_offset(0.0, 0.0, 3e-3, 1e-6);
        assert!((g0 - (3e-3 - 1e-6)).abs() < 1e-15);
        // Pressing further by motion keeps the offset; the push grows.
        assert_eq!(grown_offset(g0, 3e-3, 3.1e-3, 2e-4), g0);
        // Separating shrinks it with the overlap, so the push never jumps up.
        assert_eq!(grown_offset(g0, 3e-3, 1e-3, 2e-4), 1e-3);
        // An infinite allowance (the first force pass) never offsets.
        assert_eq!(grown_offset(0.0, 0.0, 5e-3, Real::INFINITY), 0.0);
    }

    #[test]
    fn elastic_pair_is_not_scaled() {
        let mut h = PairHistory::new(Vector::X, 1.0);
        for damping in [ContactDamping::WaltonBraun, ContactDamping::Dashpot] {
            assert_eq!(h.scale(damping, 1.0, 1.0, 0.1, 1.0, 5.0), 1.0);
            assert_eq!(h.scale(damping, 1.0, 1.0, 0.05, -1.0, 2.0), 1.0);
        }
    }

    #[test]
    fn dashpot_loads_elastically_and_never_pulls() {
        let mut h = PairHistory::new(Vector::X, 1.0);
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
