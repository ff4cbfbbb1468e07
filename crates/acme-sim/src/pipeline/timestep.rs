//! Stage: the step length — the configured rule against the stability bound 2/ω_max of the
//! lattices and the contacts of the last force pass.

use acme_core::{Body, BodySet};
use acme_shape::{Real, Vector};
use serde::{Deserialize, Serialize};

use super::contact::bumper_stiffness;
use crate::SimError;
use crate::config::{SimConfig, TimestepRule};
use crate::state::BodyStates;
use crate::timestep::{DisplacementBound, VelocityBox, add_outer, omega_sq};

/// Where the lattice part of ω² comes from.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Lattice {
    /// The value each state computed when the run started (or was restarted).
    Stored,
    /// Computed now from the bodies, with the thesis's extension rule when `classic` (a run
    /// not started yet, whose states may be missing or stale).
    Fresh {
        /// The classic extension rule is on.
        classic: bool,
    },
}

/// The stability bound over all bodies: per body `(2/ω)·(√(1 + ζ²) − ζ)`, with ω² its lattice
/// part plus the contact stiffness of the last pass and ζ the largest damping ratio the
/// internal dashpot gives a particle's fastest motion (`ζ = 0` without the dashpot: the bound
/// 2/ω). Contact stiffness raises ω and lowers the ratio a dashpot gives, so the lattice's ζ
/// is an upper bound. The minimum over bodies; infinite when
/// nothing bounds the step. Reads the bodies, their states and the configuration.
pub(crate) fn stability_bound(
    bodies: &BodySet,
    states: &BodyStates,
    lattice: Lattice,
    config: &SimConfig,
) -> Real {
    let mut bound = Real::INFINITY;
    for (h, body) in bodies.iter() {
        let st = states.get(h);
        let (lattice_w2, zeta_per_zeta) = match (lattice, st) {
            (Lattice::Fresh { classic }, _) => {
                lattice_omega_sq(body, classic.then(|| body.material.restitution()))
            }
            (Lattice::Stored, Some(st)) => (st.lattice_omega_sq, st.dashpot_zeta_per_zeta),
            (Lattice::Stored, None) => continue,
        };
        let mut contact: Real = 0.0;
        // A state sized for other particles is reset before the next pass: no contact then.
        // A body in rigid flight has no contact (pipeline/sleep.rs): nothing to scan.
        if let Some(st) = st.filter(|s| s.accel.len() == body.particle_count() && !s.asleep()) {
            for (k, m) in st.contact_k.iter().zip(&body.particles.mass) {
                if *k > 0.0 {
                    contact = contact.max(2.0 * k / m);
                }
            }
        }
        let w2 = lattice_w2 + contact;
        if w2 > 0.0 {
            let omega = w2.sqrt();
            let zeta = config
                .internal_damping
                .ratio(body.material.restitution(), config.damping)
                .map_or(0.0, |z| z * zeta_per_zeta);
            bound = bound.min(2.0 / omega * ((1.0 + zeta * zeta).sqrt() - zeta));
        }
    }
    bound
}

/// How the modern rule ([`TimestepRule::Stable`]) holds its step from one step to the next.
///
/// The bound it follows moves with the contacts (their stiffness raises ω_max while they touch),
/// and leapfrog with a step that changes every step is no longer symplectic: its energy error
/// stops oscillating and walks. A disc resting on the floor with dissipation off, whose
/// contact flickers and whose bound moves by 19 % from step to step, gained a third of its
/// energy in 2.75 s (the watchdog stopped it at 2.3 s), where the same disc at a fixed step
/// kept it to 1e-4 (issue 14's stress table; the piles of issue 11 that woke up near rest). So
/// the step shrinks at once whenever the rule asks for less, but grows only by
/// [`HOLD_GROWTH`], after the rule has allowed that much more for [`HOLD_STEPS`] steps in a
/// row: a step that is never above the rule's, and that changes rarely.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct StepHold {
    /// The step held (0 before the first).
    dt: Real,
    /// Steps in a row the rule has allowed [`HOLD_GROWTH`] × `dt`.
    roomy: u32,
}

/// The factor a held step grows by.
pub(crate) const HOLD_GROWTH: Real = 1.25;
/// Steps in a row with room to grow before a held step grows.
pub(crate) const HOLD_STEPS: u32 = 64;

impl StepHold {
    /// The step to take when the rule allows at most `allowed`.
    pub(crate) fn next(&mut self, allowed: Real) -> Real {
        if self.dt <= 0.0 || allowed < self.dt {
            *self = Self {
                dt: allowed,
                roomy: 0,
            };
        } else if allowed >= HOLD_GROWTH * self.dt {
            self.roomy += 1;
            if self.roomy >= HOLD_STEPS {
                *self = Self {
                    dt: HOLD_GROWTH * self.dt,
                    roomy: 0,
                };
            }
        } else {
            self.roomy = 0;
        }
        self.dt
    }
}

/// Stage: the step length for the next step. Reads the configuration, the bodies and their
/// states (contact stiffness, spring extremes) and the obstacles' velocities; updates the
/// modern rule's held step (`hold`).
///
/// # Errors
/// [`SimError::UnstableTimestep`] for a fixed step above the bound;
/// [`SimError::InvalidParameter`] when no rule gives a step.
pub(crate) fn choose_dt(
    config: &SimConfig,
    bodies: &BodySet,
    states: &BodyStates,
    obstacles: impl IntoIterator<Item = Vector>,
    hold: &mut StepHold,
) -> Result<Real, SimError> {
    let bound = stability_bound(bodies, states, Lattice::Stored, config);
    match config.timestep {
        TimestepRule::Fixed(dt) => {
            if dt > bound {
                return Err(SimError::UnstableTimestep { dt, bound });
            }
            Ok(dt)
        }
        TimestepRule::FixedUnchecked(dt) => Ok(dt),
        TimestepRule::Displacement { trial, rho } => {
            displacement_bound(bodies, states, obstacles).classic_step(trial, rho)
        }
        TimestepRule::Stable { rho, safety } => {
            let trial = safety * bound;
            if !trial.is_finite() {
                return Err(SimError::InvalidParameter {
                    field: "timestep",
                    reason: "no spring and no contact bounds the step: use a fixed step".into(),
                });
            }
            let allowed = displacement_bound(bodies, states, obstacles).classic_step(trial, rho)?;
            Ok(hold.next(allowed))
        }
    }
}

/// The inputs of the thesis's rule over the whole scene.
fn displacement_bound(
    bodies: &BodySet,
    states: &BodyStates,
    obstacles: impl IntoIterator<Item = Vector>,
) -> DisplacementBound {
    let mut k_max: Real = 0.0;
    let mut d_min = Real::INFINITY;
    let mut d_max: Real = 0.0;
    let mut m_min = Real::INFINITY;
    let mut velocities = VelocityBox::EMPTY;
    for (h, body) in bodies.iter() {
        match states.get(h).and_then(|s| s.rigid_flight.as_ref()) {
            // Every particle of a body in rigid flight has its velocity (pipeline/sleep.rs).
            Some(flight) => {
                velocities.add(flight.velocity);
                m_min = m_min.min(flight.m_min);
            }
            None => {
                velocities.extend(&body.particles.velocity);
                m_min = body.particles.mass.iter().fold(m_min, |a, &b| a.min(b));
            }
        }
        match states.get(h).and_then(|s| s.extremes) {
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
    // A lone body's speed relative to the obstacles counts too.
    for v in obstacles {
        velocities.add(v);
    }
    DisplacementBound {
        s_max: velocities.max_relative_speed(),
        k_max,
        d_max,
        d_min,
        m_min,
    }
}

/// Largest ω² of a body's lattice, `2·λ_max(Σ k n nᵀ)/m` per particle, and the largest damping
/// ratio per unit ζ that the internal dashpot (`c = 2ζ·√(k·m/2)` per spring) gives a
/// particle's fastest motion, `λ_max(Σ c n nᵀ)/(m·ω)` with its neighbours moving against it.
pub(crate) fn lattice_omega_sq(body: &Body, classic_extension: Option<Real>) -> (Real, Real) {
    let p = &body.particles;
    let s = &body.springs;
    let (mut w2, mut zeta): (Real, Real) = (0.0, 0.0);
    for i in 0..p.len() {
        let mut k_mat = [0.0; 6];
        let mut c_mat = [0.0; 6];
        for &sp in body.spring_table.of(i as u32) {
            let sp = sp as usize;
            let [a, b] = s.ends[sp];
            let d = p.position[b as usize] - p.position[a as usize];
            let n = d.normalize_or_zero();
            let k0 = s.stiffness[sp];
            let mut k = k0;
            if let Some(e) = classic_extension {
                k /= e * e;
            }
            add_outer(&mut k_mat, k, n);
            let m = 0.5 * (p.mass[a as usize] + p.mass[b as usize]);
            add_outer(&mut c_mat, 2.0 * (k0 * 0.5 * m).sqrt(), n);
        }
        let wi2 = omega_sq(k_mat, p.mass[i]);
        w2 = w2.max(wi2);
        if wi2 > 0.0 {
            // omega_sq gives 2·λ_max/m: λ_max(C)/(m·ω) is half of it (m = 1) over m·ω.
            zeta = zeta.max(0.5 * omega_sq(c_mat, 1.0) / (p.mass[i] * wi2.sqrt()));
        }
    }
    (w2, zeta)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_step_shrinks_at_once_and_grows_slowly() {
        let mut hold = StepHold::default();
        assert_eq!(hold.next(1.0), 1.0);
        // Less: at once.
        assert_eq!(hold.next(0.5), 0.5);
        // More, but not by the growth factor: held.
        for _ in 0..1000 {
            assert_eq!(hold.next(0.6), 0.5);
        }
        // Room for 1.25×: only after HOLD_STEPS in a row, and a step without room restarts
        // the count.
        for _ in 0..HOLD_STEPS - 1 {
            assert_eq!(hold.next(1.0), 0.5);
        }
        assert_eq!(hold.next(0.6), 0.5);
        for _ in 0..HOLD_STEPS - 1 {
            assert_eq!(hold.next(1.0), 0.5);
        }
        assert_eq!(hold.next(1.0), 0.5 * HOLD_GROWTH);
        // Never above what the rule allows.
        assert_eq!(hold.next(0.3), 0.3);
    }
}
