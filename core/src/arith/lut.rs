//! The lookup tables of the sphere pixel loop: `√(1 − ξ²)` (on most of
//! `ξ` and, finer, on the rim) and `1/a`.
//!
//! Both are built at compile time by integer arithmetic (no float), and read
//! with linear interpolation, which replaces a square root and a division
//! per pixel by one multiply each (on a Cortex-M0 both are long library
//! calls). Each function states its error bound, tested
//! against `f64` in this file's unit tests at every table knot, every
//! midpoint and random points between.

use crate::arith::isqrt::isqrt_u64;

/// `1/1024` of the scaled `s = ξ·33/32` ([`signed_circle`]) is `1/1056`
/// of `ξ`: the circle table's knots are `ξ = j/1056`.
const CIRCLE_UNIT: u64 = 1056;
/// Intervals of the circle table on either side of 0: it reaches
/// `ξ = ±1024/1056 = ±32/33` (0.9697), past that the rim table.
const CIRCLE_KNOT: usize = 1024;
/// The rim table's knots are `ξ = (8192 + i)/8448`, `2⁻¹³` of `s` apart.
const RIM_UNIT: u64 = 8 * CIRCLE_UNIT;
/// Intervals of the rim table, from [`CIRCLE_LIMIT_Q30`] on, to
/// `ξ = 8406/8448 = 0.99503`.
const RIM_STEPS: usize = 8406 - 8192;
/// Intervals of the root table on `p ∈ [1/4, 1]` (of 256 on `[0, 1]`).
const ROOT_STEPS: usize = 192;
/// Intervals of the reciprocal table on `a ∈ [1, 2)`.
const RECIP_STEPS: usize = 1024;

/// `√(1 − ξ²)` at `ξ = (8192 + i)/8448` in Q30, rounded down; one knot
/// past the last interval, so that `ξ` at the limit itself (the left end of
/// an interval, position 0) finds its right neighbour.
static RIM_CIRCLE: [u32; RIM_STEPS + 2] = rim_circle_table();
/// `√(1 − ξ²)` at `ξ = (j − 1024)/1056` for knot `j`, from `−32/33` to
/// `32/33`, both sides of 0 (so that a `ξ` of either sign up to the limit
/// needs no `|ξ|`: [`signed_circle`]), packed one entry an interval:
/// the knot in Q15 in the high half, raised by one unit, rounded down and
/// at most 2¹⁵; the difference to the next knot in Q23, rounded, as an
/// `i16`, in the low half. (The knots are the Q30 ones of
/// `signed_circle_knots`.)
static SIGNED_CIRCLE: [u32; SIGNED_KNOTS - 1] = signed_circle_table();
/// `√((64 + i)/256)` in Q30, rounded down.
static ROOT: [u32; ROOT_STEPS + 1] = root_table();
/// `1/(1 + i/1024)` in Q31, rounded down.
static RECIP: [u32; RECIP_STEPS + 1] = recip_table();

/// `√(1 − (n/unit)²)` in Q30, rounded down (`n ≤ unit`): the root of
/// `(unit² − n²)·2⁶⁰/unit²`, whose quotient is rounded down first.
const fn circle_at(n: u64, unit: u64) -> u32 {
    let square = (((unit * unit - n * n) as u128) << 60) / (unit * unit) as u128;
    isqrt_u64(square as u64)
}

/// Knots of [`SIGNED_CIRCLE`]: 1024 intervals either side of 0.
const SIGNED_KNOTS: usize = 2 * CIRCLE_KNOT + 1;

/// `√(1 − ξ²)` in Q30, rounded down, at `ξ = (j − 1024)/1056` for knot `j`.
const fn signed_circle_knots() -> [u32; SIGNED_KNOTS] {
    let mut table = [0; SIGNED_KNOTS];
    let mut j = 0;
    while j < SIGNED_KNOTS {
        table[j] = circle_at(j.abs_diff(CIRCLE_KNOT) as u64, CIRCLE_UNIT);
        j += 1;
    }
    table
}

const fn signed_circle_table() -> [u32; SIGNED_KNOTS - 1] {
    let knots = signed_circle_knots();
    let mut table = [0; SIGNED_KNOTS - 1];
    let mut j = 0;
    while j < SIGNED_KNOTS - 1 {
        let (left, right) = (knots[j] as i64, knots[j + 1] as i64);
        // Q30 → Q15 plus one unit, rounded down (the interpolation's floor
        // takes up to one off: see `signed_circle`), but never past 1:
        // 2¹⁵ + 1 times a Q15 `k` could leave the chord's `i32` product.
        let mut base = (left + (1 << 15)) >> 15;
        if base > 1 << 15 {
            base = 1 << 15;
        }
        // Q30 → Q23, to the nearest: |slope| < 3.97·2⁻¹⁰ is under 2¹⁵ there.
        let slope = (right - left + (1 << 6)) >> 7;
        assert!(-(1 << 15) <= slope && slope < 1 << 15);
        table[j] = ((base as u32) << 16) | (slope as u16 as u32);
        j += 1;
    }
    table
}

const fn rim_circle_table() -> [u32; RIM_STEPS + 2] {
    let mut table = [0; RIM_STEPS + 2];
    let mut i = 0;
    while i <= RIM_STEPS + 1 {
        table[i] = circle_at((8 * CIRCLE_KNOT + i) as u64, RIM_UNIT);
        i += 1;
    }
    table
}

const fn root_table() -> [u32; ROOT_STEPS + 1] {
    let mut table = [0; ROOT_STEPS + 1];
    let mut i = 0;
    while i <= ROOT_STEPS {
        // p = (64 + i)/256 in Q60 is (64 + i)·2⁵²; its root is Q30.
        table[i] = isqrt_u64(((64 + i) as u64) << 52);
        i += 1;
    }
    table
}

const fn recip_table() -> [u32; RECIP_STEPS + 1] {
    let mut table = [0; RECIP_STEPS + 1];
    let mut i = 0;
    while i <= RECIP_STEPS {
        // a = 1 + i/1024 in Q30 is 2³⁰ + i·2²⁰; 1/a in Q31 is 2⁶¹/a.
        let a = (1u64 << 30) + ((i as u64) << 20);
        let q = (1u64 << 61) / a;
        table[i] = if q > u32::MAX as u64 {
            u32::MAX
        } else {
            q as u32
        };
        i += 1;
    }
    table
}

/// `|s|` (`s = ξ·33/32`, Q30) up to which [`signed_circle`] is within its
/// bound, `s = 1` (`ξ = 32/33 = 0.9697`): beyond it the curve bends too
/// fast for linear interpolation (its second derivative is
/// `(1 − ξ²)^(−3/2)`), and the caller takes the rim's root.
pub(crate) const CIRCLE_LIMIT_Q30: u32 = 1 << 30;

/// The falling curve `table` holds, at `offset` (knots `2^interval_bits`
/// units of it apart): linear interpolation between the two knots around
/// it, with the position in the interval cut to 10 bits; `None` past the
/// last knot. Every table here falls, and each caller states why
/// `(left − right)·frac` fits 32 bits.
#[inline(always)]
fn falling(table: &[u32], offset: u32, interval_bits: u32) -> Option<u32> {
    let index = (offset >> interval_bits) as usize;
    let frac = (offset >> (interval_bits - 10)) & 0x3ff;
    let (&left, &right) = (table.get(index)?, table.get(index + 1)?);
    Some(left - (((left - right) * frac) >> 10))
}

/// What [`signed_circle`] adds to `s` (Q30): `s = −1` (`ξ = −32/33`) is 0.
pub(crate) const SIGNED_BIAS_Q30: u32 = CIRCLE_LIMIT_Q30;

/// `√(1 − ξ²)` for `ξ` of either sign with `|ξ| < 32/33`, in Q15 (at most
/// 2¹⁵), from `x = s + `[`SIGNED_BIAS_Q30`] with `s = ξ·33/32` (Q30,
/// under 2³¹): within `7.8·10⁻⁶ + 1.002·2⁻¹⁵` (3.9·10⁻⁵).
///
/// `ξ` comes scaled so that the table's whole range is `x < 2³¹`: the
/// pixel loop's test for it is the sign of `x` as an `i32`, with no
/// constant to load (the unscaled `ξ` took a comparison with one from the
/// literal pool).
///
/// Linear interpolation between knots `h = 1/1056` of `ξ` apart (1/1024
/// of `s`) is within `h²/8 · max|f''| = h²/8 · (1 − (32/33)²)^(−3/2) <
/// 7.7·10⁻⁶` of the curve; the position within the interval is cut to 16
/// bits (`ξ` to `h·2⁻¹⁶`), which adds at most the slope,
/// `(32/33)/√(1 − (32/33)²) < 3.97`, times that: under 5.8·10⁻⁸. In Q15,
/// the knot is raised by up to one unit, the slope's
/// rounding moves the sum by under 0.002 of one, and the floor of the
/// interpolated part takes under one off: together under 1.002 units
/// either way (plus a Q30 unit, the knots' own rounding).
///
/// One packed entry a pixel, read straight into the Q15 the chord's
/// product takes (not two Q30 knots, their difference and a cut to Q15).
/// The interpolation is signed (the curve rises left of 0), so `ξ` is
/// taken biased, with no `|ξ|` to form. The table reaches `ξ = 32/33`
/// (0.97) so that few pixels take the rim's out-of-line root.
#[inline(always)]
pub(crate) fn signed_circle(x_q30: u32) -> u32 {
    let index = (x_q30 >> 20) as usize;
    // The position within the interval to 16 bits: a shift and a `uxth`
    // on a M0, no mask to load (as 9 bits would take, and coarser).
    let frac = (x_q30 >> 4) as u16 as i32;
    match SIGNED_CIRCLE.get(index) {
        Some(&packed) => {
            // |slope·frac| < 2¹⁵·2¹⁶; Q23 times a 16-bit fraction to Q15 is
            // 2⁻²⁴.
            let slope = packed as u16 as i16 as i32;
            ((packed >> 16) as i32).wrapping_add((slope * frac) >> 24) as u32
        }
        _ => 0,
    }
}

/// `|s|` (`s = ξ·33/32`, Q30) up to which [`rim_circle`] is within its
/// bound (`ξ ≤ 8406/8448 = 0.99503`).
pub(crate) const RIM_LIMIT_Q30: u32 = CIRCLE_LIMIT_Q30 + ((RIM_STEPS as u32) << 17);

/// `√(1 − ξ²)` for `|s|` (`s = ξ·33/32`, Q30) from [`CIRCLE_LIMIT_Q30`]
/// to [`RIM_LIMIT_Q30`], in Q30: [`signed_circle`] on the rim, from knots
/// eight times closer.
///
/// Linear interpolation between knots `h = 1/8448` of `ξ` apart (2⁻¹³ of
/// `s`) is within `h²/8 · (1 − 0.99503²)^(−3/2) < 1.8·10⁻⁶` of the curve;
/// the position within the interval is cut to 10 bits (`ξ` to `h·2⁻¹⁰`),
/// which adds at most the slope, `0.99503/√(1 − 0.99503²) < 10`, times
/// that: under 1.2·10⁻⁶. So within 3.0·10⁻⁶, plus two Q30 units of
/// rounding.
pub(crate) fn rim_circle(s_q30: u32) -> u32 {
    let offset = s_q30.saturating_sub(CIRCLE_LIMIT_Q30);
    // The curve falls, and left − right < 2²¹ (slope · h < 10·2⁻¹³).
    falling(&RIM_CIRCLE, offset, 17).unwrap_or(0)
}

/// `√p` for `p ∈ [0, 1]` in Q30 (`p ≤ 2³⁰`), in Q30: for the rim of a
/// silhouette, where `p = 1 − ξ²` is small.
///
/// `p` is first scaled by 4ᵉ into `[1/4, 1]` (the root then by 2ᵉ), where
/// linear interpolation between knots `1/256` apart is within
/// `h²/8 · max|f''| = h²/8 · 2 < 3.9·10⁻⁶` of `√p`, and cutting the
/// position within the interval to 10 bits (`p` to 2⁻¹⁸, the slope at most
/// 1 there) adds under 3.9·10⁻⁶: relative error under 1.6·10⁻⁵ (the root
/// is at least 1/2 there), plus rounding.
pub(crate) fn rim(p_q30: u32) -> u32 {
    if p_q30 == 0 {
        return 0;
    }
    let mut p = p_q30.min(1 << 30);
    let mut shift = 0;
    while p < 1 << 28 {
        p <<= 2;
        shift += 1;
    }
    // p ∈ [2²⁸, 2³⁰]: the index (p >> 22) − 64 is in 0..=192.
    let index = ((p >> 22) - 64) as usize;
    let frac = (p >> 12) & 0x3ff;
    let (Some(&left), Some(&right)) = (ROOT.get(index), ROOT.get(index + 1)) else {
        return 1 << 30 >> shift;
    };
    // The root rises; right − left < 2²¹, so the product stays below 2³¹.
    (left + (((right - left) * frac) >> 10)) >> shift
}

/// `1/a` for `a ∈ [1, 2)` in Q30 (`2³⁰ ≤ a < 2³¹`), in Q31.
///
/// Linear interpolation between knots `h = 1/1024` apart is within
/// `h²/8 · max|f''| = h²/8 · 2 < 2.4·10⁻⁷` of `1/a`, and cutting the
/// position within the interval to 10 bits (`a` to 2⁻²⁰, where the slope
/// is at most one) adds under 9.6·10⁻⁷: within 1.2·10⁻⁶, plus two Q31
/// units of rounding. Values outside `[1, 2)` are clamped to it.
pub(crate) fn recip(a_q30: u32) -> u32 {
    let offset = a_q30.clamp(1 << 30, (1 << 31) - 1) - (1 << 30);
    // left − right < 2²¹, so the product stays below 2³¹.
    falling(&RECIP, offset, 20).unwrap_or(1 << 30)
}

/// [`recip`] for the pixel loop, of an `a` (Q30) that the renderer keeps
/// under 2 (`A = D·D` stays under `2 − 2⁻¹²` on the frame, its stepping
/// within 2⁻²¹ of it): exact as `recip` for `a ∈ [1, 2)`, and `1` (2³¹) for
/// an `a` under 1 (at least 1 in exact arithmetic; a little under it after
/// stepping). As an `i32` no `a` can reach 2, so the index needs no test.
#[inline(always)]
pub(crate) fn recip_near(a_q30: i32) -> u32 {
    // In [0, 2³⁰): the index is at most 1023, and its right knot 1024.
    let offset = (a_q30.max(1 << 30) - (1 << 30)) as u32;
    falling(&RECIP, offset, 20).unwrap_or(1 << 31)
}

#[cfg(test)]
mod tests {
    use super::{
        recip, recip_near, rim, rim_circle, signed_circle, signed_circle_knots, CIRCLE_KNOT,
        CIRCLE_LIMIT_Q30, RIM_LIMIT_Q30, SIGNED_BIAS_Q30,
    };
    use crate::xorshift::xorshift32;

    const Q15: f64 = (1u64 << 15) as f64;
    const Q30: f64 = (1u64 << 30) as f64;
    const Q31: f64 = (1u64 << 31) as f64;

    /// Every knot (`step` apart from `start`), every midpoint, and random
    /// points, up to `end` inclusive.
    fn points(start: u32, end: u32, step: u32) -> impl Iterator<Item = u32> {
        let mut next = xorshift32(0x9E37_79B9);
        let knots = (start..=end).step_by((step / 2) as usize);
        let random = (0..100_000).map(move |_| start + next() % (end - start + 1));
        knots.chain(random).chain([end])
    }

    /// `ξ` of `s = ξ·33/32` in Q30.
    fn xi_of(s_q30: f64) -> f64 {
        s_q30 / Q30 * 32.0 / 33.0
    }

    /// Checks a table of `√(1 − ξ²)`, of `s = ξ·33/32` in Q30, against
    /// `f64` over `[start, end]` (knots `step` apart) to within `bound`
    /// plus two Q30 units.
    fn check_circle(table: fn(u32) -> u32, (start, end, step): (u32, u32, u32), bound: f64) {
        for s in points(start, end, step) {
            let x = xi_of(s as f64);
            let exact = (1.0 - x * x).sqrt();
            let got = table(s) as f64 / Q30;
            assert!(
                (got - exact).abs() <= bound + 2.0 / Q30,
                "ξ = {x}: {got} vs {exact}"
            );
        }
    }

    #[test]
    fn signed_circle_is_within_its_bound_on_both_sides() {
        // Inputs it tells apart (it reads bits 4 and up, under 2³¹), one
        // in 61 of them (a stride prime to every interval's 2¹⁶ positions),
        // both ends included: within 7.8·10⁻⁶ plus 1.002 Q15 units and one
        // Q30 unit of the curve, and never above 1.
        let bound = 7.8e-6 + 1.002 / Q15 + 1.0 / Q30;
        let mut worst: f64 = 0.0;
        let last = (1 << 27) - 1;
        let inputs = (0..=last).step_by(61).chain([last]);
        for x in inputs.map(|x: u32| x << 4) {
            let xi = xi_of(x as f64 - SIGNED_BIAS_Q30 as f64);
            let exact = (1.0 - xi * xi).sqrt();
            let got = signed_circle(x);
            assert!(got <= 1 << 15, "ξ = {xi}: {got}");
            let error = (got as f64 / Q15 - exact).abs();
            assert!(error <= bound, "ξ = {xi}: {got} vs {exact}");
            worst = worst.max(error);
        }
        // The bound is near what the table reaches, not loose.
        assert!(worst > 0.8 * bound, "{worst} against {bound}");
        // The ends of its range are knots (the same on both sides), and
        // ξ = 0 is 1.
        let knots = signed_circle_knots();
        assert_eq!(signed_circle(0), (knots[0] + (1 << 15)) >> 15);
        assert_eq!(knots[0], knots[2 * CIRCLE_KNOT]);
        assert_eq!(signed_circle(SIGNED_BIAS_Q30), 1 << 15);
    }

    #[test]
    fn rim_circle_is_within_its_bound() {
        let range = (CIRCLE_LIMIT_Q30, RIM_LIMIT_Q30, 1 << 17);
        check_circle(rim_circle, range, 3.0e-6);
    }

    #[test]
    fn rim_is_within_its_bound() {
        // 1.6·10⁻⁵ relative, plus rounding (a few Q30 units after the
        // scaling shift).
        for p in points(0, 1 << 30, 1 << 22).chain((0..64).map(|e| 1 << (e % 31))) {
            let x = p as f64 / Q30;
            let exact = x.sqrt();
            let got = rim(p) as f64 / Q30;
            assert!(
                (got - exact).abs() <= 1.6e-5 * exact + 4.0 / Q30,
                "p = {x}: {got} vs {exact}"
            );
        }
    }

    #[test]
    fn recip_and_recip_near_are_within_their_bound() {
        for a in points(1 << 30, (1 << 31) - 1, 1 << 20) {
            let exact = Q30 / a as f64;
            for got in [recip(a), recip_near(a as i32)] {
                let got = got as f64 / Q31;
                assert!(
                    (got - exact).abs() <= 1.2e-6 + 2.0 / Q31,
                    "a = {a}: {got} vs {exact}"
                );
            }
        }
        // Under 1: `recip` clamps to 1, `recip_near` says 1.
        for a in [(1 << 30) - 1, (1 << 30) - 400, 0, -1, i32::MIN] {
            assert_eq!(recip_near(a), 1 << 31);
            let a = a.max(0) as u32;
            assert!(recip(a).abs_diff(1 << 31) <= 1);
        }
    }
}
