//! What the impact examples (`dent`, `shatter`, `egg_shell`) share: the run loop that records
//! frames and counts damage events, and the printed summary lines. Each example includes it
//! with `#[path = "common/mod.rs"] mod common;`.

#![allow(dead_code)]

use std::error::Error;

use acme::core::BodyHandle;
use acme::io::Recorder;
use acme::sim::{Event, Simulation, StepReport};

/// The damage events of a run.
#[derive(Clone, Copy, Debug, Default)]
pub struct Tally {
    /// Springs broken.
    pub broken: usize,
    /// Bodies split into pieces.
    pub splits: usize,
    /// Dent events (one per body and step) and the springs they dented.
    pub dent_events: usize,
    /// Springs dented, summed over the dent events.
    pub dented_springs: usize,
    /// Simulated time of the first break, s.
    pub first_break: Option<f64>,
}

/// Steps `sim` until `end` (s), recording the start and every step, counting damage events,
/// and calling `each` after every step. With `verbose`, prints a line every 100 steps.
pub fn run(
    sim: &mut Simulation,
    end: f64,
    recorder: &mut Recorder,
    verbose: bool,
    mut each: impl FnMut(&Simulation, &StepReport),
) -> Result<Tally, Box<dyn Error>> {
    let mut tally = Tally::default();
    recorder.record(sim)?;
    while sim.time() < end {
        let rep = sim.step()?;
        for e in sim.drain_events() {
            match e {
                Event::Fractured { .. } => {
                    tally.broken += 1;
                    tally.first_break.get_or_insert(rep.time);
                }
                Event::Split { .. } => tally.splits += 1,
                Event::Dented { springs, .. } => {
                    tally.dent_events += 1;
                    tally.dented_springs += springs;
                }
                _ => {}
            }
        }
        each(sim, &rep);
        recorder.record(sim)?;
        if verbose && rep.step % 100 == 0 {
            eprintln!(
                "step {} t = {:.3} ms dt = {:.2e} s: {} bodies, {} springs broken, E = {:.4e} J",
                rep.step,
                1e3 * rep.time,
                rep.dt,
                sim.scene().bodies.len(),
                tally.broken,
                sim.energy().total()
            );
        }
    }
    Ok(tally)
}

/// The energy line, and a warning when the run gained more than 1 %.
pub fn print_energy(start: f64, end: f64) {
    println!(
        "  energy (kinetic + springs + gravity): {start:.4} J at the start, {end:.4} J at the end"
    );
    if end > 1.01 * start {
        println!(
            "  WARNING: the energy rose by {:.1} % during the run: a known gap of fragmenting \
             runs (docs/fracture.md)",
            100.0 * (end / start - 1.0)
        );
    }
}

/// Every body but `skip`, as (name, mass, particles), heaviest first.
pub fn pieces(sim: &Simulation, skip: &[BodyHandle]) -> Vec<(String, f64, usize)> {
    let mut pieces: Vec<(String, f64, usize)> = sim
        .scene()
        .bodies
        .iter()
        .filter(|(h, _)| !skip.contains(h))
        .map(|(_, b)| (b.name.clone(), b.total_mass(), b.particle_count()))
        .collect();
    pieces.sort_by(|a, b| b.1.total_cmp(&a.1));
    pieces
}

/// The heaviest eight pieces, one line each, and a count of the rest.
pub fn print_pieces(pieces: &[(String, f64, usize)]) {
    for (name, m, n) in pieces.iter().take(8) {
        println!("    {name:<24} {:>8.3} g  {n:>5} particles", 1e3 * m);
    }
    if pieces.len() > 8 {
        let singles = pieces.iter().filter(|p| p.2 == 1).count();
        println!(
            "    ... {} more ({singles} of them single particles)",
            pieces.len() - 8
        );
    }
}
