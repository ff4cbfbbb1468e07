//! Frames from a simulation, and the recorder against the hand-written loop it replaces.

use std::fs;

use acme_core::{Body, LatticeOptions, Material, ParticleClass, Scene};
use acme_io::{
    Frame, FrameError, FrameFormats, FrameOptions, FrameSchedule, FrameWriter, ProgressOptions,
    Recorder, RecorderOptions,
};
use acme_shape::{Dim, RasterOptions, Solid, Sphere, Vector};
use acme_sim::{SimConfig, Simulation};

use crate::Scratch;

/// Two small balls flying at each other (they touch after a few dozen steps).
fn two_balls() -> Simulation {
    let ball = |name: &str, color, x: f64, v: f64| {
        let material = Material::builder(name)
            .color(color)
            .density(1100.0)
            .young_modulus(1e6)
            .build()
            .unwrap();
        let mut b = Body::from_solid(
            &Solid::from_shell(Sphere::new(Vector::new(x, 0.0, 0.0), 0.01).unwrap()),
            &RasterOptions {
                cells: 6,
                ..Default::default()
            },
            &material,
            &LatticeOptions::modern(),
        )
        .unwrap();
        b.set_velocity(Vector::new(v, 0.0, 0.0), Vector::ZERO)
            .unwrap();
        b
    };
    let mut scene =
        Scene::with_extents(Dim::Three, (Vector::splat(-0.05), Vector::splat(0.05))).unwrap();
    scene
        .insert(ball("left", [200, 40, 40], -0.0105, 2.0))
        .unwrap();
    scene
        .insert(ball("right", [40, 40, 200], 0.0105, -2.0))
        .unwrap();
    Simulation::new(scene, SimConfig::modern()).unwrap()
}

#[test]
fn a_frame_of_a_simulation_is_its_scene_bit_for_bit() {
    let mut sim = two_balls();
    for _ in 0..7 {
        sim.step().unwrap();
    }
    let frame = Frame::from_simulation(&sim, 3);
    assert_eq!(frame.index, 3);
    assert_eq!(frame.step, 7);
    assert_eq!(frame.time.to_bits(), sim.time().to_bits());
    assert!(frame.time > 0.0);
    let scene = sim.scene();
    assert_eq!(frame.dim, scene.dim());
    assert_eq!(frame.extents, scene.extents().unwrap());
    assert_eq!(frame.bodies.len(), 2);
    for (fb, (_, body)) in frame.bodies.iter().zip(scene.iter()) {
        assert_eq!(fb.name, body.name);
        assert_eq!(fb.color, body.material.color());
        let bits = |v: &[Vector]| -> Vec<[u64; 3]> {
            v.iter()
                .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
                .collect()
        };
        assert_eq!(bits(&fb.positions), bits(&body.particles.position));
        let flags: Vec<bool> = body
            .particles
            .class
            .iter()
            .map(|c| *c == ParticleClass::Peripheral)
            .collect();
        assert_eq!(fb.peripheral.as_ref(), Some(&flags));
        assert!(
            flags.contains(&true) && flags.contains(&false),
            "both classes"
        );
    }
    assert_eq!(frame.bodies[0].color, [200, 40, 40]);
    assert_eq!(frame.bodies[1].name, "right");
    frame.validate().unwrap();
}

/// The files of a run recorded by a [`Recorder`] and by the loop the examples had before it
/// (frame writer, clock polled at step 0 and after every step) are the same, byte for byte.
#[test]
fn the_recorder_writes_what_the_hand_written_loop_wrote() {
    let steps = 40;
    let schedule = FrameSchedule::every_time(2e-6).with_max_frames(9);
    let formats = FrameFormats {
        plain: true,
        ..FrameFormats::default()
    };

    let by_hand = Scratch::new("recorder-by-hand");
    {
        let mut sim = two_balls();
        let mut writer = FrameWriter::create(
            by_hand.path(),
            FrameOptions {
                formats,
                ..FrameOptions::default()
            },
        )
        .unwrap();
        let mut clock = schedule.clock().unwrap();
        if let Some(k) = clock.poll(0, 0.0) {
            writer.write(&Frame::from_simulation(&sim, k)).unwrap();
        }
        for _ in 0..steps {
            let rep = sim.step().unwrap();
            if let Some(k) = clock.poll(rep.step, rep.time) {
                writer.write(&Frame::from_simulation(&sim, k)).unwrap();
            }
        }
        writer.finish().unwrap();
    }

    let recorded = Scratch::new("recorder-recorded");
    let mut sim = two_balls();
    let mut options = RecorderOptions::new(schedule);
    options.formats = formats;
    let mut recorder = Recorder::create(recorded.path(), options).unwrap();
    assert_eq!(recorder.dir(), Some(recorded.path()));
    let mut indices = Vec::new();
    indices.extend(recorder.record(&sim).unwrap());
    for _ in 0..steps {
        sim.step().unwrap();
        indices.extend(recorder.record(&sim).unwrap());
        // A second call for the same step writes nothing.
        assert_eq!(recorder.record(&sim).unwrap(), None);
    }
    assert_eq!(recorder.frames_written(), indices.len() as u64);
    let summary = recorder.finish().unwrap();

    assert!(indices.len() > 2, "the run must take several frames");
    assert_eq!(indices, (0..indices.len() as u64).collect::<Vec<_>>());
    assert_eq!(summary.frames_written(), indices.len() as u64);
    assert_eq!(summary.dir(), Some(recorded.path()));
    let names = by_hand.names();
    assert_eq!(recorded.names(), names);
    for name in &names {
        assert_eq!(
            fs::read(recorded.path().join(name)).unwrap(),
            fs::read(by_hand.path().join(name)).unwrap(),
            "{name}"
        );
    }
}

#[test]
fn a_recorder_without_frames_writes_nothing() {
    let mut sim = two_balls();
    let mut options = RecorderOptions::new(FrameSchedule::every_steps(1));
    options.progress = Some(ProgressOptions { quiet: true });
    options.end_time = Some(1e-3);
    let mut recorder = Recorder::without_frames(options).unwrap();
    assert_eq!(recorder.dir(), None);
    for _ in 0..3 {
        sim.step().unwrap();
        assert_eq!(recorder.record(&sim).unwrap(), None);
    }
    assert_eq!(recorder.frames_written(), 0);
    let summary = recorder.finish().unwrap();
    assert_eq!(summary.frames, None);
    assert_eq!(summary.frames_written(), 0);
}

#[test]
fn bad_recorder_options_are_refused_naming_the_field() {
    let dir = Scratch::new("recorder-bad");
    // Both constructors refuse the same options with the same field.
    let field_of = |options: RecorderOptions| {
        let fields: Vec<&str> = [
            Recorder::create(dir.path(), options),
            Recorder::without_frames(options),
        ]
        .into_iter()
        .map(|result| match result {
            Err(FrameError::BadOption { field, .. }) => field,
            other => panic!("expected BadOption, got {other:?}"),
        })
        .collect();
        assert_eq!(fields[0], fields[1]);
        fields[0]
    };
    let good = RecorderOptions::new(FrameSchedule::every_steps(1));
    let mut no_end = good;
    no_end.progress = Some(ProgressOptions::default());
    assert_eq!(field_of(no_end), "RecorderOptions::end_time");
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut o = good;
        o.end_time = Some(bad);
        assert_eq!(field_of(o), "RecorderOptions::end_time");
    }
    let mut schedule = good;
    schedule.schedule = FrameSchedule::every_steps(0);
    assert_eq!(field_of(schedule), "FrameSchedule::every");
    assert!(dir.names().is_empty(), "nothing written: {:?}", dir.names());
}
