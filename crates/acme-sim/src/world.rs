//! The simulation: a scene, obstacles and a configuration, stepped in time.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use acme_collide::{GridBroadphase, Obstacle, SceneExtents, VoxelBroadphase};
use acme_core::{Body, BodyHandle, Mode, Scene};
use acme_shape::{Real, SurfacePatch, Vector};

use crate::SimError;
use crate::config::{ContactModel, SimConfig, TimestepRule};
use crate::contact::PairHistory;
use crate::dissipation::{ContactDamping, WaltonBraun};
use crate::events::{Event, Partner};
use crate::forces::{SpringExtremes, SpringLaw, SpringScratch, spring_energy, spring_forces};
use crate::integrate::{Integrator, drift, kick_classic, kick_verlet};
use crate::timestep::{DisplacementBound, VelocityBox, add_outer, omega_sq};

/// Per-body state the simulation keeps beside the body.
#[derive(Clone, Debug, Default)]
pub(crate) struct BodyState {
    /// Acceleration at the current positions.
    pub(crate) accel: Vec<Vector>,
    /// Acceleration at the start of the step.
    pub(crate) accel_old: Vec<Vector>,
    /// Force scratch.
    pub(crate) force: Vec<Vector>,
    /// Contact stiffness acting on each particle this step (for ω_max).
    pub(crate) contact_k: Vec<Real>,
    /// Classic affected front.
    pub(crate) affected: Vec<bool>,
    /// Largest ω² of the lattice alone.
    pub(crate) lattice_omega_sq: Real,
    /// Peripheral particles.
    pub(crate) peripheral: Vec<u32>,
    /// Current surface patches.
    pub(crate) patches: Vec<SurfacePatch>,
    /// Their centroids (for the broadphase).
    pub(crate) patch_pos: Vec<Vector>,
    /// 0..patches.len().
    pub(crate) patch_ids: Vec<u32>,
    /// Spring extremes of the last force pass.
    pub(crate) extremes: Option<SpringExtremes>,
    /// Scratch of the spring-force pass (kept so that a step allocates nothing).
    pub(crate) spring_scratch: SpringScratch,
}

/// Totals of one energy account (J).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// Σ ½ m v².
    pub kinetic: f64,
    /// Elastic energy of the internal springs.
    pub spring: f64,
    /// −Σ m g·x.
    pub gravity: f64,
}

impl Energy {
    /// Kinetic + spring + gravity (contact layers hold a small extra amount while touching).
    #[must_use]
    pub fn total(&self) -> f64 {
        self.kinetic + self.spring + self.gravity
    }
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// The step length used (s).
    pub dt: Real,
    /// Simulated time after the step (s).
    pub time: Real,
    /// Number of steps done.
    pub step: u64,
    /// Sum of the normal contact forces between bodies this step (N).
    pub contact_force: Real,
}

/// A key of a bumper contact's history: body slot and particle on each side.
pub(crate) type BumperKey = (u32, u32, u32, u32);

/// A key of a particle–obstacle bumper's history: body slot, particle, obstacle.
pub(crate) type ObstacleKey = (u32, u32, usize);

/// A scene stepped in time. See the crate docs for an example.
pub struct Simulation {
    pub(crate) scene: Scene,
    pub(crate) config: SimConfig,
    pub(crate) obstacles: Vec<Obstacle>,
    pub(crate) states: Vec<Option<BodyState>>,
    pub(crate) time: Real,
    pub(crate) step: u64,
    pub(crate) started: bool,
    pub(crate) events: Vec<Event>,
    pub(crate) touching: BTreeSet<(BodyHandle, Partner)>,
    pub(crate) bumper_history: HashMap<BumperKey, WaltonBraun>,
    /// Per bumper pair in contact (modern mode): (offset, overlap), as for patches.
    pub(crate) bumper_offsets: HashMap<BumperKey, (Real, Real)>,
    /// Pieces named so far per root name ("plate" → 7 after "plate/1" … "plate/7").
    pub(crate) pieces_named: HashMap<String, u32>,
    pub(crate) obstacle_history: HashMap<ObstacleKey, WaltonBraun>,
    /// Per (body, particle, obstacle) bumper in contact, modern mode: (offset, overlap), as
    /// for body pairs.
    pub(crate) obstacle_offsets: HashMap<ObstacleKey, (Real, Real)>,
    pub(crate) pair_history: BTreeMap<(BodyHandle, Partner), PairHistory>,
    /// Per patch in contact: (offset, overlap) — the part of its overlap that no approach
    /// explains (surfaces that fracture brings together already overlapping), contact.rs.
    pub(crate) patch_offsets: HashMap<PatchKey, (Real, Real)>,
    pub(crate) grid: GridBroadphase,
    pub(crate) patch_grid: GridBroadphase,
    pub(crate) voxel: Option<VoxelBroadphase>,
    pub(crate) energy_peak: f64,
    pub(crate) contact_force: Real,
}

impl Simulation {
    /// A simulation of `scene` under `config`.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a bad configuration value (named), and
    /// [`SimError::Collide`] for bad scene extents with the classic broadphase.
    pub fn new(scene: Scene, config: SimConfig) -> Result<Self, SimError> {
        validate_config(&config)?;
        let dim = scene.dim;
        let voxel = if config.mode == Mode::Classic {
            let (min, max) = scene.extents;
            Some(VoxelBroadphase::new(
                dim,
                SceneExtents { min, max },
                config.voxels_per_axis,
            )?)
        } else {
            None
        };
        Ok(Self {
            scene,
            config,
            obstacles: Vec::new(),
            states: Vec::new(),
            time: 0.0,
            step: 0,
            started: false,
            events: Vec::new(),
            touching: BTreeSet::new(),
            bumper_history: HashMap::new(),
            bumper_offsets: HashMap::new(),
            obstacle_offsets: HashMap::new(),
            pieces_named: HashMap::new(),
            obstacle_history: HashMap::new(),
            pair_history: BTreeMap::new(),
            patch_offsets: HashMap::new(),
            grid: GridBroadphase::new(dim),
            patch_grid: GridBroadphase::new(dim),
            voxel,
            energy_peak: 0.0,
            contact_force: 0.0,
        })
    }

    /// Adds a static obstacle; returns its index (as in [`Partner::Obstacle`]).
    ///
    /// # Errors
    /// [`SimError::Collide`] when the obstacle is invalid (named field).
    pub fn add_obstacle(&mut self, obstacle: Obstacle) -> Result<usize, SimError> {
        obstacle.validate()?;
        self.obstacles.push(obstacle);
        Ok(self.obstacles.len() - 1)
    }

    /// The scene.
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The scene, to move or edit bodies between steps. Forces are recomputed at the next step.
    pub fn scene_mut(&mut self) -> &mut Scene {
        self.started = false;
        &mut self.scene
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The obstacles.
    #[must_use]
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Simulated time (s).
    #[must_use]
    pub fn time(&self) -> Real {
        self.time
    }

    /// Steps done.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// Takes the events of the steps since the last call.
    pub fn drain_events(&mut self) -> Vec<Event> {
        std::mem::take(&mut self.events)
    }

    /// Energy of the scene now.
    #[must_use]
    pub fn energy(&self) -> Energy {
        let classic = self.classic_extension_law();
        let mut e = Energy::default();
        for (_, body) in self.scene.bodies.iter() {
            let p = &body.particles;
            for i in 0..p.len() {
                e.kinetic += 0.5 * p.mass[i] * p.velocity[i].length_squared();
                e.gravity -= p.mass[i] * self.config.gravity.dot(p.position[i]);
            }
            let law = classic.then(|| body.material.restitution());
            e.spring += spring_energy(body, law);
        }
        e
    }

    /// The stability bound 2/ω_max now, with the contacts of the last force evaluation.
    #[must_use]
    pub fn stability_bound(&mut self) -> Real {
        if !self.started {
            // Build the per-body data without changing the state.
            self.ensure_states();
        }
        2.0 / self.omega_max_sq().sqrt()
    }

    fn classic_extension_law(&self) -> bool {
        self.config.damping == ContactDamping::ClassicSpring
    }

    /// Makes sure every body has its state, sized to its particles.
    fn ensure_states(&mut self) {
        let classic = self.classic_extension_law();
        let n_slots = self
            .scene
            .bodies
            .iter()
            .map(|(h, _)| h.index as usize + 1)
            .max()
            .unwrap_or(0);
        self.states
            .resize_with(n_slots.max(self.states.len()), || None);
        for (h, body) in self.scene.bodies.iter() {
            let st = self.states[h.index as usize].get_or_insert_with(BodyState::default);
            let n = body.particle_count();
            if st.accel.len() != n {
                st.accel = vec![Vector::ZERO; n];
                st.accel_old = vec![Vector::ZERO; n];
                st.force = vec![Vector::ZERO; n];
                st.contact_k = vec![0.0; n];
                // A body whose particles all move alike is undisturbed; any other is affected
                // from the start (a spin or an initial strain already loads its springs).
                let v0 = body
                    .particles
                    .velocity
                    .first()
                    .copied()
                    .unwrap_or(Vector::ZERO);
                let uniform = body.particles.velocity.iter().all(|v| *v == v0);
                st.affected = vec![!uniform; n];
                if uniform {
                    // A body at rest may still start strained (a pre-stressed part): the ends
                    // of every spring off its rest length carry force from the first step.
                    let p = &body.particles.position;
                    let s = &body.springs;
                    for (&[a, b], &l0) in s.ends.iter().zip(&s.rest_length) {
                        let l = (p[b as usize] - p[a as usize]).length();
                        if (l - l0).abs() > 1e-12 * l0 {
                            st.affected[a as usize] = true;
                            st.affected[b as usize] = true;
                        }
                    }
                }
            }
            st.peripheral = body.peripheral_indices();
            // The scene may have been edited: derive the neighbour table afresh.
            st.spring_scratch.invalidate();
            let e = body.material.restitution();
            st.lattice_omega_sq = lattice_omega_sq(body, classic.then_some(e));
        }
    }

    /// Largest ω² over all particles: lattice plus the contact stiffness of the last pass.
    fn omega_max_sq(&self) -> Real {
        let mut w2: Real = 0.0;
        for (h, body) in self.scene.bodies.iter() {
            let Some(st) = self.states.get(h.index as usize).and_then(Option::as_ref) else {
                continue;
            };
            let mut contact: Real = 0.0;
            for (k, m) in st.contact_k.iter().zip(&body.particles.mass) {
                if *k > 0.0 {
                    contact = contact.max(2.0 * k / m);
                }
            }
            w2 = w2.max(st.lattice_omega_sq + contact);
        }
        w2
    }

    /// The step length for the next step.
    fn choose_dt(&self) -> Result<Real, SimError> {
        let w2 = self.omega_max_sq();
        let bound = if w2 > 0.0 {
            2.0 / w2.sqrt()
        } else {
            Real::INFINITY
        };
        match self.config.timestep {
            TimestepRule::Fixed(dt) => {
                if dt > bound {
                    return Err(SimError::UnstableTimestep { dt, bound });
                }
                Ok(dt)
            }
            TimestepRule::FixedUnchecked(dt) => Ok(dt),
            TimestepRule::Displacement { trial, rho } => {
                self.displacement_bound().classic_step(trial, rho)
            }
            TimestepRule::Stable { rho, safety } => {
                let trial = safety * bound;
                if !trial.is_finite() {
                    return Err(SimError::InvalidParameter {
                        field: "timestep",
                        reason: "no spring and no contact bounds the step: use a fixed step".into(),
                    });
                }
                self.displacement_bound().classic_step(trial, rho)
            }
        }
    }

    fn displacement_bound(&self) -> DisplacementBound {
        let mut k_max: Real = 0.0;
        let mut d_min = Real::INFINITY;
        let mut d_max: Real = 0.0;
        let mut m_min = Real::INFINITY;
        let mut velocities = VelocityBox::EMPTY;
        for (h, body) in self.scene.bodies.iter() {
            velocities.extend(&body.particles.velocity);
            m_min = body.particles.mass.iter().fold(m_min, |a, &b| a.min(b));
            let ext = self
                .states
                .get(h.index as usize)
                .and_then(Option::as_ref)
                .and_then(|s| s.extremes);
            match ext {
                Some(x) if x.d_max > 0.0 => {
                    d_min = d_min.min(x.d_min);
                    d_max = d_max.max(x.d_max);
                    k_max = k_max.max(x.k_max);
                }
                // A body without springs: its cell size stands for its separations.
                _ => {
                    d_min = d_min.min(body.cell_size);
                    d_max = d_max.max(body.cell_size);
                    k_max = k_max.max(bumper_stiffness(body));
                }
            }
        }
        // Obstacles do not move: a lone body's speed relative to them counts too.
        if !self.obstacles.is_empty() {
            velocities.add(Vector::ZERO);
        }
        DisplacementBound {
            s_max: velocities.max_relative_speed(),
            k_max,
            d_max,
            d_min,
            m_min,
        }
    }

    /// One step. Returns what it did.
    ///
    /// # Errors
    /// [`SimError::UnstableTimestep`] for a fixed step above the bound,
    /// [`SimError::Unstable`] when the watchdog sees a NaN or an energy blow-up (naming the
    /// body, the particle and the step), and contact-detection errors.
    pub fn step(&mut self) -> Result<StepReport, SimError> {
        if !self.started {
            self.ensure_states();
            if self.config.skip_unaffected {
                self.advance_affected_front();
            }
            self.compute_accelerations(0.0)?;
            self.energy_peak = self.energy().total().abs();
            self.started = true;
        }
        let dt = self.choose_dt()?;
        let integrator = self.config.integrator;
        for (h, body) in self.scene.bodies.iter_mut() {
            let st = self.states[h.index as usize].as_mut().expect("state");
            let p = &mut body.particles;
            drift(&mut p.position, &p.velocity, &st.accel, dt);
            std::mem::swap(&mut st.accel, &mut st.accel_old);
        }
        if self.config.skip_unaffected {
            // Before the forces: a particle next to one that just moved may feel it now, so the
            // front takes in the neighbours first and the skipping is exact (tests/affected.rs).
            self.advance_affected_front();
        }
        self.compute_accelerations(dt)?;
        for (h, body) in self.scene.bodies.iter_mut() {
            let st = self.states[h.index as usize].as_mut().expect("state");
            let v = &mut body.particles.velocity;
            match integrator {
                Integrator::Classic => kick_classic(v, &st.accel_old, dt),
                Integrator::VelocityVerlet => kick_verlet(v, &st.accel_old, &st.accel, dt),
            }
        }
        self.time += dt;
        self.step += 1;
        // Dents, fractures and splits (damage/mod.rs) on the positions at the end of the step.
        self.damage_step()?;
        self.watchdog()?;
        Ok(StepReport {
            dt,
            time: self.time,
            step: self.step,
            contact_force: self.contact_force,
        })
    }

    /// Steps until `time` is reached or passed; returns the number of steps.
    ///
    /// # Errors
    /// As [`step`](Self::step).
    pub fn run_until(&mut self, time: Real) -> Result<u64, SimError> {
        let start = self.step;
        while self.time < time {
            self.step()?;
        }
        Ok(self.step - start)
    }

    /// Forces and accelerations at the current positions. `dt` > 0 inside a step: velocity-
    /// dependent forces then use the half-step velocity `v + ½·a·dt`.
    fn compute_accelerations(&mut self, dt: Real) -> Result<(), SimError> {
        let classic = self.classic_extension_law();
        let zeta = self.config.internal_damping;
        let skip = self.config.skip_unaffected;
        let gravity = self.config.gravity;
        for (h, body) in self.scene.bodies.iter() {
            let st = self.states[h.index as usize].as_mut().expect("state");
            let law = SpringLaw {
                classic_extension: classic.then(|| body.material.restitution()),
                dashpot: zeta,
            };
            let half_v: Vec<Vector>;
            let velocity: &[Vector] = if zeta.is_some() && dt > 0.0 {
                half_v = body
                    .particles
                    .velocity
                    .iter()
                    .zip(&st.accel_old)
                    .map(|(v, a)| *v + *a * (0.5 * dt))
                    .collect();
                &half_v
            } else {
                &body.particles.velocity
            };
            let affected = skip.then_some(st.affected.as_slice());
            st.extremes = Some(spring_forces(
                body,
                velocity,
                law,
                affected,
                &mut st.spring_scratch,
                &mut st.force,
            ));
            st.contact_k.iter_mut().for_each(|k| *k = 0.0);
            // The patches of the last pass are stale: the body-pair pass or the obstacle pass
            // (for a body that meets no other) computes them afresh (tests/single_body_wall.rs).
            st.patch_pos.clear();
        }
        self.contact_force = 0.0;
        let mut touching = BTreeSet::new();
        self.body_contacts(dt, &mut touching)?;
        self.obstacle_contacts(dt, &mut touching)?;
        self.update_touching(touching);
        for (h, body) in self.scene.bodies.iter() {
            let st = self.states[h.index as usize].as_mut().expect("state");
            for ((a, f), m) in st.accel.iter_mut().zip(&st.force).zip(&body.particles.mass) {
                *a = *f / *m + gravity;
            }
        }
        Ok(())
    }

    fn update_touching(&mut self, now: BTreeSet<(BodyHandle, Partner)>) {
        for key in now.difference(&self.touching) {
            self.events.push(Event::ContactBegan {
                body: key.0,
                partner: key.1,
                step: self.step,
            });
        }
        for key in self.touching.difference(&now) {
            self.events.push(Event::ContactEnded {
                body: key.0,
                partner: key.1,
                step: self.step,
            });
            self.pair_history.remove(key);
        }
        self.touching = now;
    }

    /// The classic affected front: neighbours of affected particles become affected next step.
    fn advance_affected_front(&mut self) {
        for (h, body) in self.scene.bodies.iter() {
            let st = self.states[h.index as usize].as_mut().expect("state");
            let before = st.affected.clone();
            for (s, &[a, b]) in body.springs.ends.iter().enumerate() {
                let _ = s;
                if before[a as usize] || before[b as usize] {
                    st.affected[a as usize] = true;
                    st.affected[b as usize] = true;
                }
            }
        }
    }

    /// NaN and energy blow-up checks.
    fn watchdog(&mut self) -> Result<(), SimError> {
        for (_, body) in self.scene.bodies.iter() {
            let p = &body.particles;
            if let Some(i) =
                (0..p.len()).find(|&i| !(p.position[i].is_finite() && p.velocity[i].is_finite()))
            {
                return Err(SimError::Unstable {
                    body: body.name.clone(),
                    particle: i,
                    step: self.step,
                    time: self.time,
                    reason: "position or velocity is not finite".into(),
                });
            }
        }
        if self.step.is_multiple_of(16) {
            let e = self.energy();
            let total = e.kinetic + e.spring;
            let limit =
                self.config.energy_blowup * (self.energy_peak + e.gravity.abs()).max(1e-300);
            if total > limit {
                let (name, particle) = self.fastest_particle();
                return Err(SimError::Unstable {
                    body: name,
                    particle,
                    step: self.step,
                    time: self.time,
                    reason: format!("energy {total:e} J exceeds {limit:e} J"),
                });
            }
            self.energy_peak = self.energy_peak.max(total);
        }
        Ok(())
    }

    fn fastest_particle(&self) -> (String, usize) {
        let mut best = (String::new(), 0, -1.0);
        for (_, body) in self.scene.bodies.iter() {
            for (i, v) in body.particles.velocity.iter().enumerate() {
                let s = v.length_squared();
                if s > best.2 {
                    best = (body.name.clone(), i, s);
                }
            }
        }
        (best.0, best.1)
    }
}

/// The thesis's spring constant of a body for its bumper springs: k = Y·l.
/// A patch of body `.0` (by index) in contact with body `.1`: `(own body, other body, patch)`.
pub(crate) type PatchKey = (u32, u32, u32);

pub(crate) fn bumper_stiffness(body: &Body) -> Real {
    body.material.young_modulus() * body.cell_size
}

/// Largest ω² of a body's lattice, `2·λ_max(Σ k n nᵀ)/m` per particle.
fn lattice_omega_sq(body: &Body, classic_extension: Option<Real>) -> Real {
    let p = &body.particles;
    let s = &body.springs;
    let mut w2: Real = 0.0;
    for i in 0..p.len() {
        let mut m = [0.0; 6];
        for &sp in body.spring_table.of(i as u32) {
            let sp = sp as usize;
            let [a, b] = s.ends[sp];
            let d = p.position[b as usize] - p.position[a as usize];
            let mut k = s.stiffness[sp];
            if let Some(e) = classic_extension {
                k /= e * e;
            }
            add_outer(&mut m, k, d.normalize_or_zero());
        }
        w2 = w2.max(omega_sq(m, p.mass[i]));
    }
    w2
}

/// Two distinct elements of a slice, mutably.
pub(crate) fn two_mut<T>(v: &mut [T], i: usize, j: usize) -> (&mut T, &mut T) {
    assert_ne!(i, j, "a body cannot touch itself here");
    if i < j {
        let (a, b) = v.split_at_mut(j);
        (&mut a[i], &mut b[0])
    } else {
        let (a, b) = v.split_at_mut(i);
        (&mut b[0], &mut a[j])
    }
}

fn validate_config(c: &SimConfig) -> Result<(), SimError> {
    let bad =
        |field: &'static str, reason: String| Err(SimError::InvalidParameter { field, reason });
    match c.timestep {
        TimestepRule::Displacement { trial, rho } => {
            if !(trial.is_finite() && trial > 0.0) {
                return bad(
                    "timestep.trial",
                    format!("must be positive and finite, got {trial}"),
                );
            }
            if !(rho.is_finite() && rho > 0.0 && rho <= 1.0) {
                return bad("timestep.rho", format!("must be in (0, 1], got {rho}"));
            }
        }
        TimestepRule::Stable { rho, safety } => {
            if !(rho.is_finite() && rho > 0.0 && rho <= 1.0) {
                return bad("timestep.rho", format!("must be in (0, 1], got {rho}"));
            }
            if !(safety.is_finite() && safety > 0.0 && safety < 1.0) {
                return bad(
                    "timestep.safety",
                    format!("must be in (0, 1), got {safety}"),
                );
            }
        }
        TimestepRule::Fixed(dt) | TimestepRule::FixedUnchecked(dt) => {
            if !(dt.is_finite() && dt > 0.0) {
                return bad(
                    "timestep",
                    format!("a fixed step must be positive and finite, got {dt}"),
                );
            }
        }
    }
    match c.contact {
        ContactModel::Bumper { tolerance: Some(t) } if !(t.is_finite() && t > 0.0) => {
            return bad(
                "contact.tolerance",
                format!("must be positive and finite, got {t}"),
            );
        }
        ContactModel::Surface { beta } if !(beta.is_finite() && beta > 0.0) => {
            return bad(
                "contact.beta",
                format!("must be positive and finite, got {beta}"),
            );
        }
        _ => {}
    }
    if let Some(z) = c.internal_damping
        && !(z.is_finite() && z >= 0.0)
    {
        return bad(
            "internal_damping",
            format!("must be ≥ 0 and finite, got {z}"),
        );
    }
    if !c.gravity.is_finite() {
        return bad("gravity", "must be finite".into());
    }
    if !(c.energy_blowup.is_finite() && c.energy_blowup > 1.0) {
        return bad(
            "energy_blowup",
            format!("must be > 1, got {}", c.energy_blowup),
        );
    }
    if c.voxels_per_axis == 0 {
        return bad("voxels_per_axis", "must be at least 1".into());
    }
    Ok(())
}
