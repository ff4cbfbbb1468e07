//! Shapes as a scene file gives them, and their shells: every kind acme-shape has (circle,
//! sphere, polygon, mesh inline or from an OBJ/STL file, NURBS curve and surface by control
//! points, knots and weights), with the named constructors beside them.

use std::path::Path;

use acme_shape::{
    Circle, NurbsCurve, NurbsPatch, NurbsProfile, NurbsSurface, PolyMesh, Polygon, Real, Shell,
    Sphere, Vector, Vector2,
};
use serde::{Deserialize, Serialize};

use crate::error::Cause;
use crate::mesh_file;

/// A point or vector in space, `(x, y, z)` (m, or m/s, ...).
pub type Vec3 = [Real; 3];

/// A point in the plane z = 0, `(x, y)` (m).
pub type Vec2 = [Real; 2];

/// One closed boundary of a body's solid (docs/scenes.md, "Shapes"). Lengths in metres; 2D
/// shapes lie in the plane z = 0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Shape")]
pub enum ShapeEntry {
    /// A circle (2D).
    Circle {
        /// Centre.
        centre: Vec2,
        /// Radius.
        radius: Real,
    },
    /// A sphere.
    Sphere {
        /// Centre.
        centre: Vec3,
        /// Radius.
        radius: Real,
    },
    /// A simple polygon (2D), its vertices in order.
    Polygon {
        /// Vertices.
        vertices: Vec<Vec2>,
    },
    /// A closed polygonal mesh: vertices and faces (vertex indices, three or more per face).
    Mesh {
        /// Vertices.
        vertices: Vec<Vec3>,
        /// Faces.
        faces: Vec<Vec<u32>>,
    },
    /// A closed mesh read from an OBJ (`.obj`) or STL (`.stl`, ASCII or binary) file; a
    /// relative path is taken from the scene file's folder. Each vertex becomes
    /// `scale · v + offset`.
    MeshFile {
        /// The file.
        path: String,
        /// Scale factor. Default 1.
        #[serde(default = "one")]
        scale: Real,
        /// Offset (m). Default zero.
        #[serde(default)]
        offset: Vec3,
    },
    /// An axis-aligned cube mesh.
    Cube {
        /// Centre.
        centre: Vec3,
        /// Half the edge length.
        half_extent: Real,
    },
    /// An axis-aligned box mesh.
    Cuboid {
        /// Centre.
        centre: Vec3,
        /// Half the edge lengths.
        half_extents: Vec3,
    },
    /// A sphere as a triangle mesh: an icosahedron subdivided `subdivisions` times.
    Icosphere {
        /// Centre.
        centre: Vec3,
        /// Radius.
        radius: Real,
        /// Subdivisions.
        subdivisions: u32,
    },
    /// A torus mesh about the z axis.
    Torus {
        /// Centre.
        centre: Vec3,
        /// Radius of the tube's centre circle.
        major_radius: Real,
        /// Radius of the tube.
        minor_radius: Real,
        /// Faces around the axis and around the tube.
        segments: (usize, usize),
    },
    /// A closed NURBS curve (2D) of `degree` over `knots` (`control_points + degree + 1` of
    /// them) with one positive weight per control point.
    NurbsCurve {
        /// Degree.
        degree: usize,
        /// Knot vector.
        knots: Vec<Real>,
        /// Control points.
        control_points: Vec<Vec2>,
        /// Weights.
        weights: Vec<Real>,
    },
    /// The exact circle as a NURBS curve.
    NurbsCircle {
        /// Centre.
        centre: Vec2,
        /// Radius.
        radius: Real,
    },
    /// A closed NURBS surface of tensor-product patches.
    NurbsSurface {
        /// The patches.
        patches: Vec<PatchEntry>,
    },
    /// The exact sphere as a NURBS surface.
    NurbsSphere {
        /// Centre.
        centre: Vec3,
        /// Radius.
        radius: Real,
    },
    /// An egg: a hemisphere below the equator (z = centre.z) and a half spheroid
    /// `elongation` times as tall above it.
    NurbsEgg {
        /// Centre (on the equator).
        centre: Vec3,
        /// Equatorial radius.
        radius: Real,
        /// Height of the upper half over the radius.
        elongation: Real,
    },
    /// The surface of revolution of a profile about the vertical axis through `centre`.
    NurbsRevolve {
        /// The half-profile (x = distance from the axis, y = height), from the axis back to it.
        profile: ProfileEntry,
        /// Where the axis passes.
        centre: Vec3,
    },
}

fn one() -> Real {
    1.0
}

/// One patch of a NURBS surface: control point (i, j), i along u, is
/// `control_points[i * counts.1 + j]`; one weight per control point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Patch")]
pub struct PatchEntry {
    /// Degree along u.
    pub degree_u: usize,
    /// Degree along v.
    pub degree_v: usize,
    /// Knots along u.
    pub knots_u: Vec<Real>,
    /// Knots along v.
    pub knots_v: Vec<Real>,
    /// Control points along u and along v.
    pub counts: (usize, usize),
    /// Control points, u slowest.
    pub control_points: Vec<Vec3>,
    /// Weights, in the same order.
    pub weights: Vec<Real>,
}

/// An open NURBS curve in x ≥ 0 from the axis x = 0 back to it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Profile")]
pub struct ProfileEntry {
    /// Degree.
    pub degree: usize,
    /// Knot vector.
    pub knots: Vec<Real>,
    /// Control points.
    pub control_points: Vec<Vec2>,
    /// Weights.
    pub weights: Vec<Real>,
}

pub(crate) fn v3(p: Vec3) -> Vector {
    Vector::from_array(p)
}

fn v2(p: Vec2) -> Vector2 {
    Vector2::from_array(p)
}

/// `p` moved by `offset` (no arithmetic without one, so a scene gives exactly its numbers).
fn at3(p: Vec3, offset: Option<Vector>) -> Vector {
    offset.map_or(v3(p), |o| v3(p) + o)
}

fn at2(p: Vec2, offset: Option<Vector>) -> Vector2 {
    offset.map_or(v2(p), |o| v2(p) + o.truncate())
}

impl ShapeEntry {
    /// Whether the shape is planar (z = 0).
    #[must_use]
    pub fn is_planar(&self) -> bool {
        matches!(
            self,
            Self::Circle { .. }
                | Self::Polygon { .. }
                | Self::NurbsCurve { .. }
                | Self::NurbsCircle { .. }
        )
    }

    /// The shell, moved by `offset` (its z ignored for a planar shape); a mesh file's relative
    /// path is taken from `dir`.
    ///
    /// # Errors
    /// The shape constructors' [`ShapeError`](acme_shape::ShapeError)s (naming the field);
    /// [`Cause::MeshFile`] for a mesh file that cannot be read.
    pub(crate) fn shell(&self, offset: Option<Vector>, dir: &Path) -> Result<Shell, Cause> {
        Ok(match self {
            Self::Circle { centre, radius } => Circle::new(at2(*centre, offset), *radius)?.into(),
            Self::Sphere { centre, radius } => Sphere::new(at3(*centre, offset), *radius)?.into(),
            Self::Polygon { vertices } => {
                Polygon::new(vertices.iter().map(|p| at2(*p, offset)).collect())?.into()
            }
            Self::Mesh { vertices, faces } => PolyMesh::new(
                vertices.iter().map(|p| at3(*p, offset)).collect(),
                faces.clone(),
            )?
            .into(),
            Self::MeshFile {
                path,
                scale,
                offset: shift,
            } => {
                let (vertices, faces) = mesh_file::read(&dir.join(path))?;
                let shift = at3(*shift, offset);
                let vertices = vertices.into_iter().map(|v| *scale * v + shift).collect();
                PolyMesh::new(vertices, faces)?.into()
            }
            Self::Cube {
                centre,
                half_extent,
            } => PolyMesh::cube(at3(*centre, offset), *half_extent)?.into(),
            Self::Cuboid {
                centre,
                half_extents,
            } => PolyMesh::cuboid(at3(*centre, offset), v3(*half_extents))?.into(),
            Self::Icosphere {
                centre,
                radius,
                subdivisions,
            } => PolyMesh::icosphere(at3(*centre, offset), *radius, *subdivisions)?.into(),
            Self::Torus {
                centre,
                major_radius,
                minor_radius,
                segments,
            } => PolyMesh::torus(
                at3(*centre, offset),
                *major_radius,
                *minor_radius,
                segments.0,
                segments.1,
            )?
            .into(),
            Self::NurbsCurve {
                degree,
                knots,
                control_points,
                weights,
            } => NurbsCurve::new(
                *degree,
                knots.clone(),
                control_points.iter().map(|p| at2(*p, offset)).collect(),
                weights.clone(),
            )?
            .into(),
            Self::NurbsCircle { centre, radius } => {
                NurbsCurve::circle(at2(*centre, offset), *radius)?.into()
            }
            Self::NurbsSurface { patches } => {
                let patches = patches
                    .iter()
                    .map(|p| {
                        NurbsPatch::new(
                            p.degree_u,
                            p.degree_v,
                            p.knots_u.clone(),
                            p.knots_v.clone(),
                            [p.counts.0, p.counts.1],
                            p.control_points.iter().map(|c| at3(*c, offset)).collect(),
                            p.weights.clone(),
                        )
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                NurbsSurface::new(patches)?.into()
            }
            Self::NurbsSphere { centre, radius } => {
                NurbsSurface::sphere(at3(*centre, offset), *radius)?.into()
            }
            Self::NurbsEgg {
                centre,
                radius,
                elongation,
            } => NurbsSurface::egg(at3(*centre, offset), *radius, *elongation)?.into(),
            Self::NurbsRevolve { profile, centre } => {
                let profile = NurbsProfile::new(
                    profile.degree,
                    profile.knots.clone(),
                    profile.control_points.iter().map(|p| v2(*p)).collect(),
                    profile.weights.clone(),
                )?;
                NurbsSurface::revolve(&profile, at3(*centre, offset))?.into()
            }
        })
    }
}
