//! Pass-through (issue 11 item 2): a projectile fired at a thin plate must never end on the
//! wrong side of it, at any speed, angle or thickness, against a plate that is a body or an
//! obstacle.
//!
//! A shot ([`Shot`]): a sphere of radius 6 cells, or a cube of half-side 6 cells, fired at the
//! centre of a plate 30 × 30 × T cells (T = 2 … 6; l = 1 mm) from half a cell outside it, at
//! `speed` and at `angle` from the plate's normal (0° face-on, 90° edge-on: along the plate's
//! plane, into its 30 × T edge face). Rubber (E = 10 MPa, ρ = 1100 kg/m³) or steel (200 GPa,
//! 7800 kg/m³), e = 1 (no contact loss) on both; no gravity. The plate is free (a body) or fixed
//! (a [`Obstacle::Cuboid`]).
//!
//! - **passed through**: at the end, the projectile's centre of mass is not outside the face it
//!   entered by (measured in the plate's frame: its centre of mass, its rest half-extents), or
//!   one of its particles sits deeper than a cell inside the plate.
//! - **penetration**: the largest depth, in cells, of any projectile particle inside the plate
//!   during the run: for an obstacle its distance to the nearest face; for a body plate its
//!   depth below the nearest face of the plate's undeformed box, the particle carried into the
//!   plate's reference frame through the plate cell that holds it and the depth carried back
//!   to the current frame by that cell (the plate's own dent is not penetration). Either is at most half the plate's thickness.
//!
//! Runner lines: `tunnel-sweep` (the count of shots that passed through or were stopped by an
//! error, reference 0) and `tunnel-penetration` (the largest penetration of the sweep, in
//! cells; limit [`PENETRATION_LIMIT`]).

use acme_collide::Obstacle;
use acme_core::{Body, BodyHandle, CellLocator, CellPoint, Material, Mode, Real, Scene, Vector};
use acme_shape::{Dim, PolyMesh, Solid, Sphere};
use acme_sim::{Event, SimConfig, Simulation};
use glam::DQuat;

use crate::{CaseResult, Check, Fallible, Size};

/// The lattice spacing of every shot (m).
const L: Real = 1e-3;
/// The projectile's radius (sphere) or half-side (cube), in cells.
const R_CELLS: Real = 6.0;
/// The plate's side, in cells.
const PLATE_CELLS: Real = 30.0;

/// What is fired.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Projectile {
    /// A sphere of radius 6 cells.
    Sphere,
    /// An axis-aligned cube of half-side 6 cells.
    Cube,
}

/// What it is fired at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// A free deformable plate.
    Body,
    /// A fixed box obstacle of the same size.
    Obstacle,
}

/// The materials of both.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stuff {
    /// E = 10 MPa, ρ = 1100 kg/m³.
    Rubber,
    /// E = 200 GPa, ρ = 7800 kg/m³.
    Steel,
}

/// One shot; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shot {
    /// What is fired.
    pub projectile: Projectile,
    /// At what.
    pub target: Target,
    /// Both bodies' material.
    pub stuff: Stuff,
    /// Speed (m/s).
    pub speed: Real,
    /// Angle from the plate's normal (degrees, 0 … 90).
    pub angle: Real,
    /// Plate thickness, in cells.
    pub thickness: usize,
}

/// What a shot did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShotOutcome {
    /// The projectile ended on the wrong side of the plate, or inside it.
    pub passed_through: bool,
    /// The projectile's centre of mass ended outside the face it entered by.
    pub outside: bool,
    /// The largest penetration during the run, in cells.
    pub penetration: Real,
    /// Total energy at the end over the start.
    pub energy_ratio: Real,
    /// The projectile's velocity at the end across the plane of incidence (y), over the
    /// speed: zero for a set-up that is mirror-symmetric about that plane.
    pub sideways: Real,
    /// The projectile's velocity at the end along x over the speed: zero for a face-on shot
    /// (angle 0), mirror-symmetric about x = 0 as well.
    pub sideways_x: Real,
    /// Steps run.
    pub steps: u64,
}

fn material(stuff: Stuff, name: &str) -> Fallible<Material> {
    let (e, rho) = match stuff {
        Stuff::Rubber => (10e6, 1100.0),
        Stuff::Steel => (200e9, 7800.0),
    };
    Ok(Material::builder(name)
        .density(rho)
        .young_modulus(e)
        .restitution(1.0)
        .build()?)
}

/// Signed distance of `x` to the box of half-extents `h` centred at the origin (negative
/// inside).
fn box_distance(x: Vector, h: Vector) -> Real {
    let q = x.abs() - h;
    q.max(Vector::ZERO).length() + q.max_element().min(0.0)
}

/// Fires one shot; see the module docs.
///
/// # Errors
/// A shape, body or simulation error (none is expected for the shots of the sweep).
pub fn fire(shot: &Shot) -> Fallible<ShotOutcome> {
    let r = R_CELLS * L;
    let half = Vector::new(
        0.5 * PLATE_CELLS,
        0.5 * PLATE_CELLS,
        0.5 * shot.thickness as Real,
    ) * L;
    let theta = shot.angle.to_radians();
    let d = Vector::new(theta.sin(), 0.0, -theta.cos());
    // The face the line from the start to the plate's centre enters by.
    let axis = (0..3)
        .filter(|&i| d[i].abs() > 1e-12)
        .min_by(|&a, &b| (half[a] / d[a].abs()).total_cmp(&(half[b] / d[b].abs())))
        .ok_or("no direction")?;
    let mut entry = Vector::ZERO;
    entry[axis] = -d[axis].signum();
    // Start half a cell clear of the plate along -d.
    let clear = |s: Real| -> Real {
        let c = -s * d;
        match shot.projectile {
            Projectile::Sphere => box_distance(c, half) - r,
            Projectile::Cube => box_distance(c, half + Vector::splat(r)).max(
                // An axis-aligned cube clears the box when one axis separates them.
                (0..3)
                    .map(|i| c[i].abs() - half[i] - r)
                    .fold(Real::NEG_INFINITY, Real::max),
            ),
        }
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if clear(mid) < 0.5 * L {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let start = -hi * d;

    let config = SimConfig {
        gravity: Vector::ZERO,
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(Scene::new(Dim::Three), config)?;
    let solid = match shot.projectile {
        Projectile::Sphere => Solid::from_shell(Sphere::new(start, r)?),
        Projectile::Cube => Solid::from_shell(PolyMesh::cube(start, r)?),
    };
    let proj = sim.add_body(
        &Body::builder(&solid, &material(shot.stuff, "projectile")?)
            .cell_size(L)
            .velocity(shot.speed * d),
    )?;
    let plate: Option<BodyHandle> = match shot.target {
        Target::Body => Some(
            sim.add_body(
                &Body::builder(
                    &Solid::from_shell(PolyMesh::cuboid(Vector::ZERO, half)?),
                    &material(shot.stuff, "plate")?,
                )
                .cell_size(L),
            )?,
        ),
        Target::Obstacle => {
            sim.add_obstacle(Obstacle::Cuboid {
                centre: Vector::ZERO,
                half_extents: half,
                rotation: DQuat::IDENTITY,
            })?;
            None
        }
    };
    let e0 = sim.energy().total();
    // A free projectile clears the plate in `span / speed`. A rebound ends the run sooner,
    // once the projectile has left the contact, moves away, its centre of mass is back
    // outside the face it entered by and no particle of it is inside the plate; one that the
    // plate slowed gets up to four times as long to get there. (Judged as soon as the contact
    // ended, a deformed projectile still had its centre inside that plane, and a plate whose
    // crushed edge stays tangled has patches facing inwards next to it: rebounds counted as
    // pass-throughs.)
    let span = 2.0 * (half.length() + r) + hi;
    let end = 4.0 * span / shot.speed;
    let (mut penetration, mut touched, mut quiet): (Real, bool, u64) = (0.0, false, 0);
    while sim.time() < end {
        let report = sim.step()?;
        penetration = penetration.max(deepest(&sim, proj, plate, half)? / L);
        let body = sim.scene().get(proj).ok_or("projectile")?;
        let contact = report.contact_force > 0.0 || report.obstacle_force > 0.0;
        let away =
            (body.momentum() / body.total_mass() - plate_velocity(&sim, plate)?).dot(entry) > 0.0;
        let out = (body.centre_of_mass() - plate_centre(&sim, plate)?).dot(entry) >= half[axis];
        for e in sim.drain_events() {
            if matches!(e, Event::ContactBegan { .. }) {
                touched = true;
            }
        }
        quiet = if contact { 0 } else { quiet + 1 };
        if touched && quiet > 50 && away && out && deepest(&sim, proj, plate, half)? <= L {
            break;
        }
    }
    let centre = plate_centre(&sim, plate)?;
    let body = sim.scene().get(proj).ok_or("projectile")?;
    let outside = (body.centre_of_mass() - centre).dot(entry) >= half[axis];
    let inside = deepest(&sim, proj, plate, half)? > L;
    Ok(ShotOutcome {
        passed_through: !outside || inside,
        outside,
        penetration,
        energy_ratio: sim.energy().total() / e0,
        sideways: {
            let v = body.momentum() / body.total_mass();
            // Across the plane of incidence (y): zero by the set-up's mirror symmetry.
            v.y / shot.speed
        },
        sideways_x: (body.momentum() / body.total_mass()).x / shot.speed,
        steps: sim.steps(),
    })
}

/// The plate's centre of mass (the origin for an obstacle).
fn plate_centre(sim: &Simulation, plate: Option<BodyHandle>) -> Fallible<Vector> {
    Ok(match plate {
        Some(h) => sim.scene().get(h).ok_or("plate")?.centre_of_mass(),
        None => Vector::ZERO,
    })
}

/// The largest depth of a projectile particle inside the plate (m): against an obstacle its
/// distance to the nearest face; against a body plate, for particles near the plate's box, its
/// depth below the nearest face of the plate's reference box, read through the plate cell that
/// holds it and carried to the current frame by that cell ([`current_depth`]: the plate's own
/// dent, and a crushed edge whose patches face inwards, are not penetration). Either is at most half the plate's thickness (deeper, the
/// nearest face is the far one): a particle past the middle is caught by the pass-through
/// test instead.
fn deepest(
    sim: &Simulation,
    proj: BodyHandle,
    plate: Option<BodyHandle>,
    half: Vector,
) -> Fallible<Real> {
    let body = sim.scene().get(proj).ok_or("projectile")?;
    let centre = plate_centre(sim, plate)?;
    let near = body
        .particles
        .position
        .iter()
        .filter(|x| box_distance(**x - centre, half) < 2.0 * L);
    let Some(h) = plate else {
        return Ok(near
            .map(|x| -box_distance(*x - centre, half))
            .fold(0.0, Real::max));
    };
    let p = sim.scene().get(h).ok_or("plate")?;
    // The plate's particles hashed by current position in cells of l: a projectile particle
    // inside the plate lies in a cell whose corners are within √3·l of it.
    let key = |x: Vector| (x / L).floor().as_i64vec3();
    let mut grid: std::collections::HashMap<glam::I64Vec3, Vec<u32>> = Default::default();
    for (i, q) in p.particles.position.iter().enumerate() {
        grid.entry(key(*q)).or_default().push(i as u32);
    }
    let locator = CellLocator::new(p);
    let mut candidates: Vec<(Real, u32)> = Vec::new();
    let mut worst: Real = 0.0;
    for x in near {
        let k = key(*x);
        candidates.clear();
        for dz in -2..=2 {
            for dy in -2..=2 {
                for dx in -2..=2 {
                    let Some(list) = grid.get(&(k + glam::I64Vec3::new(dx, dy, dz))) else {
                        continue;
                    };
                    for &i in list {
                        let d2 = (p.particles.position[i as usize] - *x).length_squared();
                        if d2 <= 3.0 * L * L * (1.0 + 1e-9) {
                            candidates.push((d2, i));
                        }
                    }
                }
            }
        }
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        if let Some(at) = candidates
            .iter()
            .find_map(|&(_, i)| locator.locate_near(p, i, *x))
        {
            worst = worst.max(current_depth(&at, half));
        }
    }
    Ok(worst)
}

/// The depth of a located point inside the plate, in the current frame (m): its reference
/// point's depth `d` below the nearest face of the box the plate was cut from (centred at the
/// origin), carried to the current frame through the cell that holds it. That cell maps the
/// face's plane, normal `n`, to a plane at distance `d / |l·J⁻ᵀ·n|` (J = ∂x/∂ξ, ξ in cells): a
/// cell crushed to half its size along `n` halves the depth. Zero outside the box.
fn current_depth(at: &CellPoint, half: Vector) -> Real {
    let (mut d, mut axis) = (Real::INFINITY, 0);
    for a in 0..3 {
        let to_face = half[a] - at.reference[a].abs();
        if to_face < d {
            (d, axis) = (to_face, a);
        }
    }
    if d <= 0.0 {
        return 0.0;
    }
    let mut n = Vector::ZERO;
    n[axis] = at.reference[axis].signum();
    d / (L * (at.inverse_transpose * n)).length()
}

/// The plate's centre-of-mass velocity (zero for an obstacle).
fn plate_velocity(sim: &Simulation, plate: Option<BodyHandle>) -> Fallible<Vector> {
    Ok(match plate {
        Some(h) => {
            let p = sim.scene().get(h).ok_or("plate")?;
            p.momentum() / p.total_mass()
        }
        None => Vector::ZERO,
    })
}

/// The sweep of the runner: every projectile and target, rubber at speeds 1 … 100 m/s, angles
/// 0 … 90° and thicknesses 2 … 6 cells, and steel at 1 … 100 m/s, 0 … 90°, into plates 2 and
/// 6 cells thick ([`Size::Fast`]: rubber at 50 m/s into a 3-cell plate, face-on and edge-on,
/// and steel at 100 m/s edge-on into it).
#[must_use]
pub fn sweep(size: Size) -> Vec<Shot> {
    type Grid<'a> = (Stuff, &'a [Real], &'a [Real], &'a [usize]);
    let grids: &[Grid<'_>] = match size {
        Size::Fast => &[
            (Stuff::Rubber, &[50.0], &[0.0, 90.0], &[3]),
            (Stuff::Steel, &[100.0], &[90.0], &[3]),
        ],
        Size::Full => &[
            (
                Stuff::Rubber,
                &[1.0, 10.0, 30.0, 100.0],
                &[0.0, 45.0, 90.0],
                &[2, 4, 6],
            ),
            (
                Stuff::Steel,
                &[1.0, 10.0, 100.0],
                &[0.0, 45.0, 90.0],
                &[2, 6],
            ),
        ],
    };
    let mut shots = Vec::new();
    for &(stuff, speeds, angles, thicknesses) in grids {
        for projectile in [Projectile::Sphere, Projectile::Cube] {
            for target in [Target::Body, Target::Obstacle] {
                for &speed in speeds {
                    for &angle in angles {
                        for &thickness in thicknesses {
                            shots.push(Shot {
                                projectile,
                                target,
                                stuff,
                                speed,
                                angle,
                                thickness,
                            });
                        }
                    }
                }
            }
        }
    }
    shots
}

/// The runner's cases: `tunnel-sweep` and `tunnel-penetration`.
#[must_use]
pub fn cases(size: Size) -> Vec<CaseResult> {
    let shots = sweep(size);
    let (mut through, mut worst, mut worst_at, mut failed) = (Vec::new(), 0.0, None, Vec::new());
    for shot in &shots {
        match fire(shot) {
            Ok(o) => {
                if o.passed_through {
                    through.push(format!(
                        "{:?} {:?} {:?} {} m/s {}° T = {}",
                        shot.stuff,
                        shot.projectile,
                        shot.target,
                        shot.speed,
                        shot.angle,
                        shot.thickness
                    ));
                }
                if o.penetration > worst {
                    (worst, worst_at) = (o.penetration, Some(*shot));
                }
            }
            Err(e) => failed.push(format!("{shot:?}: {e}")),
        }
    }
    // A shot the simulation stopped (its watchdog: an energy gain) did not show that it ends
    // on the right side: it counts against the sweep too.
    let count = (through.len() + failed.len()) as Real;
    vec![
        CaseResult::new("tunnel-sweep", Mode::Modern, count, 0.0, Check::AtMost).with_note(
            format!(
                "{} shots (sphere and cube, body and obstacle plates, rubber and steel); passed \
                 through: {through:?}; stopped by an error: {failed:?}",
                shots.len()
            ),
        ),
        CaseResult::new(
            "tunnel-penetration",
            Mode::Modern,
            worst,
            PENETRATION_LIMIT,
            Check::AtMost,
        )
        .with_note(format!("largest penetration in cells, at {worst_at:?}")),
    ]
}

/// The largest penetration allowed, in cells (docs/contact.md, "Pass-through"): one cell, the
/// lattice's resolution. A stable contact overlaps by a fraction of a cell (0.21 cells at the
/// peak of VALIDATION.md §1.2's impact), and a particle more than a cell behind the other
/// surface has passed the cells its own surface patches are tied to.
pub const PENETRATION_LIMIT: Real = 1.0;
