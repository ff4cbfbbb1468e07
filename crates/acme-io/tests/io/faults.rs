//! Issue 14 item 5: faults while writing. A frame or a checkpoint whose file cannot be written
//! (the disk is full) is a typed error naming the file; the frames and the checkpoint written
//! before it are intact, no partial or temporary file is left, and the run's state is still
//! good to save and resume.
//!
//! The full disk is real: the temporary file the atomic write will open is made a link to
//! `/dev/full`, where every write fails with ENOSPC (Linux).

#![cfg(target_os = "linux")]

use std::fs;
use std::os::unix::fs::symlink;
use std::path::Path;

use acme_core::{Body, Material, Scene};
use acme_io::{
    FrameError, FrameFormats, FrameSchedule, Recorder, RecorderOptions, read_checkpoint,
    read_plain_frame, write_checkpoint,
};
use acme_shape::{Circle, Dim, Solid, Vector};
use acme_sim::{SimConfig, Simulation};

use crate::Scratch;

fn disc() -> Simulation {
    let rubber = Material::builder("disc")
        .density(1100.0)
        .young_modulus(1e7)
        .build()
        .unwrap();
    let solid = Solid::from_shell(Circle::new(Vector::ZERO.truncate(), 0.01).unwrap());
    let mut sim = Simulation::new(Scene::new(Dim::Two), SimConfig::modern()).unwrap();
    sim.add_body(
        &Body::builder(&solid, &rubber)
            .cells(6)
            .velocity(Vector::new(1.0, 0.5, 0.0)),
    )
    .unwrap();
    sim
}

/// Makes the next atomic write of `path` meet a full disk.
fn fill_disk_for(path: &Path) {
    let name = path.file_name().unwrap().to_string_lossy();
    symlink("/dev/full", path.with_file_name(format!(".{name}.tmp"))).unwrap();
}

fn is_disk_full(e: &FrameError) -> bool {
    matches!(e, FrameError::Io { source, .. } if source.raw_os_error() == Some(28))
}

#[test]
fn a_full_disk_stops_a_frame_with_a_typed_error_and_keeps_the_earlier_frames() {
    let scratch = Scratch::new("faults-frames");
    let mut sim = disc();
    let mut options = RecorderOptions::new(FrameSchedule::every_steps(1));
    options.formats = FrameFormats {
        vtk: false,
        ..FrameFormats::default()
    };
    let mut recorder = Recorder::create(scratch.path(), options).unwrap();
    recorder.record(&sim).unwrap();
    for _ in 0..2 {
        sim.step().unwrap();
        recorder.record(&sim).unwrap();
    }
    let written: Vec<_> = (0..3)
        .map(|i| fs::read(scratch.path().join(format!("frame_{i:06}.txt"))).unwrap())
        .collect();
    let next = scratch.path().join("frame_000003.txt");
    fill_disk_for(&next);
    sim.step().unwrap();
    let err = recorder.record(&sim).unwrap_err();
    assert!(is_disk_full(&err), "{err}");
    assert!(err.to_string().contains("frame_000003.txt"), "{err}");
    // The earlier frames are as they were and still read; nothing of frame 3 is left.
    for (i, bytes) in written.iter().enumerate() {
        let path = scratch.path().join(format!("frame_{i:06}.txt"));
        assert_eq!(&fs::read(&path).unwrap(), bytes);
        assert_eq!(read_plain_frame(&path).unwrap().index, i as u64);
    }
    assert!(!next.exists());
    assert!(
        !scratch.names().iter().any(|n| n.ends_with(".tmp")),
        "{:?}",
        scratch.names()
    );
    // The run is unharmed: it saves, resumes and steps on.
    let ckpt = scratch.path().join("run.ckpt");
    write_checkpoint(&sim, &ckpt, false).unwrap();
    let mut resumed = read_checkpoint(&ckpt).unwrap();
    assert_eq!(resumed.steps(), sim.steps());
    resumed.step().unwrap();
}

#[test]
fn a_full_disk_keeps_the_previous_checkpoint() {
    let scratch = Scratch::new("faults-checkpoint");
    let mut sim = disc();
    sim.run_until(1e-4).unwrap();
    let ckpt = scratch.path().join("run.ckpt");
    let bytes = write_checkpoint(&sim, &ckpt, true).unwrap();
    assert_eq!(fs::metadata(&ckpt).unwrap().len(), bytes);
    let saved_at = sim.steps();
    sim.run_until(2e-4).unwrap();
    fill_disk_for(&ckpt);
    let err = write_checkpoint(&sim, &ckpt, true).unwrap_err();
    assert!(is_disk_full(&err), "{err}");
    assert!(!scratch.names().iter().any(|n| n.ends_with(".tmp")));
    // The previous checkpoint is whole, and resuming from it replays the lost steps exactly.
    let mut resumed = read_checkpoint(&ckpt).unwrap();
    assert_eq!(resumed.steps(), saved_at);
    while resumed.steps() < sim.steps() {
        resumed.step().unwrap();
    }
    let positions = |s: &Simulation| {
        s.scene()
            .iter()
            .flat_map(|(_, b)| b.particles.position.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(positions(&resumed), positions(&sim));
}

#[test]
fn a_damaged_checkpoint_file_is_a_typed_error() {
    let scratch = Scratch::new("faults-damaged");
    let sim = disc();
    let ckpt = scratch.path().join("run.ckpt");
    write_checkpoint(&sim, &ckpt, false).unwrap();
    let full = fs::read(&ckpt).unwrap();
    fs::write(&ckpt, &full[..full.len() / 2]).unwrap();
    match read_checkpoint(&ckpt) {
        Err(FrameError::Checkpoint { path, source }) => {
            assert_eq!(path, ckpt);
            assert!(matches!(
                source,
                acme_sim::CheckpointError::Truncated { .. }
            ));
        }
        other => panic!("{:?}", other.map(|s| s.steps())),
    }
    let missing = scratch.path().join("none.ckpt");
    assert!(matches!(
        read_checkpoint(&missing),
        Err(FrameError::Io { .. })
    ));
}
