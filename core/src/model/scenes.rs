//! Standard scenes, shared by the tests, the simulator and the benchmarks.

use crate::model::camera::Camera;
use crate::model::light::{Light, Sky};
use crate::model::rgb::Rgb;
use crate::model::scene::Scene;
use crate::model::sphere::Sphere;
use crate::model::table::Table;
use crate::model::vec3::Vec3;
use fixed::types::{I16F16, U1F31};

/// The standard scene `table`, exactly as specified in the README: three
/// spheres on a 20 × 20 checkered table, seen from `(0, 2.2, −7)`.
pub const TABLE: Scene<3> = match Scene::new(
    Camera::new(
        Vec3::lit("0", "2.2", "-7"),
        Vec3::lit("0", "0.6", "0"),
        Vec3::lit("0", "1", "0"),
        I16F16::lit("40"),
    ),
    Some(Table::new(
        I16F16::ZERO,
        I16F16::lit("10"),
        Rgb::lit("0.9", "0.9", "0.9"),
        Rgb::lit("0.2", "0.2", "0.2"),
    )),
    [
        Sphere::new(
            Vec3::lit("0", "1", "0"),
            I16F16::lit("1"),
            Rgb::lit("0.85", "0.20", "0.15"),
        ),
        Sphere::new(
            Vec3::lit("1.9", "0.5", "-0.8"),
            I16F16::lit("0.5"),
            Rgb::lit("0.20", "0.45", "0.85"),
        ),
        Sphere::new(
            Vec3::lit("-1.7", "0.6", "0.9"),
            I16F16::lit("0.6"),
            Rgb::lit("0.30", "0.80", "0.30"),
        ),
    ],
    Light::new(Vec3::lit("-1", "2", "-1.5"), U1F31::lit("0.15")),
    Sky::new(
        Rgb::lit("0.30", "0.50", "0.90"),
        Rgb::lit("0.85", "0.90", "1.00"),
    ),
) {
    Ok(scene) => scene,
    Err(_) => panic!("the standard scene is valid"),
};

/// The standard scene `table` (a copy of [`TABLE`]).
///
/// ```
/// let scene = fixray::scenes::table();
/// assert_eq!(scene.spheres().len(), 3);
/// ```
pub const fn table() -> Scene<3> {
    TABLE
}
