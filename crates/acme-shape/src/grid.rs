//! The cookie-cutter grid: equal cubic cells laid over an object's extents, each undefined,
//! peripheral or interior.

use serde::{Deserialize, Serialize};

use crate::budget::{bytes_of, check};
use crate::error::{ShapeError, invalid};
use crate::{Real, Vector};

/// Whether a grid, a shape or a scene is planar or spatial.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Dim {
    /// In the plane z = 0: one cell along z, 4- or 8-neighbour stencils.
    Two,
    /// Full 3D.
    Three,
}

impl Dim {
    /// 2 or 3.
    #[inline]
    #[must_use]
    pub fn count(self) -> usize {
        match self {
            Dim::Two => 2,
            Dim::Three => 3,
        }
    }
}

/// The state of one grid cell (thesis: undefined / peripheral / interior).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(u8)]
pub enum CellState {
    /// Outside the object; dropped when particles are made.
    #[default]
    Undefined = 0,
    /// On the object's shell: becomes a peripheral particle, the only kind that takes part in
    /// contact.
    Peripheral = 1,
    /// Strictly inside the shell.
    Interior = 2,
}

impl CellState {
    /// Peripheral or interior: the cell becomes a particle.
    #[inline]
    #[must_use]
    pub fn is_filled(self) -> bool {
        self != CellState::Undefined
    }
}

/// A grid of equal cubic cells of edge `cell_size` whose cell (0, 0, 0) has its lower corner at
/// `origin`. Cell (i, j, k) is stored at `i + nx·(j + ny·k)`; its centre is
/// `origin + (i + ½, j + ½, k + ½)·cell_size` (in 2D the centre's z is 0 and `nz` is 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CellGrid {
    /// Planar or spatial.
    pub dim: Dim,
    /// Lower corner of cell (0, 0, 0).
    pub origin: Vector,
    /// Edge length l of every cell.
    pub cell_size: Real,
    /// Cells along x, y, z (`[nx, ny, 1]` in 2D).
    pub dims: [usize; 3],
    /// One state per cell, x fastest.
    pub states: Vec<CellState>,
}

impl CellGrid {
    /// An all-undefined grid, its size checked: [`CellGrid::new`] for sizes from user input.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`dims`) for a cell count that overflows `usize` or
    /// exceeds [`crate::MAX_GRID_CELLS`]; [`ShapeError::OverBudget`] above the memory budget.
    pub fn try_new(
        dim: Dim,
        origin: Vector,
        cell_size: Real,
        dims: [usize; 3],
    ) -> Result<Self, ShapeError> {
        let layers = if dim == Dim::Two { 1 } else { dims[2] };
        let count = dims[0]
            .checked_mul(dims[1])
            .and_then(|n| n.checked_mul(layers))
            .filter(|&n| n <= crate::MAX_GRID_CELLS);
        let Some(count) = count else {
            return Err(invalid(
                "dims",
                format!("grid {dims:?} exceeds {} cells", crate::MAX_GRID_CELLS),
            ));
        };
        check("grid", bytes_of(count as Real, size_of::<CellState>()))?;
        Ok(Self::new(dim, origin, cell_size, dims))
    }

    /// An all-undefined grid.
    ///
    /// # Panics
    /// If the cell count overflows `usize` (see [`CellGrid::try_new`]).
    #[must_use]
    pub fn new(dim: Dim, origin: Vector, cell_size: Real, dims: [usize; 3]) -> Self {
        let dims = match dim {
            Dim::Two => [dims[0], dims[1], 1],
            Dim::Three => dims,
        };
        Self {
            dim,
            origin,
            cell_size,
            dims,
            states: vec![CellState::Undefined; dims[0] * dims[1] * dims[2]],
        }
    }

    /// Number of cells.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// True when the grid has no cells.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// Linear index of cell (i, j, k).
    #[inline]
    #[must_use]
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }

    /// Cell coordinates of a linear index.
    #[inline]
    #[must_use]
    pub fn coords(&self, index: usize) -> [usize; 3] {
        let nx = self.dims[0];
        let ny = self.dims[1];
        [index % nx, (index / nx) % ny, index / (nx * ny)]
    }

    /// State of cell (i, j, k).
    #[inline]
    #[must_use]
    pub fn state(&self, i: usize, j: usize, k: usize) -> CellState {
        self.states[self.index(i, j, k)]
    }

    /// Centre of cell (i, j, k); z is 0 in 2D.
    #[inline]
    #[must_use]
    pub fn cell_centre(&self, i: usize, j: usize, k: usize) -> Vector {
        let l = self.cell_size;
        let z = match self.dim {
            Dim::Two => 0.0,
            Dim::Three => self.origin.z + (k as Real + 0.5) * l,
        };
        Vector::new(
            self.origin.x + (i as Real + 0.5) * l,
            self.origin.y + (j as Real + 0.5) * l,
            z,
        )
    }

    /// Number of cells in the given state.
    #[must_use]
    pub fn count(&self, state: CellState) -> usize {
        self.states.iter().filter(|&&s| s == state).count()
    }

    /// Number of filled (peripheral or interior) cells: the particle count.
    #[must_use]
    pub fn filled_count(&self) -> usize {
        self.states.iter().filter(|s| s.is_filled()).count()
    }

    /// Area (2D) or volume (3D) of one cell: l² or l³.
    #[inline]
    #[must_use]
    pub fn cell_measure(&self) -> Real {
        match self.dim {
            Dim::Two => self.cell_size * self.cell_size,
            Dim::Three => self.cell_size * self.cell_size * self.cell_size,
        }
    }

    /// Rasterised area (2D) or volume (3D): filled cells × cell measure.
    #[must_use]
    pub fn filled_measure(&self) -> Real {
        self.filled_count() as Real * self.cell_measure()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_and_coords_round_trip() {
        let g = CellGrid::new(Dim::Three, Vector::ZERO, 0.5, [3, 4, 5]);
        for n in 0..g.len() {
            let [i, j, k] = g.coords(n);
            assert_eq!(g.index(i, j, k), n);
        }
        assert_eq!(g.cell_centre(0, 0, 0), Vector::splat(0.25));
    }

    #[test]
    fn planar_grid_has_one_layer_at_z_zero() {
        let g = CellGrid::new(Dim::Two, Vector::new(0.0, 0.0, -0.5), 1.0, [2, 2, 7]);
        assert_eq!(g.dims, [2, 2, 1]);
        assert_eq!(g.cell_centre(1, 1, 0).z, 0.0);
    }
}
