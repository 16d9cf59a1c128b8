//! Three-component vectors: [`Vec3`] for scene input in `I16F16`, and the
//! crate-internal `V3<T>` in the tracer's format (`Wide3` in `I32F32` for
//! the per-frame camera basis).

use crate::arith::div::wrapping_div_q32;
use crate::arith::real::Real;
use crate::arith::wide::mul_q32_wide as mul;
use fixed::types::{I16F16, I32F32, I64F64};

/// A point or direction in scene space, each component an [`I16F16`].
///
/// `I16F16` has `DELTA = 2⁻¹⁶` and spans ±32768; a validated scene uses at
/// most ±[`COORD_MAX`](crate::COORD_MAX) of that (see [`crate::scene`]).
///
/// ```
/// # use fixray::{Vec3, I16F16};
/// const EYE: Vec3 = Vec3::new(I16F16::ZERO, I16F16::lit("2.2"), I16F16::lit("-7"));
/// assert!((EYE.y.to_num::<f64>() - 2.2).abs() <= I16F16::DELTA.to_num::<f64>() / 2.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Vec3 {
    /// x, to the right in the standard scene.
    pub x: I16F16,
    /// y, up.
    pub y: I16F16,
    /// z, away from the standard camera.
    pub z: I16F16,
}

impl Vec3 {
    /// A vector from its components.
    pub const fn new(x: I16F16, y: I16F16, z: I16F16) -> Self {
        Self { x, y, z }
    }

    /// A vector from three decimal literals, evaluated at compile time.
    ///
    /// Panics (at compile time, in a `const`) if a literal is malformed or
    /// does not fit `I16F16`.
    pub const fn lit(x: &str, y: &str, z: &str) -> Self {
        Self::new(I16F16::lit(x), I16F16::lit(y), I16F16::lit(z))
    }

    /// The raw Q16 bits of each component, for const-time validation.
    pub(crate) const fn bits(&self) -> [i64; 3] {
        [
            self.x.to_bits() as i64,
            self.y.to_bits() as i64,
            self.z.to_bits() as i64,
        ]
    }
}

/// Widens an `I16F16` to `I32F32`, exactly.
pub(crate) const fn widen(x: I16F16) -> I32F32 {
    I32F32::from_bits((x.to_bits() as i64) << 16)
}

/// A vector in the tracer's format `T`: ray directions, offsets, hit
/// points.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub(crate) struct V3<T> {
    pub x: T,
    pub y: T,
    pub z: T,
}

/// A vector in `I32F32` (`DELTA = 2⁻³²`, range ±2³¹), for the per-frame
/// camera basis.
pub(crate) type Wide3 = V3<I32F32>;

impl<T: Real> V3<T> {
    pub const fn new(x: T, y: T, z: T) -> Self {
        Self { x, y, z }
    }

    /// The nearest vector in `T` to an `I32F32` one.
    pub fn from_wide(v: Wide3) -> Self {
        Self::new(
            T::from_i32f32(v.x),
            T::from_i32f32(v.y),
            T::from_i32f32(v.z),
        )
    }

    pub fn add(self, rhs: Self) -> Self {
        Self::new(self.x + rhs.x, self.y + rhs.y, self.z + rhs.z)
    }

    pub fn sub(self, rhs: Self) -> Self {
        Self::new(self.x - rhs.x, self.y - rhs.y, self.z - rhs.z)
    }

    /// Each component times `k`, rounded as `T`'s `*` rounds.
    pub fn scale(self, k: T) -> Self {
        Self::new(self.x * k, self.y * k, self.z * k)
    }

    /// Each component times a small integer ([`Real::mul_int`]).
    pub fn scale_int(self, k: i32) -> Self {
        Self::new(self.x.mul_int(k), self.y.mul_int(k), self.z.mul_int(k))
    }

    /// The dot product, with [`Real::dot3`]'s rounding.
    pub fn dot(self, rhs: Self) -> T {
        T::dot3([self.x, self.y, self.z], [rhs.x, rhs.y, rhs.z])
    }
}

impl Wide3 {
    /// The exact widening of a scene vector.
    pub const fn from_scene(v: Vec3) -> Self {
        Self {
            x: widen(v.x),
            y: widen(v.y),
            z: widen(v.z),
        }
    }

    /// Each component divided by an integer, rounded toward zero.
    pub fn div_int(self, k: i64) -> Self {
        Self::new(
            I32F32::from_bits(self.x.to_bits() / k),
            I32F32::from_bits(self.y.to_bits() / k),
            I32F32::from_bits(self.z.to_bits() / k),
        )
    }

    /// The dot product with every bit kept, in Q64.
    fn dot_wide(self, rhs: Self) -> I64F64 {
        mul(self.x, rhs.x) + mul(self.y, rhs.y) + mul(self.z, rhs.z)
    }

    pub fn cross(self, rhs: Self) -> Self {
        let x = mul(self.y, rhs.z) - mul(self.z, rhs.y);
        let y = mul(self.z, rhs.x) - mul(self.x, rhs.z);
        let z = mul(self.x, rhs.y) - mul(self.y, rhs.x);
        let narrow = |w: I64F64| I32F32::from_bits((w.to_bits() >> 32) as i64);
        Self::new(narrow(x), narrow(y), narrow(z))
    }

    /// The unit vector along `self`, or `None` for the zero vector.
    ///
    /// The length comes from [`isqrt_u128_top`](crate::isqrt::isqrt_u128_top)
    /// of the exact Q64 squared length, so it carries at least 30
    /// significant bits; each component of the result is then within a few
    /// `DELTA` of the true unit vector.
    pub fn normalized(self) -> Option<Self> {
        let len_sq = self.dot_wide(self).to_bits();
        if len_sq <= 0 {
            return None;
        }
        let (len_bits, _) = crate::arith::isqrt::isqrt_u128_top(len_sq as u128);
        let len = I32F32::from_bits(i64::try_from(len_bits).ok()?);
        if len == 0 {
            return None;
        }
        // (`fixed`'s division, by a cheaper route on a M0: the same bits.)
        let unit = |c: I32F32| I32F32::from_bits(wrapping_div_q32(c.to_bits(), len.to_bits()));
        Some(Self::new(unit(self.x), unit(self.y), unit(self.z)))
    }
}
