//! Any `fixray::Scene` as a [`RefScene`], so that hard cases built for the
//! core can be traced by the reference too.
//!
//! Only values cross: every `I16F16` and `U1F31` converts to `f64`
//! exactly, and the light direction is normalised here in f64. No tracing
//! code is shared.

use crate::reference::{RefCamera, RefMaterial, RefScene, RefSky, RefSphere, RefTable};
use crate::Vec3;
use fixray::{Material, Rgb, Scene};

fn vec3(v: fixray::Vec3) -> Vec3 {
    Vec3::new(v.x.to_num(), v.y.to_num(), v.z.to_num())
}

fn material(m: Material) -> RefMaterial {
    RefMaterial {
        specular: m.specular.to_num(),
        shininess: i32::from(m.shininess),
        mirror: m.mirror.to_num(),
    }
}

fn rgb(c: Rgb) -> Vec3 {
    Vec3::new(c.r.to_num(), c.g.to_num(), c.b.to_num())
}

/// The reference's copy of `scene`.
pub fn ref_scene<const N: usize>(scene: &Scene<N>) -> RefScene {
    let camera = scene.camera();
    RefScene {
        camera: RefCamera {
            eye: vec3(camera.eye),
            target: vec3(camera.target),
            up: vec3(camera.up),
            fov_y_deg: camera.fov_deg.to_num(),
        },
        table: scene.table().map(|table| RefTable {
            height: table.height.to_num(),
            half_size_x: table.half_extent.to_num(),
            half_size_z: table.half_extent.to_num(),
            even_albedo: rgb(table.even),
            odd_albedo: rgb(table.odd),
            material: material(table.material),
        }),
        spheres: scene
            .spheres()
            .iter()
            .map(|sphere| RefSphere {
                centre: vec3(sphere.centre),
                radius: sphere.radius.to_num(),
                albedo: rgb(sphere.albedo),
                material: material(sphere.material),
            })
            .collect(),
        to_light: vec3(scene.light().toward).normalized(),
        ambient: scene.light().ambient.to_num(),
        sky: RefSky {
            zenith: rgb(scene.sky().zenith),
            horizon: rgb(scene.sky().horizon),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The converted standard scene is the reference's own `table()`, up to
    /// the `I16F16`/`U1F31` rounding of the decimal inputs (≤ 2⁻¹⁷).
    #[test]
    fn standard_scene_converts_to_the_reference_table() {
        let converted = ref_scene(&fixray::scenes::table());
        let spec = RefScene::table();
        let close = |a: Vec3, b: Vec3| (a - b).dot(a - b).sqrt() <= 2f64.powi(-16);
        assert!(close(converted.camera.eye, spec.camera.eye));
        assert_eq!(converted.camera.fov_y_deg, spec.camera.fov_y_deg);
        for (got, want) in converted.spheres.iter().zip(&spec.spheres) {
            assert!(close(got.centre, want.centre) && close(got.albedo, want.albedo));
            assert!((got.radius - want.radius).abs() <= 2f64.powi(-17));
        }
        assert!(close(converted.to_light, spec.to_light));
        assert_eq!(converted.table.unwrap().half_size_x, 10.0);
    }
}
