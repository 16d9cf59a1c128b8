//! Square roots at run time from [`lut`](crate::arith::lut)'s tables: a
//! table root and one Newton step ([`root_q64`]), and the exact
//! [`isqrt_u128_top`](crate::isqrt::isqrt_u128_top) from it ([`isqrt_u128_top_fast`]). The scanline
//! renderer's per-frame and per-row roots take these; the per-pixel tracer
//! and the tables themselves (built at compile time) take the
//! digit-by-digit ones of [`isqrt`](crate::arith::isqrt).

use crate::arith::isqrt::top_bits;
use crate::arith::lut::{recip, rim};
use crate::arith::wide::{bit_length_u64, mul_hi, mul_u32_wide, shl_u64, shr_u64};

/// [`isqrt_u128_top`](crate::isqrt::isqrt_u128_top) at run time, the same `(r, ulp)`: the root of the
/// same top bits from a table and a Newton step
/// ([`root_q64`], within about 10⁻⁹ relative: a
/// few units), made exact by a square or two each way: a handful of
/// products where the digit-by-digit root loops once per root bit. The
/// fast renderer's per-frame roots take it (its tables are in that
/// renderer's flash anyway); the exact renderer's keep the digit-by-digit
/// one, which needs no tables in its flash, and tables made at compile
/// time the `const` one.
pub(crate) fn isqrt_u128_top_fast(n: u128) -> (u64, u64) {
    let (top, half) = top_bits(n);
    (isqrt_u64_fast(top) << half, 1 << half)
}

/// [`isqrt_u64`](crate::isqrt::isqrt_u64) at run time (see [`isqrt_u128_top_fast`]).
fn isqrt_u64_fast(n: u64) -> u64 {
    // √n for n in Q64 is the root in Q32, so the same integer; under 2³²
    // within a few units (and never negative).
    let estimate = root_q64(n as u128).map_or(0, |root| root.value);
    let mut root = (estimate.clamp(0, u32::MAX as i64)) as u32;
    // r² as a 64-bit product (r < 2³²); the root is at most 2³² − 1, as
    // 2⁶⁴ is above every n.
    let square = |r: u32| mul_u32_wide(r, r);
    while root > 0 && square(root) > n {
        root -= 1;
    }
    while root < u32::MAX && square(root + 1) <= n {
        root += 1;
    }
    root as u64
}

/// A root from [`root_q64`]: its value, and the parts it was made of.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Root {
    /// `√x` in Q32, rounded to within about 10⁻⁹ relative.
    pub value: i64,
    /// What a reciprocal of the root can start from.
    pub parts: RootParts,
}

/// The parts of a [`Root`] that `1/√x` can be taken from without
/// normalising `x` again: `√x = r1·2^exponent` (in Q32 units, `r1` in
/// [2²⁹, 2³¹)), and the table's `1/(2·r0)` that refined `r0` into `r1`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct RootParts {
    /// The refined root of the normalised `x`, Q30.
    pub r1: u32,
    /// `1/(2·r0)`, Q31, for the table's root `r0` (within 1.2·10⁻⁶).
    pub inv_2r0: u32,
    /// The power of two that scales `r1` to `√x` in Q32 (−30 to 34).
    pub exponent: i32,
}

/// `√x` for a Q64 `x`, in Q32: `x` scaled by 4ᵉ into `[1/4, 1)`, its root
/// from [`rim`]'s table (relative error under 1.6·10⁻⁵), then one Newton
/// step with `1/(2r)` from [`recip`]'s table instead of a division, which
/// squares the error: within about 10⁻⁹ relative (tested against the exact
/// root below). Two table reads and a few products, where a 64-bit
/// digit-by-digit root loops once per root bit. With the root, the parts
/// that `RowSpan::inv` (in `scan::conic`) takes `1/ρ` from.
#[inline(always)]
pub(crate) fn root_q64(x: u128) -> Option<Root> {
    // An even t with 2^(t−2) ≤ x < 2^t: m = x·2^(62−t) is in [2⁶⁰, 2⁶²).
    // By 64-bit halves: a `u128` shift by a variable is a long library
    // routine on a M0, and ρ² on a frame is in [2⁶⁴, 2⁹⁶) (ρ from 1 to
    // 2¹⁶ in Q32), where only the high half's length is needed.
    let (high, low) = ((x >> 64) as u64, x as u64);
    let (t, m) = if high == 0 {
        if low == 0 {
            return Some(Root::default());
        }
        let bits = bit_length_u64(low);
        let t = bits + (bits & 1); // at most 64
        (
            t,
            if t <= 62 {
                shl_u64(low, 62 - t)
            } else {
                low >> (t - 62)
            },
        )
    } else {
        let bits = 64 + bit_length_u64(high);
        let t = bits + (bits & 1); // 66 to 128
        let shift = t - 62; // 4 to 66
        let m = if shift < 64 {
            shl_u64(high, 64 - shift) | shr_u64(low, shift)
        } else {
            high >> (shift - 64)
        };
        (t, m)
    };
    let r0 = rim((m >> 32) as u32); // √(m/2⁶²) in Q30, in [2²⁹, 2³⁰]

    // r1 = r0 + (m/2⁶² − r0²)/(2·r0): the difference is Q60 and under
    // 2⁴⁵ in size, so it fits an i32 as Q44.
    let diff = (m >> 2) as i64 - mul_u32_wide(r0, r0) as i64;
    let inv = recip(r0 << 1); // 1/(2·r0), Q31
    let correction = mul_hi((diff >> 16) as i32, inv) >> 13; // Q43 → Q30
    let r1 = (r0 as i64 + correction as i64) as u64; // under 2³¹

    // √x = √m·2^((t−62)/2) and √m = r1·2 (Q30 of √(m/2⁶²) times 2³¹).
    let exponent = (t as i32 - 62) / 2 + 1; // −30 to 34
    let root = match exponent {
        // r1·2³¹ is under 2⁶²: no check.
        0..=31 => shl_u64(r1, exponent as u32) as i64,
        32.. => i64::try_from((r1 as u128) << exponent).ok()?,
        _ => (r1 >> (-exponent) as u32) as i64,
    };
    Some(Root {
        value: root,
        parts: RootParts {
            r1: r1 as u32,
            inv_2r0: inv,
            exponent,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::{isqrt_u128_top_fast, root_q64};
    use crate::arith::isqrt::isqrt_u128_top;
    use crate::xorshift::xorshift64;

    #[test]
    fn the_run_time_root_is_the_const_one() {
        let mut random = xorshift64(0x6A09_E667_F3BC_C908);
        let check = |n: u128| assert_eq!(isqrt_u128_top_fast(n), isqrt_u128_top(n), "n = {n}");
        for _ in 0..200_000 {
            let wide = ((random() as u128) << 64) | random() as u128;
            check(wide >> (random() % 128));
        }
        // Squares and their neighbours at every size (where a root off by
        // one shows), and the ends.
        for bits in 0..64u32 {
            for r in [
                1u64 << bits,
                (1u64 << bits) + 1,
                (1u64 << bits).saturating_sub(1),
            ] {
                let square = r as u128 * r as u128;
                for n in [square.saturating_sub(1), square, square + 1] {
                    check(n);
                }
            }
        }
        for n in [
            0,
            1,
            2,
            3,
            u64::MAX as u128,
            u64::MAX as u128 + 1,
            u128::MAX,
        ] {
            check(n);
        }
    }

    #[test]
    fn root_q64_is_within_its_bound() {
        let mut x: u128 = 1;
        let mut random = xorshift64(0x9E37_79B9_7F4A_7C15);
        while x < 1 << 126 {
            for _ in 0..64 {
                let value = x + (random() as u128 % x.max(1));
                let exact = (value as f64).sqrt();
                let root = root_q64(value).unwrap().value as f64;
                // About 10⁻⁹ relative, plus one unit for the rounding.
                assert!(
                    (root - exact).abs() <= exact * 2e-9 + 1.0,
                    "{value}: {root} vs {exact}"
                );
            }
            x <<= 1;
        }
    }
}
