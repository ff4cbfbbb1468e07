//! Circles and spheres: the shapes with closed-form everything.

use std::f64::consts::{PI, TAU};

use glam::DVec2;

use crate::budget::budgeted_patches;
use crate::error::{ShapeError, check_finite, check_length, invalid};
use crate::{Real, SurfacePatch, Vector};

/// Rejects a radius too small to be told apart from the centre's coordinates (the shape's
/// box would have no width, and every surface point would round onto the centre).
pub(crate) fn check_resolvable(coords: &[Real], radius: Real) -> Result<(), ShapeError> {
    if coords.iter().all(|&c| c - radius < c && c < c + radius) {
        Ok(())
    } else {
        Err(invalid(
            "radius",
            format!("{radius} is below the resolution of the centre's coordinates {coords:?}"),
        ))
    }
}

/// A disc in the plane z = 0 (thesis id 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    centre: DVec2,
    radius: Real,
}

impl Circle {
    /// A circle of `radius` about `centre`.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] for a centre that is not finite or beyond
    /// ±[`crate::MAX_COORDINATE`], or a radius that is not positive and finite, lies outside
    /// [[`crate::MIN_LENGTH`], [`crate::MAX_COORDINATE`]] or is too small to be resolved at the
    /// centre's coordinates.
    pub fn new(centre: DVec2, radius: Real) -> Result<Self, ShapeError> {
        check_finite("centre", &centre.to_array())?;
        check_length("radius", radius)?;
        check_resolvable(&centre.to_array(), radius)?;
        Ok(Self { centre, radius })
    }

    /// The centre.
    #[inline]
    #[must_use]
    pub fn centre(&self) -> DVec2 {
        self.centre
    }

    /// The radius.
    #[inline]
    #[must_use]
    pub fn radius(&self) -> Real {
        self.radius
    }

    /// Lower and upper corners of the bounding box (z = 0).
    #[must_use]
    pub fn aabb(&self) -> (Vector, Vector) {
        let r = DVec2::splat(self.radius);
        ((self.centre - r).extend(0.0), (self.centre + r).extend(0.0))
    }

    /// Strictly inside. The comparison is the one the rasteriser makes for every cell centre.
    #[inline]
    #[must_use]
    pub fn contains(&self, p: DVec2) -> bool {
        let d = p - self.centre;
        d.x * d.x + d.y * d.y < self.radius * self.radius
    }

    /// Distance to the circle, negative inside.
    #[inline]
    #[must_use]
    pub fn signed_distance(&self, p: DVec2) -> Real {
        (p - self.centre).length() - self.radius
    }

    /// π r².
    #[must_use]
    pub fn area(&self) -> Real {
        PI * self.radius * self.radius
    }

    /// 2π r.
    #[must_use]
    pub fn perimeter(&self) -> Real {
        TAU * self.radius
    }

    /// Arcs no longer than `max_size` (so their chords are no longer either), each with its
    /// exact length, its midpoint on the circle and the radial normal.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`max_size`) unless positive and finite;
    /// [`ShapeError::OverBudget`] for more pieces than the memory budget holds.
    pub fn surface_patches(&self, max_size: Real) -> Result<Vec<SurfacePatch>, ShapeError> {
        budgeted_patches(
            max_size,
            |m| self.patch_count(m),
            |m, out| self.patches_into(m, out),
        )
    }

    /// How many pieces [`Circle::surface_patches`] makes. (Not rounded to an even number as a
    /// sphere's sectors are: the pieces of an odd count are symmetric about the x axis only;
    /// docs/contact.md §8f says why 2D was left so.)
    pub(crate) fn patch_count(&self, max_size: Real) -> Real {
        (self.perimeter() / max_size).ceil().max(3.0)
    }

    pub(crate) fn patches_into(&self, max_size: Real, out: &mut Vec<SurfacePatch>) {
        let n = self.patch_count(max_size) as usize;
        let dtheta = TAU / n as Real;
        out.extend((0..n).map(|i| {
            let theta = (i as Real + 0.5) * dtheta;
            let normal = DVec2::new(theta.cos(), theta.sin());
            SurfacePatch {
                centroid: (self.centre + self.radius * normal).extend(0.0),
                normal: normal.extend(0.0),
                area: self.radius * dtheta,
            }
        }));
    }
}

/// A ball (thesis id 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    centre: Vector,
    radius: Real,
}

impl Sphere {
    /// A sphere of `radius` about `centre`.
    ///
    /// # Errors
    /// As [`Circle::new`].
    pub fn new(centre: Vector, radius: Real) -> Result<Self, ShapeError> {
        check_finite("centre", &centre.to_array())?;
        check_length("radius", radius)?;
        check_resolvable(&centre.to_array(), radius)?;
        Ok(Self { centre, radius })
    }

    /// The centre.
    #[inline]
    #[must_use]
    pub fn centre(&self) -> Vector {
        self.centre
    }

    /// The radius.
    #[inline]
    #[must_use]
    pub fn radius(&self) -> Real {
        self.radius
    }

    /// Lower and upper corners of the bounding box.
    #[must_use]
    pub fn aabb(&self) -> (Vector, Vector) {
        let r = Vector::splat(self.radius);
        (self.centre - r, self.centre + r)
    }

    /// Strictly inside. The comparison is the one the rasteriser makes for every cell centre.
    #[inline]
    #[must_use]
    pub fn contains(&self, p: Vector) -> bool {
        let d = p - self.centre;
        d.x * d.x + d.y * d.y + d.z * d.z < self.radius * self.radius
    }

    /// Distance to the sphere, negative inside.
    #[inline]
    #[must_use]
    pub fn signed_distance(&self, p: Vector) -> Real {
        (p - self.centre).length() - self.radius
    }

    /// 4/3 π r³.
    #[must_use]
    pub fn volume(&self) -> Real {
        4.0 / 3.0 * PI * self.radius.powi(3)
    }

    /// 4π r².
    #[must_use]
    pub fn area(&self) -> Real {
        4.0 * PI * self.radius * self.radius
    }

    /// Latitude–longitude pieces: bands of equal polar angle, each cut into equal sectors, with
    /// meridian and parallel arcs no longer than `max_size / 2` (so any two points of a piece
    /// are at most `max_size` apart). Areas are exact (r²·Δφ·Δcos θ); the centroid is the
    /// sphere point at the piece's mean height and mean longitude; the normal is radial.
    ///
    /// # Errors
    /// As [`Circle::surface_patches`].
    pub fn surface_patches(&self, max_size: Real) -> Result<Vec<SurfacePatch>, ShapeError> {
        budgeted_patches(
            max_size,
            |m| self.patch_count(m),
            |m, out| self.patches_into(m, out),
        )
    }

    /// Bands and the sectors of each band of [`Sphere::surface_patches`].
    fn bands(&self, max_size: Real) -> (Real, impl Fn(usize) -> Real) {
        let r = self.radius;
        let half = 0.5 * max_size;
        let bands = (PI * r / half).ceil().max(2.0);
        let dtheta = PI / bands;
        let sectors = move |b: usize| {
            let (t0, t1) = (b as Real * dtheta, (b + 1) as Real * dtheta);
            let rho_max = if t0 <= PI / 2.0 && PI / 2.0 <= t1 {
                r
            } else {
                r * t0.sin().max(t1.sin())
            };
            // A multiple of four: the pieces are then symmetric under the mirrors x → −x and
            // y → −y and the quarter turn about z, so a mirror-symmetric impact stays
            // symmetric (with three sectors, or five, the pieces of a band are not).
            4.0 * (TAU * rho_max / half / 4.0).ceil().max(1.0)
        };
        (bands, sectors)
    }

    /// How many pieces [`Sphere::surface_patches`] makes: exact up to a million bands, an upper
    /// bound (every band as wide as the equator's) beyond.
    pub(crate) fn patch_count(&self, max_size: Real) -> Real {
        let (bands, sectors) = self.bands(max_size);
        if bands <= 1e6 {
            (0..bands as usize).map(sectors).sum()
        } else {
            bands * ((TAU * self.radius / (0.5 * max_size)).ceil() + 3.0)
        }
    }

    pub(crate) fn patches_into(&self, max_size: Real, out: &mut Vec<SurfacePatch>) {
        let r = self.radius;
        let half = 0.5 * max_size;
        let bands = ((PI * r / half).ceil() as usize).max(2);
        let dtheta = PI / bands as Real;
        for b in 0..bands {
            let (t0, t1) = (b as Real * dtheta, (b + 1) as Real * dtheta);
            let rho_max = if t0 <= PI / 2.0 && PI / 2.0 <= t1 {
                r
            } else {
                r * t0.sin().max(t1.sin())
            };
            let sectors = 4 * ((TAU * rho_max / half / 4.0).ceil() as usize).max(1);
            let dphi = TAU / sectors as Real;
            let (z0, z1) = (r * t0.cos(), r * t1.cos());
            let z = 0.5 * (z0 + z1);
            let rho = (r * r - z * z).max(0.0).sqrt();
            let area = r * dphi * (z0 - z1);
            for s in 0..sectors {
                let phi = (s as Real + 0.5) * dphi;
                let normal = Vector::new(rho * phi.cos() / r, rho * phi.sin() / r, z / r);
                out.push(SurfacePatch {
                    centroid: self.centre + r * normal,
                    normal,
                    area,
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_input_is_rejected_with_the_field_named() {
        let err = Circle::new(DVec2::ZERO, -1.0).unwrap_err();
        assert!(matches!(
            err,
            ShapeError::InvalidField {
                field: "radius",
                ..
            }
        ));
        let err = Circle::new(DVec2::new(Real::NAN, 0.0), 1.0).unwrap_err();
        assert!(matches!(
            err,
            ShapeError::InvalidField {
                field: "centre",
                ..
            }
        ));
        let err = Sphere::new(Vector::ZERO, Real::INFINITY).unwrap_err();
        assert!(matches!(
            err,
            ShapeError::InvalidField {
                field: "radius",
                ..
            }
        ));
        assert!(Sphere::new(Vector::ZERO, 0.0).is_err());
    }

    #[test]
    fn patches_tile_the_exact_surface() {
        let s = Sphere::new(Vector::new(1.0, 2.0, 3.0), 0.7).unwrap();
        let max = 1.4 / 60.0;
        let patches = s.surface_patches(max).unwrap();
        let total: Real = patches.iter().map(|p| p.area).sum();
        // The zone areas are exact: the sum equals 4πr² to rounding.
        assert!((total - s.area()).abs() < 1e-10 * s.area());
        for p in &patches {
            assert!((s.signed_distance(p.centroid)).abs() < 1e-12);
            assert!((p.normal.length() - 1.0).abs() < 1e-12);
        }
        let c = Circle::new(DVec2::ZERO, 2.0).unwrap();
        let total: Real = c.surface_patches(0.1).unwrap().iter().map(|p| p.area).sum();
        assert!((total - c.perimeter()).abs() < 1e-12 * c.perimeter());
    }
}
