//! Friction cases (issue 11 item 4): Coulomb friction on the embedded-surface contact, against
//! rigid-body mechanics.
//!
//! Every case is a 2D body (a square block or a disc, E = 1 MPa, ρ = 1000 kg/m³, e = 0.5) on a
//! half-space floor under gravity g = 9.81 m/s², first left to settle on the floor, then given
//! its initial motion. An incline is the floor with gravity turned by θ (the same mechanics,
//! without a tilted lattice).
//!
//! - `friction-slide-distance`: a block launched at v0 slides to rest in `v0²/(2·μ_k·g)`.
//! - `friction-incline-stick`: below `tan θ = μ_s` the block holds; measured: its speed after
//!   0.1 s over the speed an unresisted slide would reach, `g·sin θ·t` (reference 0).
//! - `friction-incline-slide`: above it the block accelerates at `g·(sin θ − μ_k·cos θ)`.
//! - `friction-rolling`: a disc launched sliding without spin rolls from `t = κ·v0/((1 + κ)·μ_k·g)`
//!   at `v = v0/(1 + κ)`, κ = I/(m·R²) of the lattice itself (½ for a uniform disc: 2/3 of v0).
//! - `friction-energy`: the largest friction work in any step of the runs above (never
//!   positive).
//! - `friction-oblique`: a disc (no gravity) strikes the floor at 1 m/s normal and 2 m/s
//!   tangential speed, μ = 0.3: its contact slides throughout, and Maw, Barber and Fawcett's
//!   gross-slip branch (Coulomb's impulse law, as Walton's model) gives the rebound tangential
//!   speed `v_t − μ·(1 + e)·v_n` with the measured e; measured: the rebound tangential speed.
//!   The sticking branch (small incidence, where the rebound angle depends on the tangential
//!   compliance) is not compared yet.

use acme_collide::Obstacle;
use acme_core::{Body, Material, Mode, Real, Scene, Vector};
use acme_shape::{Circle, Dim, Polygon, Solid};
use acme_sim::{SimConfig, Simulation};
use glam::DVec2;

use crate::{CaseResult, Check, Fallible, Size};

const G: Real = 9.81;
/// Half the block's side, and the disc's radius (m).
const HALF: Real = 0.005;

fn material(mu_s: Real, mu_k: Real) -> Fallible<Material> {
    Ok(Material::builder("block")
        .density(1000.0)
        .young_modulus(1e6)
        .restitution(0.5)
        .friction(mu_s, mu_k)
        .build()?)
}

fn cells(size: Size) -> usize {
    match size {
        Size::Fast => 16,
        Size::Full => 24,
    }
}

/// A body resting on the floor y = 0 under gravity turned by `theta` from −y toward +x, after
/// 30 ms of settling; returns the simulation and the largest friction work of any step.
fn settled(solid: &Solid, material: &Material, n: usize, theta: Real) -> Fallible<Simulation> {
    let config = SimConfig {
        gravity: G * Vector::new(theta.sin(), -theta.cos(), 0.0),
        ..SimConfig::modern()
    };
    let mut sim = Simulation::new(Scene::new(Dim::Two), config)?;
    sim.add_body(&Body::builder(solid, material).cells(n))?;
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Y,
    })?;
    sim.run_until(0.03)?;
    Ok(sim)
}

fn block(size: Size, mu_s: Real, mu_k: Real, theta: Real) -> Fallible<Simulation> {
    let h = HALF;
    let square = Polygon::new(vec![
        DVec2::new(-h, 1e-4),
        DVec2::new(h, 1e-4),
        DVec2::new(h, 2.0 * h + 1e-4),
        DVec2::new(-h, 2.0 * h + 1e-4),
    ])?;
    settled(
        &Solid::from_shell(square),
        &material(mu_s, mu_k)?,
        cells(size),
        theta,
    )
}

/// The one body's mass, centre of mass, velocity and spin (2D, about z).
fn motion(sim: &Simulation) -> (Real, Vector, Vector, Real) {
    let (_, b) = sim.scene().iter().next().expect("one body");
    let p = &b.particles;
    let m: Real = p.mass.iter().sum();
    let x = p
        .position
        .iter()
        .zip(&p.mass)
        .map(|(x, m)| *x * *m)
        .sum::<Vector>()
        / m;
    let v = p
        .velocity
        .iter()
        .zip(&p.mass)
        .map(|(v, m)| *v * *m)
        .sum::<Vector>()
        / m;
    let (mut l, mut i) = (0.0, 0.0);
    for ((xi, vi), mi) in p.position.iter().zip(&p.velocity).zip(&p.mass) {
        let r = *xi - x;
        l += mi * r.cross(*vi - v).z;
        i += mi * (r.x * r.x + r.y * r.y);
    }
    (m, x, v, l / i)
}

/// Gives every particle velocity `v` and spin `omega` about the centre of mass.
fn launch(sim: &mut Simulation, v: Vector, omega: Real) -> Fallible<()> {
    let h = sim.scene().iter().next().expect("one body").0;
    let body = sim.scene_mut().get_mut(h).expect("the body");
    body.set_velocity(v, Vector::new(0.0, 0.0, omega))?;
    Ok(())
}

/// Steps until `until` (s) or `stop` says so; the largest friction work of a step.
fn run(
    sim: &mut Simulation,
    until: Real,
    mut stop: impl FnMut(&Simulation) -> bool,
) -> Fallible<Real> {
    let mut worst = Real::NEG_INFINITY;
    while sim.time() < until {
        let r = sim.step()?;
        worst = worst.max(r.friction_work);
        if stop(sim) {
            break;
        }
    }
    Ok(worst)
}

fn slide_distance(size: Size, worst: &mut Real) -> Fallible<CaseResult> {
    let (mu, v0) = (0.3, 0.3);
    let mut sim = block(size, mu, mu, 0.0)?;
    let x0 = motion(&sim).1;
    launch(&mut sim, Vector::new(v0, 0.0, 0.0), 0.0)?;
    let t0 = sim.time();
    let expected_time = v0 / (mu * G);
    *worst = worst.max(run(&mut sim, t0 + 3.0 * expected_time, |s| {
        motion(s).2.x <= 0.0 && s.time() > t0 + 0.5 * expected_time
    })?);
    let d = motion(&sim).1.x - x0.x;
    let reference = v0 * v0 / (2.0 * mu * G);
    Ok(CaseResult::new(
        "friction-slide-distance",
        Mode::Modern,
        d,
        reference,
        Check::Relative(0.02),
    )
    .with_note(format!(
        "square block {} cells across, μ = {mu}, v0 = {v0} m/s; stopped after {:.4} s (v0/(μg) = {expected_time:.4} s)",
        cells(size),
        sim.time() - t0
    )))
}

fn incline(size: Size, worst: &mut Real) -> Fallible<[CaseResult; 2]> {
    let (mu_s, mu_k): (Real, Real) = (0.5, 0.4);
    // Below: tan θ = 0.8·μ_s; above: tan θ = 1.25·μ_s.
    let hold = (0.8 * mu_s).atan();
    let mut sim = block(size, mu_s, mu_k, hold)?;
    let t0 = sim.time();
    let v_start = motion(&sim).2.x;
    *worst = worst.max(run(&mut sim, t0 + 0.1, |_| false)?);
    let creep = (motion(&sim).2.x - v_start).abs() / (G * hold.sin() * 0.1);
    let stick = CaseResult::new(
        "friction-incline-stick",
        Mode::Modern,
        creep,
        0.0,
        Check::Absolute(0.02),
    )
    .with_note(format!(
        "tan θ = {:.2} < μ_s = {mu_s}: speed gained in 0.1 s over g·sin θ·t",
        hold.tan()
    ));
    let steep = (1.25 * mu_s).atan();
    let mut sim = block(size, mu_s, mu_k, steep)?;
    // Measured from the settled state: the block slides from the start (it never held).
    let t0 = sim.time();
    let v0 = motion(&sim).2.x;
    *worst = worst.max(run(&mut sim, t0 + 0.05, |_| false)?);
    let a = (motion(&sim).2.x - v0) / (sim.time() - t0);
    let reference = G * (steep.sin() - mu_k * steep.cos());
    let slide = CaseResult::new(
        "friction-incline-slide",
        Mode::Modern,
        a,
        reference,
        Check::Relative(0.02),
    )
    .with_note(format!(
        "tan θ = {:.3} > μ_s = {mu_s}, μ_k = {mu_k}: mean acceleration over 50 ms",
        steep.tan()
    ));
    Ok([stick, slide])
}

fn rolling(size: Size, worst: &mut Real) -> Fallible<CaseResult> {
    let (mu, v0) = (0.3, 0.3);
    let disc = Circle::new(DVec2::new(0.0, HALF + 1e-4), HALF)?;
    let mut sim = settled(
        &Solid::from_shell(disc),
        &material(mu, mu)?,
        cells(size),
        0.0,
    )?;
    // κ = I/(m·R²) of the lattice as built.
    let kappa = {
        let (_, b) = sim.scene().iter().next().expect("one body");
        let (m, x, _, _) = motion(&sim);
        let i: Real = b
            .particles
            .position
            .iter()
            .zip(&b.particles.mass)
            .map(|(p, mi)| mi * (*p - x).truncate().length_squared())
            .sum();
        i / (m * HALF * HALF)
    };
    launch(&mut sim, Vector::new(v0, 0.0, 0.0), 0.0)?;
    let t0 = sim.time();
    let t_roll = kappa * v0 / ((1.0 + kappa) * mu * G);
    *worst = worst.max(run(&mut sim, t0 + 2.0 * t_roll, |_| false)?);
    let (_, _, v, _) = motion(&sim);
    let reference = v0 / (1.0 + kappa);
    Ok(CaseResult::new(
        "friction-rolling",
        Mode::Modern,
        v.x,
        reference,
        Check::Relative(0.03),
    )
    .with_note(format!(
        "disc {} cells across, κ = I/(mR²) = {kappa:.4}, μ = {mu}, v0 = {v0} m/s: speed at 2·t_roll = {:.4} s",
        cells(size),
        2.0 * t_roll
    )))
}

fn oblique(size: Size, worst: &mut Real) -> Fallible<CaseResult> {
    let mu = 0.3;
    let (v_n, v_t) = (1.0, 2.0);
    let disc = Circle::new(DVec2::new(0.0, HALF + 2e-4), HALF)?;
    let material = material(mu, mu)?;
    let mut sim = Simulation::new(Scene::new(Dim::Two), SimConfig::modern())?;
    sim.add_body(&Body::builder(&Solid::from_shell(disc), &material).cells(cells(size)))?;
    sim.add_obstacle(Obstacle::HalfSpace {
        point: Vector::ZERO,
        normal: Vector::Y,
    })?;
    launch(&mut sim, Vector::new(v_t, -v_n, 0.0), 0.0)?;
    // Until it has left the floor for good: 5 ms (the contact lasts well under 1 ms).
    *worst = worst.max(run(&mut sim, 5e-3, |_| false)?);
    let (m, x, v, omega) = motion(&sim);
    let e = v.y / v_n;
    let reference = v_t - mu * (1.0 + e) * v_n;
    // The spin the same impulse gives about the centre, −μ(1 + e)·m·v_n·R/I.
    let inertia: Real = {
        let (_, b) = sim.scene().iter().next().expect("one body");
        b.particles
            .position
            .iter()
            .zip(&b.particles.mass)
            .map(|(p, mi)| mi * (*p - x).truncate().length_squared())
            .sum()
    };
    let spin = -mu * (1.0 + e) * m * v_n * HALF / inertia;
    Ok(CaseResult::new(
        "friction-oblique",
        Mode::Modern,
        v.x,
        reference,
        Check::Relative(0.03),
    )
    .with_note(format!(
        "disc {} cells across at (v_t, v_n) = ({v_t}, {v_n}) m/s, μ = {mu}: rebound e = {e:.4}; \
         gross slip, v_t − μ(1 + e)v_n (Maw–Barber–Fawcett's sliding branch); 3 %; spin \
         {omega:.2} rad/s against −μ(1 + e)m·v_n·R/I = {spin:.2} rad/s",
        cells(size)
    )))
}

/// Every case of this group.
#[must_use]
pub fn cases(size: Size) -> Vec<CaseResult> {
    let mut worst = Real::NEG_INFINITY;
    let mut out = Vec::new();
    let failed = |case: &str, reference: Real, check: Check, err: crate::ValidateError| {
        CaseResult::new(case, Mode::Modern, Real::NAN, reference, check).with_note(err.to_string())
    };
    match slide_distance(size, &mut worst) {
        Ok(r) => out.push(r),
        Err(e) => out.push(failed(
            "friction-slide-distance",
            0.0,
            Check::Relative(0.02),
            e,
        )),
    }
    match incline(size, &mut worst) {
        Ok(r) => out.extend(r),
        Err(e) => out.push(failed(
            "friction-incline-slide",
            0.0,
            Check::Relative(0.02),
            e,
        )),
    }
    match rolling(size, &mut worst) {
        Ok(r) => out.push(r),
        Err(e) => out.push(failed("friction-rolling", 0.0, Check::Relative(0.03), e)),
    }
    out.push(
        CaseResult::new("friction-energy", Mode::Modern, worst, 0.0, Check::AtMost)
            .with_note("the largest friction work of one step over the runs above (J)"),
    );
    match oblique(size, &mut worst) {
        Ok(r) => out.push(r),
        Err(e) => out.push(failed("friction-oblique", 0.0, Check::Relative(0.03), e)),
    }
    // Pushed last: the oblique run's steps count too.
    let energy = out.iter().position(|c| c.case == "friction-energy");
    if let Some(i) = energy {
        out[i] = CaseResult::new("friction-energy", Mode::Modern, worst, 0.0, Check::AtMost)
            .with_note("the largest friction work of one step over the runs above (J)");
    }
    out
}
