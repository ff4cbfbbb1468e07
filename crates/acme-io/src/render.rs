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
//! The options are always there (a [`FrameFormats`](crate::FrameFormats) names them); the
//! drawing, [`Camera`] and [`render_png`] are feature `png`.

#[cfg(feature = "png")]
use acme_shape::{Dim, Real, Vector};
#[cfg(feature = "png")]
use image::{Rgb, RgbImage};
use serde::{Deserialize, Serialize};

#[cfg(feature = "png")]
use crate::Frame;
use crate::FrameError;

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

    /// Checks sizes and radius.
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
        Ok(())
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
/// its shorter side on every edge.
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
        let (w, h) = (Real::from(options.width), Real::from(options.height));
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
            centre: (0.5 * (min.x + max.x), 0.5 * (min.y + max.y)),
            depth_range: (min.z, max.z),
        })
    }

    /// The image position (x right, y down, in pixels, continuous) and the depth (world units,
    /// larger is nearer) of a world point. The pixel holding it is (⌊x⌋, ⌊y⌋).
    #[must_use]
    pub fn project(&self, p: Vector) -> (Real, Real, Real) {
        let (w, h) = (Real::from(self.size.0), Real::from(self.size.1));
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
                    // Discs a little wider than the spacing in 3D, so surfaces look closed; a
                    // little narrower in 2D, so the lattice (and its deformation) shows.
                    let factor = if shaded { 0.55 } else { 0.42 };
                    (factor * spacing_estimate(&body.positions, frame.dim) * camera.scale).max(0.5)
                }
            };
            (px, px / camera.scale)
        })
        .collect();
    // Nearest first: with the depth buffer the picture is the same as painting back to front,
    // but hidden pixels fail the depth test before they are shaded.
    let mut particles: Vec<(usize, Real, Real, Real)> = Vec::with_capacity(frame.particle_count());
    for (b, body) in frame.bodies.iter().enumerate() {
        for &p in &body.positions {
            let (x, y, d) = camera.project(p);
            particles.push((b, x, y, d));
        }
    }
    // Stable: equal depths (every 2D particle) keep scene order.
    particles.sort_by(|a, b| b.3.total_cmp(&a.3));
    // Nearest depth drawn so far per pixel.
    let mut depth = vec![Real::NEG_INFINITY; w as usize * h as usize];
    // Light from the upper left, in front, in screen coordinates (right, up, toward viewer).
    let light = Vector::new(-0.45, 0.55, 0.70).normalize();
    let colors: Vec<[Real; 3]> = frame
        .bodies
        .iter()
        .map(|b| b.color.map(Real::from))
        .collect();
    for &(b, cx, cy, cd) in &particles {
        let (radius_px, radius_world) = radii[b];
        let flat = frame.bodies[b].color;
        let color = colors[b];
        draw_particle(
            &mut image,
            &mut depth,
            (cx, cy),
            radius_px,
            |nz| if shaded { cd + nz * radius_world } else { cd },
            |dx, dy, nz, d| {
                if !shaded {
                    return flat;
                }
                let lambert = (dx * light.x - dy * light.y + nz * light.z).max(0.0);
                let k = (0.45 + 0.55 * camera.nearness(d)) * (0.30 + 0.70 * lambert);
                color.map(|c| (c * k).round().clamp(0.0, 255.0) as u8)
            },
        );
    }
    Ok(image)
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
