//! Meshes from files: Wavefront OBJ through tobj, STL (ASCII or binary) through stl_io.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use acme_shape::Vector;

use crate::error::Cause;

/// The vertices and faces of the mesh in `path`, by its extension (`.obj` or `.stl`, any
/// case). Every object of an OBJ file goes into the one mesh; its materials are not read.
///
/// # Errors
/// [`Cause::MeshFile`] naming the file: another extension, a file that cannot be opened or
/// parsed, a face index beyond `u32`.
pub(crate) fn read(path: &Path) -> Result<(Vec<Vector>, Vec<Vec<u32>>), Cause> {
    let fail = |why: String| Cause::MeshFile(format!("{}: {why}", path.display()));
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let file = File::open(path).map_err(|e| fail(format!("cannot open: {e}")))?;
    let mut reader = BufReader::new(file);
    match ext.as_deref() {
        Some("obj") => {
            let options = tobj::LoadOptions {
                ignore_points: true,
                ignore_lines: true,
                ..Default::default()
            };
            let (models, _) = tobj::load_obj_buf(&mut reader, &options, |_| {
                Err(tobj::LoadError::OpenFileFailed)
            })
            .map_err(|e| fail(format!("not a readable OBJ file: {e}")))?;
            let (mut vertices, mut faces) = (Vec::new(), Vec::new());
            for model in &models {
                let m = &model.mesh;
                let base =
                    u32::try_from(vertices.len()).map_err(|_| fail("too many vertices".into()))?;
                vertices.extend(
                    m.positions
                        .chunks_exact(3)
                        .map(|p| Vector::new(p[0], p[1], p[2])),
                );
                let mut at = 0;
                let arities: Vec<usize> = if m.face_arities.is_empty() {
                    vec![3; m.indices.len() / 3]
                } else {
                    m.face_arities.iter().map(|&n| n as usize).collect()
                };
                for n in arities {
                    let face = m
                        .indices
                        .get(at..at + n)
                        .ok_or_else(|| fail("a face runs past the index list".into()))?;
                    faces.push(face.iter().map(|&i| base.saturating_add(i)).collect());
                    at += n;
                }
            }
            Ok((vertices, faces))
        }
        Some("stl") => {
            let mesh = stl_io::read_stl(&mut reader)
                .map_err(|e| fail(format!("not a readable STL file: {e}")))?;
            let vertices = mesh
                .vertices
                .iter()
                .map(|v| Vector::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2])))
                .collect();
            let faces = mesh
                .faces
                .iter()
                .map(|f| {
                    f.vertices
                        .iter()
                        .map(|&i| {
                            u32::try_from(i).map_err(|_| fail("a vertex index beyond u32".into()))
                        })
                        .collect()
                })
                .collect::<Result<_, _>>()?;
            Ok((vertices, faces))
        }
        _ => Err(fail("a mesh file must end in .obj or .stl".into())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str, text: &[u8]) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("acme-scene-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    const TETRA_OBJ: &str =
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

    #[test]
    fn an_obj_tetrahedron_reads_as_four_triangles() {
        let (v, f) = read(&temp("tetra.obj", TETRA_OBJ.as_bytes())).unwrap();
        assert_eq!(v.len(), 4);
        // tobj may number the vertices anew: compare the triangles' corners.
        let p = [Vector::ZERO, Vector::X, Vector::Y, Vector::Z];
        let corners = |t: &[u32]| t.iter().map(|&i| v[i as usize]).collect::<Vec<_>>();
        let want: Vec<Vec<Vector>> = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
            .iter()
            .map(|t| t.iter().map(|&i| p[i]).collect())
            .collect();
        assert_eq!(f.iter().map(|t| corners(t)).collect::<Vec<_>>(), want);
    }

    #[test]
    fn an_ascii_stl_reads_with_shared_vertices() {
        let mut stl = String::from("solid t\n");
        let tri = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        for t in tri {
            stl.push_str("facet normal 0 0 0\nouter loop\n");
            for i in t {
                let [x, y, z] = p[i];
                stl.push_str(&format!("vertex {x} {y} {z}\n"));
            }
            stl.push_str("endloop\nendfacet\n");
        }
        stl.push_str("endsolid t\n");
        let (v, f) = read(&temp("tetra.stl", stl.as_bytes())).unwrap();
        assert_eq!((v.len(), f.len()), (4, 4));
    }

    #[test]
    fn bad_files_name_the_file_and_the_reason() {
        let missing = read(Path::new("/nonexistent/x.obj"))
            .unwrap_err()
            .to_string();
        assert!(
            missing.contains("/nonexistent/x.obj") && missing.contains("cannot open"),
            "{missing}"
        );
        let other = read(&temp("x.ply", b"ply")).unwrap_err().to_string();
        assert!(other.contains(".obj or .stl"), "{other}");
        let junk = read(&temp("junk.stl", b"\x00\x01"))
            .unwrap_err()
            .to_string();
        assert!(junk.contains("not a readable STL"), "{junk}");
    }
}
