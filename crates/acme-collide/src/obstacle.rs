//! Static obstacles: a half-space (the ground), a box, a ball and a triangle mesh, and the
//! contacts of a body's active points with them.
//!
//! **Precision.** The half-space, the box and the ball are evaluated in f64 (relative error a
//! few ulps of the coordinates), because parry3d is f32 and would lose about 1e-7 of the
//! distance to the origin: 0.1 mm at 1 km, more than a fine lattice's cell. Their parry3d
//! counterparts are available from [`Obstacle::parry_shape`] and agree to f32 precision (a
//! test checks it). A triangle mesh is queried with parry3d in f32, in a frame centred on the
//! mesh's box: the error is about 1e-7 × (mesh size + distance from the mesh).

use acme_shape::{Real, Vector};
use glam::DQuat;
use parry3d::math::Pose;
use parry3d::query::{PointQuery, PointQueryWithLocation};
use parry3d::shape::{SharedShape, TriMesh};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

use crate::CollideError;
use crate::cloud::{Box64, PointCloud, Validator, check_tolerance};
use crate::mesh::MeshCheck;

/// A static obstacle. The fields are public for reading and building; every query validates
/// them and names a bad one. Serializable (scene files, checkpoints): a mesh as the vertices
/// and triangles it was built from, rebuilt and checked again when read.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Obstacle {
    /// Everything behind a plane: the points `x` with `(x − point)·normal ≤ 0` are inside. The
    /// normal need not be unit length (it is normalised in f64) but must be finite and not zero.
    HalfSpace {
        /// A point on the boundary plane.
        point: Vector,
        /// Outward normal (out of the solid, towards the free side).
        normal: Vector,
    },
    /// A box.
    Cuboid {
        /// Centre.
        centre: Vector,
        /// Half the edge lengths along the box's own axes; each finite and > 0.
        half_extents: Vector,
        /// Orientation: box axes to world (unit quaternion; `DQuat::IDENTITY` for axis-aligned).
        rotation: DQuat,
    },
    /// A solid ball.
    Ball {
        /// Centre.
        centre: Vector,
        /// Radius, finite and > 0.
        radius: Real,
    },
    /// A triangle mesh; see [`MeshObstacle`].
    TriMesh(Box<MeshObstacle>),
}

/// A triangle-mesh obstacle, checked and converted once for parry3d.
///
/// A **closed** mesh (every edge shared by exactly two triangles, consistently oriented,
/// outward) is a solid: distances are signed, negative inside. An **open** mesh (a wall, a
/// terrain) has no inside: distances are unsigned.
#[derive(Clone, Serialize, Deserialize)]
#[serde(into = "MeshData", try_from = "MeshData")]
pub struct MeshObstacle {
    origin: Vector,
    mesh: TriMesh,
    closed: bool,
    bounds: Box64,
    /// The vertices and triangles it was built from (what it is saved as).
    source: Arc<(Vec<Vector>, Vec<[u32; 3]>)>,
}

/// A mesh obstacle as data: what it was built from, and where its frame and box are now
/// (moved by a prescribed motion since it was built), so that it reads back bit for bit.
#[derive(Serialize, Deserialize)]
struct MeshData {
    vertices: Vec<Vector>,
    triangles: Vec<[u32; 3]>,
    origin: Vector,
    bounds: (Vector, Vector),
}

impl From<MeshObstacle> for MeshData {
    fn from(m: MeshObstacle) -> Self {
        Self {
            vertices: m.source.0.clone(),
            triangles: m.source.1.clone(),
            origin: m.origin,
            bounds: (m.bounds.min, m.bounds.max),
        }
    }
}

impl TryFrom<MeshData> for MeshObstacle {
    type Error = CollideError;
    fn try_from(d: MeshData) -> Result<Self, CollideError> {
        let mut m = MeshObstacle::new(&d.vertices, &d.triangles)?;
        // Where it has moved to: the same translation of its origin and of its box.
        let shift = d.origin - m.origin;
        let (lo, hi) = d.bounds;
        let expected = (m.bounds.min + shift, m.bounds.max + shift);
        let tolerance = 1e-9 * (1.0 + (m.bounds.max - m.bounds.min).max_element());
        let off = (lo - expected.0)
            .abs()
            .max((hi - expected.1).abs())
            .max_element();
        if !shift.is_finite()
            || !off.is_finite()
            || off > tolerance + 1e-9 * d.origin.abs().max_element()
        {
            return Err(CollideError::InvalidMesh {
                field: "origin",
                reason: format!(
                    "the saved origin {} and box ({lo}, {hi}) are not the mesh's own moved \
                     together",
                    d.origin
                ),
            });
        }
        m.origin = d.origin;
        m.bounds = Box64 { min: lo, max: hi };
        Ok(m)
    }
}

impl std::fmt::Debug for MeshObstacle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MeshObstacle")
            .field("origin", &self.origin)
            .field("triangles", &self.mesh.indices().len())
            .field("closed", &self.closed)
            .finish_non_exhaustive()
    }
}

impl MeshObstacle {
    /// Builds the obstacle from vertices and counter-clockwise (seen from outside) triangles.
    /// Duplicate vertices are merged first.
    ///
    /// # Errors
    /// [`CollideError::InvalidMesh`] for no triangles, an index out of range, a non-finite
    /// vertex, a degenerate triangle, inconsistent orientation, a non-manifold edge, or a
    /// closed mesh whose triangles face inwards.
    pub fn new(vertices: &[Vector], triangles: &[[u32; 3]]) -> Result<Self, CollideError> {
        let checked = MeshCheck::new(vertices, triangles)?;
        let mesh = checked.mesh;
        Ok(Self {
            origin: checked.origin,
            closed: checked.closed,
            bounds: checked.bounds,
            mesh,
            source: Arc::new((vertices.to_vec(), triangles.to_vec())),
        })
    }

    /// The same mesh moved by `offset`.
    fn shifted(&self, offset: Vector) -> Self {
        let mut m = self.clone();
        m.origin += offset;
        m.bounds = Box64 {
            min: m.bounds.min + offset,
            max: m.bounds.max + offset,
        };
        m
    }

    /// True when the mesh is closed (a solid with signed distances).
    #[must_use]
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// The parry3d mesh, in the frame whose origin is [`MeshObstacle::origin`].
    #[must_use]
    pub fn parry_mesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// The world position of the parry mesh's local origin (the centre of the vertices' box).
    #[must_use]
    pub fn origin(&self) -> Vector {
        self.origin
    }

    /// Distance (signed when closed) and outward unit normal at `p`; `None` when `p` is
    /// farther than `max_dist` from the surface (and, if closed, outside).
    fn query(&self, p: Vector, max_dist: Real) -> Option<(Real, Vector)> {
        // The f32 mesh may stand about 1e-7 of its size off the f64 vertices: pad for it.
        let slack = 1e-6 * (self.bounds.max - self.bounds.min).max_element();
        let outside_box = !self.bounds.inflated_safely(max_dist + slack).contains(p);
        if outside_box {
            return None;
        }
        let local = (p - self.origin).as_vec3();
        let limit = (max_dist + slack) as f32 * (1.0 + 1e-5);
        let hit = self
            .mesh
            .project_local_point_and_get_location_with_max_dist(local, false, limit);
        let (proj, tri) = match hit {
            Some((proj, (tri, _))) => (proj, tri),
            None => {
                if !(self.closed && self.mesh.contains_local_point(local)) {
                    return None;
                }
                // Deep inside: project without a limit.
                let (proj, (tri, _)) = self.mesh.project_local_point_and_get_location(local, false);
                (proj, tri)
            }
        };
        let closest = proj.point.as_dvec3() + self.origin;
        let offset = p - closest;
        let length = offset.length();
        let inside = self.closed && proj.is_inside;
        let face = || {
            self.mesh
                .triangle(tri)
                .normal()
                .map_or(Vector::Z, |n| n.as_dvec3())
        };
        let normal = if length > 0.0 {
            if inside {
                -offset / length
            } else {
                offset / length
            }
        } else {
            face()
        };
        let distance = if inside { -length } else { length };
        Some((distance, normal))
    }
}

/// A point of a body within the tolerance of an obstacle.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ObstacleContact {
    /// Index of the point in the body's positions.
    pub point: u32,
    /// Signed distance to the obstacle's surface: negative when the point is inside
    /// (penetrating). Always ≤ d_t.
    pub distance: Real,
    /// Unit normal of the obstacle's surface at the closest point, pointing out of the
    /// obstacle.
    pub normal: Vector,
}

fn bad(field: &'static str, reason: impl Into<String>) -> CollideError {
    CollideError::InvalidObstacle {
        field,
        reason: reason.into(),
    }
}

impl Obstacle {
    /// An axis-aligned box.
    #[must_use]
    pub fn aabb(centre: Vector, half_extents: Vector) -> Self {
        Obstacle::Cuboid {
            centre,
            half_extents,
            rotation: DQuat::IDENTITY,
        }
    }

    /// The same obstacle moved by `offset` (a moving wall is its first placement translated).
    #[must_use]
    pub fn translated(&self, offset: Vector) -> Self {
        match self {
            Obstacle::HalfSpace { point, normal } => Obstacle::HalfSpace {
                point: *point + offset,
                normal: *normal,
            },
            Obstacle::Cuboid {
                centre,
                half_extents,
                rotation,
            } => Obstacle::Cuboid {
                centre: *centre + offset,
                half_extents: *half_extents,
                rotation: *rotation,
            },
            Obstacle::Ball { centre, radius } => Obstacle::Ball {
                centre: *centre + offset,
                radius: *radius,
            },
            Obstacle::TriMesh(mesh) => Obstacle::TriMesh(Box::new(mesh.shifted(offset))),
        }
    }

    /// Signed distance of `p` from the obstacle's supporting plane with outward unit normal
    /// `n` (the plane that touches the obstacle, with the obstacle behind it): for a point
    /// inside, how deep it is measured along `n`. Defined for the flat-faced convex obstacles,
    /// a half-space and a box; `None` for a ball and a mesh.
    ///
    /// A contact that entered through a face keeps measuring its depth against that face's
    /// plane (its normal `n`) rather than against the nearest face, which across a thin box
    /// flips to the far side once a point passes the middle and would push it on through.
    ///
    /// ```
    /// use acme_collide::Obstacle;
    /// use acme_shape::Vector;
    ///
    /// let plate = Obstacle::Cuboid {
    ///     centre: Vector::ZERO,
    ///     half_extents: Vector::new(1.0, 1.0, 0.1),
    ///     rotation: glam::DQuat::IDENTITY,
    /// };
    /// // 0.15 below the top face: the nearest face is now the bottom one (0.05 away).
    /// let p = Vector::new(0.0, 0.0, -0.05);
    /// assert!((plate.signed_distance(p)?.0 + 0.05).abs() < 1e-12);
    /// assert!((plate.support_distance(p, Vector::Z).unwrap() + 0.15).abs() < 1e-12);
    /// # Ok::<(), acme_collide::CollideError>(())
    /// ```
    #[must_use]
    pub fn support_distance(&self, p: Vector, n: Vector) -> Option<Real> {
        match self {
            Obstacle::HalfSpace { point, normal } => {
                let unit = *normal / normal.length();
                // Only the half-space's own normal has a supporting plane.
                (unit.dot(n) > 1.0 - 1e-9).then(|| (p - *point).dot(unit))
            }
            Obstacle::Cuboid {
                centre,
                half_extents,
                rotation,
            } => {
                let local = rotation.inverse() * n;
                let support = half_extents.dot(local.abs());
                Some((p - *centre).dot(n) - support)
            }
            Obstacle::Ball { .. } | Obstacle::TriMesh(_) => None,
        }
    }

    /// Whether every point of the box `[min, max]` is certainly farther than `margin` outside
    /// the obstacle (a conservative test, false when unsure): the broadphase that lets a body
    /// skip an obstacle it cannot touch. A half-space is tested at the box's corners, a ball
    /// exactly, a box and a mesh by a sphere or box around them.
    #[must_use]
    pub fn is_beyond(&self, min: Vector, max: Vector, margin: Real) -> bool {
        if !(min.is_finite() && max.is_finite()) || min.cmpgt(max).any() {
            return false;
        }
        // Distance from a point to the box (0 inside).
        let to_box = |p: Vector| (p - p.clamp(min, max)).length();
        // Padding for the rounding of the distances below.
        let pad = 1e-9 * (min.abs().max(max.abs()).max_element() + margin.abs());
        let margin = margin + pad;
        match self {
            Obstacle::HalfSpace { point, normal } => {
                let n = *normal / normal.length();
                (0..8).all(|k| {
                    let c = Vector::new(
                        if k & 1 == 0 { min.x } else { max.x },
                        if k & 2 == 0 { min.y } else { max.y },
                        if k & 4 == 0 { min.z } else { max.z },
                    );
                    (c - *point).dot(n) > margin
                })
            }
            Obstacle::Ball { centre, radius } => to_box(*centre) - radius > margin,
            Obstacle::Cuboid {
                centre,
                half_extents,
                ..
            } => to_box(*centre) - half_extents.length() > margin,
            Obstacle::TriMesh(mesh) => {
                let gap = (mesh.bounds.min - max)
                    .max(min - mesh.bounds.max)
                    .max_element();
                gap > margin + 1e-6 * (mesh.bounds.max - mesh.bounds.min).max_element()
            }
        }
    }

    /// The point torques on the obstacle are taken about: the half-space's point, the box's
    /// or ball's centre, the mesh's origin.
    #[must_use]
    pub fn reference_point(&self) -> Vector {
        match self {
            Obstacle::HalfSpace { point, .. } => *point,
            Obstacle::Cuboid { centre, .. } | Obstacle::Ball { centre, .. } => *centre,
            Obstacle::TriMesh(mesh) => mesh.origin,
        }
    }

    /// Checks the parameters.
    ///
    /// # Errors
    /// [`CollideError::InvalidObstacle`] naming the field.
    pub fn validate(&self) -> Result<(), CollideError> {
        match self {
            Obstacle::HalfSpace { point, normal } => {
                if !point.is_finite() {
                    return Err(bad("HalfSpace.point", format!("{point} is not finite")));
                }
                if !normal.is_finite() || normal.length_squared() == 0.0 {
                    return Err(bad(
                        "HalfSpace.normal",
                        format!("{normal} must be finite and not zero"),
                    ));
                }
            }
            Obstacle::Cuboid {
                centre,
                half_extents,
                rotation,
            } => {
                if !centre.is_finite() {
                    return Err(bad("Cuboid.centre", format!("{centre} is not finite")));
                }
                if !(half_extents.is_finite() && half_extents.min_element() > 0.0) {
                    return Err(bad(
                        "Cuboid.half_extents",
                        format!("{half_extents} must be finite and > 0 on every axis"),
                    ));
                }
                if !(rotation.is_finite() && (rotation.length() - 1.0).abs() <= 1e-9) {
                    return Err(bad(
                        "Cuboid.rotation",
                        format!("{rotation} must be a unit quaternion (|q| = 1 within 1e-9)"),
                    ));
                }
            }
            Obstacle::Ball { centre, radius } => {
                if !centre.is_finite() {
                    return Err(bad("Ball.centre", format!("{centre} is not finite")));
                }
                if !(radius.is_finite() && *radius > 0.0) {
                    return Err(bad(
                        "Ball.radius",
                        format!("{radius} must be finite and > 0"),
                    ));
                }
            }
            Obstacle::TriMesh(_) => {}
        }
        Ok(())
    }

    /// Signed distance from `p` to the obstacle's surface (negative inside; unsigned for an
    /// open mesh) and the outward unit normal at the closest point.
    ///
    /// # Errors
    /// [`CollideError::InvalidObstacle`] for bad parameters,
    /// [`CollideError::NonFinitePosition`] (body and point 0) for a non-finite `p`.
    pub fn signed_distance(&self, p: Vector) -> Result<(Real, Vector), CollideError> {
        self.validate()?;
        if !p.is_finite() {
            return Err(CollideError::NonFinitePosition {
                body: 0,
                point: 0,
                position: p,
            });
        }
        Ok(self
            .query(p, Real::INFINITY)
            .unwrap_or((Real::INFINITY, Vector::Z)))
    }

    /// Distance and normal of a valid obstacle; `None` only when it is certainly farther than
    /// `max_dist` (used to skip work for meshes).
    fn query(&self, p: Vector, max_dist: Real) -> Option<(Real, Vector)> {
        match self {
            Obstacle::HalfSpace { point, normal } => {
                let n = *normal / normal.length();
                Some(((p - *point).dot(n), n))
            }
            Obstacle::Cuboid {
                centre,
                half_extents,
                rotation,
            } => {
                let local = rotation.inverse() * (p - *centre);
                let (d, n) = cuboid_local(local, *half_extents);
                Some((d, *rotation * n))
            }
            Obstacle::Ball { centre, radius } => {
                let offset = p - *centre;
                let r = offset.length();
                // At the very centre every direction is closest: take +z.
                let n = if r > 0.0 { offset / r } else { Vector::Z };
                Some((r - radius, n))
            }
            Obstacle::TriMesh(mesh) => mesh.query(p, max_dist),
        }
    }

    /// The same obstacle as a parry3d shape and its pose (f32). A half-space becomes parry's
    /// `HalfSpace` at the plane's point; a mesh is its parry mesh at its origin.
    ///
    /// # Errors
    /// [`CollideError::InvalidObstacle`] for bad parameters.
    pub fn parry_shape(&self) -> Result<(Pose, SharedShape), CollideError> {
        self.validate()?;
        Ok(match self {
            Obstacle::HalfSpace { point, normal } => (
                Pose::from_translation(point.as_vec3()),
                SharedShape::halfspace((*normal / normal.length()).as_vec3()),
            ),
            Obstacle::Cuboid {
                centre,
                half_extents,
                rotation,
            } => (
                Pose::from_parts(centre.as_vec3(), rotation.as_quat()),
                SharedShape::cuboid(
                    half_extents.x as f32,
                    half_extents.y as f32,
                    half_extents.z as f32,
                ),
            ),
            Obstacle::Ball { centre, radius } => (
                Pose::from_translation(centre.as_vec3()),
                SharedShape::ball(*radius as f32),
            ),
            Obstacle::TriMesh(mesh) => (
                Pose::from_translation(mesh.origin.as_vec3()),
                SharedShape::new(mesh.mesh.clone()),
            ),
        })
    }
}

/// Signed distance and outward normal of an axis-aligned box of half extents `h` centred at the
/// origin, at `p`.
fn cuboid_local(p: Vector, h: Vector) -> (Real, Vector) {
    let q = p.abs() - h;
    let sign = Vector::select(p.cmplt(Vector::ZERO), Vector::NEG_ONE, Vector::ONE);
    let outside = q.max(Vector::ZERO);
    let d = outside.length();
    if d > 0.0 {
        (d, sign * outside / d)
    } else {
        // Inside or on the surface: the nearest face is the axis with the largest q (the lowest
        // axis on a tie).
        let mut axis = 0;
        for a in 1..3 {
            if q[a] > q[axis] {
                axis = a;
            }
        }
        let mut n = Vector::ZERO;
        n[axis] = sign[axis];
        (q[axis], n)
    }
}

/// The active points of `cloud` within `d_t` of `obstacle` (signed distance ≤ d_t, inclusive;
/// penetrating points included however deep), sorted by point index.
///
/// # Errors
/// [`CollideError::InvalidTolerance`], [`CollideError::InvalidObstacle`], and the cloud errors
/// of [`Broadphase::find_contacts`](crate::Broadphase::find_contacts).
pub fn obstacle_contacts(
    obstacle: &Obstacle,
    cloud: &PointCloud<'_>,
    d_t: Real,
) -> Result<Vec<ObstacleContact>, CollideError> {
    check_tolerance(d_t)?;
    obstacle.validate()?;
    let mut boxes = Vec::new();
    Validator::default().validate(
        acme_shape::Dim::Three,
        std::slice::from_ref(cloud),
        d_t,
        &mut boxes,
    )?;
    // Per-obstacle constants once, not per point.
    let eval: Box<dyn Fn(Vector) -> Option<(Real, Vector)> + '_> = match obstacle {
        Obstacle::HalfSpace { point, normal } => {
            let (point, n) = (*point, *normal / normal.length());
            Box::new(move |p| Some(((p - point).dot(n), n)))
        }
        Obstacle::Cuboid {
            centre,
            half_extents,
            rotation,
        } => {
            let (centre, half, rotation, inverse) =
                (*centre, *half_extents, *rotation, rotation.inverse());
            Box::new(move |p| {
                let (d, n) = cuboid_local(inverse * (p - centre), half);
                Some((d, rotation * n))
            })
        }
        _ => Box::new(|p| obstacle.query(p, d_t)),
    };
    let mut contacts: Vec<ObstacleContact> = cloud
        .active_points()
        .filter_map(|(point, p)| {
            let (distance, normal) = eval(p)?;
            (distance <= d_t).then_some(ObstacleContact {
                point,
                distance,
                normal,
            })
        })
        .collect();
    contacts.sort_unstable_by_key(|c| c.point);
    Ok(contacts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuboid_inside_picks_nearest_face() {
        let (d, n) = cuboid_local(Vector::new(0.9, 0.0, 0.1), Vector::ONE);
        assert!((d + 0.1).abs() < 1e-15);
        assert_eq!(n, Vector::X);
        let (d, n) = cuboid_local(Vector::new(2.0, -3.0, 0.0), Vector::ONE);
        assert!((d - (1.0f64 + 4.0).sqrt()).abs() < 1e-15);
        assert!((n - Vector::new(1.0, -2.0, 0.0) / 5.0f64.sqrt()).length() < 1e-15);
    }

    #[test]
    fn a_translated_obstacle_measures_the_shifted_point_alike() {
        let cube: Vec<Vector> = (0..8)
            .map(|i| Vector::new((i & 1) as Real, ((i >> 1) & 1) as Real, (i >> 2) as Real))
            .collect();
        let faces: [[u32; 3]; 12] = [
            [0, 2, 1],
            [1, 2, 3],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 4],
            [1, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 2],
            [2, 4, 6],
            [1, 3, 5],
            [3, 7, 5],
        ];
        let shapes = [
            Obstacle::HalfSpace {
                point: Vector::new(0.0, 1.0, 0.0),
                normal: Vector::new(0.0, 1.0, 1.0),
            },
            Obstacle::Cuboid {
                centre: Vector::ONE,
                half_extents: Vector::new(0.5, 1.0, 2.0),
                rotation: DQuat::from_rotation_z(0.3),
            },
            Obstacle::Ball {
                centre: Vector::new(1.0, -1.0, 0.5),
                radius: 0.7,
            },
            Obstacle::TriMesh(Box::new(MeshObstacle::new(&cube, &faces).unwrap())),
        ];
        let d = Vector::new(0.25, -1.5, 0.125);
        for shape in &shapes {
            let moved = shape.translated(d);
            assert_eq!(moved.reference_point(), shape.reference_point() + d);
            for p in [Vector::ZERO, Vector::new(0.3, 0.6, 0.2), Vector::splat(2.0)] {
                let (d0, n0) = shape.signed_distance(p).unwrap();
                let (d1, n1) = moved.signed_distance(p + d).unwrap();
                assert!((d0 - d1).abs() < 1e-6, "{shape:?}: {d0} vs {d1}");
                assert!((n0 - n1).length() < 1e-6, "{shape:?}: {n0} vs {n1}");
            }
        }
    }

    #[test]
    fn a_box_beyond_an_obstacle_is_told_apart_from_one_near_it() {
        let floor = Obstacle::HalfSpace {
            point: Vector::ZERO,
            normal: Vector::Y,
        };
        let (lo, hi) = (Vector::new(-1.0, 0.5, -1.0), Vector::new(1.0, 2.0, 1.0));
        assert!(floor.is_beyond(lo, hi, 0.4));
        assert!(!floor.is_beyond(lo, hi, 0.6));
        assert!(!floor.is_beyond(lo - Vector::Y, hi, 0.0));
        let ball = Obstacle::Ball {
            centre: Vector::new(3.0, 1.0, 0.0),
            radius: 1.0,
        };
        assert!(ball.is_beyond(lo, hi, 0.9));
        assert!(!ball.is_beyond(lo, hi, 1.1));
        let cube = Obstacle::aabb(Vector::new(0.0, 5.0, 0.0), Vector::splat(0.5));
        assert!(cube.is_beyond(lo, hi, 1.0));
        assert!(!cube.is_beyond(lo, hi, 2.5));
        // Never sure about a bad box.
        assert!(!floor.is_beyond(hi, lo, 0.0));
        assert!(!floor.is_beyond(Vector::splat(f64::NAN), hi, 0.0));
        // Whatever `is_beyond` says, a point it calls beyond is farther than the margin.
        for shape in [floor, ball, cube] {
            for k in 0..50 {
                let p = Vector::new(k as f64 * 0.37 - 9.0, (k % 7) as f64 - 2.0, (k % 3) as f64);
                if shape.is_beyond(p, p, 0.1) {
                    assert!(
                        shape.signed_distance(p).unwrap().0 > 0.1,
                        "{shape:?} at {p}"
                    );
                }
            }
        }
    }
}
