//! `Setup::estimate_end`: when a run is expected to end, from the built scene, checked against
//! the runs and against Hertz.

use acme_scene::{ContactModel, EndBasis, Run, SceneError, SceneFile, Setup};
use acme_sim::analysis::{ElasticSphere, HertzReference};

use crate::scene;

fn build(text: &str) -> Result<Setup, SceneError> {
    SceneFile::from_str(text, "estimate.ron")?.build()
}

/// Two rubber spheres (R = 1 cm, 12 cells across), 0.4 mm apart, the left moving at `va` and
/// the right at `vb` along x (m/s).
fn spheres_moving(va: f64, vb: f64, rest: &str, end: f64) -> String {
    scene(
        &format!(
            "        (name: \"a\", material: \"rubber\", shape: Sphere(centre: (-0.0102, 0, 0), radius: 0.01),\n         \
             resolution: Cells(12), velocity: ({va}, 0, 0)),\n        \
             (name: \"b\", material: \"rubber\", shape: Sphere(centre: (0.0102, 0, 0), radius: 0.01),\n         \
             resolution: Cells(12), velocity: ({vb}, 0, 0)),"
        ),
        rest,
        end,
    )
}

/// The spheres closing at 2 m/s.
fn spheres(rest: &str, end: f64) -> String {
    spheres_moving(1.0, -1.0, rest, end)
}

/// Two discs (R = 1 cm, 8 cells across) closing at 2 m/s, 0.4 mm apart.
fn discs(rest: &str, end: f64) -> String {
    scene(
        "        (name: \"a\", material: \"rubber\", shape: Circle(centre: (-0.0102, 0), radius: 0.01),\n         \
         resolution: Cells(8), velocity: (1, 0, 0)),\n        \
         (name: \"b\", material: \"rubber\", shape: Circle(centre: (0.0102, 0), radius: 0.01),\n         \
         resolution: Cells(8), velocity: (-1, 0, 0)),",
        rest,
        end,
    )
}

/// Steps `setup` to its end; returns (when the contact ended, the time the run stopped).
fn run(setup: Setup) -> Result<(Option<f64>, f64), SceneError> {
    let mut run = Run::new(setup, None, false)?;
    let (mut touched, mut ended) = (false, None);
    while !run.is_done() {
        let r = run.step()?;
        if r.contact_force > 0.0 {
            (touched, ended) = (true, None);
        } else if touched && ended.is_none() {
            ended = Some(r.time);
        }
    }
    Ok((ended, run.simulation().time()))
}

#[test]
fn two_spheres_meet_when_the_gap_closes_and_part_after_hertz() -> Result<(), SceneError> {
    let delay = 2e-4;
    let setup = build(&spheres(
        &format!("    stop_after_contact: {delay:e},"),
        0.05,
    ))?;
    let e = setup.estimate_end();
    assert_eq!(e.basis, EndBasis::AfterContact, "{e}");
    let c = e.first_contact.expect("the spheres approach");
    assert_eq!((c.speed, e.pairs), (2.0, 1));
    // The gap between the embedded surfaces, 0.4 mm, over 2 m/s (the patches' centroids lie a
    // hair inside the sphere: the gap is a little wider).
    assert!((c.start - 2e-4).abs() < 0.05 * 2e-4, "{}", c.start);
    let ContactModel::HertzSpheres(h) = c.model else {
        panic!("two spheres: {:?}", c.model)
    };
    // Hertz for the spheres of the scene (the lattice's ν = 1/4), within the lattice's mass and
    // radius errors at 8 cells across.
    let sphere = ElasticSphere {
        radius: 0.01,
        young_modulus: 1e7,
        poisson: 0.25,
        density: 1100.0,
    };
    let exact = HertzReference::identical_spheres(&sphere, 2.0).unwrap();
    let off = h.contact_duration / exact.contact_duration - 1.0;
    assert!(off.abs() < 0.05, "{off}");
    assert_eq!(c.duration, h.contact_duration);
    assert_eq!(e.contact_end, Some(c.end()));
    assert_eq!(e.time, c.end() + delay);
    // The run: it stops after the contact, near the estimate (at 12 cells across; at 8 the
    // lattice's contact lasts 18 % longer than Hertz's).
    let (ended, stopped) = run(setup)?;
    let ended = ended.expect("the spheres parted");
    assert!(
        (ended / c.end() - 1.0).abs() < 0.15,
        "contact ended at {ended} s, estimated {} s",
        c.end()
    );
    assert!(
        (stopped / e.time - 1.0).abs() < 0.15,
        "{stopped} against {e}"
    );
    assert!(
        e.to_string().contains("Hertz's duration for two spheres"),
        "{e}"
    );
    Ok(())
}

#[test]
fn two_discs_follow_the_stated_2d_contact_spring() -> Result<(), SceneError> {
    let delay = 1e-4;
    let setup = build(&discs(&format!("    stop_after_contact: {delay:e},"), 5e-3))?;
    let e = setup.estimate_end();
    assert_eq!(e.basis, EndBasis::AfterContact, "{e}");
    let c = e.first_contact.unwrap();
    let ContactModel::LinearPlates {
        stiffness,
        effective_mass,
    } = c.model
    else {
        panic!("2D: {:?}", c.model)
    };
    // k = (π/4)·(E/2)·l with l = 2 cm / 8; m* = m/2.
    let l = 0.02 / 8.0;
    let k = std::f64::consts::PI / 4.0 * 0.5e7 * l;
    assert!(
        (stiffness / k - 1.0).abs() < 1e-12,
        "{stiffness} against {k}"
    );
    let body = setup.simulation.scene().iter().next().unwrap().1;
    assert_eq!(effective_mass, 0.5 * body.total_mass());
    let (ended, stopped) = run(setup)?;
    let ended = ended.expect("the discs parted");
    // A stated fallback, not Hertz: within a third of the run's contact.
    assert!(
        (ended / c.end() - 1.0).abs() < 0.35,
        "contact ended at {ended} s, estimated {} s",
        c.end()
    );
    assert!(stopped < 5e-3 && e.time < 5e-3);
    Ok(())
}

#[test]
fn the_scene_end_stands_and_says_why() -> Result<(), SceneError> {
    // No `stop_after_contact`: the end, with the contact still estimated.
    let e = build(&spheres("", 0.05))?.estimate_end();
    assert_eq!((e.basis, e.time), (EndBasis::NoStopAfterContact, 0.05));
    assert!(e.first_contact.is_some());
    // Gravity, obstacles and edits bend the straight paths: not estimated.
    for (rest, word) in [
        ("    config: (gravity: (0, -9.81, 0)),", "gravity"),
        (
            "    obstacles: [(shape: HalfSpace(point: (0, -0.02, 0), normal: (0, 1, 0)))],",
            "obstacles",
        ),
        (
            "    edits: [(time: 1e-4, action: Delete(body: \"b\"))],",
            "edits",
        ),
    ] {
        let e = build(&spheres(
            &format!("{rest}\n    stop_after_contact: 1e-4,"),
            0.05,
        ))?
        .estimate_end();
        assert!(matches!(e.basis, EndBasis::NotStraight(_)), "{e}");
        assert_eq!(e.time, 0.05);
        assert!(e.to_string().contains(word), "{e}");
    }
    // Bodies moving apart never touch: no contact ends.
    let apart = spheres_moving(-1.0, 1.0, "    stop_after_contact: 1e-4,", 0.05);
    let e = build(&apart)?.estimate_end();
    assert_eq!(
        (e.basis, e.time, e.pairs),
        (EndBasis::NoApproach, 0.05, 0),
        "{e}"
    );
    // A contact that outlasts the end.
    let e = build(&spheres("    stop_after_contact: 1e-4,", 3e-4))?.estimate_end();
    assert_eq!(
        (e.basis, e.time),
        (EndBasis::ContactOutlastsEnd, 3e-4),
        "{e}"
    );
    Ok(())
}

#[test]
fn a_cube_is_not_a_sphere() -> Result<(), SceneError> {
    let text = scene(
        "        (name: \"a\", material: \"rubber\", shape: Cube(centre: (-0.0102, 0, 0), half_extent: 0.01),\n         \
         resolution: Cells(6), velocity: (1, 0, 0)),\n        \
         (name: \"b\", material: \"rubber\", shape: Sphere(centre: (0.03, 0, 0), radius: 0.01),\n         \
         resolution: Cells(6)),",
        "    stop_after_contact: 1e-4,",
        0.05,
    );
    let e = build(&text)?.estimate_end();
    let c = e.first_contact.unwrap();
    assert!(
        matches!(c.model, ContactModel::HertzBoundingSpheres(_)),
        "{:?}",
        c.model
    );
    assert!(e.to_string().contains("rough"), "{e}");
    Ok(())
}

#[test]
fn end_after_an_edit_ends_sooner() -> Result<(), SceneError> {
    let lid = "AddObstacle(obstacle: (shape: HalfSpace(point: (0, 0, 0), normal: (0, -1, 0)), place: Above(axis: Y, gap: 0.001)))";
    // A timed edit: exactly its time plus `end_after`.
    let text = spheres(
        &format!(
            "    edits: [(name: \"lid\", time: 1e-3, action: {lid})],\n    end_after: (edit: \"lid\", time: 2e-3),"
        ),
        0.05,
    );
    let e = build(&text)?.estimate_end();
    assert_eq!(
        (e.basis, e.time),
        (EndBasis::AfterTimedEdit, 1e-3 + 2e-3),
        "{e}"
    );
    // A triggered one: at most its `latest` plus `end_after`.
    let text = spheres(
        &format!(
            "    edits: [(name: \"lid\", when: Settled(speed: 1e-3, latest: 0.01), action: {lid})],\n    end_after: (edit: \"lid\", time: 2e-3),"
        ),
        0.05,
    );
    let e = build(&text)?.estimate_end();
    assert_eq!(
        (e.basis, e.time),
        (EndBasis::AfterTriggeredEdit, 0.01 + 2e-3),
        "{e}"
    );
    assert!(e.to_string().contains("at most"), "{e}");
    // And the run ends there (the spheres never settle below 1 mm/s: the lid comes at 10 ms).
    let (_, stopped) = run(build(&text)?)?;
    assert!((0.012..0.0121).contains(&stopped), "{stopped}");
    Ok(())
}
