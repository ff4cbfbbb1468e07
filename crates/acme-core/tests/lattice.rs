//! acme-core's integration tests: elastic constants of the lattices (VALIDATION.md §2), masses
//! and motion, the spring table, the embedded surface, the scene's handles, and bad input. The
//! finite-block and cantilever measurements (VALIDATION.md §7A) are tested with them in
//! acme-validate (`tests/validate/statics.rs`).

use acme_core::statics::{
    CgOptions, LoadCase, Prescribed, block_grid, particle_stress, solve, stiffness_product,
    strain_energy,
};
use acme_core::*;
use acme_shape::{CellGrid, CellState};
use glam::{DMat3, DQuat};
use proptest::prelude::*;

const Y: Real = 1e7;

fn material() -> Material {
    Material::builder("rubber")
        .density(1100.0)
        .young_modulus(Y)
        .build()
        .unwrap()
}

fn options(stencil: Stencil, surface_correction: bool) -> LatticeOptions {
    LatticeOptions {
        stencil,
        surface_correction,
        mode: Mode::Modern,
    }
}

fn block(dim: Dim, cells: [usize; 3], stencil: Stencil, corrected: bool) -> Body {
    let grid = block_grid(dim, cells, 0.01);
    Body::from_grid(&grid, &material(), &options(stencil, corrected)).unwrap()
}

/// Cells whose centres lie within `radius` cells of the grid centre; peripheral when an axis
/// neighbour is outside.
fn sphere_grid(cells: usize, l: Real) -> CellGrid {
    let mut g = CellGrid::new(Dim::Three, Vector::ZERO, l, [cells; 3]);
    let c = Vector::splat(cells as Real * l / 2.0);
    let r = cells as Real * l / 2.0;
    let inside = |i: i64, j: i64, k: i64| {
        let n = cells as i64;
        (0..n).contains(&i)
            && (0..n).contains(&j)
            && (0..n).contains(&k)
            && (g.cell_centre(i as usize, j as usize, k as usize) - c).length() <= r
    };
    let mut states = vec![CellState::Undefined; g.len()];
    for (n, state) in states.iter_mut().enumerate() {
        let [i, j, k] = g.coords(n).map(|v| v as i64);
        if inside(i, j, k) {
            let exposed = [
                (1, 0, 0),
                (-1, 0, 0),
                (0, 1, 0),
                (0, -1, 0),
                (0, 0, 1),
                (0, 0, -1),
            ]
            .iter()
            .any(|&(a, b, d)| !inside(i + a, j + b, k + d));
            *state = if exposed {
                CellState::Peripheral
            } else {
                CellState::Interior
            };
        }
    }
    g.states = states;
    g
}

/// A UV tiling of the sphere of `radius` about `centre`: exact band areas
/// R²(cos θ1 − cos θ2)Δφ, centroid and normal at the cell's mid direction.
fn sphere_patches(centre: Vector, radius: Real, bands: usize, sectors: usize) -> Vec<SurfacePatch> {
    let mut out = Vec::new();
    let pi = std::f64::consts::PI;
    for b in 0..bands {
        let (t1, t2) = (
            pi * b as Real / bands as Real,
            pi * (b + 1) as Real / bands as Real,
        );
        for s in 0..sectors {
            let dphi = 2.0 * pi / sectors as Real;
            let (tm, pm) = (0.5 * (t1 + t2), dphi * (s as Real + 0.5));
            let n = Vector::new(tm.sin() * pm.cos(), tm.sin() * pm.sin(), tm.cos());
            out.push(SurfacePatch {
                centroid: centre + radius * n,
                normal: n,
                area: radius * radius * (t1.cos() - t2.cos()) * dphi,
            });
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Elastic constants under homogeneous strain.

/// A symmetric strain with all six components non-zero (2D: the in-plane ones).
fn strain(dim: Dim) -> DMat3 {
    let e = DMat3::from_cols(
        Vector::new(1.0e-3, 2.0e-4, -3.0e-4),
        Vector::new(2.0e-4, -5.0e-4, 1.0e-4),
        Vector::new(-3.0e-4, 1.0e-4, 7.0e-4),
    );
    match dim {
        Dim::Three => e,
        Dim::Two => DMat3::from_cols(
            Vector::new(e.x_axis.x, e.x_axis.y, 0.0),
            Vector::new(e.y_axis.x, e.y_axis.y, 0.0),
            Vector::ZERO,
        ),
    }
}

/// Cubic-symmetry stress from (C11, C12, C44): σ_ii = C11 ε_ii + C12 Σ_{j≠i} ε_jj,
/// σ_ij = 2 C44 ε_ij.
fn cubic_stress(dim: Dim, c: (Real, Real, Real), e: DMat3) -> DMat3 {
    let (c11, c12, c44) = c;
    let d = dim.count();
    let mut s = DMat3::ZERO;
    for i in 0..d {
        for j in 0..d {
            let v = if i == j {
                let others: Real = (0..d).filter(|&k| k != i).map(|k| e.col(k)[k]).sum();
                c11 * e.col(i)[i] + c12 * others
            } else {
                2.0 * c44 * e.col(j)[i]
            };
            let mut col = s.col(j);
            col[i] = v;
            *s.col_mut(j) = col;
        }
    }
    s
}

/// The closed forms of VALIDATION.md §2 written out for Y (l cancels).
fn table_constants(stencil: Stencil, dim: Dim) -> (Real, Real, Real) {
    match (stencil, dim) {
        (Stencil::Axis, _) => (Y, 0.0, 0.0),
        // 6 + 12, k = 2Yl/5: C11 = 3k/l, C12 = C44 = k/l.
        (Stencil::FaceDiagonal, Dim::Three) => (1.2 * Y, 0.4 * Y, 0.4 * Y),
        // 4 + 4, k1 = 3Yl/4, k2 = 3Yl/8: C11 = (k1 + k2)/l, C12 = C66 = k2/l.
        (Stencil::FaceDiagonal, Dim::Two) => (1.125 * Y, 0.375 * Y, 0.375 * Y),
        // 6 + 12 + 8, k1 = 8/15, k2 = 4/15, k3 = 1/10 (Yl): C11 = k1 + 2k2 + 4k3/3 = 18/15.
        (Stencil::BodyDiagonal, _) => (1.2 * Y, 0.4 * Y, 0.4 * Y),
    }
}

fn max_abs(m: DMat3) -> Real {
    m.to_cols_array().iter().fold(0.0, |a, v| a.max(v.abs()))
}

const STENCILS: [(Stencil, Dim); 5] = [
    (Stencil::Axis, Dim::Two),
    (Stencil::FaceDiagonal, Dim::Two),
    (Stencil::Axis, Dim::Three),
    (Stencil::FaceDiagonal, Dim::Three),
    (Stencil::BodyDiagonal, Dim::Three),
];

#[test]
fn periodic_block_stress_matches_closed_forms() {
    // A periodic 3³ (3² in 2D) lattice: every site has its full stencil, springs wrap around,
    // and an affine strain stretches each spring by ε r. σ = (1/V) Σ_springs f ⊗ r.
    let l = 0.01;
    for (stencil, dim) in STENCILS {
        let n = 3usize;
        let sites = match dim {
            Dim::Two => n * n,
            Dim::Three => n * n * n,
        };
        let k = stencil.spring_constants(dim, Y, l).unwrap();
        let e = strain(dim);
        let mut sigma = DMat3::ZERO;
        for _site in 0..sites {
            for &o in stencil.forward_offsets(dim).unwrap() {
                let r = l * Vector::new(o[0] as Real, o[1] as Real, o[2] as Real);
                let dir = r.normalize();
                let f = k.for_offset(o) * dir.dot(e * r) * dir;
                sigma += DMat3::from_cols(f * r.x, f * r.y, f * r.z);
            }
        }
        sigma *= 1.0 / (sites as Real * l * l * l);
        let want = cubic_stress(dim, table_constants(stencil, dim), e);
        let err = max_abs(sigma - want) / max_abs(want);
        assert!(
            err < 1e-9,
            "{stencil:?} {dim:?}: {sigma} vs {want} ({err:e})"
        );
        // The library's closed forms agree with the table.
        let c = stencil.effective_constants(dim, Y, l).unwrap();
        let t = table_constants(stencil, dim);
        for (a, b) in [(c.0, t.0), (c.1, t.1), (c.2, t.2)] {
            assert!(
                (a - b).abs() <= 1e-9 * Y,
                "{stencil:?} {dim:?}: {c:?} vs {t:?}"
            );
        }
    }
}

#[test]
fn interior_particle_of_a_built_body_has_the_lattice_stress() {
    // The builder's springs and constants: an affine strain on a 5³ block, stress at the centre
    // particle (complete neighbourhood, no correction factors there) = C : ε to 1e-9.
    for (stencil, dim) in STENCILS {
        for corrected in [false, true] {
            let cells = match dim {
                Dim::Two => [5, 5, 1],
                Dim::Three => [5, 5, 5],
            };
            let b = block(dim, cells, stencil, corrected);
            let e = strain(dim);
            let u: Vec<Vector> = (0..b.particle_count())
                .map(|p| e * b.reference_position(p))
                .collect();
            let centre = b
                .particles
                .site
                .iter()
                .position(|s| s[0] == 2 && s[1] == 2 && (dim == Dim::Two || s[2] == 2))
                .unwrap();
            let sigma = particle_stress(&b, &u, centre as u32).unwrap();
            let want = cubic_stress(dim, table_constants(stencil, dim), e);
            let err = max_abs(sigma - want) / max_abs(want);
            assert!(
                err < 1e-9,
                "{stencil:?} {dim:?} corrected={corrected}: {err:e}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Shear: the axis-only mechanism.

#[test]
fn axis_stencil_shears_at_no_cost_face_diagonals_resist() {
    let n = 6;
    let gamma = 1e-3;
    for dim in [Dim::Two, Dim::Three] {
        let cells = match dim {
            Dim::Two => [n, n, 1],
            Dim::Three => [n, n, n],
        };
        // Simple shear u = γ·y·x̂.
        let shear = |b: &Body| -> Vec<Vector> {
            (0..b.particle_count())
                .map(|p| Vector::new(gamma * b.reference_position(p).y, 0.0, 0.0))
                .collect()
        };
        let axis = block(dim, cells, Stencil::Axis, false);
        let u = shear(&axis);
        let mut f = vec![Vector::ZERO; axis.particle_count()];
        stiffness_product(&axis, &u, &mut f).unwrap();
        let k = Y * axis.cell_size;
        let worst = f.iter().fold(0.0f64, |a, v| a.max(v.abs().max_element()));
        assert!(
            worst <= 1e-12 * k * gamma * axis.cell_size,
            "{dim:?}: {worst}"
        );
        assert!(strain_energy(&axis, &u).unwrap() <= 1e-20);

        // 6 + 12 (4 + 4): the energy of the same field is below the periodic lattice's
        // ½·C44·γ²·V (fewer springs at the faces) and above it by at most ~3/n.
        let diag = block(dim, cells, Stencil::FaceDiagonal, false);
        let (_, _, c44) = Stencil::FaceDiagonal
            .effective_constants(dim, Y, diag.cell_size)
            .unwrap();
        let l = diag.cell_size;
        let volume = diag.particle_count() as Real * l * l * l;
        let ratio =
            strain_energy(&diag, &shear(&diag)).unwrap() / (0.5 * c44 * gamma * gamma * volume);
        assert!(
            ratio <= 1.0 + 1e-12 && ratio >= 1.0 - 3.0 / n as Real,
            "{dim:?}: {ratio}"
        );
    }
}

#[test]
fn axis_stencil_block_cannot_hold_a_shear_load() {
    // Clamp the bottom plane and push the top plane sideways: the 6-stencil has no static
    // solution (the documented mechanism); 6 + 12 has one.
    let load = |b: &Body| {
        let mut case = LoadCase::default();
        let top = b.particles.site.iter().map(|s| s[1]).max().unwrap();
        for (p, s) in b.particles.site.iter().enumerate() {
            if s[1] == 0 {
                for axis in 0..3 {
                    case.prescribed.push(Prescribed {
                        particle: p as u32,
                        axis,
                        displacement: 0.0,
                    });
                }
            } else if s[1] == top {
                case.loads.push((p as u32, Vector::new(1.0, 0.0, 0.0)));
            }
        }
        solve(
            b,
            &case,
            &CgOptions {
                max_iterations: 2000,
                ..CgOptions::default()
            },
        )
    };
    let axis = block(Dim::Three, [5, 5, 5], Stencil::Axis, false);
    assert!(matches!(
        load(&axis),
        Err(CoreError::Mechanism { .. } | CoreError::NotConverged { .. })
    ));
    assert!(load(&block(Dim::Three, [5, 5, 5], Stencil::FaceDiagonal, false)).is_ok());
}

// ---------------------------------------------------------------------------------------------
// Masses, momentum, spin.

#[test]
fn masses_sum_to_the_object() {
    let grid = sphere_grid(12, 0.01);
    let by_mass = Material::builder("m")
        .mass(2.5)
        .young_modulus(Y)
        .build()
        .unwrap();
    let b = Body::from_grid(&grid, &by_mass, &LatticeOptions::modern()).unwrap();
    assert!((b.total_mass() - 2.5).abs() < 1e-12);
    let b = Body::from_grid(&grid, &material(), &LatticeOptions::classic()).unwrap();
    let n = grid.filled_count() as Real;
    assert!((b.total_mass() / (1100.0 * n * 1e-6) - 1.0).abs() < 1e-12);
}

#[test]
fn rigid_velocity_field_and_its_momenta() {
    let grid = sphere_grid(10, 0.01);
    let mut b = Body::from_grid(&grid, &material(), &LatticeOptions::modern()).unwrap();
    let v = Vector::new(1.0, -2.0, 0.5);
    let w = Vector::new(3.0, 1.0, -2.0);
    b.set_velocity(v, w).unwrap();
    let m = b.total_mass();
    let c = b.centre_of_mass();
    assert!((b.momentum() - m * v).length() < 1e-12 * m * v.length());
    for p in 0..b.particle_count() {
        let want = v + w.cross(b.particles.position[p] - c);
        assert!((b.particles.velocity[p] - want).length() < 1e-12);
    }
    // L = I ω about the centre of mass; T = ½Mv² + ½ωᵀIω.
    let inertia = b.inertia_tensor();
    let l_want = inertia * w;
    assert!((b.angular_momentum() - l_want).length() < 1e-9 * l_want.length());
    let t = 0.5 * m * v.length_squared() + 0.5 * w.dot(inertia * w);
    assert!((b.kinetic_energy() / t - 1.0).abs() < 1e-12);

    // A pure spin carries no linear momentum.
    b.set_velocity(Vector::ZERO, w).unwrap();
    assert!(b.momentum().length() < 1e-12 * m * w.length() * 0.05);
}

#[test]
fn set_velocity_rejects_bad_input() {
    let mut b = block(Dim::Two, [3, 3, 1], Stencil::FaceDiagonal, true);
    assert!(matches!(
        b.set_velocity(Vector::new(Real::NAN, 0.0, 0.0), Vector::ZERO),
        Err(CoreError::NotFinite {
            field: "velocity",
            ..
        })
    ));
    assert!(matches!(
        b.set_velocity(Vector::new(0.0, 0.0, 1.0), Vector::ZERO),
        Err(CoreError::OutOfRange {
            field: "velocity",
            ..
        })
    ));
    assert!(matches!(
        b.set_velocity(Vector::ZERO, Vector::X),
        Err(CoreError::OutOfRange {
            field: "angular velocity",
            ..
        })
    ));
    assert!(b.set_velocity(Vector::X, Vector::Z).is_ok());
}

// ---------------------------------------------------------------------------------------------
// Springs and the table.

#[test]
fn spring_counts_of_a_full_block() {
    let n = 5usize;
    let b = block(Dim::Three, [n, n, n], Stencil::FaceDiagonal, false);
    // 3 axis directions × n²(n−1), 6 face-diagonal directions × n(n−1)².
    assert_eq!(
        b.spring_count(),
        3 * n * n * (n - 1) + 6 * n * (n - 1) * (n - 1)
    );
    let b = block(Dim::Three, [n, n, n], Stencil::BodyDiagonal, false);
    assert_eq!(
        b.spring_count(),
        3 * n * n * (n - 1) + 6 * n * (n - 1) * (n - 1) + 4 * (n - 1).pow(3)
    );
    let b = block(Dim::Two, [n, n, 1], Stencil::FaceDiagonal, false);
    assert_eq!(b.spring_count(), 2 * n * (n - 1) + 2 * (n - 1) * (n - 1));
    let b = block(Dim::Two, [n, n, 1], Stencil::Axis, false);
    assert_eq!(b.spring_count(), 2 * n * (n - 1));
}

fn check_table(b: &Body) {
    let t = &b.spring_table;
    assert_eq!(t.offsets.len(), b.particle_count() + 1);
    assert_eq!(t.offsets[0], 0);
    assert_eq!(*t.offsets.last().unwrap() as usize, 2 * b.spring_count());
    assert!(t.offsets.windows(2).all(|w| w[0] <= w[1]));
    let mut seen = vec![0u32; b.spring_count()];
    for p in 0..b.particle_count() as u32 {
        let list = t.of(p);
        assert!(list.windows(2).all(|w| w[0] < w[1]), "ascending");
        for &s in list {
            assert!(b.springs.ends[s as usize].contains(&p));
            seen[s as usize] += 1;
        }
    }
    assert!(seen.iter().all(|&c| c == 2));
}

#[test]
fn spring_table_is_consistent() {
    let grid = sphere_grid(14, 0.01);
    for options in [LatticeOptions::classic(), LatticeOptions::modern()] {
        let b = Body::from_grid(&grid, &material(), &options).unwrap();
        check_table(&b);
        // Rest lengths are l, √2·l as built, and the particles at rest are unstrained.
        for (s, &[p, q]) in b.springs.ends.iter().enumerate() {
            let d = (b.particles.position[q as usize] - b.particles.position[p as usize]).length();
            assert!((d - b.springs.rest_length[s]).abs() < 1e-12);
        }
    }
}

#[test]
fn removing_springs_exposes_interior_particles() {
    let mut b = block(Dim::Three, [6, 6, 6], Stencil::FaceDiagonal, false);
    let before = b.peripheral_indices().len();
    // A crack: every spring crossing the plane between x-sites 2 and 3.
    let cut: Vec<u32> = (0..b.spring_count() as u32)
        .filter(|&s| {
            let [p, q] = b.springs.ends[s as usize];
            let (a, c) = (
                b.particles.site[p as usize][0],
                b.particles.site[q as usize][0],
            );
            a.min(c) == 2 && a.max(c) == 3
        })
        .collect();
    assert_eq!(cut.len(), 36 + 2 * 2 * 6 * 5);
    assert_eq!(
        b.remove_springs(&[u32::MAX]),
        Err(CoreError::IndexOutOfRange {
            field: "springs",
            index: u32::MAX as usize,
            len: b.spring_count()
        })
    );
    let total = b.spring_count();
    b.remove_springs(&cut).unwrap();
    assert_eq!(b.spring_count(), total - cut.len());
    check_table(&b);
    // The 4×4 interior particles on each side of the crack are now exposed.
    let exposed = b.reclassify_exposed();
    assert_eq!(exposed.len(), 2 * 16);
    assert_eq!(b.peripheral_indices().len(), before + 32);
    assert!(b.reclassify_exposed().is_empty());
}

// ---------------------------------------------------------------------------------------------
// Bad input.

#[test]
fn bad_grids_are_rejected() {
    let m = material();
    let empty = CellGrid::new(Dim::Three, Vector::ZERO, 0.1, [3, 3, 3]);
    assert!(matches!(
        Body::from_grid(&empty, &m, &LatticeOptions::modern()),
        Err(CoreError::InvalidGrid { .. })
    ));
    let mut g = block_grid(Dim::Three, [2, 2, 2], 0.1);
    g.cell_size = -1.0;
    assert!(matches!(
        Body::from_grid(&g, &m, &LatticeOptions::modern()),
        Err(CoreError::InvalidGrid { .. })
    ));
    let mut g = block_grid(Dim::Three, [2, 2, 2], 0.1);
    g.states.pop();
    assert!(matches!(
        Body::from_grid(&g, &m, &LatticeOptions::modern()),
        Err(CoreError::InvalidGrid { .. })
    ));
    let g = block_grid(Dim::Two, [3, 3, 1], 0.1);
    assert_eq!(
        Body::from_grid(&g, &m, &options(Stencil::BodyDiagonal, true)).unwrap_err(),
        CoreError::StencilDim {
            stencil: Stencil::BodyDiagonal,
            dim: Dim::Two
        }
    );
    let b = Body::from_grid(&g, &m, &LatticeOptions::modern()).unwrap();
    let mut out = vec![Vector::ZERO; 2];
    assert!(matches!(
        stiffness_product(&b, &[Vector::ZERO; 9], &mut out),
        Err(CoreError::LengthMismatch { field: "out", .. })
    ));
    let case = LoadCase {
        prescribed: vec![Prescribed {
            particle: 0,
            axis: 2,
            displacement: 0.0,
        }],
        loads: vec![],
    };
    assert!(matches!(
        solve(&b, &case, &CgOptions::default()),
        Err(CoreError::InvalidLoadCase { .. })
    ));
}

#[test]
fn exposed_interior_cells_become_peripheral() {
    // A grid that marks a cell interior next to an undefined one: the body corrects the class.
    let mut g = block_grid(Dim::Three, [3, 3, 3], 0.1);
    g.states = vec![CellState::Interior; 27];
    let b = Body::from_grid(&g, &material(), &LatticeOptions::modern()).unwrap();
    assert_eq!(b.peripheral_indices().len(), 26);
}

// ---------------------------------------------------------------------------------------------
// The embedded surface.

fn sphere_body(cells: usize, options: &LatticeOptions) -> (Body, Vec<SurfacePatch>, Real) {
    let l = 0.01;
    let grid = sphere_grid(cells, l);
    let mut b = Body::from_grid(&grid, &material(), options).unwrap();
    let r = cells as Real * l / 2.0;
    let patches = sphere_patches(Vector::splat(r), r, 4 * cells, 8 * cells);
    b.embed_surface(&patches).unwrap();
    (b, patches, r)
}

#[test]
fn surface_patches_merge_per_dual_cell() {
    let (b, patches, r) = sphere_body(12, &LatticeOptions::modern());
    let s = &b.surface;
    let area: Real = patches.iter().map(|p| p.area).sum();
    assert!((s.total_area() / area - 1.0).abs() < 1e-12);
    assert!((area / (4.0 * std::f64::consts::PI * r * r) - 1.0).abs() < 1e-12);
    assert!(
        s.len() < patches.len() / 4,
        "{} of {}",
        s.len(),
        patches.len()
    );
    // One patch per dual cell on a smooth sphere.
    let mut keys: Vec<[i64; 3]> = s
        .reference
        .iter()
        .map(|p| {
            let x = (p.centroid - b.lattice_origin) / b.cell_size;
            [x.x.floor() as i64, x.y.floor() as i64, x.z.floor() as i64]
        })
        .collect();
    let n = keys.len();
    keys.sort_unstable();
    keys.dedup();
    assert_eq!(keys.len(), n);
    for (k, p) in s.reference.iter().enumerate() {
        assert!((p.normal.length() - 1.0).abs() < 1e-12);
        let w: Real = s.weights[k].iter().sum();
        assert!((w - 1.0).abs() < 1e-12);
    }
    assert!(
        s.binding
            .iter()
            .all(|b| matches!(b, PatchBinding::Trilinear | PatchBinding::Extrapolated))
    );
}

#[test]
fn rigid_motion_moves_the_surface_rigidly() {
    let (mut b, _, _) = sphere_body(10, &LatticeOptions::modern());
    let rot = DQuat::from_axis_angle(Vector::new(1.0, 2.0, -0.5).normalize(), 0.7);
    let shift = Vector::new(0.3, -0.1, 0.2);
    let reference: Vec<Vector> = (0..b.particle_count())
        .map(|p| b.reference_position(p))
        .collect();
    for (x, x0) in b.particles.position.iter_mut().zip(&reference) {
        *x = rot * *x0 + shift;
    }
    let s = &b.surface;
    for (k, now) in s.current_patches(&b.particles).iter().enumerate() {
        let r = &s.reference[k];
        assert!((now.centroid - (rot * r.centroid + shift)).length() < 1e-12);
        assert!((now.normal - rot * r.normal).length() < 1e-10);
        assert!((now.area / r.area - 1.0).abs() < 1e-10);
    }
    // An affine stretch is followed exactly too, with Nanson's normal.
    let a = DMat3::from_cols(
        Vector::new(1.1, 0.05, 0.0),
        Vector::new(0.0, 0.95, 0.02),
        Vector::new(0.03, 0.0, 1.02),
    );
    for (x, x0) in b.particles.position.iter_mut().zip(&reference) {
        *x = a * *x0;
    }
    let s = &b.surface;
    let cof = a.inverse().transpose();
    for k in 0..s.len() {
        let now = s.current_patch(k, &b.particles);
        let r = &s.reference[k];
        assert!((now.centroid - a * r.centroid).length() < 1e-12);
        let n = (cof * r.normal).normalize();
        assert!((now.normal - n).length() < 1e-10);
    }
}

#[test]
fn spread_forces_keep_sum_and_torque() {
    let (mut b, _, _) = sphere_body(10, &LatticeOptions::modern());
    // A deformed state, so the test does not rely on the reference configuration.
    for (p, x) in b.particles.position.iter_mut().enumerate() {
        *x += 1e-4
            * Vector::new(
                (p as Real).sin(),
                (p as Real * 1.3).cos(),
                (p as Real * 0.7).sin(),
            );
    }
    let s = &b.surface;
    let mut out = vec![Vector::ZERO; b.particle_count()];
    let mut sum = Vector::ZERO;
    let mut torque = Vector::ZERO;
    for k in 0..s.len() {
        let f = Vector::new(1.0, (k as Real).sin(), -0.5);
        s.spread(k, f, &mut out);
        sum += f;
        torque += s.current_position(k, &b.particles).cross(f);
    }
    let got: Vector = out.iter().copied().sum();
    let got_torque: Vector = out
        .iter()
        .zip(&b.particles.position)
        .map(|(f, x)| x.cross(*f))
        .sum();
    assert!((got - sum).length() < 1e-10 * sum.length());
    assert!((got_torque - torque).length() < 1e-10 * torque.length());
}

#[test]
fn thin_features_fall_back_to_renormalised_weights() {
    // A one-cell-thick plate has no complete dual cell: patches on it renormalise, still sum
    // to 1 and follow a translation exactly. (Its present corners lie in one plane, so no
    // affine fit exists: `PatchBinding::Fitted` needs corners that span the dimension.)
    let g = block_grid(Dim::Three, [4, 4, 1], 0.01);
    let mut b = Body::from_grid(&g, &material(), &LatticeOptions::modern()).unwrap();
    let patch = SurfacePatch {
        centroid: Vector::new(0.02, 0.02, 0.0051),
        normal: Vector::Z,
        area: 1e-4,
    };
    b.embed_surface(&[patch]).unwrap();
    assert_eq!(b.surface.binding, vec![PatchBinding::Renormalised]);
    for x in &mut b.particles.position {
        *x += Vector::new(0.1, 0.2, 0.3);
    }
    let now = b.surface.current_position(0, &b.particles);
    assert!((now - patch.centroid - Vector::new(0.1, 0.2, 0.3)).length() < 1e-12);
    // Bad patches are named.
    let bad = SurfacePatch {
        area: -1.0,
        ..patch
    };
    assert!(matches!(
        b.embed_surface(&[bad]),
        Err(CoreError::NotPositive {
            field: "patch area",
            ..
        })
    ));
}

#[test]
fn opposite_walls_in_one_dual_cell_stay_apart() {
    let g = block_grid(Dim::Three, [4, 4, 4], 0.01);
    let mut b = Body::from_grid(&g, &material(), &LatticeOptions::modern()).unwrap();
    let c = Vector::splat(0.02);
    let p = |n: Vector| SurfacePatch {
        centroid: c + 0.001 * n,
        normal: n,
        area: 1e-5,
    };
    b.embed_surface(&[
        p(Vector::Z),
        p(-Vector::Z),
        p((Vector::Z + 0.2 * Vector::X).normalize()),
    ])
    .unwrap();
    assert_eq!(b.surface.len(), 2);
}

// ---------------------------------------------------------------------------------------------
// The scene and its handles.

#[test]
fn scene_checks_extents_and_dimension() {
    assert!(matches!(
        Scene::with_extents(Dim::Three, (Vector::ONE, Vector::ZERO)),
        Err(CoreError::InvalidExtents { .. })
    ));
    assert!(matches!(
        Scene::with_extents(
            Dim::Two,
            (Vector::new(0.0, 0.0, 1.0), Vector::new(1.0, 1.0, 2.0))
        ),
        Err(CoreError::InvalidExtents { .. })
    ));
    let mut scene = Scene::with_extents(
        Dim::Two,
        (Vector::new(-1.0, -1.0, 0.0), Vector::new(1.0, 1.0, 0.0)),
    )
    .unwrap();
    let b3 = block(Dim::Three, [2, 2, 2], Stencil::Axis, false);
    assert_eq!(
        scene.insert(b3),
        Err(CoreError::DimMismatch {
            body: Dim::Three,
            scene: Dim::Two
        })
    );
    let h = scene
        .insert(block(Dim::Two, [2, 2, 1], Stencil::Axis, false))
        .unwrap();
    assert_eq!(scene.len(), 1);
    assert!(scene.remove(h).is_some());
    assert!(scene.remove(h).is_none());
}

#[derive(Clone, Debug)]
enum Op {
    Insert,
    Remove(usize),
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn removed_handles_never_alias(ops in prop::collection::vec(
        prop_oneof![Just(Op::Insert), (0usize..16).prop_map(Op::Remove)], 1..60)) {
        let template = block(Dim::Two, [1, 1, 1], Stencil::Axis, false);
        let mut set = Scene::new(Dim::Two);
        let mut live: Vec<(BodyHandle, String)> = Vec::new();
        let mut dead: Vec<BodyHandle> = Vec::new();
        let mut next = 0;
        for op in ops {
            match op {
                Op::Insert => {
                    let mut body = template.clone();
                    body.name = format!("body {next}");
                    next += 1;
                    let h = set.insert(body.clone()).unwrap();
                    prop_assert!(!dead.contains(&h), "a new body reused a dead handle");
                    live.push((h, body.name));
                }
                Op::Remove(i) if !live.is_empty() => {
                    let (h, name) = live.remove(i % live.len());
                    prop_assert_eq!(set.remove(h).map(|b| b.name), Some(name));
                    dead.push(h);
                }
                Op::Remove(_) => {}
            }
            prop_assert_eq!(set.len(), live.len());
            for (h, name) in &live {
                prop_assert_eq!(set.get(*h).map(|b| b.name.as_str()), Some(name.as_str()));
            }
            for h in &dead {
                prop_assert!(set.get(*h).is_none());
                prop_assert!(!set.contains(*h));
            }
            let iterated: Vec<BodyHandle> = set.iter().map(|(h, _)| h).collect();
            let mut want: Vec<BodyHandle> = live.iter().map(|(h, _)| *h).collect();
            want.sort_by_key(|h| h.index);
            prop_assert_eq!(iterated, want);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Bodies from acme-shape solids.

#[test]
fn bodies_from_solids_carry_their_exact_surface() {
    use acme_shape::{Circle, RasterOptions, Solid, Sphere};
    let r = 0.05;
    let ball = Solid::from_shell(Sphere::new(Vector::new(0.1, 0.0, -0.2), r).unwrap());
    let m = Material::builder("ball")
        .mass(0.6)
        .young_modulus(Y)
        .build()
        .unwrap();
    let b = Body::from_solid(
        &ball,
        &RasterOptions::with_cells(30),
        &m,
        &LatticeOptions::modern(),
    )
    .unwrap();
    assert!((b.total_mass() - 0.6).abs() < 1e-12);
    let area = 4.0 * std::f64::consts::PI * r * r;
    // The patches tile the sphere exactly (acme-shape's areas are exact); merging keeps it.
    assert!((b.surface.total_area() / area - 1.0).abs() < 1e-9);
    assert!(b.surface.len() < 6 * 30 * 30);
    // Every patch follows particles of its own or a neighbouring dual cell (at most 2√3·l
    // away), and a sphere this size needs no renormalised fallback.
    assert!(
        b.surface
            .binding
            .iter()
            .all(|b| matches!(b, PatchBinding::Trilinear | PatchBinding::Extrapolated))
    );
    for k in 0..b.surface.len() {
        let x = b.surface.current_position(k, &b.particles);
        for (&c, &w) in b.surface.corners[k].iter().zip(&b.surface.weights[k]) {
            if w != 0.0 {
                let d = (b.particles.position[c as usize] - x).length();
                assert!(d <= 2.0 * 3f64.sqrt() * b.cell_size, "{d}");
            }
        }
    }

    let disc = Solid::from_shell(Circle::new(glam::DVec2::new(0.0, 0.0), r).unwrap());
    let b = Body::from_solid(
        &disc,
        &RasterOptions::with_cells(30),
        &material(),
        &LatticeOptions::modern(),
    )
    .unwrap();
    assert_eq!(b.dim, Dim::Two);
    assert!((b.surface.total_area() / (2.0 * std::f64::consts::PI * r) - 1.0).abs() < 1e-9);
    assert!(
        b.surface
            .reference
            .iter()
            .all(|p| p.centroid.z == 0.0 && p.normal.z == 0.0)
    );
    assert!(
        b.surface
            .weights
            .iter()
            .all(|w| w[4..].iter().all(|&v| v == 0.0))
    );
    // A bad raster request is the shape crate's error, passed through.
    assert!(matches!(
        Body::from_solid(
            &disc,
            &RasterOptions::with_cells(0),
            &material(),
            &LatticeOptions::modern()
        ),
        Err(CoreError::Shape(_))
    ));
}

#[test]
fn body_from_a_nurbs_sphere() {
    use acme_shape::{NurbsSurface, RasterOptions, Solid};
    let r = 0.05;
    let ball = Solid::from_shell(NurbsSurface::sphere(Vector::ZERO, r).unwrap());
    let m = Material::builder("ball")
        .mass(0.6)
        .young_modulus(Y)
        .build()
        .unwrap();
    let b = Body::from_solid(
        &ball,
        &RasterOptions::with_cells(20),
        &m,
        &LatticeOptions::modern(),
    )
    .unwrap();
    assert!((b.total_mass() - 0.6).abs() < 1e-12);
    // acme-shape's patches sum to the surface area within 1 % (its contract); merging keeps it.
    let area = 4.0 * std::f64::consts::PI * r * r;
    assert!(
        (b.surface.total_area() / area - 1.0).abs() < 0.01,
        "{}",
        b.surface.total_area() / area
    );
    check_table(&b);
}

/// Issue 9: the body's tables are public, so a hand-broken spring table must not make
/// `reclassify_exposed` or `SpringTable::of` panic (the simulation refuses such a body by name).
#[test]
fn reclassify_exposed_survives_hand_broken_tables() {
    let grid = block_grid(Dim::Three, [3, 3, 3], 0.01);
    let mut body = Body::from_grid(&grid, &material(), &LatticeOptions::modern()).unwrap();
    let intact = body.clone().reclassify_exposed();
    assert!(
        intact.is_empty(),
        "an intact block exposes nothing: {intact:?}"
    );
    // An end past the particles, then a table shorter than the particle list, then offsets
    // pointing past the spring list.
    body.springs.ends[0] = [u32::MAX, 0];
    let _ = body.clone().reclassify_exposed();
    body.spring_table.offsets.truncate(3);
    let _ = body.clone().reclassify_exposed();
    body.spring_table.offsets = vec![u32::MAX; body.particle_count() + 1];
    assert!(body.spring_table.of(0).is_empty());
    // Every interior particle now has no springs it can see, so all are reclassified.
    let interior_before = body
        .particles
        .class
        .iter()
        .filter(|c| **c == ParticleClass::Interior)
        .count();
    assert_eq!(body.reclassify_exposed().len(), interior_before);
}
