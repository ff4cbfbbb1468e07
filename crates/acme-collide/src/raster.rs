//! parry3d-assisted rasterisation of polygonal meshes, and its cross-check against acme-shape's
//! scan-line cookie cutter.
//!
//! Same grid, same meaning: the grid is placed exactly as [`Solid::rasterize`] places it (origin
//! at the mesh's lower corner, `cells` cells along the largest extent), a cell is filled when
//! its centre is inside the mesh, and a filled cell is peripheral when one of its axis
//! neighbours is not filled (or lies outside the grid), interior otherwise.
//!
//! How the parry path decides "inside": along every row of cell centres (parallel to x) the
//! candidate triangles come from parry3d's BVH of the mesh; each is crossed by the row or not,
//! decided in f64 on the mesh's f32 vertices, and the parity of the crossings before a centre
//! says inside. A row that passes within rounding distance of a triangle edge or vertex, or a
//! crossing within rounding distance of a cell centre (an axis-aligned line through a vertex is
//! where parity is fragile), is not trusted: the tie-break classifies every centre of that row
//! with parry's point containment, which uses the mesh's pseudo-normals
//! (`TriMeshFlags::ORIENTED`). The mesh's topology is checked explicitly, because
//! `TriMesh::with_flags` ignores topology errors.
//!
//! acme-shape's scan lines use exact predicates on the f64 mesh; the parry path works on the
//! mesh rounded to f32, so the two can differ only for cell centres within about 1e-7 of the
//! mesh's size from its surface, which are on the peripheral layer.

use acme_shape::{CellGrid, CellState, Dim, PolyMesh, RasterOptions, Real, Solid, Vector};
use parry3d::bounding_volume::Aabb;
use parry3d::query::PointQuery;

use crate::CollideError;
use crate::mesh::MeshCheck;

/// Which rasteriser [`rasterize_mesh`] runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum MeshRasterizer {
    /// acme-shape's scan-line cookie cutter ([`Solid::rasterize`]): exact predicates. The
    /// default: it is also the faster (see docs/contact-detection.md).
    #[default]
    ScanLine,
    /// Row parity over parry3d's BVH with a point-containment tie-break
    /// ([`ParryRasterizer`]).
    ParryParity,
}

/// Rasterises a closed mesh with the chosen method; both give the same grid placement and
/// cell semantics.
///
/// # Errors
/// [`CollideError::Shape`] from acme-shape (bad options, too many cells),
/// [`CollideError::InvalidMesh`] from the parry path.
pub fn rasterize_mesh(
    mesh: &PolyMesh,
    opts: &RasterOptions,
    method: MeshRasterizer,
) -> Result<CellGrid, CollideError> {
    match method {
        MeshRasterizer::ScanLine => Ok(Solid::from_shell(mesh.clone()).rasterize(opts)?),
        MeshRasterizer::ParryParity => {
            let parry = ParryRasterizer::new(mesh)?;
            let mut grid = placement(mesh.aabb(), opts.cells)?;
            parry.classify(&mut grid);
            Ok(grid)
        }
    }
}

/// An empty grid placed as acme-shape places one over the box `aabb` with `cells` cells along
/// its largest extent: origin at the lower corner, cell = largest extent / cells, and on the
/// other axes as many cells as cover the extent (an extent that is a whole number of cells up
/// to a relative 1e-9 gets exactly that many).
///
/// # Errors
/// [`CollideError::InvalidMesh`] for zero cells, a degenerate box or more than
/// [`acme_shape::MAX_GRID_CELLS`] cells.
pub fn placement(aabb: (Vector, Vector), cells: usize) -> Result<CellGrid, CollideError> {
    let bad = |reason: String| CollideError::InvalidMesh {
        field: "placement",
        reason,
    };
    if cells == 0 {
        return Err(bad("cells must be at least 1".into()));
    }
    let (lo, hi) = aabb;
    let ext = hi - lo;
    let largest = ext.max_element();
    if !(largest.is_finite() && largest > 0.0 && lo.is_finite()) {
        return Err(bad(format!("box {lo} .. {hi} is not finite and positive")));
    }
    let l = largest / cells as Real;
    let mut dims = [1usize; 3];
    for (a, d) in dims.iter_mut().enumerate() {
        let n = ext[a] / l;
        let rounded = n.round();
        let n = if (n - rounded).abs() <= 1e-9 * rounded.max(1.0) {
            rounded
        } else {
            n.ceil()
        };
        *d = (n as usize).max(1);
    }
    let total = dims.iter().try_fold(1usize, |acc, &d| acc.checked_mul(d));
    if !matches!(total, Some(t) if t <= acme_shape::MAX_GRID_CELLS) {
        return Err(bad(format!(
            "grid {dims:?} exceeds {} cells",
            acme_shape::MAX_GRID_CELLS
        )));
    }
    Ok(CellGrid::new(Dim::Three, lo, l, dims))
}

/// What a parry classification did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ParryRasterStats {
    /// Rows of cell centres classified by parity.
    pub parity_rows: usize,
    /// Rows that needed the point-containment tie-break.
    pub tie_break_rows: usize,
}

/// A closed mesh prepared for parry3d: f32 vertices around the mesh's centre, pseudo-normals,
/// topology checked.
pub struct ParryRasterizer {
    check: MeshCheck,
    /// Half the largest extent: the scale of rounding tolerances.
    scale: Real,
}

impl std::fmt::Debug for ParryRasterizer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParryRasterizer")
            .field("origin", &self.check.origin)
            .field("triangles", &self.check.mesh.indices().len())
            .finish_non_exhaustive()
    }
}

impl ParryRasterizer {
    /// Prepares `mesh`.
    ///
    /// # Errors
    /// [`CollideError::InvalidMesh`] when parry's view of the mesh (after rounding to f32 and
    /// merging duplicate vertices) is not closed, consistently oriented and outward.
    pub fn new(mesh: &PolyMesh) -> Result<Self, CollideError> {
        let check = MeshCheck::new(mesh.vertices(), mesh.triangles())?;
        if !check.closed {
            return Err(CollideError::InvalidMesh {
                field: "topology",
                reason: "the mesh seen by parry is open".into(),
            });
        }
        let scale = 0.5 * (check.bounds.max - check.bounds.min).max_element();
        Ok(Self { check, scale })
    }

    /// Fills `grid` (any placement; 3D) from the mesh: filled cells where the centre is inside,
    /// then peripheral / interior by axis neighbours. Previous states are overwritten.
    pub fn classify(&self, grid: &mut CellGrid) -> ParryRasterStats {
        let mut stats = ParryRasterStats::default();
        let [nx, ny, nz] = grid.dims;
        let mut inside = vec![false; grid.len()];
        let mesh = &self.check.mesh;
        let origin = self.check.origin;
        // Rounding tolerances: f64 arithmetic on coordinates of size `scale`.
        let eps_w = 1e-10 * self.scale * self.scale;
        let eps_x = 1e-10 * self.scale;
        let pad = (1e-6 * self.scale) as f32;
        let x_lo = (grid.cell_centre(0, 0, 0).x - origin.x) as f32 - 1.0 - self.scale as f32;
        let x_hi = (grid.cell_centre(nx - 1, 0, 0).x - origin.x) as f32 + 1.0 + self.scale as f32;
        let mut crossings: Vec<Real> = Vec::new();
        for k in 0..nz {
            for j in 0..ny {
                let c = grid.cell_centre(0, j, k) - origin;
                let (y, z) = (c.y, c.z);
                let line = Aabb::new(
                    glam::Vec3::new(x_lo, y as f32 - pad, z as f32 - pad),
                    glam::Vec3::new(x_hi, y as f32 + pad, z as f32 + pad),
                );
                crossings.clear();
                let mut trusted = true;
                for t in mesh.bvh().intersect_aabb(&line) {
                    let tri = mesh.indices()[t as usize];
                    let [a, b, cc] = tri.map(|i| mesh.vertices()[i as usize].as_dvec3());
                    // Edge functions of (y, z) against the triangle projected on the yz plane.
                    let w =
                        |p: Vector, q: Vector| (q.y - p.y) * (z - p.z) - (q.z - p.z) * (y - p.y);
                    let (w0, w1, w2) = (w(b, cc), w(cc, a), w(a, b));
                    if w0.abs() <= eps_w || w1.abs() <= eps_w || w2.abs() <= eps_w {
                        trusted = false;
                        break;
                    }
                    let all_pos = w0 > 0.0 && w1 > 0.0 && w2 > 0.0;
                    let all_neg = w0 < 0.0 && w1 < 0.0 && w2 < 0.0;
                    if all_pos || all_neg {
                        let sum = w0 + w1 + w2;
                        crossings.push((w0 * a.x + w1 * b.x + w2 * cc.x) / sum);
                    }
                }
                if trusted {
                    crossings.sort_unstable_by(Real::total_cmp);
                    let mut before = 0;
                    for i in 0..nx {
                        let x = grid.cell_centre(i, j, k).x - origin.x;
                        while before < crossings.len() && crossings[before] < x - eps_x {
                            before += 1;
                        }
                        if before < crossings.len() && crossings[before] <= x + eps_x {
                            trusted = false;
                            break;
                        }
                        inside[grid.index(i, j, k)] = before % 2 == 1;
                    }
                }
                if trusted {
                    stats.parity_rows += 1;
                } else {
                    stats.tie_break_rows += 1;
                    for i in 0..nx {
                        let p = (grid.cell_centre(i, j, k) - origin).as_vec3();
                        inside[grid.index(i, j, k)] = mesh.contains_local_point(p);
                    }
                }
            }
        }
        shell_from_fill(grid, &inside);
        stats
    }
}

/// Sets each cell of `grid` from `inside`: undefined outside; peripheral when an axis neighbour
/// is outside or off the grid; interior otherwise.
fn shell_from_fill(grid: &mut CellGrid, inside: &[bool]) {
    let [nx, ny, nz] = grid.dims;
    let filled = |i: isize, j: isize, k: isize| {
        i >= 0
            && j >= 0
            && k >= 0
            && (i as usize) < nx
            && (j as usize) < ny
            && (k as usize) < nz
            && inside[i as usize + nx * (j as usize + ny * k as usize)]
    };
    let planar = grid.dim == Dim::Two;
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let n = grid.index(i, j, k);
                grid.states[n] = if !inside[n] {
                    CellState::Undefined
                } else {
                    let (i, j, k) = (i as isize, j as isize, k as isize);
                    let mut open = !filled(i - 1, j, k)
                        || !filled(i + 1, j, k)
                        || !filled(i, j - 1, k)
                        || !filled(i, j + 1, k);
                    if !planar {
                        open |= !filled(i, j, k - 1) || !filled(i, j, k + 1);
                    }
                    if open {
                        CellState::Peripheral
                    } else {
                        CellState::Interior
                    }
                };
            }
        }
    }
}

/// How two rasterisations of the same object on the same placement compare.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Agreement {
    /// Cells filled in at least one of the two grids.
    pub filled_in_either: usize,
    /// Of those, cells in the same state in both.
    pub agreeing: usize,
    /// Cells in different states (anywhere in the grid).
    pub disagreeing: usize,
    /// Disagreeing cells that are peripheral in neither grid (should be zero).
    pub disagreeing_off_shell: usize,
}

impl Agreement {
    /// `agreeing / filled_in_either` (1 when nothing is filled).
    #[must_use]
    pub fn fraction(&self) -> Real {
        if self.filled_in_either == 0 {
            1.0
        } else {
            self.agreeing as Real / self.filled_in_either as Real
        }
    }
}

/// Compares two grids cell by cell.
///
/// # Errors
/// [`CollideError::InvalidMesh`] (field `placement`) when the grids are not placed alike
/// (dimension, origin, cell size, cell counts).
pub fn compare_grids(a: &CellGrid, b: &CellGrid) -> Result<Agreement, CollideError> {
    if a.dim != b.dim || a.origin != b.origin || a.cell_size != b.cell_size || a.dims != b.dims {
        return Err(CollideError::InvalidMesh {
            field: "placement",
            reason: format!(
                "grids differ: origin {} vs {}, cell {} vs {}, dims {:?} vs {:?}",
                a.origin, b.origin, a.cell_size, b.cell_size, a.dims, b.dims
            ),
        });
    }
    let mut r = Agreement::default();
    for (&x, &y) in a.states.iter().zip(&b.states) {
        if x.is_filled() || y.is_filled() {
            r.filled_in_either += 1;
            if x == y {
                r.agreeing += 1;
            }
        }
        if x != y {
            r.disagreeing += 1;
            if x != CellState::Peripheral && y != CellState::Peripheral {
                r.disagreeing_off_shell += 1;
            }
        }
    }
    Ok(r)
}
