//! Ray–plane intersection.
//!
//! From the seed derivation (`raytracing-derivations.txt`): a plane
//! `N·P = D` and a ray `P = Po + t·V` meet at
//!
//! ```text
//!      N·Po − D
//! t = − ────────
//!        N·V
//! ```
//!
//! `N·Po − D` depends only on the plane and the ray origin (the eye, for
//! primary rays), so the renderer computes it once per frame; `N·V` is one
//! dot product per pixel (for the horizontal table, just `V.y`).

use crate::arith::real::Real;
use crate::trace::interval::Interval;

/// The `t` where a ray meets a plane, if it lies in `range`.
///
/// `offset` is `N·Po − D` and `n_dot_v` is `N·V`.
///
/// - `N·V = 0`: the ray is parallel to the plane (or lies in it); there is
///   no single hit, so `None`.
/// - `|N·V|` tiny: `t` would be huge. The division is checked, so a
///   quotient past the format's range is `None`, and one past `range.max`
///   is dropped by the range test: no overflow, no wrap.
///
/// In `I32F32` the result is the exact quotient rounded to a neighbouring
/// multiple of `DELTA` (2⁻³²): within one `DELTA`, so only a `t` within one
/// `DELTA` of an end of `range` can be kept or dropped differently from
/// the exact one.
///
/// ```
/// # use fixray::{plane, Interval, I32F32};
/// // Eye 2.25 above y = 0, looking down at slope −0.5: t = 4.5.
/// let t = plane::intersect(I32F32::lit("2.25"), I32F32::lit("-0.5"), Interval::PRIMARY);
/// assert_eq!(t, Some(I32F32::lit("4.5")));
/// // Parallel, and looking away: no hit.
/// assert_eq!(plane::intersect(I32F32::lit("2.25"), I32F32::ZERO, Interval::PRIMARY), None);
/// assert_eq!(plane::intersect(I32F32::lit("2.25"), I32F32::lit("0.5"), Interval::PRIMARY), None);
/// ```
pub fn intersect<T: Real>(offset: T, n_dot_v: T, range: Interval<T>) -> Option<T> {
    if n_dot_v == T::ZERO {
        return None;
    }
    // A tiny N·V makes the quotient overflow: checked_div says so.
    let t = T::ZERO.checked_sub(offset.checked_div(n_dot_v)?)?;
    range.contains(t).then_some(t)
}
