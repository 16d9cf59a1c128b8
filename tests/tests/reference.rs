//! Self-tests of the f64 reference tracer against numbers worked out by hand
//! from the spec, so that the accuracy tests rest on something checked.

use embedded_graphics::pixelcolor::Rgb888;
use fixray_tests::{
    reference::{quantize, sphere_roots, RefSphere},
    render_reference, RefMaterial, RefScene, Surface, Vec3,
};

/// Tolerance for f64 results of a handful of operations on values of order
/// 1–10: a few ulps (2.2e-16 relative each) is far below this.
const F64_TOL: f64 = 1e-12;

fn straight_down_from(x: f64, z: f64) -> (Vec3, Vec3) {
    (Vec3::new(x, 3.0, z), Vec3::new(0.0, -1.0, 0.0))
}

/// A scene holding only the unit sphere at the origin.
fn unit_sphere_scene() -> RefScene {
    RefScene {
        table: None,
        spheres: vec![RefSphere {
            centre: Vec3::new(0.0, 0.0, 0.0),
            radius: 1.0,
            albedo: Vec3::new(1.0, 1.0, 1.0),
            material: RefMaterial::PLAIN,
        }],
        ..RefScene::table()
    }
}

#[test]
fn centre_pixel_of_240_square_hits_red_sphere() {
    let scene = RefScene::table();
    let pixel = scene.trace_pixel(120, 120, 240, 240);
    assert_eq!(pixel.id.surface, Surface::Sphere(0));
    // The hit lies on the camera side of the sphere: its distance from the
    // eye is between |eye − centre| − r and |eye − centre|.
    let dir = scene.camera.primary_ray_dir(120, 120, 240, 240);
    let dist = pixel.t.unwrap() * dir.length();
    let centre_dist = (scene.spheres[0].centre - scene.camera.eye).length();
    assert!(
        dist >= centre_dist - 1.0 && dist <= centre_dist,
        "dist {dist}"
    );
}

#[test]
fn middle_of_odd_frame_looks_along_forward() {
    let scene = RefScene::table();
    // In a 3×3 frame, pixel (1, 1) has screen coordinates exactly (0, 0).
    let dir = scene.camera.primary_ray_dir(1, 1, 3, 3);
    let forward = Vec3::new(0.0, -1.6, 7.0).normalized();
    assert!((dir - forward).length() < F64_TOL, "{dir:?}");
    // r = normalize(up × f) must point to +x, u must point mostly up.
    let right_edge = scene.camera.primary_ray_dir(2, 1, 3, 3);
    assert!(right_edge.x > 0.0);
    let top_edge = scene.camera.primary_ray_dir(1, 0, 3, 3);
    assert!(top_edge.y > dir.y);
}

#[test]
fn top_row_is_sky_with_zenith_colour() {
    let scene = RefScene::table();
    for col in [0, 120, 239] {
        let pixel = scene.trace_pixel(col, 0, 240, 240);
        assert_eq!(pixel.id.surface, Surface::Sky);
        assert_eq!(pixel.t, None);
        // Row 0 is the zenith exactly: 0.30·255 = 76.5, 0.50·255 = 127.5,
        // 0.90·255 = 229.5 (all exact in f64), rounded half away from zero.
        assert_eq!(pixel.rgb, Rgb888::new(77, 128, 230));
    }
}

#[test]
fn bottom_row_without_table_is_horizon_colour() {
    let scene = RefScene {
        table: None,
        ..RefScene::table()
    };
    // The bottom-left ray dips below y = 0 long before it gets near a sphere.
    let pixel = scene.trace_pixel(0, 239, 240, 240);
    assert_eq!(pixel.id.surface, Surface::Sky);
    // Row H−1 is the horizon: 0.85·255 = 216.75, 0.90·255 = 229.5, 255.
    assert_eq!(pixel.rgb, Rgb888::new(217, 230, 255));
}

#[test]
fn one_row_frame_sky_is_zenith() {
    let scene = RefScene::table();
    assert_eq!(scene.sky_colour(0, 1), scene.sky.zenith);
}

#[test]
fn straight_down_rays_get_checker_parity_with_floor() {
    let scene = RefScene::table();
    // (x, z, expected): floor, not truncation, decides on negative x or z.
    let cases = [
        (2.5, 0.5, Surface::TableEven),  // 2 + 0
        (-0.5, 2.5, Surface::TableOdd),  // −1 + 2 (truncation would say even)
        (3.5, -2.5, Surface::TableEven), // 3 − 3 (truncation would say odd)
        (-4.5, -3.5, Surface::TableOdd), // −5 − 4
    ];
    for (x, z, expected) in cases {
        let (origin, dir) = straight_down_from(x, z);
        let hit = scene.nearest_hit(origin, dir).expect("table");
        assert_eq!(hit.surface, expected, "at ({x}, {z})");
        assert_eq!(hit.t, 3.0);
        assert_eq!(hit.normal, Vec3::new(0.0, 1.0, 0.0));
    }
}

#[test]
fn table_ends_at_ten_inclusive() {
    let scene = RefScene::table();
    let (origin, dir) = straight_down_from(10.0, -10.0);
    assert!(scene.nearest_hit(origin, dir).is_some());
    let (origin, dir) = straight_down_from(10.0 + 1e-9, 0.5);
    assert_eq!(scene.nearest_hit(origin, dir), None);
    let (origin, dir) = straight_down_from(0.5, -10.5);
    assert_eq!(scene.nearest_hit(origin, dir), None);
}

#[test]
fn lit_table_shades_by_hand() {
    let scene = RefScene::table();
    // n·L = 2/√7.25 = 0.742781; k_a + (1 − k_a)·n·L = 0.781364.
    // Odd: 0.2·0.781364·255 = 39.85 → 40. Even: 0.9·0.781364·255 = 179.32 → 179.
    for (x, z, expected) in [(-0.5, 2.5, 40), (3.5, -2.5, 179)] {
        let (origin, dir) = straight_down_from(x, z);
        let hit = scene.nearest_hit(origin, dir).unwrap();
        let (colour, shadowed) = scene.shade(&hit);
        assert!(!shadowed, "at ({x}, {z})");
        assert_eq!(quantize(colour), Rgb888::new(expected, expected, expected));
    }
}

#[test]
fn table_point_behind_red_sphere_is_shadowed() {
    let scene = RefScene::table();
    // From (1, 0, 1.5), v = centre − P = (−1, 1, −1.5): |v|² = 4.25 and
    // v·(−1, 2, −1.5) = 5.25, so the light ray passes the red centre at
    // dist² = 4.25 − 5.25²/7.25 = 0.448 < r² = 1. The point is 1.80 from the
    // sphere's vertical axis, so a ray from straight above reaches it.
    let (origin, dir) = straight_down_from(1.0, 1.5);
    let hit = scene.nearest_hit(origin, dir).unwrap();
    assert_eq!(hit.surface, Surface::TableEven); // 1 + 1
    let (colour, shadowed) = scene.shade(&hit);
    assert!(shadowed);
    // Ambient only: 0.9·0.15·255 = 34.425 → 34.
    assert_eq!(quantize(colour), Rgb888::new(34, 34, 34));
}

#[test]
fn shadow_test_skips_only_the_hit_sphere() {
    let scene = RefScene::table();
    // (0.5, 0, 0.75) = red centre − 0.5·(−1, 2, −1.5): the light ray from it
    // goes through the red sphere's centre.
    let under_red = Vec3::new(0.5, 0.0, 0.75);
    assert!(scene.light_blocked(under_red, Surface::TableEven));
    assert!(!scene.light_blocked(under_red, Surface::Sphere(0)));
    assert!(scene.light_blocked(under_red, Surface::Sphere(1)));
}

#[test]
fn ray_sphere_roots_match_closed_form() {
    let origin_sphere = Vec3::new(0.0, 0.0, 0.0);
    // Non-unit direction (0, 0, 2) from (0, 0, −5): A = 4, B = −10, C = 24,
    // B² − AC = 4, t = (10 ∓ 2)/4 = 2 and 3 (all exact in f64).
    let roots = sphere_roots(
        Vec3::new(0.0, 0.0, -5.0),
        Vec3::new(0.0, 0.0, 2.0),
        origin_sphere,
        1.0,
    );
    assert_eq!(roots, Some((2.0, 3.0)));

    // Offset by 0.6: the chord's half-length is √(1 − 0.36) = 0.8, so the
    // unit-direction ray from z = −5 enters at t = 5 − 0.8 = 4.2.
    let scene = unit_sphere_scene();
    let hit = scene
        .nearest_hit(Vec3::new(0.6, 0.0, -5.0), Vec3::new(0.0, 0.0, 1.0))
        .unwrap();
    assert!((hit.t - 4.2).abs() < F64_TOL, "t = {}", hit.t);
    assert!((hit.normal - Vec3::new(0.6, 0.0, -0.8)).length() < F64_TOL);

    // Past the edge (1.5 > r) the line misses.
    let miss = scene.nearest_hit(Vec3::new(1.5, 0.0, -5.0), Vec3::new(0.0, 0.0, 1.0));
    assert_eq!(miss, None);
}

#[test]
fn primary_hit_needs_t_strictly_positive() {
    let scene = unit_sphere_scene();
    // From the centre, t_near = −1 is behind: the far root t = 1 is taken.
    let hit = scene
        .nearest_hit(Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 1.0))
        .unwrap();
    assert_eq!(hit.t, 1.0);
    // Sphere wholly behind the origin: both roots negative, no hit.
    let behind = scene.nearest_hit(Vec3::new(0.0, 0.0, 5.0), Vec3::new(0.0, 0.0, 1.0));
    assert_eq!(behind, None);
}

#[test]
fn standard_frame_shows_every_object_and_shadows() {
    let frame = render_reference(&RefScene::table(), 240, 240);
    let count = |want: Surface| {
        frame
            .pixels()
            .iter()
            .filter(|pixel| pixel.id.surface == want)
            .count()
    };
    for surface in [
        Surface::Sky,
        Surface::TableEven,
        Surface::TableOdd,
        Surface::Sphere(0),
        Surface::Sphere(1),
        Surface::Sphere(2),
    ] {
        assert!(count(surface) > 0, "{surface:?} not visible");
    }
    // The red sphere is the biggest and nearest-to-centre object.
    assert!(count(Surface::Sphere(0)) > count(Surface::Sphere(1)));
    // Shadows fall toward +x, +z, partly in view (e.g. the blue sphere's,
    // centred on (2.15, 0, −0.425), in front of the red sphere).
    let shadowed_table = frame
        .pixels()
        .iter()
        .filter(|p| p.id.shadowed && matches!(p.id.surface, Surface::TableEven | Surface::TableOdd))
        .count();
    assert!(shadowed_table > 0);
    // t is present exactly for hits, and positive.
    for pixel in frame.pixels() {
        match pixel.id.surface {
            Surface::Sky => assert_eq!(pixel.t, None),
            _ => assert!(pixel.t.is_some_and(|t| t > 0.0)),
        }
    }
}
