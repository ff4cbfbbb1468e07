//! Errors name the file, the line and column, the field path and what was expected.

use acme_scene::{SceneError, SceneFile};

use crate::scene;

fn parse_error(text: &str) -> (String, Option<(usize, usize)>, String, String) {
    match SceneFile::from_str(text, "bad.ron") {
        Err(SceneError::Parse { at, path, message }) => (at.file, at.position, path, message),
        other => panic!("expected a parse error, got {:?}", other.map(|_| ())),
    }
}

fn build_error(text: &str) -> SceneError {
    let file = SceneFile::from_str(text, "bad.ron").unwrap_or_else(|e| panic!("{e}"));
    match file.build() {
        Err(e) => e,
        Ok(_) => panic!("expected a build error"),
    }
}

const SPHERE: &str = "        (material: \"rubber\", shape: Sphere(centre: (0, 0, 0), radius: 0.01), resolution: Cells(4)),";

#[test]
fn an_unknown_field_is_refused_with_its_place_and_the_fields_expected() {
    let text = scene(
        "        (material: \"rubber\", shape: Sphere(centre: (0, 0, 0), radus: 0.01)),",
        "",
        1e-3,
    );
    let (file, at, path, message) = parse_error(&text);
    assert_eq!((file.as_str(), at), ("bad.ron", Some((4, 63))));
    assert_eq!(path, "bodies[0].shape.radus");
    assert!(
        message.contains("`radus`") && message.contains("`radius`"),
        "{message}"
    );
    // Every struct refuses them, the top level and the configuration too.
    for extra in ["    colour: 1,", "    config: (gravty: (0, 0, 0)),"] {
        let (_, _, path, message) = parse_error(&scene(SPHERE, extra, 1e-3));
        assert!(path == "colour" || path == "config.gravty", "{path}");
        assert!(message.contains("Unexpected field"), "{message}");
    }
}

#[test]
fn missing_fields_wrong_types_and_unknown_variants_say_what_was_expected() {
    let (_, at, path, message) = parse_error(&scene(
        "        (shape: Sphere(centre: (0, 0, 0), radius: 1)),",
        "",
        1.0,
    ));
    assert_eq!((at.map(|p| p.0), path.as_str()), (Some(4), "bodies[0]"));
    assert!(
        message.contains("missing field") && message.contains("`material`"),
        "{message}"
    );

    let (_, _, path, message) = parse_error(&scene(
        "        (material: \"rubber\", shape: Sphere(centre: (0, 0, 0), radius: \"big\")),",
        "",
        1.0,
    ));
    assert_eq!(path, "bodies[0].shape.radius");
    assert!(message.contains("Expected float"), "{message}");

    let (_, _, path, message) = parse_error(&scene(
        "        (material: \"rubber\", shape: Ball(centre: (0, 0, 0), radius: 1)),",
        "",
        1.0,
    ));
    assert_eq!(path, "bodies[0].shape");
    assert!(
        message.contains("`Ball`") && message.contains("`Sphere`"),
        "{message}"
    );

    let (_, at, path, message) = parse_error("Scene(end: 1.0) trailing");
    assert_eq!((at, path.as_str()), (Some((1, 17)), "."));
    assert!(message.contains("trailing"), "{message}");
    let (_, _, path, _) = parse_error("Scene(bodies: [])");
    assert_eq!(path, ".");
}

#[test]
fn entries_the_api_refuses_name_their_line_and_path_and_the_api_error() {
    let text = scene(
        &format!(
            "{SPHERE}\n        (material: \"rubber\", shape: Sphere(centre: (1, 0, 0), radius: -1)),"
        ),
        "",
        1e-3,
    );
    let e = build_error(&text).to_string();
    assert!(e.starts_with("bad.ron:5:37: bodies[1].shape: "), "{e}");
    assert!(e.contains("radius") && e.contains("positive"), "{e}");

    let e = build_error(&scene(
        "        (material: \"steel\", shape: Sphere(centre: (0, 0, 0), radius: 1)),",
        "",
        1.0,
    ))
    .to_string();
    assert!(
        e.starts_with("bad.ron:4:20: bodies[0].material: no material is named `steel`"),
        "{e}"
    );
    assert!(e.contains("rubber"), "{e}");

    let e =
        build_error("Scene(\n  materials: [(name: \"m\", young_modulus: 1e7)],\n  end: 1.0,\n)")
            .to_string();
    assert!(
        e.starts_with("bad.ron:2:15: materials[0]: ") && e.contains("mass"),
        "{e}"
    );

    let e = build_error(&scene(
        SPHERE,
        "    config: (timestep: Stable(rho: 2, safety: 0.5)),",
        1.0,
    ))
    .to_string();
    assert!(
        e.contains(": config: ") && e.contains("timestep.rho"),
        "{e}"
    );

    let e = build_error(&scene(SPHERE, "    config: (mode: Classic),", 1.0)).to_string();
    assert!(
        e.contains(": extents: ") && e.contains("scene extents"),
        "{e}"
    );

    let e = build_error(&scene(SPHERE, "", -1.0)).to_string();
    assert!(e.contains(": end: ") && e.contains("positive"), "{e}");
}

#[test]
fn entries_that_do_not_fit_the_scene_are_refused_with_a_reason() {
    let cases = [
        (
            "        (material: \"rubber\", shape: Circle(centre: (0, 0), radius: 1), shells: [Circle(centre: (0, 0), radius: 0.5)]),",
            "",
            "bodies[0].shells",
            "not both",
        ),
        (
            "        (material: \"rubber\"),",
            "",
            "bodies[0]",
            "needs `shape`",
        ),
        (
            SPHERE,
            "    dim: 2,",
            "bodies[0].shape",
            "a 3D shape in a 2D scene",
        ),
        (
            SPHERE,
            "    report: [Impact(a: \"rubber\", b: \"ball\", gap: 0, hertz: (radius: 1, young_modulus: 1, poisson: 0.2, density: 1, speed: 1))],",
            "report[0].b",
            "no body is named `ball`",
        ),
        (
            &format!("{SPHERE}\n{SPHERE}"),
            "    edits: [(time: 0, action: Delete(body: \"rubber\"))],",
            "edits[0].action.body",
            "2 bodies are named `rubber`",
        ),
        (
            SPHERE,
            "    edits: [(time: -1, action: Delete(body: \"rubber\"))],",
            "edits[0].time",
            "not negative",
        ),
        (
            SPHERE,
            "    config: (dissipation: false, damping: WaltonBraun),",
            "config.damping",
            "dissipation",
        ),
    ];
    for (bodies, rest, path, reason) in cases {
        match build_error(&scene(bodies, rest, 1.0)) {
            SceneError::Invalid {
                at,
                path: p,
                reason: r,
            } => {
                assert_eq!(p, path);
                assert!(r.contains(reason), "{r}");
                assert!(at.position.is_some(), "{path}");
            }
            e => panic!("{path}: expected Invalid, got {e}"),
        }
    }
}

#[test]
fn an_unreadable_file_is_named() {
    let e = SceneFile::from_path("/nonexistent/scene.ron").unwrap_err();
    assert!(matches!(e, SceneError::Read { .. }), "{e}");
    assert!(e.to_string().contains("/nonexistent/scene.ron"), "{e}");
}

/// The path and reason of an `Invalid` build error.
fn invalid(text: &str) -> (String, String) {
    match build_error(text) {
        SceneError::Invalid { path, reason, .. } => (path, reason),
        e => panic!("expected an invalid entry, got {e}"),
    }
}

#[test]
fn triggered_edits_placements_and_end_after_are_checked_naming_the_field() {
    let lid = "AddObstacle(obstacle: (shape: HalfSpace(point: (0, 0, 0), normal: (0, -1, 0)), place: Above(axis: Y, gap: 0.001)))";
    for (edits, rest, field, words) in [
        (
            format!("(time: 0, when: Settled(speed: 1e-3), action: {lid})"),
            "",
            "edits[0].when",
            "not both",
        ),
        (format!("(action: {lid})"), "", "edits[0]", "`time`"),
        (
            format!("(when: Settled(speed: -1), action: {lid})"),
            "",
            "edits[0].when.speed",
            "positive",
        ),
        (
            format!("(when: Settled(speed: 1e-3, after: -1), action: {lid})"),
            "",
            "edits[0].when.after",
            "not negative",
        ),
        (
            format!("(when: Settled(speed: 1e-3, latest: inf), action: {lid})"),
            "",
            "edits[0].when.latest",
            "finite",
        ),
        (
            format!(
                "(name: \"lid\", time: 0, action: {lid}), (name: \"lid\", time: 1, action: {lid})"
            ),
            "",
            "edits[1].name",
            "a second edit named `lid`",
        ),
        (
            format!("(name: \"lid\", time: 0, action: {lid})"),
            "    end_after: (edit: \"squeeze\", time: 0.1),",
            "end_after.edit",
            "`lid`",
        ),
        (
            format!("(name: \"lid\", time: 0, action: {lid})"),
            "    end_after: (edit: \"lid\", time: -1),",
            "end_after.time",
            "not negative",
        ),
        (
            "(time: 0, action: AddObstacle(obstacle: (shape: Ball(centre: (0, 0, 0), radius: 1), place: Above(axis: Y, gap: inf))))"
                .to_string(),
            "",
            "edits[0].action.obstacle.place.gap",
            "finite",
        ),
    ] {
        let text = scene(SPHERE, &format!("{rest}\n    edits: [{edits}],"), 1e-3);
        let (path, reason) = invalid(&text);
        assert_eq!(path, field, "{reason}");
        assert!(reason.contains(words), "{field}: {reason}");
    }
    // A half-space placed above the bodies must face them; at the build it is refused there.
    let text = scene(
        SPHERE,
        "    obstacles: [(shape: HalfSpace(point: (0, 0, 0), normal: (0, 1, 0)), place: Above(axis: Y, gap: 0))],",
        1e-3,
    );
    let (path, reason) = invalid(&text);
    assert_eq!(path, "obstacles[0].place");
    assert!(reason.contains("normal along -y"), "{reason}");
}

#[test]
fn an_obstacle_placed_with_no_bodies_left_stops_the_run_naming_the_edit() {
    use acme_scene::Run;
    let text = scene(
        SPHERE,
        "    config: (timestep: Fixed(1e-6)),
    edits: [(time: 0, action: Delete(body: \"rubber\")),
        (time: 1e-6, action: AddObstacle(obstacle: (shape: Ball(centre: (0, 0, 0), radius: 0.01), place: Below(axis: Z, gap: 0))))],",
        1e-3,
    );
    let setup = SceneFile::from_str(&text, "bad.ron")
        .and_then(|f| f.build())
        .unwrap_or_else(|e| panic!("{e}"));
    let mut run = Run::new(setup, None, false).unwrap();
    let err = loop {
        match run.step() {
            Err(e) => break e,
            Ok(_) if run.is_done() => panic!("the placement never failed"),
            Ok(_) => {}
        }
    };
    match err {
        SceneError::Edit { path, reason, .. } => {
            assert_eq!(path, "edits[1]");
            assert!(reason.contains("no particles"), "{reason}");
        }
        e => panic!("expected an edit error, got {e}"),
    }
}
