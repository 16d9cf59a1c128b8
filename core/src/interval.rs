//! The range of ray parameters `t` that counts as a hit.

use fixed::types::I32F32;

/// A closed interval `[min, max]` of ray parameters, in `I32F32`.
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
pub struct Interval {
    /// The smallest accepted `t`.
    pub min: I32F32,
    /// The largest accepted `t`.
    pub max: I32F32,
}

impl Interval {
    /// `t > 0` up to [`T_MAX`](crate::T_MAX): what a primary ray accepts.
    ///
    /// No hit of a validated scene lies beyond `T_MAX` (see
    /// [`crate::scene`]), so the upper end only turns away the huge `t` of
    /// rays nearly parallel to the table, before they can overflow.
    pub const PRIMARY: Self = Self::new(I32F32::DELTA, crate::T_MAX);

    /// The interval `[min, max]`.
    pub const fn new(min: I32F32, max: I32F32) -> Self {
        Self { min, max }
    }

    /// Whether `min ≤ t ≤ max`.
    pub fn contains(&self, t: I32F32) -> bool {
        self.min <= t && t <= self.max
    }
}
