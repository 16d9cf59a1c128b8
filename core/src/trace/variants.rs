//! Other number formats for the same renderer, for the speed-vs-error
//! report: each is a [`Real`] that [`ExactRenderer::in_format`] traces in.
//!
//! | type | format | discriminant root | what it shows |
//! |---|---|---|---|
//! | `I32F32` | Q32.32 | exact Q64, 31-bit root | the default path |
//! | [`I32F32Root16`] | Q32.32 | top 32 bits, 16-bit root | a cheaper root |
//! | [`Sat16F16`] | Q16.16, saturating | Q32 from `wide_mul`, exact root | a narrow format |
//! | `F32Libm` | IEEE `f32` | `libm::sqrtf` (correctly rounded) | what a user would write |
//! | `F32Micromath` | IEEE `f32` | `micromath`'s approximate `sqrt` | the same, with a fast root |
//!
//! The `f32` pair needs the `f32` feature (it brings `libm` and
//! `micromath`); they exist only to be measured against, and the
//! fixed-point pixel path never touches them.
//!
//! Error bounds: `I32F32` is bounded in [`sphere::intersect`]. The others
//! are looser, and are measured (not bounded) in the report:
//! `I32F32Root16`'s root has a relative error up to 2⁻¹⁵, which moves `t`
//! by up to about 2⁻¹⁵ relative near silhouettes; `Sat16F16` rounds every
//! product to 2⁻¹⁶ and saturates out of ±32768 instead of wrapping; `f32`
//! rounds to 2⁻²⁴ relative, and micromath's root is good to about 5 %
//! before its refinement (see its docs).
//!
//! Ranges, per format, for the scenes [`Scene::new`](crate::Scene::new)
//! accepts (coordinates ±1024, so `|oc| < 3548`, and `|D| < 61`, see
//! [`crate::scene`]):
//! - `I32F32` and `I32F32Root16` (the same format): every accepted scene,
//!   by the range analysis in [`crate::scene`]; the root's precision is all
//!   that differs.
//! - `Sat16F16`: every value and product saturates at ±32768 instead of
//!   wrapping, so accepted scenes where `B = D·oc`, `C = |oc|² − r²`, `t`
//!   or a hit point leaves that range (for `C`: spheres farther than about
//!   181 units) are traced wrong, never wrapped and never a panic (the
//!   stability proptest renders random accepted scenes in it); its `DELTA`
//!   of 2⁻¹⁶ also loses radii of a few `DELTA` and directions to within
//!   2⁻¹⁶.
//! - `F32Libm`, `F32Micromath`: ±3.4·10³⁸ holds every accepted scene; the
//!   error is relative (2⁻²⁴ per operation), not a range.
//!
//! ```
//! # use embedded_graphics::{mock_display::MockDisplay, pixelcolor::Rgb565, prelude::*};
//! use fixray::{prelude::*, variants::Sat16F16, ExactRenderer};
//! let scene = fixray::scenes::table();
//! let narrow = ExactRenderer::<3, Sat16F16>::in_format(&scene, Size::new(16, 12))?;
//! let mut display: MockDisplay<Rgb565> = MockDisplay::new();
//! narrow.draw(&mut display).unwrap();
//! # Ok::<(), fixray::SceneError>(())
//! ```
//!
//! [`sphere::intersect`]: crate::sphere::intersect
//! [`ExactRenderer::in_format`]: crate::ExactRenderer::in_format

use crate::arith::isqrt::{isqrt_u32, isqrt_u64};
use crate::arith::real::Real;
use core::ops::{Add, Mul, Neg, Sub};
use fixed::types::{I16F16, I32F32};

/// Implements `Add`, `Sub`, `Mul` and `Neg` for a newtype by the named
/// methods of its inner type.
macro_rules! newtype_ops {
    ($name:ident: $add:ident, $sub:ident, $mul:ident, $neg:ident) => {
        impl Add for $name {
            type Output = Self;
            fn add(self, rhs: Self) -> Self {
                Self(self.0.$add(rhs.0))
            }
        }
        impl Sub for $name {
            type Output = Self;
            fn sub(self, rhs: Self) -> Self {
                Self(self.0.$sub(rhs.0))
            }
        }
        impl Mul for $name {
            type Output = Self;
            fn mul(self, rhs: Self) -> Self {
                Self(self.0.$mul(rhs.0))
            }
        }
        impl Neg for $name {
            type Output = Self;
            fn neg(self) -> Self {
                Self(self.0.$neg())
            }
        }
    };
}

/// `I32F32` with a cheaper discriminant root: the top 32 bits of `B² − AC`
/// rooted by [`isqrt_u32`] (16 iterations on single words, against up to
/// 32 on double words), so the root has 15–16 significant bits.
#[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
pub struct I32F32Root16(pub I32F32);

newtype_ops!(I32F32Root16: add, sub, mul, neg);

impl Real for I32F32Root16 {
    const ZERO: Self = Self(I32F32::ZERO);
    const ONE: Self = Self(I32F32::ONE);
    const T_MIN: Self = Self(I32F32::DELTA);
    const T_MAX: Self = Self(crate::T_MAX);

    fn from_i32f32(x: I32F32) -> Self {
        Self(x)
    }
    fn mul_int(self, k: i32) -> Self {
        Self(self.0.mul_int(k))
    }
    fn checked_add(self, rhs: Self) -> Option<Self> {
        self.0.checked_add(rhs.0).map(Self)
    }
    fn checked_sub(self, rhs: Self) -> Option<Self> {
        self.0.checked_sub(rhs.0).map(Self)
    }
    fn checked_div(self, rhs: Self) -> Option<Self> {
        self.0.checked_div(rhs.0).map(Self)
    }
    fn root_disc(a: Self, b: Self, c: Self) -> Option<Self> {
        let disc = b.0.wide_mul(b.0).checked_sub(a.0.wide_mul(c.0))?;
        if disc < 0 {
            return None;
        }
        let bits = disc.to_bits() as u128;
        // The even shift that leaves at most 32 bits; the root (Q32 of a
        // Q64 value) shifts back by half of it.
        let shift = (128 - bits.leading_zeros()).saturating_sub(31) & !1;
        let root = (isqrt_u32((bits >> shift) as u32) as u64) << (shift / 2);
        Some(Self(I32F32::from_bits(i64::try_from(root).ok()?)))
    }
    fn sq_ge_product(b: Self, a: Self, c: Self) -> bool {
        I32F32::sq_ge_product(b.0, a.0, c.0)
    }
    fn floor_i32(self) -> i32 {
        self.0.floor_i32()
    }
    fn to_unit_q31(self) -> u32 {
        self.0.to_unit_q31()
    }
    fn to_f64(self) -> f64 {
        self.0.to_f64()
    }
    fn dot3(a: [Self; 3], b: [Self; 3]) -> Self {
        Self(I32F32::dot3(a.map(|x| x.0), b.map(|x| x.0)))
    }
}

/// `I16F16` (`DELTA = 2⁻¹⁶`, ±32768) throughout, as a first tracer with
/// the `fixed` crate would be written: every product rounded to Q16, and
/// saturating instead of wrapping (so out-of-range values give a wrong
/// pixel, never a panic). Only the discriminant is formed in Q32
/// (`wide_mul`, saturating) and rooted exactly with [`isqrt_u64`].
#[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
pub struct Sat16F16(pub I16F16);

newtype_ops!(Sat16F16: saturating_add, saturating_sub, saturating_mul, saturating_neg);

impl Real for Sat16F16 {
    const ZERO: Self = Self(I16F16::ZERO);
    const ONE: Self = Self(I16F16::ONE);
    const T_MIN: Self = Self(I16F16::DELTA);
    const T_MAX: Self = Self(I16F16::lit("8192"));

    fn from_i32f32(x: I32F32) -> Self {
        Self(I16F16::saturating_from_num(x))
    }
    fn mul_int(self, k: i32) -> Self {
        Self(self.0.saturating_mul_int(k))
    }
    /// Saturates, so never `None`.
    fn checked_add(self, rhs: Self) -> Option<Self> {
        Some(self + rhs)
    }
    /// Saturates, so never `None`.
    fn checked_sub(self, rhs: Self) -> Option<Self> {
        Some(self - rhs)
    }
    fn checked_div(self, rhs: Self) -> Option<Self> {
        self.0.checked_div(rhs.0).map(Self)
    }
    fn root_disc(a: Self, b: Self, c: Self) -> Option<Self> {
        let disc = b.0.wide_mul(b.0).saturating_sub(a.0.wide_mul(c.0));
        if disc < 0 {
            return None;
        }
        // √(Q32) is Q16: the root's bits are an I16F16's bits.
        let root = isqrt_u64(disc.to_bits() as u64);
        Some(Self(I16F16::from_bits(
            i32::try_from(root).unwrap_or(i32::MAX),
        )))
    }
    fn sq_ge_product(b: Self, a: Self, c: Self) -> bool {
        b.0.wide_mul(b.0) >= a.0.wide_mul(c.0)
    }
    fn floor_i32(self) -> i32 {
        self.0.to_bits() >> 16
    }
    fn to_unit_q31(self) -> u32 {
        (self.0.clamp(I16F16::ZERO, I16F16::ONE).to_bits() as u32) << 15
    }
    fn to_f64(self) -> f64 {
        self.0.to_num()
    }
}

#[cfg(feature = "f32")]
pub(crate) use float::F32LibmTwin;
#[cfg(feature = "f32")]
pub use float::{F32Libm, F32Micromath};

#[cfg(feature = "f32")]
mod float {
    use super::*;

    /// Implements [`Real`] for an `f32` newtype with the given square root.
    macro_rules! f32_real {
        ($name:ident, $sqrt:path) => {
            newtype_ops!($name: add, sub, mul, neg);

            impl Real for $name {
                const ZERO: Self = Self(0.0);
                const ONE: Self = Self(1.0);
                // The smallest positive normal f32: "t > 0".
                const T_MIN: Self = Self(f32::MIN_POSITIVE);
                const T_MAX: Self = Self(8192.0);

                fn from_i32f32(x: I32F32) -> Self {
                    Self(x.to_num())
                }
                fn mul_int(self, k: i32) -> Self {
                    Self(self.0 * k as f32)
                }
                fn checked_add(self, rhs: Self) -> Option<Self> {
                    let sum = self.0 + rhs.0;
                    sum.is_finite().then_some(Self(sum))
                }
                fn checked_sub(self, rhs: Self) -> Option<Self> {
                    let difference = self.0 - rhs.0;
                    difference.is_finite().then_some(Self(difference))
                }
                fn checked_div(self, rhs: Self) -> Option<Self> {
                    let quotient = self.0 / rhs.0;
                    quotient.is_finite().then_some(Self(quotient))
                }
                fn root_disc(a: Self, b: Self, c: Self) -> Option<Self> {
                    let disc = b.0 * b.0 - a.0 * c.0;
                    (disc >= 0.0).then(|| Self($sqrt(disc)))
                }
                fn sq_ge_product(b: Self, a: Self, c: Self) -> bool {
                    b.0 * b.0 >= a.0 * c.0
                }
                fn floor_i32(self) -> i32 {
                    // Truncation, corrected for negatives: no libm needed.
                    let truncated = self.0 as i32;
                    truncated - ((truncated as f32) > self.0) as i32
                }
                fn to_unit_q31(self) -> u32 {
                    (self.0.clamp(0.0, 1.0) * 2_147_483_648.0) as u32
                }
                fn to_f64(self) -> f64 {
                    self.0 as f64
                }
            }
        };
    }

    /// IEEE `f32` with `libm::sqrtf`, correctly rounded: soft float on
    /// Cortex-M0, the FPU on Cortex-M4F (sqrtf itself stays in software).
    #[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
    pub struct F32Libm(pub f32);

    f32_real!(F32Libm, libm::sqrtf);

    /// [`F32Libm`] under another name, for the per-pixel fallback of
    /// [`ScanF32Renderer`](crate::scan_f32::ScanF32Renderer): with its own
    /// copy of the tracer it is not a second caller of `F32Libm`'s, which
    /// fat LTO would then inline differently, so that the `f32-libm`
    /// variant's code would depend on whether `fast-f32` shares its binary.
    #[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
    pub struct F32LibmTwin(pub f32);

    f32_real!(F32LibmTwin, libm::sqrtf);

    /// IEEE `f32` with micromath's fast approximate `sqrt`.
    #[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
    pub struct F32Micromath(pub f32);

    fn micromath_sqrt(x: f32) -> f32 {
        micromath::F32Ext::sqrt(x)
    }

    f32_real!(F32Micromath, micromath_sqrt);
}
