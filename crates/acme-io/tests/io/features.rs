//! What each feature adds, and what a build without it does: a format whose feature is off is
//! refused naming the option and the feature; a progress bar without its feature draws nothing.

#[cfg(not(all(feature = "vtk", feature = "png")))]
use acme_io::{FrameError, FrameWriter};
use acme_io::{FrameFormats, FrameOptions, FrameSchedule, Recorder, RecorderOptions};

use crate::Scratch;

#[test]
fn default_formats_are_plain_and_vtk_when_compiled() {
    let f = FrameFormats::default();
    assert!(f.plain);
    assert_eq!(f.vtk, cfg!(feature = "vtk"));
    assert_eq!((f.png, f.gif), (None, None));
    // So the default options work in every build.
    let dir = Scratch::new("features-default");
    acme_io::FrameWriter::create(dir.path(), FrameOptions::default()).unwrap();
}

#[cfg(not(feature = "vtk"))]
#[test]
fn vtk_frames_need_feature_vtk() {
    let dir = Scratch::new("features-vtk");
    let mut options = FrameOptions::default();
    options.formats.vtk = true;
    match FrameWriter::create(dir.path(), options) {
        Err(FrameError::FeatureDisabled { field, feature }) => {
            assert_eq!((field, feature), ("FrameFormats::vtk", "vtk"));
        }
        other => panic!("expected FeatureDisabled, got {other:?}"),
    }
    assert!(dir.names().is_empty());
}

#[cfg(not(feature = "png"))]
#[test]
fn png_frames_and_the_gif_need_feature_png() {
    let dir = Scratch::new("features-png");
    let mut png = FrameOptions::default();
    png.formats.png = Some(acme_io::PngOptions::default());
    let mut gif = FrameOptions::default();
    gif.formats.gif = Some(acme_io::GifOptions::default());
    for (options, expected) in [(png, "FrameFormats::png"), (gif, "FrameFormats::gif")] {
        match FrameWriter::create(dir.path(), options) {
            Err(FrameError::FeatureDisabled { field, feature }) => {
                assert_eq!((field, feature), (expected, "png"));
            }
            other => panic!("expected FeatureDisabled, got {other:?}"),
        }
    }
}

/// With or without the bar compiled in, a recorder asked for one works.
#[test]
fn a_progress_bar_is_accepted_in_every_build() {
    let mut options = RecorderOptions::new(FrameSchedule::every_steps(1));
    options.progress = Some(acme_io::ProgressOptions::default());
    options.end_time = Some(1.0);
    let recorder = Recorder::without_frames(options).unwrap();
    recorder.finish().unwrap();
}

#[cfg(feature = "png")]
#[test]
fn write_png_writes_what_render_png_draws() {
    use acme_io::{Frame, FrameBody, PngOptions, render_png, write_png, write_png_image};
    use acme_shape::{Dim, Vector};
    let dir = Scratch::new("features-write-png");
    let frame = Frame {
        index: 0,
        step: 0,
        time: 0.0,
        dim: Dim::Two,
        extents: (Vector::new(-1.0, -1.0, 0.0), Vector::new(1.0, 1.0, 0.0)),
        bodies: vec![FrameBody::new(
            "disc",
            [200, 40, 40],
            vec![Vector::ZERO, Vector::new(0.5, 0.2, 0.0)],
        )],
    };
    let options = PngOptions {
        width: 80,
        height: 60,
        ..PngOptions::default()
    };
    let drawn = render_png(&frame, &options).unwrap();
    write_png(&frame, &options, dir.path().join("a.png")).unwrap();
    write_png_image(&drawn, dir.path().join("b.png")).unwrap();
    assert_eq!(
        dir.names(),
        vec!["a.png", "b.png"],
        "no temporary file left"
    );
    for name in ["a.png", "b.png"] {
        let back = acme_io::image::open(dir.path().join(name))
            .unwrap()
            .into_rgb8();
        assert_eq!(back, drawn, "{name}");
    }
    // Byte for byte what the image crate's own `save` writes.
    drawn.save(dir.path().join("c.png")).unwrap();
    assert_eq!(
        std::fs::read(dir.path().join("a.png")).unwrap(),
        std::fs::read(dir.path().join("c.png")).unwrap()
    );

    // The recorder's PNG goes into its directory; without frames, nowhere.
    let mut ro = RecorderOptions::new(FrameSchedule::every_steps(1));
    ro.formats = FrameFormats {
        plain: true,
        vtk: false,
        png: None,
        gif: None,
        ..FrameFormats::default()
    };
    let out = Scratch::new("features-recorder-png");
    let mut recorder = Recorder::create(out.path(), ro).unwrap();
    let path = recorder.write_png(&frame, "end.png", &options).unwrap();
    assert_eq!(path, Some(out.path().join("end.png")));
    assert_eq!(out.names(), vec!["end.png"]);
    let summary = recorder.finish().unwrap();
    // The summary lists the picture and says where the frames went.
    assert_eq!(summary.pictures, vec![out.path().join("end.png")]);
    let line = summary.to_string();
    assert!(
        line.starts_with("wrote 0 frames to ") && line.ends_with("end.png"),
        "{line}"
    );
    let mut none = Recorder::without_frames(ro).unwrap();
    assert_eq!(none.write_png(&frame, "end.png", &options).unwrap(), None);
    assert_eq!(none.finish().unwrap().to_string(), "wrote no frames");
}
