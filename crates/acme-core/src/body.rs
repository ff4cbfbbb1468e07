//! Bodies: a material's particles and springs, built from a rasterised grid.

use acme_shape::{CellGrid, CellState, Dim, RasterOptions, Real, Solid, SurfacePatch, Vector};
use glam::DMat3;
use serde::{Deserialize, Serialize};

use crate::error::finite;
use crate::lattice::{GridLattice, SpringRecipe, boundary_planes, neighbour_masks};
use crate::particles::SiteIndex;
use crate::{
    CoreError, EmbeddedSurface, LatticeOptions, Material, ParticleClass, Particles, SpringTable,
    Springs,
};

/// One object of the scene: particles joined by springs, the material they are made of, and
/// the exact surface they carry.
///
/// The fields are plain data. `spring_table` must match `springs`: change the springs through
/// [`remove_springs`](Self::remove_springs) or call
/// [`rebuild_spring_table`](Self::rebuild_spring_table) after editing them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// Name (the material's name unless changed).
    pub name: String,
    /// What the body is made of.
    pub material: Material,
    /// Planar or spatial.
    pub dim: Dim,
    /// Lattice spacing l (m): the grid's cell size.
    pub cell_size: Real,
    /// Reference position of lattice site (0, 0, 0): the centre of the grid's cell (0, 0, 0)
    /// (z = 0 in 2D). Site s sits at `lattice_origin + s·l` before anything moves.
    pub lattice_origin: Vector,
    /// How the lattice was made.
    pub options: LatticeOptions,
    /// Particle state.
    pub particles: Particles,
    /// Springs.
    pub springs: Springs,
    /// Particle → spring table of `springs`.
    pub spring_table: SpringTable,
    /// The exact surface carried by the lattice (empty unless embedded).
    pub surface: EmbeddedSurface,
}

impl Body {
    /// Turns a rasterised grid into a body at rest: one particle per filled cell (at the cell
    /// centre, in grid order), springs to every stencil neighbour that exists, masses from the
    /// material (see [`Material::particle_mass`]). A cell marked interior that lacks an axis
    /// neighbour is exposed and becomes peripheral. No surface is embedded; see
    /// [`embed_surface`](Self::embed_surface).
    ///
    /// # Errors
    /// Everything [`Body::check_grid`] refuses, before anything is allocated:
    /// [`CoreError::InvalidGrid`] for a grid without filled cells, with a cell size or origin
    /// out of range, or whose states do not match its dimensions; [`CoreError::StencilDim`]
    /// for a 3D-only stencil on a 2D grid; [`CoreError::NotFinite`] / [`CoreError::NotPositive`]
    /// for masses or spring constants the material cannot give on it;
    /// [`CoreError::FractureNotAboveDent`]; [`CoreError::OverBudget`] for a body above the
    /// memory budget.
    pub fn from_grid(
        grid: &CellGrid,
        material: &Material,
        options: &LatticeOptions,
    ) -> Result<Self, CoreError> {
        Self::from_grid_with(grid, material, options, true)
    }

    /// Rasterises a solid (the cookie cutter, [`Solid::rasterize`]), builds the body as
    /// [`from_grid`](Self::from_grid) does, and embeds the solid's exact surface: its patches,
    /// sampled in pieces at most [`PATCH_SPACING`](crate::PATCH_SPACING) cells across (as
    /// [`Body::builder`] does), merged per dual cell (see [`EmbeddedSurface`]).
    ///
    /// # Errors
    /// [`CoreError::Shape`] if the solid cannot be rasterised or sampled with these options;
    /// the errors of [`from_grid`](Self::from_grid).
    pub fn from_solid(
        solid: &Solid,
        raster: &RasterOptions,
        material: &Material,
        options: &LatticeOptions,
    ) -> Result<Self, CoreError> {
        let grid = solid.rasterize(raster)?;
        let mut body = Self::from_grid(&grid, material, options)?;
        let patches = solid.surface_patches(crate::PATCH_SPACING * grid.cell_size)?;
        body.embed_surface(&patches)?;
        Ok(body)
    }

    pub(crate) fn from_grid_with(
        grid: &CellGrid,
        material: &Material,
        options: &LatticeOptions,
        parallel: bool,
    ) -> Result<Self, CoreError> {
        let invalid = |reason: String| CoreError::InvalidGrid { reason };
        let l = grid.cell_size;
        // Everything checked before anything is allocated (issue 14): the grid's range, the
        // material on this lattice (finite masses and spring constants, an energy threshold's
        // breaking strain above the dent strain) and the memory budget.
        Self::check_grid(grid, material, options)?;
        if !grid.origin.is_finite() {
            return Err(invalid(format!(
                "origin must be finite, got {}",
                grid.origin
            )));
        }
        let [nx, ny, nz] = grid.dims;
        if grid.dim == Dim::Two && nz != 1 {
            return Err(invalid(format!("a 2D grid has one layer, got nz = {nz}")));
        }
        if nx.checked_mul(ny).and_then(|a| a.checked_mul(nz)) != Some(grid.states.len()) {
            return Err(invalid(format!(
                "{} states for dims {:?}",
                grid.states.len(),
                grid.dims
            )));
        }
        if grid.dims.iter().any(|&n| n >= i32::MAX as usize) {
            return Err(invalid(format!(
                "dims {:?} exceed the site range",
                grid.dims
            )));
        }
        let count = grid.filled_count();
        if count == 0 {
            return Err(invalid("no filled cell: the body would be empty".into()));
        }
        if count >= u32::MAX as usize {
            return Err(invalid(format!("{count} particles exceed u32 indices")));
        }
        let stencil = options.stencil;
        let offsets = stencil.forward_offsets(grid.dim)?;
        let constants = stencil.spring_constants(grid.dim, material.young_modulus(), l)?;
        let factors = if options.surface_correction {
            Some(stencil.surface_factors(grid.dim)?)
        } else {
            None
        };

        let lattice = GridLattice::new(
            grid.dims,
            grid.dim,
            grid.states
                .iter()
                .enumerate()
                .filter(|(_, s)| s.is_filled())
                .map(|(n, _)| n),
        );
        let springs = SpringRecipe {
            dim: grid.dim,
            offsets,
            constants,
            factors,
            cell_size: l,
        }
        .build(&lattice, parallel);
        // A cell marked interior that lacks an axis neighbour is exposed: peripheral.
        let full = (1u8 << (2 * grid.dim.count())) - 1;
        let class: Vec<ParticleClass> = lattice
            .sites
            .iter()
            .zip(&lattice.masks)
            .map(|(s, &mask)| {
                let state = grid.state(s[0] as usize, s[1] as usize, s[2] as usize);
                if state == CellState::Interior && mask == full {
                    ParticleClass::Interior
                } else {
                    ParticleClass::Peripheral
                }
            })
            .collect();
        let sites = lattice.sites;
        let lattice_origin = grid.cell_centre(0, 0, 0);
        let position: Vec<Vector> = sites
            .iter()
            .map(|&s| site_position(lattice_origin, l, s))
            .collect();
        let spring_table = SpringTable::build(count, &springs.ends)?;
        let built_springs = (0..count as u32)
            .map(|i| spring_table.of(i).len() as u32)
            .collect();
        Ok(Body {
            name: material.name().to_owned(),
            material: material.clone(),
            dim: grid.dim,
            cell_size: l,
            lattice_origin,
            options: *options,
            particles: Particles {
                position,
                velocity: vec![Vector::ZERO; count],
                mass: vec![material.particle_mass(count, l); count],
                class,
                site: sites,
                built_springs,
            },
            springs,
            spring_table,
            surface: EmbeddedSurface::empty(grid.dim, lattice_origin, l),
        })
    }

    /// Embeds a shape's exact surface (its patches, in the reference configuration): they are
    /// binned to the lattice's dual cells and tied to the surrounding particles (see
    /// [`EmbeddedSurface`]). Replaces any surface embedded before.
    ///
    /// # Errors
    /// [`CoreError::NotFinite`] / [`CoreError::NotPositive`] for a patch with a non-finite
    /// centroid or normal, a negative area, or a zero normal.
    pub fn embed_surface(&mut self, patches: &[SurfacePatch]) -> Result<(), CoreError> {
        self.surface = EmbeddedSurface::build(
            patches,
            &self.particles,
            self.dim,
            self.lattice_origin,
            self.cell_size,
        )?;
        Ok(())
    }

    /// Number of particles.
    #[inline]
    #[must_use]
    pub fn particle_count(&self) -> usize {
        self.particles.len()
    }

    /// Number of springs.
    #[inline]
    #[must_use]
    pub fn spring_count(&self) -> usize {
        self.springs.len()
    }

    /// Reference (undeformed) position of particle `p`: `lattice_origin + site·l`.
    ///
    /// # Panics
    /// If `p` is not a particle index.
    #[inline]
    #[must_use]
    pub fn reference_position(&self, p: usize) -> Vector {
        site_position(self.lattice_origin, self.cell_size, self.particles.site[p])
    }

    /// Gives every particle the rigid velocity `v + ω × (x − c)`, c the centre of mass
    /// (translation plus spin about the centre of mass).
    ///
    /// # Errors
    /// [`CoreError::NotFinite`] for non-finite components; [`CoreError::OutOfRange`] in 2D for
    /// a velocity with a z component or a spin not about z (the motion would leave the plane).
    pub fn set_velocity(&mut self, velocity: Vector, angular: Vector) -> Result<(), CoreError> {
        for (field, v) in [("velocity", velocity), ("angular velocity", angular)] {
            for c in v.to_array() {
                finite(field, c)?;
            }
        }
        if self.dim == Dim::Two {
            if velocity.z != 0.0 {
                return Err(CoreError::OutOfRange {
                    field: "velocity",
                    value: velocity.z,
                    expected: "z = 0 in 2D",
                });
            }
            if angular.x != 0.0 || angular.y != 0.0 {
                return Err(CoreError::OutOfRange {
                    field: "angular velocity",
                    value: angular.x.abs().max(angular.y.abs()),
                    expected: "x = y = 0 in 2D (spin about z only)",
                });
            }
        }
        let c = self.centre_of_mass();
        for (v, &x) in self
            .particles
            .velocity
            .iter_mut()
            .zip(&self.particles.position)
        {
            *v = velocity + angular.cross(x - c);
        }
        Ok(())
    }

    /// Sum of the particle masses (kg).
    #[must_use]
    pub fn total_mass(&self) -> Real {
        self.particles.mass.iter().sum()
    }

    /// Mass-weighted mean position.
    #[must_use]
    pub fn centre_of_mass(&self) -> Vector {
        let p = &self.particles;
        let moment: Vector = p.position.iter().zip(&p.mass).map(|(&x, &m)| m * x).sum();
        moment / self.total_mass()
    }

    /// Linear momentum Σ m·v.
    #[must_use]
    pub fn momentum(&self) -> Vector {
        let p = &self.particles;
        p.velocity.iter().zip(&p.mass).map(|(&v, &m)| m * v).sum()
    }

    /// Angular momentum about the centre of mass, Σ m (x − c) × v.
    #[must_use]
    pub fn angular_momentum(&self) -> Vector {
        self.angular_momentum_about(self.centre_of_mass())
    }

    /// Angular momentum about `point`, Σ m (x − point) × v.
    #[must_use]
    pub fn angular_momentum_about(&self, point: Vector) -> Vector {
        let p = &self.particles;
        p.position
            .iter()
            .zip(&p.velocity)
            .zip(&p.mass)
            .map(|((&x, &v), &m)| m * (x - point).cross(v))
            .sum()
    }

    /// Kinetic energy ½ Σ m v².
    #[must_use]
    pub fn kinetic_energy(&self) -> Real {
        let p = &self.particles;
        0.5 * p
            .velocity
            .iter()
            .zip(&p.mass)
            .map(|(v, &m)| m * v.length_squared())
            .sum::<Real>()
    }

    /// Inertia tensor of the particles about the centre of mass, Σ m (|r|² I − r rᵀ).
    #[must_use]
    pub fn inertia_tensor(&self) -> DMat3 {
        let c = self.centre_of_mass();
        let p = &self.particles;
        let mut t = DMat3::ZERO;
        for (&x, &m) in p.position.iter().zip(&p.mass) {
            let r = x - c;
            t += m
                * (DMat3::from_diagonal(Vector::splat(r.length_squared()))
                    - DMat3::from_cols(r * r.x, r * r.y, r * r.z));
        }
        t
    }

    /// Indices of the peripheral particles, ascending.
    #[must_use]
    pub fn peripheral_indices(&self) -> Vec<u32> {
        self.particles
            .class
            .iter()
            .enumerate()
            .filter(|(_, c)| **c == ParticleClass::Peripheral)
            .map(|(i, _)| i as u32)
            .collect()
    }

    /// Removes the given springs (fracture); duplicates are allowed. The remaining springs keep
    /// their order, so indices above a removed one shift down. Rebuilds the spring table; call
    /// [`reclassify_exposed`](Self::reclassify_exposed) afterwards to update the classes.
    ///
    /// # Errors
    /// [`CoreError::IndexOutOfRange`] if an index is not a spring (nothing is removed then).
    pub fn remove_springs(&mut self, springs: &[u32]) -> Result<(), CoreError> {
        let len = self.springs.len();
        let mut keep = vec![true; len];
        for &s in springs {
            let s = s as usize;
            if s >= len {
                return Err(CoreError::IndexOutOfRange {
                    field: "springs",
                    index: s,
                    len,
                });
            }
            keep[s] = false;
        }
        let sp = &mut self.springs;
        let mut k = keep.iter();
        sp.ends.retain(|_| *k.next().unwrap_or(&true));
        let mut k = keep.iter();
        sp.rest_length.retain(|_| *k.next().unwrap_or(&true));
        let mut k = keep.iter();
        sp.stiffness.retain(|_| *k.next().unwrap_or(&true));
        if !sp.damage.is_empty() {
            let mut k = keep.iter();
            sp.damage.retain(|_| *k.next().unwrap_or(&true));
        }
        self.rebuild_spring_table()
    }

    /// For every spring, the number of free boundary planes it lies in and the number of
    /// distinct axes those planes span (the input of the surface correction, docs/lattice.md
    /// §4): it lies in the plane with outward axis ±m, m perpendicular to it, when neither end
    /// has a particle at the neighbour site ±m.
    #[must_use]
    pub fn boundary_planes(&self) -> Vec<(u32, u32)> {
        let site = &self.particles.site;
        let masks = neighbour_masks(site, self.dim, &SiteIndex::new(site));
        self.springs
            .ends
            .iter()
            .map(|&[p, q]| {
                let (sp, sq) = (site[p as usize], site[q as usize]);
                let o = [sq[0] - sp[0], sq[1] - sp[1], sq[2] - sp[2]];
                boundary_planes(o, masks[p as usize], masks[q as usize], self.dim)
            })
            .collect()
    }

    /// Rebuilds [`spring_table`](Self::spring_table) from [`springs`](Self::springs).
    ///
    /// # Errors
    /// [`CoreError::IndexOutOfRange`] (`springs.ends`) for a spring end that is not a particle
    /// (the table is then left as it was).
    pub fn rebuild_spring_table(&mut self) -> Result<(), CoreError> {
        self.spring_table = SpringTable::build(self.particles.len(), &self.springs.ends)?;
        Ok(())
    }

    /// Makes every interior particle that lacks a spring to one of its axis neighbour sites
    /// (4 in 2D, 6 in 3D) peripheral: it has been exposed, e.g. by a crack (the thesis: a
    /// peripheral particle is one without springs in all axis directions). Returns the
    /// particles that changed, ascending.
    pub fn reclassify_exposed(&mut self) -> Vec<u32> {
        let full = 2 * self.dim.count();
        let mut exposed = Vec::new();
        // Only particles every table covers (hand-edited tables may disagree in length).
        let covered = self
            .particles
            .len()
            .min(self.particles.class.len())
            .min(self.particles.site.len())
            .min(self.spring_table.particle_count());
        for p in 0..covered {
            if self.particles.class[p] != ParticleClass::Interior {
                continue;
            }
            let sp = self.particles.site[p];
            let axis_springs =
                self.spring_table
                    .of(p as u32)
                    .iter()
                    .filter(|&&s| {
                        // Checked lookups: a spring table edited by hand out of step with the
                        // springs (the simulation refuses such a body) must not panic here.
                        let Some(&[a, b]) = self.springs.ends.get(s as usize) else {
                            return false;
                        };
                        let other = if a as usize == p { b } else { a };
                        self.particles.site.get(other as usize).is_some_and(|so| {
                            (0..3).map(|i| (so[i] - sp[i]).abs()).sum::<i32>() == 1
                        })
                    })
                    .count();
            if axis_springs < full {
                self.particles.class[p] = ParticleClass::Peripheral;
                exposed.push(p as u32);
            }
        }
        exposed
    }
}

#[inline]
pub(crate) fn site_position(origin: Vector, l: Real, s: [i32; 3]) -> Vector {
    origin + l * Vector::new(s[0] as Real, s[1] as Real, s[2] as Real)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::statics::block_grid;

    #[cfg(feature = "parallel")]
    #[test]
    fn parallel_build_is_bit_identical() {
        // 34³ particles: above the parallel threshold, several chunks.
        let grid = block_grid(Dim::Three, [34, 34, 34], 0.01);
        let m = Material::builder("m")
            .density(1.0)
            .young_modulus(1.0)
            .build()
            .unwrap();
        for options in [LatticeOptions::modern(), LatticeOptions::classic()] {
            let serial = Body::from_grid_with(&grid, &m, &options, false).unwrap();
            let parallel = Body::from_grid_with(&grid, &m, &options, true).unwrap();
            assert_eq!(serial, parallel);
            let bits = |b: &Body| -> Vec<u64> {
                b.springs.stiffness.iter().map(|k| k.to_bits()).collect()
            };
            assert_eq!(bits(&serial), bits(&parallel));
        }
    }
}
