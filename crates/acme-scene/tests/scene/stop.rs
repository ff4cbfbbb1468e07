//! `stop_after_contact`: the run stops a fixed time after the contact between bodies ends.

use acme_scene::{Run, SceneError, SceneFile};

use crate::scene;

/// Two discs closing at 2 m/s, 0.4 mm apart: they touch after about 0.2 ms and part again well
/// before `end`.
fn discs(rest: &str) -> String {
    scene(
        "        (name: \"a\", material: \"rubber\", shape: Circle(centre: (-0.0102, 0), radius: 0.01),\n         \
         resolution: Cells(8), velocity: (1, 0, 0)),\n        \
         (name: \"b\", material: \"rubber\", shape: Circle(centre: (0.0102, 0), radius: 0.01),\n         \
         resolution: Cells(8), velocity: (-1, 0, 0)),",
        rest,
        5e-3,
    )
}

fn run(text: &str) -> Result<Run, SceneError> {
    Run::new(SceneFile::from_str(text, "stop.ron")?.build()?, None, false)
}

const DELAY: f64 = 1e-4;

#[test]
fn the_run_stops_at_the_first_step_past_the_delay_after_the_contact_ends() -> Result<(), SceneError>
{
    let mut stopping = run(&discs(&format!("    stop_after_contact: {DELAY:e},")))?;
    let mut straight = run(&discs(""))?;
    // The straight run goes to `end`; the contact's end is read off its step reports.
    let (mut touched, mut ended) = (false, None);
    while !stopping.is_done() {
        let (a, b) = (stopping.step()?, straight.step()?);
        assert_eq!(a.time.to_bits(), b.time.to_bits());
        if b.contact_force > 0.0 {
            (touched, ended) = (true, None);
        } else if touched && ended.is_none() {
            ended = Some(b.time);
        }
        let past = ended.is_some_and(|t| b.time > t + DELAY);
        assert_eq!(stopping.is_done(), past, "t = {}", b.time);
        // The end the run now knows (a progress bar's ETA): `end` until the contact ends.
        let known = ended.map_or(5e-3, |t| t + DELAY);
        assert_eq!(stopping.expected_end().to_bits(), known.to_bits());
        assert_eq!(straight.expected_end(), 5e-3);
    }
    let ended = ended.expect("the discs touched and parted");
    let time = stopping.simulation().time();
    assert!(time > ended + DELAY && time < 5e-3, "{time} after {ended}");
    assert!(!straight.is_done());
    Ok(())
}

#[test]
fn a_resumed_run_stops_where_the_straight_run_stops() -> Result<(), SceneError> {
    let text = discs(&format!("    stop_after_contact: {DELAY:e},"));
    let (mut straight, mut first) = (run(&text)?, run(&text)?);
    // Save once the contact has ended, before the delay has passed.
    let mut touched = false;
    loop {
        let report = first.step()?;
        straight.step()?;
        touched |= report.contact_force > 0.0;
        if touched && report.contact_force == 0.0 {
            break;
        }
    }
    let mut resumed = Run::restore(&first.save()?, None)?;
    while !straight.is_done() {
        straight.step()?;
        assert!(!resumed.is_done());
        resumed.step()?;
    }
    assert!(resumed.is_done());
    assert_eq!(resumed.simulation().steps(), straight.simulation().steps());
    Ok(())
}

#[test]
fn a_negative_or_unbounded_delay_is_refused_naming_the_field() {
    for bad in ["-1e-4", "inf"] {
        let text = discs(&format!("    stop_after_contact: {bad},"));
        let file = SceneFile::from_str(&text, "stop.ron").unwrap_or_else(|e| panic!("{e}"));
        match file.build() {
            Err(e @ SceneError::Invalid { .. }) => {
                let message = e.to_string();
                assert!(message.contains("stop_after_contact"), "{message}");
                assert!(message.contains("not negative"), "{message}");
            }
            Err(e) => panic!("expected SceneError::Invalid, got {e}"),
            Ok(_) => panic!("{bad} was accepted"),
        }
    }
}
