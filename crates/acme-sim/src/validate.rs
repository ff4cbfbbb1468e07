//! The invariants a step relies on, checked for every body when the simulation is made and at
//! the first step after [`Simulation::scene_mut`](crate::Simulation::scene_mut): the fields of
//! a body are public, so an edit may break what the stages index or divide by.

use acme_core::{Body, BodyHandle, Scene};
use acme_shape::{Dim, Real};

use crate::config::{ContactModel, SimConfig};
use crate::error::{BodyItem, SimError};

/// Lattice sites lie within ±2³⁰ per axis, so a neighbour's coordinate never overflows.
const SITE_LIMIT: i32 = 1 << 30;

/// Checks that every body was built for the configuration's mode and has what that mode's
/// contact model needs: an embedded surface for the modern surface contact, whose bodies would
/// otherwise meet through the thesis's bumper springs without a word (issue 9: t_c −35 %,
/// F_max +30 % at 20 cells per radius). Only the bodies `is_new` says are new are checked:
/// the pieces that fracture makes keep their parent's standing. A body without a complete
/// cell (grit, a single particle) needs no surface: it has none to carry.
pub(crate) fn check_modes(
    scene: &Scene,
    config: &SimConfig,
    is_new: impl Fn(BodyHandle) -> bool,
) -> Result<(), SimError> {
    for (handle, body) in scene.iter().filter(|(h, _)| is_new(*h)) {
        if body.options.mode != config.mode {
            return Err(SimError::ModeMismatch {
                body: body.name.clone(),
                handle,
                body_mode: body.options.mode,
                config_mode: config.mode,
            });
        }
        // A body without a complete cell (a single particle, a chain) cannot carry a surface:
        // it meets others through bumpers, as fracture's grit does.
        if matches!(config.contact, ContactModel::Surface { .. })
            && body.surface.is_empty()
            && crate::damage::has_complete_cell(body)
        {
            return Err(SimError::MissingSurface {
                body: body.name.clone(),
                handle,
            });
        }
    }
    Ok(())
}

/// Checks the scene's dimension against the simulation's (`dim`) and every body.
pub(crate) fn check_scene(scene: &Scene, dim: Dim) -> Result<(), SimError> {
    if scene.dim() != dim {
        return Err(SimError::InvalidParameter {
            field: "scene.dim()",
            reason: format!(
                "the simulation was made for a {dim:?} scene, the scene is now {:?}",
                scene.dim()
            ),
        });
    }
    for (h, body) in scene.iter() {
        check_body(h, body, dim)?;
    }
    Ok(())
}

/// Checks one body: array lengths, particle values, springs and their table, surface patches.
pub(crate) fn check_body(handle: BodyHandle, body: &Body, dim: Dim) -> Result<(), SimError> {
    let bad = |item: BodyItem, field: &'static str, reason: String| {
        Err(SimError::InvalidBody {
            body: body.name.clone(),
            handle,
            item,
            field,
            reason,
        })
    };
    if body.dim != dim {
        return bad(
            BodyItem::Body,
            "dim",
            format!("is {:?} in a {dim:?} scene", body.dim),
        );
    }
    if !(body.cell_size.is_finite() && body.cell_size > 0.0) {
        return bad(
            BodyItem::Body,
            "cell_size",
            format!("must be positive and finite, got {}", body.cell_size),
        );
    }
    if !body.lattice_origin.is_finite() {
        return bad(
            BodyItem::Body,
            "lattice_origin",
            format!("is not finite: {}", body.lattice_origin),
        );
    }
    check_particles(body, &bad)?;
    check_springs(body, &bad)?;
    check_surface(body, &bad)
}

type Bad<'a> = dyn Fn(BodyItem, &'static str, String) -> Result<(), SimError> + 'a;

fn check_particles(body: &Body, bad: &Bad<'_>) -> Result<(), SimError> {
    let p = &body.particles;
    let n = p.position.len();
    if n == 0 {
        return bad(
            BodyItem::Body,
            "particles.position",
            "is empty: a body needs at least one particle".into(),
        );
    }
    if n >= u32::MAX as usize {
        return bad(
            BodyItem::Body,
            "particles.position",
            format!("has {n} entries, more than u32 indices reach"),
        );
    }
    for (field, len) in [
        ("particles.velocity", p.velocity.len()),
        ("particles.mass", p.mass.len()),
        ("particles.class", p.class.len()),
        ("particles.site", p.site.len()),
        ("particles.built_springs", p.built_springs.len()),
    ] {
        if len != n {
            return bad(
                BodyItem::Body,
                field,
                format!("has {len} entries for {n} positions"),
            );
        }
    }
    for i in 0..n {
        let item = BodyItem::Particle(i);
        if !p.position[i].is_finite() {
            let reason = format!("is not finite: {}", p.position[i]);
            return bad(item, "particles.position", reason);
        }
        // Beyond it, squared distances and energies overflow (issue 14: a position of 1e300
        // was reported as "the displacement rule found no step").
        if p.position[i].abs().max_element() > acme_shape::MAX_COORDINATE {
            let x = p.position[i];
            let reason = format!(
                "[{:e}, {:e}, {:e}] is beyond ±MAX_COORDINATE = {:e} m",
                x.x,
                x.y,
                x.z,
                acme_shape::MAX_COORDINATE
            );
            return bad(item, "particles.position", reason);
        }
        if !p.velocity[i].is_finite() {
            let reason = format!("is not finite: {}", p.velocity[i]);
            return bad(item, "particles.velocity", reason);
        }
        let m = p.mass[i];
        if !(m.is_finite() && m > 0.0) {
            return bad(
                item,
                "particles.mass",
                format!("must be positive and finite, got {m}"),
            );
        }
        if p.site[i]
            .iter()
            .any(|c| !(-SITE_LIMIT..=SITE_LIMIT).contains(c))
        {
            let reason = format!("lies outside ±2³⁰: {:?}", p.site[i]);
            return bad(item, "particles.site", reason);
        }
    }
    Ok(())
}

fn check_springs(body: &Body, bad: &Bad<'_>) -> Result<(), SimError> {
    let n = body.particles.position.len();
    let site = &body.particles.site;
    let s = &body.springs;
    let count = s.ends.len();
    for (field, len) in [
        ("springs.rest_length", s.rest_length.len()),
        ("springs.stiffness", s.stiffness.len()),
    ] {
        if len != count {
            return bad(
                BodyItem::Body,
                field,
                format!("has {len} entries for {count} springs"),
            );
        }
    }
    // Damage is either absent (no spring has softened) or one entry per spring.
    if !s.damage.is_empty() && s.damage.len() != count {
        return bad(
            BodyItem::Body,
            "springs.damage",
            format!("has {} entries for {count} springs", s.damage.len()),
        );
    }
    if let Some((k, &d)) = s
        .damage
        .iter()
        .enumerate()
        .find(|(_, d)| !(0.0..1.0).contains(*d))
    {
        return bad(
            BodyItem::Spring(k),
            "springs.damage",
            format!("must be in [0, 1), got {d}"),
        );
    }
    for (k, &[a, b]) in s.ends.iter().enumerate() {
        let item = BodyItem::Spring(k);
        if a as usize >= n || b as usize >= n {
            let reason = format!("joins particles {a} and {b} of a body of {n}");
            return bad(item, "springs.ends", reason);
        }
        if a == b {
            return bad(
                item,
                "springs.ends",
                format!("joins particle {a} to itself"),
            );
        }
        let (sa, sb) = (site[a as usize], site[b as usize]);
        let offset: [i64; 3] = std::array::from_fn(|i| i64::from(sb[i]) - i64::from(sa[i]));
        if offset.iter().any(|d| d.abs() > 1) || offset == [0; 3] {
            let reason = format!(
                "joins particles {a} and {b} at sites {sa:?} and {sb:?}, which are not lattice \
                 neighbours"
            );
            return bad(item, "springs.ends", reason);
        }
        for (field, v) in [
            ("springs.rest_length", s.rest_length[k]),
            ("springs.stiffness", s.stiffness[k]),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(item, field, format!("must be positive and finite, got {v}"));
            }
        }
    }
    check_spring_table(body, bad)
}

/// The table must be exactly what [`Body::rebuild_spring_table`] makes: per particle, its
/// springs in ascending order, every spring listed at both of its ends.
fn check_spring_table(body: &Body, bad: &Bad<'_>) -> Result<(), SimError> {
    let n = body.particles.position.len();
    let t = &body.spring_table;
    let ends = &body.springs.ends;
    let stale = |reason: String| {
        bad(
            BodyItem::Body,
            "spring_table",
            format!("{reason}; call Body::rebuild_spring_table after editing springs"),
        )
    };
    if t.offsets.len() != n + 1 || t.offsets[0] != 0 {
        return stale(format!(
            "has {} offsets for {n} particles (needs {} from 0)",
            t.offsets.len(),
            n + 1
        ));
    }
    if t.springs.len() != 2 * ends.len() || t.offsets[n] as usize != t.springs.len() {
        return stale(format!(
            "has {} entries and last offset {} for {} springs (needs two entries a spring)",
            t.springs.len(),
            t.offsets[n],
            ends.len()
        ));
    }
    for p in 0..n {
        let (lo, hi) = (t.offsets[p], t.offsets[p + 1]);
        if lo > hi {
            return stale(format!("has offsets that decrease at particle {p}"));
        }
        if hi as usize > t.springs.len() {
            return stale(format!(
                "has offsets past its {} entries at particle {p}",
                t.springs.len()
            ));
        }
        let list = &t.springs[lo as usize..hi as usize];
        for (e, &sp) in list.iter().enumerate() {
            let ok = ends
                .get(sp as usize)
                .is_some_and(|ends| ends.contains(&(p as u32)));
            if !ok {
                return stale(format!(
                    "lists spring {sp} for particle {p}, which is not one of its ends"
                ));
            }
            if e > 0 && list[e - 1] >= sp {
                return stale(format!("lists the springs of particle {p} out of order"));
            }
        }
    }
    // Each (particle, spring) entry is an end of that spring and listed once, and there are
    // two entries per spring with two distinct ends: so every spring is at both its ends.
    Ok(())
}

fn check_surface(body: &Body, bad: &Bad<'_>) -> Result<(), SimError> {
    let n = body.particles.position.len();
    let s = &body.surface;
    let count = s.reference.len();
    for (field, len) in [
        ("surface.corners", s.corners.len()),
        ("surface.weights", s.weights.len()),
        ("surface.gradients", s.gradients.len()),
        ("surface.binding", s.binding.len()),
    ] {
        if len != count {
            return bad(
                BodyItem::Body,
                field,
                format!("has {len} entries for {count} patches"),
            );
        }
    }
    if count == 0 {
        return Ok(());
    }
    if s.dim != body.dim {
        return bad(
            BodyItem::Body,
            "surface.dim",
            format!("is {:?} on a {:?} body", s.dim, body.dim),
        );
    }
    if !(s.cell_size.is_finite() && s.cell_size > 0.0 && s.lattice_origin.is_finite()) {
        return bad(
            BodyItem::Body,
            "surface.cell_size",
            format!(
                "must be positive and finite, with a finite origin: got {} and {}",
                s.cell_size, s.lattice_origin
            ),
        );
    }
    let finite = |v: &[Real]| v.iter().all(|x| x.is_finite());
    for k in 0..count {
        let item = BodyItem::Patch(k);
        if let Some(c) = s.corners[k].iter().find(|&&c| c as usize >= n) {
            return bad(
                item,
                "surface.corners",
                format!("names particle {c} of a body of {n}"),
            );
        }
        if !finite(&s.weights[k]) {
            return bad(item, "surface.weights", "are not finite".into());
        }
        if !s.gradients[k].iter().all(|g| g.is_finite()) {
            return bad(item, "surface.gradients", "are not finite".into());
        }
        let r = &s.reference[k];
        if !(r.centroid.is_finite() && r.normal.is_finite() && r.area.is_finite() && r.area >= 0.0)
        {
            let reason = format!(
                "must be finite with an area ≥ 0: centroid {}, normal {}, area {}",
                r.centroid, r.normal, r.area
            );
            return bad(item, "surface.reference", reason);
        }
    }
    Ok(())
}
