//! No sequence of public calls makes a step panic or run non-physical input: bodies are
//! edited through `scene_mut` in every way the public fields allow (arrays popped and pushed,
//! spring ends out of range, zero / negative / NaN masses, NaN velocities, sites, patches,
//! bodies removed and inserted, springs edited with and without rebuilding the table), and
//! every step after an edit returns `Ok` or a typed error — never a panic. An edit that
//! breaks an invariant is refused with `SimError::InvalidBody` naming the body and the field.

use acme_collide::Obstacle;
use acme_core::statics::block_grid;
use acme_core::{Body, BodyHandle, LatticeOptions, Material, Mode, ParticleClass, Scene};
use acme_shape::{Dim, RasterOptions, Solid, Sphere, Vector};
use acme_sim::{BodyItem, SimConfig, SimError, Simulation};
use proptest::prelude::*;

fn material() -> Material {
    Material::builder("m")
        .density(1000.0)
        .young_modulus(1e6)
        .restitution(0.7)
        .fracture(acme_core::FractureThreshold::Strain(0.05))
        .build()
        .unwrap()
}

/// A small body of the mode: a ball with its surface (modern) or a block (classic), at `x`.
fn body(mode: Mode, dim: Dim, x: f64) -> Body {
    match (mode, dim) {
        (Mode::Modern, Dim::Three) => {
            let solid = Solid::from_shell(Sphere::new(Vector::new(x, 0.0, 0.0), 0.02).unwrap());
            Body::from_solid(
                &solid,
                &RasterOptions {
                    cells: 4,
                    ..Default::default()
                },
                &material(),
                &LatticeOptions::modern(),
            )
            .unwrap()
        }
        _ => {
            let cells = if dim == Dim::Two {
                [3, 3, 1]
            } else {
                [3, 2, 2]
            };
            let mut b = Body::from_grid(
                &block_grid(dim, cells, 0.01),
                &material(),
                &LatticeOptions::for_mode(mode),
            )
            .unwrap();
            for p in &mut b.particles.position {
                p.x += x;
            }
            b
        }
    }
}

/// A value for a float field: ordinary, extreme or not a number.
fn float() -> impl Strategy<Value = f64> {
    prop_oneof![
        -2.0..2.0f64,
        Just(0.0),
        Just(-1.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-f64::INFINITY),
        Just(1e300),
        Just(1e-300),
        Just(5.0),
    ]
}

fn vector() -> impl Strategy<Value = Vector> {
    (float(), float(), float()).prop_map(|(x, y, z)| Vector::new(x, y, z))
}

/// An index: small ones hit real particles and springs, large ones do not.
fn index() -> impl Strategy<Value = u32> {
    prop_oneof![0..40u32, Just(u32::MAX), 1000..2000u32]
}

/// One edit through the public fields.
#[derive(Clone, Debug)]
enum Edit {
    PopPosition(usize),
    PushVelocity(usize, Vector),
    PopMass(usize),
    PushSite(usize),
    PopClass(usize),
    SetPosition(usize, u32, Vector),
    SetVelocity(usize, u32, Vector),
    SetMass(usize, u32, f64),
    SetSite(usize, u32, [i32; 3]),
    SetSpringEnd(usize, u32, usize, u32),
    SetSpringEndAndRebuild(usize, u32, usize, u32),
    SetRestLength(usize, u32, f64),
    SetStiffness(usize, u32, f64),
    PopRestLength(usize),
    PushSpring(usize, u32, u32),
    RemoveSprings(usize, Vec<u32>),
    SetCorner(usize, u32, usize, u32),
    SetWeight(usize, u32, f64),
    PopPatchWeights(usize),
    SetCellSize(usize, f64),
    SetClass(usize, u32, bool),
    Remove(usize),
    Insert(Dim, f64),
    InsertUnchecked(Dim, f64),
    SetSceneDim(Dim),
    SetExtents(Vector, Vector),
    Nothing,
}

fn dim() -> impl Strategy<Value = Dim> {
    prop_oneof![Just(Dim::Three), Just(Dim::Two)]
}

fn edit() -> impl Strategy<Value = Edit> {
    let b = 0..4usize;
    prop_oneof![
        b.clone().prop_map(Edit::PopPosition),
        (b.clone(), vector()).prop_map(|(b, v)| Edit::PushVelocity(b, v)),
        b.clone().prop_map(Edit::PopMass),
        b.clone().prop_map(Edit::PushSite),
        b.clone().prop_map(Edit::PopClass),
        (b.clone(), index(), vector()).prop_map(|(b, i, v)| Edit::SetPosition(b, i, v)),
        (b.clone(), index(), vector()).prop_map(|(b, i, v)| Edit::SetVelocity(b, i, v)),
        (b.clone(), index(), float()).prop_map(|(b, i, m)| Edit::SetMass(b, i, m)),
        (
            b.clone(),
            index(),
            prop_oneof![
                Just([0, 0, 0]),
                Just([i32::MAX, 0, 0]),
                Just([i32::MIN, 5, 0]),
                Just([7, -3, 2]),
            ]
        )
            .prop_map(|(b, i, s)| Edit::SetSite(b, i, s)),
        (b.clone(), index(), 0..2usize, index())
            .prop_map(|(b, s, e, p)| Edit::SetSpringEnd(b, s, e, p)),
        (b.clone(), index(), 0..2usize, index())
            .prop_map(|(b, s, e, p)| Edit::SetSpringEndAndRebuild(b, s, e, p)),
        (b.clone(), index(), float()).prop_map(|(b, s, v)| Edit::SetRestLength(b, s, v)),
        (b.clone(), index(), float()).prop_map(|(b, s, v)| Edit::SetStiffness(b, s, v)),
        b.clone().prop_map(Edit::PopRestLength),
        (b.clone(), index(), index()).prop_map(|(b, p, q)| Edit::PushSpring(b, p, q)),
        (b.clone(), prop::collection::vec(index(), 0..6))
            .prop_map(|(b, s)| Edit::RemoveSprings(b, s)),
        (b.clone(), index(), 0..8usize, index())
            .prop_map(|(b, k, c, p)| Edit::SetCorner(b, k, c, p)),
        (b.clone(), index(), float()).prop_map(|(b, k, w)| Edit::SetWeight(b, k, w)),
        b.clone().prop_map(Edit::PopPatchWeights),
        (b.clone(), float()).prop_map(|(b, l)| Edit::SetCellSize(b, l)),
        (b.clone(), index(), any::<bool>()).prop_map(|(b, i, c)| Edit::SetClass(b, i, c)),
        b.clone().prop_map(Edit::Remove),
        (dim(), -0.1..0.1f64).prop_map(|(d, x)| Edit::Insert(d, x)),
        (dim(), -0.1..0.1f64).prop_map(|(d, x)| Edit::InsertUnchecked(d, x)),
        dim().prop_map(Edit::SetSceneDim),
        (vector(), vector()).prop_map(|(a, b)| Edit::SetExtents(a, b)),
        Just(Edit::Nothing),
    ]
}

fn at<T>(v: &mut [T], i: u32) -> Option<&mut T> {
    v.get_mut(i as usize)
}

/// Applies `edit` to the scene of `sim` through its public fields.
fn apply(sim: &mut Simulation, edit: &Edit, mode: Mode) {
    let handles: Vec<BodyHandle> = sim.scene().bodies().handles();
    let valid = sim.validate().is_ok();
    let pick = |b: usize| handles.get(b % handles.len().max(1)).copied();
    let scene = sim.scene_mut();
    fn body_of(scene: &mut Scene, h: Option<BodyHandle>) -> Option<&mut Body> {
        h.and_then(|h| scene.get_mut(h))
    }
    match edit.clone() {
        Edit::PopPosition(b) => {
            if let Some(x) = body_of(scene, pick(b)) {
                x.particles.position.pop();
            }
        }
        Edit::PushVelocity(b, v) => {
            if let Some(x) = body_of(scene, pick(b)) {
                x.particles.velocity.push(v);
            }
        }
        Edit::PopMass(b) => {
            if let Some(x) = body_of(scene, pick(b)) {
                x.particles.mass.pop();
            }
        }
        Edit::PushSite(b) => {
            if let Some(x) = body_of(scene, pick(b)) {
                x.particles.site.push([0, 0, 0]);
            }
        }
        Edit::PopClass(b) => {
            if let Some(x) = body_of(scene, pick(b)) {
                x.particles.class.pop();
            }
        }
        Edit::SetPosition(b, i, v) => {
            if let Some(x) = body_of(scene, pick(b)).and_then(|x| at(&mut x.particles.position, i))
            {
                *x = v;
            }
        }
        Edit::SetVelocity(b, i, v) => {
            if let Some(x) = body_of(scene, pick(b)).and_then(|x| at(&mut x.particles.velocity, i))
            {
                *x = v;
            }
        }
        Edit::SetMass(b, i, m) => {
            if let Some(x) = body_of(scene, pick(b)).and_then(|x| at(&mut x.particles.mass, i)) {
                *x = m;
            }
        }
        Edit::SetSite(b, i, s) => {
            if let Some(x) = body_of(scene, pick(b)).and_then(|x| at(&mut x.particles.site, i)) {
                *x = s;
            }
        }
        Edit::SetSpringEnd(b, s, e, p) => {
            if let Some(x) = body_of(scene, pick(b)).and_then(|x| at(&mut x.springs.ends, s)) {
                x[e] = p;
            }
        }
        Edit::SetSpringEndAndRebuild(b, s, e, p) => {
            if let Some(x) = body_of(scene, pick(b)) {
                let n = x.particle_count() as u32;
                if let Some(end) = at(&mut x.springs.ends, s) {
                    end[e] = p % n.max(1);
                }
                // Rebuilding refuses ends out of range (the table is then kept).
                let _ = x.rebuild_spring_table();
            }
        }
        Edit::SetRestLength(b, s, v) => {
            if let Some(x) = body_of(scene, pick(b)).and_then(|x| at(&mut x.springs.rest_length, s))
            {
                *x = v;
            }
        }
        Edit::SetStiffness(b, s, v) => {
            if let Some(x) = body_of(scene, pick(b)).and_then(|x| at(&mut x.springs.stiffness, s)) {
                *x = v;
            }
        }
        Edit::PopRestLength(b) => {
            if let Some(x) = body_of(scene, pick(b)) {
                x.springs.rest_length.pop();
            }
        }
        Edit::PushSpring(b, p, q) => {
            if let Some(x) = body_of(scene, pick(b)) {
                x.springs.ends.push([p, q]);
                x.springs.rest_length.push(x.cell_size);
                x.springs.stiffness.push(1e4);
                if !x.springs.damage.is_empty() {
                    x.springs.damage.push(0.0);
                }
            }
        }
        Edit::RemoveSprings(b, s) => {
            // Through the body's own methods (a typed error for a bad index), which index
            // by the spring ends and the table (acme-core): only on a body that is valid.
            if valid && let Some(x) = body_of(scene, pick(b)) {
                let _ = x.remove_springs(&s);
                x.reclassify_exposed();
            }
        }
        Edit::SetCorner(b, k, c, p) => {
            if let Some(x) = body_of(scene, pick(b)).and_then(|x| at(&mut x.surface.corners, k)) {
                x[c] = p;
            }
        }
        Edit::SetWeight(b, k, w) => {
            if let Some(x) = body_of(scene, pick(b)).and_then(|x| at(&mut x.surface.weights, k)) {
                x[0] = w;
            }
        }
        Edit::PopPatchWeights(b) => {
            if let Some(x) = body_of(scene, pick(b)) {
                x.surface.weights.pop();
            }
        }
        Edit::SetCellSize(b, l) => {
            if let Some(x) = body_of(scene, pick(b)) {
                x.cell_size = l;
            }
        }
        Edit::SetClass(b, i, c) => {
            if let Some(x) = body_of(scene, pick(b)).and_then(|x| at(&mut x.particles.class, i)) {
                *x = if c {
                    ParticleClass::Peripheral
                } else {
                    ParticleClass::Interior
                };
            }
        }
        Edit::Remove(b) => {
            if let Some(h) = pick(b) {
                scene.remove(h);
            }
        }
        Edit::Insert(d, x) => {
            // The checked insertion refuses a body of the other dimension.
            let _ = scene.insert(self::body(mode, d, x));
        }
        Edit::InsertUnchecked(d, x) => {
            // The only insertion is the checked one; a body of the other dimension can still
            // be made by editing one inside (SetDim).
            let _ = scene.insert(self::body(mode, d, x));
        }
        Edit::SetSceneDim(d) => {
            // A scene's dimension cannot change; a scene of the other dimension can replace it.
            if d != scene.dim() {
                *scene = Scene::new(d);
            }
        }
        Edit::SetExtents(a, b) => {
            let _ = scene.set_extents(Some((a, b)));
        }
        Edit::Nothing => {}
    }
}

/// Steps after an edit: every result is `Ok` or a typed error, and the queries answer.
fn steps(sim: &mut Simulation, n: usize) -> Result<(), TestCaseError> {
    for _ in 0..n {
        let validated = sim.validate();
        match sim.step() {
            Ok(_) => prop_assert!(validated.is_ok(), "a step ran on {validated:?}"),
            Err(e) => {
                if let Err(v) = &validated {
                    // An invalid scene is refused before anything runs, with that error.
                    prop_assert_eq!(e.to_string(), v.to_string());
                }
                if let SimError::InvalidBody {
                    handle, item, body, ..
                } = &e
                {
                    let named = sim.scene().get(*handle).map(|b| b.name.as_str());
                    prop_assert_eq!(named, Some(body.as_str()));
                    let n = sim.scene().get(*handle).map_or(0, |b| b.particle_count());
                    if let BodyItem::Particle(i) = item {
                        prop_assert!(*i < n);
                    }
                }
                break;
            }
        }
    }
    let _ = sim.energy();
    let _ = sim.stability_bound();
    let _ = sim.contact_forces();
    let _ = sim.drain_events();
    Ok(())
}

fn simulation(mode: Mode) -> Simulation {
    let mut scene =
        Scene::with_extents(Dim::Three, (Vector::splat(-0.2), Vector::splat(0.2))).unwrap();
    let mut a = body(mode, Dim::Three, -0.021);
    a.set_velocity(Vector::new(2.0, 0.0, 0.0), Vector::new(0.0, 0.0, 20.0))
        .unwrap();
    scene.insert(a).unwrap();
    scene.insert(body(mode, Dim::Three, 0.021)).unwrap();
    let mut sim = Simulation::new(scene, SimConfig::for_mode(mode)).unwrap();
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::new(0.0, 0.0, -0.03),
        normal: Vector::Z,
    })
    .unwrap();
    sim
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn edited_scenes_step_or_fail_with_a_typed_error(
        modern in any::<bool>(),
        edits in prop::collection::vec(edit(), 1..8),
    ) {
        let mode = if modern { Mode::Modern } else { Mode::Classic };
        let mut sim = simulation(mode);
        steps(&mut sim, 2)?;
        for e in &edits {
            apply(&mut sim, e, mode);
            steps(&mut sim, 3)?;
        }
    }

    #[test]
    fn bodies_edited_before_the_start_are_refused_or_run(
        modern in any::<bool>(),
        edits in prop::collection::vec(edit(), 1..4),
    ) {
        // Edits made before `Simulation::new` are checked there.
        let mode = if modern { Mode::Modern } else { Mode::Classic };
        let mut sim = simulation(mode);
        for e in &edits {
            apply(&mut sim, e, mode);
        }
        let scene = sim.scene().clone();
        match Simulation::new(scene, SimConfig::for_mode(mode)) {
            Ok(mut fresh) => steps(&mut fresh, 3)?,
            Err(e) => prop_assert!(
                matches!(
                    e,
                    SimError::InvalidBody { .. }
                        | SimError::InvalidParameter { .. }
                        | SimError::ModeMismatch { .. }
                        | SimError::MissingSurface { .. }
                        | SimError::Collide(_)
                ),
                "{e}"
            ),
        }
    }
}

#[test]
fn an_edit_that_breaks_an_invariant_is_named() {
    let mut sim = simulation(Mode::Modern);
    sim.step().unwrap();
    let h = sim.scene().bodies().handles()[1];
    let mass = &mut sim.scene_mut().get_mut(h).unwrap().particles.mass;
    let good = mass[3];
    mass[3] = -good;
    assert!(sim.energy().total().is_nan());
    assert!(sim.stability_bound().is_nan());
    let e = sim.step().unwrap_err();
    match &e {
        SimError::InvalidBody {
            body,
            handle,
            item,
            field,
            ..
        } => {
            assert_eq!((body.as_str(), *handle), ("m", h));
            assert_eq!((*item, *field), (BodyItem::Particle(3), "particles.mass"));
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("particle 3"), "{e}");
    // Undone, the run goes on.
    sim.scene_mut().get_mut(h).unwrap().particles.mass[3] = good;
    assert!(sim.energy().total().is_finite());
    sim.step().unwrap();

    let springs = &mut sim.scene_mut().get_mut(h).unwrap().springs;
    springs.ends[5] = [0, 9999];
    match sim.step().unwrap_err() {
        SimError::InvalidBody { item, field, .. } => {
            assert_eq!((item, field), (BodyItem::Spring(5), "springs.ends"));
        }
        other => panic!("{other}"),
    }
}

#[test]
fn classic_particles_outside_the_extents_still_collide() {
    // Classic mode sorts particles outside the scene extents into the border voxels: two
    // blocks that meet outside the box collide as inside it.
    let block = |x: f64| {
        let m = Material::builder("block")
            .density(1000.0)
            .young_modulus(1e6)
            .build()
            .unwrap();
        let grid = block_grid(Dim::Three, [3, 2, 2], 0.01);
        let mut b = Body::from_grid(&grid, &m, &LatticeOptions::classic()).unwrap();
        for p in &mut b.particles.position {
            p.x += x;
        }
        b
    };
    let run = |offset: f64| {
        let mut scene =
            Scene::with_extents(Dim::Three, (Vector::splat(-0.05), Vector::splat(0.05))).unwrap();
        let mut a = block(offset - 0.031);
        a.set_velocity(Vector::new(1.0, 0.0, 0.0), Vector::ZERO)
            .unwrap();
        scene.insert(a).unwrap();
        scene.insert(block(offset)).unwrap();
        // The thesis's contact and affected front, stepped with velocity Verlet.
        let config = SimConfig {
            integrator: acme_sim::Integrator::VelocityVerlet,
            timestep: SimConfig::modern().timestep,
            ..SimConfig::classic()
        };
        let mut sim = Simulation::new(scene, config).unwrap();
        let mut force: f64 = 0.0;
        for _ in 0..300 {
            force = force.max(sim.step().unwrap().contact_force);
        }
        force
    };
    let inside = run(0.0);
    assert!(inside > 0.0);
    // The same motion, 1 m away: only the round-off of the positions differs.
    let outside = run(1.0);
    assert!(
        (outside / inside - 1.0).abs() < 1e-9,
        "a meeting 1 m outside the box: {outside} N against {inside} N"
    );
}
