//! Closed polygonal meshes (thesis id 3): vertices and polygon faces, triangulated internally.

use std::collections::HashMap;
use std::f64::consts::TAU;
use std::sync::OnceLock;

use crate::budget::{budgeted_patches, bytes_of, check};
use crate::bvh::{Bvh, closest_point_on_triangle, other_axes};
use crate::error::{MIN_LENGTH, ShapeError, check_derived, check_finite, check_length, invalid};
use crate::exact::{orient2d, orient2d_sos, side3d_sos};
use crate::{Real, SurfacePatch, Vector};

/// The most icosphere subdivisions accepted (20·4⁷ = 327 680 triangles).
pub const MAX_ICOSPHERE_SUBDIVISIONS: u32 = 7;

/// A closed, manifold, consistently oriented triangle mesh, possibly of several components
/// (each a closed surface; nested components make hollow bodies). Each component's triangles
/// turn counter-clockwise seen from outside the solid it bounds: the constructor flips
/// components that were given inward.
#[derive(Clone, Debug)]
pub struct PolyMesh {
    vertices: Vec<Vector>,
    triangles: Vec<[u32; 3]>,
    volume: Real,
    area: Real,
    aabb: (Vector, Vector),
    /// Built on the first nearest-point or containment query (rasterising does not need it).
    bvh: OnceLock<Bvh>,
}

impl PolyMesh {
    /// A mesh from vertices and polygon faces (vertex indices, three or more per face, in a
    /// consistent order). Faces with more than three vertices are triangulated by ear clipping
    /// in the plane they project best onto; they should be planar.
    ///
    /// If the whole mesh (or one of its components) is consistently oriented but inward, it is
    /// flipped, so that [`PolyMesh::triangles`] always turn counter-clockwise seen from outside.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] for too few vertices or faces, unused vertices, vertices
    /// that are not finite or beyond ±[`crate::MAX_COORDINATE`], an extent below
    /// [`crate::MIN_LENGTH`], or zero enclosed volume; [`ShapeError::IndexOutOfRange`];
    /// [`ShapeError::DegenerateFace`] (fewer than three vertices, a repeated vertex, zero area,
    /// not simple in its plane); [`ShapeError::OpenMesh`]; [`ShapeError::NonManifold`];
    /// [`ShapeError::InconsistentOrientation`] (each naming the faces as well as the edge);
    /// [`ShapeError::Overflow`] (`vertices`) when the volume or the area overflows.
    pub fn new(vertices: Vec<Vector>, faces: Vec<Vec<u32>>) -> Result<Self, ShapeError> {
        if vertices.len() < 4 {
            return Err(invalid(
                "vertices",
                format!(
                    "a closed mesh needs at least 4 vertices, got {}",
                    vertices.len()
                ),
            ));
        }
        if faces.len() < 4 {
            return Err(invalid(
                "faces",
                format!("a closed mesh needs at least 4 faces, got {}", faces.len()),
            ));
        }
        if vertices.len() > u32::MAX as usize {
            return Err(invalid("vertices", "more than u32::MAX vertices"));
        }
        for v in &vertices {
            check_finite("vertices", &v.to_array())?;
        }
        let (lo, hi) = vertices.iter().fold(
            (
                Vector::splat(Real::INFINITY),
                Vector::splat(Real::NEG_INFINITY),
            ),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let extent = (hi - lo).max_element();
        if extent < MIN_LENGTH {
            return Err(invalid(
                "vertices",
                format!("the mesh's extent {extent} is below MIN_LENGTH = {MIN_LENGTH:e}"),
            ));
        }
        let mut triangles = Vec::with_capacity(faces.len() * 2);
        let mut face_of = Vec::with_capacity(faces.len() * 2);
        for (f, face) in faces.iter().enumerate() {
            for &i in face {
                if i as usize >= vertices.len() {
                    return Err(ShapeError::IndexOutOfRange {
                        face: f,
                        index: i,
                        count: vertices.len(),
                    });
                }
            }
            let before = triangles.len();
            triangulate_face(&vertices, face, f, &mut triangles)?;
            face_of.extend(std::iter::repeat_n(f, triangles.len() - before));
        }
        for (t, &tri) in triangles.iter().enumerate() {
            if is_degenerate(&vertices, tri) {
                return Err(ShapeError::DegenerateFace {
                    face: face_of[t],
                    reason: "zero area".into(),
                });
            }
        }
        let mut used = vec![false; vertices.len()];
        for t in &triangles {
            for &i in t {
                used[i as usize] = true;
            }
        }
        if let Some(i) = used.iter().position(|&u| !u) {
            return Err(invalid(
                "vertices",
                format!("vertex {i} is used by no face"),
            ));
        }
        let neighbours =
            check_topology(vertices.len(), &triangles).map_err(|e| e.on_faces(&face_of))?;
        orient_components(&vertices, &mut triangles, &neighbours)?;
        let mesh = Self::from_checked(vertices, triangles);
        check_derived("vertices", "volume", mesh.volume)?;
        check_derived("vertices", "surface area", mesh.area)?;
        Ok(mesh)
    }

    /// Builds the derived data of an already validated, oriented mesh.
    pub(crate) fn from_checked(vertices: Vec<Vector>, triangles: Vec<[u32; 3]>) -> Self {
        let aabb = vertices.iter().fold(
            (
                Vector::splat(Real::INFINITY),
                Vector::splat(Real::NEG_INFINITY),
            ),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let o = 0.5 * (aabb.0 + aabb.1);
        let (mut volume, mut area) = (0.0, 0.0);
        for &t in &triangles {
            let [a, b, c] = corners(&vertices, t);
            volume += (a - o).dot((b - o).cross(c - o));
            area += (b - a).cross(c - a).length();
        }
        Self {
            vertices,
            triangles,
            volume: volume / 6.0,
            area: 0.5 * area,
            aabb,
            bvh: OnceLock::new(),
        }
    }

    /// An axis-aligned cube of six square faces.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] for a centre that is not finite or beyond
    /// ±[`crate::MAX_COORDINATE`], or a half extent that is not positive and finite or lies
    /// outside [[`crate::MIN_LENGTH`], [`crate::MAX_COORDINATE`]].
    pub fn cube(centre: Vector, half_extent: Real) -> Result<Self, ShapeError> {
        check_length("half_extent", half_extent)?;
        Self::cuboid(centre, Vector::splat(half_extent))
    }

    /// An axis-aligned box of six rectangular faces, half extents `half` along x, y, z.
    ///
    /// # Errors
    /// As [`PolyMesh::cube`], for each half extent; the errors of [`PolyMesh::new`] for a half
    /// extent too small to be resolved at the centre's coordinates.
    pub fn cuboid(centre: Vector, half: Vector) -> Result<Self, ShapeError> {
        check_finite("centre", &centre.to_array())?;
        check_length("half.x", half.x)?;
        check_length("half.y", half.y)?;
        check_length("half.z", half.z)?;
        let vertices = (0..8)
            .map(|i| {
                let s = |bit: u32| if i & bit != 0 { 1.0 } else { -1.0 };
                centre + half * Vector::new(s(1), s(2), s(4))
            })
            .collect();
        let faces = [
            [0, 4, 6, 2],
            [1, 3, 7, 5],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 2, 3, 1],
            [4, 5, 7, 6],
        ]
        .iter()
        .map(|f| f.to_vec())
        .collect();
        Self::new(vertices, faces)
    }

    /// A sphere mesh: an icosahedron whose triangles are split in four `subdivisions` times,
    /// every vertex pushed onto the sphere (the mesh lies inside the sphere, its volume below
    /// 4/3 π r³).
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] for a bad centre or radius (as [`PolyMesh::cube`]), or
    /// more than [`MAX_ICOSPHERE_SUBDIVISIONS`] subdivisions; [`ShapeError::OverBudget`] for a
    /// mesh larger than the memory budget; the errors of [`PolyMesh::new`] for a radius too
    /// small to be resolved at the centre.
    pub fn icosphere(centre: Vector, radius: Real, subdivisions: u32) -> Result<Self, ShapeError> {
        check_finite("centre", &centre.to_array())?;
        check_length("radius", radius)?;
        if subdivisions > MAX_ICOSPHERE_SUBDIVISIONS {
            return Err(invalid(
                "subdivisions",
                format!("at most {MAX_ICOSPHERE_SUBDIVISIONS}, got {subdivisions}"),
            ));
        }
        check(
            "icosphere mesh",
            bytes_of(
                20.0 * 4f64.powi(subdivisions as i32),
                MESH_BYTES_PER_TRIANGLE,
            ),
        )?;
        let t = (1.0 + 5.0_f64.sqrt()) / 2.0;
        let mut unit: Vec<Vector> = [
            (-1.0, t, 0.0),
            (1.0, t, 0.0),
            (-1.0, -t, 0.0),
            (1.0, -t, 0.0),
            (0.0, -1.0, t),
            (0.0, 1.0, t),
            (0.0, -1.0, -t),
            (0.0, 1.0, -t),
            (t, 0.0, -1.0),
            (t, 0.0, 1.0),
            (-t, 0.0, -1.0),
            (-t, 0.0, 1.0),
        ]
        .iter()
        .map(|&(x, y, z)| Vector::new(x, y, z).normalize())
        .collect();
        let mut tris: Vec<[u32; 3]> = vec![
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ];
        for _ in 0..subdivisions {
            let mut midpoint: HashMap<(u32, u32), u32> = HashMap::new();
            let mut mid = |a: u32, b: u32, unit: &mut Vec<Vector>| {
                *midpoint.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    unit.push((unit[a as usize] + unit[b as usize]).normalize());
                    (unit.len() - 1) as u32
                })
            };
            let mut next = Vec::with_capacity(tris.len() * 4);
            for &[a, b, c] in &tris {
                let ab = mid(a, b, &mut unit);
                let bc = mid(b, c, &mut unit);
                let ca = mid(c, a, &mut unit);
                next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
            }
            tris = next;
        }
        let vertices = unit.into_iter().map(|u| centre + radius * u).collect();
        Self::new(vertices, tris.into_iter().map(|t| t.to_vec()).collect())
    }

    /// A torus about the z axis through `centre`: tube radius `minor` about a circle of radius
    /// `major`, with `segments_major` × `segments_minor` planar quadrilateral faces.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] unless 0 < minor < major (lengths as for
    /// [`PolyMesh::cube`]) and both segment counts are in 3..=32768;
    /// [`ShapeError::OverBudget`] for a mesh larger than the memory budget; the errors of
    /// [`PolyMesh::new`] for a tube too thin to be resolved.
    pub fn torus(
        centre: Vector,
        major: Real,
        minor: Real,
        segments_major: usize,
        segments_minor: usize,
    ) -> Result<Self, ShapeError> {
        check_finite("centre", &centre.to_array())?;
        check_length("major", major)?;
        check_length("minor", minor)?;
        if minor >= major {
            return Err(invalid(
                "minor",
                format!("must be below major ({major}), got {minor}"),
            ));
        }
        for (field, n) in [
            ("segments_major", segments_major),
            ("segments_minor", segments_minor),
        ] {
            if !(3..=1 << 15).contains(&n) {
                return Err(invalid(field, format!("must be in 3..=32768, got {n}")));
            }
        }
        let (n, m) = (segments_major, segments_minor);
        check(
            "torus mesh",
            bytes_of(2.0 * (n * m) as Real, MESH_BYTES_PER_TRIANGLE),
        )?;
        let mut vertices = Vec::with_capacity(n * m);
        for i in 0..n {
            let theta = TAU * i as Real / n as Real;
            for j in 0..m {
                let phi = TAU * j as Real / m as Real;
                let rho = major + minor * phi.cos();
                vertices.push(
                    centre + Vector::new(rho * theta.cos(), rho * theta.sin(), minor * phi.sin()),
                );
            }
        }
        let id = |i: usize, j: usize| ((i % n) * m + (j % m)) as u32;
        let faces = (0..n)
            .flat_map(|i| {
                (0..m).map(move |j| vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)])
            })
            .collect();
        Self::new(vertices, faces)
    }

    fn bvh(&self) -> &Bvh {
        self.bvh
            .get_or_init(|| Bvh::new(&self.vertices, &self.triangles))
    }

    /// The vertices.
    #[inline]
    #[must_use]
    pub fn vertices(&self) -> &[Vector] {
        &self.vertices
    }

    /// The triangles, counter-clockwise seen from outside.
    #[inline]
    #[must_use]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Lower and upper corners of the bounding box.
    #[inline]
    #[must_use]
    pub fn aabb(&self) -> (Vector, Vector) {
        self.aabb
    }

    /// The enclosed volume, exact for the mesh (divergence theorem over its triangles).
    #[inline]
    #[must_use]
    pub fn volume(&self) -> Real {
        self.volume
    }

    /// The surface area.
    #[inline]
    #[must_use]
    pub fn area(&self) -> Real {
        self.area
    }

    /// Inside, decided exactly (a point on the surface counts as shifted by (ε, ε², ε³)); the
    /// same rule the rasteriser applies to every cell centre.
    #[must_use]
    pub fn contains(&self, p: Vector) -> bool {
        let mut inside = false;
        self.bvh().for_each_on_line(0, p, true, |t| {
            let [a, b, c] = corners(&self.vertices, self.triangles[t as usize]);
            if let Some(before) = triangle_crossing_before(a, b, c, p, 0) {
                inside ^= before;
            }
        });
        inside
    }

    /// The nearest surface point and the triangle it lies on.
    #[must_use]
    pub fn closest_point(&self, p: Vector) -> (Vector, usize) {
        let (t, _) = self
            .bvh()
            .nearest(p, |t| {
                let [a, b, c] = corners(&self.vertices, self.triangles[t as usize]);
                (closest_point_on_triangle(p, a, b, c) - p).length_squared()
            })
            .expect("a validated mesh has triangles");
        let [a, b, c] = corners(&self.vertices, self.triangles[t as usize]);
        (closest_point_on_triangle(p, a, b, c), t as usize)
    }

    /// Exact distance to the nearest triangle, negative inside.
    #[must_use]
    pub fn signed_distance(&self, p: Vector) -> Real {
        let (q, _) = self.closest_point(p);
        let d = (q - p).length();
        if self.contains(p) { -d } else { d }
    }

    /// Every triangle split into k² equal triangles (k = ⌈longest edge / max_size⌉), so no
    /// piece is larger than `max_size` across; exact areas, centroids on the face, face normals.
    /// Two consecutive triangles that make a parallelogram (a quad face split by a diagonal, as
    /// every face of [`PolyMesh::cuboid`]) are cut instead into a grid of equal parallelograms
    /// no larger than `max_size` across (the triangles' density: cells of side at most
    /// `max_size / 2` for a rectangle), which is symmetric under the face's own symmetries,
    /// where the diagonal's triangles are not: a mirror-symmetric impact on a box stays
    /// symmetric.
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

    pub(crate) fn patch_count(&self, max_size: Real) -> Real {
        let mut n = 0.0;
        self.pieces(|piece| {
            n += match piece {
                Piece::Triangle(t) => {
                    let k = triangle_splits(t, max_size);
                    k * k
                }
                Piece::Parallelogram(q) => {
                    let (ku, kv) = parallelogram_splits(q, max_size);
                    ku * kv
                }
            };
        });
        n
    }

    pub(crate) fn patches_into(&self, max_size: Real, out: &mut Vec<SurfacePatch>) {
        self.pieces(|piece| match piece {
            Piece::Triangle(t) => triangle_patches(t, max_size, out),
            Piece::Parallelogram(q) => parallelogram_patches(q, max_size, out),
        });
    }

    /// The triangles in order, each pair of consecutive triangles that make a parallelogram
    /// handed over as one.
    fn pieces(&self, mut each: impl FnMut(Piece)) {
        let mut i = 0;
        while i < self.triangles.len() {
            let t = corners(&self.vertices, self.triangles[i]);
            if let Some(&next) = self.triangles.get(i + 1)
                && let Some(q) = parallelogram(self.triangles[i], next, &self.vertices)
            {
                each(Piece::Parallelogram(q));
                i += 2;
            } else {
                each(Piece::Triangle(t));
                i += 1;
            }
        }
    }
}

/// What [`PolyMesh::surface_patches`] cuts: a triangle, or a parallelogram
/// `[o, o + u, o + u + v, o + v]` (counter-clockwise seen from outside) made of two.
enum Piece {
    Triangle([Vector; 3]),
    Parallelogram([Vector; 4]),
}

/// The parallelogram two triangles make, if they share an edge and their other two corners
/// and the edge's ends bisect each other (so they are coplanar and the union is a
/// parallelogram), with both turning the same way.
fn parallelogram(a: [u32; 3], b: [u32; 3], v: &[Vector]) -> Option<[Vector; 4]> {
    // The corner of `a` not on `b`, and where it sits in `a`.
    let lone = |t: [u32; 3], other: [u32; 3]| {
        let mut out = None;
        for (n, c) in t.iter().enumerate() {
            if !other.contains(c) {
                if out.is_some() {
                    return None;
                }
                out = Some(n);
            }
        }
        out
    };
    let na = lone(a, b)?;
    let nb = lone(b, a)?;
    // a = [r1, p, q] from its lone corner on, counter-clockwise; b then runs q → p on the
    // shared edge, with r2 its lone corner: [r2, q, p].
    let (r1, p, q) = (a[na], a[(na + 1) % 3], a[(na + 2) % 3]);
    let (r2, q2, p2) = (b[nb], b[(nb + 1) % 3], b[(nb + 2) % 3]);
    if q2 != q || p2 != p {
        return None;
    }
    let [r1, p, q, r2] = [r1, p, q, r2].map(|i| v[i as usize]);
    let scale = (p - r1).abs().max((q - r1).abs()).max_element();
    if ((r1 + r2) - (p + q)).abs().max_element() > 1e-12 * scale {
        return None;
    }
    // Corners r1, p, r2, q in turn: o = r1, u = p − r1, v = q − r1, r2 = r1 + u + v.
    Some([r1, p, r2, q])
}

/// (k_u, k_v), the cells along each side of parallelogram `[o, o + u, o + u + v, o + v]`: sides
/// at most s = max_size / (2·√(1 + |cos α|)), α the angle between u and v, so that a cell's
/// longer diagonal, at most s·√(2 + 2|cos α|), is at most max_size / √2, and a rectangle's
/// cells are as large as the triangles [`triangle_patches`] would make of it. As floats, like
/// [`triangle_splits`].
fn parallelogram_splits([o, a, _, c]: [Vector; 4], max_size: Real) -> (Real, Real) {
    let (u, v) = (a - o, c - o);
    let cos = (u.dot(v) / (u.length() * v.length())).abs();
    let s = max_size / (2.0 * (1.0 + cos).sqrt());
    (
        (u.length() / s).ceil().max(1.0),
        (v.length() / s).ceil().max(1.0),
    )
}

fn parallelogram_patches(q: [Vector; 4], max_size: Real, out: &mut Vec<SurfacePatch>) {
    let [o, a, _, c] = q;
    let (u, v) = (a - o, c - o);
    let cross = u.cross(v);
    let len = cross.length();
    if len == 0.0 {
        return;
    }
    let normal = cross / len;
    let (ku, kv) = parallelogram_splits(q, max_size);
    let (ku, kv) = (ku as usize, kv as usize);
    let area = len / (ku * kv) as Real;
    for i in 0..ku {
        for j in 0..kv {
            let (fu, fv) = (
                (i as Real + 0.5) / ku as Real,
                (j as Real + 0.5) / kv as Real,
            );
            out.push(SurfacePatch {
                centroid: o + fu * u + fv * v,
                normal,
                area,
            });
        }
    }
}

/// Peak bytes per triangle of a generated mesh while [`PolyMesh::new`] checks it (faces, the
/// triangulation, the edge map, the vertex links, neighbours; measured about 230).
const MESH_BYTES_PER_TRIANGLE: usize = 256;

/// k, the pieces along each edge of a triangle for [`triangle_patches`] (as a float: it may be
/// huge before the budget refuses it).
fn triangle_splits([a, b, c]: [Vector; 3], max_size: Real) -> Real {
    let longest = (b - a).length().max((c - b).length()).max((a - c).length());
    (longest / max_size).ceil().max(1.0)
}

pub(crate) fn triangle_patches(
    [a, b, c]: [Vector; 3],
    max_size: Real,
    out: &mut Vec<SurfacePatch>,
) {
    let cross = (b - a).cross(c - a);
    let len = cross.length();
    if len == 0.0 {
        return;
    }
    let normal = cross / len;
    let k = triangle_splits([a, b, c], max_size) as usize;
    let area = 0.5 * len / (k * k) as Real;
    let (eu, ev) = ((b - a) / k as Real, (c - a) / k as Real);
    let at = |i: usize, j: usize| a + i as Real * eu + j as Real * ev;
    for i in 0..k {
        for j in 0..k - i {
            let (p, q, r) = (at(i, j), at(i + 1, j), at(i, j + 1));
            out.push(SurfacePatch {
                centroid: (p + q + r) / 3.0,
                normal,
                area,
            });
            if i + j + 2 <= k {
                let s = at(i + 1, j + 1);
                out.push(SurfacePatch {
                    centroid: (q + s + r) / 3.0,
                    normal,
                    area,
                });
            }
        }
    }
}

#[inline]
pub(crate) fn corners(v: &[Vector], t: [u32; 3]) -> [Vector; 3] {
    [v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]]
}

/// For the line along `axis` through p (p shifted by (ε, ε², ε³)): `None` when triangle abc
/// does not cross it, else the sign of the normal's `axis` component. Exact: a line through a
/// vertex or an edge is counted once.
#[inline]
pub(crate) fn triangle_hit_sign(
    a: Vector,
    b: Vector,
    c: Vector,
    p: Vector,
    axis: usize,
) -> Option<i8> {
    let (u, v) = other_axes(axis);
    let pr = |x: Vector| [x[u], x[v]];
    let q = pr(p);
    let s1 = orient2d_sos(pr(a), pr(b), q);
    let s2 = orient2d_sos(pr(b), pr(c), q);
    if s1 != s2 {
        return None;
    }
    let s3 = orient2d_sos(pr(c), pr(a), q);
    if s3 != s1 || s1 == 0 {
        return None;
    }
    // The projected orientation, except that (x, z) is the reverse of the cyclic order (z, x).
    Some(if axis == 1 { -s1 } else { s1 })
}

/// For the line along `axis` through p: `None` when triangle abc does not cross it, else
/// whether the crossing lies before (at a smaller `axis` coordinate than) p.
#[inline]
pub(crate) fn triangle_crossing_before(
    a: Vector,
    b: Vector,
    c: Vector,
    p: Vector,
    axis: usize,
) -> Option<bool> {
    let n_axis = triangle_hit_sign(a, b, c, p, axis)?;
    Some(side3d_sos(a.to_array(), b.to_array(), c.to_array(), p.to_array()) == n_axis)
}

fn is_degenerate(v: &[Vector], t: [u32; 3]) -> bool {
    let [a, b, c] = corners(v, t);
    let pr = |x: Vector, i: usize, j: usize| [x[i], x[j]];
    (0..3).all(|axis| {
        let (i, j) = other_axes(axis);
        orient2d(pr(a, i, j), pr(b, i, j), pr(c, i, j)) == 0
    })
}

/// Appends the triangles of one polygon face.
fn triangulate_face(
    vertices: &[Vector],
    face: &[u32],
    f: usize,
    out: &mut Vec<[u32; 3]>,
) -> Result<(), ShapeError> {
    let degenerate = |reason: &str| ShapeError::DegenerateFace {
        face: f,
        reason: reason.into(),
    };
    if face.len() < 3 {
        return Err(degenerate("fewer than 3 vertices"));
    }
    for (k, i) in face.iter().enumerate() {
        if face[k + 1..].contains(i) {
            return Err(degenerate("a vertex appears twice"));
        }
    }
    if face.len() == 3 {
        out.push([face[0], face[1], face[2]]);
        return Ok(());
    }
    // Newell normal; project onto the plane it is most perpendicular to, counter-clockwise.
    let mut n = Vector::ZERO;
    for k in 0..face.len() {
        let a = vertices[face[k] as usize];
        let b = vertices[face[(k + 1) % face.len()] as usize];
        n += Vector::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        );
    }
    let axis = if n.x.abs() >= n.y.abs() && n.x.abs() >= n.z.abs() {
        0
    } else if n.y.abs() >= n.z.abs() {
        1
    } else {
        2
    };
    if n[axis] == 0.0 {
        return Err(degenerate("zero area"));
    }
    let (mut u, mut v) = other_axes(axis);
    let forward = if axis == 1 {
        n[axis] < 0.0
    } else {
        n[axis] > 0.0
    };
    if !forward {
        std::mem::swap(&mut u, &mut v);
    }
    let p = |i: u32| [vertices[i as usize][u], vertices[i as usize][v]];
    // Ear clipping: O(k³) at worst, fine for the faces people write by hand.
    let mut ring: Vec<u32> = face.to_vec();
    while ring.len() > 3 {
        let m = ring.len();
        let ear = (0..m).find(|&k| {
            let (a, b, c) = (ring[(k + m - 1) % m], ring[k], ring[(k + 1) % m]);
            if orient2d(p(a), p(b), p(c)) <= 0 {
                return false;
            }
            ring.iter().all(|&x| {
                x == a
                    || x == b
                    || x == c
                    || orient2d(p(a), p(b), p(x)) < 0
                    || orient2d(p(b), p(c), p(x)) < 0
                    || orient2d(p(c), p(a), p(x)) < 0
            })
        });
        let Some(k) = ear else {
            return Err(degenerate("not a simple polygon in its plane"));
        };
        out.push([ring[(k + m - 1) % m], ring[k], ring[(k + 1) % m]]);
        ring.remove(k);
    }
    out.push([ring[0], ring[1], ring[2]]);
    Ok(())
}

/// Checks that every edge has exactly two faces running through it in opposite directions and
/// that the faces around every vertex form one fan. Returns each triangle's edge-neighbours.
pub(crate) fn check_topology(
    vertex_count: usize,
    triangles: &[[u32; 3]],
) -> Result<Vec<[u32; 3]>, ShapeError> {
    // (lower, higher) → (uses lower→higher, uses higher→lower, triangle, its other triangle)
    let mut edges: HashMap<(u32, u32), [u32; 4]> = HashMap::with_capacity(triangles.len() * 2);
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            let e = edges
                .entry((a.min(b), a.max(b)))
                .or_insert([0, 0, u32::MAX, u32::MAX]);
            e[usize::from(a > b)] += 1;
            if e[2] == u32::MAX {
                e[2] = t as u32;
            } else {
                e[3] = t as u32;
            }
        }
    }
    let mut sorted: Vec<_> = edges.iter().collect();
    sorted.sort_unstable_by_key(|(k, _)| **k);
    for &(&(a, b), e) in &sorted {
        match (e[0], e[1]) {
            (1, 1) => {}
            (f, r) if f + r == 1 => {
                return Err(ShapeError::OpenMesh {
                    edge: [a, b],
                    face: e[2] as usize,
                });
            }
            (f, r) if f + r > 2 => {
                let users: Vec<usize> = triangles
                    .iter()
                    .enumerate()
                    .filter(|(_, t)| t.contains(&a) && t.contains(&b))
                    .map(|(t, _)| t)
                    .collect();
                return Err(ShapeError::NonManifold {
                    what: format!("edge [{a}, {b}], used by {} faces", f + r),
                    faces: users,
                });
            }
            _ => {
                return Err(ShapeError::InconsistentOrientation {
                    edge: [a, b],
                    faces: [e[2] as usize, e[3] as usize],
                });
            }
        }
    }
    // Each vertex's link: triangle (v, a, b) contributes a → b; one cycle means one fan.
    let mut link: Vec<(u32, u32, u32)> = Vec::with_capacity(triangles.len() * 3);
    for tri in triangles {
        for k in 0..3 {
            link.push((tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]));
        }
    }
    link.sort_unstable();
    let mut start = 0;
    while start < link.len() {
        let v = link[start].0;
        let end = start + link[start..].iter().take_while(|l| l.0 == v).count();
        let group = &link[start..end];
        let first = group[0].1;
        let mut at = first;
        let mut steps = 0;
        loop {
            let next = group.iter().find(|l| l.1 == at).map(|l| l.2);
            let Some(next) = next else { break };
            steps += 1;
            at = next;
            if at == first || steps > group.len() {
                break;
            }
        }
        if steps != group.len() {
            let mut users: Vec<usize> = triangles
                .iter()
                .enumerate()
                .filter(|(_, t)| t.contains(&v))
                .map(|(t, _)| t)
                .collect();
            users.dedup();
            return Err(ShapeError::NonManifold {
                what: format!("vertex {v}, whose faces form more than one fan"),
                faces: users,
            });
        }
        start = end;
    }
    debug_assert!(link.iter().all(|l| (l.0 as usize) < vertex_count));
    let mut neighbours = vec![[u32::MAX; 3]; triangles.len()];
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            let e = edges[&(a.min(b), a.max(b))];
            neighbours[t][k] = if e[2] == t as u32 { e[3] } else { e[2] };
        }
    }
    Ok(neighbours)
}

/// Splits the mesh into connected components and orients each one so that the parity solid
/// (inside an odd number of components) lies on the side its normals point away from: a
/// component nested inside an even number of others points out, inside an odd number in.
fn orient_components(
    vertices: &[Vector],
    triangles: &mut [[u32; 3]],
    neighbours: &[[u32; 3]],
) -> Result<(), ShapeError> {
    let mut component = vec![u32::MAX; triangles.len()];
    let mut count = 0u32;
    for seed in 0..triangles.len() {
        if component[seed] != u32::MAX {
            continue;
        }
        let mut stack = vec![seed];
        component[seed] = count;
        while let Some(t) = stack.pop() {
            for &n in &neighbours[t] {
                if component[n as usize] == u32::MAX {
                    component[n as usize] = count;
                    stack.push(n as usize);
                }
            }
        }
        count += 1;
    }
    let o = vertices.iter().fold(Vector::ZERO, |s, &v| s + v) / vertices.len() as Real;
    let mut volume = vec![0.0; count as usize];
    for (t, &tri) in triangles.iter().enumerate() {
        let [a, b, c] = corners(vertices, tri);
        volume[component[t] as usize] += (a - o).dot((b - o).cross(c - o)) / 6.0;
    }
    for (c, &vol) in volume.iter().enumerate() {
        check_derived("vertices", "volume", vol)?;
        if vol == 0.0 {
            return Err(invalid(
                "faces",
                format!("mesh component {c} encloses zero volume"),
            ));
        }
    }
    let mut flip = vec![false; count as usize];
    for c in 0..count {
        // Nesting depth: how many other components enclose a vertex of this one.
        let first = component
            .iter()
            .position(|&k| k == c)
            .expect("component has a triangle");
        let p = vertices[triangles[first][0] as usize];
        let mut depth = 0;
        for other in 0..count {
            if other == c {
                continue;
            }
            let mut inside = false;
            for (t, &tri) in triangles.iter().enumerate() {
                if component[t] == other {
                    let [a, b, cc] = corners(vertices, tri);
                    if let Some(before) = triangle_crossing_before(a, b, cc, p, 0) {
                        inside ^= before;
                    }
                }
            }
            depth += usize::from(inside);
        }
        let want_outward = depth % 2 == 0;
        flip[c as usize] = (volume[c as usize] > 0.0) != want_outward;
    }
    for (t, tri) in triangles.iter_mut().enumerate() {
        if flip[component[t] as usize] {
            tri.swap(1, 2);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_volume_area_and_orientation() {
        let m = PolyMesh::cube(Vector::new(1.0, 2.0, 3.0), 0.5).unwrap();
        assert_eq!(m.triangles().len(), 12);
        assert!((m.volume() - 1.0).abs() < 1e-15);
        assert!((m.area() - 6.0).abs() < 1e-14);
        assert!(m.contains(Vector::new(1.0, 2.0, 3.0)));
        assert!(!m.contains(Vector::new(1.6, 2.0, 3.0)));
        // On a face, an edge and a vertex: exactly one of the two sides of the shift (ε, ε², ε³).
        assert!(!m.contains(Vector::new(1.5, 2.0, 3.0)));
        assert!(m.contains(Vector::new(0.5, 2.0, 3.0)));
        assert!(m.contains(Vector::new(0.5, 1.5, 2.5)));
        assert!(!m.contains(Vector::new(1.5, 2.5, 3.5)));
        assert!((m.signed_distance(Vector::new(1.0, 2.0, 3.2)) + 0.3).abs() < 1e-15);
        assert!((m.signed_distance(Vector::new(2.0, 2.0, 3.0)) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn inward_meshes_are_flipped_and_hollow_meshes_oriented_by_nesting() {
        let outer = PolyMesh::cube(Vector::ZERO, 1.0).unwrap();
        let inner = PolyMesh::cube(Vector::ZERO, 0.5).unwrap();
        let mut vertices = outer.vertices().to_vec();
        vertices.extend_from_slice(inner.vertices());
        // Both components given inward.
        let mut faces: Vec<Vec<u32>> = outer
            .triangles()
            .iter()
            .map(|t| vec![t[0], t[2], t[1]])
            .collect();
        faces.extend(
            inner
                .triangles()
                .iter()
                .map(|t| vec![t[0] + 8, t[2] + 8, t[1] + 8]),
        );
        let hollow = PolyMesh::new(vertices, faces).unwrap();
        assert!((hollow.volume() - (8.0 - 1.0)).abs() < 1e-12);
        assert!(!hollow.contains(Vector::ZERO));
        assert!(hollow.contains(Vector::new(0.75, 0.0, 0.1)));
    }

    #[test]
    fn icosphere_and_torus_are_closed_with_expected_volumes() {
        let s = PolyMesh::icosphere(Vector::ZERO, 1.0, 3).unwrap();
        assert_eq!(s.triangles().len(), 20 * 64);
        let exact = 4.0 / 3.0 * std::f64::consts::PI;
        assert!(s.volume() < exact && s.volume() > 0.98 * exact);
        let t = PolyMesh::torus(Vector::ZERO, 2.0, 0.5, 64, 32).unwrap();
        let exact = 2.0 * std::f64::consts::PI.powi(2) * 2.0 * 0.25;
        assert!((t.volume() - exact).abs() < 0.01 * exact);
        assert!(!t.contains(Vector::ZERO));
        assert!(t.contains(Vector::new(2.0, 0.0, 0.0)));
    }

    #[test]
    fn bad_meshes_are_rejected() {
        let cube = PolyMesh::cube(Vector::ZERO, 1.0).unwrap();
        let v = cube.vertices().to_vec();
        let tris: Vec<Vec<u32>> = cube.triangles().iter().map(|t| t.to_vec()).collect();
        // Open: drop one triangle.
        let err = PolyMesh::new(v.clone(), tris[1..].to_vec()).unwrap_err();
        assert!(matches!(err, ShapeError::OpenMesh { .. }), "{err}");
        // Inconsistent: flip one triangle.
        let mut bad = tris.clone();
        bad[0].swap(1, 2);
        let err = PolyMesh::new(v.clone(), bad).unwrap_err();
        assert!(
            matches!(err, ShapeError::InconsistentOrientation { .. }),
            "{err}"
        );
        // Out of range.
        let mut bad = tris.clone();
        bad[3][0] = 99;
        let err = PolyMesh::new(v.clone(), bad).unwrap_err();
        assert!(
            matches!(
                err,
                ShapeError::IndexOutOfRange {
                    face: 3,
                    index: 99,
                    ..
                }
            ),
            "{err}"
        );
        // Degenerate: a face with a repeated vertex.
        let mut bad = tris.clone();
        bad[2] = vec![0, 0, 1];
        assert!(matches!(
            PolyMesh::new(v.clone(), bad),
            Err(ShapeError::DegenerateFace { face: 2, .. })
        ));
        // Non-manifold edge: the cube's triangles twice over (each edge used four times).
        let mut bad = tris.clone();
        bad.extend(tris.clone());
        assert!(matches!(
            PolyMesh::new(v.clone(), bad),
            Err(ShapeError::NonManifold { .. })
        ));
        // Non-manifold vertex: two tetrahedra sharing only one vertex.
        let tet = |o: Vector| vec![o, o + Vector::X, o + Vector::Y, o + Vector::Z];
        let mut vv = tet(Vector::ZERO);
        vv.extend(tet(Vector::ZERO).iter().skip(1).map(|&p| -p));
        let f = |a, b, c| vec![a, b, c];
        let faces = vec![
            f(0, 2, 1),
            f(0, 1, 3),
            f(0, 3, 2),
            f(1, 2, 3),
            f(0, 5, 4),
            f(0, 4, 6),
            f(0, 6, 5),
            f(4, 5, 6),
        ];
        assert!(matches!(
            PolyMesh::new(vv, faces),
            Err(ShapeError::NonManifold { .. })
        ));
        let mut nan = v.clone();
        nan[0].x = Real::NAN;
        assert!(matches!(
            PolyMesh::new(nan, tris.clone()),
            Err(ShapeError::InvalidField {
                field: "vertices",
                ..
            })
        ));
        assert!(PolyMesh::icosphere(Vector::ZERO, 1.0, 8).is_err());
        assert!(PolyMesh::torus(Vector::ZERO, 1.0, 1.0, 8, 8).is_err());
        assert!(PolyMesh::cube(Vector::ZERO, -1.0).is_err());
    }

    #[test]
    fn patches_tile_the_mesh_surface() {
        let m = PolyMesh::icosphere(Vector::ZERO, 1.0, 2).unwrap();
        let max = 2.0 / 60.0;
        let patches = m.surface_patches(max).unwrap();
        let total: Real = patches.iter().map(|p| p.area).sum();
        assert!((total - m.area()).abs() < 1e-12 * m.area());
        for p in patches.iter().step_by(97) {
            assert!(m.signed_distance(p.centroid).abs() < 1e-12);
            assert!(m.signed_distance(p.centroid + 1e-6 * p.normal) > 0.0);
        }
    }
}
