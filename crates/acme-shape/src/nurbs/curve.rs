//! Rational B-spline curves in the plane: closed shells ([`NurbsCurve`]) and open half-profiles
//! for surfaces of revolution ([`NurbsProfile`]).

use std::f64::consts::FRAC_1_SQRT_2;
use std::sync::Arc;

use glam::{DVec2, DVec3};

use super::basis::{KnotVector, MAX_DEGREE};
use super::bounds::{bounded_step, curve_allowed_steps, curve_step, steps};
use crate::analytic::check_resolvable;
use crate::budget::{bytes_of, check};
use crate::error::{
    MIN_LENGTH, ShapeError, check_derived, check_finite, check_length, check_positive, invalid,
};
use crate::polygon::{contains_segments, first_self_intersection, point_segment_distance};
use crate::quadrature::{gauss8, integrate};
use crate::{Real, SurfacePatch, Vector};

/// Tolerance of the tessellation kept with each curve, relative to its extent.
const CACHED_TOL: Real = 1e-5;

/// Peak bytes per sample of a curve tessellation: its point and parameter, and the sweep order
/// of the self-intersection test.
pub(crate) const CURVE_BYTES_PER_SAMPLE: usize = 48;

/// The largest ratio of a NURBS curve's (or patch's) largest weight to its smallest. The
/// derivative bounds that set every sampling step grow with the ratio; past 10⁶ they make
/// tessellations and patches explode for no gain in shape.
pub const MAX_WEIGHT_RATIO: Real = 1e6;

/// Weights must lie in [10⁻²⁰, 10²⁰]: a weight multiplies its control point (up to
/// [`crate::MAX_COORDINATE`]) in homogeneous form, which must stay far from overflow.
const WEIGHT_RANGE: (Real, Real) = (1e-20, 1e20);

/// The error for a sampling whose derivative bounds overflowed.
pub(crate) fn bound_overflow(field: &'static str) -> ShapeError {
    ShapeError::Overflow {
        field,
        quantity: "derivative bound (knot spans too narrow or control points too far apart)",
    }
}

/// Degree, knots, control points and weights, validated; evaluation with derivatives.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RationalCurve {
    kv: KnotVector,
    points: Vec<DVec2>,
    weights: Vec<Real>,
    /// Homogeneous control points (w·x, w·y, w).
    pw: Vec<DVec3>,
}

pub(crate) fn check_weights(
    field: &'static str,
    weights: &[Real],
    count: usize,
) -> Result<(), ShapeError> {
    if weights.len() != count {
        return Err(invalid(
            field,
            format!("{} weights for {count} control points", weights.len()),
        ));
    }
    if let Some((index, &value)) = weights
        .iter()
        .enumerate()
        .find(|(_, w)| !(w.is_finite() && **w > 0.0))
    {
        return Err(ShapeError::NonPositiveWeight {
            field,
            index,
            value,
        });
    }
    if weights.is_empty() {
        return Ok(());
    }
    let (lo, hi) = WEIGHT_RANGE;
    if let Some((index, &value)) = weights
        .iter()
        .enumerate()
        .find(|(_, w)| !(lo..=hi).contains(*w))
    {
        return Err(invalid(
            field,
            format!("weight {index} is {value:e}: weights must lie in [{lo:e}, {hi:e}]"),
        ));
    }
    let arg = |better: fn(Real, Real) -> bool| {
        (0..weights.len())
            .reduce(|a, b| if better(weights[b], weights[a]) { b } else { a })
            .unwrap_or(0)
    };
    let (min, max) = (arg(|a, b| a < b), arg(|a, b| a > b));
    if weights[max] > MAX_WEIGHT_RATIO * weights[min] {
        return Err(invalid(
            field,
            format!(
                "weight {max} ({:e}) is more than MAX_WEIGHT_RATIO = {MAX_WEIGHT_RATIO:e} times weight {min} ({:e})",
                weights[max], weights[min]
            ),
        ));
    }
    Ok(())
}

pub(crate) fn check_degree(field: &'static str, degree: usize) -> Result<(), ShapeError> {
    if (1..=MAX_DEGREE).contains(&degree) {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("must be in 1..={MAX_DEGREE}, got {degree}"),
        ))
    }
}

impl RationalCurve {
    pub(crate) fn new(
        degree: usize,
        knots: Vec<Real>,
        points: Vec<DVec2>,
        weights: Vec<Real>,
    ) -> Result<Self, ShapeError> {
        check_degree("degree", degree)?;
        for p in &points {
            check_finite("control_points", &p.to_array())?;
        }
        check_weights("weights", &weights, points.len())?;
        let kv = KnotVector::new("knots", degree, knots, points.len())?;
        let pw = points
            .iter()
            .zip(&weights)
            .map(|(&p, &w)| (p * w).extend(w))
            .collect();
        Ok(Self {
            kv,
            points,
            weights,
            pw,
        })
    }

    pub(crate) fn degree(&self) -> usize {
        self.kv.degree()
    }

    pub(crate) fn knots(&self) -> &[Real] {
        self.kv.knots()
    }

    pub(crate) fn points(&self) -> &[DVec2] {
        &self.points
    }

    pub(crate) fn weights(&self) -> &[Real] {
        &self.weights
    }

    pub(crate) fn domain(&self) -> (Real, Real) {
        self.kv.domain()
    }

    /// Point and derivatives up to order `nd` (≤ 2): [C, C′, C″].
    pub(crate) fn eval(&self, u: Real, nd: usize) -> [DVec2; 3] {
        let p = self.kv.degree();
        let s = self.kv.span(u);
        let d = self.kv.ders(s, u, nd);
        let mut a = [DVec3::ZERO; 3];
        for j in 0..=p {
            let q = self.pw[s - p + j];
            for k in 0..=nd.min(2) {
                a[k] += d[k][j] * q;
            }
        }
        let w = a[0].z;
        let c = a[0].truncate() / w;
        let c1 = (a[1].truncate() - a[1].z * c) / w;
        let c2 = (a[2].truncate() - 2.0 * a[1].z * c1 - a[2].z * c) / w;
        [c, c1, c2]
    }

    #[inline]
    pub(crate) fn point(&self, u: Real) -> DVec2 {
        self.eval(u, 0)[0]
    }

    /// The control points' bounding box's largest side.
    pub(crate) fn net_extent(&self) -> Real {
        let (lo, hi) = crate::polygon::bounds(&self.points);
        (hi - lo).max_element()
    }

    /// Samples per span for [`RationalCurve::sample_params`], and their total (the domain's
    /// end included).
    ///
    /// # Errors
    /// [`ShapeError::Overflow`] when a derivative bound overflowed.
    pub(crate) fn sample_counts(
        &self,
        tol: Real,
        spacing: Option<Real>,
    ) -> Result<(Vec<Real>, Real), ShapeError> {
        let allowed = self.allowed_steps(|b| curve_step(b, tol, spacing));
        let counts: Vec<Real> = self
            .kv
            .spans()
            .into_iter()
            .zip(allowed)
            .map(|((_, a, b), step)| steps(b - a, step))
            .collect();
        let total = counts.iter().sum::<Real>() + 1.0;
        if total.is_nan() {
            return Err(bound_overflow("control_points"));
        }
        Ok((counts, total))
    }

    /// Parameters of samples, span by span (starting at the domain start and ending at its
    /// end), fine enough that the chords lie within `tol` of the curve (and, with `spacing`,
    /// that consecutive samples are at most `spacing` apart): see `bounds`.
    ///
    /// # Errors
    /// [`ShapeError::Overflow`] when a derivative bound overflowed; [`ShapeError::OverBudget`]
    /// (`what`) for more samples than the memory budget holds.
    pub(crate) fn sample_params(
        &self,
        tol: Real,
        spacing: Option<Real>,
        what: &'static str,
    ) -> Result<Vec<Real>, ShapeError> {
        let (counts, total) = self.sample_counts(tol, spacing)?;
        check(what, bytes_of(total, CURVE_BYTES_PER_SAMPLE))?;
        let mut out = Vec::with_capacity(total as usize);
        for ((_, a, b), m) in self.kv.spans().into_iter().zip(counts) {
            let m = m as usize;
            for k in 0..m {
                out.push(a + (b - a) * k as Real / m as Real);
            }
        }
        out.push(self.domain().1);
        Ok(out)
    }

    /// Per span, the largest parameter step `allow` permits given the derivative bounds.
    pub(crate) fn allowed_steps(
        &self,
        allow: impl Fn(super::bounds::CurveBounds) -> Real,
    ) -> Vec<Real> {
        let lifted: Vec<Vector> = self.points.iter().map(|p| p.extend(0.0)).collect();
        curve_allowed_steps(&self.kv, &lifted, &self.weights, allow)
    }

    /// The same curve run backwards.
    pub(crate) fn reversed(&self) -> Self {
        let mut points = self.points.clone();
        points.reverse();
        let mut weights = self.weights.clone();
        weights.reverse();
        let pw = points
            .iter()
            .zip(&weights)
            .map(|(&p, &w)| (p * w).extend(w))
            .collect();
        Self {
            kv: self.kv.reversed(),
            points,
            weights,
            pw,
        }
    }

    /// ∫ f(u) du over the domain, eight Gauss points on each of `pieces` parts of every span.
    pub(crate) fn integrate(&self, pieces: usize, mut f: impl FnMut(Real) -> Real) -> Real {
        self.kv
            .spans()
            .iter()
            .map(|&(_, a, b)| integrate(a, b, pieces, &mut f))
            .sum()
    }

    /// The non-empty spans.
    pub(crate) fn spans(&self) -> Vec<(usize, Real, Real)> {
        self.kv.spans()
    }

    /// The nearest point to `p` by Newton from parameter `u0`, wrapping around the domain when
    /// `closed`: (parameter, point), or `None` when Newton fails.
    pub(crate) fn project(&self, p: DVec2, u0: Real, closed: bool) -> Option<(Real, DVec2)> {
        let (a, b) = self.domain();
        let mut u = u0;
        for _ in 0..30 {
            let [c, c1, c2] = self.eval(u, 2);
            let r = c - p;
            let f = c1.dot(r);
            let df = c1.length_squared() + c2.dot(r);
            if df.is_nan() || df <= 0.0 {
                return None;
            }
            let step = f / df;
            let mut next = u - step;
            if closed {
                next = a + (next - a).rem_euclid(b - a);
            } else {
                next = next.clamp(a, b);
            }
            let done = (next - u).abs() * c1.length() < 1e-15 * (1.0 + c.length());
            u = next;
            if done {
                break;
            }
        }
        let c = self.point(u);
        c.is_finite().then_some((u, c))
    }
}

/// A polyline through curve samples, with the tolerance it was made for.
#[derive(Clone, Debug)]
pub(crate) struct CurveTessellation {
    pub tol: Real,
    /// Closed polyline: the last point connects back to the first.
    pub points: Vec<DVec2>,
    /// Parameter of each point, plus the domain's end (so `params.len() == points.len() + 1`).
    pub params: Vec<Real>,
}

impl CurveTessellation {
    pub(crate) fn edges(&self) -> impl Iterator<Item = [DVec2; 2]> + '_ {
        let n = self.points.len();
        (0..n).map(move |i| [self.points[i], self.points[(i + 1) % n]])
    }
}

/// A closed planar NURBS curve (thesis id 4), counter-clockwise.
#[derive(Clone, Debug)]
pub struct NurbsCurve {
    curve: RationalCurve,
    area: Real,
    perimeter: Real,
    aabb: (Vector, Vector),
    tess: Arc<CurveTessellation>,
}

impl PartialEq for NurbsCurve {
    fn eq(&self, other: &Self) -> bool {
        self.curve == other.curve
    }
}

impl NurbsCurve {
    /// A closed curve of `degree` over `knots` (`control_points.len() + degree + 1` of them,
    /// non-decreasing) with positive `weights`, one per control point. The curve must end where
    /// it starts and must not cross itself; a clockwise curve is reversed (so
    /// [`NurbsCurve::control_points`] run counter-clockwise).
    ///
    /// Control points must lie within ±[`crate::MAX_COORDINATE`] and span at least
    /// [`crate::MIN_LENGTH`]; weights must lie in [10⁻²⁰, 10²⁰], the largest at most
    /// [`MAX_WEIGHT_RATIO`] times the smallest.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (degree, control points, weights count or range),
    /// [`ShapeError::BadKnots`], [`ShapeError::NonPositiveWeight`], [`ShapeError::NotClosed`],
    /// [`ShapeError::SelfIntersecting`] (found on a tessellation within 10⁻⁵ of the extent);
    /// [`ShapeError::Overflow`] when the area, the length or a derivative bound overflows;
    /// [`ShapeError::OverBudget`] when that tessellation would not fit the memory budget.
    pub fn new(
        degree: usize,
        knots: Vec<Real>,
        control_points: Vec<DVec2>,
        weights: Vec<Real>,
    ) -> Result<Self, ShapeError> {
        let curve = RationalCurve::new(degree, knots, control_points, weights)?;
        let (a, b) = curve.domain();
        let extent = curve.net_extent();
        if extent.is_nan() || extent <= 0.0 {
            return Err(invalid("control_points", "all control points coincide"));
        }
        if extent < MIN_LENGTH {
            return Err(invalid(
                "control_points",
                format!("the control net's extent {extent} is below MIN_LENGTH = {MIN_LENGTH:e}"),
            ));
        }
        let (start, end) = (curve.point(a), curve.point(b));
        if (start - end).length() > 1e-9 * extent {
            return Err(ShapeError::NotClosed {
                field: "control_points",
                reason: format!("the curve starts at {start} and ends at {end}"),
            });
        }
        let signed = 0.5
            * curve.integrate(4, |u| {
                let [c, c1, _] = curve.eval(u, 1);
                c.perp_dot(c1)
            });
        check_derived("control_points", "area", signed)?;
        if signed.abs() <= 1e-12 * extent * extent {
            return Err(invalid("control_points", "the curve encloses zero area"));
        }
        let curve = if signed < 0.0 {
            curve.reversed()
        } else {
            curve
        };
        let tess = Arc::new(tessellate(&curve, CACHED_TOL * extent)?);
        if let Some((first, second)) = first_self_intersection(&tess.points) {
            return Err(ShapeError::SelfIntersecting {
                field: "control_points",
                first,
                second,
            });
        }
        let perimeter = curve.integrate(4, |u| curve.eval(u, 1)[1].length());
        check_derived("control_points", "length", perimeter)?;
        let aabb = curve_aabb(&curve, &tess);
        Ok(Self {
            curve,
            area: signed.abs(),
            perimeter,
            aabb,
            tess,
        })
    }

    /// The exact circle as a rational quadratic: 9 control points on the square around it,
    /// weights 1 and √2/2, knots 0, 0, 0, ¼, ¼, ½, ½, ¾, ¾, 1, 1, 1.
    ///
    /// # Errors
    /// As [`crate::Circle::new`].
    pub fn circle(centre: DVec2, radius: Real) -> Result<Self, ShapeError> {
        check_finite("centre", &centre.to_array())?;
        check_length("radius", radius)?;
        check_resolvable(&centre.to_array(), radius)?;
        let (points, weights, knots) = unit_circle();
        let points = points.into_iter().map(|p| centre + radius * p).collect();
        Self::new(2, knots, points, weights)
    }

    /// The degree.
    #[must_use]
    pub fn degree(&self) -> usize {
        self.curve.degree()
    }

    /// The knot vector.
    #[must_use]
    pub fn knots(&self) -> &[Real] {
        self.curve.knots()
    }

    /// The control points (counter-clockwise).
    #[must_use]
    pub fn control_points(&self) -> &[DVec2] {
        self.curve.points()
    }

    /// The weights.
    #[must_use]
    pub fn weights(&self) -> &[Real] {
        self.curve.weights()
    }

    /// The parameter domain.
    #[must_use]
    pub fn domain(&self) -> (Real, Real) {
        self.curve.domain()
    }

    /// The curve point at parameter `u` (clamped to the domain).
    #[must_use]
    pub fn point(&self, u: Real) -> DVec2 {
        self.curve.point(u)
    }

    /// Point and first derivative at `u`.
    #[must_use]
    pub fn point_and_derivative(&self, u: Real) -> (DVec2, DVec2) {
        let [c, c1, _] = self.curve.eval(u, 1);
        (c, c1)
    }

    /// Lower and upper corners of the bounding box (z = 0): the sampled extremes refined by
    /// golden-section search.
    #[must_use]
    pub fn aabb(&self) -> (Vector, Vector) {
        self.aabb
    }

    /// Enclosed area, by Gauss quadrature of ½∮(x dy − y dx) (exact to rounding for the
    /// circle).
    #[must_use]
    pub fn area(&self) -> Real {
        self.area
    }

    /// Length, by Gauss quadrature.
    #[must_use]
    pub fn perimeter(&self) -> Real {
        self.perimeter
    }

    /// Points of the tessellation kept with the curve.
    pub(crate) fn kept_samples(&self) -> Real {
        self.tess.points.len() as Real
    }

    /// Samples a new tessellation within `tol` would have (0 when the kept one is fine
    /// enough).
    pub(crate) fn tessellation_samples(&self, tol: Real) -> Result<Real, ShapeError> {
        if self.tess.tol <= tol {
            Ok(0.0)
        } else {
            Ok(self.curve.sample_counts(tol, None)?.1)
        }
    }

    pub(crate) fn tessellation(&self, tol: Real) -> Result<Arc<CurveTessellation>, ShapeError> {
        if self.tess.tol <= tol {
            Ok(Arc::clone(&self.tess))
        } else {
            Ok(Arc::new(tessellate(&self.curve, tol)?))
        }
    }

    /// Inside the polyline kept with the curve (within 10⁻⁵ of the extent of the curve), by the
    /// exact crossing rule the rasteriser uses.
    #[must_use]
    pub fn contains(&self, p: DVec2) -> bool {
        contains_segments(self.tess.edges(), p)
    }

    /// Distance to the curve by Newton from the nearest tessellation point, negative inside.
    #[must_use]
    pub fn signed_distance(&self, p: DVec2) -> Real {
        let t = &self.tess;
        let n = t.points.len();
        let (mut best, mut best_d) = (0, Real::INFINITY);
        for i in 0..n {
            let d = point_segment_distance(p, t.points[i], t.points[(i + 1) % n]);
            if d < best_d {
                best = i;
                best_d = d;
            }
        }
        let (a, b) = (t.points[best], t.points[(best + 1) % n]);
        let d = b - a;
        let s = ((p - a).dot(d) / d.length_squared()).clamp(0.0, 1.0);
        let u0 = t.params[best] + s * (t.params[best + 1] - t.params[best]);
        match self.curve.project(p, u0, true) {
            Some((u, c)) if (c - p).length() <= best_d + 2.0 * t.tol => {
                let dist = (c - p).length();
                if dist < 4.0 * t.tol {
                    let c1 = self.curve.eval(u, 1)[1];
                    let outward = DVec2::new(c1.y, -c1.x);
                    if outward.length() > 0.0 {
                        return if (p - c).dot(outward) < 0.0 {
                            -dist
                        } else {
                            dist
                        };
                    }
                }
                if self.contains(p) { -dist } else { dist }
            }
            _ => {
                if self.contains(p) {
                    -best_d
                } else {
                    best_d
                }
            }
        }
    }

    /// Arcs no longer than `max_size` (the derivative bound times the parameter step), with
    /// Gauss-quadrature lengths; centroid the curve point at the arc's mid-parameter, normal the
    /// outward normal there.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] (`max_size`) unless positive and finite;
    /// [`ShapeError::Overflow`] when a derivative bound overflows;
    /// [`ShapeError::OverBudget`] for more pieces than the memory budget holds.
    pub fn surface_patches(&self, max_size: Real) -> Result<Vec<SurfacePatch>, ShapeError> {
        check_positive("max_size", max_size)?;
        let (counts, total) = self.patch_counts(max_size)?;
        check(
            "surface patches",
            bytes_of(total, size_of::<SurfacePatch>()),
        )?;
        let mut out = Vec::with_capacity(total as usize);
        self.patches_into(&counts, &mut out);
        Ok(out)
    }

    /// Arcs per span of [`NurbsCurve::surface_patches`], and their total.
    pub(crate) fn patch_counts(&self, max_size: Real) -> Result<(Vec<Real>, Real), ShapeError> {
        let allowed = self.curve.allowed_steps(|b| bounded_step(max_size, b.m1));
        let counts: Vec<Real> = self
            .curve
            .spans()
            .into_iter()
            .zip(allowed)
            .map(|((_, a, b), step)| steps(b - a, step))
            .collect();
        let total: Real = counts.iter().sum();
        if total.is_nan() {
            return Err(bound_overflow("control_points"));
        }
        Ok((counts, total))
    }

    pub(crate) fn patches_into(&self, counts: &[Real], out: &mut Vec<SurfacePatch>) {
        let (x, w) = gauss8();
        for ((_, a, b), &m) in self.curve.spans().into_iter().zip(counts) {
            let m = m as usize;
            let h = (b - a) / m as Real;
            for k in 0..m {
                let u0 = a + k as Real * h;
                let len: Real = x
                    .iter()
                    .zip(w)
                    .map(|(xi, wi)| wi * self.curve.eval(u0 + xi * h, 1)[1].length())
                    .sum::<Real>()
                    * h;
                let [c, c1, _] = self.curve.eval(u0 + 0.5 * h, 1);
                let normal = DVec2::new(c1.y, -c1.x).normalize_or_zero();
                out.push(SurfacePatch {
                    centroid: c.extend(0.0),
                    normal: normal.extend(0.0),
                    area: len,
                });
            }
        }
    }

    /// How many samples [`NurbsCurve::spaced_samples`] takes.
    pub(crate) fn spaced_sample_count(&self, spacing: Real) -> Result<Real, ShapeError> {
        Ok(self.curve.sample_counts(Real::INFINITY, Some(spacing))?.1)
    }

    /// The classic (thesis) shell samples: curve points no more than `spacing` apart.
    pub(crate) fn spaced_samples(&self, spacing: Real) -> Result<Vec<DVec2>, ShapeError> {
        Ok(self
            .curve
            .sample_params(Real::INFINITY, Some(spacing), "shell samples")?
            .into_iter()
            .map(|u| self.curve.point(u))
            .collect())
    }
}

/// Unit circle as 9 rational quadratic control points (square corners and side midpoints).
pub(crate) fn unit_circle() -> (Vec<DVec2>, Vec<Real>, Vec<Real>) {
    let pts = [
        (1.0, 0.0),
        (1.0, 1.0),
        (0.0, 1.0),
        (-1.0, 1.0),
        (-1.0, 0.0),
        (-1.0, -1.0),
        (0.0, -1.0),
        (1.0, -1.0),
        (1.0, 0.0),
    ];
    let points = pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
    let weights = (0..9)
        .map(|i| if i % 2 == 1 { FRAC_1_SQRT_2 } else { 1.0 })
        .collect();
    let knots = vec![
        0.0, 0.0, 0.0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1.0, 1.0, 1.0,
    ];
    (points, weights, knots)
}

pub(crate) fn tessellate(
    curve: &RationalCurve,
    tol: Real,
) -> Result<CurveTessellation, ShapeError> {
    let params = curve.sample_params(tol, None, "curve tessellation")?;
    let points = params[..params.len() - 1]
        .iter()
        .map(|&u| curve.point(u))
        .collect();
    Ok(CurveTessellation {
        tol,
        points,
        params,
    })
}

/// Golden-section search for the maximum of `f` on [a, b].
pub(crate) fn golden_max(a: Real, b: Real, f: impl Fn(Real) -> Real) -> Real {
    let g = 0.5 * (5.0_f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (a, b);
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..80 {
        if f1 < f2 {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        } else {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        }
    }
    f(a).max(f(b)).max(f1).max(f2)
}

fn curve_aabb(curve: &RationalCurve, tess: &CurveTessellation) -> (Vector, Vector) {
    let (mut lo, mut hi) = crate::polygon::bounds(&tess.points);
    let n = tess.points.len();
    for axis in 0..2 {
        for sign in [1.0, -1.0] {
            let value = |i: usize| sign * tess.points[i][axis];
            let mut order: Vec<usize> = (0..n).collect();
            order.sort_by(|&i, &j| value(j).total_cmp(&value(i)));
            let mut best = value(order[0]);
            for &i in order.iter().take(8) {
                let f = |u: Real| sign * curve.point(u)[axis];
                let prev = if i == 0 {
                    tess.params[n - 1]
                } else {
                    tess.params[i - 1]
                };
                let next = tess.params[i + 1];
                let here = tess.params[i];
                best = best.max(golden_max(here, next, f));
                if i == 0 {
                    best = best.max(golden_max(prev, tess.params[n], f));
                } else {
                    best = best.max(golden_max(prev, here, f));
                }
            }
            if sign > 0.0 {
                hi[axis] = hi[axis].max(best);
            } else {
                lo[axis] = lo[axis].min(-best);
            }
        }
    }
    (lo.extend(0.0), hi.extend(0.0))
}

/// An open planar NURBS curve in the half-plane x ≥ 0 from the axis x = 0 back to it: the
/// half-profile (x = distance from the axis, y = height) that [`super::NurbsSurface::revolve`]
/// turns about the axis.
#[derive(Clone, Debug, PartialEq)]
pub struct NurbsProfile {
    pub(crate) curve: RationalCurve,
}

impl NurbsProfile {
    /// A profile of `degree` over `knots` with positive `weights`. Its control points must lie
    /// in x ≥ 0 (so the curve does) and it must start and end on the axis (x = 0).
    ///
    /// # Errors
    /// As [`NurbsCurve::new`] for degree, knots and weights; [`ShapeError::InvalidField`]
    /// (`control_points`) for a point with x < 0 or ends off the axis.
    pub fn new(
        degree: usize,
        knots: Vec<Real>,
        control_points: Vec<DVec2>,
        weights: Vec<Real>,
    ) -> Result<Self, ShapeError> {
        let curve = RationalCurve::new(degree, knots, control_points, weights)?;
        if let Some(i) = curve.points().iter().position(|p| p.x < 0.0) {
            return Err(invalid(
                "control_points",
                format!("control point {i} has x < 0: the profile must stay in x ≥ 0"),
            ));
        }
        let extent = curve.net_extent();
        let (a, b) = curve.domain();
        for (end, u) in [("start", a), ("end", b)] {
            let x = curve.point(u).x;
            if x.abs() > 1e-12 * extent {
                return Err(invalid(
                    "control_points",
                    format!("the profile must {end} on the axis x = 0, but x = {x}"),
                ));
            }
        }
        Ok(Self { curve })
    }

    /// A half circle from (0, −radius) to (0, radius): five control points, weights 1, √2/2.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] for a radius that is not positive and finite.
    pub fn semicircle(radius: Real) -> Result<Self, ShapeError> {
        Self::egg(radius, 1.0)
    }

    /// Two quarter ellipses joined at the equator (radius `radius` there): from (0, −radius)
    /// up to (0, elongation·radius). `elongation` = 1 is the half circle.
    ///
    /// # Errors
    /// [`ShapeError::InvalidField`] for a radius or elongation that is not positive and finite,
    /// a radius outside [[`crate::MIN_LENGTH`], [`crate::MAX_COORDINATE`]], or a height
    /// (elongation × radius) outside it.
    pub fn egg(radius: Real, elongation: Real) -> Result<Self, ShapeError> {
        check_length("radius", radius)?;
        check_positive("elongation", elongation)?;
        let top = elongation * radius;
        check_length("elongation", top).map_err(|_| {
            invalid(
                "elongation",
                format!("the height {top} (elongation × radius) must lie in [MIN_LENGTH, MAX_COORDINATE]"),
            )
        })?;
        let points = vec![
            DVec2::new(0.0, -radius),
            DVec2::new(radius, -radius),
            DVec2::new(radius, 0.0),
            DVec2::new(radius, top),
            DVec2::new(0.0, top),
        ];
        let weights = vec![1.0, FRAC_1_SQRT_2, 1.0, FRAC_1_SQRT_2, 1.0];
        let knots = vec![0.0, 0.0, 0.0, 0.5, 0.5, 1.0, 1.0, 1.0];
        Self::new(2, knots, points, weights)
    }

    /// The point at parameter `u`.
    #[must_use]
    pub fn point(&self, u: Real) -> DVec2 {
        self.curve.point(u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::signed_area;
    use std::f64::consts::PI;

    #[test]
    fn nurbs_circle_is_exact() {
        let c = NurbsCurve::circle(DVec2::new(0.3, -1.2), 2.5).unwrap();
        let (a, b) = c.domain();
        for i in 0..=1000 {
            let u = a + (b - a) * i as Real / 1000.0;
            let r = (c.point(u) - DVec2::new(0.3, -1.2)).length();
            assert!((r - 2.5).abs() < 1e-12, "u = {u}: r = {r}");
        }
        assert!((c.area() - PI * 6.25).abs() < 1e-12 * c.area());
        assert!((c.perimeter() - 5.0 * PI).abs() < 1e-12 * c.perimeter());
        let (lo, hi) = c.aabb();
        assert!(
            (lo - Vector::new(0.3 - 2.5, -1.2 - 2.5, 0.0))
                .abs()
                .max_element()
                < 1e-12
        );
        assert!(
            (hi - Vector::new(0.3 + 2.5, -1.2 + 2.5, 0.0))
                .abs()
                .max_element()
                < 1e-12
        );
        // Signed distance: Newton lands on the true circle.
        for p in [
            DVec2::new(3.0, 1.0),
            DVec2::new(0.5, -1.0),
            DVec2::new(2.8, -1.2),
        ] {
            let exact = (p - DVec2::new(0.3, -1.2)).length() - 2.5;
            assert!((c.signed_distance(p) - exact).abs() < 1e-12, "{p}");
        }
    }

    #[test]
    fn clockwise_curves_are_reversed() {
        let (pts, w, k) = unit_circle();
        let cw: Vec<DVec2> = pts.iter().map(|p| DVec2::new(p.x, -p.y)).collect();
        let c = NurbsCurve::new(2, k, cw, w).unwrap();
        assert!(signed_area(c.control_points()) > 0.0);
        assert!(c.contains(DVec2::new(0.2, 0.1)));
    }

    #[test]
    fn bad_curves_are_rejected() {
        let (pts, w, k) = unit_circle();
        let mut open = pts.clone();
        open[8] = DVec2::new(1.0, 0.1);
        assert!(matches!(
            NurbsCurve::new(2, k.clone(), open, w.clone()),
            Err(ShapeError::NotClosed { .. })
        ));
        let mut neg = w.clone();
        neg[3] = -0.5;
        assert!(matches!(
            NurbsCurve::new(2, k.clone(), pts.clone(), neg),
            Err(ShapeError::NonPositiveWeight { index: 3, .. })
        ));
        let mut zero = w.clone();
        zero[0] = 0.0;
        assert!(NurbsCurve::new(2, k.clone(), pts.clone(), zero).is_err());
        assert!(matches!(
            NurbsCurve::new(2, k[1..].to_vec(), pts.clone(), w.clone()),
            Err(ShapeError::BadKnots { .. })
        ));
        let mut dec = k.clone();
        dec.swap(3, 5);
        assert!(matches!(
            NurbsCurve::new(2, dec, pts.clone(), w.clone()),
            Err(ShapeError::BadKnots { .. })
        ));
        assert!(NurbsCurve::new(0, k.clone(), pts.clone(), w.clone()).is_err());
        assert!(NurbsCurve::new(2, k.clone(), pts.clone(), w[1..].to_vec()).is_err());
        // A figure eight (degree 1 through a bow tie) crosses itself.
        let bow = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
            DVec2::new(0.0, 0.0),
        ];
        let kn = vec![0.0, 0.0, 0.25, 0.5, 0.75, 1.0, 1.0];
        assert!(NurbsCurve::new(1, kn, bow, vec![1.0; 5]).is_err());
        assert!(NurbsCurve::circle(DVec2::ZERO, 0.0).is_err());
        assert!(NurbsProfile::egg(1.0, -1.0).is_err());
    }

    #[test]
    fn tessellation_honours_its_tolerance() {
        let c = NurbsCurve::circle(DVec2::ZERO, 1.0).unwrap();
        for tol in [1e-2, 1e-3, 1e-4] {
            let t = tessellate(&c.curve, tol).unwrap();
            // Chord sagitta of a unit circle: 1 − cos(θ/2) for the largest chord.
            let worst = t
                .edges()
                .map(|[a, b]| 1.0 - (0.5 * (a + b)).length())
                .fold(0.0, Real::max);
            assert!(worst <= tol, "tol {tol}: sagitta {worst}");
            // The bound is not wildly pessimistic either.
            assert!(
                worst > tol / 4.0,
                "tol {tol}: sagitta {worst}, {} points",
                t.points.len()
            );
        }
    }
}
