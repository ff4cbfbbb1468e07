//! A small software renderer: particles projected orthographically onto an image, colored per
//! body, so that a person sees a frame without ParaView.
//!
//! The scene extents (not the particles) are fitted into the image with a margin and the aspect
//! ratio kept, so every frame of a run is framed alike. In 3D each particle is drawn as a small
//! shaded sphere (a disc whose brightness follows a sphere's normal under a light from the upper
//! left, and fades with depth), with a depth buffer so nearer particles hide farther ones: the
//! same picture as drawing back to front, without sorting. 2D frames are drawn flat, in the
//! body colors exactly.
//!
//! Particles are coloured by their body (the material colour) or by a field ([`ColorBy`]):
//! speed, displacement, strain, damage or stress, through a [`ColorMap`], with a legend (a
//! colour bar with the field's name, unit and range) in a strip on the right.
//!
//! The options are always there (a [`FrameFormats`](crate::FrameFormats) names them); the
//! drawing, [`Camera`] and [`render_png`] are feature `png`.

#[cfg(feature = "png")]
use acme_shape::{Dim, Real, Vector};
#[cfg(feature = "png")]
use image::{Rgb, RgbImage};
use serde::{Deserialize, Serialize};

#[cfg(feature = "png")]
use crate::text::{GLYPH, draw_text, text_width};
use crate::{ColorMap, Frame, FrameBody, FrameError, von_mises};

/// What colours the particles of a picture.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ColorBy {
    /// Each body in its material colour (shaded in 3D). The default.
    #[default]
    Body,
    /// |velocity| (m/s), viridis from 0.
    Speed,
    /// |displacement from the reference| (m), viridis from 0.
    Displacement,
    /// The signed largest spring strain (1), cool–warm symmetric about 0: compression blue,
    /// tension red.
    Strain,
    /// The broken fraction of the springs (0 to 1), viridis.
    Damage,
    /// The von Mises stress of the springs' virial stress (Pa), viridis from 0.
    Stress,
}

impl ColorBy {
    /// Every choice, in the order of its names.
    pub const ALL: [ColorBy; 6] = [
        ColorBy::Body,
        ColorBy::Speed,
        ColorBy::Displacement,
        ColorBy::Strain,
        ColorBy::Damage,
        ColorBy::Stress,
    ];

    /// The name a command line or scene file uses: `body`, `speed`, `displacement`, `strain`,
    /// `damage`, `stress`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            ColorBy::Body => "body",
            ColorBy::Speed => "speed",
            ColorBy::Displacement => "displacement",
            ColorBy::Strain => "strain",
            ColorBy::Damage => "damage",
            ColorBy::Stress => "stress",
        }
    }

    /// The legend's title: the quantity and its unit.
    #[must_use]
    pub fn title(self) -> &'static str {
        match self {
            ColorBy::Body => "body",
            ColorBy::Speed => "speed (m/s)",
            ColorBy::Displacement => "displacement (m)",
            ColorBy::Strain => "strain (tension +)",
            ColorBy::Damage => "damage (broken fraction)",
            ColorBy::Stress => "von Mises stress (Pa)",
        }
    }

    /// The colour map of the quantity ([`ColorMap::CoolWarm`] for strain, viridis otherwise).
    #[must_use]
    pub fn color_map(self) -> ColorMap {
        match self {
            ColorBy::Strain => ColorMap::CoolWarm,
            _ => ColorMap::Viridis,
        }
    }

    /// The field of [`FrameFields`](crate::FrameFields) the quantity needs (`None` for
    /// [`ColorBy::Body`]).
    fn field_name(self) -> Option<&'static str> {
        match self {
            ColorBy::Body => None,
            ColorBy::Speed => Some("velocity"),
            ColorBy::Displacement => Some("displacement"),
            ColorBy::Strain => Some("strain"),
            ColorBy::Damage => Some("damage"),
            ColorBy::Stress => Some("stress"),
        }
    }

    /// The quantity per particle of `body`, or `None` when the body does not carry the field
    /// (or for [`ColorBy::Body`]).
    #[must_use]
    pub fn values(self, body: &FrameBody) -> Option<Vec<f64>> {
        let f = &body.fields;
        let lengths = |v: &Vec<acme_shape::Vector>| v.iter().map(|x| x.length()).collect();
        match self {
            ColorBy::Body => None,
            ColorBy::Speed => f.velocity.as_ref().map(lengths),
            ColorBy::Displacement => f.displacement.as_ref().map(lengths),
            ColorBy::Strain => f.strain.clone(),
            ColorBy::Damage => f.damage.clone(),
            ColorBy::Stress => f.stress.as_ref().map(|s| s.iter().map(von_mises).collect()),
        }
    }

    /// The colour range a picture of `frame` uses when none is given: damage 0 to 1; strain
    /// symmetric about 0 out to the largest |strain|; the others 0 to the largest value.
    /// `None` for [`ColorBy::Body`].
    ///
    /// # Errors
    /// [`FrameError::BadOption`] (`PngOptions::color_by`) when a body of `frame` lacks the
    /// field.
    pub fn range(self, frame: &Frame) -> Result<Option<(f64, f64)>, FrameError> {
        let Some(field) = self.field_name() else {
            return Ok(None);
        };
        let mut largest: f64 = 0.0;
        for (b, body) in frame.bodies.iter().enumerate() {
            let values = self.values(body).ok_or_else(|| missing(self, field, b))?;
            largest = values.iter().fold(largest, |m, v| m.max(v.abs()));
        }
        Ok(Some(match self {
            ColorBy::Damage => (0.0, 1.0),
            ColorBy::Strain => (-largest, largest),
            _ => (0.0, largest),
        }))
    }
}

fn missing(by: ColorBy, field: &str, body: usize) -> FrameError {
    FrameError::BadOption {
        field: "PngOptions::color_by",
        reason: format!(
            "colouring by {} needs the {field} field, which body {body} of the frame does not \
             carry (take frames with FrameFields::{field})",
            by.name()
        ),
    }
}

impl std::str::FromStr for ColorBy {
    type Err = FrameError;

    /// A [`name`](ColorBy::name) back to its choice.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ColorBy::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| FrameError::BadOption {
                field: "ColorBy",
                reason: format!(
                    "unknown {s:?}: expected one of body, speed, displacement, strain, damage, \
                     stress"
                ),
            })
    }
}

/// The direction the scene is seen from (orthographic projection).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum View {
    /// [`View::Xy`] for 2D frames, [`View::Oblique`] for 3D.
    #[default]
    Auto,
    /// Looking down −z: x to the right, y up.
    Xy,
    /// Looking along +y (from −y): x to the right, z up.
    Xz,
    /// Looking along −x (from +x): y to the right, z up.
    Yz,
    /// The xy view turned 30° about y and tilted 20° down from above, so that all three axes
    /// show: y stays roughly up.
    Oblique,
}

/// The image background.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Background {
    /// White (255, 255, 255).
    #[default]
    White,
    /// Near black (24, 24, 28).
    Dark,
}

#[cfg(feature = "png")]
impl Background {
    fn rgb(self) -> Rgb<u8> {
        match self {
            Background::White => Rgb([255, 255, 255]),
            Background::Dark => Rgb([24, 24, 28]),
        }
    }

    fn outline(self) -> Rgb<u8> {
        match self {
            Background::White => Rgb([170, 170, 170]),
            Background::Dark => Rgb([90, 90, 96]),
        }
    }
}

/// How a frame is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PngOptions {
    /// Image width in pixels, 1 to [`PngOptions::MAX_SIDE`]. Default 800.
    pub width: u32,
    /// Image height in pixels, 1 to [`PngOptions::MAX_SIDE`]. Default 600.
    pub height: u32,
    /// Viewing direction. Default [`View::Auto`].
    pub view: View,
    /// Particle radius in pixels (positive, finite). Default `None`: per body, half the particle
    /// spacing estimated from the body's bounding box and particle count (at least half a pixel).
    pub point_radius_px: Option<f32>,
    /// Background color. Default white.
    pub background: Background,
    /// Draw the scene extents as a thin grey box (the environment's boundaries). Default true.
    pub outline: bool,
    /// What colours the particles. Default [`ColorBy::Body`].
    #[serde(default)]
    pub color_by: ColorBy,
    /// The values at the two ends of the colour map (low, high), e.g. one range for every
    /// frame of an animation. Default `None`: the frame's own range, [`ColorBy::range`].
    /// Values outside are drawn in the end colours.
    #[serde(default)]
    pub color_range: Option<(f64, f64)>,
    /// Draw the legend (colour bar, title with the unit, range) in a strip on the right when
    /// colouring by a field. Default true.
    #[serde(default = "yes")]
    pub legend: bool,
}

fn yes() -> bool {
    true
}

impl Default for PngOptions {
    fn default() -> Self {
        Self {
            width: 800,
            height: 600,
            view: View::Auto,
            point_radius_px: None,
            background: Background::White,
            outline: true,
            color_by: ColorBy::Body,
            color_range: None,
            legend: true,
        }
    }
}

impl PngOptions {
    /// A `width` × `height` picture seen along `view`, the other options at their defaults.
    ///
    /// ```
    /// use acme_io::{PngOptions, View};
    /// let o = PngOptions::new(900, 600, View::Xz);
    /// assert_eq!((o.width, o.height, o.view, o.outline), (900, 600, View::Xz, true));
    /// ```
    #[must_use]
    pub fn new(width: u32, height: u32, view: View) -> Self {
        Self {
            width,
            height,
            view,
            ..Self::default()
        }
    }

    /// The largest width or height accepted (a 16384² image is 768 MiB of RGB).
    pub const MAX_SIDE: u32 = 16384;

    /// A picture coloured by `color_by` (with its legend), the other options as they are.
    ///
    /// ```
    /// use acme_io::{ColorBy, PngOptions, View};
    /// let o = PngOptions::new(900, 600, View::Oblique).colored_by(ColorBy::Strain);
    /// assert_eq!((o.color_by, o.legend), (ColorBy::Strain, true));
    /// ```
    #[must_use]
    pub fn colored_by(self, color_by: ColorBy) -> Self {
        Self { color_by, ..self }
    }

    /// Width of the legend strip in pixels: none unless a field colours the picture and the
    /// legend is on.
    #[cfg(feature = "png")]
    fn legend_strip(&self) -> u32 {
        if self.legend && self.color_by != ColorBy::Body {
            // Bar, gap and nine characters of labels, and a margin.
            (13 * GLYPH * legend_scale(self)).min(self.width / 3)
        } else {
            0
        }
    }

    /// Checks sizes, radius and colour range.
    ///
    /// # Errors
    /// [`FrameError::BadOption`] naming the field.
    pub fn validate(&self) -> Result<(), FrameError> {
        for (field, v) in [
            ("PngOptions::width", self.width),
            ("PngOptions::height", self.height),
        ] {
            if v == 0 || v > Self::MAX_SIDE {
                return Err(FrameError::BadOption {
                    field,
                    reason: format!("{v} pixels is outside 1 to {}", Self::MAX_SIDE),
                });
            }
        }
        if let Some(r) = self.point_radius_px
            && !(r.is_finite() && r > 0.0)
        {
            return Err(FrameError::BadOption {
                field: "PngOptions::point_radius_px",
                reason: format!("must be positive and finite, got {r}"),
            });
        }
        if let Some((lo, hi)) = self.color_range
            && !(lo.is_finite() && hi.is_finite() && lo < hi)
        {
            return Err(FrameError::BadOption {
                field: "PngOptions::color_range",
                reason: format!("must be finite with low < high, got ({lo}, {hi})"),
            });
        }
        Ok(())
    }
}

/// The legend's text scale: 2 (16-pixel glyphs) in pictures at least 400 pixels on the short
/// side, 1 below.
#[cfg(feature = "png")]
fn legend_scale(options: &PngOptions) -> u32 {
    if options.width.min(options.height) >= 400 {
        2
    } else {
        1
    }
}

/// The fraction of the image's shorter side left free around the scene extents.
#[cfg(feature = "png")]
const MARGIN_FRACTION: Real = 0.05;

/// The orthographic camera that [`render_png`] uses: where a world point lands in the image.
///
/// Pixel (i, j) covers x in [i, i + 1) and y in [j, j + 1), y growing downwards; the centre of
/// the projected scene extents is the image centre (width/2, height/2), and the scale (pixels per
/// metre) is the largest that fits the projected extents into the image less a margin of 5 % of
/// its shorter side on every edge. A picture with a legend leaves the legend's strip on the
/// right out: "the image" is then the part to its left.
///
/// Available with feature `png`.
#[cfg(feature = "png")]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Screen right, in world coordinates (unit).
    pub right: Vector,
    /// Screen up, in world coordinates (unit).
    pub up: Vector,
    /// Towards the viewer, in world coordinates (unit): larger `p · toward` is nearer.
    pub toward: Vector,
    /// Pixels per world unit.
    pub scale: Real,
    /// Image size in pixels.
    pub size: (u32, u32),
    /// Width of the image part the scene is fitted into (the image less the legend's strip).
    scene_width: u32,
    /// The projected centre of the extents (right, up).
    centre: (Real, Real),
    /// The depth range of the extents (far, near), for depth shading.
    depth_range: (Real, Real),
}

#[cfg(feature = "png")]
impl Camera {
    /// The camera that frames `frame`'s extents in an image of `options`' size.
    ///
    /// # Errors
    /// [`FrameError::BadOption`] for bad sizes, and the errors of [`Frame::validate`].
    pub fn fit(frame: &Frame, options: &PngOptions) -> Result<Self, FrameError> {
        options.validate()?;
        frame.validate()?;
        let view = match (options.view, frame.dim) {
            (View::Auto, Dim::Two) => View::Xy,
            (View::Auto, Dim::Three) => View::Oblique,
            (v, _) => v,
        };
        let (right, up, toward) = match view {
            View::Xy | View::Auto => (Vector::X, Vector::Y, Vector::Z),
            View::Xz => (Vector::X, Vector::Z, Vector::NEG_Y),
            View::Yz => (Vector::Y, Vector::Z, Vector::X),
            View::Oblique => {
                let (az, el) = (30.0_f64.to_radians(), 20.0_f64.to_radians());
                let toward = Vector::new(az.sin() * el.cos(), el.sin(), az.cos() * el.cos());
                let right = Vector::Y.cross(toward).normalize();
                (right, toward.cross(right), toward)
            }
        };
        let (lo, hi) = frame.extents;
        let (mut min, mut max) = (
            Vector::splat(Real::INFINITY),
            Vector::splat(Real::NEG_INFINITY),
        );
        for c in 0..8 {
            let corner = Vector::new(
                if c & 1 == 0 { lo.x } else { hi.x },
                if c & 2 == 0 { lo.y } else { hi.y },
                if c & 4 == 0 { lo.z } else { hi.z },
            );
            let s = Vector::new(corner.dot(right), corner.dot(up), corner.dot(toward));
            min = min.min(s);
            max = max.max(s);
        }
        let scene_width = options.width - options.legend_strip();
        let (w, h) = (Real::from(scene_width), Real::from(options.height));
        let margin = MARGIN_FRACTION * w.min(h);
        let (span_x, span_y) = (max.x - min.x, max.y - min.y);
        let fit = |room: Real, span: Real| (span > 0.0).then(|| (room - 2.0 * margin) / span);
        let scale = match (fit(w, span_x), fit(h, span_y)) {
            (Some(a), Some(b)) => a.min(b),
            (Some(a), None) | (None, Some(a)) => a,
            // Extents of zero size: nothing to fit, one pixel per unit.
            (None, None) => 1.0,
        };
        Ok(Self {
            right,
            up,
            toward,
            scale,
            size: (options.width, options.height),
            scene_width,
            centre: (0.5 * (min.x + max.x), 0.5 * (min.y + max.y)),
            depth_range: (min.z, max.z),
        })
    }

    /// The image position (x right, y down, in pixels, continuous) and the depth (world units,
    /// larger is nearer) of a world point. The pixel holding it is (⌊x⌋, ⌊y⌋).
    #[must_use]
    pub fn project(&self, p: Vector) -> (Real, Real, Real) {
        let (w, h) = (Real::from(self.scene_width), Real::from(self.size.1));
        let x = 0.5 * w + (p.dot(self.right) - self.centre.0) * self.scale;
        let y = 0.5 * h - (p.dot(self.up) - self.centre.1) * self.scale;
        (x, y, p.dot(self.toward))
    }

    /// 0 at the far side of the extents, 1 at the near side.
    fn nearness(&self, depth: Real) -> Real {
        let (far, near) = self.depth_range;
        if near > far {
            ((depth - far) / (near - far)).clamp(0.0, 1.0)
        } else {
            1.0
        }
    }
}

/// Particle spacing estimated from a body's bounding box and particle count: the cube root of
/// volume per particle, or the square root of area per particle for a flat body (a plate, or any
/// 2D body), or length per particle for a line. Overestimates a sphere's lattice spacing by
/// about 24 % (a box holds 6/π as much as the ball), which suits the overlap the discs need.
#[cfg(feature = "png")]
fn spacing_estimate(positions: &[Vector], dim: Dim) -> Real {
    let n = positions.len() as Real;
    let (lo, hi) = positions.iter().fold(
        (
            Vector::splat(Real::INFINITY),
            Vector::splat(Real::NEG_INFINITY),
        ),
        |(a, b), p| (a.min(*p), b.max(*p)),
    );
    let mut e = (hi - lo).to_array();
    if dim == Dim::Two {
        e[2] = 0.0;
    }
    e.sort_by(Real::total_cmp);
    let [small, middle, large] = e;
    let volume = (small * middle * large / n).cbrt();
    if small >= volume && volume > 0.0 {
        return volume;
    }
    let area = (middle * large / n).sqrt();
    if middle >= area && area > 0.0 {
        return area;
    }
    large / n
}

/// Renders `frame` as an RGB image (see the module doc for the projection and shading).
///
/// # Errors
/// [`FrameError::BadOption`] for bad options, and the errors of [`Frame::validate`] (a NaN
/// position is refused, not drawn).
///
/// Available with feature `png`.
#[cfg(feature = "png")]
pub fn render_png(frame: &Frame, options: &PngOptions) -> Result<RgbImage, FrameError> {
    let camera = Camera::fit(frame, options)?;
    let (w, h) = camera.size;
    let mut image = RgbImage::from_pixel(w, h, options.background.rgb());
    if options.outline {
        draw_outline(&mut image, &camera, frame, options.background.outline());
    }
    let shaded = frame.dim == Dim::Three;
    // Per body: radius in pixels and in world units.
    let radii: Vec<(Real, Real)> = frame
        .bodies
        .iter()
        .map(|body| {
            let px = match options.point_radius_px {
                Some(r) => Real::from(r),
                None if body.positions.is_empty() => 0.5,
                None => {
                    // Discs a little wider than the spacing in 3D, so surfaces look closed (wider
                    // still when a field colours them flat, so no background shows between
                    // diagonal neighbours); a little narrower in 2D, so the lattice (and its
                    // deformation) shows.
                    let factor = match (shaded, options.color_by) {
                        (false, _) => 0.42,
                        (true, ColorBy::Body) => 0.55,
                        (true, _) => 0.75,
                    };
                    (factor * spacing_estimate(&body.positions, frame.dim) * camera.scale).max(0.5)
                }
            };
            (px, px / camera.scale)
        })
        .collect();
    // Nearest first: with the depth buffer the picture is the same as painting back to front,
    // but hidden pixels fail the depth test before they are shaded.
    let mut particles: Vec<(usize, usize, Real, Real, Real)> =
        Vec::with_capacity(frame.particle_count());
    for (b, body) in frame.bodies.iter().enumerate() {
        for (i, &p) in body.positions.iter().enumerate() {
            let (x, y, d) = camera.project(p);
            particles.push((b, i, x, y, d));
        }
    }
    // Stable: equal depths (every 2D particle) keep scene order.
    particles.sort_by(|a, b| b.4.total_cmp(&a.4));
    // Nearest depth drawn so far per pixel.
    let mut depth = vec![Real::NEG_INFINITY; w as usize * h as usize];
    // Light from the upper left, in front, in screen coordinates (right, up, toward viewer).
    let light = Vector::new(-0.45, 0.55, 0.70).normalize();
    // Per body and particle: the colour drawn.
    let range = match options.color_range {
        Some(r) => Some(r),
        None => options.color_by.range(frame)?,
    };
    let colors: Vec<Vec<[u8; 3]>> = frame
        .bodies
        .iter()
        .map(|b| match (options.color_by.values(b), range) {
            (Some(values), Some((lo, hi))) => {
                let map = options.color_by.color_map();
                values
                    .iter()
                    .map(|&v| map.at((v - lo) / (hi - lo)))
                    .collect()
            }
            _ => vec![b.color; b.positions.len()],
        })
        .collect();
    let by_field = options.color_by != ColorBy::Body;
    for &(b, i, cx, cy, cd) in &particles {
        let (radius_px, radius_world) = radii[b];
        let flat = colors[b][i];
        let color = flat.map(Real::from);
        draw_particle(
            &mut image,
            &mut depth,
            (cx, cy),
            radius_px,
            |nz| if shaded { cd + nz * radius_world } else { cd },
            |dx, dy, nz, d| {
                // A field's colours are drawn as they are, so the legend reads them.
                if !shaded || by_field {
                    return flat;
                }
                let lambert = (dx * light.x - dy * light.y + nz * light.z).max(0.0);
                let k = (0.45 + 0.55 * camera.nearness(d)) * (0.30 + 0.70 * lambert);
                color.map(|c| (c * k).round().clamp(0.0, 255.0) as u8)
            },
        );
    }
    if let (true, Some(range)) = (options.legend_strip() > 0, range) {
        draw_legend(&mut image, options, range);
    }
    Ok(image)
}

/// A tick label: three significant digits, in plain decimals from 0.01 to 9999 and in
/// scientific notation outside (`1.20e-4`), 0 as `0`.
#[cfg(feature = "png")]
pub(crate) fn tick_label(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (0.01..10_000.0).contains(&a) {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.2e}")
    }
}

/// The legend in the strip on the right: the title (quantity and unit) at the top, a vertical
/// colour bar from the range's low end (bottom) to its high end (top) with five labelled ticks.
#[cfg(feature = "png")]
fn draw_legend(image: &mut RgbImage, options: &PngOptions, (lo, hi): (f64, f64)) {
    let scale = legend_scale(options);
    let g = i64::from(GLYPH * scale);
    let (w, h) = (i64::from(options.width), i64::from(options.height));
    let ink = match options.background {
        Background::White => Rgb([30, 30, 30]),
        Background::Dark => Rgb([230, 230, 230]),
    };
    let title = options.color_by.title();
    let title_x = (w - i64::from(text_width(title, scale)) - g / 2).max(0);
    draw_text(image, (title_x, g / 2), title, scale, ink);
    let strip_x = w - i64::from(options.legend_strip());
    let (bar_x, bar_w) = (strip_x + g / 2, g + g / 2);
    let (top, bottom) = (3 * g, h - 2 * g);
    if bottom <= top {
        return;
    }
    let map = options.color_by.color_map();
    for y in top..=bottom {
        let t = (bottom - y) as f64 / (bottom - top) as f64;
        let c = Rgb(map.at(t));
        for x in bar_x..bar_x + bar_w {
            if (0..w).contains(&x) {
                image.put_pixel(x as u32, y as u32, c);
            }
        }
    }
    for k in 0..5 {
        let t = f64::from(k) / 4.0;
        let y = bottom - ((bottom - top) as f64 * t).round() as i64;
        for x in bar_x + bar_w..bar_x + bar_w + g / 3 {
            if (0..w).contains(&x) {
                image.put_pixel(x as u32, y as u32, ink);
            }
        }
        let label = tick_label(lo + t * (hi - lo));
        draw_text(
            image,
            (bar_x + bar_w + g / 2, y - g / 2),
            &label,
            scale,
            ink,
        );
    }
}

/// Fills the disc of `radius` around (cx, cy), always including the pixel that holds the centre,
/// where the depth test passes. `depth_at(nz)` gives a pixel's depth from the sphere normal's z;
/// `shade(dx, dy, nz, depth)` its color, from the offset in radii (dx right, dy down).
#[cfg(feature = "png")]
fn draw_particle(
    image: &mut RgbImage,
    depth: &mut [Real],
    (cx, cy): (Real, Real),
    radius: Real,
    depth_at: impl Fn(Real) -> Real,
    shade: impl Fn(Real, Real, Real, Real) -> [u8; 3],
) {
    let (w, h) = (image.width() as i64, image.height() as i64);
    let x0 = ((cx - radius).floor() as i64).max(0);
    let x1 = ((cx + radius).floor() as i64).min(w - 1);
    let y0 = ((cy - radius).floor() as i64).max(0);
    let y1 = ((cy + radius).floor() as i64).min(h - 1);
    let (hold_x, hold_y) = (cx.floor() as i64, cy.floor() as i64);
    let inv = 1.0 / radius;
    for y in y0..=y1 {
        let dy = (y as Real + 0.5 - cy) * inv;
        for x in x0..=x1 {
            let dx = (x as Real + 0.5 - cx) * inv;
            let r2 = dx * dx + dy * dy;
            let (dx, dy, nz) = if r2 <= 1.0 {
                (dx, dy, (1.0 - r2).sqrt())
            } else if x == hold_x && y == hold_y {
                (0.0, 0.0, 1.0)
            } else {
                continue;
            };
            let d = depth_at(nz);
            let i = (y * w + x) as usize;
            if d > depth[i] {
                depth[i] = d;
                image.put_pixel(x as u32, y as u32, Rgb(shade(dx, dy, nz, d)));
            }
        }
    }
}

/// The twelve edges of the extents box (four in 2D), one pixel wide, under everything.
#[cfg(feature = "png")]
fn draw_outline(image: &mut RgbImage, camera: &Camera, frame: &Frame, color: Rgb<u8>) {
    let (lo, hi) = frame.extents;
    let corner = |c: usize| {
        Vector::new(
            if c & 1 == 0 { lo.x } else { hi.x },
            if c & 2 == 0 { lo.y } else { hi.y },
            if c & 4 == 0 { lo.z } else { hi.z },
        )
    };
    let corners = if frame.dim == Dim::Two { 4 } else { 8 };
    for a in 0..corners {
        for bit in [1, 2, 4] {
            let b = a | bit;
            if b != a && b < corners {
                let (x0, y0, _) = camera.project(corner(a));
                let (x1, y1, _) = camera.project(corner(b));
                draw_line(image, (x0, y0), (x1, y1), color);
            }
        }
    }
}

#[cfg(feature = "png")]
fn draw_line(image: &mut RgbImage, (x0, y0): (Real, Real), (x1, y1): (Real, Real), color: Rgb<u8>) {
    let (w, h) = (image.width() as i64, image.height() as i64);
    let mut plot = |x: Real, y: Real| {
        let (x, y) = (x.floor() as i64, y.floor() as i64);
        if (0..w).contains(&x) && (0..h).contains(&y) {
            image.put_pixel(x as u32, y as u32, color);
        }
    };
    // One pixel per column (or row) along the longer axis, so the line has no gaps.
    let (dx, dy) = (x1 - x0, y1 - y0);
    let along_x = dx.abs() >= dy.abs();
    let (a0, a1, da) = if along_x { (x0, x1, dx) } else { (y0, y1, dy) };
    if da == 0.0 {
        plot(x0, y0);
        return;
    }
    // The camera fits the extents into the image, so this range is at most a few image sides.
    let first = (a0.min(a1).floor() as i64).max(-1);
    let last = (a0.max(a1).floor() as i64).min(w.max(h));
    for i in first..=last {
        let t = ((i as Real + 0.5 - a0) / da).clamp(0.0, 1.0);
        if along_x {
            plot(i as Real + 0.5, y0 + t * dy);
        } else {
            plot(x0 + t * dx, i as Real + 0.5);
        }
    }
}
