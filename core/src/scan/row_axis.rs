//! A table axis level with the rows, walked down them: its cell and whether
//! the table holds it, from the signs of forms linear in `v`.
//!
//! Without roll, an axis whose direction has no `u` part (`D_u = 0`: the
//! axis along the view, for a level camera) has one coordinate per row,
//! `x(v) = eye + offset·D(v)/w(v)`, with `D` and `w` linear in `v`. With
//! `s = sign(offset)`, `N = |offset|·D` and `W = s·w` (positive on the
//! table's rows, where `t = offset/w > 0`), `x − eye = N/W`, so
//!
//! - `x` is in cell `Z` (`Z ≤ x < Z + 1`) iff `0 ≤ E_Z < W` (in `x` units),
//!   with `E_Z = N − (Z − eye)·W`;
//! - the table holds it (`|x| ≤ half`) iff `N + (half + eye)·W ≥ 0` and
//!   `(half − eye)·W − N ≥ 0`.
//!
//! Each is linear in `v`, so a row down (`v − 2`) is one subtraction each,
//! and a cell crossed is one more (`E_{Z+1} = E_Z − W`); and the rows where
//! the table holds `x` are one range, where both of the last two are at
//! least 0, found once a frame (a division each). These are exact integers
//! (Q64 of the rounded per-frame forms): no division a row and no
//! rounding, where the row's depth `t = offset/w` would take a
//! reciprocal and two products, and round `x` twice.

use crate::arith::div::checked_div_u128_to_u64;
use crate::arith::wide::{checked_mul_i128_u32, mul_i64_wide};
use crate::scan::conic::Lin;

/// A form in `v` alone, Q64: its value at `v = 0` and its change a row
/// down (from `v` to `v − 2`, so minus twice its slope; even).
type Form = (i128, i128);

/// The largest size [`CellForm::new`] lets a form reach on the frame's
/// rows: the walk's sums, `E_Z` with `|Z − eye| < 2¹¹` (Q32: 2⁴³) times
/// `W` (under 2⁶⁰), and their steps then stay far inside `i128`.
const REACH: u128 = 1 << 100;

/// One axis's forms, per frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CellForm {
    /// `N = |offset|·D`, Q64.
    n: Form,
    /// `W = s·w`, Q32.
    w: (i64, i64),
    /// The rows `v` in `[first, last]` where `N + (half + eye)·W` and
    /// `(half − eye)·W − N` are both at least 0 (the table holds `x`),
    /// clamped to ±2²⁰: found once a frame, as each is linear in `v`, so
    /// neither is stepped per row.
    inside: (i32, i32),
    /// The eye's coordinate, Q32.
    eye: i64,
}

/// A [`CellForm`] on row `v`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CellRow {
    v: i32,
    /// The cell the walk is at (where it holds, the cell of `x`).
    cell: i64,
    /// `E` of that cell on this row, and its change a row down.
    e: Form,
    /// `W` on this row.
    w: i64,
    /// Whether the table holds `x` on this row ([`CellForm`]'s `inside`).
    inside: bool,
}

/// `form` at `v`, or `None` past `i128`: `c − v·down/2`. (This and
/// [`wide`] are out of line: a few calls per draw, and inlined at each
/// they would take kilobytes of flash.)
#[inline(never)]
fn at((c, down): Form, v: i32) -> Option<i128> {
    let product = checked_mul_i128_u32(down >> 1, v.unsigned_abs())?;
    c.checked_add(if v < 0 {
        product
    } else {
        product.checked_neg()?
    })
}

/// `a·b`, exactly ([`mul_i64_wide`]).
#[inline(never)]
fn wide(a: i64, b: i64) -> i128 {
    mul_i64_wide(a, b)
}

/// The rows `v` (within ±2²⁰) where `form` is at least 0, `[first, last]`
/// (empty if `first > last`): as `form(v) = c − h·v` (`h` half its change
/// a row down), `v ≤ ⌊c/h⌋` for `h > 0` and `v ≥ −⌊c/|h|⌋` for `h < 0`.
/// `None` if a quotient does not come. (Also the level table's rows:
/// [`LevelRows`](crate::scan::table_row::LevelRows).)
pub(crate) fn rows_at_least_zero((c, down): Form) -> Option<(i32, i32)> {
    const FAR: i64 = 1 << 20;
    let h = down >> 1;
    if h == 0 {
        return Some(if c >= 0 {
            (-FAR as i32, FAR as i32)
        } else {
            (1, 0)
        });
    }
    // ⌊c/|h|⌋, clamped to ±FAR (a quotient past 2⁶⁴ is past it).
    let magnitude = h.unsigned_abs();
    let floor = if c >= 0 {
        checked_div_u128_to_u64(c as u128, magnitude).map_or(FAR, |q| q.min(FAR as u64) as i64)
    } else {
        let up = c.unsigned_abs().checked_add(magnitude - 1)?;
        -checked_div_u128_to_u64(up, magnitude).map_or(FAR, |q| q.min(FAR as u64) as i64)
    };
    let floor = floor.clamp(-FAR, FAR) as i32;
    Some(if h > 0 {
        (-FAR as i32, floor)
    } else {
        (-floor, FAR as i32)
    })
}

/// The form `c + v·per_v` (Q64) as a [`Form`].
fn form(c: i128, per_v: i128) -> Option<Form> {
    Some((c, times_minus_two(per_v)?))
}

/// `x·(−2)`, or `None` where it overflows: `checked_mul(−2)`'s answer for
/// every `x` (−x fails only at `MIN`, whose product overflows too), as a
/// negation and an addition, where the product is library calls on a
/// M0.
fn times_minus_two(x: i128) -> Option<i128> {
    let negated = x.checked_neg()?;
    negated.checked_add(negated)
}

impl CellForm {
    /// For the table's `w` and an axis direction `dir`, both without a `u`
    /// part, the table's `offset` (nonzero), the eye's coordinate and the
    /// table's half extent (Q32, each under 2⁴³ in size, as a validated
    /// scene's are), on a frame `height` rows high; `None` where a form
    /// could reach [`REACH`] on its rows (the frame then takes the exact
    /// path).
    pub fn new(w: &Lin, dir: &Lin, offset: i64, eye: i64, half: i64, height: u32) -> Option<Self> {
        if w.u != 0 || dir.u != 0 || offset == 0 || eye.unsigned_abs() >= 1 << 43 {
            return None;
        }
        let size = offset.unsigned_abs() as i64;
        let sign = offset.signum();
        let n = (wide(size, dir.c), wide(size, dir.v));
        // (Times the sign as a negation: the product is library calls on a
        // M0.)
        let signed = |x: i64| if sign < 0 { x.checked_neg() } else { Some(x) };
        let w = (signed(w.c)?, signed(w.v)?);
        let scaled = |k: i64| (wide(k, w.0), wide(k, w.1));
        let (up, down) = (
            scaled(half.checked_add(eye)?),
            scaled(half.checked_sub(eye)?),
        );
        let low = form(n.0.checked_add(up.0)?, n.1.checked_add(up.1)?)?;
        let high = form(down.0.checked_sub(n.0)?, down.1.checked_sub(n.1)?)?;
        let (above, below) = (rows_at_least_zero(low)?, rows_at_least_zero(high)?);
        let cell = Self {
            n: form(n.0, n.1)?,
            w: (w.0, w.1.checked_neg()?.checked_mul(2)?),
            inside: (above.0.max(below.0), above.1.min(below.1)),
            eye,
        };
        // Linear in v: a form under REACH at both ends is under it on every
        // row between.
        let wide_w = (w.0 as i128, cell.w.1 as i128);
        for end in [-(height as i32), height as i32] {
            for form in [cell.n, low, high] {
                if at(form, end)?.unsigned_abs() >= REACH {
                    return None;
                }
            }
            if at(wide_w, end)?.unsigned_abs() >= 1 << 60 {
                return None;
            }
        }
        Some(cell)
    }

    /// Steps `row` to row `v`'s cell walk (`|v|` at most the frame's
    /// height, and the table on the row, so that `W > 0`): from the row
    /// above (`v + 2`) by additions, else by products, starting from the
    /// last cell (or 0). The cell moves only where the table holds `x`;
    /// then `x` is in [`CellRow::cell`]. `None` (and `row` emptied) if a
    /// value leaves its type.
    pub fn step(&self, v: i32, row: &mut Option<CellRow>) -> Option<()> {
        let stepped = match row {
            Some(last) if last.v.wrapping_sub(2) == v => {
                // Every value is under 2¹⁰⁵ in size (REACH, and E_Z with
                // |Z − eye| < 2⁴⁴): no sum wraps.
                last.v = v;
                last.e.0 = last.e.0.wrapping_add(last.e.1);
                last.w = last.w.wrapping_add(self.w.1);
                last.inside = self.inside_on(v);
                last
            }
            _ => {
                let cell = row.map_or(0, |last| last.cell);
                *row = self.evaluate(v, cell);
                row.as_mut()?
            }
        };
        if stepped.w <= 0 {
            *row = None;
            return None;
        }
        if stepped.inside() {
            // E_{Z+1} = E_Z − 2³²·W, on every row. x is within the half
            // extent (at most 1024), so each loop ends within 2049 cells of
            // the last inside row's cell.
            let (span, down) = ((stepped.w as i128) << 32, (self.w.1 as i128) << 32);
            while stepped.e.0 < 0 {
                stepped.cell -= 1;
                stepped.e = (stepped.e.0 + span, stepped.e.1 + down);
            }
            while stepped.e.0 >= span {
                stepped.cell += 1;
                stepped.e = (stepped.e.0 - span, stepped.e.1 - down);
            }
        }
        Some(())
    }

    /// The walk on row `v` at cell `cell`, by products (a draw's first row
    /// of the table, or one after a row traced per pixel).
    #[cold]
    #[inline(never)]
    fn evaluate(&self, v: i32, cell: i64) -> Option<CellRow> {
        let w = i64::try_from(at((self.w.0 as i128, self.w.1 as i128), v)?).ok()?;
        // E_Z = N − (Z − eye)·W.
        let offset = cell.checked_mul(1 << 32)?.checked_sub(self.eye)?;
        Some(CellRow {
            v,
            cell,
            e: (
                at(self.n, v)?.checked_sub(wide(offset, w))?,
                self.n.1.checked_sub(wide(offset, self.w.1))?,
            ),
            w,
            inside: self.inside_on(v),
        })
    }

    /// Whether the table holds `x` on row `v`.
    fn inside_on(&self, v: i32) -> bool {
        self.inside.0 <= v && v <= self.inside.1
    }
}

impl CellRow {
    /// Whether the table holds the row's coordinate: `|x| ≤ half`.
    pub fn inside(&self) -> bool {
        self.inside
    }

    /// `⌊x⌋ & 1` where [`inside`](Self::inside).
    pub fn parity(&self) -> u32 {
        (self.cell & 1) as u32
    }
}

#[cfg(test)]
mod tests {
    use super::{rows_at_least_zero, times_minus_two, CellForm};
    use crate::scan::conic::Lin;
    use crate::xorshift::xorshift64;

    #[test]
    fn rows_at_least_zero_are_the_rows_where_the_form_is() {
        let mut random = xorshift64(0x0DDB_A11C_AFE5_F00D);
        for case in 0..3_000 {
            // Slopes of all sizes and both signs (and none), crossings
            // near the rows tested and far from them; exact multiples too.
            let per_v = match case % 7 {
                0 => 0,
                _ => ((random() as i64) >> (random() % 63)) as i128,
            };
            let cross = (random() % 1_000) as i128 - 500;
            let c = match case % 3 {
                0 => -per_v * cross,
                _ => -per_v * cross + ((random() as i64) >> (random() % 63)) as i128,
            };
            let form = (c, -2 * per_v);
            let (first, last) = rows_at_least_zero(form).expect("fits");
            for v in -600..=600 {
                let at_least_zero = c + per_v * v as i128 >= 0;
                assert_eq!(first <= v && v <= last, at_least_zero, "{form:?} at {v}");
            }
        }
    }

    #[test]
    fn times_minus_two_is_the_checked_product() {
        let edges = [
            0,
            1,
            -1,
            i128::MAX,
            i128::MIN,
            i128::MIN + 1,
            1 << 126,
            (1 << 126) - 1,
            (1 << 126) + 1,
            -(1 << 126),
            -(1 << 126) + 1,
            -(1 << 126) - 1,
        ];
        for x in edges {
            assert_eq!(times_minus_two(x), x.checked_mul(-2), "{x}");
        }
        let mut random = xorshift64(0x0DDB_A11C_AFE5_1DE5);
        for _ in 0..100_000 {
            let x = (((random() as i128) << 64) | random() as i128) >> (random() % 128);
            assert_eq!(times_minus_two(x), x.checked_mul(-2), "{x}");
        }
    }

    /// The walk's cell and inside-ness against the exact rational
    /// `x = eye + offset·D/w` (an `i128` division), row after row down a
    /// frame, with gaps (rows without the table, or traced) after which
    /// the walk takes products.
    #[test]
    fn cells_are_those_of_the_exact_coordinate() {
        let mut random = xorshift64(0x2545_F491_4F6C_DD1D);
        let mut signed = |bits: u32| (random() >> (64 - bits)) as i64 - (1 << (bits - 1));
        let (mut inside_rows, mut crossings, mut outside_rows) = (0, 0, 0);
        for case in 0..400 {
            let height = 240;
            // Q32: an offset up to ±16, directions up to ±2 and 2⁻⁶ per
            // row, the eye within ±4, half extents 0.5 to 12.
            let offset = signed(37) | 1;
            let dir = Lin {
                c: signed(34),
                u: 0,
                v: signed(27),
            };
            // w of the offset's sign on every row: |w.c| > 240·|w.v|.
            let w_v = signed(22);
            let w_c = (w_v.abs() * 241 + signed(33).abs() + (1 << 20)) * offset.signum();
            let w = Lin {
                c: w_c,
                u: 0,
                v: w_v,
            };
            let eye = signed(35);
            let half = (1 << 31) + signed(36).abs() % (23 << 31);
            let form = CellForm::new(&w, &dir, offset, eye, half, height)
                .unwrap_or_else(|| panic!("case {case}: the form should fit"));
            let (mut last, mut previous) = (None, None);
            for row in 0..height {
                let v = height as i32 - 2 * row as i32 - 1;
                if (row + case) % 37 == 5 {
                    last = None; // a gap: the next row takes products
                    continue;
                }
                form.step(v, &mut last).expect("a row of the table");
                let got = last.expect("a row of the table");
                let (d, w_now) = (
                    (dir.c + dir.v * v as i64) as i128,
                    (w.c + w.v * v as i64) as i128,
                );
                // x·|w| in Q64, with x = eye + offset·D/w exactly.
                let x_w = (eye as i128 * w_now + offset as i128 * d) * w_now.signum();
                let bound = half as i128 * w_now.abs();
                let inside = -bound <= x_w && x_w <= bound;
                assert_eq!(got.inside(), inside, "case {case}, row {row}");
                if !inside {
                    outside_rows += 1;
                    continue;
                }
                inside_rows += 1;
                let cell = x_w.div_euclid(w_now.abs() << 32) as i64;
                assert_eq!(
                    (got.cell, got.parity()),
                    (cell, (cell & 1) as u32),
                    "case {case}, row {row}"
                );
                crossings += u32::from(previous.is_some_and(|c| c != cell));
                previous = Some(cell);
            }
        }
        // The cases cross many cells, and leave the table on many rows.
        assert!(
            inside_rows > 15_000 && outside_rows > 5_000 && crossings > 2_000,
            "{inside_rows} rows inside, {outside_rows} outside, {crossings} crossings"
        );
    }

    /// On the edges exactly: `x = v` (in table units) on rows `v = ±1, ±3,
    /// …`, with the half extent 5, is on the table from −5 to 5 inclusive,
    /// and each integer `x` is its own cell.
    #[test]
    fn edges_and_integers_are_exact() {
        let one = 1 << 32;
        let w = Lin { c: one, u: 0, v: 0 };
        let dir = Lin { c: 0, u: 0, v: one };
        let form = CellForm::new(&w, &dir, one, 0, 5 * one, 20).unwrap();
        let mut row = None;
        for v in (-19..=19).rev().step_by(2) {
            form.step(v, &mut row).unwrap();
            let got = row.unwrap();
            assert_eq!(got.inside(), (-5..=5).contains(&v), "v = {v}");
            if got.inside() {
                assert_eq!(got.cell, v as i64, "v = {v}");
            }
        }
    }
}
