//! examples/scenes/*.ron are the examples' scenes: each file builds the simulation the
//! example's own set-up (examples/setup/*.rs, shared with the example) builds at its defaults —
//! the same bodies, particles, springs and surfaces, obstacles and configuration — and a few
//! steps move both the same, bit for bit. The ignored test runs each to the end and compares
//! the figures the summary prints with those of the example's run.

use std::path::PathBuf;

use acme::prelude::*;
use acme::scene::{Due, Edit, EndAfter, Place, Report, ReportOutcome, Trigger};

#[path = "../examples/setup/dent.rs"]
mod dent_setup;
#[path = "../examples/setup/egg_shell.rs"]
mod egg_shell_setup;
#[path = "../examples/setup/granular.rs"]
mod granular_setup;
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

/// The lid of examples/scenes/granular.ron: squeezing for this long (s) after it is placed.
const SQUEEZE_FOR: f64 = 0.11;
/// Its speed (m/s).
const LID_SPEED: f64 = 0.05;

#[test]
fn granular_ron_is_the_example_at_its_defaults() {
    use granular_setup::{SETTLE_AT_LATEST, SETTLED_SPEED};
    let s = setup("granular");
    let ex = granular_setup::granular(false, 120, 8, 0.3).unwrap();
    assert_eq!(ex.grains, 120);
    assert_eq!(s.simulation.scene().len(), 120);
    // The settle rule, bit for bit: the example's `after` is computed from the grid's top.
    assert_eq!(s.edits.len(), 1);
    let Due::When(Trigger::Settled {
        speed,
        after,
        latest,
    }) = s.edits[0].due
    else {
        panic!("a triggered edit: {:?}", s.edits[0].due)
    };
    assert_eq!(
        (speed.to_bits(), after.to_bits(), latest.map(f64::to_bits)),
        (
            SETTLED_SPEED.to_bits(),
            ex.settle_after.to_bits(),
            Some(SETTLE_AT_LATEST.to_bits())
        ),
        "after: {:?}",
        ex.settle_after
    );
    // The lid: a half-space facing down, placed 0.2 R above the pile, moving down.
    let Edit::AddObstacle {
        name,
        obstacle,
        motion,
        place,
        ..
    } = &s.edits[0].edit
    else {
        panic!("the lid is added")
    };
    assert_eq!(name.as_deref(), Some("lid"));
    assert_eq!(
        format!("{obstacle:?}"),
        format!(
            "{:?}",
            Obstacle::HalfSpace {
                point: Vector::ZERO,
                normal: -Vector::Y
            }
        )
    );
    assert_eq!(
        format!("{motion:?}"),
        format!(
            "{:?}",
            PrescribedMotion::Velocity(Vector::new(0.0, -LID_SPEED, 0.0))
        )
    );
    assert_eq!(
        *place,
        Some(Place {
            above: true,
            axis: 1,
            gap: ex.lid_gap
        })
    );
    assert_eq!(
        s.end_after,
        Some(EndAfter {
            edit: "squeeze".into(),
            time: SQUEEZE_FOR
        })
    );
    let f = s.frames.as_ref().expect("frames");
    assert_eq!(f.options.schedule, FrameSchedule::every_time(5e-3));
    assert_same(s.simulation, ex.sim, 3);
}

/// Steps the example's set-up as examples/granular.rs does: settle until the time is past
/// `after` with the mean speed below `speed`, or until `latest`; the lid then at the top plus
/// its gap, moving down for `squeeze_for`. Returns the step the lid came at.
fn granular_run(
    ex: &mut granular_setup::Granular,
    speed: f64,
    after: f64,
    latest: f64,
    squeeze_for: f64,
) -> u64 {
    let sim = &mut ex.sim;
    while sim.time() < latest {
        sim.step().unwrap();
        if sim.time() > after && granular_setup::mean_speed(sim) < speed {
            break;
        }
    }
    let (settled_at, lid_step) = (sim.time(), sim.steps());
    let height = granular_setup::top(sim);
    sim.add_moving_obstacle(
        Obstacle::HalfSpace {
            point: Vector::new(0.0, height + ex.lid_gap, 0.0),
            normal: -Vector::Y,
        },
        PrescribedMotion::Velocity(Vector::new(0.0, -LID_SPEED, 0.0)),
    )
    .unwrap();
    loop {
        sim.step().unwrap();
        if sim.time() >= settled_at + squeeze_for {
            break;
        }
    }
    lid_step
}

/// examples/scenes/granular.ron with its settle rule and squeeze time changed (a full run is
/// release-sized).
fn granular_file(when: &str, squeeze_for: f64) -> Setup {
    let text = std::fs::read_to_string(scene_path("granular")).unwrap();
    let from = text.find("when: Settled(").unwrap();
    let to = from + text[from..].find("),\n").unwrap() + 1;
    let text = format!("{}when: {when}{}", &text[..from], &text[to..]).replace(
        "end_after: (edit: \"squeeze\", time: 0.11)",
        &format!("end_after: (edit: \"squeeze\", time: {squeeze_for:e})"),
    );
    SceneFile::from_str(&text, "granular.ron")
        .and_then(|f| f.build())
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn granular_ron_triggers_places_and_ends_as_the_example_does_and_so_does_a_resumed_run() {
    // Settled at once past 0.2 ms (the falling grains are still slower than 1 m/s), and never
    // settled (1 nm/s) but squeezed at 0.3 ms at the latest: both ways to the lid, then 0.2 ms
    // squeezed.
    for (when, speed, after, latest) in [
        (
            "Settled(speed: 1.0, after: 2e-4, latest: 1.5)",
            1.0,
            2e-4,
            1.5,
        ),
        (
            "Settled(speed: 1e-9, after: 0, latest: 3e-4)",
            1e-9,
            0.0,
            3e-4,
        ),
    ] {
        let squeeze_for = 2e-4;
        let mut ex = granular_setup::granular(false, 120, 8, 0.3).unwrap();
        let lid_step = granular_run(&mut ex, speed, after, latest, squeeze_for);
        assert!(lid_step > 10, "{when}: the lid came at step {lid_step}");
        let mut run = Run::new(granular_file(when, squeeze_for), None, false).unwrap();
        // Saved before the trigger, restored, run to the end: the same steps as the straight
        // run and the example.
        let mut resumed = None;
        let mut lid_at = None;
        while !run.is_done() {
            if run.simulation().steps() == lid_step / 2 {
                resumed = Some(Run::restore(&run.save().unwrap(), None).unwrap());
            }
            run.step().unwrap();
            if let Some(r) = resumed.as_mut() {
                r.step().unwrap();
                assert_eq!(r.pending_edits(), run.pending_edits());
            }
            if lid_at.is_none() && run.pending_edits() == 0 {
                lid_at = Some(run.simulation().steps() - 1);
            }
        }
        let resumed = resumed.expect("saved before the trigger");
        assert!(resumed.is_done(), "{when}");
        assert_eq!(lid_at, Some(lid_step), "{when}");
        assert_eq!(run.simulation().steps(), ex.sim.steps(), "{when}");
        assert_eq!(
            format!("{:?}", run.simulation().obstacles()),
            format!("{:?}", ex.sim.obstacles()),
            "{when}"
        );
        assert_eq!(state_bits(run.simulation()), state_bits(&ex.sim), "{when}");
        assert_eq!(
            state_bits(resumed.simulation()),
            state_bits(&ex.sim),
            "{when}"
        );
        assert_eq!(
            run.finish().unwrap().reports,
            [ReportOutcome::Energy(ex.sim.work())]
        );
    }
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

/// Release-sized: examples/scenes/granular.ron run to its end (about 88 000 steps, 4 minutes on
/// the 2-core machine) settles, places the lid and stops at the steps the example's loop does,
/// with the same energy account:
/// `cargo test --release -p acme --test acme scenes::granular_ron_runs -- --ignored`.
#[test]
#[ignore = "release-sized: the granular scene settles for 65 000 steps"]
fn granular_ron_runs_as_the_example_does() {
    use granular_setup::{SETTLE_AT_LATEST, SETTLED_SPEED};
    let summary = run_to_end(setup("granular"));
    let mut ex = granular_setup::granular(false, 120, 8, 0.3).unwrap();
    let after = ex.settle_after;
    granular_run(&mut ex, SETTLED_SPEED, after, SETTLE_AT_LATEST, SQUEEZE_FOR);
    assert_eq!(summary.steps, ex.sim.steps());
    assert_eq!(summary.reports, [ReportOutcome::Energy(ex.sim.work())]);
}
