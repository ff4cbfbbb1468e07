//! Separation and redefinition (thesis ch. 5): a body's connected components by union-find,
//! and the bodies they become.

use std::collections::HashMap;

use acme_core::{
    Body, EmbeddedSurface, MaterialBuilder, PatchBinding, SpringTable, Springs, SurfacePatch,
};
use acme_core::{Particles, Vector, corner_offsets};
use acme_shape::{Dim, Real};

use crate::SimError;

/// The connected components of a body's spring network.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Components {
    /// Number of components.
    pub count: usize,
    /// Component of each particle, numbered in the order of their lowest particle index (so
    /// particle 0 is in component 0).
    pub label: Vec<u32>,
}

/// The connected components of `body`'s particles joined by its springs: union-find with path
/// halving and union by size, one pass over the springs (near-linear; the thesis's chain
/// algorithm is a breadth-first search that gives the same sets).
#[must_use]
pub fn components(body: &Body) -> Components {
    let n = body.particle_count();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    let mut size = vec![1u32; n];
    let find = |parent: &mut [u32], mut x: u32| -> u32 {
        while parent[x as usize] != x {
            let up = parent[parent[x as usize] as usize];
            parent[x as usize] = up;
            x = up;
        }
        x
    };
    for &[a, b] in &body.springs.ends {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        if ra != rb {
            let (big, small) = if size[ra as usize] >= size[rb as usize] {
                (ra, rb)
            } else {
                (rb, ra)
            };
            parent[small as usize] = big;
            size[big as usize] += size[small as usize];
        }
    }
    let mut of_root = vec![u32::MAX; n];
    let mut label = vec![0u32; n];
    let mut count = 0u32;
    for p in 0..n as u32 {
        let r = find(&mut parent, p) as usize;
        if of_root[r] == u32::MAX {
            of_root[r] = count;
            count += 1;
        }
        label[p as usize] = of_root[r];
    }
    Components {
        count: count as usize,
        label,
    }
}

/// One component of a split body, as a body of its own.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// The new body.
    pub body: Body,
    /// For each of its particles, the particle's index in the parent.
    pub parent_particles: Vec<u32>,
}

/// The bodies the components of `body` make (the thesis's redefinition), in component order.
///
/// Each piece keeps its particles (positions, velocities, masses, classes, sites, in the
/// parent's order) and the springs among them, so its mass, linear momentum and angular
/// momentum are exactly its particles' share of the parent's. It inherits the lattice (cell
/// size, origin, options) and the material; piece k is named `name/k` (from 1) and its
/// colour is a shade of the parent's ([`piece_color`]).
///
/// The embedded surface, if any, is shared out: a patch whose particles (its corners of
/// non-zero weight or gradient) all lie in one piece goes to that piece unchanged; a patch
/// whose corners lie in several goes to the piece that holds the largest share of its weight
/// and is tied again there (`tie_to_intact_cell` around its heaviest corner in that piece),
/// or dropped if no intact cell is left around it. Every axis-neighbour pair that the split
/// separates gives each side a new patch on the crack face (centroid at the cell face, area
/// l², or l in 2D, normal toward the other piece), tied the same way, so pieces meet each
/// other through their crack faces as well. A piece too small to hold a complete dual cell
/// gets no surface: it meets other bodies through its bumper.
///
/// # Errors
/// [`SimError::InvalidParameter`] when `components` is not one of this body's;
/// [`SimError::Core`] if a piece's surface cannot be tied (it always can for patches taken
/// from a valid body).
pub fn split_body(body: &Body, components: &Components) -> Result<Vec<Piece>, SimError> {
    let n = body.particle_count();
    if components.label.len() != n
        || components
            .label
            .iter()
            .any(|&c| c as usize >= components.count)
    {
        return Err(SimError::InvalidParameter {
            field: "components",
            reason: format!(
                "{} labels below {} for a body of {n} particles",
                components.label.len(),
                components.count
            ),
        });
    }
    let label = &components.label;
    let k = components.count;
    let mut local = vec![0u32; n];
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); k];
    for p in 0..n {
        let c = label[p] as usize;
        local[p] = members[c].len() as u32;
        members[c].push(p as u32);
    }
    for m in &members {
        if m.is_empty() {
            return Err(SimError::InvalidParameter {
                field: "components",
                reason: "a component has no particle".into(),
            });
        }
    }
    let mut springs: Vec<Springs> = vec![Springs::default(); k];
    let s = &body.springs;
    for (i, &[a, b]) in s.ends.iter().enumerate() {
        let c = label[a as usize] as usize;
        if label[b as usize] as usize != c {
            return Err(SimError::InvalidParameter {
                field: "components",
                reason: format!("spring {i} joins components {c} and {}", label[b as usize]),
            });
        }
        let sp = &mut springs[c];
        sp.ends.push([local[a as usize], local[b as usize]]);
        sp.rest_length.push(s.rest_length[i]);
        sp.stiffness.push(s.stiffness[i]);
        if let Some(&d) = s.damage.get(i) {
            sp.damage.push(d);
        }
    }
    let (whole, rebind, cracks) = share_surface(body, label, &local, k);
    let src = &body.particles;
    let mut pieces = Vec::with_capacity(k);
    for (c, ((ids, springs), ((surface, rebind), cracks))) in members
        .into_iter()
        .zip(springs)
        .zip(whole.into_iter().zip(rebind).zip(cracks))
        .enumerate()
    {
        let take = |v: &[Vector]| ids.iter().map(|&p| v[p as usize]).collect::<Vec<_>>();
        let particles = Particles {
            position: take(&src.position),
            velocity: take(&src.velocity),
            mass: ids.iter().map(|&p| src.mass[p as usize]).collect(),
            class: ids.iter().map(|&p| src.class[p as usize]).collect(),
            site: ids.iter().map(|&p| src.site[p as usize]).collect(),
            built_springs: ids.iter().map(|&p| src.built_springs[p as usize]).collect(),
        };
        let material = MaterialBuilder::from(body.material.clone())
            .color(piece_color(body.material.color(), c))
            .build()?;
        let spring_table = SpringTable::build(ids.len(), &springs.ends)?;
        let mut piece = Body {
            name: format!("{}/{}", body.name, c + 1),
            material,
            dim: body.dim,
            cell_size: body.cell_size,
            lattice_origin: body.lattice_origin,
            options: body.options,
            particles,
            springs,
            spring_table,
            surface: EmbeddedSurface::empty(body.dim, body.lattice_origin, body.cell_size),
        };
        let mut surface = surface;
        let sites: HashMap<[i32; 3], u32> = if rebind.is_empty() && cracks.is_empty() {
            HashMap::new()
        } else {
            site_index(&piece)
        };
        for (patch, anchor, at) in rebind {
            if let Some(t) = tie_to_intact_cell(&piece, &sites, patch, anchor, Some(at)) {
                t.push_to(&mut surface);
            }
        }
        for face in cracks {
            if let Some(t) = crack_patch(&piece, &sites, face) {
                t.push_to(&mut surface);
            }
        }
        if !has_complete_cell(&piece) {
            // A fragment smaller than a lattice cell cannot carry a surface that turns with
            // it: it meets other bodies through its bumper (docs/fracture.md).
            surface = EmbeddedSurface::empty(body.dim, body.lattice_origin, body.cell_size);
        }
        piece.surface = surface;
        pieces.push(Piece {
            body: piece,
            parent_particles: ids,
        });
    }
    Ok(pieces)
}

/// Per piece: the patches it takes unchanged (corners renumbered), and the reference patches
/// it must tie again (split patches and new crack faces).
type Shares = (
    Vec<EmbeddedSurface>,
    Vec<Vec<(SurfacePatch, u32, Vector)>>,
    Vec<Vec<CrackFace>>,
);

fn share_surface(body: &Body, label: &[u32], local: &[u32], k: usize) -> Shares {
    let src = &body.surface;
    let empty = || EmbeddedSurface::empty(body.dim, body.lattice_origin, body.cell_size);
    let mut whole: Vec<EmbeddedSurface> = (0..k).map(|_| empty()).collect();
    let mut rebind: Vec<Vec<(SurfacePatch, u32, Vector)>> = vec![Vec::new(); k];
    let mut cracks: Vec<Vec<CrackFace>> = vec![Vec::new(); k];
    if src.is_empty() {
        return (whole, rebind, cracks);
    }
    for i in 0..src.len() {
        let used: Vec<usize> = (0..8)
            .filter(|&j| src.weights[i][j] != 0.0 || src.gradients[i][j] != Vector::ZERO)
            .collect();
        let first = used.first().copied().unwrap_or(0);
        let c0 = label[src.corners[i][first] as usize];
        if used
            .iter()
            .all(|&j| label[src.corners[i][j] as usize] == c0)
        {
            let w = &mut whole[c0 as usize];
            let fallback = local[src.corners[i][first] as usize];
            let mut corners = [fallback; 8];
            for &j in &used {
                corners[j] = local[src.corners[i][j] as usize];
            }
            w.reference.push(src.reference[i]);
            w.corners.push(corners);
            w.weights.push(src.weights[i]);
            w.gradients.push(src.gradients[i]);
            w.binding.push(src.binding[i]);
        } else {
            // The largest share of weight; ties to the lowest component.
            let mut share: Vec<(u32, Real)> = Vec::new();
            for &j in &used {
                let c = label[src.corners[i][j] as usize];
                let w = src.weights[i][j].abs();
                match share.iter_mut().find(|(cc, _)| *cc == c) {
                    Some(e) => e.1 += w,
                    None => share.push((c, w)),
                }
            }
            share.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            let c = share[0].0;
            // Anchored at its heaviest corner in that piece.
            let anchor = used
                .iter()
                .filter(|&&j| label[src.corners[i][j] as usize] == c)
                .max_by(|&&a, &&b| src.weights[i][a].abs().total_cmp(&src.weights[i][b].abs()))
                .map(|&j| local[src.corners[i][j] as usize])
                .unwrap_or(0);
            // Where the patch is now, so that tying it again does not move it.
            let at = src.current_position(i, &body.particles);
            rebind[c as usize].push((src.reference[i], anchor, at));
        }
    }
    // Crack faces between axis neighbours that now lie in different pieces.
    let sites = site_index(body);
    for (p, &sp) in body.particles.site.iter().enumerate() {
        for axis in 0..body.dim.count() {
            for sign in [-1i32, 1] {
                let mut sq = sp;
                sq[axis] += sign;
                let Some(&q) = sites.get(&sq) else { continue };
                if label[q as usize] == label[p] {
                    continue;
                }
                cracks[label[p] as usize].push(CrackFace {
                    particle: local[p],
                    axis,
                    sign,
                    at: 0.5 * (body.particles.position[p] + body.particles.position[q as usize]),
                });
            }
        }
    }
    (whole, rebind, cracks)
}

/// A new face of a particle whose axis neighbour went to another piece.
#[derive(Clone, Copy, Debug)]
struct CrackFace {
    /// The particle, in its piece.
    particle: u32,
    axis: usize,
    sign: i32,
    /// The face's current centre: midway between the particle and its lost neighbour, so the
    /// two sides' crack patches start where they touch.
    at: Vector,
}

/// Trilinear (bilinear in 2D) weights and their gradients at local coordinate `xi` of a dual
/// cell of edge `l`: acme-core's, so a re-tied patch moves as the surface's own do.
fn trilinear(xi: [Real; 3], dim: Dim, l: Real) -> ([Real; 8], [Vector; 8]) {
    acme_core::trilinear(Vector::from_array(xi), dim, l)
}

/// The patch of a crack face: centroid at the cell face, area l² (l in 2D), normal toward the
/// other piece, tied to the piece by [`tie_to_intact_cell`] around its particle.
fn crack_patch(piece: &Body, sites: &HashMap<[i32; 3], u32>, face: CrackFace) -> Option<TiedPatch> {
    let l = piece.cell_size;
    let mut normal = Vector::ZERO;
    normal[face.axis] = face.sign as Real;
    let patch = SurfacePatch {
        centroid: piece.reference_position(face.particle as usize) + 0.5 * l * normal,
        normal,
        area: match piece.dim {
            Dim::Two => l,
            Dim::Three => l * l,
        },
    };
    tie_to_intact_cell(piece, sites, patch, face.particle, Some(face.at))
}

/// Ties a reference patch to the lattice of `body` through the intact dual cell nearest to it
/// among those that have particle `anchor` as a corner: a cell whose corners are all present
/// and still joined by their axis springs, so that its deformation gradient is the material's
/// and not a crack's opening. The trilinear weights are extrapolated to the patch when it lies
/// outside the cell (exact for affine motion). `None` when no such cell exists.
///
/// With `at` (the patch's current centroid under its old tie), the patch's reference centroid
/// is moved so that the new tie puts it exactly there: a patch that jumped when re-tied would
/// jump into or out of a contact, and the penalty energy of that jump is energy from nowhere
/// (measured: a brittle plate struck at 15 m/s gained 3× its impact energy). The shift solves
/// `x(ξ) = at` by Newton's method on the cell's trilinear map; a cell too distorted for that
/// (or a solution more than a cell outside it) falls back to the reference centroid.
pub(super) fn tie_to_intact_cell(
    body: &Body,
    sites: &HashMap<[i32; 3], u32>,
    mut patch: SurfacePatch,
    anchor: u32,
    at: Option<Vector>,
) -> Option<TiedPatch> {
    let (dim, l) = (body.dim, body.cell_size);
    let d = dim.count();
    let n = 1usize << d;
    let sa = body.particles.site[anchor as usize];
    let mut best: Option<(Real, [i32; 3], [u32; 8])> = None;
    for choice in 0..n {
        let mut c = sa;
        for (a, ca) in c.iter_mut().enumerate().take(d) {
            *ca -= ((choice >> a) & 1) as i32;
        }
        let mut corners = [anchor; 8];
        let complete = corner_offsets(dim).iter().enumerate().all(|(k, q)| {
            let site = [c[0] + q[0], c[1] + q[1], c[2] + q[2]];
            sites.get(&site).map(|&i| corners[k] = i).is_some()
        });
        if !complete || !cell_intact(body, &corners, n) {
            continue;
        }
        let xi = local_coordinates(body, patch.centroid, c);
        let outside: Real = (0..d)
            .map(|a| {
                let e = (-xi[a]).max(xi[a] - 1.0).max(0.0);
                e * e
            })
            .sum();
        if best.is_none_or(|b| outside < b.0) {
            best = Some((outside, c, corners));
        }
    }
    let (_, c, corners) = best?;
    let mut xi = local_coordinates(body, patch.centroid, c);
    if let Some(target) = at
        && let Some(solved) = solve_local(body, &corners, c, xi, target)
    {
        xi = solved;
        patch.centroid = site_origin(body, c) + l * Vector::from_array(xi);
    }
    let outside = xi.iter().take(d).any(|v| !(0.0..=1.0).contains(v));
    if outside
        && let Some(target) = at
        && let Some(solved) = solve_affine(body, &corners, c, target)
    {
        xi = solved;
        patch.centroid = site_origin(body, c) + l * Vector::from_array(xi);
    }
    let (weights, gradients) = if outside {
        affine_weights(xi, dim, l)
    } else {
        trilinear(xi, dim, l)
    };
    Some(TiedPatch {
        patch,
        corners,
        weights,
        gradients,
        binding: PatchBinding::Extrapolated,
    })
}

/// Re-ties the embedded-surface patches of `body` whose dual cell was cut by the springs that
/// just broke (`broken`, their end particles): such a cell's deformation gradient measures the
/// crack's opening, which would turn and stretch the patch without bound. Each is tied again
/// by [`tie_to_intact_cell`] around its heaviest corner; one with no intact cell left there
/// keeps its tie (dropping it would open a hole in the surface, through which the other
/// body's patches find distant partners). Returns the number re-tied.
pub(super) fn retie_cut_patches(body: &mut Body, broken: &[[u32; 2]]) -> usize {
    if body.surface.is_empty() || broken.is_empty() {
        return 0;
    }
    let pairs: std::collections::HashSet<(u32, u32)> =
        broken.iter().map(|&[a, b]| (a.min(b), a.max(b))).collect();
    let src = &body.surface;
    let cut: Vec<(usize, u32)> = (0..src.len())
        .filter_map(|i| {
            let used: Vec<usize> = (0..8)
                .filter(|&j| src.weights[i][j] != 0.0 || src.gradients[i][j] != Vector::ZERO)
                .collect();
            let c = &src.corners[i];
            let is_cut = used.iter().any(|&a| {
                used.iter()
                    .any(|&b| pairs.contains(&(c[a].min(c[b]), c[a].max(c[b]))))
            });
            let heaviest = used
                .iter()
                .max_by(|&&a, &&b| src.weights[i][a].abs().total_cmp(&src.weights[i][b].abs()))
                .map(|&j| c[j]);
            is_cut.then_some((i, heaviest.unwrap_or(c[0])))
        })
        .collect();
    if cut.is_empty() {
        return 0;
    }
    let sites = site_index(body);
    let ties: Vec<(usize, TiedPatch)> = cut
        .iter()
        .filter_map(|&(i, anchor)| {
            let at = body.surface.current_position(i, &body.particles);
            tie_to_intact_cell(body, &sites, body.surface.reference[i], anchor, Some(at))
                .map(|t| (i, t))
        })
        .collect();
    let s = &mut body.surface;
    for (i, t) in &ties {
        s.corners[*i] = t.corners;
        s.weights[*i] = t.weights;
        s.gradients[*i] = t.gradients;
        s.binding[*i] = t.binding;
    }
    ties.len()
}

/// Reference position of lattice site `c`.
fn site_origin(body: &Body, c: [i32; 3]) -> Vector {
    body.lattice_origin + body.cell_size * Vector::new(c[0] as Real, c[1] as Real, c[2] as Real)
}

/// Weights that move a point at local coordinate ξ (in cells, outside the dual cell) with the
/// cell's affine part only: `x = x̄ + F̄·(X − X̄)`, `x̄` the corners' mean and `F̄` the
/// deformation gradient at the cell's centre; the gradients are the centre's. Trilinear
/// weights extrapolated outside a cell multiply its non-affine (hourglass) modes by the
/// distance, in the patch's position and in its normal (`F` at ξ): a crack patch tied 1.5 cells
/// out carried weights up to 3.8 (Σ|w| 9.5), and its normal, turning with the cell's
/// vibration, drove that vibration on: a 10 m egg drop's pieces accelerated by 6 m/s a step
/// against the slab (issue 12). The centre's gradient does not see those modes, and the
/// weights stay near 1/n. Both reproduce affine motion exactly.
fn affine_weights(xi: [Real; 3], dim: Dim, l: Real) -> ([Real; 8], [Vector; 8]) {
    let d = dim.count();
    let centre = [0, 1, 2].map(|a| if a < d { 0.5 } else { 0.0 });
    let (mut w, g) = trilinear(centre, dim, l);
    let dx = l * (Vector::from_array(xi) - Vector::from_array(centre));
    for (wi, gi) in w.iter_mut().zip(&g).take(1 << d) {
        *wi += gi.dot(dx);
    }
    (w, g)
}

/// Local coordinates ξ whose [`affine_weights`] in dual cell `c` (corners `corners`) put a
/// patch at `target` now: `ξ = ξ̄ + F̄⁻¹·(target − X̄ − ū)/l`, exact for the affine map. `None`
/// when the cell is inverted or degenerate, or ξ lies more than a cell outside it.
fn solve_affine(body: &Body, corners: &[u32; 8], c: [i32; 3], target: Vector) -> Option<[Real; 3]> {
    let (dim, l) = (body.dim, body.cell_size);
    let d = dim.count();
    let n = 1usize << d;
    let centre = [0, 1, 2].map(|a| if a < d { 0.5 } else { 0.0 });
    let (_, g) = trilinear(centre, dim, l);
    let mut f = glam::DMat3::IDENTITY;
    let mut u_mean = Vector::ZERO;
    for (i, &p) in corners.iter().take(n).enumerate() {
        let u = body.particles.position[p as usize] - body.reference_position(p as usize);
        u_mean += u / n as Real;
        f += glam::DMat3::from_cols(u * g[i].x, u * g[i].y, u * g[i].z);
    }
    if dim == Dim::Two {
        f.z_axis = Vector::Z;
    }
    let det = f.determinant();
    if det.is_nan() || det <= 1e-6 {
        return None;
    }
    let x_centre = site_origin(body, c) + l * Vector::from_array(centre);
    let step = f.inverse() * (target - x_centre - u_mean) / l;
    let mut xi = centre;
    for (a, v) in xi.iter_mut().enumerate().take(d) {
        *v += step[a];
    }
    xi.iter()
        .take(d)
        .all(|v| (-1.0..=2.0).contains(v))
        .then_some(xi)
}

/// Coordinates of reference point `x` in the dual cell with lower corner site `c`, in cells.
fn local_coordinates(body: &Body, x: Vector, c: [i32; 3]) -> [Real; 3] {
    let r = (x - site_origin(body, c)) / body.cell_size;
    [r.x, r.y, if body.dim == Dim::Two { 0.0 } else { r.z }]
}

/// Local coordinates ξ in the dual cell `c` (corners `corners`) whose tie puts a patch at
/// `target` in the current configuration: Newton's method on
/// `r(ξ) = X(ξ) + Σ w_i(ξ)·(x_i − X_i) − target`, whose Jacobian is `l·F(ξ)`. `None` when the
/// cell is inverted or degenerate, or the solution lies more than a cell outside it.
fn solve_local(
    body: &Body,
    corners: &[u32; 8],
    c: [i32; 3],
    mut xi: [Real; 3],
    target: Vector,
) -> Option<[Real; 3]> {
    let (dim, l) = (body.dim, body.cell_size);
    let n = 1usize << dim.count();
    let origin = site_origin(body, c);
    let u: Vec<Vector> = corners
        .iter()
        .take(n)
        .map(|&p| body.particles.position[p as usize] - body.reference_position(p as usize))
        .collect();
    for _ in 0..20 {
        let (w, g) = trilinear(xi, dim, l);
        let mut x = origin + l * Vector::from_array(xi);
        let mut f = glam::DMat3::IDENTITY;
        for i in 0..n {
            x += w[i] * u[i];
            f += glam::DMat3::from_cols(u[i] * g[i].x, u[i] * g[i].y, u[i] * g[i].z);
        }
        if dim == Dim::Two {
            // The plane's normal direction carries no unknown.
            f.z_axis = Vector::Z;
        }
        let r = x - target;
        if r.length() <= 1e-12 * l {
            return xi.iter().all(|v| (-1.0..=2.0).contains(v)).then_some(xi);
        }
        let det = f.determinant();
        if det.is_nan() || det <= 1e-6 {
            return None;
        }
        let step = f.inverse() * r / l;
        for a in 0..dim.count() {
            xi[a] -= step[a];
        }
        if xi.iter().any(|v| !v.is_finite() || v.abs() > 10.0) {
            return None;
        }
    }
    None
}

/// Whether every pair of `corners` (the first `n`) that are axis neighbours is joined by a
/// spring.
fn cell_intact(body: &Body, corners: &[u32; 8], n: usize) -> bool {
    (0..n).all(|a| {
        (0..n)
            .filter(|&b| b > a && (a ^ b).count_ones() == 1)
            .all(|b| joined(body, corners[a], corners[b]))
    })
}

/// Whether particles `a` and `b` share a spring.
fn joined(body: &Body, a: u32, b: u32) -> bool {
    body.spring_table
        .of(a)
        .iter()
        .any(|&s| body.springs.ends[s as usize].contains(&b))
}

/// Particle index of every lattice site of `body`.
fn site_index(body: &Body) -> HashMap<[i32; 3], u32> {
    body.particles
        .site
        .iter()
        .enumerate()
        .map(|(p, &s)| (s, p as u32))
        .collect()
}

/// Whether some particle of `body` is the lower corner of a complete dual cell.
pub(crate) fn has_complete_cell(body: &Body) -> bool {
    let sites: std::collections::HashSet<[i32; 3]> = body.particles.site.iter().copied().collect();
    body.particles.site.iter().any(|s| {
        corner_offsets(body.dim)
            .iter()
            .all(|q| sites.contains(&[s[0] + q[0], s[1] + q[1], s[2] + q[2]]))
    })
}

/// A patch with its tie to the lattice.
pub(super) struct TiedPatch {
    patch: SurfacePatch,
    corners: [u32; 8],
    weights: [Real; 8],
    gradients: [Vector; 8],
    binding: PatchBinding,
}

impl TiedPatch {
    fn push_to(self, s: &mut EmbeddedSurface) {
        s.reference.push(self.patch);
        s.corners.push(self.corners);
        s.weights.push(self.weights);
        s.gradients.push(self.gradients);
        s.binding.push(self.binding);
    }
}

/// The colour of piece `index` (from 0) of a body of colour `parent`: the first keeps it,
/// odd ones are lighter and even ones darker, by 18 % more every second piece (at most 70 %),
/// so neighbouring pieces tell apart in a picture.
#[must_use]
pub fn piece_color(parent: [u8; 3], index: usize) -> [u8; 3] {
    if index == 0 {
        return parent;
    }
    let t = (0.18 * index.div_ceil(2) as Real).min(0.7);
    parent.map(|c| {
        let c = c as Real;
        let v = if index % 2 == 1 {
            c + (255.0 - c) * t
        } else {
            c * (1.0 - t)
        };
        v.round() as u8
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use acme_core::statics::block_grid;
    use acme_core::{LatticeOptions, Material};

    fn block(dims: [usize; 3]) -> Body {
        let m = Material::builder("block")
            .color([100, 150, 200])
            .density(1000.0)
            .young_modulus(1e6)
            .build()
            .unwrap();
        Body::from_grid(
            &block_grid(Dim::Three, dims, 0.01),
            &m,
            &LatticeOptions::modern(),
        )
        .unwrap()
    }

    /// The springs that cross the plane between x sites `cut − 1` and `cut`.
    fn crossing(body: &Body, cut: i32) -> Vec<u32> {
        let site = &body.particles.site;
        (0..body.spring_count() as u32)
            .filter(|&s| {
                let [a, b] = body.springs.ends[s as usize];
                let (xa, xb) = (site[a as usize][0], site[b as usize][0]);
                xa.min(xb) < cut && xa.max(xb) >= cut
            })
            .collect()
    }

    #[test]
    fn a_whole_body_is_one_component() {
        let b = block([3, 3, 3]);
        let c = components(&b);
        assert_eq!(c.count, 1);
        assert!(c.label.iter().all(|&l| l == 0));
    }

    #[test]
    fn a_cut_block_makes_two_pieces_that_keep_everything() {
        let mut b = block([5, 3, 2]);
        b.set_velocity(Vector::new(0.3, -0.1, 0.2), Vector::new(1.0, 2.0, -0.5))
            .unwrap();
        let cut = crossing(&b, 2);
        b.remove_springs(&cut).unwrap();
        b.reclassify_exposed();
        let c = components(&b);
        assert_eq!(c.count, 2);
        let pieces = split_body(&b, &c).unwrap();
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0].body.name, "block/1");
        assert_eq!(pieces[1].body.name, "block/2");
        assert_eq!(pieces[0].body.material.color(), [100, 150, 200]);
        assert_ne!(pieces[1].body.material.color(), [100, 150, 200]);
        let count: usize = pieces.iter().map(|p| p.body.particle_count()).sum();
        assert_eq!(count, b.particle_count());
        let springs: usize = pieces.iter().map(|p| p.body.spring_count()).sum();
        assert_eq!(springs, b.spring_count());
        let mass: Real = pieces.iter().map(|p| p.body.total_mass()).sum();
        assert!((mass - b.total_mass()).abs() <= 1e-15 * mass);
        let p: Vector = pieces.iter().map(|p| p.body.momentum()).sum();
        assert!((p - b.momentum()).length() <= 1e-15 * b.momentum().length());
        let o = Vector::new(0.1, 0.2, 0.3);
        let l: Vector = pieces
            .iter()
            .map(|p| p.body.angular_momentum_about(o))
            .sum();
        let l0 = b.angular_momentum_about(o);
        assert!((l - l0).length() <= 1e-14 * l0.length());
        // The first piece is x < 2, the second x ≥ 2.
        assert!(pieces[0].body.particles.site.iter().all(|s| s[0] < 2));
        assert!(pieces[1].body.particles.site.iter().all(|s| s[0] >= 2));
        for piece in &pieces {
            assert_eq!(components(&piece.body).count, 1);
            assert_eq!(
                piece.body.spring_table,
                SpringTable::build(piece.body.particle_count(), &piece.body.springs.ends).unwrap()
            );
        }
    }

    #[test]
    fn patches_follow_their_particles_and_crack_faces_appear() {
        use acme_shape::{RasterOptions, Solid, Sphere};
        let solid = Solid::from_shell(Sphere::new(Vector::ZERO, 0.05).unwrap());
        let grid = solid
            .rasterize(&RasterOptions {
                cells: 9,
                ..Default::default()
            })
            .unwrap();
        let m = Material::builder("ball")
            .density(1000.0)
            .young_modulus(1e6)
            .build()
            .unwrap();
        let mut b = Body::from_grid(&grid, &m, &LatticeOptions::modern()).unwrap();
        b.embed_surface(&solid.surface_patches(grid.cell_size / 2.0).unwrap())
            .unwrap();
        let x_min = b.particles.site.iter().map(|s| s[0]).min().unwrap();
        let cut = crossing(&b, x_min + 4);
        b.remove_springs(&cut).unwrap();
        let c = components(&b);
        assert_eq!(c.count, 2);
        let pieces = split_body(&b, &c).unwrap();
        // Every original patch goes somewhere, plus crack faces on both sides.
        let patches: usize = pieces.iter().map(|p| p.body.surface.len()).sum();
        assert!(
            patches > b.surface.len(),
            "{patches} vs {}",
            b.surface.len()
        );
        let cut_area: Real = pieces
            .iter()
            .flat_map(|p| p.body.surface.reference.iter())
            .filter(|r| r.normal.x.abs() > 0.999 && r.normal.y == 0.0 && r.normal.z == 0.0)
            .map(|r| r.area)
            .sum();
        assert!(cut_area > 0.0);
        // A piece's patches move with it: its centroids in the current configuration equal
        // the parent's for the patches it took unchanged (here nothing has moved).
        for piece in &pieces {
            let cur = piece.body.surface.current_positions(&piece.body.particles);
            for (x, r) in cur.iter().zip(&piece.body.surface.reference) {
                assert!((*x - r.centroid).length() < 1e-12);
            }
        }
    }

    #[test]
    fn bad_components_are_rejected() {
        let b = block([2, 2, 2]);
        let c = Components {
            count: 2,
            label: vec![0, 1, 0, 1, 0, 1, 0, 1],
        };
        assert!(split_body(&b, &c).is_err());
        let c = Components {
            count: 1,
            label: vec![0; 3],
        };
        assert!(split_body(&b, &c).is_err());
    }

    #[test]
    fn shades() {
        assert_eq!(piece_color([100, 100, 100], 0), [100, 100, 100]);
        let light = piece_color([100, 100, 100], 1);
        let dark = piece_color([100, 100, 100], 2);
        assert!(light[0] > 100 && dark[0] < 100);
        // The shade is capped at 70 %: 200·0.3 = 60.
        assert_eq!(piece_color([200, 200, 200], 40), [60, 60, 60]);
    }
}
