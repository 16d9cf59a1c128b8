//! Property tests over random valid scenes: rendering never panics. Tests
//! build with `overflow-checks = true`, so a wrap anywhere in the pixel
//! path is a panic here, not a silently wrong pixel.

use embedded_graphics::pixelcolor::Rgb565;
use embedded_graphics::prelude::*;
use fixray::prelude::*;
use fixray::variants::Sat16F16;
use fixray::{
    Camera, ExactRenderer, Light, Renderer, Rgb, Scene, Sky, Sphere, Table, Vec3, I16F16, U1F31,
};
use fixray_tests::FrameBuffer;
use proptest::prelude::*;

/// Any coordinate validation accepts: ±1024 in I16F16 bits.
fn coord() -> impl Strategy<Value = I16F16> {
    (-(1i32 << 26)..=(1 << 26)).prop_map(I16F16::from_bits)
}

fn point() -> impl Strategy<Value = Vec3> {
    (coord(), coord(), coord()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn unit() -> impl Strategy<Value = U1F31> {
    (0u32..=1 << 31).prop_map(U1F31::from_bits)
}

fn colour() -> impl Strategy<Value = Rgb> {
    (unit(), unit(), unit()).prop_map(|(r, g, b)| Rgb::new(r, g, b))
}

fn sphere() -> impl Strategy<Value = Sphere> {
    (point(), 1i32..=(1 << 26), colour())
        .prop_map(|(centre, radius, albedo)| Sphere::new(centre, I16F16::from_bits(radius), albedo))
}

fn scene() -> impl Strategy<Value = Option<Scene<3>>> {
    (
        (point(), point(), point(), (1i32 << 16)..=(150 << 16)),
        proptest::option::of((coord(), 1i32..=(1 << 26), colour(), colour())),
        [sphere(), sphere(), sphere()],
        (point(), unit()),
        (colour(), colour()),
    )
        .prop_map(
            |((eye, target, up, fov), table, spheres, (toward, ambient), (zenith, horizon))| {
                let camera = Camera::new(eye, target, up, I16F16::from_bits(fov));
                let table = table.map(|(height, half, even, odd)| {
                    Table::new(height, I16F16::from_bits(half), even, odd)
                });
                // Degenerate cameras and lights are refused; that is a valid outcome.
                Scene::new(
                    camera,
                    table,
                    spheres,
                    Light::new(toward, ambient),
                    Sky::new(zenith, horizon),
                )
                .ok()
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn valid_scenes_render_without_panic(scene in scene(), width in 1u32..24, height in 1u32..24) {
        let Some(scene) = scene else { return Ok(()) };
        let Ok(renderer) = ExactRenderer::new(&scene, Size::new(width, height)) else { return Ok(()) };
        let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
        renderer.draw(&mut frame).unwrap_or_else(|never| match never {});
        // The narrow saturating format: wrong pixels allowed, panics not.
        let narrow = ExactRenderer::<3, Sat16F16>::in_format(&scene, Size::new(width, height))
            .expect("same limits");
        let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
        narrow.draw(&mut frame).unwrap_or_else(|never| match never {});
        // The default, scanline-coherent renderer accepts the same frames.
        let fast = Renderer::new(&scene, Size::new(width, height)).expect("same limits");
        let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
        fast.draw(&mut frame).unwrap_or_else(|never| match never {});
    }
}
