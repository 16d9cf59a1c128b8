//! Wide products from 16-bit pieces, for a core without a 64-bit multiply.
//!
//! A Cortex-M0's `MULS` gives the low 32 bits of a 32×32 product and
//! nothing more (cores with a long multiply use it instead: see
//! [`mul_u32_wide`]), so Rust's `u64` product is a library call
//! (`__aeabi_lmul`) and an `i128` product of two `i64` several of them.
//! The row set-up's products are built here instead from [`mul_u32_wide`]
//! (four `MULS`, inline), skipping the pieces whose high words are zero.
//! Every function is exact, and tested against Rust's own product below.
//!
//! Each name says what happens where the result does not fit, as Rust's
//! and `fixed`'s do: `checked_*` returns `None`, `wrapping_*` wraps modulo
//! its width, and a plain name (`mul_u32_wide`, `mul_i64_wide`,
//! `mul_q32_wide`, `mul_hi`, …) cannot overflow: its result type holds
//! every product of its operands' types.

use fixed::types::{I32F32, I64F64};

/// `a·b`, exactly: `mul_u32_pieces` where the core has no long multiply
/// (`fixray_mul32`, from `build.rs`), the hardware's `UMULL` (or `MULHU`)
/// everywhere else.
#[inline(always)]
pub(crate) fn mul_u32_wide(a: u32, b: u32) -> u64 {
    #[cfg(fixray_mul32)]
    return mul_u32_pieces(a, b);
    #[cfg(not(fixray_mul32))]
    return a as u64 * b as u64;
}

/// `a·b`, exactly, from four 16×16-bit products.
// (Compiled where used, and for its test on the host.)
#[cfg(any(fixray_mul32, test))]
#[inline(always)]
pub(crate) fn mul_u32_pieces(a: u32, b: u32) -> u64 {
    let (a_hi, a_lo) = (a >> 16, a & 0xFFFF);
    let (b_hi, b_lo) = (b >> 16, b & 0xFFFF);
    let low = a_lo * b_lo;
    // The two cross products, each under 2³², may carry out of 32 bits.
    let (middle, carry) = (a_lo * b_hi).overflowing_add(a_hi * b_lo);
    let (low, carry_low) = low.overflowing_add(middle << 16);
    let high = a_hi * b_hi + (middle >> 16) + ((carry as u32) << 16) + carry_low as u32;
    ((high as u64) << 32) | low as u64
}

/// `⌊a·b/2³²⌋` (rounded toward −∞, as `(a as i128 * b as i128) >> 32`), or
/// `None` if it does not fit an `i64`: the product of two Q32 numbers in
/// Q32. One to four [`mul_u32_wide`] products, as the magnitudes' high
/// words are zero or not.
#[inline(always)]
pub(crate) fn checked_mul_q32(a: i64, b: i64) -> Option<i64> {
    let negative = (a < 0) != (b < 0);
    let (a, b) = (a.unsigned_abs(), b.unsigned_abs());
    let (a_hi, a_lo) = ((a >> 32) as u32, a as u32);
    let (b_hi, b_lo) = ((b >> 32) as u32, b as u32);
    let low = mul_u32_wide(a_lo, b_lo);
    // |a·b| = q·2³² + (low mod 2³²).
    let mut q = low >> 32;
    if a_hi != 0 {
        q = q.checked_add(mul_u32_wide(a_hi, b_lo))?;
    }
    if b_hi != 0 {
        q = q.checked_add(mul_u32_wide(a_lo, b_hi))?;
        if a_hi != 0 {
            let high = mul_u32_wide(a_hi, b_hi);
            if high >> 32 != 0 {
                return None;
            }
            q = q.checked_add(high << 32)?;
        }
    }
    if negative {
        // ⌊−x⌋ = −⌈x⌉.
        let q = q.checked_add((low as u32 != 0) as u64)?;
        (q <= 1 << 63).then(|| (q as i64).wrapping_neg())
    } else {
        i64::try_from(q).ok()
    }
}

/// `⌊a·b/2³²⌋`: what `(a as i64 * b as i64) >> 32` computes, from four
/// 16-bit products where the core has no 32×32→64 multiply (a Cortex-M0
/// would call a library routine), the hardware's `SMULL` elsewhere.
#[inline(always)]
pub(crate) fn mul_hi(a: i32, b: u32) -> i32 {
    #[cfg(fixray_mul32)]
    return mul_hi_pieces(a, b);
    #[cfg(not(fixray_mul32))]
    return ((a as i64 * b as i64) >> 32) as i32;
}

/// [`mul_hi`] from 16-bit pieces (the Cortex-M0's way, `fixray_mul32`).
// (Compiled where used, and for its test on the host.)
#[cfg(any(fixray_mul32, test))]
#[inline(always)]
pub(crate) fn mul_hi_pieces(a: i32, b: u32) -> i32 {
    let (a_hi, a_lo) = (a >> 16, (a as u32) & 0xFFFF);
    let (b_hi, b_lo) = (b >> 16, b & 0xFFFF);
    // a·b = a_hi·b_hi·2³² + (a_hi·b_lo + a_lo·b_hi)·2¹⁶ + a_lo·b_lo.
    let high = a_hi.wrapping_mul(b_hi as i32); // |·| < 2³¹
    let cross_signed = a_hi.wrapping_mul(b_lo as i32); // |·| < 2³¹
    let cross_unsigned = a_lo * b_hi; // < 2³²
    let low = a_lo * b_lo; // < 2³²

    // The bits below 2¹⁶ of the cross terms and the top of `low` carry.
    let carry = ((cross_signed as u32 & 0xFFFF) + (cross_unsigned & 0xFFFF) + (low >> 16)) >> 16;
    high.wrapping_add(cross_signed >> 16)
        .wrapping_add((cross_unsigned >> 16) as i32)
        .wrapping_add(carry as i32)
}

/// `a·b` for two `i32`, exactly: `mul_i32_pieces` where the core has no
/// long multiply (`fixray_mul32`: Rust's `i64` product is a library call
/// there), the hardware's `SMULL` (or `MUL`/`MULH`) everywhere else, as
/// [`mul_u32_wide`] does.
#[inline(always)]
pub(crate) fn mul_i32_wide(a: i32, b: i32) -> i64 {
    #[cfg(fixray_mul32)]
    return mul_i32_pieces(a, b);
    #[cfg(not(fixray_mul32))]
    return a as i64 * b as i64;
}

/// `a·b`, exactly: [`mul_u32_wide`] of the magnitudes, the sign put back.
// (Compiled where used, and for its test on the host.)
#[cfg(any(fixray_mul32, test))]
#[inline(always)]
pub(crate) fn mul_i32_pieces(a: i32, b: i32) -> i64 {
    // |a·b| ≤ 2⁶², an i64.
    let magnitude = mul_u32_wide(a.unsigned_abs(), b.unsigned_abs()) as i64;
    if (a < 0) != (b < 0) {
        magnitude.wrapping_neg()
    } else {
        magnitude
    }
}

/// [`checked_mul_q32`] for a `b` under 2³²: `⌊a·b/2³²⌋`, or `None` if it does not
/// fit an `i64`. With `a = hi·2³² + lo` (`hi` signed, `lo` unsigned) that
/// is `hi·b + ⌊lo·b/2³²⌋` exactly: two [`mul_u32_wide`] products, and no
/// 64-bit signs or rounding to fix, which [`checked_mul_q32`] has even where it
/// too takes two products.
#[inline(always)]
pub(crate) fn checked_mul_q32_u32(a: i64, b: u32) -> Option<i64> {
    let hi = (a >> 32) as i32;
    let low = (mul_u32_wide(a as u32, b) >> 32) as i64;
    // |hi| ≤ 2³¹ and b < 2³²: the magnitude is under 2⁶³. (A `hi` under
    // 2¹⁶ in size, the usual one (a pixel coordinate's offset, a radius in
    // them), takes two 16-bit products where the core has no long
    // multiply.)
    let high = mul_small_u32(hi.unsigned_abs(), b) as i64;
    let high = if hi < 0 { high.wrapping_neg() } else { high };
    high.checked_add(low)
}

/// [`mul_u32_wide`] for an `a` that is usually under 2¹⁶: where the core
/// has no long multiply, `mul_small_pieces`.
#[inline(always)]
pub(crate) fn mul_small_u32(a: u32, b: u32) -> u64 {
    #[cfg(fixray_mul32)]
    return mul_small_pieces(a, b);
    #[cfg(not(fixray_mul32))]
    return mul_u32_wide(a, b);
}

/// `a·b`, exactly: for an `a` under 2¹⁶ `a·b_hi·2¹⁶ + a·b_lo` (two 32-bit
/// products), else [`mul_u32_pieces`]' four.
// (Compiled where used, and for its test on the host.)
#[cfg(any(fixray_mul32, test))]
#[inline(always)]
fn mul_small_pieces(a: u32, b: u32) -> u64 {
    if a >> 16 == 0 {
        // Each product under 2³² (a, and each half of b, under 2¹⁶).
        return (((a * (b >> 16)) as u64) << 16) + (a * (b & 0xFFFF)) as u64;
    }
    mul_u32_pieces(a, b)
}

/// `x·k`, or `None` if it does not fit an `i64`: a Q32 value times a
/// pixel coordinate. One or two [`mul_u32_wide`] products.
#[inline]
pub(crate) fn checked_mul_i64_i32(x: i64, k: i32) -> Option<i64> {
    let negative = (x < 0) != (k < 0);
    let (x, k) = (x.unsigned_abs(), k.unsigned_abs());
    let mut magnitude = mul_u32_wide(x as u32, k);
    let x_hi = (x >> 32) as u32;
    if x_hi != 0 {
        let high = mul_u32_wide(x_hi, k);
        if high >> 32 != 0 {
            return None;
        }
        magnitude = magnitude.checked_add(high << 32)?;
    }
    if negative {
        (magnitude <= 1 << 63).then(|| (magnitude as i64).wrapping_neg())
    } else {
        i64::try_from(magnitude).ok()
    }
}

/// `x·k` modulo 2⁶⁴ (Rust's `wrapping_mul`), from one [`mul_u32_wide`]
/// product and one `MULS`.
#[inline]
pub(crate) fn wrapping_mul_i64_i32(x: i64, k: i32) -> i64 {
    let (x, k_abs) = (x as u64, k.unsigned_abs());
    // x·|k| mod 2⁶⁴ = x_lo·|k| + (x_hi·|k| mod 2³²)·2³².
    let low = mul_u32_wide(x as u32, k_abs);
    let high = ((x >> 32) as u32).wrapping_mul(k_abs);
    let magnitude = low.wrapping_add((high as u64) << 32) as i64;
    if k < 0 {
        magnitude.wrapping_neg()
    } else {
        magnitude
    }
}

/// `a·b` as an `i128`, exactly (every product of two `i64` fits), from
/// four [`mul_u32_wide`] products of the magnitudes.
#[inline]
pub(crate) fn mul_i64_wide(a: i64, b: i64) -> i128 {
    let negative = (a < 0) != (b < 0);
    let (a, b) = (a.unsigned_abs(), b.unsigned_abs());
    let (a_hi, a_lo) = ((a >> 32) as u32, a as u32);
    let (b_hi, b_lo) = ((b >> 32) as u32, b as u32);
    let middle = mul_u32_wide(a_hi, b_lo) as u128 + mul_u32_wide(a_lo, b_hi) as u128;
    // |a·b| ≤ 2¹²⁶: the sum cannot overflow.
    let magnitude = mul_u32_wide(a_lo, b_lo) as u128
        + (middle << 32)
        + ((mul_u32_wide(a_hi, b_hi) as u128) << 64);
    if negative {
        -(magnitude as i128)
    } else {
        magnitude as i128
    }
}

/// [`mul_i64_wide`] from none to four products, as the operands are zero
/// (a level camera's forms have zero components) and the magnitudes' high
/// words are zero or not (most of a frame's forms' parts are under 1 in
/// Q32): out of line, for the per-frame forms.
#[inline(never)]
pub(crate) fn mul_i64_wide_short(a: i64, b: i64) -> i128 {
    if a == 0 || b == 0 {
        return 0;
    }
    let negative = (a < 0) != (b < 0);
    let (a, b) = (a.unsigned_abs(), b.unsigned_abs());
    let (a_hi, a_lo) = ((a >> 32) as u32, a as u32);
    let (b_hi, b_lo) = ((b >> 32) as u32, b as u32);
    // |a·b| ≤ 2¹²⁶: no sum can overflow.
    let mut magnitude = mul_u32_wide(a_lo, b_lo) as u128;
    if a_hi != 0 {
        magnitude += (mul_u32_wide(a_hi, b_lo) as u128) << 32;
        if b_hi != 0 {
            magnitude += (mul_u32_wide(a_hi, b_hi) as u128) << 64;
        }
    }
    if b_hi != 0 {
        magnitude += (mul_u32_wide(a_lo, b_hi) as u128) << 32;
    }
    if negative {
        -(magnitude as i128)
    } else {
        magnitude as i128
    }
}

/// `a·b` with every bit kept, Q64 (every product of two Q32 values fits
/// it): `fixed`'s `I32F32::wide_mul`, the same bits. Where the core has no long multiply (`fixray_mul32`) from
/// [`mul_i64_wide`], instead of the four `__aeabi_lmul` calls of Rust's
/// `i128` product; elsewhere `fixed`'s own, which the long multiply makes
/// short (this route there is only more code).
#[inline]
pub(crate) fn mul_q32_wide(a: I32F32, b: I32F32) -> I64F64 {
    #[cfg(fixray_mul32)]
    return I64F64::from_bits(mul_i64_wide(a.to_bits(), b.to_bits()));
    #[cfg(not(fixray_mul32))]
    return a.wide_mul(b);
}

/// `⌊x·k/2³²⌋`, or `None` if `x·k` itself does not fit an `i128`: what
/// `x.checked_mul(k as i128)? >> 32` gives. Where the magnitudes' bit
/// lengths add up to at most 127 the product fits, and it is assembled
/// from two to five [`mul_u32_wide`] products and up to two `MULS` (the
/// pieces at 2⁹⁶ need only their low words, those past 2¹²⁸ none; those
/// of a zero high half of `|x|` or high word of `|k|` are left out);
/// otherwise Rust's checked product decides.
#[inline(never)]
pub(crate) fn checked_mul_i128_i64_q32(x: i128, k: i64) -> Option<i128> {
    // A zero part (the forms of a frame without roll have several) costs
    // no product.
    if x == 0 {
        return Some(0);
    }
    let (magnitude_x, magnitude_k) = (x.unsigned_abs(), k.unsigned_abs());
    if bit_length_u128(magnitude_x) + bit_length_u64(magnitude_k) > 127 {
        return Some(x.checked_mul(k as i128)? >> 32);
    }
    let limb = |i: u32| (magnitude_x >> (32 * i)) as u32;
    let (k_lo, k_hi) = (magnitude_k as u32, (magnitude_k >> 32) as u32);
    let at = |value: u64, words: u32| (value as u128) << (32 * words);
    // The pieces of a zero high half of |x| or high word of |k| are left
    // out (most of a frame's parts are under 1, 2⁶⁴ in Q64).
    let x_high = (magnitude_x >> 64) != 0;
    let mut product =
        at(mul_u32_wide(limb(0), k_lo), 0).wrapping_add(at(mul_u32_wide(limb(1), k_lo), 1));
    if x_high {
        product = product
            .wrapping_add(at(mul_u32_wide(limb(2), k_lo), 2))
            .wrapping_add(at(limb(3).wrapping_mul(k_lo) as u64, 3));
    }
    if k_hi != 0 {
        product = product
            .wrapping_add(at(mul_u32_wide(limb(0), k_hi), 1))
            .wrapping_add(at(mul_u32_wide(limb(1), k_hi), 2));
        if x_high {
            product = product.wrapping_add(at(limb(2).wrapping_mul(k_hi) as u64, 3));
        }
    }
    // The product is under 2¹²⁷; ⌊−p/2³²⌋ = −⌈p/2³²⌉.
    Some(if (x < 0) != (k < 0) {
        -(((product + 0xFFFF_FFFF) >> 32) as i128)
    } else {
        (product >> 32) as i128
    })
}

/// `x·k` word by word: the low 128 bits and the carry out of them (under
/// 2³²), from up to four [`mul_u32_wide`] products, none for a zero word
/// (each step's sum is under 2⁶⁴). The products below share it.
#[inline(always)]
fn mul_u128_u32(x: u128, k: u32) -> (u128, u64) {
    let (mut product, mut carry) = (0u128, 0u64);
    for i in 0..4 {
        let limb = (x >> (32 * i)) as u32;
        // A zero top word (most of a frame's forms are under 2⁹⁶) adds
        // only the carry.
        let step = if limb == 0 {
            carry
        } else {
            mul_u32_wide(limb, k) + carry
        };
        product |= ((step as u32) as u128) << (32 * i);
        carry = step >> 32;
    }
    (product, carry)
}

/// The signed product of magnitudes `|x|·|k|` (with its carry, from
/// [`mul_u128_u32`]), negative if `negative`, or `None` if it does not fit
/// an `i128`.
#[inline(always)]
fn checked_signed_product((product, carry): (u128, u64), negative: bool) -> Option<i128> {
    if carry != 0 {
        return None;
    }
    if negative {
        // −2¹²⁷ is the one negative value past i128::MAX.
        0i128.checked_sub_unsigned(product)
    } else {
        i128::try_from(product).ok()
    }
}

/// `x·k`, or `None` if it does not fit an `i128` (what `x.checked_mul(k
/// as i128)` gives): up to four [`mul_u32_wide`] products of the
/// magnitude's words, where Rust's checked `i128` product is a chain of
/// library calls on a Cortex-M0.
pub(crate) fn checked_mul_i128_u32(x: i128, k: u32) -> Option<i128> {
    checked_signed_product(mul_u128_u32(x.unsigned_abs(), k), x < 0)
}

/// `x·k`, or `None` if it does not fit an `i128` (what `x.checked_mul(k
/// as i128)` gives), as [`checked_mul_i128_u32`] for a `k` of either sign.
pub(crate) fn checked_mul_i128_i32(x: i128, k: i32) -> Option<i128> {
    let magnitude = mul_u128_u32(x.unsigned_abs(), k.unsigned_abs());
    checked_signed_product(magnitude, (x < 0) != (k < 0))
}

/// `x·k` modulo 2¹²⁸ (Rust's `wrapping_mul`), from [`mul_u128_u32`]: the
/// two's complement words times `|k|` are `x·|k|` modulo 2¹²⁸, negated for
/// a negative `k`.
pub(crate) fn wrapping_mul_i128_i32(x: i128, k: i32) -> i128 {
    let (product, _) = mul_u128_u32(x as u128, k.unsigned_abs());
    let product = product as i128;
    if k < 0 {
        product.wrapping_neg()
    } else {
        product
    }
}

/// `x >> s` for `s < 64`, from 32-bit shifts: a `u64` shift by a variable
/// is a library call on a Cortex-M0 (`__aeabi_llsr`).
#[inline(always)]
pub(crate) fn shr_u64(x: u64, s: u32) -> u64 {
    let (high, low) = ((x >> 32) as u32, x as u32);
    match s {
        0 => x,
        1..=31 => (((high >> s) as u64) << 32) | ((low >> s) | (high << (32 - s))) as u64,
        _ => high.checked_shr(s - 32).unwrap_or(0) as u64,
    }
}

/// `x << s` for `s < 64`, from 32-bit shifts ([`shr_u64`]'s mirror).
#[inline(always)]
pub(crate) fn shl_u64(x: u64, s: u32) -> u64 {
    let (high, low) = ((x >> 32) as u32, x as u32);
    match s {
        0 => x,
        1..=31 => ((((high << s) | (low >> (32 - s))) as u64) << 32) | (low << s) as u64,
        _ => (low.checked_shl(s - 32).unwrap_or(0) as u64) << 32,
    }
}

/// The number of significant bits of `x` (0 for 0), by two compares and
/// a byte's from [`BYTE_BITS`]: `leading_zeros` is a library call on a
/// Cortex-M0 (no `CLZ`), and the table replaces the last three of five
/// compare-and-shift steps by one load.
#[inline(always)]
pub(crate) fn bit_length_u32(x: u32) -> u32 {
    let (byte, bits) = if x >> 16 != 0 {
        if x >> 24 != 0 {
            (x >> 24, 24)
        } else {
            (x >> 16, 16)
        }
    } else if x >> 8 != 0 {
        (x >> 8, 8)
    } else {
        (x, 0)
    };
    bits + BYTE_BITS.get(byte as usize).map_or(8, |&b| u32::from(b))
}

/// The bit length of each byte.
static BYTE_BITS: [u8; 256] = {
    let mut table = [0; 256];
    let mut i = 1;
    while i < 256 {
        table[i] = table[i / 2] + 1;
        i += 1;
    }
    table
};

/// [`bit_length_u32`] for a `u64`.
#[inline(always)]
pub(crate) fn bit_length_u64(x: u64) -> u32 {
    match (x >> 32) as u32 {
        0 => bit_length_u32(x as u32),
        high => 32 + bit_length_u32(high),
    }
}

/// [`bit_length_u32`] for a `u128`.
#[inline(always)]
pub(crate) fn bit_length_u128(x: u128) -> u32 {
    match (x >> 64) as u64 {
        0 => bit_length_u64(x as u64),
        high => 64 + bit_length_u64(high),
    }
}

/// `a·b/2³⁰` (a Q30 product, or Q16 times Q30 to Q16) for a product
/// under `2^60.9` in size (beyond it the sum wraps), from three 16-bit
/// products, the same bits on every target: each cross term's floor takes
/// under one unit off and
/// the low product left out under four, so the result is at most six
/// units below `⌊a·b/2³⁰⌋` and never above it. (`a_hi·b_hi` is then under
/// 2^28.9, and each cross term under 2³¹.)
#[cfg(feature = "materials")]
#[inline(always)]
pub(crate) fn wrapping_mul_q30(a: i32, b: i32) -> i32 {
    let (a_hi, a_lo) = (a >> 16, a & 0xFFFF);
    let (b_hi, b_lo) = (b >> 16, b & 0xFFFF);
    (a_hi.wrapping_mul(b_hi) << 2)
        .wrapping_add(a_hi.wrapping_mul(b_lo) >> 14)
        .wrapping_add(a_lo.wrapping_mul(b_hi) >> 14)
}

#[cfg(test)]
mod tests {
    #[cfg(feature = "materials")]
    use super::wrapping_mul_q30;
    use super::{
        bit_length_u128, bit_length_u32, bit_length_u64, checked_mul_i128_i32,
        checked_mul_i128_i64_q32, checked_mul_i128_u32, checked_mul_i64_i32, checked_mul_q32,
        checked_mul_q32_u32, mul_hi_pieces, mul_i32_pieces, mul_i32_wide, mul_i64_wide,
        mul_i64_wide_short, mul_small_pieces, mul_u32_pieces, mul_u32_wide, shl_u64, shr_u64,
        wrapping_mul_i128_i32, wrapping_mul_i64_i32, I32F32, I64F64,
    };
    use crate::xorshift::xorshift64;

    #[test]
    fn mul_u32_pieces_and_mul_small_pieces_are_the_product() {
        // (The M0's paths, tested here on the host, where `mul_u32_wide`
        // is the hardware product; `mul_small_pieces` on both of its
        // routes, an `a` under 2¹⁶ and one over.)
        let edges = [0, 1, 0xFFFF, 0x1_0000, 0x8000_0000, u32::MAX - 1, u32::MAX];
        for a in edges {
            for b in edges {
                assert_eq!(mul_u32_pieces(a, b), a as u64 * b as u64, "{a} · {b}");
                assert_eq!(mul_small_pieces(a, b), a as u64 * b as u64, "{a} · {b}");
                assert_eq!(mul_u32_wide(a, b), a as u64 * b as u64, "{a} · {b}");
            }
        }
        let mut random = xorshift64(0x9E37_79B9_7F4A_7C15);
        for _ in 0..100_000 {
            let (a, b) = ((random() as u32) >> (random() % 32), random() as u32);
            assert_eq!(mul_u32_pieces(a, b), a as u64 * b as u64, "{a} · {b}");
            assert_eq!(mul_small_pieces(a, b), a as u64 * b as u64, "{a} · {b}");
        }
    }

    #[test]
    fn mul_hi_pieces_is_the_high_word() {
        let mut random = xorshift64(0x0123_4567_89AB_CDEF);
        for _ in 0..100_000 {
            let seed = random();
            let a = (seed as i32) >> (seed >> 59);
            let b = (seed >> 32) as u32;
            assert_eq!(mul_hi_pieces(a, b), ((a as i64 * b as i64) >> 32) as i32);
        }
    }

    #[test]
    fn checked_mul_q32_is_the_shifted_product_or_none() {
        let exact = |a: i64, b: i64| i64::try_from((a as i128 * b as i128) >> 32).ok();
        let edges = [
            0,
            1,
            -1,
            (1 << 32) - 1,
            1 << 32,
            -(1 << 32),
            (1 << 32) + 1,
            1 << 47,
            -(1 << 47),
            i64::MAX,
            i64::MIN,
            i64::MIN + 1,
        ];
        for a in edges {
            for b in edges {
                assert_eq!(checked_mul_q32(a, b), exact(a, b), "{a} · {b}");
            }
        }
        let mut random = xorshift64(0x2545_F491_4F6C_DD1D);
        for _ in 0..100_000 {
            // Magnitudes of every size, so all four piece patterns and the
            // overflow edge are taken.
            let a = (random() as i64) >> (random() % 64);
            let b = (random() as i64) >> (random() % 64);
            assert_eq!(checked_mul_q32(a, b), exact(a, b), "{a} · {b}");
        }
    }

    /// Both `i128 × i32` products, checked and wrapping, against Rust's.
    #[test]
    fn checked_mul_i128_i32_products_are_rusts() {
        let mut random = xorshift64(0x94D0_49BB_1331_11EB);
        let check = |x: i128, k: i32| {
            assert_eq!(
                checked_mul_i128_i32(x, k),
                x.checked_mul(k as i128),
                "{x} · {k}"
            );
            assert_eq!(
                wrapping_mul_i128_i32(x, k),
                x.wrapping_mul(k as i128),
                "{x} · {k}"
            );
        };
        let edges = [
            0,
            1,
            -1,
            i128::MAX,
            i128::MIN,
            1 << 126,
            -(1 << 126),
            1 << 96,
            -(1 << 100) + 7,
        ];
        for x in edges {
            for k in [0, 1, -1, 2, -2, i32::MAX, i32::MIN] {
                check(x, k);
            }
        }
        for _ in 0..200_000 {
            let x = (((random() as u128) << 64 | random() as u128) as i128) >> (random() % 128);
            let k = (random() as i32) >> (random() % 32);
            check(x, k);
        }
    }

    #[test]
    fn checked_mul_i64_i32_is_the_product_or_none() {
        let exact = |x: i64, k: i32| x.checked_mul(k as i64);
        let edges = [
            0,
            1,
            -1,
            i64::MAX,
            i64::MIN,
            1 << 32,
            -(1 << 32),
            (1 << 62) / 3,
        ];
        for x in edges {
            for k in [0, 1, -1, 2, -2, 3, i32::MAX, i32::MIN] {
                assert_eq!(checked_mul_i64_i32(x, k), exact(x, k), "{x} · {k}");
            }
        }
        let mut random = xorshift64(0x1234_5678_9ABC_DEF1);
        for _ in 0..100_000 {
            let x = (random() as i64) >> (random() % 64);
            let k = (random() as i32) >> (random() % 32);
            assert_eq!(checked_mul_i64_i32(x, k), exact(x, k), "{x} · {k}");
        }
    }

    #[test]
    fn wrapping_mul_i64_i32_is_the_wrapping_product() {
        let mut random = xorshift64(0x0DDB_1A5E_5BAD_5EED);
        for _ in 0..100_000 {
            let x = random() as i64;
            let k = (random() as i32) >> (random() % 32);
            assert_eq!(
                wrapping_mul_i64_i32(x, k),
                x.wrapping_mul(k as i64),
                "{x} · {k}"
            );
        }
        for x in [0, 1, -1, i64::MAX, i64::MIN] {
            for k in [0, 1, -1, i32::MAX, i32::MIN] {
                assert_eq!(
                    wrapping_mul_i64_i32(x, k),
                    x.wrapping_mul(k as i64),
                    "{x} · {k}"
                );
            }
        }
    }

    #[test]
    fn shifts_by_halves_are_the_shifts() {
        let mut random = xorshift64(0x1234_5678_9ABC_DEF1);
        for case in 0..100_000u32 {
            let x = match case % 4 {
                0 => u64::MAX,
                1 => 1 << (random() % 64),
                _ => random() >> (random() % 64),
            };
            let s = case % 64;
            assert_eq!(shr_u64(x, s), x >> s, "{x} >> {s}");
            assert_eq!(shl_u64(x, s), x << s, "{x} << {s}");
        }
    }

    #[test]
    fn bit_lengths_are_the_leading_zeros_complements() {
        for shift in 0..128 {
            for x in [1u128 << shift, (1u128 << shift) - 1, (1u128 << shift) | 1] {
                assert_eq!(bit_length_u128(x), 128 - x.leading_zeros(), "{x}");
                let x64 = x as u64;
                assert_eq!(bit_length_u64(x64), 64 - x64.leading_zeros(), "{x64}");
                let x32 = x as u32;
                assert_eq!(bit_length_u32(x32), 32 - x32.leading_zeros(), "{x32}");
            }
        }
        assert_eq!(bit_length_u128(u128::MAX), 128);
        // Every byte at each of the four places, with the bits below it
        // clear and set (the table's every entry, each compare's both ways).
        for byte in 0..256u32 {
            for place in [0, 8, 16, 24] {
                for x in [byte << place, (byte << place) | ((1 << place) - 1)] {
                    assert_eq!(bit_length_u32(x), 32 - x.leading_zeros(), "{x}");
                }
            }
        }
    }

    #[test]
    fn mul_i32_pieces_and_wide_are_the_product() {
        let mut random = xorshift64(0x2545_F491_4F6C_DD1D);
        let ends = [i32::MIN, i32::MIN + 1, -1, 0, 1, i32::MAX];
        let check = |a: i32, b: i32| {
            assert_eq!(mul_i32_pieces(a, b), a as i64 * b as i64, "{a} · {b}");
            assert_eq!(mul_i32_wide(a, b), a as i64 * b as i64, "{a} · {b}");
        };
        for &a in &ends {
            for &b in &ends {
                check(a, b);
            }
        }
        for _ in 0..100_000 {
            check(
                (random() as i32) >> (random() % 32),
                (random() as i32) >> (random() % 32),
            );
        }
    }

    #[test]
    fn checked_mul_q32_u32_is_the_floor_of_the_product() {
        let mut random = xorshift64(0xA076_1D64_78BD_642F);
        let exact = |a: i64, b: i64| i64::try_from((a as i128 * b as i128) >> 32).ok();
        let ends = [i64::MIN, i64::MIN + 1, -1, 0, 1, i64::MAX];
        for case in 0..200_000 {
            let a = match ends.get(case) {
                Some(&end) => end,
                None => (random() as i64) >> (random() % 64),
            };
            let b32 = match case % 7 {
                0 => u32::MAX,
                1 => 0,
                _ => (random() as u32) >> (random() % 32),
            };
            assert_eq!(
                checked_mul_q32_u32(a, b32),
                exact(a, b32 as i64),
                "{a} · {b32}"
            );
            // Where it fits, the same as the general product.
            if let Some(q) = exact(a, b32 as i64) {
                assert_eq!(checked_mul_q32(a, b32 as i64), Some(q));
            }
        }
    }

    #[test]
    fn mul_i64_wide_is_the_product() {
        let mut random = xorshift64(0x5DEE_CE66_D1CE_4E5B);
        for _ in 0..100_000 {
            let a = (random() as i64) >> (random() % 64);
            let b = (random() as i64) >> (random() % 64);
            assert_eq!(mul_i64_wide(a, b), a as i128 * b as i128, "{a} · {b}");
            assert_eq!(mul_i64_wide_short(a, b), a as i128 * b as i128, "{a} · {b}");
            // So `mul_q32_wide`'s M0 route is `fixed`'s `wide_mul`, bit
            // for bit.
            let (a, b) = (I32F32::from_bits(a), I32F32::from_bits(b));
            assert_eq!(
                I64F64::from_bits(mul_i64_wide(a.to_bits(), b.to_bits())),
                a.wide_mul(b)
            );
        }
        for a in [0, 1, -1, i64::MAX, i64::MIN] {
            for b in [0, 1, -1, i64::MAX, i64::MIN] {
                assert_eq!(mul_i64_wide(a, b), a as i128 * b as i128, "{a} · {b}");
                assert_eq!(mul_i64_wide_short(a, b), a as i128 * b as i128, "{a} · {b}");
            }
        }
    }

    #[test]
    fn checked_mul_i128_i64_q32_is_the_checked_shifted_product() {
        let exact = |x: i128, k: i64| Some(x.checked_mul(k as i128)? >> 32);
        let mut random = xorshift64(0xC0FF_EE00_1234_5678);
        for _ in 0..100_000 {
            let x = (((random() as i128) << 64) | random() as i128) >> (random() % 128);
            let k = (random() as i64) >> (random() % 64);
            assert_eq!(checked_mul_i128_i64_q32(x, k), exact(x, k), "{x} · {k}");
        }
        let edges_x = [
            0,
            1,
            -1,
            i128::MAX,
            i128::MIN,
            1 << 100,
            -(1 << 100),
            (1 << 64) - 1,
        ];
        for x in edges_x {
            for k in [0, 1, -1, i64::MAX, i64::MIN, 1 << 26, -(1 << 27) + 1] {
                assert_eq!(checked_mul_i128_i64_q32(x, k), exact(x, k), "{x} · {k}");
            }
        }
    }

    #[test]
    fn checked_mul_i128_u32_is_the_checked_product() {
        let mut random = xorshift64(0x1357_9BDF_2468_ACE0);
        for _ in 0..200_000 {
            let x = (((random() as i128) << 64) | random() as i128) >> (random() % 128);
            let k = (random() as u32) >> (random() % 32);
            assert_eq!(
                checked_mul_i128_u32(x, k),
                x.checked_mul(k as i128),
                "{x} · {k}"
            );
        }
        for x in [
            0,
            1,
            -1,
            i128::MAX,
            i128::MIN,
            i128::MIN / 2,
            -(1 << 126) - 1,
        ] {
            for k in [0, 1, 2, 3, u32::MAX] {
                assert_eq!(
                    checked_mul_i128_u32(x, k),
                    x.checked_mul(k as i128),
                    "{x} · {k}"
                );
            }
        }
    }

    #[test]
    #[cfg(feature = "materials")]
    fn wrapping_mul_q30_is_at_most_six_units_below_the_floor() {
        let mut next = xorshift64(0x6A09_E667_F3BC_C908);
        let mut worst = 0;
        for case in 0..1_000_000u32 {
            // Magnitudes up to 2³¹ for one factor and 2^29.9 for the
            // other (products under 2^60.9), signs and ends mixed in.
            let a = (next() >> 32) as u32 as i32;
            let b = ((next() >> 34) as u32 as i32) >> (case % 3);
            let b = if case % 2 == 0 { b } else { b.wrapping_neg() };
            let (a, b) = if case % 7 == 0 { (b, a) } else { (a, b) };
            let exact = (i64::from(a) * i64::from(b)) >> 30;
            let got = i64::from(wrapping_mul_q30(a, b));
            assert!(got <= exact && exact - got <= 6, "{a}·{b}: {got} {exact}");
            worst = worst.max(exact - got);
        }
        // The bound is what the product reaches, not loose.
        assert!(worst >= 4, "{worst}");
    }
}
