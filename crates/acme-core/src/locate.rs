//! Where a point lies in a body's deformed lattice: the dual cell that holds it and the
//! reference (undeformed) point it maps back to.
//!
//! A body's exact shape is its *reference* surface; once the lattice deforms, the question
//! "how deep inside this body is that point" is answered in the reference frame: the point is
//! carried back through the trilinear map of the lattice cell that holds it,
//! `x = Σ w_c(ξ)·x_c`, which puts it at `X = lattice_origin + (s + ξ)·l` (s the cell's lower
//! site). The contact backstop between bodies and the pass-through measure both read depths
//! this way (docs/contact.md §8e).

use std::collections::HashMap;

use acme_shape::{Dim, Real, Vector};
use glam::DMat3;

use crate::Body;
use crate::surface::{corner_offsets, trilinear};

/// A point located in a lattice cell of a body ([`CellLocator::locate_near`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellPoint {
    /// The cell's corner particles, in [`corner_offsets`] order (the first `count` are used).
    pub corners: [u32; 8],
    /// Their trilinear weights at the point: in [0, 1], summing to 1, `Σ w_c·x_c = x`.
    pub weights: [Real; 8],
    /// Corners in use: 8 in 3D, 4 in 2D.
    pub count: usize,
    /// The point in the body's reference (undeformed) frame (z = 0 in 2D).
    pub reference: Vector,
    /// The inverse transpose of the cell's map `J = ∂x/∂ξ` (ξ in cells): a reference-frame
    /// gradient `n` becomes the current-frame gradient `l·J⁻ᵀ·n`.
    pub inverse_transpose: DMat3,
}

/// A body's sites hashed to its particles, to locate points in its deformed lattice.
///
/// Built once per body; [`CellLocator::is_current`] says whether the body's particles still
/// match (a split or an edit gives a body new particles).
///
/// ```
/// use acme_core::{Body, CellLocator, LatticeOptions, Material, Vector};
/// use acme_core::statics::block_grid;
/// use acme_shape::Dim;
///
/// let rubber = Material::builder("rubber").density(1100.0).young_modulus(1e7).build()?;
/// let grid = block_grid(Dim::Three, [3, 3, 3], 0.01);
/// let mut body = Body::from_grid(&grid, &rubber, &LatticeOptions::modern())?;
/// // Stretch the block by 10 % along x: a point keeps its reference coordinates.
/// let c = body.centre_of_mass();
/// for x in &mut body.particles.position {
///     x.x = c.x + 1.1 * (x.x - c.x);
/// }
/// let locator = CellLocator::new(&body);
/// let x = body.particles.position[0] + Vector::new(0.011, 0.005, 0.005);
/// let at = locator.locate_near(&body, 0, x).expect("inside the first cell");
/// let reference = body.reference_position(0) + Vector::new(0.01, 0.005, 0.005);
/// assert!((at.reference - reference).length() < 1e-12);
/// # Ok::<(), acme_core::CoreError>(())
/// ```
#[derive(Clone, Debug)]
pub struct CellLocator {
    /// Particle count and the sites of the first and last particle when built.
    stamp: (usize, [i32; 3], [i32; 3]),
    sites: HashMap<[i32; 3], u32>,
}

impl CellLocator {
    /// The locator of `body`'s lattice as it is now.
    #[must_use]
    pub fn new(body: &Body) -> Self {
        Self {
            stamp: stamp(body),
            sites: body
                .particles
                .site
                .iter()
                .enumerate()
                .map(|(i, s)| (*s, i as u32))
                .collect(),
        }
    }

    /// Whether `body` still has the particles this locator was built from (same count, same
    /// first and last site): a body that split or was edited needs a new locator.
    #[must_use]
    pub fn is_current(&self, body: &Body) -> bool {
        self.stamp == stamp(body)
    }

    /// The particle at lattice site `site`, if the body has one.
    #[must_use]
    pub fn particle_at(&self, site: [i32; 3]) -> Option<u32> {
        self.sites.get(&site).copied()
    }

    /// The intact cell of `body` (every corner site present, every edge along an axis a
    /// spring) that holds `x`, among the cells that have particle `near` as a corner, with
    /// `x`'s reference point; `None` when no such cell holds it or its map cannot be inverted
    /// there (a cell crushed flat or inverted). `near` is usually a particle of the body within a cell of `x`; an index
    /// out of range gives `None`.
    #[must_use]
    pub fn locate_near(&self, body: &Body, near: u32, x: Vector) -> Option<CellPoint> {
        let dim = body.dim;
        let offsets = corner_offsets(dim);
        let s0 = *body.particles.site.get(near as usize)?;
        for lower_of in offsets {
            let lower = [0, 1, 2].map(|a| s0[a] - lower_of[a]);
            let mut corners = [0u32; 8];
            let mut complete = true;
            for (n, q) in offsets.iter().enumerate() {
                match self.particle_at([lower[0] + q[0], lower[1] + q[1], lower[2] + q[2]]) {
                    Some(c) => corners[n] = c,
                    None => {
                        complete = false;
                        break;
                    }
                }
            }
            // A cell with a cut edge is no longer a piece of the continuum: its corners move
            // apart freely and its map says nothing about where a point is (and, broken
            // fragments folding, two such cells may both claim a point).
            if !complete || !intact(body, &corners, offsets.len()) {
                continue;
            }
            if let Some(at) = invert(body, &corners, lower, x) {
                return Some(at);
            }
        }
        None
    }
}

/// Whether every pair of the first `n` corners that are axis neighbours is joined by a spring.
fn intact(body: &Body, corners: &[u32; 8], n: usize) -> bool {
    (0..n).all(|a| {
        (a + 1..n).filter(|&b| (a ^ b).count_ones() == 1).all(|b| {
            body.spring_table.of(corners[a]).iter().any(|&s| {
                body.springs
                    .ends
                    .get(s as usize)
                    .is_some_and(|e| e.contains(&corners[b]))
            })
        })
    })
}

fn stamp(body: &Body) -> (usize, [i32; 3], [i32; 3]) {
    let s = &body.particles.site;
    (
        s.len(),
        s.first().copied().unwrap_or_default(),
        s.last().copied().unwrap_or_default(),
    )
}

/// Newton on `Σ w(ξ)·x_c = x` from the cell's centre; the point if it lies in the cell
/// (ξ in [0, 1] to 1e-9) where the map is orientation-preserving.
fn invert(body: &Body, corners: &[u32; 8], lower: [i32; 3], x: Vector) -> Option<CellPoint> {
    let dim = body.dim;
    let count = corner_offsets(dim).len();
    let l = body.cell_size;
    let pos = |n: usize| body.particles.position[corners[n] as usize];
    let mut xi = match dim {
        Dim::Two => Vector::new(0.5, 0.5, 0.0),
        Dim::Three => Vector::splat(0.5),
    };
    let mut found = None;
    for _ in 0..12 {
        let (w, g) = trilinear(xi, dim, 1.0);
        let mut at = Vector::ZERO;
        let mut jac = DMat3::ZERO;
        for n in 0..count {
            at += w[n] * pos(n);
            jac += DMat3::from_cols(pos(n) * g[n].x, pos(n) * g[n].y, pos(n) * g[n].z);
        }
        if dim == Dim::Two {
            jac.z_axis.z = l;
        }
        let r = x - at;
        if r.length() < 1e-10 * l {
            found = Some((w, jac));
            break;
        }
        let det = jac.determinant();
        if det.is_nan() || det <= 1e-6 * l * l * l {
            break;
        }
        let mut step = jac.inverse() * r;
        if dim == Dim::Two {
            step.z = 0.0;
        }
        xi += step;
        if !xi.is_finite() || xi.abs().max_element() > 3.0 {
            break;
        }
    }
    let (weights, jac) = found?;
    let tol = 1e-9;
    let inside = (0..dim.count()).all(|a| xi[a] >= -tol && xi[a] <= 1.0 + tol);
    let det = jac.determinant();
    if !inside || det.is_nan() || det <= 0.0 {
        return None;
    }
    let mut reference = body.lattice_origin
        + Vector::new(lower[0] as Real, lower[1] as Real, lower[2] as Real) * l
        + Vector::new(xi.x, xi.y, if dim == Dim::Two { 0.0 } else { xi.z }) * l;
    if dim == Dim::Two {
        reference.z = 0.0;
    }
    Some(CellPoint {
        corners: *corners,
        weights,
        count,
        reference,
        inverse_transpose: jac.inverse().transpose(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::statics::block_grid;
    use crate::{LatticeOptions, Material};

    fn block(dim: Dim) -> Body {
        let m = Material::builder("m")
            .density(1000.0)
            .young_modulus(1e6)
            .build()
            .unwrap();
        let n = [3, 3, if dim == Dim::Two { 1 } else { 3 }];
        Body::from_grid(&block_grid(dim, n, 0.01), &m, &LatticeOptions::modern()).unwrap()
    }

    /// An affine map of the lattice (rotation, stretch, shear) is inverted exactly: the
    /// reference point is the one the map sends to `x`, and the weights reproduce `x`.
    #[test]
    fn an_affine_deformation_is_undone_exactly() {
        for dim in [Dim::Two, Dim::Three] {
            let mut body = block(dim);
            let a = match dim {
                Dim::Two => DMat3::from_cols_array(&[1.2, 0.1, 0.0, -0.3, 0.9, 0.0, 0.0, 0.0, 1.0]),
                Dim::Three => {
                    DMat3::from_cols_array(&[1.2, 0.1, 0.05, -0.3, 0.9, 0.0, 0.1, 0.2, 0.8])
                }
            };
            let shift = Vector::new(0.3, -0.2, 0.1);
            let map = |x: Vector| a * x + shift;
            for p in 0..body.particle_count() {
                body.particles.position[p] = map(body.reference_position(p));
            }
            let locator = CellLocator::new(&body);
            let inside = body.reference_position(0)
                + Vector::new(0.0037, 0.0061, if dim == Dim::Two { 0.0 } else { 0.0042 });
            let x = map(inside);
            let at = locator.locate_near(&body, 0, x).expect("in the first cell");
            assert!((at.reference - inside).length() < 1e-12, "{dim:?}");
            let back: Vector = (0..at.count)
                .map(|n| at.weights[n] * body.particles.position[at.corners[n] as usize])
                .sum();
            assert!((back - x).length() < 1e-12);
            assert!(
                at.weights[..at.count]
                    .iter()
                    .all(|w| (0.0..=1.0).contains(w))
            );
        }
    }

    /// A cell one of whose edges is cut (a broken spring) locates nothing; the cell beside it
    /// still does.
    #[test]
    fn a_cell_with_a_cut_edge_is_not_used() {
        let mut body = block(Dim::Three);
        let x = body.particles.position[0] + Vector::splat(0.005);
        let locator = CellLocator::new(&body);
        assert!(locator.locate_near(&body, 0, x).is_some());
        // The spring along x from particle 0 (site [0, 0, 0]) to site [1, 0, 0].
        let next = locator.particle_at([1, 0, 0]).unwrap();
        let s = body
            .spring_table
            .of(0)
            .iter()
            .copied()
            .find(|&s| body.springs.ends[s as usize].contains(&next))
            .unwrap();
        body.remove_springs(&[s]).unwrap();
        assert!(locator.locate_near(&body, 0, x).is_none());
        let beside = body.particles.position[0] + Vector::new(0.005, 0.015, 0.005);
        let y = locator.particle_at([0, 1, 0]).unwrap();
        assert!(locator.locate_near(&body, y, beside).is_some());
    }

    /// A point outside every cell of the near particle, an inverted cell and a particle index
    /// out of range give no cell.
    #[test]
    fn outside_inverted_or_unknown_gives_none() {
        let mut body = block(Dim::Three);
        let locator = CellLocator::new(&body);
        let far = body.particles.position[0] - Vector::splat(0.005);
        assert!(locator.locate_near(&body, 0, far).is_none());
        assert!(locator.locate_near(&body, 10_000, far).is_none());
        // Mirror the block through x = centre: every cell inverted.
        let c = body.centre_of_mass();
        for x in &mut body.particles.position {
            x.x = 2.0 * c.x - x.x;
        }
        let x = body.particles.position[0] + Vector::new(-0.004, 0.004, 0.004);
        assert!(locator.locate_near(&body, 0, x).is_none());
        assert!(locator.is_current(&body));
    }
}
