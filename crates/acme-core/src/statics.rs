//! Linear statics of a body's spring network: a matrix-free conjugate-gradient solver, for a
//! user who wants a body's static response (a load it holds, its strain energy, the stress at a
//! particle) without stepping it in time.
//!
//! The stiffness is `K = Σ_s k_s n_s n_sᵀ` over the springs, linearised about the current
//! positions with the springs unstressed (no geometric stiffness), so `(K u)_p = Σ_{s∋p}
//! k_s n_s (n_s · (u_p − u_q))`: the external force that holds the displacement u. It is
//! applied per particle through the spring table (no assembled matrix; a parallel product
//! writes no shared memory and is identical to the serial one). Constraints prescribe single
//! displacement components ([`LoadCase`], [`Prescribed`]); the rest is solved by
//! Jacobi-preconditioned conjugate gradients ([`solve`], [`CgOptions`]). In 2D only x and y are
//! unknowns. [`block_grid`] builds the filled box such problems are usually posed on.
//!
//! The validation's measurements on top of it (uniaxial stress on a block, a cantilever's tip
//! deflection) live in acme-validate (`acme_validate::statics`).
//!
//! ```
//! use acme_core::statics::{CgOptions, LoadCase, Prescribed, block_grid, solve};
//! use acme_core::{Body, LatticeOptions, Material};
//! use acme_shape::{Dim, Vector};
//!
//! // A 3 × 3 × 3 block of cells (a particle at each centre): clamp the first particle plane,
//! // pull each particle of the last one by 1 mN along x.
//! let m = Material::builder("m").density(1000.0).young_modulus(1e7).build()?;
//! let body = Body::from_grid(&block_grid(Dim::Three, [3, 3, 3], 0.01), &m, &LatticeOptions::modern())?;
//! let mut case = LoadCase::default();
//! for (p, x) in body.particles.position.iter().enumerate() {
//!     let p = p as u32;
//!     if x.x < 0.01 {
//!         for axis in 0..3 {
//!             case.prescribed.push(Prescribed { particle: p, axis, displacement: 0.0 });
//!         }
//!     } else if x.x > 0.02 {
//!         case.loads.push((p, Vector::new(1e-3, 0.0, 0.0)));
//!     }
//! }
//! let solution = solve(&body, &case, &CgOptions::default())?;
//! assert!(solution.displacement.iter().all(|u| u.x >= 0.0));
//! assert!(solution.displacement.iter().any(|u| u.x > 0.0));
//! # Ok::<(), acme_core::CoreError>(())
//! ```

use acme_shape::{CellGrid, CellState, Dim, Real, Vector};
use glam::DMat3;

use crate::{Body, CoreError};

/// Particle counts from which the stiffness product runs in parallel.
#[cfg(feature = "parallel")]
const PARALLEL_FROM: usize = 16_384;

/// Options of the conjugate-gradient solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CgOptions {
    /// Stop when the residual has fallen by this factor. Default 1e-10.
    pub relative_tolerance: Real,
    /// Give up after this many iterations; 0 means `max(1000, 4 × unknowns)`. Default 0.
    pub max_iterations: usize,
}

impl Default for CgOptions {
    fn default() -> Self {
        Self {
            relative_tolerance: 1e-10,
            max_iterations: 0,
        }
    }
}

/// One prescribed displacement component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prescribed {
    /// The particle.
    pub particle: u32,
    /// The component: 0, 1, 2 for x, y, z (z is not allowed in 2D).
    pub axis: usize,
    /// Its displacement (m).
    pub displacement: Real,
}

/// Constraints and loads of a static problem.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadCase {
    /// Prescribed displacement components.
    pub prescribed: Vec<Prescribed>,
    /// External forces (N) on particles; several on one particle add up.
    pub loads: Vec<(u32, Vector)>,
}

/// The solution of a static problem.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticSolution {
    /// Displacement of every particle.
    pub displacement: Vec<Vector>,
    /// `K u` at every particle: the applied load at free components, the reaction at
    /// prescribed ones.
    pub internal_force: Vec<Vector>,
    /// Conjugate-gradient iterations.
    pub iterations: usize,
    /// Final residual over the initial one.
    pub relative_residual: Real,
}

/// Unit direction and stiffness of every spring at the current positions.
struct Network<'a> {
    body: &'a Body,
    dir: Vec<Vector>,
}

impl<'a> Network<'a> {
    fn new(body: &'a Body) -> Self {
        let x = &body.particles.position;
        let dir = body
            .springs
            .ends
            .iter()
            .map(|&[a, b]| (x[b as usize] - x[a as usize]).normalize_or_zero())
            .collect();
        Self { body, dir }
    }

    #[inline]
    fn at(&self, p: usize, u: &[Vector]) -> Vector {
        let b = self.body;
        let mut f = Vector::ZERO;
        for &s in b.spring_table.of(p as u32) {
            let s = s as usize;
            let [a, c] = b.springs.ends[s];
            let q = if a as usize == p { c } else { a } as usize;
            let n = self.dir[s];
            f += b.springs.stiffness[s] * n.dot(u[p] - u[q]) * n;
        }
        f
    }

    fn product(&self, u: &[Vector], out: &mut [Vector]) {
        self.product_with(u, out, true);
    }

    /// `parallel` only changes who computes each particle's sum, never its order.
    fn product_with(&self, u: &[Vector], out: &mut [Vector], parallel: bool) {
        #[cfg(feature = "parallel")]
        if parallel && out.len() >= PARALLEL_FROM {
            use rayon::prelude::*;
            out.par_iter_mut()
                .enumerate()
                .for_each(|(p, o)| *o = self.at(p, u));
            return;
        }
        let _ = parallel;
        for (p, o) in out.iter_mut().enumerate() {
            *o = self.at(p, u);
        }
    }

    fn diagonal(&self) -> Vec<Vector> {
        let b = self.body;
        let mut d = vec![Vector::ZERO; b.particles.len()];
        for (s, &[p, q]) in b.springs.ends.iter().enumerate() {
            let n = self.dir[s];
            let kn = b.springs.stiffness[s] * n * n;
            d[p as usize] += kn;
            d[q as usize] += kn;
        }
        d
    }
}

/// `out = K u` (see the module docs).
///
/// # Errors
/// [`CoreError::LengthMismatch`] unless `u` and `out` have one entry per particle.
pub fn stiffness_product(body: &Body, u: &[Vector], out: &mut [Vector]) -> Result<(), CoreError> {
    let n = body.particles.len();
    check_len("displacement", u.len(), n)?;
    check_len("out", out.len(), n)?;
    Network::new(body).product(u, out);
    Ok(())
}

/// Strain energy `½ Σ_s k_s (n_s · (u_q − u_p))²` of a displacement field.
///
/// # Errors
/// [`CoreError::LengthMismatch`] unless `u` has one entry per particle.
pub fn strain_energy(body: &Body, u: &[Vector]) -> Result<Real, CoreError> {
    check_len("displacement", u.len(), body.particles.len())?;
    let net = Network::new(body);
    Ok(body
        .springs
        .ends
        .iter()
        .enumerate()
        .map(|(s, &[p, q])| {
            let e = net.dir[s].dot(u[q as usize] - u[p as usize]);
            0.5 * body.springs.stiffness[s] * e * e
        })
        .sum())
}

/// Virial stress at particle `particle` for the displacement field `u`:
/// `σ = (1/(2 l³)) Σ_{s∋p} f_s ⊗ r_s` with the spring's tension `f_s = k_s (n_s·Δu) n_s` and
/// its reference vector `r_s` (a 2D lattice is a plate l thick). At a particle whose
/// neighbourhood is complete and strained homogeneously this is the lattice's stress `C : ε`.
///
/// # Errors
/// [`CoreError::LengthMismatch`] unless `u` has one entry per particle;
/// [`CoreError::IndexOutOfRange`] for a bad particle.
pub fn particle_stress(body: &Body, u: &[Vector], particle: u32) -> Result<DMat3, CoreError> {
    let n = body.particles.len();
    check_len("displacement", u.len(), n)?;
    let p = particle as usize;
    if p >= n {
        return Err(CoreError::IndexOutOfRange {
            field: "particle",
            index: p,
            len: n,
        });
    }
    let l = body.cell_size;
    let mut sigma = DMat3::ZERO;
    for &s in body.spring_table.of(particle) {
        let s = s as usize;
        let [a, b] = body.springs.ends[s];
        let q = if a as usize == p { b } else { a } as usize;
        let r = body.reference_position(q) - body.reference_position(p);
        let dir = r.normalize();
        let f = body.springs.stiffness[s] * dir.dot(u[q] - u[p]) * dir;
        sigma += DMat3::from_cols(f * r.x, f * r.y, f * r.z);
    }
    Ok(sigma * (0.5 / (l * l * l)))
}

fn check_len(field: &'static str, got: usize, expected: usize) -> Result<(), CoreError> {
    if got == expected {
        Ok(())
    } else {
        Err(CoreError::LengthMismatch {
            field,
            got,
            expected,
        })
    }
}

/// Solves `K u = f` with the prescribed components of `case`.
///
/// # Errors
/// [`CoreError::InvalidLoadCase`] for a bad particle, axis or non-finite value;
/// [`CoreError::Mechanism`] when the constrained network has a zero-stiffness mode that the
/// loads excite (a search direction whose stiffness is below 1e-13 of the stiffest spring's,
/// per unit length squared); [`CoreError::NotConverged`] when the iteration limit is reached.
pub fn solve(
    body: &Body,
    case: &LoadCase,
    options: &CgOptions,
) -> Result<StaticSolution, CoreError> {
    let n = body.particles.len();
    let axes = body.dim.count();
    let bad = |reason: String| CoreError::InvalidLoadCase { reason };
    let mut free = vec![Vector::ZERO; n];
    for f in &mut free {
        for a in 0..axes {
            f[a] = 1.0;
        }
    }
    let mut u = vec![Vector::ZERO; n];
    for c in &case.prescribed {
        let p = c.particle as usize;
        if p >= n {
            return Err(bad(format!("prescribed particle {p} of {n}")));
        }
        if c.axis >= axes {
            return Err(bad(format!("axis {} in a {axes}-axis body", c.axis)));
        }
        if !c.displacement.is_finite() {
            return Err(bad(format!(
                "displacement {} is not finite",
                c.displacement
            )));
        }
        free[p][c.axis] = 0.0;
        u[p][c.axis] = c.displacement;
    }
    let mut load = vec![Vector::ZERO; n];
    for &(p, f) in &case.loads {
        let p = p as usize;
        if p >= n {
            return Err(bad(format!("loaded particle {p} of {n}")));
        }
        if !f.is_finite() {
            return Err(bad(format!("load {f} is not finite")));
        }
        load[p] += f;
    }

    let net = Network::new(body);
    let mut ku = vec![Vector::ZERO; n];
    net.product(&u, &mut ku);
    let mut r: Vec<Vector> = (0..n).map(|p| (load[p] - ku[p]) * free[p]).collect();
    let dinv: Vec<Vector> = net
        .diagonal()
        .iter()
        .zip(&free)
        .map(|(d, f)| Vector::select(d.cmpgt(Vector::ZERO), f / *d, Vector::ZERO))
        .collect();
    let kmax = body.springs.stiffness.iter().copied().fold(0.0, Real::max);
    let r0 = norm(&r);
    let unknowns: usize = free.iter().map(|f| f.element_sum() as usize).sum();
    let max_it = if options.max_iterations == 0 {
        (4 * unknowns).max(1000)
    } else {
        options.max_iterations
    };
    let mut iterations = 0;
    let mut rel = 0.0;
    if r0 > 0.0 {
        let mut z: Vec<Vector> = r.iter().zip(&dinv).map(|(r, d)| *r * *d).collect();
        let mut p = z.clone();
        let mut rz = dot(&r, &z);
        let mut ap = vec![Vector::ZERO; n];
        loop {
            net.product(&p, &mut ap);
            for (a, f) in ap.iter_mut().zip(&free) {
                *a *= *f;
            }
            let pap = dot(&p, &ap);
            if pap <= 1e-13 * kmax * dot(&p, &p) {
                return Err(CoreError::Mechanism { iterations });
            }
            let alpha = rz / pap;
            for i in 0..n {
                u[i] += alpha * p[i];
                r[i] -= alpha * ap[i];
            }
            iterations += 1;
            rel = norm(&r) / r0;
            if rel <= options.relative_tolerance {
                break;
            }
            if iterations >= max_it {
                return Err(CoreError::NotConverged {
                    iterations,
                    residual: rel,
                });
            }
            for i in 0..n {
                z[i] = r[i] * dinv[i];
            }
            let rz_new = dot(&r, &z);
            let beta = rz_new / rz;
            rz = rz_new;
            for i in 0..n {
                p[i] = z[i] + beta * p[i];
            }
        }
    }
    net.product(&u, &mut ku);
    Ok(StaticSolution {
        displacement: u,
        internal_force: ku,
        iterations,
        relative_residual: rel,
    })
}

fn dot(a: &[Vector], b: &[Vector]) -> Real {
    a.iter().zip(b).map(|(a, b)| a.dot(*b)).sum()
}

fn norm(a: &[Vector]) -> Real {
    dot(a, a).sqrt()
}

/// A completely filled box of `cells` cells (`[nx, ny, 1]` in 2D) with its lower corner at the
/// origin: boundary cells peripheral, the rest interior.
#[must_use]
pub fn block_grid(dim: Dim, cells: [usize; 3], cell_size: Real) -> CellGrid {
    let mut g = CellGrid::new(dim, Vector::ZERO, cell_size, cells);
    let dims = g.dims;
    let axes = dim.count();
    for n in 0..g.len() {
        let c = g.coords(n);
        let boundary = (0..axes).any(|a| c[a] == 0 || c[a] + 1 == dims[a]);
        g.states[n] = if boundary {
            CellState::Peripheral
        } else {
            CellState::Interior
        };
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{LatticeOptions, Material};

    #[cfg(feature = "parallel")]
    #[test]
    fn parallel_stiffness_product_is_bit_identical() {
        let grid = block_grid(Dim::Three, [26, 26, 26], 0.01);
        let m = Material::builder("m")
            .density(1.0)
            .young_modulus(1e7)
            .build()
            .unwrap();
        let body = Body::from_grid(&grid, &m, &LatticeOptions::modern()).unwrap();
        let n = body.particle_count();
        assert!(n >= PARALLEL_FROM);
        let u: Vec<Vector> = (0..n)
            .map(|p| {
                let t = p as Real;
                1e-4 * Vector::new(t.sin(), (1.7 * t).cos(), (0.3 * t).sin())
            })
            .collect();
        let net = Network::new(&body);
        let mut serial = vec![Vector::ZERO; n];
        let mut parallel = vec![Vector::ZERO; n];
        net.product_with(&u, &mut serial, false);
        net.product_with(&u, &mut parallel, true);
        let bits = |v: &[Vector]| -> Vec<[u64; 3]> {
            v.iter().map(|x| x.to_array().map(Real::to_bits)).collect()
        };
        assert_eq!(bits(&serial), bits(&parallel));
    }
}
