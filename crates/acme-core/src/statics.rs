//! Linear statics of a body's spring network: a matrix-free conjugate-gradient solver and the
//! measurements built on it (uniaxial stress on a block, cantilever tip deflection), used by
//! the tests, the validation runner and the cantilever case.
//!
//! The stiffness is `K = Σ_s k_s n_s n_sᵀ` over the springs, linearised about the current
//! positions with the springs unstressed (no geometric stiffness), so `(K u)_p = Σ_{s∋p}
//! k_s n_s (n_s · (u_p − u_q))`: the external force that holds the displacement u. It is
//! applied per particle through the spring table (no assembled matrix; a parallel product
//! writes no shared memory and is identical to the serial one). Constraints prescribe single
//! displacement components; the rest is solved by Jacobi-preconditioned conjugate gradients.
//! In 2D only x and y are unknowns.
//!
//! # Conventions of the measurements
//! - Uniaxial stress ([`uniaxial_stress`]): the particle planes at the lowest and highest x
//!   site are displaced in x only (0 and ε·L), everything else is free (two particles are
//!   pinned against rigid motion without adding stress). L is the distance between those two
//!   particle planes, `(n_x − 1)·l`; the cross-section is `n_y·n_z` cells of area l² (2D:
//!   `n_y` cells of a plate l thick). E = (reaction / area) / ε. ν is minus the lateral strain
//!   over ε, the lateral strain taken between the two lateral faces on their centre line at
//!   mid-length (the central particles; the mean of the two central planes for an even count).
//!   With these conventions the uncorrected 6 + 12 block gives VALIDATION.md §2's 0.941·Y,
//!   ν = 0.254 (10³) and 0.971·Y, ν = 0.252 (20³).
//! - Cantilever ([`cantilever`]): the lowest-x particle plane is clamped, the load is spread
//!   evenly over the highest-x plane along −z (−y in 2D); length, height and width as above.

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

/// Site range of the body per axis.
fn site_bounds(body: &Body) -> ([i32; 3], [i32; 3]) {
    let mut lo = [i32::MAX; 3];
    let mut hi = [i32::MIN; 3];
    for s in &body.particles.site {
        for a in 0..3 {
            lo[a] = lo[a].min(s[a]);
            hi[a] = hi[a].max(s[a]);
        }
    }
    (lo, hi)
}

fn plane(body: &Body, axis: usize, site: i32) -> Vec<u32> {
    body.particles
        .site
        .iter()
        .enumerate()
        .filter(|(_, s)| s[axis] == site)
        .map(|(p, _)| p as u32)
        .collect()
}

fn mean_component(u: &[Vector], particles: &[u32], axis: usize) -> Real {
    particles.iter().map(|&p| u[p as usize][axis]).sum::<Real>() / particles.len() as Real
}

/// Result of [`uniaxial_stress`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UniaxialMeasurement {
    /// Effective Young's modulus (Pa).
    pub young_modulus: Real,
    /// Poisson's ratio from the y faces.
    pub poisson_y: Real,
    /// Poisson's ratio from the z faces (3D only).
    pub poisson_z: Option<Real>,
    /// Reaction on the displaced plane (N).
    pub force: Real,
    /// Cross-section (m²): `n_y·n_z·l²`.
    pub area: Real,
    /// Distance between the loaded particle planes (m).
    pub length: Real,
    /// Conjugate-gradient iterations.
    pub iterations: usize,
}

/// Uniaxial stress along x on a block-shaped body: see the module docs for the convention.
///
/// # Errors
/// [`CoreError::InvalidLoadCase`] for a body less than two particle planes long in x or wide
/// in a lateral axis, or a non-finite or zero strain; the errors of [`solve`].
pub fn uniaxial_stress(
    body: &Body,
    strain: Real,
    options: &CgOptions,
) -> Result<UniaxialMeasurement, CoreError> {
    if !(strain.is_finite() && strain != 0.0) {
        return Err(CoreError::InvalidLoadCase {
            reason: format!("strain must be finite and non-zero, got {strain}"),
        });
    }
    let (lo, hi) = site_bounds(body);
    let axes = body.dim.count();
    if (0..axes).any(|a| hi[a] <= lo[a]) {
        return Err(CoreError::InvalidLoadCase {
            reason: "a block needs at least two particle planes along every axis".into(),
        });
    }
    let l = body.cell_size;
    let length = (hi[0] - lo[0]) as Real * l;
    let start = plane(body, 0, lo[0]);
    let end = plane(body, 0, hi[0]);
    let mut case = LoadCase::default();
    for &p in &start {
        case.prescribed.push(Prescribed {
            particle: p,
            axis: 0,
            displacement: 0.0,
        });
    }
    for &p in &end {
        case.prescribed.push(Prescribed {
            particle: p,
            axis: 0,
            displacement: strain * length,
        });
    }
    // Against rigid motion: pin one start particle laterally, and (3D) a second one at the same
    // z against spin about x. The uniform-strain solution meets both pins, so they carry no load.
    let a = start[0];
    let sa = body.particles.site[a as usize];
    for axis in 1..axes {
        case.prescribed.push(Prescribed {
            particle: a,
            axis,
            displacement: 0.0,
        });
    }
    if axes == 3
        && let Some(&b) = start.iter().rev().find(|&&p| {
            let s = body.particles.site[p as usize];
            s[2] == sa[2] && s[1] != sa[1]
        })
    {
        case.prescribed.push(Prescribed {
            particle: b,
            axis: 2,
            displacement: 0.0,
        });
    }
    let sol = solve(body, &case, options)?;
    let force: Real = end.iter().map(|&p| sol.internal_force[p as usize].x).sum();
    let cells = |a: usize| (hi[a] - lo[a] + 1) as Real;
    let area = match body.dim {
        Dim::Two => cells(1) * l * l,
        Dim::Three => cells(1) * cells(2) * l * l,
    };
    // Lateral strain on the centre line at mid-length: the particles of the two lateral faces
    // whose other coordinates are central (the two central planes when a count is even).
    let central = |a: usize, s: i32| {
        let twice = s * 2 - (lo[a] + hi[a]);
        (-1..=1).contains(&twice)
    };
    let lateral = |axis: usize| {
        let face = |site: i32| -> Vec<u32> {
            plane(body, axis, site)
                .into_iter()
                .filter(|&p| {
                    let s = body.particles.site[p as usize];
                    (0..axes).all(|a| a == axis || central(a, s[a]))
                })
                .collect()
        };
        let du = mean_component(&sol.displacement, &face(hi[axis]), axis)
            - mean_component(&sol.displacement, &face(lo[axis]), axis);
        -du / ((hi[axis] - lo[axis]) as Real * l) / strain
    };
    Ok(UniaxialMeasurement {
        young_modulus: force / area / strain,
        poisson_y: lateral(1),
        poisson_z: (axes == 3).then(|| lateral(2)),
        force,
        area,
        length,
        iterations: sol.iterations,
    })
}

/// Result of [`cantilever`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CantileverMeasurement {
    /// Mean deflection of the loaded plane along the load (m).
    pub tip_deflection: Real,
    /// [`cantilever_reference`] for the same beam.
    pub reference_deflection: Real,
    /// Clamped plane to loaded plane (m).
    pub length: Real,
    /// Section width (m): `n_y·l` in 3D, l in 2D.
    pub width: Real,
    /// Section height along the load (m): `n_z·l` in 3D, `n_y·l` in 2D.
    pub height: Real,
    /// Conjugate-gradient iterations.
    pub iterations: usize,
}

/// Euler–Bernoulli tip deflection with the Timoshenko shear term (κ = 5/6), VALIDATION.md §7A:
/// `F L³/(3 E I) + F L/(κ G A)` with `I = b h³/12`, `A = b h`, `G = E/(2(1 + ν))`.
#[must_use]
pub fn cantilever_reference(
    young: Real,
    poisson: Real,
    length: Real,
    width: Real,
    height: Real,
    load: Real,
) -> Real {
    let i = width * height.powi(3) / 12.0;
    let g = young / (2.0 * (1.0 + poisson));
    load * length.powi(3) / (3.0 * young * i) + load * length / (5.0 / 6.0 * g * width * height)
}

/// A cantilever along x: the lowest-x particle plane clamped, a total `load` (N) spread evenly
/// over the highest-x plane along −z (3D) or −y (2D). The reference uses the material's Young's
/// modulus and the stencil's Poisson's ratio.
///
/// # Errors
/// [`CoreError::InvalidLoadCase`] for a body one plane long or a non-finite load; the errors of
/// [`solve`] ([`CoreError::Mechanism`] for the axis-only stencil, which cannot bend).
pub fn cantilever(
    body: &Body,
    load: Real,
    options: &CgOptions,
) -> Result<CantileverMeasurement, CoreError> {
    if !load.is_finite() {
        return Err(CoreError::InvalidLoadCase {
            reason: format!("load must be finite, got {load}"),
        });
    }
    let (lo, hi) = site_bounds(body);
    if hi[0] <= lo[0] {
        return Err(CoreError::InvalidLoadCase {
            reason: "a cantilever needs at least two particle planes along x".into(),
        });
    }
    let axes = body.dim.count();
    let bend = axes - 1;
    let l = body.cell_size;
    let clamped = plane(body, 0, lo[0]);
    let tip = plane(body, 0, hi[0]);
    let mut case = LoadCase::default();
    for &p in &clamped {
        for axis in 0..axes {
            case.prescribed.push(Prescribed {
                particle: p,
                axis,
                displacement: 0.0,
            });
        }
    }
    let mut f = Vector::ZERO;
    f[bend] = -load / tip.len() as Real;
    case.loads = tip.iter().map(|&p| (p, f)).collect();
    let sol = solve(body, &case, options)?;
    let tip_deflection = -mean_component(&sol.displacement, &tip, bend);
    let length = (hi[0] - lo[0]) as Real * l;
    let height = (hi[bend] - lo[bend] + 1) as Real * l;
    let width = match body.dim {
        Dim::Two => l,
        Dim::Three => (hi[1] - lo[1] + 1) as Real * l,
    };
    let nu = body.options.stencil.poisson_ratio(body.dim)?;
    Ok(CantileverMeasurement {
        tip_deflection,
        reference_deflection: cantilever_reference(
            body.material.young_modulus(),
            nu,
            length,
            width,
            height,
            load,
        ),
        length,
        width,
        height,
        iterations: sol.iterations,
    })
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

    #[test]
    fn cantilever_reference_matches_validation() {
        // VALIDATION.md §7A: L = 0.2, b = h = 0.02, E = 10 MPa, ν = 0.25, F = 0.1 N gives
        // 2.000 mm bending plus 0.015 mm shear.
        let d = cantilever_reference(1e7, 0.25, 0.2, 0.02, 0.02, 0.1);
        assert!((d - 2.015e-3).abs() < 0.0005e-3, "{d}");
    }
}
