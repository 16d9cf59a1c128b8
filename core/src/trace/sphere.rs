//! The ray–sphere intersection.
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
//!
//! # Error bound of the pipeline
//!
//! [`intersect`]'s own bound takes `A`, `B`, `C` as exact. A primary ray
//! of [`ExactRenderer`](crate::ExactRenderer) (`I32F32`) has inexact
//! inputs too; this is the whole chain, from the spec's exact ray to the
//! returned `t`, the hit/miss decision and the shading value `n·L`. Write
//! `D` for the spec's exact direction of a pixel, `D̃` for the one traced
//! ([`primary_dir`](crate::ExactRenderer::primary_dir)), `ε = |D̃ − D|`,
//! `oc = eye − centre`, `A = D·D`, `B = D·oc`, `C = |oc|² − r²` and
//! `disc = B² − AC`, all exact.
//!
//! 1. **Inputs.** `eye`, `centre` and `r` are `I16F16`, so `oc` and `C`
//!    are exact in `I32F32` (Q16 squares are Q32). `D̃` carries the camera
//!    basis' error, set once per frame; for the standard scene at 240×240
//!    `ε` is at most 237 `DELTA` (5.5·10⁻⁸). `Ã = D̃·D̃` and `B̃ = D̃·oc` are
//!    summed exactly and rounded down once ([`Real::dot3`]):
//!    ```text
//!    |Ã − A| ≤ δA = 2|D|·ε + ε² + DELTA
//!    |B̃ − B| ≤ δB = ε·|oc| + DELTA
//!    ```
//! 2. **Decision.** `disc̃ = B̃² − ÃC` is exact in Q64 ([`Real::root_disc`]),
//!    so `|disc̃ − disc| ≤ |B̃² − B²| + |Ã − A|·|C|`:
//!    ```text
//!    |disc̃ − disc| ≤ Δ = δB·(2|B| + δB) + δA·|C|
//!    ```
//!    The line's hit/miss is the spec's wherever `|disc| > Δ`. Since
//!    `disc = A·(r² − ρ²)`, `ρ` the distance from the centre to the line,
//!    the band where it may differ is `|r − ρ| ≲ Δ/(2rA)`: at most
//!    1.1·10⁻⁵ scene units for the standard scene at 240×240, a thousandth
//!    of a pixel.
//! 3. **t.** For the same root (`±`), with `s = min(√Δ, Δ/√disc)` (from
//!    `|√x − √y| ≤ √|x − y|` and `≤ |x − y|/(√x + √y)`):
//!    ```text
//!    |t̃ − t| ≤ (δB + s)/(A − δA) + t·δA/(A − δA) + K
//!    ```
//!    where `K = DELTA + max(U/Ã, t*·U/(|q*| − U))`,
//!    `U = max(DELTA, √disc̃·2⁻³⁰)`, is [`intersect`]'s own bound. Away from
//!    tangency this is first order in `ε`. Near tangency `s = √Δ` takes
//!    over and the error grows like `√Δ/A`, the square root of the
//!    discriminant's error. That comes from the geometry (moving a tangent
//!    line by `Δ` moves its double root by `√Δ/A`), not from the rounding.
//!    For the standard scene at 240×240 the bound is 5·10⁻⁷·t (median) and
//!    5·10⁻⁵·t at worst, at the silhouettes. A root within its bound of an
//!    end of the range (`t` near 0: the eye within that of the surface) may
//!    be taken or dropped either way. `T_MAX` is above every hit of a
//!    validated scene.
//! 4. **Shading, `n·L`.** The renderer forms `((oc + t̃·D̃)·L̃)·(1/r)`:
//!    three rounded products, a dot product rounded once, `1/r` within one
//!    `DELTA`, and one more rounded product. `L̃` is the light direction
//!    normalised once per frame: its length is an integer root in Q32
//!    (exact to one `DELTA` below 1, to 2⁻³⁰ relative above), then each
//!    component is divided (within one `DELTA`), so
//!    `ε_L = |L̃ − L| ≤ max(DELTA/|toward|, 2⁻³⁰) + √3·DELTA`. With
//!    `p = oc + t·D` (`|p| = r`) and `|p̃ − p| ≤ √3·DELTA + |t̃ − t|·|D̃| + t·ε`:
//!    ```text
//!    |n·L̃ − n·L| ≤ (|p̃ − p|·(1 + ε_L) + r·ε_L + DELTA)·(1/r + DELTA) + r·DELTA + DELTA
//!    ```
//!    The `|t̃ − t|·|D|/r` term dominates. For the standard scene at
//!    240×240 the bound is 4·10⁻⁶ (median) and 6·10⁻⁴ at worst, at a
//!    silhouette: 0.15 of an 8-bit step. Clamping to [0, 1] cannot increase
//!    the error, and the conversion to Q31 truncates by less than 2⁻³¹.
//!
//! `tests/tests/agreement.rs` holds random valid scenes to exactly these
//! bounds against the f64 reference, with `ε` measured per pixel, and
//! `tests/tests/hard_cases.rs` does the same at the silhouette of every
//! radius from 2⁻¹⁶ to 1024. The camera basis itself is not bounded here:
//! `ε` is an input. For a valid but very short `up` vector (|up| of a few
//! `DELTA` at a small angle to the view) `ε` reaches 10⁻³, because
//! `up × f` is rounded to Q32 before it is normalised
//! (`shortest_up_vector_keeps_the_camera_basis_precise`, ignored until
//! that is fixed).

use crate::arith::real::Real;
use crate::trace::interval::Interval;

/// The sphere itself is the scene's (its type lives with the scene's
/// other parts); re-exported here, where it was first defined.
#[doc(no_inline)]
pub use crate::model::sphere::Sphere;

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
