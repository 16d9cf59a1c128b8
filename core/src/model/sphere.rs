//! A sphere of the scene: where it is, how large, its colour and its
//! material. (How a ray meets it is [`crate::sphere`].)

use crate::model::material::Material;
use crate::model::rgb::Rgb;
use crate::model::vec3::Vec3;
use fixed::types::I16F16;

/// A sphere: centre and radius in scene units, and its albedo.
///
/// ```
/// # use fixray::{Rgb, Sphere, Vec3, I16F16};
/// const BALL: Sphere = Sphere::new(
///     Vec3::lit("0", "1", "0"),
///     I16F16::lit("1"),
///     Rgb::lit("0.85", "0.20", "0.15"),
/// );
/// assert_eq!(BALL.radius, 1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sphere {
    /// The centre.
    pub centre: Vec3,
    /// The radius, > 0.
    pub radius: I16F16,
    /// The diffuse albedo.
    pub albedo: Rgb,
    /// Its highlight and mirror ([`Material::PLAIN`]: none).
    pub material: Material,
}

impl Sphere {
    /// A plain sphere from its centre, radius and albedo.
    pub const fn new(centre: Vec3, radius: I16F16, albedo: Rgb) -> Self {
        Self {
            centre,
            radius,
            albedo,
            material: Material::PLAIN,
        }
    }

    /// The same sphere with `material`.
    pub const fn with_material(self, material: Material) -> Self {
        Self { material, ..self }
    }
}
