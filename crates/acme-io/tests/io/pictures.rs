//! Pictures of a field (colour map and legend) and plots against time.

use acme_io::{ColorBy, ColorMap, Frame, FrameBody, FrameError, PngOptions, View, render_png};
use acme_shape::{Dim, Real, Vector};

/// A 2D row of 11 particles along x, damage rising 0, 0.1, ..., 1, speed 0 to 2 m/s.
fn row() -> Frame {
    let positions: Vec<Vector> = (0..11).map(|i| Vector::new(i as Real, 0.0, 0.0)).collect();
    let mut body = FrameBody::new("row", [200, 0, 0], positions);
    body.fields.damage = Some((0..11).map(|i| i as Real / 10.0).collect());
    body.fields.velocity = Some(
        (0..11)
            .map(|i| Vector::new(0.0, 0.2 * i as Real, 0.0))
            .collect(),
    );
    Frame {
        index: 0,
        step: 0,
        time: 0.0,
        dim: Dim::Two,
        extents: (Vector::new(-1.0, -3.0, 0.0), Vector::new(11.0, 3.0, 0.0)),
        bodies: vec![body],
    }
}

#[test]
fn particles_take_the_colour_map_of_their_field_and_the_legend_shows_it() {
    let frame = row();
    let options = PngOptions {
        point_radius_px: Some(3.0),
        ..PngOptions::new(600, 400, View::Xy).colored_by(ColorBy::Damage)
    };
    let image = render_png(&frame, &options).unwrap();
    let camera = acme_io::Camera::fit(&frame, &options).unwrap();
    for (i, p) in frame.bodies[0].positions.iter().enumerate() {
        let (x, y, _) = camera.project(*p);
        let pixel = image.get_pixel(x as u32, y as u32).0;
        // Damage runs 0 to 1, the default range: particle i is at i/10 of the map.
        assert_eq!(
            pixel,
            ColorMap::Viridis.at(i as Real / 10.0),
            "particle {i}"
        );
    }
    // The scene (its extents end at x = 11) is fitted left of the legend, in the right third,
    // which holds the whole map.
    let scene_end = camera.project(Vector::new(11.0, 0.0, 0.0)).0;
    assert!(scene_end < 400.0, "{scene_end}");
    let legend: Vec<[u8; 3]> = image
        .enumerate_pixels()
        .filter(|(x, _, _)| f64::from(*x) > scene_end)
        .map(|(_, _, p)| p.0)
        .collect();
    for t in [0.0, 0.5, 1.0] {
        let c = ColorMap::Viridis.at(t);
        assert!(legend.contains(&c), "the legend shows the map at {t}");
    }
    // Without the legend the scene takes the whole width.
    let bare = PngOptions {
        legend: false,
        ..options
    };
    let wide = acme_io::Camera::fit(&frame, &bare).unwrap();
    assert!(wide.scale > camera.scale);
}

#[test]
fn a_given_range_is_used_for_every_frame_and_strain_is_symmetric_about_zero() {
    let frame = row();
    // Speed from 0 to the largest, 2 m/s, unless a range is given.
    assert_eq!(ColorBy::Speed.range(&frame).unwrap(), Some((0.0, 2.0)));
    let options = PngOptions {
        point_radius_px: Some(3.0),
        color_range: Some((0.0, 4.0)),
        ..PngOptions::new(600, 400, View::Xy).colored_by(ColorBy::Speed)
    };
    let image = render_png(&frame, &options).unwrap();
    let camera = acme_io::Camera::fit(&frame, &options).unwrap();
    let (x, y, _) = camera.project(frame.bodies[0].positions[10]);
    assert_eq!(
        image.get_pixel(x as u32, y as u32).0,
        ColorMap::Viridis.at(0.5)
    );

    let mut strained = row();
    strained.bodies[0].fields.strain = Some((0..11).map(|i| 1e-3 * (i as Real - 3.0)).collect());
    let (lo, hi) = ColorBy::Strain.range(&strained).unwrap().unwrap();
    assert!((lo + 7e-3).abs() < 1e-15 && (hi - 7e-3).abs() < 1e-15);
    assert_eq!(ColorBy::Strain.color_map(), ColorMap::CoolWarm);
}

#[test]
fn colouring_by_a_field_the_frame_lacks_or_a_bad_range_is_refused_by_name() {
    let frame = row();
    let options = PngOptions::new(200, 100, View::Xy).colored_by(ColorBy::Stress);
    match render_png(&frame, &options) {
        Err(FrameError::BadOption { field, reason }) => {
            assert_eq!(field, "PngOptions::color_by");
            assert!(reason.contains("stress"), "{reason}");
        }
        other => panic!("expected BadOption, got {other:?}"),
    }
    let options = PngOptions {
        color_range: Some((1.0, 1.0)),
        ..PngOptions::new(200, 100, View::Xy).colored_by(ColorBy::Damage)
    };
    assert!(matches!(
        render_png(&frame, &options),
        Err(FrameError::BadOption {
            field: "PngOptions::color_range",
            ..
        })
    ));
    for by in ColorBy::ALL {
        assert_eq!(by.name().parse::<ColorBy>().unwrap(), by);
    }
    assert!("pressure".parse::<ColorBy>().is_err());
}

#[cfg(feature = "plot")]
mod plots {
    use acme_io::{FrameError, Plot, Points, ScatterPlot, Series};
    use acme_sim::analysis::{ElasticSphere, HertzReference};

    fn hertz_pair() -> (Vec<f64>, Vec<f64>) {
        let rubber = ElasticSphere {
            radius: 0.05,
            young_modulus: 10e6,
            poisson: 0.25,
            density: 1100.0,
        };
        let hertz = HertzReference::identical_spheres(&rubber, 1.0).unwrap();
        hertz.force_curve(101).into_iter().unzip()
    }

    #[test]
    fn the_force_plot_has_its_labels_both_curves_and_a_time_axis_in_ms() {
        let (t, f) = hertz_pair();
        let measured: Vec<f64> = f.iter().map(|x| 0.98 * x).collect();
        let plot = Plot::contact_force(&t, &measured, Some(("Hertz", &t, &f)));
        let svg = plot.to_svg(800, 500).unwrap();
        for text in [
            "contact force",
            "force (N)",
            "time (ms)",
            "measured",
            "Hertz",
        ] {
            assert!(svg.contains(text), "{text}");
        }
        // The measured curve solid (one polyline), Hertz's dashed (many short ones).
        assert!(svg.contains("stroke=\"#1F5EB4\""));
        assert!(svg.matches("stroke=\"#C82828\"").count() > 10, "dashed");

        let image = plot.render(800, 500).unwrap();
        let count = |c: [u8; 3]| image.pixels().filter(|p| p.0 == c).count();
        assert!(count([31, 94, 180]) > 500, "the measured curve is drawn");
        assert!(count([200, 40, 40]) > 300, "Hertz's curve is drawn");
    }

    #[test]
    fn bad_plot_data_and_paths_are_refused_by_name() {
        let t = [0.0, 1.0];
        let short = [1.0];
        let plot = Plot::energy(&t, &[("kinetic", &short)]);
        match plot.to_svg(400, 300) {
            Err(FrameError::BadPlotData { series, reason }) => {
                assert_eq!(series, "kinetic");
                assert!(reason.contains("2 times for 1 values"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
        let nan = [0.0, f64::NAN];
        assert!(matches!(
            Plot::energy(&t, &[("spring", &nan)]).to_svg(400, 300),
            Err(FrameError::BadPlotData { .. })
        ));
        let good = [1.0, 2.0];
        let plot = Plot::energy(&t, &[("total", &good)]);
        assert!(matches!(
            plot.write(std::env::temp_dir().join("plot.pdf"), 400, 300),
            Err(FrameError::BadOption {
                field: "Plot::write path",
                ..
            })
        ));
        assert!(matches!(
            plot.to_svg(10, 300),
            Err(FrameError::BadOption { .. })
        ));
        let plot = Plot::new("empty", "x");
        assert!(matches!(
            plot.validate(),
            Err(FrameError::BadPlotData { .. })
        ));
    }

    #[test]
    fn a_log_log_scatter_plot_draws_every_point_and_refuses_non_positive_ones() {
        let pts = vec![(0.05, 22.0), (0.4, 9.6), (6.0, 3.7), (85.0, 1.3)];
        let plot = ScatterPlot::new("error against run time", "CPU time (s)", "|error| (%)")
            .log_x()
            .log_y()
            .with(Points::new("rubber", pts.clone()).joined())
            .with(Points::new("steel", vec![(1.0, 40.0)]));
        let svg = plot.to_svg(800, 500).unwrap();
        for text in [
            "error against run time",
            "CPU time (s)",
            "|error| (%)",
            "rubber",
            "steel",
        ] {
            assert!(svg.contains(text), "{text}");
        }
        // A marker per point (and one in the key per set), the first set joined by a line.
        assert_eq!(svg.matches("<circle").count(), pts.len() + 1 + 2, "{svg}");
        assert!(svg.contains("<polyline"));
        // Decades label the log axes: 0.1 … 10 s on x, 10 % on y (1.3 … 40 %).
        for decade in ["0.1", "1.0", "10.0"] {
            assert!(
                svg.contains(&format!("\n{decade}\n")),
                "decade label {decade}"
            );
        }

        let zero = ScatterPlot::new("t", "x", "y")
            .log_y()
            .with(Points::new("bad", vec![(1.0, 0.0)]));
        match zero.to_svg(400, 300) {
            Err(FrameError::BadPlotData { series, reason }) => {
                assert_eq!(series, "bad");
                assert!(reason.contains("logarithmic"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
        // On linear axes zero and negative values are fine.
        let linear = ScatterPlot::new("t", "x", "y").with(Points::new("ok", vec![(-1.0, 0.0)]));
        assert!(linear.to_svg(400, 300).is_ok());
        assert!(matches!(
            ScatterPlot::new("t", "x", "y").validate(),
            Err(FrameError::BadPlotData { .. })
        ));
        assert!(matches!(
            linear.write_svg(std::env::temp_dir().join("scatter.png"), 400, 300),
            Err(FrameError::BadOption { .. })
        ));
    }

    #[test]
    fn plots_are_written_atomically_as_svg_and_png() {
        let dir = crate::Scratch::new("plots");
        let t = [0.0, 1.0, 2.0];
        let (k, s) = ([1.0, 0.5, 0.0], [0.0, 0.5, 1.0]);
        let plot = Plot::energy(&t, &[("kinetic", &k), ("spring", &s)]);
        plot.write(dir.path().join("energy.svg"), 640, 400).unwrap();
        plot.write(dir.path().join("energy.png"), 640, 400).unwrap();
        assert_eq!(dir.names(), vec!["energy.png", "energy.svg"]);
        let png = image::open(dir.path().join("energy.png")).unwrap();
        assert_eq!((png.width(), png.height()), (640, 400));
        let svg = std::fs::read_to_string(dir.path().join("energy.svg")).unwrap();
        assert!(svg.contains("energy (J)") && svg.contains("time (s)"));
        let series = Series::new("x", &t, &k).dashed();
        assert!(series.dashed);
    }
}
