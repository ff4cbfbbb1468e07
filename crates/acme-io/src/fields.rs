//! Per-particle physical fields of a frame: what they are, which a frame carries, and how they
//! are computed from a body's particles and springs.
//!
//! Every field is derived from the public [`Body`] alone (positions, velocities, lattice sites,
//! springs with their rest lengths and constants); docs/frames.md gives the definitions:
//!
//! - **velocity** (m/s): the particle's velocity.
//! - **displacement** (m): position minus the reference position `lattice_origin + site·l`.
//! - **strain** (1): of the particle's intact springs, the engineering strain
//!   `(|x_q − x_p| − L₀)/L₀` of largest magnitude, with its sign (tension positive); `L₀` is the
//!   as-built length `l·|s_q − s_p|`, the length the breaking strain is measured against.
//! - **damage** (1): the fraction of the springs the particle had when built that are broken,
//!   `1 − intact/built`, `built` the count the body carries per particle
//!   ([`Particles::built_springs`](acme_core::Particles::built_springs), kept through splits).
//! - **stress** (Pa): the virial stress of the particle's springs,
//!   `σ = (1/V) Σ ½ f ⊗ r` over its intact springs, `r = x_q − x_p`, `f = k (|r| − L) r/|r|`
//!   the spring's force on the particle (L the rest length), `V = l³` (a 2D lattice is a plate
//!   one cell thick); tension positive, symmetric, stored in Voigt order.

use acme_core::Body;
use acme_shape::{Real, Vector};
use serde::{Deserialize, Serialize};

/// A symmetric stress tensor in Voigt order: `[σxx, σyy, σzz, σyz, σxz, σxy]` (Pa).
pub type Stress = [Real; 6];

/// The von Mises equivalent stress of `s` (Pa): `√(½[(σxx−σyy)² + (σyy−σzz)² + (σzz−σxx)²]
/// + 3(σyz² + σxz² + σxy²))`; for uniaxial stress σ it is |σ|.
///
/// ```
/// use acme_io::von_mises;
/// assert_eq!(von_mises(&[-3e5, 0.0, 0.0, 0.0, 0.0, 0.0]), 3e5);
/// ```
#[must_use]
pub fn von_mises(s: &Stress) -> Real {
    let [xx, yy, zz, yz, xz, xy] = *s;
    let normal = (xx - yy).powi(2) + (yy - zz).powi(2) + (zz - xx).powi(2);
    (0.5 * normal + 3.0 * (yz * yz + xz * xz + xy * xy)).sqrt()
}

/// Which per-particle fields a frame carries (each costs memory and file size; see
/// docs/frames.md for the sizes).
///
/// `Default`: velocity, strain and damage.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct FrameFields {
    /// Velocity (m/s). Default on.
    pub velocity: bool,
    /// Displacement from the reference configuration (m). Default off.
    pub displacement: bool,
    /// The signed largest spring strain (1). Default on.
    pub strain: bool,
    /// The broken fraction of the springs the particle was built with (1). Default on.
    pub damage: bool,
    /// The virial stress tensor of the springs (Pa). Default off.
    pub stress: bool,
}

impl FrameFields {
    /// No field: positions, body and classes only (what frames held before fields).
    pub const NONE: Self = Self {
        velocity: false,
        displacement: false,
        strain: false,
        damage: false,
        stress: false,
    };

    /// Every field.
    pub const ALL: Self = Self {
        velocity: true,
        displacement: true,
        strain: true,
        damage: true,
        stress: true,
    };

    /// True when no field is selected.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        *self == Self::NONE
    }
}

impl Default for FrameFields {
    fn default() -> Self {
        Self {
            velocity: true,
            strain: true,
            damage: true,
            ..Self::NONE
        }
    }
}

/// The per-particle fields of one body of a frame; each is `None` when not taken, else one
/// value per particle, in particle order (definitions in the module doc and docs/frames.md).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ParticleFields {
    /// Velocity (m/s).
    pub velocity: Option<Vec<Vector>>,
    /// Displacement from the reference position (m).
    pub displacement: Option<Vec<Vector>>,
    /// Signed largest strain of the intact springs (1; tension positive; 0 without springs).
    pub strain: Option<Vec<Real>>,
    /// Broken fraction of the springs the particle was built with (0 to 1).
    pub damage: Option<Vec<Real>>,
    /// Virial stress of the springs, Voigt order (Pa; tension positive).
    pub stress: Option<Vec<Stress>>,
}

impl ParticleFields {
    /// Which fields are present.
    #[must_use]
    pub fn selection(&self) -> FrameFields {
        FrameFields {
            velocity: self.velocity.is_some(),
            displacement: self.displacement.is_some(),
            strain: self.strain.is_some(),
            damage: self.damage.is_some(),
            stress: self.stress.is_some(),
        }
    }

    /// The fields of `body` that `fields` selects.
    pub(crate) fn of_body(body: &Body, fields: FrameFields) -> Self {
        let p = &body.particles;
        let velocity = fields.velocity.then(|| p.velocity.clone());
        let displacement = fields.displacement.then(|| {
            (0..p.len())
                .map(|i| p.position[i] - body.reference_position(i))
                .collect()
        });
        let strain = fields.strain.then(|| spring_strains(body));
        let damage = fields.damage.then(|| damage(body));
        let stress = fields.stress.then(|| virial_stress(body));
        Self {
            velocity,
            displacement,
            strain,
            damage,
            stress,
        }
    }

    /// Checks lengths (one value per particle) and finiteness; returns the offending field's
    /// name and why.
    pub(crate) fn check(&self, particles: usize) -> Result<(), (&'static str, String)> {
        fn each<T>(
            name: &'static str,
            values: &Option<Vec<T>>,
            particles: usize,
            finite: impl Fn(&T) -> bool,
        ) -> Result<(), (&'static str, String)> {
            let Some(v) = values else { return Ok(()) };
            if v.len() != particles {
                return Err((
                    name,
                    format!("{} values for {particles} particles", v.len()),
                ));
            }
            match v.iter().position(|x| !finite(x)) {
                Some(i) => Err((name, format!("particle {i} has a non-finite value"))),
                None => Ok(()),
            }
        }
        each("velocity", &self.velocity, particles, |v| v.is_finite())?;
        each("displacement", &self.displacement, particles, |v| {
            v.is_finite()
        })?;
        each("strain", &self.strain, particles, |x| x.is_finite())?;
        each("damage", &self.damage, particles, |x| x.is_finite())?;
        each("stress", &self.stress, particles, |s| {
            s.iter().all(|x| x.is_finite())
        })
    }
}

/// The as-built length of the spring between sites `a` and `b`: l·|b − a|.
fn built_length(body: &Body, a: [i32; 3], b: [i32; 3]) -> Real {
    let d = [0, 1, 2].map(|k| Real::from(b[k] - a[k]));
    body.cell_size * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

/// Per particle, the strain of largest magnitude among its intact springs, against the
/// as-built length (0 for a particle without springs).
fn spring_strains(body: &Body) -> Vec<Real> {
    let (p, s) = (&body.particles, &body.springs);
    let strain: Vec<Real> = s
        .ends
        .iter()
        .map(|&[a, b]| {
            let (a, b) = (a as usize, b as usize);
            let built = built_length(body, p.site[a], p.site[b]);
            ((p.position[b] - p.position[a]).length() - built) / built
        })
        .collect();
    (0..p.len() as u32)
        .map(|i| {
            body.spring_table
                .of(i)
                .iter()
                .map(|&k| strain[k as usize])
                .fold(
                    0.0,
                    |best: Real, e| if e.abs() > best.abs() { e } else { best },
                )
        })
        .collect()
}

/// Per particle, the virial stress of its springs (see the module doc).
fn virial_stress(body: &Body) -> Vec<Stress> {
    let (p, s) = (&body.particles, &body.springs);
    let volume = body.cell_size.powi(3);
    // ½ f ⊗ r of each spring: the same for both ends (r and f both change sign).
    let half: Vec<Stress> = s
        .ends
        .iter()
        .enumerate()
        .map(|(k, &[a, b])| {
            let r = p.position[b as usize] - p.position[a as usize];
            let length = r.length();
            if length == 0.0 {
                return [0.0; 6];
            }
            // f ⊗ r = k (|r| − L)/|r| · r ⊗ r.
            let c = 0.5 * s.stiffness[k] * (length - s.rest_length[k]) / length;
            [
                c * r.x * r.x,
                c * r.y * r.y,
                c * r.z * r.z,
                c * r.y * r.z,
                c * r.x * r.z,
                c * r.x * r.y,
            ]
        })
        .collect();
    (0..p.len() as u32)
        .map(|i| {
            let mut sum = [0.0; 6];
            for &k in body.spring_table.of(i) {
                for (t, h) in sum.iter_mut().zip(&half[k as usize]) {
                    *t += h;
                }
            }
            sum.map(|t| t / volume)
        })
        .collect()
}

/// Per particle, 1 − intact/built springs, the built count the body carries
/// ([`Particles::built_springs`](acme_core::Particles::built_springs); 0 for a particle built
/// without springs, or whose count is missing from a body edited by hand).
fn damage(body: &Body) -> Vec<Real> {
    let built = &body.particles.built_springs;
    (0..body.particle_count())
        .map(|i| {
            let n = built.get(i).copied().unwrap_or(0);
            let intact = body.spring_table.of(i as u32).len() as u32;
            if n == 0 {
                0.0
            } else {
                // (built − intact)/built: 1 − intact/built with one rounding. A hand-edited
                // body may have more springs than it was built with: never below 0.
                Real::from(n.saturating_sub(intact)) / Real::from(n)
            }
        })
        .collect()
}
