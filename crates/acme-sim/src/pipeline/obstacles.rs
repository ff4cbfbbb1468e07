//! Stage: contacts between bodies and static obstacles — patches in the surface model,
//! peripheral particles with their bumpers otherwise.

use std::collections::{BTreeMap, HashMap, HashSet};

use acme_collide::{PointCloud, obstacle_contacts as find_obstacle_contacts};
use acme_core::{BodyHandle, BodySet, Friction, Mode};
use acme_shape::{Real, Vector};

use super::contact::{
    Touching, bumper_stiffness, contact_area, patch_motion, refresh_patches, tolerance,
};
use crate::SimError;
use crate::config::{ContactModel, SimConfig};
use crate::contact::{
    PairHistory, Rigid, bumper_force, centre_damping, grown_offset, spread_rigid, step_allowance,
};
use crate::events::Partner;
use crate::friction::{Slider, TANGENTIAL_RATIO, slide};
use crate::kinematics::{Obstacles, Reaction};
use crate::state::{
    BodyStates, BumperMaps, ContactLedger, ObstacleEntries, ObstacleKey, SliderKey,
};

/// Stage: every body against every obstacle at the current positions. Reads the bodies and
/// obstacles; adds contact forces and stiffnesses to the body states (and refreshes the
/// patches of a body the body-pair stage did not); updates the obstacle bumper histories and
/// offsets, the pair histories and each patch's entry face (`entries`); records each contact
/// in `touching` and its force in `ledger`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn obstacle_contacts(
    bodies: &BodySet,
    obstacles: &Obstacles,
    states: &mut BodyStates,
    bumpers: &mut BumperMaps<ObstacleKey>,
    pair_history: &mut BTreeMap<(BodyHandle, Partner), PairHistory>,
    sliders: (&HashMap<SliderKey, Slider>, &mut HashMap<SliderKey, Slider>),
    entries: &mut ObstacleEntries,
    ledger: &mut ContactLedger,
    scratch: &mut ObstacleScratch,
    config: &SimConfig,
    dt: Real,
    touching: &mut Touching,
) -> Result<(), SimError> {
    ledger
        .obstacle_loads
        .resize(obstacles.len(), Reaction::default());
    if obstacles.is_empty() {
        entries.patches.clear();
        entries.particles.clear();
        return Ok(());
    }
    let (sliders_then, sliders_now) = sliders;
    // Last pass's entry faces are read while this pass's go into the spare maps, swapped back
    // at the end (their memory kept from pass to pass).
    let ObstacleScratch {
        spare_entries,
        deep,
        live,
        offsets_now,
        pushes,
    } = scratch;
    std::mem::swap(entries, spare_entries);
    let ObstacleEntries {
        patches: entries_then,
        particles: deep_then,
    } = &*spare_entries;
    entries.patches.clear();
    entries.particles.clear();
    let (entries_now, deep_now) = (&mut entries.patches, &mut entries.particles);
    deep.clear();
    let d_t = tolerance(config, bodies)?;
    let damping = config.damping;
    let beta = match config.contact {
        ContactModel::Surface { beta } => Some(beta),
        ContactModel::Bumper { .. } => None,
    };
    live.clear();
    let offsets_on = config.mode == Mode::Modern;
    offsets_now.clear();
    for (h, body) in bodies.iter() {
        let surface = beta.is_some() && !body.surface.is_empty();
        let st = states.get_mut(h).expect("state of a live body");
        // A body in rigid flight is farther than any contact reaches (pipeline/sleep.rs).
        if st.asleep() {
            continue;
        }
        let e = body.material.restitution();
        if surface && (st.patches.len() != body.surface.len() || st.patch_pos.is_empty()) {
            refresh_patches(body, st);
        }
        // The broadphase: the box of what can touch (the patches, or the particles with their
        // bumpers' reach), and the obstacles it is certainly beyond are skipped.
        let (points, reach): (&[Vector], Real) = if surface {
            (&st.patch_pos, 0.0)
        } else {
            (&body.particles.position, 0.5 * d_t)
        };
        let grow = |(lo, hi): (Vector, Vector), p: &Vector| (lo.min(*p), hi.max(*p));
        let (mut lo, mut hi) = points.iter().fold(
            (
                Vector::splat(Real::INFINITY),
                Vector::splat(Real::NEG_INFINITY),
            ),
            grow,
        );
        if surface {
            // The deep-particle pass below looks at the particles, which an overrun lattice
            // carries past its own patches: skipping an obstacle on the patches' box alone let
            // a particle sink deep unseen, and its whole penalty then appeared in one step
            // when a patch touched (issue 12: +0.85 J in one step of a 6 m egg drop).
            (lo, hi) = body.particles.position.iter().fold((lo, hi), grow);
        }
        for (oi, obstacle) in obstacles.current.iter().enumerate() {
            if obstacle.is_beyond(lo, hi, reach) {
                continue;
            }
            let key = (h, Partner::Obstacle(oi));
            // A moving obstacle: the approach is relative to it.
            let wall_v = obstacles.velocity(oi);
            let reference = obstacle.reference_point();
            let mut load = Reaction::default();
            if surface {
                let kappa = beta.unwrap_or(1.0) * body.material.young_modulus() / body.cell_size;
                pushes.clear();
                let mut f_el = 0.0;
                let mut normal_sum = Vector::ZERO;
                for (pi, patch) in st.patches.iter().enumerate() {
                    let (d, n) = obstacle.signed_distance(patch.centroid)?;
                    // A patch inside keeps the face it entered by: its depth is measured
                    // against that face's plane, not the nearest face, which across a thin
                    // box flips to the far side past the middle and pushed the patch on
                    // through (issue 11: a sphere fired at a 3-cell plate edge-on).
                    let ekey = (h, oi, pi as u32);
                    let (d, n) = match entries_then.get(&ekey) {
                        Some(&n0) if d < 0.0 => obstacle
                            .support_distance(patch.centroid, n0)
                            .filter(|d0| *d0 < 0.0)
                            .map_or((d, n), |d0| (d0, n0)),
                        _ => (d, n),
                    };
                    if d < 0.0 {
                        entries_now.insert(ekey, n);
                        // No overlap offset here: obstacle patches are the surface of a
                        // body with a whole cell, and offsets on them were measured to add
                        // energy (shatter: +2.1 % against −0.5 % without).
                        let overlap = -d;
                        // The reference area: the push is the gradient of ½·k·g² (contact.rs,
                        // `contact_area`).
                        let area = contact_area(body, body.surface.reference[pi].area);
                        let mag = kappa * area * overlap;
                        ledger.contact_energy += 0.5 * mag * overlap;
                        load.react(n * mag, patch.centroid, reference);
                        pushes.push((pi, n * mag, kappa * area));
                        f_el += mag;
                        normal_sum += n * mag;
                    }
                }
                // The lattice behind the surface: a particle deeper inside than half a cell is
                // past any patch of its own surface (a stable contact overlaps by a small
                // fraction of a cell), so the body's front was overrun, its interior passing
                // between the particles the patches are tied to (issue 11: a rubber sphere
                // at 30–50 m/s went 3 cells into a plate, edge-on through it). It is pushed out
                // by the penalty of a patch one cell square on its depth past half a cell,
                // measured from the face it entered by.
                let reach = 0.5 * body.cell_size;
                let k_deep = kappa * contact_area(body, body.cell_size * body.cell_size);
                for (i, x) in body.particles.position.iter().enumerate() {
                    let (d, n) = obstacle.signed_distance(*x)?;
                    if d >= -reach {
                        continue;
                    }
                    let pkey = (h, oi, i as u32);
                    let (d, n) = match deep_then.get(&pkey) {
                        Some(&n0) => obstacle
                            .support_distance(*x, n0)
                            .filter(|d0| *d0 < -reach)
                            .map_or((d, n), |d0| (d0, n0)),
                        None => (d, n),
                    };
                    deep_now.insert(pkey, n);
                    let overlap = -d - reach;
                    let f = n * (k_deep * overlap);
                    ledger.contact_energy += 0.5 * k_deep * overlap * overlap;
                    load.react(f, *x, reference);
                    deep.push((i, f));
                    st.contact_k[i] += k_deep;
                }
                if pushes.is_empty() && deep.is_empty() {
                    continue;
                }
                for (i, f) in deep.drain(..) {
                    st.force[i] += f;
                    f_el += f.length();
                    normal_sum += f;
                }
                if pushes.is_empty() {
                    // Only the overrun lattice touches: no damping or friction on it.
                    touching.insert(key);
                    ledger.obstacle_total += f_el;
                    ledger.record(h, Partner::Obstacle(oi), normal_sum, f_el);
                    ledger.obstacle_loads[oi].add(load);
                    continue;
                }
                touching.insert(key);
                // The damping works on the contact as a whole (contact.rs, `centre_damping`):
                // along the mean normal n, on the approach of the body's centre to the wall.
                let rigid = Rigid::cached(&mut st.rigid, body);
                let mass = rigid.mass;
                let n = normal_sum.normalize_or_zero();
                let rate = -(rigid.velocity - wall_v).dot(n);
                let hist = pair_history.entry(key).or_default();
                let delta = hist.advance(obstacles.travel(oi) - rigid.com, -n);
                let lambda = hist.scale(damping, e, mass, delta, rate, f_el);
                // Friction: a spring–slider per patch (friction.rs), on the patch's motion
                // against the obstacle at the new positions.
                let friction = obstacles.friction(oi).unwrap_or_else(|| {
                    if config.mode == Mode::Modern {
                        body.material.friction()
                    } else {
                        Friction::NONE
                    }
                });
                // The normal force a patch carries is its elastic one times the factor the pair
                // damping leaves of it (`centre_damping`: λ while the body separates).
                let c = centre_damping(lambda, normal_sum.dot(n), rate, dt);
                // Its power is −c·rate (the centre moves along n at −rate): applied only where
                // that is never positive.
                let damped = c != 0.0 && c * rate >= 0.0;
                let factor = if damped { lambda.max(0.0) } else { 1.0 };
                if !friction.is_none() && dt > 0.0 {
                    for (pi, f, k) in pushes.iter_mut() {
                        let f_el_patch = f.length();
                        let n = *f / f_el_patch;
                        let f_n = factor * f_el_patch;
                        let (v, a) = patch_motion(body, st, *pi);
                        let skey = (h, Partner::Obstacle(oi), *pi as u32);
                        let mut slider = sliders_then.get(&skey).copied().unwrap_or_default();
                        let k_t = TANGENTIAL_RATIO * *k;
                        let step =
                            slide(&mut slider, v + a * dt - wall_v, n, dt, k_t, f_n, friction);
                        sliders_now.insert(skey, slider);
                        *f += step.force;
                        *k += k_t;
                        ledger.friction_work += step.work;
                        ledger.contact_energy += step.stored;
                        load.react(step.force, st.patches[*pi].centroid, reference);
                    }
                }
                // Elastic on the patches, the damping on the centre of mass (contact.rs,
                // `centre_damping`).
                let mut total = Vector::ZERO;
                for &mut (pi, f, k) in pushes.iter_mut() {
                    total += f;
                    body.surface.spread(pi, f, &mut st.force);
                    for (c, w) in body.surface.corners[pi]
                        .iter()
                        .zip(&body.surface.weights[pi])
                    {
                        st.contact_k[*c as usize] += w.abs() * k;
                    }
                }
                // On the centre of mass: no torque (a wall takes no angular momentum to keep,
                // and a torque here would brake a rolling body).
                if damped {
                    spread_rigid(body, &rigid, rigid.com, c * n, &mut st.force);
                    load.react(c * n, rigid.com, reference);
                    total += c * n;
                    ledger.damping_work += -c * rate * dt;
                }
                ledger.obstacle_total += f_el * lambda;
                ledger.record(h, Partner::Obstacle(oi), total, f_el * lambda);
                ledger.obstacle_loads[oi].add(load);
            } else {
                let cloud = PointCloud::new(h.index, &body.particles.position, &st.peripheral);
                let contacts = find_obstacle_contacts(obstacle, &cloud, 0.5 * d_t)?;
                if contacts.is_empty() {
                    continue;
                }
                let k = bumper_stiffness(body);
                let mut any = false;
                let (mut total, mut normal) = (Vector::ZERO, 0.0);
                for c in contacts {
                    let i = c.point as usize;
                    let overlap = 0.5 * d_t - c.distance;
                    // At the new positions, as for body pairs.
                    let v = body.particles.velocity[i] + st.accel_old[i] * dt - wall_v;
                    let rate = -v.dot(c.normal);
                    let hkey = (h, c.point, oi);
                    live.insert(hkey);
                    let hist = bumpers.history.entry(hkey).or_default();
                    let m = body.particles.mass[i];
                    let mut overlap = overlap;
                    if offsets_on && overlap > 0.0 {
                        let (last_offset, last_overlap) =
                            bumpers.offsets.get(&hkey).copied().unwrap_or((0.0, 0.0));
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
                    ledger.contact_energy += 0.5 * k * overlap * overlap;
                    st.force[i] += c.normal * mag;
                    load.react(c.normal * mag, body.particles.position[i], reference);
                    st.contact_k[i] += k;
                    if config.skip_unaffected {
                        st.affected[i] = true;
                    }
                    total += c.normal * mag;
                    normal += mag;
                }
                if any {
                    ledger.obstacle_loads[oi].add(load);
                    touching.insert(key);
                    ledger.obstacle_total += normal;
                    ledger.record(h, Partner::Obstacle(oi), total, normal);
                }
            }
        }
    }
    // A particle that left the obstacle starts its next contact afresh.
    bumpers.history.retain(|k, _| live.contains(k));
    std::mem::swap(&mut bumpers.offsets, offsets_now);
    Ok(())
}

/// Buffers of [`obstacle_contacts`], reused from pass to pass.
#[derive(Default)]
pub(crate) struct ObstacleScratch {
    /// The entry faces of the last pass while this pass's are written.
    spare_entries: ObstacleEntries,
    /// The particles of one body deeper than half a cell inside one obstacle, and their push.
    deep: Vec<(usize, Vector)>,
    /// The particle bumpers in contact this pass.
    live: HashSet<ObstacleKey>,
    /// The bumper offsets of this pass, swapped with the state's at the end.
    offsets_now: HashMap<ObstacleKey, (Real, Real)>,
    /// The patch pushes of one body against one obstacle.
    pushes: Vec<(usize, Vector, Real)>,
}
