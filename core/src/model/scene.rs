//! The validated scene, and the ranges it is validated against.
//!
//! # Range analysis
//!
//! Scene input is `I16F16` (`DELTA = 2⁻¹⁶`, ±32768) for geometry and
//! `U1F31` for colours. Tracing works in `I32F32` (`DELTA = 2⁻³²`, ±2³¹)
//! with `I64F64` (±2⁶³) for products that must keep every bit. Validation
//! bounds the inputs so that no intermediate can overflow:
//!
//! | quantity | bound | why it fits |
//! |---|---|---|
//! | any coordinate | ±[`COORD_MAX`] = 1024 | input |
//! | radius | [2⁻¹⁶, 1024] | input |
//! | `oc = eye − centre` | ≤ 2048·√3 < 3548 | difference of two points |
//! | `C = |oc|² − r²` | < 1.3·10⁷ < 2³¹ | `I32F32`, exact (Q16 squares are Q32) |
//! | `|D|` | ≤ √(1 + h²(a² + 1)) < 60 | `h ≤ tan 75°`, aspect `a ≤ 16` |
//! | `A = D·D` | < 3600 | `I32F32` |
//! | `B = D·oc` | < 2.2·10⁵ | `I32F32` |
//! | `B²`, `A·C` | < 4.7·10¹⁰ | `I64F64` |
//! | `t` of any hit | < 4600 ≤ [`T_MAX`](crate::T_MAX) = 8192 | `|t·D| ≤ |oc| + r` and `|D| ≥ 1` |
//! | hit point `eye + t·D` | < 8192·60 < 2³¹ | `I32F32` |
//!
//! `|D| ≥ 1` holds because `D = f + x·r + y·u` with an orthonormal basis.
//! The table is inside ±1024 too, so a table hit also has `t < 4600`; a
//! ray nearly parallel to it, whose `t` would be larger, is turned away by
//! [`plane::intersect`](crate::plane::intersect) before it divides.

use crate::model::camera::check_point;
use crate::model::camera::Camera;
use crate::model::error::{Field, SceneError};
use crate::model::light::{Light, Sky};
use crate::model::material::Part;
use crate::model::sphere::Sphere;
use crate::model::table::Table;
use crate::{COORD_MAX, RADIUS_MAX, RADIUS_MIN};
use fixed::types::U1F31;

/// A scene that fixray can trace: a camera, an optional table, `N`
/// spheres, a light and a sky, checked against the ranges in
/// [the range analysis](self).
///
/// Its fields are private, so a `Scene` is always a validated one. It can
/// be built in a `const`:
///
/// ```
/// # use fixray::*;
/// const SCENE: Scene<1> = match Scene::new(
///     Camera::new(Vec3::lit("0", "0", "-5"), Vec3::lit("0", "0", "0"), Vec3::lit("0", "1", "0"), I16F16::lit("40")),
///     None,
///     [Sphere::new(Vec3::lit("0", "0", "0"), I16F16::lit("1"), Rgb::lit("1", "1", "1"))],
///     Light::new(Vec3::lit("0", "1", "-1"), U1F31::lit("0.1")),
///     Sky::new(Rgb::lit("0", "0", "0.5"), Rgb::lit("0", "0", "0.2")),
/// ) {
///     Ok(scene) => scene,
///     Err(_) => panic!("invalid scene"),
/// };
/// assert_eq!(SCENE.spheres().len(), 1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Scene<const N: usize> {
    camera: Camera,
    table: Option<Table>,
    spheres: [Sphere; N],
    light: Light,
    sky: Sky,
}

impl<const N: usize> Scene<N> {
    /// Validates the parts and builds the scene, or names the first field
    /// out of range.
    pub const fn new(
        camera: Camera,
        table: Option<Table>,
        spheres: [Sphere; N],
        light: Light,
        sky: Sky,
    ) -> Result<Self, SceneError> {
        if let Err(e) = camera.validate() {
            return Err(e);
        }
        if let Some(table) = &table {
            let max = COORD_MAX.to_bits();
            let height = table.height.to_bits();
            if height < -max || height > max {
                return Err(SceneError::OutOfRange {
                    field: Field::TableHeight,
                    limit: "|height| ≤ 1024",
                });
            }
            let half = table.half_extent.to_bits();
            if half <= 0 || half > max {
                return Err(SceneError::OutOfRange {
                    field: Field::TableHalfExtent,
                    limit: "0 < half_extent ≤ 1024",
                });
            }
            if !table.even.is_unit() || !table.odd.is_unit() {
                return Err(SceneError::OutOfRange {
                    field: Field::TableAlbedo,
                    limit: "each channel ≤ 1",
                });
            }
            if let Err(part) = table.material.check() {
                return Err(match part {
                    Part::Specular(limit) => SceneError::OutOfRange {
                        field: Field::TableSpecular,
                        limit,
                    },
                    Part::Shininess(limit) => SceneError::OutOfRange {
                        field: Field::TableShininess,
                        limit,
                    },
                    Part::Mirror(limit) => SceneError::OutOfRange {
                        field: Field::TableMirror,
                        limit,
                    },
                });
            }
        }
        let mut i = 0;
        while i < N {
            let sphere = &spheres[i];
            if let Err(SceneError::OutOfRange { limit, .. }) =
                check_point(&sphere.centre, Field::SphereCentre(i))
            {
                return Err(SceneError::OutOfRange {
                    field: Field::SphereCentre(i),
                    limit,
                });
            }
            let radius = sphere.radius.to_bits();
            if radius < RADIUS_MIN.to_bits() || radius > RADIUS_MAX.to_bits() {
                return Err(SceneError::OutOfRange {
                    field: Field::SphereRadius(i),
                    limit: "2⁻¹⁶ ≤ radius ≤ 1024",
                });
            }
            if !sphere.albedo.is_unit() {
                return Err(SceneError::OutOfRange {
                    field: Field::SphereAlbedo(i),
                    limit: "each channel ≤ 1",
                });
            }
            if let Err(part) = sphere.material.check() {
                return Err(match part {
                    Part::Specular(limit) => SceneError::OutOfRange {
                        field: Field::SphereSpecular(i),
                        limit,
                    },
                    Part::Shininess(limit) => SceneError::OutOfRange {
                        field: Field::SphereShininess(i),
                        limit,
                    },
                    Part::Mirror(limit) => SceneError::OutOfRange {
                        field: Field::SphereMirror(i),
                        limit,
                    },
                });
            }
            i += 1;
        }
        if let Err(e) = check_point(&light.toward, Field::LightToward) {
            return Err(e);
        }
        let [lx, ly, lz] = light.toward.bits();
        if lx == 0 && ly == 0 && lz == 0 {
            return Err(SceneError::Degenerate {
                field: Field::LightToward,
                why: "the light direction is zero",
            });
        }
        if light.ambient.to_bits() > U1F31::ONE.to_bits() {
            return Err(SceneError::OutOfRange {
                field: Field::LightAmbient,
                limit: "ambient ≤ 1",
            });
        }
        if !sky.zenith.is_unit() || !sky.horizon.is_unit() {
            return Err(SceneError::OutOfRange {
                field: Field::Sky,
                limit: "each channel ≤ 1",
            });
        }
        Ok(Self {
            camera,
            table,
            spheres,
            light,
            sky,
        })
    }

    /// The same scene seen through another camera, if that camera is
    /// valid (for animation: the simulator orbits the eye).
    pub const fn with_camera(&self, camera: Camera) -> Result<Self, SceneError> {
        if let Err(e) = camera.validate() {
            return Err(e);
        }
        let mut scene = *self;
        scene.camera = camera;
        Ok(scene)
    }

    /// The camera.
    pub const fn camera(&self) -> &Camera {
        &self.camera
    }

    /// The table, if any.
    pub const fn table(&self) -> Option<&Table> {
        self.table.as_ref()
    }

    /// The spheres.
    pub const fn spheres(&self) -> &[Sphere; N] {
        &self.spheres
    }

    /// The light.
    pub const fn light(&self) -> &Light {
        &self.light
    }

    /// The sky.
    pub const fn sky(&self) -> &Sky {
        &self.sky
    }

    /// Whether every surface's material is plain (no highlight, no mirror).
    pub fn is_plain(&self) -> bool {
        self.spheres.iter().all(|sphere| sphere.material.is_plain())
            && self.table.is_none_or(|table| table.material.is_plain())
    }
}

#[cfg(test)]
mod material_tests {
    use super::Scene;
    use crate::model::camera::Camera;
    use crate::model::error::{Field, SceneError};
    use crate::model::light::{Light, Sky};
    use crate::model::material::Material;
    use crate::model::rgb::Rgb;
    use crate::model::sphere::Sphere;
    use crate::model::vec3::Vec3;
    use fixed::types::{I16F16, U1F31};

    /// A unit sphere with `material`, seen from 5 units.
    fn with(material: Material) -> Result<Scene<1>, SceneError> {
        let grey = Rgb::lit("0.5", "0.5", "0.5");
        Scene::new(
            Camera::new(
                Vec3::lit("0", "0", "-5"),
                Vec3::lit("0", "0", "0"),
                Vec3::lit("0", "1", "0"),
                I16F16::lit("40"),
            ),
            None,
            [Sphere::new(Vec3::lit("0", "0", "0"), I16F16::ONE, grey).with_material(material)],
            Light::new(Vec3::lit("0", "1", "-1"), U1F31::lit("0.1")),
            Sky::new(grey, grey),
        )
    }

    /// A highlight or a mirror is accepted with feature `materials`, and
    /// refused, naming the field, without it (`cargo test -p fixray`
    /// alone builds the core without it; the workspace's tests with it).
    #[test]
    fn a_material_needs_the_feature() {
        let half = U1F31::lit("0.5");
        for (material, field) in [
            (
                Material::new(half, 8, U1F31::ZERO),
                Field::SphereSpecular(0),
            ),
            (Material::new(U1F31::ZERO, 8, half), Field::SphereMirror(0)),
        ] {
            let made = with(material);
            if cfg!(feature = "materials") {
                assert!(made.is_ok());
            } else {
                assert_eq!(made.map(|_| ()).map_err(|e| e.field()), Err(field));
            }
        }
        // Plain, and out of range, whatever the features.
        assert!(with(Material::new(U1F31::ZERO, 200, U1F31::ZERO)).is_ok());
        let zero_p = with(Material::new(half, 0, U1F31::ZERO)).map(|_| ());
        assert_eq!(
            zero_p.map_err(|e| e.field()),
            Err(Field::SphereShininess(0))
        );
    }
}
