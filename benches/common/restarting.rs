//! A simulation stepped for a bench and restored from its start every so many steps (outside
//! the timing), so that a contact lasts however long criterion runs (included with `#[path]`,
//! like cpu.rs).

use std::hint::black_box;
use std::time::Duration;

use acme::sim::Simulation;

use super::cpu::cpu_timed;

/// A simulation, its start as a checkpoint, and how many steps it has run since it was last
/// restored.
pub struct Restarting {
    saved: Vec<u8>,
    sim: Simulation,
    since: u64,
    every: u64,
}

impl Restarting {
    /// `start`, restored after every `every` steps.
    pub fn new(start: Simulation, every: u64) -> Self {
        Self {
            saved: start.save().expect("checkpoint"),
            sim: start,
            since: 0,
            every,
        }
    }

    /// The CPU time of `iters` steps on `pool`. The steps between two restores are timed as one
    /// run: reading the CPU clock (a file per thread) around every step added its own cost to
    /// each step of the smaller benches.
    pub fn steps(&mut self, iters: u64, pool: &rayon::ThreadPool) -> Duration {
        let mut spent = Duration::ZERO;
        let mut left = iters;
        while left > 0 {
            if self.since == self.every {
                self.sim = Simulation::restore(&self.saved).expect("restore");
                self.since = 0;
            }
            let run = left.min(self.every - self.since);
            let sim = &mut self.sim;
            spent += cpu_timed(|| {
                pool.install(|| {
                    for _ in 0..run {
                        black_box(sim.step().expect("step"));
                    }
                });
            });
            self.since += run;
            left -= run;
        }
        spent
    }
}
