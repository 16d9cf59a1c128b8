//! One sphere along one row: inside-ness and `n·L`, stepped pixel to pixel.
//!
//! On row `v`, with `u = 2·col + 1 − W`, the sphere's discriminant is
//! `B² − A·C = σ²·(ρ² − (u − m)²)` ([`conic::Spans`](crate::scan::conic)); with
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
//! Per pixel, `ξ` and `k` step by constant differences, `g` by second
//! differences (exact integer additions: the only error is the rounding of
//! the row's start values and differences, stated at each field); `A` is
//! its column's part plus its row's, each in Q15
//! ([`column_a`](crate::scan::column_a)); `√(1 − ξ²)` comes from
//! [`lut`](crate::arith::lut), and `n·L` is taken as the key `⌊max(num, 0)/A₁₅⌋`
//! (`A₁₅`: `A` in Q15; [`ramp::key`](crate::scan::ramp)), which an `Rgb565` draw
//! finds by comparisons alone.
//!
//! # Error budget of a pixel's `n·L`
//! For a pixel `n` steps into its row (`n < 240` on a 240-pixel row),
//! against `n·L` of the exact forms at that pixel:
//! - `g` within `(1 + n + n²/2)/2·2⁻³⁰` ([`Quad`]; 1.4·10⁻⁵ at
//!   `n = 240`); in `n·L` as much, as `A ≥ 1`.
//! - `ξ`, stepped as `s = ξ·33/32` in Q28, within `(1.5·n + 1)·2⁻²⁸` and
//!   10⁻⁶ of `|s|` (see [`SphereStep`]; 2.3·10⁻⁶ at `n = 240`). Where
//!   `|ξ| < 32/33` the root's slope is under 3.97, so `√(1 − ξ²)` is within
//!   9.1·10⁻⁶ of its value plus the table's 7.8·10⁻⁶ (the table gives it
//!   in Q15, within 1.002·2⁻¹⁵ more either way); from there to 0.995 the
//!   rim table is within 3.0·10⁻⁶, past that the rim's root within
//!   1.6·10⁻⁵ relative, but a root near 0 moves by up to `√(2·e_ξ)` (the
//!   slope is unbounded at the silhouette): that is the pixels within about
//!   `e_ξ·ρ` of the edge.
//! - The chord `k·√(1 − ξ²)`, one 32-bit product of both in Q15 (`k` cut
//!   to it, the root so, or cut to it past the table):
//!   `|k| ≤ √(A_m·A) < 2` (`A_m`: `A` at `u = m`; at `u = m`, `k/A` is half
//!   the central chord's component along `L`, over `r`), so within
//!   `2·e_root + 2⁻¹⁵ + 2·1.002·2⁻¹⁵ + (n + 4)·2⁻²⁹`, about 1.3·10⁻⁴.
//! - The key: `A` in Q15, within `(1 + 2⁻¹⁴)·2⁻¹⁵` plus the frame's cross
//!   term `δ` (at most 2⁻¹⁴, 0 for `table`; [`column_a`](crate::scan::column_a)),
//!   moves `num/A` by at most `|n·L|` times that, and the floor to Q15 by
//!   under 2⁻¹⁵: so within `2·2⁻¹⁵ + δ`, about 6.1·10⁻⁵ without `δ` (a
//!   negative `n·L` becomes 0, which the shading's clamp does anyway).
//!
//! Away from the rim that is `2.0·10⁻⁴ + δ` in `n·L` (at most 2.6·10⁻⁴).
//! The shading scales it by at most 255, and [`QuickShade`](crate::display::color)
//! adds its own 0.01: each channel is within 0.07 of a step of the exact
//! value before rounding (0.08 with the largest `δ`), so no sphere pixel
//! away from the rim can be more than one step off, and one rounds
//! differently only where the exact channel is within 0.07 of a half
//! (and then, in Rgb565, only where that moves it across a 5- or 6-bit
//! step). The accuracy tests measure the outcome (`tests/tests/accuracy.rs`:
//! 99.99 % of the 240×240 frame exact in Rgb565, none more than one step
//! off). Products of 16-bit pieces would keep `n·L` within 7.8·10⁻⁵ at two
//! more products a pixel; in the frame that changed one pixel, so the
//! pixel loop does without them.

use crate::arith::lut::{rim, rim_circle, signed_circle, RIM_LIMIT_Q30, SIGNED_BIAS_Q30};
use crate::arith::wide::{
    checked_mul_q32, checked_mul_q32_u32, mul_hi, mul_i32_wide, mul_small_u32,
    wrapping_mul_i128_i32, wrapping_mul_i64_i32,
};
use crate::scan::conic::{Conic, Lin, Overflow, RowSpan};
use crate::scan::ramp::key;
use core::ops::Range;

/// The per-frame forms of one sphere that the row set-up needs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SphereForms {
    /// `g = G/r = (A·(oc·L) − B·(D·L))/r`, Q64.
    pub g: Conic,
    /// `D·L`, Q32, its constant part at column 0 (`u = 1 − W`, not
    /// `u = 0`): each row's `k` is taken there and stepped to its first
    /// pixel ([`SphereStep::new`]).
    pub d_l: Lin,
    /// `σ/r`, with `σ = √|uu|` of the discriminant, Q32.
    pub sigma_over_r: i64,
    /// The second difference of `g` along a row, Q30
    /// ([`PolyRows::second_q30`]); `None`: outside the pixel loop's format,
    /// or a sphere whose pixels are traced per pixel instead (the stepped
    /// forms cannot decide them: see the renderer's `Fast`), so that no
    /// state is made on any row and its padded span is traced.
    pub second: Option<i32>,
    /// For a sphere with a highlight alone, the bound of its pixels that
    /// are traced ([`glint`](crate::scan::glint)), Q30.
    #[cfg(feature = "materials")]
    pub glint: Option<i32>,
}

#[cfg(feature = "materials")]
impl SphereForms {
    /// `κ = ρσ/r` on a row whose span is `span`, Q30: ρ (Q32) times σ/r
    /// (Q32, by two 32-bit pieces where it is under 2³²: see
    /// `checked_mul_q32_u32`), cut to Q30 (under 2³¹, as it is under √2).
    /// `|n·D| = κ·√(1 − ξ²)` at a pixel of the row. (`SphereStep::try_new`
    /// takes the same factor inline: called from there, this made the row
    /// set-up longer.)
    pub fn kappa_q30(&self, span: &RowSpan) -> Option<i32> {
        let factor = match u32::try_from(self.sigma_over_r) {
            Ok(sigma_over_r) => checked_mul_q32_u32(span.rho, sigma_over_r)?,
            Err(_) => checked_mul_q32(span.rho, self.sigma_over_r)?,
        };
        i32::try_from(factor >> 2).ok()
    }
}

/// [`SIGNED_BIAS_Q30`] in Q28: what [`SphereStep`] keeps added to `s`.
const XI_BIAS: i32 = (SIGNED_BIAS_Q30 >> 2) as i32;

/// `|ξ| = 1`, the silhouette's edge, as `s = ξ·33/32` in Q28: exact.
const XI_ONE: u32 = (1 << 28) + (1 << 23);

/// `(32/33)²` in Q32, rounded down: `ξ² = s²·(32/33)²`.
const XI_SQ_PER_S_SQ: u32 = ((1u64 << 42) / 1089) as u32;

/// The stepped state of one sphere on one row.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SphereStep {
    /// `ξ` scaled, `s = ξ·33/32` (so that the circle table's range is
    /// `|s| < 1`), Q28, plus [`XI_BIAS`] (modulo 2³², as it steps): so `s`
    /// in Q30 is already biased as [`signed_circle`] takes it. Its start
    /// and its difference are `(u − m)` and 2 times `inv·33/32`
    /// ([`RowSpan::inv`], within `2⁻³⁰` relative and two units, so
    /// 10⁻⁶ relative for `ρ` up to 240 pixels) over 4, rounded down (the
    /// difference by under 1.5 units: the `33/32`'s floor and the
    /// halving's): after `n` pixels `s` is within `1.5·n + 1` units and
    /// 10⁻⁶ of `|s|` (`ξ` within `n·5.4·10⁻⁹ + 10⁻⁶`).
    xi: i32,
    d_xi: i32,
    /// `k`, Q29: taken at column 0 (within 2.5 units: rounded down, and
    /// from its factors cut to 32 bits) and stepped from there, so within
    /// `n + 3` units at column `n` (`n·1.9·10⁻⁹`).
    k: i32,
    d_k: i32,
    /// `g`, stepped by a [`Quad`].
    g: Quad,
    /// `A`'s part for the row, `Q(v)` in Q15: a pixel's `A` is this plus
    /// its column's part ([`column_a`](crate::scan::column_a)).
    q_row: i32,
}

/// A quadratic stepped by 32-bit additions: `value` and its first and
/// second differences, all Q30.
///
/// The three are rounded to the nearest Q30 unit once per row, so `first`
/// is within `(1 + k)/2` units after `k` steps, and after `n` pixels
/// `value` within `(1 + n + n²/2)/2` units of the polynomial (2.4·10⁻⁶ for
/// a 100-pixel run, 1.4·10⁻⁵ for 240). Finer differences (Q38, with a shift
/// per step) would keep that under 4·10⁻⁷, for a shift and a register in
/// the pixel loop, and change no pixel of the frame.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Quad {
    value: i32,
    first: i32,
    second: i32,
}

impl Quad {
    /// From the value and first difference in Q57 and the second in Q30
    /// (a form's, [`PolyRows::second_q30`], once a frame), for `pixels`
    /// steps.
    #[inline(always)]
    fn new(value: i64, first: i64, second: i32, pixels: u32) -> Option<Self> {
        let quad = Self {
            value: narrow(value)?,
            first: narrow(first)?,
            second,
        };
        // The first difference the steps reach, `first + k·second` for k up
        // to `pixels`, must not wrap: it is linear in k, so its ends decide.
        // Both under 2³⁰ in size with `pixels < 2¹⁰` and `second < 2²⁰`
        // is the common case, in 32 bits; else the sum in 64.
        let (first, second) = (quad.first.unsigned_abs(), quad.second.unsigned_abs());
        if !(first < 1 << 30 && second < 1 << 20 && pixels < 1 << 10) {
            let last = quad.first as i64 + quad.second as i64 * pixels as i64;
            i32::try_from(last).ok()?;
        }
        Some(quad)
    }

    /// `count` steps at once: `value + n·first + n(n − 1)/2·second` and
    /// `first + n·second`, modulo 2³² as the steps are.
    fn skip(&mut self, count: i32) {
        // n(n − 1)/2 modulo 2³²: halve the even factor first.
        let pairs = if count % 2 == 0 {
            (count / 2).wrapping_mul(count.wrapping_sub(1))
        } else {
            count.wrapping_mul(count.wrapping_sub(1) / 2)
        };
        self.value = self
            .value
            .wrapping_add(self.first.wrapping_mul(count))
            .wrapping_add(self.second.wrapping_mul(pairs));
        self.first = self.first.wrapping_add(self.second.wrapping_mul(count));
    }

    /// The value before the last [`step`](Self::step) (Q30).
    #[cfg(feature = "materials")]
    fn last(&self) -> i32 {
        let first = self.first.wrapping_sub(self.second);
        self.value.wrapping_sub(first)
    }

    /// The current value (Q30), then one step.
    #[inline(always)]
    fn step(&mut self) -> i32 {
        let value = self.value;
        self.value = value.wrapping_add(self.first);
        self.first = self.first.wrapping_add(self.second);
        value
    }
}

/// Q57 to the nearest Q30, if it fits an `i32`. (Where `x + 2²⁶` wraps,
/// `x` is within 2²⁶ of `i64::MAX` and the wrapped sum within 2²⁶ of
/// `i64::MIN`: shifted, neither fits, so the wrapping sum refuses it as a
/// checked one would, without the overflow test.)
#[inline(always)]
pub(crate) fn narrow(x: i64) -> Option<i32> {
    i32::try_from(x.wrapping_add(1 << 26) >> 27).ok()
}

/// One sphere's forms walked down the rows: `g` ([`PolyRows`]) and `D·L`
/// at `u = 0` ([`Lin::row_after`]).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SphereRows {
    pub g: PolyRows,
    pub d_l: Option<(i32, i64)>,
}

impl SphereRows {
    /// At pixel coordinate `u0` of row coordinate `v0`. (Out of line:
    /// once a draw for each form, and inlined, its wide products would be
    /// made again in code for each.)
    #[inline(never)]
    pub fn new(forms: &SphereForms, at: (i32, i32)) -> Self {
        Self {
            g: PolyRows::new(&forms.g, at),
            d_l: None,
        }
    }

    /// A step over a row that misses the sphere (`D·L` is taken again by
    /// its product on the next row that needs it).
    pub fn skip(&mut self) {
        self.g.skip();
    }
}

/// One form `q(u, v)` (a [`Conic`]) at a point that walks the frame: from
/// row to row (`v` to `v − 2`) and, on each row, to the first pixel the
/// sphere needs (`u` by steps of 2). Its value and both first differences
/// there, in Q57 modulo 2⁶⁴, each step three additions of the constant
/// second differences (the forward differences of a quadratic, in two
/// variables):
///
/// - `du = q(u + 2, v) − q(u, v) = uu·(4u + 4) + 2·uv·v + 2·u_`, which a
///   step in `u` changes by `8·uu` and a row by `−4·uv`;
/// - `dv = q(u, v − 2) − q(u, v) = vv·(4 − 4v) − 2·uv·u − 2·v_`, which a
///   row changes by `8·vv` and a step in `u` by `−4·uv`.
///
/// A row costs one step in `v` and the pixel or two the first pixel moved
/// by, and only a far move takes products, where a Horner evaluation at
/// the row's first pixel takes four 64-bit products a form.
///
/// The coefficients themselves can be far larger than 2⁶³ in Q57 (`c` is
/// the form at `u = v = 0`, perhaps far from the sphere), but every
/// operation here is an integer addition or product, exact modulo 2⁶⁴; so a
/// value whose true size is under 2⁶³ (64 in Q57) comes out exactly.
/// [`next`] is only asked for values where that holds: at a row's first
/// pixel inside the silhouette (`ρ ≥ 1/2`) and the one after it, `|g| < 14`
/// and `A < 2` (see `SphereStep::new`).
///
/// The start values and the second differences are the exact Q64 ones
/// rounded down to Q57 (under one unit each). After `n` steps in all (rows
/// and pixel moves), each first difference is so within `n + 1` units and
/// the value within `n²/2 + n + 1`: a frame of `H` rows whose first pixels
/// move by under `3·W` pixels in all takes `n < 2¹³` for frames up to
/// 1024 × 1024, within 2²⁶ units of Q57 (2⁻³¹), far below the Q30 the
/// pixel loop keeps.
///
/// [`next`]: PolyRows::next
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct PolyRows {
    /// `q`, `du` and `dv` at (`u`, the current row).
    value: i64,
    du: i64,
    dv: i64,
    /// `8·uu`, `−4·uv` and `8·vv`.
    duu: i64,
    duv: i64,
    dvv: i64,
    /// The pixel coordinate the walk is at.
    u: i32,
    /// Rows skipped but not yet stepped over: most rows miss the sphere,
    /// and [`PolyRows::catch_up`] steps over them in one go when it is met.
    pending: u32,
}

impl PolyRows {
    /// Whether every coefficient of `form` is under 2⁹⁶ in size (so that
    /// [`PolyRows::new`]'s exact Q64 start values cannot overflow for
    /// `|u|, |v| < 2¹³`), and `8·uu` under 2⁶² in Q57 (the second
    /// difference the pixel loop is given).
    pub fn fits(form: &Conic) -> bool {
        [form.uu, form.uv, form.vv, form.u, form.v, form.c]
            .iter()
            .all(|c| c.unsigned_abs() < 1 << 96)
            && form.uu.unsigned_abs() >> 7 < 1 << 59
    }

    /// The second difference along a row (steps of 2 in `u`) that the
    /// walk of `form` gives each row, `8·uu` in Q57, to the nearest Q30
    /// (`None` if that does not fit an `i32`): the same on every row, so
    /// narrowed once a frame.
    pub fn second_q30(form: &Conic) -> Option<i32> {
        narrow(Self::second_q57(form))
    }

    /// `8·uu` in Q57 (modulo 2⁶⁴, as the walk keeps it): the walk's
    /// second difference along a row, and [`second_q30`](Self::second_q30)'s
    /// source, one expression for both.
    fn second_q57(form: &Conic) -> i64 {
        (form.uu.wrapping_mul(8) >> 7) as i64
    }

    /// At pixel coordinate `u0` of row coordinate `v0`, for a form that
    /// [`fits`](Self::fits).
    pub fn new(form: &Conic, (u, v): (i32, i32)) -> Self {
        // Q64 → Q57, modulo 2⁶⁴.
        let q57 = |x: i128| (x >> 7) as i64;
        // Products by a pixel or row coordinate (|u|, |v| < 2¹³) from
        // 32-bit pieces: Rust's i128 product is library calls on a M0.
        let by = wrapping_mul_i128_i32;
        let (uu, uv, vv) = (form.uu, form.uv, form.vv);
        Self {
            value: q57(by(by(uu, u) + by(uv, v) + form.u, u) + by(by(vv, v) + form.v, v) + form.c),
            du: q57(by(uu, 4 * u + 4) + by(2 * uv, v) + 2 * form.u),
            dv: q57(by(vv, 4 - 4 * v) - by(2 * uv, u) - 2 * form.v),
            duu: Self::second_q57(form),
            // (Shifts: LLVM multiplies an i128 by −4 with library calls.)
            duv: q57(-(form.uv << 2)),
            dvv: q57(form.vv << 3),
            u,
            pending: 0,
        }
    }

    /// This row's value and first difference (a step of 2 in `u`) at `u0`
    /// (Q57, modulo 2⁶⁴), then a step to the next row. `u0` is a
    /// pixel coordinate of the frame the walk began in (of the parity of
    /// `new`'s).
    #[inline(always)]
    pub fn next(&mut self, u0: i32) -> (i64, i64) {
        self.catch_up();
        self.move_to(u0);
        let at = (self.value, self.du);
        self.step();
        at
    }

    /// The value at the current pixel, its first difference along the row
    /// (`u + 2`) and the second (Q57, modulo 2⁶⁴): the walk along one row
    /// that [`right`](Self::right) makes, without the rest.
    pub fn along_row(&self) -> (i64, i64, i64) {
        (self.value, self.du, self.duu)
    }

    /// A step to the next row without evaluating (made when next needed).
    pub fn skip(&mut self) {
        self.pending = self.pending.saturating_add(1);
    }

    /// One step to the next row.
    fn step(&mut self) {
        self.value = self.value.wrapping_add(self.dv);
        self.dv = self.dv.wrapping_add(self.dvv);
        self.du = self.du.wrapping_add(self.duv);
    }

    /// Along the row to pixel coordinate `u0`: a few pixels one by one,
    /// further at once (the integers the single steps reach, as products
    /// modulo 2⁶⁴: after `k` steps `q + k·du + k(k − 1)/2·duu`, `du +
    /// k·duu` and `dv + k·duv`).
    #[inline(always)]
    fn move_to(&mut self, u0: i32) {
        let k = u0.wrapping_sub(self.u) >> 1;
        self.u = u0;
        // (Written out: as loops, LLVM made them 64-bit products.)
        match k {
            0 => {}
            1 => self.right(),
            2 => {
                self.right();
                self.right();
            }
            -1 => self.left(),
            -2 => {
                self.left();
                self.left();
            }
            // |k| < 2¹⁵ (pixel coordinates), so k(k − 1)/2 fits an i32.
            _ => jump(
                (&mut self.value, &mut self.du, &mut self.dv),
                (self.duu, self.duv),
                k,
            ),
        }
    }

    /// One pixel to the right (`u + 2`).
    #[inline(always)]
    fn right(&mut self) {
        self.value = self.value.wrapping_add(self.du);
        self.du = self.du.wrapping_add(self.duu);
        self.dv = self.dv.wrapping_add(self.duv);
    }

    /// One pixel to the left (`u − 2`).
    #[inline(always)]
    fn left(&mut self) {
        self.du = self.du.wrapping_sub(self.duu);
        self.value = self.value.wrapping_sub(self.du);
        self.dv = self.dv.wrapping_sub(self.duv);
    }

    /// The `pending` steps at once, modulo 2⁶⁴ as they are one by one:
    /// after `k` rows `q + k·dv + k(k − 1)/2·dvv`, `dv + k·dvv` and
    /// `du + k·duv`. A few steps are cheaper made one by one.
    fn catch_up(&mut self) {
        let k = core::mem::take(&mut self.pending);
        if !(4..=1 << 15).contains(&k) {
            for _ in 0..k {
                self.step();
            }
            return;
        }
        // k ≤ 2¹⁵, so k(k − 1)/2 < 2³¹: it fits an i32.
        jump(
            (&mut self.value, &mut self.dv, &mut self.du),
            (self.dvv, self.duv),
            k as i32,
        );
    }
}

/// `k` steps of a [`PolyRows`] walk in one direction at once, the integers
/// the single steps reach modulo 2⁶⁴: the value `q + k·d + k(k − 1)/2·dd`,
/// the difference along the direction `d + k·dd`, the one across it
/// `e + k·de` (`k(k − 1)/2` must fit an `i32`).
fn jump((value, along, across): (&mut i64, &mut i64, &mut i64), (dd, de): (i64, i64), k: i32) {
    let pairs = k.wrapping_mul(k.wrapping_sub(1)) / 2;
    *value = value
        .wrapping_add(wrapping_mul_i64_i32(*along, k))
        .wrapping_add(wrapping_mul_i64_i32(dd, pairs));
    *along = along.wrapping_add(wrapping_mul_i64_i32(dd, k));
    *across = across.wrapping_add(wrapping_mul_i64_i32(de, k));
}

/// A sphere's padded span on one row, as [`SphereStep::new`] takes it:
/// `pixels` pixels from column `col0`, whose pixel coordinate is `u0`, on
/// the row of coordinate `v`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PaddedRun {
    /// The row's coordinate `v = H − 2·row − 1`.
    pub v: i32,
    /// The first pixel's coordinate `u = 2·col0 + 1 − W`.
    pub u0: i32,
    /// The first pixel's column.
    pub col0: u32,
    /// How many pixels the span has.
    pub pixels: u32,
}

impl SphereStep {
    /// The state at the first pixel inside the silhouette among the pixels
    /// of `run` (the padded span), with the offsets `lo..hi` (from
    /// `run.col0`) of those inside ([`inside`]); `None` if none is. Steps
    /// `rows` (the form `g`) to the next row; `q_row` is `A`'s part for the
    /// row ([`column_a`](crate::scan::column_a)).
    ///
    /// `ξ` comes first, at `u0`, to find `lo..hi`; then `g`, `A` and `k`
    /// are taken at the first pixel inside, so nothing is stepped over the
    /// padding.
    ///
    /// [`inside`]: Self::inside
    pub fn new(
        forms: &SphereForms,
        rows: &mut SphereRows,
        span: &RowSpan,
        run: PaddedRun,
        q_row: i32,
    ) -> Result<Option<(Self, Range<u32>)>, Overflow> {
        let PaddedRun {
            v,
            u0,
            col0,
            pixels,
        } = run;
        let Some(probe) = Self::xi_at(span, u0) else {
            rows.skip();
            return Err(Overflow);
        };
        let Some((lo, hi)) = probe.inside(pixels) else {
            rows.skip();
            return Err(Overflow);
        };
        if lo >= hi {
            rows.skip();
            return Ok(None);
        }
        // lo < pixels ≤ the row's width: u0 + 2·lo is a pixel of the row.
        let u1 = u0 + 2 * lo as i32;
        // Why `g` at u1 and u1 + 2 is small enough for PolyRows'
        // modular arithmetic: g/A = L·p/r, with p the perpendicular from the
        // centre to the ray, and |p|² = r² − disc/A, disc = σ²(ρ² − (u − m)²)
        // with σ²ρ² ≤ A_m·r² (A_m: A at u = m). A is in [1, 2) on the frame,
        // so with |u − m| ≤ ρ + δ, |p|²/r² ≤ 1 + 2·(2δ/ρ + δ²/ρ²); u1 is
        // inside (δ = 0) and u1 + 2 at most 2 past it, so for ρ ≥ 1/2,
        // |p|/r ≤ 7 and |g| < 14.
        let g = rows.g.next(u1);
        let xi = probe.xi.wrapping_add(probe.d_xi.wrapping_mul(lo as i32));
        let at = (col0 + lo, hi - lo);
        let d_l = forms.d_l.row_after(v, &mut rows.d_l).ok_or(Overflow)?;
        let step = Self::try_new(forms, (g, d_l), (xi, probe.d_xi), span, at, q_row);
        step.map(|step| (step, lo..hi)).map(Some).ok_or(Overflow)
    }

    /// The state of `n·X` for another unit vector's forms (`forms`, walked
    /// by `rows`) at this state's pixel, the row's first inside (column
    /// `col`, pixel coordinate `u`, on row `v`; `pixels` of them inside):
    /// `g_X` and `k_X` alone, as it shares this state's `ξ`, so its pixels
    /// inside and its root ([`next_ratio_root`](Self::next_ratio_root)).
    /// Steps `rows` to the next row; `None` outside the fast formats.
    pub fn beside(
        &self,
        forms: &SphereForms,
        rows: &mut SphereRows,
        span: &RowSpan,
        (v, u, col, pixels): (i32, i32, u32, u32),
    ) -> Option<Beside> {
        let g = rows.g.next(u);
        let d_x = forms.d_l.row_after(v, &mut rows.d_l)?;
        let xi = (self.xi, self.d_xi);
        let step = Self::try_new(forms, (g, d_x), xi, span, (col, pixels), self.q_row)?;
        Some(Beside {
            k: step.k,
            d_k: step.d_k,
            g: step.g,
        })
    }

    /// `s = ξ·33/32` at pixel coordinate `u` (biased) and its step, alone.
    fn xi_at(span: &RowSpan, u: i32) -> Option<Self> {
        if span.rho < 1 << 31 {
            // ρ under half a `u` unit (a quarter pixel): s would leave Q28's
            // range within the padded span. The exact path takes it.
            return None;
        }
        // 2³⁰/ρ (ρ ≥ 2⁻¹ so it is at most 2³¹), within 2⁻³⁰ relative, then
        // times 33/32 (one unit more off): ds = (33/32)·2/ρ is half of it
        // in Q28, and s = (33/32)·(u − m)/ρ.
        let inv = span.inv()?;
        let inv = inv + (inv >> 5);
        let d_xi = i32::try_from(inv >> 1).ok()?;
        let offset = ((u as i64) << 32).checked_sub(span.m)?;
        // inv < 2³² (ρ ≥ 2³¹ in Q32); ⌊⌊x/2³²⌋/4⌋ = ⌊x/2³⁴⌋.
        let xi = i32::try_from(checked_mul_q32_u32(offset, u32::try_from(inv).ok()?)? >> 2).ok()?;
        Some(Self {
            xi: xi.wrapping_add(XI_BIAS),
            d_xi,
            ..Self::default()
        })
    }

    /// The rest of the state at column `col` (the first pixel inside), for
    /// `pixels` steps, from `g` there, `D·L` at column 0 on the row, `ξ`
    /// (biased) with its step, and `A`'s part for the row.
    #[inline(always)]
    fn try_new(
        forms: &SphereForms,
        ((g, d_g), d_l): ((i64, i64), i64),
        (xi, d_xi): (i32, i32),
        span: &RowSpan,
        (col, pixels): (u32, u32),
        q_row: i32,
    ) -> Option<Self> {
        // k = ρ·(σ/r)·(D·L), taken at column 0 and stepped to `col` by `col`
        // products' worth of `d_k` (one 32-bit product, where D·L there was
        // a 64-bit one). |k| < 2·|L| on the whole frame, not only inside
        // the silhouette (`ρσ/r ≤ √A_m < √2` and `|D·L| ≤ |D| < √2`), so k
        // there fits Q29, and the wrapping steps reach the integer the
        // single steps would.
        // The factor ρσ/r in Q32 (σ/r under 2³² is the common case, by two
        // 32-bit pieces: see `checked_mul_q32_u32`), then cut to Q30 (under 2³¹, as
        // it is under √2), and D·L (under 2 in size) to Q30, its change
        // per unit of `u` (under 2⁻¹ in size) to Q32, each an `i32`: each
        // product is then one 32-bit one, not two 64-bit ones. The cuts
        // move k by under
        // `2⁻³⁰·(|D·L| + ρσ/r) < 1.5` Q29 units, and `d_k` by under
        // `2⁻²⁹·|d(D·L)/du|`, a small fraction of one.
        let factor = match u32::try_from(forms.sigma_over_r) {
            Ok(sigma_over_r) => checked_mul_q32_u32(span.rho, sigma_over_r)?,
            Err(_) => checked_mul_q32(span.rho, forms.sigma_over_r)?,
        };
        let factor = i32::try_from(factor >> 2).ok()?;
        let d_l = i32::try_from(d_l >> 2).ok()?;
        let d_l_u = i32::try_from(forms.d_l.u).ok()?;
        // Q30 · Q30 → Q60, to Q29; Q30 · Q32 per unit of u → Q62, per pixel
        // (2 in u) to Q29.
        let k0 = i32::try_from(mul_i32_wide(factor, d_l) >> 31).ok()?;
        let d_k = i32::try_from(mul_i32_wide(factor, d_l_u) >> 32).ok()?;
        let k = k0.wrapping_add(d_k.wrapping_mul(col as i32));
        Some(Self {
            xi,
            d_xi,
            k,
            d_k,
            g: Quad::new(g, d_g, forms.second?, pixels)?,
            q_row,
        })
    }

    /// The pixels of the next `pixels` that are inside the silhouette
    /// (`|ξ| ≤ 1`, where [`next_inside`](Self::next_inside) applies),
    /// `[lo, hi)` as offsets from the current pixel; `None` if ξ would
    /// leave `i32` on the way.
    ///
    /// `s = ξ·33/32` is stepped by `d_ξ ≥ 0`, so it never falls and,
    /// without a wrap, the pixels with `|ξ| ≤ 1` (`|s| ≤ 33/32`,
    /// [`XI_ONE`]) are one range: its ends are found by
    /// stepping in from both ends of the span (the padding, a pixel or
    /// two). The values are those `next` would test, so the range is exact.
    pub fn inside(&self, pixels: u32) -> Option<(u32, u32)> {
        if self.d_xi < 0 || pixels == 0 {
            return (pixels == 0).then_some((0, 0));
        }
        // d_xi ≥ 0 and under 2³¹, pixels − 1 under 2³² (a row's, under
        // 2¹², takes two 16-bit pieces on a M0): the product is under 2⁶³
        // − 2³³, so neither it nor the sum wraps an i64.
        let steps = mul_small_u32(pixels - 1, self.d_xi as u32) as i64;
        let last = i32::try_from(self.xi() as i64 + steps).ok()?;
        let limit = XI_ONE as i32;
        let (mut lo, mut xi) = (0, self.xi());
        while lo < pixels && xi < -limit {
            xi = xi.wrapping_add(self.d_xi);
            lo += 1;
        }
        let (mut hi, mut xi) = (pixels, last);
        while hi > lo && xi > limit {
            xi = xi.wrapping_sub(self.d_xi);
            hi -= 1;
        }
        Some((lo, hi))
    }

    /// `A`'s part for the row (Q15).
    pub fn q_row(&self) -> i32 {
        self.q_row
    }

    /// `s = ξ·33/32` (Q28), without the bias.
    fn xi(&self) -> i32 {
        self.xi.wrapping_sub(XI_BIAS)
    }

    /// Steps over `count` pixels at once: the integers `count` single
    /// steps reach (the same wrapping sums, as products).
    pub fn skip(&mut self, count: u32) {
        let count = count as i32;
        self.g.skip(count);
        self.xi = self.xi.wrapping_add(self.d_xi.wrapping_mul(count));
        self.k = self.k.wrapping_add(self.d_k.wrapping_mul(count));
    }

    /// `n·L` (Q30) at the current pixel, known to be inside the
    /// silhouette (one of [`inside`](Self::inside)'s range), then a step
    /// to the next pixel; `a_col` is `A`'s part for the pixel's column
    /// ([`column_a`](crate::scan::column_a)).
    #[inline(always)]
    pub fn next_inside(&mut self, a_col: i32) -> i32 {
        let (num, a) = self.next_ratio(a_col);
        // n·L in Q15 (the ramp's key, under 2¹⁶), to Q30 (under 2³¹).
        (key(num, a) << 15) as i32
    }

    /// [`next_inside`](Self::next_inside) before its division: `n·L` as
    /// `num/A`, `num` in Q30 (`|num| < 2`) and `A` in Q15 (in [1, 2)), for
    /// a caller that only compares `n·L` with given values
    /// ([`Ramp565::bits`](crate::scan::ramp::Ramp565::bits)).
    /// [`next_ratio`](Self::next_ratio) with the root it took (Q15), for
    /// the [`Beside`] steps of the same pixel. (A copy, so that the pixel
    /// loops' own stays as it is.)
    #[inline(always)]
    pub fn next_ratio_root(&mut self, a_col: i32) -> (i32, i32, i32) {
        let biased = self.xi;
        self.xi = biased.wrapping_add(self.d_xi);
        let xi = biased.wrapping_sub(XI_BIAS);
        let biased = biased << 2;
        let root = if biased >= 0 {
            signed_circle(biased as u32)
        } else {
            rim_root(xi.unsigned_abs() << 2) >> 15
        } as i32;
        let k = self.k;
        self.k = k.wrapping_add(self.d_k);
        let chord = (k >> 14).wrapping_mul(root);
        let num = self.g.step().wrapping_sub(chord);
        (num, self.q_row.wrapping_add(a_col), root)
    }

    /// `s = ξ·33/32` (Q28, unbiased), `g` (Q30) and `k` (Q29) at the
    /// pixel the last step left: the state [`next_ratio_root`] took its
    /// values from, for a pixel shaded from them afresh
    /// ([`highlight`](crate::scan::highlight)). Each step is undone exactly
    /// (the same wrapping sums, subtracted).
    ///
    /// [`next_ratio_root`]: Self::next_ratio_root
    #[cfg(feature = "materials")]
    pub fn last(&self) -> (i32, i32, i32) {
        let s = self.xi.wrapping_sub(self.d_xi).wrapping_sub(XI_BIAS);
        let k = self.k.wrapping_sub(self.d_k);
        (s, self.g.last(), k)
    }

    #[inline(always)]
    pub fn next_ratio(&mut self, a_col: i32) -> (i32, i32) {
        // Each stepped value is taken and stepped where it is used, which
        // keeps fewer of them live at once (the loop spills on a M0).
        let biased = self.xi;
        self.xi = biased.wrapping_add(self.d_xi);
        let xi = biased.wrapping_sub(XI_BIAS);
        debug_assert!(
            xi.unsigned_abs() <= XI_ONE,
            "next_inside outside the silhouette"
        );
        // s in Q30 plus its bias (|s| ≤ 33/32, so s fits Q30): under 2³¹
        // (|s| < 1), the signed table's position.
        let biased = biased << 2;
        let root = if biased >= 0 {
            signed_circle(biased as u32)
        } else {
            rim_root(xi.unsigned_abs() << 2) >> 15
        };
        // k·root in Q30 by one 32-bit product: k to Q15 (|k| < 2, so under
        // 2¹⁶ in size) times the root in Q15 (≤ 2¹⁵), under 2³¹: within
        // 2⁻¹⁵ for k's cut and |k|·1.002·2⁻¹⁵ for the root's.
        let k = self.k;
        self.k = k.wrapping_add(self.d_k);
        let chord = (k >> 14).wrapping_mul(root as i32);
        let num = self.g.step().wrapping_sub(chord);
        (num, self.q_row.wrapping_add(a_col))
    }
}

/// `n·X` for a unit `X` stepped beside a [`SphereStep`], which gives it
/// the root: `g_X` and `k_X` with the same formats and drift as its own
/// `g` and `k` (stated there).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Beside {
    k: i32,
    d_k: i32,
    g: Quad,
}

impl Beside {
    /// `n·X` as `num/A` at the current pixel, `num` in Q30, from the
    /// root (Q15) the sphere's own step took there, then one step.
    #[inline(always)]
    pub fn next(&mut self, root: i32) -> i32 {
        let k = self.k;
        self.k = k.wrapping_add(self.d_k);
        let chord = (k >> 14).wrapping_mul(root);
        self.g.step().wrapping_sub(chord)
    }

    /// Steps over `count` pixels at once, as [`SphereStep::skip`]. (Out of
    /// line: a traced run's, rare.)
    #[inline(never)]
    pub fn skip(&mut self, count: u32) {
        let count = count as i32;
        self.g.skip(count);
        self.k = self.k.wrapping_add(self.d_k.wrapping_mul(count));
    }
}

/// `√(1 − ξ²)` (Q30) for `|s|` (`s = ξ·33/32`, Q30, at most 33/32) from
/// [`CIRCLE_LIMIT_Q30`](crate::arith::lut::CIRCLE_LIMIT_Q30) on, where the curve
/// is too steep for the circle table: the finer rim table up to
/// [`RIM_LIMIT_Q30`], past that the root of `1 − ξ²`. Out of line and
/// cold: a few pixels a row at most, and inlined it would take registers
/// from the pixel loop.
#[cold]
#[inline(never)]
fn rim_root(s: u32) -> u32 {
    if s <= RIM_LIMIT_Q30 {
        return rim_circle(s);
    }
    // s² (Q30 · Q31 → Q30), then ξ² = s²·(32/33)², at most 1: |s| ≤ 33/32
    // exactly, and both products round down.
    let s_sq = (mul_hi(s as i32, s << 1) as u32) << 1;
    let xi_sq = mul_hi(s_sq as i32, XI_SQ_PER_S_SQ) as u32;
    rim((1 << 30) - xi_sq)
}

#[cfg(test)]
mod tests {
    use super::{narrow, PolyRows, Quad, SphereStep, XI_BIAS, XI_ONE};
    use crate::scan::conic::Conic;
    use crate::xorshift::{xorshift32, xorshift64};

    /// Whether the current pixel is inside the silhouette: `|ξ| ≤ 1`.
    fn is_inside(step: &SphereStep) -> bool {
        step.xi().unsigned_abs() <= XI_ONE
    }

    #[test]
    fn catch_up_and_far_moves_are_the_steps_one_by_one() {
        let mut random = {
            let mut next = xorshift64(0x9E37_79B9_7F4A_7C15);
            move || next() as i64
        };
        for k in (0..40).chain([1000, 1 << 15, (1 << 15) + 1, 70_000]) {
            let start = PolyRows {
                value: random(),
                du: random(),
                dv: random(),
                duu: random(),
                duv: random(),
                dvv: random(),
                u: (random() as i32) >> 12,
                pending: 0,
            };
            let state = |p: &PolyRows| (p.value, p.du, p.dv, p.u, p.pending);
            let (mut lazy, mut eager) = (start, start);
            for _ in 0..k {
                lazy.skip();
                eager.step();
            }
            lazy.catch_up();
            assert_eq!(state(&lazy), state(&eager), "{k} rows");
            // A move of k pixels either way, at once and one by one.
            let pixels = k.min(5_000);
            for sign in [1, -1] {
                let (mut far, mut near) = (start, start);
                far.move_to(start.u + sign * 2 * pixels);
                for _ in 0..pixels {
                    near.move_to(near.u + sign * 2);
                }
                assert_eq!(state(&far), state(&near), "{} pixels", sign * pixels);
            }
        }
    }

    /// The walk against the form evaluated exactly (Q64, rounded down to
    /// Q57) at every point it is asked for: rows met and missed, first
    /// pixels moving both ways, near and far, within its bound.
    #[test]
    fn the_walk_is_the_form_within_its_bound() {
        let mut random = xorshift64(0x2545_F491_4F6C_DD1D);
        for case in 0..200 {
            let mut coefficient = |bits: u64| {
                let x = random() as i64 as i128;
                (x << 32) >> (64 - bits.min(64) + random() % 8)
            };
            let form = Conic {
                uu: coefficient(60),
                uv: coefficient(62),
                vv: coefficient(60),
                u: coefficient(80),
                v: coefficient(80),
                c: coefficient(90),
            };
            let exact = |u: i32, v: i32| {
                let (u, v) = (u as i128, v as i128);
                let q =
                    (form.uu * u + form.uv * v + form.u) * u + (form.vv * v + form.v) * v + form.c;
                (
                    (q >> 7) as i64,
                    ((form.uu * (4 * u + 4) + 2 * form.uv * v + 2 * form.u) >> 7) as i64,
                )
            };
            let (width, height) = (240, 240);
            let mut v = height - 1;
            let mut walk = PolyRows::new(&form, (1 - width, v));
            let mut steps = 0u64;
            let mut u0 = 1 - width;
            while v > -height {
                if random().is_multiple_of(3) {
                    walk.skip();
                } else {
                    let next = 1 - width + 2 * (random() % width as u64) as i32;
                    // Mostly a pixel or two from the last, sometimes far.
                    let moved = if random().is_multiple_of(8) {
                        next
                    } else {
                        (u0 + 2 * ((random() % 7) as i32 - 3)).clamp(1 - width, width - 1)
                    };
                    steps += (moved - u0).unsigned_abs() as u64 / 2;
                    u0 = moved;
                    let (value, du) = walk.next(u0);
                    let (want, want_du) = exact(u0, v);
                    let bound = (steps * steps / 2 + steps + 1) as i64;
                    assert!(
                        value.wrapping_sub(want).unsigned_abs() <= bound as u64,
                        "case {case}: q at ({u0}, {v})"
                    );
                    assert!(
                        du.wrapping_sub(want_du).unsigned_abs() <= steps + 1,
                        "case {case}: du at ({u0}, {v})"
                    );
                }
                steps += 1;
                v -= 2;
            }
        }
    }

    #[test]
    fn inside_is_the_range_next_gives_values_for() {
        let mut random = xorshift32(0x9E37_79B9);
        let mut cases = 0;
        while cases < 20_000 {
            // ξ from −8 to 8 (Q28), steps from tiny to 2 (the ρ ≥ 1/2 limit
            // is a step of 4), rows of up to 300 pixels; and the ends.
            let xi = (random() as i32) >> 1;
            let d_xi = (random() >> (2 + random() % 20)) as i32;
            let pixels = random() % 300;
            let step = SphereStep {
                xi: (if cases % 7 == 0 { -(XI_ONE as i32) } else { xi }).wrapping_add(XI_BIAS),
                d_xi,
                ..SphereStep::default()
            };
            let Some((lo, hi)) = step.inside(pixels) else {
                // Only where ξ would leave i32 on the way.
                let last = step.xi() as i64 + step.d_xi as i64 * (pixels as i64 - 1);
                assert!(last > i32::MAX as i64, "{step:?} {pixels}");
                continue;
            };
            assert!(lo <= hi && hi <= pixels);
            let mut walked = step;
            for n in 0..pixels {
                assert_eq!(
                    is_inside(&walked),
                    (lo..hi).contains(&n),
                    "{step:?}, {pixels} pixels: pixel {n} against [{lo}, {hi})"
                );
                walked.skip(1);
            }
            // `skip(n)` is n single steps.
            let mut skipped = step;
            skipped.skip(pixels);
            assert_eq!(skipped.xi, walked.xi);
            cases += 1;
        }
    }

    #[test]
    fn narrow_is_the_checked_rounding() {
        let checked = |x: i64| i32::try_from(x.checked_add(1 << 26)? >> 27).ok();
        let edges = [0, 1, -1, i64::MAX, i64::MIN, i64::MAX - (1 << 26), 1 << 57];
        let mut random = xorshift64(0x0DDB_1A5E_5BAD_5EED);
        let random = (0..100_000).map(|_| (random() as i64) >> (random() % 64));
        for x in edges
            .into_iter()
            .chain(edges.map(|x| x.wrapping_add(1 << 26) - 1))
            .chain(random)
        {
            assert_eq!(narrow(x), checked(x), "{x}");
        }
    }

    #[test]
    fn skip_is_the_steps_one_by_one() {
        let mut random = xorshift32(0x2545_F491);
        for case in 0..2_000 {
            let quad = |random: &mut dyn FnMut() -> u32| Quad {
                value: random() as i32,
                first: random() as i32,
                second: random() as i32,
            };
            let start = SphereStep {
                xi: random() as i32,
                d_xi: random() as i32,
                k: random() as i32,
                d_k: random() as i32,
                g: quad(&mut random),
                q_row: random() as i32,
            };
            let count = random() % 400;
            let (mut one_by_one, mut at_once) = (start, start);
            for _ in 0..count {
                one_by_one.g.step();
                one_by_one.xi = one_by_one.xi.wrapping_add(one_by_one.d_xi);
                one_by_one.k = one_by_one.k.wrapping_add(one_by_one.d_k);
            }
            at_once.skip(count);
            let state = |s: &SphereStep| (s.xi, s.k, s.g.value, s.g.first, s.q_row);
            assert_eq!(
                state(&at_once),
                state(&one_by_one),
                "case {case}, {count} pixels"
            );
        }
    }
}
