//! Integer square roots, digit by digit (and, at run time, from a table).
//!
//! The cores fixray runs on (Cortex-M0, RV32IMC) have no divide instruction,
//! so Newton's method, which divides every step, costs a library call per
//! step. The digit-by-digit method (the binary form of the schoolbook method;
//! see Hacker's Delight, 2nd ed., §11-1, figure 11-4) needs only shifts,
//! adds and compares: one result bit per iteration.
//!
//! Contracts, each tested exactly in this file and exhaustively in
//! `fixray-tests`:
//! - [`isqrt_u32`] and [`isqrt_u64`] return `r` with `r² ≤ n < (r+1)²`.
//! - [`isqrt_u128_top`] returns `r` and `ulp` with
//!   `r ≤ √n < r + ulp` and `ulp ≤ r / 2³⁰` (for `n ≥ 2⁶⁴`; exact below).

use crate::wide::mul_u32_wide;

/// The digit-by-digit loop for one unsigned width (Hacker's Delight,
/// fig. 11-4): one result bit per iteration, from the highest power of four
/// ≤ `n` down. `rem` stays `n − r²` for the root bits `r` found so far;
/// a bit is kept when its cost `2·r·b + b²` (that is `root + bit` in the
/// loop's scaled units) fits in `rem`. It ends with `root² ≤ n < (root+1)²`.
macro_rules! digit_by_digit {
    ($n:expr, $uint:ty) => {{
        let mut rem: $uint = $n;
        let mut root: $uint = 0;
        let mut bit: $uint = 1 << (<$uint>::BITS - 2);
        while bit > rem {
            bit >>= 2;
        }
        while bit != 0 {
            if rem >= root + bit {
                rem -= root + bit;
                root = (root >> 1) + bit;
            } else {
                root >>= 1;
            }
            bit >>= 2;
        }
        root
    }};
}

/// Floor of the square root of a `u32`: the `r` with `r² ≤ n < (r+1)²`.
///
/// ```
/// # use fixray::isqrt::isqrt_u32;
/// assert_eq!(isqrt_u32(99), 9);
/// assert_eq!(isqrt_u32(u32::MAX), 65_535);
/// ```
pub const fn isqrt_u32(n: u32) -> u16 {
    // root < 2^16 because n < 2^32.
    digit_by_digit!(n, u32) as u16
}

/// Floor of the square root of a `u64`: the `r` with `r² ≤ n < (r+1)²`.
///
/// ```
/// # use fixray::isqrt::isqrt_u64;
/// assert_eq!(isqrt_u64(1 << 40), 1 << 20);
/// assert_eq!(isqrt_u64(u64::MAX), u32::MAX);
/// ```
pub const fn isqrt_u64(n: u64) -> u32 {
    // Small inputs take the 32-bit loop: half the iterations, single words.
    if n <= u32::MAX as u64 {
        return isqrt_u32(n as u32) as u32;
    }
    digit_by_digit!(n, u64) as u32
}

/// Square root of a `u128` from its top 62 or 63 bits: returns `(r, ulp)`
/// with `r ≤ √n < r + ulp`.
///
/// For `n < 2⁶⁴` the root is exact (`ulp = 1`, so `r² ≤ n < (r+1)²`). Above,
/// `n` is shifted right by an even `2k` until it fits 63 bits, rooted exactly
/// and shifted back by `k`, so `ulp = 2ᵏ ≤ r / 2³⁰`: a relative error below
/// 2⁻³⁰, like a float with a 31-bit mantissa. fixray needs the root of a
/// discriminant in Q64 as Q32, and 31 significant bits are more than the
/// Q32 operands it is added to carry.
///
/// ```
/// # use fixray::isqrt::isqrt_u128_top;
/// assert_eq!(isqrt_u128_top(1 << 100), (1 << 50, 1 << 19));
/// assert_eq!(isqrt_u128_top(99), (9, 1));
/// ```
pub const fn isqrt_u128_top(n: u128) -> (u64, u64) {
    let (top, half) = top_bits(n);
    ((isqrt_u64(top) as u64) << half, 1 << half)
}

/// The bits of `n` that [`isqrt_u128_top`] roots, and half the even shift
/// that took them: all of `n` below 2⁶⁴ (no shift), else its top 62 or 63.
const fn top_bits(n: u128) -> (u64, u32) {
    if n <= u64::MAX as u128 {
        return (n as u64, 0);
    }
    let bits = 128 - n.leading_zeros();
    // The even shift that keeps 62 or 63 bits.
    let shift = (bits - 62) & !1;
    ((n >> shift) as u64, shift / 2)
}

/// [`isqrt_u128_top`] at run time, the same `(r, ulp)`: the root of the
/// same top bits from a table and a Newton step
/// ([`root_q64`](crate::conic::root_q64), within about 10⁻⁹ relative: a
/// few units), made exact by a square or two each way. On a M0 some 300
/// instructions where the digit-by-digit root of 64 bits takes 2,000. The
/// fast renderer's per-frame roots take it (its tables are in that
/// renderer's flash anyway); the exact renderer's keep the digit-by-digit
/// one, which the tables would cost some 6 KB of flash, and tables made
/// at compile time the `const` one.
pub(crate) fn isqrt_u128_top_fast(n: u128) -> (u64, u64) {
    let (top, half) = top_bits(n);
    (isqrt_u64_fast(top) << half, 1 << half)
}

/// [`isqrt_u64`] at run time (see [`isqrt_u128_top_fast`]).
fn isqrt_u64_fast(n: u64) -> u64 {
    // √n for n in Q64 is the root in Q32, so the same integer; under 2³²
    // within a few units (and never negative).
    let estimate = crate::conic::root_q64(n as u128).map_or(0, |(root, _)| root);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `r² ≤ n < (r+1)²`, checked in u128 so that `(r+1)²` cannot overflow.
    fn holds_u64(n: u64, root: u32) -> bool {
        let (n, r) = (n as u128, root as u128);
        r * r <= n && n < (r + 1) * (r + 1)
    }

    #[test]
    fn the_run_time_root_is_the_const_one() {
        let mut random = crate::xorshift::xorshift64(0x6A09_E667_F3BC_C908);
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
    fn u32_edges() {
        for n in [
            0,
            1,
            2,
            3,
            4,
            5,
            u32::MAX - 1,
            u32::MAX,
            1 << 31,
            (1 << 31) - 1,
        ] {
            assert!(holds_u64(n as u64, isqrt_u32(n) as u32), "n = {n}");
        }
    }

    #[test]
    fn u64_edges() {
        for r in [1u64, 2, 0xFFFF, 0x1_0000, 0xFFFF_FFFF] {
            for n in [r * r - 1, r * r, r * r + 1] {
                assert!(holds_u64(n, isqrt_u64(n)), "n = {n}");
            }
        }
        assert!(holds_u64(u64::MAX, isqrt_u64(u64::MAX)));
    }

    #[test]
    fn u128_top_bound_at_max() {
        for n in [u128::MAX, u128::MAX - 1, 1 << 64, (1 << 64) + 1, 1 << 127] {
            let (root, ulp) = isqrt_u128_top(n);
            let (r, u) = (root as u128, ulp as u128);
            assert!(r * r <= n, "n = {n}");
            // (r + ulp)² can pass u128::MAX only when √n is above 2⁶⁴ − ulp,
            // where the bound holds trivially.
            assert!(
                (r + u).checked_mul(r + u).is_none_or(|sq| sq > n),
                "n = {n}"
            );
            assert!(u << 30 <= r, "n = {n}");
        }
    }
}
