//! Edits between steps keep the simulation consistent: an edit of one body leaves the others'
//! motion alone, a deleted body's contacts end with events, an added body collides.

use acme_core::BodyHandle;
use acme_scene::{Edit, Run, SceneError, SceneFile, Setup};
use acme_shape::Vector;
use acme_sim::{Event, Partner, Simulation};

use crate::scene;

/// Discs `a` and `b` closing at 2 m/s, `c` at rest far above them (2D, 7 cells across).
const DISCS: &str = "        (name: \"a\", material: \"rubber\", shape: Circle(centre: (-0.0106, 0), radius: 0.01), resolution: Cells(7), velocity: (1, 0, 0)),
        (name: \"b\", material: \"rubber\", shape: Circle(centre: (0.0106, 0), radius: 0.01), resolution: Cells(7), velocity: (-1, 0, 0)),
        (name: \"c\", material: \"rubber\", shape: Circle(centre: (0, 0.1), radius: 0.01), resolution: Cells(7)),";

fn setup(rest: &str, end: f64) -> Setup {
    SceneFile::from_str(&scene(DISCS, rest, end), "edits.ron")
        .and_then(|f| f.build())
        .unwrap_or_else(|e| panic!("{e}"))
}

fn handle(s: &Setup, name: &str) -> BodyHandle {
    s.names.body(name).unwrap()
}

fn momentum(sim: &Simulation, bodies: &[BodyHandle]) -> Vector {
    bodies
        .iter()
        .map(|h| sim.scene().get(*h).unwrap().momentum())
        .sum()
}

/// Steps until `a` and `b` touch; returns the steps' events.
fn step_into_contact(sim: &mut Simulation) -> Vec<Event> {
    for _ in 0..20_000 {
        sim.step().unwrap();
        let events = sim.drain_events();
        if events
            .iter()
            .any(|e| matches!(e, Event::ContactBegan { .. }))
        {
            return events;
        }
    }
    panic!("no contact in 20 000 steps");
}

#[test]
fn moving_and_setting_a_body_moving_leave_the_others_alone() {
    let mut s = setup("", 1.0);
    let (a, b, c) = (handle(&s, "a"), handle(&s, "b"), handle(&s, "c"));
    step_into_contact(&mut s.simulation);
    let before = momentum(&s.simulation, &[a, b]);
    let c0 = s.simulation.scene().get(c).unwrap().centre_of_mass();
    for edit in [
        Edit::MoveBy {
            body: "c".into(),
            by: Vector::new(0.0, 0.02, 0.0),
        },
        Edit::SetVelocity {
            body: "c".into(),
            velocity: Vector::new(0.0, 3.0, 0.0),
            spin: Vector::ZERO,
        },
    ] {
        edit.apply(&mut s.simulation, &mut s.names).unwrap();
    }
    let body_c = s.simulation.scene().get(c).unwrap();
    assert!((body_c.centre_of_mass() - c0 - Vector::new(0.0, 0.02, 0.0)).length() < 1e-15);
    assert!((body_c.momentum() - 3.0 * body_c.total_mass() * Vector::Y).length() < 1e-12);
    // The pair in contact goes on exchanging momentum, their sum untouched by the edits.
    for _ in 0..200 {
        s.simulation.step().unwrap();
        let now = momentum(&s.simulation, &[a, b]);
        assert!(
            (now - before).length() < 1e-12 * before.length().max(1e-3),
            "{now} {before}"
        );
    }
    let c1 = s.simulation.scene().get(c).unwrap();
    assert!(c1.momentum().y > 0.99 * 3.0 * c1.total_mass());
    // MoveTo puts the centre of mass where asked.
    let target = Vector::new(0.5, 0.5, 0.0);
    Edit::MoveTo {
        body: "c".into(),
        centre: target,
    }
    .apply(&mut s.simulation, &mut s.names)
    .unwrap();
    let at = s.simulation.scene().get(c).unwrap().centre_of_mass();
    assert!((at - target).length() < 1e-12, "{at}");
    s.simulation.step().unwrap();
    assert!(s.simulation.energy().total().is_finite());
}

#[test]
fn a_deleted_body_s_contact_ends_with_an_event_and_its_partner_flies_on() {
    let mut s = setup("", 1.0);
    let (a, b) = (handle(&s, "a"), handle(&s, "b"));
    let began = step_into_contact(&mut s.simulation);
    assert!(began.iter().any(|e| matches!(e,
        Event::ContactBegan { body, partner: Partner::Body(p), .. } if (*body, *p) == (a, b))));
    Edit::Delete { body: "b".into() }
        .apply(&mut s.simulation, &mut s.names)
        .unwrap();
    assert!(!s.simulation.scene().contains(b));
    s.simulation.step().unwrap();
    let events = s.simulation.drain_events();
    assert!(
        events.iter().any(|e| matches!(e,
            Event::ContactEnded { body, partner: Partner::Body(p), .. } if (*body, *p) == (a, b))),
        "{events:?}"
    );
    // Alone, a keeps its momentum.
    let p = momentum(&s.simulation, &[a]);
    for _ in 0..100 {
        s.simulation.step().unwrap();
    }
    assert!((momentum(&s.simulation, &[a]) - p).length() < 1e-12);
    // The name is gone with the body.
    let err = Edit::Delete { body: "b".into() }
        .apply(&mut s.simulation, &mut s.names)
        .unwrap_err();
    assert!(err.to_string().contains("no body is named `b`"), "{err}");
}

#[test]
fn a_body_added_by_a_scene_edit_collides_and_a_late_edit_of_a_gone_body_is_an_error() {
    let rest = "    edits: [
        (time: 1e-4, action: AddBody(body: (name: \"d\", material: \"rubber\",
            shape: Circle(centre: (0, 0.077), radius: 0.01), resolution: Cells(7), velocity: (0, 5, 0)))),
        (time: 2e-4, action: SetVelocity(body: \"c\", velocity: (0, -1, 0))),
    ],";
    let s = setup(rest, 1.5e-3);
    let c = handle(&s, "c");
    let mut run = Run::new(s, None, false).unwrap();
    let mut touched = false;
    while !run.is_done() {
        run.step().unwrap();
        let Ok(d) = run.names().body("d") else {
            continue;
        };
        touched |= run.last_events().iter().any(|e| {
            matches!(e, Event::ContactBegan { body, partner: Partner::Body(p), .. }
                if (*body == c && *p == d) || (*body == d && *p == c))
        });
    }
    assert_eq!(run.pending_edits(), 0);
    assert!(touched, "the added disc never met c");
    assert_eq!(run.simulation().scene().len(), 4);
    // The scene's bodies and the added one carry the springs they were built with (no spring
    // broke: the counts are the springs they have), through a saved and restored run too.
    let restored = Run::restore(&run.save().unwrap(), None).unwrap();
    for r in [&run, &restored] {
        for (_, b) in r.simulation().scene().iter() {
            let have: Vec<u32> = (0..b.particle_count() as u32)
                .map(|i| b.spring_table.of(i).len() as u32)
                .collect();
            assert_eq!(b.particles.built_springs, have, "{}", b.name);
        }
    }

    // An edit whose body is gone by then stops the run with a typed error naming it.
    let rest = "    edits: [(time: 0, action: Delete(body: \"c\")), (time: 1e-5, action: MoveBy(body: \"c\", by: (0, 1, 0)))],";
    let mut run = Run::new(setup(rest, 1e-3), None, false).unwrap();
    let err = loop {
        if let Err(e) = run.step() {
            break e;
        }
    };
    match err {
        SceneError::Edit { path, reason, .. } => {
            assert_eq!(path, "edits[1]");
            assert!(reason.contains("`c`"), "{reason}");
        }
        e => panic!("expected an edit error, got {e}"),
    }
}

#[test]
fn obstacles_are_placed_above_or_below_the_bodies() {
    let text = scene(
        "        (material: \"rubber\", shape: Sphere(centre: (0, 0, 0), radius: 0.01), resolution: Cells(4)),",
        "    obstacles: [
        (shape: Box(centre: (5, 5, 5), half_extents: (0.02, 0.01, 0.02)), place: Above(axis: Y, gap: 0.002)),
        (shape: Ball(centre: (0, 0, 0), radius: 0.005), place: Below(axis: Y, gap: 0.001)),
        (shape: HalfSpace(point: (1, 2, 3), normal: (0, 0, -1)), place: Above(axis: Z, gap: 0)),
    ],",
        1e-3,
    );
    let s = SceneFile::from_str(&text, "place.ron")
        .and_then(|f| f.build())
        .unwrap_or_else(|e| panic!("{e}"));
    let body = s.simulation.scene().iter().next().unwrap().1;
    let ys = body.particles.position.iter().map(|p| p.y);
    let (low, high) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), y| {
        (l.min(y), h.max(y))
    });
    let zs = body.particles.position.iter().map(|p| p.z);
    let top_z = zs.fold(f64::NEG_INFINITY, f64::max);
    match s.simulation.obstacles() {
        [
            acme_collide::Obstacle::Cuboid { centre: c, .. },
            acme_collide::Obstacle::Ball { centre: b, .. },
            acme_collide::Obstacle::HalfSpace { point, .. },
        ] => {
            // The box's bottom face 2 mm above the highest particle, moved along y only.
            assert!((c.y - 0.01 - (high + 0.002)).abs() < 1e-15, "{c}");
            assert_eq!((c.x, c.z), (5.0, 5.0));
            // The ball's top 1 mm below the lowest particle.
            assert!((b.y + 0.005 - (low - 0.001)).abs() < 1e-15, "{b}");
            // The half-space's plane at the highest z, its point's x and y kept.
            assert_eq!(*point, Vector::new(1.0, 2.0, top_z));
        }
        other => panic!("{other:?}"),
    }
}
