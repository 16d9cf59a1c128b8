//! The range of ray parameters `t` that counts as a hit.

use crate::arith::real::Real;
use fixed::types::I32F32;

/// A closed interval `[min, max]` of ray parameters, in the tracer's
/// format (`I32F32` by default).
///
/// Hits are kept only inside it. It replaces scattered epsilons: "t > 0"
/// is `min = DELTA`, and `max` bounds how far a hit may be before it would
/// leave the range the format traces (see [`Interval::PRIMARY`]).
///
/// ```
/// # use fixray::{Interval, I32F32};
/// let near = Interval::new(I32F32::DELTA, I32F32::lit("10"));
/// assert!(near.contains(I32F32::lit("2.5")));
/// assert!(!near.contains(I32F32::ZERO));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Interval<T = I32F32> {
    /// The smallest accepted `t`.
    pub min: T,
    /// The largest accepted `t`.
    pub max: T,
}

impl Interval<I32F32> {
    /// `t > 0` up to [`T_MAX`](crate::T_MAX): what a primary ray accepts.
    ///
    /// No hit of a validated scene lies beyond `T_MAX` (see
    /// [`crate::scene`]), so the upper end only turns away the huge `t` of
    /// rays nearly parallel to the table, before they can overflow.
    pub const PRIMARY: Self = Self::new(I32F32::DELTA, crate::T_MAX);
}

impl<T: Real> Interval<T> {
    /// The interval `[min, max]`.
    pub const fn new(min: T, max: T) -> Self {
        Self { min, max }
    }

    /// `[T::T_MIN, T::T_MAX]`: [`Interval::PRIMARY`] in any format.
    pub fn primary() -> Self {
        Self::new(T::T_MIN, T::T_MAX)
    }

    /// Whether `min ≤ t ≤ max`.
    pub fn contains(&self, t: T) -> bool {
        self.min <= t && t <= self.max
    }
}
