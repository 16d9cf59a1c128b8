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
use fixray::prelude::*;
use fixray::{
    scenes, Camera, ExactRenderer, Light, Renderer, Rgb, Scene, Sky, Sphere, Table, Vec3, I16F16,
    U1F31,
};
use fixray_tests::{compare_rgb565, ref_scene, render_reference, Comparison, FrameBuffer};

/// The exact renderer's frame against the reference.
fn compare<const N: usize>(scene: &Scene<N>, width: u32, height: u32) -> Comparison {
    let renderer = ExactRenderer::new(scene, Size::new(width, height)).expect("valid frame");
    let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
    renderer
        .draw(&mut frame)
        .unwrap_or_else(|never| match never {});
    compare_rgb565(&frame, &render_reference(&ref_scene(scene), width, height))
}

/// The default (scanline-coherent) renderer's frame against the reference,
/// and whether it took its fast path.
fn compare_fast<const N: usize>(scene: &Scene<N>, width: u32, height: u32) -> (Comparison, bool) {
    let renderer = Renderer::new(scene, Size::new(width, height)).expect("valid frame");
    let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
    renderer
        .draw(&mut frame)
        .unwrap_or_else(|never| match never {});
    let reference = render_reference(&ref_scene(scene), width, height);
    (compare_rgb565(&frame, &reference), renderer.is_fast())
}

/// Renders with both renderers, prints the figures, and holds both frames
/// to the bar; returns the exact renderer's figures.
fn holds_bar<const N: usize>(name: &str, scene: &Scene<N>, width: u32, height: u32) -> Comparison {
    let comparison = compare(scene, width, height);
    println!("{name} {width}x{height}:\n{comparison}");
    comparison.assert_holds_bar(name);
    let (fast, took_fast_path) = compare_fast(scene, width, height);
    println!("{name} {width}x{height}, default renderer (fast path: {took_fast_path}):\n{fast}");
    fast.assert_holds_bar(&format!("{name} (default renderer)"));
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

/// Every pixel of a one-sphere scene, core against reference, by the
/// bounds of `fixray_tests::bounds`. Returns (silhouette pixels,
/// of those decided by the bound, pixels in doubt anywhere).
fn grazing_check(name: &str, scene: &Scene<1>, width: u32, height: u32) -> (usize, usize, usize) {
    use fixray_tests::bounds::{check_nearest, sphere_ray};
    let renderer = ExactRenderer::new(scene, Size::new(width, height)).expect("valid frame");
    let reference = ref_scene(scene);
    let sphere = reference.spheres[0];
    let eye = reference.camera.eye;
    let mut hits = vec![false; (width * height) as usize];
    let mut definite = vec![false; (width * height) as usize];
    for row in 0..height {
        for col in 0..width {
            let dir = reference.camera.primary_ray_dir(col, row, width, height);
            let [x, y, z] = renderer.primary_dir(col, row).map(|c| c.to_num::<f64>());
            let ray = sphere_ray(
                eye,
                sphere.centre,
                sphere.radius,
                dir,
                fixray_tests::Vec3::new(x, y, z),
            );
            let core_t = renderer.hit_t(col, row).map(|t| t.to_num::<f64>());
            let index = (row * width + col) as usize;
            definite[index] = check_nearest(core_t, &[ray.expect]).unwrap_or_else(|e| {
                panic!("{name}: pixel ({col}, {row}) of {width}x{height}: {e}; {ray:?}")
            });
            hits[index] = reference.nearest_hit(eye, dir).is_some();
        }
    }
    // A silhouette pixel: its reference decision differs from a 4-neighbour's.
    let at = |col: u32, row: u32| hits[(row * width + col) as usize];
    let mut silhouette = 0;
    let mut decided = 0;
    for row in 0..height {
        for col in 0..width {
            let here = at(col, row);
            let neighbours = [
                (col.wrapping_sub(1), row),
                (col + 1, row),
                (col, row.wrapping_sub(1)),
                (col, row + 1),
            ];
            let edge = neighbours
                .into_iter()
                .any(|(c, r)| c < width && r < height && at(c, r) != here);
            if edge {
                silhouette += 1;
                decided += definite[(row * width + col) as usize] as usize;
            }
        }
    }
    let in_doubt = definite.iter().filter(|&&d| !d).count();
    (silhouette, decided, in_doubt)
}

/// Radii spanning the whole accepted range: every power of two from
/// `RADIUS_MIN` = 2⁻¹⁶ to `RADIUS_MAX` = 1024, odd multiples of `DELTA`,
/// odd decimals in between, and the largest two.
fn every_radius() -> Vec<I16F16> {
    let mut radii: Vec<I16F16> = (0..=26).map(|k| I16F16::from_bits(1 << k)).collect();
    radii.extend([3, 7, 101, 4097].map(I16F16::from_bits));
    radii.extend(
        [
            0.001, 0.1, 0.3333, 0.75, 1.5, 2.5, 7.77, 99.99, 333.33, 1000.5,
        ]
        .map(I16F16::from_num),
    );
    radii.extend([fixray::RADIUS_MAX - I16F16::DELTA, fixray::RADIUS_MAX]);
    radii
}

fn q16(v: fixray_tests::Vec3) -> Vec3 {
    Vec3::new(
        I16F16::from_num(v.x),
        I16F16::from_num(v.y),
        I16F16::from_num(v.z),
    )
}

/// Case 2: grazing rays at the silhouette, at every radius the format
/// allows. For each radius the sphere is seen whole (about a third of a
/// 64×48 frame wide), from a skew direction, around the origin and (where
/// it fits the range) off it; and once more through a 1° view aimed at
/// its silhouette, where the rays graze much closer. Every pixel's hit/miss
/// must be the reference's except where the reference's discriminant is
/// within its derived bound of 0 (`fixray_tests::bounds`; the derivation
/// is in `fixray::sphere`), and every hit's `t` within its bound. Guards
/// against lost bits of `B` or `C` at the ends of the radius range (a tiny
/// sphere's `C` is a few `DELTA`; a huge one's `B²` and `AC` near 10¹³),
/// where a silhouette would grow a halo or lose its rim.
#[test]
fn grazing_rays_at_the_silhouette_at_every_radius() {
    use fixray_tests::Vec3 as F3;
    let axis = F3::new(0.3, 0.2, -1.0).normalized();
    let up = F3::new(0.0, 1.0, 0.0);
    let side = (up - axis * up.dot(axis)).normalized();
    let mut total = (0, 0, 0);
    for radius in every_radius() {
        let r: f64 = radius.to_num();
        let d = (4.0 * r).min(2000.0);
        let half_angle = (r / d).asin().to_degrees();
        let mut placements = vec![F3::new(0.0, 0.0, 0.0)];
        if d / 2.0 + 500.0 <= 1000.0 {
            placements.push(F3::new(-400.0, 300.0, 500.0));
        }
        for origin in placements {
            let centre = q16(origin - axis * (d / 2.0));
            let eye = q16(origin + axis * (d / 2.0));
            let ball = Sphere::new(centre, radius, white());
            let whole = scene(
                Camera::new(
                    eye,
                    centre,
                    Vec3::lit("0", "1", "0"),
                    I16F16::from_num((3.0 * half_angle).min(150.0)),
                ),
                None,
                [ball],
                light(),
            );
            let name = format!("r = {r} at {origin:?}");
            let (silhouette, decided, in_doubt) = grazing_check(&name, &whole, 64, 48);
            assert!(
                silhouette >= 40,
                "{name}: only {silhouette} silhouette pixels"
            );
            assert!(
                decided * 10 >= silhouette * 9,
                "{name}: {decided} of {silhouette} decided"
            );
            // Zoomed on the silhouette point: centre + axis·r²/d + side·r·√(1 − r²/d²).
            let (c, e) = (
                ref_scene(&whole).spheres[0].centre,
                ref_scene(&whole).camera.eye,
            );
            let d_exact = (e - c).length();
            let w = (e - c).normalized();
            let rim = c + w * (r * r / d_exact) + side * (r * (1.0 - (r / d_exact).powi(2)).sqrt());
            let zoom = Scene::new(
                Camera::new(eye, q16(rim), Vec3::lit("0", "1", "0"), I16F16::lit("1")),
                None,
                [ball],
                light(),
                sky(),
            );
            let zoomed = match zoom {
                // For the tiniest radii the rim rounds to a point within a
                // radius of the eye's line of sight; skip where that makes
                // the camera degenerate.
                Ok(zoom) => grazing_check(&format!("{name}, 1° at the rim"), &zoom, 32, 32),
                Err(_) => (0, 0, 0),
            };
            total.0 += silhouette + zoomed.0;
            total.1 += decided + zoomed.1;
            total.2 += in_doubt + zoomed.2;
        }
    }
    println!(
        "silhouette pixels: {}, decided by the bound: {}, pixels in doubt: {}",
        total.0, total.1, total.2
    );
}

/// Case 9: the largest coordinates validation accepts, and the first it
/// refuses. Eye, target, up, centres, table and light all at ±1024
/// exactly, radii of 1024 and 2⁻¹⁶: the scene renders (under overflow
/// checks) and holds to the bar, its spheres alone agree with the
/// reference pixel by pixel within the derived bounds, and one `DELTA`
/// past each limit is refused with `OutOfRange` naming the field. Guards
/// against an off-by-one in the range checks (accepting 1024 + DELTA, or
/// refusing 1024) and against a product that only overflows at the very
/// corner of the accepted range.
#[test]
fn largest_accepted_coordinates_and_first_refused() {
    use fixray::{Field, SceneError, COORD_MAX, RADIUS_MAX, RADIUS_MIN};
    use fixray_tests::bounds::{check_nearest, sphere_ray};
    let (max, min) = (COORD_MAX, -COORD_MAX);
    let past = COORD_MAX + I16F16::DELTA;
    let camera = Camera::new(
        Vec3::new(min, max, min),
        Vec3::new(max, min, max),
        Vec3::new(I16F16::ZERO, max, I16F16::ZERO),
        I16F16::lit("60"),
    );
    let spheres = [
        Sphere::new(Vec3::new(max, min, max), RADIUS_MAX, white()),
        Sphere::new(
            Vec3::new(min, min, max),
            RADIUS_MAX,
            Rgb::lit("0.8", "0.3", "0.2"),
        ),
        Sphere::new(Vec3::new(max, max, max), RADIUS_MIN, white()),
    ];
    let table = Table::new(min, max, white(), Rgb::lit("0.2", "0.2", "0.2"));
    let light = Light::new(Vec3::new(min, max, min), U1F31::ONE);
    let corner = scene(camera, Some(table), spheres, light);
    holds_bar("corner of the range", &corner, 64, 48);

    // The spheres alone, pixel by pixel: hit/miss and t within the bounds.
    let bare = scene(camera, None, spheres, light);
    let (width, height) = (64, 48);
    let renderer = ExactRenderer::new(&bare, Size::new(width, height)).unwrap();
    let reference = ref_scene(&bare);
    let mut hits = 0;
    for row in 0..height {
        for col in 0..width {
            let dir = reference.camera.primary_ray_dir(col, row, width, height);
            let [x, y, z] = renderer.primary_dir(col, row).map(|c| c.to_num::<f64>());
            let dir_core = fixray_tests::Vec3::new(x, y, z);
            let verdicts: Vec<_> = reference
                .spheres
                .iter()
                .map(|s| sphere_ray(reference.camera.eye, s.centre, s.radius, dir, dir_core).expect)
                .collect();
            let core_t = renderer.hit_t(col, row).map(|t| t.to_num::<f64>());
            hits += core_t.is_some() as usize;
            let definite = check_nearest(core_t, &verdicts)
                .unwrap_or_else(|e| panic!("pixel ({col}, {row}): {e}; {verdicts:?}"));
            assert!(definite, "pixel ({col}, {row}) in doubt: {verdicts:?}");
        }
    }
    assert!(hits > 0 && hits < (width * height) as usize, "{hits} hits");

    // One DELTA past each limit, each side: refused, naming the field.
    let refused = |result: Result<Scene<3>, SceneError>, field: Field| match result {
        Err(SceneError::OutOfRange { field: got, limit }) => {
            assert_eq!(got, field, "{limit}");
            let message = result.unwrap_err().to_string();
            assert!(
                message.starts_with(&format!("{field} out of range: must be")),
                "{message}"
            );
        }
        other => panic!("{field}: expected OutOfRange, got {other:?}"),
    };
    let sky = sky();
    for beyond in [past, -past] {
        for axis in 0..3 {
            let set = |mut v: Vec3| {
                *[&mut v.x, &mut v.y, &mut v.z][axis] = beyond;
                v
            };
            let mut c = camera;
            c.eye = set(c.eye);
            refused(
                Scene::new(c, Some(table), spheres, light, sky),
                Field::CameraEye,
            );
            let mut c = camera;
            c.target = set(c.target);
            refused(
                Scene::new(c, Some(table), spheres, light, sky),
                Field::CameraTarget,
            );
            let mut c = camera;
            c.up = set(c.up);
            refused(
                Scene::new(c, Some(table), spheres, light, sky),
                Field::CameraUp,
            );
            for i in 0..3 {
                let mut s = spheres;
                s[i].centre = set(s[i].centre);
                refused(
                    Scene::new(camera, Some(table), s, light, sky),
                    Field::SphereCentre(i),
                );
            }
            let l = Light::new(set(light.toward), light.ambient);
            refused(
                Scene::new(camera, Some(table), spheres, l, sky),
                Field::LightToward,
            );
        }
        let mut t = table;
        t.height = beyond;
        refused(
            Scene::new(camera, Some(t), spheres, light, sky),
            Field::TableHeight,
        );
    }
    let mut t = table;
    t.half_extent = past;
    refused(
        Scene::new(camera, Some(t), spheres, light, sky),
        Field::TableHalfExtent,
    );
    for i in 0..3 {
        for radius in [RADIUS_MAX + I16F16::DELTA, RADIUS_MIN - I16F16::DELTA] {
            let mut s = spheres;
            s[i].radius = radius;
            refused(
                Scene::new(camera, Some(table), s, light, sky),
                Field::SphereRadius(i),
            );
        }
    }
    for fov in [
        fixray::FOV_DEG_MAX + I16F16::DELTA,
        fixray::FOV_DEG_MIN - I16F16::DELTA,
    ] {
        let mut c = camera;
        c.fov_deg = fov;
        refused(
            Scene::new(c, Some(table), spheres, light, sky),
            Field::CameraFovDeg,
        );
    }
}

/// Found while deriving the pipeline's bounds (issue C): a camera whose
/// `up` is as short as validation allows, one `DELTA` = 2⁻¹⁶, at a steep
/// but accepted angle to the view (sin ≈ 0.0053 ≥ 2⁻⁸). The spec's basis
/// depends only on `up`'s direction, so this is the picture of
/// `up = (0, 1, 0)`, which the core traces exactly (240×240: 100 % of
/// pixels equal, `|D̃ − D|` ≈ 400 `DELTA`). But the core truncated
/// `up × f` to Q32 before normalising it (`camera.rs`, `Basis::new`), and
/// here `|up × f|` ≈ 2⁻¹⁶·0.0053 ≈ 350 `DELTA`: `r` and `u` lose their
/// direction by ~10⁻³, `|D̃ − D|` reaches 1.0·10⁻³ at the corners, and the
/// frame missed the bar (96×96: 96.8 % equal; 240×240: 96.6 %). The same
/// holds, less, for `|target − eye|` < 1, whose length is rooted to one
/// `DELTA` absolute. Guards against a camera basis worse than the range
/// analysis allows for a valid scene. It failed until `Basis::new`
/// normalised `up` before the cross product; kept as a regression case.
#[test]
fn shortest_up_vector_keeps_the_camera_basis_precise() {
    let short_up = Vec3::new(I16F16::ZERO, I16F16::DELTA, I16F16::ZERO);
    let camera = Camera::new(
        Vec3::lit("0", "6", "0"),
        Vec3::lit("0.03", "0", "0.01"),
        short_up,
        I16F16::lit("40"),
    );
    let short = scenes::table()
        .with_camera(camera)
        .expect("validation accepts it");
    holds_bar("shortest up", &short, 96, 96);
    let renderer = ExactRenderer::new(&short, Size::new(240, 240)).unwrap();
    let reference = ref_scene(&short);
    let worst = [(0, 0), (239, 0), (0, 239), (239, 239)]
        .into_iter()
        .map(|(col, row)| {
            let dir = reference.camera.primary_ray_dir(col, row, 240, 240);
            let [x, y, z] = renderer.primary_dir(col, row).map(|c| c.to_num::<f64>());
            (fixray_tests::Vec3::new(x, y, z) - dir).length()
        })
        .fold(0.0, f64::max);
    // The same view with up = (0, 1, 0) is within ~400 DELTA (1e-7).
    assert!(worst < 1e-6, "|D̃ − D| = {worst:e} at a corner");
}
