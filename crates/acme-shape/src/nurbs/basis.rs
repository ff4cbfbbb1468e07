//! Knot vectors and B-spline basis functions with derivatives (The NURBS Book, A2.1 and A2.3).

use crate::Real;
use crate::error::ShapeError;

/// The highest degree accepted (basis values live in fixed arrays of this size + 1).
pub const MAX_DEGREE: usize = 10;
pub(crate) const MAXP1: usize = MAX_DEGREE + 1;

/// Basis values and derivatives at one parameter: `ders[k][j]` is the k-th derivative of the
/// j-th non-zero basis function (index `span − degree + j`).
pub(crate) type Ders = [[Real; MAXP1]; 3];

/// The narrowest domain a knot vector may have, relative to its largest knot's magnitude.
pub const MIN_RELATIVE_DOMAIN: Real = 1e-9;

/// A validated knot vector of a given degree for a given number of control points.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct KnotVector {
    degree: usize,
    knots: Vec<Real>,
    count: usize,
}

impl KnotVector {
    /// Checks: 1 ≤ degree ≤ [`MAX_DEGREE`], count > degree, `count + degree + 1` knots, finite,
    /// non-decreasing, a non-empty domain, and no knot repeated more than `degree` times inside
    /// the domain (that would break the curve).
    pub(crate) fn new(
        field: &'static str,
        degree: usize,
        knots: Vec<Real>,
        count: usize,
    ) -> Result<Self, ShapeError> {
        let bad = |reason: String| ShapeError::BadKnots { field, reason };
        if degree == 0 || degree > MAX_DEGREE {
            return Err(bad(format!(
                "degree must be in 1..={MAX_DEGREE}, got {degree}"
            )));
        }
        if count <= degree {
            return Err(bad(format!(
                "degree {degree} needs at least {} control points, got {count}",
                degree + 1
            )));
        }
        if knots.len() != count + degree + 1 {
            return Err(bad(format!(
                "{} knots given, but {count} control points of degree {degree} need {}",
                knots.len(),
                count + degree + 1
            )));
        }
        if let Some(i) = knots.iter().position(|k| !k.is_finite()) {
            return Err(bad(format!("knot {i} is {}", knots[i])));
        }
        let range = knots[knots.len() - 1] - knots[0];
        if !range.is_finite() {
            return Err(bad(format!(
                "the knots run from {} to {}, a range that overflows f64",
                knots[0],
                knots[knots.len() - 1]
            )));
        }
        if let Some(i) = knots.windows(2).position(|w| w[1] < w[0]) {
            return Err(bad(format!(
                "knots must not decrease: knot {} = {} follows {}",
                i + 1,
                knots[i + 1],
                knots[i]
            )));
        }
        let (a, b) = (knots[degree], knots[count]);
        if a >= b {
            return Err(bad(format!("empty domain [{a}, {b}]")));
        }
        // A domain this narrow beside the knots' magnitude cannot be sampled (its parameters
        // round together) and the reversed curve's domain rounds to nothing (fuzz:
        // nurbs_curve 111159, seed 2026: knots up to 5e114 round a domain of width ~1e100).
        let scale = knots[0].abs().max(knots[knots.len() - 1].abs());
        if b - a <= MIN_RELATIVE_DOMAIN * scale {
            return Err(bad(format!(
                "the domain [{a}, {b}] is narrower than {MIN_RELATIVE_DOMAIN:e} of the largest \
                 knot ({scale:e}): its parameters cannot be told apart"
            )));
        }
        let mut i = degree + 1;
        while i < count {
            let m = knots[i..count]
                .iter()
                .take_while(|&&k| k == knots[i])
                .count();
            if m > degree {
                return Err(bad(format!(
                    "interior knot {} repeats {m} times, more than the degree {degree}",
                    knots[i]
                )));
            }
            i += m;
        }
        Ok(Self {
            degree,
            knots,
            count,
        })
    }

    /// Inserts knot `u` once (Boehm): returns the new knot vector and control points (any
    /// homogeneous type). The curve is unchanged.
    pub(crate) fn insert<T>(&self, u: Real, pw: &[T]) -> (Self, Vec<T>)
    where
        T: Copy + std::ops::Mul<Real, Output = T> + std::ops::Add<Output = T>,
    {
        let p = self.degree;
        let k = self.span(u);
        let mut q = Vec::with_capacity(pw.len() + 1);
        for i in 0..=pw.len() {
            if i + p <= k {
                q.push(pw[i]);
            } else if i > k {
                q.push(pw[i - 1]);
            } else {
                let a = (u - self.knots[i]) / (self.knots[i + p] - self.knots[i]);
                q.push(pw[i] * a + pw[i - 1] * (1.0 - a));
            }
        }
        let mut knots = self.knots.clone();
        knots.insert(k + 1, u);
        (
            Self {
                degree: p,
                knots,
                count: self.count + 1,
            },
            q,
        )
    }

    /// The midpoints of every span, `levels` times over (each span cut into 2^levels).
    pub(crate) fn refinement(&self, levels: u32) -> Vec<Real> {
        let mut breaks: Vec<Real> = self.spans().iter().map(|&(_, a, _)| a).collect();
        breaks.push(self.domain().1);
        let mut inserted = Vec::new();
        for _ in 0..levels {
            let mut next = vec![breaks[0]];
            for w in breaks.windows(2) {
                let m = 0.5 * (w[0] + w[1]);
                inserted.push(m);
                next.push(m);
                next.push(w[1]);
            }
            breaks = next;
        }
        inserted
    }

    #[inline]
    pub(crate) fn degree(&self) -> usize {
        self.degree
    }

    #[inline]
    pub(crate) fn knots(&self) -> &[Real] {
        &self.knots
    }

    /// The parameter domain [u_p, u_n].
    #[inline]
    pub(crate) fn domain(&self) -> (Real, Real) {
        (self.knots[self.degree], self.knots[self.count])
    }

    /// The span s (u_s ≤ u < u_{s+1}, non-empty) holding u; the domain's end belongs to the
    /// last span, parameters outside are clamped.
    pub(crate) fn span(&self, u: Real) -> usize {
        let (p, n) = (self.degree, self.count);
        let (a, b) = self.domain();
        if u >= b {
            // Last non-empty span.
            let mut s = n - 1;
            // `new` keeps the domain non-empty, so a non-empty span exists at or above p.
            while s > p && self.knots[s] >= self.knots[s + 1] {
                s -= 1;
            }
            return s;
        }
        if u <= a {
            let mut s = p;
            while s + 1 < n && self.knots[s + 1] <= a {
                s += 1;
            }
            return s;
        }
        // Binary search in [p, n): knots[lo] <= u < knots[hi].
        let (mut lo, mut hi) = (p, n);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if u < self.knots[mid] {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        lo
    }

    /// The non-empty spans of the domain: (span index, start, end).
    pub(crate) fn spans(&self) -> Vec<(usize, Real, Real)> {
        (self.degree..self.count)
            .filter(|&s| self.knots[s] < self.knots[s + 1])
            .map(|s| (s, self.knots[s], self.knots[s + 1]))
            .collect()
    }

    /// Basis functions and their derivatives up to order `nd` (≤ 2) on span `s` at `u`.
    pub(crate) fn ders(&self, s: usize, u: Real, nd: usize) -> Ders {
        let p = self.degree;
        let k = &self.knots;
        let mut ndu = [[0.0; MAXP1]; MAXP1];
        let mut left = [0.0; MAXP1];
        let mut right = [0.0; MAXP1];
        ndu[0][0] = 1.0;
        for j in 1..=p {
            left[j] = u - k[s + 1 - j];
            right[j] = k[s + j] - u;
            let mut saved = 0.0;
            for r in 0..j {
                ndu[j][r] = right[r + 1] + left[j - r];
                let temp = ndu[r][j - 1] / ndu[j][r];
                ndu[r][j] = saved + right[r + 1] * temp;
                saved = left[j - r] * temp;
            }
            ndu[j][j] = saved;
        }
        let mut ders: Ders = [[0.0; MAXP1]; 3];
        for j in 0..=p {
            ders[0][j] = ndu[j][p];
        }
        let nd = nd.min(p).min(2);
        let mut a = [[0.0; MAXP1]; 2];
        for r in 0..=p {
            let (mut s1, mut s2) = (0, 1);
            a[0][0] = 1.0;
            for kk in 1..=nd {
                let mut d = 0.0;
                let rk = r as isize - kk as isize;
                let pk = p - kk;
                if r >= kk {
                    a[s2][0] = a[s1][0] / ndu[pk + 1][rk as usize];
                    d = a[s2][0] * ndu[rk as usize][pk];
                }
                let j1 = if rk >= -1 { 1 } else { (-rk) as usize };
                let j2 = if r as isize - 1 <= pk as isize {
                    kk - 1
                } else {
                    p - r
                };
                for j in j1..=j2 {
                    let idx = (rk + j as isize) as usize;
                    a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][idx];
                    d += a[s2][j] * ndu[idx][pk];
                }
                if r <= pk {
                    a[s2][kk] = -a[s1][kk - 1] / ndu[pk + 1][r];
                    d += a[s2][kk] * ndu[r][pk];
                }
                ders[kk][r] = d;
                std::mem::swap(&mut s1, &mut s2);
            }
        }
        let mut factor = p as Real;
        for (kk, row) in ders.iter_mut().enumerate().take(nd + 1).skip(1) {
            for x in row.iter_mut().take(p + 1) {
                *x *= factor;
            }
            factor *= (p - kk) as Real;
        }
        ders
    }

    /// The same knots mirrored (u ↦ a + b − u), for reversing a curve's direction.
    pub(crate) fn reversed(&self) -> Self {
        let (first, last) = (self.knots[0], self.knots[self.knots.len() - 1]);
        let knots = self.knots.iter().rev().map(|&k| first + last - k).collect();
        Self {
            degree: self.degree,
            knots,
            count: self.count,
        }
    }

    /// Distinct knots inside the domain, normalised to [0, 1] (the span breakpoints).
    pub(crate) fn breakpoints(&self) -> Vec<Real> {
        let (a, b) = self.domain();
        let mut out: Vec<Real> = self
            .spans()
            .iter()
            .map(|&(_, lo, _)| (lo - a) / (b - a))
            .collect();
        out.push(1.0);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_a_partition_of_unity_with_matching_derivatives() {
        let kv = KnotVector::new(
            "k",
            3,
            vec![0.0, 0.0, 0.0, 0.0, 0.3, 0.5, 0.5, 1.0, 1.0, 1.0, 1.0],
            7,
        )
        .unwrap();
        for i in 0..=50 {
            let u = i as Real / 50.0;
            let s = kv.span(u);
            let d = kv.ders(s, u, 2);
            let sum: Real = d[0][..4].iter().sum();
            assert!((sum - 1.0).abs() < 1e-14);
            assert!(d[1][..4].iter().sum::<Real>().abs() < 1e-12);
            assert!(d[2][..4].iter().sum::<Real>().abs() < 1e-10);
            // Central differences of the basis on the same span.
            let h = 1e-6;
            let (lo, hi) = (kv.knots()[s], kv.knots()[s + 1]);
            if u - h > lo && u + h < hi {
                let (dp, dm) = (kv.ders(s, u + h, 0), kv.ders(s, u - h, 0));
                for j in 0..4 {
                    let fd = (dp[0][j] - dm[0][j]) / (2.0 * h);
                    assert!((fd - d[1][j]).abs() < 1e-6, "{u} {j}");
                    let fd2 = (dp[0][j] - 2.0 * d[0][j] + dm[0][j]) / (h * h);
                    assert!(
                        (fd2 - d[2][j]).abs() < 1e-2 * (1.0 + d[2][j].abs()),
                        "{u} {j}"
                    );
                }
            }
        }
    }

    #[test]
    fn bad_knot_vectors_are_rejected() {
        let k = |v: &[Real]| v.to_vec();
        assert!(KnotVector::new("k", 2, k(&[0.0, 0.0, 0.0, 1.0, 1.0, 1.0]), 3).is_ok());
        assert!(matches!(
            KnotVector::new("k", 2, k(&[0.0, 0.0, 0.0, 1.0, 1.0]), 3),
            Err(ShapeError::BadKnots { field: "k", .. })
        ));
        assert!(KnotVector::new("k", 2, k(&[0.0, 0.0, 1.0, 0.5, 1.0, 1.0]), 3).is_err());
        assert!(KnotVector::new("k", 0, k(&[0.0, 1.0]), 1).is_err());
        assert!(KnotVector::new("k", 2, k(&[0.0, 0.0, 0.0, Real::NAN, 1.0, 1.0]), 3).is_err());
        assert!(KnotVector::new("k", 1, k(&[0.0, 0.0, 0.5, 0.5, 1.0, 1.0]), 4).is_err());
    }
}
