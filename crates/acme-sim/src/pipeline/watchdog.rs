//! Stage: the instability watchdog, and the energy account it reads.

use acme_core::BodySet;
use acme_shape::Real;

use crate::SimError;
use crate::config::SimConfig;
use crate::dissipation::ContactDamping;
use crate::forces::spring_energy;
use crate::report::Energy;

/// Energy of the bodies now under `config` (its gravity, and the thesis's extension rule for
/// the springs when its damping is [`ContactDamping::ClassicSpring`]).
pub(crate) fn scene_energy(bodies: &BodySet, config: &SimConfig) -> Energy {
    let classic = config.damping == ContactDamping::ClassicSpring;
    let mut e = Energy::default();
    for (_, body) in bodies.iter() {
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

/// The watchdog's memory: the largest energy seen.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Watchdog {
    energy_peak: f64,
}

impl Watchdog {
    /// Starts (or restarts) the account at energy `total`.
    pub(crate) fn reset(&mut self, total: f64) {
        self.energy_peak = total.abs();
    }

    /// Stage: stops the run at a non-finite position or velocity, or (every 16 steps) at an
    /// energy above `energy_blowup` times the peak so far plus the work of gravity. Reads the
    /// bodies; updates the peak.
    ///
    /// # Errors
    /// [`SimError::Unstable`] naming the body, the particle, the step and the time.
    pub(crate) fn check(
        &mut self,
        bodies: &BodySet,
        config: &SimConfig,
        step: u64,
        time: Real,
    ) -> Result<(), SimError> {
        for (_, body) in bodies.iter() {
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
        }
        if step.is_multiple_of(16) {
            let e = scene_energy(bodies, config);
            let total = e.kinetic + e.spring;
            let limit = config.energy_blowup * (self.energy_peak + e.gravity.abs()).max(1e-300);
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
        }
        Ok(())
    }
}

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
