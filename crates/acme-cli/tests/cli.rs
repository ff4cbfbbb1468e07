//! The `acme` binary from outside, as a user runs it: `info`, `run` (frames, series, plots,
//! checkpoints, summary), `resume` (bit-exact against a straight run: every file alike),
//! `render`, `plot`, and errors that exit non-zero naming the cause.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn acme(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_acme"))
        .args(args)
        .env("CI", "true")
        .output()
        .expect("the acme binary runs")
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn scene() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/tests/scenes/discs.ron").to_string()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("acme-cli-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn info_says_what_the_scene_holds_without_running_it() {
    let o = acme(&["info", &scene()]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(out.contains("2 bodies (2D)"), "{out}");
    assert!(out.contains("total") && out.contains("160"), "{out}");
    assert!(
        out.contains("memory:") && out.contains("stable step"),
        "{out}"
    );
    assert!(out.contains("estimated run time"), "{out}");
    // No `stop_after_contact`: the scene's end, and the contact it expects.
    assert!(out.contains("end 1.5e-3 s (the scene's `end`)"), "{out}");
    assert!(out.contains("first contact expected at"), "{out}");
}

#[test]
fn info_estimates_the_end_of_a_run_that_stops_after_the_contact() {
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/scenes/two_circles.ron"
    );
    let o = acme(&["info", scene]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    // The discs meet after the gap closes (0.82 ms) and part after the 2D contact spring's
    // 10.4 ms; the run stops `stop_after_contact` (4.14 ms) later, before `end` (20.7 ms).
    let line = out
        .lines()
        .find(|l| l.starts_with("expected end "))
        .unwrap_or_else(|| panic!("{out}"));
    let t: f64 = line["expected end ".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((t - 15.40e-3).abs() < 0.01e-3, "{line}");
    assert!(
        line.contains("before the scene's `end` 2.0719420873279944e-2 s"),
        "{line}"
    );
    assert!(out.contains("2D contact spring"), "{out}");
    // The steps are counted to the expected end.
    assert!(out.contains(&format!("to {t:.4e} s: at least")), "{out}");
}

#[test]
fn run_writes_frames_series_plots_and_a_summary() {
    let dir = scratch("run");
    let o = acme(&["run", &scene(), "--out", s(&dir)]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(out.contains("energy account"), "{out}");
    assert!(out.contains("wall time"), "{out}");
    for f in [
        "series.csv",
        "frames.pvd",
        "frames.gif",
        "energy.svg",
        "force.svg",
    ] {
        assert!(dir.join(f).exists(), "{f} missing: {out}");
    }
    assert!(dir.join("frame_000010.txt").exists());
    let series = fs::read_to_string(dir.join("series.csv")).unwrap();
    let rows: Vec<&str> = series.lines().skip(1).collect();
    assert!(rows.len() > 100, "{} rows", rows.len());
    // The discs met: some step carries a contact force.
    assert!(
        rows.iter()
            .any(|r| r.split(',').nth(3).unwrap().parse::<f64>().unwrap() > 0.0)
    );
    // A second run into the same directory is refused unless asked to overwrite.
    let again = acme(&["run", &scene(), "--out", s(&dir)]);
    let (_, err) = text(&again);
    assert_eq!(again.status.code(), Some(1));
    assert!(
        err.contains("--overwrite") || err.contains("overwrite"),
        "{err}"
    );
    assert!(
        acme(&["run", &scene(), "--out", s(&dir), "--overwrite"])
            .status
            .success()
    );
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn a_resumed_run_ends_as_a_straight_run_file_for_file() {
    let (a, b) = (scratch("straight"), scratch("resumed"));
    assert!(acme(&["run", &scene(), "--out", s(&a)]).status.success());
    // Stopped early after checkpoints every 40 steps, then resumed to the scene's end.
    let first = acme(&[
        "run",
        &scene(),
        "--out",
        s(&b),
        "--until",
        "1e-3",
        "--checkpoint-every",
        "40",
    ]);
    assert!(first.status.success(), "{}", text(&first).1);
    let ckpt = b.join("checkpoint.ckpt");
    let resumed = acme(&["resume", s(&ckpt), "--until", "1.5e-3"]);
    let (out, err) = text(&resumed);
    assert!(resumed.status.success(), "{err}");
    assert!(
        err.contains("resuming") && err.contains("at step 120"),
        "{err}"
    );
    assert!(out.contains("energy account"), "{out}");
    for entry in fs::read_dir(&a).unwrap() {
        let name = entry.unwrap().file_name();
        let (fa, fb) = (fs::read(a.join(&name)).unwrap(), fs::read(b.join(&name)));
        assert!(
            fb.as_ref().is_ok_and(|fb| *fb == fa),
            "{name:?} differs between the straight and the resumed run"
        );
    }
    // A damaged checkpoint is refused with a typed error, exit 1.
    let bytes = fs::read(&ckpt).unwrap();
    fs::write(&ckpt, &bytes[..bytes.len() - 10]).unwrap();
    let bad = acme(&["resume", s(&ckpt)]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(text(&bad).1.contains("checkpoint"), "{}", text(&bad).1);
    let _ = fs::remove_dir_all(&a);
    let _ = fs::remove_dir_all(&b);
}

#[test]
fn render_and_plot_draw_a_run() {
    let dir = scratch("render");
    assert!(acme(&["run", &scene(), "--out", s(&dir)]).status.success());
    let o = acme(&[
        "render",
        s(&dir),
        "--color",
        "speed",
        "--gif",
        "--width",
        "200",
        "--height",
        "150",
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(out.contains("11 pictures coloured by speed"), "{out}");
    assert!(dir.join("render/frame_000010.png").exists());
    assert!(dir.join("render/frames.gif").exists());
    fs::remove_file(dir.join("energy.svg")).unwrap();
    let o = acme(&["plot", s(&dir), "--format", "png"]);
    assert!(o.status.success(), "{}", text(&o).1);
    assert!(dir.join("energy.png").exists() && dir.join("force.png").exists());
    let bad = acme(&["render", s(&dir), "--color", "temperature"]);
    assert_eq!(bad.status.code(), Some(2), "clap refuses an unknown colour");
    assert!(text(&bad).1.contains("temperature"));
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn errors_exit_non_zero_and_name_the_cause() {
    let dir = scratch("errors");
    fs::create_dir_all(&dir).unwrap();
    let typo = dir.join("typo.ron");
    fs::write(
        &typo,
        fs::read_to_string(scene())
            .unwrap()
            .replace("radius: 0.01", "radus: 0.01"),
    )
    .unwrap();
    let o = acme(&["run", s(&typo), "--out", s(&dir.join("out"))]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(err.contains("typo.ron:") && err.contains("radus"), "{err}");
    let missing = acme(&["info", "no/such/scene.ron"]);
    assert_eq!(missing.status.code(), Some(1));
    assert!(text(&missing).1.contains("no/such/scene.ron"));
    let until = acme(&["run", &scene(), "--out", s(&dir.join("o2")), "--until=-1"]);
    assert_eq!(until.status.code(), Some(1));
    assert!(text(&until).1.contains("--until"));
    assert_eq!(acme(&["frobnicate"]).status.code(), Some(2));
    let _ = fs::remove_dir_all(&dir);
}
