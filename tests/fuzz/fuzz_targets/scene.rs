//! Any bytes → a scene, a frame size and kernel inputs. Scene::new must
//! refuse or accept without panicking, and an accepted scene must render
//! without panicking (fuzz builds have debug assertions, so an overflow
//! panics here too), as must the intersection kernels on any bits.
#![no_main]

use arbitrary::Arbitrary;
use core::convert::Infallible;
use embedded_graphics_core::pixelcolor::Rgb565;
use embedded_graphics_core::prelude::*;
use fixray::prelude::*;
use fixray::{
    plane, sphere, Camera, ExactRenderer, Interval, Light, Material, Renderer, Rgb, Scene, Sky,
    Sphere, Table, Vec3, I16F16, I32F32, U1F31,
};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Input {
    camera: [[i32; 3]; 3],
    fov_bits: i32,
    table: Option<([i32; 2], [[u32; 3]; 2])>,
    spheres: [([i32; 3], i32, [u32; 3]); 3],
    light: ([i32; 3], u32),
    sky: [[u32; 3]; 2],
    /// Each sphere's material, then the table's: highlight, exponent,
    /// mirror.
    materials: [(u32, u8, u32); 4],
    width: u8,
    height: u8,
    kernel: [i64; 5],
    /// Scales the raw bits down: 0 keeps them (mostly out of range, to
    /// test refusals), 5 and up put every coordinate within ±1024, so that
    /// most inputs are valid scenes that get rendered.
    shift: u8,
}

fn vec3(bits: [i32; 3], shift: u32) -> Vec3 {
    let coord = |b: i32| I16F16::from_bits(b >> shift);
    Vec3::new(coord(bits[0]), coord(bits[1]), coord(bits[2]))
}

/// Colours: the top bit dropped, so channels are < 1 (valid) unless the
/// low bits ask for 1 exactly; albedo > 1 is tested with shift 0 only.
fn rgb(bits: [u32; 3]) -> Rgb {
    let channel = |b: u32| U1F31::from_bits(b);
    Rgb::new(channel(bits[0]), channel(bits[1]), channel(bits[2]))
}

/// A display that only counts: the renderer's output is not the point.
struct Sink(Size, usize);

impl OriginDimensions for Sink {
    fn size(&self) -> Size {
        self.0
    }
}

impl DrawTarget for Sink {
    type Color = Rgb565;
    type Error = Infallible;
    fn draw_iter<I: IntoIterator<Item = Pixel<Rgb565>>>(
        &mut self,
        pixels: I,
    ) -> Result<(), Infallible> {
        self.1 += pixels.into_iter().count();
        Ok(())
    }
}

fuzz_target!(|input: Input| {
    let [k0, k1, k2, k3, k4] = input.kernel.map(I32F32::from_bits);
    let range = Interval::new(k3, k4);
    let _ = sphere::intersect(k0, k1, k2, range);
    let _ = sphere::occludes(k0, k1, k2);
    let _ = plane::intersect(k0, k1, range);

    let shift = (input.shift % 8) as u32;
    // With a shift, the fov lands in [1°, 150°); without, any bits.
    let fov_bits = if shift == 0 {
        input.fov_bits
    } else {
        (1 << 16) + input.fov_bits.rem_euclid(149 << 16)
    };
    let unit = |c: [u32; 3]| if shift == 0 { c } else { c.map(|b| b >> 1) };
    // In range with a shift (terms < 1; an exponent of 0 is refused).
    let material = |(specular, shininess, mirror): (u32, u8, u32)| {
        let term = |b: u32| U1F31::from_bits(if shift == 0 { b } else { b >> 1 });
        let shininess = if shift == 0 {
            shininess
        } else {
            shininess.max(1)
        };
        Material::new(term(specular), shininess, term(mirror))
    };
    let camera = Camera::new(
        vec3(input.camera[0], shift),
        vec3(input.camera[1], shift),
        vec3(input.camera[2], shift),
        I16F16::from_bits(fov_bits),
    );
    let table = input.table.map(|([height, half], [even, odd])| {
        let (even, odd) = (unit(even), unit(odd));
        let half = if shift == 0 {
            half
        } else {
            (half >> shift).max(1).abs()
        };
        Table::new(
            I16F16::from_bits(height >> shift),
            I16F16::from_bits(half),
            rgb(even),
            rgb(odd),
        )
        .with_material(material(input.materials[3]))
    });
    let mut finishes = input.materials.into_iter();
    let spheres = input.spheres.map(|(centre, radius, albedo)| {
        let radius = if shift == 0 {
            radius
        } else {
            (radius >> shift).max(1).abs()
        };
        Sphere::new(
            vec3(centre, shift),
            I16F16::from_bits(radius),
            rgb(unit(albedo)),
        )
        .with_material(finishes.next().map_or(Material::PLAIN, material))
    });
    let light = Light::new(
        vec3(input.light.0, shift),
        U1F31::from_bits(input.light.1 >> (shift.min(1))),
    );
    let sky = Sky::new(rgb(unit(input.sky[0])), rgb(unit(input.sky[1])));
    let Ok(scene) = Scene::new(camera, table, spheres, light, sky) else {
        return;
    };
    // Small frames keep the fuzzer fast; 0 and extreme aspects are refused.
    let size = Size::new(input.width as u32 % 48, input.height as u32 % 48);
    let Ok(renderer) = ExactRenderer::new(&scene, size) else {
        return;
    };
    let mut sink = Sink(size, 0);
    renderer
        .draw(&mut sink)
        .unwrap_or_else(|never| match never {});
    assert_eq!(sink.1, (size.width * size.height) as usize);
    // The default, scanline-coherent renderer: same limits, every pixel.
    let fast = Renderer::new(&scene, size).expect("the exact renderer accepted this size");
    let mut sink = Sink(size, 0);
    fast.draw(&mut sink).unwrap_or_else(|never| match never {});
    assert_eq!(sink.1, (size.width * size.height) as usize);
});
