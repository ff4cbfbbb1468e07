//! The cookie cutter: scan lines, parity, shell and fill.
//!
//! A cell is filled exactly when its centre is inside the solid. Along every scan line (a row
//! of cell centres parallel to an axis) each shell contributes *toggles*: the index of the
//! first cell past each crossing. Toggles come from the shapes themselves: analytic roots
//! checked against the very comparison [`crate::Sphere::contains`] makes, or exact
//! edge/triangle predicates with symbolic perturbation (a line through a vertex or along an
//! edge is counted consistently), so that rows, columns and depth lines always agree.
//! A filled cell at the end of an inside run along some axis is peripheral (the thesis's
//! scan-line shell with crossings rounded inward), every other filled cell is interior.

use glam::DVec2;

use crate::analytic::{Circle, Sphere};
use crate::budget::{Reservation, bytes_of};
use crate::bvh::other_axes;
use crate::error::{MIN_LENGTH, ShapeError, invalid};
use crate::exact::side3d_sos;
use crate::mesh::triangle_hit_sign;
use crate::polygon::{crossing_before_x, crossing_before_y};
use crate::{CellGrid, CellState, Dim, Real, Vector};

/// How the inside of the shell is found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum FillMethod {
    /// Classic (thesis): the shell from rows, columns and depth lines; in every connected
    /// region of non-shell cells one seed whose parity (crossings along its row) is odd or
    /// even decides the whole region; a non-recursive flood fill (explicit stack) marks it.
    SeedFill,
    /// Modern default: the parity along every row fills the cells directly; the shell is the
    /// filled cells with an empty axis neighbour. Gives the same grid as `SeedFill`.
    #[default]
    ScanParity,
}

/// Options of [`crate::Solid::rasterize`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RasterOptions {
    /// Cells along the solid's largest extent (default 60). The cell size is that extent
    /// divided by `cells`; the other axes get as many cells as cover their extent.
    pub cells: usize,
    /// How the inside is found (default [`FillMethod::ScanParity`]).
    pub fill: FillMethod,
}

impl Default for RasterOptions {
    fn default() -> Self {
        Self {
            cells: 60,
            fill: FillMethod::ScanParity,
        }
    }
}

impl RasterOptions {
    /// `cells` along the largest extent, default fill.
    #[must_use]
    pub fn with_cells(cells: usize) -> Self {
        Self {
            cells,
            ..Self::default()
        }
    }
}

/// The most cells a grid may have (indices are `u32` in the flood fill's stack).
pub const MAX_GRID_CELLS: usize = 1 << 31;

/// The smallest cell size relative to the largest coordinate of the grid's box: below 10⁻¹²
/// of it, neighbouring cell centres are a few thousand ulps apart and the cut is noise.
pub const MIN_RELATIVE_CELL_SIZE: Real = 1e-12;

/// Rejects a cell size below [`MIN_LENGTH`] or too small for the box's coordinates.
fn check_cell_size(
    field: &'static str,
    l: Real,
    aabb: (Vector, Vector),
    axes: usize,
) -> Result<(), ShapeError> {
    if l < MIN_LENGTH {
        return Err(invalid(
            field,
            format!("the cell size {l} m is below MIN_LENGTH = {MIN_LENGTH:e} m"),
        ));
    }
    let far = (0..axes)
        .map(|a| aabb.0[a].abs().max(aabb.1[a].abs()))
        .fold(0.0, Real::max);
    if l < MIN_RELATIVE_CELL_SIZE * far {
        return Err(invalid(
            field,
            format!(
                "the cell size {l} m is below {MIN_RELATIVE_CELL_SIZE:e} of the coordinates \
                 (up to {far} m): cell centres could not be told apart; move the solid nearer \
                 the origin or use larger cells"
            ),
        ));
    }
    Ok(())
}

/// The box's extent and its largest side along the dimension's axes, which must be positive
/// and finite.
fn extent(dim: Dim, (lo, hi): (Vector, Vector)) -> Result<(Vector, Real), ShapeError> {
    let ext = hi - lo;
    let largest = (0..dim.count()).map(|a| ext[a]).fold(0.0, Real::max);
    if !(largest.is_finite() && largest > 0.0) {
        return Err(invalid(
            "aabb",
            format!("extent must be positive and finite, got {ext:?}"),
        ));
    }
    Ok((ext, largest))
}

/// Cells of size `l` covering an extent `e`: an extent that is a whole number of cells up to
/// rounding gets exactly that many, at least one.
fn cells_along(e: Real, l: Real) -> usize {
    let n = e / l;
    let rounded = n.round();
    let n = if (n - rounded).abs() <= 1e-9 * rounded.max(1.0) {
        rounded
    } else {
        n.ceil()
    };
    (n as usize).max(1)
}

/// Refuses a grid of more than [`MAX_GRID_CELLS`] cells (`field` set its size).
fn check_total(field: &'static str, dims: [usize; 3]) -> Result<(), ShapeError> {
    match dims.iter().try_fold(1usize, |acc, &d| acc.checked_mul(d)) {
        Some(t) if t <= MAX_GRID_CELLS => Ok(()),
        _ => Err(invalid(
            field,
            format!("grid {dims:?} exceeds {MAX_GRID_CELLS} cells"),
        )),
    }
}

/// The lattice's lower corner: the box's, on the plane z = 0 in 2D.
fn corner(dim: Dim, lo: Vector) -> Vector {
    match dim {
        Dim::Two => Vector::new(lo.x, lo.y, 0.0),
        Dim::Three => lo,
    }
}

/// Grid geometry: where cell centres are. `centre` reproduces [`CellGrid::cell_centre`] bit
/// for bit, so every predicate sees the same points whichever line it walks.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lattice {
    pub dim: Dim,
    pub origin: Vector,
    pub l: Real,
    pub dims: [usize; 3],
}

impl Lattice {
    pub(crate) fn new(dim: Dim, aabb: (Vector, Vector), cells: usize) -> Result<Self, ShapeError> {
        if cells == 0 {
            return Err(invalid("cells", "must be at least 1"));
        }
        let (ext, largest) = extent(dim, aabb)?;
        let l = largest / cells as Real;
        check_cell_size("cells", l, aabb, dim.count())?;
        let mut dims = [1usize; 3];
        for (a, d) in dims.iter_mut().enumerate().take(dim.count()) {
            *d = cells_along(ext[a], l);
        }
        check_total("cells", dims)?;
        Ok(Self {
            dim,
            origin: corner(dim, aabb.0),
            l,
            dims,
        })
    }

    /// A lattice of spacing exactly `l` covering `aabb`: as many cells per axis as cover the
    /// extent (a whole number up to rounding gets exactly that many), centred on the box so the
    /// shape's margin is the same on both sides.
    pub(crate) fn with_cell_size(
        dim: Dim,
        aabb: (Vector, Vector),
        l: Real,
    ) -> Result<Self, ShapeError> {
        if !(l.is_finite() && l > 0.0) {
            return Err(invalid(
                "cell_size",
                format!("must be positive and finite, got {l}"),
            ));
        }
        let (ext, _) = extent(dim, aabb)?;
        check_cell_size("cell_size", l, aabb, dim.count())?;
        let mut dims = [1usize; 3];
        let mut origin = corner(dim, aabb.0);
        for a in 0..dim.count() {
            let n = ext[a] / l;
            if !(n.is_finite() && n < MAX_GRID_CELLS as Real) {
                return Err(invalid(
                    "cell_size",
                    format!("{l} m is too small for an extent of {} m", ext[a]),
                ));
            }
            dims[a] = cells_along(ext[a], l);
            origin[a] -= 0.5 * (dims[a] as Real * l - ext[a]);
        }
        check_total("cell_size", dims)?;
        Ok(Self {
            dim,
            origin,
            l,
            dims,
        })
    }

    /// Coordinate `axis` of the centres of cells with index `i` along that axis.
    #[inline]
    pub(crate) fn centre(&self, axis: usize, i: usize) -> Real {
        if axis == 2 && self.dim == Dim::Two {
            0.0
        } else {
            self.origin[axis] + (i as Real + 0.5) * self.l
        }
    }

    /// The continuous cell coordinate of `x` along `axis` (cell i spans [i, i + 1)).
    #[inline]
    fn cell_coord(&self, axis: usize, x: Real) -> Real {
        (x - self.origin[axis]) / self.l
    }

    pub(crate) fn empty_grid(&self) -> CellGrid {
        CellGrid::new(self.dim, self.origin, self.l, self.dims)
    }

    /// Axes that carry scan lines.
    pub(crate) fn axes(&self) -> usize {
        self.dim.count()
    }

    /// Number of cells.
    pub(crate) fn cells(&self) -> Real {
        self.dims.iter().map(|&d| d as Real).product()
    }

    /// Number of scan lines along `axis`.
    pub(crate) fn lines(&self, axis: usize) -> Real {
        self.cells() / self.dims[axis] as Real
    }

    /// How many lines along `axis` a box [lo, hi] can meet (an upper bound: its width over the
    /// cell size, plus one, along each of the other two axes).
    pub(crate) fn lines_met(&self, axis: usize, lo: Vector, hi: Vector) -> Real {
        let (u, v) = other_axes(axis);
        let count = |a: usize| {
            if a == 2 && self.dim == Dim::Two {
                1.0
            } else {
                ((hi[a] - lo[a]) / self.l + 1.0).min(self.dims[a] as Real)
            }
        };
        count(u) * count(v)
    }
}

/// A scan line: the cells whose index along `axis` varies, the other indices fixed.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Line {
    pub axis: usize,
    /// Indices along the other two axes (increasing axis order).
    pub j: usize,
    pub k: usize,
}

impl Line {
    #[inline]
    fn point(&self, lat: &Lattice, i: usize) -> Vector {
        let (u, v) = other_axes(self.axis);
        let mut p = Vector::ZERO;
        p[self.axis] = lat.centre(self.axis, i);
        p[u] = lat.centre(u, self.j);
        p[v] = lat.centre(v, self.k);
        p
    }
}

/// Number of cells along a line.
#[inline]
fn line_len(lat: &Lattice, axis: usize) -> usize {
    lat.dims[axis]
}

/// A shell prepared for scan lines.
pub(crate) enum ScanShell<'a> {
    Circle(&'a Circle),
    Sphere(&'a Sphere),
    /// Closed polyline edges in the plane (polygon, NURBS curve tessellation).
    Segments {
        edges: Vec<[DVec2; 2]>,
        buckets: [Buckets; 2],
    },
    /// Closed triangle surface (mesh, NURBS surface tessellation).
    Triangles {
        vertices: &'a [Vector],
        triangles: &'a [[u32; 3]],
        buckets: [Buckets; 3],
    },
}

/// For one axis: which primitives may cross each line (compressed rows over lines j + nu·k).
#[derive(Default)]
pub(crate) struct Buckets {
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl Buckets {
    /// Bytes of the per-line arrays (counts, offsets, fill) along `axis`.
    pub(crate) fn line_bytes(lat: &Lattice, axis: usize) -> u64 {
        bytes_of(lat.lines(axis) + 1.0, 3 * size_of::<u32>())
    }

    /// Bytes per primitive of the temporary spans.
    const SPAN_BYTES: usize = size_of::<Option<((usize, usize), (usize, usize))>>();

    fn build(
        lat: &Lattice,
        axis: usize,
        count: usize,
        mut range: impl FnMut(usize) -> (Vector, Vector),
        budget: &mut Reservation,
    ) -> Result<Self, ShapeError> {
        let (u, v) = other_axes(axis);
        let (nu, nv) = (lat.dims[u], lat.dims[v]);
        let span = |x_lo: Real, x_hi: Real, a: usize, n: usize| -> Option<(usize, usize)> {
            if a == 2 && lat.dim == Dim::Two {
                return Some((0, 0));
            }
            // Exactly the lines whose centre coordinate lies in [x_lo, x_hi] (compared with the
            // very values the predicates see): a primitive whose box misses a line cannot
            // contain its perturbed point. Estimate, then settle by comparison.
            let last = (n - 1) as isize;
            let mut lo = ((lat.cell_coord(a, x_lo) - 0.5).ceil() as isize).clamp(0, last);
            while lo > 0 && lat.centre(a, (lo - 1) as usize) >= x_lo {
                lo -= 1;
            }
            while lo <= last && lat.centre(a, lo as usize) < x_lo {
                lo += 1;
            }
            let mut hi = ((lat.cell_coord(a, x_hi) - 0.5).floor() as isize).clamp(-1, last);
            while hi < last && lat.centre(a, (hi + 1) as usize) <= x_hi {
                hi += 1;
            }
            while hi >= 0 && lat.centre(a, hi as usize) > x_hi {
                hi -= 1;
            }
            (lo <= hi).then_some((lo as usize, hi as usize))
        };
        let span_bytes = bytes_of(count as Real, Self::SPAN_BYTES);
        budget.add(span_bytes)?;
        let mut spans = Vec::with_capacity(count);
        let mut total = 0.0;
        for item in 0..count {
            let (lo, hi) = range(item);
            let s = span(lo[u], hi[u], u, nu).zip(span(lo[v], hi[v], v, nv));
            if let Some(((j0, j1), (k0, k1))) = s {
                total += ((j1 - j0 + 1) * (k1 - k0 + 1)) as Real;
            }
            spans.push(s);
        }
        // The exact item count, before the arrays that hold them.
        if total > u32::MAX as Real {
            return Err(invalid(
                "cells",
                format!("{total} scan-line crossings exceed the u32 index range"),
            ));
        }
        let line_bytes = Self::line_bytes(lat, axis);
        let item_bytes = bytes_of(total, size_of::<u32>());
        budget.add(line_bytes.saturating_add(item_bytes))?;
        let mut counts = vec![0u32; nu * nv + 1];
        for s in &spans {
            if let Some(((j0, j1), (k0, k1))) = *s {
                for k in k0..=k1 {
                    for j in j0..=j1 {
                        counts[j + nu * k] += 1;
                    }
                }
            }
        }
        let mut offsets = vec![0u32; nu * nv + 1];
        for n in 0..nu * nv {
            offsets[n + 1] = offsets[n] + counts[n];
        }
        let mut fill = offsets.clone();
        let mut items = vec![0u32; offsets[nu * nv] as usize];
        for (item, s) in spans.into_iter().enumerate() {
            if let Some(((j0, j1), (k0, k1))) = s {
                for k in k0..=k1 {
                    for j in j0..=j1 {
                        let n = j + nu * k;
                        items[fill[n] as usize] = item as u32;
                        fill[n] += 1;
                    }
                }
            }
        }
        // The spans and the counting arrays are freed; offsets and items stay.
        budget.release(span_bytes);
        budget.release(bytes_of(lat.lines(axis) + 1.0, 2 * size_of::<u32>()));
        Ok(Self { offsets, items })
    }

    #[inline]
    fn get(&self, lat: &Lattice, line: &Line) -> &[u32] {
        let (u, _) = other_axes(line.axis);
        let n = line.j + lat.dims[u] * line.k;
        &self.items[self.offsets[n] as usize..self.offsets[n + 1] as usize]
    }
}

impl<'a> ScanShell<'a> {
    pub(crate) fn segments(
        lat: &Lattice,
        edges: Vec<[DVec2; 2]>,
        budget: &mut Reservation,
    ) -> Result<Self, ShapeError> {
        let range = |e: &[DVec2; 2]| (e[0].min(e[1]).extend(0.0), e[0].max(e[1]).extend(0.0));
        let b0 = Buckets::build(lat, 0, edges.len(), |i| range(&edges[i]), budget)?;
        let b1 = Buckets::build(lat, 1, edges.len(), |i| range(&edges[i]), budget)?;
        Ok(ScanShell::Segments {
            edges,
            buckets: [b0, b1],
        })
    }

    pub(crate) fn triangles(
        lat: &Lattice,
        vertices: &'a [Vector],
        triangles: &'a [[u32; 3]],
        axes: &[usize],
        budget: &mut Reservation,
    ) -> Result<Self, ShapeError> {
        let range = |t: usize| crate::bvh::triangle_box(vertices, triangles[t]);
        let mut buckets: [Buckets; 3] = Default::default();
        for &a in axes {
            buckets[a] = Buckets::build(lat, a, triangles.len(), range, budget)?;
        }
        Ok(ScanShell::Triangles {
            vertices,
            triangles,
            buckets,
        })
    }

    /// At most how many toggles this shell puts on all rows together (what the seed fill keeps
    /// for its parity tests).
    pub(crate) fn row_toggles_bound(&self, lat: &Lattice) -> Real {
        match self {
            ScanShell::Circle(_) | ScanShell::Sphere(_) => 2.0 * lat.lines(0),
            ScanShell::Segments { buckets, .. } => buckets[0].items.len() as Real,
            ScanShell::Triangles { buckets, .. } => buckets[0].items.len() as Real,
        }
    }

    /// Appends this shell's toggles on `line`: for each crossing, the index of the first cell
    /// whose centre lies past it (the line's length when none does).
    pub(crate) fn toggles(&self, lat: &Lattice, line: &Line, out: &mut Vec<u32>) {
        let n = line_len(lat, line.axis);
        match self {
            ScanShell::Circle(c) => {
                let inside = |i: usize| c.contains(line.point(lat, i).truncate());
                let centre = c.centre().extend(0.0);
                ball_run(lat, line, n, centre, c.radius(), inside, out);
            }
            ScanShell::Sphere(s) => {
                let inside = |i: usize| s.contains(line.point(lat, i));
                ball_run(lat, line, n, s.centre(), s.radius(), inside, out);
            }
            ScanShell::Segments { edges, buckets } => {
                let q = line.point(lat, 0);
                for &e in buckets[line.axis].get(lat, line) {
                    let [a, b] = edges[e as usize];
                    let before = |i: usize| {
                        let p = line.point(lat, i).truncate();
                        let hit = if line.axis == 0 {
                            crossing_before_x(a, b, p)
                        } else {
                            crossing_before_y(a, b, p)
                        };
                        hit.unwrap_or(false)
                    };
                    let hits = if line.axis == 0 {
                        crossing_before_x(a, b, q.truncate())
                    } else {
                        crossing_before_y(a, b, q.truncate())
                    };
                    if hits.is_none() {
                        continue;
                    }
                    // Estimated crossing along the line, then settled exactly.
                    let (ax, o) = (line.axis, 1 - line.axis);
                    let t = a[ax] + (q[o] - a[o]) * (b[ax] - a[ax]) / (b[o] - a[o]);
                    out.push(settle(lat, ax, n, t, before));
                }
            }
            ScanShell::Triangles {
                vertices,
                triangles,
                buckets,
            } => {
                let q = line.point(lat, 0);
                let axis = line.axis;
                let (u, v) = other_axes(axis);
                for &t in buckets[axis].get(lat, line) {
                    let tri = triangles[t as usize];
                    let [a, b, c] = crate::mesh::corners(vertices, tri);
                    let Some(n_axis) = triangle_hit_sign(a, b, c, q, axis) else {
                        continue;
                    };
                    let before = |i: usize| {
                        let p = line.point(lat, i);
                        side3d_sos(a.to_array(), b.to_array(), c.to_array(), p.to_array()) == n_axis
                    };
                    let nrm = (b - a).cross(c - a);
                    let est =
                        a[axis] - (nrm[u] * (q[u] - a[u]) + nrm[v] * (q[v] - a[v])) / nrm[axis];
                    out.push(settle(lat, axis, n, est, before));
                }
            }
        }
    }
}

/// The first cell index i in 0..=n with `before(i)` (monotone along the line), starting from
/// the estimate `t` of the crossing coordinate.
fn settle(lat: &Lattice, axis: usize, n: usize, t: Real, before: impl Fn(usize) -> bool) -> u32 {
    let guess = (lat.cell_coord(axis, t) - 0.5).ceil();
    let mut i = if guess.is_nan() {
        0
    } else {
        guess.clamp(0.0, n as Real) as usize
    };
    while i > 0 && before(i - 1) {
        i -= 1;
    }
    while i < n && !before(i) {
        i += 1;
    }
    i as u32
}

/// Toggles of the inside run of a circle or sphere on a line, settled with `inside`, the
/// shape's own comparison, so that every line agrees on every cell.
fn ball_run(
    lat: &Lattice,
    line: &Line,
    n: usize,
    centre: Vector,
    radius: Real,
    inside: impl Fn(usize) -> bool,
    out: &mut Vec<u32>,
) {
    let axis = line.axis;
    let p = line.point(lat, 0);
    let (u, v) = other_axes(axis);
    let mut perp2 = (p[u] - centre[u]).powi(2);
    if !(v == 2 && lat.dim == Dim::Two) {
        perp2 += (p[v] - centre[v]).powi(2);
    }
    // The cell nearest the centre's projection is inside if any cell of the line is.
    let mid = (lat.cell_coord(axis, centre[axis]) - 0.5)
        .round()
        .clamp(0.0, (n - 1) as Real) as usize;
    let start = [mid, mid.saturating_sub(1), (mid + 1).min(n - 1)]
        .into_iter()
        .find(|&i| inside(i));
    let Some(start) = start else { return };
    let half = (radius * radius - perp2).max(0.0).sqrt();
    // Jump near the ends using the roots, then walk to the exact ends.
    let est_first = (lat.cell_coord(axis, centre[axis] - half) - 0.5).ceil();
    let mut first = (est_first.max(0.0) as usize).min(start);
    if inside(first) {
        while first > 0 && inside(first - 1) {
            first -= 1;
        }
    } else {
        while !inside(first) {
            first += 1;
        }
    }
    let est_last = (lat.cell_coord(axis, centre[axis] + half) - 0.5).floor();
    let mut last = (est_last.max(0.0) as usize).clamp(start, n - 1);
    if inside(last) {
        while last + 1 < n && inside(last + 1) {
            last += 1;
        }
    } else {
        while !inside(last) {
            last -= 1;
        }
    }
    out.push(first as u32);
    out.push(last as u32 + 1);
}

/// All scan lines along `axis`.
fn lines(lat: &Lattice, axis: usize) -> impl Iterator<Item = Line> + '_ {
    let (u, v) = other_axes(axis);
    let (nu, nv) = (lat.dims[u], lat.dims[v]);
    (0..nv).flat_map(move |k| (0..nu).map(move |j| Line { axis, j, k }))
}

/// Sorted toggles of all shells on a line.
fn line_toggles(lat: &Lattice, shells: &[ScanShell<'_>], line: &Line, buf: &mut Vec<u32>) {
    buf.clear();
    for s in shells {
        s.toggles(lat, line, buf);
    }
    buf.sort_unstable();
}

/// Merged inside runs [start, end) from sorted toggles.
fn runs(toggles: &[u32], n: usize, mut visit: impl FnMut(usize, usize)) {
    let mut current: Option<(usize, usize)> = None;
    for pair in toggles.chunks(2) {
        let (s, e) = (
            pair[0] as usize,
            pair.get(1).map_or(n, |&e| e as usize).min(n),
        );
        if s >= e {
            continue;
        }
        current = match current {
            Some((cs, ce)) if ce == s => Some((cs, e)),
            Some((cs, ce)) => {
                visit(cs, ce);
                Some((s, e))
            }
            None => Some((s, e)),
        };
    }
    if let Some((s, e)) = current {
        visit(s, e);
    }
}

/// Index of cell i on a line.
#[inline]
fn cell_index(lat: &Lattice, line: &Line, i: usize) -> usize {
    let mut c = [0usize; 3];
    let (u, v) = other_axes(line.axis);
    c[line.axis] = i;
    c[u] = line.j;
    c[v] = line.k;
    c[0] + lat.dims[0] * (c[1] + lat.dims[1] * c[2])
}

pub(crate) fn rasterize(lat: &Lattice, shells: &[ScanShell<'_>], fill: FillMethod) -> CellGrid {
    let mut grid = lat.empty_grid();
    let nx = lat.dims[0];
    let mut buf = Vec::new();
    match fill {
        FillMethod::ScanParity => {
            for line in lines(lat, 0) {
                line_toggles(lat, shells, &line, &mut buf);
                let row = cell_index(lat, &line, 0);
                runs(&buf, nx, |s, e| {
                    grid.states[row + s..row + e].fill(CellState::Interior);
                });
            }
            mark_shell_by_neighbours(&mut grid);
        }
        FillMethod::SeedFill => {
            // The shell: ends of inside runs on rows, columns and depth lines.
            // Exact capacities: what the budget was told (no doubling past it).
            let (mut row_offsets, mut row_toggles) = row_toggle_lists(lat, shells);
            for axis in 0..lat.axes() {
                let n = lat.dims[axis];
                for line in lines(lat, axis) {
                    line_toggles(lat, shells, &line, &mut buf);
                    runs(&buf, n, |s, e| {
                        grid.states[cell_index(lat, &line, s)] = CellState::Peripheral;
                        grid.states[cell_index(lat, &line, e - 1)] = CellState::Peripheral;
                    });
                    if axis == 0 {
                        row_toggles.extend_from_slice(&buf);
                        row_offsets.push(row_toggles.len() as u32);
                    }
                }
            }
            // One parity test per connected region of non-shell cells, then a flood fill.
            let parity = |index: usize| {
                let row = index / nx;
                let i = (index % nx) as u32;
                let t = &row_toggles[row_offsets[row] as usize..row_offsets[row + 1] as usize];
                t.iter().filter(|&&x| x <= i).count() % 2 == 1
            };
            flood_regions(&mut grid, parity);
        }
    }
    grid
}

/// The classic sampled shell: cells holding a sample of a `sampled` shell are peripheral; the
/// other shells add their scan-line shells; then one parity test per region and a flood fill.
pub(crate) fn rasterize_sampled(
    lat: &Lattice,
    shells: &[ScanShell<'_>],
    sampled: &[bool],
    samples: &[Vector],
) -> CellGrid {
    let mut grid = lat.empty_grid();
    let nx = lat.dims[0];
    let scanned: Vec<&ScanShell<'_>> = shells
        .iter()
        .zip(sampled)
        .filter(|(_, s)| !**s)
        .map(|(x, _)| x)
        .collect();
    let mut buf = Vec::new();
    for axis in 0..lat.axes() {
        let n = lat.dims[axis];
        for line in lines(lat, axis) {
            buf.clear();
            for s in &scanned {
                s.toggles(lat, &line, &mut buf);
            }
            buf.sort_unstable();
            runs(&buf, n, |s, e| {
                grid.states[cell_index(lat, &line, s)] = CellState::Peripheral;
                grid.states[cell_index(lat, &line, e - 1)] = CellState::Peripheral;
            });
        }
    }
    for p in samples {
        let mut c = [0usize; 3];
        for (a, ca) in c.iter_mut().enumerate().take(lat.axes()) {
            let x = lat.cell_coord(a, p[a]).floor();
            *ca = x.clamp(0.0, (lat.dims[a] - 1) as Real) as usize;
        }
        let index = grid.index(c[0], c[1], c[2]);
        grid.states[index] = CellState::Peripheral;
    }
    let (mut row_offsets, mut row_toggles) = row_toggle_lists(lat, shells);
    for line in lines(lat, 0) {
        line_toggles(lat, shells, &line, &mut buf);
        row_toggles.extend_from_slice(&buf);
        row_offsets.push(row_toggles.len() as u32);
    }
    let parity = |index: usize| {
        let row = index / nx;
        let i = (index % nx) as u32;
        let t = &row_toggles[row_offsets[row] as usize..row_offsets[row + 1] as usize];
        t.iter().filter(|&&x| x <= i).count() % 2 == 1
    };
    flood_regions(&mut grid, parity);
    grid
}

/// The seed fill's row offsets (starting at 0) and row toggles, empty, with the capacity
/// they will need.
fn row_toggle_lists(lat: &Lattice, shells: &[ScanShell<'_>]) -> (Vec<u32>, Vec<u32>) {
    let toggles: Real = shells.iter().map(|s| s.row_toggles_bound(lat)).sum();
    let mut offsets = Vec::with_capacity(lat.lines(0) as usize + 1);
    offsets.push(0);
    (offsets, Vec::with_capacity(toggles as usize))
}

/// Filled cells with an empty (or missing) axis neighbour become peripheral.
fn mark_shell_by_neighbours(grid: &mut CellGrid) {
    let [nx, ny, nz] = grid.dims;
    let axes = grid.dim.count();
    let strides = [1, nx, nx * ny];
    let dims = [nx, ny, nz];
    let filled: Vec<bool> = grid.states.iter().map(|s| s.is_filled()).collect();
    for index in 0..grid.states.len() {
        if !filled[index] {
            continue;
        }
        let c = grid.coords(index);
        let exposed = (0..axes).any(|a| {
            c[a] == 0
                || c[a] + 1 == dims[a]
                || !filled[index - strides[a]]
                || !filled[index + strides[a]]
        });
        if exposed {
            grid.states[index] = CellState::Peripheral;
        }
    }
}

/// Classic fill: every connected region (4- or 6-connected) of undefined cells gets one
/// parity test; inside regions become interior. Iterative, so a 300³ grid is no risk.
fn flood_regions(grid: &mut CellGrid, parity: impl Fn(usize) -> bool) {
    let [nx, ny, nz] = grid.dims;
    let axes = grid.dim.count();
    let dims = [nx, ny, nz];
    let strides = [1, nx, nx * ny];
    let mut seen = vec![false; grid.states.len()];
    let mut stack: Vec<u32> = Vec::new();
    for seed in 0..grid.states.len() {
        if seen[seed] || grid.states[seed] != CellState::Undefined {
            continue;
        }
        let inside = parity(seed);
        seen[seed] = true;
        stack.push(seed as u32);
        while let Some(index) = stack.pop() {
            let index = index as usize;
            if inside {
                grid.states[index] = CellState::Interior;
            }
            let c = grid.coords(index);
            for a in 0..axes {
                let mut visit = |n: usize| {
                    if !seen[n] && grid.states[n] == CellState::Undefined {
                        seen[n] = true;
                        stack.push(n as u32);
                    }
                };
                if c[a] > 0 {
                    visit(index - strides[a]);
                }
                if c[a] + 1 < dims[a] {
                    visit(index + strides[a]);
                }
            }
        }
    }
}
