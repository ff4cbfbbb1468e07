//! Stage: contacts between bodies — bumper springs between peripheral particles, and the
//! embedded-surface traction between bodies that carry patches (the laws are in
//! `contact.rs`).

use std::collections::{BTreeMap, HashMap};

use acme_collide::{
    Broadphase, CollisionList, GridBroadphase, PointCloud, VoxelBroadphase, classic_tolerance,
};
use acme_core::{Body, BodyHandle, BodySet, Mode, PatchBinding};
use acme_shape::{Real, Vector};
use glam::DMat3;

use super::sleep::Boxes;
use crate::SimError;
use crate::config::{ContactModel, SimConfig};
use crate::contact::{
    PairHistory, Rigid, bumper_force, centre_damping, grown_offset, linearised_weights, solve,
    spread_rigid, step_allowance,
};
use crate::dissipation::WaltonBraun;
use crate::events::Partner;
use crate::friction::{Slider, TANGENTIAL_RATIO, slide};
use crate::state::{
    BodyState, BodyStates, BumperKey, BumperMaps, ContactLedger, PatchKey, SliderKey,
};

/// The broadphases' scratch memory, kept between passes.
pub(crate) struct Broadphases {
    /// Particle pairs (modern, and classic without a voxel grid).
    pub(crate) grid: GridBroadphase,
    /// Patch pairs of the surface model.
    pub(crate) patch_grid: GridBroadphase,
    /// The thesis's voxel broadphase over the scene extents (classic mode).
    pub(crate) voxel: Option<VoxelBroadphase>,
    /// The surface stage's buffers, kept so that a steady pass allocates nothing.
    pub(crate) surface: SurfaceScratch,
}

/// Buffers of [`surface_contacts`], reused from pass to pass.
#[derive(Default)]
pub(crate) struct SurfaceScratch {
    handles: Vec<BodyHandle>,
    list: CollisionList,
    /// Per patch of the pair's body A (B), its nearest partner and their distance; reset to
    /// infinity after each pair.
    best_a: Vec<(u32, Real)>,
    best_b: Vec<(u32, Real)>,
    /// The patches of A (B) with a partner, ascending.
    near_a: Vec<(u32, u32)>,
    near_b: Vec<(u32, u32)>,
    pushes: Vec<Push>,
    /// The offsets of this pass, swapped with the state's at the end.
    offsets_now: HashMap<PatchKey, (Real, Real)>,
}

/// Contacts found by a pass: which body touches what (for the began/ended events).
pub(crate) use crate::state::Touching;

/// The contact tolerance d_t of the bumper model.
pub(crate) fn tolerance(config: &SimConfig, bodies: &BodySet) -> Result<Real, SimError> {
    match config.contact {
        ContactModel::Bumper { tolerance: Some(t) } => Ok(t),
        _ => {
            // The thesis's rule, the largest cell size (1 without bodies), found without a
            // list of the sizes (a step allocates nothing); a bad size is named with its index
            // by `classic_tolerance`.
            let sizes = || bodies.iter().map(|(_, b)| b.cell_size);
            if sizes().all(|l| l.is_finite() && l > 0.0) {
                Ok(sizes()
                    .fold(None, |m: Option<Real>, l| Some(m.map_or(l, |m| m.max(l))))
                    .unwrap_or(1.0))
            } else {
                let all: Vec<Real> = sizes().collect();
                Ok(classic_tolerance(&all)?)
            }
        }
    }
}

/// Whether a body meets others through its surface patches.
pub(crate) fn uses_surface(config: &SimConfig, body: &Body) -> bool {
    matches!(config.contact, ContactModel::Surface { .. }) && !body.surface.is_empty()
}

/// The thesis's spring constant of a body for its bumper springs: k = Y·l.
pub(crate) fn bumper_stiffness(body: &Body) -> Real {
    body.material.young_modulus() * body.cell_size
}

/// Stage: the contacts between bodies at the current positions. Reads the bodies; adds
/// contact forces and stiffnesses to their states (and marks bumper particles affected);
/// updates the bumper histories and offsets, the patch offsets and the pair histories;
/// records each touching pair in `touching` and its force in `ledger`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn body_contacts(
    bodies: &BodySet,
    states: &mut BodyStates,
    bumpers: &mut BumperMaps<BumperKey>,
    patch_offsets: &mut HashMap<PatchKey, (Real, Real)>,
    pair_history: &mut BTreeMap<(BodyHandle, Partner), PairHistory>,
    sliders: (&HashMap<SliderKey, Slider>, &mut HashMap<SliderKey, Slider>),
    ledger: &mut ContactLedger,
    broadphase: &mut Broadphases,
    boxes: &Boxes,
    config: &SimConfig,
    dt: Real,
    touching: &mut Touching,
) -> Result<(), SimError> {
    if bodies.len() < 2 {
        return Ok(());
    }
    // A body whose box is farther from every other body's than any contact reaches (the
    // margin of pipeline/sleep.rs) takes no part: neither its patches nor the broadphase are
    // computed for it. Like a body in rigid flight, it has no pair to find.
    let reach = if boxes.current(bodies) {
        Some(super::sleep::margin(config, bodies))
    } else {
        None
    };
    let meets = |h: BodyHandle, states: &BodyStates| {
        states.get(h).is_some_and(|s| !s.asleep()) && reach.is_none_or(|r| !boxes.isolated(h, r))
    };
    bumper_contacts(
        bodies, states, bumpers, ledger, broadphase, config, dt, touching, &meets,
    )?;
    if let ContactModel::Surface { beta } = config.contact {
        surface_contacts(
            bodies,
            states,
            patch_offsets,
            pair_history,
            sliders,
            ledger,
            &mut broadphase.patch_grid,
            &mut broadphase.surface,
            config,
            beta,
            dt,
            touching,
            &meets,
        )?;
    }
    Ok(())
}

/// Bumper springs between peripheral particles (all bodies in the bumper model; in the
/// surface model, bodies without patches).
#[allow(clippy::too_many_arguments)]
fn bumper_contacts(
    bodies: &BodySet,
    states: &mut BodyStates,
    bumpers: &mut BumperMaps<BumperKey>,
    ledger: &mut ContactLedger,
    broadphase: &mut Broadphases,
    config: &SimConfig,
    dt: Real,
    touching: &mut Touching,
    meets: &dyn Fn(BodyHandle, &BodyStates) -> bool,
) -> Result<(), SimError> {
    // Bumpers need two bodies without patches that may meet others (not in rigid flight, not
    // isolated: [`body_contacts`]): counted first, so that a scene of surface bodies costs (and
    // allocates) nothing here.
    let awake = |h: BodyHandle| meets(h, states);
    if bodies
        .iter()
        .filter(|(h, b)| !uses_surface(config, b) && awake(*h))
        .nth(1)
        .is_none()
    {
        return Ok(());
    }
    let d_t = tolerance(config, bodies)?;
    let handles: Vec<BodyHandle> = bodies
        .iter()
        .filter(|(h, b)| !uses_surface(config, b) && awake(*h))
        .map(|(h, _)| h)
        .collect();
    let list = {
        let clouds: Vec<PointCloud<'_>> = handles
            .iter()
            .map(|h| {
                let body = bodies.get(*h).expect("a live body");
                let st = states.get(*h).expect("state of a live body");
                PointCloud::new(h.index, &body.particles.position, &st.peripheral)
            })
            .collect();
        match broadphase.voxel.as_mut() {
            Some(v) => v.find_contacts(&clouds, d_t)?,
            None => broadphase.grid.find_contacts(&clouds, d_t)?,
        }
    };
    let damping = config.damping;
    let offsets_on = config.mode == Mode::Modern;
    let by_index: HashMap<u32, BodyHandle> = handles.iter().map(|h| (h.index, *h)).collect();
    let mut live: HashMap<BumperKey, WaltonBraun> = HashMap::new();
    let mut offsets_now: HashMap<BumperKey, (Real, Real)> = HashMap::new();
    for bc in &list.contacts {
        let (ha, hb) = (by_index[&bc.a], by_index[&bc.b]);
        let ba = bodies.get(ha).expect("a live body");
        let bb = bodies.get(hb).expect("a live body");
        let (ka, kb) = (bumper_stiffness(ba), bumper_stiffness(bb));
        let k = ka * kb / (ka + kb);
        let e = ba.material.restitution().min(bb.material.restitution());
        let (sa, sb) = states.get2_mut(ha, hb).expect("states of two live bodies");
        // The pair's total force on A and its normal magnitudes, for the ledger.
        let (mut on_a, mut normal) = (Vector::ZERO, 0.0);
        for pair in &bc.pairs {
            let (i, j) = (pair.a as usize, pair.b as usize);
            let (mi, mj) = (ba.particles.mass[i], bb.particles.mass[j]);
            // The velocity at the new positions to first order (v + a·dt): the half-step
            // velocity lags them by dt/2 and biases a dashpot's e by O(ω·dt).
            let vi = ba.particles.velocity[i] + sa.accel_old[i] * dt;
            let vj = bb.particles.velocity[j] + sb.accel_old[j] * dt;
            let rate = -(vj - vi).dot(pair.normal);
            let key = (ha, pair.a, hb, pair.b);
            let mut hist = bumpers.history.get(&key).copied().unwrap_or_default();
            let mut overlap = d_t - pair.distance;
            if offsets_on {
                // Particles that fracture leaves inside each other's tolerance (a crushed
                // zone splitting into fragments) start from an offset, as patches do
                // (collect_pushes): the overlap may grow by the step's approach only.
                let (last_offset, last_overlap) =
                    bumpers.offsets.get(&key).copied().unwrap_or((0.0, 0.0));
                let a_rel = sb.accel_old[j] - sa.accel_old[i];
                let v_rel = bb.particles.velocity[j] - ba.particles.velocity[i];
                let allowed = step_allowance(v_rel, a_rel, pair.normal, dt, d_t);
                let offset = grown_offset(last_offset, last_overlap, overlap, allowed);
                offsets_now.insert(key, (offset, overlap));
                overlap -= offset;
            }
            let mag = bumper_force(damping, &mut hist, k, e, mi * mj / (mi + mj), overlap, rate);
            live.insert(key, hist);
            let f = pair.normal * mag;
            sa.force[i] -= f;
            sb.force[j] += f;
            sa.contact_k[i] += k;
            sb.contact_k[j] += k;
            sa.affected[i] = true;
            sb.affected[j] = true;
            ledger.body_total += mag;
            if overlap > 0.0 {
                ledger.contact_energy += 0.5 * k * overlap * overlap;
            }
            on_a -= f;
            normal += mag;
        }
        touching.insert((ha, Partner::Body(hb)));
        ledger.record(ha, Partner::Body(hb), on_a, normal);
    }
    // Histories of pairs that separated are dropped.
    bumpers.history = live;
    bumpers.offsets = offsets_now;
    Ok(())
}

/// The modern embedded-surface contact between bodies that carry patches.
#[allow(clippy::too_many_arguments)]
fn surface_contacts(
    bodies: &BodySet,
    states: &mut BodyStates,
    patch_offsets: &mut HashMap<PatchKey, (Real, Real)>,
    pair_history: &mut BTreeMap<(BodyHandle, Partner), PairHistory>,
    sliders: (&HashMap<SliderKey, Slider>, &mut HashMap<SliderKey, Slider>),
    ledger: &mut ContactLedger,
    patch_grid: &mut GridBroadphase,
    scratch: &mut SurfaceScratch,
    config: &SimConfig,
    beta: Real,
    dt: Real,
    touching: &mut Touching,
    meets: &dyn Fn(BodyHandle, &BodyStates) -> bool,
) -> Result<(), SimError> {
    let SurfaceScratch {
        handles,
        list,
        best_a,
        best_b,
        near_a,
        near_b,
        pushes,
        offsets_now,
    } = scratch;
    handles.clear();
    // The search reaches the largest cell of every surface body, taking part or not (so that
    // a body falling asleep or far away changes no other pair's search); bodies in rigid
    // flight and isolated ones take no part ([`body_contacts`]).
    let mut search: Real = 0.0;
    for (h, b) in bodies.iter().filter(|(_, b)| uses_surface(config, b)) {
        search = search.max(b.cell_size);
        if meets(h, states) {
            handles.push(h);
        }
    }
    if handles.len() < 2 {
        return Ok(());
    }
    for h in handles.iter() {
        let body = bodies.get(*h).expect("a live body");
        let st = states.get_mut(*h).expect("state of a live body");
        refresh_patches(body, st);
    }
    {
        // Few bodies carry patches at once: a small array, not a heap list, names their clouds.
        let mut clouds = CloudList::new();
        for h in handles.iter() {
            let st = states.get(*h).expect("state of a live body");
            clouds.push(PointCloud::new(h.index, &st.patch_pos, &st.patch_ids));
        }
        patch_grid.find_contacts_into(clouds.as_slice(), search, list)?;
    }
    let by_index = |i: u32| {
        *handles
            .iter()
            .find(|h| h.index == i)
            .expect("the broadphase names bodies it was given")
    };
    offsets_now.clear();
    let (sliders_then, sliders_now) = sliders;
    for bc in &list.contacts {
        let (ha, hb) = (by_index(bc.a), by_index(bc.b));
        // The least partner distance of each patch on either side.
        let n_a = states.get(ha).map_or(0, |s| s.patches.len());
        let n_b = states.get(hb).map_or(0, |s| s.patches.len());
        best_a.resize(n_a.max(best_a.len()), (0, Real::INFINITY));
        best_b.resize(n_b.max(best_b.len()), (0, Real::INFINITY));
        for p in &bc.pairs {
            let ea = &mut best_a[p.a as usize];
            if p.distance < ea.1 {
                *ea = (p.b, p.distance);
            }
            let eb = &mut best_b[p.b as usize];
            if p.distance < eb.1 {
                *eb = (p.a, p.distance);
            }
        }
        // Every partner at the least distance (to a relative 1e-9), the patches ascending:
        // two aligned grids of patches put a patch at equal distances from two or four
        // partners, and taking the first of them in the list's order broke a
        // mirror-symmetric contact's symmetry.
        let tie = |d: Real, best: Real| d <= best + 1e-9 * best;
        near_a.clear();
        near_b.clear();
        for p in &bc.pairs {
            if tie(p.distance, best_a[p.a as usize].1) {
                near_a.push((p.a, p.b));
            }
            if tie(p.distance, best_b[p.b as usize].1) {
                near_b.push((p.b, p.a));
            }
        }
        for &(p, _) in near_a.iter() {
            best_a[p as usize] = (0, Real::INFINITY);
        }
        for &(p, _) in near_b.iter() {
            best_b[p as usize] = (0, Real::INFINITY);
        }
        near_a.sort_unstable();
        near_b.sort_unstable();
        let ba = bodies.get(ha).expect("a live body");
        let bb = bodies.get(hb).expect("a live body");
        let ka = beta * ba.material.young_modulus() / ba.cell_size;
        let kb = beta * bb.material.young_modulus() / bb.cell_size;
        let kappa = ka * kb / (ka + kb);
        let (sa, sb) = states.get2_mut(ha, hb).expect("states of two live bodies");
        // Elastic patch forces first; the pair's damping then scales them.
        pushes.clear();
        let offsets = &*patch_offsets;
        let mut live_a = |p: u32| offsets.get(&(ha, hb, p)).copied();
        collect_pushes(
            ba,
            sa,
            bb,
            sb,
            near_a,
            kappa,
            dt,
            Side::A,
            &mut live_a,
            pushes,
        );
        let mut live_b = |p: u32| offsets.get(&(hb, ha, p)).copied();
        collect_pushes(
            bb,
            sb,
            ba,
            sa,
            near_b,
            kappa,
            dt,
            Side::B,
            &mut live_b,
            pushes,
        );
        for push in pushes.iter() {
            let key = match push.side {
                Side::A => (ha, hb, push.patch),
                Side::B => (hb, ha, push.patch),
            };
            offsets_now.insert(key, (push.offset, push.overlap));
        }
        if pushes.is_empty() {
            continue;
        }
        let key = (ha, Partner::Body(hb));
        touching.insert(key);
        // The pair's damping works on the contact as a whole (contact.rs, `centre_damping`):
        // along the contact normal n (the elastic force on A, reversed), on the rigid
        // approach of the two bodies at the contact point P (the force-weighted centroid of
        // the pushing patches).
        let (ra, rb) = (
            Rigid::cached(&mut sa.rigid, ba),
            Rigid::cached(&mut sb.rigid, bb),
        );
        let (ma, mb) = (ra.mass, rb.mass);
        let mut elastic_on_a = Vector::ZERO;
        let (mut point, mut weight) = (Vector::ZERO, 0.0);
        for push in pushes.iter() {
            let f = push.force.length();
            point += f * push.point;
            weight += f;
            elastic_on_a += match push.side {
                Side::A => push.force,
                Side::B => -push.force,
            };
        }
        let point = if weight > 0.0 {
            point / weight
        } else {
            0.5 * (ra.com + rb.com)
        };
        let n = (-elastic_on_a).normalize_or_zero();
        let rate = (ra.velocity - rb.velocity).dot(n);
        let hist = pair_history.entry(key).or_default();
        let delta = hist.advance(rb.com - ra.com, n);
        let f_el: Real = pushes.iter().map(|p| p.force.dot(n).abs()).sum();
        let e = ba.material.restitution().min(bb.material.restitution());
        let lambda = hist.scale(config.damping, e, ma * mb / (ma + mb), delta, rate, f_el);
        // The patches feel the elastic force; the pair's damping acts on the centres of mass
        // (contact.rs, `centre_damping`).
        let friction = config.friction_between(&ba.material, &bb.material);
        // The normal force a patch carries is its elastic one times the factor the pair
        // damping leaves of it (`centre_damping`: λ while the pair separates).
        let c = centre_damping(lambda, elastic_on_a.dot(n), rate, dt);
        // Its power on the pair is c·w, w the rigid approach at P (a rigid wrench at P does
        // F·u(P)): applied only where that is never positive.
        let w = (ra.velocity_at(point) - rb.velocity_at(point)).dot(n);
        let damped = c != 0.0 && c * w <= 0.0;
        let factor = if damped { lambda.max(0.0) } else { 1.0 };
        let mut on_a = Vector::ZERO;
        for push in pushes.iter() {
            let mut f = push.force;
            let mut k_extra = 0.0;
            // Friction: a spring–slider per patch (friction.rs), on the motion of the own
            // patch against the other surface at the same point, at the new positions.
            let f_el_patch = f.length();
            if !friction.is_none() && dt > 0.0 && f_el_patch > 0.0 {
                let f_n = factor * f_el_patch;
                let (own_b, own_s, other_b, other_s, own_h, other_h) = match push.side {
                    Side::A => (ba, &*sa, bb, &*sb, ha, hb),
                    Side::B => (bb, &*sb, ba, &*sa, hb, ha),
                };
                let at = |b: &Body, st: &BodyState, w: &[(u32, Real)]| {
                    w.iter().fold(Vector::ZERO, |v, (c, wi)| {
                        let i = *c as usize;
                        v + *wi * (b.particles.velocity[i] + st.accel_old[i] * dt)
                    })
                };
                let v_rel = at(own_b, own_s, push.own.as_slice())
                    - at(other_b, other_s, push.other.as_slice());
                let skey = (own_h, Partner::Body(other_h), push.patch);
                let mut slider = sliders_then.get(&skey).copied().unwrap_or_default();
                let k_t = TANGENTIAL_RATIO * push.stiffness;
                let step = slide(&mut slider, v_rel, f / f_el_patch, dt, k_t, f_n, friction);
                sliders_now.insert(skey, slider);
                f += step.force;
                k_extra = k_t;
                ledger.friction_work += step.work;
                ledger.contact_energy += step.stored;
            }
            let (on, other) = match push.side {
                Side::A => {
                    on_a += f;
                    (&mut *sa, &mut *sb)
                }
                Side::B => {
                    on_a -= f;
                    (&mut *sb, &mut *sa)
                }
            };
            let k = push.stiffness_scale() * (push.stiffness + k_extra);
            for (c, w) in push.own.as_slice() {
                on.force[*c as usize] += *w * f;
                on.contact_k[*c as usize] += w.abs() * k;
            }
            for (c, w) in push.other.as_slice() {
                other.force[*c as usize] -= *w * f;
                other.contact_k[*c as usize] += w.abs() * k;
            }
        }
        if damped {
            spread_rigid(ba, &ra, point, c * n, &mut sa.force);
            spread_rigid(bb, &rb, point, -c * n, &mut sb.force);
            on_a += c * n;
            ledger.damping_work += c * w * dt;
        }
        ledger.contact_energy += pushes
            .iter()
            .map(|p| 0.5 * p.stiffness * (p.overlap - p.offset).powi(2))
            .sum::<Real>();
        ledger.body_total += f_el * lambda;
        ledger.record(ha, Partner::Body(hb), on_a, f_el * lambda);
    }
    // Offsets of patches that left contact are forgotten (the old map is next pass's buffer).
    std::mem::swap(patch_offsets, offsets_now);
    Ok(())
}

/// The body's current patches, their centroids (for the broadphase) and their ids, into the
/// state's buffers (their memory reused).
pub(super) fn refresh_patches(body: &Body, st: &mut BodyState) {
    body.surface
        .current_patches_into(&body.particles, &mut st.patches);
    st.patch_pos.clear();
    st.patch_pos.extend(st.patches.iter().map(|p| p.centroid));
    st.patch_ids.clear();
    st.patch_ids.extend(0..st.patches.len() as u32);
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
    /// Where it acts: the own patch's centroid.
    point: Vector,
    stiffness: Real,
    own: Corners<8>,
    other: Corners<{ 8 * MAX_PARTNERS }>,
}

impl Push {
    /// The factor on the push's stiffness in the particles' contact stiffness (what the
    /// stability bound reads as `ω² = 2·k/m`). A push couples the particles of both patches
    /// through `k·a·aᵀ`, `a` the own weights and the other's negated, whose rows sum to
    /// `k·|a_i|·Σ|a_j|` (Gershgorin): with two partitions of unity `Σ|a_j| = 2`, what the
    /// bound's factor 2 stands for. Weights linearised through a deformed cell, or fitted to
    /// affine motion, can be negative and sum in magnitude to more (up to 3 for one side, the
    /// fall-back limit of `collect_pushes`); the bound then underestimated ω, and a crushed
    /// egg's contact with the slab grew exponentially at a step the bound allowed (issue 12:
    /// a 6 m drop gained 21 %). Round-off above 2 is ignored, so intact contacts keep their
    /// bit-exact step.
    fn stiffness_scale(&self) -> Real {
        let sum: Real = self
            .own
            .as_slice()
            .iter()
            .chain(self.other.as_slice())
            .map(|(_, w)| w.abs())
            .sum();
        if sum > 2.0 + 1e-9 { 0.5 * sum } else { 1.0 }
    }
}

/// The most partners at equal distance a patch's push is shared among (four: a patch at the
/// corner of four of an aligned grid's).
const MAX_PARTNERS: usize = 4;

/// Up to `N` (particle, weight) pairs, eight per patch, in place (a push allocates nothing):
/// eight for the own patch, eight for each of up to [`MAX_PARTNERS`] partners.
#[derive(Clone, Copy)]
struct Corners<const N: usize> {
    items: [(u32, Real); N],
    len: usize,
}

impl<const N: usize> Default for Corners<N> {
    fn default() -> Self {
        Self {
            items: [(0, 0.0); N],
            len: 0,
        }
    }
}

impl<const N: usize> Corners<N> {
    fn from_iter(iter: impl Iterator<Item = (u32, Real)>) -> Self {
        let mut c = Self::default();
        c.extend(iter);
        c
    }

    /// Appends the first eight of `iter` (while there is room).
    fn extend(&mut self, iter: impl Iterator<Item = (u32, Real)>) {
        for item in iter.take(8) {
            if self.len < N {
                self.items[self.len] = item;
                self.len += 1;
            }
        }
    }

    fn as_slice(&self) -> &[(u32, Real)] {
        &self.items[..self.len]
    }
}

/// The clouds of the bodies that carry patches, in place for up to [`CloudList::INLINE`]
/// bodies (a scene with more spills to the heap).
pub(super) struct CloudList<'a> {
    inline: [PointCloud<'a>; CloudList::INLINE],
    len: usize,
    spill: Vec<PointCloud<'a>>,
}

impl<'a> CloudList<'a> {
    const INLINE: usize = 8;

    pub(super) fn new() -> Self {
        Self {
            inline: [PointCloud::new(0, &[], &[]); Self::INLINE],
            len: 0,
            spill: Vec::new(),
        }
    }

    pub(super) fn push(&mut self, cloud: PointCloud<'a>) {
        if self.len < Self::INLINE {
            self.inline[self.len] = cloud;
        } else {
            if self.spill.is_empty() {
                self.spill.extend_from_slice(&self.inline);
            }
            self.spill.push(cloud);
        }
        self.len += 1;
    }

    pub(super) fn as_slice(&self) -> &[PointCloud<'a>] {
        if self.len <= Self::INLINE {
            &self.inline[..self.len]
        } else {
            &self.spill
        }
    }
}

/// The pushes of `own`'s patches against `other`'s surface.
///
/// A patch's overlap can grow in one step only by what the two surfaces approached in that
/// step. Where it grows more, the overlap did not come from motion: fracture opened the
/// surface (a fragment's patches dropped, a patch tied to a new cell) and the patch now finds
/// a partner it is already behind. Pushing it out at once would turn the penalty energy
/// `½·k·g²` of that overlap into kinetic energy from nowhere (measured: a brittle plate struck
/// at 15 m/s ended with 14× the impact energy, its fragments at 400 m/s). So that step's
/// growth goes into an offset `g₀` (all of it, `grown_offset`): the penalty acts on `g − g₀`;
/// `g₀` only shrinks (to the current overlap) as the patches separate, and is forgotten once
/// they do, so it never does work. The allowance `2·|approach rate|·dt + 10⁻⁶·l` is not
/// reached by a head-on contact of intact bodies (their overlap grows by `approach·dt` at
/// most); a spinning or sliding one reaches it where a patch's nearest partner changes.
#[allow(clippy::too_many_arguments)]
fn collect_pushes(
    own: &Body,
    own_state: &BodyState,
    other: &Body,
    other_state: &BodyState,
    nearest: &[(u32, u32)],
    kappa: Real,
    dt: Real,
    side: Side,
    offset_of: &mut dyn FnMut(u32) -> Option<(Real, Real)>,
    out: &mut Vec<Push>,
) {
    let mut start = 0;
    while start < nearest.len() {
        let p0 = nearest[start].0;
        let mut end = start + 1;
        while end < nearest.len() && nearest[end].0 == p0 {
            end += 1;
        }
        // The partners at p's least distance, usually one; a tie shares the push equally.
        let group = &nearest[start..end.min(start + MAX_PARTNERS)];
        start = end;
        let p = p0 as usize;
        let pp = &own_state.patches[p];
        // Only surfaces that face each other touch (not the far wall of a thin shell).
        let mut partners = [(0usize, 0.0); MAX_PARTNERS];
        let mut count = 0;
        for &(_, q) in group {
            let pq = &other_state.patches[q as usize];
            if pp.normal.dot(pq.normal) <= -0.2 {
                partners[count] = (q as usize, (pp.centroid - pq.centroid).dot(pq.normal));
                count += 1;
            }
        }
        if count == 0 {
            continue;
        }
        let partners = &partners[..count];
        let share = 1.0 / count as Real;
        let gap = if count == 1 {
            partners[0].1
        } else {
            share * partners.iter().map(|x| x.1).sum::<Real>()
        };
        if gap >= 0.0 {
            continue;
        }
        let normal = if count == 1 {
            other_state.patches[partners[0].0].normal
        } else {
            partners
                .iter()
                .map(|x| other_state.patches[x.0].normal)
                .sum::<Vector>()
                .normalize_or_zero()
        };
        let overlap = -gap;
        let (last_offset, last_overlap) = offset_of(p as u32).unwrap_or((0.0, 0.0));
        let (v_own, a_own) = patch_motion(own, own_state, p);
        let (mut v_other, mut a_other) = patch_motion(other, other_state, partners[0].0);
        if count > 1 {
            (v_other, a_other) = (share * v_other, share * a_other);
            for &(q, _) in &partners[1..] {
                let (v, a) = patch_motion(other, other_state, q);
                v_other += share * v;
                a_other += share * a;
            }
        }
        let allowed = step_allowance(v_own - v_other, a_own - a_other, normal, dt, own.cell_size);
        let offset = grown_offset(last_offset, last_overlap, overlap, allowed);
        // The patch's reference area, not its current one: the push is then the gradient of
        // `½·k·g²` with k fixed (`contact_area`).
        let stiffness = 0.5 * kappa * contact_area(own, own.surface.reference[p].area);
        let force = normal * (stiffness * (overlap - offset));
        let own_w = Corners::from_iter(
            own.surface.corners[p]
                .iter()
                .zip(&own.surface.weights[p])
                .filter(|(_, w)| **w != 0.0)
                .map(|(c, w)| (*c, *w)),
        );
        let mut other_w = Corners::default();
        for &(q, _) in partners {
            let pq = &other_state.patches[q];
            // The reaction acts at x_p: q's weights linearised to x_p's reference point.
            let dx = if exact_binding(own, p) && exact_binding(other, q) {
                let f = other.surface.deformation_gradient(q, &other.particles);
                solve(f, pp.centroid - pq.centroid)
            } else {
                // A renormalised patch's weights do not reproduce its centroid (Σ w_i X_i ≠
                // X), so its force acts at s = Σ w_i x_i, up to a cell from x. The reaction
                // must act at the same point, or the pair carries a moment: it goes to s_p
                // through q's weights linearised with their own gradient G = Σ x_j ⊗ ∇w_j.
                // (Rare: most such patches are fitted exactly, `PatchBinding::Fitted`.)
                let (s_p, _) = spread_point(own, p);
                let (s_q, g) = spread_point(other, q);
                solve(g, s_p - s_q)
            };
            let mut w =
                linearised_weights(&other.surface.weights[q], &other.surface.gradients[q], dx);
            // A crushed cell (fracture) has a near-singular F, and weights linearised through
            // it grow without bound (measured: 249 on one particle, an impulse far past the
            // stable step). There the reaction falls back to q's own weights: the pair then
            // carries a moment (x_p − x_q) × f, at most a cell's lever, instead of an unstable
            // kick.
            let own_sum: Real = other.surface.weights[q].iter().map(|w| w.abs()).sum();
            if w.iter().map(|w| w.abs()).sum::<Real>() > 2.0 * own_sum + 1.0 {
                w = other.surface.weights[q];
            }
            let scale = if count == 1 { 1.0 } else { share };
            other_w.extend(
                other.surface.corners[q]
                    .iter()
                    .zip(&w)
                    .zip(&other.surface.weights[q])
                    .zip(&other.surface.gradients[q])
                    .filter(|(((_, _), w0), g)| **w0 != 0.0 || **g != Vector::ZERO)
                    .map(|(((c, w), _), _)| (*c, scale * *w)),
            );
        }
        out.push(Push {
            side,
            patch: p as u32,
            offset,
            overlap,
            force,
            point: pp.centroid,
            stiffness,
            own: own_w,
            other: other_w,
        });
    }
}

/// Whether patch `p`'s weights reproduce affine motion (its centroid is `Σ w_i x_i`).
fn exact_binding(body: &Body, p: usize) -> bool {
    matches!(
        body.surface.binding.get(p),
        Some(PatchBinding::Trilinear | PatchBinding::Extrapolated | PatchBinding::Fitted)
    )
}

/// Where a force spread by patch `p`'s weights acts, `s = Σ w_i x_i`, and the gradient
/// `G = Σ (x_i − s) ⊗ ∇w_i` of that point under the weights' linearisation (the weights'
/// gradients sum to 0, so subtracting s changes nothing but the round-off).
fn spread_point(body: &Body, p: usize) -> (Vector, DMat3) {
    let s = &body.surface;
    let x = |c: u32| body.particles.position[c as usize];
    let point: Vector = s.corners[p]
        .iter()
        .zip(&s.weights[p])
        .filter(|(_, w)| **w != 0.0)
        .map(|(c, w)| *w * x(*c))
        .sum();
    let mut g = DMat3::ZERO;
    for (c, grad) in s.corners[p].iter().zip(&s.gradients[p]) {
        if *grad != Vector::ZERO {
            let u = x(*c) - point;
            g += DMat3::from_cols(u * grad.x, u * grad.y, u * grad.z);
        }
    }
    if body.dim == acme_shape::Dim::Two {
        // The planar weights have no z gradient: keep z as it is.
        g.z_axis.z = 1.0;
    }
    (point, g)
}

/// The area a patch of `body` presses with, from its *reference* area `area`: the area in 3D;
/// in 2D the length times the lattice's thickness l, for a 2D lattice is a plate one cell
/// thick (its masses are ρ·l³ and its springs Y·l), so the traction must act on the same plate
/// (a length alone made 2D contact 1/l times too stiff).
///
/// Why the reference area: a push `k·g` with `k ∝ A` is the gradient of the energy `½·k·g²`
/// only while k is constant. With the current area (as until session 10) the push lacked the
/// term `½·g²·∇k` as the surface stretched under load, and a lossless contact made or lost
/// energy that no step size removes (issue 11 item 3: a rubber sphere on a box obstacle at
/// 10 m/s, e = 1, ended +1.13e-3 at the default step and +1.29e-3 at a quarter of it; with
/// the reference area −1.3e-4 and −7e-6, the integrator's error, falling with the step).
pub(super) fn contact_area(body: &Body, area: Real) -> Real {
    match body.dim {
        acme_shape::Dim::Two => area * body.cell_size,
        acme_shape::Dim::Three => area,
    }
}

/// Velocity and acceleration of patch `p` of `body` at the start of the step: its weights
/// applied to the particle velocities and to the accelerations that moved them.
pub(super) fn patch_motion(body: &Body, state: &BodyState, p: usize) -> (Vector, Vector) {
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
