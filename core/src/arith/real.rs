//! The scalar the tracer computes in: a trait of a handful of operations,
//! so that one renderer serves every number format measured in the report.
//!
//! The per-frame set-up (camera basis, normalisation, `tan`) always runs in
//! `I32F32` and is converted once with [`Real::from_i32f32`]; only the
//! per-pixel work is generic. Implementations:
//! - [`I32F32`]: the default, exact path (Q64 products where they matter);
//! - [`variants`](crate::variants): narrower formats, cheaper roots, `f32`.

use crate::arith::isqrt::isqrt_u128_top;
use crate::arith::wide::mul_q32_wide;
use core::ops::{Add, Mul, Neg, Sub};
use fixed::types::I32F32;

/// A number format the tracer can run in.
///
/// Each method states its error; `dot3`, `root_disc` and `sq_ge_product`
/// exist so that a fixed-point format can keep every bit of a product
/// where a plain `a * b` would round.
pub trait Real:
    Copy
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
{
    /// Zero.
    const ZERO: Self;
    /// One.
    const ONE: Self;
    /// The smallest `t` counted as "in front" (`t > 0`).
    const T_MIN: Self;
    /// The largest `t` a primary hit may have ([`T_MAX`](crate::T_MAX)).
    const T_MAX: Self;

    /// The nearest value to an `I32F32` (saturating where out of range).
    fn from_i32f32(x: I32F32) -> Self;
    /// `self · k` for a small integer (a pixel offset), exact where the
    /// format allows.
    fn mul_int(self, k: i32) -> Self;
    /// `self + rhs`, or `None` on overflow.
    fn checked_add(self, rhs: Self) -> Option<Self>;
    /// `self − rhs`, or `None` on overflow.
    fn checked_sub(self, rhs: Self) -> Option<Self>;
    /// `self / rhs`, or `None` on division by zero or overflow.
    fn checked_div(self, rhs: Self) -> Option<Self>;
    /// `√(B² − AC)` for the ray–sphere discriminant, or `None` if it is
    /// negative.
    fn root_disc(a: Self, b: Self, c: Self) -> Option<Self>;
    /// Whether `B² ≥ AC` (a shadow ray's line meets a sphere).
    fn sq_ge_product(b: Self, a: Self, c: Self) -> bool;
    /// `⌊self⌋` as an integer (for the checker parity).
    fn floor_i32(self) -> i32;
    /// `self` clamped to [0, 1], in Q31.
    fn to_unit_q31(self) -> u32;
    /// The value as `f64` (for tests and reports; not used by tracing).
    fn to_f64(self) -> f64;

    /// `a·b` summed over three components.
    fn dot3(a: [Self; 3], b: [Self; 3]) -> Self {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    /// `|self|`.
    fn abs(self) -> Self {
        if self < Self::ZERO {
            -self
        } else {
            self
        }
    }
}

/// The default format: `I32F32` (`DELTA = 2⁻³²`, ±2³¹).
///
/// - `dot3` sums the three products exactly in Q64 and rounds once (down):
///   error under one `DELTA`.
/// - `root_disc` forms `B² − AC` exactly in Q64 and roots it with
///   [`isqrt_u128_top`] (relative error < 2⁻³⁰; see
///   [`sphere::intersect`](crate::sphere::intersect)).
/// - `sq_ge_product` compares `B²` with `AC` exactly.
/// - `mul_int` is exact; `*` and `checked_div` round to a neighbouring
///   multiple of `DELTA`.
impl Real for I32F32 {
    const ZERO: Self = I32F32::ZERO;
    const ONE: Self = I32F32::ONE;
    const T_MIN: Self = I32F32::DELTA;
    const T_MAX: Self = crate::T_MAX;

    fn from_i32f32(x: I32F32) -> Self {
        x
    }

    fn mul_int(self, k: i32) -> Self {
        I32F32::from_bits(self.to_bits() * k as i64)
    }

    fn checked_add(self, rhs: Self) -> Option<Self> {
        I32F32::checked_add(self, rhs)
    }

    fn checked_sub(self, rhs: Self) -> Option<Self> {
        I32F32::checked_sub(self, rhs)
    }

    fn checked_div(self, rhs: Self) -> Option<Self> {
        I32F32::checked_div(self, rhs)
    }

    fn root_disc(a: Self, b: Self, c: Self) -> Option<Self> {
        let disc = mul_q32_wide(b, b).checked_sub(mul_q32_wide(a, c))?;
        if disc < 0 {
            return None;
        }
        let (root_bits, _) = isqrt_u128_top(disc.to_bits() as u128);
        // √(Q64) is Q32: the root's bits are an I32F32's bits.
        Some(I32F32::from_bits(i64::try_from(root_bits).ok()?))
    }

    fn sq_ge_product(b: Self, a: Self, c: Self) -> bool {
        mul_q32_wide(b, b) >= mul_q32_wide(a, c)
    }

    fn floor_i32(self) -> i32 {
        (self.to_bits() >> 32) as i32
    }

    fn to_unit_q31(self) -> u32 {
        (self.clamp(I32F32::ZERO, I32F32::ONE).to_bits() >> 1) as u32
    }

    fn to_f64(self) -> f64 {
        self.to_num()
    }

    fn dot3(a: [Self; 3], b: [Self; 3]) -> Self {
        let wide = mul_q32_wide(a[0], b[0]) + mul_q32_wide(a[1], b[1]) + mul_q32_wide(a[2], b[2]);
        I32F32::from_bits((wide.to_bits() >> 32) as i64)
    }
}
