//! examples/scenes/*.ron are the examples' scenes: each file builds the simulation the
//! example's own set-up (examples/setup/*.rs, shared with the example) builds at its defaults —
//! the same bodies, particles, springs and surfaces, obstacles and configuration — and a few
//! steps move both the same, bit for bit. The ignored test runs each to the end and compares
//! the figures the summary prints with those of the example's run.

use std::path::PathBuf;

use acme::prelude::*;
use acme::scene::{Report, ReportOutcome};

#[path = "../examples/setup/dent.rs"]
mod dent_setup;
#[path = "../examples/setup/egg_shell.rs"]
mod egg_shell_setup;
#[path = "../examples/setup/shatter.rs"]
mod shatter_setup;
#[path = "../examples/setup/two_circles.rs"]
mod two_circles_setup;
#[path = "../examples/setup/two_spheres.rs"]
mod two_spheres_setup;

fn scene_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/scenes")
        .join(format!("{name}.ron"))
}

fn setup(name: &str) -> Setup {
    let file = SceneFile::from_path(scene_path(name)).unwrap_or_else(|e| panic!("{e}"));
    file.build().unwrap_or_else(|e| panic!("{e}"))
}

/// Every particle's position and velocity, as bits, body by body.
fn state_bits(sim: &Simulation) -> Vec<Vec<[u64; 6]>> {
    sim.scene()
        .iter()
        .map(|(_, b)| {
            (0..b.particle_count())
                .map(|i| {
                    let (x, v) = (b.particles.position[i], b.particles.velocity[i]);
                    [x.x, x.y, x.z, v.x, v.y, v.z].map(f64::to_bits)
                })
                .collect()
        })
        .collect()
}

/// The two simulations are the same now and after `steps` steps of each.
fn assert_same(mut from_file: Simulation, mut example: Simulation, steps: usize) {
    assert_eq!(from_file.config(), example.config());
    assert_eq!(from_file.scene(), example.scene());
    assert_eq!(
        format!("{:?}", from_file.obstacles()),
        format!("{:?}", example.obstacles())
    );
    for _ in 0..steps {
        let (a, b) = (from_file.step().unwrap(), example.step().unwrap());
        assert_eq!(a.dt.to_bits(), b.dt.to_bits());
    }
    assert_eq!(state_bits(&from_file), state_bits(&example));
}

fn frames_evenly(s: &Setup, frames: u64) {
    let f = s.frames.as_ref().expect("the scene writes frames");
    assert_eq!(
        f.options.schedule,
        FrameSchedule::evenly(s.end_time, frames)
    );
}

#[test]
fn two_spheres_ron_is_the_example_at_its_defaults() {
    let s = setup("two_spheres");
    let ex = two_spheres_setup::two_spheres(20, true, Mode::Modern, 1.0, None).unwrap();
    assert_eq!(s.end_time.to_bits(), ex.end.to_bits());
    frames_evenly(&s, 41);
    let [left, right] = ex.handles;
    assert_eq!(ex.cells, 41);
    assert_eq!(
        s.reports[0],
        Report::Impact {
            a: left,
            b: right,
            gap: ex.gap,
            hertz: ex.hertz,
        }
    );
    assert_same(s.simulation, ex.sim, 2);
}

#[test]
fn two_circles_rons_are_the_examples_two_runs_at_its_defaults() {
    let mut springs = Vec::new();
    for (name, stencil) in [
        ("two_circles", Stencil::FaceDiagonal),
        ("two_circles_4stencil", Stencil::Axis),
    ] {
        let s = setup(name);
        let ex = two_circles_setup::two_circles(61, 1.0, stencil).unwrap();
        assert_eq!(s.end_time.to_bits(), ex.end.to_bits(), "{name}");
        assert_eq!(
            s.stop_after_contact.map(f64::to_bits),
            Some(ex.after_contact.to_bits()),
            "{name}"
        );
        frames_evenly(&s, 41);
        // Half a cell apart.
        for h in ex.handles {
            let body = s.simulation.scene().get(h).unwrap();
            assert!((ex.gap - 0.5 * body.cell_size).abs() < 1e-15, "{name}");
        }
        springs.push(
            s.simulation
                .scene()
                .iter()
                .map(|(_, b)| b.spring_count())
                .sum::<usize>(),
        );
        assert_same(s.simulation, ex.sim, 3);
    }
    // The 4-stencil has the axis springs only: about half the 4 + 4's.
    assert!(springs[1] < springs[0] * 6 / 10, "{springs:?}");
}

#[test]
fn egg_shell_ron_is_the_example_at_its_defaults() {
    let s = setup("egg_shell");
    let ex = egg_shell_setup::egg_shell(24, 1.0).unwrap();
    assert_eq!(s.end_time, 1.5e-3);
    frames_evenly(&s, 31);
    let egg = s.simulation.scene().get(ex.egg).unwrap();
    assert_eq!(egg.material, ex.material);
    assert!((egg.momentum().z / egg.total_mass() + ex.speed).abs() < 1e-12 * ex.speed);
    assert_eq!(
        s.reports[2],
        Report::Pieces {
            excluding: vec![ex.slab],
            largest: 8
        }
    );
    assert_same(s.simulation, ex.sim, 5);
}

#[test]
fn dent_ron_is_the_example_at_its_defaults() {
    let s = setup("dent");
    let ex = dent_setup::dent(36, 4.0).unwrap();
    assert_eq!(s.end_time, 3e-3);
    frames_evenly(&s, 31);
    let plate = s.simulation.scene().get(ex.plate).unwrap();
    assert_eq!(plate.cell_size, ex.cell);
    assert!(s.simulation.scene().contains(ex.ball));
    assert_same(s.simulation, ex.sim, 5);
}

#[test]
fn shatter_ron_is_the_example_at_its_defaults() {
    let s = setup("shatter");
    let ex = shatter_setup::shatter(40, 15.0, 2.0).unwrap();
    assert_eq!(s.end_time, 2.5e-3);
    frames_evenly(&s, 31);
    let plate = s.simulation.scene().get(ex.plate).unwrap();
    assert_eq!((plate.material.clone(), ex.thick), (ex.glass, 0.0075));
    assert_eq!(
        s.reports[2],
        Report::Pieces {
            excluding: vec![ex.ball],
            largest: 8
        }
    );
    assert_same(s.simulation, ex.sim, 5);
}

/// Runs `setup` to its end without frames; returns the summary.
fn run_to_end(setup: Setup) -> RunSummary {
    let mut run = Run::new(setup, None, false).unwrap();
    while !run.is_done() {
        run.step().unwrap();
    }
    run.finish().unwrap()
}

/// Steps `sim` as the examples do (while the time is below `end`), tallying the events.
fn example_run(sim: &mut Simulation, end: f64) -> Tally {
    let mut tally = Tally::default();
    while sim.time() < end {
        let rep = sim.step().unwrap();
        tally.record(rep.time, &sim.drain_events());
    }
    tally
}

/// Steps `sim` as the two_circles example does: until `end`, or more than `after_contact`
/// after the contact between the discs ends.
fn two_circles_run(sim: &mut Simulation, end: f64, after_contact: f64) {
    let (mut touched, mut ended) = (false, None);
    while sim.time() < end {
        let rep = sim.step().unwrap();
        if rep.contact_force > 0.0 {
            (touched, ended) = (true, None);
        } else if touched && ended.is_none() {
            ended = Some(rep.time);
        }
        if ended.is_some_and(|t| rep.time > t + after_contact) {
            break;
        }
    }
}

/// Release-sized: each scene file run to its end prints the example's figures (the impact
/// table, the energy account, the events, the pieces). About 10 minutes in release:
/// `cargo test --release -p acme --test acme scenes:: -- --ignored`.
#[test]
#[ignore = "release-sized: runs six example scenes to their end"]
fn scene_files_print_the_examples_figures() {
    // two_circles, both runs: stopped at the same step after the contact, the energy account.
    for (name, stencil) in [
        ("two_circles", Stencil::FaceDiagonal),
        ("two_circles_4stencil", Stencil::Axis),
    ] {
        let summary = run_to_end(setup(name));
        let mut ex = two_circles_setup::two_circles(61, 1.0, stencil).unwrap();
        two_circles_run(&mut ex.sim, ex.end, ex.after_contact);
        // The 4 + 4 discs part early and the run stops after them; the 4-stencil's contact lasts
        // almost to the end.
        if stencil == Stencil::FaceDiagonal {
            assert!(
                ex.sim.time() < ex.end,
                "{name}: the run stops after the contact"
            );
        }
        assert_eq!(summary.steps, ex.sim.steps(), "{name}");
        assert_eq!(
            summary.reports,
            [ReportOutcome::Energy(ex.sim.work())],
            "{name}"
        );
    }

    // two_spheres: the impact beside Hertz and the energy account.
    let summary = run_to_end(setup("two_spheres"));
    let mut ex = two_spheres_setup::two_spheres(20, true, Mode::Modern, 1.0, None).unwrap();
    let mut meter = ImpactMeter::new(&ex.sim, ex.handles[0], ex.handles[1], ex.gap).unwrap();
    while ex.sim.time() < ex.end {
        let report = ex.sim.step().unwrap();
        meter.observe(&ex.sim, &report).unwrap();
    }
    let impact = meter.finish(&ex.sim).unwrap();
    let text = summary.to_string();
    assert!(
        text.contains(&impact.table(&ex.hertz).to_string()),
        "{text}"
    );
    assert!(
        text.contains(&ex.sim.work().to_string().replace('\n', "\n  ")),
        "{text}"
    );
    assert_eq!(summary.steps, ex.sim.steps());

    // egg_shell, dent, shatter: the energy account, the events and the pieces.
    let egg = egg_shell_setup::egg_shell(24, 1.0).unwrap();
    let dent = dent_setup::dent(36, 4.0).unwrap();
    let shatter = shatter_setup::shatter(40, 15.0, 2.0).unwrap();
    for (name, mut sim, end, skip) in [
        ("egg_shell", egg.sim, 1.5e-3, vec![egg.slab]),
        ("dent", dent.sim, 3e-3, vec![]),
        ("shatter", shatter.sim, 2.5e-3, vec![shatter.ball]),
    ] {
        let summary = run_to_end(setup(name));
        let tally = example_run(&mut sim, end);
        assert_eq!(summary.steps, sim.steps(), "{name}");
        for r in &summary.reports {
            match r {
                ReportOutcome::Energy(work) => assert_eq!(*work, sim.work(), "{name}"),
                ReportOutcome::Events(t) => assert_eq!(*t, tally, "{name}"),
                ReportOutcome::Pieces { pieces: p, .. } => {
                    assert_eq!(*p, pieces(&sim, &skip), "{name}");
                }
                ReportOutcome::Impact { .. } => unreachable!("{name} has no impact report"),
            }
        }
    }
}
