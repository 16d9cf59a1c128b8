//! Highlights and mirrors (`fixray::Material`, feature `materials`) held
//! to the f64 reference: both renderers, on `chrome`, `glossy-table` and
//! `highlights` and on hard cases, with the bar of `accuracy.rs`. A pixel on a mirror
//! carries what its reflection shows in its reference id, so an edge seen
//! in the reflection (object, checker parity or shadow) is a boundary too.
//!
//! Run with `cargo test -p fixray-tests --test materials -- --nocapture`
//! for the figures.

use embedded_graphics::pixelcolor::{Rgb565, RgbColor};
use embedded_graphics::prelude::*;
use fixray::prelude::*;
use fixray::{
    scenes, Camera, ExactRenderer, Field, Light, Material, Renderer, Rgb, Scene, SceneError, Sky,
    Sphere, Table, Vec3, I16F16, U1F31,
};
use fixray_tests::compare::near_boundary_map;
use fixray_tests::{
    compare_rgb565, ref_scene, render_reference, Comparison, FrameBuffer, RefFrame, Surface,
};

fn draw<const N: usize>(
    scene: &Scene<N>,
    (width, height): (u32, u32),
    exact: bool,
) -> FrameBuffer<Rgb565> {
    let size = Size::new(width, height);
    let mut frame = FrameBuffer::new(width, height, Rgb565::BLACK);
    let drawn = if exact {
        ExactRenderer::new(scene, size).unwrap().draw(&mut frame)
    } else {
        Renderer::new(scene, size).unwrap().draw(&mut frame)
    };
    drawn.unwrap_or_else(|never| match never {});
    frame
}

/// Both renderers against the reference; returns the reference frame.
fn check<const N: usize>(what: &str, scene: &Scene<N>, size: (u32, u32)) -> RefFrame {
    let reference = render_reference(&ref_scene(scene), size.0, size.1);
    for exact in [true, false] {
        let comparison: Comparison = compare_rgb565(&draw(scene, size, exact), &reference);
        let label = format!(
            "{what} {}x{} ({})",
            size.0,
            size.1,
            if exact { "exact" } else { "default" }
        );
        println!("{label}\n{comparison}");
        comparison.assert_holds_bar(&label);
    }
    reference
}

#[test]
fn chrome_and_glossy_table_hold_the_bar() {
    for size in [(240, 240), (160, 80)] {
        let chrome = check("chrome", &scenes::CHROME, size);
        // The mirrors show the table, the other spheres and the sky.
        let seen: Vec<_> = chrome
            .pixels()
            .iter()
            .filter_map(|pixel| pixel.id.reflected)
            .map(|(surface, _)| surface)
            .collect();
        for surface in [
            Surface::Sky,
            Surface::TableEven,
            Surface::TableOdd,
            Surface::Sphere(1),
            Surface::Sphere(2),
        ] {
            assert!(seen.contains(&surface), "chrome's mirrors miss {surface:?}");
        }
        let glossy = check("glossy-table", &scenes::GLOSSY_TABLE, size);
        let reflects_a_sphere = glossy.pixels().iter().any(|pixel| {
            matches!(pixel.id.surface, Surface::TableEven | Surface::TableOdd)
                && matches!(pixel.id.reflected, Some((Surface::Sphere(_), _)))
        });
        assert!(reflects_a_sphere, "the glossy table reflects no sphere");
    }
}

/// `highlights`' caps are shaded from the pixel loop's state refined
/// (`scan/highlight.rs`), not traced: both renderers hold the bar, the
/// default traces only the cap pixels outside that one's formats (a root
/// under 1/4, the silhouette's outer ring), under 2 % of the frame, and
/// differs from the exact path's frame only by a step where a channel is
/// near a rounding threshold.
#[test]
fn highlights_are_stepped_and_hold_the_bar() {
    for (width, height) in [(240, 240), (160, 80)] {
        check("highlights", &scenes::HIGHLIGHTS, (width, height));
        let renderer = Renderer::new(&scenes::HIGHLIGHTS, Size::new(width, height)).unwrap();
        let traced = renderer.traced_pixels();
        println!("highlights {width}x{height}: {traced} pixels traced");
        assert!(traced * 50 <= width * height, "{traced} traced");
        let (fast, exact) = (
            draw(&scenes::HIGHLIGHTS, (width, height), false),
            draw(&scenes::HIGHLIGHTS, (width, height), true),
        );
        let mut differ = 0;
        for row in 0..height {
            for col in 0..width {
                let (a, b) = (fast.get(col, row).unwrap(), exact.get(col, row).unwrap());
                let step = |x: u8, y: u8| x.abs_diff(y) <= 1;
                assert!(
                    step(a.r(), b.r()) && step(a.g(), b.g()) && step(a.b(), b.b()),
                    "({col}, {row}): {a:?} against {b:?}"
                );
                differ += usize::from(a != b);
            }
        }
        println!("highlights {width}x{height}: {differ} pixels differ from the exact path's");
    }
}

/// `chrome`'s mirror pixels are shaded from the pixel loop's state and
/// their bounce traced in 32-bit forms (`scan/mirror.rs`), not traced
/// whole: the default renderer traces under 2 % of the frame (the mirrors'
/// outermost ring and what has no stepped form), and where its pixel is
/// more than one Rgb565 step from the exact path's, the reference has a
/// boundary (of what the pixel or its reflection shows) within a pixel.
#[test]
fn mirrors_are_stepped_and_near_the_exact_path() {
    for (width, height) in [(240, 240), (160, 80)] {
        let size = Size::new(width, height);
        let renderer = Renderer::new(&scenes::CHROME, size).unwrap();
        let traced = renderer.traced_pixels();
        println!("chrome {width}x{height}: {traced} pixels traced");
        assert!(traced * 50 <= width * height, "{traced} traced");
        let (fast, exact) = (
            draw(&scenes::CHROME, (width, height), false),
            draw(&scenes::CHROME, (width, height), true),
        );
        let reference = render_reference(&ref_scene(&scenes::CHROME), width, height);
        let near = near_boundary_map(&reference);
        let (mut differ, mut far) = (0, 0);
        for row in 0..height {
            for col in 0..width {
                let (a, b) = (fast.get(col, row).unwrap(), exact.get(col, row).unwrap());
                let step = |x: u8, y: u8| x.abs_diff(y) <= 1;
                let within = step(a.r(), b.r()) && step(a.g(), b.g()) && step(a.b(), b.b());
                let at_edge = near[(row * width + col) as usize];
                assert!(within || at_edge, "({col}, {row}): {a:?} against {b:?}");
                differ += usize::from(a != b);
                far += usize::from(!within);
            }
        }
        println!(
            "chrome {width}x{height}: {differ} pixels differ from the exact path's, {far} by more than a step"
        );
    }
}

/// One sphere with `material` on a plain table, nothing that can shadow
/// it (so the default renderer steps it, `scan/glint.rs`), lit from
/// `light`, through a `fov`° lens.
fn lone(material: Material, light: Vec3, fov: I16F16) -> Scene<1> {
    Scene::new(
        Camera::new(
            Vec3::lit("0", "1.5", "-5"),
            Vec3::lit("0", "1", "0"),
            Vec3::lit("0", "1", "0"),
            fov,
        ),
        Some(Table::new(
            I16F16::ZERO,
            I16F16::lit("6"),
            Rgb::lit("0.9", "0.9", "0.9"),
            Rgb::lit("0.1", "0.1", "0.1"),
        )),
        [Sphere::new(
            Vec3::lit("0", "1.2", "0"),
            I16F16::lit("1"),
            Rgb::lit("0.2", "0.5", "0.8"),
        )
        .with_material(material)],
        Light::new(light, U1F31::lit("0.15")),
        Sky::new(Rgb::lit("0.3", "0.5", "0.9"), Rgb::lit("0.85", "0.9", "1")),
    )
    .unwrap()
}

/// Highlights where the stepped shading refuses pixels: a light from
/// behind the sphere puts the highlight on its rim, where the root is
/// under 1/4 (those pixels are traced); a 120° lens on a 320×80 panel
/// takes `A` toward its limit at the corners. Both renderers hold the bar
/// on both, and the first traces some pixels but not many.
#[test]
fn highlights_at_the_rim_and_through_a_wide_lens_hold_the_bar() {
    let sharp = Material::new(U1F31::lit("0.9"), 60, U1F31::ZERO);
    let behind = lone(sharp, Vec3::lit("0", "0.6", "1"), I16F16::lit("40"));
    check("a highlight at the rim", &behind, (240, 240));
    let traced = Renderer::new(&behind, Size::new(240, 240))
        .unwrap()
        .traced_pixels();
    println!("a highlight at the rim: {traced} pixels traced");
    assert!(traced > 0 && traced * 50 < 240 * 240, "{traced} traced");
    let wide = lone(sharp, Vec3::lit("-1", "2", "-1.5"), I16F16::lit("120"));
    check("a highlight through a 120° lens", &wide, (320, 80));
}

/// A scene of plain spheres draws the same frame whatever the feature:
/// every surface plain is the diffuse path, bit for bit, and `table`'s
/// checksum is the one `golden.rs` holds. Here: a sphere with a material
/// whose terms are zero is plain, and draws as the plain sphere does.
#[test]
fn a_zero_material_is_plain() {
    let zero = Material::new(U1F31::ZERO, 200, U1F31::ZERO);
    assert!(zero.is_plain());
    let plain = scenes::TABLE;
    let mut spheres = *plain.spheres();
    spheres[0] = spheres[0].with_material(zero);
    let same = Scene::new(
        *plain.camera(),
        plain.table().copied(),
        spheres,
        *plain.light(),
        *plain.sky(),
    )
    .unwrap();
    for exact in [true, false] {
        assert_eq!(
            draw(&same, (96, 96), exact).pixels(),
            draw(&plain, (96, 96), exact).pixels()
        );
    }
}

fn one_sphere(material: Material, table: Option<Material>) -> Result<Scene<2>, SceneError> {
    Scene::new(
        Camera::new(
            Vec3::lit("0", "1.5", "-5"),
            Vec3::lit("0", "0.8", "0"),
            Vec3::lit("0", "1", "0"),
            I16F16::lit("40"),
        ),
        table.map(|material| {
            Table::new(
                I16F16::ZERO,
                I16F16::lit("6"),
                Rgb::lit("0.9", "0.9", "0.9"),
                Rgb::lit("0.1", "0.1", "0.1"),
            )
            .with_material(material)
        }),
        [
            Sphere::new(
                Vec3::lit("0", "1", "0"),
                I16F16::lit("1"),
                Rgb::lit("0.3", "0.3", "0.35"),
            )
            .with_material(material),
            Sphere::new(
                Vec3::lit("1.6", "0.4", "-0.9"),
                I16F16::lit("0.4"),
                Rgb::lit("0.9", "0.2", "0.1"),
            ),
        ],
        Light::new(Vec3::lit("-1", "2", "-1.5"), U1F31::lit("0.15")),
        Sky::new(Rgb::lit("0.3", "0.5", "0.9"), Rgb::lit("0.85", "0.9", "1")),
    )
}

#[test]
fn a_material_out_of_range_names_its_field() {
    let cases = [
        (
            Material::new(U1F31::lit("1.5"), 8, U1F31::ZERO),
            Field::SphereSpecular(0),
        ),
        (
            Material::new(U1F31::lit("0.5"), 0, U1F31::ZERO),
            Field::SphereShininess(0),
        ),
        (
            Material::new(U1F31::ZERO, 8, U1F31::lit("1.01")),
            Field::SphereMirror(0),
        ),
    ];
    for (material, field) in cases {
        let err = one_sphere(material, None).unwrap_err();
        assert_eq!(err.field(), field, "{err}");
    }
    let table = Material::new(U1F31::ZERO, 1, U1F31::lit("1.25"));
    let err = one_sphere(Material::PLAIN, Some(table)).unwrap_err();
    assert_eq!(err.field(), Field::TableMirror);
    assert_eq!(
        err.to_string(),
        "table.material.mirror out of range: must be mirror ≤ 1"
    );
}

/// The hard cases: a perfect mirror (`k_r = 1`) touching a mirror table
/// (the bounce leaves each for the other, and grazes at the contact); the
/// sharpest highlight (`p = 255`) at full strength; a mirror seen from
/// inside a wide lens on a wide panel, where the reflected rays run
/// nearly along the surface at the rim.
#[test]
fn hard_cases_hold_the_bar() {
    let mirror = Material::new(U1F31::ZERO, 1, U1F31::ONE);
    let table = Material::new(U1F31::lit("0.8"), 12, U1F31::lit("0.6"));
    check(
        "mirror on a mirror table",
        &one_sphere(mirror, Some(table)).unwrap(),
        (240, 240),
    );
    let sharp = Material::new(U1F31::ONE, 255, U1F31::ZERO);
    check(
        "p = 255",
        &one_sphere(sharp, Some(Material::PLAIN)).unwrap(),
        (240, 240),
    );
    let both = Material::new(U1F31::ONE, 3, U1F31::lit("0.9"));
    let scene = one_sphere(both, Some(mirror)).unwrap();
    let mut camera = *scene.camera();
    camera.fov_deg = I16F16::lit("120");
    check("wide lens", &scene.with_camera(camera).unwrap(), (320, 80));
}

/// A highlight is where the spec puts it: on `chrome`'s chrome ball, the
/// brightest pixel of the reference is the core's brightest too, and is
/// white (every channel saturated by the highlight).
#[test]
fn the_highlight_is_white_and_where_the_reference_has_it() {
    let size = (240, 240);
    let reference = render_reference(&ref_scene(&scenes::CHROME), size.0, size.1);
    let core = draw(&scenes::CHROME, size, false);
    let sum = |c: Rgb565| u32::from(c.r()) * 2 + u32::from(c.g()) + u32::from(c.b()) * 2;
    let on_ball = |col: u32, row: u32| reference.get(col, row).id.surface == Surface::Sphere(0);
    let brightest = (0..size.1)
        .flat_map(|row| (0..size.0).map(move |col| (col, row)))
        .filter(|&(col, row)| on_ball(col, row))
        .max_by_key(|&(col, row)| sum(reference.get(col, row).rgb565()))
        .unwrap();
    let peak = core.get(brightest.0, brightest.1).unwrap();
    assert_eq!(peak, Rgb565::WHITE, "at {brightest:?}");
    assert_eq!(peak, reference.get(brightest.0, brightest.1).rgb565());
}

/// Found by `cargo fuzz` (`tests/fuzz`): a mirror of radius 2·2⁻¹⁶ seen
/// from 430 units, whose hit's normal came out several times too long,
/// so that its bounce left at many times `|D|` and the highlight's
/// product overflowed. The pixel is shaded plain where the normal is off by
/// more than its length (a component beyond 2), and its products are
/// bounded otherwise. Here (with overflow checks on, as `cargo test`
/// builds) both renderers draw every pixel without a panic.
#[test]
fn a_mirror_of_a_few_delta_draws_without_overflow() {
    let v = |bits: [i32; 3]| {
        let c = |b: i32| I16F16::from_bits(b >> 6);
        Vec3::new(c(bits[0]), c(bits[1]), c(bits[2]))
    };
    let rgb = |bits: [u32; 3]| {
        let c = |b: u32| U1F31::from_bits(b >> 1);
        Rgb::new(c(bits[0]), c(bits[1]), c(bits[2]))
    };
    let material = |(s, p, m): (u32, u8, u32)| {
        Material::new(U1F31::from_bits(s >> 1), p.max(1), U1F31::from_bits(m >> 1))
    };
    let radius = |bits: i32| I16F16::from_bits((bits >> 6).max(1).abs());
    let camera = Camera::new(
        v([-1819045110, -1819044973, 64403]),
        v([0, -1819045120, -1819044973]),
        v([-1819044973, -1819044973, -1823058346]),
        I16F16::from_bits((1 << 16) + 274093654i32.rem_euclid(149 << 16)),
    );
    let spheres = [
        Sphere::new(
            v([0, -1819082752, -1819044973]),
            radius(-1819044973),
            rgb([2475922323, 2475922323, 4294929041]),
        )
        .with_material(material((0, 10, 147))),
        Sphere::new(
            v([-1819044865, -1819044973, -1819044973]),
            radius(147),
            rgb([0, 0, 2475884544]),
        )
        .with_material(material((2686976, 0, 9633792))),
        Sphere::new(
            v([-1819044973, -1819044973, -1819071085]),
            radius(-1819044973),
            rgb([1448498774, 1448498774, 1448498688]),
        )
        .with_material(material((0, 0, 1448476672))),
    ];
    let scene = Scene::new(
        camera,
        None,
        spheres,
        Light::new(v([1448498774; 3]), U1F31::from_bits(1448482390 >> 1)),
        Sky::new(rgb([1448498774, 1448498774, 1448498747]), rgb([0, 0, 0])),
    )
    .expect("the fuzzer's scene is valid");
    for exact in [true, false] {
        let frame = draw(&scene, (15, 17), exact);
        assert_eq!(frame.pixels().len(), 15 * 17);
    }
}

mod random {
    //! Random scenes with random materials: the exact renderer holds the
    //! bar against the f64 reference on each, and the default renderer
    //! holds it wherever the exact one does. (Spheres that meet, shade one
    //! another or sink into the table, on a table that may be a mirror,
    //! seen through lenses of 25° to 100°.)

    use super::draw;
    use embedded_graphics::prelude::Size;
    use fixray::{
        scenes, Camera, Light, Material, Renderer, Scene, Sphere, Table, Vec3, I16F16, U1F31,
    };
    use fixray_tests::{compare_rgb565, ref_scene, render_reference};
    use proptest::prelude::*;

    fn q16(x: f64) -> I16F16 {
        I16F16::from_num(x)
    }

    fn v3(x: f64, y: f64, z: f64) -> Vec3 {
        Vec3::new(q16(x), q16(y), q16(z))
    }

    prop_compose! {
        fn material()(specular in 0.0..1.0f64, shininess in 1u8..=255, mirror in 0.0..1.0f64,
                      has in 0u8..4) -> Material {
            // A quarter of the surfaces plain, a quarter each with a
            // highlight alone, a mirror alone, or both.
            let specular = if has & 1 == 1 { specular } else { 0.0 };
            let mirror = if has & 2 == 2 { mirror } else { 0.0 };
            Material::new(U1F31::from_num(specular), shininess, U1F31::from_num(mirror))
        }
    }

    prop_compose! {
        fn sphere()(x in -3.0..3.0f64, z in -3.0..3.0f64, radius in 0.2..1.4f64,
                    lift in -0.5..1.0f64, material in material()) -> (f64, f64, f64, f64, Material) {
            (x, radius + lift, z, radius, material)
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn both_renderers_hold_the_bar_with_materials(
            spheres in [sphere(), sphere(), sphere()],
            table in material(),
            (distance, height, azimuth) in (4.0..12.0f64, 0.3..5.0f64, 0.0..std::f64::consts::TAU),
            fov in 25.0..100.0f64,
            (light_x, light_z) in (-2.0..2.0f64, -2.0..2.0f64),
        ) {
            let base = scenes::table();
            let eye = v3(distance * azimuth.sin(), height, -distance * azimuth.cos());
            let camera = Camera::new(eye, v3(0.0, 0.6, 0.0), v3(0.0, 1.0, 0.0), q16(fov));
            let spheres = [0, 1, 2].map(|i| {
                let (x, y, z, r, material) = spheres[i];
                Sphere::new(v3(x, y, z), q16(r), base.spheres()[i].albedo).with_material(material)
            });
            let table: Option<Table> = base.table().map(|t| t.with_material(table));
            let light = Light::new(v3(light_x, 2.0, light_z), base.light().ambient);
            let scene = Scene::new(camera, table, spheres, light, *base.sky());
            prop_assume!(scene.is_ok(), "refused: {:?}", scene);
            let Ok(scene) = scene else { return Ok(()) };
            let (width, height) = (64, 48);
            let reference = render_reference(&ref_scene(&scene), width, height);
            let exact = compare_rgb565(&draw(&scene, (width, height), true), &reference);
            prop_assert!(exact.holds_bar(), "exact renderer:\n{exact}");
            let fast = compare_rgb565(&draw(&scene, (width, height), false), &reference);
            prop_assert!(fast.holds_bar(), "default renderer:\n{fast}");
        }

        /// A mirror alone on the table, at any place, size, reflectance
        /// and highlight (none for half of them), from any side, in any
        /// light: the default renderer shades it from the stepped state
        /// (`scan/mirror.rs`), traces under 2 % of the frame where it has
        /// no highlight, and holds the bar. (`|oc|/r`
        /// kept under 14 and the lens under 55°, so that `A = D·D` stays
        /// under 2 on the 64×48 frame: inside the mirror path's formats.)
        #[test]
        fn a_lone_mirror_is_stepped_and_holds_the_bar(
            (x, z, radius, lift) in (-2.0..2.0f64, -2.0..2.0f64, 0.5..1.5f64, 0.0..1.0f64),
            (mirror, specular, shininess, plain) in (0.05..1.0f64, 0.0..1.0f64, 1u8..=255, any::<bool>()),
            (distance, height, azimuth) in (3.0..7.0f64, 0.3..4.0f64, 0.0..std::f64::consts::TAU),
            fov in 25.0..55.0f64,
            (light_x, light_z) in (-2.0..2.0f64, -2.0..2.0f64),
        ) {
            let specular = if plain { 0.0 } else { specular };
            let base = scenes::table();
            let (eye, centre) = (
                (distance * azimuth.sin(), height, -distance * azimuth.cos()),
                (x, radius + lift, z),
            );
            let gap = ((eye.0 - centre.0).powi(2) + (eye.1 - centre.1).powi(2) + (eye.2 - centre.2).powi(2)).sqrt();
            prop_assume!(gap > radius * 1.05 && gap < radius * 14.0);
            let camera = Camera::new(v3(eye.0, eye.1, eye.2), v3(centre.0, centre.1, centre.2), v3(0.0, 1.0, 0.0), q16(fov));
            let material = Material::new(U1F31::from_num(specular), shininess, U1F31::from_num(mirror));
            let sphere = Sphere::new(v3(centre.0, centre.1, centre.2), q16(radius), base.spheres()[2].albedo)
                .with_material(material);
            let light = Light::new(v3(light_x, 2.0, light_z), base.light().ambient);
            let scene = Scene::new(camera, base.table().copied(), [sphere], light, *base.sky());
            prop_assume!(scene.is_ok(), "refused: {:?}", scene);
            let Ok(scene) = scene else { return Ok(()) };
            let (width, height) = (64, 48);
            let renderer = Renderer::new(&scene, Size::new(width, height)).unwrap();
            prop_assert!(renderer.is_fast());
            // Without a highlight, only the rim's outermost ring is traced;
            // with one, also the rim's pixels (a root under 1/4) where it
            // may show, as for a highlight alone.
            let traced = renderer.traced_pixels();
            if specular == 0.0 {
                prop_assert!(traced * 50 <= width * height, "{traced} traced");
            }
            let reference = render_reference(&ref_scene(&scene), width, height);
            let fast = compare_rgb565(&draw(&scene, (width, height), false), &reference);
            prop_assert!(fast.holds_bar(), "default renderer:\n{fast}");
        }
    }
}
