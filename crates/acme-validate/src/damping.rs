//! Damping cases (VALIDATION.md §4): the thesis's k_comp / k_extn rule removes no energy, and
//! the two modern contact laws give the restitution they are set to.
//!
//! Every bounce is one particle (a body of one cell, l = 1 cm, of the cases' rubber) falling at
//! 1 m/s, without gravity, on a half-space obstacle, through its bumper spring (stiffness
//! `k = E·l`, rest length `d_t/2`, so the cell's face touches the plane). The restitution is
//! the normal speed after the particle has left over the speed before.

use std::fmt::Write as _;

use acme_collide::Obstacle;
use acme_core::{LatticeOptions, Mode, Real, Vector};
use acme_sim::{ContactDamping, ContactModel, Integrator, SimConfig, Simulation, TimestepRule};

use crate::dynamics::{DENSITY, YOUNG, block, guard, rubber, scene};
use crate::{CaseResult, Check, Fallible, Size};

/// Cell size of the bouncing particle (m).
const CELL: Real = 0.01;

/// Every case of this group and, at Full size, the restitution against the step (markdown).
#[must_use]
pub fn cases(size: Size) -> (Vec<CaseResult>, Vec<String>) {
    let mut out = damping_classic(size);
    out.extend(restitution(size));
    let tables = match size {
        Size::Fast => Vec::new(),
        Size::Full => vec![restitution_table(&[0.005, 0.01, 0.02, 0.05, 0.1, 0.3, 0.7])],
    };
    (out, tables)
}

/// Measured restitution of the particle bounce for both modern laws against the step ω·t
/// (markdown). The modern step rule gives ω·t ≈ 0.71 for a lone bumper contact (safety 0.5 of
/// the bound 2/√(2k/m)).
#[must_use]
pub fn restitution_table(omega_t: &[Real]) -> String {
    let mut t = String::from(
        "### Particle on a wall: restitution against the step\n\n\
         One particle (l = 1 cm, E = 10 MPa, ρ = 1100 kg/m³) at 1 m/s on a half-space, bumper \
         contact k = E·l, velocity Verlet at a fixed step; ω = √(k/m). The modern step rule \
         (safety 0.5) gives ω·t ≈ 0.71 here.\n\n\
         | ω·t | WB 0.9 | WB 0.7 | WB 0.5 | dashpot 0.9 | dashpot 0.7 | dashpot 0.5 |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for &w in omega_t {
        let _ = write!(t, "| {w} |");
        for damping in [ContactDamping::WaltonBraun, ContactDamping::Dashpot] {
            for e in [0.9, 0.7, 0.5] {
                let mut config = SimConfig::modern();
                config.contact = ContactModel::Bumper { tolerance: None };
                config.damping = damping;
                config.timestep = TimestepRule::FixedUnchecked(w / contact_omega());
                match bounce(config, e) {
                    Ok((m, _)) => {
                        let _ = write!(t, " {m:.4} |");
                    }
                    Err(_) => t.push_str(" – |"),
                }
            }
        }
        t.push('\n');
    }
    t
}

/// The contact's angular frequency `√(k/m)` with `k = E·l`, `m = ρ·l³`.
fn contact_omega() -> Real {
    (YOUNG * CELL / (DENSITY * CELL.powi(3))).sqrt()
}

/// Restitution of one particle bounce under `config` with the material's `e`.
fn bounce(config: SimConfig, e: Real) -> Fallible<(Real, u64)> {
    let material = rubber(e)?;
    let gap = 0.1 * CELL;
    let mut body = block(
        "particle",
        [1, 1, 1],
        CELL,
        Vector::new(-0.5 * CELL, -0.5 * CELL, gap),
        LatticeOptions::for_mode(config.mode),
        &material,
    )?;
    let v0 = 1.0;
    body.set_velocity(Vector::new(0.0, 0.0, -v0), Vector::ZERO)?;
    let ext = Vector::splat(0.1);
    let mut sim = Simulation::new(scene(-ext, ext, vec![body])?, config)?;
    let h = sim.scene().bodies().handles()[0];
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Z,
    })?;
    let period = std::f64::consts::PI / contact_omega();
    let mut touched = false;
    while sim.time() < 10.0 * period + gap / v0 {
        sim.step()?;
        let p = &sim.scene().get(h).ok_or("particle")?.particles;
        let (z, vz) = (p.position[0].z, p.velocity[0].z);
        if z < 0.5 * CELL {
            touched = true;
        } else if touched && vz > 0.0 {
            return Ok((vz / v0, sim.steps()));
        }
    }
    Err("the particle did not rebound within ten contact times".into())
}

/// `damping-classic` (VALIDATION.md §4, §8): classic mode (bumper spring with the thesis's
/// k_comp / k_extn rule, the thesis's update at a fixed step of 2e-4/ω, ω = √(k/m), small
/// enough that the update's own energy gain, exp(π·ω·t/4) in e, stays below 1e-4) with the
/// material's e set to 0.9, 0.7 and 0.5. A bumper spring is always compressed, so the rule
/// always uses k_comp and the bounce is elastic: the reference is VALIDATION.md's 1.000 ± 1e-3,
/// whatever e is set.
///
/// The lines PASS against 1.000 rather than EXPECTED-FAIL against the set e: the defect *is*
/// the thesis's behaviour, which classic mode must reproduce, and a check against 1.000 fails
/// if classic mode ever dissipates or gains energy, where an expected failure against e would
/// accept any wrong value. A second line shows that a structural spring under the same rule
/// (k in compression, k/e² in extension) keeps its energy: a two-particle body vibrating
/// through both branches for four periods under velocity Verlet (fixed step 1e-3/ω_extn),
/// largest |ΔE/E0| ≤ 1e-6, energy taken with the rule's own bilinear potential.
#[must_use]
pub fn damping_classic(size: Size) -> Vec<CaseResult> {
    let _ = size;
    let mut out = Vec::new();
    for e in [0.9, 0.7, 0.5] {
        out.extend(guard("damping-classic", Mode::Classic, || {
            let mut config = SimConfig::classic();
            config.timestep = TimestepRule::Fixed(2e-4 / contact_omega());
            let (measured, steps) = bounce(config, e)?;
            Ok(vec![
                CaseResult::new(
                    &format!("damping-classic-{e}"),
                    Mode::Classic,
                    measured,
                    1.0,
                    Check::Absolute(1e-3),
                )
                .with_note(format!(
                    "set e = {e}; bumper bounce on a wall, thesis rule and update, {steps} steps"
                )),
            ])
        }));
    }
    out.extend(guard("damping-classic-spring", Mode::Classic, || {
        let e = 0.5;
        let material = rubber(e)?;
        let mut body = block(
            "pair",
            [2, 1, 1],
            CELL,
            Vector::ZERO,
            LatticeOptions::classic(),
            &material,
        )?;
        body.particles.velocity[0].x = -0.01;
        body.particles.velocity[1].x = 0.01;
        let k = YOUNG * CELL;
        let m = DENSITY * CELL.powi(3);
        // Reduced mass m/2: ω = √(2k/m) in compression, √(2k/(e² m)) in extension.
        let omega_c = (2.0 * k / m).sqrt();
        let omega_e = omega_c / e;
        let period = std::f64::consts::PI / omega_c + std::f64::consts::PI / omega_e;
        let mut config = SimConfig::classic();
        config.integrator = Integrator::VelocityVerlet;
        config.timestep = TimestepRule::Fixed(1e-3 / omega_e);
        let ext = Vector::splat(0.1);
        let mut sim = Simulation::new(scene(-ext, ext, vec![body])?, config)?;
        let e0 = sim.energy().total();
        let mut worst: Real = 0.0;
        while sim.time() < 4.0 * period {
            sim.step()?;
            worst = worst.max((sim.energy().total() / e0 - 1.0).abs());
        }
        Ok(vec![
            CaseResult::new(
                "damping-classic-spring",
                Mode::Classic,
                worst,
                1e-6,
                Check::AtMost,
            )
            .with_note(format!(
                "bilinear spring (k, k/e², e = {e}): largest |ΔE/E0| over 4 periods, {} steps",
                sim.steps()
            )),
        ])
    }));
    out
}

/// `restitution-walton-braun-0.9/0.7/0.5` and `restitution-dashpot-0.9/0.7/0.5` (VALIDATION.md
/// §4): modern mode, bumper contact with Walton–Braun hysteresis (loading k, unloading k/e²
/// with the residual offset) or with the unclipped linear dashpot (ζ = −ln e/√(π² + ln² e),
/// c = 2ζ√(k·m)), velocity Verlet at a fixed step of 0.01/ω (Fast: 0.02/ω). The measured
/// rebound must be the set e within 0.5 %.
#[must_use]
pub fn restitution(size: Size) -> Vec<CaseResult> {
    let omega_t = match size {
        Size::Fast => 0.02,
        Size::Full => 0.01,
    };
    let mut out = Vec::new();
    for (name, damping) in [
        ("walton-braun", ContactDamping::WaltonBraun),
        ("dashpot", ContactDamping::Dashpot),
    ] {
        for e in [0.9, 0.7, 0.5] {
            let case = format!("restitution-{name}-{e}");
            out.extend(guard(&case, Mode::Modern, || {
                let mut config = SimConfig::modern();
                config.contact = ContactModel::Bumper { tolerance: None };
                config.damping = damping;
                config.timestep = TimestepRule::Fixed(omega_t / contact_omega());
                let (measured, steps) = bounce(config, e)?;
                Ok(vec![
                    CaseResult::new(&case, Mode::Modern, measured, e, Check::Relative(0.005))
                        .with_note(format!(
                            "particle on a wall, bumper contact, ω·t = {omega_t}, {steps} steps"
                        )),
                ])
            }));
        }
    }
    out
}
