//! Golden frames: small renders pinned pixel for pixel.
//!
//! `tests/golden/table-32x24.png` was made by the simulator,
//! `cargo run --release -p fixray-sim -- --scene table --size 32x24 --out tests/golden/table-32x24.png`,
//! and looked at (three spheres, shadows, checkers, sky). Its frame also
//! passes the accuracy bar against the f64 reference (checked below), so
//! the golden is not just "whatever the core did once". Regenerate it with
//! that command only after a change that is meant to alter pixels.
//!
//! The 1-bit (dithered) golden is the 32×16 pattern in
//! [`table_32x16_dithered_is_pinned`], the frame of
//! `cargo run --release -p fixray-sim -- --size 32x16 --color binary --out FILE`
//! (checksum `B0CA68A1`). What makes it more than "whatever it did":
//! every 4×4 tile lights the share of its pixels that its luma asks for,
//! to within half a level of the matrix's 16
//! ([`dithered_tiles_light_their_luma_share`]), and each pixel is the
//! dither of the colour `ExactRenderer::draw` gives it
//! ([`dithered_frame_is_the_dither_of_the_colour_frame`]).

use embedded_graphics::pixelcolor::{Rgb565, Rgb888};
use embedded_graphics::prelude::*;
use embedded_graphics::{mock_display::MockDisplay, pixelcolor::BinaryColor};
use fixray::prelude::*;
use fixray::{scenes, ExactRenderer};
use fixray_tests::{compare_rgb565, render_reference, FrameBuffer, RefScene};

/// The checksum of the 32×16 dithered golden, as `fixray-sim --size 32x16
/// --color binary --checksum` prints it.
const DITHERED_32X16_CHECKSUM: u32 = 0xB0CA_68A1;

const GOLDEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/golden/table-32x24.png");

fn render_rgb888(width: u32, height: u32) -> FrameBuffer<Rgb888> {
    let scene = scenes::table();
    let mut frame = FrameBuffer::new(width, height, Rgb888::BLACK);
    ExactRenderer::new(&scene, Size::new(width, height))
        .unwrap()
        .draw(&mut frame)
        .unwrap_or_else(|never| match never {});
    frame
}

fn render_dithered(width: u32, height: u32) -> FrameBuffer<BinaryColor> {
    let scene = scenes::table();
    let mut frame = FrameBuffer::new(width, height, BinaryColor::Off);
    ExactRenderer::new(&scene, Size::new(width, height))
        .unwrap()
        .draw_dithered(&mut frame)
        .unwrap_or_else(|never| match never {});
    frame
}

fn render_rgb565(width: u32, height: u32) -> FrameBuffer<Rgb565> {
    let scene = scenes::table();
    let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
    ExactRenderer::new(&scene, Size::new(width, height))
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
    comparison.assert_holds_bar("32x24 frame");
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
    let renderer = ExactRenderer::new(&scene, Size::new(8, 6)).unwrap();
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

/// The 1-bit frame of `table` at 32×16 through `ExactRenderer::draw_dithered`
/// into `MockDisplay` (which also panics on a pixel drawn twice): `#` on,
/// `.` off. Rows 0–3 are the upper sky, about half lit (luma ≈ 125: the
/// 4×4 matrix's checkerboard); the horizon brightens row 4; the red
/// sphere is the mostly dark dome from row 5 down in the middle (luma ≈
/// 80); the bottom half is the table, the light squares mostly lit (luma
/// ≈ 180, 11 of 16) and the dark ones mostly off (≈ 40, 2 of 16).
#[test]
fn table_32x16_dithered_is_pinned() {
    let scene = scenes::table();
    let renderer = ExactRenderer::new(&scene, Size::new(32, 16)).unwrap();
    let mut display: MockDisplay<BinaryColor> = MockDisplay::new();
    renderer.draw_dithered(&mut display).unwrap();
    assert_eq!(display.affected_area().size, Size::new(32, 16));
    display.assert_pattern(&[
        "#.#.#.#.#.#.#.#.#.#.#.#.#.#.#.#.", //
        ".#.#.#.#.#.#.#.#.#.#.#.#.#.#.#.#", //
        "#.#.#.#.#.#.#.#.#.#.#.#.#.#.#.#.", //
        ".#.#.#.#.#.#.#.#.#.#.#.#.#.#.#.#", //
        "###.###.###.###.#.#.###.###.###.", //
        ".#.#.#.#.#.#.#.....#.#.#.#.#.#.#", //
        "#.#.#.##..#.#.#.#.###.##..#.#.#.", //
        "...#...#...#.......#...#...#...#", //
        "#...##..###.#.#.#..##.#.##..###.", //
        ".#...#.....#.................#..", //
        "#.#...###.#...##..###.....###.#.", //
        ".#.#.....#.#.....#.#.....#.....#", //
        "#..######...#####...#####...####", //
        "...#.#.....#.#.#.....#.#.......#", //
        "#.#...###.#...#.#.###.#...###.#.", //
        ".....#.#.#.......#.#.#.....#.#.#", //
    ]);
    // The same frame as the simulator's (and the firmware's) checksum.
    let frame = render_dithered(32, 16);
    assert_eq!(
        fixray_sim::checksum_binary(frame.pixels().iter().copied()),
        DITHERED_32X16_CHECKSUM
    );
}

/// Rec. 601 luma in 0..=255, in f64: written from the weights, not from
/// the core's 8-bit fixed-point version.
fn luma(rgb: Rgb888) -> f64 {
    0.299 * f64::from(rgb.r()) + 0.587 * f64::from(rgb.g()) + 0.114 * f64::from(rgb.b())
}

/// Ordered dithering keeps the grey level where it counts, per 4×4 tile
/// (the matrix's period): the share of a tile's 16 pixels that are on is
/// its mean luma / 255 to within half of one of the matrix's 16 levels
/// plus the tile's own luma spread (an edge, where lit pixels follow the
/// pixels' own lumas).
///
/// Why: the core lights a pixel of luma `Y` (its 8-bit `Yc`) where
/// `Yc > 16k + 8` for the pixel's matrix index `k`, every `k` once per
/// tile, so a tile lights between `n(min Yc)` and `n(max Yc)` pixels, with
/// `n(Y) = ⌊(Y + 7)/16⌋` within 8/256 of `16·Y/256`. `Yc` is within
/// (−1.46, +0.46] of this test's f64 Rec. 601 luma (8-bit weights, floor),
/// and `Y/256` within 1/256 of `Y/255`: in all,
/// `|lit/16 − mean/255| ≤ (spread + 11)/256 = 1/32 + (spread + 3)/256`.
///
/// Over a whole frame the lit share must also be the mean luma / 255 to
/// within the flat-tile bound, 11/256: that is not implied by the tile
/// bound (edge tiles are allowed more), but edges err both ways, and it
/// holds with room (the largest is 0.018, at 128×64). And at 240×240 most
/// tiles are smooth (spread ≤ 8), so the tile bound is a tight one there.
#[test]
fn dithered_tiles_light_their_luma_share() {
    for (width, height) in [(32, 16), (128, 64), (240, 240)] {
        let colour = render_rgb888(width, height);
        let dithered = render_dithered(width, height);
        let (mut tiles, mut smooth, mut worst_smooth) = (0, 0, 0.0f64);
        let (mut lit_total, mut luma_total, mut spread_total) = (0usize, 0.0, 0.0);
        for tile_row in 0..height / 4 {
            for tile_col in 0..width / 4 {
                let points = (0..16).map(|k| (tile_col * 4 + k % 4, tile_row * 4 + k / 4));
                let lumas: Vec<f64> = points
                    .clone()
                    .map(|(col, row)| luma(colour.get(col, row).unwrap()))
                    .collect();
                let lit = points
                    .filter(|&(col, row)| dithered.get(col, row) == Some(BinaryColor::On))
                    .count();
                let mean = lumas.iter().sum::<f64>() / 16.0;
                let spread = lumas.iter().copied().fold(0.0, f64::max)
                    - lumas.iter().copied().fold(255.0, f64::min);
                let error = (lit as f64 / 16.0 - mean / 255.0).abs();
                let bound = (spread + 11.0) / 256.0;
                assert!(
                    error <= bound,
                    "{width}x{height} tile ({tile_col}, {tile_row}): {lit} of 16 lit, \
                     mean luma {mean:.1}, spread {spread:.1}: error {error:.4} > {bound:.4}"
                );
                tiles += 1;
                if spread <= 8.0 {
                    smooth += 1;
                    worst_smooth = worst_smooth.max(error);
                }
                lit_total += lit;
                luma_total += mean;
                spread_total += spread;
            }
        }
        let tiles_f = f64::from(tiles);
        let lit_share = lit_total as f64 / 16.0 / tiles_f;
        let luma_share = luma_total / 255.0 / tiles_f;
        let mean_spread = spread_total / tiles_f;
        println!(
            "{width}x{height}: {smooth} of {tiles} tiles smooth (luma spread ≤ 8), worst \
             error there {worst_smooth:.4} (1/32 = 0.0312); whole frame lit {lit_share:.4}, \
             luma {luma_share:.4}, mean spread {mean_spread:.1}"
        );
        assert!(
            (lit_share - luma_share).abs() <= 11.0 / 256.0,
            "{width}x{height}: lit {lit_share:.4}, luma {luma_share:.4}"
        );
        if width >= 240 {
            assert!(
                smooth * 2 > tiles,
                "{width}x{height}: {smooth} of {tiles} smooth"
            );
        }
    }
}

/// `draw_dithered` traces the same colours as `draw`: each pixel is
/// `fixray::dither::dither` of the colour frame's pixel there.
#[test]
fn dithered_frame_is_the_dither_of_the_colour_frame() {
    let (width, height) = (64, 48);
    let colour = render_rgb888(width, height);
    let dithered = render_dithered(width, height);
    for row in 0..height {
        for col in 0..width {
            let expected = fixray::dither::dither(colour.get(col, row).unwrap(), col, row);
            assert_eq!(dithered.get(col, row), Some(expected), "({col}, {row})");
        }
    }
}
