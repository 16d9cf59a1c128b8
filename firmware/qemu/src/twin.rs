//! [`I32F32Twin`]: `I32F32` under another name, for the 1-bit frame.
//!
//! The 1-bit frame (`render_i32f32_dithered`) is the default `I32F32`
//! path drawn with `ExactRenderer::draw_dithered`. Drawn with `I32F32` itself,
//! it would be a second caller of the tracer's `I32F32` functions
//! (`ExactRenderer::<3, I32F32>::trace`, `nearest`, `shadowed`, …, which are
//! generic over the number format only), and with fat LTO that changes how
//! they are inlined into `render_i32f32`'s pixel loop: its count moved by
//! +1.3 % on M0 and −1.0 % on M4F when the 1-bit frame was added that way.
//! Tracing in this newtype instead gives the 1-bit frame its own copy of
//! the tracer, so `render_i32f32` is compiled as it was without it, and
//! each of the two counts is what a firmware with only that path would
//! run.
//!
//! Every operation is `I32F32`'s own, by delegation (including the trait's
//! overridden `dot3`), so the frame is bit for bit the `I32F32` frame; the
//! cross-target test checks that its checksum equals the host's
//! `ExactRenderer::new(…).draw_dithered(…)`.

use core::ops::{Add, Mul, Neg, Sub};
use fixray::{Real, I32F32};

/// `I32F32`, as a distinct type: see the module docs.
#[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
pub struct I32F32Twin(I32F32);

impl Add for I32F32Twin {
    type Output = Self;
    fn add(self, rhs: Self) -> Self {
        Self(self.0 + rhs.0)
    }
}

impl Sub for I32F32Twin {
    type Output = Self;
    fn sub(self, rhs: Self) -> Self {
        Self(self.0 - rhs.0)
    }
}

impl Mul for I32F32Twin {
    type Output = Self;
    fn mul(self, rhs: Self) -> Self {
        Self(self.0 * rhs.0)
    }
}

impl Neg for I32F32Twin {
    type Output = Self;
    fn neg(self) -> Self {
        Self(-self.0)
    }
}

impl Real for I32F32Twin {
    const ZERO: Self = Self(<I32F32 as Real>::ZERO);
    const ONE: Self = Self(<I32F32 as Real>::ONE);
    const T_MIN: Self = Self(<I32F32 as Real>::T_MIN);
    const T_MAX: Self = Self(<I32F32 as Real>::T_MAX);

    fn from_i32f32(x: I32F32) -> Self {
        Self(<I32F32 as Real>::from_i32f32(x))
    }
    fn mul_int(self, k: i32) -> Self {
        Self(Real::mul_int(self.0, k))
    }
    fn checked_add(self, rhs: Self) -> Option<Self> {
        Real::checked_add(self.0, rhs.0).map(Self)
    }
    fn checked_sub(self, rhs: Self) -> Option<Self> {
        Real::checked_sub(self.0, rhs.0).map(Self)
    }
    fn checked_div(self, rhs: Self) -> Option<Self> {
        Real::checked_div(self.0, rhs.0).map(Self)
    }
    fn root_disc(a: Self, b: Self, c: Self) -> Option<Self> {
        <I32F32 as Real>::root_disc(a.0, b.0, c.0).map(Self)
    }
    fn sq_ge_product(b: Self, a: Self, c: Self) -> bool {
        <I32F32 as Real>::sq_ge_product(b.0, a.0, c.0)
    }
    fn floor_i32(self) -> i32 {
        Real::floor_i32(self.0)
    }
    fn to_unit_q31(self) -> u32 {
        Real::to_unit_q31(self.0)
    }
    fn to_f64(self) -> f64 {
        Real::to_f64(self.0)
    }
    fn dot3(a: [Self; 3], b: [Self; 3]) -> Self {
        Self(<I32F32 as Real>::dot3(a.map(|x| x.0), b.map(|x| x.0)))
    }
    fn abs(self) -> Self {
        Self(Real::abs(self.0))
    }
}
