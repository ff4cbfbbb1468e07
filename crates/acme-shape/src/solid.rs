//! Solids: one or more closed shells, and what can be asked of them.

use crate::budget::{Reservation, bytes_of, check};
use crate::error::{ShapeError, check_positive, invalid};
use std::sync::Arc;

use crate::nurbs::{
    CURVE_BYTES_PER_SAMPLE, CurveTessellation, SURFACE_BYTES_PER_POINT, SurfaceTessellation,
};
use crate::raster::{
    Buckets, FillMethod, Lattice, RasterOptions, ScanShell, rasterize, rasterize_sampled,
};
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
    /// lie both inside and outside the other); the errors of [`Shell::surface_patches`] for the
    /// few dozen sample points of each shell.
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
            let samples = shells
                .iter()
                .enumerate()
                .map(|(i, s)| sample_points(i, s))
                .collect::<Result<Vec<_>, _>>()?;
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
    /// more than 10⁸ pieces would result; [`ShapeError::OverBudget`] for more pieces than the
    /// memory budget holds (see [`Solid::estimate_patch_bytes`]);
    /// [`ShapeError::Overflow`] when a NURBS shell's derivative bound overflows.
    pub fn surface_patches(&self, max_size: Real) -> Result<Vec<SurfacePatch>, ShapeError> {
        check_positive("max_size", max_size)?;
        let plans = self
            .shells
            .iter()
            .map(|s| s.patch_plan(max_size))
            .collect::<Result<Vec<_>, _>>()?;
        let count: Real = plans.iter().map(|p| p.count).sum();
        if count > 1e8 {
            return Err(invalid(
                "max_size",
                format!("{max_size} would cut the surface into {count:e} (more than 10⁸) pieces"),
            ));
        }
        check(
            "surface patches",
            bytes_of(count, size_of::<SurfacePatch>()),
        )?;
        let mut out = Vec::with_capacity(count as usize);
        for ((s, &d), plan) in self.shells.iter().zip(&self.depth).zip(&plans) {
            let start = out.len();
            s.patches_into(plan, max_size, &mut out);
            if d % 2 == 1 {
                for p in &mut out[start..] {
                    p.normal = -p.normal;
                }
            }
        }
        Ok(out)
    }

    /// The bytes [`Solid::surface_patches`] would allocate for `max_size` (exact but for the
    /// vector's growth).
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`max_size`) unless positive and finite;
    /// [`ShapeError::Overflow`] when a NURBS shell's derivative bound overflows.
    pub fn estimate_patch_bytes(&self, max_size: Real) -> Result<u64, ShapeError> {
        check_positive("max_size", max_size)?;
        let mut count = 0.0;
        for s in &self.shells {
            count += s.patch_plan(max_size)?.count;
        }
        Ok(bytes_of(count, size_of::<SurfacePatch>()))
    }

    /// About how many bytes [`Solid::rasterize`] would allocate with `opts`: the grid, the
    /// fill's scratch, the scan-line buckets and the NURBS tessellations. An upper bound but
    /// for the buckets of NURBS tessellations, which are estimated from the surface's area
    /// (each is checked exactly against the budget once its tessellation exists).
    ///
    /// # Errors
    /// As [`Solid::rasterize`], but for [`ShapeError::OverBudget`].
    pub fn estimate_raster_bytes(&self, opts: &RasterOptions) -> Result<u64, ShapeError> {
        let lat = Lattice::new(self.dim, self.aabb, opts.cells)?;
        self.raster_estimate(&lat, opts.fill == FillMethod::SeedFill, false)
    }

    /// As [`Solid::estimate_raster_bytes`], for [`Solid::rasterize_with_cell_size`].
    ///
    /// # Errors
    /// As [`Solid::rasterize_with_cell_size`], but for [`ShapeError::OverBudget`].
    pub fn estimate_raster_bytes_with_cell_size(
        &self,
        cell_size: Real,
        fill: FillMethod,
    ) -> Result<u64, ShapeError> {
        let lat = Lattice::with_cell_size(self.dim, self.aabb, cell_size)?;
        self.raster_estimate(&lat, fill == FillMethod::SeedFill, false)
    }

    /// Bytes of the grid and of the fill's scratch (states, a mark per cell, and for the
    /// seed fill a stack that may hold every cell).
    fn grid_bytes(lat: &Lattice, seed: bool) -> u64 {
        bytes_of(lat.cells(), if seed { 6 } else { 2 })
    }

    fn raster_estimate(&self, lat: &Lattice, seed: bool, sampled: bool) -> Result<u64, ShapeError> {
        let mut total = Self::grid_bytes(lat, seed || sampled);
        let mut add = |b: u64| total = total.saturating_add(b);
        let axes: Vec<usize> = if seed || sampled {
            (0..lat.axes()).collect()
        } else {
            vec![0]
        };
        let tol = NURBS_RASTER_TOLERANCE * lat.l;
        let span_bytes = 40;
        // Scan-line crossings found on rows: the seed fill keeps them for its parity tests.
        let mut row_items = 0.0;
        for s in &self.shells {
            match s {
                Shell::Circle(_) | Shell::Sphere(_) => row_items += lat.lines(0) * 2.0,
                Shell::Polygon(p) => {
                    for a in 0..2 {
                        let items: Real = p
                            .edges()
                            .map(|[x, y]| {
                                lat.lines_met(a, x.min(y).extend(0.0), x.max(y).extend(0.0))
                            })
                            .sum();
                        if a == 0 {
                            row_items += items;
                        }
                        add(Buckets::line_bytes(lat, a));
                        add(bytes_of(items, 4));
                    }
                    add(bytes_of(p.vertices().len() as Real, 32 + span_bytes));
                }
                Shell::Mesh(m) => {
                    for &a in &axes {
                        let items: Real = m
                            .triangles()
                            .iter()
                            .map(|&t| {
                                let (lo, hi) = crate::bvh::triangle_box(m.vertices(), t);
                                lat.lines_met(a, lo, hi)
                            })
                            .sum();
                        if a == 0 {
                            row_items += items;
                        }
                        add(Buckets::line_bytes(lat, a));
                        add(bytes_of(items, 4));
                    }
                    add(bytes_of(m.triangles().len() as Real, span_bytes));
                }
                Shell::NurbsCurve(c) => {
                    let new = c.tessellation_samples(tol)?;
                    add(bytes_of(new, CURVE_BYTES_PER_SAMPLE));
                    let edges = if new > 0.0 { new } else { c.kept_samples() };
                    // Σ over edges of the rows each meets ≤ length / l + edges.
                    let items = c.perimeter() / lat.l + edges;
                    row_items += items;
                    for a in 0..2 {
                        add(Buckets::line_bytes(lat, a));
                        add(bytes_of(items, 4));
                    }
                    add(bytes_of(edges, 32 + span_bytes));
                }
                Shell::NurbsSurface(c) => {
                    let new = c.tessellation_points(tol)?;
                    add(bytes_of(new, SURFACE_BYTES_PER_POINT));
                    let triangles = 2.0 * if new > 0.0 { new } else { c.kept_points() };
                    // A tessellation's triangles meet about twice the lines its area covers.
                    let items = 2.0 * c.area() / (lat.l * lat.l) + 3.0 * triangles;
                    for &a in &axes {
                        if a == 0 {
                            row_items += items;
                        }
                        add(Buckets::line_bytes(lat, a));
                        add(bytes_of(items, 4));
                    }
                    add(bytes_of(triangles, span_bytes));
                }
            }
        }
        if seed || sampled {
            add(bytes_of(row_items + lat.lines(0) + 1.0, 4));
        }
        if sampled {
            let spacing = 0.5 * lat.l;
            for s in &self.shells {
                match s {
                    Shell::NurbsCurve(c) => {
                        add(bytes_of(
                            c.spaced_sample_count(spacing)?,
                            CURVE_BYTES_PER_SAMPLE + 40,
                        ));
                    }
                    Shell::NurbsSurface(c) => {
                        add(bytes_of(
                            c.spaced_sample_count(spacing)?,
                            SURFACE_BYTES_PER_POINT + 48,
                        ));
                    }
                    _ => {}
                }
            }
        }
        Ok(total)
    }

    /// Cuts the solid into cells (the cookie cutter): a grid over [`Solid::aabb`] with
    /// `opts.cells` equal cubic cells along the largest extent; a cell is filled exactly when
    /// its centre is inside the solid (NURBS: inside a tessellation within
    /// [`NURBS_RASTER_TOLERANCE`] of a cell of the surface), peripheral when an axis neighbour
    /// is empty or off the grid.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`cells`) for zero cells, a grid of more than
    /// [`crate::MAX_GRID_CELLS`] cells, or a cell size below [`crate::MIN_LENGTH`] or below
    /// [`crate::MIN_RELATIVE_CELL_SIZE`] of the box's coordinates; [`ShapeError::OverBudget`]
    /// when the grid, its scratch, the scan-line buckets and the tessellations would exceed the
    /// memory budget (see [`Solid::estimate_raster_bytes`]); [`ShapeError::Overflow`] when a
    /// NURBS shell's derivative bound overflows.
    pub fn rasterize(&self, opts: &RasterOptions) -> Result<CellGrid, ShapeError> {
        let lat = Lattice::new(self.dim, self.aabb, opts.cells)?;
        self.rasterize_on(&lat, opts.fill)
    }

    /// Rasterises on cells of exactly `cell_size` (m), as many as cover the solid's box, the
    /// grid centred on the box: for bodies that must share one lattice spacing whatever their
    /// sizes. [`Solid::rasterize`] instead fixes the number of cells across.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`cell_size`) for a size that is not positive and finite, so
    /// small that the grid would exceed [`crate::MAX_GRID_CELLS`], or below the limits of
    /// [`Solid::rasterize`]; otherwise as [`Solid::rasterize`].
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
        let mut budget = Reservation::new("rasterisation");
        budget.add(Self::grid_bytes(&lat, fill == FillMethod::SeedFill))?;
        let tess = self.tessellations(&lat, &mut budget)?;
        let scan = self.scan_shells(&lat, &tess, &axes, &mut budget)?;
        if fill == FillMethod::SeedFill {
            budget.add(Self::row_toggle_bytes(&lat, &scan))?;
        }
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
        let mut budget = Reservation::new("rasterisation");
        budget.add(Self::grid_bytes(&lat, true))?;
        let tess = self.tessellations(&lat, &mut budget)?;
        let scan = self.scan_shells(&lat, &tess, &axes, &mut budget)?;
        budget.add(Self::row_toggle_bytes(&lat, &scan))?;
        let spacing = 0.5 * lat.l;
        for s in &self.shells {
            match s {
                Shell::NurbsCurve(c) => budget.add(bytes_of(
                    c.spaced_sample_count(spacing)?,
                    CURVE_BYTES_PER_SAMPLE + 40,
                ))?,
                Shell::NurbsSurface(c) => budget.add(bytes_of(
                    c.spaced_sample_count(spacing)?,
                    SURFACE_BYTES_PER_POINT + 48,
                ))?,
                _ => {}
            }
        }
        let mut samples = Vec::new();
        let mut sampled = Vec::new();
        for s in &self.shells {
            match s {
                Shell::NurbsCurve(c) => {
                    samples.extend(
                        c.spaced_samples(spacing)?
                            .into_iter()
                            .map(|p| p.extend(0.0)),
                    );
                    sampled.push(true);
                }
                Shell::NurbsSurface(c) => {
                    samples.extend(c.spaced_samples(spacing)?);
                    sampled.push(true);
                }
                _ => sampled.push(false),
            }
        }
        Ok(rasterize_sampled(&lat, &scan, &sampled, &samples))
    }

    /// Bytes of the row toggles and their offsets the seed fill keeps for its parity tests.
    fn row_toggle_bytes(lat: &Lattice, scan: &[ScanShell<'_>]) -> u64 {
        let toggles: Real = scan.iter().map(|s| s.row_toggles_bound(lat)).sum();
        bytes_of(toggles + lat.lines(0) + 1.0, size_of::<u32>())
    }

    /// Tessellations of the NURBS shells fine enough for this lattice.
    fn tessellations(
        &self,
        lat: &Lattice,
        budget: &mut Reservation,
    ) -> Result<Vec<Tessellation>, ShapeError> {
        let tol = NURBS_RASTER_TOLERANCE * lat.l;
        self.shells
            .iter()
            .map(|s| {
                Ok(match s {
                    Shell::NurbsCurve(c) => {
                        budget.add(bytes_of(
                            c.tessellation_samples(tol)?,
                            CURVE_BYTES_PER_SAMPLE,
                        ))?;
                        Tessellation::Curve(c.tessellation(tol)?)
                    }
                    Shell::NurbsSurface(c) => {
                        budget.add(bytes_of(
                            c.tessellation_points(tol)?,
                            SURFACE_BYTES_PER_POINT,
                        ))?;
                        Tessellation::Surface(c.tessellation(tol)?)
                    }
                    _ => Tessellation::None,
                })
            })
            .collect()
    }

    fn scan_shells<'a>(
        &'a self,
        lat: &Lattice,
        tess: &'a [Tessellation],
        axes: &[usize],
        budget: &mut Reservation,
    ) -> Result<Vec<ScanShell<'a>>, ShapeError> {
        self.shells
            .iter()
            .zip(tess)
            .map(|(s, t)| match (s, t) {
                (Shell::Circle(c), _) => Ok(ScanShell::Circle(c)),
                (Shell::Sphere(c), _) => Ok(ScanShell::Sphere(c)),
                (Shell::Polygon(p), _) => {
                    budget.add(bytes_of(p.vertices().len() as Real, EDGE_BYTES))?;
                    ScanShell::segments(lat, p.edges().collect(), budget)
                }
                (Shell::Mesh(m), _) => {
                    ScanShell::triangles(lat, m.vertices(), m.triangles(), axes, budget)
                }
                (_, Tessellation::Curve(c)) => {
                    budget.add(bytes_of(c.points.len() as Real, EDGE_BYTES))?;
                    ScanShell::segments(lat, c.edges().collect(), budget)
                }
                (_, Tessellation::Surface(t)) => {
                    ScanShell::triangles(lat, t.mesh.vertices(), t.mesh.triangles(), axes, budget)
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

/// Bytes of one edge in a scan shell's edge list.
const EDGE_BYTES: usize = size_of::<[crate::Vector2; 2]>();

enum Tessellation {
    None,
    Curve(Arc<CurveTessellation>),
    Surface(Arc<SurfaceTessellation>),
}

/// A few dozen points on shell `index`'s surface, for nesting tests.
fn sample_points(index: usize, s: &Shell) -> Result<Vec<Vector>, ShapeError> {
    let (lo, hi) = s.aabb();
    let size = (hi - lo).max_element() / 6.0;
    if !(size.is_finite() && size > 0.0) {
        // Constructors reject such shells; never divide a surface by a zero size.
        return Err(invalid(
            "shells",
            format!("shell {index} has an empty bounding box {lo} to {hi}"),
        ));
    }
    let patches = s.surface_patches(size)?;
    let step = (patches.len() / 48).max(1);
    Ok(patches.iter().step_by(step).map(|p| p.centroid).collect())
}
