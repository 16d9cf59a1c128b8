//! Exact integer divisions for a core without a divide instruction.
//!
//! A Cortex-M0 has no divide instruction: Rust's `u32` division is a
//! library call and its `u128` division, inlined, costs about 96
//! instructions per quotient bit. The per-frame set-up divides a few dozen
//! times (normalising the camera and the light, `1/r` per sphere, the
//! tangent's quotient); these give the same quotients for less: one step per
//! quotient bit ([`div_u128_to_u64`]). Each is tested against Rust's own
//! division below.

use crate::wide::bit_length_u128;

/// `⌊x/d⌋` if it is under 2⁶⁴ (`None` if not, or if `d = 0`), by shift
/// and subtract, one quotient bit per step. The per-frame ratios of
/// [`conic`](crate::conic) have quotients of some 40 bits, where this is
/// about three times cheaper on a Cortex-M0 than the library's `u128`
/// division (one 96-instruction step per bit, inlined).
pub(crate) fn div_u128_to_u64(x: u128, d: u128) -> Option<u64> {
    if d == 0 {
        return None;
    }
    if x < d {
        return Some(0);
    }
    // x/d lies in [2^(shift − 1), 2^(shift + 1)).
    let shift = bit_length_u128(x) - bit_length_u128(d);
    if shift >= 64 {
        return u64::try_from(x / d).ok();
    }
    if let Ok(d) = u64::try_from(d) {
        if d < 1 << 63 {
            return Some(div_by_u63(x, d, shift));
        }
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

/// [`div_u128_to_u64`] for a divisor under 2⁶³, `shift` as computed
/// there (`x ≥ d`, `shift < 64`): the same steps on a 64-bit remainder.
/// The remainder starts as the top bits of `x` above the quotient's, which
/// are under `d` (their bit length is that of `d` less one), and takes
/// one more bit of `x` per step, so it stays under `2d < 2⁶⁴`; each step is
/// a few 32-bit instructions where the `u128` one is some thirty.
fn div_by_u63(x: u128, d: u64, shift: u32) -> u64 {
    let steps = shift + 1; // 1 to 64
    let mut rest = (x >> steps) as u64;
    // The low `steps` bits of x, left-aligned: the next bit is the top one.
    let mut low = (x as u64) << ((64 - steps) % 64);
    // `low` shifts out the dividend's bits at the top as the quotient's
    // come in at the bottom: after `steps` steps it is the quotient, which
    // so needs no register of its own (that, not the form of the shifts,
    // is what it saved on a M0), and the compare is the subtraction.
    for _ in 0..steps {
        rest = rest.wrapping_add(rest) | low >> 63;
        low = low.wrapping_add(low);
        if let Some(less) = rest.checked_sub(d) {
            rest = less;
            low |= 1;
        }
    }
    low
}

/// `num/den` rounded toward zero: what Rust's `i128` division gives,
/// panic included (`den = 0`, or `i128::MIN / −1`), by [`div_u128_to_u64`]
/// where the quotient's magnitude is under 2⁶⁴, by Rust's division otherwise.
pub(crate) fn div_i128(num: i128, den: i128) -> i128 {
    let Some(magnitude) = div_u128_to_u64(num.unsigned_abs(), den.unsigned_abs()) else {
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
/// 64 bits), through [`div_i128`].
pub(crate) fn div_q32(a: i64, b: i64) -> i64 {
    div_i128((a as i128) << 32, b as i128) as i64
}

#[cfg(test)]
mod tests {
    use super::{div_i128, div_q32, div_u128_to_u64};
    use crate::xorshift::xorshift64;

    #[test]
    fn div_u128_to_u64_is_the_quotient_or_none() {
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
                    div_u128_to_u64(x, d),
                    x.checked_div(d).and_then(|q| u64::try_from(q).ok())
                );
            }
        }
        for _ in 0..200_000 {
            let (x, d) = (wide(&mut random), wide(&mut random));
            let expected = x.checked_div(d).and_then(|q| u64::try_from(q).ok());
            assert_eq!(div_u128_to_u64(x, d), expected, "{x} / {d}");
        }
    }

    #[test]
    fn div_i128_and_div_q32_are_rusts_and_fixeds_quotients() {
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
                assert_eq!(div_q32(a, b), expected, "{a} / {b}");
                if ((a as i128) << 32) / (b as i128) == expected as i128 {
                    assert_eq!(div_q32(a, b), (x / y).to_bits(), "{a} / {b}");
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
            assert_eq!(div_q32(a, b), wide as i64, "{a} / {b}");
            let num = ((random() as i128) << 64 | random() as i128) >> (random() % 128);
            let den = ((random() as i128) << 64 | random() as i128) >> (random() % 128);
            if den != 0 {
                assert_eq!(div_i128(num, den), num / den, "{num} / {den}");
            }
        }
    }
}
