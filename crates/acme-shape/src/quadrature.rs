//! Gauss–Legendre quadrature on [0, 1].

use std::sync::OnceLock;

use crate::Real;

/// Nodes and weights of the n-point Gauss–Legendre rule on [0, 1] (Newton on the Legendre
/// polynomial, as in Numerical Recipes' gauleg).
fn rule(n: usize) -> (Vec<Real>, Vec<Real>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    let m = n.div_ceil(2);
    for i in 0..m {
        let mut z = (std::f64::consts::PI * (i as Real + 0.75) / (n as Real + 0.5)).cos();
        let mut pp = 0.0;
        for _ in 0..100 {
            let (mut p1, mut p2) = (1.0, 0.0);
            for j in 0..n {
                let p3 = p2;
                p2 = p1;
                p1 = ((2 * j + 1) as Real * z * p2 - j as Real * p3) / (j + 1) as Real;
            }
            pp = n as Real * (z * p1 - p2) / (z * z - 1.0);
            let z1 = z;
            z = z1 - p1 / pp;
            if (z - z1).abs() < 1e-15 {
                break;
            }
        }
        x[i] = 0.5 * (1.0 - z);
        x[n - 1 - i] = 0.5 * (1.0 + z);
        w[i] = 1.0 / ((1.0 - z * z) * pp * pp);
        w[n - 1 - i] = w[i];
    }
    (x, w)
}

/// The 8-point rule on [0, 1] (exact for polynomials of degree 15).
pub(crate) fn gauss8() -> &'static (Vec<Real>, Vec<Real>) {
    static RULE: OnceLock<(Vec<Real>, Vec<Real>)> = OnceLock::new();
    RULE.get_or_init(|| rule(8))
}

/// The 2-point rule on [0, 1] (exact for cubics).
pub(crate) fn gauss2() -> &'static (Vec<Real>, Vec<Real>) {
    static RULE: OnceLock<(Vec<Real>, Vec<Real>)> = OnceLock::new();
    RULE.get_or_init(|| rule(2))
}

/// ∫ f over [a, b], cut into `pieces` equal parts with the 8-point rule on each.
pub(crate) fn integrate(a: Real, b: Real, pieces: usize, mut f: impl FnMut(Real) -> Real) -> Real {
    let (x, w) = gauss8();
    let h = (b - a) / pieces as Real;
    let mut s = 0.0;
    for k in 0..pieces {
        let a0 = a + k as Real * h;
        for (xi, wi) in x.iter().zip(w) {
            s += wi * f(a0 + xi * h);
        }
    }
    s * h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_integrate_polynomials_exactly() {
        let (x, w) = gauss8();
        let s: Real = x.iter().zip(w).map(|(x, w)| w * x.powi(15)).sum();
        assert!((s - 1.0 / 16.0).abs() < 1e-15);
        let (x, w) = gauss2();
        let s: Real = x.iter().zip(w).map(|(x, w)| w * x.powi(3)).sum();
        assert!((s - 1.0 / 4.0).abs() < 1e-15);
        let pi = integrate(0.0, 1.0, 4, |x| 4.0 / (1.0 + x * x));
        assert!((pi - std::f64::consts::PI).abs() < 1e-14);
    }
}
