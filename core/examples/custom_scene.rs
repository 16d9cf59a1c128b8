//! A scene of your own: built in a `const`, validated, and drawn into a
//! framebuffer of our own; then a scene out of range, refused with an
//! error that names the field.
//!
//! `cargo run -p fixray --example custom_scene`

use embedded_graphics::{
    pixelcolor::{Rgb565, Rgb888},
    prelude::*,
};
use fixray::prelude::*;
use fixray::{Camera, Light, Renderer, Rgb, Scene, Sky, Sphere, Table, Vec3, I16F16, U1F31};

/// Two spheres on a small checkered table, lit from the upper right.
const SCENE: Scene<2> = match Scene::new(
    Camera::new(
        Vec3::lit("0", "1.5", "-5"),
        Vec3::lit("0", "0.5", "0"),
        Vec3::lit("0", "1", "0"),
        I16F16::lit("45"),
    ),
    Some(Table::new(
        I16F16::ZERO,
        I16F16::lit("3"),
        Rgb::lit("0.8", "0.8", "0.7"),
        Rgb::lit("0.3", "0.2", "0.2"),
    )),
    [
        Sphere::new(
            Vec3::lit("-0.7", "0.7", "0"),
            I16F16::lit("0.7"),
            Rgb::lit("0.9", "0.6", "0.1"),
        ),
        Sphere::new(
            Vec3::lit("1", "0.4", "-0.8"),
            I16F16::lit("0.4"),
            Rgb::lit("0.2", "0.3", "0.9"),
        ),
    ],
    Light::new(Vec3::lit("1", "2", "-1"), U1F31::lit("0.2")),
    Sky::new(Rgb::lit("0.1", "0.1", "0.3"), Rgb::lit("0.6", "0.6", "0.8")),
) {
    Ok(scene) => scene,
    Err(_) => panic!("the example scene is valid"),
};

/// The smallest framebuffer a `DrawTarget` needs: its pixels, row-major.
struct Frame {
    size: Size,
    pixels: Vec<Rgb565>,
}

impl OriginDimensions for Frame {
    fn size(&self) -> Size {
        self.size
    }
}

impl DrawTarget for Frame {
    type Color = Rgb565;
    type Error = core::convert::Infallible;

    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = Pixel<Rgb565>>,
    {
        for Pixel(point, colour) in pixels {
            if let (Ok(x), Ok(y)) = (u32::try_from(point.x), u32::try_from(point.y)) {
                if x < self.size.width && y < self.size.height {
                    self.pixels[(y * self.size.width + x) as usize] = colour;
                }
            }
        }
        Ok(())
    }
}

fn main() -> Result<(), fixray::SceneError> {
    let size = Size::new(64, 48);
    let mut frame = Frame {
        size,
        pixels: vec![Rgb565::BLACK; (size.width * size.height) as usize],
    };
    let Ok(()) = Renderer::new(&SCENE, size)?.draw(&mut frame);

    // A character picture of the frame by brightness, every other row.
    for row in frame.pixels.chunks(size.width as usize).step_by(2) {
        let line: String = row
            .iter()
            .map(|p| {
                let rgb = Rgb888::from(*p);
                let luma =
                    (u32::from(rgb.r()) * 3 + u32::from(rgb.g()) * 6 + u32::from(rgb.b())) / 10;
                b" .:-=+*#%@"[(luma * 10 / 256) as usize] as char
            })
            .collect();
        println!("{line}");
    }
    // The orange sphere is left of centre: red and green well above blue.
    let orange = Rgb888::from(frame.pixels[(22 * size.width + 24) as usize]);
    println!("at (24, 22): {orange:?}");
    assert!(
        orange.r() > 2 * orange.b() && orange.g() > 2 * orange.b(),
        "{orange:?}"
    );

    // Out of range: the eye beyond ±1024. The error names the field.
    let far = Camera::new(
        Vec3::lit("0", "0", "-2000"),
        Vec3::lit("0", "0", "0"),
        Vec3::lit("0", "1", "0"),
        I16F16::lit("45"),
    );
    let err = SCENE.with_camera(far).unwrap_err();
    println!("refused: {err}");
    assert_eq!(err.field(), fixray::Field::CameraEye);
    Ok(())
}
