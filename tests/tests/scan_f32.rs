//! The `f32` comparison renderer (`fixray::scan_f32::ScanF32Renderer`, the
//! default renderer's scanline algorithm in IEEE `f32`, issue E) against
//! the f64 reference, with the bar of `accuracy.rs` (issue A): at least
//! 99.5 % of the Rgb565 pixels exactly equal, none more than one step off
//! away from a boundary.
//!
//! `cargo test -p fixray-tests --release --test scan_f32 -- --nocapture`
//! prints the figures.

use embedded_graphics::{
    pixelcolor::{Rgb565, Rgb888},
    prelude::*,
    primitives::Rectangle,
};
use fixray::prelude::*;
use fixray::scan_f32::ScanF32Renderer;
use fixray::scenes;
use fixray_tests::{compare_rgb565, compare_rgb888, render_reference, FrameBuffer, RefScene};

fn render<C: PixelColor + From<Rgb888> + 'static>(
    scene: &fixray::Scene<3>,
    width: u32,
    height: u32,
    background: C,
) -> FrameBuffer<C> {
    let renderer = ScanF32Renderer::new(scene, Size::new(width, height)).expect("valid size");
    let mut frame = FrameBuffer::new(width, height, background);
    renderer
        .draw(&mut frame)
        .unwrap_or_else(|never| match never {});
    frame
}

fn check_table(width: u32, height: u32) {
    let scene = scenes::table();
    let renderer = ScanF32Renderer::new(&scene, Size::new(width, height)).unwrap();
    assert!(
        renderer.is_fast(),
        "table takes the scanline path at {width}x{height}"
    );
    let reference = render_reference(&RefScene::table(), width, height);
    let by_565 = compare_rgb565(&render(&scene, width, height, Rgb565::BLACK), &reference);
    let by_888 = compare_rgb888(&render(&scene, width, height, Rgb888::BLACK), &reference);
    for (label, comparison) in [("Rgb565", &by_565), ("Rgb888", &by_888)] {
        let text = format!("ScanF32Renderer {label} vs reference, {width}x{height}:\n{comparison}");
        println!("{text}");
        eprintln!("{text}");
    }
    by_565.assert_holds_bar(&format!("ScanF32Renderer {width}x{height}"));
}

#[test]
fn table_240x240_matches_reference() {
    check_table(240, 240);
}

#[test]
fn table_320x240_matches_reference() {
    check_table(320, 240);
}

/// Two line-buffer chunks per row: the row walk goes on across them.
#[test]
fn table_400x240_matches_reference() {
    check_table(400, 240);
}

/// Each row is one `fill_contiguous` (two past 320 columns), every pixel
/// written.
#[test]
fn draws_every_pixel_row_by_row() {
    let scene = scenes::table();
    for (width, height) in [(240, 240), (321, 21), (16, 1)] {
        let on_black = render(&scene, width, height, Rgb565::BLACK);
        let on_white = render(&scene, width, height, Rgb565::WHITE);
        assert!(on_black.pixels() == on_white.pixels(), "{width}x{height}");
        let line = fixray::LINE_PIXELS as u32;
        let expected: Vec<Rectangle> = (0..height as i32)
            .flat_map(|row| {
                let first = Rectangle::new(Point::new(0, row), Size::new(width.min(line), 1));
                let rest = (width > line).then(|| {
                    Rectangle::new(Point::new(line as i32, row), Size::new(width - line, 1))
                });
                std::iter::once(first).chain(rest)
            })
            .collect();
        assert_eq!(on_black.fill_contiguous_areas, expected, "{width}x{height}");
    }
}

/// A rolled camera over the table is outside the scanline path: it falls
/// back to per-pixel `f32` tracing, which holds the same bar.
#[test]
fn rolled_camera_falls_back_and_meets_the_bar() {
    use fixray::{Camera, Scene, Vec3, I16F16};
    let table = scenes::table();
    let camera = Camera::new(
        Vec3::lit("0", "2.2", "-7"),
        Vec3::lit("0", "0.6", "0"),
        Vec3::lit("0.35", "1", "0"),
        I16F16::lit("40"),
    );
    let scene = Scene::new(
        camera,
        table.table().copied(),
        *table.spheres(),
        *table.light(),
        *table.sky(),
    )
    .expect("a valid scene");
    let (width, height) = (160, 120);
    let renderer = ScanF32Renderer::new(&scene, Size::new(width, height)).unwrap();
    assert!(!renderer.is_fast(), "roll over a table falls back");
    let reference = render_reference(&fixray_tests::ref_scene(&scene), width, height);
    let comparison = compare_rgb565(&render(&scene, width, height, Rgb565::BLACK), &reference);
    println!("ScanF32Renderer, rolled camera (fallback), 160x120:\n{comparison}");
    comparison.assert_holds_bar("ScanF32Renderer, rolled camera (fallback)");
}
