//! The fuzz targets under proptest: a few hundred byte strings per target in `cargo test`,
//! each run under the harness's memory budget. A panic fails the test (and proptest shrinks
//! the bytes); aborts and hangs are the driver's to catch (`acme-fuzz run`, see
//! docs/reliability.md).

use acme_fuzz::{FUZZ_BUDGET_BYTES, Source, TARGETS};
use acme_shape::MemoryBudget;
use proptest::prelude::*;

fn run(name: &str, bytes: &[u8]) {
    let (_, target) = TARGETS
        .iter()
        .find(|(n, _)| *n == name)
        .expect("a target of that name");
    MemoryBudget::from_bytes(FUZZ_BUDGET_BYTES).scoped(|| {
        let _ = target(&mut Source::from_bytes(bytes));
    });
}

fn bytes() -> impl Strategy<Value = Vec<u8>> {
    prop::collection::vec(any::<u8>(), 0..768)
}

macro_rules! targets {
    ($($name:ident: $cases:expr),* $(,)?) => {
        $(
            proptest! {
                #![proptest_config(ProptestConfig::with_cases($cases))]
                #[test]
                fn $name(b in bytes()) {
                    run(stringify!($name), &b);
                }
            }
        )*
    };
}

targets! {
    circle: 300,
    sphere: 300,
    polygon: 300,
    mesh: 300,
    nurbs_curve: 300,
    nurbs_surface: 200,
    solid: 200,
    material: 300,
    body_grid: 300,
    body_builder: 200,
    scene_file: 100,
    simulation: 100,
}

/// Every target is tested above.
#[test]
fn every_target_is_covered() {
    let covered = [
        "circle",
        "sphere",
        "polygon",
        "mesh",
        "nurbs_curve",
        "nurbs_surface",
        "solid",
        "material",
        "body_grid",
        "body_builder",
        "scene_file",
        "simulation",
    ];
    for (name, _) in TARGETS {
        assert!(covered.contains(&name), "{name} has no property test");
    }
}

/// The driver's inputs are reproducible: the same seed gives the same outcome.
#[test]
fn seeded_inputs_replay_to_the_same_outcome() {
    for (t, (_, target)) in TARGETS.iter().enumerate() {
        for i in 0..20 {
            let seed = acme_fuzz::input_seed(7, t, i);
            let budget = MemoryBudget::from_bytes(FUZZ_BUDGET_BYTES);
            let a = budget.scoped(|| target(&mut Source::from_seed(seed)));
            let b = budget.scoped(|| target(&mut Source::from_seed(seed)));
            assert_eq!(a, b);
        }
    }
}

/// The inputs the 10⁶-input runs found panicking (seed 2026; docs/reliability.md), replayed:
/// each must now end in an outcome, not a panic. nurbs_curve's four and body_builder's two
/// were one class: a knot domain too narrow for its knots' magnitude, rounded to nothing when
/// the curve was reversed (now `BadKnots`, acme-shape's regression test
/// `a_domain_too_narrow_for_its_knots_is_refused_not_reversed_to_nothing`).
#[test]
fn the_crashes_the_long_runs_found_stay_fixed() {
    for (name, index) in [
        ("nurbs_curve", 111_159),
        ("nurbs_curve", 128_293),
        ("nurbs_curve", 326_899),
        ("nurbs_curve", 590_800),
        ("body_builder", 283_210),
        ("body_builder", 884_533),
    ] {
        let (number, (_, target)) = TARGETS
            .iter()
            .enumerate()
            .find(|(_, (n, _))| *n == name)
            .expect("a target of that name");
        MemoryBudget::from_bytes(FUZZ_BUDGET_BYTES).scoped(|| {
            let _ = target(&mut Source::from_seed(acme_fuzz::input_seed(
                2026, number, index,
            )));
        });
    }
}
