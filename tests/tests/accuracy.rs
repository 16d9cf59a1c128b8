//! Holds the fixed-point core to the f64 reference on the standard scene.
//!
//! Run with `cargo test -p fixray-tests --test accuracy -- --nocapture` to
//! see the figures; the frames are also written as PNGs (paths printed).
//!
//! The bar, per frame, compared in Rgb565 as a display shows it:
//! * at least 99.5 % of pixels exactly equal. A core whose arithmetic error
//!   stays below one Rgb888 unit can only differ where the exact colour sits
//!   within that error of a rounding threshold, which is rare;
//! * no pixel off by more than one Rgb565 step, except within one pixel of a
//!   reference boundary (object, checker parity or shadow edge). One step is
//!   what any sub-unit Rgb888 error can cost; two steps take an Rgb888 error
//!   of at least 5 units (proved exhaustively in `compare`'s unit test), a
//!   real bug in a smooth region. At a boundary, a sub-pixel difference in
//!   where the fixed-point ray lands can legitimately show the other object.

use std::path::PathBuf;

use embedded_graphics::{
    pixelcolor::{Gray8, Rgb565, Rgb888},
    prelude::*,
    primitives::Rectangle,
};
use fixray::prelude::*;
use fixray::{scenes, ExactRenderer, Renderer};
use fixray_tests::{
    compare::near_boundary_map, compare_rgb565, compare_rgb888, render_reference, Comparison,
    FrameBuffer, RefFrame, RefScene,
};

/// Which of the core's renderers draws.
#[derive(Clone, Copy, Debug)]
enum Path {
    /// [`Renderer`], the default, scanline-coherent one.
    Fast,
    /// [`ExactRenderer`], every pixel traced from scratch.
    Exact,
}

/// Renders the core's `table` scene into a fresh `FrameBuffer` of `C`.
fn render_core<C>(width: u32, height: u32, background: C) -> FrameBuffer<C>
where
    C: PixelColor + From<Rgb888> + 'static,
{
    render_core_by(Path::Fast, width, height, background)
}

fn render_core_by<C>(path: Path, width: u32, height: u32, background: C) -> FrameBuffer<C>
where
    C: PixelColor + From<Rgb888> + 'static,
{
    let scene = scenes::table();
    let size = Size::new(width, height);
    let mut frame = FrameBuffer::new(width, height, background);
    let drawn = match path {
        Path::Fast => Renderer::new(&scene, size)
            .expect("valid frame size")
            .draw(&mut frame),
        Path::Exact => ExactRenderer::new(&scene, size)
            .expect("valid frame size")
            .draw(&mut frame),
    };
    drawn.unwrap_or_else(|never| match never {});
    frame
}

fn print_figures(label: &str, comparison: &Comparison) {
    // Both streams, so a log that keeps only one still has the figures.
    // libtest captures both unless run with `--nocapture`, and shows them
    // anyway when the test fails.
    println!("{label}\n{comparison}");
    eprintln!("{label}\n{comparison}");
}

fn rgb_image<C: Copy>(
    width: u32,
    height: u32,
    colour_at: impl Fn(u32, u32) -> C,
    to_rgb: impl Fn(C) -> [u8; 3],
) -> image::RgbImage {
    image::RgbImage::from_fn(width, height, |col, row| {
        image::Rgb(to_rgb(colour_at(col, row)))
    })
}

/// Writes reference, core and an error map (black exact, grey one step,
/// orange more near a boundary, magenta more away from one) for a person to
/// look at. Returns the folder.
fn write_pngs(path: Path, reference: &RefFrame, core: &FrameBuffer<Rgb888>) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("accuracy");
    std::fs::create_dir_all(&dir).expect("create PNG folder");
    let (width, height) = (reference.width(), reference.height());
    let rgb = |c: Rgb888| [c.r(), c.g(), c.b()];
    let near_boundary = near_boundary_map(reference);
    let error_colour = |col: u32, row: u32| {
        let core_565 = Rgb565::from(core.get(col, row).unwrap());
        let steps =
            fixray_tests::compare::rgb565_step_error(core_565, reference.get(col, row).rgb565());
        match (steps, near_boundary[(row * width + col) as usize]) {
            (0, _) => [0, 0, 0],
            (1, _) => [128, 128, 128],
            (_, true) => [255, 160, 0],
            (_, false) => [255, 0, 255],
        }
    };
    let name =
        |kind: &str| dir.join(format!("{kind}_{path:?}_{width}x{height}.png").to_lowercase());
    rgb_image(width, height, |c, r| reference.get(c, r).rgb, rgb)
        .save(name("reference"))
        .expect("write reference PNG");
    rgb_image(width, height, |c, r| core.get(c, r).unwrap(), rgb)
        .save(name("core"))
        .expect("write core PNG");
    rgb_image(width, height, error_colour, |c| c)
        .save(name("errors"))
        .expect("write error PNG");
    dir
}

fn check_accuracy(path: Path, width: u32, height: u32) {
    if let Path::Fast = path {
        let renderer = Renderer::new(&scenes::table(), Size::new(width, height)).unwrap();
        assert!(
            renderer.is_fast(),
            "table takes the fast path at {width}x{height}"
        );
    }
    let reference = render_reference(&RefScene::table(), width, height);
    let core_565 = render_core_by(path, width, height, Rgb565::BLACK);
    let core_888 = render_core_by(path, width, height, Rgb888::BLACK);

    let by_565 = compare_rgb565(&core_565, &reference);
    let by_888 = compare_rgb888(&core_888, &reference);
    print_figures(
        &format!("core ({path:?}) Rgb565 vs reference, {width}x{height}:"),
        &by_565,
    );
    print_figures(
        &format!("core ({path:?}) Rgb888 vs reference, {width}x{height}:"),
        &by_888,
    );
    let png_dir = write_pngs(path, &reference, &core_888);
    println!("PNGs in {}", png_dir.display());

    by_565.assert_holds_bar(&format!("core ({path:?}) {width}x{height}"));
}

#[test]
fn table_240x240_matches_reference() {
    check_accuracy(Path::Fast, 240, 240);
}

#[test]
fn table_320x240_matches_reference() {
    check_accuracy(Path::Fast, 320, 240);
}

/// Wider than the line buffer (320): the default renderer's row walk goes
/// on across two chunks of one row.
#[test]
fn table_400x240_matches_reference() {
    check_accuracy(Path::Fast, 400, 240);
}

#[test]
fn exact_table_240x240_matches_reference() {
    check_accuracy(Path::Exact, 240, 240);
}

#[test]
fn exact_table_320x240_matches_reference() {
    check_accuracy(Path::Exact, 320, 240);
}

#[test]
fn colour_conversion_follows_embedded_graphics() {
    for (width, height) in [(240, 240), (320, 240)] {
        let core_565 = render_core(width, height, Rgb565::BLACK);
        let core_888 = render_core(width, height, Rgb888::BLACK);
        let core_gray = render_core(width, height, Gray8::BLACK);
        for row in 0..height {
            for col in 0..width {
                let rgb = core_888.get(col, row).unwrap();
                assert_eq!(
                    core_565.get(col, row),
                    Some(Rgb565::from(rgb)),
                    "Rgb565 at ({col}, {row}) of {width}x{height}"
                );
                assert_eq!(
                    core_gray.get(col, row),
                    Some(Gray8::from(rgb)),
                    "Gray8 at ({col}, {row}) of {width}x{height}"
                );
            }
        }
    }
}

#[test]
fn every_pixel_is_written() {
    // Two different backgrounds give the same frame only if nothing of
    // either background is left.
    let on_black = render_core(240, 240, Rgb565::BLACK);
    let on_white = render_core(240, 240, Rgb565::WHITE);
    assert!(on_black.pixels() == on_white.pixels());
}

#[test]
fn draws_one_full_width_row_per_call() {
    // Each row is one call over the whole row: `fill_contiguous`, or
    // `fill_solid` where it is sky alone (as `table`'s top rows are). Widths
    // up to 320 (the core's line buffer); the core allows an aspect ratio
    // of at most 16, hence 16×1 as the flattest frame.
    for (width, height) in [(240, 240), (320, 240), (320, 20), (16, 1), (1, 3)] {
        let frame = render_core(width, height, Rgb565::BLACK);
        let calls = frame.calls;
        assert_eq!(
            calls.fill_contiguous + calls.fill_solid,
            height as usize,
            "{width}x{height}"
        );
        assert_eq!(calls.draw_iter, 0, "{width}x{height}");
        assert_eq!(calls.clear, 0, "{width}x{height}");
        let rows: Vec<Rectangle> = (0..height as i32)
            .map(|row| Rectangle::new(Point::new(0, row), Size::new(width, 1)))
            .collect();
        assert_eq!(frame.fill_areas, rows, "{width}x{height}");
    }
    // The sky rows above `table`'s spheres are one colour each: filled.
    let frame = render_core(240, 240, Rgb565::BLACK);
    assert!(frame.calls.fill_solid > 20, "{:?}", frame.calls);
}

#[test]
fn wider_rows_are_split_at_line_buffer_size() {
    // 321 columns: each row is 320 pixels then 1, still in row order; a
    // row of sky alone is one fill of all 321.
    let (width, height) = (321, 21);
    let frame = render_core(width, height, Rgb565::BLACK);
    let line = fixray::LINE_PIXELS as u32;
    let mut areas = frame.fill_areas.iter();
    for row in 0..height as i32 {
        let whole = Rectangle::new(Point::new(0, row), Size::new(width, 1));
        let first = Rectangle::new(Point::new(0, row), Size::new(line, 1));
        let rest = Rectangle::new(Point::new(line as i32, row), Size::new(width - line, 1));
        match areas.next() {
            Some(area) if *area == whole => {}
            Some(area) if *area == first => assert_eq!(areas.next(), Some(&rest), "row {row}"),
            other => panic!("row {row}: {other:?}"),
        }
    }
    assert_eq!(areas.next(), None);
    assert_eq!(frame.calls.draw_iter, 0);
    assert_eq!(
        frame.calls.fill_contiguous,
        2 * (height as usize - frame.calls.fill_solid)
    );
}

#[test]
fn draw_rows_draws_only_those_rows_and_matches_full_frame() {
    let (width, height) = (240, 240);
    let full = render_core(width, height, Rgb565::BLACK);
    let scene = scenes::table();
    let renderer = Renderer::new(&scene, Size::new(width, height)).expect("valid frame size");

    // A band of rows on a white background: only that band changes.
    let mut band = FrameBuffer::new(width, height, Rgb565::WHITE);
    renderer
        .draw_rows(&mut band, 10..20)
        .unwrap_or_else(|never| match never {});
    assert_eq!(band.calls.fill_contiguous + band.calls.fill_solid, 10);
    for row in 0..height {
        for col in 0..width {
            let expected = if (10..20).contains(&row) {
                full.get(col, row)
            } else {
                Some(Rgb565::WHITE)
            };
            assert_eq!(band.get(col, row), expected, "({col}, {row})");
        }
    }

    // Uneven bands covering the frame reproduce the full draw exactly.
    let mut banded = FrameBuffer::new(width, height, Rgb565::WHITE);
    for rows in [0..1, 1..77, 77..200, 200..240] {
        renderer
            .draw_rows(&mut banded, rows)
            .unwrap_or_else(|never| match never {});
    }
    assert!(banded.pixels() == full.pixels());
}

/// A rolled camera (`up` off vertical): the table's coordinates along a
/// row are Möbius functions, not linear, and the checker crossings take
/// the general path of `checker.rs`. Held to the same bar, on the fast path,
/// from above the table and from below it. Guards against two bugs it
/// found: a line's crossing on the far branch of the Möbius function (past
/// its pole, never reached on the row) taken as reached, which blanked the
/// rest of the row's table; and the direction of `x(u)` flipped twice when
/// the eye is below the table.
#[test]
fn rolled_camera_meets_the_bar_on_the_fast_path() {
    use fixray::{Camera, Light, Scene, Sphere, Vec3, I16F16};
    let table = scenes::table();
    // From below, the spheres mirrored under the table (so that none is
    // hidden by it) and the light from below.
    let mirrored = table.spheres().map(|sphere| {
        let c = sphere.centre;
        Sphere::new(Vec3::new(c.x, -c.y, c.z), sphere.radius, sphere.albedo)
    });
    let below_light = Light::new(Vec3::lit("-1", "-2", "-1.5"), table.light().ambient);
    let views = [
        (
            ("0", "2.2", "-7"),
            ("0", "0.6", "0"),
            *table.spheres(),
            *table.light(),
        ),
        (
            ("0", "-2.2", "-7"),
            ("0", "-0.6", "0"),
            mirrored,
            below_light,
        ),
    ];
    for (eye, target, spheres, light) in views {
        let camera = Camera::new(
            Vec3::lit(eye.0, eye.1, eye.2),
            Vec3::lit(target.0, target.1, target.2),
            Vec3::lit("0.35", "1", "0"),
            I16F16::lit("40"),
        );
        let scene = Scene::new(camera, table.table().copied(), spheres, light, *table.sky())
            .expect("a valid scene");
        let (width, height) = (160, 120);
        let renderer = Renderer::new(&scene, Size::new(width, height)).unwrap();
        assert!(
            renderer.is_fast(),
            "a rolled camera still takes the fast path"
        );
        let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
        renderer
            .draw(&mut frame)
            .unwrap_or_else(|never| match never {});
        let reference = render_reference(&fixray_tests::ref_scene(&scene), width, height);
        let comparison = compare_rgb565(&frame, &reference);
        print_figures(
            &format!("rolled camera at y = {}, default renderer, 160x120:", eye.1),
            &comparison,
        );
        comparison.assert_holds_bar("rolled camera");
    }
}
