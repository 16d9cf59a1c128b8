//! Integer square roots, digit by digit. (The scanline renderer's run-time
//! roots, from a table and a Newton step, are in the crate's `arith::root`.)
//!
//! A Cortex-M0 has no divide instruction, so Newton's method, which divides
//! every step, costs a library call per step there (RV32IMC's M extension
//! divides, but in 32 bits: a 64- or 128-bit quotient is a library call too). The digit-by-digit method (the binary form of the schoolbook method;
//! see Hacker's Delight, 2nd ed., §11-1, figure 11-4) needs only shifts,
//! adds and compares: one result bit per iteration.
//!
//! Contracts, each tested exactly in this file and exhaustively in
//! `fixray-tests`:
//! - [`isqrt_u32`] and [`isqrt_u64`] return `r` with `r² ≤ n < (r+1)²`.
//! - [`isqrt_u128_top`] returns `r` and `ulp` with
//!   `r ≤ √n < r + ulp` and `ulp ≤ r / 2³⁰` (for `n ≥ 2⁶⁴`; exact below).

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
pub(crate) const fn top_bits(n: u128) -> (u64, u32) {
    if n <= u64::MAX as u128 {
        return (n as u64, 0);
    }
    let bits = 128 - n.leading_zeros();
    // The even shift that keeps 62 or 63 bits.
    let shift = (bits - 62) & !1;
    ((n >> shift) as u64, shift / 2)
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
