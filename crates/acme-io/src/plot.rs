//! Plots of quantities against time, through plotters: the energies of a run, and the contact
//! force beside a reference curve (Hertz's force–time curve, [`HertzReference::force_curve`](
//! acme_sim::analysis::HertzReference::force_curve)).
//!
//! Data come in as plain slices (seconds and values), so a program can plot a run it holds in
//! memory or one read back from a CSV file. The file's extension picks the format: `.svg`
//! (plotters' SVG backend; text is SVG text) or `.png` (feature `png`: acme-io's own bitmap
//! backend, text in the 8 × 8 bitmap font of the legends). The time axis is shown in s, ms or
//! µs (`us`), whichever keeps its numbers between 0.1 and 1000.

use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::prelude::*;

use crate::{FrameError, atomic};

/// One curve: values against time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Series<'a> {
    /// The name in the plot's key.
    pub label: &'a str,
    /// Times (s), one per value.
    pub time: &'a [f64],
    /// The values, in the unit of the plot's y label.
    pub value: &'a [f64],
    /// Drawn dashed (a reference curve) rather than solid.
    pub dashed: bool,
}

impl<'a> Series<'a> {
    /// A solid curve of `value` against `time`.
    #[must_use]
    pub fn new(label: &'a str, time: &'a [f64], value: &'a [f64]) -> Self {
        Self {
            label,
            time,
            value,
            dashed: false,
        }
    }

    /// The same curve, dashed.
    #[must_use]
    pub fn dashed(self) -> Self {
        Self {
            dashed: true,
            ..self
        }
    }
}

/// A plot of one or more series against time.
///
/// ```
/// use acme_io::{Plot, Series};
/// let t = [0.0, 1e-3, 2e-3];
/// let f = [0.0, 140.0, 0.0];
/// let plot = Plot::new("contact force", "force (N)").with(Series::new("measured", &t, &f));
/// let svg = plot.to_svg(640, 400)?;
/// assert!(svg.contains("time (ms)") && svg.contains("force (N)"));
/// # Ok::<(), acme_io::FrameError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Plot<'a> {
    /// The caption above the plot.
    pub title: String,
    /// The y axis's label, with its unit (`force (N)`).
    pub y_label: String,
    /// The curves, drawn in order (blue, red, green, orange, purple, grey, then again).
    pub series: Vec<Series<'a>>,
}

/// The curves' colours, in order.
const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 94, 180),
    RGBColor(200, 40, 40),
    RGBColor(30, 140, 60),
    RGBColor(230, 130, 20),
    RGBColor(120, 60, 160),
    RGBColor(90, 90, 90),
];

impl<'a> Plot<'a> {
    /// An empty plot with a title and a y label.
    #[must_use]
    pub fn new(title: impl Into<String>, y_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            y_label: y_label.into(),
            series: Vec::new(),
        }
    }

    /// The plot with one more curve.
    #[must_use]
    pub fn with(mut self, series: Series<'a>) -> Self {
        self.series.push(series);
        self
    }

    /// Energies against time: one curve per `(name, values)` (J), all on the times `time` (s).
    #[must_use]
    pub fn energy(time: &'a [f64], energies: &[(&'a str, &'a [f64])]) -> Self {
        energies
            .iter()
            .fold(Self::new("energy", "energy (J)"), |p, &(label, value)| {
                p.with(Series::new(label, time, value))
            })
    }

    /// The contact force `force` (N) against `time` (s), and, dashed beside it, a reference
    /// curve `(times, forces)` such as Hertz's ([`HertzReference::force_curve`](
    /// acme_sim::analysis::HertzReference::force_curve), whose times start at the first
    /// touch: shift them by the measured contact start).
    #[must_use]
    pub fn contact_force(
        time: &'a [f64],
        force: &'a [f64],
        reference: Option<(&'a str, &'a [f64], &'a [f64])>,
    ) -> Self {
        let plot =
            Self::new("contact force", "force (N)").with(Series::new("measured", time, force));
        match reference {
            Some((label, t, f)) => plot.with(Series::new(label, t, f).dashed()),
            None => plot,
        }
    }

    /// Checks every series: as many times as values, at least one point, all finite.
    ///
    /// # Errors
    /// [`FrameError::BadPlotData`] naming the series and what is wrong.
    pub fn validate(&self) -> Result<(), FrameError> {
        let bad = |s: &Series<'_>, reason: String| FrameError::BadPlotData {
            series: s.label.to_string(),
            reason,
        };
        if self.series.is_empty() {
            return Err(FrameError::BadPlotData {
                series: String::new(),
                reason: "the plot has no series".into(),
            });
        }
        for s in &self.series {
            if s.time.len() != s.value.len() {
                return Err(bad(
                    s,
                    format!("{} times for {} values", s.time.len(), s.value.len()),
                ));
            }
            if s.time.is_empty() {
                return Err(bad(s, "no points".into()));
            }
            if let Some(i) =
                (0..s.time.len()).find(|&i| !(s.time[i].is_finite() && s.value[i].is_finite()))
            {
                return Err(bad(
                    s,
                    format!("point {i} ({}, {}) is not finite", s.time[i], s.value[i]),
                ));
            }
        }
        Ok(())
    }

    /// The plot as an SVG document of `width` × `height` pixels.
    ///
    /// # Errors
    /// As [`validate`](Self::validate); [`FrameError::BadOption`] for a size outside 64 to
    /// 16384; [`FrameError::Plot`] if plotters fails.
    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, FrameError> {
        self.check(width, height)?;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
            self.draw(&root, &Layout::SVG).map_err(plot_error)?;
        }
        Ok(svg)
    }

    /// The plot as an RGB image of `width` × `height` pixels (labels in the bitmap font, twice
    /// its size from 500 pixels on the short side).
    ///
    /// Available with feature `png`.
    ///
    /// # Errors
    /// As [`to_svg`](Self::to_svg).
    #[cfg(feature = "png")]
    pub fn render(&self, width: u32, height: u32) -> Result<image::RgbImage, FrameError> {
        self.check(width, height)?;
        let mut image = image::RgbImage::new(width, height);
        {
            let root = bitmap::ImageBackend::new(&mut image).into_drawing_area();
            let scale = if width.min(height) >= 500 { 2 } else { 1 };
            self.draw(&root, &Layout::bitmap(scale))
                .map_err(plot_error)?;
        }
        Ok(image)
    }

    /// Writes the plot at `path`, atomically, as SVG or PNG by the path's extension (`.svg`,
    /// `.png`), `width` × `height` pixels.
    ///
    /// # Errors
    /// As [`to_svg`](Self::to_svg); [`FrameError::BadOption`] (`path`) for another
    /// extension; [`FrameError::FeatureDisabled`] for `.png` without feature `png`;
    /// [`FrameError::Io`] naming the file.
    pub fn write(&self, path: impl AsRef<Path>, width: u32, height: u32) -> Result<(), FrameError> {
        let path = path.as_ref();
        match path.extension().and_then(|e| e.to_str()) {
            Some("svg") => {
                let svg = self.to_svg(width, height)?;
                atomic::write_atomic(path, svg.as_bytes(), true)
            }
            #[cfg(feature = "png")]
            Some("png") => crate::write_png_image(&self.render(width, height)?, path),
            #[cfg(not(feature = "png"))]
            Some("png") => Err(FrameError::FeatureDisabled {
                field: "Plot::write (a .png path)",
                feature: "png",
            }),
            _ => Err(FrameError::BadOption {
                field: "Plot::write path",
                reason: format!("{} does not end in .svg or .png", path.display()),
            }),
        }
    }

    fn check(&self, width: u32, height: u32) -> Result<(), FrameError> {
        self.validate()?;
        check_size(width, height)
    }

    /// Draws the plot on `root`, its text and margins sized by `layout`.
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layout: &Layout,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let Layout {
            label_px,
            advance,
            height,
        } = *layout;
        let points = self.series.iter().flat_map(|c| c.time.iter().zip(c.value));
        let (mut t0, mut t1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64, 0.0_f64);
        for (&t, &v) in points {
            (t0, t1, y0, y1) = (t0.min(t), t1.max(t), y0.min(v), y1.max(v));
        }
        let (unit, per) = time_unit(t0.abs().max(t1.abs()));
        let (t0, t1) = (t0 * per, t1 * per);
        let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
        // 5 % headroom above and below (the key sits in the top right).
        let pad = 0.05 * (y1 - y0).max(f64::MIN_POSITIVE);
        let (y0, y1) = if y1 > y0 {
            (y0 - pad * f64::from(u8::from(y0 < 0.0)), y1 + 3.0 * pad)
        } else {
            (y0 - 1.0, y0 + 1.0)
        };
        root.fill(&WHITE)?;
        let font = |k: f64| ("sans-serif", k * label_px).into_font();
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, font(1.5))
            .margin(height as u32)
            .margin_right((4.0 * advance) as u32)
            .x_label_area_size((3.2 * height) as u32)
            .y_label_area_size((7.0 * advance + 2.5 * height) as u32)
            .build_cartesian_2d(t0..t1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(format!("time ({unit})"))
            .y_desc(&self.y_label)
            .label_style(font(1.0))
            .axis_desc_style(font(1.0))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        let width = ((height / 8.0).round() as u32).max(1);
        for (i, c) in self.series.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            let style = color.stroke_width(width + 1);
            let pts: Vec<(f64, f64)> = c
                .time
                .iter()
                .zip(c.value)
                .map(|(&t, &v)| (t * per, v))
                .collect();
            let drawn = if c.dashed {
                chart.draw_series(DashedLineSeries::new(pts, 8 * width, 5 * width, style))?
            } else {
                chart.draw_series(LineSeries::new(pts, style))?
            };
            drawn.label(c.label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20 * width as i32, y)], style)
            });
        }
        chart
            .configure_series_labels()
            .label_font(font(1.0))
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(150, 150, 150))
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
        root.present()
    }
}

/// One set of points of a [`ScatterPlot`]: `(x, y)` pairs, drawn as markers and, when
/// `joined`, as a line through them in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Points {
    /// The name in the plot's key.
    pub label: String,
    /// The points, in the axes' units.
    pub points: Vec<(f64, f64)>,
    /// A line through the points in order, beside the markers.
    pub joined: bool,
}

impl Points {
    /// Markers at `points`, labelled `label`.
    #[must_use]
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            joined: false,
        }
    }

    /// The same points, joined by a line in their order.
    #[must_use]
    pub fn joined(self) -> Self {
        Self {
            joined: true,
            ..self
        }
    }
}

/// A plot of points on two axes, each linear or logarithmic: error against run time, say.
///
/// ```
/// use acme_io::{Points, ScatterPlot};
/// let plot = ScatterPlot::new("error against run time", "CPU time (s)", "|error| (%)")
///     .log_x()
///     .log_y()
///     .with(Points::new("rubber", vec![(0.4, 9.6), (6.0, 3.7), (80.0, 1.3)]).joined());
/// let svg = plot.to_svg(640, 400)?;
/// assert!(svg.contains("CPU time (s)") && svg.contains("rubber"));
/// # Ok::<(), acme_io::FrameError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ScatterPlot {
    /// The caption above the plot.
    pub title: String,
    /// The x axis's label, with its unit.
    pub x_label: String,
    /// The y axis's label, with its unit.
    pub y_label: String,
    /// A logarithmic x axis (every x must then be positive).
    pub log_x: bool,
    /// A logarithmic y axis (every y must then be positive).
    pub log_y: bool,
    /// The point sets, drawn in order in the palette's colours.
    pub sets: Vec<Points>,
}

impl ScatterPlot {
    /// An empty plot with linear axes.
    #[must_use]
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            sets: Vec::new(),
        }
    }

    /// The plot with a logarithmic x axis.
    #[must_use]
    pub fn log_x(self) -> Self {
        Self {
            log_x: true,
            ..self
        }
    }

    /// The plot with a logarithmic y axis.
    #[must_use]
    pub fn log_y(self) -> Self {
        Self {
            log_y: true,
            ..self
        }
    }

    /// The plot with one more point set.
    #[must_use]
    pub fn with(mut self, set: Points) -> Self {
        self.sets.push(set);
        self
    }

    /// Checks the data: at least one point, all finite, positive on a logarithmic axis.
    ///
    /// # Errors
    /// [`FrameError::BadPlotData`] naming the set and the point.
    pub fn validate(&self) -> Result<(), FrameError> {
        if self.sets.iter().all(|s| s.points.is_empty()) {
            return Err(FrameError::BadPlotData {
                series: String::new(),
                reason: "the plot has no points".into(),
            });
        }
        for s in &self.sets {
            for (i, &(x, y)) in s.points.iter().enumerate() {
                let bad = !(x.is_finite() && y.is_finite())
                    || (self.log_x && x <= 0.0)
                    || (self.log_y && y <= 0.0);
                if bad {
                    return Err(FrameError::BadPlotData {
                        series: s.label.clone(),
                        reason: format!(
                            "point {i} ({x}, {y}) is not finite, or not positive on a \
                             logarithmic axis"
                        ),
                    });
                }
            }
        }
        Ok(())
    }

    /// The plot as an SVG document of `width` × `height` pixels.
    ///
    /// # Errors
    /// As [`validate`](Self::validate); [`FrameError::BadOption`] for a size outside 64 to
    /// 16384; [`FrameError::Plot`] if plotters fails.
    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, FrameError> {
        self.validate()?;
        check_size(width, height)?;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
            self.draw(&root, &Layout::SVG).map_err(plot_error)?;
        }
        Ok(svg)
    }

    /// Writes the plot at `path` as SVG, atomically.
    ///
    /// # Errors
    /// As [`to_svg`](Self::to_svg); [`FrameError::BadOption`] (`path`) for a path not ending
    /// in `.svg`; [`FrameError::Io`] naming the file.
    pub fn write_svg(
        &self,
        path: impl AsRef<Path>,
        width: u32,
        height: u32,
    ) -> Result<(), FrameError> {
        let path = path.as_ref();
        if path.extension().and_then(|e| e.to_str()) != Some("svg") {
            return Err(FrameError::BadOption {
                field: "ScatterPlot::write_svg path",
                reason: format!("{} does not end in .svg", path.display()),
            });
        }
        let svg = self.to_svg(width, height)?;
        atomic::write_atomic(path, svg.as_bytes(), true)
    }

    /// The range of the axis through `values`, padded (a factor on a logarithmic axis).
    fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        if log {
            let (lo, hi) = if hi > lo {
                (lo, hi)
            } else {
                (lo / 2.0, lo * 2.0)
            };
            (lo / 1.3, hi * 1.3)
        } else {
            let pad = if hi > lo { 0.05 * (hi - lo) } else { 1.0 };
            (lo - pad, hi + pad)
        }
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layout: &Layout,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let all = || self.sets.iter().flat_map(|s| s.points.iter().copied());
        let (x0, x1) = Self::range(all().map(|p| p.0), self.log_x);
        let (y0, y1) = Self::range(all().map(|p| p.1), self.log_y);
        root.fill(&WHITE)?;
        let Layout {
            label_px,
            advance,
            height,
        } = *layout;
        let font = |k: f64| ("sans-serif", k * label_px).into_font();
        let mut builder = ChartBuilder::on(root);
        builder
            .caption(&self.title, font(1.5))
            .margin(height as u32)
            .margin_right((4.0 * advance) as u32)
            .x_label_area_size((3.2 * height) as u32)
            .y_label_area_size((7.0 * advance + 2.5 * height) as u32);
        // The four combinations of axes are four chart types.
        match (self.log_x, self.log_y) {
            (false, false) => self.draw_on(builder.build_cartesian_2d(x0..x1, y0..y1)?, layout),
            (true, false) => self.draw_on(
                builder.build_cartesian_2d((x0..x1).log_scale(), y0..y1)?,
                layout,
            ),
            (false, true) => self.draw_on(
                builder.build_cartesian_2d(x0..x1, (y0..y1).log_scale())?,
                layout,
            ),
            (true, true) => self.draw_on(
                builder.build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?,
                layout,
            ),
        }?;
        root.present()
    }

    fn draw_on<'b, DB, X, Y>(
        &self,
        mut chart: ChartContext<'b, DB, Cartesian2d<X, Y>>,
        layout: &Layout,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
    where
        DB: DrawingBackend + 'b,
        X: Ranged<ValueType = f64> + ValueFormatter<f64>,
        Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let Layout {
            label_px, height, ..
        } = *layout;
        let font = |k: f64| ("sans-serif", k * label_px).into_font();
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(font(1.0))
            .axis_desc_style(font(1.0))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        let width = ((height / 8.0).round() as u32).max(1);
        for (i, set) in self.sets.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            let style = color.stroke_width(width + 1);
            if set.joined {
                chart.draw_series(LineSeries::new(set.points.iter().copied(), style))?;
            }
            let r = 3 * width as i32;
            chart
                .draw_series(
                    set.points
                        .iter()
                        .map(|&p| Circle::new(p, r, color.filled())),
                )?
                .label(set.label.as_str())
                .legend(move |(x, y)| Circle::new((x + 10, y), r, color.filled()));
        }
        chart
            .configure_series_labels()
            .label_font(font(1.0))
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(150, 150, 150))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
    }
}

fn check_size(width: u32, height: u32) -> Result<(), FrameError> {
    for (field, v) in [("Plot width", width), ("Plot height", height)] {
        if !(64..=16384).contains(&v) {
            return Err(FrameError::BadOption {
                field,
                reason: format!("{v} pixels is outside 64 to 16384"),
            });
        }
    }
    Ok(())
}

/// Text sizes of a backend (pixels): plotters' font size, and the advance and height of a
/// character as drawn.
#[derive(Clone, Copy, Debug)]
struct Layout {
    label_px: f64,
    advance: f64,
    height: f64,
}

impl Layout {
    /// SVG text of 14 pixels (a browser's sans-serif is about half as wide as high).
    const SVG: Layout = Layout {
        label_px: 14.0,
        advance: 7.5,
        height: 14.0,
    };

    /// The bitmap font at `scale`.
    #[cfg(feature = "png")]
    fn bitmap(scale: u32) -> Layout {
        let s = f64::from(scale);
        Layout {
            label_px: bitmap::PX_PER_SCALE * s,
            advance: 8.0 * s,
            height: 8.0 * s,
        }
    }
}

/// The time unit whose numbers stay readable for times up to `largest` (s), and the factor
/// from seconds to it.
fn time_unit(largest: f64) -> (&'static str, f64) {
    if largest >= 1.0 || largest == 0.0 {
        ("s", 1.0)
    } else if largest >= 1e-3 {
        ("ms", 1e3)
    } else {
        ("us", 1e6)
    }
}

fn plot_error<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> FrameError {
    FrameError::Plot {
        message: e.to_string(),
    }
}

/// A plotters backend drawing into an RGB image, its text in the bitmap font.
#[cfg(feature = "png")]
mod bitmap {
    use image::{Rgb, RgbImage};
    use plotters_backend::{
        BackendColor, BackendCoord, BackendTextStyle, DrawingBackend, DrawingErrorKind,
        text_anchor::{HPos, VPos},
    };

    use crate::text::{GLYPH, each_pixel};

    pub(super) struct ImageBackend<'a> {
        image: &'a mut RgbImage,
    }

    impl<'a> ImageBackend<'a> {
        pub(super) fn new(image: &'a mut RgbImage) -> Self {
            Self { image }
        }
    }

    /// The plotters font size drawn at bitmap scale 1. plotters lays out some text (the key)
    /// with its own estimate, 0.455 × size per character, whatever the backend says; the
    /// bitmap font's 8-pixel advance matches that estimate at this size.
    pub(super) const PX_PER_SCALE: f64 = 8.0 / 0.455;

    /// The bitmap font's scale for a plotters font size.
    fn scale_of(size: f64) -> u32 {
        ((size / PX_PER_SCALE).round() as u32).max(1)
    }

    impl DrawingBackend for ImageBackend<'_> {
        type ErrorType = std::convert::Infallible;

        fn get_size(&self) -> (u32, u32) {
            self.image.dimensions()
        }

        fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            Ok(())
        }

        fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            Ok(())
        }

        fn draw_pixel(
            &mut self,
            (x, y): BackendCoord,
            color: BackendColor,
        ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            let (w, h) = self.image.dimensions();
            if x < 0 || y < 0 || x as u32 >= w || y as u32 >= h || color.alpha <= 0.0 {
                return Ok(());
            }
            let a = color.alpha.min(1.0);
            let px = self.image.get_pixel_mut(x as u32, y as u32);
            let (r, g, b) = color.rgb;
            let mix =
                |old: u8, new: u8| (f64::from(old) * (1.0 - a) + f64::from(new) * a).round() as u8;
            *px = Rgb([mix(px[0], r), mix(px[1], g), mix(px[2], b)]);
            Ok(())
        }

        fn draw_text<S: BackendTextStyle>(
            &mut self,
            text: &str,
            style: &S,
            pos: BackendCoord,
        ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            let scale = scale_of(style.size());
            let (w, h) = (
                (GLYPH * scale * text.chars().count() as u32) as i32,
                (GLYPH * scale) as i32,
            );
            let dx = match style.anchor().h_pos {
                HPos::Left => 0,
                HPos::Right => -w,
                HPos::Center => -w / 2,
            };
            let dy = match style.anchor().v_pos {
                VPos::Top => 0,
                VPos::Center => -h / 2,
                VPos::Bottom => -h,
            };
            let transform = style.transform();
            let color = style.color();
            let mut result = Ok(());
            each_pixel(text, (i64::from(dx), i64::from(dy)), scale, |x, y| {
                let (x, y) = transform.transform(x as i32, y as i32);
                if result.is_ok() {
                    result = self.draw_pixel((pos.0 + x, pos.1 + y), color);
                }
            });
            result
        }

        fn estimate_text_size<S: BackendTextStyle>(
            &self,
            text: &str,
            style: &S,
        ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
            let scale = scale_of(style.size());
            Ok((GLYPH * scale * text.chars().count() as u32, GLYPH * scale))
        }
    }
}
