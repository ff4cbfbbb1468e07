//! Solids: one or more closed shells, and what can be asked of them.

use crate::error::{ShapeError, check_positive, invalid};
use std::sync::Arc;

use crate::nurbs::{CurveTessellation, SurfaceTessellation};
use crate::raster::{FillMethod, Lattice, RasterOptions, ScanShell, rasterize, rasterize_sampled};
use crate::shell::Shell;
use crate::{CellGrid, Dim, Real, SurfacePatch, Vector};

/// A body's shape: closed shells, all planar or all spatial, that do not cross. A point is
/// inside when it is inside an odd number of shells, so a shell nested in another makes a
/// hole (the thesis's egg shell, a polygon with holes), one nested in that a core, and so on.
#[derive(Clone, Debug)]
pub struct Solid {
    shells: Vec<Shell>,
    /// How many other shells enclose each shell.
    depth: Vec<usize>,
    dim: Dim,
    aabb: (Vector, Vector),
}

impl From<Shell> for Solid {
    fn from(shell: Shell) -> Self {
        Solid::from_shell(shell)
    }
}

impl Solid {
    /// A solid bounded by `shells`.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`shells`) when there are none;
    /// [`ShapeError::MixedDimensions`] when planar and spatial shells are mixed;
    /// [`ShapeError::ShellsIntersect`] when two shells are found to cross (sample points of one
    /// lie both inside and outside the other).
    pub fn new(shells: Vec<Shell>) -> Result<Self, ShapeError> {
        let Some(first) = shells.first() else {
            return Err(invalid("shells", "a solid needs at least one shell"));
        };
        let dim = first.dim();
        for (index, s) in shells.iter().enumerate() {
            if s.dim() != dim {
                return Err(ShapeError::MixedDimensions {
                    index,
                    expected: dim.count(),
                    found: s.dim().count(),
                });
            }
        }
        let mut depth = vec![0; shells.len()];
        if shells.len() > 1 {
            let samples: Vec<Vec<Vector>> = shells.iter().map(sample_points).collect();
            for (a, pa) in samples.iter().enumerate() {
                for (b, sb) in shells.iter().enumerate() {
                    if a == b {
                        continue;
                    }
                    let inside = pa.iter().filter(|&&p| sb.contains(p)).count();
                    if inside == pa.len() {
                        depth[a] += 1;
                    } else if inside != 0 {
                        return Err(ShapeError::ShellsIntersect {
                            first: a.min(b),
                            second: a.max(b),
                        });
                    }
                }
            }
        }
        let aabb = shells.iter().map(Shell::aabb).fold(
            (
                Vector::splat(Real::INFINITY),
                Vector::splat(Real::NEG_INFINITY),
            ),
            |(lo, hi), (l, h)| (lo.min(l), hi.max(h)),
        );
        Ok(Self {
            shells,
            depth,
            dim,
            aabb,
        })
    }

    /// A solid of one shell (always valid).
    #[must_use]
    pub fn from_shell(shell: impl Into<Shell>) -> Self {
        let shell = shell.into();
        let dim = shell.dim();
        let aabb = shell.aabb();
        Self {
            shells: vec![shell],
            depth: vec![0],
            dim,
            aabb,
        }
    }

    /// The shells, in the order given.
    #[must_use]
    pub fn shells(&self) -> &[Shell] {
        &self.shells
    }

    /// Planar or spatial.
    #[inline]
    #[must_use]
    pub fn dim(&self) -> Dim {
        self.dim
    }

    /// Lower and upper corners of the bounding box (z = 0 in 2D): the extents the grid is laid
    /// over.
    #[inline]
    #[must_use]
    pub fn aabb(&self) -> (Vector, Vector) {
        self.aabb
    }

    /// Inside an odd number of shells (2D solids ignore `p.z`).
    #[must_use]
    pub fn contains(&self, p: Vector) -> bool {
        self.shells.iter().filter(|s| s.contains(p)).count() % 2 == 1
    }

    /// Distance to the nearest shell, negative inside the solid.
    #[must_use]
    pub fn signed_distance(&self, p: Vector) -> Real {
        if let [s] = self.shells.as_slice() {
            return s.signed_distance(p);
        }
        let d = self
            .shells
            .iter()
            .map(|s| s.signed_distance(p).abs())
            .fold(Real::INFINITY, Real::min);
        if self.contains(p) { -d } else { d }
    }

    /// Exact area (2D) or volume (3D): the shells' measures, those nested at odd depth
    /// subtracted.
    #[must_use]
    pub fn measure(&self) -> Real {
        self.shells
            .iter()
            .zip(&self.depth)
            .map(|(s, &d)| {
                if d % 2 == 0 {
                    s.measure()
                } else {
                    -s.measure()
                }
            })
            .sum()
    }

    /// Exact perimeter (2D) or surface area (3D), all shells together.
    #[must_use]
    pub fn surface_measure(&self) -> Real {
        self.shells.iter().map(Shell::surface_measure).sum()
    }

    /// The exact surface cut into pieces no larger than `max_size` across, each with its area
    /// (length in 2D), a centroid on the surface and the unit normal pointing out of the solid
    /// (into the hole, for a hole's shell). The areas sum to [`Solid::surface_measure`].
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`max_size`) unless positive and finite, or so small that
    /// more than 10⁸ pieces would result.
    pub fn surface_patches(&self, max_size: Real) -> Result<Vec<SurfacePatch>, ShapeError> {
        check_positive("max_size", max_size)?;
        let ext = self.aabb.1 - self.aabb.0;
        let largest = ext.max_element();
        let estimate = match self.dim {
            Dim::Two => self.surface_measure() / max_size,
            Dim::Three => self.surface_measure() / (max_size * max_size),
        };
        if estimate > 1e8 || largest / max_size > 1e7 {
            return Err(invalid(
                "max_size",
                format!("{max_size} would cut the surface into more than 10⁸ pieces"),
            ));
        }
        let mut out = Vec::new();
        for (s, &d) in self.shells.iter().zip(&self.depth) {
            let start = out.len();
            out.extend(s.surface_patches(max_size));
            if d % 2 == 1 {
                for p in &mut out[start..] {
                    p.normal = -p.normal;
                }
            }
        }
        Ok(out)
    }

    /// Cuts the solid into cells (the cookie cutter): a grid over [`Solid::aabb`] with
    /// `opts.cells` equal cubic cells along the largest extent; a cell is filled exactly when
    /// its centre is inside the solid (NURBS: inside a tessellation within
    /// [`NURBS_RASTER_TOLERANCE`] of a cell of the surface), peripheral when an axis neighbour
    /// is empty or off the grid.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`cells`) for zero cells or a grid of more than
    /// [`crate::MAX_GRID_CELLS`] cells.
    pub fn rasterize(&self, opts: &RasterOptions) -> Result<CellGrid, ShapeError> {
        let lat = Lattice::new(self.dim, self.aabb, opts.cells)?;
        self.rasterize_on(&lat, opts.fill)
    }

    /// Rasterises on cells of exactly `cell_size` (m), as many as cover the solid's box, the
    /// grid centred on the box: for bodies that must share one lattice spacing whatever their
    /// sizes. [`Solid::rasterize`] instead fixes the number of cells across.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`cell_size`) for a size that is not positive and finite, or
    /// so small that the grid would exceed [`crate::MAX_GRID_CELLS`].
    pub fn rasterize_with_cell_size(
        &self,
        cell_size: Real,
        fill: FillMethod,
    ) -> Result<CellGrid, ShapeError> {
        let lat = Lattice::with_cell_size(self.dim, self.aabb, cell_size)?;
        self.rasterize_on(&lat, fill)
    }

    fn rasterize_on(&self, lat: &Lattice, fill: FillMethod) -> Result<CellGrid, ShapeError> {
        let lat = *lat;
        let axes: Vec<usize> = match fill {
            FillMethod::ScanParity => vec![0],
            FillMethod::SeedFill => (0..lat.axes()).collect(),
        };
        let tess = self.tessellations(&lat);
        let scan = self.scan_shells(&lat, &tess, &axes);
        Ok(rasterize(&lat, &scan, fill))
    }

    /// The thesis's own rasterisation of NURBS shells: parametric sample points no more than
    /// half a cell apart (by the derivative bounds of the control net), and every cell holding
    /// one becomes peripheral; then, as in [`FillMethod::SeedFill`], one parity seed per region
    /// and a flood fill. Other shells contribute their scan-line shell. The sampled shell
    /// straddles the surface, so the filled measure overshoots by about half a cell layer
    /// (≈ area·l/2); the scan-line rule of [`Solid::rasterize`] rounds inward instead and
    /// converges to the exact measure. The region parity keeps the result correct wherever the
    /// samples leave no gap; in 2D a spacing below one cell provably leaves none (consecutive
    /// samples fall in 8-adjacent cells, and a closed 8-connected chain separates 4-connected
    /// regions), in 3D the closure is checked by tests, not proven.
    ///
    /// # Errors
    /// As [`Solid::rasterize`].
    pub fn rasterize_sampled(&self, cells: usize) -> Result<CellGrid, ShapeError> {
        let lat = Lattice::new(self.dim, self.aabb, cells)?;
        let axes: Vec<usize> = (0..lat.axes()).collect();
        let tess = self.tessellations(&lat);
        let scan = self.scan_shells(&lat, &tess, &axes);
        let spacing = 0.5 * lat.l;
        let mut samples = Vec::new();
        let mut sampled = Vec::new();
        for s in &self.shells {
            match s {
                Shell::NurbsCurve(c) => {
                    samples.extend(c.spaced_samples(spacing).into_iter().map(|p| p.extend(0.0)));
                    sampled.push(true);
                }
                Shell::NurbsSurface(c) => {
                    samples.extend(c.spaced_samples(spacing));
                    sampled.push(true);
                }
                _ => sampled.push(false),
            }
        }
        Ok(rasterize_sampled(&lat, &scan, &sampled, &samples))
    }

    /// Tessellations of the NURBS shells fine enough for this lattice.
    fn tessellations(&self, lat: &Lattice) -> Vec<Tessellation> {
        let tol = NURBS_RASTER_TOLERANCE * lat.l;
        self.shells
            .iter()
            .map(|s| match s {
                Shell::NurbsCurve(c) => Tessellation::Curve(c.tessellation(tol)),
                Shell::NurbsSurface(c) => Tessellation::Surface(c.tessellation(tol)),
                _ => Tessellation::None,
            })
            .collect()
    }

    fn scan_shells<'a>(
        &'a self,
        lat: &Lattice,
        tess: &'a [Tessellation],
        axes: &[usize],
    ) -> Vec<ScanShell<'a>> {
        self.shells
            .iter()
            .zip(tess)
            .map(|(s, t)| match (s, t) {
                (Shell::Circle(c), _) => ScanShell::Circle(c),
                (Shell::Sphere(c), _) => ScanShell::Sphere(c),
                (Shell::Polygon(p), _) => ScanShell::segments(lat, p.edges().collect()),
                (Shell::Mesh(m), _) => ScanShell::triangles(lat, m.vertices(), m.triangles(), axes),
                (_, Tessellation::Curve(c)) => ScanShell::segments(lat, c.edges().collect()),
                (_, Tessellation::Surface(t)) => {
                    ScanShell::triangles(lat, t.mesh.vertices(), t.mesh.triangles(), axes)
                }
                (Shell::NurbsCurve(_) | Shell::NurbsSurface(_), Tessellation::None) => {
                    unreachable!("every NURBS shell has a tessellation")
                }
            })
            .collect()
    }
}

/// How far (as a fraction of the cell size) the tessellation that stands in for a NURBS shell
/// during rasterisation may lie from the exact surface: cells whose centre is farther than
/// this from the surface are classified exactly.
pub const NURBS_RASTER_TOLERANCE: Real = 0.05;

enum Tessellation {
    None,
    Curve(Arc<CurveTessellation>),
    Surface(Arc<SurfaceTessellation>),
}

/// A few dozen points on a shell's surface, for nesting tests.
fn sample_points(s: &Shell) -> Vec<Vector> {
    let (lo, hi) = s.aabb();
    let size = (hi - lo).max_element() / 6.0;
    let patches = s.surface_patches(size);
    let step = (patches.len() / 48).max(1);
    patches.iter().step_by(step).map(|p| p.centroid).collect()
}
