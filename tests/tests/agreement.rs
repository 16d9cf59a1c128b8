//! Property tests (issue C): over random valid scenes and their primary
//! rays, the exact renderer's hit/miss decision, its `t` and its shading
//! value `n·L` agree with the f64 reference within the bounds the core
//! documents (`fixray::sphere`, "Error bound of the pipeline"), evaluated
//! per ray by `fixray_tests::bounds`. The bounds are derived, not tuned:
//!
//! ```text
//! ε  = |D̃ − D|                       measured per pixel (primary_dir)
//! δB = ε·|oc| + DELTA                 B̃ = D̃·oc, rounded once
//! δA = 2|D|·ε + ε² + DELTA            Ã = D̃·D̃, rounded once
//! Δ  = δB·(2|B| + δB) + δA·|C|        |disc̃ − disc|, C being exact
//! ```
//!
//! - **Decision.** `disc̃` is exact for `Ã`, `B̃`, `C`, so the core's
//!   hit/miss decision is the reference's wherever `|disc| > Δ`. Inside
//!   that band either answer is right, and so it is where a root lies
//!   within its `t` bound of an end of the range (`t` near 0: the eye on
//!   the surface).
//! - **t.** With `s = min(√Δ, Δ/√disc)` (because `|√x − √y| ≤ √|x − y|`
//!   and `≤ |x − y|/(√x + √y)`),
//!   `|t̃ − t| ≤ (δB + s)/(A − δA) + t·δA/(A − δA) + kernel`, where
//!   `kernel = DELTA + max(U/A, t·U/(|q| − U))`, `U = max(DELTA, √disc·2⁻³⁰)`
//!   is `sphere::intersect`'s own bound. Away from tangency this is
//!   first order in `ε` (≈ 10⁻⁹ relative for ordinary frames); near
//!   tangency `s` takes over and the error grows like `√Δ/A`, the square
//!   root of the discriminant's error: that is the geometry (a tangent line
//!   moved by `Δ` moves its double root by `√Δ/A`), not a rounding choice.
//! - **n·L.** The core forms `((oc + t̃·D̃)·L̃)·(1/r)`. With
//!   `ε_L = |L̃ − L| ≤ max(DELTA/|toward|, 2⁻³⁰) + √3·DELTA`,
//!   `|p̃ − p| ≤ √3·DELTA + |t̃ − t|·|D̃| + t·ε` and
//!   `|n·L̃ − n·L| ≤ (|p̃ − p|(1 + ε_L) + r·ε_L + DELTA)(1/r + DELTA) + r·DELTA + DELTA`.
//!   It is seen only through the 8-bit output, so it is tested as: the
//!   core's channel (white albedo, no ambient) is the rounding of some
//!   value within the bound of the reference's `n·L`.
//!
//! f64's own rounding (2⁻⁴⁴ relative, `bounds::F64_REL`) is added to each
//! bound; the reference's `D` stands in for the spec's exact one (they
//! differ by f64 rounding, ~10⁻¹⁵).
//!
//! Shrunk failures are saved next to this file, in
//! `agreement.proptest-regressions`, and replayed first on every run.

use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use fixray::prelude::*;
use fixray::{Camera, ExactRenderer, Light, Rgb, Scene, Sky, Sphere, Vec3, I16F16, U1F31};
use fixray_tests::bounds::{self, check_nearest, sphere_ray, Expect, DELTA};
use fixray_tests::{ref_scene, FrameBuffer, Vec3 as F3};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, TestRng, TestRunner};

const COORD_BITS: i64 = 1 << 26; // 1024 in I16F16

fn coord() -> impl Strategy<Value = i64> {
    -COORD_BITS..=COORD_BITS
}

fn point() -> impl Strategy<Value = [i64; 3]> {
    [coord(), coord(), coord()]
}

/// Every radius validation accepts, with the ends and powers of two
/// weighted up: 2⁻¹⁶ … 1024.
fn radius() -> impl Strategy<Value = i64> {
    prop_oneof![
        1i64..=64,
        1i64..=COORD_BITS,
        (0u32..=26).prop_map(|k| 1i64 << k),
        (1i64 << 16)..=(4 << 16),
    ]
}

/// `centre + r·offset`, rounded to I16F16 and kept in range.
fn near(centre: [i64; 3], radius: i64, offset: [f64; 3]) -> [i64; 3] {
    let mut p = [0; 3];
    for k in 0..3 {
        let bits = centre[k] as f64 + offset[k] * radius as f64;
        p[k] = (bits.round() as i64).clamp(-COORD_BITS, COORD_BITS);
    }
    p
}

fn vec3(bits: [i64; 3]) -> Vec3 {
    Vec3::new(
        I16F16::from_bits(bits[0] as i32),
        I16F16::from_bits(bits[1] as i32),
        I16F16::from_bits(bits[2] as i32),
    )
}

/// A valid one-sphere scene (or `None` where validation refuses the
/// camera), white albedo and no ambient so that a pixel's channel is
/// `round(255·max(0, n·L))`, and a frame size.
#[derive(Clone, Debug)]
struct Case {
    scene: Option<Scene<1>>,
    width: u32,
    height: u32,
}

fn case() -> impl Strategy<Value = Case> {
    let offset = || [-1.3f64..1.3, -1.3f64..1.3, -1.3f64..1.3];
    let far = |k: f64| [-k..k, -k..k, -k..k];
    (
        point(),
        radius(),
        // Eye: anywhere, or within a few or a dozen radii (inside
        // sometimes).
        prop_oneof![
            1 => point().prop_map(Err),
            2 => far(4.0).prop_map(Ok),
            2 => far(12.0).prop_map(Ok),
        ],
        // Target: at the sphere's silhouette region, or anywhere.
        prop_oneof![3 => offset().prop_map(Ok), 1 => point().prop_map(Err)],
        prop_oneof![Just([0, 1 << 16, 0]), point()],
        prop_oneof![(1i32 << 16)..=(150 << 16), (1i32 << 16)..=(40 << 16)],
        point(),
        (1u32..=20, 1u32..=20),
    )
        .prop_map(
            |(centre, radius, eye, target, up, fov, toward, (width, height))| {
                // Ok: an offset in radii from the centre; Err: a point.
                let place = |p: Result<[f64; 3], [i64; 3]>| match p {
                    Ok(offset) => near(centre, radius, offset),
                    Err(bits) => bits,
                };
                let (eye, target) = (place(eye), place(target));
                let camera = Camera::new(vec3(eye), vec3(target), vec3(up), I16F16::from_bits(fov));
                let white = Rgb::new(U1F31::ONE, U1F31::ONE, U1F31::ONE);
                let sphere = Sphere::new(vec3(centre), I16F16::from_bits(radius as i32), white);
                let sky = Sky::new(white, white);
                let light = Light::new(vec3(toward), U1F31::ZERO);
                Case {
                    scene: Scene::new(camera, None, [sphere], light, sky).ok(),
                    width,
                    height,
                }
            },
        )
}

/// What one case measured, for the report.
#[derive(Clone, Copy, Debug, Default)]
struct Stats {
    rays: usize,
    definite: usize,
    in_doubt: usize,
    hits_checked: usize,
    max_dir_error: f64,
    /// The largest |t̃ − t| / bound seen.
    max_t_ratio: f64,
    max_t_bound_rel: f64,
    /// The largest n·L bound met.
    max_nl_bound: f64,
}

fn f3(v: [fixray::I32F32; 3]) -> F3 {
    F3::new(v[0].to_num(), v[1].to_num(), v[2].to_num())
}

/// Traces every pixel of the case with the core and the reference, and
/// checks decision, `t` and the shaded channel against the bounds.
fn check(case: &Case) -> Result<Stats, TestCaseError> {
    let mut stats = Stats::default();
    let Some(scene) = &case.scene else {
        return Ok(stats);
    };
    let (width, height) = (case.width, case.height);
    let Ok(renderer) = ExactRenderer::new(scene, Size::new(width, height)) else {
        // Aspect beyond 16: refused, a valid outcome.
        return Ok(stats);
    };
    let mut frame = FrameBuffer::new(width, height, Rgb888::BLACK);
    renderer
        .draw(&mut frame)
        .unwrap_or_else(|never| match never {});
    let reference = ref_scene(scene);
    let eye = reference.camera.eye;
    let sphere = reference.spheres[0];
    let light_error = bounds::light_dir_error(
        F3::new(
            scene.light().toward.x.to_num(),
            scene.light().toward.y.to_num(),
            scene.light().toward.z.to_num(),
        )
        .length(),
    );
    for row in 0..height {
        for col in 0..width {
            let dir = reference.camera.primary_ray_dir(col, row, width, height);
            let dir_core = f3(renderer.primary_dir(col, row));
            let ray = sphere_ray(eye, sphere.centre, sphere.radius, dir, dir_core);
            let core_t = renderer.hit_t(col, row).map(|t| t.to_num::<f64>());
            let at =
                format!("pixel ({col}, {row}) of {width}x{height}: {ray:?}, core t {core_t:?}");
            let definite = check_nearest(core_t, &[ray.expect])
                .map_err(|e| TestCaseError::fail(format!("{e}; {at}")))?;
            stats.rays += 1;
            stats.max_dir_error = stats.max_dir_error.max(ray.dir_error);
            if definite {
                stats.definite += 1;
            } else {
                stats.in_doubt += 1;
            }
            let (Expect::Hit { t, bound }, Some(t_core)) = (ray.expect, core_t) else {
                continue;
            };
            stats.hits_checked += 1;
            stats.max_t_ratio = stats.max_t_ratio.max((t_core - t).abs() / bound);
            stats.max_t_bound_rel = stats.max_t_bound_rel.max(bound / t);
            // n·L through the 8-bit channel: k = max(0, n·L) clamped to 1,
            // truncated to Q31 (< 2⁻³¹), then round-half-up(255·k).
            let hit = reference
                .nearest_hit(eye, dir)
                .expect("the reference hits (Expect::Hit)");
            let n_dot_l = hit.normal.dot(reference.to_light);
            let nl_bound = bounds::n_dot_l_bound(
                eye,
                sphere.centre,
                sphere.radius,
                dir,
                ray.dir_error,
                t,
                bound,
                light_error,
            );
            stats.max_nl_bound = stats.max_nl_bound.max(nl_bound);
            let slack = 4.0 * 255.0 * bounds::F64_REL; // f64's rounding of 255·k
            let channel = |k: f64| (255.0 * k.clamp(0.0, 1.0) + 0.5).floor();
            let lo = channel(n_dot_l - nl_bound - 2.0 * DELTA - slack);
            let hi = channel(n_dot_l + nl_bound + slack);
            let got = frame.get(col, row).expect("in frame").r() as f64;
            prop_assert!(
                (lo..=hi).contains(&got),
                "channel {got} outside [{lo}, {hi}] (n·L {n_dot_l}, bound {nl_bound:e}); {at}"
            );
        }
    }
    Ok(stats)
}

/// Failures are written next to this file (`agreement.proptest-regressions`)
/// and replayed first on later runs. `PROPTEST_CASES` overrides `cases`
/// (for a long run).
fn config(cases: u32) -> Config {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(cases);
    Config {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config(1024))]

    /// Hit/miss, `t` and n·L of every pixel of random valid one-sphere
    /// scenes, within the pipeline's bounds. Guards against any slip that
    /// makes the core disagree with f64 by more than its format allows:
    /// a lost bit in A, B or the discriminant, a wrong root, a camera
    /// basis worse than measured.
    #[test]
    fn exact_renderer_agrees_with_f64_within_the_bound(case in case()) {
        check(&case)?;
    }
}

/// A one-sphere case with two more spheres within a few radii of the
/// first (overlapping, touching or apart), of any radius.
fn case3() -> impl Strategy<Value = Option<(Scene<3>, u32, u32)>> {
    let offset = || [-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0];
    (case(), [(offset(), radius()), (offset(), radius())]).prop_map(|(case, extra)| {
        let scene = case.scene?;
        let first = scene.spheres()[0];
        let c = first.centre;
        let centre = [c.x, c.y, c.z].map(|x| x.to_bits() as i64);
        let r = first.radius.to_bits() as i64;
        let [one, two] = extra.map(|(offset, radius)| {
            Sphere::new(
                vec3(near(centre, r, offset)),
                I16F16::from_bits(radius as i32),
                first.albedo,
            )
        });
        let spheres = [first, one, two];
        Scene::new(*scene.camera(), None, spheres, *scene.light(), *scene.sky())
            .ok()
            .map(|scene| (scene, case.width, case.height))
    })
}

/// The nearest of three spheres: every pixel's hit/miss and `t` against
/// the reference's nearest hit, by [`check_nearest`].
fn check_three(scene: &Scene<3>, width: u32, height: u32) -> Result<(), TestCaseError> {
    let Ok(renderer) = ExactRenderer::new(scene, Size::new(width, height)) else {
        return Ok(());
    };
    let reference = ref_scene(scene);
    let eye = reference.camera.eye;
    for row in 0..height {
        for col in 0..width {
            let dir = reference.camera.primary_ray_dir(col, row, width, height);
            let dir_core = f3(renderer.primary_dir(col, row));
            let verdicts: Vec<Expect> = reference
                .spheres
                .iter()
                .map(|s| sphere_ray(eye, s.centre, s.radius, dir, dir_core).expect)
                .collect();
            let core_t = renderer.hit_t(col, row).map(|t| t.to_num::<f64>());
            check_nearest(core_t, &verdicts).map_err(|e| {
                TestCaseError::fail(format!(
                    "{e}; pixel ({col}, {row}) of {width}x{height}: {verdicts:?}"
                ))
            })?;
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(512))]

    /// Three spheres, often overlapping or touching: the nearest hit's
    /// `t` within the largest of the bounds, and hit/miss decided as for
    /// one. Guards against a slip in the range narrowing between spheres
    /// (`range.max = t`) that drops a nearer hit or keeps a farther one.
    #[test]
    fn nearest_of_three_spheres_agrees_with_f64_within_the_bound(case in case3()) {
        if let Some((scene, width, height)) = case {
            check_three(&scene, width, height)?;
        }
    }
}

/// The same check over a fixed sample, printing how close the core comes
/// to its bounds (run with `--nocapture`): the bound is not vacuous when
/// the worst `|t̃ − t|/bound` is not far below 1.
#[test]
fn agreement_report() {
    let config = Config {
        failure_persistence: None,
        ..Config::with_cases(64)
    };
    let rng = TestRng::deterministic_rng(config.rng_algorithm);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let total = std::cell::RefCell::new(Stats::default());
    runner
        .run(&case(), |case| {
            let s = check(&case)?;
            let mut t = total.borrow_mut();
            t.rays += s.rays;
            t.definite += s.definite;
            t.in_doubt += s.in_doubt;
            t.hits_checked += s.hits_checked;
            t.max_dir_error = t.max_dir_error.max(s.max_dir_error);
            t.max_t_ratio = t.max_t_ratio.max(s.max_t_ratio);
            t.max_t_bound_rel = t.max_t_bound_rel.max(s.max_t_bound_rel);
            t.max_nl_bound = t.max_nl_bound.max(s.max_nl_bound);
            Ok(())
        })
        .unwrap();
    println!("{:#?}", total.borrow());
}
