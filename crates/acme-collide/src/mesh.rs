//! Checking a triangle mesh and handing it to parry3d, shared by mesh obstacles and the
//! parry-assisted rasteriser.

use acme_shape::Vector;
use parry3d::shape::{TriMesh, TriMeshFlags};

use crate::CollideError;
use crate::cloud::Box64;

fn bad(field: &'static str, reason: impl Into<String>) -> CollideError {
    CollideError::InvalidMesh {
        field,
        reason: reason.into(),
    }
}

/// A parry3d mesh built from f64 vertices, in a frame centred on their box (so that f32 keeps
/// the most digits), with its topology checked.
pub(crate) struct MeshCheck {
    /// World position of the mesh's local origin.
    pub origin: Vector,
    /// The mesh in local coordinates, with pseudo-normals (`ORIENTED`) for containment.
    pub mesh: TriMesh,
    /// Every edge shared by exactly two triangles in opposite directions.
    pub closed: bool,
    /// The vertices' box (world, f64).
    pub bounds: Box64,
}

impl MeshCheck {
    /// Validates and converts. Duplicate vertices are merged by parry first.
    pub fn new(vertices: &[Vector], triangles: &[[u32; 3]]) -> Result<Self, CollideError> {
        if triangles.is_empty() {
            return Err(bad("triangles", "no triangles"));
        }
        let mut bounds = Box64::EMPTY;
        for (i, v) in vertices.iter().enumerate() {
            if !v.is_finite() {
                return Err(bad("vertices", format!("vertex {i} = {v} is not finite")));
            }
            bounds.grow(*v);
        }
        for (t, tri) in triangles.iter().enumerate() {
            if let Some(&i) = tri.iter().find(|&&i| i as usize >= vertices.len()) {
                return Err(bad(
                    "triangles",
                    format!(
                        "triangle {t} uses vertex {i}, but there are {}",
                        vertices.len()
                    ),
                ));
            }
        }
        let origin = 0.5 * (bounds.min + bounds.max);
        let local: Vec<glam::Vec3> = vertices.iter().map(|v| (*v - origin).as_vec3()).collect();
        let flags = TriMeshFlags::ORIENTED | TriMeshFlags::MERGE_DUPLICATE_VERTICES;
        let mut mesh = TriMesh::with_flags(local, triangles.to_vec(), flags)
            .map_err(|e| bad("triangles", e.to_string()))?;
        // `with_flags` ignores topology errors: ask for them explicitly.
        mesh.set_flags(flags | TriMeshFlags::HALF_EDGE_TOPOLOGY)
            .map_err(|e| bad("topology", e.to_string()))?;
        for (t, tri) in mesh.indices().iter().enumerate() {
            let [a, b, c] = tri.map(|i| mesh.vertices()[i as usize].as_dvec3());
            if (b - a).cross(c - a).length_squared() == 0.0 {
                return Err(bad("triangles", format!("triangle {t} has zero area")));
            }
        }
        let closed = check_closed(mesh.indices())?;
        if closed {
            let volume: f64 = mesh
                .indices()
                .iter()
                .map(|tri| {
                    let [a, b, c] = tri.map(|i| mesh.vertices()[i as usize].as_dvec3());
                    a.dot(b.cross(c)) / 6.0
                })
                .sum();
            if volume <= 0.0 {
                return Err(bad(
                    "triangles",
                    format!("the closed mesh faces inwards (signed volume {volume:e} ≤ 0)"),
                ));
            }
        }
        Ok(Self {
            origin,
            mesh,
            closed,
            bounds,
        })
    }
}

/// `Ok(true)` when every directed edge has its reverse (closed, consistently oriented), `Ok(false)`
/// when some edges are on a boundary (open), and an error when an edge is used twice in the same
/// direction (inconsistent orientation or more than two triangles on an edge).
pub(crate) fn check_closed(triangles: &[[u32; 3]]) -> Result<bool, CollideError> {
    let mut edges: Vec<(u32, u32)> = triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .collect();
    edges.sort_unstable();
    if let Some(w) = edges.windows(2).find(|w| w[0] == w[1]) {
        return Err(bad(
            "topology",
            format!(
                "edge {:?} is used twice in the same direction (inconsistent orientation or non-manifold)",
                w[0]
            ),
        ));
    }
    Ok(edges
        .iter()
        .all(|&(a, b)| edges.binary_search(&(b, a)).is_ok()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tetrahedron_is_closed_and_open_when_a_face_is_missing() {
        let tris = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
        assert_eq!(check_closed(&tris), Ok(true));
        assert_eq!(check_closed(&tris[..3]), Ok(false));
        let flipped = [[0, 1, 2], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
        assert!(check_closed(&flipped).is_err());
    }
}
