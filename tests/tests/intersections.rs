//! The intersection kernels against exact arithmetic and f64, within the
//! bounds their docs state (derived from `I32F32::DELTA`, not tuned).
//!
//! Inputs are taken as exact `I32F32` values. Each test computes the exact
//! answer independently: discriminants in i128 (exact), roots in f64 from
//! exact or correctly-rounded values. f64's own error there is below 10⁻¹⁵
//! relative, four orders under `DELTA` at the largest `t` (8192): it is
//! added to each tolerance as `F64_SLACK · t`.

use fixray::{plane, sphere, Interval, I32F32};
use proptest::prelude::*;

const DELTA: f64 = 1.0 / 4_294_967_296.0; // 2⁻³²
const F64_SLACK: f64 = 1e-15;

fn to_f64(x: I32F32) -> f64 {
    x.to_bits() as f64 * DELTA
}

fn fx(bits: i64) -> I32F32 {
    I32F32::from_bits(bits)
}

/// The exact discriminant `B² − AC` in Q64 units.
fn disc_q64(a: I32F32, b: I32F32, c: I32F32) -> i128 {
    let (a, b, c) = (
        a.to_bits() as i128,
        b.to_bits() as i128,
        c.to_bits() as i128,
    );
    b * b - a * c
}

/// Both exact roots, smaller first, from the stable pair in f64 fed with
/// the exact discriminant; `None` if the line misses.
fn exact_roots(a: I32F32, b: I32F32, c: I32F32) -> Option<(f64, f64, f64)> {
    let disc = disc_q64(a, b, c);
    if disc < 0 {
        return None;
    }
    let root = (disc as f64).sqrt() * DELTA; // √(Q64) is Q32: scale by 2⁻³²
    let (a, b, c) = (to_f64(a), to_f64(b), to_f64(c));
    let q = if b < 0.0 { -b + root } else { -(b + root) };
    if q == 0.0 {
        return None;
    }
    let (t0, t1) = (q / a, c / q);
    Some((t0.min(t1), t0.max(t1), q))
}

/// The documented bound: `DELTA + max(U/A, t*·U/(|q*| − U))`, with
/// `U = max(DELTA, √disc·2⁻³⁰)`.
fn sphere_bound(a: I32F32, b: I32F32, c: I32F32, t_exact: f64, q_exact: f64) -> f64 {
    let root = (disc_q64(a, b, c) as f64).sqrt() * DELTA;
    let ulp = DELTA.max(root * 2f64.powi(-30));
    let via_a = ulp / to_f64(a);
    let via_q = t_exact * ulp / (q_exact.abs() - ulp);
    DELTA + via_a.max(via_q) + F64_SLACK * t_exact
}

/// The exact nearest root in `range`, and the bound for it.
fn expected_sphere(a: I32F32, b: I32F32, c: I32F32, range: Interval) -> Option<(f64, f64)> {
    let (near, far, q) = exact_roots(a, b, c)?;
    let (lo, hi) = (to_f64(range.min), to_f64(range.max));
    [near, far]
        .into_iter()
        .find(|t| (lo..=hi).contains(t))
        .map(|t| (t, sphere_bound(a, b, c, t, q)))
}

#[test]
fn sphere_head_on_is_exact() {
    // |oc| = 5 along −D, r = 1: t = 4 exactly; the root and quotient are exact.
    let t = sphere::intersect(I32F32::ONE, fx(-5 << 32), fx(24 << 32), Interval::PRIMARY);
    assert_eq!(t, Some(fx(4 << 32)));
}

#[test]
fn sphere_from_inside_takes_the_far_root() {
    // Centre 0.5 ahead, radius 2: roots −1.5 and 2.5; only 2.5 is ahead.
    let (a, b, c) = (I32F32::ONE, I32F32::lit("-0.5"), I32F32::lit("-3.75"));
    assert_eq!(
        sphere::intersect(a, b, c, Interval::PRIMARY),
        Some(I32F32::lit("2.5"))
    );
}

#[test]
fn sphere_behind_is_missed() {
    let (a, b, c) = (I32F32::ONE, I32F32::lit("5"), I32F32::lit("24"));
    assert_eq!(sphere::intersect(a, b, c, Interval::PRIMARY), None);
}

#[test]
fn sphere_tangent_and_one_delta_either_side() {
    // B² = AC exactly: one double root at t = −B/A = 5.
    let (a, b, c) = (I32F32::ONE, I32F32::lit("-5"), I32F32::lit("25"));
    assert_eq!(
        sphere::intersect(a, b, c, Interval::PRIMARY),
        Some(I32F32::lit("5"))
    );
    // C one DELTA larger: disc = −2⁻³² < 0, a miss, decided exactly.
    assert_eq!(
        sphere::intersect(a, b, c + I32F32::DELTA, Interval::PRIMARY),
        None
    );
    // C one DELTA smaller: disc = 2⁻³², √disc = 2⁻¹⁶, roots 5 ± 2⁻¹⁶.
    let t = sphere::intersect(a, b, c - I32F32::DELTA, Interval::PRIMARY).unwrap();
    let (t_exact, _, q) = exact_roots(a, b, c - I32F32::DELTA).unwrap();
    assert!((to_f64(t) - t_exact).abs() <= sphere_bound(a, b, c - I32F32::DELTA, t_exact, q));
}

#[test]
fn range_limits_are_respected() {
    let (a, b, c) = (I32F32::ONE, I32F32::lit("-5"), I32F32::lit("24"));
    // Roots 4 and 6: a range ending at 3.5 sees neither; one from 5 sees 6.
    assert_eq!(
        sphere::intersect(a, b, c, Interval::new(I32F32::DELTA, I32F32::lit("3.5"))),
        None
    );
    let from_five = Interval::new(I32F32::lit("5"), I32F32::lit("100"));
    assert_eq!(
        sphere::intersect(a, b, c, from_five),
        Some(I32F32::lit("6"))
    );
}

#[test]
fn occludes_decides_on_exact_squares() {
    let one = I32F32::ONE;
    // Tangent (B² = AC): counts as a hit; one DELTA further out: no hit.
    assert!(sphere::occludes(one, I32F32::lit("-5"), I32F32::lit("25")));
    assert!(!sphere::occludes(
        one,
        I32F32::lit("-5"),
        I32F32::lit("25") + I32F32::DELTA
    ));
    // Origin inside: always; on the surface heading in: yes; heading out: no.
    assert!(sphere::occludes(one, I32F32::lit("3"), -I32F32::DELTA));
    assert!(sphere::occludes(one, -I32F32::DELTA, I32F32::ZERO));
    assert!(!sphere::occludes(one, I32F32::ZERO, I32F32::ZERO));
    // Ahead of the origin is required: the same line behind is no shadow.
    assert!(!sphere::occludes(one, I32F32::lit("5"), I32F32::lit("24")));
}

#[test]
fn plane_parallel_and_tiny_slopes() {
    let offset = I32F32::lit("2.25");
    assert_eq!(
        plane::intersect(offset, I32F32::ZERO, Interval::PRIMARY),
        None
    );
    // |N·V| of 1, 2, 3 DELTA: t would be ~10⁹, far past T_MAX: refused
    // without overflow.
    for k in 1..=3 {
        let slope = fx(-k);
        assert_eq!(
            plane::intersect(offset, slope, Interval::PRIMARY),
            None,
            "{k} DELTA"
        );
        assert_eq!(
            plane::intersect(-offset, -slope, Interval::PRIMARY),
            None,
            "{k} DELTA"
        );
    }
}

#[test]
fn plane_range_end_is_decided_exactly() {
    // offset = T_MAX·|N·V| exactly: t = T_MAX, accepted; one DELTA more
    // offset puts t past T_MAX: refused.
    let slope = I32F32::lit("-0.25");
    let offset = fixray::T_MAX * I32F32::lit("0.25");
    assert_eq!(
        plane::intersect(offset, slope, Interval::PRIMARY),
        Some(fixray::T_MAX)
    );
    assert_eq!(
        plane::intersect(offset + I32F32::DELTA, slope, Interval::PRIMARY),
        None
    );
}

proptest! {
    /// Rays and spheres of validated scenes: `|D|` < 60, `|oc|` < 3548,
    /// radius in [2⁻¹⁶, 1024] (see `fixray::scene`). A, B, C are formed as
    /// the renderer forms them, then taken as the kernel's exact inputs.
    #[test]
    fn sphere_matches_exact_within_bound(
        dir in prop::array::uniform3(-34i64 << 32..34i64 << 32),
        oc_q16 in prop::array::uniform3(-(2048i64 << 16)..2048i64 << 16),
        radius_q16 in 1i64..=1024 << 16,
    ) {
        let dir = dir.map(fx);
        let oc = oc_q16.map(|q16| fx(q16 << 16));
        let dot = |u: [I32F32; 3], v: [I32F32; 3]| {
            let wide: i128 = (0..3).map(|k| u[k].to_bits() as i128 * v[k].to_bits() as i128).sum();
            fx((wide >> 32) as i64)
        };
        let a = dot(dir, dir);
        prop_assume!(a >= I32F32::ONE);
        let b = dot(dir, oc);
        let c = dot(oc, oc) - fx(radius_q16 * radius_q16);
        let got = sphere::intersect(a, b, c, Interval::PRIMARY);
        match (got, expected_sphere(a, b, c, Interval::PRIMARY)) {
            (Some(t), Some((t_exact, bound))) => {
                prop_assert!((to_f64(t) - t_exact).abs() <= bound,
                    "t {} vs {} (bound {})", to_f64(t), t_exact, bound);
            }
            (None, None) => {}
            // A root within its bound of the range's ends may fall either side.
            (got, expected) => {
                let t = got.map(to_f64).or(expected.map(|e| e.0)).unwrap();
                let near_edge = t.abs() < 1e-6 || (t - to_f64(fixray::T_MAX)).abs() < 1e-6;
                prop_assert!(near_edge, "got {:?}, expected {:?}", got.map(to_f64), expected);
            }
        }
    }

    /// Rays aimed within the silhouette (or just past it), so that most
    /// cases hit and the bound is exercised near tangency too.
    #[test]
    fn aimed_rays_hit_within_bound(
        oc_q16 in prop::array::uniform3(-(2048i64 << 16)..2048i64 << 16),
        radius_q16 in 1i64..=1024 << 16,
        lateral in prop::array::uniform3(-1.05f64..1.05),
        length in 1.0f64..30.0,
    ) {
        let oc = oc_q16.map(|q16| q16 as f64 / 65_536.0);
        let radius = radius_q16 as f64 / 65_536.0;
        let dist = oc.iter().map(|x| x * x).sum::<f64>().sqrt();
        prop_assume!(dist > radius * 1.01);
        // Toward the centre, plus a lateral offset of up to ~1.05 radii at the centre.
        let dir_f64: Vec<f64> = (0..3).map(|k| (-oc[k] + lateral[k] * radius) / dist * length).collect();
        let dir: Vec<I32F32> = dir_f64.iter().map(|&x| I32F32::from_num(x)).collect();
        let oc_fx: Vec<I32F32> = oc_q16.iter().map(|&q16| fx(q16 << 16)).collect();
        let dot = |u: &[I32F32], v: &[I32F32]| {
            let wide: i128 = (0..3).map(|k| u[k].to_bits() as i128 * v[k].to_bits() as i128).sum();
            fx((wide >> 32) as i64)
        };
        let a = dot(&dir, &dir);
        let b = dot(&dir, &oc_fx);
        let c = dot(&oc_fx, &oc_fx) - fx(radius_q16 * radius_q16);
        let got = sphere::intersect(a, b, c, Interval::PRIMARY);
        let expected = expected_sphere(a, b, c, Interval::PRIMARY);
        prop_assert_eq!(got.is_some(), expected.is_some());
        if let (Some(t), Some((t_exact, bound))) = (got, expected) {
            prop_assert!((to_f64(t) - t_exact).abs() <= bound,
                "t {} vs {} (bound {})", to_f64(t), t_exact, bound);
        }
    }

    /// `t = −offset / N·V` within one DELTA, for every slope the frame
    /// allows and offsets within the table's range.
    #[test]
    fn plane_matches_f64_within_one_delta(
        offset_q16 in -(2048i64 << 16)..2048i64 << 16,
        slope_bits in -60i64 << 32..60i64 << 32,
    ) {
        let offset = fx(offset_q16 << 16);
        let slope = fx(slope_bits);
        let t_exact = -to_f64(offset) / to_f64(slope);
        let got = plane::intersect(offset, slope, Interval::PRIMARY);
        let inside = t_exact > 0.0 && t_exact <= to_f64(fixray::T_MAX);
        let near_edge = t_exact.abs() < 2.0 * DELTA
            || (t_exact - to_f64(fixray::T_MAX)).abs() < 2.0 * DELTA;
        match got {
            Some(t) => prop_assert!((to_f64(t) - t_exact).abs() <= DELTA + F64_SLACK * t_exact),
            None => prop_assert!(!inside || near_edge, "missed t = {t_exact}"),
        }
    }
}

proptest! {
    /// The kernels are total: any bits at all (including MIN, MAX, zero and
    /// negative `A`) give an answer, never a panic. Tests build with
    /// overflow checks on, so a wrap would panic here.
    #[test]
    fn kernels_never_panic(a: i64, b: i64, c: i64, lo: i64, hi: i64) {
        let range = Interval::new(fx(lo), fx(hi));
        let _ = sphere::intersect(fx(a), fx(b), fx(c), range);
        let _ = sphere::occludes(fx(a), fx(b), fx(c));
        let _ = plane::intersect(fx(a), fx(b), range);
        let _ = plane::intersect(fx(i64::MIN), fx(b), range);
        let _ = sphere::intersect(fx(a), fx(i64::MIN), fx(c), range);
    }
}
