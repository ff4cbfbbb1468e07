//! Documents round-trip through RON; holds, moving obstacles and frames do what they say.

use std::path::PathBuf;

use acme_io::FrameFields;
use acme_scene::{Run, SceneFile};
use acme_shape::Vector;

use crate::scene;

fn example_scenes() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    files.sort();
    files
}

#[test]
fn the_example_scenes_parse_and_round_trip_through_ron() {
    let files = example_scenes();
    assert!(files.len() >= 4, "{files:?}");
    for path in files {
        let doc = SceneFile::from_path(&path).unwrap_or_else(|e| panic!("{e}"));
        let text = doc.to_ron().unwrap();
        let again =
            SceneFile::from_str(&text, "again.ron").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(doc, again, "{}", path.display());
    }
}

#[test]
fn a_hold_keeps_the_particles_it_selects_where_they_are() {
    let body = "        (name: \"bar\", material: \"rubber\", shape: Cuboid(centre: (0, 0, 0), half_extents: (0.02, 0.005, 0.005)), resolution: Cells(8), velocity: (0, 0, 0.5)),";
    let rest =
        "    holds: [(body: \"bar\", particles: Within(min: (-1, -1, -1), max: (-0.015, 1, 1)))],";
    let s = SceneFile::from_str(&scene(body, rest, 1e-3), "hold.ron")
        .and_then(|f| f.build())
        .unwrap_or_else(|e| panic!("{e}"));
    let h = s.names.body("bar").unwrap();
    let start = s
        .simulation
        .scene()
        .get(h)
        .unwrap()
        .particles
        .position
        .clone();
    let held: Vec<usize> = (0..start.len()).filter(|&i| start[i].x <= -0.015).collect();
    assert!(!held.is_empty() && held.len() < start.len());
    let mut run = Run::new(s, None, false).unwrap();
    while !run.is_done() {
        run.step().unwrap();
    }
    let b = run.simulation().scene().get(h).unwrap();
    for &i in &held {
        assert_eq!(b.particles.position[i], start[i]);
    }
    let free = (0..start.len()).find(|&i| start[i].x > 0.015).unwrap();
    assert!(b.particles.position[free].z > start[free].z + 1e-4);
}

#[test]
fn a_keyframed_obstacle_travels_its_path_and_stops_at_the_end() {
    let body = "        (material: \"rubber\", shape: Sphere(centre: (0, 0, 0), radius: 0.01), resolution: Cells(4)),";
    let rest =
        "    obstacles: [(name: \"piston\", shape: HalfSpace(point: (0, 0, 1), normal: (0, 0, -1)),
        motion: Keyframes([(0, (0, 0, 0)), (1e-4, (0, 0, -0.001)), (2e-4, (0, 0, -0.0015))]))],";
    let s = SceneFile::from_str(&scene(body, rest, 3e-4), "piston.ron")
        .and_then(|f| f.build())
        .unwrap_or_else(|e| panic!("{e}"));
    let i = s.names.obstacle("piston").unwrap();
    let mut run = Run::new(s, None, false).unwrap();
    while !run.is_done() {
        run.step().unwrap();
    }
    let (travel, velocity) = run.simulation().obstacle_travel(i).unwrap();
    assert!(
        (travel - Vector::new(0.0, 0.0, -0.0015)).length() < 1e-12,
        "{travel}"
    );
    assert_eq!(velocity, Vector::ZERO);
}

#[test]
fn frames_and_pictures_are_written_where_the_runner_is_told() {
    let body = "        (material: \"rubber\", shape: Circle(centre: (0, 0.0101), radius: 0.01), resolution: Cells(5), velocity: (0, -1, 0)),";
    let rest = "    obstacles: [(shape: HalfSpace(point: (0, 0, 0), normal: (0, 1, 0)))],
    frames: (every: Evenly(3), formats: (vtk: false), fields: [Velocity, Stress], pictures: [(file: \"end.png\", image: (width: 64, height: 48))]),
    report: [Energy],";
    let s = SceneFile::from_str(&scene(body, rest, 2e-4), "frames.ron")
        .and_then(|f| f.build())
        .unwrap_or_else(|e| panic!("{e}"));
    let fields = s.frames.as_ref().unwrap().options.fields;
    let want = FrameFields {
        velocity: true,
        stress: true,
        ..FrameFields::NONE
    };
    assert_eq!(fields, want);
    let dir = std::env::temp_dir().join(format!("acme-scene-frames-{}", std::process::id()));
    let mut run = Run::new(s, Some(&dir), true).unwrap();
    while !run.is_done() {
        run.step().unwrap();
    }
    let summary = run.finish().unwrap();
    assert_eq!(summary.written.frames_written(), 3);
    assert!(dir.join("frame_000002.txt").exists());
    #[cfg(feature = "png")]
    assert!(dir.join("end.png").exists());
    let text = summary.to_string();
    assert!(
        text.contains("wrote 3 frames") && text.contains("energy account"),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
