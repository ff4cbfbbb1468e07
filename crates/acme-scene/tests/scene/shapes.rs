//! Every shape kind a scene file can give builds the body the API builds from it.

use acme_core::{Body, Material, Mode};
use acme_scene::SceneFile;
use acme_shape::{
    Circle, NurbsCurve, NurbsProfile, NurbsSurface, PolyMesh, Polygon, Shell, Solid, Sphere,
    Vector, Vector2,
};

use crate::scene;

fn rubber() -> Material {
    Material::builder("rubber")
        .density(1100.0)
        .young_modulus(1e7)
        .build()
        .unwrap()
}

/// The body a one-body scene with `shape` builds, 6 cells across.
fn from_file(shape: &str, dim: u8) -> Body {
    let body = format!("        (material: \"rubber\", shape: {shape}, resolution: Cells(6)),");
    let text = scene(&body, &format!("    dim: {dim},"), 1e-3);
    let setup = SceneFile::from_str(&text, "shape.ron")
        .and_then(|f| f.build())
        .unwrap_or_else(|e| panic!("{shape}: {e}"));
    let (_, body) = setup.simulation.scene().iter().next().unwrap();
    body.clone()
}

fn from_api(shell: impl Into<Shell>) -> Body {
    Body::builder(&Solid::from_shell(shell), &rubber())
        .cells(6)
        .build(Mode::Modern)
        .unwrap()
}

#[test]
fn planar_shapes_build_the_bodies_of_their_constructors() {
    let c = Vector2::new(0.01, 0.0);
    assert_eq!(
        from_file("Circle(centre: (0.01, 0), radius: 0.02)", 2),
        from_api(Circle::new(c, 0.02).unwrap())
    );
    assert_eq!(
        from_file(
            "Polygon(vertices: [(0, 0), (0.02, 0), (0.02, 0.01), (0, 0.02)])",
            2
        ),
        from_api(
            Polygon::new(vec![
                Vector2::ZERO,
                Vector2::new(0.02, 0.0),
                Vector2::new(0.02, 0.01),
                Vector2::new(0.0, 0.02)
            ])
            .unwrap()
        )
    );
    let circle = NurbsCurve::circle(c, 0.02).unwrap();
    let api = from_api(circle.clone());
    assert_eq!(
        from_file("NurbsCircle(centre: (0.01, 0), radius: 0.02)", 2),
        api
    );
    // The same circle by its control points, knots and weights.
    let points: Vec<String> = circle
        .control_points()
        .iter()
        .map(|p| format!("({:?}, {:?})", p.x, p.y))
        .collect();
    let curve = format!(
        "NurbsCurve(degree: 2, knots: {:?}, control_points: [{}], weights: {:?})",
        circle.knots(),
        points.join(", "),
        circle.weights()
    );
    assert_eq!(from_file(&curve, 2), api);
}

#[test]
fn spatial_shapes_build_the_bodies_of_their_constructors() {
    let c = Vector::new(0.0, 0.01, 0.0);
    let cases: Vec<(&str, Shell)> = vec![
        (
            "Sphere(centre: (0, 0.01, 0), radius: 0.02)",
            Sphere::new(c, 0.02).unwrap().into(),
        ),
        (
            "Cube(centre: (0, 0.01, 0), half_extent: 0.02)",
            PolyMesh::cube(c, 0.02).unwrap().into(),
        ),
        (
            "Cuboid(centre: (0, 0.01, 0), half_extents: (0.02, 0.01, 0.01))",
            PolyMesh::cuboid(c, Vector::new(0.02, 0.01, 0.01))
                .unwrap()
                .into(),
        ),
        (
            "Icosphere(centre: (0, 0.01, 0), radius: 0.02, subdivisions: 1)",
            PolyMesh::icosphere(c, 0.02, 1).unwrap().into(),
        ),
        (
            "Torus(centre: (0, 0.01, 0), major_radius: 0.02, minor_radius: 0.008, segments: (12, 8))",
            PolyMesh::torus(c, 0.02, 0.008, 12, 8).unwrap().into(),
        ),
        (
            "NurbsSphere(centre: (0, 0.01, 0), radius: 0.02)",
            NurbsSurface::sphere(c, 0.02).unwrap().into(),
        ),
        (
            "NurbsEgg(centre: (0, 0.01, 0), radius: 0.02, elongation: 1.3)",
            NurbsSurface::egg(c, 0.02, 1.3).unwrap().into(),
        ),
        (
            "NurbsRevolve(profile: (degree: 2, knots: [0, 0, 0, 0.5, 0.5, 1, 1, 1], \
             control_points: [(0, -0.02), (0.02, -0.02), (0.02, 0), (0.02, 0.02), (0, 0.02)], \
             weights: [1, 0.7071067811865476, 1, 0.7071067811865476, 1]), centre: (0, 0.01, 0))",
            NurbsSurface::revolve(&NurbsProfile::semicircle(0.02).unwrap(), c)
                .unwrap()
                .into(),
        ),
    ];
    for (text, shell) in cases {
        assert_eq!(from_file(text, 3), from_api(shell), "{text}");
    }
}

#[test]
fn a_nurbs_surface_by_its_patches_and_a_mesh_inline_or_from_files_build_alike() {
    let sphere = NurbsSurface::sphere(Vector::ZERO, 0.02).unwrap();
    let p = &sphere.patches()[0];
    let points: Vec<String> = p
        .control_points()
        .iter()
        .map(|v| format!("({:?}, {:?}, {:?})", v.x, v.y, v.z))
        .collect();
    let [du, dv] = p.degrees();
    let [nu, nv] = p.counts();
    let patch = format!(
        "NurbsSurface(patches: [(degree_u: {du}, degree_v: {dv}, knots_u: {:?}, knots_v: {:?}, \
         counts: ({nu}, {nv}), control_points: [{}], weights: {:?})])",
        p.knots_u(),
        p.knots_v(),
        points.join(", "),
        p.weights()
    );
    assert_eq!(from_file(&patch, 3), from_api(sphere));

    // A tetrahedron: inline, and from OBJ and STL files beside the scene file.
    let v = [
        [0.0, 0.0, 0.0],
        [0.03, 0.0, 0.0],
        [0.0, 0.03, 0.0],
        [0.0, 0.0, 0.03],
    ];
    let faces = [[0u32, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    let api = from_api(
        PolyMesh::new(
            v.iter().map(|p| Vector::from_array(*p)).collect(),
            faces.iter().map(|f| f.to_vec()).collect(),
        )
        .unwrap(),
    );
    let inline = format!(
        "Mesh(vertices: [{}], faces: {:?})",
        v.map(|p| format!("({:?}, {:?}, {:?})", p[0], p[1], p[2]))
            .join(", "),
        faces
    );
    assert_eq!(from_file(&inline, 3), api);

    let dir = std::env::temp_dir().join(format!("acme-scene-shapes-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let mut obj = String::new();
    for p in v {
        obj.push_str(&format!("v {:?} {:?} {:?}\n", p[0], p[1], p[2]));
    }
    for f in faces {
        obj.push_str(&format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1));
    }
    std::fs::write(dir.join("meshes/tetra.obj"), obj).unwrap();
    let mut stl = String::from("solid t\n");
    for f in faces {
        stl.push_str("facet normal 0 0 0\nouter loop\n");
        for i in f {
            let p = v[i as usize];
            stl.push_str(&format!("vertex {:?} {:?} {:?}\n", p[0], p[1], p[2]));
        }
        stl.push_str("endloop\nendfacet\n");
    }
    stl.push_str("endsolid t\n");
    std::fs::write(dir.join("meshes/tetra.stl"), stl).unwrap();
    for file in ["meshes/tetra.obj", "meshes/tetra.stl"] {
        let body = format!(
            "        (material: \"rubber\", shape: MeshFile(path: \"{file}\"), resolution: Cells(6)),"
        );
        let path = dir.join("scene.ron");
        std::fs::write(&path, scene(&body, "", 1e-3)).unwrap();
        let setup = SceneFile::from_path(&path)
            .and_then(|f| f.build())
            .unwrap_or_else(|e| panic!("{e}"));
        let (_, built) = setup.simulation.scene().iter().next().unwrap();
        // STL holds f32 vertices: 0.03 is not exact there, so compare the lattice's size.
        assert_eq!(built.particle_count(), api.particle_count(), "{file}");
        if file.ends_with("obj") {
            assert_eq!(*built, api);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn several_shells_make_a_hollow_body_and_an_offset_moves_it() {
    let two = "        (material: \"rubber\", shells: [Sphere(centre: (0, 0, 0), radius: 0.02), \
               Sphere(centre: (0, 0, 0), radius: 0.012)], resolution: Cells(10), offset: (0.5, 0, 0)),";
    let setup = SceneFile::from_str(&scene(two, "", 1e-3), "hollow.ron")
        .and_then(|f| f.build())
        .unwrap();
    let (_, built) = setup.simulation.scene().iter().next().unwrap();
    let c = Vector::new(0.5, 0.0, 0.0);
    let solid = Solid::new(vec![
        Sphere::new(c, 0.02).unwrap().into(),
        Sphere::new(c, 0.012).unwrap().into(),
    ])
    .unwrap();
    let api = Body::builder(&solid, &rubber())
        .cells(10)
        .build(Mode::Modern)
        .unwrap();
    assert_eq!(*built, api);
    assert!((built.centre_of_mass() - c).length() < 1e-3);
}
