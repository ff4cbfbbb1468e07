//! Exact geometric predicates on `f64` input (after Shewchuk): a floating-point filter and, when
//! the filter cannot decide, an exact sign from floating-point expansions. With symbolic
//! perturbation on top (see [`orient2d_sos`]) they make every scan-line decision of the
//! rasteriser consistent: a line through a vertex or along an edge never changes the parity.
//! Exact while no product underflows (coordinates and differences above about 1e-150).

/// Machine epsilon of Shewchuk's papers: half an ulp of 1.
const EPS: f64 = f64::EPSILON * 0.5;
const CCW_ERR_BOUND_A: f64 = (3.0 + 16.0 * EPS) * EPS;
const O3D_ERR_BOUND_A: f64 = (7.0 + 56.0 * EPS) * EPS;

#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bv = s - a;
    let av = s - bv;
    (s, (a - av) + (b - bv))
}

#[inline]
fn two_diff(a: f64, b: f64) -> [f64; 2] {
    let s = a - b;
    let bv = a - s;
    let av = s + bv;
    [(a - av) + (bv - b), s]
}

#[inline]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    // mul_add rounds once, so this is the exact rounding error of the product.
    (p, a.mul_add(b, -p))
}

/// Adds `b` to the nonoverlapping expansion `e` (increasing magnitude), in place; Shewchuk's
/// Grow-Expansion. The result is again nonoverlapping and ordered. In place is safe: the k-th
/// component written never runs ahead of the i-th read.
fn grow(e: &mut Vec<f64>, b: f64) {
    let mut q = b;
    let mut k = 0;
    for i in 0..e.len() {
        let (s, h) = two_sum(q, e[i]);
        if h != 0.0 {
            e[k] = h;
            k += 1;
        }
        q = s;
    }
    e.truncate(k);
    e.push(q);
}

fn sum(e: &[f64], f: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(e.len() + f.len());
    out.extend_from_slice(e);
    for &x in f {
        grow(&mut out, x);
    }
    out
}

fn product(e: &[f64], f: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(2 * e.len() * f.len() + 1);
    out.push(0.0);
    for &a in e {
        for &b in f {
            let (p, err) = two_prod(a, b);
            grow(&mut out, err);
            grow(&mut out, p);
        }
    }
    out
}

fn negate(e: &[f64]) -> Vec<f64> {
    e.iter().map(|x| -x).collect()
}

/// Sign of a nonoverlapping expansion: that of its largest nonzero component.
fn sign(e: &[f64]) -> i8 {
    for &x in e.iter().rev() {
        if x > 0.0 {
            return 1;
        }
        if x < 0.0 {
            return -1;
        }
    }
    0
}

#[inline]
fn sign_of(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// Exact sign of `(a − c) × (b − c)`: positive when a, b, c turn counter-clockwise.
#[must_use]
pub(crate) fn orient2d(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> i8 {
    let detleft = (a[0] - c[0]) * (b[1] - c[1]);
    let detright = (a[1] - c[1]) * (b[0] - c[0]);
    let det = detleft - detright;
    let errbound = CCW_ERR_BOUND_A * (detleft.abs() + detright.abs());
    if det > errbound || -det > errbound {
        return sign_of(det);
    }
    let acx = two_diff(a[0], c[0]);
    let bcy = two_diff(b[1], c[1]);
    let acy = two_diff(a[1], c[1]);
    let bcx = two_diff(b[0], c[0]);
    // Exact differences and products (axis-aligned edges, points on grid lines): the two
    // products are exact, so comparing them is exact, without expansions.
    if acx[0] == 0.0 && bcy[0] == 0.0 && acy[0] == 0.0 && bcx[0] == 0.0 {
        let (l, le) = two_prod(acx[1], bcy[1]);
        let (r, re) = two_prod(acy[1], bcx[1]);
        if le == 0.0 && re == 0.0 {
            return if l > r {
                1
            } else if l < r {
                -1
            } else {
                0
            };
        }
    }
    let l = product(&acx, &bcy);
    let r = product(&acy, &bcx);
    sign(&sum(&l, &negate(&r)))
}

/// Exact sign of `det[a − d; b − d; c − d]` (Shewchuk's orient3d): positive when d lies below
/// the plane through a, b, c, which appear counter-clockwise seen from above. The side of d
/// relative to the normal `(b − a) × (c − a)` is the negative of this.
#[must_use]
pub(crate) fn orient3d(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> i8 {
    let (adx, ady, adz) = (a[0] - d[0], a[1] - d[1], a[2] - d[2]);
    let (bdx, bdy, bdz) = (b[0] - d[0], b[1] - d[1], b[2] - d[2]);
    let (cdx, cdy, cdz) = (c[0] - d[0], c[1] - d[1], c[2] - d[2]);
    let bdxcdy = bdx * cdy;
    let cdxbdy = cdx * bdy;
    let cdxady = cdx * ady;
    let adxcdy = adx * cdy;
    let adxbdy = adx * bdy;
    let bdxady = bdx * ady;
    let det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
    let permanent = (bdxcdy.abs() + cdxbdy.abs()) * adz.abs()
        + (cdxady.abs() + adxcdy.abs()) * bdz.abs()
        + (adxbdy.abs() + bdxady.abs()) * cdz.abs();
    let errbound = O3D_ERR_BOUND_A * permanent;
    if det > errbound || -det > errbound {
        return sign_of(det);
    }
    let ad = [
        two_diff(a[0], d[0]),
        two_diff(a[1], d[1]),
        two_diff(a[2], d[2]),
    ];
    let bd = [
        two_diff(b[0], d[0]),
        two_diff(b[1], d[1]),
        two_diff(b[2], d[2]),
    ];
    let cd = [
        two_diff(c[0], d[0]),
        two_diff(c[1], d[1]),
        two_diff(c[2], d[2]),
    ];
    let minor = |p: &[f64; 2], q: &[f64; 2], r: &[f64; 2], s: &[f64; 2]| {
        sum(&product(p, q), &negate(&product(r, s)))
    };
    let t1 = product(&ad[2], &minor(&bd[0], &cd[1], &cd[0], &bd[1]));
    let t2 = product(&bd[2], &minor(&cd[0], &ad[1], &ad[0], &cd[1]));
    let t3 = product(&cd[2], &minor(&ad[0], &bd[1], &bd[0], &ad[1]));
    sign(&sum(&sum(&t1, &t2), &t3))
}

/// Sign of `(b − a) × (c' − a)` for `c' = c + (ε_u, ε_v)` with 0 < ε_v ≪ ε_u infinitesimal
/// (simulation of simplicity). Never zero unless a = b. Antisymmetric in a, b, so two triangles
/// sharing an edge always decide the same way about a point on it.
#[must_use]
pub(crate) fn orient2d_sos(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> i8 {
    let s = orient2d(a, b, c);
    if s != 0 {
        return s;
    }
    // d/dε_u of (b_u − a_u)(c_v − a_v) − (b_v − a_v)(c_u − a_u) is −(b_v − a_v).
    let s = sign_of(a[1] - b[1]);
    if s != 0 {
        return s;
    }
    sign_of(b[0] - a[0])
}

/// Sign of the side of `d' = d + (ε, ε², ε³)` relative to the plane of a, b, c, measured along
/// the normal `(b − a) × (c − a)`. Zero only for a degenerate triangle.
#[must_use]
pub(crate) fn side3d_sos(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> i8 {
    let s = -orient3d(a, b, c, d);
    if s != 0 {
        return s;
    }
    // side(d + δ) = side(d) + n·δ: the normal's components decide in the order x, y, z.
    let nx = orient2d([a[1], a[2]], [b[1], b[2]], [c[1], c[2]]);
    if nx != 0 {
        return nx;
    }
    let ny = orient2d([a[2], a[0]], [b[2], b[0]], [c[2], c[0]]);
    if ny != 0 {
        return ny;
    }
    orient2d([a[0], a[1]], [b[0], b[1]], [c[0], c[1]])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orient2d_is_exact_on_nearly_collinear_points() {
        // Classic failure of the naive formula: points on a line y = x near 0.5 shifted by ulps.
        let a = [0.5, 0.5];
        let b = [12.0, 12.0];
        let c = [24.0, 24.0];
        assert_eq!(orient2d(a, b, c), 0);
        let c_up = [24.0, f64::from_bits(24.0f64.to_bits() + 1)];
        assert_eq!(orient2d(a, b, c_up), 1);
        let c_down = [24.0, f64::from_bits(24.0f64.to_bits() - 1)];
        assert_eq!(orient2d(a, b, c_down), -1);
        // Nearly collinear points far from the origin, where the filter cannot decide: the
        // exact sign must be invariant under cyclic permutation and flip under a swap, which
        // the naive formula violates.
        for k in 0..200 {
            let t = 0.5 + k as f64 * 1e-3;
            let a = [1e6 + 0.1, 0.1];
            let b = [1e6 + 0.3, 0.3];
            let c = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            let s = orient2d(a, b, c);
            assert_eq!(s, orient2d(b, c, a));
            assert_eq!(s, orient2d(c, a, b));
            assert_eq!(s, -orient2d(b, a, c));
        }
    }

    #[test]
    fn orient3d_sign_convention_and_exactness() {
        let a = [0.0, 0.0, 0.0];
        let b = [1.0, 0.0, 0.0];
        let c = [0.0, 1.0, 0.0];
        assert_eq!(orient3d(a, b, c, [0.0, 0.0, -1.0]), 1);
        assert_eq!(orient3d(a, b, c, [0.3, 0.3, 0.0]), 0);
        assert_eq!(side3d_sos(a, b, c, [0.0, 0.0, 1.0]), 1);
        // On the plane: the perturbation (ε, ε², ε³) decides by n = (0, 0, 1): above.
        assert_eq!(side3d_sos(a, b, c, [0.3, 0.3, 0.0]), 1);
        // Far below the filter's reach (the expansions are exact while products do not
        // underflow, i.e. for coordinates above about 1e-150).
        assert_eq!(orient3d(a, b, c, [0.25, 0.25, 1e-140]), -1);
        assert_eq!(
            orient3d(
                [0.1, 0.2, 0.3],
                [1.1, 0.2, 0.3],
                [0.1, 1.2, 0.3],
                [0.6, 0.7, 0.3]
            ),
            0
        );
    }

    #[test]
    fn sos_is_antisymmetric() {
        let a = [0.0, 0.0];
        let b = [0.0, 1.0];
        let c = [0.0, 0.5];
        assert_eq!(orient2d_sos(a, b, c), -orient2d_sos(b, a, c));
        assert_ne!(orient2d_sos(a, b, c), 0);
    }
}
