//! Rational B-spline patches and closed surfaces made of them.

use std::sync::{Arc, OnceLock};

use glam::{DVec2, DVec4};

use super::basis::{Ders, KnotVector};
use super::bounds::{
    PatchBounds, RefinedSpan, bounded_step, patch_allowed_steps, patch_step, refined_patch_steps,
    steps,
};
use super::curve::{NurbsProfile, bound_overflow, check_degree, check_weights, unit_circle};
use crate::analytic::check_resolvable;
use crate::budget::{bytes_of, check};
use crate::bvh::BVH_BYTES_PER_TRIANGLE;
use crate::error::{MIN_LENGTH, ShapeError, check_derived, check_finite, check_positive, invalid};
use crate::mesh::{PolyMesh, check_topology};
use crate::quadrature::{gauss2, gauss8};
use crate::{Real, SurfacePatch, Vector};

/// Tolerance of the tessellation kept (lazily) with each surface, relative to its extent.
const CACHED_TOL: Real = 5e-4;

/// Peak bytes per grid point of a surface tessellation: the union-find and index arrays, the
/// vertex, two triangles with their parameters, and the bounding-box refinement's scratch.
pub(crate) const SURFACE_BYTES_PER_POINT: usize = 256;

/// Sub-steps along u and v of every patch: what a tessellation is sampled with.
#[derive(Clone, Debug)]
pub(crate) struct TessellationPlan {
    need: Vec<(usize, usize)>,
    /// Grid points of the whole tessellation.
    pub points: Real,
}

/// A tensor-product rational B-spline patch.
#[derive(Clone, Debug, PartialEq)]
pub struct NurbsPatch {
    ku: KnotVector,
    kv: KnotVector,
    counts: [usize; 2],
    points: Vec<Vector>,
    weights: Vec<Real>,
    pw: Vec<DVec4>,
}

/// Names of a patch's sides, counter-clockwise around its parameter rectangle.
const SIDE_NAMES: [&str; 4] = ["v = v0", "u = u1", "v = v1", "u = u0"];

impl NurbsPatch {
    /// A patch of degrees `degree_u`, `degree_v` over `knots_u`, `knots_v`, with
    /// `counts = [count_u, count_v]` control points stored row-major, u slowest: control point
    /// (i, j) (i along u, j along v) is `control_points[i * count_v + j]`; one positive weight
    /// per control point in the same order. The outward normal of a closed surface is
    /// S_u × S_v (a surface given the other way round is flipped by [`NurbsSurface::new`]).
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`degree_u`, `degree_v`, `counts`, `control_points`,
    /// `weights`), [`ShapeError::BadKnots`] (`knots_u`, `knots_v`),
    /// [`ShapeError::NonPositiveWeight`].
    pub fn new(
        degree_u: usize,
        degree_v: usize,
        knots_u: Vec<Real>,
        knots_v: Vec<Real>,
        counts: [usize; 2],
        control_points: Vec<Vector>,
        weights: Vec<Real>,
    ) -> Result<Self, ShapeError> {
        check_degree("degree_u", degree_u)?;
        check_degree("degree_v", degree_v)?;
        let total = counts[0].checked_mul(counts[1]);
        if total != Some(control_points.len()) {
            return Err(invalid(
                "counts",
                format!(
                    "{counts:?} control points do not match the {} given",
                    control_points.len()
                ),
            ));
        }
        for p in &control_points {
            check_finite("control_points", &p.to_array())?;
        }
        check_weights("weights", &weights, control_points.len())?;
        let ku = KnotVector::new("knots_u", degree_u, knots_u, counts[0])?;
        let kv = KnotVector::new("knots_v", degree_v, knots_v, counts[1])?;
        Ok(Self::from_parts(ku, kv, counts, control_points, weights))
    }

    fn from_parts(
        ku: KnotVector,
        kv: KnotVector,
        counts: [usize; 2],
        points: Vec<Vector>,
        weights: Vec<Real>,
    ) -> Self {
        let pw = points
            .iter()
            .zip(&weights)
            .map(|(&p, &w)| (p * w).extend(w))
            .collect();
        Self {
            ku,
            kv,
            counts,
            points,
            weights,
            pw,
        }
    }

    /// Degrees along u and v.
    #[must_use]
    pub fn degrees(&self) -> [usize; 2] {
        [self.ku.degree(), self.kv.degree()]
    }

    /// Control points along u and v.
    #[must_use]
    pub fn counts(&self) -> [usize; 2] {
        self.counts
    }

    /// The knot vector along u.
    #[must_use]
    pub fn knots_u(&self) -> &[Real] {
        self.ku.knots()
    }

    /// The knot vector along v.
    #[must_use]
    pub fn knots_v(&self) -> &[Real] {
        self.kv.knots()
    }

    /// The control points, row-major (u slowest).
    #[must_use]
    pub fn control_points(&self) -> &[Vector] {
        &self.points
    }

    /// The weights, in the control points' order.
    #[must_use]
    pub fn weights(&self) -> &[Real] {
        &self.weights
    }

    /// The domain along u.
    #[must_use]
    pub fn domain_u(&self) -> (Real, Real) {
        self.ku.domain()
    }

    /// The domain along v.
    #[must_use]
    pub fn domain_v(&self) -> (Real, Real) {
        self.kv.domain()
    }

    /// The surface point at (u, v) (clamped to the domain).
    #[must_use]
    pub fn point(&self, u: Real, v: Real) -> Vector {
        self.eval(u, v, 0)[0]
    }

    /// Point and first partial derivatives (S, S_u, S_v) at (u, v).
    #[must_use]
    pub fn derivatives(&self, u: Real, v: Real) -> (Vector, Vector, Vector) {
        let d = self.eval(u, v, 1);
        (d[0], d[1], d[2])
    }

    /// [S, S_u, S_v, S_uu, S_uv, S_vv] (entries above order `nd` are zero).
    pub(crate) fn eval(&self, u: Real, v: Real, nd: usize) -> [Vector; 6] {
        self.eval_with(&self.basis_u(u, nd), &self.basis_v(v, nd), nd)
    }

    /// The span of `u` and the basis values there, to derivative order `nd`.
    fn basis_u(&self, u: Real, nd: usize) -> (usize, Ders) {
        let s = self.ku.span(u);
        (s, self.ku.ders(s, u, nd))
    }

    /// The span of `v` and the basis values there, to derivative order `nd`.
    fn basis_v(&self, v: Real, nd: usize) -> (usize, Ders) {
        let s = self.kv.span(v);
        (s, self.kv.ders(s, v, nd))
    }

    /// [`NurbsPatch::eval`] from bases computed before (to order `nd` or higher: the lower
    /// orders do not depend on how many are computed, so the result is the same bit for bit).
    fn eval_with(&self, bu: &(usize, Ders), bv: &(usize, Ders), nd: usize) -> [Vector; 6] {
        let (p, q) = (self.ku.degree(), self.kv.degree());
        let nv = self.counts[1];
        let (su, du) = (bu.0, &bu.1);
        let (sv, dv) = (bv.0, &bv.1);
        let nd = nd.min(2);
        // temp[l][a] = Σ_b dv[l][b] Pw[su−p+a][sv−q+b]
        let mut temp = [[DVec4::ZERO; super::basis::MAXP1]; 3];
        for a in 0..=p {
            let row = (su - p + a) * nv + sv - q;
            for b in 0..=q {
                let pw = self.pw[row + b];
                for l in 0..=nd {
                    temp[l][a] += dv[l][b] * pw;
                }
            }
        }
        let mut a_kl = [[DVec4::ZERO; 3]; 3];
        for k in 0..=nd {
            for l in 0..=nd - k {
                let mut s = DVec4::ZERO;
                for a in 0..=p {
                    s += du[k][a] * temp[l][a];
                }
                a_kl[k][l] = s;
            }
        }
        let w = a_kl[0][0].w;
        let s = a_kl[0][0].truncate() / w;
        let su_ = (a_kl[1][0].truncate() - a_kl[1][0].w * s) / w;
        let sv_ = (a_kl[0][1].truncate() - a_kl[0][1].w * s) / w;
        let suu = (a_kl[2][0].truncate() - 2.0 * a_kl[1][0].w * su_ - a_kl[2][0].w * s) / w;
        let suv =
            (a_kl[1][1].truncate() - a_kl[1][0].w * sv_ - a_kl[0][1].w * su_ - a_kl[1][1].w * s)
                / w;
        let svv = (a_kl[0][2].truncate() - 2.0 * a_kl[0][1].w * sv_ - a_kl[0][2].w * s) / w;
        [s, su_, sv_, suu, suv, svv]
    }

    /// Per span pair (u outer), the largest steps `allow` permits given the derivative bounds.
    fn allowed_steps(&self, allow: impl Fn(PatchBounds) -> (Real, Real)) -> Vec<(Real, Real)> {
        patch_allowed_steps(
            &self.ku,
            &self.kv,
            &self.points,
            &self.weights,
            self.counts,
            allow,
        )
    }

    /// The patch with u reversed: same surface, opposite normal.
    fn flipped(&self) -> Self {
        let [nu, nv] = self.counts;
        let mut points = Vec::with_capacity(self.points.len());
        let mut weights = Vec::with_capacity(self.weights.len());
        for i in (0..nu).rev() {
            points.extend_from_slice(&self.points[i * nv..(i + 1) * nv]);
            weights.extend_from_slice(&self.weights[i * nv..(i + 1) * nv]);
        }
        Self::from_parts(
            self.ku.reversed(),
            self.kv.clone(),
            self.counts,
            points,
            weights,
        )
    }

    /// (u, v) of the point at fraction `s` along side `k`, sides running counter-clockwise.
    fn side_param(&self, k: usize, s: Real) -> (Real, Real) {
        let (u0, u1) = self.domain_u();
        let (v0, v1) = self.domain_v();
        let lerp = |a: Real, b: Real, t: Real| a + (b - a) * t;
        match k {
            0 => (lerp(u0, u1, s), v0),
            1 => (u1, lerp(v0, v1, s)),
            2 => (lerp(u1, u0, s), v1),
            _ => (u0, lerp(v1, v0, s)),
        }
    }

    /// Breakpoints of side `k`, as fractions along the side.
    fn side_breakpoints(&self, k: usize) -> Vec<Real> {
        let b = if k.is_multiple_of(2) {
            self.ku.breakpoints()
        } else {
            self.kv.breakpoints()
        };
        if k >= 2 {
            b.iter().rev().map(|x| 1.0 - x).collect()
        } else {
            b
        }
    }

    /// ∫∫ f(u, v) du dv over the domain, an 8 × 8 Gauss rule on `pieces²` parts of each span
    /// pair.
    fn integrate(&self, pieces: usize, mut f: impl FnMut(Real, Real) -> Real) -> Real {
        let (x, w) = gauss8();
        let mut total = 0.0;
        for &(_, a, b) in &self.ku.spans() {
            for &(_, c, d) in &self.kv.spans() {
                let (hu, hv) = ((b - a) / pieces as Real, (d - c) / pieces as Real);
                for pu in 0..pieces {
                    for pv in 0..pieces {
                        let (u0, v0) = (a + pu as Real * hu, c + pv as Real * hv);
                        let mut s = 0.0;
                        for (xi, wi) in x.iter().zip(w) {
                            for (xj, wj) in x.iter().zip(w) {
                                s += wi * wj * f(u0 + xi * hu, v0 + xj * hv);
                            }
                        }
                        total += s * hu * hv;
                    }
                }
            }
        }
        total
    }

    /// Newton projection of `p` from (u0, v0), clamped to the domain; the best point visited.
    fn project(&self, p: Vector, u0: Real, v0: Real) -> (Real, Real, Vector) {
        let (ua, ub) = self.domain_u();
        let (va, vb) = self.domain_v();
        let (mut u, mut v) = (u0.clamp(ua, ub), v0.clamp(va, vb));
        let mut best = (u, v, self.point(u, v));
        for _ in 0..30 {
            let [s, su, sv, suu, suv, svv] = self.eval(u, v, 2);
            if (s - p).length_squared() < (best.2 - p).length_squared() {
                best = (u, v, s);
            }
            let r = s - p;
            let (f, g) = (su.dot(r), sv.dot(r));
            let j11 = su.dot(su) + r.dot(suu);
            let j12 = su.dot(sv) + r.dot(suv);
            let j22 = sv.dot(sv) + r.dot(svv);
            let det = j11 * j22 - j12 * j12;
            if !(det > 0.0 && det.is_finite()) {
                break;
            }
            let du = -(j22 * f - j12 * g) / det;
            let dv = -(j11 * g - j12 * f) / det;
            let (nu, nv) = ((u + du).clamp(ua, ub), (v + dv).clamp(va, vb));
            let moved = (nu - u).abs() * su.length() + (nv - v).abs() * sv.length();
            u = nu;
            v = nv;
            if moved < 1e-15 * (1.0 + s.length()) {
                break;
            }
        }
        let s = self.point(u, v);
        if (s - p).length_squared() < (best.2 - p).length_squared() {
            best = (u, v, s);
        }
        best
    }
}

/// A triangle mesh through surface samples, the tolerance it was made for, and where each
/// triangle's corners came from.
#[derive(Clone, Debug)]
pub(crate) struct SurfaceTessellation {
    pub tol: Real,
    pub mesh: PolyMesh,
    /// Per triangle: its patch and the (u, v) of its three corners.
    pub params: Vec<(u32, [DVec2; 3])>,
}

/// A matched pair of sides: (patch, side) and (patch, side), running opposite ways.
type SidePair = ((usize, usize), (usize, usize));

/// A closed surface of one or more NURBS patches (thesis id 5).
#[derive(Clone, Debug)]
pub struct NurbsSurface {
    patches: Vec<NurbsPatch>,
    /// Sides collapsed to a point.
    degenerate: Vec<(usize, usize)>,
    pairs: Vec<SidePair>,
    /// Union-find roots of (patch, direction) sample counts: 2·patch + (0 for u, 1 for v).
    groups: Vec<usize>,
    volume: Real,
    area: Real,
    aabb: (Vector, Vector),
    extent: Real,
    /// Steps of the kept tessellation, checked against the budget at construction.
    cache_plan: TessellationPlan,
    cache: OnceLock<Arc<SurfaceTessellation>>,
}

impl PartialEq for NurbsSurface {
    fn eq(&self, other: &Self) -> bool {
        self.patches == other.patches
    }
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

fn union(parent: &mut [usize], a: usize, b: usize) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        parent[ra.max(rb)] = ra.min(rb);
    }
}

impl NurbsSurface {
    /// A closed surface from patches. Every side of every patch must either collapse to a
    /// point (a pole) or coincide, whole and with the same breakpoints, with exactly one other
    /// side (of another patch or of the same one, a seam) run the opposite way; a surface whose
    /// normals S_u × S_v all point inward is flipped.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`patches`: none, an extent below [`crate::MIN_LENGTH`],
    /// sides meeting the same way round, or zero volume); [`ShapeError::NotClosed`] (a side
    /// with no partner); [`ShapeError::NonManifold`] (a side with several);
    /// [`ShapeError::Overflow`] (`patches`) when the volume, the area or a derivative bound
    /// overflows; [`ShapeError::OverBudget`] when the tessellation kept with the surface
    /// (within 5·10⁻⁴ of its extent) would not fit the memory budget.
    pub fn new(patches: Vec<NurbsPatch>) -> Result<Self, ShapeError> {
        if patches.is_empty() {
            return Err(invalid("patches", "a surface needs at least one patch"));
        }
        let (lo, hi) = patches.iter().flat_map(|p| p.points.iter()).fold(
            (
                Vector::splat(Real::INFINITY),
                Vector::splat(Real::NEG_INFINITY),
            ),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let extent = (hi - lo).max_element();
        if extent.is_nan() || extent <= 0.0 {
            return Err(invalid("patches", "all control points coincide"));
        }
        if extent < MIN_LENGTH {
            return Err(invalid(
                "patches",
                format!("the control nets' extent {extent} is below MIN_LENGTH = {MIN_LENGTH:e}"),
            ));
        }
        let eps = 1e-9 * extent;
        // Samples of every side: breakpoints and three points inside each interval.
        let mut sides = Vec::new();
        for (pi, patch) in patches.iter().enumerate() {
            for k in 0..4 {
                let bp = patch.side_breakpoints(k);
                let mut ss = Vec::new();
                for w in bp.windows(2) {
                    for f in [0.0, 0.25, 0.5, 0.75] {
                        ss.push(w[0] + f * (w[1] - w[0]));
                    }
                }
                ss.push(1.0);
                let pts: Vec<Vector> = ss
                    .iter()
                    .map(|&s| {
                        let (u, v) = patch.side_param(k, s);
                        patch.point(u, v)
                    })
                    .collect();
                let degenerate = pts.iter().all(|p| (*p - pts[0]).length() <= eps);
                sides.push(((pi, k), bp, pts, degenerate));
            }
        }
        let close = |a: &[Vector], b: &[Vector], reverse: bool| {
            a.len() == b.len()
                && (0..a.len()).all(|i| {
                    let j = if reverse { b.len() - 1 - i } else { i };
                    (a[i] - b[j]).length() <= eps
                })
        };
        let mut degenerate = Vec::new();
        let mut pairs: Vec<SidePair> = Vec::new();
        let mut partner = vec![None; sides.len()];
        for (ia, (ida, bpa, pa, dega)) in sides.iter().enumerate() {
            if *dega {
                degenerate.push(*ida);
                continue;
            }
            let mut found = Vec::new();
            for (ib, (idb, bpb, pb, degb)) in sides.iter().enumerate() {
                if ia == ib || *degb || bpa.len() != bpb.len() {
                    continue;
                }
                let same_breaks = bpa
                    .iter()
                    .zip(bpb.iter().rev())
                    .all(|(x, y)| (x - (1.0 - y)).abs() < 1e-9);
                if same_breaks && close(pa, pb, true) {
                    found.push(ib);
                } else if bpa.iter().zip(bpb).all(|(x, y)| (x - y).abs() < 1e-9)
                    && close(pa, pb, false)
                {
                    return Err(invalid(
                        "patches",
                        format!(
                            "patch {} side {} and patch {} side {} meet running the same way: the patches are oriented inconsistently",
                            ida.0, SIDE_NAMES[ida.1], idb.0, SIDE_NAMES[idb.1]
                        ),
                    ));
                }
            }
            match found.as_slice() {
                [] => {
                    return Err(ShapeError::NotClosed {
                        field: "patches",
                        reason: format!(
                            "patch {} side {} meets no other side (sides must meet whole, with the same breakpoints)",
                            ida.0, SIDE_NAMES[ida.1]
                        ),
                    });
                }
                [ib] => {
                    partner[ia] = Some(*ib);
                    if ia < *ib {
                        pairs.push((*ida, sides[*ib].0));
                    }
                }
                _ => {
                    return Err(ShapeError::NonManifold {
                        what: format!(
                            "patch {} side {}, met by {} sides",
                            ida.0,
                            SIDE_NAMES[ida.1],
                            found.len()
                        ),
                        faces: std::iter::once(ida.0)
                            .chain(found.iter().map(|&ib| sides[ib].0.0))
                            .collect(),
                    });
                }
            }
        }
        let mut groups: Vec<usize> = (0..2 * patches.len()).collect();
        for &((pa, ka), (pb, kb)) in &pairs {
            union(&mut groups, 2 * pa + ka % 2, 2 * pb + kb % 2);
        }
        for i in 0..groups.len() {
            groups[i] = find(&mut groups, i);
        }
        let volume_of = |patches: &[NurbsPatch]| -> Real {
            let o = 0.5 * (lo + hi);
            patches
                .iter()
                .map(|p| {
                    p.integrate(4, |u, v| {
                        let [s, su, sv, ..] = p.eval(u, v, 1);
                        (s - o).dot(su.cross(sv))
                    }) / 3.0
                })
                .sum()
        };
        let mut surface = Self {
            patches,
            degenerate,
            pairs,
            groups,
            volume: 0.0,
            area: 0.0,
            aabb: (lo, hi),
            extent,
            cache_plan: TessellationPlan {
                need: Vec::new(),
                points: 0.0,
            },
            cache: OnceLock::new(),
        };
        // The coarsest tessellation must be a closed manifold: this catches sides that match
        // in pairs but do not close up the surface.
        let ones = TessellationPlan {
            need: vec![(1, 1); surface.patches.len()],
            points: 0.0,
        };
        let coarse = surface.tessellate_with(&ones, Real::INFINITY);
        check_topology(coarse.mesh.vertices().len(), coarse.mesh.triangles()).map_err(|e| {
            ShapeError::NotClosed {
                field: "patches",
                reason: format!("the patches do not close up: {e}"),
            }
        })?;
        let mut volume = volume_of(&surface.patches);
        check_derived("patches", "volume", volume)?;
        if volume.abs() <= 1e-12 * extent.powi(3) {
            return Err(invalid("patches", "the surface encloses zero volume"));
        }
        if volume < 0.0 {
            surface.patches = surface.patches.iter().map(NurbsPatch::flipped).collect();
            // Flipping u mirrors each side's direction: sides 1 and 3 swap roles.
            let swap = |(p, k): (usize, usize)| (p, if k % 2 == 1 { 4 - k } else { k });
            surface.pairs = surface
                .pairs
                .iter()
                .map(|&(a, b)| (swap(a), swap(b)))
                .collect();
            surface.degenerate = surface.degenerate.iter().map(|&a| swap(a)).collect();
            volume = -volume;
        }
        surface.volume = volume;
        surface.area = surface
            .patches
            .iter()
            .map(|p| {
                p.integrate(4, |u, v| {
                    let [_, su, sv, ..] = p.eval(u, v, 1);
                    su.cross(sv).length()
                })
            })
            .sum();
        check_derived("patches", "surface area", surface.area)?;
        // The kept tessellation and the BVH its queries build: checked now, built lazily.
        surface.cache_plan = surface.plan(
            CACHED_TOL * extent,
            None,
            "surface tessellation",
            SURFACE_BYTES_PER_POINT + 2 * BVH_BYTES_PER_TRIANGLE,
        )?;
        surface.aabb = surface.refined_aabb()?;
        Ok(surface)
    }

    /// The exact sphere: a half circle (rational quadratic, 5 control points) revolved with
    /// the 9-point rational circle; one patch, poles at its v sides.
    ///
    /// # Errors
    /// As [`crate::Sphere::new`].
    pub fn sphere(centre: Vector, radius: Real) -> Result<Self, ShapeError> {
        check_finite("centre", &centre.to_array())?;
        let profile = NurbsProfile::semicircle(radius)?;
        check_resolvable(&centre.to_array(), radius)?;
        Self::revolve(&profile, centre)
    }

    /// An egg: two half spheroids of equatorial radius `radius`, the lower one a hemisphere,
    /// the upper one `elongation` times as tall, joined smoothly at the equator (z =
    /// centre.z). Volume 2/3·π·r³·(1 + elongation).
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] for a bad centre, radius or elongation.
    pub fn egg(centre: Vector, radius: Real, elongation: Real) -> Result<Self, ShapeError> {
        check_finite("centre", &centre.to_array())?;
        let profile = NurbsProfile::egg(radius, elongation)?;
        check_resolvable(&centre.to_array(), radius.min(radius * elongation))?;
        Self::revolve(&profile, centre)
    }

    /// The surface of revolution of `profile` (x = distance from the axis, y = height) about
    /// the vertical axis through `centre`: one patch, u around the axis (the 9-point rational
    /// circle), v along the profile. Exact for rational profiles.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] for a non-finite centre; otherwise as [`NurbsSurface::new`].
    pub fn revolve(profile: &NurbsProfile, centre: Vector) -> Result<Self, ShapeError> {
        check_finite("centre", &centre.to_array())?;
        let c = &profile.curve;
        let (circle, cw, cknots) = unit_circle();
        let nv = c.points().len();
        let mut points = Vec::with_capacity(9 * nv);
        let mut weights = Vec::with_capacity(9 * nv);
        for (cp, &w_u) in circle.iter().zip(&cw) {
            for (pp, &w_v) in c.points().iter().zip(c.weights()) {
                points.push(centre + Vector::new(pp.x * cp.x, pp.x * cp.y, pp.y));
                weights.push(w_u * w_v);
            }
        }
        let patch = NurbsPatch::new(
            2,
            c.degree(),
            cknots,
            c.knots().to_vec(),
            [9, nv],
            points,
            weights,
        )?;
        Self::new(vec![patch])
    }

    /// The patches (oriented so that S_u × S_v points out).
    #[must_use]
    pub fn patches(&self) -> &[NurbsPatch] {
        &self.patches
    }

    /// Lower and upper corners of the bounding box: a tessellation's extremes refined by
    /// Newton on the surface.
    #[must_use]
    pub fn aabb(&self) -> (Vector, Vector) {
        self.aabb
    }

    /// Enclosed volume by the divergence theorem, ⅓∬ S·(S_u × S_v), with Gauss quadrature.
    #[must_use]
    pub fn volume(&self) -> Real {
        self.volume
    }

    /// Surface area ∬|S_u × S_v| by Gauss quadrature.
    #[must_use]
    pub fn area(&self) -> Real {
        self.area
    }

    /// Inside the triangle mesh kept with the surface (within 5·10⁻⁴ of the extent of the
    /// surface), by the exact rule the rasteriser uses.
    #[must_use]
    pub fn contains(&self, p: Vector) -> bool {
        self.cached().mesh.contains(p)
    }

    /// Distance to the surface by Newton from the nearest point of the tessellation, negative
    /// inside.
    #[must_use]
    pub fn signed_distance(&self, p: Vector) -> Real {
        let t = self.cached();
        let (q, tri) = t.mesh.closest_point(p);
        let dq = (q - p).length();
        let (patch, uv) = t.params[tri];
        let patch = &self.patches[patch as usize];
        let [a, b, c] = crate::mesh::corners(t.mesh.vertices(), t.mesh.triangles()[tri]);
        let bary = barycentric(q, a, b, c);
        let uv0 = uv[0] * bary.x + uv[1] * bary.y + uv[2] * bary.z;
        let (u, v, s) = patch.project(p, uv0.x, uv0.y);
        let ds = (s - p).length();
        let dist = if ds <= dq + 2.0 * t.tol { ds } else { dq };
        if dist < 4.0 * t.tol {
            let (_, su, sv) = patch.derivatives(u, v);
            let n = su.cross(sv);
            if n.length() > 1e-12 * su.length() * sv.length() && ds <= dq + 2.0 * t.tol {
                return if (p - s).dot(n) < 0.0 { -dist } else { dist };
            }
        }
        if t.mesh.contains(p) { -dist } else { dist }
    }

    /// Pieces of the parameter domain whose images are at most `max_size` across (the
    /// derivative bounds times the parameter steps), with 2 × 2-point Gauss areas; centroid
    /// the surface point at the piece's parameter centre, normal the area-weighted mean normal.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`max_size`) unless positive and finite;
    /// [`ShapeError::Overflow`] when a derivative bound overflows;
    /// [`ShapeError::OverBudget`] for more pieces than the memory budget holds.
    pub fn surface_patches(&self, max_size: Real) -> Result<Vec<SurfacePatch>, ShapeError> {
        check_positive("max_size", max_size)?;
        let (pieces, total) = self.patch_counts(max_size)?;
        check(
            "surface patches",
            bytes_of(total, size_of::<SurfacePatch>()),
        )?;
        let mut out = Vec::with_capacity(total as usize);
        self.patches_into(&pieces, &mut out);
        Ok(out)
    }

    /// Per patch, its refined span pairs with their piece counts (u, v); and the total.
    #[allow(clippy::type_complexity)]
    pub(crate) fn patch_counts(
        &self,
        max_size: Real,
    ) -> Result<(Vec<Vec<RefinedSpan>>, Real), ShapeError> {
        let half = 0.5 * max_size;
        let allow = |b: PatchBounds| (bounded_step(half, b.m1u), bounded_step(half, b.m1v));
        let mut total = 0.0;
        let mut out = Vec::with_capacity(self.patches.len());
        for patch in &self.patches {
            // Per refined span pair, so pieces near a pole or where the parametrisation is
            // slow are not cut finer than they need to be.
            let refined = refined_patch_steps(
                &patch.ku,
                &patch.kv,
                &patch.points,
                &patch.weights,
                patch.counts,
                allow,
            );
            let pieces: Vec<RefinedSpan> = refined
                .into_iter()
                .map(|((a, b), (c, d), (du, dv))| {
                    let (mu, mv) = (steps(b - a, du), steps(d - c, dv));
                    total += mu * mv;
                    ((a, b), (c, d), (mu, mv))
                })
                .collect();
            out.push(pieces);
        }
        if total.is_nan() {
            return Err(bound_overflow("patches"));
        }
        Ok((out, total))
    }

    pub(crate) fn patches_into(&self, pieces: &[Vec<RefinedSpan>], out: &mut Vec<SurfacePatch>) {
        // Pieces are small and the integrand smooth: 2 × 2 Gauss points (exact for bicubics)
        // leave the summed area within about 1e-9 of the quadrature of the whole surface.
        let (x, w) = gauss2();
        for (patch, refined) in self.patches.iter().zip(pieces) {
            for &((a, b), (c, d), (mu, mv)) in refined {
                let (mu, mv) = (mu as usize, mv as usize);
                let (hu, hv) = ((b - a) / mu as Real, (d - c) / mv as Real);
                for i in 0..mu {
                    // The u bases of a row of pieces, computed once for the row.
                    let u0 = a + i as Real * hu;
                    let bu = [0, 1].map(|k| patch.basis_u(u0 + x[k] * hu, 1));
                    let bu_mid = patch.basis_u(u0 + 0.5 * hu, 0);
                    for j in 0..mv {
                        let v0 = c + j as Real * hv;
                        let bv = [0, 1].map(|k| patch.basis_v(v0 + x[k] * hv, 1));
                        let mut area = 0.0;
                        let mut normal = Vector::ZERO;
                        for (bui, wi) in bu.iter().zip(w) {
                            for (bvj, wj) in bv.iter().zip(w) {
                                let [_, su, sv, ..] = patch.eval_with(bui, bvj, 1);
                                let n = su.cross(sv);
                                area += wi * wj * n.length();
                                normal += wi * wj * n;
                            }
                        }
                        let bv_mid = patch.basis_v(v0 + 0.5 * hv, 0);
                        out.push(SurfacePatch {
                            centroid: patch.eval_with(&bu_mid, &bv_mid, 0)[0],
                            normal: normal.normalize_or_zero(),
                            area: area * hu * hv,
                        });
                    }
                }
            }
        }
    }

    fn cached(&self) -> &SurfaceTessellation {
        self.cache.get_or_init(|| {
            Arc::new(self.tessellate_with(&self.cache_plan, CACHED_TOL * self.extent))
        })
    }

    /// Grid points of the tessellation kept with the surface.
    pub(crate) fn kept_points(&self) -> Real {
        self.cache_plan.points
    }

    /// Grid points of a new tessellation within `tol` (0 when the kept one is fine enough).
    pub(crate) fn tessellation_points(&self, tol: Real) -> Result<Real, ShapeError> {
        if CACHED_TOL * self.extent <= tol {
            Ok(0.0)
        } else {
            Ok(self
                .plan(tol, None, "surface tessellation", SURFACE_BYTES_PER_POINT)?
                .points)
        }
    }

    /// A closed triangle mesh within `tol` of the surface (the kept one if fine enough).
    pub(crate) fn tessellation(&self, tol: Real) -> Result<Arc<SurfaceTessellation>, ShapeError> {
        let cached = self.cache.get_or_init(|| {
            Arc::new(self.tessellate_with(&self.cache_plan, CACHED_TOL * self.extent))
        });
        if cached.tol <= tol {
            return Ok(Arc::clone(cached));
        }
        let plan = self.plan(tol, None, "surface tessellation", SURFACE_BYTES_PER_POINT)?;
        Ok(Arc::new(self.tessellate_with(&plan, tol)))
    }

    /// How many samples [`NurbsSurface::spaced_samples`] takes.
    pub(crate) fn spaced_sample_count(&self, spacing: Real) -> Result<Real, ShapeError> {
        Ok(self
            .plan(
                Real::INFINITY,
                Some(spacing),
                "shell samples",
                SURFACE_BYTES_PER_POINT,
            )?
            .points)
    }

    /// Surface samples no more than `spacing` apart along either parameter (the classic shell).
    pub(crate) fn spaced_samples(&self, spacing: Real) -> Result<Vec<Vector>, ShapeError> {
        let plan = self.plan(
            Real::INFINITY,
            Some(spacing),
            "shell samples",
            SURFACE_BYTES_PER_POINT,
        )?;
        Ok(self
            .tessellate_with(&plan, Real::INFINITY)
            .mesh
            .vertices()
            .to_vec())
    }

    /// The sub-steps of a tessellation within `tol` (and with `spacing`, samples at most that
    /// far apart), and its size.
    ///
    /// # Errors
    /// [`ShapeError::Overflow`] when a derivative bound overflowed; [`ShapeError::OverBudget`]
    /// (`what`) for more points than the memory budget holds.
    fn plan(
        &self,
        tol: Real,
        spacing: Option<Real>,
        what: &'static str,
        per_point: usize,
    ) -> Result<TessellationPlan, ShapeError> {
        let mut need = Vec::with_capacity(self.patches.len());
        for p in &self.patches {
            let allowed = p.allowed_steps(|b| patch_step(b, tol, spacing));
            let sv = p.kv.spans();
            let (mut mu, mut mv) = (1.0, 1.0);
            for (iu, &(_, a, b)) in p.ku.spans().iter().enumerate() {
                for (iv, &(_, c, d)) in sv.iter().enumerate() {
                    let (du, dv) = allowed[iu * sv.len() + iv];
                    mu = nan_max(mu, steps(b - a, du));
                    mv = nan_max(mv, steps(d - c, dv));
                }
            }
            need.push((mu, mv));
        }
        let mut group_need = vec![1.0; 2 * self.patches.len()];
        for (i, &g) in self.groups.iter().enumerate() {
            let n = if i % 2 == 0 {
                need[i / 2].0
            } else {
                need[i / 2].1
            };
            group_need[g] = nan_max(group_need[g], n);
        }
        let mut points = 0.0;
        for (pi, p) in self.patches.iter().enumerate() {
            let nu = p.ku.spans().len() as Real * group_need[self.groups[2 * pi]] + 1.0;
            let nv = p.kv.spans().len() as Real * group_need[self.groups[2 * pi + 1]] + 1.0;
            points += nu * nv;
        }
        if points.is_nan() {
            return Err(bound_overflow("patches"));
        }
        check(what, bytes_of(points, per_point))?;
        Ok(TessellationPlan {
            need: need
                .into_iter()
                .map(|(u, v)| (u as usize, v as usize))
                .collect(),
            points,
        })
    }

    /// Samples every patch on a grid (per span pair, `plan` gives the sub-steps needed; each
    /// patch direction takes the largest, shared by every direction its sides meet), welds
    /// matched sides and poles, and returns the closed mesh.
    fn tessellate_with(&self, plan: &TessellationPlan, tol: Real) -> SurfaceTessellation {
        let np = self.patches.len();
        let mut need = vec![1usize; 2 * np];
        for (pi, &(mu, mv)) in plan.need.iter().enumerate() {
            need[2 * pi] = mu;
            need[2 * pi + 1] = mv;
        }
        let mut group_need = vec![1usize; 2 * np];
        for (i, &g) in self.groups.iter().enumerate() {
            group_need[g] = group_need[g].max(need[i]);
        }
        let params = |kv: &KnotVector, m: usize| {
            let mut out = Vec::new();
            for &(_, a, b) in &kv.spans() {
                for k in 0..m {
                    out.push(a + (b - a) * k as Real / m as Real);
                }
            }
            out.push(kv.domain().1);
            out
        };
        let grids: Vec<(Vec<Real>, Vec<Real>)> = self
            .patches
            .iter()
            .enumerate()
            .map(|(pi, p)| {
                (
                    params(&p.ku, group_need[self.groups[2 * pi]]),
                    params(&p.kv, group_need[self.groups[2 * pi + 1]]),
                )
            })
            .collect();
        let mut offsets = vec![0usize];
        for (us, vs) in &grids {
            offsets.push(offsets.last().unwrap() + us.len() * vs.len());
        }
        let id = |pi: usize, i: usize, j: usize| offsets[pi] + i * grids[pi].1.len() + j;
        let side = |pi: usize, k: usize| -> Vec<usize> {
            let (nu, nv) = (grids[pi].0.len(), grids[pi].1.len());
            match k {
                0 => (0..nu).map(|i| id(pi, i, 0)).collect(),
                1 => (0..nv).map(|j| id(pi, nu - 1, j)).collect(),
                2 => (0..nu).rev().map(|i| id(pi, i, nv - 1)).collect(),
                _ => (0..nv).rev().map(|j| id(pi, 0, j)).collect(),
            }
        };
        let total = offsets[np];
        let mut parent: Vec<usize> = (0..total).collect();
        for &(pi, k) in &self.degenerate {
            let s = side(pi, k);
            for &x in &s[1..] {
                union(&mut parent, s[0], x);
            }
        }
        for &((pa, ka), (pb, kb)) in &self.pairs {
            let (sa, sb) = (side(pa, ka), side(pb, kb));
            debug_assert_eq!(sa.len(), sb.len());
            for (x, y) in sa.iter().zip(sb.iter().rev()) {
                union(&mut parent, *x, *y);
            }
        }
        for g in 0..total {
            parent[g] = find(&mut parent, g);
        }
        let root = parent;
        let mut index = vec![u32::MAX; total];
        let mut vertices = Vec::with_capacity(total);
        for pi in 0..np {
            let (us, vs) = &grids[pi];
            for (i, &u) in us.iter().enumerate() {
                for (j, &v) in vs.iter().enumerate() {
                    let g = id(pi, i, j);
                    if root[g] == g {
                        index[g] = vertices.len() as u32;
                        vertices.push(self.patches[pi].point(u, v));
                    }
                }
            }
        }
        let cells: usize = grids
            .iter()
            .map(|(us, vs)| (us.len() - 1) * (vs.len() - 1))
            .sum();
        let mut triangles = Vec::with_capacity(2 * cells);
        let mut tri_params = Vec::with_capacity(2 * cells);
        for pi in 0..np {
            let (us, vs) = &grids[pi];
            for i in 0..us.len() - 1 {
                for j in 0..vs.len() - 1 {
                    let corner = |di: usize, dj: usize| {
                        let g = id(pi, i + di, j + dj);
                        (index[root[g]], DVec2::new(us[i + di], vs[j + dj]))
                    };
                    let (c00, c10, c11, c01) =
                        (corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1));
                    for tri in [[c00, c10, c11], [c00, c11, c01]] {
                        let ids = [tri[0].0, tri[1].0, tri[2].0];
                        if ids[0] != ids[1] && ids[1] != ids[2] && ids[0] != ids[2] {
                            triangles.push(ids);
                            tri_params.push((pi as u32, [tri[0].1, tri[1].1, tri[2].1]));
                        }
                    }
                }
            }
        }
        SurfaceTessellation {
            tol,
            mesh: PolyMesh::from_checked(vertices, triangles),
            params: tri_params,
        }
    }

    /// Bounding box: vertices of a coarse tessellation (within 1 % of the extent), the eight
    /// most extreme per axis and direction refined by Newton on the coordinate (never shrunk
    /// below the vertices').
    fn refined_aabb(&self) -> Result<(Vector, Vector), ShapeError> {
        let plan = self.plan(
            1e-2 * self.extent,
            None,
            "surface tessellation",
            SURFACE_BYTES_PER_POINT,
        )?;
        let t = self.tessellate_with(&plan, 1e-2 * self.extent);
        let v = t.mesh.vertices();
        let (mut lo, mut hi) = t.mesh.aabb();
        // Each vertex's parameters, from any triangle using it.
        let mut at = vec![None; v.len()];
        for (tri, (patch, uv)) in t.mesh.triangles().iter().zip(&t.params) {
            for k in 0..3 {
                at[tri[k] as usize] = Some((*patch as usize, uv[k]));
            }
        }
        for axis in 0..3 {
            for sign in [1.0, -1.0] {
                let mut order: Vec<usize> = (0..v.len()).collect();
                order.sort_by(|&i, &j| (sign * v[j][axis]).total_cmp(&(sign * v[i][axis])));
                let mut best = sign * v[order[0]][axis];
                for &i in order.iter().take(8) {
                    let Some((pi, uv)) = at[i] else { continue };
                    let p = &self.patches[pi];
                    let (ua, ub) = p.domain_u();
                    let (va, vb) = p.domain_v();
                    let (mut u, mut w) = (uv.x, uv.y);
                    for _ in 0..30 {
                        let d = p.eval(u, w, 2);
                        best = best.max(sign * d[0][axis]);
                        // Newton on the gradient of the coordinate.
                        let (gu, gv) = (d[1][axis], d[2][axis]);
                        let (huu, huv, hvv) = (d[3][axis], d[4][axis], d[5][axis]);
                        let det = huu * hvv - huv * huv;
                        if !(det.abs() > 0.0 && det.is_finite()) {
                            break;
                        }
                        let du = -(hvv * gu - huv * gv) / det;
                        let dv = -(huu * gv - huv * gu) / det;
                        u = (u + du).clamp(ua, ub);
                        w = (w + dv).clamp(va, vb);
                        if du.abs() + dv.abs() < 1e-15 {
                            break;
                        }
                    }
                    best = best.max(sign * p.point(u, w)[axis]);
                }
                if sign > 0.0 {
                    hi[axis] = hi[axis].max(best);
                } else {
                    lo[axis] = lo[axis].min(-best);
                }
            }
        }
        Ok((lo, hi))
    }
}

/// The larger of two counts, NaN (a count that broke down) if either is.
fn nan_max(a: Real, b: Real) -> Real {
    if a.is_nan() || b.is_nan() {
        Real::NAN
    } else {
        a.max(b)
    }
}

/// Barycentric coordinates of q (on or near triangle abc).
fn barycentric(q: Vector, a: Vector, b: Vector, c: Vector) -> Vector {
    let (v0, v1, v2) = (b - a, c - a, q - a);
    let (d00, d01, d11) = (v0.dot(v0), v0.dot(v1), v1.dot(v1));
    let (d20, d21) = (v2.dot(v0), v2.dot(v1));
    let den = d00 * d11 - d01 * d01;
    if den == 0.0 {
        return Vector::new(1.0, 0.0, 0.0);
    }
    let y = (d11 * d20 - d01 * d21) / den;
    let z = (d00 * d21 - d01 * d20) / den;
    Vector::new(1.0 - y - z, y, z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn nurbs_sphere_is_exact() {
        let c = Vector::new(0.5, -0.25, 2.0);
        let s = NurbsSurface::sphere(c, 1.5).unwrap();
        let p = &s.patches()[0];
        let (ua, ub) = p.domain_u();
        let (va, vb) = p.domain_v();
        for i in 0..=60 {
            for j in 0..=60 {
                let u = ua + (ub - ua) * i as Real / 60.0;
                let v = va + (vb - va) * j as Real / 60.0;
                let r = (p.point(u, v) - c).length();
                assert!((r - 1.5).abs() < 1e-12, "({u}, {v}): {r}");
            }
        }
        let exact = 4.0 / 3.0 * PI * 1.5f64.powi(3);
        assert!((s.volume() - exact).abs() < 1e-10 * exact, "{}", s.volume());
        let area = 4.0 * PI * 2.25;
        assert!((s.area() - area).abs() < 1e-10 * area, "{}", s.area());
        let (lo, hi) = s.aabb();
        assert!((lo - (c - 1.5)).abs().max_element() < 1e-12, "{lo}");
        assert!((hi - (c + 1.5)).abs().max_element() < 1e-12, "{hi}");
        for q in [
            Vector::new(2.0, 1.0, 3.0),
            c + Vector::new(0.3, 0.2, -0.1),
            c + Vector::new(0.0, 0.0, 1.5001),
        ] {
            let exact = (q - c).length() - 1.5;
            let d = s.signed_distance(q);
            assert!((d - exact).abs() < 1e-10, "{q}: {d} vs {exact}");
        }
        assert!(s.contains(c));
        assert!(!s.contains(c + Vector::splat(1.0)));
    }

    #[test]
    fn egg_volume_and_area() {
        let e = NurbsSurface::egg(Vector::ZERO, 1.0, 1.5).unwrap();
        let exact = 2.0 / 3.0 * PI * (1.0 + 1.5);
        assert!((e.volume() - exact).abs() < 1e-10 * exact, "{}", e.volume());
        // Hemisphere 2π plus the upper half of a prolate spheroid (a = 1, c = 1.5).
        let ecc: Real = (1.0 - 1.0 / 2.25f64).sqrt();
        let half_prolate = PI * (1.0 + 1.5 / ecc * ecc.asin());
        let area = 2.0 * PI + half_prolate;
        assert!(
            (e.area() - area).abs() < 1e-9 * area,
            "{} vs {area}",
            e.area()
        );
        let (lo, hi) = e.aabb();
        assert!((lo - Vector::new(-1.0, -1.0, -1.0)).abs().max_element() < 1e-12);
        assert!((hi - Vector::new(1.0, 1.0, 1.5)).abs().max_element() < 1e-12);
    }

    #[test]
    fn tessellation_is_closed_and_within_tolerance() {
        let s = NurbsSurface::sphere(Vector::ZERO, 1.0).unwrap();
        for tol in [1e-2, 1e-3] {
            let plan = s.plan(tol, None, "test", 0).unwrap();
            let t = s.tessellate_with(&plan, tol);
            check_topology(t.mesh.vertices().len(), t.mesh.triangles()).unwrap();
            // Worst deviation of a triangle from the sphere: at its centroid (inside).
            let worst = t
                .mesh
                .triangles()
                .iter()
                .map(|&tri| {
                    let [a, b, c] = crate::mesh::corners(t.mesh.vertices(), tri);
                    1.0 - ((a + b + c) / 3.0).length()
                })
                .fold(0.0, Real::max);
            assert!(worst <= tol, "{tol}: {worst}");
            assert!(worst > tol / 10.0, "{tol}: {worst} (bound too pessimistic)");
            println!(
                "tol {tol}: {} triangles, worst {worst:.2e}",
                t.mesh.triangles().len()
            );
        }
    }

    #[test]
    fn bad_patches_and_surfaces_are_rejected() {
        let s = NurbsSurface::sphere(Vector::ZERO, 1.0).unwrap();
        let p = s.patches()[0].clone();
        let k = |v: &[Real]| v.to_vec();
        let (pts, w) = (p.control_points().to_vec(), p.weights().to_vec());
        assert!(matches!(
            NurbsPatch::new(
                2,
                2,
                p.knots_u().to_vec(),
                p.knots_v().to_vec(),
                [9, 4],
                pts.clone(),
                w.clone()
            ),
            Err(ShapeError::InvalidField {
                field: "counts",
                ..
            })
        ));
        let mut neg = w.clone();
        neg[7] = 0.0;
        assert!(matches!(
            NurbsPatch::new(
                2,
                2,
                p.knots_u().to_vec(),
                p.knots_v().to_vec(),
                [9, 5],
                pts.clone(),
                neg
            ),
            Err(ShapeError::NonPositiveWeight { index: 7, .. })
        ));
        assert!(matches!(
            NurbsPatch::new(
                2,
                2,
                k(&[0.0, 1.0]),
                p.knots_v().to_vec(),
                [9, 5],
                pts.clone(),
                w.clone()
            ),
            Err(ShapeError::BadKnots {
                field: "knots_u",
                ..
            })
        ));
        // Half the sphere (v from the south pole to the equator only) is open.
        let half_pts: Vec<Vector> = (0..9)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| pts[i * 5 + j])
            .collect();
        let half_w: Vec<Real> = (0..9)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| w[i * 5 + j])
            .collect();
        let half = NurbsPatch::new(
            2,
            2,
            p.knots_u().to_vec(),
            k(&[0.0, 0.0, 0.0, 1.0, 1.0, 1.0]),
            [9, 3],
            half_pts,
            half_w,
        )
        .unwrap();
        assert!(matches!(
            NurbsSurface::new(vec![half]),
            Err(ShapeError::NotClosed { .. })
        ));
        assert!(NurbsSurface::new(vec![]).is_err());
        // The same sphere twice: each seam side is met by three others, one of them running the
        // same way (reported first, as an orientation error).
        assert!(NurbsSurface::new(vec![p.clone(), p.clone()]).is_err());
    }

    /// The pieces reuse each row's bases; they must equal, bit for bit, the pieces evaluated
    /// point by point.
    #[test]
    fn pieces_with_shared_bases_equal_pointwise_evaluation() {
        let s = NurbsSurface::egg(Vector::new(0.1, 0.2, 0.3), 1.0, 1.4).unwrap();
        let (pieces, _) = s.patch_counts(0.2).unwrap();
        let fast = s.surface_patches(0.2).unwrap();
        let (x, w) = gauss2();
        let mut slow = Vec::new();
        for (patch, refined) in s.patches.iter().zip(&pieces) {
            for &((a, b), (c, d), (mu, mv)) in refined {
                let (mu, mv) = (mu as usize, mv as usize);
                let (hu, hv) = ((b - a) / mu as Real, (d - c) / mv as Real);
                for i in 0..mu {
                    for j in 0..mv {
                        let (u0, v0) = (a + i as Real * hu, c + j as Real * hv);
                        let (mut area, mut normal) = (0.0, Vector::ZERO);
                        for (xi, wi) in x.iter().zip(w) {
                            for (xj, wj) in x.iter().zip(w) {
                                let [_, su, sv, ..] = patch.eval(u0 + xi * hu, v0 + xj * hv, 1);
                                let n = su.cross(sv);
                                area += wi * wj * n.length();
                                normal += wi * wj * n;
                            }
                        }
                        slow.push(SurfacePatch {
                            centroid: patch.point(u0 + 0.5 * hu, v0 + 0.5 * hv),
                            normal: normal.normalize_or_zero(),
                            area: area * hu * hv,
                        });
                    }
                }
            }
        }
        assert_eq!(fast, slow);
    }

    #[test]
    fn inward_surfaces_are_flipped() {
        let s = NurbsSurface::sphere(Vector::ZERO, 1.0).unwrap();
        let inward = s.patches()[0].flipped();
        let t = NurbsSurface::new(vec![inward]).unwrap();
        assert!(t.volume() > 0.0);
        let (_, su, sv) = t.patches()[0].derivatives(0.1, 0.3);
        let p = t.patches()[0].point(0.1, 0.3);
        assert!(su.cross(sv).dot(p) > 0.0);
        for patch in t.surface_patches(0.1).unwrap() {
            assert!(patch.normal.dot(patch.centroid) > 0.0);
        }
    }
}
