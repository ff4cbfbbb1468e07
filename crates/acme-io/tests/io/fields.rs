//! The per-particle fields of a frame, each checked on a case with a known answer: a lattice
//! stretched uniformly (strain, displacement, virial stress against E·ε), a body moving
//! rigidly (zero strain and stress, its velocity), a body with springs removed and a body split
//! into pieces (damage k/n).

use std::collections::HashMap;

use acme_core::statics::block_grid;
use acme_core::{Body, LatticeOptions, Material, Scene, Stencil};
use acme_io::{Frame, FrameFields, von_mises};
use acme_shape::{Dim, Real, Vector};
use acme_sim::damage::{components, split_body};

const YOUNG: Real = 2e6;
const L: Real = 0.01;

fn block(dim: Dim, cells: [usize; 3]) -> Body {
    let m = Material::builder("block")
        .density(1000.0)
        .young_modulus(YOUNG)
        .build()
        .unwrap();
    Body::from_grid(&block_grid(dim, cells, L), &m, &LatticeOptions::modern()).unwrap()
}

/// The fields of the bodies, in order, as a frame takes them.
fn frame_of(bodies: Vec<Body>, dim: Dim, fields: FrameFields) -> Frame {
    let mut scene = Scene::new(dim);
    for b in bodies {
        scene.insert(b).unwrap();
    }
    Frame::from_scene(&scene, 0, 0, 0.0, fields)
}

/// Rotation of `x` by `angle` about the unit `axis` (Rodrigues).
fn rotate(x: Vector, axis: Vector, angle: Real) -> Vector {
    let (s, c) = angle.sin_cos();
    x * c + axis.cross(x) * s + axis * axis.dot(x) * (1.0 - c)
}

/// The particle at `site`.
fn at(body: &Body, site: [i32; 3]) -> usize {
    body.particles.site.iter().position(|s| *s == site).unwrap()
}

/// Every particle moved to `lattice_origin + map(site·l)`.
fn deform(body: &mut Body, map: impl Fn(Vector) -> Vector) {
    for p in 0..body.particle_count() {
        let x = body.reference_position(p) - body.lattice_origin;
        body.particles.position[p] = body.lattice_origin + map(x);
    }
}

/// Stretched by ε along x with the stencil's lateral contraction −νε: uniaxial stress, so the
/// virial stress of an interior particle is E·ε along x and nothing else, and its largest
/// spring strain is the axis spring's ε.
fn check_uniaxial(dim: Dim, cells: [usize; 3], centre: [i32; 3], eps: Real) {
    let nu = Stencil::FaceDiagonal.poisson_ratio(dim).unwrap();
    let mut body = block(dim, cells);
    let lateral = |x: Real| (1.0 - nu * eps) * x;
    deform(&mut body, |x| {
        let z = if dim == Dim::Three { lateral(x.z) } else { x.z };
        Vector::new((1.0 + eps) * x.x, lateral(x.y), z)
    });
    let p = at(&body, centre);
    let reference = body.reference_position(p) - body.lattice_origin;
    let frame = frame_of(vec![body], dim, FrameFields::ALL);
    let f = &frame.bodies[0].fields;

    let strain = f.strain.as_ref().unwrap()[p];
    assert!(
        (strain / eps - 1.0).abs() < 1e-9,
        "strain {strain:e}, applied {eps:e}"
    );

    let u = f.displacement.as_ref().unwrap()[p];
    let expected = Vector::new(eps * reference.x, -nu * eps * reference.y, 0.0);
    assert!(
        (u.x - expected.x).abs() < 1e-12 && (u.y - expected.y).abs() < 1e-12,
        "displacement {u}, expected {expected}"
    );

    let s = f.stress.as_ref().unwrap()[p];
    let e_eps = YOUNG * eps;
    // Springs are linear in their length, not in ε: the error is of order ε.
    assert!(
        (s[0] / e_eps - 1.0).abs() < 10.0 * eps.abs(),
        "σxx {:e} vs E·ε {e_eps:e}",
        s[0]
    );
    for (name, v) in ["σyy", "σzz", "σyz", "σxz", "σxy"].iter().zip(&s[1..]) {
        assert!(
            v.abs() < 10.0 * (eps * e_eps).abs(),
            "{name} = {v:e} (E·ε = {e_eps:e})"
        );
    }
    assert!((von_mises(&s) / s[0].abs() - 1.0).abs() < 10.0 * eps.abs());
    assert_eq!(f.damage.as_ref().unwrap()[p], 0.0);
}

#[test]
fn a_uniformly_stretched_lattice_gives_the_applied_strain_and_e_times_strain() {
    check_uniaxial(Dim::Three, [5, 5, 5], [2, 2, 2], 1e-4);
    check_uniaxial(Dim::Two, [5, 5, 1], [2, 2, 0], 1e-4);
    // Compression is negative.
    check_uniaxial(Dim::Three, [5, 5, 5], [2, 2, 2], -2e-4);
}

#[test]
fn a_body_moving_rigidly_has_its_velocity_and_no_strain_or_stress() {
    let mut body = block(Dim::Three, [4, 3, 5]);
    let axis = Vector::new(1.0, 2.0, 3.0).normalize();
    let turn = |x| rotate(x, axis, 0.7);
    let shift = Vector::new(0.3, -0.2, 0.1);
    deform(&mut body, |x| turn(x) + shift);
    body.set_velocity(Vector::new(1.0, -2.0, 0.5), Vector::new(0.0, 3.0, -1.0))
        .unwrap();
    let velocity = body.particles.velocity.clone();
    let frame = frame_of(vec![body.clone()], Dim::Three, FrameFields::ALL);
    let f = &frame.bodies[0].fields;
    assert_eq!(f.velocity.as_ref().unwrap(), &velocity);
    let strain = f.strain.as_ref().unwrap();
    assert!(strain.iter().all(|e| e.abs() < 1e-12), "{strain:?}");
    let stress = f.stress.as_ref().unwrap();
    assert!(stress.iter().flatten().all(|s| s.abs() < 1e-9 * YOUNG));
    assert!(f.damage.as_ref().unwrap().iter().all(|&d| d == 0.0));
    for (p, u) in f.displacement.as_ref().unwrap().iter().enumerate() {
        let x = body.reference_position(p);
        let moved = body.lattice_origin + turn(x - body.lattice_origin) + shift;
        assert!((*u - (moved - x)).length() < 1e-14);
    }
}

#[test]
fn a_particle_with_k_of_n_springs_broken_has_damage_k_over_n() {
    let mut body = block(Dim::Three, [5, 5, 5]);
    let built: Vec<usize> = (0..body.particle_count() as u32)
        .map(|p| body.spring_table.of(p).len())
        .collect();
    let p = at(&body, [2, 2, 2]);
    let mine = body.spring_table.of(p as u32).to_vec();
    assert_eq!(mine.len(), 18);
    let k = 5;
    let ends: Vec<[u32; 2]> = mine[..k]
        .iter()
        .map(|&s| body.springs.ends[s as usize])
        .collect();
    body.remove_springs(&mine[..k]).unwrap();
    let frame = frame_of(vec![body], Dim::Three, FrameFields::default());
    let damage = frame.bodies[0].fields.damage.as_ref().unwrap();
    assert_eq!(damage[p], k as Real / 18.0);
    for (q, d) in damage.iter().enumerate() {
        let lost = ends.iter().filter(|e| e.contains(&(q as u32))).count();
        let want = if q == p {
            k as Real / 18.0
        } else {
            lost as Real / built[q] as Real
        };
        // Surface particles were built with fewer springs: intact, they show no damage.
        assert_eq!(*d, want, "particle {q}");
    }
}

#[test]
fn the_pieces_of_a_split_body_count_the_springs_across_the_crack_as_broken() {
    let mut body = block(Dim::Three, [6, 3, 3]);
    let built: Vec<usize> = (0..body.particle_count() as u32)
        .map(|p| body.spring_table.of(p).len())
        .collect();
    let sites = body.particles.site.clone();
    // Every spring across the plane between x-sites 2 and 3.
    let across: Vec<u32> = (0..body.spring_count() as u32)
        .filter(|&s| {
            let [a, b] = body.springs.ends[s as usize];
            (sites[a as usize][0] <= 2) != (sites[b as usize][0] <= 2)
        })
        .collect();
    let mut cut = vec![0usize; body.particle_count()];
    for &s in &across {
        for e in body.springs.ends[s as usize] {
            cut[e as usize] += 1;
        }
    }
    body.remove_springs(&across).unwrap();
    let pieces = split_body(&body, &components(&body)).unwrap();
    assert_eq!(pieces.len(), 2);
    let parents: Vec<Vec<u32>> = pieces.iter().map(|p| p.parent_particles.clone()).collect();
    let frame = frame_of(
        pieces.into_iter().map(|p| p.body).collect(),
        Dim::Three,
        FrameFields::default(),
    );
    let mut damaged = 0;
    for (fb, parent) in frame.bodies.iter().zip(&parents) {
        let damage = fb.fields.damage.as_ref().unwrap();
        for (d, &q) in damage.iter().zip(parent) {
            let q = q as usize;
            assert_eq!(*d, cut[q] as Real / built[q] as Real, "parent particle {q}");
            damaged += usize::from(*d > 0.0);
        }
    }
    // Both crack faces: 3 × 3 particles on each side.
    assert_eq!(damaged, 18);
}

/// Every particle's damage in `sim`'s frame is `(built − intact)/built` exactly, `built` the
/// count its site had when the one body was built (`built_at`); returns the broken springs.
fn damage_is_exact(sim: &acme_sim::Simulation, built_at: &HashMap<[i32; 3], u32>) -> usize {
    let frame = Frame::from_simulation_with(sim, 0, FrameFields::default());
    let mut broken = 0;
    for ((_, body), fb) in sim.scene().iter().zip(&frame.bodies) {
        let damage = fb.fields.damage.as_ref().unwrap();
        for (i, d) in damage.iter().enumerate() {
            let built = built_at[&body.particles.site[i]];
            let intact = body.spring_table.of(i as u32).len() as u32;
            assert_eq!(body.particles.built_springs[i], built, "{} {i}", body.name);
            let want = Real::from(built - intact) / Real::from(built);
            assert_eq!(*d, want, "{} particle {i}", body.name);
            // 1 − intact/built rounded once: the f64 expression `1.0 - intact / built` rounds
            // twice and may be an ulp off (1 − 4/6 is 0.33333333333333337).
            assert!((*d - (1.0 - Real::from(intact) / Real::from(built))).abs() <= Real::EPSILON);
            broken += (built - intact) as usize;
        }
    }
    broken / 2
}

#[test]
fn built_springs_are_kept_through_fracture_splits_and_checkpoints() {
    use acme_core::FractureThreshold;
    use acme_sim::{SimConfig, Simulation};
    // A brittle bar spun fast: it tears apart at its middle and splits into pieces.
    let m = Material::builder("bar")
        .density(1000.0)
        .young_modulus(YOUNG)
        .fracture(FractureThreshold::Strain(0.01))
        .build()
        .unwrap();
    let solid = acme_shape::Solid::from_shell(
        acme_shape::PolyMesh::cuboid(Vector::ZERO, Vector::new(0.05, 0.015, 0.015)).unwrap(),
    );
    let mut bar = Body::builder(&solid, &m)
        .cells(10)
        .build(acme_core::Mode::Modern)
        .unwrap();
    bar.set_velocity(Vector::ZERO, Vector::new(0.0, 0.0, 600.0))
        .unwrap();
    let built_at: HashMap<[i32; 3], u32> = (0..bar.particle_count())
        .map(|i| {
            (
                bar.particles.site[i],
                bar.spring_table.of(i as u32).len() as u32,
            )
        })
        .collect();
    let mut scene = Scene::new(Dim::Three);
    scene.insert(bar).unwrap();
    let mut sim = Simulation::new(scene, SimConfig::modern()).unwrap();
    let mut broke_at = None;
    while sim.scene().len() < 2 && sim.steps() < 4000 {
        sim.step().unwrap();
        let broken = damage_is_exact(&sim, &built_at);
        if broken > 0 && broke_at.is_none() {
            broke_at = Some((sim.steps(), broken));
        }
    }
    let (first, broken) = broke_at.expect("springs broke");
    assert!(
        sim.scene().len() >= 2,
        "the bar split, {broken} springs broken at step {first}"
    );
    // The pieces keep their particles' counts: the springs across the crack are broken on both
    // faces. Renamed (the name no longer says whose piece it is), they keep them too.
    for (k, h) in sim
        .scene()
        .iter()
        .map(|(h, _)| h)
        .collect::<Vec<_>>()
        .into_iter()
        .enumerate()
    {
        sim.scene_mut().get_mut(h).unwrap().name = format!("renamed {k}");
    }
    let broken = damage_is_exact(&sim, &built_at);
    assert!(broken > 0);
    // A checkpoint keeps them, and so does the run after it.
    let mut restored = Simulation::restore(&sim.save().unwrap()).unwrap();
    assert_eq!(damage_is_exact(&restored, &built_at), broken);
    for _ in 0..20 {
        restored.step().unwrap();
        damage_is_exact(&restored, &built_at);
    }
}

/// A point-data array of a VTU file read back by vtkio, and its component count.
#[cfg(feature = "vtk")]
fn vtu_array(path: &std::path::Path, name: &str) -> (Vec<f64>, usize) {
    let vtk = vtkio::Vtk::import(path).unwrap();
    let vtkio::model::DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("not an unstructured grid");
    };
    let piece = pieces[0].load_piece_data(None).unwrap();
    let a = piece.data.point.iter().find(|a| a.name() == name);
    let Some(vtkio::model::Attribute::DataArray(d)) = a else {
        panic!("no point data {name}");
    };
    (d.data.clone().cast_into().unwrap(), d.num_comp())
}

#[cfg(feature = "vtk")]
#[test]
fn vtu_frames_carry_the_fields_compressed_and_vtkio_reads_them_back() {
    use acme_io::{FrameFormats, FrameOptions, FrameWriter, VtkCompression};

    let mut body = block(Dim::Three, [6, 5, 4]);
    deform(&mut body, |x| Vector::new(1.001 * x.x, x.y, x.z));
    body.set_velocity(Vector::new(0.5, 0.0, -0.25), Vector::new(0.0, 0.0, 2.0))
        .unwrap();
    let frame = frame_of(vec![body], Dim::Three, FrameFields::ALL);
    let f = &frame.bodies[0].fields;
    let mut sizes = Vec::new();
    for compression in [
        VtkCompression::None,
        VtkCompression::Zlib,
        VtkCompression::Lz4,
    ] {
        let dir = crate::Scratch::new(&format!("fields-vtu-{compression:?}"));
        let formats = FrameFormats {
            plain: false,
            vtk: true,
            vtk_compression: compression,
            ..FrameFormats::default()
        };
        let options = FrameOptions {
            formats,
            ..FrameOptions::default()
        };
        let mut writer = FrameWriter::create(dir.path(), options).unwrap();
        writer.write(&frame).unwrap();
        let path = dir.path().join("frame_000000.vtu");
        let text = std::fs::read_to_string(&path).unwrap();
        let named = match compression {
            VtkCompression::None => None,
            VtkCompression::Zlib => Some("vtkZLibDataCompressor"),
            VtkCompression::Lz4 => Some("vtkLZ4DataCompressor"),
        };
        assert_eq!(named.map(|n| text.contains(n)), named.map(|_| true));
        sizes.push(text.len());

        // The velocity comes back bit for bit, three components per particle.
        let (velocity, components) = vtu_array(&path, "velocity");
        assert_eq!(components, 3);
        let expected: Vec<u64> = f
            .velocity
            .as_ref()
            .unwrap()
            .iter()
            .flat_map(|v| v.to_array())
            .map(f64::to_bits)
            .collect();
        assert_eq!(
            velocity.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            expected
        );
        // The stress is the full tensor, row-major, beside its von Mises value.
        let (stress, components) = vtu_array(&path, "stress");
        assert_eq!(components, 9);
        let s = f.stress.as_ref().unwrap();
        assert_eq!(
            stress[9..18],
            [
                s[1][0], s[1][5], s[1][4], s[1][5], s[1][1], s[1][3], s[1][4], s[1][3], s[1][2]
            ]
        );
        let (vm, _) = vtu_array(&path, "von_mises");
        assert_eq!(vm[1], von_mises(&s[1]));
        for name in ["strain", "damage"] {
            let (values, components) = vtu_array(&path, name);
            assert_eq!(
                (values.len(), components),
                (frame.particle_count(), 1),
                "{name}"
            );
        }
    }
    assert!(
        sizes[1] < sizes[0] && sizes[2] < sizes[0],
        "compressed {sizes:?}"
    );
}

/// The cost of fields and of VTU compression on the main job's frame: two spheres of 20
/// cells per radius (72 274 particles), positions jittered by 10⁻⁴ of a cell so that no array
/// is artificially regular (`cargo test --release -p acme-io --test io -- --ignored
/// --nocapture fields_timing`; docs/frames.md has the figures).
#[cfg(feature = "vtk")]
#[test]
#[ignore = "timing report, not a check"]
fn fields_timing_of_a_two_spheres_frame() {
    use std::time::Instant;

    use acme_io::{FrameFormats, FrameOptions, FrameWriter, VtkCompression};
    use acme_shape::{RasterOptions, Solid, Sphere};

    let rubber = Material::builder("rubber")
        .density(1100.0)
        .young_modulus(10e6)
        .build()
        .unwrap();
    let mut scene = Scene::new(Dim::Three);
    let mut seed: u64 = 1;
    for side in [-1.0, 1.0] {
        let sphere = Sphere::new(Vector::new(side * 0.0506, 0.0, 0.0), 0.05).unwrap();
        let mut body = Body::from_solid(
            &Solid::from_shell(sphere),
            &RasterOptions::with_cells(41),
            &rubber,
            &LatticeOptions::modern(),
        )
        .unwrap();
        let l = body.cell_size;
        for (x, v) in body
            .particles
            .position
            .iter_mut()
            .zip(&mut body.particles.velocity)
        {
            let mut jitter = || {
                seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
                ((seed >> 11) as Real / (1u64 << 53) as Real - 0.5) * 1e-4 * l
            };
            *x += Vector::new(jitter(), jitter(), jitter());
            *v = Vector::new(-0.5 * side, 0.0, 0.0) + Vector::new(jitter(), jitter(), 0.0) / l;
        }
        scene.insert(body).unwrap();
    }
    for (label, fields) in [
        ("no fields", FrameFields::NONE),
        ("default (velocity, strain, damage)", FrameFields::default()),
        ("all", FrameFields::ALL),
    ] {
        let t = Instant::now();
        let frame = Frame::from_scene(&scene, 0, 0, 0.0, fields);
        let taken = t.elapsed();
        let n = frame.particle_count();
        println!("{n} particles, {label}: frame taken in {taken:?}");
        let off = FrameFormats {
            plain: false,
            vtk: false,
            ..FrameFormats::default()
        };
        let cases = [
            ("plain", FrameFormats { plain: true, ..off }),
            (
                "vtu raw",
                FrameFormats {
                    vtk: true,
                    vtk_compression: VtkCompression::None,
                    ..off
                },
            ),
            (
                "vtu zlib",
                FrameFormats {
                    vtk: true,
                    vtk_compression: VtkCompression::Zlib,
                    ..off
                },
            ),
            (
                "vtu lz4",
                FrameFormats {
                    vtk: true,
                    vtk_compression: VtkCompression::Lz4,
                    ..off
                },
            ),
        ];
        for (what, formats) in cases {
            let dir = crate::Scratch::new("fields-timing");
            let options = FrameOptions {
                formats,
                ..FrameOptions::default()
            };
            let mut writer = FrameWriter::create(dir.path(), options).unwrap();
            let t = Instant::now();
            writer.write(&frame).unwrap();
            let elapsed = t.elapsed();
            let summary = writer.finish().unwrap();
            let bytes = std::fs::metadata(&summary.files[0]).unwrap().len();
            println!("  {what}: {elapsed:?}, {:.2} MB", bytes as f64 / 1e6);
        }
    }
}

/// Arrays whose size is a whole number of 32 KiB compression blocks (4096 particles: the
/// offsets are exactly one block, the points three) have no partial last block: the header
/// says so with a 0, as VTK's reader expects.
#[cfg(feature = "vtk")]
#[test]
fn vtu_arrays_of_whole_compression_blocks_read_back() {
    use acme_io::{FrameBody, FrameFormats, FrameOptions, FrameWriter, VtkCompression};

    let positions: Vec<Vector> = (0..4096)
        .map(|i| Vector::new(i as Real, 0.5, -1.0))
        .collect();
    let mut body = FrameBody::new("line", [1, 2, 3], positions.clone());
    body.fields.damage = Some((0..4096).map(|i| i as Real / 4096.0).collect());
    let frame = Frame {
        index: 0,
        step: 0,
        time: 0.0,
        dim: Dim::Three,
        extents: (Vector::splat(-1.0), Vector::splat(5000.0)),
        bodies: vec![body],
    };
    for compression in [
        VtkCompression::Zlib,
        VtkCompression::Lz4,
        VtkCompression::None,
    ] {
        let dir = crate::Scratch::new(&format!("fields-blocks-{compression:?}"));
        let formats = FrameFormats {
            plain: false,
            vtk: true,
            vtk_compression: compression,
            ..FrameFormats::default()
        };
        let mut writer = FrameWriter::create(
            dir.path(),
            FrameOptions {
                formats,
                ..FrameOptions::default()
            },
        )
        .unwrap();
        writer.write(&frame).unwrap();
        let path = dir.path().join("frame_000000.vtu");
        let (damage, _) = vtu_array(&path, "damage");
        assert_eq!(&damage, frame.bodies[0].fields.damage.as_ref().unwrap());
        let vtk = vtkio::Vtk::import(&path).unwrap();
        let vtkio::model::DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
            panic!("not an unstructured grid");
        };
        let piece = pieces[0].load_piece_data(None).unwrap();
        let points: Vec<f64> = piece.points.cast_into().unwrap();
        assert_eq!(points[3 * 4095], 4095.0);
        let (connectivity, offsets) = piece.cells.cell_verts.into_xml();
        assert_eq!((connectivity.len(), offsets.len()), (4096, 4096));
        assert_eq!(offsets[4095], 4096);
    }
}
