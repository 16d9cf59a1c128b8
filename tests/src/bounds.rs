//! The error bounds of the exact pipeline (`fixray::ExactRenderer` in
//! `I32F32`), evaluated for one primary ray and one sphere, so that tests
//! can hold the core to the f64 reference by exactly the bound the core
//! documents (`fixray::sphere`, section "Error bound of the pipeline").
//!
//! Every quantity here is computed from the reference's side (its `D`, its
//! `A`, `B`, `C` and discriminant in f64) plus one measured number: the
//! traced direction's error `ε = |D̃ − D|`, from `ExactRenderer::primary_dir`.
//! Nothing here repeats the core's arithmetic.
//!
//! f64's own rounding enters through [`F64_REL`]: each f64 quantity below
//! is a handful of roundings of `u = 2⁻⁵³`, and `F64_REL = 2⁻⁴⁴ = 512·u`
//! covers all of them with a wide margin. It is kept so that the bound
//! is a bound; it is four or more orders of magnitude below the
//! fixed-point terms, so it does not loosen the test.

use crate::reference::sphere_roots;
use crate::Vec3;

/// `I32F32::DELTA`, 2⁻³².
pub const DELTA: f64 = 1.0 / 4_294_967_296.0;
/// The relative error of the core's square root of a discriminant of 1 or
/// more, 2⁻³⁰ (`fixray::isqrt::isqrt_u128_top`).
pub const ROOT_REL: f64 = 1.0 / 1_073_741_824.0;
/// f64's own relative error, for every f64 quantity used here: 2⁻⁴⁴.
pub const F64_REL: f64 = 1.0 / 17_592_186_044_416.0;
/// The core's primary range starts at one `DELTA` (`t > 0`).
pub const T_MIN: f64 = DELTA;
/// The core's primary range ends at `fixray::T_MAX`.
pub const T_MAX: f64 = 8192.0;

/// What the reference says the core must answer for one ray and sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Expect {
    /// A hit at `t`, and the core's `t` must be within `bound` of it.
    Hit {
        /// The reference's `t`.
        t: f64,
        /// The bound on `|t_core − t|`.
        bound: f64,
    },
    /// No hit in front of the eye.
    Miss,
    /// Either answer is right: the discriminant is within its bound of 0,
    /// or a root is within its bound of an end of the range. If `hit` is
    /// given and the core hits, its `t` must be within the bound of it.
    Either {
        /// The reference's hit and the bound on the core's `t`, if the
        /// reference hits and the branch (which root) is not in doubt.
        hit: Option<(f64, f64)>,
    },
}

/// One primary ray against one sphere: the reference's quantities, the
/// derived bounds and the verdict.
#[derive(Clone, Copy, Debug)]
pub struct SphereRay {
    /// The reference's `A = D·D`.
    pub a: f64,
    /// The reference's `B = D·oc`.
    pub b: f64,
    /// The reference's `C = |oc|² − r²`.
    pub c: f64,
    /// The reference's discriminant `B² − AC`.
    pub disc: f64,
    /// The bound on |core discriminant − reference discriminant|.
    pub disc_bound: f64,
    /// The measured `ε = |D̃ − D|` (rounded up).
    pub dir_error: f64,
    /// The bound on `|B̃ − B|` (core against reference).
    pub b_bound: f64,
    /// The bound on `|Ã − A|` (core against reference).
    pub a_bound: f64,
    /// The verdict.
    pub expect: Expect,
}

impl SphereRay {
    /// The bound on `|t_core − t|` for a reference root `t` (both computed
    /// from the same branch): the propagated input error plus the kernel's
    /// own error (`fixray::sphere::intersect`).
    pub fn t_bound(&self, t: f64) -> f64 {
        self.t_bound_with(t, t.abs())
    }

    fn t_bound_with(&self, t: f64, t_largest: f64) -> f64 {
        let (a, b, disc, disc_bound) = (self.a, self.b, self.disc, self.disc_bound);
        let disc_pos = disc.max(0.0);
        // |√d̃ − √d| ≤ min(√Δ, Δ/√d): the square-root growth near tangency.
        let root_error = if disc > 0.0 {
            disc_bound.sqrt().min(disc_bound / disc.sqrt())
        } else {
            disc_bound.sqrt()
        };
        let a_lo = a - self.a_bound;
        if a_lo <= 0.0 {
            return f64::INFINITY;
        }
        let propagated = |t: f64| {
            (self.b_bound + root_error) / a_lo
                + t.abs() * self.a_bound / a_lo
                + F64_REL * (b.abs() + disc_pos.sqrt()) / a
                + F64_REL * t.abs()
        };
        // The kernel's bound, with its inputs' U, A and |q| bounded from
        // the reference's side.
        let ulp = DELTA.max(ROOT_REL * (disc_pos + disc_bound).sqrt());
        let q_lo = b.abs() - self.b_bound + (disc_pos.sqrt() - root_error).max(0.0);
        if q_lo <= ulp {
            return f64::INFINITY;
        }
        let t_hi = t_largest + propagated(t_largest);
        let kernel = DELTA + (ulp / a_lo).max(t_hi * ulp / (q_lo - ulp));
        propagated(t) + kernel
    }
}

/// Up-rounds a non-negative f64 result by its own relative error.
fn up(x: f64) -> f64 {
    x * (1.0 + F64_REL)
}

/// The verdict for the primary ray `eye + t·D` against a sphere, where `D`
/// is the reference's direction `dir` and the core traced `dir_core`.
pub fn sphere_ray(eye: Vec3, centre: Vec3, radius: f64, dir: Vec3, dir_core: Vec3) -> SphereRay {
    let oc = eye - centre;
    let a = dir.dot(dir);
    let b = dir.dot(oc);
    let c = oc.dot(oc) - radius * radius;
    let disc = b * b - a * c;
    let len_d = up(dir.length());
    let len_oc = up(oc.length());
    let eps = up((dir_core - dir).length());
    // B̃ = D̃·oc rounded down once (< DELTA); the reference's b has its own
    // rounding.
    let b_bound = up(eps * len_oc + DELTA + F64_REL * len_d * len_oc);
    // Ã = D̃·D̃ rounded down once; D̃·D̃ − D·D = 2D·e + e·e.
    let a_bound = up(2.0 * len_d * eps + eps * eps + DELTA + F64_REL * a);
    // C is exact in the core; the reference's c has its own rounding.
    let c_bound = F64_REL * (len_oc * len_oc + radius * radius);
    // |B̃² − b²| ≤ δB(2|b| + δB); |ÃC − ac| ≤ δA(|c| + δC) + a·δC; and the
    // reference's own rounding of b² − ac.
    let disc_bound = up(b_bound * (2.0 * b.abs() + b_bound)
        + a_bound * (c.abs() + c_bound)
        + a * c_bound
        + F64_REL * (b * b + a * c.abs()));
    let mut ray = SphereRay {
        a,
        b,
        c,
        disc,
        disc_bound,
        dir_error: eps,
        b_bound,
        a_bound,
        expect: Expect::Miss,
    };
    if disc < -disc_bound {
        return ray;
    }
    let Some((near, far)) = sphere_roots(eye, dir, centre, radius) else {
        // disc < 0, within the bound of 0.
        ray.expect = Expect::Either { hit: None };
        return ray;
    };
    let largest = near.abs().max(far.abs());
    let bound_of = |t: f64| ray.t_bound_with(t, largest);
    // Which root is the hit: the reference takes t > 0, the core t ≥ DELTA
    // (and ≤ T_MAX). A root within its bound of those ends may fall on
    // either side, and with it the branch or the decision.
    let at_an_end = |t: f64| {
        let bound = bound_of(t);
        t.abs() <= T_MIN + bound || (t - T_MAX).abs() <= bound
    };
    let in_doubt = at_an_end(near) || at_an_end(far);
    let t = if near > 0.0 { near } else { far };
    let hit = (t > 0.0 && !in_doubt).then(|| (t, bound_of(t)));
    ray.expect = if disc <= disc_bound {
        Expect::Either { hit }
    } else if in_doubt {
        Expect::Either { hit: None }
    } else {
        match hit {
            Some((t, bound)) => Expect::Hit { t, bound },
            None => Expect::Miss,
        }
    };
    ray
}

/// What the core answered, checked against the verdicts of every sphere of
/// the scene (the nearest hit wins). `Ok(definite)` says whether the
/// answer was decided by the bound (no sphere was in doubt).
///
/// - No sphere in doubt: the core hits iff some sphere is a `Hit`, and its
///   `t` is within the largest bound of the nearest reference `t` (the
///   minimum of several values moves by at most the largest of their
///   moves).
/// - Some sphere in doubt: if some sphere is a `Hit`, the core must hit,
///   no further than the nearest definite hit's `t + bound`.
pub fn check_nearest(core_t: Option<f64>, verdicts: &[Expect]) -> Result<bool, String> {
    let definite: Vec<(f64, f64)> = verdicts
        .iter()
        .filter_map(|e| match *e {
            Expect::Hit { t, bound } => Some((t, bound)),
            _ => None,
        })
        .collect();
    let in_doubt = verdicts.iter().any(|e| matches!(e, Expect::Either { .. }));
    let nearest = definite.iter().map(|&(t, _)| t).reduce(f64::min);
    let largest_bound = definite.iter().map(|&(_, b)| b).fold(0.0, f64::max);
    let upper = definite.iter().map(|&(t, b)| t + b).reduce(f64::min);
    match (core_t, nearest) {
        (None, None) => Ok(!in_doubt),
        (Some(t_core), None) if in_doubt => {
            // Only doubtful spheres. If there is one, and its reference
            // hit is known, a core hit is held to it.
            if let [Expect::Either { hit: Some((t, b)) }] = verdicts {
                if (t_core - t).abs() > *b {
                    return Err(format!("t {t_core} vs {t} (bound {b}, in doubt)"));
                }
            }
            Ok(false)
        }
        (Some(t_core), None) => Err(format!("core hits at t = {t_core}, reference misses")),
        (None, Some(t)) => Err(format!("core misses, reference hits at t = {t}")),
        (Some(t_core), Some(t)) if !in_doubt => {
            if (t_core - t).abs() <= largest_bound {
                Ok(true)
            } else {
                Err(format!(
                    "t {t_core} vs {t}: off by {:e}, bound {largest_bound:e}",
                    (t_core - t).abs()
                ))
            }
        }
        (Some(t_core), Some(_)) => {
            let upper = upper.unwrap_or(f64::INFINITY);
            if t_core <= upper {
                Ok(false)
            } else {
                Err(format!("core t {t_core} beyond a definite hit's {upper}"))
            }
        }
    }
}

/// The bound on the error of the light direction `L̃` the core traces with,
/// for a `toward` vector of length `len` (the core normalises it once per
/// frame: the length is an integer root in Q32, exact to one `DELTA` below
/// 1 and to 2⁻³⁰ relative above, then each component is divided, within
/// one `DELTA`).
pub fn light_dir_error(len: f64) -> f64 {
    (DELTA / (len - DELTA)).max(ROOT_REL) * (1.0 + ROOT_REL) + 3f64.sqrt() * DELTA
}

/// The bound on `|n·L_core − n·L_ref|` at a sphere hit: the core forms
/// `((oc + t̃·D̃)·L̃)·(1/r)`, each product and the dot product rounded once
/// (< DELTA each), `1/r` within one `DELTA`.
///
/// `t_core`, `t_ref` and `t_bound` are the two `t` and the bound between
/// them; `dir`/`dir_error` the reference direction and `ε`; `light_error`
/// from [`light_dir_error`].
#[allow(clippy::too_many_arguments)]
pub fn n_dot_l_bound(
    eye: Vec3,
    centre: Vec3,
    radius: f64,
    dir: Vec3,
    dir_error: f64,
    t_ref: f64,
    t_bound: f64,
    light_error: f64,
) -> f64 {
    let len_d_core = up(dir.length() + dir_error);
    // The reference's point relative to the centre, p_r = oc + t·D.
    let p_ref = up(((eye - centre) + dir * t_ref).length());
    // |p̃ − p_r| ≤ √3·DELTA (three rounded products) + |t̃ − t|·|D̃| + t·ε.
    let p_error = 3f64.sqrt() * DELTA + t_bound * len_d_core + t_ref.abs() * dir_error;
    // |p̃·L̃ − p_r·L| ≤ |p̃ − p_r|·|L̃| + |p_r|·|L̃ − L| + DELTA (dot3 rounds once).
    let w_error = p_error * (1.0 + light_error) + p_ref * (light_error + F64_REL) + DELTA;
    // Times 1/r within one DELTA, rounded once more.
    // |w̃ρ̃ − w/r| ≤ |w̃ − w|·ρ̃ + |w|·|ρ̃ − 1/r|, with |w| ≤ |p_r|.
    let core = w_error * (1.0 / radius + DELTA) + p_ref * DELTA + DELTA;
    // The reference's own rounding of eye + t·D − centre, / r, · L.
    let reference =
        F64_REL * (eye.length() + t_ref.abs() * dir.length() + centre.length()) / radius + F64_REL;
    up(core + reference)
}
