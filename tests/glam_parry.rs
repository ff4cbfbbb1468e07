//! The workspace's `glam::Vec3` is parry3d's vector type (issue 2): glam must stay on the line
//! that parry3d re-exports through glamx, or cargo builds two glam crates and this stops
//! compiling.

use parry3d::math::Pose;
use parry3d::query::PointQuery;
use parry3d::shape::Ball;

#[test]
fn glam_vec3_passes_to_parry_without_conversion() {
    let ball = Ball::new(1.0);
    // A plain glam::Vec3, handed to parry as it is.
    let point: glam::Vec3 = glam::Vec3::new(3.0, 0.0, 0.0);
    let distance = ball.distance_to_point(&Pose::IDENTITY, point, true);
    // Analytic: |p| − r = 3 − 1.
    assert!((distance - 2.0).abs() < 1e-6, "distance {distance}");
    // And parry's vector is glam's, so a parry result is a glam value.
    let projected: glam::Vec3 = ball.project_local_point(point, true).point;
    assert!((projected - glam::Vec3::X).length() < 1e-6);
}
