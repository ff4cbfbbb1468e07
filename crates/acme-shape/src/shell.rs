//! A shell: one closed boundary of a solid.

use glam::DVec2;

use crate::analytic::{Circle, Sphere};
use crate::budget::{bytes_of, check};
use crate::error::{ShapeError, check_positive};
use crate::mesh::PolyMesh;
use crate::nurbs::{NurbsCurve, NurbsSurface, RefinedSpan};
use crate::polygon::Polygon;
use crate::{Dim, Real, SurfacePatch, Vector};

/// One closed curve (2D) or closed surface (3D). A [`crate::Solid`] is made of one or more
/// shells; a point is inside the solid when it is inside an odd number of them.
#[derive(Clone, Debug)]
pub enum Shell {
    /// A circle in the plane z = 0.
    Circle(Circle),
    /// A sphere.
    Sphere(Sphere),
    /// A simple polygon in the plane z = 0.
    Polygon(Polygon),
    /// A closed triangle mesh.
    Mesh(PolyMesh),
    /// A closed NURBS curve in the plane z = 0.
    NurbsCurve(NurbsCurve),
    /// A closed NURBS surface.
    NurbsSurface(NurbsSurface),
}

impl From<NurbsCurve> for Shell {
    fn from(s: NurbsCurve) -> Self {
        Shell::NurbsCurve(s)
    }
}

impl From<NurbsSurface> for Shell {
    fn from(s: NurbsSurface) -> Self {
        Shell::NurbsSurface(s)
    }
}

impl From<Circle> for Shell {
    fn from(s: Circle) -> Self {
        Shell::Circle(s)
    }
}

impl From<Sphere> for Shell {
    fn from(s: Sphere) -> Self {
        Shell::Sphere(s)
    }
}

impl From<Polygon> for Shell {
    fn from(s: Polygon) -> Self {
        Shell::Polygon(s)
    }
}

impl From<PolyMesh> for Shell {
    fn from(s: PolyMesh) -> Self {
        Shell::Mesh(s)
    }
}

#[inline]
fn xy(p: Vector) -> DVec2 {
    p.truncate()
}

impl Shell {
    /// Planar or spatial.
    #[must_use]
    pub fn dim(&self) -> Dim {
        match self {
            Shell::Circle(_) | Shell::Polygon(_) | Shell::NurbsCurve(_) => Dim::Two,
            Shell::Sphere(_) | Shell::Mesh(_) | Shell::NurbsSurface(_) => Dim::Three,
        }
    }

    /// Lower and upper corners of the bounding box (z = 0 for planar shells).
    #[must_use]
    pub fn aabb(&self) -> (Vector, Vector) {
        match self {
            Shell::Circle(s) => s.aabb(),
            Shell::Sphere(s) => s.aabb(),
            Shell::Polygon(s) => s.aabb(),
            Shell::Mesh(s) => s.aabb(),
            Shell::NurbsCurve(s) => s.aabb(),
            Shell::NurbsSurface(s) => s.aabb(),
        }
    }

    /// Strictly inside this shell (planar shells ignore `p.z`).
    #[must_use]
    pub fn contains(&self, p: Vector) -> bool {
        match self {
            Shell::Circle(s) => s.contains(xy(p)),
            Shell::Sphere(s) => s.contains(p),
            Shell::Polygon(s) => s.contains(xy(p)),
            Shell::Mesh(s) => s.contains(p),
            Shell::NurbsCurve(s) => s.contains(xy(p)),
            Shell::NurbsSurface(s) => s.contains(p),
        }
    }

    /// Distance to the shell, negative inside it (planar shells measure in the plane).
    #[must_use]
    pub fn signed_distance(&self, p: Vector) -> Real {
        match self {
            Shell::Circle(s) => s.signed_distance(xy(p)),
            Shell::Sphere(s) => s.signed_distance(p),
            Shell::Polygon(s) => s.signed_distance(xy(p)),
            Shell::Mesh(s) => s.signed_distance(p),
            Shell::NurbsCurve(s) => s.signed_distance(xy(p)),
            Shell::NurbsSurface(s) => s.signed_distance(p),
        }
    }

    /// Enclosed area (2D) or volume (3D).
    #[must_use]
    pub fn measure(&self) -> Real {
        match self {
            Shell::Circle(s) => s.area(),
            Shell::Sphere(s) => s.volume(),
            Shell::Polygon(s) => s.area(),
            Shell::Mesh(s) => s.volume(),
            Shell::NurbsCurve(s) => s.area(),
            Shell::NurbsSurface(s) => s.volume(),
        }
    }

    /// Perimeter (2D) or surface area (3D).
    #[must_use]
    pub fn surface_measure(&self) -> Real {
        match self {
            Shell::Circle(s) => s.perimeter(),
            Shell::Sphere(s) => s.area(),
            Shell::Polygon(s) => s.perimeter(),
            Shell::Mesh(s) => s.area(),
            Shell::NurbsCurve(s) => s.perimeter(),
            Shell::NurbsSurface(s) => s.area(),
        }
    }

    /// Pieces of the surface no larger than `max_size` across, outward normals (away from the
    /// region this shell encloses).
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`max_size`) unless positive and finite;
    /// [`ShapeError::Overflow`] when a NURBS shell's derivative bound overflows;
    /// [`ShapeError::OverBudget`] for more pieces than the memory budget holds.
    pub fn surface_patches(&self, max_size: Real) -> Result<Vec<SurfacePatch>, ShapeError> {
        check_positive("max_size", max_size)?;
        let plan = self.patch_plan(max_size)?;
        check(
            "surface patches",
            bytes_of(plan.count, size_of::<SurfacePatch>()),
        )?;
        let mut out = Vec::with_capacity(plan.count as usize);
        self.patches_into(&plan, max_size, &mut out);
        Ok(out)
    }

    /// How the shell would be cut into pieces of at most `max_size`, and how many.
    pub(crate) fn patch_plan(&self, max_size: Real) -> Result<PatchPlan, ShapeError> {
        let simple = |count| PatchPlan {
            count,
            curve: Vec::new(),
            surface: Vec::new(),
        };
        Ok(match self {
            Shell::Circle(s) => simple(s.patch_count(max_size)),
            Shell::Sphere(s) => simple(s.patch_count(max_size)),
            Shell::Polygon(s) => simple(s.patch_count(max_size)),
            Shell::Mesh(s) => simple(s.patch_count(max_size)),
            Shell::NurbsCurve(s) => {
                let (curve, count) = s.patch_counts(max_size)?;
                PatchPlan {
                    count,
                    curve,
                    surface: Vec::new(),
                }
            }
            Shell::NurbsSurface(s) => {
                let (surface, count) = s.patch_counts(max_size)?;
                PatchPlan {
                    count,
                    curve: Vec::new(),
                    surface,
                }
            }
        })
    }

    /// The pieces of a plan made by [`Shell::patch_plan`] with the same `max_size`.
    pub(crate) fn patches_into(
        &self,
        plan: &PatchPlan,
        max_size: Real,
        out: &mut Vec<SurfacePatch>,
    ) {
        match self {
            Shell::Circle(s) => s.patches_into(max_size, out),
            Shell::Sphere(s) => s.patches_into(max_size, out),
            Shell::Polygon(s) => s.patches_into(max_size, out),
            Shell::Mesh(s) => s.patches_into(max_size, out),
            Shell::NurbsCurve(s) => s.patches_into(&plan.curve, out),
            Shell::NurbsSurface(s) => s.patches_into(&plan.surface, out),
        }
    }
}

/// How a shell is cut into surface pieces: their count, and for NURBS the pieces per span.
pub(crate) struct PatchPlan {
    pub count: Real,
    curve: Vec<Real>,
    surface: Vec<Vec<RefinedSpan>>,
}
