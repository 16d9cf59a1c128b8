//! Quadratic forms over the pixel grid, solved once per row.
//!
//! A primary ray's direction is linear in the pixel coordinates
//! `u = 2·col + 1 − W` and `v = H − 2·row − 1` (see `camera::Basis`):
//! `D = F + u·step_col + v·step_row`. So a product of two dot products with
//! `D` is a quadratic form in `(u, v)`, a *conic*: a sphere's discriminant
//! `B² − A·C` (the silhouette is where it is ≥ 0), or the shadow test of the
//! table point a pixel sees, scaled by `w²`. Per row it is a quadratic in
//! `u`, and where its `u²` coefficient is negative the pixels where it is
//! ≥ 0 form one span, solved once per row instead of tested per pixel.
//!
//! Everything here is exact integer arithmetic on `I32F32` bits (Q32, in
//! `i64`) and `I64F64` bits (Q64, in `i128`), checked: a form that does not
//! fit returns `None`, and the renderer then traces that frame per pixel.

use crate::arith::div::checked_ratio_q32;
use crate::arith::root::{root_q64, RootParts};
use crate::arith::wide::{
    bit_length_u128, bit_length_u64, checked_mul_i128_i32, checked_mul_i128_i64_q32,
    checked_mul_i128_u32, checked_mul_i64_i32, checked_mul_q32, mul_i64_wide, mul_i64_wide_short,
    mul_u32_wide, shr_u64,
};

/// A linear form `c + u·du + v·dv` over the pixel grid, Q32.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Lin {
    pub c: i64,
    pub u: i64,
    pub v: i64,
}

impl Lin {
    /// On row `v`: `(value at u = 0, change per unit of u)`, Q32.
    pub fn row(&self, v: i32) -> Option<(i64, i64)> {
        let base = checked_mul_i64_i32(self.v, v)?.checked_add(self.c)?;
        Some((base, self.u))
    }

    /// [`row`](Self::row)'s value at `u = 0` on row `v`: from `last`, if it
    /// holds the row above (`v + 2`), by one subtraction (the same integer,
    /// as the form is exact in `v`), else by the product; then `last` holds
    /// row `v`.
    pub fn row_after(&self, v: i32, last: &mut Option<(i32, i64)>) -> Option<i64> {
        let value = match *last {
            Some((above, value)) if above.checked_sub(2) == Some(v) => {
                value.checked_sub(self.v.checked_mul(2)?)?
            }
            _ => self.row(v)?.0,
        };
        *last = Some((v, value));
        Some(value)
    }

    /// The form times `k` (Q32), rounded toward −∞.
    pub fn scale(&self, k: i64) -> Option<Self> {
        // A zero part costs no product: a level camera's ray steps have
        // several (`table`'s: four of nine).
        let mul = |x: i64| {
            if x == 0 {
                Some(0)
            } else {
                checked_mul_q32(x, k)
            }
        };
        Some(Self {
            c: mul(self.c)?,
            u: mul(self.u)?,
            v: mul(self.v)?,
        })
    }

    /// `self + rhs`.
    pub fn add(&self, rhs: &Self) -> Option<Self> {
        Some(Self {
            c: self.c.checked_add(rhs.c)?,
            u: self.u.checked_add(rhs.u)?,
            v: self.v.checked_add(rhs.v)?,
        })
    }
}

/// `q(u, v) = uu·u² + uv·u·v + vv·v² + u_·u + v_·v + c`, Q64.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Conic {
    pub uu: i128,
    pub uv: i128,
    pub vv: i128,
    pub u: i128,
    pub v: i128,
    pub c: i128,
}

impl Conic {
    /// `a·b`, exact (Q32 · Q32 = Q64; every product of two `i64` fits).
    // Out of line: per frame only, and each inlined copy would keep its
    // own 96-byte temporaries on the stack.
    #[inline(never)]
    pub fn product(a: &Lin, b: &Lin) -> Option<Self> {
        let m = mul_i64_wide_short;
        Some(Self {
            uu: m(a.u, b.u),
            uv: m(a.u, b.v).checked_add(m(a.v, b.u))?,
            vv: m(a.v, b.v),
            u: m(a.c, b.u).checked_add(m(a.u, b.c))?,
            v: m(a.c, b.v).checked_add(m(a.v, b.c))?,
            c: m(a.c, b.c),
        })
    }

    /// `a·a`, exact: [`product`](Self::product) with each cross term one
    /// product doubled (six products instead of nine; 21 of a `table`
    /// frame's 24 forms are squares).
    // (Out of line, as `product`.)
    #[inline(never)]
    pub fn square(a: &Lin) -> Option<Self> {
        let m = mul_i64_wide_short;
        let twice = |x: i128| x.checked_add(x);
        Some(Self {
            uu: m(a.u, a.u),
            uv: twice(m(a.u, a.v))?,
            vv: m(a.v, a.v),
            u: twice(m(a.c, a.u))?,
            v: twice(m(a.c, a.v))?,
            c: m(a.c, a.c),
        })
    }

    /// `x·x + y·y + z·z` of three forms, exact: `D·D` of a direction, or
    /// `|q|²` of a vector, by components.
    pub fn sum_of_squares([x, y, z]: &[Lin; 3]) -> Option<Self> {
        let mut sum = Self::square(x)?;
        sum.add_assign(&Self::square(y)?)?;
        sum.add_assign(&Self::square(z)?)?;
        Some(sum)
    }

    /// Each part of the form, in place, with its part of `rhs` by `op`
    /// (`None`, and the form left part-way, where one fails).
    fn zip_assign(&mut self, rhs: &Self, op: impl Fn(i128, i128) -> Option<i128>) -> Option<()> {
        for (part, &other) in self.parts_mut().into_iter().zip(&rhs.parts()) {
            *part = op(*part, other)?;
        }
        Some(())
    }

    fn parts(&self) -> [i128; 6] {
        [self.uu, self.uv, self.vv, self.u, self.v, self.c]
    }

    fn parts_mut(&mut self) -> [&mut i128; 6] {
        let Self {
            uu,
            uv,
            vv,
            u,
            v,
            c,
        } = self;
        [uu, uv, vv, u, v, c]
    }

    /// `self += rhs` (`None` where a part overflows), in place: a returned
    /// form would be copied (a `memcpy` call on a M0).
    #[inline(never)]
    pub fn add_assign(&mut self, rhs: &Self) -> Option<()> {
        self.zip_assign(rhs, i128::checked_add)
    }

    /// `self −= rhs`, as [`add_assign`](Self::add_assign).
    #[inline(never)]
    pub fn sub_assign(&mut self, rhs: &Self) -> Option<()> {
        self.zip_assign(rhs, i128::checked_sub)
    }

    /// `self = self·k` (Q32, rounded toward −∞), as
    /// [`add_assign`](Self::add_assign).
    #[inline(never)]
    pub fn scale_assign(&mut self, k: i64) -> Option<()> {
        for part in self.parts_mut() {
            *part = checked_mul_i128_i64_q32(*part, k)?;
        }
        Some(())
    }

    /// The form times `k` (Q32), rounded toward −∞.
    // (Out of line, as `product`.)
    #[inline(never)]
    pub fn scale(&self, k: i64) -> Option<Self> {
        let mut scaled = *self;
        scaled.scale_assign(k)?;
        Some(scaled)
    }

    /// The form divided by `|uu|`, if `uu < 0`: then on every row
    /// `q/|uu| = ρ²(v) − (u − m(v))²`, one span `|u − m| ≤ ρ`.
    pub fn spans(&self) -> Option<Spans> {
        if self.uu >= 0 {
            return None;
        }
        let scale = self.uu.checked_neg()?;
        let twice = scale.checked_mul(2)?;
        Some(Spans {
            m_v: checked_ratio_q32(self.uv, twice)?,
            m_c: checked_ratio_q32(self.u, twice)?,
            g_vv: checked_ratio_q32(self.vv, scale)?,
            g_v: checked_ratio_q32(self.v, scale)?,
            g_c: checked_ratio_q32(self.c, scale)?,
            scale,
        })
    }
}

/// A conic with `uu < 0`, normalised: `q/|uu| = ρ²(v) − (u − m(v))²` with
/// `m(v) = m_v·v + m_c` and `ρ² = m² + g_vv·v² + g_v·v + g_c` (all Q32, in
/// units of `u`).
///
/// Each coefficient is the exact ratio rounded toward −∞, within one Q32
/// unit; with `|v| < 2¹³` that puts `m` within 2¹³ units (2⁻¹⁹ of a pixel)
/// and `ρ²` within about `2¹⁴·|m| + 2²⁷` units, far below the pixel: the
/// span ends are used to within a pixel only (the renderer tests the pixels
/// at a silhouette's ends itself).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Spans {
    m_v: i64,
    m_c: i64,
    g_vv: i64,
    g_v: i64,
    g_c: i64,
    /// `|uu|`, Q64: `q = |uu|·(ρ² − (u − m)²)`.
    pub scale: i128,
}

/// One row of a [`Spans`]: the conic is `|uu|·(ρ² − (u − m)²)`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct RowSpan {
    /// `m`, Q32.
    pub m: i64,
    /// `ρ`, Q32, rounded down.
    pub rho: i64,
    /// What [`RowSpan::inv`] needs of the root ([`root_q64`]'s parts).
    root: RootParts,
}

impl RowSpan {
    /// `2⁶²/ρ` (`2³⁰/ρ` in Q32) within `2⁻³⁰` relative and two units, for
    /// `ρ ≥ 2³¹` (a half; `None` below): from the root's own `1/(2·r0)`
    /// (within 1.2·10⁻⁶ of it, so within 1.8·10⁻⁵ of `1/(2·r1)`) by one
    /// Newton step for `1/r1`, which squares that to 3.3·10⁻¹⁰ (tested).
    /// The root left `ρ` normalised and its reciprocal's seed made, so
    /// neither is done again.
    pub fn inv(&self) -> Option<u64> {
        let RootParts {
            r1,
            inv_2r0: y0,
            exponent,
        } = self.root;
        // ρ ≥ 2³¹ exactly where exponent ≥ 2 (t ≥ 64), and is then
        // r1·2^exponent exactly: 2⁶²/ρ = (2⁶⁰/r1)·2^(2 − exponent).
        if exponent < 2 {
            return None;
        }
        // y1 = y0·(2 − m·y0) for m = 2·r1 in Q30 (in [1, 2]) and y0 = 1/m
        // in Q31: m·y0 is Q61, within 2⁴⁶ of 2⁶¹.
        let error = (1i64 << 61) - mul_u32_wide(r1 << 1, y0) as i64;
        let small = error >> 20; // under 2²⁶ in size
        let magnitude = mul_u32_wide(small.unsigned_abs() as u32, y0) as i64;
        let step = if small < 0 { -magnitude } else { magnitude };
        let y1 = (y0 as i64 + (step >> 41)) as u64; // 2⁶⁰/r1, about 2³¹ at most
        Some(shr_u64(y1, (exponent - 2) as u32)) // a shift of 0 to 32
    }

    /// The columns whose `u = 2·col + 1 − width` lies in `[m − ρ − 2·pad,
    /// m + ρ + 2·pad]`, clipped to the row: `pad` pixels of margin each side
    /// (`pad` from 0 to 2²⁰).
    pub fn cols(&self, width: u32, pad: i64) -> (u32, u32) {
        let margin = pad.clamp(0, 1 << 20) << 33;
        let clip = |col: i64| col.clamp(0, width as i64) as u32;
        // Where m and ρ are under 2⁶¹ in size (every row a draw reaches:
        // its `u` is under 2⁴⁶), no sum below can wrap, and the saturating
        // ones (several 64-bit steps each on a M0) are not needed.
        const SMALL: u64 = 1 << 61;
        if self.m.unsigned_abs() < SMALL && self.rho.unsigned_abs() < SMALL {
            let offset = ((width as i64) - 1) << 32;
            let (lo, hi) = (self.m - self.rho - margin, self.m + self.rho + margin);
            return (
                clip(-(-(lo + offset) >> 33)),
                clip(((hi + offset) >> 33) + 1),
            );
        }
        let lo = self.m.saturating_sub(self.rho).saturating_sub(margin);
        let hi = self.m.saturating_add(self.rho).saturating_add(margin);
        (
            clip(first_col_at(lo, width)),
            clip(last_col_at(hi, width) + 1),
        )
    }
}

/// A form or value outside what the fast path computes in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Overflow;

impl Spans {
    /// The rows' spans from row `v0` on, stepped row by row.
    pub fn rows(&self, v0: i32, height: u32) -> Result<SpanRows, Overflow> {
        self.try_rows(v0, height).ok_or(Overflow)
    }

    fn try_rows(&self, v0: i32, height: u32) -> Option<SpanRows> {
        // Q32 to Q64 (exact: under 2⁹⁵ in size), and the products of two
        // Q32 values (exact in an i128) and of a Q64 one by a row
        // coordinate, built from 32-bit products (Rust's checked i128
        // products are chains of library calls on a Cortex-M0). The row
        // factors (v², 4 − 4v, with
        // |v| ≤ 4097 for frames up to 4096 rows) fit an i32; the products
        // are `checked_mul`'s.
        let q64 = |x: i64| (x as i128) << 32;
        let by_v = |x: i128, v: i64| checked_mul_i128_i32(x, i32::try_from(v).ok()?);
        // ρ²(v) = m(v)² + g(v) = p2·v² + p1·v + p0, exactly, in Q64.
        let p2 = mul_i64_wide(self.m_v, self.m_v).checked_add(q64(self.g_vv))?;
        let p1 = by_v(mul_i64_wide(self.m_v, self.m_c), 2)?.checked_add(q64(self.g_v))?;
        let p0 = mul_i64_wide(self.m_c, self.m_c).checked_add(q64(self.g_c))?;
        let v = v0 as i64;
        let m = mul_i64_wide(self.m_v, v).checked_add(self.m_c as i128)?;
        let rho_sq = by_v(p2, v * v)?
            .checked_add(by_v(p1, v)?)?
            .checked_add(p0)?;
        // Rows step v by −2: ρ²(v − 2) − ρ²(v) = p2·(4 − 4v) − 2·p1, whose
        // own difference is 8·p2. Integer additions: no drift.
        let first = by_v(p2, 4 - 4 * v)?.checked_sub(by_v(p1, 2)?)?;
        // On every row a draw steps to, |v| ≤ height + 1 < 2^reach (the
        // step past the last row included). With these bit lengths (not
        // products: this is per draw) |p2·v²| < 2¹¹⁹, |p1·v| < 2¹²¹ and
        // |p0| < 2¹²², so |ρ²| < 2¹²³; the first difference
        // p2·(4 − 4v) − 2·p1 is under 2¹²³ and the second, 8·p2, under
        // 2¹¹⁹. The row steps' additions then cannot wrap, and need no
        // check (next_stepped).
        let bits = |x: i128| bit_length_u128(x.unsigned_abs());
        let reach = bit_length_u64(height as u64 + 3);
        let (p2_bits, p1_bits) = (bits(p2), bits(p1));
        if p2_bits + 2 * reach + 3 > 122
            || p1_bits + reach + 1 > 122
            || bits(p0) > 122
            || v0.unsigned_abs() > height
        {
            return None;
        }
        Some(SpanRows {
            m: i64::try_from(m).ok()?,
            // −2·m_v as a shift and a negation (exact in an i128).
            d_m: i64::try_from(-((self.m_v as i128) << 1)).ok()?,
            rho_sq,
            first,
            second: by_v(p2, 8)?,
            done: false,
            quiet: 0,
            pending: 0,
        })
    }
}

/// The spans of a [`Spans`], row after row (each step is the next row
/// down: `v − 2`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct SpanRows {
    /// `m`, Q32.
    m: i64,
    d_m: i64,
    /// `ρ²`, Q64, with its first and second differences.
    rho_sq: i128,
    first: i128,
    second: i128,
    /// No span on this row or any below.
    done: bool,
    /// Rows from this one on that are sure to have no span
    /// ([`SpanRows::quiet_rows`]): [`SpanRows::next`] passes over them
    /// without stepping.
    quiet: u32,
    /// Rows passed over and not yet stepped ([`SpanRows::catch_up`] makes
    /// them up when a row is next evaluated).
    pending: u32,
}

impl SpanRows {
    /// This row's span (`Ok(None)` if the conic is negative on the whole
    /// row), then a step to the next row.
    ///
    /// The rows without a span (done, or sure to be quiet) are taken
    /// inline, the rest out of line: most rows miss most conics, and so
    /// pay no call.
    #[inline(always)]
    pub fn next(&mut self) -> Result<Option<RowSpan>, Overflow> {
        if self.done {
            return Ok(None);
        }
        if self.quiet > 0 {
            self.quiet -= 1;
            self.pending += 1;
            return Ok(None);
        }
        self.next_stepped()
    }

    /// [`next`](Self::next) on a row that is stepped.
    #[inline(never)]
    fn next_stepped(&mut self) -> Result<Option<RowSpan>, Overflow> {
        self.catch_up().ok_or(Overflow)?;
        let (m, rho_sq) = (self.m, self.rho_sq);
        if rho_sq < 0 && self.first < 0 && self.second <= 0 {
            // Negative, falling, and its fall not slowing: ρ² stays negative
            // on every row below (past the bottom of the silhouette).
            self.done = true;
            return Ok(None);
        }
        self.m = self.m.checked_add(self.d_m).ok_or(Overflow)?;
        // Both stay under 2¹²³ in size on the draw's rows, and the second
        // difference under 2¹¹⁹ (`Spans::rows` checked): the sums are exact
        // without a check.
        self.rho_sq = self.rho_sq.wrapping_add(self.first);
        self.first = self.first.wrapping_add(self.second);
        if rho_sq < 0 {
            self.quiet = self.quiet_rows();
            return Ok(None);
        }
        let root = root_q64(rho_sq as u128).ok_or(Overflow)?;
        Ok(Some(RowSpan {
            m,
            rho: root.value,
            root: root.parts,
        }))
    }
}

impl SpanRows {
    /// How many rows from the current one on are sure to have `ρ² < 0`
    /// (at most 2¹⁶; 0 where none is sure).
    ///
    /// After `k` rows `ρ²(k) = ρ² + k·f + k(k − 1)/2·s`, with `f` the first
    /// difference and `s` the constant second one. Where `s ≤ 0` that is at
    /// most `ρ² + k·f`, so from a negative `ρ²` with `f > 0` every row with
    /// `k ≤ ⌊(−ρ² − 1)/f⌋` is negative: integers, no rounding. (Above a
    /// silhouette `ρ²` rises towards its top row: a few such bounds, each
    /// from where the last one ended, pass over the rows between, instead
    /// of three checked `i128` additions a row.)
    ///
    /// Any lower bound of that quotient is as sure, and the rows past it
    /// are stepped as before: the bound is `⌊gap'/(slope' + 1)⌋`, both cut
    /// to the slope's top 16 bits (exact where it has no more), one `u32`
    /// division. It is within `2⁻¹⁵·q + 2` of the quotient `q` (tested),
    /// and needs no `u128` division.
    fn quiet_rows(&self) -> u32 {
        const MOST: u32 = 1 << 16;
        if self.rho_sq >= 0 || self.first <= 0 || self.second > 0 {
            return 0;
        }
        let (gap, slope) = ((-(self.rho_sq + 1)) as u128, self.first as u128);
        let (gap_bits, slope_bits) = (bit_length_u128(gap), bit_length_u128(slope));
        // A quotient of 2¹⁶ or more needs no division.
        if gap_bits > slope_bits + 16 {
            return MOST;
        }
        // gap < 2^(slope_bits + 16), so the cut gap is under 2³², and the
        // cut slope (at least 2¹⁵ where bits are cut, so that its rounding
        // up costs under 2⁻¹⁵ of the quotient) at most 2¹⁶: the rounded-up
        // divisor and the cut dividend make the quotient no larger. With
        // nothing cut, both are exact.
        let cut = slope_bits.saturating_sub(16);
        let slope_top = (slope >> cut) as u32 + u32::from(cut > 0);
        let gap_top = (gap >> cut) as u32;
        (gap_top / slope_top + 1).min(MOST)
    }

    /// Steps over the `pending` rows at once: after `k` rows `m + k·d_m`,
    /// `ρ² + k·f + k(k − 1)/2·s` and `f + k·s`, the integers that the
    /// row-by-row additions reach (`None` where one leaves its type).
    fn catch_up(&mut self) -> Option<()> {
        let k = core::mem::take(&mut self.pending);
        if k == 0 {
            return Some(());
        }
        // k ≤ 2¹⁶ + 1, so k(k − 1)/2 fits a u32.
        let pairs = ((k as u64 * (k as u64 - 1)) / 2) as u32;
        self.m = self
            .m
            .checked_add(checked_mul_i64_i32(self.d_m, i32::try_from(k).ok()?)?)?;
        self.rho_sq = self
            .rho_sq
            .checked_add(checked_mul_i128_u32(self.first, k)?)?
            .checked_add(checked_mul_i128_u32(self.second, pairs)?)?;
        self.first = self
            .first
            .checked_add(checked_mul_i128_u32(self.second, k)?)?;
        Some(())
    }
}

/// The first column whose pixel coordinate `u = 2·col + 1 − width` is at
/// least `u` (Q32), not clipped to the row: `⌈(u + W − 1)/2⌉`. Saturating:
/// a `u` beyond ±2⁶² is far outside any row either way.
pub(crate) fn first_col_at(u: i64, width: u32) -> i64 {
    let shifted = u.saturating_add(((width as i64) - 1) << 32);
    -(shifted.saturating_neg() >> 33)
}

/// The last column whose pixel coordinate is at most `u` (Q32), not
/// clipped: `⌊(u + W − 1)/2⌋`.
pub(crate) fn last_col_at(u: i64, width: u32) -> i64 {
    u.saturating_add(((width as i64) - 1) << 32) >> 33
}

#[cfg(test)]
mod tests {
    use super::{Conic, Lin, RowSpan, SpanRows, Spans};
    use crate::arith::root::{root_q64, RootParts};
    use crate::xorshift::xorshift64;

    #[test]
    fn square_is_the_product_with_itself() {
        let mut random = xorshift64(0x3C6E_F372_FE94_F82B);
        let edges = [0, 1, -1, i64::MAX, i64::MIN, i64::MIN + 1];
        for case in 0..20_000u32 {
            let mut part = || match random() % 5 {
                0 => edges[(random() % 6) as usize],
                _ => (random() as i64) >> (random() % 64),
            };
            let a = Lin {
                c: part(),
                u: part(),
                v: part(),
            };
            assert_eq!(Conic::square(&a), Conic::product(&a, &a), "{case}: {a:?}");
        }
    }

    #[test]
    fn cols_are_the_exact_ones_clipped() {
        // Against i128 arithmetic: m and ρ of every size, around the 2⁶¹
        // where the wrapping sums give way to saturating ones and at the
        // ends of i64, on rows near them and far.
        let mut random = xorshift64(0x5851_F42D_4C95_7F2D);
        let edges = [0, 1, (1 << 61) - 1, 1 << 61, i64::MAX - 1, i64::MAX];
        for case in 0..200_000u32 {
            let value = |random: &mut dyn FnMut() -> u64| match random() % 4 {
                0 => edges[(random() % 6) as usize],
                1 => (random() >> (random() % 64)) as i64,
                _ => (random() % (1 << 48)) as i64,
            };
            let m = value(&mut random) * if case % 2 == 0 { 1 } else { -1 };
            let rho = value(&mut random);
            let span = RowSpan {
                m,
                rho,
                root: RootParts::default(),
            };
            let (width, pad) = (1 + (random() % 4096) as u32, (case % 3) as i64);
            let margin = (2 * pad as i128) << 32;
            let offset = (width as i128 - 1) << 32;
            let (lo, hi) = (
                m as i128 - rho as i128 - margin,
                m as i128 + rho as i128 + margin,
            );
            let clip = |col: i128| col.clamp(0, width as i128) as u32;
            let first = clip(-(-(lo + offset) >> 33));
            let end = clip(((hi + offset) >> 33) + 1);
            assert_eq!(
                span.cols(width, pad),
                (first, end),
                "{span:?} {width} {pad}"
            );
        }
    }

    /// Rows passed over as quiet and caught up give what stepping every
    /// row gives, row after row: ρ² from parabolas whose top is above,
    /// on or below the rows, far away or near.
    #[test]
    fn quiet_rows_are_the_rows_stepped_one_by_one() {
        let mut random = xorshift64(0x9E37_79B9_7F4A_7C15);
        let (mut quiet, mut spans) = (0, 0);
        for case in 0..3_000 {
            // ρ²(n) = top − a·(n − n0)² in Q64, for n the row index.
            let a = ((random() >> (random() % 40)) as i128 + 1) << (random() % 40);
            let n0 = (random() % 600) as i128 - 100;
            let top = ((random() % (1 << 40)) as i128 - (1 << 38)) << 24;
            let rho_sq = top - a * n0 * n0;
            let first = -a * (1 - 2 * n0); // ρ²(1) − ρ²(0)
            let second = -2 * a;
            let start = SpanRows {
                m: (random() >> 20) as i64,
                d_m: (random() >> 40) as i64 - (1 << 23),
                rho_sq,
                first,
                second,
                done: false,
                quiet: 0,
                pending: 0,
            };
            let (mut lazy, mut eager) = (start, start);
            for row in 0..500 {
                eager.quiet = 0;
                let (got, expected) = (lazy.next(), eager.next());
                assert_eq!(got, expected, "case {case}, row {row}");
                quiet += u32::from(lazy.pending > 0);
                spans += u32::from(matches!(expected, Ok(Some(_))));
            }
        }
        assert!(
            quiet > 100_000 && spans > 50_000,
            "{quiet} quiet rows, {spans} spans"
        );
    }

    /// The quiet rows are at most the exact bound `⌊(−ρ² − 1)/f⌋ + 1` (so
    /// each is sure), and within `2⁻¹⁵·q + 2` of it below 2¹⁶.
    #[test]
    fn quiet_rows_is_a_close_lower_bound() {
        let mut random = xorshift64(0x1234_5678_9ABC_DEF1);
        let mut close = 0;
        for _ in 0..200_000 {
            let slope = ((random() as u128) << 64 | random() as u128) >> (random() % 127 + 1);
            let gap = ((random() as u128) << 64 | random() as u128) >> (random() % 128);
            let (Ok(rho_sq), Ok(first)) = (i128::try_from(gap), i128::try_from(slope)) else {
                continue;
            };
            if first == 0 {
                continue;
            }
            let rows = SpanRows {
                m: 0,
                d_m: 0,
                rho_sq: -rho_sq - 1,
                first,
                second: -((random() % 4) as i128),
                done: false,
                quiet: 0,
                pending: 0,
            };
            let exact = (gap / slope + 1).min(1 << 16) as u32;
            let got = rows.quiet_rows();
            assert!(got <= exact, "{gap} / {slope}: {got} > {exact}");
            let slack = (gap / slope) as f64 / 32768.0 + 2.0;
            if exact < 1 << 16 {
                assert!(
                    (exact - got) as f64 <= slack,
                    "{gap} / {slope}: {got} for {exact}"
                );
                close += 1;
            }
        }
        assert!(close > 10_000, "{close}");
    }

    /// Rows whose `ρ²` could pass 2¹²³ somewhere on the frame are refused
    /// up front (the row steps add without a check), the rest taken.
    #[test]
    fn rows_too_large_for_unchecked_steps_are_refused() {
        let spans = |m_v: i64, m_c: i64| Spans {
            m_v,
            m_c,
            g_vv: 0,
            g_v: 0,
            g_c: 0,
            scale: 1,
        };
        // m_v² is p2: 2¹¹⁰ times v² (2¹⁶ at 240 rows) passes 2¹¹⁹.
        assert!(spans(1 << 55, 0).rows(239, 240).is_err());
        assert!(spans(1 << 40, 0).rows(239, 240).is_ok());
        // m_c² is p0: 2¹²⁴ is refused, 2¹²⁰ taken.
        assert!(spans(0, 1 << 62).rows(239, 240).is_err());
        assert!(spans(0, 1 << 60).rows(239, 240).is_ok());
        assert!(
            spans(1, 1).rows(241, 240).is_err(),
            "a row outside the frame"
        );
    }

    #[test]
    fn inv_is_within_its_bound() {
        let mut worst: f64 = 0.0;
        let mut x: u128 = 1;
        let mut random = xorshift64(0x9E37_79B9_7F4A_7C15);
        while x < 1 << 126 {
            for _ in 0..64 {
                let value = x + (random() as u128 % x.max(1));
                let root = root_q64(value).unwrap();
                let span = RowSpan {
                    m: 0,
                    rho: root.value,
                    root: root.parts,
                };
                let root = root.value;
                let root = root as f64;
                // 2⁶²/ρ within 2⁻³⁰ relative and two units, from 2³¹ on.
                if root >= (1u64 << 31) as f64 {
                    let expected = (1u128 << 62) as f64 / root;
                    let inv = span.inv().unwrap() as f64;
                    let error = (inv - expected).abs();
                    assert!(
                        error <= expected / (1u64 << 30) as f64 + 2.0,
                        "{value}: {inv} vs {expected}"
                    );
                    worst = worst.max(error / expected);
                } else {
                    assert_eq!(span.inv(), None);
                }
            }
            x <<= 1;
        }
        // The reciprocal comes near its bound (3.3·10⁻¹⁰ from the tables,
        // against 9.3·10⁻¹⁰): a weaker step would show.
        assert!(worst > 1e-10, "worst {worst}");
    }
}
