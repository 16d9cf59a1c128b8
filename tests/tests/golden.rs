//! Golden frames: small renders pinned pixel for pixel.
//!
//! `tests/golden/table-32x24.png` was made by the simulator,
//! `cargo run --release -p fixray-sim -- --scene table --size 32x24 --out tests/golden/table-32x24.png`,
//! and looked at (three spheres, shadows, checkers, sky). Its frame also
//! passes the accuracy bar against the f64 reference (checked below), so
//! the golden is not just "whatever the core did once". Regenerate it with
//! that command only after a change that is meant to alter pixels.

use embedded_graphics::pixelcolor::{Rgb565, Rgb888};
use embedded_graphics::prelude::*;
use embedded_graphics::{mock_display::MockDisplay, pixelcolor::BinaryColor};
use fixray::{scenes, Renderer};
use fixray_tests::{compare_rgb565, render_reference, FrameBuffer, RefScene};

const GOLDEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/golden/table-32x24.png");

fn render_rgb565(width: u32, height: u32) -> FrameBuffer<Rgb565> {
    let scene = scenes::table();
    let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
    Renderer::new(&scene, Size::new(width, height))
        .unwrap()
        .draw(&mut frame)
        .unwrap_or_else(|never| match never {});
    frame
}

#[test]
fn table_32x24_matches_the_committed_png() {
    let golden = image::open(GOLDEN).expect("golden PNG").to_rgb8();
    assert_eq!(golden.dimensions(), (32, 24));
    let frame = render_rgb565(32, 24);
    let mut differing = Vec::new();
    for (col, row, pixel) in golden.enumerate_pixels() {
        // The simulator saved Rgb565 pixels widened by embedded-graphics.
        let core = Rgb888::from(frame.get(col, row).unwrap());
        if [core.r(), core.g(), core.b()] != pixel.0 {
            differing.push((col, row, core, pixel.0));
        }
    }
    assert!(
        differing.is_empty(),
        "{} pixels differ: {:?}",
        differing.len(),
        &differing[..differing.len().min(5)]
    );
}

#[test]
fn golden_frame_meets_the_accuracy_bar() {
    let frame = render_rgb565(32, 24);
    let reference = render_reference(&RefScene::table(), 32, 24);
    let comparison = compare_rgb565(&frame, &reference);
    println!("{comparison}");
    assert_eq!(comparison.off_away_from_boundary, 0);
    assert!(comparison.exact_percent() >= 99.5, "{comparison}");
}

/// A tiny frame through embedded-graphics' own `MockDisplay`, which panics
/// on any pixel drawn twice or out of bounds: the renderer touches each
/// pixel of an 8×6 frame exactly once. Its layout is pinned by mapping
/// blue-dominant pixels (the sky and the blue sphere) to "on": two rows of
/// sky with the red sphere's top in the middle, then the table, with the
/// blue sphere at the right.
#[test]
fn mock_display_sees_each_pixel_once() {
    let scene = scenes::table();
    let renderer = Renderer::new(&scene, Size::new(8, 6)).unwrap();
    let mut display: MockDisplay<Rgb565> = MockDisplay::new();
    renderer.draw(&mut display).unwrap();
    assert_eq!(display.affected_area().size, Size::new(8, 6));
    let sky_map = display.map(|c| BinaryColor::from(c.b() > c.r() && c.b() > c.g() / 2 + 4));
    sky_map.assert_pattern(&[
        "########", //
        "###..###", //
        "........", //
        "......#.", //
        "........", //
        "........", //
    ]);
}
