//! The exact surface a body carries (MODEL.md §4): a shape's surface patches tied to the
//! lattice, so they move as it deforms and a force on them spreads back to the particles.
//!
//! # Dual cells and weights
//! A dual cell is the cube (square in 2D) whose 8 (4) corners are lattice sites; the dual cell
//! with lower corner site c spans `[X(c), X(c) + l)` per axis, X the sites' reference
//! positions. The shape's patches are merged per dual cell (summed area, area-weighted
//! centroid, normalised area-weighted normal), except that patches whose normals differ by
//! 60° or more stay apart (a cube's edge, the two walls of a thin shell), so each side keeps
//! its own normal. Each merged patch is tied to the corners of its dual cell by trilinear
//! (bilinear in 2D) weights `w_i`, and its current centroid is `x = X + Σ w_i (x_i − X_i)`.
//! The weights sum to 1 and reproduce affine motion, so a rigid motion of the lattice moves
//! the patches rigidly; a force f on a patch spreads as `w_i f`, which has the same sum and,
//! because `x = Σ w_i x_i`, the same torque.
//!
//! # Missing corners ([`PatchBinding`])
//! Near the surface a dual cell may lack corner particles. Then the patch is tied to the
//! nearest complete dual cell among the 8 (2D) or 26 (3D) around it, with the trilinear
//! weights extrapolated to the patch's position: still summing to 1 and still exact for
//! affine motion. If none is complete, the weights of the present corners are renormalised
//! to sum to 1 and then corrected by the least change (in the sum of squares) that makes them
//! reproduce the patch's position and affine motion exactly ([`PatchBinding::Fitted`]; the
//! present corners must span the dimension, at least 4 not in a plane in 3D). Otherwise they
//! stay renormalised (translation is still exact, rotation only approximately followed, and
//! the torque of a spread force is off by the offset). If no corner is present at all, the
//! patch follows the nearest particle. Unused corner slots carry weight 0 (and, in 2D, slots 4–7
//! always do).

use acme_shape::{Dim, Real, SurfacePatch, Vector};
use glam::DMat3;
use serde::{Deserialize, Serialize};

use crate::body::site_position;
use crate::error::finite;
use crate::particles::{SiteIndex, add};
use crate::{CoreError, Particles};

/// Patches whose normals are closer than this (cos 60°) merge within a dual cell.
const MERGE_COS: Real = 0.5;

/// How a patch is tied to the lattice (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PatchBinding {
    /// Trilinear weights in its own, complete dual cell.
    Trilinear,
    /// Extrapolated trilinear weights of the nearest complete dual cell.
    Extrapolated,
    /// Weights of the present corners of its own dual cell, renormalised and then corrected by
    /// the least change that makes them exact for affine motion (see the module docs).
    Fitted,
    /// Renormalised weights of the present corners of its own dual cell (when they do not
    /// span the lattice's dimension, so no affine fit exists).
    Renormalised,
    /// Weight 1 on the nearest particle.
    NearestParticle,
}

/// A shape's surface embedded in a lattice, one entry per patch in every array.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EmbeddedSurface {
    /// The merged patches in the reference configuration.
    pub reference: Vec<SurfacePatch>,
    /// The particles each patch is tied to (slots with weight 0 are unused).
    pub corners: Vec<[u32; 8]>,
    /// The weights, summing to 1.
    pub weights: Vec<[Real; 8]>,
    /// Gradients of the weights with respect to the reference position (1/m), for the local
    /// deformation gradient that turns the normals and areas.
    pub gradients: Vec<[Vector; 8]>,
    /// How each patch is tied.
    pub binding: Vec<PatchBinding>,
    /// Planar or spatial.
    pub dim: Dim,
    /// Reference position of site (0, 0, 0), as the body's.
    pub lattice_origin: Vector,
    /// Lattice spacing l.
    pub cell_size: Real,
}

impl EmbeddedSurface {
    /// A surface with no patches.
    #[must_use]
    pub fn empty(dim: Dim, lattice_origin: Vector, cell_size: Real) -> Self {
        Self {
            reference: Vec::new(),
            corners: Vec::new(),
            weights: Vec::new(),
            gradients: Vec::new(),
            binding: Vec::new(),
            dim,
            lattice_origin,
            cell_size,
        }
    }

    /// Number of patches.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.reference.len()
    }

    /// True when there are no patches.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.reference.is_empty()
    }

    /// Total reference area (length in 2D).
    #[must_use]
    pub fn total_area(&self) -> Real {
        self.reference.iter().map(|p| p.area).sum()
    }

    /// Merges patches per dual cell of the lattice with site (0, 0, 0) at `lattice_origin`
    /// and spacing `cell_size` (see the module docs). The output is ordered by dual cell
    /// (z, then y, then x), then by first appearance.
    ///
    /// # Errors
    /// [`CoreError::NotFinite`] for a non-finite centroid, normal or area;
    /// [`CoreError::NotPositive`] for a negative area or a zero normal.
    pub fn merge_patches(
        patches: &[SurfacePatch],
        dim: Dim,
        lattice_origin: Vector,
        cell_size: Real,
    ) -> Result<Vec<SurfacePatch>, CoreError> {
        for p in patches {
            for c in p.centroid.to_array() {
                finite("patch centroid", c)?;
            }
            for c in p.normal.to_array() {
                finite("patch normal", c)?;
            }
            finite("patch area", p.area)?;
            if p.area < 0.0 {
                return Err(CoreError::NotPositive {
                    field: "patch area",
                    value: p.area,
                });
            }
            if p.normal.length_squared() == 0.0 {
                return Err(CoreError::NotPositive {
                    field: "patch normal length",
                    value: 0.0,
                });
            }
        }
        let mut keyed: Vec<([i64; 3], usize)> = patches
            .iter()
            .enumerate()
            .map(|(i, p)| (dual_cell(p.centroid, dim, lattice_origin, cell_size), i))
            .collect();
        // (cell, index) pairs are unique, so an unstable sort is deterministic.
        keyed.sort_unstable_by_key(|&([x, y, z], i)| ([z, y, x], i));
        let mut out = Vec::new();
        let mut groups: Vec<(Real, Vector, Vector, Vector, Vector, usize)> = Vec::new();
        let mut start = 0;
        while start < keyed.len() {
            let key = keyed[start].0;
            let mut end = start;
            while end < keyed.len() && keyed[end].0 == key {
                end += 1;
            }
            // Greedy groups by normal within the dual cell: (area, area·centroid, area·normal,
            // first normal, centroid sum, count).
            groups.clear();
            for &(_, i) in &keyed[start..end] {
                let p = &patches[i];
                let n = p.normal.normalize();
                let slot = groups.iter().position(|g| {
                    let dir = if g.2.length_squared() > 0.0 {
                        g.2.normalize()
                    } else {
                        g.3
                    };
                    dir.dot(n) >= MERGE_COS
                });
                let g = match slot {
                    Some(s) => &mut groups[s],
                    None => {
                        groups.push((0.0, Vector::ZERO, Vector::ZERO, n, Vector::ZERO, 0));
                        groups.last_mut().unwrap_or_else(|| unreachable!())
                    }
                };
                g.0 += p.area;
                g.1 += p.area * p.centroid;
                g.2 += p.area * n;
                g.4 += p.centroid;
                g.5 += 1;
            }
            for &(area, moment, normal, first, sum, count) in &groups {
                out.push(SurfacePatch {
                    centroid: if area > 0.0 {
                        moment / area
                    } else {
                        sum / count as Real
                    },
                    normal: normal.try_normalize().unwrap_or(first),
                    area,
                });
            }
            start = end;
        }
        Ok(out)
    }

    /// Merges `patches` per dual cell and ties them to `particles` (see the module docs).
    ///
    /// # Errors
    /// As [`merge_patches`](Self::merge_patches).
    pub(crate) fn build(
        patches: &[SurfacePatch],
        particles: &Particles,
        dim: Dim,
        lattice_origin: Vector,
        cell_size: Real,
    ) -> Result<Self, CoreError> {
        let reference = Self::merge_patches(patches, dim, lattice_origin, cell_size)?;
        let index = SiteIndex::new(&particles.site);
        let mut s = Self::empty(dim, lattice_origin, cell_size);
        for patch in &reference {
            let (corners, weights, gradients, binding) = bind(
                patch.centroid,
                particles,
                &index,
                dim,
                lattice_origin,
                cell_size,
            );
            s.corners.push(corners);
            s.weights.push(weights);
            s.gradients.push(gradients);
            s.binding.push(binding);
        }
        s.reference = reference;
        Ok(s)
    }

    fn reference_corner(&self, particles: &Particles, p: u32) -> Vector {
        site_position(
            self.lattice_origin,
            self.cell_size,
            particles.site[p as usize],
        )
    }

    /// Current centroid of patch `patch`: `X + Σ w_i (x_i − X_i)`.
    ///
    /// # Panics
    /// If `patch` is not a patch index or `particles` is not the body's.
    #[must_use]
    pub fn current_position(&self, patch: usize, particles: &Particles) -> Vector {
        let mut x = self.reference[patch].centroid;
        for (&c, &w) in self.corners[patch].iter().zip(&self.weights[patch]) {
            if w != 0.0 {
                x += w * (particles.position[c as usize] - self.reference_corner(particles, c));
            }
        }
        x
    }

    /// Current centroids of all patches.
    #[must_use]
    pub fn current_positions(&self, particles: &Particles) -> Vec<Vector> {
        (0..self.len())
            .map(|k| self.current_position(k, particles))
            .collect()
    }

    /// Local deformation gradient at patch `patch`: `F = I + Σ (x_i − X_i) ⊗ ∇w_i`.
    ///
    /// # Panics
    /// As [`current_position`](Self::current_position).
    #[must_use]
    pub fn deformation_gradient(&self, patch: usize, particles: &Particles) -> DMat3 {
        let mut f = DMat3::IDENTITY;
        for ((&c, &w), &g) in self.corners[patch]
            .iter()
            .zip(&self.weights[patch])
            .zip(&self.gradients[patch])
        {
            if w != 0.0 || g != Vector::ZERO {
                let u = particles.position[c as usize] - self.reference_corner(particles, c);
                // Column j of u ⊗ g is u·g_j.
                f += DMat3::from_cols(u * g.x, u * g.y, u * g.z);
            }
        }
        f
    }

    /// Patch `patch` in the current configuration: centroid as
    /// [`current_position`](Self::current_position), normal and area turned and stretched by
    /// the local deformation gradient (Nanson: `n a = cof(F) N A`).
    ///
    /// # Panics
    /// As [`current_position`](Self::current_position).
    #[must_use]
    pub fn current_patch(&self, patch: usize, particles: &Particles) -> SurfacePatch {
        let f = self.deformation_gradient(patch, particles);
        let cof = DMat3::from_cols(
            f.y_axis.cross(f.z_axis),
            f.z_axis.cross(f.x_axis),
            f.x_axis.cross(f.y_axis),
        );
        let r = &self.reference[patch];
        let na = cof * r.normal;
        let stretch = na.length();
        SurfacePatch {
            centroid: self.current_position(patch, particles),
            normal: if stretch > 0.0 {
                na / stretch
            } else {
                r.normal
            },
            area: r.area * stretch,
        }
    }

    /// All patches in the current configuration (on rayon above 2048 patches, with the
    /// `parallel` feature; each patch is computed alone, so the result is the serial one).
    #[must_use]
    pub fn current_patches(&self, particles: &Particles) -> Vec<SurfacePatch> {
        #[cfg(feature = "parallel")]
        if self.len() > 2048 {
            use rayon::prelude::*;
            return (0..self.len())
                .into_par_iter()
                .map(|k| self.current_patch(k, particles))
                .collect();
        }
        (0..self.len())
            .map(|k| self.current_patch(k, particles))
            .collect()
    }

    /// As [`current_patches`](Self::current_patches), into `out` (its contents replaced, its
    /// memory reused: a step that asks every pass allocates nothing once warm).
    pub fn current_patches_into(&self, particles: &Particles, out: &mut Vec<SurfacePatch>) {
        out.clear();
        #[cfg(feature = "parallel")]
        if self.len() > 2048 {
            use rayon::prelude::*;
            (0..self.len())
                .into_par_iter()
                .map(|k| self.current_patch(k, particles))
                .collect_into_vec(out);
            return;
        }
        out.extend((0..self.len()).map(|k| self.current_patch(k, particles)));
    }

    /// Adds the share `w_i · force` of a force acting on patch `patch` to each of its
    /// particles in `out_forces` (indexed by particle).
    ///
    /// # Panics
    /// If `patch` is not a patch index or `out_forces` is shorter than the particle count.
    pub fn spread(&self, patch: usize, force: Vector, out_forces: &mut [Vector]) {
        for (&c, &w) in self.corners[patch].iter().zip(&self.weights[patch]) {
            if w != 0.0 {
                out_forces[c as usize] += w * force;
            }
        }
    }
}

/// Corrects renormalised weights `w` (and their gradients `g`) over the present corners
/// `sites` (slot, reference position) by the least change that makes them exact for affine
/// motion: `Σ w_n X_n = x` and `Σ X_n ⊗ ∇w_n = I`, keeping `Σ w_n = 1` and `Σ ∇w_n = 0`.
/// With `Y_n = X_n − X̄` and `M = Σ Y_n Y_nᵀ`, the changes are `δw_n = Y_n·M⁻¹ r` and
/// `δ∇w_n = Kᵀ Y_n`, `K = M⁻¹ (I − Σ X_n ⊗ ∇w_n)`. Returns false (changing nothing) when the
/// corners do not span the lattice's dimension (M singular).
fn fit_affine(
    sites: &[(usize, Vector)],
    x: Vector,
    dim: Dim,
    w: &mut [Real; 8],
    g: &mut [Vector; 8],
) -> bool {
    if sites.len() < dim.count() + 1 {
        return false;
    }
    let mean = sites.iter().map(|(_, p)| *p).sum::<Vector>() / sites.len() as Real;
    let mut m = DMat3::ZERO;
    let (mut r, mut g0) = (x, DMat3::ZERO);
    for &(n, p) in sites {
        let y = p - mean;
        m += DMat3::from_cols(y * y.x, y * y.y, y * y.z);
        r -= w[n] * p;
        g0 += DMat3::from_cols(p * g[n].x, p * g[n].y, p * g[n].z);
    }
    let mut target = DMat3::IDENTITY - g0;
    if dim == Dim::Two {
        // The plane's z row and column are not fitted.
        m.z_axis = Vector::Z;
        m.x_axis.z = 0.0;
        m.y_axis.z = 0.0;
        r.z = 0.0;
        target.z_axis = Vector::Z;
        target.x_axis.z = 0.0;
        target.y_axis.z = 0.0;
    }
    // Well conditioned in units of the cell: the spread of the corners, cubed.
    let scale = (m.x_axis.x + m.y_axis.y + m.z_axis.z).max(Real::MIN_POSITIVE);
    let det = m.determinant();
    if !(det.is_finite() && det.abs() > 1e-6 * scale.powi(3)) {
        return false;
    }
    let inv = m.inverse();
    let lambda = inv * r;
    let k = inv * target;
    let kt = k.transpose();
    for &(n, p) in sites {
        let y = p - mean;
        w[n] += y.dot(lambda);
        g[n] += kt * y;
        if dim == Dim::Two {
            g[n].z = 0.0;
        }
    }
    true
}

/// Dual cell holding a reference point.
fn dual_cell(x: Vector, dim: Dim, origin: Vector, l: Real) -> [i64; 3] {
    let r = (x - origin) / l;
    let z = match dim {
        Dim::Two => 0,
        Dim::Three => r.z.floor() as i64,
    };
    [r.x.floor() as i64, r.y.floor() as i64, z]
}

/// Site offsets of a dual cell's corners from its lower corner, in the order of
/// [`EmbeddedSurface::corners`] and of [`trilinear`]'s weights: 8 in 3D, the first 4 in 2D.
#[must_use]
pub fn corner_offsets(dim: Dim) -> &'static [[i32; 3]] {
    const C3: [[i32; 3]; 8] = [
        [0, 0, 0],
        [1, 0, 0],
        [0, 1, 0],
        [1, 1, 0],
        [0, 0, 1],
        [1, 0, 1],
        [0, 1, 1],
        [1, 1, 1],
    ];
    match dim {
        Dim::Two => &C3[..4],
        Dim::Three => &C3,
    }
}

/// Trilinear (bilinear in 2D) weights of a dual cell's corners ([`corner_offsets`]) and their
/// spatial gradients at local coordinate ξ (in cells; may lie outside [0, 1], which
/// extrapolates), for a cell of edge `l`. The weights sum to 1 and reproduce affine fields.
///
/// ```
/// use acme_core::trilinear;
/// use acme_shape::{Dim, Vector};
/// let (w, _) = trilinear(Vector::splat(0.5), Dim::Three, 1.0);
/// assert!(w.iter().all(|&w| (w - 0.125).abs() < 1e-15));
/// ```
#[must_use]
pub fn trilinear(xi: Vector, dim: Dim, l: Real) -> ([Real; 8], [Vector; 8]) {
    let mut w = [0.0; 8];
    let mut g = [Vector::ZERO; 8];
    let d = dim.count();
    for (n, q) in corner_offsets(dim).iter().enumerate() {
        let f: [Real; 3] = [0, 1, 2].map(|a| {
            if a >= d {
                1.0
            } else if q[a] == 1 {
                xi[a]
            } else {
                1.0 - xi[a]
            }
        });
        let df: [Real; 3] = [0, 1, 2].map(|a| {
            if a >= d {
                0.0
            } else if q[a] == 1 {
                1.0 / l
            } else {
                -1.0 / l
            }
        });
        w[n] = f[0] * f[1] * f[2];
        g[n] = Vector::new(
            df[0] * f[1] * f[2],
            f[0] * df[1] * f[2],
            f[0] * f[1] * df[2],
        );
    }
    (w, g)
}

type Binding = ([u32; 8], [Real; 8], [Vector; 8], PatchBinding);

fn bind(
    x: Vector,
    particles: &Particles,
    index: &SiteIndex,
    dim: Dim,
    origin: Vector,
    l: Real,
) -> Binding {
    let cell = dual_cell(x, dim, origin, l).map(|c| c as i32);
    let offsets = corner_offsets(dim);
    let corners_of = |c: [i32; 3]| -> [Option<u32>; 8] {
        let mut found = [None; 8];
        for (f, &q) in found.iter_mut().zip(offsets) {
            *f = index.get(add(c, q));
        }
        found
    };
    let local = |c: [i32; 3]| (x - site_position(origin, l, c)) / l;
    // All used corners present: the corner list, unused 2D slots repeating the first corner.
    let complete = |found: &[Option<u32>; 8]| -> Option<[u32; 8]> {
        let mut out = [0u32; 8];
        for (slot, f) in out.iter_mut().zip(&found[..offsets.len()]) {
            *slot = (*f)?;
        }
        let first = out[0];
        for slot in &mut out[offsets.len()..] {
            *slot = first;
        }
        Some(out)
    };

    let own = corners_of(cell);
    if let Some(corners) = complete(&own) {
        let (w, g) = trilinear(local(cell), dim, l);
        return (corners, w, g, PatchBinding::Trilinear);
    }

    // Nearest complete neighbouring dual cell, by the distance from x to the cell's box (in
    // cells, squared); ties go to the first in z, y, x order.
    let zs: &[i32] = match dim {
        Dim::Two => &[0],
        Dim::Three => &[-1, 0, 1],
    };
    let mut candidates = [(Real::INFINITY, [0i32; 3]); 26];
    let mut count = 0;
    for &dz in zs {
        for dy in -1..=1 {
            for dx in -1..=1 {
                if (dx, dy, dz) == (0, 0, 0) {
                    continue;
                }
                let c = add(cell, [dx, dy, dz]);
                let xi = local(c);
                let outside: Real = (0..dim.count())
                    .map(|a| {
                        let e = (-xi[a]).max(xi[a] - 1.0).max(0.0);
                        e * e
                    })
                    .sum();
                candidates[count] = (outside, c);
                count += 1;
            }
        }
    }
    // Nearest first (usually the first or second is complete): select, don't sort.
    let candidates = &mut candidates[..count];
    for _ in 0..count {
        let (best, _) =
            candidates
                .iter()
                .enumerate()
                .fold(
                    (0, Real::INFINITY),
                    |(bi, bd), (i, &(d, _))| {
                        if d < bd { (i, d) } else { (bi, bd) }
                    },
                );
        let (distance, c) = candidates[best];
        if distance == Real::INFINITY {
            break;
        }
        candidates[best].0 = Real::INFINITY;
        if let Some(corners) = complete(&corners_of(c)) {
            let (w, g) = trilinear(local(c), dim, l);
            return (corners, w, g, PatchBinding::Extrapolated);
        }
    }

    // Renormalised weights over the present corners of the own cell.
    let (w, g) = trilinear(local(cell), dim, l);
    let own = &own[..offsets.len()];
    let present: Real = own
        .iter()
        .zip(&w)
        .filter(|(f, _)| f.is_some())
        .map(|(_, &w)| w)
        .sum();
    let first = own.iter().flatten().next().copied();
    if let Some(first) = first
        && present > 0.0
    {
        let mut corners = [first; 8];
        let mut weights = [0.0; 8];
        let mut grads = [Vector::ZERO; 8];
        let gsum: Vector = own
            .iter()
            .zip(&g)
            .filter(|(f, _)| f.is_some())
            .map(|(_, &g)| g)
            .sum();
        for (n, f) in own.iter().enumerate() {
            if let Some(p) = *f {
                corners[n] = p;
                weights[n] = w[n] / present;
                // Gradient of w_n / Σ w: (g_n − w̃_n Σ g) / Σ w.
                grads[n] = (g[n] - weights[n] * gsum) / present;
            }
        }
        let sites: Vec<(usize, Vector)> = own
            .iter()
            .enumerate()
            .filter(|(_, f)| f.is_some())
            .map(|(n, _)| (n, site_position(origin, l, add(cell, offsets[n]))))
            .collect();
        if fit_affine(&sites, x, dim, &mut weights, &mut grads) {
            return (corners, weights, grads, PatchBinding::Fitted);
        }
        return (corners, weights, grads, PatchBinding::Renormalised);
    }

    // Follow the nearest particle.
    let nearest = (0..particles.len())
        .min_by(|&a, &b| {
            let da = (site_position(origin, l, particles.site[a]) - x).length_squared();
            let db = (site_position(origin, l, particles.site[b]) - x).length_squared();
            da.total_cmp(&db)
        })
        .unwrap_or(0) as u32;
    let mut weights = [0.0; 8];
    weights[0] = 1.0;
    (
        [nearest; 8],
        weights,
        [Vector::ZERO; 8],
        PatchBinding::NearestParticle,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Renormalised trilinear weights of `x` over the corners of the unit dual cell at the
    /// origin that are `present` (slot order of `corner_offsets`).
    fn renormalised(x: Vector, dim: Dim, present: &[usize]) -> ([Real; 8], [Vector; 8]) {
        let (w0, g0) = trilinear(x, dim, 1.0);
        let total: Real = present.iter().map(|&n| w0[n]).sum();
        let gsum: Vector = present.iter().map(|&n| g0[n]).sum();
        let (mut w, mut g) = ([0.0; 8], [Vector::ZERO; 8]);
        for &n in present {
            w[n] = w0[n] / total;
            g[n] = (g0[n] - w[n] * gsum) / total;
        }
        (w, g)
    }

    fn sites(dim: Dim, present: &[usize]) -> Vec<(usize, Vector)> {
        let offsets = corner_offsets(dim);
        present
            .iter()
            .map(|&n| {
                let o = offsets[n];
                (n, Vector::new(o[0] as Real, o[1] as Real, o[2] as Real))
            })
            .collect()
    }

    fn check_exact(dim: Dim, present: &[usize], x: Vector) {
        let (mut w, mut g) = renormalised(x, dim, present);
        let s = sites(dim, present);
        assert!(
            fit_affine(&s, x, dim, &mut w, &mut g),
            "{present:?} span the dimension"
        );
        let sum: Real = w.iter().sum();
        let at: Vector = s.iter().map(|&(n, p)| w[n] * p).sum();
        let gsum: Vector = g.iter().copied().sum();
        let mut grad = DMat3::ZERO;
        for &(n, p) in &s {
            grad += DMat3::from_cols(p * g[n].x, p * g[n].y, p * g[n].z);
        }
        let identity = match dim {
            Dim::Two => DMat3::from_diagonal(Vector::new(1.0, 1.0, 0.0)),
            Dim::Three => DMat3::IDENTITY,
        };
        assert!((sum - 1.0).abs() < 1e-12, "Σw = {sum}");
        assert!((at - x).length() < 1e-12, "Σ w X = {at}, x = {x}");
        assert!(gsum.length() < 1e-12, "Σ∇w = {gsum}");
        assert!(grad.abs_diff_eq(identity, 1e-12), "Σ X ⊗ ∇w = {grad}");
    }

    #[test]
    fn fitted_weights_reproduce_affine_motion() {
        // A corner missing, and three; points inside and just outside the cell.
        for x in [Vector::new(0.3, 0.6, 0.2), Vector::new(0.9, 0.1, 1.2)] {
            check_exact(Dim::Three, &[0, 1, 2, 3, 4, 5, 6], x);
            check_exact(Dim::Three, &[0, 1, 2, 4, 7], x);
            check_exact(Dim::Two, &[0, 1, 3], Vector::new(x.x, x.y, 0.0));
        }
    }

    #[test]
    fn corners_in_a_plane_are_not_fitted() {
        let present = [0, 1, 2, 3];
        let x = Vector::new(0.3, 0.6, 0.2);
        let (mut w, mut g) = renormalised(x, Dim::Three, &present);
        let before = (w, g);
        // Slots 0–3 are the cell's z = 0 face.
        let s = sites(Dim::Three, &present);
        assert!(!fit_affine(&s, x, Dim::Three, &mut w, &mut g));
        assert_eq!((w, g), before);
        // Three corners never span 3D.
        let three = sites(Dim::Three, &[0, 1, 2]);
        assert!(!fit_affine(&three, x, Dim::Three, &mut w, &mut g));
    }
}
