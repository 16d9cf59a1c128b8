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

use crate::Interval;
use fixed::types::I32F32;

/// The `t` where a ray meets a plane, if it lies in `range`.
///
/// `offset` is `N·Po − D` and `n_dot_v` is `N·V`, both `I32F32`.
///
/// - `N·V = 0`: the ray is parallel to the plane (or lies in it); there is
///   no single hit, so `None`.
/// - `|N·V|` tiny: `t` would be huge. Whether `|t| ≤ range.max` is decided
///   by comparing `|offset|` with `range.max · |N·V|` exactly (in Q64)
///   before dividing, so the quotient never overflows.
///
/// Otherwise the result is the exact quotient rounded to a neighbouring
/// multiple of `DELTA` (2⁻³²): within one `DELTA`.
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
pub fn intersect(offset: I32F32, n_dot_v: I32F32, range: Interval) -> Option<I32F32> {
    if n_dot_v == 0 {
        return None;
    }
    // |t| ≤ range.max ⇔ |offset| ≤ range.max·|N·V|; both sides exact in Q64.
    let reach_q64 =
        range.max.to_bits().unsigned_abs() as u128 * n_dot_v.to_bits().unsigned_abs() as u128;
    let offset_q64 = (offset.to_bits().unsigned_abs() as u128) << 32;
    if offset_q64 > reach_q64 {
        return None;
    }
    let t = offset.checked_div(n_dot_v)?.checked_neg()?;
    range.contains(t).then_some(t)
}
