//! What a simulation holds in memory: the bodies' arrays, and the per-body state the step
//! keeps beside them (allocated at the first step, so a scene not yet run can be sized).

use std::mem::size_of;

use acme_core::Body;
use acme_shape::{Real, SurfacePatch, Vector};

use crate::Simulation;

/// The memory a [`Simulation`] holds or will hold once stepping (bytes, the arrays' lengths
/// times their element sizes: what is in use, not the allocator's slack).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Footprint {
    /// Particles over all bodies.
    pub particles: usize,
    /// Springs over all bodies.
    pub springs: usize,
    /// Surface patches over all bodies.
    pub patches: usize,
    /// The bodies' own arrays: particles, springs, the spring table and the embedded surface.
    pub body_bytes: u64,
    /// The step's state beside them: per particle the accelerations, forces, contact stiffness
    /// and affected flag; per patch its current position and normal; per spring the force
    /// pass's scratch; for a body in rigid flight, the positions it fell asleep at.
    pub state_bytes: u64,
}

impl Footprint {
    /// Everything: bodies and state.
    #[must_use]
    pub fn total_bytes(&self) -> u64 {
        self.body_bytes + self.state_bytes
    }
}

/// Bytes of one particle's state: accel, accel_old, force, contact stiffness, affected flag.
const STATE_PER_PARTICLE: usize = 3 * size_of::<Vector>() + size_of::<Real>() + 1;
/// Bytes of one patch's state: the current patch, its centroid for the broadphase, its id.
const STATE_PER_PATCH: usize = size_of::<SurfacePatch>() + size_of::<Vector>() + 4;
/// Bytes of one spring's scratch: its force scale and two neighbour entries.
const STATE_PER_SPRING: usize = size_of::<Real>() + 2 * 4;

fn body_bytes(b: &Body) -> usize {
    let p = &b.particles;
    let s = &b.springs;
    let t = &b.spring_table;
    let e = &b.surface;
    p.position.len() * size_of::<Vector>()
        + p.velocity.len() * size_of::<Vector>()
        + p.mass.len() * size_of::<Real>()
        + p.class.len()
        + p.site.len() * size_of::<[i32; 3]>()
        + s.ends.len() * size_of::<[u32; 2]>()
        + s.rest_length.len() * size_of::<Real>()
        + s.stiffness.len() * size_of::<Real>()
        + s.damage.len() * size_of::<Real>()
        + (t.offsets.len() + t.springs.len()) * 4
        + e.reference.len() * size_of::<SurfacePatch>()
        + e.corners.len() * size_of::<[u32; 8]>()
        + e.weights.len() * size_of::<[Real; 8]>()
        + e.gradients.len() * size_of::<[Vector; 8]>()
        + e.binding.len() * size_of::<acme_core::PatchBinding>()
}

impl Simulation {
    /// The memory this simulation holds, or will hold once stepping: counts and bytes of the
    /// bodies and of the step's state (what `acme info` reports).
    ///
    /// ```
    /// use acme_core::{Body, Material, Scene};
    /// use acme_shape::{Circle, Dim, Solid, Vector};
    /// use acme_sim::{SimConfig, Simulation};
    ///
    /// let rubber = Material::builder("rubber").density(1100.0).young_modulus(1e7).build()?;
    /// let disc = Solid::from_shell(Circle::new(Vector::ZERO.truncate(), 0.01)?);
    /// let mut sim = Simulation::new(Scene::new(Dim::Two), SimConfig::modern())?;
    /// sim.add_body(&Body::builder(&disc, &rubber).cells(10))?;
    /// let f = sim.footprint();
    /// assert!(f.particles > 50 && f.springs > f.particles && f.patches > 0);
    /// assert!(f.total_bytes() > 100 * f.particles as u64);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn footprint(&self) -> Footprint {
        let mut f = Footprint::default();
        for (h, b) in self.scene.iter() {
            let (n, m, k) = (
                b.particle_count(),
                b.spring_count(),
                b.surface.reference.len(),
            );
            f.particles += n;
            f.springs += m;
            f.patches += k;
            f.body_bytes += body_bytes(b) as u64;
            f.state_bytes +=
                (n * STATE_PER_PARTICLE + k * STATE_PER_PATCH + m * STATE_PER_SPRING) as u64;
            if self.in_rigid_flight(h) {
                f.state_bytes += (n * size_of::<Vector>()) as u64;
            }
        }
        f
    }
}
