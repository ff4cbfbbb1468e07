//! Proptest strategies for shapes and solids (feature `proptest-support`), with small bounded
//! ranges so that property tests stay fast; shared with the other crates' tests.

use std::f64::consts::TAU;

use ::proptest::prelude::*;

use crate::{
    Circle, FillMethod, NurbsCurve, NurbsSurface, PolyMesh, Polygon, RasterOptions, Real, Shell,
    Solid, Sphere, Vector, Vector2,
};

fn coord() -> impl Strategy<Value = Real> {
    -2.0..2.0f64
}

/// A point in [−2, 2)².
pub fn point2() -> impl Strategy<Value = Vector2> {
    (coord(), coord()).prop_map(|(x, y)| Vector2::new(x, y))
}

/// A point in [−2, 2)³.
pub fn point3() -> impl Strategy<Value = Vector> {
    (coord(), coord(), coord()).prop_map(|(x, y, z)| Vector::new(x, y, z))
}

/// A circle of radius 0.2 to 2.
pub fn circle() -> impl Strategy<Value = Circle> {
    (point2(), 0.2..2.0f64).prop_map(|(c, r)| Circle::new(c, r).expect("valid by construction"))
}

/// A sphere of radius 0.2 to 2.
pub fn sphere() -> impl Strategy<Value = Sphere> {
    (point3(), 0.2..2.0f64).prop_map(|(c, r)| Sphere::new(c, r).expect("valid by construction"))
}

/// A star-shaped (so simple, often concave) polygon of 3 to 11 vertices about a centre.
pub fn polygon() -> impl Strategy<Value = Polygon> {
    (
        point2(),
        prop::collection::vec((0.2..1.0f64, 0.3..1.5f64), 3..12),
    )
        .prop_map(|(c, spokes)| {
            let total: Real = spokes.iter().map(|s| s.0).sum();
            let mut angle = 0.0;
            let v = spokes
                .iter()
                .map(|&(gap, r)| {
                    angle += gap / total * TAU;
                    c + r * Vector2::new(angle.cos(), angle.sin())
                })
                .collect();
            Polygon::new(v).expect("star-shaped polygons are simple")
        })
}

/// A cube, an icosphere (1 or 2 subdivisions) or a torus mesh.
pub fn mesh() -> impl Strategy<Value = PolyMesh> {
    prop_oneof![
        (point3(), 0.2..1.5f64).prop_map(|(c, h)| PolyMesh::cube(c, h).expect("valid")),
        (point3(), 0.2..1.5f64, 1..3u32)
            .prop_map(|(c, r, s)| PolyMesh::icosphere(c, r, s).expect("valid")),
        (point3(), 0.6..1.5f64, 0.1..0.5f64, 6..16usize, 4..10usize)
            .prop_map(|(c, big, small, n, m)| PolyMesh::torus(c, big, small, n, m).expect("valid")),
    ]
}

/// A NURBS circle, or a closed quadratic B-spline with random weights around a star-shaped
/// control polygon (the few that cross themselves are skipped).
pub fn nurbs_curve() -> impl Strategy<Value = NurbsCurve> {
    prop_oneof![
        (point2(), 0.2..2.0f64).prop_map(|(c, r)| NurbsCurve::circle(c, r).expect("valid")),
        (polygon(), prop::collection::vec(0.5..2.0f64, 12)).prop_filter_map(
            "simple curve",
            |(p, w)| {
                let mut pts = p.vertices().to_vec();
                pts.push(pts[0]);
                let n = pts.len();
                let inner = n - 3; // interior knots of a clamped degree-2 vector
                let mut knots = vec![0.0; 3];
                knots.extend((1..=inner).map(|i| i as Real / (inner + 1) as Real));
                knots.extend([1.0; 3]);
                let mut weights = w[..n].to_vec();
                weights[n - 1] = weights[0];
                NurbsCurve::new(2, knots, pts, weights).ok()
            }
        ),
    ]
}

/// A NURBS sphere or egg.
pub fn nurbs_surface() -> impl Strategy<Value = NurbsSurface> {
    prop_oneof![
        (point3(), 0.2..2.0f64).prop_map(|(c, r)| NurbsSurface::sphere(c, r).expect("valid")),
        (point3(), 0.2..1.5f64, 0.6..1.8f64)
            .prop_map(|(c, r, e)| NurbsSurface::egg(c, r, e).expect("valid")),
    ]
}

/// Any planar shell.
pub fn shell_2d() -> impl Strategy<Value = Shell> {
    prop_oneof![
        circle().prop_map(Shell::from),
        polygon().prop_map(Shell::from),
        nurbs_curve().prop_map(Shell::from),
    ]
}

/// Any spatial shell.
pub fn shell_3d() -> impl Strategy<Value = Shell> {
    prop_oneof![
        sphere().prop_map(Shell::from),
        mesh().prop_map(Shell::from),
        nurbs_surface().prop_map(Shell::from),
    ]
}

/// A hollow body: a circle, sphere, NURBS sphere or egg with a concentric one of 0.3 to 0.8
/// times its size inside.
fn hollow() -> impl Strategy<Value = Solid> {
    (0..4usize, point3(), 0.4..2.0f64, 0.3..0.8f64).prop_map(|(kind, c, r, f)| {
        let shells: Vec<Shell> = match kind {
            0 => {
                let c = c.truncate();
                vec![
                    Circle::new(c, r).expect("valid").into(),
                    Circle::new(c, f * r).expect("valid").into(),
                ]
            }
            1 => vec![
                Sphere::new(c, r).expect("valid").into(),
                Sphere::new(c, f * r).expect("valid").into(),
            ],
            2 => vec![
                NurbsSurface::sphere(c, r).expect("valid").into(),
                NurbsSurface::sphere(c, f * r).expect("valid").into(),
            ],
            _ => vec![
                NurbsSurface::egg(c, r, 1.3).expect("valid").into(),
                NurbsSurface::egg(c, f * r, 1.3).expect("valid").into(),
            ],
        };
        Solid::new(shells).expect("nested shells")
    })
}

/// A planar solid: one shell.
pub fn solid_2d() -> impl Strategy<Value = Solid> {
    shell_2d().prop_map(Solid::from_shell)
}

/// A spatial solid: one shell.
pub fn solid_3d() -> impl Strategy<Value = Solid> {
    shell_3d().prop_map(Solid::from_shell)
}

/// Any solid: one shell of any kind, or a hollow body.
pub fn solid() -> impl Strategy<Value = Solid> {
    prop_oneof![solid_2d(), solid_3d(), hollow()]
}

/// 6 to 24 cells across, either fill method.
pub fn raster_options() -> impl Strategy<Value = RasterOptions> {
    (
        6..=24usize,
        prop_oneof![Just(FillMethod::ScanParity), Just(FillMethod::SeedFill)],
    )
        .prop_map(|(cells, fill)| RasterOptions { cells, fill })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CellGrid, CellState, Dim};

    fn config() -> ProptestConfig {
        ProptestConfig {
            cases: 24,
            ..ProptestConfig::default()
        }
    }

    /// Flood from every empty border cell through non-peripheral cells (4- or 6-connected).
    fn reaches_interior_from_outside(g: &CellGrid) -> bool {
        let [nx, ny, nz] = g.dims;
        let axes = g.dim.count();
        let mut seen = vec![false; g.len()];
        let mut stack = Vec::new();
        for (n, seen) in seen.iter_mut().enumerate() {
            let c = g.coords(n);
            let border = (0..axes).any(|a| c[a] == 0 || c[a] + 1 == g.dims[a]);
            if border && g.states[n] != CellState::Peripheral {
                *seen = true;
                stack.push(n);
            }
        }
        let strides = [1, nx, nx * ny];
        let dims = [nx, ny, nz];
        while let Some(n) = stack.pop() {
            if g.states[n] == CellState::Interior {
                return true;
            }
            let c = g.coords(n);
            for a in 0..axes {
                for (ok, m) in [
                    (c[a] > 0, n.wrapping_sub(strides[a])),
                    (c[a] + 1 < dims[a], n + strides[a]),
                ] {
                    if ok && !seen[m] && g.states[m] != CellState::Peripheral {
                        seen[m] = true;
                        stack.push(m);
                    }
                }
            }
        }
        false
    }

    proptest! {
        #![proptest_config(config())]

        #[test]
        fn the_shell_is_closed(solid in solid(), opts in raster_options()) {
            let g = solid.rasterize(&opts).unwrap();
            prop_assert!(!reaches_interior_from_outside(&g));
        }

        #[test]
        fn no_filled_cell_centre_lies_outside_the_box(solid in solid(), opts in raster_options()) {
            let g = solid.rasterize(&opts).unwrap();
            let (lo, hi) = solid.aabb();
            let slack = 1e-12 * (hi - lo).max_element();
            for n in 0..g.len() {
                if g.states[n].is_filled() {
                    let [i, j, k] = g.coords(n);
                    let c = g.cell_centre(i, j, k);
                    prop_assert!(c.cmpge(lo - slack).all() && c.cmple(hi + slack).all(), "{c} outside {lo} {hi}");
                }
            }
        }

        #[test]
        fn both_fill_methods_agree(solid in solid(), cells in 6..=24usize) {
            let a = solid.rasterize(&RasterOptions { cells, fill: FillMethod::ScanParity }).unwrap();
            let b = solid.rasterize(&RasterOptions { cells, fill: FillMethod::SeedFill }).unwrap();
            prop_assert_eq!(a, b);
        }

        #[test]
        fn counts_are_stable_under_sub_cell_translation(
            shell in prop_oneof![circle().prop_map(Shell::from), sphere().prop_map(Shell::from), polygon().prop_map(Shell::from), mesh().prop_map(Shell::from)],
            cells in 8..=24usize,
            shift in (0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64),
        ) {
            let solid = Solid::from_shell(shell.clone());
            let g = solid.rasterize(&RasterOptions::with_cells(cells)).unwrap();
            let l = g.cell_size;
            let mut d = Vector::new(shift.0, shift.1, shift.2) * l;
            if solid.dim() == Dim::Two {
                d.z = 0.0;
            }
            let moved = Solid::from_shell(translated(&shell, d));
            let h = moved.rasterize(&RasterOptions::with_cells(cells)).unwrap();
            // One cell layer over the surface: perimeter / l cells in 2D, area / l² in 3D.
            let layer = match solid.dim() {
                Dim::Two => solid.surface_measure() / l,
                Dim::Three => solid.surface_measure() / (l * l),
            };
            let diff = (g.filled_count() as Real - h.filled_count() as Real).abs();
            prop_assert!(diff <= layer, "{} vs {} (layer {layer})", g.filled_count(), h.filled_count());
        }

    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

        #[test]
        fn sphere_nurbs_sphere_and_fine_mesh_give_nearly_the_same_cells(c in point3(), r in 0.3..2.0f64) {
            let opts = RasterOptions::with_cells(30);
            let exact = Solid::from_shell(Sphere::new(c, r).unwrap()).rasterize(&opts).unwrap();
            let nurbs = Solid::from_shell(NurbsSurface::sphere(c, r).unwrap()).rasterize(&opts).unwrap();
            let mesh = Solid::from_shell(PolyMesh::icosphere(c, r, 4).unwrap()).rasterize(&opts).unwrap();
            // Reference: 97 % of the union in common (the 5120-triangle mesh lies up to 0.05 % of r
            // inside the sphere, a few hundredths of a cell at 30 cells across).
            let a = agreement(&exact, &nurbs);
            prop_assert!(a >= 0.97, "sphere vs NURBS sphere: {a}");
            let b = agreement(&exact, &mesh);
            prop_assert!(b >= 0.97, "sphere vs icosphere: {b}");
        }
    }

    /// Intersection over union of the filled cells, matching cells by their centres.
    fn agreement(a: &CellGrid, b: &CellGrid) -> Real {
        let filled_at = |g: &CellGrid, p: Vector| {
            let q = (p - g.origin) / g.cell_size;
            let idx = [q.x.floor(), q.y.floor(), q.z.floor()];
            if (0..3).any(|k| idx[k] < 0.0 || idx[k] as usize >= g.dims[k]) {
                return false;
            }
            g.state(idx[0] as usize, idx[1] as usize, idx[2] as usize)
                .is_filled()
        };
        let mut both = 0usize;
        for n in 0..a.len() {
            if a.states[n].is_filled() {
                let [i, j, k] = a.coords(n);
                both += usize::from(filled_at(b, a.cell_centre(i, j, k)));
            }
        }
        let union = a.filled_count() + b.filled_count() - both;
        both as Real / union as Real
    }

    fn translated(s: &Shell, d: Vector) -> Shell {
        match s {
            Shell::Circle(c) => Circle::new(c.centre() + d.truncate(), c.radius())
                .unwrap()
                .into(),
            Shell::Sphere(c) => Sphere::new(c.centre() + d, c.radius()).unwrap().into(),
            Shell::Polygon(p) => {
                Polygon::new(p.vertices().iter().map(|&v| v + d.truncate()).collect())
                    .unwrap()
                    .into()
            }
            Shell::Mesh(m) => PolyMesh::new(
                m.vertices().iter().map(|&v| v + d).collect(),
                m.triangles().iter().map(|t| t.to_vec()).collect(),
            )
            .unwrap()
            .into(),
            _ => unreachable!("only analytic and mesh shells are translated here"),
        }
    }
}
