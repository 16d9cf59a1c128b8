//! One sphere along one row: inside-ness and `n·L`, stepped pixel to pixel.
//!
//! On row `v`, with `u = 2·col + 1 − W`, the sphere's discriminant is
//! `B² − A·C = σ²·(ρ² − (u − m)²)` ([`conic::Spans`](crate::conic)); with
//! `ξ = (u − m)/ρ` its root is `σ·ρ·√(1 − ξ²)` and the pixel is inside the
//! silhouette iff `|ξ| ≤ 1`. The near hit's normal gives
//!
//! `n·L = (G − σ·√disc·(D·L)/σ)/(r·A) = (g − √(1 − ξ²)·k)/A`
//!
//! with `G = A·(oc·L) − B·(D·L)` (quadratic in `u`), `g = G/r`,
//! `k = σ·ρ·(D·L)/r` (linear) and `A = D·D` (quadratic). Written so, both
//! terms are at most `A` in size: `g/A` is the component along `L` of the
//! ray's closest approach to the centre over `r`, `k·√(1−ξ²)/A` that of
//! half the chord. The textbook `(oc·L + t·(D·L))/r` adds two terms of size
//! `|oc|/r` that cancel, and loses that factor in precision.
//!
//! Per pixel, `ξ` and `k` step by constant differences, `g` and `A` by
//! second differences (exact integer additions: the only error is the
//! rounding of the row's start values and differences, stated at each
//! field); `√(1 − ξ²)` and `1/A` come from [`lut`](crate::lut).

use crate::conic::{Conic, Lin, Overflow, RowSpan};
use crate::lut::{circle, recip, rim, CIRCLE_LIMIT_Q30};

/// The per-frame forms of one sphere that the row set-up needs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SphereForms {
    /// `G = A·(oc·L) − B·(D·L)`, Q64.
    pub g: Conic,
    /// `A = D·D`, Q64.
    pub a: Conic,
    /// `D·L`, Q32.
    pub d_l: Lin,
    /// `σ = √|uu|` of the discriminant, Q32.
    pub sigma: i64,
    /// `1/r`, Q32.
    pub inv_radius: i64,
}

/// The stepped state of one sphere on one row.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SphereStep {
    /// `ξ`, Q28. Its difference is rounded down by under one unit, so after
    /// `n` pixels `ξ` is within `n + 1` units (`n·3.7·10⁻⁹`).
    xi: i32,
    d_xi: i32,
    /// `k`, Q29: within `n + 1` units after `n` pixels (`n·1.9·10⁻⁹`).
    k: i32,
    d_k: i32,
    /// `g`, stepped by a [`Quad`].
    g: Quad,
    /// `A`, stepped by a [`Quad`].
    a: Quad,
}

/// A quadratic stepped by 32-bit additions: `value` in Q30, its first and
/// second differences in Q(30 + `shift`), `shift` (0–8) as large as the
/// row's differences allow.
///
/// Each step adds `first >> shift`, which rounds down by under one Q30
/// unit, and `first` itself is off by under `n/2` units of Q(30 + shift)
/// after `n` steps; so after `n` pixels `value` is within `n + n²/2⁽ˢʰⁱᶠᵗ⁺¹⁾`
/// Q30 units of the polynomial (for 240 pixels and shift 8, under 353 units,
/// 3.3·10⁻⁷).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Quad {
    value: i32,
    first: i32,
    second: i32,
    shift: u32,
}

impl Quad {
    /// From the value and differences in Q61, for `pixels` steps.
    fn new(value: i64, first: i64, second: i64, pixels: u32) -> Option<Self> {
        let value = i32::try_from(value >> 31).ok()?;
        // The largest first difference over the row, Q61.
        let last = (first as i128 + second as i128 * pixels as i128).unsigned_abs();
        let largest = last.max(first.unsigned_abs() as u128);
        let mut shift = 8;
        while shift > 0 && largest >> (31 - shift) >= 1 << 30 {
            shift -= 1;
        }
        let narrow = |x: i64| i32::try_from(x >> (31 - shift)).ok();
        if largest >> (31 - shift) >= 1 << 30 {
            return None;
        }
        Some(Self {
            value,
            first: narrow(first)?,
            second: narrow(second)?,
            shift,
        })
    }

    /// The current value (Q30), then one step.
    #[inline(always)]
    fn step(&mut self) -> i32 {
        let value = self.value;
        self.value = value.wrapping_add(self.first >> self.shift);
        self.first = self.first.wrapping_add(self.second);
        value
    }
}

/// A polynomial `c2·u² + c1·u + c0` on one row (Q64), from a conic.
fn row_poly(form: &Conic, v: i32) -> Option<(i128, i128, i128)> {
    let v = v as i128;
    let c1 = form.uv.checked_mul(v)?.checked_add(form.u)?;
    let c0 = form
        .vv
        .checked_mul(v * v)?
        .checked_add(form.v.checked_mul(v)?)?
        .checked_add(form.c)?;
    Some((form.uu, c1, c0))
}

/// Value, first and second difference (step 2 in `u`) at `u0`, Q64.
fn differences((c2, c1, c0): (i128, i128, i128), u0: i32) -> Option<(i128, i128, i128)> {
    let u0 = u0 as i128;
    let value = c2
        .checked_mul(u0 * u0)?
        .checked_add(c1.checked_mul(u0)?)?
        .checked_add(c0)?;
    // q(u + 2) − q(u) = c2·(4u + 4) + 2·c1; its own difference is 8·c2.
    let first = c2.checked_mul(4 * u0 + 4)?.checked_add(c1.checked_mul(2)?)?;
    let second = c2.checked_mul(8)?;
    Some((value, first, second))
}

impl SphereStep {
    /// The state at pixel coordinate `u0` of row `v`.
    /// The state at pixel coordinate `u0` of row `v`, for `pixels` steps.
    pub fn new(
        forms: &SphereForms,
        span: &RowSpan,
        v: i32,
        u0: i32,
        pixels: u32,
    ) -> Result<Self, Overflow> {
        Self::try_new(forms, span, v, u0, pixels).ok_or(Overflow)
    }

    fn try_new(
        forms: &SphereForms,
        span: &RowSpan,
        v: i32,
        u0: i32,
        pixels: u32,
    ) -> Option<Self> {
        if span.rho < 1 << 31 {
            // ρ under half a `u` unit (a quarter pixel): ξ would leave Q28's
            // range within the padded span. The exact path takes it.
            return None;
        }
        let rho = span.rho as i128;
        let to_i32 = |x: i128| i32::try_from(x).ok();
        let to_i64 = |x: i128| i64::try_from(x).ok();
        // ξ = (u − m)/ρ in Q28: (Q32 · 2²⁸)/Q32.
        let offset = ((u0 as i128) << 32) - span.m as i128;
        let xi = to_i32(offset.checked_mul(1 << 28)? / rho)?;
        let d_xi = to_i32((2i128 << 60) / rho)?;
        // g = G/r: Q64 · Q32 (1/r) = Q96, to Q61.
        let by_radius = |x: i128| -> Option<i64> {
            let wide = x.checked_mul(forms.inv_radius as i128)?;
            to_i64(wide >> 35)
        };
        let (g, d_g, dd_g) = differences(row_poly(&forms.g, v)?, u0)?;
        let (a, d_a, dd_a) = differences(row_poly(&forms.a, v)?, u0)?;
        // k = ρ·σ·(D·L)/r: ρ·σ (Q64 → Q32), times 1/r (Q32), times D·L.
        let rho_sigma = rho.checked_mul(forms.sigma as i128)? >> 32;
        let factor = rho_sigma.checked_mul(forms.inv_radius as i128)? >> 32;
        let (d_l, d_l_u) = forms.d_l.row(v)?;
        let d_l_at = (d_l as i128).checked_add((d_l_u as i128).checked_mul(u0 as i128)?)?;
        // Q32 · Q32 = Q64, to Q29.
        let k = to_i32(factor.checked_mul(d_l_at)? >> 35)?;
        let d_k = to_i32(factor.checked_mul(2 * d_l_u as i128)? >> 35)?;
        Some(Self {
            xi,
            d_xi,
            k,
            d_k,
            g: Quad::new(by_radius(g)?, by_radius(d_g)?, by_radius(dd_g)?, pixels)?,
            a: Quad::new(to_i64(a >> 3)?, to_i64(d_a >> 3)?, to_i64(dd_a >> 3)?, pixels)?,
        })
    }

    /// `n·L` (Q30) at the current pixel if it is inside the silhouette,
    /// then steps to the next pixel.
    #[inline(always)]
    pub fn next(&mut self) -> Option<i64> {
        let xi = self.xi.unsigned_abs();
        let k = self.k;
        let g = self.g.step();
        let a = self.a.step();
        self.xi = self.xi.wrapping_add(self.d_xi);
        self.k = self.k.wrapping_add(self.d_k);
        if xi > 1 << 28 {
            return None;
        }
        let xi = xi << 2; // Q30
        let root = if xi <= CIRCLE_LIMIT_Q30 {
            circle(xi)
        } else {
            // Near the rim the curve is too steep for the circle table:
            // root 1 − ξ² instead.
            let xi_sq = (mul_hi(xi as i32, xi << 1) as u32) << 1; // Q29 · Q31 → Q30
            rim((1 << 30) - xi_sq)
        };
        // Q29 · Q31 (root ≤ 2³⁰, so root·2 fits a u32) → Q28, to Q30.
        let chord = mul_hi(k, root << 1) << 2;
        let num = g.wrapping_sub(chord);
        let inv_a = recip(a as u32); // Q31
        // Q30 · Q31 → Q29, back to Q30.
        Some((mul_hi(num, inv_a) as i64) << 1)
    }
}

/// `⌊a·b/2³²⌋` from four 16-bit products: what `(a as i64 * b as i64) >> 32`
/// computes, without the library call a Cortex-M0 needs for it (no 32×32→64
/// multiply instruction).
#[inline(always)]
fn mul_hi(a: i32, b: u32) -> i32 {
    let (a_hi, a_lo) = (a >> 16, (a as u32) & 0xFFFF);
    let (b_hi, b_lo) = (b >> 16, b & 0xFFFF);
    // a·b = a_hi·b_hi·2³² + (a_hi·b_lo + a_lo·b_hi)·2¹⁶ + a_lo·b_lo.
    let high = a_hi.wrapping_mul(b_hi as i32); // |·| < 2³¹
    let cross_signed = a_hi.wrapping_mul(b_lo as i32); // |·| < 2³¹
    let cross_unsigned = a_lo * b_hi; // < 2³²
    let low = a_lo * b_lo; // < 2³²
    // The bits below 2¹⁶ of the cross terms and the top of `low` carry.
    let carry = ((cross_signed as u32 & 0xFFFF) + (cross_unsigned & 0xFFFF) + (low >> 16)) >> 16;
    high.wrapping_add(cross_signed >> 16)
        .wrapping_add((cross_unsigned >> 16) as i32)
        .wrapping_add(carry as i32)
}
