//! One way to build a body: a solid, a material, a resolution and a motion, turned into a body
//! for the run mode that will step it.

use acme_shape::{FillMethod, Real, Solid, Vector};

use crate::{Body, CoreError, LatticeOptions, Material, Mode, Stencil};

/// The spacing of the surface patches a modern body carries, in cells: every patch is at most
/// half a cell across. [`Body::builder`] and [`Body::from_solid`] both embed at it.
///
/// Chosen by measurement (docs/contact.md, "Patch spacing"): the two-sphere figures move by at
/// most 0.5 % of Hertz's values between a spacing of one cell and a quarter (the lattice's own
/// error is ten times that), and at half a cell they agree with a quarter to 0.1 % at 20 cells
/// per radius for a quarter of the patches.
pub const PATCH_SPACING: Real = 0.5;

/// How fine a body's lattice is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Resolution {
    /// This many cells along the solid's largest extent (the cell size follows).
    Cells(usize),
    /// Cells of exactly this size (m), as many as cover the solid.
    CellSize(Real),
}

/// Builds a [`Body`] from a solid and a material; see [`Body::builder`].
///
/// The run mode is not chosen here: [`build`](Self::build) takes it (and a simulation's
/// `add_body` passes its own), so a body always has what its mode needs — an embedded surface
/// at [`PATCH_SPACING`] in modern mode, the thesis's axis lattice without a surface in classic
/// mode.
///
/// ```
/// use acme_core::{Body, Material, Mode, Vector};
/// use acme_shape::{Solid, Sphere};
///
/// let rubber = Material::builder("rubber").density(1100.0).young_modulus(1e7).build()?;
/// let ball = Solid::from_shell(Sphere::new(Vector::ZERO, 0.05)?);
/// let body = Body::builder(&ball, &rubber)
///     .cells(11)
///     .velocity(Vector::new(1.0, 0.0, 0.0))
///     .name("left")
///     .build(Mode::Modern)?;
/// assert_eq!(body.name, "left");
/// assert!(!body.surface.is_empty());
/// assert!((body.momentum().x - body.total_mass()).abs() < 1e-12);
/// # Ok::<(), acme_core::CoreError>(())
/// ```
#[derive(Clone, Debug)]
pub struct BodyBuilder {
    solid: Solid,
    material: Material,
    resolution: Resolution,
    fill: FillMethod,
    velocity: Vector,
    spin: Vector,
    name: Option<String>,
    stencil: Option<Stencil>,
    surface_correction: Option<bool>,
}

impl Body {
    /// A builder of a body cut from `solid`, made of `material`: 60 cells across, at rest,
    /// named after the material, with the mode's lattice (see [`LatticeOptions::for_mode`]).
    #[must_use]
    pub fn builder(solid: &Solid, material: &Material) -> BodyBuilder {
        BodyBuilder {
            solid: solid.clone(),
            material: material.clone(),
            resolution: Resolution::Cells(acme_shape::RasterOptions::default().cells),
            fill: FillMethod::default(),
            velocity: Vector::ZERO,
            spin: Vector::ZERO,
            name: None,
            stencil: None,
            surface_correction: None,
        }
    }
}

impl BodyBuilder {
    /// `n` cells along the solid's largest extent.
    #[must_use]
    pub fn cells(mut self, n: usize) -> Self {
        self.resolution = Resolution::Cells(n);
        self
    }

    /// Cells of exactly `l` metres.
    #[must_use]
    pub fn cell_size(mut self, l: Real) -> Self {
        self.resolution = Resolution::CellSize(l);
        self
    }

    /// The resolution, either way.
    #[must_use]
    pub fn resolution(mut self, resolution: Resolution) -> Self {
        self.resolution = resolution;
        self
    }

    /// How the inside of the solid is found (default [`FillMethod::ScanParity`]).
    #[must_use]
    pub fn fill(mut self, fill: FillMethod) -> Self {
        self.fill = fill;
        self
    }

    /// Velocity of the centre of mass (m/s).
    #[must_use]
    pub fn velocity(mut self, v: Vector) -> Self {
        self.velocity = v;
        self
    }

    /// Angular velocity about the centre of mass (rad/s).
    #[must_use]
    pub fn spin(mut self, w: Vector) -> Self {
        self.spin = w;
        self
    }

    /// The body's name (default: the material's).
    #[must_use]
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
        self
    }

    /// The stencil, instead of the mode's default.
    #[must_use]
    pub fn stencil(mut self, stencil: Stencil) -> Self {
        self.stencil = Some(stencil);
        self
    }

    /// Whether the boundary springs are stiffened (see [`LatticeOptions::surface_correction`]),
    /// instead of the mode's default.
    #[must_use]
    pub fn surface_correction(mut self, on: bool) -> Self {
        self.surface_correction = Some(on);
        self
    }

    /// The lattice options the body gets in `mode`.
    #[must_use]
    pub fn lattice_options(&self, mode: Mode) -> LatticeOptions {
        let base = LatticeOptions::for_mode(mode);
        LatticeOptions {
            stencil: self.stencil.unwrap_or(base.stencil),
            surface_correction: self.surface_correction.unwrap_or(base.surface_correction),
            mode,
        }
    }

    /// The body, for a run in `mode`: rasterised, its lattice built, in modern mode its exact
    /// surface embedded with patches at most [`PATCH_SPACING`] cells across, then named and set
    /// moving.
    ///
    /// # Errors
    /// [`CoreError::OutOfRange`] (`cells`) for zero cells; [`CoreError::Shape`] when the solid
    /// cannot be rasterised or sampled at this resolution (e.g. a cell size that is not
    /// positive); the errors of [`Body::from_grid`] and [`Body::set_velocity`].
    pub fn build(&self, mode: Mode) -> Result<Body, CoreError> {
        let grid = match self.resolution {
            Resolution::Cells(0) => {
                return Err(CoreError::OutOfRange {
                    field: "cells",
                    value: 0.0,
                    expected: "at least 1",
                });
            }
            Resolution::Cells(cells) => self.solid.rasterize(&acme_shape::RasterOptions {
                cells,
                fill: self.fill,
            })?,
            Resolution::CellSize(l) => self.solid.rasterize_with_cell_size(l, self.fill)?,
        };
        let mut body = Body::from_grid(&grid, &self.material, &self.lattice_options(mode))?;
        if mode == Mode::Modern {
            body.embed_surface(&self.solid.surface_patches(PATCH_SPACING * grid.cell_size)?)?;
        }
        if let Some(name) = &self.name {
            body.name.clone_from(name);
        }
        body.set_velocity(self.velocity, self.spin)?;
        Ok(body)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use acme_shape::{RasterOptions, Sphere};

    fn rubber() -> Material {
        Material::builder("rubber")
            .density(1100.0)
            .young_modulus(1e7)
            .build()
            .unwrap()
    }

    fn ball() -> Solid {
        Solid::from_shell(Sphere::new(Vector::new(0.01, 0.0, 0.0), 0.05).unwrap())
    }

    #[test]
    fn modern_body_is_the_grid_body_with_its_surface_at_half_a_cell() {
        let built = Body::builder(&ball(), &rubber())
            .cells(9)
            .build(Mode::Modern)
            .unwrap();
        let grid = ball().rasterize(&RasterOptions::with_cells(9)).unwrap();
        let mut by_hand = Body::from_grid(&grid, &rubber(), &LatticeOptions::modern()).unwrap();
        by_hand
            .embed_surface(&ball().surface_patches(0.5 * grid.cell_size).unwrap())
            .unwrap();
        assert_eq!(built, by_hand);
    }

    #[test]
    fn classic_body_has_the_axis_lattice_and_no_surface() {
        let b = Body::builder(&ball(), &rubber())
            .cells(7)
            .build(Mode::Classic)
            .unwrap();
        assert_eq!(b.options, LatticeOptions::classic());
        assert!(b.surface.is_empty());
    }

    #[test]
    fn cell_size_is_exact_and_the_grid_centred() {
        let l = 0.0123;
        let b = Body::builder(&ball(), &rubber())
            .cell_size(l)
            .build(Mode::Modern)
            .unwrap();
        assert_eq!(b.cell_size, l);
        // Centred: the particles' mean sits on the sphere's centre to a fraction of a cell.
        let c = b.centre_of_mass();
        assert!((c - Vector::new(0.01, 0.0, 0.0)).length() < 0.5 * l, "{c}");
    }

    #[test]
    fn motion_and_name_are_applied_and_bad_resolutions_refused() {
        let w = Vector::new(0.0, 0.0, 3.0);
        let b = Body::builder(&ball(), &rubber())
            .cells(7)
            .velocity(Vector::X)
            .spin(w)
            .name("a")
            .build(Mode::Modern)
            .unwrap();
        assert_eq!(b.name, "a");
        assert!((b.momentum() / b.total_mass() - Vector::X).length() < 1e-12);
        let l_ang = b.angular_momentum();
        assert!((b.inertia_tensor() * w - l_ang).length() < 1e-9 * l_ang.length());
        for bad in [
            Body::builder(&ball(), &rubber()).cells(0),
            Body::builder(&ball(), &rubber()).cell_size(-1.0),
            Body::builder(&ball(), &rubber()).cell_size(Real::NAN),
            Body::builder(&ball(), &rubber()).cell_size(1e-12),
        ] {
            assert!(bad.build(Mode::Modern).is_err());
        }
    }
}
