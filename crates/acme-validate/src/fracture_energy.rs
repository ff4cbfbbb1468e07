//! `fracture-energy-balance` (issue 12 item 1): with dissipation off, an elastic–brittle body
//! can only lose energy when its springs break, so no fracture scene may end, or pass through
//! any step, above the energy it started with (beyond the integration's round-off; the bound is
//! 0.5 % of the start).
//!
//! The scenes are the examples' own, from their scene files (`examples/scenes/egg_shell.ron`
//! and `shatter.ron`, which tests/scenes.rs holds bit-identical to the examples' set-ups): the
//! hollow egg dropped from 1, 3, 6 and 10 m onto a stone slab, and the ball fired at the brittle
//! plate at 15 and 30 m/s, each at the example's lattice and at a finer one (the egg 32 cells
//! along its height instead of 24, the slab's cells shrunk with it; the plate 60 cells across
//! instead of 40, the same 7.5 mm thick, the ball 18 cells across instead of 12). Every
//! material has e = 1, so no contact damping, friction or dashpot acts: the energy (kinetic,
//! springs, gravity, contact) can only fall, by the work of the breaking springs.

use acme_scene::{ResolutionEntry, SceneFile};
use acme_shape::Real;
use acme_sim::Simulation;

use crate::{CaseResult, Check, Fallible, Size};
use acme_core::Mode;

const EGG: &str = include_str!("../../../examples/scenes/egg_shell.ron");
const SHATTER: &str = include_str!("../../../examples/scenes/shatter.ron");

/// The egg's extent along its height (m): equatorial radius 2 cm, the upper half 1.3 times as
/// tall (the scene file's shells).
const EGG_HEIGHT: Real = 0.02 * (1.0 + 1.3);
/// The slab's width (m).
const SLAB_WIDTH: Real = 0.06;

/// One run's energy figures, relative to the energy at the start.
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyRun {
    /// Which scene: "egg 6 m, 24 cells", say.
    pub scene: String,
    /// The largest `(E(t) − E(0)) / E(0)` over every step.
    pub largest_rise: Real,
    /// `E(end) / E(0) − 1`.
    pub end: Real,
    /// The work account's residual over the energy in play at the end
    /// ([`acme_sim::WorkAccount::relative_residual`]).
    pub residual: Real,
    /// Steps taken.
    pub steps: u64,
}

/// The egg scene dropped from `height` (m) with `cells` along the egg's height; the slab's cells
/// are no larger than the egg's, as in the example.
///
/// # Errors
/// A message when the scene file does not parse.
pub fn egg(height: Real, cells: usize) -> Fallible<SceneFile> {
    let mut scene = SceneFile::from_str(EGG, "egg_shell.ron").map_err(Box::new)?;
    let g = -scene.config.gravity[2];
    let speed = (2.0 * g * height).sqrt();
    let l = EGG_HEIGHT / cells as Real;
    let [egg, slab] = &mut scene.bodies[..] else {
        return Err("egg_shell.ron has two bodies".into());
    };
    egg.velocity = [0.0, 0.0, -speed];
    egg.resolution = Some(ResolutionEntry::Cells(cells));
    slab.resolution = Some(ResolutionEntry::Cells((SLAB_WIDTH / l).ceil() as usize));
    Ok(scene)
}

/// The shatter scene with the ball at `speed` (m/s) and `cells` across the plate (the ball with
/// 12/40 as many across).
///
/// # Errors
/// A message when the scene file does not parse.
pub fn shatter(speed: Real, cells: usize) -> Fallible<SceneFile> {
    let mut scene = SceneFile::from_str(SHATTER, "shatter.ron").map_err(Box::new)?;
    let [plate, ball] = &mut scene.bodies[..] else {
        return Err("shatter.ron has two bodies".into());
    };
    plate.resolution = Some(ResolutionEntry::Cells(cells));
    ball.resolution = Some(ResolutionEntry::Cells((cells * 12).div_ceil(40)));
    ball.velocity = [0.0, 0.0, -speed];
    Ok(scene)
}

/// Runs `scene` to its end, recording the energy at every step.
///
/// # Errors
/// A message when the scene does not build or the simulation stops with an error (the
/// watchdog's energy check included: a run it stops has gained).
pub fn run(name: &str, scene: &SceneFile) -> Fallible<EnergyRun> {
    let setup = scene.build().map_err(Box::new)?;
    let end = setup.end_time;
    let mut sim: Simulation = setup.simulation;
    let e0 = sim.energy().total();
    let mut largest: Real = 0.0;
    while sim.time() < end {
        sim.step()?;
        sim.drain_events();
        largest = largest.max((sim.energy().total() - e0) / e0);
    }
    Ok(EnergyRun {
        scene: name.to_owned(),
        largest_rise: largest,
        end: sim.energy().total() / e0 - 1.0,
        residual: sim.work().relative_residual(),
        steps: sim.steps(),
    })
}

/// The runs of the case at `size`: at [`Size::Full`] the egg at 1, 3, 6 and 10 m and the plate
/// at 15 and 30 m/s, each at the example's lattice and a finer one; at [`Size::Fast`] the 6 m
/// egg at 12 cells and the plate at 15 m/s at 20 cells.
///
/// # Errors
/// A message when a scene file does not parse.
pub fn scenes(size: Size) -> Fallible<Vec<(String, SceneFile)>> {
    let mut out = Vec::new();
    match size {
        Size::Fast => {
            out.push(("egg 6 m, 12 cells".to_owned(), egg(6.0, 12)?));
            out.push(("plate 15 m/s, 20 cells".to_owned(), shatter(15.0, 20)?));
        }
        Size::Full => {
            for cells in [24, 32] {
                for h in [1.0, 3.0, 6.0, 10.0] {
                    out.push((format!("egg {h} m, {cells} cells"), egg(h, cells)?));
                }
            }
            for cells in [40, 60] {
                for v in [15.0, 30.0] {
                    out.push((format!("plate {v} m/s, {cells} cells"), shatter(v, cells)?));
                }
            }
        }
    }
    Ok(out)
}

/// `fracture-energy-balance`: the largest relative rise of the energy above its start over
/// every step of every run of [`scenes`], against 0 within 5e-3.
#[must_use]
pub fn case(size: Size) -> CaseResult {
    const CASE: &str = "fracture-energy-balance";
    let check = Check::Absolute(5e-3);
    let runs = || -> Fallible<Vec<EnergyRun>> {
        scenes(size)?
            .iter()
            .map(|(name, scene)| run(name, scene).map_err(|e| format!("{name}: {e}").into()))
            .collect()
    };
    match runs() {
        Ok(runs) => {
            let worst = runs
                .iter()
                .map(|r| r.largest_rise)
                .fold(Real::NEG_INFINITY, Real::max);
            let each: Vec<String> = runs
                .iter()
                .map(|r| {
                    format!(
                        "{}: rise {:.1e}, end {:+.2} %, residual {:+.2} %",
                        r.scene,
                        r.largest_rise,
                        100.0 * r.end,
                        100.0 * r.residual
                    )
                })
                .collect();
            CaseResult::new(CASE, Mode::Modern, worst, 0.0, check).with_note(format!(
                "dissipation off (e = 1), the largest (E(t) − E(0))/E(0) over every step; {}",
                each.join("; ")
            ))
        }
        Err(e) => CaseResult::new(CASE, Mode::Modern, Real::NAN, 0.0, check)
            .with_note(format!("error: {e}")),
    }
}
