//! A run saved part way ([`Run::save`]) and resumed ([`Run::restore`]) gives what a straight
//! run gives: the same summary (impact table, energy account, events), and the same files in its
//! output directory, byte for byte (plain and VTK frames, the ParaView index, the GIF, the end
//! picture), even when the saved run went on past its checkpoint before it stopped.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use acme_scene::{Run, SceneError, SceneFile};

fn text() -> String {
    super::scene(
        "        (name: \"a\", material: \"rubber\", shape: Circle(centre: (-0.0105, 0), radius: 0.01),
         resolution: Cells(8), velocity: (1, 0, 0)),
        (name: \"b\", material: \"rubber\", shape: Circle(centre: (0.0105, 0), radius: 0.01),
         resolution: Cells(8), velocity: (-1, 0, 0)),",
        "    frames: (every: Evenly(9), formats: (plain: true, vtk: true,
             gif: Some((image: (width: 120, height: 80), frame_delay_ms: 50, every_nth: 2))),
             pictures: [(file: \"end.png\", image: (width: 160, height: 100))]),
    report: [Impact(a: \"a\", b: \"b\", gap: 0.001,
             hertz: (radius: 0.01, young_modulus: 1e7, poisson: 0.25, density: 1100, speed: 2)),
             Energy, Events],
    edits: [(time: 6e-4, action: SetVelocity(body: \"b\", velocity: (-0.5, 0, 0)))],",
        1.2e-3,
    )
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("acme-scene-resume-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

#[test]
fn a_resumed_run_writes_what_a_straight_run_writes() -> Result<(), SceneError> {
    let scene = SceneFile::from_str(&text(), "resume.ron")?;
    let (dir_a, dir_b) = (scratch("straight"), scratch("resumed"));

    let mut straight = Run::new(scene.build()?, Some(&dir_a), false)?;
    while !straight.is_done() {
        straight.step()?;
    }
    let steps = straight.simulation().steps();
    let summary_a = straight.finish()?.to_string();

    // The second run is saved before the edit and before the contact ends, goes on a third
    // of the way further (writing frames the resumed run must replace), then stops.
    let mut first = Run::new(scene.build()?, Some(&dir_b), false)?;
    let save_at = steps / 3;
    let mut saved = None;
    for k in 0..(2 * steps / 3) {
        first.step()?;
        if k + 1 == save_at {
            saved = Some(first.save()?);
        }
    }
    drop(first);
    let mut resumed = Run::restore(&saved.expect("saved"), Some(&dir_b))?;
    assert_eq!(resumed.simulation().steps(), save_at);
    while !resumed.is_done() {
        resumed.step()?;
    }
    assert_eq!(resumed.simulation().steps(), steps);
    let summary_b = resumed.finish()?.to_string();
    // The summaries name their directories; the rest is the same to the last digit.
    let strip = |s: &str, d: &Path| s.replace(&d.display().to_string(), "DIR");
    assert_eq!(strip(&summary_a, &dir_a), strip(&summary_b, &dir_b));
    assert!(
        summary_a.contains("Hertz") || summary_a.contains("hertz"),
        "{summary_a}"
    );

    let (a, b) = (files(&dir_a), files(&dir_b));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the two directories hold different files"
    );
    for (name, bytes) in &a {
        assert!(bytes == &b[name], "{name} differs");
    }
    assert!(a.contains_key("frames.gif") && a.contains_key("frames.pvd"));
    assert!(a.contains_key("end.png") && a.contains_key("frame_000008.vtu"));
    let _ = fs::remove_dir_all(&dir_a);
    let _ = fs::remove_dir_all(&dir_b);
    Ok(())
}

#[test]
fn a_damaged_run_checkpoint_is_a_typed_error() -> Result<(), SceneError> {
    let scene = SceneFile::from_str(&text(), "resume.ron")?;
    let mut run = Run::new(scene.build()?, None, false)?;
    for _ in 0..5 {
        run.step()?;
    }
    let bytes = run.save()?;
    for bad in [&bytes[..bytes.len() / 2], &b"not a checkpoint"[..], &[][..]] {
        match Run::restore(bad, None) {
            Err(SceneError::Checkpoint { reason }) => assert!(!reason.is_empty()),
            Err(other) => panic!("{other}"),
            Ok(_) => panic!("a damaged checkpoint was read"),
        }
    }
    // An earlier run format (2: before the bodies carried their built springs) is refused by
    // its number, before its state is decoded.
    assert_eq!(bytes[0], 5, "the format leads the bytes");
    let mut old = bytes.clone();
    old[0] = 2;
    match Run::restore(&old, None) {
        Err(SceneError::Checkpoint { reason }) => assert_eq!(
            reason, "run checkpoint format 2, this build reads 5",
            "{reason}"
        ),
        Err(other) => panic!("{other}"),
        Ok(_) => panic!("a format 2 checkpoint was read"),
    }
    Ok(())
}
