//! A highlight pixel shaded from the pixel loop's state: `n·L` and `R·V`
//! refined from the stepped values to within a few 10⁻⁷ of the exact
//! forms on them, without the sphere's intersection.
//!
//! Where a glint sphere's bound ([`glint`](crate::scan::glint)) says its
//! highlight may show, the pixel loop's `n·L` (within 2·10⁻⁴) is not good
//! enough: `k_s·cᵖ` moves by `k_s·p·δc`, and a channel within 0.07 of a
//! step at `p = 80`, `k_s = 0.8` needs `δc` under 10⁻⁵. With `A = D·D`
//! exact from the ray, `y = 1/|D|`, `ξ` as stepped and its root refined by
//! one Newton step, [`Highlight::shade`] takes
//!
//! - `num = g − k·√(1 − ξ²)` and `n·L = num·y²` (`sphere_row.rs`),
//! - `c = R·V = y·(D·L + 2·(n·L)·κ·√(1 − ξ²))` (`n·D = −κ·√(1 − ξ²)`,
//!   [`glint`](crate::scan::glint)),
//!
//! and the colour as the exact path's `shade_local` does. Its error on
//! given inputs is stated at [`Highlight::terms`]; the inputs' own, from
//! the stepping, are `sphere_row.rs`'s and `glint`'s: `D·L` within
//! `(n + 1)·2⁻³⁰` after `n` pixels of a run (a cut step), `g` within
//! `(1 + n + n²/2)/2·2⁻³⁰`, and `s = ξ·33/32` within `(1.5·n + 1)·2⁻²⁸`
//! and `10⁻⁶·|s|`, which moves the root by `|ξ|/√(1 − ξ²)` (under 3.9, as
//! a root under 1/4 is not refined) times that. For a run of up to 100
//! pixels that is `n·L` within 1.4·10⁻⁵ and `c` within 3·10⁻⁵ at worst
//! (at a root of 1/4, `|k|` at 2 and `κ` at √2; near the centre, where the
//! root's slope is 0, `g`'s alone: 2.4·10⁻⁶ and 7·10⁻⁶). A pixel outside
//! these formats (a root under 1/4, `A` outside [1, 2), `D` beyond ±2) is
//! left to the exact path (`None`).

use crate::arith::lut::{recip, rim};
use crate::arith::wide::{mul_i32_wide, mul_u32_wide, wrapping_mul_q30};
use crate::model::material::Material;
use embedded_graphics_core::pixelcolor::Rgb888;
use fixed::types::I32F32;

/// `ξ = s·32/33`: `32/33` in Q31 (rounded down).
const XI_PER_S_Q31: i32 = ((1u64 << 36) / 33) as i32;

/// `κ` is under √2 (`glint`): the chord's product takes it clamped there
/// (Q30), so that it stays in [`wrapping_mul_q30`]'s range for any input.
const KAPPA_MAX: i32 = 1_518_500_250;

/// The least root (Q30) refined here: 1/4.
const ROOT_MIN_Q30: i32 = 1 << 28;

/// 2³⁰ in `f64`: a Q30 value's scale, for the tests.
#[cfg(test)]
const Q30: f64 = (1u64 << 30) as f64;

/// A glint sphere's shading constants, Q30 unless stated.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Highlight {
    /// `k_a` and `1 − k_a`.
    ambient: u32,
    diffuse: u32,
    /// The albedo per channel, Q32 ([`Scaled255::linear_q32`]).
    ///
    /// [`Scaled255::linear_q32`]: crate::display::color::Scaled255::linear_q32
    albedo: [u64; 3],
    /// `k_s`.
    specular: u32,
    /// `p`.
    shininess: u8,
}

/// What a pixel's shading takes from the pixel loop: the ray `D` (Q32
/// per component, as `I32F32` holds it), `D·L` (Q30), `s`
/// (`ξ·33/32`, Q28, unbiased), `g` (Q30), `k` (Q29), the table's root
/// (Q15) and the row's `κ` (Q30).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stepped {
    pub d: [i64; 3],
    pub d_l: i32,
    pub s: i32,
    pub g: i32,
    pub k: i32,
    pub root: i32,
    pub kappa: i32,
}

impl Highlight {
    /// From the frame's light terms (`k_a`, `1 − k_a` in `I32F32`),
    /// the sphere's albedo (Q32) and its material; `None` for a mirror or
    /// no highlight, or a term outside Q30.
    pub(crate) fn new(
        (ambient, diffuse): (I32F32, I32F32),
        albedo: [i64; 3],
        material: &Material,
    ) -> Option<Self> {
        if material.mirror.to_bits() != 0 || material.specular.to_bits() == 0 {
            return None;
        }
        let unsigned = |x: I32F32| u32::try_from(x.to_bits() >> 2).ok();
        Some(Self {
            ambient: unsigned(ambient)?,
            diffuse: unsigned(diffuse)?,
            albedo: albedo.map(|a| a.max(0) as u64),
            specular: material.specular.to_bits() >> 1,
            shininess: material.shininess,
        })
    }

    /// `(n·L, c)` in Q30 at the pixel of `at`.
    ///
    /// On its inputs, against the forms above in exact arithmetic (`u` is
    /// 2⁻³⁰, a Q30 unit):
    /// - `y` within `δy = 6·10⁻⁹`: `D` cut to Q30 moves `A` by under
    ///   `2√3·|D|·u` (`y` by half that, relative); the seed (`√(A/4)`
    ///   from the root table, within 1.6·10⁻⁵ relative, its reciprocal
    ///   from the reciprocal table, within 1.2·10⁻⁶) within 1.8·10⁻⁵
    ///   relative, which one Newton step `y·(3 − A·y²)/2` takes to
    ///   `1.5·e²` (5·10⁻¹⁰), plus three units of rounding;
    /// - the root within `δr = 1.2·10⁻⁸`: `ξ` from `s` within two units
    ///   (the root's slope is under 3.9 for a root of 1/4 or more), and
    ///   the table's Q15 value, within 3.9·10⁻⁵, refined by `r + (q −
    ///   r²)/(2r)` (`q = 1 − ξ²`, `1/r` from the reciprocal table) to
    ///   within `e²/(2r)` (3.0·10⁻⁹) plus `1.2·10⁻⁶·|q − r²|/(2r)` and two
    ///   units;
    /// - `num` within `|k|·δr + u`, `n·L` within `y²·δnum + 2|num|·y·δy +
    ///   8u` (`y²` by [`wrapping_mul_q30`], within `6u` below), and `c`
    ///   within `y·(9u + 2κ·(r·δ(n·L) + |n·L|·δr)) + |D·L + 2(n·L)κr|·δy +
    ///   2u` (the chord's, by `wrapping_mul_q30`, and the product's cuts in
    ///   `9u`): with `|k|, |num| < 2`, `|n·L| ≤ 1` and `κ < √2`, `n·L`
    ///   within 6·10⁻⁸ and `c` within 2.3·10⁻⁷.
    ///
    /// (`tests::terms_are_the_forms_within_their_bound` checks the bound
    /// on random inputs.)
    pub(crate) fn terms(&self, at: &Stepped) -> Option<(i64, i64)> {
        let (_, _, y) = ray(at)?;
        let root = refined_root(at)?;
        // num = g − k·root (Q29 · Q30 → Q59, to Q30); n·L = num·y².
        // (Each value below fits an i32 where the forms hold: |num| < 2,
        // |n·L| ≤ 1, κ·root < √2, and |D·L + 2(n·L)κ·root| = |D|·|c| ≤ |D|,
        // under √2; a pixel where one does not is left to the exact path.)
        // (Each value below fits an i32 where the forms hold: |num| < 2,
        // |n·L| ≤ 1, κ·root < √2, and |D·L + 2(n·L)κ·root| = |D|·|c| ≤ |D|,
        // under √2; a pixel where one does not is left to the exact path.
        // `y²` and `κ·root`, under √2 for any input, by `wrapping_mul_q30`.)
        let num = at.g as i64 - (mul_i32_wide(at.k, root) >> 29);
        let num = i32::try_from(num).ok()?;
        let y_sq = wrapping_mul_q30(y as i32, y as i32);
        let n_l = i32::try_from(mul_i32_wide(num, y_sq) >> 30).ok()?;
        // c = y·(D·L + 2·(n·L)·κ·root).
        let chord = wrapping_mul_q30(at.kappa.clamp(0, KAPPA_MAX), root);
        let along = i32::try_from(i64::from(at.d_l) + (mul_i32_wide(n_l, chord) >> 29)).ok()?;
        let c = mul_i32_wide(along, y as i32) >> 30;
        Some((n_l as i64, c))
    }

    /// The pixel's colour, as the exact path's `shade_local` and
    /// `shade_surface` make it for a highlight without a mirror: per
    /// channel `albedo·(k_a + (1 − k_a)·max(0, n·L)) + k_s·cᵖ` (the
    /// highlight where `n·L > 0` and `c > 0`), rounded once to 255 levels;
    /// `None` where [`terms`](Self::terms) is.
    pub(crate) fn shade(&self, at: &Stepped) -> Option<Rgb888> {
        let (n_l, c) = self.terms(at)?;
        let one = 1i64 << 30;
        let mut k = self.ambient as i32;
        let mut highlight = 0;
        if n_l > 0 {
            k += wrapping_mul_q30(self.diffuse as i32, n_l.min(one) as i32);
            if c > 0 {
                let power = power_q30(c.min(one) as i32, self.shininess);
                highlight = wrapping_mul_q30(self.specular as i32, power);
            }
        }
        let k = k.min(1 << 30);
        let level = |albedo: u64| {
            // The albedo (Q32, at most 2³²) in Q30 times k.
            let diffuse = wrapping_mul_q30((albedo >> 2) as i32, k);
            // In Q24, so that the product by 255 is a 32-bit one (a 64-bit
            // product is a library call on a M0): the cut moves the level
            // by under 2⁻¹⁶ before it rounds.
            let channel = (diffuse.wrapping_add(highlight).clamp(0, 1 << 30) >> 6) as u32;
            ((channel * 255 + (1 << 23)) >> 24) as u8
        };
        let [r, g, b] = self.albedo.map(level);
        Some(Rgb888::new(r, g, b))
    }
}

/// `D` cut to Q30, `A = D·D` (Q30, at least 1) and `y = 1/|D|` (Q30) at
/// the pixel of `at`, as [`Highlight::terms`] states them (`y` within
/// 6·10⁻⁹); `None` for an `A` outside [1, 2) or a `D` beyond ±2.
#[inline(always)]
pub(crate) fn ray(at: &Stepped) -> Option<([i32; 3], u32, u32)> {
    let q30 = |x: i64| i32::try_from(x >> 2).ok();
    let d = [q30(at.d[0])?, q30(at.d[1])?, q30(at.d[2])?];
    // A in Q60: three squares under 2⁶² each.
    let a_q60 = d
        .iter()
        .map(|x| mul_u32_wide(x.unsigned_abs(), x.unsigned_abs()))
        .fold(0u64, |sum, x| sum.wrapping_add(x));
    // A in [1, 2), to within the cut of D (under 2⁻²⁶ below 1).
    if !((1 << 60) - (1 << 34)..1 << 61).contains(&a_q60) {
        return None;
    }
    // A in Q30, at least 1 (to within the cut of D).
    let a = ((a_q60 >> 30) as u32).max(1 << 30);
    // y = 1/|D|: |D| = 2·√(A/4) from the root table (A/4 in [1/4,
    // 1/2)), then its reciprocal (Q31 to Q30), then one Newton step.
    let length = rim(a >> 2) << 1;
    let y0 = recip(length) >> 1;
    let y0_sq = (mul_u32_wide(y0, y0) >> 30) as u32;
    let a_y0_sq = (mul_u32_wide(a, y0_sq) >> 30) as u32;
    let y = (mul_u32_wide(y0, (3u32 << 30).wrapping_sub(a_y0_sq)) >> 31) as u32;
    Some((d, a, y))
}

/// `√(1 − ξ²)` at the pixel of `at`, Q30, refined from the table's root
/// as [`Highlight::terms`] states it (within 1.2·10⁻⁸); `None` for a root
/// under 1/4.
#[inline(always)]
pub(crate) fn refined_root(at: &Stepped) -> Option<i32> {
    let q = one_minus_xi_sq(at.s)?;
    let r0 = at.root << 15;
    if r0 < ROOT_MIN_Q30 || q < 0 {
        return None;
    }
    newton_root(q, r0)
}

/// `q = 1 − ξ²` in Q60 for the `ξ` of `s` (`ξ·33/32`, Q28), `ξ` cut to
/// Q30 (Q28 · Q31 → Q59, by up to two units).
#[inline(always)]
pub(crate) fn one_minus_xi_sq(s: i32) -> Option<i64> {
    let xi = i32::try_from(mul_i32_wide(s, XI_PER_S_Q31) >> 29).ok()?;
    Some((1i64 << 60) - mul_i32_wide(xi, xi))
}

/// One Newton step toward `√q` (`q` in Q60) from `r0` (Q30, positive):
/// `r + (q − r²)/(2r)`, with `1/r` as `2^sh/(r·2^sh)` from the reciprocal
/// table (`r·2^sh` in [1, 2)).
#[inline(always)]
pub(crate) fn newton_root(q: i64, r0: i32) -> Option<i32> {
    let residual = i32::try_from((q - mul_i32_wide(r0, r0)) >> 30).ok()?;
    let shift = r0.leading_zeros() - 1;
    let inv = recip((r0 as u32) << shift) >> 1; // Q30 of 1/(r·2^sh)
    let root = r0 as i64 + (mul_i32_wide(residual, inv as i32) >> (31 - shift));
    i32::try_from(root).ok()
}

/// `xᵖ` for `x` in [0, 1] (Q30) by squaring with [`wrapping_mul_q30`],
/// each product at most six units low: within `6p` units below `xᵖ`
/// (under 1.5·10⁻⁶ for `p = 255`). What the shading takes; [`power`] is
/// the bound's (`glint`).
pub(crate) fn power_q30(x: i32, p: u8) -> i32 {
    let (mut base, mut p, mut out) = (x, p, 1 << 30);
    while p > 0 {
        if p & 1 == 1 {
            out = wrapping_mul_q30(out, base);
        }
        p >>= 1;
        if p > 0 {
            base = wrapping_mul_q30(base, base);
        }
    }
    out
}

/// `xᵖ` for `x` in [0, 1] (Q30), by squaring, each product rounded down:
/// within `p` units below the exact power of `x`. (Also `glint`'s
/// threshold's, so that both take the same power.)
pub(crate) fn power(x: u32, p: u8) -> u32 {
    let (mut base, mut p, mut out) = (x, p, None);
    while p > 0 {
        if p & 1 == 1 {
            out = Some(out.map_or(base, |out| (mul_u32_wide(out, base) >> 30) as u32));
        }
        p >>= 1;
        if p > 0 {
            base = (mul_u32_wide(base, base) >> 30) as u32;
        }
    }
    out.unwrap_or(1 << 30)
}

#[cfg(test)]
mod tests {
    use super::{power, power_q30, Highlight, Stepped, Q30};
    use crate::model::material::Material;
    use crate::xorshift::xorshift64;
    use fixed::types::{I32F32, U1F31};

    #[test]
    fn terms_are_the_forms_within_their_bound() {
        let mut next = xorshift64(0x2545_F491_4F6C_DD1D);
        let mut unit = move || (next() >> 11) as f64 / (1u64 << 53) as f64;
        let fixed = |x: f64| I32F32::from_num(x);
        let (q29, q28) = ((1u64 << 29) as f64, (1u64 << 28) as f64);
        let mut checked = 0;
        for _ in 0..200_000 {
            // A ray with |D| in [1, √2): the camera's forward (unit) plus a
            // sideways part; a unit light; ξ with a root of at least 0.27
            // mostly; g, k and κ anywhere in their ranges.
            let side = [unit() - 0.5, unit() - 0.5];
            let scale = (unit() * 0.99 / (side[0] * side[0] + side[1] * side[1])).sqrt();
            let d = [1.0, side[0] * scale, side[1] * scale].map(|x| fixed(x).to_bits());
            let l = [unit() - 0.5, unit() - 0.5, unit() - 0.5];
            let norm = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
            let light = l.map(|x| fixed(x / norm));
            let s = ((unit() * 2.0 - 1.0) * 0.99 * q28) as i32;
            let g = ((unit() * 2.0 - 1.0) * Q30) as i32;
            let k = ((unit() * 2.0 - 1.0) * 2.0 * q29) as i32;
            let kappa = (unit() * 1.414 * Q30) as i32;
            // The forms in f64 on the inputs as their formats hold them.
            let xi = f64::from(s) / q28 * 32.0 / 33.0;
            let root = (1.0 - xi * xi).sqrt();
            let df = d.map(|x| x as f64 / (1u64 << 32) as f64);
            let lf = light.map(|x| x.to_num::<f64>());
            let a: f64 = df.iter().map(|x| x * x).sum();
            let y = 1.0 / a.sqrt();
            let (g, k, kappa) = (
                f64::from(g) / Q30,
                f64::from(k) / q29,
                f64::from(kappa) / Q30,
            );
            let num = g - k * root;
            let n_l = num / a;
            let d_l: f64 = (0..3).map(|i| df[i] * lf[i]).sum();
            let d_l_q30 = (d_l * Q30) as i32;
            let d_l = f64::from(d_l_q30) / Q30;
            let along = d_l + 2.0 * n_l * kappa * root;
            let c = y * along;
            // The table's root: within 7.8·10⁻⁶ before its floor to Q15.
            let root_q15 = ((root + (unit() - 0.5) * 1.6e-5) * (1u64 << 15) as f64) as i32;
            let at = Stepped {
                d,
                d_l: d_l_q30,
                s,
                g: (g * Q30) as i32,
                k: (k * q29) as i32,
                root: root_q15,
                kappa: (kappa * Q30) as i32,
            };
            let material = Material::new(U1F31::lit("0.5"), 10, U1F31::ZERO);
            let terms = (fixed(0.2), fixed(0.8));
            let highlight = Highlight::new(terms, [1 << 31; 3], &material).expect("a highlight");
            let Some((got_n_l, got_c)) = highlight.terms(&at) else {
                // Refused only where its doc says: a root under 1/4, or a
                // value past an i32 (inputs no sphere has: |num| ≥ 2,
                // |n·L| ≥ 2, |D·L + 2(n·L)κ·root| ≥ 2).
                let past = |x: f64| x.abs() > 2.0 - 1e-6;
                let why = root_q15 < 1 << 13 || past(num) || past(n_l) || past(along);
                assert!(why, "refused {:?}", (s, root_q15, num, n_l, along));
                continue;
            };
            checked += 1;
            // The bound of `terms`' doc, at this pixel.
            let (u, d_y, d_r) = (1.0 / Q30, 6e-9, 1.2e-8);
            let d_num = k.abs() * d_r + u;
            let d_n_l = y * y * d_num + 2.0 * num.abs() * y * d_y + 8.0 * u;
            let d_c = y * (9.0 * u + 2.0 * kappa * (root * d_n_l + n_l.abs() * d_r))
                + along.abs() * d_y
                + 2.0 * u;
            let (got_n_l, got_c) = (got_n_l as f64 / Q30, got_c as f64 / Q30);
            assert!(
                (got_n_l - n_l).abs() <= d_n_l,
                "n·L {got_n_l} {n_l} {d_n_l}"
            );
            assert!((got_c - c).abs() <= d_c, "c {got_c} {c} {d_c}");
        }
        assert!(checked > 100_000, "{checked}");
    }

    #[test]
    fn the_power_is_within_six_units_a_step_of_p() {
        let mut next = xorshift64(0x3C6E_F372_FE94_F82B);
        for case in 0..20_000 {
            let x = (next() >> 34) as i32; // under 2³⁰
            let x = if case == 0 { 1 << 30 } else { x };
            let p = (next() >> 56) as u8;
            let exact = (f64::from(x) / Q30).powi(i32::from(p)) * Q30;
            let got = f64::from(power_q30(x, p));
            assert!(
                got <= exact + 1e-6 && got >= exact - 6.0 * f64::from(p) - 1.0,
                "{x} {p}: {got} {exact}"
            );
        }
    }

    /// The power is within `p` units below `xᵖ`.
    #[test]
    fn the_power_is_within_p_units() {
        let mut next = xorshift64(0x9E37_79B9_7F4A_7C15);
        for _ in 0..20_000 {
            let x = (next() >> 34) as u32; // under 2³⁰
            let p = (next() >> 56) as u8;
            let exact = (f64::from(x) / Q30).powi(i32::from(p)) * Q30;
            let got = f64::from(power(x, p));
            assert!(
                got <= exact + 1e-6 && got >= exact - f64::from(p) - 1.0,
                "{x} {p}"
            );
        }
    }
}
