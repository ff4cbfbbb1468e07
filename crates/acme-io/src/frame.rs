//! The frame: plain data of the scene at one step, and how one is taken from a simulation.

use acme_shape::{Dim, Real, Vector};
use serde::{Deserialize, Serialize};

use acme_core::{ParticleClass, Scene};
use acme_sim::Simulation;

use crate::{FrameError, FrameFields, ParticleFields};

/// One saved frame: the scene at the end of a step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// The frame's number (0, 1, 2, ... in a run), used in its file names.
    pub index: u64,
    /// The simulation step it was taken at.
    pub step: u64,
    /// Simulated time, in seconds.
    pub time: Real,
    /// Planar or spatial scene (a 2D scene is drawn in the xy plane).
    pub dim: Dim,
    /// The scene extents (min corner, max corner), so that the environment's boundaries can be
    /// drawn and every frame of a run is framed alike.
    pub extents: (Vector, Vector),
    /// The bodies, in scene order.
    pub bodies: Vec<FrameBody>,
}

/// One body of a [`Frame`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameBody {
    /// The body's name (no line breaks).
    pub name: String,
    /// Its display color, RGB.
    pub color: [u8; 3],
    /// Every particle's position (the particle count is `positions.len()`).
    pub positions: Vec<Vector>,
    /// Optionally, per particle, whether it is peripheral (on the surface) or interior; when
    /// given, one flag per position.
    pub peripheral: Option<Vec<bool>>,
    /// Per-particle physical fields (velocity, displacement, strain, damage, stress), each
    /// optional; see [`ParticleFields`].
    #[serde(default)]
    pub fields: ParticleFields,
}

impl FrameBody {
    /// A body with positions only (no particle classes).
    #[must_use]
    pub fn new(name: impl Into<String>, color: [u8; 3], positions: Vec<Vector>) -> Self {
        Self {
            name: name.into(),
            color,
            positions,
            peripheral: None,
            fields: ParticleFields::default(),
        }
    }

    /// Keeps only the particles for which `keep(index, position)` is true, with their classes
    /// and field values (a slice through a body, a subset to draw).
    ///
    /// ```
    /// use acme_io::FrameBody;
    /// use acme_shape::Vector;
    /// let mut body = FrameBody::new("bar", [0; 3], vec![Vector::X, -Vector::X, Vector::Y]);
    /// body.fields.damage = Some(vec![0.0, 0.5, 1.0]);
    /// body.retain(|_, p| p.x >= 0.0);
    /// assert_eq!(body.positions, vec![Vector::X, Vector::Y]);
    /// assert_eq!(body.fields.damage, Some(vec![0.0, 1.0]));
    /// ```
    pub fn retain(&mut self, mut keep: impl FnMut(usize, Vector) -> bool) {
        let keep: Vec<bool> = self
            .positions
            .iter()
            .enumerate()
            .map(|(i, p)| keep(i, *p))
            .collect();
        fn filter<T>(values: &mut Vec<T>, keep: &[bool]) {
            let mut k = keep.iter();
            values.retain(|_| *k.next().unwrap_or(&false));
        }
        filter(&mut self.positions, &keep);
        if let Some(v) = self.peripheral.as_mut() {
            filter(v, &keep);
        }
        let f = &mut self.fields;
        for v in [f.velocity.as_mut(), f.displacement.as_mut()]
            .into_iter()
            .flatten()
        {
            filter(v, &keep);
        }
        for v in [f.strain.as_mut(), f.damage.as_mut()].into_iter().flatten() {
            filter(v, &keep);
        }
        if let Some(v) = f.stress.as_mut() {
            filter(v, &keep);
        }
    }
}

impl Frame {
    /// The scene of `sim` now, as frame number `index` (thesis ch. 6): the scene's dimension and
    /// extents, and per body in scene order its name, material color, particle positions and
    /// particle classes (peripheral or interior), and the default [`FrameFields`] (velocity,
    /// strain, damage), at the simulation's step and time.
    ///
    /// ```
    /// use acme_io::Frame;
    /// use acme_core::{Body, LatticeOptions, Material, Scene};
    /// use acme_shape::{Dim, RasterOptions, Solid, Sphere, Vector};
    /// use acme_sim::{SimConfig, Simulation};
    ///
    /// let material = Material::builder("rubber")
    ///     .color([200, 40, 40])
    ///     .density(1100.0)
    ///     .young_modulus(1e7)
    ///     .build()?;
    /// let ball = Body::from_solid(
    ///     &Solid::from_shell(Sphere::new(Vector::ZERO, 0.01)?),
    ///     &RasterOptions { cells: 4, ..Default::default() },
    ///     &material,
    ///     &LatticeOptions::modern(),
    /// )?;
    /// let n = ball.particle_count();
    /// let mut scene = Scene::with_extents(Dim::Three, (Vector::splat(-0.1), Vector::splat(0.1)))?;
    /// scene.insert(ball)?;
    /// let sim = Simulation::new(scene, SimConfig::modern())?;
    ///
    /// let frame = Frame::from_simulation(&sim, 0);
    /// assert_eq!((frame.step, frame.time), (0, 0.0));
    /// assert_eq!(frame.bodies[0].name, "rubber");
    /// assert_eq!(frame.bodies[0].color, [200, 40, 40]);
    /// assert_eq!(frame.particle_count(), n);
    /// // Nothing has moved or broken yet.
    /// let damage = frame.bodies[0].fields.damage.as_ref().unwrap();
    /// assert!(damage.iter().all(|&d| d == 0.0));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn from_simulation(sim: &Simulation, index: u64) -> Self {
        Self::from_simulation_with(sim, index, FrameFields::default())
    }

    /// [`from_simulation`](Self::from_simulation) with the fields `fields` selects.
    #[must_use]
    pub fn from_simulation_with(sim: &Simulation, index: u64, fields: FrameFields) -> Self {
        Self::from_scene(sim.scene(), index, sim.steps(), sim.time(), fields)
    }

    /// The frame of `scene` as frame number `index` at step `step` and time `time` (s), with
    /// the fields `fields` selects: what [`from_simulation`](Self::from_simulation) takes, for a
    /// scene outside a simulation.
    ///
    /// Damage is 1 − intact/built per particle, `built` the springs the particle had when its
    /// body was built ([`Particles::built_springs`](acme_core::Particles::built_springs),
    /// which a split body's pieces keep); never below 0 for a body edited by hand.
    #[must_use]
    pub fn from_scene(
        scene: &Scene,
        index: u64,
        step: u64,
        time: Real,
        fields: FrameFields,
    ) -> Self {
        let bodies: Vec<FrameBody> = scene
            .iter()
            .map(|(_, b)| {
                let mut fb = FrameBody::new(
                    b.name.clone(),
                    b.material.color(),
                    b.particles.position.clone(),
                );
                fb.peripheral = Some(
                    b.particles
                        .class
                        .iter()
                        .map(|c| *c == ParticleClass::Peripheral)
                        .collect(),
                );
                fb.fields = ParticleFields::of_body(b, fields);
                fb
            })
            .collect();
        Self {
            index,
            step,
            time,
            dim: scene.dim(),
            extents: scene.extents().unwrap_or_else(|| particle_box(&bodies)),
            bodies,
        }
    }

    /// The total particle count over all bodies.
    #[must_use]
    pub fn particle_count(&self) -> usize {
        self.bodies.iter().map(|b| b.positions.len()).sum()
    }

    /// Checks what every writer relies on: finite time, finite and ordered extents, finite
    /// positions, one class flag and one value of each field per particle when given, finite
    /// field values, names without line breaks.
    ///
    /// # Errors
    /// [`FrameError::NonFinitePosition`] naming the body and particle, or
    /// [`FrameError::BadFrame`] naming the field.
    pub fn validate(&self) -> Result<(), FrameError> {
        let bad = |field: String, reason: String| FrameError::BadFrame {
            frame: self.index,
            field,
            reason,
        };
        if !self.time.is_finite() {
            return Err(bad("time".into(), format!("{} is not finite", self.time)));
        }
        let (lo, hi) = self.extents;
        if !lo.is_finite() || !hi.is_finite() {
            return Err(bad("extents".into(), format!("({lo}, {hi}) is not finite")));
        }
        if lo.cmpgt(hi).any() {
            return Err(bad(
                "extents".into(),
                format!("min {lo} exceeds max {hi} in some coordinate"),
            ));
        }
        for (b, body) in self.bodies.iter().enumerate() {
            if body.name.contains(['\n', '\r']) {
                return Err(bad(
                    format!("bodies[{b}].name"),
                    "contains a line break".into(),
                ));
            }
            if let Some(flags) = &body.peripheral
                && flags.len() != body.positions.len()
            {
                return Err(bad(
                    format!("bodies[{b}].peripheral"),
                    format!(
                        "{} flags for {} particles",
                        flags.len(),
                        body.positions.len()
                    ),
                ));
            }
            if let Some(p) = body.positions.iter().position(|p| !p.is_finite()) {
                return Err(FrameError::NonFinitePosition {
                    frame: self.index,
                    body_index: b,
                    body: body.name.clone(),
                    particle: p,
                    position: format!("{:?}", body.positions[p]),
                });
            }
            if let Err((field, reason)) = body.fields.check(body.positions.len()) {
                return Err(bad(format!("bodies[{b}].fields.{field}"), reason));
            }
        }
        Ok(())
    }
}

/// The box of every particle of `bodies`, grown by 5 % of its largest side on each side (the
/// frame of a scene without extents); the origin for a scene without particles.
fn particle_box(bodies: &[FrameBody]) -> (Vector, Vector) {
    let mut points = bodies.iter().flat_map(|b| b.positions.iter().copied());
    let Some(first) = points.next() else {
        return (Vector::ZERO, Vector::ZERO);
    };
    let (lo, hi) = points.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p)));
    let pad = 0.05 * (hi - lo).max_element();
    (lo - Vector::splat(pad), hi + Vector::splat(pad))
}
