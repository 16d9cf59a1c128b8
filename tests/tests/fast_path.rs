//! The default renderer against the exact one over random scenes that take
//! its fast path: wherever the exact renderer holds the accuracy bar
//! against the f64 reference, the default renderer must hold it too.
//!
//! The scenes are `table`-like (the kind the fast path is for): spheres of
//! random size and colour resting on or floating above the table, a camera
//! at a random place, aimed at a random point, with random roll and field
//! of view, and a random light from above. Found the far-branch crossing
//! bug of rolled rows (`checker.rs`) when written.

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
