//! Stage: the instability watchdog, and the energy account it reads.

use acme_core::BodySet;
use acme_shape::Real;
use serde::{Deserialize, Serialize};

use crate::SimError;
use crate::config::SimConfig;
use crate::dissipation::ContactDamping;
use crate::error::EnergySource;
use crate::forces::spring_energy;
use crate::report::{Energy, StepReport, WorkAccount};
use crate::state::BodyStates;

/// Energy of the bodies now under `config` (its gravity, and the thesis's extension rule for
/// the springs when its damping is [`ContactDamping::ClassicSpring`]); a body in rigid flight
/// gives its rigid energies (pipeline/sleep.rs) without a pass over its particles.
pub(crate) fn scene_energy(bodies: &BodySet, states: &BodyStates, config: &SimConfig) -> Energy {
    let classic = config.damping == ContactDamping::ClassicSpring;
    let mut e = Energy::default();
    for (h, body) in bodies.iter() {
        if let Some(flight) = states.get(h).and_then(|s| s.rigid_flight.as_ref()) {
            let (kinetic, spring, gravity) = flight.energies(config.gravity);
            e.kinetic += kinetic;
            e.spring += spring;
            e.gravity += gravity;
            continue;
        }
        let p = &body.particles;
        for i in 0..p.len() {
            e.kinetic += 0.5 * p.mass[i] * p.velocity[i].length_squared();
            e.gravity -= p.mass[i] * config.gravity.dot(p.position[i]);
        }
        let law = classic.then(|| body.material.restitution());
        e.spring += spring_energy(body, law);
    }
    e
}

/// The watchdog's memory: the largest energy seen and the energy account.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub(crate) struct Watchdog {
    energy_peak: f64,
    /// Below this energy in play (J) the balance is not judged: a strain of 1e-6 in one cell
    /// of the stiffest body, `½·E·l³·10⁻¹²`, round-off for a body at rest.
    floor: f64,
    gravity_start: f64,
    account: WorkAccount,
}

impl Watchdog {
    /// Starts (or restarts) the account at `energy` of `bodies`.
    pub(crate) fn reset(&mut self, energy: Energy, bodies: &BodySet) {
        let total = energy.total();
        self.floor = bodies
            .iter()
            .map(|(_, b)| 0.5e-12 * b.material.young_modulus() * b.cell_size.powi(3))
            .fold(0.0, f64::max);
        self.energy_peak = total.abs();
        self.gravity_start = energy.gravity;
        self.account = WorkAccount {
            start: total,
            now: total,
            scale: energy.kinetic + energy.spring + energy.contact,
            ..WorkAccount::default()
        };
    }

    /// The account with `now` set to the energy `now`.
    pub(crate) fn account(&self, now: Energy) -> WorkAccount {
        WorkAccount {
            now: now.total(),
            scale: self.account.scale.max(self.in_play(now)),
            ..self.account
        }
    }

    /// Kinetic + springs + contact layers + the work gravity did since the start.
    fn in_play(&self, e: Energy) -> f64 {
        e.kinetic + e.spring + e.contact + (e.gravity - self.gravity_start).abs()
    }

    /// Stage: books the step's work, then stops the run at a non-finite position or velocity or
    /// a position beyond ±`MAX_COORDINATE`,
    /// at a dissipative force that did positive work, or (every 16 steps) at an energy above
    /// `energy_blowup` times the peak so far plus the work of gravity and of the moving
    /// obstacles, or at an energy balance
    /// whose residual exceeds `energy_balance` of the energy in play. Reads the bodies and the
    /// step's report; updates the peak and the account.
    ///
    /// # Errors
    /// [`SimError::Unstable`] naming the body, the particle, the step and the time;
    /// [`SimError::EnergyGain`] naming what made the energy.
    pub(crate) fn check(
        &mut self,
        bodies: &BodySet,
        states: &BodyStates,
        config: &SimConfig,
        report: &StepReport,
        contact_energy: Real,
    ) -> Result<(), SimError> {
        let (step, time) = (report.step, report.time);
        // A body in rigid flight is sane when its box and velocity are (pipeline/sleep.rs).
        let sane =
            |h, p: &acme_core::Particles| match states.get(h).and_then(|s| s.rigid_flight.as_ref())
            {
                Some(flight) if flight.len() == p.len() => flight.sane(),
                _ => all_sane(p),
            };
        for (_, body) in bodies.iter().filter(|(h, b)| !sane(*h, &b.particles)) {
            let p = &body.particles;
            if let Some(i) =
                (0..p.len()).find(|&i| !(p.position[i].is_finite() && p.velocity[i].is_finite()))
            {
                return Err(SimError::Unstable {
                    body: body.name.clone(),
                    particle: i,
                    step,
                    time,
                    reason: "position or velocity is not finite".into(),
                });
            }
            // A run that flung a particle this far has blown up, and the next step's bounds
            // would overflow.
            if let Some(i) = (0..p.len())
                .find(|&i| p.position[i].abs().max_element() > acme_shape::MAX_COORDINATE)
            {
                return Err(SimError::Unstable {
                    body: body.name.clone(),
                    particle: i,
                    step,
                    time,
                    reason: format!(
                        "position beyond ±MAX_COORDINATE = {:e} m",
                        acme_shape::MAX_COORDINATE
                    ),
                });
            }
        }
        let a = &mut self.account;
        a.contact_damping += report.damping_work;
        a.friction += report.friction_work;
        a.internal_damping += report.internal_damping_work;
        a.damage += report.damage_work;
        a.external += report.external_work;
        for (work, stage) in [
            (report.damping_work, EnergySource::ContactDamping),
            (report.friction_work, EnergySource::Friction),
            (report.internal_damping_work, EnergySource::InternalDamping),
        ] {
            if work > 0.0 {
                return Err(SimError::EnergyGain {
                    stage,
                    gained: work,
                    scale: a.scale,
                    limit: 0.0,
                    step,
                    time,
                });
            }
        }
        if step.is_multiple_of(16) {
            let e = Energy {
                contact: contact_energy,
                ..scene_energy(bodies, states, config)
            };
            let total = e.kinetic + e.spring;
            // The moving obstacles' work is energy the bodies may gain.
            let external = self.account.external.abs();
            let limit = config.energy_blowup
                * (self.energy_peak + e.gravity.abs() + external).max(self.floor.max(1e-300));
            if total > limit {
                let (name, particle) = fastest_particle(bodies);
                return Err(SimError::Unstable {
                    body: name,
                    particle,
                    step,
                    time,
                    reason: format!("energy {total:e} J exceeds {limit:e} J"),
                });
            }
            self.energy_peak = self.energy_peak.max(total);
            let in_play = self.in_play(e);
            let a = &mut self.account;
            a.now = e.total();
            a.scale = a.scale.max(in_play);
            let Some(balance) = config.energy_balance else {
                return Ok(());
            };
            let limit = balance * a.scale.max(self.floor);
            for (gained, stage) in [
                (a.residual(), EnergySource::Integration),
                (a.damage, EnergySource::Damage),
            ] {
                if gained > limit {
                    return Err(SimError::EnergyGain {
                        stage,
                        gained,
                        scale: a.scale,
                        limit: balance,
                        step,
                        time,
                    });
                }
            }
        }
        Ok(())
    }
}

/// Whether every position has all coordinates within ±`MAX_COORDINATE` (so finite) and every
/// velocity is finite: the watchdog's two per-particle tests in one branch-free pass (on rayon
/// in chunks for a large body; the flags combine by `&`, so the answer is the same for any
/// split). Only a body that fails it is searched for the particle to name.
fn all_sane(p: &acme_core::Particles) -> bool {
    let limit = acme_shape::Vector::splat(acme_shape::MAX_COORDINATE);
    let sane = |x: &[acme_shape::Vector], v: &[acme_shape::Vector]| {
        x.iter().zip(v).fold(true, |ok, (x, v)| {
            ok & x.abs().cmple(limit).all() & v.is_finite()
        })
    };
    #[cfg(feature = "parallel")]
    if p.position.len() > SANE_CHUNK && p.position.len() == p.velocity.len() {
        use rayon::prelude::*;
        return p
            .position
            .par_chunks(SANE_CHUNK)
            .zip(p.velocity.par_chunks(SANE_CHUNK))
            .all(|(x, v)| sane(x, v));
    }
    p.position.len() == p.velocity.len() && sane(&p.position, &p.velocity)
}

/// Particles per task of [`all_sane`].
#[cfg(feature = "parallel")]
const SANE_CHUNK: usize = 8192;

fn fastest_particle(bodies: &BodySet) -> (String, usize) {
    let mut best = (String::new(), 0, -1.0);
    for (_, body) in bodies.iter() {
        for (i, v) in body.particles.velocity.iter().enumerate() {
            let s = v.length_squared();
            if s > best.2 {
                best = (body.name.clone(), i, s);
            }
        }
    }
    (best.0, best.1)
}
