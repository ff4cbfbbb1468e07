//! Stage (modern): the deep-particle backstop between bodies — a particle of one body that
//! is deeper than half a cell inside another body, measured in that body's undeformed frame,
//! is pushed out (docs/contact.md §8e).
//!
//! Why: surface contact acts between patches within one cell of each other. A contact pressed
//! harder than its layer can hold (a thin plate's edge struck at 30 m/s and more, any shot at
//! 100 m/s: the impact stress ρ·c·v/2 reaches the layer's E/2 at one cell of overlap) overruns
//! that cell, the patches lose their partners, and the bodies' lattices slide through each
//! other between the particles, where nothing pushes (issue 11). Against an obstacle a deep
//! particle is pushed out of the obstacle's exact shape (pipeline/obstacles.rs); a body's exact
//! shape is its *reference* surface, so the particle is carried into the other body's
//! reference frame through the lattice cell that holds it, and measured there.
//!
//! For a particle `x` of body B inside the lattice cell of body A with corners `x_c` (all
//! eight sites present), the cell's trilinear map is inverted, `x = Σ w_c(ξ)·x_c`, which puts
//! `x` at the reference point `X = origin + (s + ξ)·l`. Its depth `d` is measured below the
//! reference patch of A it entered by (the nearest one when it first became deep, kept while
//! it stays deep, as obstacle patches keep their face: across a thin plate the nearest patch
//! flips to the far side past the middle). Deeper than `d₀ = l/2` it carries the energy
//! `U = ½·k·(d − d₀)²`, `k = κ·l²` the penalty of a patch one cell square, and every force is
//! that energy's gradient: on the particle `−k·(d − d₀)·∇d` with `∇d = −l·J⁻ᵀ·n` (J the
//! cell's map ∂x/∂ξ, n the patch's reference normal), on each corner `−w_c` times it. The
//! weights lie in [0, 1] (no extrapolation through crushed cells, which made an earlier push
//! against the nearest patch gain 35–50 %) and sum to 1, and `Σ w_c·x_c = x`, so momentum
//! and angular momentum are kept to round-off and energy to the integrator's error. A cell
//! crushed or inverted so far that its map cannot be inverted, or that `|∇d|` exceeds
//! [`MAX_GRADIENT`], does not push (a stiffness `k·|∇d|²` beyond that would shrink the step).
//!
//! A stable contact never reaches the backstop: at the peak of the two-sphere Hertz impact
//! the surfaces overlap by 0.21 cell, and a particle lies inside its own surface, so it is at
//! most that deep inside the other body. As for bumpers and patches, a depth that grows in one
//! step by more than the motion explains (fracture opening a body, a body placed inside
//! another) goes into an offset that never does work (contact.rs, `grown_offset`).

use std::collections::HashMap;

use acme_collide::{Broadphase, CollisionList, GridBroadphase, PointCloud};
use acme_core::{Body, BodyHandle, BodySet, CellLocator, Mode};
use acme_shape::{Dim, Real, Vector};

use super::contact::{CloudList, Touching};
use crate::SimError;
use crate::config::{ContactModel, SimConfig};
use crate::contact::{grown_offset, step_allowance};
use crate::events::Partner;
use crate::state::{BodyStates, ContactLedger, DeepEntry, DeepKey};

/// The depth, in cells, below the other body's reference surface past which a particle is
/// pushed: a stable contact overlaps by a fraction of that (0.21 cell at the peak of the
/// two-sphere Hertz impact), as for the deep particles inside obstacles.
pub(crate) const DEEP: Real = 0.5;

/// The largest `|∇d|` a cell may push with: a cell squeezed to a fifth of its size along the
/// push.
pub(crate) const MAX_GRADIENT: Real = 5.0;

/// What the backstop keeps of a body: its sites and its reference patches, hashed.
struct Frame {
    /// The body's sites; a body whose particles changed gets a new frame.
    locator: CellLocator,
    /// Reference patch indices by cell of side l.
    patches: HashMap<[i64; 3], Vec<u32>>,
}

impl Frame {
    fn new(body: &Body) -> Self {
        let mut patches: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
        for (p, patch) in body.surface.reference.iter().enumerate() {
            patches
                .entry(key(patch.centroid, body.cell_size))
                .or_default()
                .push(p as u32);
        }
        Self {
            locator: CellLocator::new(body),
            patches,
        }
    }

    /// The reference patch nearest to `x` within about 1.5 cells.
    fn nearest_patch(&self, body: &Body, x: Vector) -> Option<u32> {
        let k = key(x, body.cell_size);
        let mut best: Option<(Real, u32)> = None;
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let Some(list) = self.patches.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) else {
                        continue;
                    };
                    for &p in list {
                        let d2 = (body.surface.reference[p as usize].centroid - x).length_squared();
                        if best.is_none_or(|(b, q)| (d2, p) < (b, q)) {
                            best = Some((d2, p));
                        }
                    }
                }
            }
        }
        best.map(|(_, p)| p)
    }
}

fn key(x: Vector, l: Real) -> [i64; 3] {
    let c = (x / l).floor();
    [c.x as i64, c.y as i64, c.z as i64]
}

/// Buffers of [`backstop`], reused from pass to pass.
#[derive(Default)]
pub(crate) struct BackstopScratch {
    grid: Option<GridBroadphase>,
    handles: Vec<BodyHandle>,
    /// Per body (in `handles` order), its box and the particles near another body's box.
    boxes: Vec<(Vector, Vector)>,
    /// The boxes of the bodies whose box meets the one being filtered.
    others: Vec<(Vector, Vector)>,
    actives: Vec<Vec<u32>>,
    list: CollisionList,
    frames: HashMap<BodyHandle, Frame>,
    /// Per guest particle, its nearest host particle and their distance.
    nearest: Vec<(u32, u32, Real)>,
    entries_now: HashMap<DeepKey, DeepEntry>,
}

/// Stage: the backstop at the current positions. Reads the bodies; adds forces and
/// stiffnesses to their states; updates the deep particles' entry patches and offsets
/// (`entries`); records each body pair that pushes in `touching` and its force in `ledger`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn backstop(
    bodies: &BodySet,
    states: &mut BodyStates,
    entries: &mut HashMap<DeepKey, DeepEntry>,
    ledger: &mut ContactLedger,
    scratch: &mut BackstopScratch,
    config: &SimConfig,
    dt: Real,
    touching: &mut Touching,
) -> Result<(), SimError> {
    if config.mode != Mode::Modern || bodies.len() < 2 {
        entries.clear();
        return Ok(());
    }
    let beta = match config.contact {
        ContactModel::Surface { beta } => beta,
        ContactModel::Bumper { .. } => 1.0,
    };
    let BackstopScratch {
        grid,
        handles,
        boxes,
        others,
        actives,
        list,
        frames,
        nearest,
        entries_now,
    } = scratch;
    handles.clear();
    handles.extend(bodies.iter().map(|(h, _)| h));
    let mut search: Real = 0.0;
    for (_, b) in bodies.iter() {
        search = search.max(b.cell_size);
    }
    let dim = bodies.iter().next().map_or(Dim::Three, |(_, b)| b.dim);
    let grid = grid.get_or_insert_with(|| GridBroadphase::new(dim));
    // Only particles within two cells of another body's box can be in its cells or hold one
    // that is: the rest are left out before the broadphase, so bodies in light contact (the
    // two-sphere impact) cost a box test per particle. A body's box is that of its current
    // patches where they are fresh (they enclose its particles), else of its particles.
    boxes.clear();
    for h in handles.iter() {
        let b = bodies.get(*h).expect("a live body");
        let st = states.get(*h).expect("state of a live body");
        let points: &[Vector] = if !b.surface.is_empty() && st.patch_pos.len() == b.surface.len() {
            &st.patch_pos
        } else {
            &b.particles.position
        };
        let (lo, hi) = points.iter().fold(
            (
                Vector::splat(Real::INFINITY),
                Vector::splat(Real::NEG_INFINITY),
            ),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        let pad = Vector::splat(2.0 * search);
        boxes.push((lo - pad, hi + pad));
    }
    actives.resize_with(handles.len(), Vec::new);
    for (n, h) in handles.iter().enumerate() {
        let b = bodies.get(*h).expect("a live body");
        let act = &mut actives[n];
        act.clear();
        others.clear();
        others.extend(
            boxes
                .iter()
                .enumerate()
                .filter(|(m, (lo, hi))| {
                    *m != n && lo.cmple(boxes[n].1).all() && boxes[n].0.cmple(*hi).all()
                })
                .map(|(_, b)| *b),
        );
        if others.is_empty() {
            continue;
        }
        act.extend(
            b.particles
                .position
                .iter()
                .enumerate()
                .filter(|(_, x)| {
                    others
                        .iter()
                        .any(|(lo, hi)| lo.cmple(**x).all() && x.cmple(*hi).all())
                })
                .map(|(i, _)| i as u32),
        );
    }
    if actives.iter().filter(|a| !a.is_empty()).nth(1).is_none() {
        entries.clear();
        return Ok(());
    }
    {
        let mut clouds = CloudList::new();
        for (h, act) in handles.iter().zip(actives.iter()) {
            let b = bodies.get(*h).expect("a live body");
            clouds.push(PointCloud::new(h.index, &b.particles.position, act));
        }
        grid.find_contacts_into(clouds.as_slice(), search, list)?;
    }
    entries_now.clear();
    frames.retain(|h, _| bodies.contains(*h));
    let by_index = |i: u32| {
        *handles
            .iter()
            .find(|h| h.index == i)
            .expect("the broadphase names bodies it was given")
    };
    for bc in &list.contacts {
        let (ha, hb) = (by_index(bc.a), by_index(bc.b));
        for (host_h, guest_h, host_is_a) in [(ha, hb, true), (hb, ha, false)] {
            let host = bodies.get(host_h).expect("a live body");
            let guest = bodies.get(guest_h).expect("a live body");
            if host.surface.is_empty() {
                continue;
            }
            // Each guest particle with its nearest host particle.
            nearest.clear();
            nearest.extend(bc.pairs.iter().map(|p| {
                if host_is_a {
                    (p.b, p.a, p.distance)
                } else {
                    (p.a, p.b, p.distance)
                }
            }));
            nearest.sort_unstable_by(|x, y| {
                (x.0, x.2, x.1)
                    .partial_cmp(&(y.0, y.2, y.1))
                    .expect("finite")
            });
            nearest.dedup_by_key(|x| x.0);
            let frame = frames
                .entry(host_h)
                .and_modify(|f| {
                    if !f.locator.is_current(host) {
                        *f = Frame::new(host);
                    }
                })
                .or_insert_with(|| Frame::new(host));
            let l = 0.5 * (host.cell_size + guest.cell_size);
            let kappa_h = beta * host.material.young_modulus() / host.cell_size;
            let kappa_g = beta * guest.material.young_modulus() / guest.cell_size;
            let k = kappa_h * kappa_g / (kappa_h + kappa_g) * l * l;
            let (sh, sg) = states
                .get2_mut(host_h, guest_h)
                .expect("states of two live bodies");
            let (mut on_host, mut normal) = (Vector::ZERO, 0.0);
            for &(j, near, _) in nearest.iter() {
                let x = guest.particles.position[j as usize];
                let Some(at) = frame.locator.locate_near(host, near, x) else {
                    continue;
                };
                let dkey = (host_h, guest_h, j);
                // An entry whose patch the host no longer has (its surface edited) is dropped.
                let last = entries
                    .get(&dkey)
                    .copied()
                    .filter(|e| (e.patch as usize) < host.surface.len());
                let patch = match last {
                    Some(e) => e.patch,
                    None => match frame.nearest_patch(host, at.reference) {
                        Some(p) => p,
                        None => continue,
                    },
                };
                let rp = &host.surface.reference[patch as usize];
                let depth = -(at.reference - rp.centroid).dot(rp.normal);
                let overlap = depth - DEEP * host.cell_size;
                if overlap <= 0.0 {
                    continue;
                }
                let grad = -host.cell_size * (at.inverse_transpose * rp.normal);
                if grad.length() > MAX_GRADIENT {
                    continue;
                }
                // The motion of the point of the host that x sits on.
                let (mut v_host, mut a_host) = (Vector::ZERO, Vector::ZERO);
                for n in 0..at.count {
                    let c = at.corners[n] as usize;
                    v_host += at.weights[n] * host.particles.velocity[c];
                    a_host += at.weights[n] * sh.accel_old[c];
                }
                let v_rel = guest.particles.velocity[j as usize] - v_host;
                let a_rel = sg.accel_old[j as usize] - a_host;
                let allowed = step_allowance(v_rel, a_rel, grad, dt, host.cell_size);
                let (last_offset, last_overlap) =
                    last.map_or((0.0, 0.0), |e| (e.offset, e.overlap));
                let offset = grown_offset(last_offset, last_overlap, overlap, allowed);
                entries_now.insert(
                    dkey,
                    DeepEntry {
                        patch,
                        offset,
                        overlap,
                    },
                );
                let push = overlap - offset;
                if push <= 0.0 {
                    continue;
                }
                let f = -k * push * grad;
                let stiff = k * grad.length_squared();
                sg.force[j as usize] += f;
                sg.contact_k[j as usize] += stiff;
                for n in 0..at.count {
                    let c = at.corners[n] as usize;
                    sh.force[c] -= at.weights[n] * f;
                    sh.contact_k[c] += at.weights[n] * stiff;
                }
                ledger.contact_energy += 0.5 * k * push * push;
                on_host -= f;
                normal += f.length();
            }
            if normal > 0.0 {
                ledger.body_total += normal;
                touching.insert((ha, Partner::Body(hb)));
                ledger.record(host_h, Partner::Body(guest_h), on_host, normal);
            }
        }
    }
    std::mem::swap(entries, entries_now);
    Ok(())
}
