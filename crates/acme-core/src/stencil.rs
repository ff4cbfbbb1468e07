//! Stencils: which neighbours a particle is joined to, and with what spring constants
//! (MODEL.md §3, VALIDATION.md §2; docs/lattice.md has the derivations).
//!
//! For central springs under a homogeneous strain the lattice's stiffness tensor is
//! `C_ijkl = (1/(2 l³)) Σ_b k_b r_b² n_i n_j n_k n_l` (each spring counted once per end; a 2D
//! lattice is a plate one cell thick). Central forces force the Cauchy relation C12 = C44, so
//! each stencil has one Poisson's ratio, fixed by its geometry:
//!
//! | stencil | 2D | 3D | ν (2D / 3D) |
//! |---|---|---|---|
//! | [`Axis`](Stencil::Axis) | 4, k = Y·l | 6, k = Y·l | 0 / 0, no shear stiffness |
//! | [`FaceDiagonal`](Stencil::FaceDiagonal) | 4 + 4, k_axis = 2·k_diag = 3Yl/4 | 6 + 12, k = 2Yl/5 | 1/3 / 1/4 |
//! | [`BodyDiagonal`](Stencil::BodyDiagonal) | none | 6 + 12 + 8, k1 = 8Yl/15, k2 = 4Yl/15, k3 = Yl/10 | — / 1/4 |
//!
//! Every stencil's constants make the lattice's Young's modulus along an axis equal to Y; the
//! diagonal stencils are isotropic.

use acme_shape::{Dim, Real};
use serde::{Deserialize, Serialize};

use crate::CoreError;
use crate::error::positive;

/// The neighbour set of the lattice.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Stencil {
    /// The thesis's stencil: the 4 (2D) or 6 (3D) axis neighbours, k = Y·l. Exact for loading
    /// along an axis but with no shear stiffness at all (a block shears into a rhombus at no
    /// energy cost) and ν = 0.
    Axis,
    /// Axis and face-diagonal neighbours: 4 + 4 in 2D with k_axis = 2·k_diag = 3Yl/4, 6 + 12
    /// in 3D with one k = 2Yl/5 on all 18. Isotropic; ν = 1/3 (2D) and 1/4 (3D). The default.
    #[default]
    FaceDiagonal,
    /// 3D only: 6 + 12 + 8 with the body diagonals. Isotropy needs k1 = k2 + 8k3/3 and E = Y
    /// needs k2 + 4k3/3 = 2Yl/5; acme takes k1 = 2·k2 (as the 2D isotropic lattice has), which
    /// gives k1 = 8Yl/15, k2 = 4Yl/15, k3 = Yl/10. ν = 1/4. The stability limit is the same as
    /// 6 + 12's for every such choice (ω_max² = 12·(k2 + 4k3/3)/m).
    BodyDiagonal,
}

/// Spring constants (N/m) of the three families of a stencil; a family the stencil lacks is 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpringConstants {
    /// Axis springs, rest length l.
    pub axis: Real,
    /// Face diagonals, rest length √2·l.
    pub face: Real,
    /// Body diagonals, rest length √3·l.
    pub body: Real,
}

impl SpringConstants {
    /// The constant of the spring along the site offset `o` (|o|² = 1, 2 or 3).
    #[inline]
    #[must_use]
    pub fn for_offset(&self, o: [i32; 3]) -> Real {
        match o[0] * o[0] + o[1] * o[1] + o[2] * o[2] {
            1 => self.axis,
            2 => self.face,
            _ => self.body,
        }
    }
}

/// Stiffening factors of the surface correction (docs/lattice.md §4 derives them).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SurfaceFactors {
    /// For a spring that lies in one free boundary plane (6 + 12: 17/14; 2D 4 + 4: 7/6).
    pub plane: Real,
    /// For a spring that lies in two boundary planes of different axes, i.e. along an edge
    /// (6 + 12: 89/56). 2D has no edges; there it equals `plane`.
    pub edge: Real,
}

impl SurfaceFactors {
    /// The factor of a spring that lies in `planes` boundary planes spanning `axes` distinct
    /// axes: 1, `plane`, `edge` for 0, one, and two planes on two axes. Thinner features (a
    /// sheet one layer thick, whose springs lie in both planes of one axis; a rod one cell
    /// wide) add one `plane − 1` per plane, which is exact for the sheet and not derived
    /// beyond it.
    #[inline]
    #[must_use]
    pub fn factor(&self, planes: u32, axes: u32) -> Real {
        match (planes, axes) {
            (0, _) => 1.0,
            (1, _) => self.plane,
            (2, 2) => self.edge,
            (p, _) => 1.0 + p as Real * (self.plane - 1.0),
        }
    }
}

const AXIS_2D: [[i32; 3]; 2] = [[1, 0, 0], [0, 1, 0]];
const FACE_2D: [[i32; 3]; 4] = [[1, 0, 0], [0, 1, 0], [1, 1, 0], [1, -1, 0]];
const AXIS_3D: [[i32; 3]; 3] = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
const FACE_3D: [[i32; 3]; 9] = [
    [1, 0, 0],
    [0, 1, 0],
    [0, 0, 1],
    [1, 1, 0],
    [1, -1, 0],
    [1, 0, 1],
    [1, 0, -1],
    [0, 1, 1],
    [0, 1, -1],
];
const BODY_3D: [[i32; 3]; 13] = [
    [1, 0, 0],
    [0, 1, 0],
    [0, 0, 1],
    [1, 1, 0],
    [1, -1, 0],
    [1, 0, 1],
    [1, 0, -1],
    [0, 1, 1],
    [0, 1, -1],
    [1, 1, 1],
    [1, 1, -1],
    [1, -1, 1],
    [1, -1, -1],
];

impl Stencil {
    /// `Ok` when the stencil exists in `dim`.
    ///
    /// # Errors
    /// [`CoreError::StencilDim`] for [`Stencil::BodyDiagonal`] in 2D.
    pub fn check(self, dim: Dim) -> Result<(), CoreError> {
        match (self, dim) {
            (Stencil::BodyDiagonal, Dim::Two) => Err(CoreError::StencilDim { stencil: self, dim }),
            _ => Ok(()),
        }
    }

    /// Half of the neighbour offsets (one of each ± pair, the first non-zero coordinate
    /// positive), in the order springs are made: axis, face diagonals, body diagonals.
    ///
    /// # Errors
    /// [`CoreError::StencilDim`] for [`Stencil::BodyDiagonal`] in 2D.
    pub fn forward_offsets(self, dim: Dim) -> Result<&'static [[i32; 3]], CoreError> {
        self.check(dim)?;
        Ok(match (self, dim) {
            (Stencil::Axis, Dim::Two) => &AXIS_2D,
            (Stencil::FaceDiagonal, Dim::Two) => &FACE_2D,
            (Stencil::Axis, Dim::Three) => &AXIS_3D,
            (Stencil::FaceDiagonal, Dim::Three) => &FACE_3D,
            _ => &BODY_3D,
        })
    }

    /// All neighbour offsets (both signs).
    ///
    /// # Errors
    /// [`CoreError::StencilDim`] for [`Stencil::BodyDiagonal`] in 2D.
    pub fn offsets(self, dim: Dim) -> Result<Vec<[i32; 3]>, CoreError> {
        let half = self.forward_offsets(dim)?;
        Ok(half
            .iter()
            .copied()
            .chain(half.iter().map(|o| [-o[0], -o[1], -o[2]]))
            .collect())
    }

    /// Number of neighbours of a particle with all of them present.
    ///
    /// # Errors
    /// [`CoreError::StencilDim`] for [`Stencil::BodyDiagonal`] in 2D.
    pub fn neighbour_count(self, dim: Dim) -> Result<usize, CoreError> {
        Ok(2 * self.forward_offsets(dim)?.len())
    }

    /// The spring constants that make the lattice's Young's modulus `young` at cell size `l`
    /// (see the module table).
    ///
    /// # Errors
    /// Non-finite or non-positive `young` or `l`, or a product Y·l that overflows or
    /// underflows; [`Stencil::BodyDiagonal`] in 2D.
    pub fn spring_constants(
        self,
        dim: Dim,
        young: Real,
        l: Real,
    ) -> Result<SpringConstants, CoreError> {
        self.check(dim)?;
        let yl = positive("young_modulus", young)? * positive("cell_size", l)?;
        // Y·l from finite inputs can still overflow or underflow: name the product.
        positive("spring constant (young_modulus × cell_size)", yl)?;
        Ok(match (self, dim) {
            (Stencil::Axis, _) => SpringConstants {
                axis: yl,
                face: 0.0,
                body: 0.0,
            },
            (Stencil::FaceDiagonal, Dim::Two) => SpringConstants {
                axis: 0.75 * yl,
                face: 0.375 * yl,
                body: 0.0,
            },
            (Stencil::FaceDiagonal, Dim::Three) => SpringConstants {
                axis: 0.4 * yl,
                face: 0.4 * yl,
                body: 0.0,
            },
            (Stencil::BodyDiagonal, _) => SpringConstants {
                axis: 8.0 * yl / 15.0,
                face: 4.0 * yl / 15.0,
                body: yl / 10.0,
            },
        })
    }

    /// The lattice's cubic stiffness constants `(C11, C12, C44)` in Pa (2D: a plate one cell
    /// thick, and C44 is the in-plane shear constant C66), from the closed forms of
    /// VALIDATION.md §2: 3D `C11 = (k1 + 2k2 + 4k3/3)/l`, `C12 = C44 = (k2 + 4k3/3)/l`; 2D
    /// `C11 = (k1 + k2)/l`, `C12 = C66 = k2/l`.
    ///
    /// # Errors
    /// As [`spring_constants`](Self::spring_constants).
    pub fn effective_constants(
        self,
        dim: Dim,
        young: Real,
        l: Real,
    ) -> Result<(Real, Real, Real), CoreError> {
        let k = self.spring_constants(dim, young, l)?;
        Ok(match dim {
            Dim::Three => {
                let c12 = (k.face + 4.0 * k.body / 3.0) / l;
                ((k.axis + 2.0 * k.face + 4.0 * k.body / 3.0) / l, c12, c12)
            }
            Dim::Two => ((k.axis + k.face) / l, k.face / l, k.face / l),
        })
    }

    /// The Poisson's ratio the stencil implies (for uniaxial stress along a lattice axis):
    /// 0 for [`Axis`](Stencil::Axis), 1/4 for the 3D diagonal stencils and 1/3 for the 2D one
    /// (plane stress). 3D: `C12/(C11 + C12)`; 2D: `C12/C11`.
    ///
    /// # Errors
    /// [`CoreError::StencilDim`] for [`Stencil::BodyDiagonal`] in 2D.
    pub fn poisson_ratio(self, dim: Dim) -> Result<Real, CoreError> {
        let (c11, c12, _) = self.effective_constants(dim, 1.0, 1.0)?;
        Ok(match dim {
            Dim::Three => c12 / (c11 + c12),
            Dim::Two => c12 / c11,
        })
    }

    /// `Σ k r²` (N·m) over the springs of one site that cross a lattice plane normal to the
    /// last axis (z in 3D, y in 2D): the quantity that turns a fracture energy into a
    /// breaking strain, `G_c = s0² · Σ k r² / (2 l²)` (VALIDATION.md §5).
    ///
    /// # Errors
    /// As [`spring_constants`](Self::spring_constants).
    pub fn crossing_stiffness(self, dim: Dim, young: Real, l: Real) -> Result<Real, CoreError> {
        let k = self.spring_constants(dim, young, l)?;
        let normal = dim.count() - 1;
        Ok(self
            .offsets(dim)?
            .iter()
            .filter(|o| o[normal] > 0)
            .map(|&o| k.for_offset(o) * norm2(o) * l * l)
            .sum())
    }

    /// The surface-correction factors, derived from the stencil (docs/lattice.md §4).
    ///
    /// Under uniaxial stress σ along an axis x lying in a free face with normal m, the lattice
    /// strain is ε̂ = diag(1, −ν, −ν)·ε and the springs' share of σ_xx is
    /// `w_b = k_b r_b² n_x² (n·ε̂·n)`. A particle in the face lacks the springs with `n_m > 0`
    /// (deficit `D = Σ_{n_m>0} w_b`) and keeps the in-plane ones (`W = Σ_{n_m=0} w_b`), so
    /// stiffening the in-plane springs by `1 + D/W` restores its share. An edge particle
    /// (faces m1, m2) lacks `Σ_{n_m1>0 ∨ n_m2>0} w_b`; its springs in one face already carry
    /// that face's factor, and the factor of its springs in both faces makes up the rest.
    ///
    /// # Errors
    /// [`CoreError::StencilDim`] for [`Stencil::BodyDiagonal`] in 2D.
    pub fn surface_factors(self, dim: Dim) -> Result<SurfaceFactors, CoreError> {
        let k = self.spring_constants(dim, 1.0, 1.0)?;
        let nu = self.poisson_ratio(dim)?;
        let offsets = self.offsets(dim)?;
        // Share of σ_xx (x = axis 0) of the spring along offset o, up to a common factor.
        let share = |o: [i32; 3]| {
            let (x, y, z) = (o[0] as Real, o[1] as Real, o[2] as Real);
            k.for_offset(o) * x * x * (x * x - nu * (y * y + z * z)) / norm2(o)
        };
        let sum = |pred: &dyn Fn([i32; 3]) -> bool| -> Real {
            offsets
                .iter()
                .filter(|&&o| pred(o))
                .map(|&o| share(o))
                .sum()
        };
        let m = dim.count() - 1;
        let deficit = sum(&|o| o[m] > 0);
        let in_plane = sum(&|o| o[m] == 0);
        let plane = 1.0 + deficit / in_plane;
        let edge = match dim {
            Dim::Two => plane,
            Dim::Three => {
                let deficit = sum(&|o| o[1] > 0 || o[2] > 0);
                let both = sum(&|o| o[1] == 0 && o[2] == 0);
                let single = sum(&|o| (o[2] == 0 && o[1] < 0) || (o[1] == 0 && o[2] < 0));
                1.0 + (deficit - (plane - 1.0) * single) / both
            }
        };
        Ok(SurfaceFactors { plane, edge })
    }
}

#[inline]
fn norm2(o: [i32; 3]) -> Real {
    (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) as Real
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Real, b: Real) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }

    #[test]
    fn constants_match_the_validation_table() {
        let (y, l) = (1e7, 0.01);
        // 6 + 12, k = 2El/5: C11 = 6E/5, C12 = C44 = 2E/5.
        let (c11, c12, c44) = Stencil::FaceDiagonal
            .effective_constants(Dim::Three, y, l)
            .unwrap();
        assert!(close(c11, 1.2 * y) && close(c12, 0.4 * y) && close(c44, 0.4 * y));
        // E_[100] = (C11 − C12)(C11 + 2C12)/(C11 + C12) = Y for every stencil.
        for s in [Stencil::Axis, Stencil::FaceDiagonal, Stencil::BodyDiagonal] {
            let (c11, c12, c44) = s.effective_constants(Dim::Three, y, l).unwrap();
            assert!(
                close((c11 - c12) * (c11 + 2.0 * c12) / (c11 + c12), y),
                "{s:?}"
            );
            assert!(close(c12, c44));
        }
        // 6 + 12 + 8 isotropic: C11 − C12 = 2 C44.
        let (c11, c12, c44) = Stencil::BodyDiagonal
            .effective_constants(Dim::Three, y, l)
            .unwrap();
        assert!(close(c11 - c12, 2.0 * c44));
        // 2D: E_2D = (C11² − C12²)/C11 = Y; isotropic 4 + 4 with k1 = 2 k2.
        for s in [Stencil::Axis, Stencil::FaceDiagonal] {
            let (c11, c12, _) = s.effective_constants(Dim::Two, y, l).unwrap();
            assert!(close((c11 * c11 - c12 * c12) / c11, y), "{s:?}");
        }
        let k = Stencil::FaceDiagonal
            .spring_constants(Dim::Two, y, l)
            .unwrap();
        assert!(close(k.axis, 2.0 * k.face) && close(k.axis, 0.75 * y * l));
    }

    #[test]
    fn poisson_ratios() {
        assert_eq!(Stencil::Axis.poisson_ratio(Dim::Three).unwrap(), 0.0);
        assert_eq!(Stencil::Axis.poisson_ratio(Dim::Two).unwrap(), 0.0);
        assert!(close(
            Stencil::FaceDiagonal.poisson_ratio(Dim::Three).unwrap(),
            0.25
        ));
        assert!(close(
            Stencil::BodyDiagonal.poisson_ratio(Dim::Three).unwrap(),
            0.25
        ));
        assert!(close(
            Stencil::FaceDiagonal.poisson_ratio(Dim::Two).unwrap(),
            1.0 / 3.0
        ));
        assert_eq!(
            Stencil::BodyDiagonal.poisson_ratio(Dim::Two).unwrap_err(),
            CoreError::StencilDim {
                stencil: Stencil::BodyDiagonal,
                dim: Dim::Two
            }
        );
    }

    #[test]
    fn surface_factors_match_the_hand_derivation() {
        // docs/lattice.md §4: 6 + 12: s = 1 + (3/4)/(7/2) = 17/14, edge 1 + 33/56;
        // 4 + 4: s = 1 + k2/(3 k1) = 7/6; 6 + 12 + 8 (k1 = 2k2, k3 = 3k2/8): s = 13/11;
        // axis-only: nothing is missing, 1.
        let f = Stencil::FaceDiagonal.surface_factors(Dim::Three).unwrap();
        assert!(
            close(f.plane, 17.0 / 14.0) && close(f.edge, 89.0 / 56.0),
            "{f:?}"
        );
        let f = Stencil::FaceDiagonal.surface_factors(Dim::Two).unwrap();
        assert!(
            close(f.plane, 7.0 / 6.0) && close(f.edge, 7.0 / 6.0),
            "{f:?}"
        );
        let f = Stencil::BodyDiagonal.surface_factors(Dim::Three).unwrap();
        assert!(close(f.plane, 13.0 / 11.0), "{f:?}");
        // Edge: (t − 1)·4 + (2/11)·(3/2) = 3/2 + 3/8 (units of k2).
        assert!(close(f.edge, 1.0 + (1.875 - 3.0 / 11.0) / 4.0), "{f:?}");
        for dim in [Dim::Two, Dim::Three] {
            let f = Stencil::Axis.surface_factors(dim).unwrap();
            assert_eq!((f.plane, f.edge), (1.0, 1.0));
        }
    }

    #[test]
    fn offsets_are_half_stencils() {
        for (s, dim, n) in [
            (Stencil::Axis, Dim::Two, 4),
            (Stencil::FaceDiagonal, Dim::Two, 8),
            (Stencil::Axis, Dim::Three, 6),
            (Stencil::FaceDiagonal, Dim::Three, 18),
            (Stencil::BodyDiagonal, Dim::Three, 26),
        ] {
            let all = s.offsets(dim).unwrap();
            assert_eq!(all.len(), n);
            let mut dedup = all.clone();
            dedup.sort_unstable();
            dedup.dedup();
            assert_eq!(dedup.len(), n, "{s:?} {dim:?}");
            if dim == Dim::Two {
                assert!(all.iter().all(|o| o[2] == 0));
            }
        }
    }
}
