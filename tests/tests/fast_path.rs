//! The default renderer against the exact one over random scenes:
//! wherever the exact renderer holds the accuracy bar against the f64
//! reference, the default renderer must hold it too.
//!
//! The first property's scenes are `table`-like: spheres of random size
//! and colour resting on or floating above the table, a camera at a random
//! place, aimed at a random point, with random roll and field of view, and
//! a random light from above. Found the far-branch crossing bug of rolled
//! rows (`checker.rs`) when written. The second's are any layout and lens
//! the renderer takes: spheres that meet, shade one another or sink into
//! the table, fields of view to 150°, panels to 4:1.

use embedded_graphics::pixelcolor::Rgb565;
use embedded_graphics::prelude::*;
use fixray::prelude::*;
use fixray::{scenes, Camera, ExactRenderer, Light, Renderer, Scene, Sphere, Vec3, I16F16};
use fixray_tests::{compare_rgb565, ref_scene, render_reference, FrameBuffer};
use proptest::prelude::*;

fn q16(x: f64) -> I16F16 {
    I16F16::from_num(x)
}

fn v3(x: f64, y: f64, z: f64) -> Vec3 {
    Vec3::new(q16(x), q16(y), q16(z))
}

fn frame_of<const N: usize>(
    scene: &Scene<N>,
    fast: bool,
    width: u32,
    height: u32,
) -> FrameBuffer<Rgb565> {
    let size = Size::new(width, height);
    let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
    let drawn = if fast {
        Renderer::new(scene, size).unwrap().draw(&mut frame)
    } else {
        ExactRenderer::new(scene, size).unwrap().draw(&mut frame)
    };
    drawn.unwrap_or_else(|never| match never {});
    frame
}

prop_compose! {
    fn sphere()(x in -6.0..6.0f64, z in -6.0..6.0f64, radius in 0.2..1.5f64, lift in 0.0..1.0f64) -> (f64, f64, f64, f64) {
        (x, radius + lift, z, radius)
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn default_renderer_holds_the_bar_where_the_exact_one_does(
        spheres in [sphere(), sphere(), sphere()],
        (distance, height, azimuth) in (4.0..14.0f64, 0.5..6.0f64, 0.0..std::f64::consts::TAU),
        (aim_x, aim_y, aim_z) in (-2.0..2.0f64, 0.0..1.5f64, -2.0..2.0f64),
        roll in -0.6..0.6f64,
        fov in 20.0..60.0f64,
        (light_x, light_z) in (-2.0..2.0f64, -2.0..2.0f64),
    ) {
        let base = scenes::table();
        let eye = v3(distance * azimuth.sin(), height, -distance * azimuth.cos());
        let camera = Camera::new(eye, v3(aim_x, aim_y, aim_z), v3(roll, 1.0, 0.0), q16(fov));
        let spheres = [0, 1, 2].map(|i| {
            let (x, y, z, r) = spheres[i];
            Sphere::new(v3(x, y, z), q16(r), base.spheres()[i].albedo)
        });
        let light = Light::new(v3(light_x, 2.0, light_z), base.light().ambient);
        let Ok(scene) = Scene::new(camera, base.table().copied(), spheres, light, *base.sky()) else {
            return Ok(());
        };
        let (width, height) = (64, 48);
        if !Renderer::new(&scene, Size::new(width, height)).unwrap().is_fast() {
            return Ok(()); // the exact path draws it: nothing to compare
        }
        let reference = render_reference(&ref_scene(&scene), width, height);
        let exact = compare_rgb565(&frame_of(&scene, false, width, height), &reference);
        if !exact.holds_bar() {
            return Ok(()); // a scene the bar does not fit (ties on checker lines)
        }
        let fast = compare_rgb565(&frame_of(&scene, true, width, height), &reference);
        prop_assert!(fast.holds_bar(), "exact:\n{exact}\ndefault renderer:\n{fast}");
    }
}

prop_compose! {
    /// Anywhere near the middle, sunk into the table or floating over it:
    /// the spheres may meet, shade one another or cross the table.
    fn any_sphere()(x in -2.5..2.5f64, z in -2.5..2.5f64, radius in 0.2..1.5f64, lift in -1.2..1.5f64) -> (f64, f64, f64, f64) {
        (x, radius * lift, z, radius)
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The whole validated range of layouts and lenses: spheres that meet,
    /// shade one another or cross the table, a field of view up to 150°,
    /// panels from 1:1 to 4:1. Where the exact renderer holds the bar, so
    /// does the default one, and it traces per pixel no more than the
    /// frame (all of it only where it is not on the scanline path).
    #[test]
    fn any_layout_and_lens_holds_the_bar_where_the_exact_one_does(
        spheres in [any_sphere(), any_sphere(), any_sphere()],
        (distance, height, azimuth) in (3.0..12.0f64, 0.3..6.0f64, 0.0..std::f64::consts::TAU),
        (aim_x, aim_y, aim_z) in (-1.0..1.0f64, 0.0..1.5f64, -1.0..1.0f64),
        fov in 20.0..150.0f64,
        (width, height_px) in prop_oneof![Just((48u32, 48u32)), Just((64, 32)), Just((96, 24))],
        (light_x, light_y, light_z) in (-2.0..2.0f64, 0.3..2.0f64, -2.0..2.0f64),
    ) {
        let base = scenes::table();
        let eye = v3(distance * azimuth.sin(), height, -distance * azimuth.cos());
        let camera = Camera::new(eye, v3(aim_x, aim_y, aim_z), v3(0.0, 1.0, 0.0), q16(fov));
        let spheres = [0, 1, 2].map(|i| {
            let (x, y, z, r) = spheres[i];
            Sphere::new(v3(x, y, z), q16(r), base.spheres()[i].albedo)
        });
        let light = Light::new(v3(light_x, light_y, light_z), base.light().ambient);
        let Ok(scene) = Scene::new(camera, base.table().copied(), spheres, light, *base.sky()) else {
            return Ok(());
        };
        let Ok(renderer) = Renderer::new(&scene, Size::new(width, height_px)) else {
            return Ok(());
        };
        let traced = renderer.traced_pixels();
        let pixels = width * height_px;
        prop_assert!(traced <= pixels);
        if !renderer.is_fast() {
            prop_assert_eq!(traced, pixels);
        }
        let reference = render_reference(&ref_scene(&scene), width, height_px);
        let exact = compare_rgb565(&frame_of(&scene, false, width, height_px), &reference);
        if !exact.holds_bar() {
            return Ok(());
        }
        let fast = compare_rgb565(&frame_of(&scene, true, width, height_px), &reference);
        prop_assert!(fast.holds_bar(), "traced {traced}\nexact:\n{exact}\ndefault renderer:\n{fast}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// A sphere across the plane of the eye, beside it (the eye outside):
    /// the frame takes the scanline path, the sphere's columns are traced
    /// (not the frame), and where the exact renderer holds the bar so does
    /// the default one.
    #[test]
    fn a_sphere_across_the_eye_plane_is_traced_alone(
        (side, ahead, lift) in (1.6..3.0f64, -0.9..0.9f64, -0.5..0.5f64),
        radius in 0.8..1.4f64,
        fov in 60.0..150.0f64,
        (width, height_px) in prop_oneof![Just((48u32, 48u32)), Just((64, 32))],
        left in proptest::bool::ANY,
    ) {
        let base = scenes::table();
        let eye = (0.0, 1.5, -5.0);
        let camera = Camera::new(v3(eye.0, eye.1, eye.2), v3(0.0, 0.8, 0.0), v3(0.0, 1.0, 0.0), q16(fov));
        let x = if left { -side } else { side };
        let spheres = [
            Sphere::new(v3(0.0, 1.0, 0.0), q16(1.0), base.spheres()[0].albedo),
            Sphere::new(v3(x, eye.1 + lift, eye.2 + ahead), q16(radius), base.spheres()[2].albedo),
        ];
        let Ok(scene) = Scene::new(camera, base.table().copied(), spheres, *base.light(), *base.sky()) else {
            return Ok(());
        };
        let Ok(renderer) = Renderer::new(&scene, Size::new(width, height_px)) else {
            return Ok(());
        };
        // side > radius + 0.2: the eye is outside the sphere.
        prop_assume!(side > radius + 0.2);
        prop_assert!(renderer.is_fast());
        prop_assert!(renderer.traced_pixels() < width * height_px);
        let reference = render_reference(&ref_scene(&scene), width, height_px);
        let exact = compare_rgb565(&frame_of(&scene, false, width, height_px), &reference);
        if !exact.holds_bar() {
            return Ok(());
        }
        let fast = compare_rgb565(&frame_of(&scene, true, width, height_px), &reference);
        prop_assert!(fast.holds_bar(), "exact:\n{exact}\ndefault renderer:\n{fast}");
    }
}
