//! A body's resolution from an accuracy target (issue 13 item 1, issue 10): the scene picks
//! the cells per radius that `ErrorModel::resolution_for` gives for the impact the file sets
//! up, and refuses a target it cannot size, naming the field.

use acme_scene::{SceneError, SceneFile};
use acme_sim::analysis::accuracy::{AccuracyTarget, ErrorModel, ImpactQuantity};
use acme_sim::analysis::{ElasticSphere, HertzReference};

/// Two rubber spheres (R = 5 cm) 0.11 m apart closing at `speed`; the left one's resolution
/// is `left`, the right one's 20 cells across; `right_shape` replaces the right sphere.
fn scene(left: &str, speed: f64, right_shape: &str) -> String {
    format!(
        r#"Scene(
    dim: 3,
    materials: [(name: "rubber", density: 1100, young_modulus: 10e6)],
    bodies: [
        (material: "rubber", shape: Sphere(centre: (-0.055, 0, 0), radius: 0.05),
         resolution: {left}, velocity: ({}, 0, 0)),
        (material: "rubber", shape: {right_shape}, resolution: Cells(20), velocity: ({}, 0, 0)),
    ],
    end: 1e-3,
)"#,
        0.5 * speed,
        -0.5 * speed
    )
}

const SPHERE: &str = "Sphere(centre: (0.055, 0, 0), radius: 0.05)";

#[test]
fn an_accuracy_target_gives_the_error_models_resolution() {
    let rubber = ElasticSphere {
        radius: 0.05,
        young_modulus: 10e6,
        poisson: 0.25,
        density: 1100.0,
    };
    for (speed, tolerance) in [(1.0, 0.2), (0.3, 0.1)] {
        let text = scene(
            &format!("Accuracy(quantity: ContactDuration, tolerance: {tolerance})"),
            speed,
            SPHERE,
        );
        let setup = SceneFile::from_str(&text, "accuracy.ron")
            .and_then(|f| f.build())
            .unwrap_or_else(|e| panic!("{e}"));
        let hertz = HertzReference::identical_spheres(&rubber, speed).unwrap();
        let target = AccuracyTarget::new(ImpactQuantity::ContactDuration, tolerance).unwrap();
        let choice = ErrorModel::measured()
            .resolution_for(&target, &hertz, 0.05)
            .unwrap();
        let left = setup
            .simulation
            .scene()
            .iter()
            .map(|(_, b)| b.cell_size)
            .next()
            .unwrap();
        // The setup says what it chose, for the one body with a target.
        assert_eq!(setup.accuracy.len(), 1);
        assert_eq!(
            setup.accuracy[0].1.cells_per_radius,
            choice.cells_per_radius
        );
        assert!(setup.accuracy[0].1.expected_error <= tolerance);
        // `Cells(2n)` across the sphere's diameter: a cell of R / n.
        let expected = 0.05 / choice.cells_per_radius as f64;
        assert!(
            ((left - expected) / expected).abs() < 1e-12,
            "{speed} m/s within {tolerance}: cell {left} against {expected} ({choice})"
        );
    }
}

fn invalid_reason(text: &str) -> (String, String) {
    match SceneFile::from_str(text, "accuracy.ron").and_then(|f| f.build()) {
        Err(SceneError::Invalid { path, reason, .. }) => (path, reason),
        Err(e) => panic!("expected an Invalid error, got {e}"),
        Ok(_) => panic!("expected an error"),
    }
}

#[test]
fn targets_that_cannot_be_sized_are_refused_naming_the_field() {
    let target = "Accuracy(quantity: PeakForce, tolerance: 0.1)";
    // The partner is not a sphere, so nothing approaching can be sized.
    let cube = "Cube(centre: (0.055, 0, 0), half_extent: 0.05)";
    let (path, reason) = invalid_reason(&scene(target, 1.0, cube));
    assert_eq!(path, "bodies[0].resolution");
    assert!(reason.contains("no sphere approaches"), "{reason}");
    // The spheres move apart.
    let (path, reason) = invalid_reason(&scene(target, -1.0, SPHERE));
    assert_eq!(path, "bodies[0].resolution");
    assert!(reason.contains("no sphere approaches"), "{reason}");
    // The target on a body that is not a sphere.
    let text = scene("Cells(20)", 1.0, cube).replace(
        "resolution: Cells(20), velocity: (-0.5",
        &format!("resolution: {target}, velocity: (-0.5"),
    );
    let (path, reason) = invalid_reason(&text);
    assert_eq!(path, "bodies[1].resolution");
    assert!(reason.contains("one sphere shell"), "{reason}");
    // A tolerance outside (0, 1) is the error model's refusal, naming the field.
    let text = scene("Accuracy(quantity: Approach, tolerance: 1.5)", 1.0, SPHERE);
    match SceneFile::from_str(&text, "accuracy.ron").and_then(|f| f.build()) {
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.contains("bodies[0].resolution") && msg.contains("tolerance"),
                "{msg}"
            );
        }
        Ok(_) => panic!("a tolerance of 1.5 was accepted"),
    }
}
