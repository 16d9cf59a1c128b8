//! The hard-case catalogue (issue C), scene level: scenes built to break
//! fixed point, each traced by the core and by the f64 reference.
//!
//! "Right" here is the accuracy bar of the standard scene: ≥ 99.5 % of
//! pixels exactly equal in Rgb565, and no pixel more than one Rgb565 step
//! off unless it lies within one pixel of a boundary in the reference (a
//! boundary pixel may legitimately flip: the core's ray lands within a few
//! 2⁻³² of the reference's, and either side of an edge can be hit). Cases
//! that the kernels decide exactly are in `intersections.rs`.

use embedded_graphics::pixelcolor::Rgb565;
use embedded_graphics::prelude::*;
use fixray::{
    scenes, Camera, ExactRenderer, Light, Rgb, Scene, Sky, Sphere, Table, Vec3, I16F16, U1F31,
};
use fixray_tests::{compare_rgb565, ref_scene, render_reference, Comparison, FrameBuffer};

const EXACT_PERCENT_MIN: f64 = 99.5;

fn compare<const N: usize>(scene: &Scene<N>, width: u32, height: u32) -> Comparison {
    let renderer = ExactRenderer::new(scene, Size::new(width, height)).expect("valid frame");
    let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
    renderer
        .draw(&mut frame)
        .unwrap_or_else(|never| match never {});
    compare_rgb565(&frame, &render_reference(&ref_scene(scene), width, height))
}

/// Renders, prints the figures, and holds the frame to the bar.
fn holds_bar<const N: usize>(name: &str, scene: &Scene<N>, width: u32, height: u32) -> Comparison {
    let comparison = compare(scene, width, height);
    println!("{name} {width}x{height}:\n{comparison}");
    assert_eq!(comparison.off_away_from_boundary, 0, "{name}: {comparison}");
    assert!(
        comparison.exact_percent() >= EXACT_PERCENT_MIN,
        "{name}: {comparison}"
    );
    comparison
}

fn white() -> Rgb {
    Rgb::lit("0.9", "0.9", "0.9")
}

fn sky() -> Sky {
    *scenes::table().sky()
}

fn light() -> Light {
    *scenes::table().light()
}

fn table() -> Option<Table> {
    scenes::table().table().copied()
}

fn camera(eye: Vec3, target: Vec3, fov_deg: &str) -> Camera {
    Camera::new(eye, target, Vec3::lit("0", "1", "0"), I16F16::lit(fov_deg))
}

fn scene<const N: usize>(
    camera: Camera,
    table: Option<Table>,
    spheres: [Sphere; N],
    light: Light,
) -> Scene<N> {
    Scene::new(camera, table, spheres, light, sky()).expect("a valid hard case")
}

/// Case 6: The eye inside a sphere: every ray starts inside (C < 0), so the
/// far root is the hit; a sign slip in the root choice shows nothing.
#[test]
fn camera_inside_a_sphere() {
    let ball = Sphere::new(Vec3::lit("0", "1", "0"), I16F16::lit("1"), white());
    let inside = scene(
        camera(
            Vec3::lit("0.2", "1.1", "-0.5"),
            Vec3::lit("0", "1", "1"),
            "90",
        ),
        table(),
        [ball],
        light(),
    );
    holds_bar("inside", &inside, 96, 72);
    // Every reference pixel is the sphere's inside: the eye sees nothing else.
    let reference = render_reference(&ref_scene(&inside), 96, 72);
    assert!((0..72).all(|row| (0..96)
        .all(|col| reference.get(col, row).id.surface == fixray_tests::Surface::Sphere(0))));
}

/// Case 7: A sphere wholly behind the camera is never drawn; one straddling the
/// eye's plane is drawn only where it lies in front. The eye sits at an
/// integer z one unit above the table with a 90° view, so some pixel
/// centres land exactly on checker lines (z = −4 + 72/(2j − 71) is an
/// integer for rows 36, 37 and 40): there the parity is a tie that either
/// side may take, and the boundary rule must (and does) cover it.
#[test]
fn spheres_behind_and_straddling_the_eye() {
    let eye = Vec3::lit("0", "1", "-4");
    let behind = Sphere::new(
        Vec3::lit("0", "1", "-6"),
        I16F16::lit("1.5"),
        Rgb::lit("1", "0", "0"),
    );
    let straddling = Sphere::new(
        Vec3::lit("1.2", "1", "-4"),
        I16F16::lit("1"),
        Rgb::lit("0", "1", "0"),
    );
    let hard = scene(
        camera(eye, Vec3::lit("0", "1", "0"), "90"),
        table(),
        [behind, straddling],
        light(),
    );
    holds_bar("behind+straddling", &hard, 96, 72);
}

/// Case 8: A tiny sphere (radius 4 DELTA, seen from 0.002 away with a 1° view)
/// and a huge one (radius 1024, a planet under the table).
#[test]
fn tiny_and_huge_spheres() {
    let tiny = Sphere::new(Vec3::lit("0", "1", "0"), I16F16::DELTA * 4, white());
    let near_tiny = scene(
        camera(Vec3::lit("0", "1", "-0.002"), Vec3::lit("0", "1", "0"), "1"),
        None,
        [tiny],
        light(),
    );
    holds_bar("tiny", &near_tiny, 64, 48);

    let planet = Sphere::new(
        Vec3::lit("0", "-1024", "0"),
        I16F16::lit("1024"),
        Rgb::lit("0.3", "0.5", "0.2"),
    );
    let ball = Sphere::new(Vec3::lit("0", "1", "0"), I16F16::lit("1"), white());
    let huge = scene(
        camera(Vec3::lit("0", "2", "-8"), Vec3::lit("0", "0.5", "0"), "60"),
        None,
        [planet, ball],
        light(),
    );
    holds_bar("planet", &huge, 96, 72);
}

/// Case 11: The narrowest (1°) and widest (150°) fields of view: `h` spans
/// 0.0087 to 3.73, and at 150° `|D|` reaches its largest.
#[test]
fn narrow_and_wide_fields_of_view() {
    let spheres = *scenes::table().spheres();
    for (fov_deg, target) in [
        ("1", Vec3::lit("0", "1", "0")),
        ("150", Vec3::lit("0", "0.6", "0")),
    ] {
        let hard = scene(
            camera(Vec3::lit("0", "2.2", "-7"), target, fov_deg),
            table(),
            spheres,
            light(),
        );
        holds_bar(&format!("fov {fov_deg}"), &hard, 96, 72);
    }
}

/// Case 12: The seed's own case: a unit sphere at the origin (Po − centre = Po),
/// seen head on.
#[test]
fn seed_sphere_at_the_origin() {
    let ball = Sphere::new(Vec3::lit("0", "0", "0"), I16F16::lit("1"), white());
    let seed = scene(
        camera(Vec3::lit("0", "0", "-5"), Vec3::lit("0", "0", "0"), "40"),
        None,
        [ball],
        light(),
    );
    holds_bar("seed", &seed, 96, 72);
}

/// Case 13: Two spheres touching: along the contact the two `t` are nearly equal
/// and the ordering decides the pixel.
#[test]
fn two_touching_spheres() {
    let left = Sphere::new(
        Vec3::lit("-1", "1", "0"),
        I16F16::lit("1"),
        Rgb::lit("0.9", "0.2", "0.2"),
    );
    let right = Sphere::new(
        Vec3::lit("1", "1", "0"),
        I16F16::lit("1"),
        Rgb::lit("0.2", "0.2", "0.9"),
    );
    let hard = scene(
        camera(
            Vec3::lit("0.3", "1.5", "-6"),
            Vec3::lit("0", "1", "0"),
            "40",
        ),
        table(),
        [left, right],
        light(),
    );
    holds_bar("touching", &hard, 96, 72);
}

/// Case 14: A light parallel to the table: `n·L = L.y = 0` for the table, and
/// shadow rays run level with it.
#[test]
fn light_parallel_to_the_table() {
    let level = Light::new(Vec3::lit("-1", "0", "-1"), U1F31::lit("0.15"));
    let hard = scene(
        *scenes::table().camera(),
        table(),
        *scenes::table().spheres(),
        level,
    );
    holds_bar("level light", &hard, 96, 72);
}

/// Case 15: Rows and columns at the image edges, for odd and even sizes: the
/// pixel-centre offsets `2i + 1 − W` are odd for even W and even for odd W.
#[test]
fn odd_and_even_frame_sizes() {
    let standard = scenes::table();
    for (width, height) in [(95, 71), (96, 71), (95, 72), (97, 97)] {
        holds_bar("table", &standard, width, height);
    }
    // The degenerate sizes render and agree pixel for pixel at the centre.
    for (width, height) in [(1, 1), (2, 1), (1, 2), (3, 3)] {
        let comparison = compare(&standard, width, height);
        println!("table {width}x{height}:\n{comparison}");
        assert_eq!(comparison.off_away_from_boundary, 0);
    }
}

/// Case 4: Far hits near the horizon: a low eye over the largest table, where
/// `t` grows toward the format's limit and `N·V` shrinks.
#[test]
fn far_hits_near_the_horizon() {
    let big = Table::new(
        I16F16::ZERO,
        I16F16::lit("1024"),
        white(),
        Rgb::lit("0.2", "0.2", "0.2"),
    );
    let ball = Sphere::new(Vec3::lit("0", "1", "0"), I16F16::lit("1"), white());
    let hard = scene(
        camera(
            Vec3::lit("0", "0.25", "-6"),
            Vec3::lit("0", "0.25", "0"),
            "30",
        ),
        Some(big),
        [ball],
        light(),
    );
    // Near the horizon the checker squares shrink below a pixel, so the
    // boundary map covers those rows and the exact share is not meaningful
    // there; the no-speckle rule still holds everywhere.
    let comparison = compare(&hard, 96, 72);
    println!("horizon 96x72:\n{comparison}");
    assert_eq!(comparison.off_away_from_boundary, 0, "{comparison}");
}

/// Renders `scene` with the core and the reference and checks the
/// no-speckle rule, plus that pixel `(col, row)` is exactly the
/// reference's. For axis-aligned cameras whose pixel centres land exactly
/// on checker lines, the exact share is not meaningful (each such centre
/// is a parity tie that either side may take, a whole column of them), so
/// it is printed, not held to 99.5 %.
fn no_speckles_and_exact_at<const N: usize>(
    name: &str,
    scene: &Scene<N>,
    size: u32,
    (col, row): (u32, u32),
) -> fixray_tests::RefPixel {
    let comparison = compare(scene, size, size);
    println!("{name} {size}x{size}:\n{comparison}");
    assert_eq!(comparison.off_away_from_boundary, 0, "{name}: {comparison}");
    let renderer = ExactRenderer::new(scene, Size::new(size, size)).unwrap();
    let mut frame = FrameBuffer::new(size, size, Rgb565::BLACK);
    renderer
        .draw(&mut frame)
        .unwrap_or_else(|never| match never {});
    let reference = render_reference(&ref_scene(scene), size, size);
    let expected = *reference.get(col, row);
    assert_eq!(
        frame.get(col, row),
        Some(expected.rgb565()),
        "{name} at ({col}, {row})"
    );
    expected
}

/// Case 10: direction components exactly zero. With odd sizes and a
/// camera looking straight along +z, the middle column has `D.x = 0` and
/// the middle row `D.y = 0` exactly (`2i + 1 − W = 0`), so the centre ray
/// is `D = f = (0, 0, 1)`: parallel to the table (`N·V = 0`), straight at
/// a sphere centre.
#[test]
fn direction_components_exactly_zero() {
    let ball = Sphere::new(Vec3::lit("0", "1", "3"), I16F16::lit("0.5"), white());
    let level = scene(
        camera(Vec3::lit("0", "1", "-5"), Vec3::lit("0", "1", "0"), "40"),
        table(),
        [ball],
        light(),
    );
    let renderer = ExactRenderer::new(&level, Size::new(97, 97)).unwrap();
    let [x, y, _] = renderer.primary_dir(48, 48);
    assert_eq!((x, y), (fixray::I32F32::ZERO, fixray::I32F32::ZERO));
    let centre = no_speckles_and_exact_at("zero components", &level, 97, (48, 48));
    assert_eq!(centre.id.surface, fixray_tests::Surface::Sphere(0));
}

/// Case 5: the contact point of a resting sphere, seen from under the
/// table. Table points around the contact send shadow rays that start just
/// outside the sphere and head into it (C ≈ 0, B < 0), where a rounding
/// slip would light a point the reference shadows. Shadow rays from a
/// sphere's own surface skip that sphere by the spec, so self-intersection
/// ("acne") cannot arise there.
#[test]
fn contact_point_of_a_resting_sphere() {
    let resting = Sphere::new(Vec3::lit("0", "1", "0"), I16F16::lit("1"), white());
    let from_below = scene(
        camera(Vec3::lit("0", "-2", "-2"), Vec3::lit("0", "0", "0"), "40"),
        table(),
        [resting],
        light(),
    );
    // The centre pixel of an odd frame looks exactly at the target: the
    // contact point.
    let contact = no_speckles_and_exact_at("contact from below", &from_below, 97, (48, 48));
    // Table and sphere meet there: both are hit at t = 2√2, a tie in exact
    // arithmetic, and the core shows what the reference shows (the
    // sphere's underside, in ambient light). The exact contact decision
    // (C = 0, B < 0 counts as shadowed) is pinned in intersections.rs.
    let t = contact.t.expect("the contact point is hit");
    assert!((t - 8f64.sqrt()).abs() < 1e-9, "{contact:?}");
}
