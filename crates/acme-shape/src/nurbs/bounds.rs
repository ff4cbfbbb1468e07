//! Bounds on the derivatives of a rational B-spline over one knot span, from its control net.
//!
//! Write the curve as S = A / w, with A = Σ Nᵢ wᵢ (Pᵢ − o) and w = Σ Nᵢ wᵢ polynomial on the
//! span (o any origin; we take the local control points' mean). The derivatives of A and w are
//! B-splines whose control points are scaled differences of the wᵢ(Pᵢ − o), wᵢ, so by the
//! convex-hull property |A′| ≤ max |Q¹ᵢ|, |A″| ≤ max |Q²ᵢ| (and the same for w′, w″) over the
//! span's local differences; |S − o| ≤ max |Pᵢ − o| and w ≥ min wᵢ > 0. From A = wS:
//!
//! * |S′| ≤ M1 = (|A′| + |w′|·|S − o|) / w_min
//! * |S″| ≤ M2 = (|A″| + 2|w′|·M1 + |w″|·|S − o|) / w_min
//!
//! and for a tensor-product surface the same with partial derivatives, the mixed one being
//! |S_uv| ≤ (|A_uv| + |w_u|·M1_v + |w_v|·M1_u + |w_uv|·|S − o|) / w_min.
//!
//! These bounds set provably sufficient sampling steps. They are computed on the control net
//! after knot refinement (every span cut in four by knot insertion, which leaves the curve
//! unchanged and brings the net within O(h²) of it), so they exceed the true maxima by little.

use glam::DVec4;

use super::basis::KnotVector;
use crate::{Real, Vector};

/// Derivative bounds of a curve over one span.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CurveBounds {
    pub m1: Real,
    pub m2: Real,
}

/// Derivative bounds of a patch over one span pair.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PatchBounds {
    pub m1u: Real,
    pub m1v: Real,
    pub m2uu: Real,
    pub m2uv: Real,
    pub m2vv: Real,
}

#[inline]
fn xyz_w(q: DVec4) -> (Real, Real) {
    (q.truncate().length(), q.w.abs())
}

fn max_norms(qs: impl Iterator<Item = DVec4>) -> (Real, Real) {
    qs.fold((0.0, 0.0), |(a, b), q| {
        let (x, w) = xyz_w(q);
        (a.max(x), b.max(w))
    })
}

/// Homogeneous local net relative to its mean point: (w(P − o), w), plus max |P − o| and min w.
fn local_net(points: &[Vector], weights: &[Real]) -> (Vec<DVec4>, Real, Real) {
    let o = points.iter().fold(Vector::ZERO, |s, &p| s + p) / points.len() as Real;
    let smax = points
        .iter()
        .map(|&p| (p - o).length())
        .fold(0.0, Real::max);
    let wmin = weights.iter().copied().fold(Real::INFINITY, Real::min);
    let q = points
        .iter()
        .zip(weights)
        .map(|(&p, &w)| ((p - o) * w).extend(w))
        .collect();
    (q, smax, wmin)
}

/// Scaled differences along one direction: the derivative's control points.
/// `q[i]` are consecutive control points with global index `first + i`.
fn differences(q: &[DVec4], kv: &KnotVector, first: usize, order: usize) -> Vec<DVec4> {
    let p = kv.degree();
    let k = kv.knots();
    // order 1: Q¹ᵢ = p (Qᵢ₊₁ − Qᵢ) / (u_{i+p+1} − u_{i+1}); order 2 on top of order 1 with degree
    // p − 1 and knots shifted by one: denominator u_{i+p+1} − u_{i+2}.
    let scale = (p + 1 - order) as Real;
    (0..q.len().saturating_sub(1))
        .map(|i| {
            let g = first + i;
            let den = k[g + p + 1] - k[g + order];
            scale * (q[i + 1] - q[i]) / den
        })
        .collect()
}

pub(crate) fn curve_bounds(
    kv: &KnotVector,
    points: &[Vector],
    weights: &[Real],
    s: usize,
) -> CurveBounds {
    let p = kv.degree();
    let first = s - p;
    let (q0, smax, wmin) = local_net(&points[first..=s], &weights[first..=s]);
    let q1 = differences(&q0, kv, first, 1);
    let q2 = if p >= 2 {
        differences(&q1, kv, first, 2)
    } else {
        Vec::new()
    };
    let (a1, w1) = max_norms(q1.into_iter());
    let (a2, w2) = max_norms(q2.into_iter());
    let m1 = (a1 + w1 * smax) / wmin;
    let m2 = (a2 + 2.0 * w1 * m1 + w2 * smax) / wmin;
    CurveBounds { m1, m2 }
}

/// `points` and `weights` are row-major with `count_v` columns (index i·count_v + j, i along u).
pub(crate) fn patch_bounds(
    kvu: &KnotVector,
    kvv: &KnotVector,
    points: &[Vector],
    weights: &[Real],
    count_v: usize,
    s: usize,
    t: usize,
) -> PatchBounds {
    let (p, q) = (kvu.degree(), kvv.degree());
    let (fu, fv) = (s - p, t - q);
    let mut lp = Vec::with_capacity((p + 1) * (q + 1));
    let mut lw = Vec::with_capacity((p + 1) * (q + 1));
    for i in fu..=s {
        for j in fv..=t {
            lp.push(points[i * count_v + j]);
            lw.push(weights[i * count_v + j]);
        }
    }
    let (net, smax, wmin) = local_net(&lp, &lw);
    let (nu, nv) = (p + 1, q + 1);
    let row = |a: usize| net[a * nv..(a + 1) * nv].to_vec();
    let col = |b: usize| (0..nu).map(|a| net[a * nv + b]).collect::<Vec<_>>();
    // Along u for each column, along v for each row.
    let mut q10 = Vec::new();
    let mut q20 = Vec::new();
    let mut q10_grid: Vec<Vec<DVec4>> = Vec::new(); // [b][a]
    for b in 0..nv {
        let c = col(b);
        let d1 = differences(&c, kvu, fu, 1);
        if p >= 2 {
            q20.extend(differences(&d1, kvu, fu, 2));
        }
        q10.extend(d1.iter().copied());
        q10_grid.push(d1);
    }
    let mut q01 = Vec::new();
    let mut q02 = Vec::new();
    for a in 0..nu {
        let r = row(a);
        let d1 = differences(&r, kvv, fv, 1);
        if q >= 2 {
            q02.extend(differences(&d1, kvv, fv, 2));
        }
        q01.extend(d1);
    }
    // Mixed: differences along v of the u-differences.
    let mut q11 = Vec::new();
    for a in 0..p {
        let line: Vec<DVec4> = (0..nv).map(|b| q10_grid[b][a]).collect();
        q11.extend(differences(&line, kvv, fv, 1));
    }
    let (au, wu) = max_norms(q10.into_iter());
    let (av, wv) = max_norms(q01.into_iter());
    let (auu, wuu) = max_norms(q20.into_iter());
    let (avv, wvv) = max_norms(q02.into_iter());
    let (auv, wuv) = max_norms(q11.into_iter());
    let m1u = (au + wu * smax) / wmin;
    let m1v = (av + wv * smax) / wmin;
    PatchBounds {
        m1u,
        m1v,
        m2uu: (auu + 2.0 * wu * m1u + wuu * smax) / wmin,
        m2vv: (avv + 2.0 * wv * m1v + wvv * smax) / wmin,
        m2uv: (auv + wu * m1v + wv * m1u + wuv * smax) / wmin,
    }
}

/// Each span cut into 2^REFINE_LEVELS by knot insertion before the bounds are taken.
const REFINE_LEVELS: u32 = 2;

/// For every span of the curve (in `kv.spans()` order), the largest parameter step `allow`
/// permits on any of its refined sub-spans.
pub(crate) fn curve_allowed_steps(
    kv: &KnotVector,
    points: &[Vector],
    weights: &[Real],
    allow: impl Fn(CurveBounds) -> Real,
) -> Vec<Real> {
    let mut rk = kv.clone();
    let mut pw: Vec<DVec4> = points
        .iter()
        .zip(weights)
        .map(|(&p, &w)| (p * w).extend(w))
        .collect();
    for u in kv.refinement(REFINE_LEVELS) {
        (rk, pw) = rk.insert(u, &pw);
    }
    let (rp, rw): (Vec<Vector>, Vec<Real>) = pw.iter().map(|q| (q.truncate() / q.w, q.w)).unzip();
    let spans = kv.spans();
    let mut out = vec![Real::INFINITY; spans.len()];
    for (s, a, b) in rk.spans() {
        let mid = 0.5 * (a + b);
        let k = spans
            .iter()
            .position(|&(_, lo, hi)| lo <= mid && mid < hi)
            .unwrap_or(spans.len() - 1);
        out[k] = out[k].min(allow(curve_bounds(&rk, &rp, &rw, s)));
    }
    out
}

/// For every span pair of the patch (u spans outer, v spans inner, in `spans()` order), the
/// largest parameter steps (Δu, Δv) `allow` permits on any of its refined sub-span pairs.
pub(crate) fn patch_allowed_steps(
    ku: &KnotVector,
    kv: &KnotVector,
    points: &[Vector],
    weights: &[Real],
    counts: [usize; 2],
    allow: impl Fn(PatchBounds) -> (Real, Real),
) -> Vec<(Real, Real)> {
    let (su, sv) = (ku.spans(), kv.spans());
    let mut out = vec![(Real::INFINITY, Real::INFINITY); su.len() * sv.len()];
    let locate = |spans: &[(usize, Real, Real)], m: Real| {
        spans
            .iter()
            .position(|&(_, lo, hi)| lo <= m && m < hi)
            .unwrap_or(spans.len() - 1)
    };
    for ((a, b), (c, d), (du, dv)) in refined_patch_steps(ku, kv, points, weights, counts, allow) {
        let o = &mut out[locate(&su, 0.5 * (a + b)) * sv.len() + locate(&sv, 0.5 * (c + d))];
        o.0 = o.0.min(du);
        o.1 = o.1.min(dv);
    }
    out
}

/// A refined span pair: its u interval, v interval, and largest steps (Δu, Δv).
pub(crate) type RefinedSpan = ((Real, Real), (Real, Real), (Real, Real));

/// The refined span pairs of the patch, each with its u and v intervals and the largest steps
/// (Δu, Δv) `allow` permits there.
pub(crate) fn refined_patch_steps(
    ku: &KnotVector,
    kv: &KnotVector,
    points: &[Vector],
    weights: &[Real],
    counts: [usize; 2],
    allow: impl Fn(PatchBounds) -> (Real, Real),
) -> Vec<RefinedSpan> {
    let [nu, nv] = counts;
    let pw: Vec<DVec4> = points
        .iter()
        .zip(weights)
        .map(|(&p, &w)| (p * w).extend(w))
        .collect();
    // Refine along u, column by column.
    let mut rku = ku.clone();
    let mut cols: Vec<Vec<DVec4>> = (0..nv)
        .map(|j| (0..nu).map(|i| pw[i * nv + j]).collect())
        .collect();
    for u in ku.refinement(REFINE_LEVELS) {
        let mut next_k = None;
        for c in &mut cols {
            let (k, q) = rku.insert(u, c);
            *c = q;
            next_k = Some(k);
        }
        rku = next_k.expect("a patch has columns");
    }
    let rnu = cols[0].len();
    // Then along v, row by row.
    let mut rkv = kv.clone();
    let mut rows: Vec<Vec<DVec4>> = (0..rnu)
        .map(|i| cols.iter().map(|c| c[i]).collect())
        .collect();
    for v in kv.refinement(REFINE_LEVELS) {
        let mut next_k = None;
        for r in &mut rows {
            let (k, q) = rkv.insert(v, r);
            *r = q;
            next_k = Some(k);
        }
        rkv = next_k.expect("a patch has rows");
    }
    let rnv = rows[0].len();
    let (rp, rw): (Vec<Vector>, Vec<Real>) = rows
        .iter()
        .flatten()
        .map(|q| (q.truncate() / q.w, q.w))
        .unzip();
    let mut out = Vec::new();
    for (s, a, b) in rku.spans() {
        for (t, c, d) in rkv.spans() {
            out.push((
                (a, b),
                (c, d),
                allow(patch_bounds(&rku, &rkv, &rp, &rw, rnv, s, t)),
            ));
        }
    }
    out
}

/// Largest step so that chords lie within `tol` of the curve (linear interpolation error ≤
/// h²·M2/8) and, with `spacing`, consecutive samples are at most `spacing` apart (≤ M1·h).
/// NaN when a bound overflowed (see [`steps`]).
pub(crate) fn curve_step(b: CurveBounds, tol: Real, spacing: Option<Real>) -> Real {
    if !(b.m1.is_finite() && b.m2.is_finite()) {
        return Real::NAN;
    }
    let mut h = if b.m2 > 0.0 {
        (8.0 * tol / b.m2).sqrt()
    } else {
        Real::INFINITY
    };
    if let (Some(s), true) = (spacing, b.m1 > 0.0) {
        h = h.min(s / b.m1);
    }
    h
}

/// The largest step keeping `m`·step ≤ `size`; NaN when the bound `m` overflowed.
pub(crate) fn bounded_step(size: Real, m: Real) -> Real {
    if !m.is_finite() {
        Real::NAN
    } else if m > 0.0 {
        size / m
    } else {
        Real::INFINITY
    }
}

/// Largest steps (Δu, Δv) so that both triangles of every grid rectangle lie within `tol` of
/// the surface. For a triangle with corners xᵢ and barycentric weights λᵢ, Taylor's theorem at
/// each corner gives |S − IS| ≤ ½·Σλᵢ·Q(x − xᵢ) with Q(d) ≤ α·d_u² + β·d_v², α = M_uu + M_uv,
/// β = M_vv + M_uv (using 2|d_u d_v| ≤ d_u² + d_v²). In coordinates scaled by √α, √β the sum
/// Σλᵢ|x − xᵢ|² is at most the squared circumradius, which for the right triangles of the grid
/// is (α·Δu² + β·Δv²)/4. So the error is at most (α·Δu² + β·Δv²)/8, and Δu = √(4·tol/α),
/// Δv = √(4·tol/β) keep it within tol. With `spacing`, also M1·Δ ≤ spacing.
pub(crate) fn patch_step(b: PatchBounds, tol: Real, spacing: Option<Real>) -> (Real, Real) {
    let bounds = [b.m1u, b.m1v, b.m2uu, b.m2uv, b.m2vv];
    if !bounds.iter().all(|m| m.is_finite()) {
        return (Real::NAN, Real::NAN);
    }
    let step = |m: Real| {
        if m > 0.0 {
            (4.0 * tol / m).sqrt()
        } else {
            Real::INFINITY
        }
    };
    let (mut du, mut dv) = (step(b.m2uu + b.m2uv), step(b.m2vv + b.m2uv));
    if let Some(s) = spacing {
        if b.m1u > 0.0 {
            du = du.min(s / b.m1u);
        }
        if b.m1v > 0.0 {
            dv = dv.min(s / b.m1v);
        }
    }
    (du, dv)
}

/// Sub-steps of a span of width `h` for a largest step `step`, as a float (it may be huge
/// before a budget refuses it): 1 for an infinite step (no constraint), NaN for a step that is
/// zero or NaN (a derivative bound overflowed: the count is unknown).
#[inline]
pub(crate) fn steps(h: Real, step: Real) -> Real {
    if step == Real::INFINITY {
        1.0
    } else if step.is_finite() && step > 0.0 {
        (h / step).ceil().max(1.0)
    } else {
        Real::NAN
    }
}
