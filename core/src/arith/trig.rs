//! The tangent of half a field of view, in fixed point, once per frame.
//!
//! Taylor series of sin and cos in Q62, by Horner's rule with the
//! coefficients `1/n!` made at compile time, so that the frame's set-up
//! multiplies and never divides but once, for the quotient. fov is
//! validated to [1°, 150°], so the half-angle `x` is at most 75° = 1.309
//! rad; the first omitted term of either series, `x²⁰/20!`, is below
//! 10⁻¹³, far under the Q32 result's `DELTA` (2.3·10⁻¹⁰). (Not the terms
//! one by one, each divided by `2k·(2k + 1)`: a division each, which a
//! Cortex-M0 has no instruction for.)

use crate::arith::div::div_i128;
use crate::arith::wide::mul_i64_wide;
use fixed::types::{I16F16, I32F32};

/// One in Q62.
const ONE_Q62: i128 = 1 << 62;

/// π/360 in Q62: it turns the full fov in degrees into the half-angle in
/// radians. `round(π/360 · 2⁶²)`.
const HALF_DEG_TO_RAD_Q62: i128 = 40_244_552_544_872_905;

/// The last power in the series: sin to `x¹⁹/19!`, cos to `x¹⁸/18!`.
const LAST: usize = 19;

/// `1/n!` in Q62 for `n = 0..=19`, rounded to nearest.
const INV_FACTORIAL: [i64; LAST + 1] = {
    let mut table = [0; LAST + 1];
    let mut factorial: i128 = 1;
    let mut n = 0;
    while n <= LAST {
        if n > 0 {
            factorial *= n as i128;
        }
        table[n] = ((ONE_Q62 + factorial / 2) / factorial) as i64;
        n += 1;
    }
    table
};

/// `⌊a·b/2⁶²⌋` for Q62 values: every one here is under 2 in size, so both
/// fit an `i64` and their product an `i128`.
fn mul_q62(a: i64, b: i64) -> i64 {
    (mul_i64_wide(a, b) >> 62) as i64
}

/// `c_first − y·(c_{first+2} − y·(… − y·c_LAST))` (Q62), the alternating
/// series in `y = x²` from `1/first!` on, by Horner's rule: every partial
/// value is at most 1 in size.
fn alternating(first: usize, y: i64) -> i64 {
    let mut value = 0;
    let mut n = first + (LAST - first) / 2 * 2;
    loop {
        value = INV_FACTORIAL.get(n).copied().unwrap_or(0) - mul_q62(value, y);
        if n < first + 2 {
            return value;
        }
        n -= 2;
    }
}

/// `tan(fov_deg / 2)` as `I32F32`, for `fov_deg` in [1°, 150°].
///
/// Error: the series and Q62 rounding contribute under 10⁻¹⁵; the result
/// is truncated to Q32, so it is within 2 `DELTA` (2⁻³¹) of the true value.
///
/// ```
/// # use fixray::{I16F16, trig::tan_half_fov};
/// let h = tan_half_fov(I16F16::lit("90"));
/// assert!((h.to_num::<f64>() - 1.0).abs() < 1e-9);
/// ```
pub fn tan_half_fov(fov_deg: I16F16) -> I32F32 {
    // fov_deg is Q16; times a Q62 constant gives Q78, shifted down to Q62:
    // at most 1.309 (150°/2), as the caller validated, so it fits an i64.
    let x = ((fov_deg.to_bits() as i128 * HALF_DEG_TO_RAD_Q62) >> 16) as i64;
    let y = mul_q62(x, x);
    // sin = x·(1/1! − y·(1/3! − …)), cos = 1/0! − y·(1/2! − …).
    let sin = mul_q62(x, alternating(1, y)) as i128;
    let cos = alternating(0, y) as i128;
    // cos ≥ cos 75° > 0.25, so the quotient fits comfortably.
    I32F32::from_bits(div_i128(sin << 32, cos) as i64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_is_pi_over_360() {
        let expect = core::f64::consts::PI / 360.0 * (ONE_Q62 as f64);
        assert!((HALF_DEG_TO_RAD_Q62 as f64 - expect).abs() <= expect * 1e-15);
    }

    #[test]
    fn matches_f64_at_every_whole_degree() {
        for deg in 1..=150 {
            let h = tan_half_fov(I16F16::from_num(deg)).to_num::<f64>();
            let expect = (deg as f64 / 2.0).to_radians().tan();
            // 2 DELTA of Q32, plus f64's own rounding of `expect`.
            assert!(
                (h - expect).abs() <= 2.0 * 2f64.powi(-32) + 4e-16 * expect,
                "{deg}°"
            );
        }
    }
}
