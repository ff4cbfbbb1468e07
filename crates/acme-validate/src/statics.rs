//! The elastic measurements of the lattice cases (docs/lattice.md), on acme-core's static
//! solver ([`acme_core::statics`]): uniaxial stress on a block and a cantilever's tip
//! deflection.
//!
//! # Conventions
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

use acme_core::Body;
#[cfg(doc)]
use acme_core::CoreError;
use acme_core::statics::{CgOptions, LoadCase, Prescribed, solve};
use acme_shape::{Dim, Real, Vector};

use crate::{Fallible, ValidateError};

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
/// [`ValidateError::InvalidParameter`] for a body less than two particle planes long in x or
/// wide in a lateral axis (`body`), or a non-finite or zero strain (`strain`); the errors of
/// [`solve`].
pub fn uniaxial_stress(
    body: &Body,
    strain: Real,
    options: &CgOptions,
) -> Fallible<UniaxialMeasurement> {
    if !(strain.is_finite() && strain != 0.0) {
        return Err(ValidateError::InvalidParameter {
            field: "strain",
            reason: format!("must be finite and non-zero, got {strain}"),
        });
    }
    let (lo, hi) = site_bounds(body);
    let axes = body.dim.count();
    if (0..axes).any(|a| hi[a] <= lo[a]) {
        return Err(ValidateError::InvalidParameter {
            field: "body",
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
/// [`ValidateError::InvalidParameter`] for a body one plane long (`body`) or a non-finite load
/// (`load`); the errors of [`solve`] ([`CoreError::Mechanism`] for the axis-only stencil,
/// which cannot bend).
pub fn cantilever(body: &Body, load: Real, options: &CgOptions) -> Fallible<CantileverMeasurement> {
    if !load.is_finite() {
        return Err(ValidateError::InvalidParameter {
            field: "load",
            reason: format!("must be finite, got {load}"),
        });
    }
    let (lo, hi) = site_bounds(body);
    if hi[0] <= lo[0] {
        return Err(ValidateError::InvalidParameter {
            field: "body",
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

    #[test]
    fn cantilever_reference_matches_validation() {
        // VALIDATION.md §7A: L = 0.2, b = h = 0.02, E = 10 MPa, ν = 0.25, F = 0.1 N gives
        // 2.000 mm bending plus 0.015 mm shear.
        let d = cantilever_reference(1e7, 0.25, 0.2, 0.02, 0.02, 0.1);
        assert!((d - 2.015e-3).abs() < 0.0005e-3, "{d}");
    }
}
