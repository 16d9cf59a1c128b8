//! Exact integer divisions for a core without a divide instruction.
//!
//! A Cortex-M0 has no divide instruction: Rust's `u32` division is a
//! library call and its `u128` division, inlined, a long step per
//! quotient bit. The per-frame set-up divides a few dozen
//! times (normalising the camera and the light, `1/r` per sphere, the
//! tangent's quotient); these give the same quotients for less: a 16-bit
//! quotient digit per step, or one bit for the widest divisors
//! ([`checked_div_u128_to_u64`]). Each is tested against Rust's own division
//! below. Names say what happens where the quotient does not fit, as in
//! [`wide`](crate::arith::wide): `checked_` (`None`), `wrapping_`, or
//! plain for Rust's own panic.

use crate::arith::wide::{bit_length_u128, mul_u32_wide, shl_u64};

/// `⌊x/d⌋` if it is under 2⁶⁴ (`None` if not, or if `d = 0`): for a
/// divisor under 2⁶³ by long division in base 2¹⁶ ([`div_by_u63`]),
/// otherwise by shift and subtract, one quotient bit per step. The
/// per-frame ratios of [`conic`](crate::scan::conic) have quotients of
/// some 40 bits: base 2¹⁶ takes three steps for them where shift and
/// subtract takes 40, and the library's `u128` division 40 longer ones.
pub(crate) fn checked_div_u128_to_u64(x: u128, d: u128) -> Option<u64> {
    if d == 0 {
        return None;
    }
    if x < d {
        return Some(0);
    }
    // x/d lies in [2^(shift − 1), 2^(shift + 1)).
    let d_bits = bit_length_u128(d);
    let shift = bit_length_u128(x) - d_bits;
    if shift >= 64 {
        return u64::try_from(x / d).ok();
    }
    if d_bits < 64 {
        return Some(div_by_u63(x, d as u64, d_bits));
    }
    // `d << shift` has the bit length of x: no overflow.
    let mut divisor = d << shift;
    let (mut rest, mut quotient) = (x, 0u64);
    for _ in 0..shift + 1 {
        quotient <<= 1;
        if let Some(less) = rest.checked_sub(divisor) {
            rest = less;
            quotient |= 1;
        }
        divisor >>= 1;
    }
    Some(quotient)
}

/// [`checked_div_u128_to_u64`] for a divisor under 2⁶³ of `d_bits` significant
/// bits (`x ≥ d`, and the quotient under 2⁶⁴): long division in base
/// 2¹⁶, Knuth's Algorithm D (*The Art of Computer Programming*, vol. 2,
/// 4.3.1), whose every partial product is one 16×16-bit multiply on a
/// Cortex-M0.
///
/// Normalised (shifted until its top bit is set, `x` as far, which keeps
/// the quotient), the divisor's top digit `top` is in [2¹⁵, 2¹⁶), and
/// then each quotient digit `q` is within `[t/top − 2, t/top]` for `t`
/// the top two digits of the remainder so far (Knuth's theorem B). The
/// estimate `t/top` is taken as `t·y/2³²` with `y` about `2³²/top`
/// ([`per_digit`]), and made exact by steps down and up
/// (a few), which test the remainder itself: exact
/// whatever the estimate.
fn div_by_u63(x: u128, d: u64, d_bits: u32) -> u64 {
    // 1 to 63 (0 < d < 2⁶³); x < d·2⁶⁴ (the quotient fits a u64), so
    // x·2ˢ < 2¹²⁸: nothing is lost.
    let s = 64 - d_bits;
    let (d, x) = (shl_u64(d, s), x << s);
    let top = (d >> 48) as u32;
    let per_top = per_digit(top);
    // The remainder, under d, starts as x's top half (x < d·2⁶⁴).
    let (mut rest, mut low) = ((x >> 64) as u64, x as u64);
    // Leading quotient digits that are 0 (the window is under d): taken
    // into the remainder without a step (`table`'s quotients have some 40
    // bits of 64, so one or two of the four steps go).
    let mut digits = 4;
    while digits > 1 {
        let window = ((rest as u128) << 16) | (low >> 48) as u128;
        if window >= d as u128 {
            break;
        }
        (rest, low) = (window as u64, low << 16);
        digits -= 1;
    }
    let mut quotient = 0;
    for _ in 0..digits {
        // The remainder with the next digit of x: under d·2¹⁶. (Shifted
        // out of `low` at the top: a variable shift is a library call.)
        let window = ((rest as u128) << 16) | (low >> 48) as u128;
        low <<= 16;
        let t = (rest >> 32) as u32; // window's top two digits
        let mut digit = ((mul_u32_wide(t, per_top) >> 32) as u32).min(0xFFFF);
        let mut product = times_digit(d, digit);
        while product > window {
            digit -= 1;
            product -= d as u128;
        }
        let mut left = window - product;
        while left >= d as u128 {
            digit += 1;
            left -= d as u128;
        }
        // left < d: the next remainder.
        rest = left as u64;
        quotient = (quotient << 16) | digit as u64;
    }
    quotient
}

/// About `2³²/top` for `top` in [2¹⁵, 2¹⁶): from [`PER_DIGIT`]'s 8 bits,
/// one Newton step `y + y·(2³² − top·y)/2³²` (the error squared, to some
/// 2⁻¹⁴ relative, so that a digit's estimate is within a few units; the
/// steps after it make the digit exact whatever it is). No `u32`
/// division (a library call on a M0), and not the pixel loop's `1/a`
/// table, which would add its flash to every exact variant's.
#[inline(always)]
fn per_digit(top: u32) -> u32 {
    let seed = PER_DIGIT
        .get(((top >> 8) & 0x7F) as usize)
        .copied()
        .unwrap_or(0);
    // In (2¹⁶, 2¹⁷].
    let y = u32::from(seed) << 1;
    // 2³² − top·y, modulo 2³²: under 2²⁵ in size, so an i32.
    let error = top.wrapping_mul(y).wrapping_neg() as i32;
    // y·error/2³² by 15- and 16-bit pieces (a 32-bit product).
    y.wrapping_add((((y >> 2) as i32).wrapping_mul(error >> 9) >> 21) as u32)
}

/// `2³¹/top` for `top` at the middle of each of the 128 ranges `[2¹⁵ +
/// j·2⁸, 2¹⁵ + (j + 1)·2⁸)`, rounded down: [`per_digit`]'s seeds, half of
/// `2³²/top`.
static PER_DIGIT: [u16; 128] = {
    let mut table = [0; 128];
    let mut j = 0;
    while j < 128 {
        let middle = (1u64 << 15) + ((j as u64) << 8) + (1 << 7);
        table[j] = ((1u64 << 31) / middle) as u16;
        j += 1;
    }
    table
};

/// `d·digit` for a 16-bit `digit`, from four 16×16-bit products.
#[inline(always)]
fn times_digit(d: u64, digit: u32) -> u128 {
    let piece = |shift: u32| ((d >> shift) & 0xFFFF) as u32 * digit; // < 2³²
    let low = piece(0) as u64 + ((piece(16) as u64) << 16); // < 2⁴⁸
    let high = piece(32) as u64 + ((piece(48) as u64) << 16);
    low as u128 + ((high as u128) << 32)
}

/// `num/den` rounded toward zero: what Rust's `i128` division gives,
/// panic included, hence the plain name (`den = 0`, or `i128::MIN / −1`), by [`checked_div_u128_to_u64`]
/// where the quotient's magnitude is under 2⁶⁴, by Rust's division otherwise.
pub(crate) fn div_i128(num: i128, den: i128) -> i128 {
    let Some(magnitude) = checked_div_u128_to_u64(num.unsigned_abs(), den.unsigned_abs()) else {
        return num / den;
    };
    if (num < 0) != (den < 0) {
        -(magnitude as i128)
    } else {
        magnitude as i128
    }
}

/// `a/b` for Q32 bits `a` and `b`, in Q32: what `fixed`'s `I32F32`
/// division gives (`((a as i128) << 32) / b`, rounded toward zero, its low
/// 64 bits: wrapping where the quotient does not fit an `i64`; the
/// callers' quotients, a unit vector's parts and `1/r`, all do), through
/// [`div_i128`].
pub(crate) fn wrapping_div_q32(a: i64, b: i64) -> i64 {
    div_i128((a as i128) << 32, b as i128) as i64
}

/// `num / den` as Q32 (for `num`, `den` of the same format); `None` if it
/// does not fit an `i64` or `den` is 0, and at the edges of `i128`:
/// `den = i128::MIN`, `num = i128::MIN` with `den < 0`, and a negative
/// quotient with `|num·2³²| + |den| > 2¹²⁷` (so one of the two over 2¹²⁶;
/// past 2⁹⁵, of the cut values below), where the rounding's `+ den − 1`
/// would overflow.
///
/// Where `num·2³²` fits an `i128` (`|num| < 2⁹⁵`, as for every `num` made
/// from an `i64`) this is `⌊num·2³²/den⌋`, rounded toward −∞. Past that,
/// `num` and `den` are first both shifted right (each rounded toward −∞)
/// until `num` has 94 bits, and the cut quotient is rounded toward −∞:
/// where it fits an `i64`, the cut `den` still has at least 62 bits, so the
/// result is within 2⁻⁵⁹ relative of the exact quotient, but may lie a
/// little above its floor as well as below (`None` too if the cut `den`
/// is 0).
pub(crate) fn checked_ratio_q32(num: i128, den: i128) -> Option<i64> {
    if den == 0 {
        return None;
    }
    let (mut num, mut den) = if den < 0 {
        (num.checked_neg()?, den.checked_neg()?)
    } else {
        (num, den)
    };
    let scaled = match num.checked_mul(1 << 32) {
        Some(scaled) => scaled,
        None => {
            // num·2³² overflows: drop the same low bits from both (den keeps
            // at least 62 bits where the quotient fits an i64, so this costs
            // under 2⁻⁵⁹ relative, either way), then divide once.
            let shift = 128 - num.unsigned_abs().leading_zeros() - 94;
            num >>= shift;
            den >>= shift;
            if den == 0 {
                return None;
            }
            num * (1 << 32)
        }
    };
    // One division: ⌊scaled/den⌋ (den > 0), ⌊x⌋ = −⌈−x⌉ below 0.
    let quotient = if scaled >= 0 {
        checked_div_u128_to_u64(scaled as u128, den as u128)? as i128
    } else {
        let magnitude = scaled.checked_neg()?.checked_add(den - 1)?;
        -(checked_div_u128_to_u64(magnitude as u128, den as u128)? as i128)
    };
    i64::try_from(quotient).ok()
}

#[cfg(test)]
mod tests {
    use super::{
        checked_div_u128_to_u64, checked_ratio_q32, div_i128, per_digit, wrapping_div_q32,
    };
    use crate::xorshift::xorshift64;

    /// `a·b` in full, as `(high, low)` 128-bit words.
    fn product_256(a: u128, b: u128) -> (u128, u128) {
        const LOW: u128 = u64::MAX as u128;
        let (a1, a0, b1, b0) = (a >> 64, a & LOW, b >> 64, b & LOW);
        let (p00, p01, p10, p11) = (a0 * b0, a0 * b1, a1 * b0, a1 * b1);
        let middle = (p00 >> 64) + (p01 & LOW) + (p10 & LOW);
        let low = (p00 & LOW) | (middle << 64);
        (p11 + (p01 >> 64) + (p10 >> 64) + (middle >> 64), low)
    }

    /// `|a − b|` of two 256-bit values.
    fn distance_256(a: (u128, u128), b: (u128, u128)) -> (u128, u128) {
        let (big, small) = if a >= b { (a, b) } else { (b, a) };
        let (low, borrow) = big.1.overflowing_sub(small.1);
        (big.0 - small.0 - borrow as u128, low)
    }

    #[test]
    fn checked_ratio_q32_is_the_floor_or_within_its_bound() {
        let mut random = xorshift64(0xD1B5_4A32_D192_ED03);
        let wide = |random: &mut dyn FnMut() -> u64| {
            let value = ((random() as u128) << 64 | random() as u128) as i128;
            value >> (random() % 128)
        };
        let mut cut = 0;
        for case in 0..200_000u32 {
            let (num, den) = (wide(&mut random), wide(&mut random));
            let got = checked_ratio_q32(num, den);
            if den == 0 || den == i128::MIN || num == i128::MIN {
                continue;
            }
            // den's sign folded into num's.
            let (num, den) = if den < 0 { (-num, -den) } else { (num, den) };
            if num.checked_mul(1 << 32).is_some() {
                let exact = i64::try_from((num << 32).div_euclid(den)).ok();
                // The documented edge: a negative quotient whose
                // |num·2³²| + den passes i128.
                let edge = num < 0 && (num << 32).unsigned_abs() + den as u128 > 1 << 127;
                let expected = if edge { None } else { exact };
                assert_eq!(got, expected, "case {case}: {num} / {den}");
                continue;
            }
            // Past 2⁹⁵: |q·den − num·2³²| ≤ den·(2⁻⁵⁹·|q| + 2), exactly.
            let Some(q) = got else { continue };
            cut += 1;
            let magnitude = num.unsigned_abs();
            let scaled = (magnitude >> 96, magnitude << 32);
            let error = distance_256(product_256(q.unsigned_abs() as u128, den as u128), scaled);
            let bound = product_256(den as u128, ((q.unsigned_abs() >> 59) + 2) as u128);
            assert!(error <= bound, "case {case}: {num} / {den}: {q}");
        }
        assert!(cut > 1000, "only {cut} cases past 2⁹⁵");
    }

    #[test]
    fn checked_div_u128_to_u64_is_the_quotient_or_none() {
        let mut random = xorshift64(0x9E37_79B9_7F4A_7C15);
        let wide = |random: &mut dyn FnMut() -> u64| {
            let value = (random() as u128) << 64 | random() as u128;
            value >> (random() % 128)
        };
        let edges = [
            0,
            1,
            2,
            3,
            // The 64-bit remainder's edges: d just under 2⁶³, the largest
            // quotient under 2⁶⁴.
            (1 << 63) - 1,
            1 << 63,
            ((1 << 63) - 1) * (u64::MAX as u128) + (1 << 63) - 2,
            u64::MAX as u128,
            1 << 64,
            u128::MAX >> 1,
            u128::MAX,
        ];
        for x in edges {
            for d in edges {
                assert_eq!(
                    checked_div_u128_to_u64(x, d),
                    x.checked_div(d).and_then(|q| u64::try_from(q).ok())
                );
            }
        }
        for _ in 0..200_000 {
            let (x, d) = (wide(&mut random), wide(&mut random));
            let expected = x.checked_div(d).and_then(|q| u64::try_from(q).ok());
            assert_eq!(checked_div_u128_to_u64(x, d), expected, "{x} / {d}");
        }
    }

    #[test]
    fn per_digit_is_near_the_reciprocal() {
        // Every normalised top digit: within 2⁻¹⁴ of 2³²/top, relative.
        let mut worst: f64 = 0.0;
        for top in 1 << 15..1 << 16 {
            let exact = (1u64 << 32) as f64 / top as f64;
            let error = (per_digit(top) as f64 - exact).abs() / exact;
            worst = worst.max(error);
        }
        assert!(worst < 1.0 / (1 << 14) as f64, "{worst}");
        // Not loose: the seeds' 8 bits squared.
        assert!(worst > 1.0 / (1 << 17) as f64, "{worst}");
    }

    #[test]
    fn base_two_to_sixteen_digits_meet_their_hardest_cases() {
        // Divisors whose normalised top digit is smallest (2¹⁵) or largest
        // (2¹⁶ − 1), with low digits all 0 or all 1 (where the digit
        // estimate is furthest off), and quotients and remainders at
        // their ends, digits of 0 and 2¹⁶ − 1 among them.
        let mut random = xorshift64(0x8CB9_2BA7_2F3D_8DD7);
        for bits in 1..=63u32 {
            let (one, top) = (1u64 << (bits - 1), u64::MAX >> (64 - bits));
            let low = one.saturating_sub(1) >> 16;
            for d in [one, one | low, top, top & !low, top ^ (one >> 1).max(1)] {
                if d == 0 {
                    continue;
                }
                let quotients = [
                    1,
                    0xFFFF,
                    1 << 16,
                    0xFFFF_0000_FFFF,
                    u64::MAX,
                    random(),
                    random() >> (random() % 64),
                ];
                for q in quotients {
                    for r in [0, 1, d / 2, d - 1].into_iter().filter(|&r| r < d) {
                        let Some(x) = (q as u128 * d as u128).checked_add(r as u128) else {
                            continue;
                        };
                        assert_eq!(checked_div_u128_to_u64(x, d as u128), Some(q), "{x} / {d}");
                    }
                }
            }
        }
    }

    #[test]
    fn div_i128_and_wrapping_div_q32_are_rusts_and_fixeds_quotients() {
        let mut random = xorshift64(0x2545_F491_4F6C_DD1D);
        let edges = [
            0,
            1,
            -1,
            2,
            -2,
            1 << 32,
            -(1 << 32),
            i64::MAX,
            i64::MIN + 1,
            3,
        ];
        for a in edges {
            for b in edges.into_iter().filter(|&b| b != 0) {
                let (x, y) = (
                    fixed::types::I32F32::from_bits(a),
                    fixed::types::I32F32::from_bits(b),
                );
                let expected = ((a as i128) << 32).wrapping_div(b as i128) as i64;
                assert_eq!(wrapping_div_q32(a, b), expected, "{a} / {b}");
                if ((a as i128) << 32) / (b as i128) == expected as i128 {
                    assert_eq!(wrapping_div_q32(a, b), (x / y).to_bits(), "{a} / {b}");
                }
            }
        }
        for _ in 0..200_000 {
            let a = (random() as i64) >> (random() % 64);
            let b = (random() as i64) >> (random() % 64);
            if b == 0 {
                continue;
            }
            let wide = ((a as i128) << 32) / b as i128;
            assert_eq!(wrapping_div_q32(a, b), wide as i64, "{a} / {b}");
            let num = ((random() as i128) << 64 | random() as i128) >> (random() % 128);
            let den = ((random() as i128) << 64 | random() as i128) >> (random() % 128);
            if den != 0 {
                assert_eq!(div_i128(num, den), num / den, "{num} / {den}");
            }
        }
    }
}
