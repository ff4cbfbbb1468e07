//! The fuzz targets: each draws one input from a [`Source`], calls the public API with it, and
//! exercises what it got back. A target returns the outcome of its main call: `Ok`, or the
//! name of the typed error. A panic is a bug (the driver catches it); so is an abort (out of
//! memory) or a hang, which the driver's limits catch.

use std::f64::consts::TAU;
use std::fmt::Debug;

use acme_core::{
    Body, CoreError, DentThreshold, FractureThreshold, LatticeOptions, Material, MaterialBuilder,
    Mode, Stencil,
};
use acme_shape::{
    CellGrid, CellState, Circle, Dim, FillMethod, NurbsCurve, NurbsPatch, NurbsProfile,
    NurbsSurface, PolyMesh, Polygon, RasterOptions, Real, ShapeError, Shell, Solid, Sphere,
    SurfacePatch, Vector, Vector2,
};

use crate::alloc::{request, request_stages};
use crate::source::Source;

/// What one input came to: `Ok(())` or the typed error's variant name.
pub type Outcome = Result<(), String>;

/// A target: draws its input and runs it.
pub type Target = fn(&mut Source) -> Outcome;

/// Every target, by name.
pub const TARGETS: [(&str, Target); 12] = [
    ("circle", circle),
    ("sphere", sphere),
    ("polygon", polygon),
    ("mesh", mesh),
    ("nurbs_curve", nurbs_curve),
    ("nurbs_surface", nurbs_surface),
    ("solid", solid),
    ("material", material),
    ("body_grid", body_grid),
    ("body_builder", body_builder),
    ("scene_file", crate::scene_file::scene_file),
    ("simulation", crate::scene_file::simulation),
];

/// The target called `name`.
#[must_use]
pub fn by_name(name: &str) -> Option<Target> {
    TARGETS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The variant name of an error (`Shape(InvalidField { .. })` → `Shape::InvalidField`).
#[must_use]
pub fn variant(e: &impl Debug) -> String {
    let text = format!("{e:?}");
    let head = |s: &str| {
        s.split(|c: char| !c.is_alphanumeric() && c != '_')
            .next()
            .unwrap_or("")
            .to_owned()
    };
    match text.strip_prefix("Shape(") {
        Some(inner) => format!("Shape::{}", head(inner)),
        None => head(&text),
    }
}

/// Prints what an input does when the driver replays it.
fn trace(what: &str) {
    if crate::alloc::VERBOSE.load(std::sync::atomic::Ordering::Relaxed) {
        eprintln!("  {what}");
    }
}

fn outcome<T, E: Debug>(r: &Result<T, E>) -> Outcome {
    match r {
        Ok(_) => Ok(()),
        Err(e) => Err(variant(e)),
    }
}

// ---------------------------------------------------------------------------------------------
// Shapes

fn gen_circle(src: &mut Source) -> Result<Circle, ShapeError> {
    let (c, r) = (src.point2(), src.length());
    request(|| Circle::new(c, r))
}

fn gen_sphere(src: &mut Source) -> Result<Sphere, ShapeError> {
    let (c, r) = (src.point3(), src.length());
    request(|| Sphere::new(c, r))
}

/// A star-shaped polygon's vertices about `c` (simple by construction at ordinary scales).
fn star(src: &mut Source, c: Vector2, n: usize, scale: Real) -> Vec<Vector2> {
    let gaps: Vec<(Real, Real)> = (0..n)
        .map(|_| (src.uniform(0.2, 1.0), src.uniform(0.3, 1.5)))
        .collect();
    let total: Real = gaps.iter().map(|g| g.0).sum();
    let mut angle = 0.0;
    gaps.iter()
        .map(|&(gap, r)| {
            angle += gap / total * TAU;
            c + scale * r * Vector2::new(angle.cos(), angle.sin())
        })
        .collect()
}

fn polygon_vertices(src: &mut Source) -> Vec<Vector2> {
    match src.below(6) {
        // Random vertex lists, short and long.
        0 | 1 => {
            let n = src.count(12);
            (0..n.min(64)).map(|_| src.point2()).collect()
        }
        // A star, scaled and moved to extremes.
        2..=4 => {
            let (c, n, scale) = (src.point2(), 3 + src.index(12), src.scale());
            let mut v = star(src, c, n, scale);
            if src.chance(1, 4) {
                let i = src.index(v.len());
                v[i] = Vector2::new(src.float(), src.float());
            }
            v
        }
        // Degenerate: collinear, repeated, or a bow tie.
        _ => {
            let a = src.point2();
            let d = Vector2::new(src.coord(), src.coord());
            match src.below(3) {
                0 => vec![a, a + d, a + 2.0 * d],
                1 => vec![a, a, a + d, a + Vector2::new(d.y, -d.x)],
                _ => vec![
                    a,
                    a + d,
                    a + Vector2::new(d.x, 0.0),
                    a + Vector2::new(0.0, d.y),
                ],
            }
        }
    }
}

fn gen_polygon(src: &mut Source) -> Result<Polygon, ShapeError> {
    let v = polygon_vertices(src);
    request(|| Polygon::new(v))
}

const CUBE_FACES: [[u32; 4]; 6] = [
    [0, 4, 6, 2],
    [1, 3, 7, 5],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 2, 3, 1],
    [4, 5, 7, 6],
];

fn gen_mesh(src: &mut Source) -> Result<PolyMesh, ShapeError> {
    match src.below(8) {
        0 => {
            let (c, h) = (src.point3(), src.length());
            request(|| PolyMesh::cube(c, h))
        }
        1 => {
            let half = Vector::new(src.length(), src.length(), src.length());
            let c = src.point3();
            request(|| PolyMesh::cuboid(c, half))
        }
        2 => {
            let s = src.pick(&[0, 1, 2, 3, 4, 5, 6, 7, 8, 100, u32::MAX]);
            let (c, r) = (src.point3(), src.length());
            request(|| PolyMesh::icosphere(c, r, s))
        }
        3 => {
            let (c, a, b) = (src.point3(), src.length(), src.length());
            let (n, m) = (src.count(24), src.count(16));
            request(|| PolyMesh::torus(c, a.max(b), a.min(b), n, m))
        }
        // A cube's topology on random or scaled coordinates, maybe broken.
        4 | 5 => {
            let (c, scale) = (src.point3(), src.scale());
            let mut v: Vec<Vector> = (0..8)
                .map(|i| {
                    let s = |bit: u32| if i & bit != 0 { 1.0 } else { -1.0 };
                    c + scale * Vector::new(s(1), s(2), s(4))
                })
                .collect();
            if src.chance(1, 3) {
                let i = src.index(8);
                v[i] = src.point3();
            }
            let mut faces: Vec<Vec<u32>> = CUBE_FACES.iter().map(|f| f.to_vec()).collect();
            match src.below(6) {
                0 => {
                    faces.remove(src.index(6));
                }
                1 => {
                    let f = src.index(6);
                    faces[f].reverse();
                }
                2 => {
                    let f = faces[src.index(6)].clone();
                    faces.push(f);
                }
                3 => {
                    let f = src.index(6);
                    faces[f][src.index(4)] = src.below(12) as u32;
                }
                _ => {}
            }
            request(|| PolyMesh::new(v, faces))
        }
        // Random vertex and face lists.
        _ => {
            let nv = src.count(10).min(32);
            let v: Vec<Vector> = (0..nv).map(|_| src.point3()).collect();
            let nf = src.count(10).min(32);
            let faces = (0..nf)
                .map(|_| {
                    let k = src.count(5).min(8);
                    (0..k).map(|_| src.below(nv as u64 + 2) as u32).collect()
                })
                .collect();
            request(|| PolyMesh::new(v, faces))
        }
    }
}

/// A clamped knot vector for `count` control points of `degree`, uniform or random inside,
/// sometimes with extreme values.
fn knots(src: &mut Source, degree: usize, count: usize) -> Vec<Real> {
    let n = count + degree + 1;
    match src.below(8) {
        0 => (0..n).map(|_| src.float()).collect(),
        1 => {
            let mut k: Vec<Real> = (0..n).map(|_| src.coord()).collect();
            k.sort_by(Real::total_cmp);
            k
        }
        _ => {
            let inner = count.saturating_sub(degree + 1);
            let (a, b) = if src.chance(1, 6) {
                let a = src.float();
                (a, a + src.length().abs())
            } else {
                (0.0, 1.0)
            };
            let mut k = vec![a; degree + 1];
            let mut inside: Vec<Real> = (1..=inner)
                .map(|i| {
                    if src.chance(1, 8) {
                        a + (b - a) * src.unit()
                    } else {
                        a + (b - a) * i as Real / (inner + 1) as Real
                    }
                })
                .collect();
            inside.sort_by(Real::total_cmp);
            k.extend(inside);
            k.extend(std::iter::repeat_n(b, degree + 1));
            k
        }
    }
}

fn gen_nurbs_curve(src: &mut Source) -> Result<NurbsCurve, ShapeError> {
    match src.below(6) {
        0 | 1 => {
            let (c, r) = (src.point2(), src.length());
            request(|| NurbsCurve::circle(c, r))
        }
        // A closed quadratic around a star, random weights (sometimes extreme).
        2..=4 => {
            let (c, n, scale) = (src.point2(), 3 + src.index(8), src.scale());
            let mut pts = star(src, c, n, scale);
            pts.push(pts[0]);
            let m = pts.len();
            let mut w: Vec<Real> = (0..m).map(|_| src.weight()).collect();
            w[m - 1] = w[0];
            let degree = if src.chance(1, 6) {
                1 + src.index(4)
            } else {
                2
            };
            let k = knots(src, degree, m);
            request(|| NurbsCurve::new(degree, k, pts, w))
        }
        // Anything.
        _ => {
            let degree = src.count(4);
            let m = src.count(10).min(24);
            let pts = (0..m).map(|_| src.point2()).collect();
            let w = (0..m).map(|_| src.weight()).collect();
            let k = knots(src, degree.min(12), m);
            request(|| NurbsCurve::new(degree, k, pts, w))
        }
    }
}

fn gen_profile(src: &mut Source) -> Result<NurbsProfile, ShapeError> {
    match src.below(4) {
        0 => NurbsProfile::semicircle(src.length()),
        1 => NurbsProfile::egg(src.length(), src.length()),
        _ => {
            let degree = 1 + src.index(3);
            let m = degree + 1 + src.index(5);
            let scale = src.scale();
            let mut pts: Vec<Vector2> = (0..m)
                .map(|i| {
                    let t = i as Real / (m - 1) as Real;
                    scale * Vector2::new(src.uniform(0.1, 2.0), -1.0 + 2.0 * t)
                })
                .collect();
            pts[0].x = 0.0;
            pts[m - 1].x = 0.0;
            if src.chance(1, 5) {
                let i = src.index(m);
                pts[i] = src.point2();
            }
            let w = (0..m).map(|_| src.weight()).collect();
            let k = knots(src, degree, m);
            NurbsProfile::new(degree, k, pts, w)
        }
    }
}

fn gen_nurbs_surface(src: &mut Source) -> Result<NurbsSurface, ShapeError> {
    match src.below(8) {
        0 | 1 => {
            let (c, r) = (src.point3(), src.length());
            request(|| NurbsSurface::sphere(c, r))
        }
        2 => {
            let (c, r, e) = (src.point3(), src.length(), src.length());
            request(|| NurbsSurface::egg(c, r, e))
        }
        3 | 4 => {
            let p = gen_profile(src)?;
            let c = src.point3();
            request(|| NurbsSurface::revolve(&p, c))
        }
        // The sphere's patch with some weights, knots or points perturbed.
        5 | 6 => {
            let s = NurbsSurface::sphere(Vector::ZERO, 1.0).expect("the unit sphere");
            let p = &s.patches()[0];
            let (mut ku, mut kv) = (p.knots_u().to_vec(), p.knots_v().to_vec());
            let mut pts = p.control_points().to_vec();
            let mut w = p.weights().to_vec();
            let scale = src.scale();
            for q in &mut pts {
                *q *= scale;
            }
            for _ in 0..1 + src.index(3) {
                match src.below(4) {
                    0 => {
                        let i = src.index(w.len());
                        w[i] *= src.weight();
                    }
                    1 => {
                        let i = src.index(ku.len());
                        ku[i] = src.float();
                    }
                    2 => {
                        let i = src.index(kv.len());
                        kv[i] += src.coord();
                    }
                    _ => {
                        let i = src.index(pts.len());
                        pts[i] = src.point3();
                    }
                }
            }
            let patch = NurbsPatch::new(2, 2, ku, kv, p.counts(), pts, w)?;
            request(|| NurbsSurface::new(vec![patch]))
        }
        // Random patches.
        _ => {
            let np = 1 + src.index(2);
            let mut patches = Vec::new();
            for _ in 0..np {
                let (du, dv) = (src.count(3), src.count(3));
                let (nu, nv) = (src.count(5).min(8), src.count(5).min(8));
                let pts = (0..nu * nv).map(|_| src.point3()).collect();
                let w = (0..nu * nv).map(|_| src.weight()).collect();
                let ku = knots(src, du.min(12), nu);
                let kv = knots(src, dv.min(12), nv);
                patches.push(request(|| {
                    NurbsPatch::new(du, dv, ku, kv, [nu, nv], pts, w)
                })?);
            }
            request(|| NurbsSurface::new(patches))
        }
    }
}

/// Some shell of `dim`, or of a random dimension.
fn gen_shell(src: &mut Source, dim: Option<Dim>) -> Result<Shell, ShapeError> {
    let dim = dim.unwrap_or(if src.chance(1, 2) {
        Dim::Two
    } else {
        Dim::Three
    });
    Ok(match (dim, src.below(5)) {
        (Dim::Two, 0 | 1) => gen_circle(src)?.into(),
        (Dim::Two, 2 | 3) => gen_polygon(src)?.into(),
        (Dim::Two, _) => gen_nurbs_curve(src)?.into(),
        (Dim::Three, 0 | 1) => gen_sphere(src)?.into(),
        (Dim::Three, 2 | 3) => gen_mesh(src)?.into(),
        (Dim::Three, _) => warmed(gen_nurbs_surface(src)?).into(),
    })
}

/// A NURBS surface with the tessellation it keeps already built: that memory belongs to the
/// shape (its size was checked against the budget when it was made), so it is charged to a
/// request of its own rather than to whichever query first needs it.
fn warmed(s: NurbsSurface) -> NurbsSurface {
    request(|| s.contains(Vector::ZERO));
    s
}

/// A shell like `s` scaled by `f` about its box's centre (for nested, hollow solids).
fn nested(src: &mut Source, s: &Shell) -> Result<Shell, ShapeError> {
    let (lo, hi) = s.aabb();
    let c = 0.5 * (lo + hi);
    let r = 0.5 * (hi - lo).max_element();
    let f = match src.below(4) {
        0 => src.pick(&[1e-20, 1e-300, 1e-12, 0.999_999_999]),
        _ => src.uniform(0.2, 0.8),
    };
    Ok(match s {
        Shell::Circle(_) | Shell::Polygon(_) | Shell::NurbsCurve(_) => {
            request(|| Circle::new(c.truncate(), f * r))?.into()
        }
        Shell::Sphere(_) | Shell::Mesh(_) | Shell::NurbsSurface(_) => {
            if src.chance(1, 2) {
                request(|| Sphere::new(c, f * r))?.into()
            } else {
                warmed(request(|| NurbsSurface::sphere(c, f * r))?).into()
            }
        }
    })
}

/// Queries every shape answers, at points near and far.
fn probe(src: &mut Source, solid: &Solid) {
    let nurbs = solid
        .shells()
        .iter()
        .any(|s| matches!(s, Shell::NurbsSurface(_)));
    // A NURBS surface's first query builds its kept tessellation: only now and then.
    if nurbs && !src.chance(1, 6) {
        return;
    }
    let (lo, hi) = solid.aabb();
    for _ in 0..2 {
        let p = if src.chance(1, 4) {
            src.any_vector()
        } else {
            lo + (hi - lo) * Vector::new(src.unit(), src.unit(), src.unit())
        };
        let _ = solid.contains(p);
        let _ = solid.signed_distance(p);
    }
    let _ = (solid.measure(), solid.surface_measure());
}

/// A patch size for a solid: a fraction of its extent, or anything.
fn patch_size(src: &mut Source, solid: &Solid) -> Real {
    let (lo, hi) = solid.aabb();
    let e = (hi - lo).max_element();
    match src.below(12) {
        0 => src.float(),
        // Fine enough to meet the budget now and then.
        1 => e * 10f64.powf(src.uniform(-5.0, -2.5)),
        _ => e * 10f64.powf(src.uniform(-1.7, 0.5)),
    }
}

/// Cuts, samples and measures a solid.
fn exercise_solid(src: &mut Source, solid: &Solid) {
    probe(src, solid);
    let fill = if src.chance(1, 2) {
        FillMethod::ScanParity
    } else {
        FillMethod::SeedFill
    };
    let grid = match src.below(5) {
        0 | 1 => {
            let opts = RasterOptions {
                cells: src.cells(),
                fill,
            };
            let estimate = solid.estimate_raster_bytes(&opts);
            trace(&format!(
                "rasterize {opts:?} {:?}: estimate {estimate:?}",
                solid.aabb()
            ));
            request(|| solid.rasterize(&opts))
        }
        2 => {
            let (lo, hi) = solid.aabb();
            let l = if src.chance(1, 4) {
                src.float()
            } else {
                (hi - lo).max_element() / src.uniform(1.0, 40.0)
            };
            let estimate = solid.estimate_raster_bytes_with_cell_size(l, fill);
            trace(&format!(
                "rasterize l = {l} {fill:?} {:?}: estimate {estimate:?}",
                solid.aabb()
            ));
            request(|| solid.rasterize_with_cell_size(l, fill))
        }
        3 => {
            let cells = src.cells();
            request(|| solid.rasterize_sampled(cells))
        }
        _ => Err(ShapeError::InvalidField {
            field: "none",
            reason: String::new(),
        }),
    };
    if let Ok(g) = &grid {
        check_grid(g);
    }
    drop(grid);
    let size = patch_size(src, solid);
    let _ = solid.estimate_patch_bytes(size);
    if let Ok(patches) = request(|| solid.surface_patches(size)) {
        for p in patches.iter().take(4) {
            assert!(
                p.area >= 0.0 || p.area.is_nan(),
                "negative patch area {}",
                p.area
            );
        }
    }
}

/// Invariants of every grid the cutter returns.
fn check_grid(g: &CellGrid) {
    assert_eq!(
        g.states.len(),
        g.dims[0] * g.dims[1] * g.dims[2],
        "states match the dimensions"
    );
    assert!(g.cell_size > 0.0 && g.cell_size.is_finite());
    if g.dim == Dim::Two {
        assert_eq!(g.dims[2], 1);
    }
}

fn shape_target<S: Into<Shell> + Clone>(
    src: &mut Source,
    made: Result<S, ShapeError>,
    each: impl FnOnce(&mut Source, &S),
) -> Outcome {
    let r = outcome(&made);
    if let Ok(s) = made {
        each(src, &s);
        let solid = Solid::from_shell(s);
        exercise_solid(src, &solid);
    }
    r
}

/// `Circle::new`, its queries and patches, and the solid of it cut.
pub fn circle(src: &mut Source) -> Outcome {
    let made = gen_circle(src);
    shape_target(src, made, |src, c| {
        let p = src.point2();
        let _ = (c.contains(p), c.signed_distance(p), c.area(), c.perimeter());
        let l = src.length();
        let _ = request(|| c.surface_patches(l));
    })
}

/// `Sphere::new`, its queries and patches, and the solid of it cut.
pub fn sphere(src: &mut Source) -> Outcome {
    let made = gen_sphere(src);
    shape_target(src, made, |src, s| {
        let p = src.point3();
        let _ = (s.contains(p), s.signed_distance(p), s.volume(), s.area());
        let l = src.length();
        let _ = request(|| s.surface_patches(l));
    })
}

/// `Polygon::new` on random vertex lists, and the solid of it cut.
pub fn polygon(src: &mut Source) -> Outcome {
    let made = gen_polygon(src);
    shape_target(src, made, |src, p| {
        let q = src.point2();
        let _ = (p.contains(q), p.signed_distance(q), p.area(), p.perimeter());
        let l = src.length();
        let _ = request(|| p.surface_patches(l));
    })
}

/// `PolyMesh::new`, `cube`, `cuboid`, `icosphere`, `torus`, and the solid of it cut.
pub fn mesh(src: &mut Source) -> Outcome {
    let made = gen_mesh(src);
    shape_target(src, made, |src, m| {
        let q = src.point3();
        let _ = (m.contains(q), m.signed_distance(q), m.volume(), m.area());
        let _ = m.closest_point(q);
        let l = src.length();
        let _ = request(|| m.surface_patches(l));
    })
}

/// `NurbsCurve::new` and `circle`, with extreme weights and knots, and the solid of it cut.
pub fn nurbs_curve(src: &mut Source) -> Outcome {
    let made = gen_nurbs_curve(src);
    shape_target(src, made, |src, c| {
        let q = src.point2();
        let (a, b) = c.domain();
        let _ = (c.contains(q), c.signed_distance(q), c.area(), c.perimeter());
        let _ = c.point_and_derivative(a + (b - a) * src.unit());
        let _ = c.point(src.float());
        let l = src.length();
        let _ = request(|| c.surface_patches(l));
    })
}

/// `NurbsPatch::new`, `NurbsSurface::new`, `sphere`, `egg`, `revolve` (with
/// `NurbsProfile::new`, `semicircle`, `egg`), and the solid of it cut.
pub fn nurbs_surface(src: &mut Source) -> Outcome {
    let made = gen_nurbs_surface(src);
    shape_target(src, made, |src, s| {
        let q = src.point3();
        // The first query builds the kept tessellation (tens of ms): only now and then.
        if src.chance(1, 6) {
            let _ = request(|| (s.contains(q), s.signed_distance(q)));
        }
        let _ = (s.volume(), s.area());
        let p = &s.patches()[0];
        let _ = p.derivatives(src.float(), src.float());
        let l = src.length();
        let _ = request(|| s.surface_patches(l));
    })
}

/// `Solid::new` with two to four shells (nested copies, tiny ones, random ones, mixed
/// dimensions), and the solid cut.
pub fn solid(src: &mut Source) -> Outcome {
    let first = match gen_shell(src, None) {
        Ok(s) => s,
        Err(e) => return Err(variant(&e)),
    };
    let mut shells = vec![first.clone()];
    for _ in 0..1 + src.index(3) {
        let next = match src.below(4) {
            0 | 1 => nested(src, &first),
            2 => gen_shell(src, Some(first.dim())),
            _ => gen_shell(src, None),
        };
        match next {
            Ok(s) => shells.push(s),
            Err(e) => return Err(variant(&e)),
        }
    }
    let made = request(|| Solid::new(shells));
    let r = outcome(&made);
    if let Ok(s) = made {
        exercise_solid(src, &s);
    }
    r
}

// ---------------------------------------------------------------------------------------------
// Materials and bodies

fn gen_material_builder(src: &mut Source) -> MaterialBuilder {
    let mut b = Material::builder(if src.chance(1, 8) { "" } else { "m" });
    match src.below(8) {
        0 => {}
        1 => b = b.mass(src.float()).density(src.float()),
        2 | 3 => {
            b = b.mass(if src.chance(1, 4) {
                src.float()
            } else {
                src.length()
            })
        }
        _ => {
            let rho = if src.chance(1, 4) {
                src.float()
            } else {
                src.uniform(100.0, 10_000.0)
            };
            b = b.density(rho);
        }
    }
    if !src.chance(1, 16) {
        let y = if src.chance(1, 4) {
            src.float()
        } else {
            10f64.powf(src.uniform(4.0, 11.0))
        };
        b = b.young_modulus(y);
    }
    if src.chance(1, 3) {
        b = b.restitution(if src.chance(1, 3) {
            src.float()
        } else {
            src.unit()
        });
    }
    b = b.dent(match src.below(4) {
        0 => DentThreshold::Strain(if src.chance(1, 3) {
            src.float()
        } else {
            src.uniform(0.001, 0.1)
        }),
        1 => DentThreshold::YieldStress(if src.chance(1, 3) {
            src.float()
        } else {
            10f64.powf(src.uniform(3.0, 8.0))
        }),
        _ => DentThreshold::None,
    });
    b = b.fracture(match src.below(4) {
        0 => FractureThreshold::Strain(if src.chance(1, 3) {
            src.float()
        } else {
            src.uniform(0.001, 0.3)
        }),
        1 => FractureThreshold::Energy(if src.chance(1, 3) {
            src.float()
        } else {
            10f64.powf(src.uniform(-2.0, 3.0))
        }),
        _ => FractureThreshold::None,
    });
    if src.chance(1, 4) {
        b = b.color([src.below(256) as u8, 0, 255]);
    }
    b
}

fn gen_dim(src: &mut Source) -> Dim {
    if src.chance(1, 2) {
        Dim::Two
    } else {
        Dim::Three
    }
}

fn gen_stencil(src: &mut Source) -> Stencil {
    src.pick(&[Stencil::Axis, Stencil::FaceDiagonal, Stencil::BodyDiagonal])
}

/// `Material::builder` chains (`mass`, `density`, `young_modulus`, `restitution`, `dent`,
/// `fracture`, `color`) and what a material computes.
pub fn material(src: &mut Source) -> Outcome {
    let made = gen_material_builder(src).build();
    let r = outcome(&made);
    if let Ok(m) = made {
        let (stencil, dim, l) = (gen_stencil(src), gen_dim(src), src.length());
        let _ = m.dent_strain();
        let _ = m.fracture_strain(stencil, dim, l);
        let _ = m.check_thresholds(stencil, dim, l);
        let _ = m.particle_mass(src.count(1000), src.length());
        let _ = MaterialBuilder::from(m).build();
    }
    r
}

fn fallback_material() -> Material {
    Material::builder("rubber")
        .density(1100.0)
        .young_modulus(1e7)
        .build()
        .expect("a valid material")
}

fn gen_options(src: &mut Source) -> LatticeOptions {
    let mode = if src.chance(1, 2) {
        Mode::Classic
    } else {
        Mode::Modern
    };
    if src.chance(1, 2) {
        LatticeOptions::for_mode(mode)
    } else {
        LatticeOptions {
            stencil: gen_stencil(src),
            surface_correction: src.chance(1, 2),
            mode,
        }
    }
}

fn gen_grid(src: &mut Source) -> CellGrid {
    let dim = gen_dim(src);
    let mut dims = [1 + src.index(10), 1 + src.index(10), 1 + src.index(10)];
    if src.chance(1, 10) {
        dims[src.index(3)] = src.pick(&[0, 64, 200]);
    }
    if dim == Dim::Two {
        dims[2] = 1;
    }
    let origin = if src.chance(1, 6) {
        src.any_vector()
    } else {
        src.point3()
    };
    let l = if src.chance(1, 6) {
        src.float()
    } else {
        src.uniform(1e-3, 0.1)
    };
    let count: usize = dims.iter().product();
    let fill = src.unit();
    let mut states: Vec<CellState> = (0..count.min(1 << 20))
        .map(|_| {
            if src.unit() < fill {
                if src.chance(1, 2) {
                    CellState::Interior
                } else {
                    CellState::Peripheral
                }
            } else {
                CellState::Undefined
            }
        })
        .collect();
    if src.chance(1, 16) {
        states.pop();
    }
    if src.chance(1, 16) {
        dims[2] = 2;
    }
    CellGrid {
        dim,
        origin,
        cell_size: l,
        dims,
        states,
    }
}

fn gen_patches(src: &mut Source, body: &Body) -> Vec<SurfacePatch> {
    let n = src.count(8).min(64);
    let p = &body.particles.position;
    (0..n)
        .map(|_| {
            let near = p[src.index(p.len())];
            let normal = if src.chance(1, 5) {
                src.any_vector()
            } else {
                Vector::new(src.coord(), src.coord(), src.coord()).normalize_or_zero()
            };
            SurfacePatch {
                centroid: if src.chance(1, 5) {
                    src.any_vector()
                } else {
                    near + body.cell_size * Vector::new(src.unit(), src.unit(), src.unit())
                },
                normal,
                area: if src.chance(1, 5) {
                    src.float()
                } else {
                    src.unit() * body.cell_size
                },
            }
        })
        .collect()
}

/// What a body answers and how it can be edited.
fn exercise_body(src: &mut Source, body: &mut Body) {
    let _ = (
        body.total_mass(),
        body.centre_of_mass(),
        body.momentum(),
        body.angular_momentum(),
        body.kinetic_energy(),
        body.inertia_tensor(),
    );
    let p = src.index(body.particle_count());
    let _ = body.reference_position(p);
    let _ = body.set_velocity(src.any_vector(), src.any_vector());
    let patches = gen_patches(src, body);
    let _ = body.embed_surface(&patches);
    let _ = body.boundary_planes();
    let _ = body.peripheral_indices();
    let remove: Vec<u32> = (0..src.count(4).min(16))
        .map(|_| src.below(body.spring_count() as u64 + 3) as u32)
        .collect();
    let _ = body.remove_springs(&remove);
    let _ = body.reclassify_exposed();
}

/// `Body::from_grid` on random grids (dimensions, states, origin, cell size, lying
/// dimensions), random materials and lattice options, and the body edited.
pub fn body_grid(src: &mut Source) -> Outcome {
    let grid = gen_grid(src);
    let material = gen_material_builder(src)
        .build()
        .unwrap_or_else(|_| fallback_material());
    let options = gen_options(src);
    let _ = Body::estimate(&grid, &options);
    let made = request(|| Body::from_grid(&grid, &material, &options));
    let r = outcome(&made);
    if let Ok(mut b) = made {
        exercise_body(src, &mut b);
    }
    r
}

fn gen_solid(src: &mut Source) -> Solid {
    match gen_shell(src, None) {
        Ok(s) => Solid::from_shell(s),
        Err(_) => Solid::from_shell(Sphere::new(Vector::ZERO, 0.05).expect("a valid sphere")),
    }
}

/// `Body::builder(..).build(mode)`: random solids, materials, resolutions (cells or a cell
/// size), fills, motions, stencils and modes.
///
/// Until `Body::from_grid` calls [`Body::check_grid`] itself (a one-line change in
/// acme-core's body.rs), the target makes that check first, as `from_grid` will: without it a
/// body of many cells allocates unchecked.
pub fn body_builder(src: &mut Source) -> Outcome {
    let solid = gen_solid(src);
    let material = gen_material_builder(src)
        .build()
        .unwrap_or_else(|_| fallback_material());
    let mut b = Body::builder(&solid, &material);
    let cells = if src.chance(1, 8) {
        src.cells()
    } else {
        1 + src.index(16)
    };
    let fill = if src.chance(1, 2) {
        FillMethod::ScanParity
    } else {
        FillMethod::SeedFill
    };
    let cell_size = if src.chance(1, 3) {
        let (lo, hi) = solid.aabb();
        Some(if src.chance(1, 4) {
            src.float()
        } else {
            (hi - lo).max_element() / src.uniform(1.0, 16.0)
        })
    } else {
        None
    };
    b = match cell_size {
        Some(l) => b.cell_size(l),
        None => b.cells(cells),
    };
    b = b.fill(fill);
    if src.chance(1, 2) {
        b = b.velocity(src.any_vector());
    }
    if src.chance(1, 3) {
        b = b.spin(src.any_vector());
    }
    if src.chance(1, 4) {
        b = b.stencil(gen_stencil(src));
    }
    if src.chance(1, 4) {
        b = b.surface_correction(src.chance(1, 2));
    }
    if src.chance(1, 4) {
        b = b.name("n");
    }
    let mode = if src.chance(1, 2) {
        Mode::Classic
    } else {
        Mode::Modern
    };
    // The check `from_grid` is to make before it allocates (see above).
    let grid = match cell_size {
        Some(l) => request(|| solid.rasterize_with_cell_size(l, fill)),
        None => request(|| solid.rasterize(&RasterOptions { cells, fill })),
    };
    if let Ok(grid) = &grid
        && let Err(e) = Body::check_grid(grid, &material, &b.lattice_options(mode))
    {
        return Err(variant(&e));
    }
    drop(grid);
    // Rasterise, build, cut the patches, bind them: four budgeted steps kept together.
    let made: Result<Body, CoreError> = request_stages(4, || b.build(mode));
    let r = outcome(&made);
    if let Ok(mut body) = made {
        exercise_body(src, &mut body);
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variant_names_reach_through_the_shape_error() {
        let e = CoreError::Shape(ShapeError::InvalidField {
            field: "x",
            reason: String::new(),
        });
        assert_eq!(variant(&e), "Shape::InvalidField");
        assert_eq!(variant(&CoreError::MassAndDensity), "MassAndDensity");
    }
}
