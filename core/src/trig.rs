//! The tangent of half a field of view, in fixed point, once per frame.
//!
//! Taylor series of sin and cos in Q62, with `i128` products. The camera
//! needs `tan(fov/2)` once per frame, so this favours a short, checkable
//! derivation over speed; its divisions go through the crate's `div`
//! module, the same quotients as Rust's for a fraction of a Cortex-M0's
//! cost. fov is validated to [1°, 150°], so the half-angle
//! `x` is at most 75° = 1.309 rad; the first omitted term of either series,
//! `x²⁰/20!`, is below 10⁻¹³, far under the Q32 result's `DELTA` (2.3·10⁻¹⁰).

use crate::div::{div_i128, div_i128_small};
use core::num::NonZeroU32;
use fixed::types::{I16F16, I32F32};

/// One in Q62.
const ONE_Q62: i128 = 1 << 62;

/// π/360 in Q62: it turns the full fov in degrees into the half-angle in
/// radians. `round(π/360 · 2⁶²)`.
const HALF_DEG_TO_RAD_Q62: i128 = 40_244_552_544_872_905;

/// The series' divisors for `k = 1..=10`: `2k·(2k + 1)` for sin,
/// `(2k − 1)·2k` for cos.
const DIVISORS: [(NonZeroU32, NonZeroU32); 10] = {
    let mut divisors = [(NonZeroU32::MIN, NonZeroU32::MIN); 10];
    let mut k = 1;
    while k <= 10 {
        divisors[k as usize - 1] = (non_zero(2 * k * (2 * k + 1)), non_zero((2 * k - 1) * 2 * k));
        k += 1;
    }
    divisors
};

const fn non_zero(x: u32) -> NonZeroU32 {
    match NonZeroU32::new(x) {
        Some(x) => x,
        None => NonZeroU32::MIN,
    }
}

fn mul_q62(a: i128, b: i128) -> i128 {
    (a * b) >> 62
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
    // fov_deg is Q16; times a Q62 constant gives Q78, shifted down to Q62.
    let x = (fov_deg.to_bits() as i128 * HALF_DEG_TO_RAD_Q62) >> 16;
    let x_sq = mul_q62(x, x);
    // sin: x − x³/3! + …;  cos: 1 − x²/2! + …
    let (mut sin, mut sin_term) = (x, x);
    let (mut cos, mut cos_term) = (ONE_Q62, ONE_Q62);
    for (sin_divisor, cos_divisor) in DIVISORS {
        sin_term = -div_i128_small(mul_q62(sin_term, x_sq), sin_divisor);
        cos_term = -div_i128_small(mul_q62(cos_term, x_sq), cos_divisor);
        sin += sin_term;
        cos += cos_term;
    }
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
