//! Spheres, and the ray–sphere intersection.
//!
//! The seed derivation (`raytracing-derivations.txt`) substitutes the ray
//! `P = Po + t·V` into `|P|² = r²` for a sphere at the origin. Three slips
//! in it are corrected here:
//! - its `B = ax + bx + cz` should read `B = ax + by + cz`;
//! - with the quadratic written `A t² + 2B t + C = 0`, the roots are
//!   `t = (−B ± √(B² − AC)) / A`, not the `(−B ± √(B² − 4AC)) / 2A` of its
//!   last box;
//! - a sphere anywhere needs `Po − centre` in place of `Po`.
//!
//! So with `oc = Po − centre`: `A = V·V`, `B = V·oc`, `C = oc·oc − r²`.
//!
//! The roots are taken in the numerically stable pair (Press et al.,
//! *Numerical Recipes*, 3rd ed., §5.6): `q = −(B + sign(B)·√(B² − AC))`,
//! `t₀ = q/A`, `t₁ = C/q`. `|q| = |B| + √disc` is a sum of magnitudes, so
//! the near root `C/q` of a distant sphere keeps its precision instead of
//! cancelling `−B + √disc`.

use crate::{Interval, Real, Rgb, Vec3};
use fixed::types::I16F16;

/// A sphere: centre and radius in scene units, and its albedo.
///
/// ```
/// # use fixray::{Rgb, Sphere, Vec3, I16F16};
/// const BALL: Sphere = Sphere::new(
///     Vec3::lit("0", "1", "0"),
///     I16F16::lit("1"),
///     Rgb::lit("0.85", "0.20", "0.15"),
/// );
/// assert_eq!(BALL.radius, 1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sphere {
    /// The centre.
    pub centre: Vec3,
    /// The radius, > 0.
    pub radius: I16F16,
    /// The diffuse albedo.
    pub albedo: Rgb,
}

impl Sphere {
    /// A sphere from its centre, radius and albedo.
    pub const fn new(centre: Vec3, radius: I16F16, albedo: Rgb) -> Self {
        Self {
            centre,
            radius,
            albedo,
        }
    }
}

/// The nearest root `t` of `A t² + 2B t + C = 0` that lies in `range`.
///
/// For a ray `Po + t·V` and a sphere: `A = V·V` (must be > 0),
/// `B = V·(Po − centre)`, `C = |Po − centre|² − r²`.
///
/// - `C > 0` and `B ≥ 0`: the origin is outside and moving away, so both
///   roots are ≤ 0; rejected before any square root.
/// - `B² − AC < 0` ([`Real::root_disc`]; exact, in Q64, for `I32F32`): the
///   line misses.
/// - Otherwise the roots come from the stable pair `q/A`, `C/q`.
///
/// Any arithmetic overflow (possible only for inputs far outside a
/// validated scene) is treated as "no hit in range", never a panic.
///
/// # Error bound (`I32F32`)
/// Take `a`, `b`, `c` as exact. Then the discriminant is exact, and so is
/// the hit/miss decision of the line. The root `s` has `s ≤ √disc < s + U`
/// with `U = max(DELTA, √disc·2⁻³⁰)`
/// ([`isqrt_u128_top`](crate::isqrt::isqrt_u128_top)), `q` inherits that
/// error exactly, and each quotient adds at most one `DELTA` (2⁻³²).
/// So the returned `t` is within
///
/// ```text
/// DELTA + max(U/A, t*·U/(|q*| − U))
/// ```
///
/// of the exact root `t*` (`q*` the exact `q`): the first term for the
/// root `q/A`, the second for `C/q`. For the standard scene that is about
/// 10⁻⁹ relative. Where the two roots are nearly equal, the smaller of the
/// two computed roots is still within that bound of the smaller exact one.
///
/// ```
/// # use fixray::{sphere, Interval, I32F32};
/// // From 5 units in front of a unit sphere, straight at it: t = 4.
/// let (a, b, c) = (I32F32::ONE, I32F32::lit("-5"), I32F32::lit("24"));
/// assert_eq!(sphere::intersect(a, b, c, Interval::PRIMARY), Some(I32F32::lit("4")));
/// // Turned around: B > 0, no hit.
/// assert_eq!(sphere::intersect(a, -b, c, Interval::PRIMARY), None);
/// ```
pub fn intersect<T: Real>(a: T, b: T, c: T, range: Interval<T>) -> Option<T> {
    if c > T::ZERO && b >= T::ZERO {
        return None;
    }
    let root = T::root_disc(a, b, c)?;
    // q = −(B + sign(B)·√disc), taking sign(0) = +1.
    let q = if b < T::ZERO {
        root.checked_sub(b)?
    } else {
        T::ZERO.checked_sub(b.checked_add(root)?)?
    };
    // q = 0 only if B = 0 and disc = 0, i.e. C = 0: the ray grazes the
    // sphere at its own origin, t = 0, which no range accepts.
    if q == T::ZERO {
        return None;
    }
    let t_q = q.checked_div(a);
    let t_c = c.checked_div(q);
    // An overflowed quotient is beyond any range; drop it.
    let (near, far) = match (t_q, t_c) {
        (Some(x), Some(y)) if x <= y => (x, Some(y)),
        (Some(x), Some(y)) => (y, Some(x)),
        (Some(x), None) | (None, Some(x)) => (x, None),
        (None, None) => return None,
    };
    if range.contains(near) {
        Some(near)
    } else {
        far.filter(|&t| range.contains(t))
    }
}

/// Whether the ray `Po + t·V` meets the sphere at some `t > 0`, without a
/// square root (for shadow rays, where only the decision matters).
///
/// Same `A`, `B`, `C` as [`intersect`]. The roots' product is `C/A` and
/// their sum `−2B/A`, so:
/// - `C < 0`: the origin is inside; one root is positive.
/// - `C ≥ 0` and `B ≥ 0`: both roots are ≤ 0.
/// - `C ≥ 0` and `B < 0`: both roots are ≥ 0 (one may be 0, a point on the
///   surface), and they are real iff `B² ≥ AC`, compared exactly in Q64.
///
/// ```
/// # use fixray::{sphere, I32F32};
/// let (a, c) = (I32F32::ONE, I32F32::lit("24"));
/// assert!(sphere::occludes(a, I32F32::lit("-5"), c));
/// assert!(!sphere::occludes(a, I32F32::lit("-4.8"), c)); // B² = 23.04 < 24
/// ```
pub fn occludes<T: Real>(a: T, b: T, c: T) -> bool {
    if c < T::ZERO {
        return true;
    }
    if b >= T::ZERO {
        return false;
    }
    T::sq_ge_product(b, a, c)
}
