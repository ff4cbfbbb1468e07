//! What a body built from a grid will take, and everything to check before building it: the
//! grid's validity, the material on that lattice, and the memory budget.

use acme_shape::{CellGrid, Dim, MAX_COORDINATE, MIN_LENGTH, MemoryBudget, Real};

use crate::error::positive;
use crate::{Body, CoreError, LatticeOptions, Material};

/// Bytes per grid cell of the cell → particle map a body's lattice is built through.
const BYTES_PER_CELL: u64 = 4;

/// Bytes per particle: position, velocity (24 each), mass (8), class and neighbour mask (1
/// each), its site (12, counted twice for the growth of the list it is gathered in) and its
/// two spring-table offsets (4 each).
const BYTES_PER_PARTICLE: u64 = 24 + 24 + 8 + 1 + 1 + 24 + 4 + 4;

/// Bytes per spring: ends (8), rest length and stiffness (8 each), and its two entries in the
/// particle → spring table (4 each).
const BYTES_PER_SPRING: u64 = 8 + 8 + 8 + 8;

/// The size of the body [`Body::from_grid`] would build from a grid: exact particles, springs
/// bounded by every stencil neighbour being present (the lattice reserves that much).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BodyEstimate {
    /// Particles: the grid's filled cells.
    pub particles: usize,
    /// Springs reserved: particles × forward stencil offsets.
    pub springs: usize,
    /// Peak bytes of the build (the grid itself not counted: the caller holds it).
    pub bytes: u64,
}

impl BodyEstimate {
    /// Refuses this estimate above the memory budget in force ([`MemoryBudget::current`]).
    ///
    /// # Errors
    /// [`CoreError::OverBudget`] (`what` = "body") with the estimate and the budget.
    pub fn check_budget(&self) -> Result<(), CoreError> {
        let budget = MemoryBudget::current().bytes();
        if self.bytes > budget {
            Err(CoreError::OverBudget {
                what: "body",
                estimate: self.bytes,
                budget,
            })
        } else {
            Ok(())
        }
    }
}

impl Body {
    /// How large the body built from `grid` with `options` would be, without building it.
    ///
    /// # Errors
    /// [`CoreError::InvalidGrid`] when the states do not match the grid's dimensions;
    /// [`CoreError::StencilDim`] for a 3D-only stencil on a 2D grid.
    pub fn estimate(grid: &CellGrid, options: &LatticeOptions) -> Result<BodyEstimate, CoreError> {
        let [nx, ny, nz] = grid.dims;
        let cells = nx.checked_mul(ny).and_then(|a| a.checked_mul(nz));
        if cells != Some(grid.states.len()) {
            return Err(CoreError::InvalidGrid {
                reason: format!("{} states for dims {:?}", grid.states.len(), grid.dims),
            });
        }
        let offsets = options.stencil.forward_offsets(grid.dim)?.len();
        let particles = grid.filled_count();
        let springs = particles.saturating_mul(offsets);
        let bytes = (grid.states.len() as u64)
            .saturating_mul(BYTES_PER_CELL)
            .saturating_add((particles as u64).saturating_mul(BYTES_PER_PARTICLE))
            .saturating_add((springs as u64).saturating_mul(BYTES_PER_SPRING));
        Ok(BodyEstimate {
            particles,
            springs,
            bytes,
        })
    }

    /// Everything [`Body::from_grid`] needs to hold before it allocates: the grid is valid
    /// (cell size in [[`MIN_LENGTH`], [`MAX_COORDINATE`]], coordinates within
    /// ±[`MAX_COORDINATE`], states matching the dimensions, at least one and fewer than
    /// `u32::MAX` filled cells, dimensions in the lattice's site range), the material makes
    /// finite positive particle masses and spring constants on it, its thresholds agree on
    /// this lattice ([`Material::check_thresholds`]), and the body fits the memory budget.
    ///
    /// # Errors
    /// [`CoreError::InvalidGrid`], [`CoreError::StencilDim`], [`CoreError::NotFinite`] /
    /// [`CoreError::NotPositive`] (`particle mass`, `spring constant …`),
    /// [`CoreError::FractureNotAboveDent`], [`CoreError::OverBudget`].
    pub fn check_grid(
        grid: &CellGrid,
        material: &Material,
        options: &LatticeOptions,
    ) -> Result<BodyEstimate, CoreError> {
        let invalid = |reason: String| CoreError::InvalidGrid { reason };
        let l = grid.cell_size;
        if !(l.is_finite() && (MIN_LENGTH..=MAX_COORDINATE).contains(&l)) {
            return Err(invalid(format!(
                "cell_size must be finite and in [{MIN_LENGTH:e}, {MAX_COORDINATE:e}], got {l}"
            )));
        }
        if !grid.origin.is_finite() {
            return Err(invalid(format!(
                "origin must be finite, got {}",
                grid.origin
            )));
        }
        if grid.dim == Dim::Two && grid.dims[2] != 1 {
            return Err(invalid(format!(
                "a 2D grid has one layer, got nz = {}",
                grid.dims[2]
            )));
        }
        let estimate = Self::estimate(grid, options)?;
        if grid.dims.iter().any(|&n| n >= i32::MAX as usize) {
            return Err(invalid(format!(
                "dims {:?} exceed the site range",
                grid.dims
            )));
        }
        let far = (0..3)
            .map(|a| {
                let lo = grid.origin[a];
                let hi = lo + grid.dims[a] as Real * l;
                lo.abs().max(hi.abs())
            })
            .fold(0.0, Real::max);
        if far.is_nan() || far > MAX_COORDINATE {
            return Err(invalid(format!(
                "the grid reaches {far:e} m, beyond MAX_COORDINATE = {MAX_COORDINATE:e}"
            )));
        }
        if estimate.particles == 0 {
            return Err(invalid("no filled cell: the body would be empty".into()));
        }
        if estimate.particles >= u32::MAX as usize {
            return Err(invalid(format!(
                "{} particles exceed u32 indices",
                estimate.particles
            )));
        }
        options
            .stencil
            .spring_constants(grid.dim, material.young_modulus(), l)?;
        positive(
            "particle mass",
            material.particle_mass(estimate.particles, l),
        )?;
        material.check_thresholds(options.stencil, grid.dim, l)?;
        estimate.check_budget()?;
        Ok(estimate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::statics::block_grid;
    use crate::{FractureThreshold, Stencil};
    use acme_shape::{RasterOptions, Solid, Sphere, Vector};

    fn rubber() -> Material {
        Material::builder("rubber")
            .density(1100.0)
            .young_modulus(1e7)
            .build()
            .unwrap()
    }

    /// The estimate is an upper bound of what the build allocates, and not a loose one: the
    /// body's own arrays at their lengths come to at least half of it.
    #[test]
    fn estimate_bounds_the_body() {
        let grid = Solid::from_shell(Sphere::new(Vector::ZERO, 1.0).unwrap())
            .rasterize(&RasterOptions::with_cells(24))
            .unwrap();
        for options in [LatticeOptions::modern(), LatticeOptions::classic()] {
            let e = Body::check_grid(&grid, &rubber(), &options).unwrap();
            let b = Body::from_grid(&grid, &rubber(), &options).unwrap();
            assert_eq!(e.particles, b.particle_count());
            assert!(e.springs >= b.spring_count());
            let n = b.particle_count() as u64;
            let s = b.spring_count() as u64;
            let held = n * (24 + 24 + 8 + 1 + 12) + s * (8 + 8 + 8) + (n + 1) * 4 + 2 * s * 4;
            assert!(
                e.bytes >= held && held >= e.bytes / 2,
                "{} vs {held}",
                e.bytes
            );
        }
    }

    /// Issue 14: `Body::from_solid` at 400 cells across allocated gigabytes and aborted. The
    /// grid (64 M cells) is refused by the check before any body allocation.
    #[test]
    fn body_of_400_cells_across_is_over_budget() {
        let ball = Solid::from_shell(Sphere::new(Vector::ZERO, 1.0).unwrap());
        let budget = MemoryBudget::from_bytes(512 << 20);
        let grid = budget
            .scoped(|| ball.rasterize(&RasterOptions::with_cells(400)))
            .unwrap();
        let err = budget
            .scoped(|| Body::check_grid(&grid, &rubber(), &LatticeOptions::modern()))
            .unwrap_err();
        match err {
            CoreError::OverBudget {
                what: "body",
                estimate,
                budget,
            } => {
                assert_eq!(budget, 512 << 20);
                // About 33.5 M particles of 9 springs: some 12 GB.
                assert!(estimate > 10_000_000_000, "{estimate}");
            }
            e => panic!("{e}"),
        }
    }
    /// `Body::from_grid` (and so `from_solid` and the builder) makes the same check before it
    /// allocates (issue 14: it did its own checks and skipped the budget).
    #[test]
    fn from_grid_refuses_a_body_over_the_budget() {
        let ball = Solid::from_shell(Sphere::new(Vector::ZERO, 1.0).unwrap());
        let budget = MemoryBudget::from_bytes(16 << 20);
        let grid = budget
            .scoped(|| ball.rasterize(&RasterOptions::with_cells(60)))
            .unwrap();
        let err = budget
            .scoped(|| Body::from_grid(&grid, &rubber(), &LatticeOptions::modern()))
            .unwrap_err();
        assert!(
            matches!(err, CoreError::OverBudget { what: "body", budget, .. } if budget == 16 << 20),
            "{err}"
        );
        // Under a budget that holds it, the same grid builds.
        let roomy = MemoryBudget::from_bytes(1 << 30);
        assert!(
            roomy
                .scoped(|| Body::from_grid(&grid, &rubber(), &LatticeOptions::modern()))
                .is_ok()
        );
    }

    #[test]
    fn extreme_grids_and_materials_are_named() {
        let m = rubber();
        let opts = LatticeOptions::modern();
        let mut tiny = block_grid(Dim::Three, [2, 2, 2], 1e-300);
        assert!(matches!(
            Body::check_grid(&tiny, &m, &opts),
            Err(CoreError::InvalidGrid { .. })
        ));
        // Y·l overflows although both are finite.
        tiny.cell_size = 1e10;
        let stiff = Material::builder("s")
            .density(1.0)
            .young_modulus(1e300)
            .build()
            .unwrap();
        assert!(matches!(
            Body::check_grid(&tiny, &stiff, &opts),
            Err(CoreError::NotFinite {
                field: "spring constant (young_modulus × cell_size)",
                ..
            })
        ));
        // ρ·l³ underflows to a zero particle mass.
        let light = Material::builder("l")
            .density(1e-300)
            .young_modulus(1.0)
            .build()
            .unwrap();
        let small = block_grid(Dim::Three, [2, 2, 2], 1e-20);
        assert!(matches!(
            Body::check_grid(&small, &light, &opts),
            Err(CoreError::NotPositive {
                field: "particle mass",
                ..
            })
        ));
        let far = CellGrid {
            origin: Vector::splat(1e60),
            ..block_grid(Dim::Three, [2, 2, 2], 1.0)
        };
        assert!(matches!(
            Body::check_grid(&far, &m, &opts),
            Err(CoreError::InvalidGrid { .. })
        ));
        let lying = CellGrid {
            dims: [3, 3, 3],
            ..block_grid(Dim::Three, [2, 2, 2], 1.0)
        };
        assert!(matches!(
            Body::estimate(&lying, &opts),
            Err(CoreError::InvalidGrid { .. })
        ));
        assert!(matches!(
            Body::estimate(
                &block_grid(Dim::Two, [2, 2, 1], 1.0),
                &LatticeOptions {
                    stencil: Stencil::BodyDiagonal,
                    ..opts
                }
            ),
            Err(CoreError::StencilDim { .. })
        ));
    }

    /// Issue 14: an energy-based fracture threshold below the dent strain was accepted.
    #[test]
    fn energy_fracture_below_the_dent_strain_is_rejected_on_the_lattice() {
        // s0 = sqrt(G/(1.8 Y l)) = sqrt(1/(1.8e6 · 0.01)) ≈ 0.0075 at l = 1 cm, Y = 1e6.
        let m = Material::builder("m")
            .density(1000.0)
            .young_modulus(1e6)
            .dent(crate::DentThreshold::Strain(0.01))
            .fracture(FractureThreshold::Energy(1.0))
            .build()
            .unwrap();
        let grid = block_grid(Dim::Three, [3, 3, 3], 0.01);
        match Body::check_grid(&grid, &m, &LatticeOptions::modern()) {
            Err(CoreError::FractureNotAboveDent { dent, fracture }) => {
                assert_eq!(dent, 0.01);
                assert!((fracture - (1.0 / (1.8 * 1e6 * 0.01 as Real)).sqrt()).abs() < 1e-12);
            }
            e => panic!("{e:?}"),
        }
        // On cells 100 times smaller the breaking strain is 10 times larger: accepted.
        let fine = block_grid(Dim::Three, [3, 3, 3], 1e-4);
        assert!(Body::check_grid(&fine, &m, &LatticeOptions::modern()).is_ok());
    }
}
