//! Frames: schedule, plain format, VTK + pvd, PNG / GIF rendering, writer policy, progress.

use std::fs;
use std::path::{Path, PathBuf};

use acme_io::{
    Background, Camera, Frame, FrameBody, FrameError, FrameFormats, FrameInterval, FrameOptions,
    FrameSchedule, FrameWriter, GifOptions, ParticleFields, PngOptions, Progress, ProgressOptions,
    View, VtkCompression, format_plain_frame, parse_plain_frame, read_plain_frame, render_png,
    write_plain_frame,
};
use acme_shape::{Dim, Real, Vector};

use crate::Scratch;

// ---------------------------------------------------------------- helpers

/// Lattice sites of spacing `l` strictly inside a ball (3D) or disc (2D, z = 0).
fn ball(centre: Vector, radius: Real, l: Real, dim: Dim) -> Vec<Vector> {
    let n = (radius / l).ceil() as i32;
    let kz = if dim == Dim::Two { 0 } else { n };
    let mut out = Vec::new();
    for k in -kz..=kz {
        for j in -n..=n {
            for i in -n..=n {
                let d = Vector::new(i as Real, j as Real, k as Real) * l;
                if d.length() < radius {
                    out.push(centre + d);
                }
            }
        }
    }
    out
}

/// Two bodies side by side on x, as in the two-spheres / two-circles runs.
fn two_bodies(dim: Dim) -> Frame {
    let (r, l) = (0.05, 0.005);
    let z_extent = if dim == Dim::Two { 0.0 } else { 0.06 };
    let body = |name: &str, color, x| {
        let positions = ball(Vector::new(x, 0.0, 0.0), r, l, dim);
        let peripheral = positions
            .iter()
            .map(|p| (*p - Vector::new(x, 0.0, 0.0)).length() > r - 1.5 * l)
            .collect();
        FrameBody {
            name: name.into(),
            color,
            positions,
            peripheral: Some(peripheral),
            fields: Default::default(),
        }
    };
    Frame {
        index: 0,
        step: 0,
        time: 0.0,
        dim,
        extents: (
            Vector::new(-0.12, -0.06, -z_extent),
            Vector::new(0.12, 0.06, z_extent),
        ),
        bodies: vec![
            body("left", [210, 50, 40], -0.055),
            body("right", [40, 90, 210], 0.055),
        ],
    }
}

fn plain_only() -> FrameOptions {
    FrameOptions {
        formats: FrameFormats {
            plain: true,
            vtk: false,
            png: None,
            gif: None,
            vtk_compression: VtkCompression::default(),
        },
        ..FrameOptions::default()
    }
}

fn bits(v: Vector) -> [u64; 3] {
    [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
}

fn assert_bit_equal(a: &Frame, b: &Frame) {
    assert_eq!(a.index, b.index);
    assert_eq!(a.step, b.step);
    assert_eq!(a.time.to_bits(), b.time.to_bits(), "time");
    assert_eq!(a.dim, b.dim);
    assert_eq!(bits(a.extents.0), bits(b.extents.0));
    assert_eq!(bits(a.extents.1), bits(b.extents.1));
    assert_eq!(a.bodies.len(), b.bodies.len());
    for (x, y) in a.bodies.iter().zip(&b.bodies) {
        assert_eq!(x.name, y.name);
        assert_eq!(x.color, y.color);
        assert_eq!(x.peripheral, y.peripheral);
        assert_eq!(x.positions.len(), y.positions.len());
        for (p, q) in x.positions.iter().zip(&y.positions) {
            assert_eq!(bits(*p), bits(*q), "position {p} vs {q}");
        }
        let (f, g) = (&x.fields, &y.fields);
        assert_eq!(f.selection(), g.selection(), "the same fields");
        let vectors = |v: &Option<Vec<Vector>>| {
            v.as_ref()
                .map(|v| v.iter().map(|x| bits(*x)).collect::<Vec<_>>())
        };
        let scalars = |v: &Option<Vec<Real>>| {
            v.as_ref()
                .map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
        };
        assert_eq!(vectors(&f.velocity), vectors(&g.velocity), "velocity");
        assert_eq!(
            vectors(&f.displacement),
            vectors(&g.displacement),
            "displacement"
        );
        assert_eq!(scalars(&f.strain), scalars(&g.strain), "strain");
        assert_eq!(scalars(&f.damage), scalars(&g.damage), "damage");
        let tensors = |v: &Option<Vec<[Real; 6]>>| {
            v.as_ref()
                .map(|v| v.iter().map(|t| t.map(Real::to_bits)).collect::<Vec<_>>())
        };
        assert_eq!(tensors(&f.stress), tensors(&g.stress), "stress");
    }
}

// ---------------------------------------------------------------- schedule

#[test]
fn step_schedule_takes_every_nth_step_from_zero() {
    let mut clock = FrameSchedule::every_steps(3).clock().unwrap();
    let due: Vec<(u64, u64)> = (0..11)
        .filter_map(|s| clock.poll(s, s as Real * 0.1).map(|i| (s, i)))
        .collect();
    assert_eq!(due, vec![(0, 0), (3, 1), (6, 2), (9, 3)]);
}

#[test]
fn time_schedule_does_not_drift_over_a_long_run() {
    // Frame interval 0.01 s, timestep 1e-4 s accumulated by addition, as an integrator does;
    // 10^5 steps. Frame k must come at step 100·k exactly, all the way. (Checked beside this
    // test: a bare t ≥ k·Δt without the 1e-9·Δt tolerance puts 625 of the 1001 frames one step
    // late, because the summed time falls just short of k·Δt; a "last frame time + Δt" rule
    // drifts by up to a step per frame, which the irregular-step test below catches.)
    let (frame_dt, dt) = (0.01, 1e-4);
    let mut clock = FrameSchedule::every_time(frame_dt).clock().unwrap();
    let mut t: Real = 0.0;
    let mut steps_of_frames = Vec::new();
    for step in 0..=100_000u64 {
        if let Some(k) = clock.poll(step, t) {
            assert_eq!(k, steps_of_frames.len() as u64, "indices have no gaps");
            steps_of_frames.push(step);
        }
        t += dt;
    }
    assert_eq!(steps_of_frames.len(), 1001);
    for (k, &s) in steps_of_frames.iter().enumerate() {
        assert_eq!(s, 100 * k as u64, "frame {k}");
    }
}

#[test]
fn time_schedule_matches_the_slot_rule_for_irregular_steps() {
    // Oracle: frame at a step iff ⌊t/Δt⌋ grew since the previous step (the first step at
    // t ≥ k·Δt for each k, one frame when several slots pass at once).
    let frame_dt = 0.37;
    let mut clock = FrameSchedule::every_time(frame_dt).clock().unwrap();
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut t: Real = 0.0;
    let mut last_slot: i64 = -1;
    let mut frames = 0;
    let mut multi_slot_steps = 0;
    for step in 0..20_000u64 {
        let slot = (t / frame_dt).floor() as i64;
        let expected = slot > last_slot;
        if slot > last_slot + 1 && last_slot >= 0 {
            multi_slot_steps += 1;
        }
        let got = clock.poll(step, t);
        assert_eq!(got.is_some(), expected, "step {step}, t = {t}");
        if let Some(k) = got {
            assert_eq!(k, frames);
            frames += 1;
        }
        last_slot = last_slot.max(slot);
        // Steps from 0.05·Δt to 2.6·Δt: many steps jump over whole slots.
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        t += frame_dt * (0.05 + 2.55 * (seed >> 11) as Real / (1u64 << 53) as Real);
    }
    assert!(
        multi_slot_steps > 100,
        "the test must exercise slot skipping"
    );
}

#[test]
fn a_step_over_several_slots_gives_one_frame_and_no_catch_up() {
    let mut clock = FrameSchedule::every_time(1.0).clock().unwrap();
    assert_eq!(clock.poll(0, 0.0), Some(0));
    assert_eq!(clock.poll(1, 3.5), Some(1), "slots 1, 2, 3 passed at once");
    assert_eq!(
        clock.poll(2, 3.9),
        None,
        "no catch-up frames for slots 1 and 2"
    );
    assert_eq!(clock.poll(3, 4.0), Some(2), "slot 4 at t = 4·Δt");
    assert_eq!(clock.poll(4, 4.0), None, "never two frames for one slot");
    assert_eq!(clock.poll(5, Real::NAN), None);
}

#[test]
fn max_frames_stops_the_clock() {
    let mut clock = FrameSchedule::every_steps(1)
        .with_max_frames(3)
        .clock()
        .unwrap();
    let n = (0..10).filter(|&s| clock.poll(s, 0.0).is_some()).count();
    assert_eq!(n, 3);
    assert!(clock.is_complete());
    assert_eq!(clock.frames_taken(), 3);
}

#[test]
fn bad_schedules_are_refused_naming_the_field() {
    let bad = [
        (FrameSchedule::every_steps(0), "FrameSchedule::every"),
        (FrameSchedule::every_time(0.0), "FrameSchedule::every"),
        (FrameSchedule::every_time(-1.0), "FrameSchedule::every"),
        (FrameSchedule::every_time(Real::NAN), "FrameSchedule::every"),
        (
            FrameSchedule::every_time(Real::INFINITY),
            "FrameSchedule::every",
        ),
        (
            FrameSchedule {
                every: FrameInterval::Steps(5),
                max_frames: Some(0),
            },
            "FrameSchedule::max_frames",
        ),
    ];
    for (schedule, field) in bad {
        match schedule.clock() {
            Err(FrameError::BadOption { field: f, .. }) => assert_eq!(f, field, "{schedule:?}"),
            other => panic!("{schedule:?}: expected BadOption, got {other:?}"),
        }
    }
}

// ---------------------------------------------------------------- plain format

fn awkward_frame() -> Frame {
    // Values whose decimal form is hard: negative zero, subnormals, extremes, non-terminating
    // binary fractions, and arbitrary bit patterns.
    let mut values = vec![
        -0.0,
        0.0,
        5e-324,
        2.2250738585072014e-308,
        Real::MAX,
        Real::MIN,
        0.1 + 0.2,
        std::f64::consts::PI,
        -1.0 / 3.0,
        1e23,
        123_456_789.123_456_78,
    ];
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    while values.len() < 60 {
        seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        let x = Real::from_bits(seed);
        if x.is_finite() {
            values.push(x);
        }
    }
    let positions: Vec<Vector> = values
        .chunks(3)
        .filter(|c| c.len() == 3)
        .map(|c| Vector::new(c[0], c[1], c[2]))
        .collect();
    let flags = (0..positions.len()).map(|i| i % 3 == 0).collect();
    // Every field, filled with the same awkward values.
    let n = positions.len();
    let value = |i: usize| values[i % values.len()];
    let fields = ParticleFields {
        velocity: Some(positions.iter().rev().copied().collect()),
        displacement: Some(positions.clone()),
        strain: Some((0..n).map(value).collect()),
        damage: Some((0..n).map(|i| value(i + 7)).collect()),
        stress: Some(
            (0..n)
                .map(|i| [0, 1, 2, 3, 4, 5].map(|k| value(i + k)))
                .collect(),
        ),
    };
    let mut velocity_only = FrameBody::new("velocity only", [9, 9, 9], positions.clone());
    velocity_only.fields.velocity = Some(positions.clone());
    Frame {
        index: 42,
        step: 123_456_789_012,
        time: 0.1 + 0.7,
        dim: Dim::Three,
        extents: (Vector::splat(Real::MIN), Vector::splat(Real::MAX)),
        bodies: vec![
            FrameBody {
                name: "  Ball № 1 (rubber)  ".into(),
                color: [0, 128, 255],
                positions: positions.clone(),
                peripheral: Some(flags),
                fields,
            },
            velocity_only,
            FrameBody::new("", [255, 255, 255], Vec::new()),
            FrameBody::new("name with classes off", [1, 2, 3], positions),
        ],
    }
}

#[test]
fn plain_format_round_trips_bit_for_bit() {
    let frame = awkward_frame();
    let text = format_plain_frame(&frame).unwrap();
    assert!(text.starts_with("acme-frame 2\n"), "self-describing header");
    assert!(
        text.contains(
            "\ncolumns x y z class vx vy vz ux uy uz strain damage sxx syy szz syz sxz sxy\n"
        ),
        "the header line names every column"
    );
    assert!(text.contains("\ncolumns x y z vx vy vz\n"));
    assert!(text.ends_with("end\n"));
    let back = parse_plain_frame(&text).unwrap();
    assert_bit_equal(&frame, &back);

    let dir = Scratch::new("plain-roundtrip");
    let path = dir.path().join("f.txt");
    write_plain_frame(&frame, &path).unwrap();
    assert_bit_equal(&frame, &read_plain_frame(&path).unwrap());
    assert_eq!(dir.names(), vec!["f.txt"], "no temporary file left");
}

#[test]
fn plain_format_matches_the_documented_example() {
    // The example in the module doc and docs/frames.md, character for character.
    let frame = Frame {
        index: 42,
        step: 1000,
        time: 1.25e-3,
        dim: Dim::Three,
        extents: (Vector::splat(-0.1), Vector::splat(0.1)),
        bodies: vec![FrameBody {
            name: "sphere A".into(),
            color: [230, 60, 40],
            positions: vec![
                Vector::new(0.01, 0.0, -0.035),
                Vector::new(0.02, 0.0, -0.035),
            ],
            peripheral: Some(vec![true, false]),
            fields: ParticleFields {
                velocity: Some(vec![Vector::X, Vector::new(-0.5, 0.0, 0.0)]),
                damage: Some(vec![0.0, 0.25]),
                ..ParticleFields::default()
            },
        }],
    };
    let expected = "acme-frame 2\nindex 42\nstep 1000\ntime 1.25e-3\ndim 3\n\
        extents -1e-1 -1e-1 -1e-1 1e-1 1e-1 1e-1\nbodies 1\nbody 0\nname sphere A\n\
        color 230 60 40\nparticles 2\ncolumns x y z class vx vy vz damage\n\
        1e-2 0e0 -3.5e-2 p 1e0 0e0 0e0 0e0\n2e-2 0e0 -3.5e-2 i -5e-1 0e0 0e0 2.5e-1\nend\n";
    assert_eq!(format_plain_frame(&frame).unwrap(), expected);
    // Windows line endings read the same.
    let crlf = expected.replace('\n', "\r\n");
    assert_bit_equal(&frame, &parse_plain_frame(&crlf).unwrap());
    // Columns may come in any order.
    let shuffled = expected
        .replace("x y z class vx vy vz damage", "damage vx vy vz x y z class")
        .replace(
            "1e-2 0e0 -3.5e-2 p 1e0 0e0 0e0 0e0",
            "0e0 1e0 0e0 0e0 1e-2 0e0 -3.5e-2 p",
        )
        .replace(
            "2e-2 0e0 -3.5e-2 i -5e-1 0e0 0e0 2.5e-1",
            "2.5e-1 -5e-1 0e0 0e0 2e-2 0e0 -3.5e-2 i",
        );
    assert_bit_equal(&frame, &parse_plain_frame(&shuffled).unwrap());
}

#[test]
fn version_1_plain_files_still_read() {
    // The version-1 form of the documented example: classes after `particles`, no fields.
    let v1 = "acme-frame 1\nindex 42\nstep 1000\ntime 1.25e-3\ndim 3\n\
        extents -1e-1 -1e-1 -1e-1 1e-1 1e-1 1e-1\nbodies 2\nbody 0\nname sphere A\n\
        color 230 60 40\nparticles 2 classes\n1e-2 0e0 -3.5e-2 p\n2e-2 0e0 -3.5e-2 i\n\
        body 1\nname plain\ncolor 1 2 3\nparticles 1\n1e0 2e0 3e0\nend\n";
    let frame = parse_plain_frame(v1).unwrap();
    assert_eq!(frame.bodies[0].peripheral, Some(vec![true, false]));
    assert_eq!(frame.bodies[0].positions[1], Vector::new(0.02, 0.0, -0.035));
    assert_eq!(frame.bodies[1].positions, vec![Vector::new(1.0, 2.0, 3.0)]);
    assert!(frame.bodies.iter().all(|b| b.fields.selection().is_empty()));
    // A version-1 file has no `columns` line: one in it is an error, not a silent misreading.
    let mixed = v1.replace("particles 1\n", "particles 1\ncolumns x y z\n");
    assert!(matches!(
        parse_plain_frame(&mixed),
        Err(FrameError::Parse { line: 18, .. })
    ));
}

#[test]
fn truncated_or_foreign_plain_files_are_refused_with_the_line() {
    let text = format_plain_frame(&two_bodies(Dim::Two)).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // Cut anywhere before `end`: always an error, never a shorter frame.
    for cut in [1, 5, 9, 12, lines.len() / 2, lines.len() - 1] {
        let truncated = lines[..cut].join("\n");
        match parse_plain_frame(&truncated) {
            Err(FrameError::Parse { line, .. }) => assert!(line >= 1 && line <= cut + 1),
            other => panic!("cut at {cut}: expected a parse error, got {other:?}"),
        }
    }
    let cases = [
        ("hello\n", 1),
        ("acme-frame 3\n", 1),
        (&*text.replacen("columns x y z", "columns x y", 1), 0),
        (&*text.replacen("columns x y z", "columns x y z vx", 1), 0),
        (
            &*text.replacen("columns x y z", "columns x y z x y z", 1),
            0,
        ),
        (
            &*text.replacen("columns x y z", "columns x y z pressure", 1),
            0,
        ),
        (&*text.replacen("dim 2", "dim 4", 1), 5),
        (&*text.replacen(" p\n", " q\n", 1), 0),
        (&*text.replacen("particles", "particle", 1), 0),
        (&*format!("{text}extra\n"), lines.len() + 1),
        (&*text.replacen("time 0e0", "time NaN", 1), 4),
    ];
    for (bad, expected_line) in cases {
        match parse_plain_frame(bad) {
            Err(FrameError::Parse { line, .. }) => {
                if expected_line > 0 {
                    assert_eq!(line, expected_line, "{}", &bad[..bad.len().min(40)]);
                }
            }
            other => panic!("expected a parse error, got {other:?}"),
        }
    }
}

#[test]
fn a_nan_position_is_never_written_and_names_body_and_particle() {
    let mut frame = two_bodies(Dim::Three);
    frame.index = 7;
    frame.bodies[1].positions[13].y = Real::NAN;
    let dir = Scratch::new("nan");
    let mut writer = FrameWriter::create(dir.path(), FrameOptions::default()).unwrap();
    match writer.write(&frame) {
        Err(FrameError::NonFinitePosition {
            frame: 7,
            body_index: 1,
            body,
            particle: 13,
            ..
        }) => assert_eq!(body, "right"),
        other => panic!("expected NonFinitePosition, got {other:?}"),
    }
    assert!(dir.names().is_empty(), "nothing written: {:?}", dir.names());
    assert!(matches!(
        render_png(&frame, &PngOptions::default()),
        Err(FrameError::NonFinitePosition { .. })
    ));
    frame.bodies[1].positions[13].y = Real::INFINITY;
    assert!(format_plain_frame(&frame).is_err());
}

#[test]
fn inconsistent_frames_are_refused_naming_the_field() {
    let mut frame = two_bodies(Dim::Two);
    frame.bodies[0].peripheral.as_mut().unwrap().pop();
    match frame.validate() {
        Err(FrameError::BadFrame { field, .. }) => assert_eq!(field, "bodies[0].peripheral"),
        other => panic!("{other:?}"),
    }
    let mut frame = two_bodies(Dim::Two);
    frame.bodies[1].name = "two\nlines".into();
    match frame.validate() {
        Err(FrameError::BadFrame { field, .. }) => assert_eq!(field, "bodies[1].name"),
        other => panic!("{other:?}"),
    }
    let mut frame = two_bodies(Dim::Two);
    frame.extents.0.x = 1.0;
    match frame.validate() {
        Err(FrameError::BadFrame { field, .. }) => assert_eq!(field, "extents"),
        other => panic!("{other:?}"),
    }
}

// ---------------------------------------------------------------- writer

#[test]
fn writer_refuses_a_directory_with_earlier_frames_unless_overwrite() {
    let dir = Scratch::new("existing");
    let mut first = FrameWriter::create(dir.path(), FrameOptions::default()).unwrap();
    for i in 0..3 {
        let mut f = two_bodies(Dim::Two);
        f.index = i;
        first.write(&f).unwrap();
    }
    first.finish().unwrap();
    fs::write(dir.path().join("notes.md"), "user's own file").unwrap();

    match FrameWriter::create(dir.path(), FrameOptions::default()) {
        Err(FrameError::ExistingFrames { dir: d, count, .. }) => {
            assert_eq!(d, dir.path());
            assert_eq!(count, 7, "3 txt + 3 vtu + pvd");
        }
        other => panic!("expected ExistingFrames, got {other:?}"),
    }
    let msg = FrameWriter::create(dir.path(), FrameOptions::default())
        .unwrap_err()
        .to_string();
    assert!(msg.contains(&dir.path().display().to_string()), "{msg}");

    // Overwrite: the earlier run's frames go, the user's file stays, the runs never mix.
    let options = FrameOptions {
        overwrite: true,
        ..FrameOptions::default()
    };
    let mut second = FrameWriter::create(dir.path(), options).unwrap();
    second.write(&two_bodies(Dim::Two)).unwrap();
    second.finish().unwrap();
    assert_eq!(
        dir.names(),
        vec![
            "frame_000000.txt",
            "frame_000000.vtu",
            "frames.pvd",
            "notes.md"
        ]
    );
}

#[test]
fn leftover_temporary_files_are_not_frames_and_are_cleaned() {
    let dir = Scratch::new("leftover");
    fs::write(dir.path().join(".frame_000003.vtu.tmp"), "half a frame").unwrap();
    fs::write(dir.path().join(".frames.gif.tmp"), "half a gif").unwrap();
    let writer = FrameWriter::create(dir.path(), plain_only()).unwrap();
    assert!(dir.names().is_empty(), "{:?}", dir.names());
    drop(writer);
}

#[test]
fn writer_writes_numbered_files_a_valid_pvd_and_vtu_that_vtkio_reads_back() {
    let dir = Scratch::new("formats");
    let options = FrameOptions {
        formats: FrameFormats {
            plain: true,
            vtk: true,
            png: Some(PngOptions {
                width: 160,
                height: 120,
                ..PngOptions::default()
            }),
            gif: None,
            vtk_compression: VtkCompression::default(),
        },
        ..FrameOptions::default()
    };
    let mut writer = FrameWriter::create(dir.path(), options).unwrap();
    let times = [0.0, 2.5e-4, 5.0e-4];
    for (i, &t) in times.iter().enumerate() {
        let mut f = two_bodies(Dim::Three);
        f.index = i as u64;
        f.step = 10 * i as u64;
        f.time = t;
        for p in &mut f.bodies[0].positions {
            p.x += t;
        }
        writer.write(&f).unwrap();
        // After every frame the index is complete and lists exactly the frames so far.
        let pvd = fs::read_to_string(dir.path().join("frames.pvd")).unwrap();
        assert_eq!(pvd.matches("<DataSet ").count(), i + 1);
        assert!(pvd.trim_end().ends_with("</VTKFile>"));
    }
    let summary = writer.finish().unwrap();
    assert_eq!(summary.frames_written, 3);
    assert_eq!(summary.files.len(), 9);
    assert!(summary.files.iter().all(|p| p.exists()));
    assert_eq!(
        summary.pvd.as_deref(),
        Some(&*dir.path().join("frames.pvd"))
    );
    let mut expected: Vec<String> = (0..3)
        .flat_map(|i| ["png", "txt", "vtu"].map(|e| format!("frame_{i:06}.{e}")))
        .collect();
    expected.push("frames.pvd".into());
    assert_eq!(
        dir.names(),
        expected,
        "numbered files and no temporary files"
    );

    // The index: the right files with the right times (exact).
    let pvd = fs::read_to_string(dir.path().join("frames.pvd")).unwrap();
    assert!(pvd.contains("type=\"Collection\""));
    for (i, &t) in times.iter().enumerate() {
        let line = pvd
            .lines()
            .find(|l| l.contains(&format!("file=\"frame_{i:06}.vtu\"")))
            .unwrap();
        let ts = line
            .split("timestep=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        assert_eq!(ts.parse::<Real>().unwrap().to_bits(), t.to_bits());
    }

    // The VTU, read back by vtkio: every particle, exact coordinates, the point data.
    let frame = {
        let mut f = two_bodies(Dim::Three);
        f.index = 2;
        f.time = times[2];
        for p in &mut f.bodies[0].positions {
            p.x += times[2];
        }
        f
    };
    let vtk = vtkio::Vtk::import(dir.path().join("frame_000002.vtu")).unwrap();
    let vtkio::model::DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("not an unstructured grid");
    };
    let piece = pieces[0].load_piece_data(None).unwrap();
    let points: Vec<f64> = piece.points.cast_into().unwrap();
    let all: Vec<Vector> = frame
        .bodies
        .iter()
        .flat_map(|b| b.positions.clone())
        .collect();
    assert_eq!(points.len(), 3 * all.len());
    for (p, c) in all.iter().zip(points.chunks(3)) {
        assert_eq!(bits(*p), [c[0].to_bits(), c[1].to_bits(), c[2].to_bits()]);
    }
    assert_eq!(piece.cells.types.len(), all.len());
    assert!(
        piece
            .cells
            .types
            .iter()
            .all(|t| *t == vtkio::model::CellType::Vertex)
    );
    let names: Vec<&str> = piece.data.point.iter().map(|a| a.name()).collect();
    assert_eq!(names, vec!["body", "color", "peripheral"]);
    let array = |name: &str| -> Vec<f64> {
        let a = piece.data.point.iter().find(|a| a.name() == name).unwrap();
        let vtkio::model::Attribute::DataArray(d) = a else {
            panic!()
        };
        d.data.cast_into().unwrap()
    };
    let n0 = frame.bodies[0].positions.len();
    let body = array("body");
    assert!(body[..n0].iter().all(|&b| b == 0.0) && body[n0..].iter().all(|&b| b == 1.0));
    let color = array("color");
    assert_eq!(&color[..3], &[210.0, 50.0, 40.0]);
    assert_eq!(&color[3 * n0..3 * n0 + 3], &[40.0, 90.0, 210.0]);
    let peripheral = array("peripheral");
    let flags: Vec<f64> = frame
        .bodies
        .iter()
        .flat_map(|b| b.peripheral.clone().unwrap())
        .map(|f| if f { 1.0 } else { 0.0 })
        .collect();
    assert_eq!(peripheral, flags);

    // The PNG decodes at the requested size.
    let png = image::open(dir.path().join("frame_000001.png")).unwrap();
    assert_eq!((png.width(), png.height()), (160, 120));
}

#[test]
fn an_empty_scene_writes_valid_files() {
    let dir = Scratch::new("empty");
    let mut writer = FrameWriter::create(dir.path(), FrameOptions::default()).unwrap();
    let frame = Frame {
        index: 0,
        step: 0,
        time: 0.0,
        dim: Dim::Three,
        extents: (Vector::ZERO, Vector::ONE),
        bodies: Vec::new(),
    };
    writer.write(&frame).unwrap();
    writer.finish().unwrap();
    assert_bit_equal(
        &frame,
        &read_plain_frame(&dir.path().join("frame_000000.txt")).unwrap(),
    );
    let vtk = vtkio::Vtk::import(dir.path().join("frame_000000.vtu")).unwrap();
    let vtkio::model::DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("not an unstructured grid");
    };
    assert_eq!(pieces[0].load_piece_data(None).unwrap().num_points(), 0);
}

#[test]
fn writer_refuses_an_index_that_would_replace_a_frame_of_this_run() {
    let dir = Scratch::new("order");
    let mut writer = FrameWriter::create(dir.path(), plain_only()).unwrap();
    let mut f = two_bodies(Dim::Two);
    f.index = 5;
    writer.write(&f).unwrap();
    assert!(matches!(
        writer.write(&f),
        Err(FrameError::IndexNotIncreasing { index: 5, last: 5 })
    ));
    f.index = 4;
    assert!(writer.write(&f).is_err());
    f.index = 9;
    writer.write(&f).unwrap();
    assert_eq!(writer.frames_written(), 2);
}

#[test]
fn bad_writer_options_are_refused_naming_the_field() {
    let dir = Scratch::new("bad-options");
    let field_of = |options: FrameOptions| match FrameWriter::create(dir.path(), options) {
        Err(FrameError::BadOption { field, .. }) => field,
        other => panic!("expected BadOption, got {other:?}"),
    };
    let none = FrameOptions {
        formats: FrameFormats {
            plain: false,
            vtk: false,
            png: None,
            gif: None,
            vtk_compression: VtkCompression::default(),
        },
        ..FrameOptions::default()
    };
    assert_eq!(field_of(none), "FrameOptions::formats");
    let mut zero_width = FrameOptions::default();
    zero_width.formats.png = Some(PngOptions {
        width: 0,
        ..PngOptions::default()
    });
    assert_eq!(field_of(zero_width), "PngOptions::width");
    let mut no_delay = FrameOptions::default();
    no_delay.formats.gif = Some(GifOptions {
        frame_delay_ms: 0,
        ..GifOptions::default()
    });
    assert_eq!(field_of(no_delay), "GifOptions::frame_delay_ms");
    let mut stride = FrameOptions::default();
    stride.formats.gif = Some(GifOptions {
        every_nth: 0,
        ..GifOptions::default()
    });
    assert_eq!(field_of(stride), "GifOptions::every_nth");
}

#[test]
fn gif_holds_every_nth_frame_and_a_dropped_writer_leaves_no_temporary_file() {
    let dir = Scratch::new("gif");
    let gif = GifOptions {
        render: PngOptions {
            width: 64,
            height: 48,
            ..PngOptions::default()
        },
        frame_delay_ms: 40,
        every_nth: 2,
    };
    let options = FrameOptions {
        formats: FrameFormats {
            plain: false,
            vtk: false,
            png: None,
            gif: Some(gif),
            vtk_compression: VtkCompression::default(),
        },
        ..FrameOptions::default()
    };
    let mut writer = FrameWriter::create(dir.path(), options).unwrap();
    for i in 0..5 {
        let mut f = two_bodies(Dim::Two);
        f.index = i;
        for p in &mut f.bodies[0].positions {
            p.x += 0.004 * i as Real;
        }
        writer.write(&f).unwrap();
    }
    assert!(
        !dir.path().join("frames.gif").exists(),
        "complete only at finish"
    );
    let summary = writer.finish().unwrap();
    let path = summary.gif.unwrap();
    assert_eq!(dir.names(), vec!["frames.gif"]);
    use image::AnimationDecoder;
    let decoder = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(
        fs::File::open(&path).unwrap(),
    ))
    .unwrap();
    let frames = decoder.into_frames().collect_frames().unwrap();
    assert_eq!(frames.len(), 3, "frames 0, 2, 4");
    assert_eq!(frames[0].buffer().dimensions(), (64, 48));
    assert_eq!(frames[0].delay().numer_denom_ms(), (40, 1));

    // A run that fails before finish: no half GIF, no temporary file.
    let dir = Scratch::new("gif-dropped");
    let mut writer = FrameWriter::create(dir.path(), options).unwrap();
    writer.write(&two_bodies(Dim::Two)).unwrap();
    assert_eq!(dir.names(), vec![".frames.gif.tmp"]);
    drop(writer);
    assert!(dir.names().is_empty(), "{:?}", dir.names());
}

// ---------------------------------------------------------------- rendering

fn small(width: u32, height: u32) -> PngOptions {
    PngOptions {
        width,
        height,
        outline: false,
        ..PngOptions::default()
    }
}

#[test]
fn image_has_the_requested_size_and_every_body_color_appears_2d() {
    let frame = two_bodies(Dim::Two);
    let image = render_png(&frame, &small(300, 170)).unwrap();
    assert_eq!(image.dimensions(), (300, 170));
    for body in &frame.bodies {
        let n = image.pixels().filter(|p| p.0 == body.color).count();
        // Each disc of radius 0.05 covers about π·0.05²·scale² pixels; scale ≈ 300·0.9/0.24.
        assert!(n > 1000, "{}: {n} pixels", body.name);
    }
}

#[test]
fn every_body_color_appears_3d_shaded() {
    // Shading scales a color, so a body's pixels keep its dominant channel.
    let frame = two_bodies(Dim::Three);
    for view in [View::Auto, View::Xy, View::Xz, View::Yz, View::Oblique] {
        let options = PngOptions {
            view,
            ..small(200, 150)
        };
        let image = render_png(&frame, &options).unwrap();
        let reddish = image
            .pixels()
            .filter(|p| {
                let [r, _, b] = p.0.map(u32::from);
                r > 2 * b && r > 40 && p.0 != [255; 3]
            })
            .count();
        let bluish = image
            .pixels()
            .filter(|p| {
                let [r, _, b] = p.0.map(u32::from);
                b > 2 * r && b > 40 && p.0 != [255; 3]
            })
            .count();
        if view == View::Yz {
            // Seen from +x the right (blue) sphere hides the left one entirely.
            assert!(reddish == 0 && bluish > 500, "{view:?}: {reddish} {bluish}");
        } else {
            assert!(
                reddish > 500 && bluish > 500,
                "{view:?}: {reddish} {bluish}"
            );
        }
        // Depth shading: a body's pixels are not all one shade.
        let mut shades: Vec<[u8; 3]> = image.pixels().map(|p| p.0).collect();
        shades.sort_unstable();
        shades.dedup();
        assert!(shades.len() > 50, "{view:?}: {} shades", shades.len());
    }
}

#[test]
fn an_empty_scene_renders_the_background_only() {
    let mut frame = two_bodies(Dim::Three);
    frame.bodies.clear();
    for (background, rgb) in [
        (Background::White, [255; 3]),
        (Background::Dark, [24, 24, 28]),
    ] {
        let options = PngOptions {
            background,
            ..small(64, 64)
        };
        let image = render_png(&frame, &options).unwrap();
        assert!(image.pixels().all(|p| p.0 == rgb), "{background:?}");
        // With the outline on, only the outline is added.
        let outlined = render_png(
            &frame,
            &PngOptions {
                outline: true,
                ..options
            },
        )
        .unwrap();
        let other = outlined.pixels().filter(|p| p.0 != rgb).count();
        assert!(other > 100 && other < 64 * 64 / 4, "{other} outline pixels");
    }
}

#[test]
fn a_particle_lands_at_the_expected_pixel() {
    // 2D extents [-1, 1]², 100 × 100 image: margin 5 px, so 90 px span 2 m, 45 px/m, centre at
    // pixel coordinate (50, 50), y downwards. (0.5, 0.5) → (72.5, 27.5) → pixel (72, 27).
    // (−1, −1), the lower left corner of the extents → (5, 95) → pixel (5, 95).
    let frame = Frame {
        index: 0,
        step: 0,
        time: 0.0,
        dim: Dim::Two,
        extents: (Vector::new(-1.0, -1.0, 0.0), Vector::new(1.0, 1.0, 0.0)),
        bodies: vec![
            FrameBody::new("a", [10, 200, 30], vec![Vector::new(0.5, 0.5, 0.0)]),
            FrameBody::new("b", [200, 10, 30], vec![Vector::new(-1.0, -1.0, 0.0)]),
        ],
    };
    let options = PngOptions {
        point_radius_px: Some(0.4),
        ..small(100, 100)
    };
    let camera = Camera::fit(&frame, &options).unwrap();
    assert_eq!(camera.scale, 45.0);
    let image = render_png(&frame, &options).unwrap();
    assert_eq!(image.get_pixel(72, 27).0, [10, 200, 30]);
    assert_eq!(image.get_pixel(5, 95).0, [200, 10, 30]);
    let colored = image.pixels().filter(|p| p.0 != [255; 3]).count();
    assert_eq!(
        colored, 2,
        "a radius under half a pixel draws one pixel each"
    );

    // Wide image, 3D scene, Xz view: the extents' z range maps to rows, x to columns, and the
    // aspect ratio is kept (height limits: 200 − 2·10 = 180 px for 2 m in z → 90 px/m).
    let mut frame3 = frame.clone();
    frame3.dim = Dim::Three;
    frame3.extents = (Vector::splat(-1.0), Vector::splat(1.0));
    frame3.bodies = vec![FrameBody::new(
        "c",
        [0, 0, 250],
        vec![Vector::new(0.5, 0.3, -0.5)],
    )];
    let options = PngOptions {
        view: View::Xz,
        point_radius_px: Some(0.4),
        ..small(400, 200)
    };
    let camera = Camera::fit(&frame3, &options).unwrap();
    assert_eq!(camera.scale, 90.0);
    // x = 200 + 0.5·90 = 245, y = 100 + 0.5·90 = 145.
    let (x, y, _) = camera.project(Vector::new(0.5, 0.3, -0.5));
    assert_eq!((x, y), (245.0, 145.0));
    let image = render_png(&frame3, &options).unwrap();
    let p = image.get_pixel(245, 145).0;
    assert!(p[2] > 100 && p[0] == 0 && p[1] == 0, "{p:?}");
}

#[test]
fn a_nearer_particle_hides_a_farther_one() {
    // Xy view looks down −z: the body at larger z is in front, whatever the drawing order.
    let make = |front_first: bool| {
        let back = FrameBody::new("back", [250, 0, 0], vec![Vector::new(0.0, 0.0, -0.5)]);
        let front = FrameBody::new("front", [0, 0, 250], vec![Vector::new(0.0, 0.0, 0.5)]);
        Frame {
            index: 0,
            step: 0,
            time: 0.0,
            dim: Dim::Three,
            extents: (Vector::splat(-1.0), Vector::splat(1.0)),
            bodies: if front_first {
                vec![front, back]
            } else {
                vec![back, front]
            },
        }
    };
    let options = PngOptions {
        view: View::Xy,
        point_radius_px: Some(8.0),
        ..small(64, 64)
    };
    for front_first in [true, false] {
        let image = render_png(&make(front_first), &options).unwrap();
        let p = image.get_pixel(32, 32).0;
        assert!(p[2] > 0 && p[0] == 0, "front_first = {front_first}: {p:?}");
    }
}

#[test]
fn bad_render_options_are_refused_naming_the_field() {
    let frame = two_bodies(Dim::Two);
    for (options, field) in [
        (small(0, 10), "PngOptions::width"),
        (small(10, 0), "PngOptions::height"),
        (small(PngOptions::MAX_SIDE + 1, 10), "PngOptions::width"),
        (
            PngOptions {
                point_radius_px: Some(-1.0),
                ..small(10, 10)
            },
            "PngOptions::point_radius_px",
        ),
        (
            PngOptions {
                point_radius_px: Some(f32::NAN),
                ..small(10, 10)
            },
            "PngOptions::point_radius_px",
        ),
    ] {
        match render_png(&frame, &options) {
            Err(FrameError::BadOption { field: f, .. }) => assert_eq!(f, field),
            other => panic!("expected BadOption, got {other:?}"),
        }
    }
}

/// Renders the two-spheres and two-circles scenes; with `ACME_FRAMES_OUT=<dir>` the PNGs are
/// kept there for a person to look at.
#[test]
fn two_spheres_and_two_circles_render_for_a_person() {
    let keep = std::env::var_os("ACME_FRAMES_OUT").map(PathBuf::from);
    for (dim, name) in [(Dim::Three, "two_spheres"), (Dim::Two, "two_circles")] {
        let frame = two_bodies(dim);
        let image = render_png(&frame, &PngOptions::default()).unwrap();
        assert_eq!(image.dimensions(), (800, 600));
        if let Some(dir) = &keep {
            fs::create_dir_all(dir).unwrap();
            image.save(dir.join(format!("{name}.png"))).unwrap();
            for (view, tag) in [(View::Xy, "xy"), (View::Xz, "xz"), (View::Yz, "yz")] {
                let options = PngOptions {
                    view,
                    background: Background::Dark,
                    ..PngOptions::default()
                };
                if dim == Dim::Three {
                    render_png(&frame, &options)
                        .unwrap()
                        .save(dir.join(format!("{name}_{tag}_dark.png")))
                        .unwrap();
                }
            }
        }
    }
}

// ---------------------------------------------------------------- progress

#[test]
fn progress_eta_follows_a_moved_end_time() {
    let mut progress = Progress::hidden(2.0e-3).unwrap();
    progress.update(0, 0.0);
    std::thread::sleep(std::time::Duration::from_millis(20));
    progress.update(500, 1.0e-3);
    let to_end = progress.eta_seconds().unwrap();
    // The run learns it stops at 1.5 ms: half the simulated time left, so half the ETA.
    progress.set_end_time(1.5e-3);
    assert_eq!(progress.end_time(), 1.5e-3);
    let sooner = progress.eta_seconds().unwrap();
    assert!(
        (sooner / to_end - 0.5).abs() < 0.02,
        "{sooner} s against {to_end} s"
    );
    assert!(progress.message().contains("/ 1.5000e-3 s"));
    // At the end: nothing left. A bad end is ignored.
    progress.set_end_time(1.0e-3);
    assert_eq!(progress.eta_seconds(), Some(0.0));
    for bad in [0.0, -1.0, Real::NAN, Real::INFINITY] {
        progress.set_end_time(bad);
        assert_eq!(progress.end_time(), 1.0e-3);
    }
}

#[test]
fn progress_reports_time_rate_and_frames_and_refuses_a_bad_end_time() {
    let mut progress = Progress::hidden(2.0e-3).unwrap();
    assert!(progress.is_hidden());
    progress.update(0, 0.0);
    progress.update(500, 1.0e-3);
    progress.set_frames_written(12);
    let msg = progress.message();
    assert!(msg.contains("1.0000e-3 / 2.0000e-3 s"), "{msg}");
    assert!(
        msg.contains("step 500") && msg.contains("12 frames"),
        "{msg}"
    );
    assert!(progress.steps_per_second() > 0.0);
    // Half the simulated time done: the time left is about the time taken so far.
    let eta = progress
        .eta_seconds()
        .expect("an estimate once the run advanced");
    assert!(eta >= 0.0 && msg.contains("ETA"), "{msg}");
    progress.finish();

    for bad in [0.0, -1.0, Real::NAN, Real::INFINITY] {
        assert!(matches!(
            Progress::new(bad, ProgressOptions::default()),
            Err(FrameError::BadOption {
                field: "Progress::end_time",
                ..
            })
        ));
    }
    let quiet = Progress::new(1.0, ProgressOptions { quiet: true }).unwrap();
    assert!(quiet.is_hidden());
    // Under a test harness stderr is usually not a terminal, or CI is set: then hidden too.
    use std::io::IsTerminal;
    let ci = std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "0" && v != "false");
    if ci || !std::io::stderr().is_terminal() {
        assert!(
            Progress::new(1.0, ProgressOptions::default())
                .unwrap()
                .is_hidden()
        );
    }
}

#[test]
fn outline_edges_have_no_gaps() {
    // 2D extents [-1, 1]² in 100 × 100: the box runs from pixel 5 to pixel 95 on both axes.
    let frame = Frame {
        index: 0,
        step: 0,
        time: 0.0,
        dim: Dim::Two,
        extents: (Vector::new(-1.0, -1.0, 0.0), Vector::new(1.0, 1.0, 0.0)),
        bodies: Vec::new(),
    };
    let options = PngOptions {
        outline: true,
        ..small(100, 100)
    };
    let image = render_png(&frame, &options).unwrap();
    let ink = |x: u32, y: u32| image.get_pixel(x, y).0 != [255; 3];
    for i in 5..=95 {
        assert!(
            ink(i, 5) && ink(i, 95) && ink(5, i) && ink(95, i),
            "gap at {i}"
        );
    }
    let inked = image.pixels().filter(|p| p.0 != [255; 3]).count();
    assert_eq!(inked, 4 * 90, "one pixel wide");
}

/// Timing of one large frame in every format (not a check; run with
/// `cargo test -p acme-io --test io -- --ignored --nocapture timing`).
#[test]
#[ignore = "timing report, not a check"]
fn timing_of_a_sphere60_frame() {
    use std::time::Instant;
    // Two `sphere60` lattices: the cells of a 60³ grid whose centre is strictly inside a radius
    // of 30 cells (113 104 particles each, issue 4).
    let mut frame = two_bodies(Dim::Three);
    for (body, x) in frame.bodies.iter_mut().zip([-0.5, 0.5]) {
        body.positions.clear();
        for k in 0..60 {
            for j in 0..60 {
                for i in 0..60 {
                    let c = (Vector::new(i as Real, j as Real, k as Real) + 0.5) / 60.0 - 0.5;
                    if c.length() < 0.5 {
                        body.positions.push(c + Vector::new(x, 0.0, 0.0));
                    }
                }
            }
        }
        assert_eq!(body.positions.len(), 113_104);
        body.peripheral = Some(vec![false; body.positions.len()]);
    }
    frame.extents = (Vector::new(-1.1, -0.6, -0.6), Vector::new(1.1, 0.6, 0.6));
    let n = frame.particle_count();
    let t = Instant::now();
    let image = render_png(&frame, &PngOptions::default()).unwrap();
    println!("{n} particles: render 800x600 in {:?}", t.elapsed());
    drop(image);
    let off = FrameFormats {
        plain: false,
        vtk: false,
        png: None,
        gif: None,
        vtk_compression: VtkCompression::default(),
    };
    let cases = [
        ("plain", FrameFormats { plain: true, ..off }),
        ("vtu + pvd", FrameFormats { vtk: true, ..off }),
        (
            "png 800x600",
            FrameFormats {
                png: Some(PngOptions::default()),
                ..off
            },
        ),
        (
            "gif 320x240",
            FrameFormats {
                gif: Some(GifOptions::default()),
                ..off
            },
        ),
    ];
    for (label, formats) in cases {
        let dir = Scratch::new("timing");
        let t = Instant::now();
        let mut writer = FrameWriter::create(
            dir.path(),
            FrameOptions {
                formats,
                ..FrameOptions::default()
            },
        )
        .unwrap();
        writer.write(&frame).unwrap();
        let summary = writer.finish().unwrap();
        let elapsed = t.elapsed();
        let bytes: u64 = summary
            .files
            .iter()
            .chain(&summary.gif)
            .map(|p| fs::metadata(p).unwrap().len())
            .sum();
        println!(
            "  {label}: {elapsed:?} with fsync, {:.2} MB ({:.1} B/particle)",
            bytes as f64 / 1e6,
            bytes as f64 / n as f64
        );
    }
}

/// Issue 14: a directory that exists but cannot be written is refused when the writer is
/// made, naming it, not at the first frame (`/sys` is read-only even for root on Linux).
#[cfg(target_os = "linux")]
#[test]
fn an_unwritable_directory_is_refused_at_create() {
    let dir = Path::new("/sys");
    if !dir.is_dir() {
        return;
    }
    match FrameWriter::create(dir, FrameOptions::default()) {
        Err(FrameError::Io { path, .. }) => assert_eq!(path, dir),
        Err(other) => panic!("{other}"),
        Ok(_) => panic!("/sys accepted as a frame directory"),
    }
}
