//! The table on one row: the region it covers and its checker cells.
//!
//! Per frame the table is a set of forms over the pixel grid
//! ([`TableForms`]); per row, [`TableRow::update`] takes the row's
//! region and each axis there, and the row walk asks [`TableRow::at`]
//! which cell a column is in and how far that lasts. Without roll (a level
//! camera) each axis is linear along the row and walked by
//! [`AxisRun`](crate::scan::lines), or, where it does not vary along the row, is
//! one cell walked down the rows ([`row_axis`](crate::scan::row_axis)); with
//! roll, by the Möbius [`Axis`].

use crate::arith::div::checked_ratio_q32;
use crate::arith::wide::{checked_mul_i64_i32, checked_mul_q32};
use crate::scan::checker::{Axis, AxisMap};
use crate::scan::conic::{first_col_at, last_col_at, Lin};
use crate::scan::lines::{AxisRun, LinesRow};
use crate::scan::row_axis::{rows_at_least_zero, CellForm, CellRow};
use embedded_graphics_core::pixelcolor::Rgb888;

/// One table axis without roll, where its coordinate varies along the
/// rows: on row `v` it crosses `x = X` at `u* = X·S(v) − O(v)` (Q32 of
/// `u`, walked by [`AxisRun::set_lines`]), with `S = 2⁶⁴·w/(offset·D_u)` and
/// `O = e·S + 2³²·D_row/D_u` in Q32 bits, both linear in `v` as `w` and
/// `D_row` are; and at the edges `±half` at `±H(v) − O(v)`, `H = half·S`.
/// (Since `t·w = offset`, `(X − x(0))·S` is `X·S − O`: no depth needed.)
/// The outermost checker line `n` (the largest integer under `half`) is
/// crossed at `±L(v) − O(v)`, `L = n·S`: the same integers as the product
/// `n·S(v)`, as `n` times each coefficient is exact.
///
/// Each pair is `(value at v = 0, change per unit of v)`, rounded down
/// once per frame, so on row `v` (exact integer arithmetic from there)
/// `S` is within `1 + |v|` Q32 units of its exact form, `O` within
/// `(2 + |e|)·(1 + |v|)` and `H` within `(1 + half)·(1 + |v|)` (`e` and
/// `half` in table units), and a line's crossing `X·S − O` within
/// `(|X| + |e| + 2)·(1 + |v|)` units: for the standard table's `x`
/// (`|X| ≤ 11`, `e = 0`) at 240 rows (`|v| < 240`) under 2⁻¹⁸ of a `u`
/// unit, 2⁻¹⁷ of a pixel.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LinesForm {
    step: (i64, i64),
    origin: (i64, i64),
    half: (i64, i64),
    line: (i64, i64),
    /// Each of the four's change from a row to the next (`v − 2`): minus
    /// twice its change per unit of `v`, made once (under 2⁶¹ in size).
    down: [i64; 4],
    /// The outermost line, the largest integer under `half`.
    n: u32,
}

impl LinesForm {
    /// For the table's `w` (no roll: `w.u = 0`), an axis direction with
    /// `dir.u ≠ 0`, the eye's coordinate and the table's half extent, on a
    /// frame `height` rows high; `None` where a row's value could reach
    /// 2⁶⁰ in size (the frame then takes the exact path).
    pub fn new(w: &Lin, dir: &Lin, offset: i64, eye: i64, half: i64, height: u32) -> Option<Self> {
        let den = offset as i128 * dir.u as i128;
        // 2⁶⁴·w/(offset·D_u) = checked_ratio_q32(w·2³², offset·D_u).
        let step_of = |w_part: i64| checked_ratio_q32((w_part as i128) << 32, den);
        let step = (step_of(w.c)?, step_of(w.v)?);
        let origin_of = |s: i64, d: i64| {
            checked_mul_q32(eye, s)?.checked_add(checked_ratio_q32(d as i128, dir.u as i128)?)
        };
        let n = u32::try_from((half - 1) >> 32).ok()?;
        let line = |s: i64| checked_mul_i64_i32(s, i32::try_from(n).ok()?);
        let mut form = Self {
            step,
            origin: (origin_of(step.0, dir.c)?, origin_of(step.1, dir.v)?),
            half: (
                checked_mul_q32(half, step.0)?,
                checked_mul_q32(half, step.1)?,
            ),
            line: (line(step.0)?, line(step.1)?),
            down: [0; 4],
            n,
        };
        // Each value is linear in the row's |v| < height: under 2⁶⁰ at
        // both ends, under 2⁶⁰ on every row. Then the rows' values, their
        // steps and the walk's sums of two of them and a column bias fit
        // an i64 without a check ([`LinesForm::at`], `AxisRun::set_lines`).
        for (c, per_v) in [form.step, form.origin, form.half, form.line] {
            let reach = c.unsigned_abs() as u128 + per_v.unsigned_abs() as u128 * height as u128;
            if reach >= 1 << 60 {
                return None;
            }
        }
        // Each per-v change is under 2⁶⁰ in size: its double fits.
        let per_v = [form.step.1, form.origin.1, form.half.1, form.line.1];
        form.down = per_v.map(|per_v| -(per_v << 1));
        Some(form)
    }

    /// Row `v`'s values (`|v| <` the frame's height): from `last`, the row
    /// above (`v + 2`), by one addition each (of `down`), else by products.
    /// (The same integers either way: the form is exact in `v` once its
    /// coefficients are rounded, and every value is under 2⁶⁰, as
    /// [`LinesForm::new`] checked.)
    fn at(&self, v: i32, last: Option<LinesRow>) -> LinesRow {
        if let Some(last) = last.filter(|last| last.v.wrapping_sub(2) == v) {
            let [step, origin, half, line] = self.down;
            return LinesRow {
                v,
                u_step: last.u_step.wrapping_add(step),
                origin: last.origin.wrapping_add(origin),
                half_u: last.half_u.wrapping_add(half),
                line_u: last.line_u.wrapping_add(line),
                n: self.n,
            };
        }
        let at = |(c, per_v): (i64, i64)| c.wrapping_add(per_v.wrapping_mul(v as i64));
        LinesRow {
            v,
            u_step: at(self.step),
            origin: at(self.origin),
            half_u: at(self.half),
            line_u: at(self.line),
            n: self.n,
        }
    }
}

/// The table as forms over the pixel grid.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TableForms {
    pub offset: i64,
    pub eye: (i64, i64),
    pub half: i64,
    pub dir: (Lin, Lin),
    /// `w = −D_y`: the plane hit is `t = offset/w`.
    pub w: Lin,
    /// Without roll, the rows the table shows on ([`LevelRows`]); `None`:
    /// each row's region is found on the row, from its `w`.
    pub level: Option<LevelRows>,
    /// Per axis, without roll and where the coordinate varies along the
    /// rows, its crossings ([`LinesForm`]).
    pub lines: (Option<LinesForm>, Option<LinesForm>),
    /// Per axis, without roll and where the coordinate is constant along
    /// each row, its cell walked down the rows ([`CellForm`]).
    pub cells: (Option<CellForm>, Option<CellForm>),
    /// `[even, odd][shadowed, lit]`.
    pub colours: [[Rgb888; 2]; 2],
}

/// `⌈|offset|/T_MAX⌉` in Q32 (`T_MAX = 2¹³`), at least one unit: the
/// table is hit with `0 < t = offset/w ≤ T_MAX` where `sign(offset)·w` is
/// at least this.
fn region_floor(offset: i64) -> i64 {
    ((offset.unsigned_abs() as i64 + 8191) >> 13).max(1)
}

/// The rows on which a level table (no roll: `w.u = 0`) is hit, each then
/// on all its columns: `w` does not vary along such a row, so
/// [`TableRow::update`]'s region test holds on the whole row or on none
/// of it, and as `w` is linear in `v` it holds on one range of rows, found
/// once a frame, so that [`TableRow::update`] makes no region test per row.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LevelRows {
    /// The rows `v` in `[low, high]` (none if `low > high`), clamped to
    /// ±2²⁰ (a frame's rows are within ±4097).
    low: i32,
    high: i32,
}

impl LevelRows {
    /// For the table's `w` (Q32) and `offset` on a frame `height` rows
    /// high; `None` if `w` varies along a row, or a row's `w` could reach
    /// 2⁶² in size (the rows then take `w` one by one, as checked sums).
    pub fn new(w: &Lin, offset: i64, height: u32) -> Option<Self> {
        let reach = w.c.unsigned_abs() as u128 + w.v.unsigned_abs() as u128 * (height as u128 + 1);
        if w.u != 0 || reach >= 1 << 62 {
            return None;
        }
        if offset == 0 {
            return Some(Self { low: 1, high: 0 });
        }
        // sign(offset)·(c + d·v) − floor ≥ 0: a form in v, whose change a
        // row down (v − 2) is −2·sign(offset)·d.
        let (c, d) = (w.c as i128, w.v as i128);
        let (c, d) = if offset < 0 { (-c, -d) } else { (c, d) };
        let (low, high) = rows_at_least_zero((c - region_floor(offset) as i128, -2 * d))?;
        Some(Self { low, high })
    }

    /// Whether the table is hit on row `v` (`|v|` at most the height + 1).
    pub fn holds(&self, v: i32) -> bool {
        self.low <= v && v <= self.high
    }
}

/// The table's two axes on a row without roll, each as its columns; the
/// table shows on columns `[lo, hi)`, where the row's region and both
/// axes' extents meet.
#[derive(Clone, Copy, Debug, Default)]
struct Runs {
    x: AxisRun,
    z: AxisRun,
    lo: u32,
    hi: u32,
}

/// The table on one row: its region and the two axes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TableRow {
    /// The row's table region, `[first, end)`: where `0 < t ≤ T_MAX`.
    first: u32,
    end: u32,
    width: u32,
    /// Without roll, the axes as columns ([`AxisRun`]), if `runs_on`.
    /// Kept in place from row to row: built there, not moved (a move is a
    /// `memcpy` call on a M0).
    runs: Runs,
    runs_on: bool,
    /// With roll, each axis a Möbius function of `u`, walked from the
    /// region's first column (apart, as it is four times the size).
    mobius: Option<(Axis, Axis)>,
    /// `[even, odd][shadowed, lit]`.
    pub colours: [[Rgb888; 2]; 2],
    /// Each axis's lines form at the last row it was taken for, to step
    /// to the next row by subtractions ([`LinesForm::at`]).
    lines: [Option<LinesRow>; 2],
    /// Each constant axis's cell walk at the last row it was taken for.
    cells: [Option<CellRow>; 2],
    /// `w` at the last row it was taken for ([`Lin::row_after`]).
    row_w: Option<(i32, i64)>,
}

impl TableRow {
    /// The table on row `v` of a `width`-pixel frame, or `None` if a value
    /// leaves the fast path's formats (the row is then traced per pixel).
    pub fn new(table: &TableForms, v: i32, width: u32) -> Option<Self> {
        let mut row = Self {
            first: 0,
            end: 0,
            width,
            runs: Runs::default(),
            runs_on: false,
            mobius: None,
            colours: table.colours,
            lines: [None; 2],
            cells: [None; 2],
            row_w: None,
        };
        row.update(table, v)?;
        Some(row)
    }

    /// This row `v`'s region and axes, in place.
    pub fn update(&mut self, table: &TableForms, v: i32) -> Option<()> {
        let width = self.width;
        let (first, end, w) = match &table.level {
            Some(level) => (0, if level.holds(v) { width } else { 0 }, None),
            None => {
                let w = (table.w.row_after(v, &mut self.row_w)?, table.w.u);
                let (first, end) = Self::region(table, w, width)?;
                (first, end, Some(w))
            }
        };
        (self.first, self.end) = (first, end);
        (self.runs_on, self.mobius) = (false, None);
        if first >= end {
            return Some(());
        }
        let half = table.half;
        if table.w.u == 0 {
            // Without roll (w constant along the row) x(u) is linear: its
            // crossings come from the per-frame lines form, or, where it
            // does not vary along the row, its cell from the cell walk
            // down the rows.
            // Each axis's run is written in place (returned, it would be copied).
            let run = |lines: &Option<LinesForm>,
                       cells: &Option<CellForm>,
                       last: &mut Option<LinesRow>,
                       last_cell: &mut Option<CellRow>,
                       slot: &mut AxisRun| {
                if let Some(lines) = lines {
                    let row = lines.at(v, *last);
                    *last = Some(row);
                    return slot.set_lines(&row, width);
                }
                cells.as_ref()?.step(v, last_cell)?;
                let row = last_cell.as_ref()?;
                *slot = AxisRun::constant(row.parity(), row.inside(), width);
                Some(())
            };
            let ([last_x, last_z], [cell_x, cell_z]) = (&mut self.lines, &mut self.cells);
            let runs = &mut self.runs;
            run(&table.lines.0, &table.cells.0, last_x, cell_x, &mut runs.x)?;
            run(&table.lines.1, &table.cells.1, last_z, cell_z, &mut runs.z)?;
            let lo = first.max(runs.x.enter).max(runs.z.enter);
            let hi = end.min(runs.x.exit).min(runs.z.exit);
            if lo < hi {
                runs.x.skip_to(lo);
                runs.z.skip_to(lo);
                (runs.lo, runs.hi) = (lo, hi);
                self.runs_on = true;
            }
            return Some(());
        }
        // With roll, a Möbius function of u. (`level` is `None` here.)
        let w = w?;
        let map = |dir: &Lin, eye: i64| {
            let (d_row, d_u) = dir.row(v)?;
            Some(AxisMap {
                off_d: (
                    table.offset as i128 * d_row as i128,
                    table.offset as i128 * d_u as i128,
                ),
                w,
                eye,
            })
        };
        let positive = table.offset > 0;
        let axis = |dir: &Lin, eye: i64| Axis::new(map(dir, eye)?, positive, half, width, first);
        let (x, z) = (
            axis(&table.dir.0, table.eye.0)?,
            axis(&table.dir.1, table.eye.1)?,
        );
        self.mobius = Some((x, z));
        Some(())
    }

    /// The columns `[first, end)` of a row whose `w` is `(value at u = 0,
    /// change per unit of u)`: where `0 < t = offset/w ≤ T_MAX`.
    fn region(table: &TableForms, w: (i64, i64), width: u32) -> Option<(u32, u32)> {
        let floor = region_floor(table.offset);
        let (a, b) = if table.offset < 0 {
            (w.0.checked_neg()?, w.1.checked_neg()?)
        } else {
            w
        };
        Some(if table.offset == 0 {
            (0, 0)
        } else if b == 0 {
            if a >= floor {
                (0, width)
            } else {
                (0, 0)
            }
        } else {
            let bound = checked_ratio_q32((floor - a) as i128, b as i128)?;
            let clip = |col: i64| col.clamp(0, width as i64) as u32;
            if b > 0 {
                (clip(first_col_at(bound, width)), width)
            } else {
                (0, clip(last_col_at(bound, width) + 1))
            }
        })
    }

    /// Whether the table holds every column of this row: then
    /// [`at`](Self::at) says `Some` for each (without roll; with roll it
    /// says `false`, not knowing).
    pub fn fills_row(&self) -> bool {
        self.runs_on && self.runs.lo == 0 && self.runs.hi == self.width
    }

    /// Whether the table may show on this row: if not, [`at`](Self::at)
    /// says `None` for every column.
    pub fn shows(&self) -> bool {
        self.runs_on || self.mobius.is_some()
    }

    /// The parity of the cell column `col` shows (`None`: not the table),
    /// and the first column after it where that may change; `col` follows
    /// the last call's column along the row.
    #[inline(always)]
    pub fn at(&mut self, col: u32) -> (Option<usize>, u32) {
        let width = self.width;
        if self.runs_on {
            let Runs { x, z, lo, hi } = &mut self.runs;
            if col < *lo {
                return (None, *lo);
            }
            if col >= *hi {
                return (None, width);
            }
            x.advance_to(col);
            z.advance_to(col);
            let end = (*hi).min(x.next_col).min(z.next_col);
            return (Some((x.parity ^ z.parity) as usize), end);
        }
        let Some((x, z)) = self.mobius.as_mut() else {
            return (None, width);
        };
        if col < self.first {
            return (None, self.first);
        }
        if col >= self.end {
            return (None, width);
        }
        for axis in [&mut *x, &mut *z] {
            while axis.next_col <= col {
                if axis.advance().is_none() {
                    axis.next_col = u32::MAX;
                }
            }
        }
        let end = self.end.min(x.next_col).min(z.next_col);
        if !(x.inside && z.inside) {
            return (None, end);
        }
        (Some(((x.floor as i64 + z.floor as i64) & 1) as usize), end)
    }
}

#[cfg(test)]
mod tests {
    use super::{region_floor, LevelRows};
    use crate::scan::conic::Lin;
    use crate::xorshift::xorshift64;

    /// The region test a row makes itself ([`super::TableRow::region`]
    /// for `w.u = 0`), in `i128`: `sign(offset)·w(v) ≥ floor`.
    fn shows(w: &Lin, offset: i64, v: i32) -> bool {
        let at = w.c as i128 + w.v as i128 * v as i128;
        let signed = if offset < 0 { -at } else { at };
        offset != 0 && signed >= region_floor(offset) as i128
    }

    #[test]
    fn level_rows_are_the_rows_the_test_passes() {
        let mut random = xorshift64(0x9E6C_63D0_676A_9A99);
        let height = 240;
        let mut shown = 0;
        for case in 0..4_000 {
            // w from a few rows' worth of change per row to none, its
            // crossing anywhere near the frame; offsets of both signs.
            let per_v = match case % 4 {
                0 => 0,
                _ => ((random() as i64) >> (random() % 40 + 24)) | 1,
            };
            let cross = (random() % 800) as i64 - 400;
            let c = (random() as i64 >> 36) - per_v * cross;
            let offset = match case % 5 {
                0 => 0,
                _ => (random() as i64) >> (random() % 40 + 20),
            };
            let w = Lin { c, u: 0, v: per_v };
            let level = LevelRows::new(&w, offset, height).expect("in range");
            for v in -(height as i32) - 1..=height as i32 + 1 {
                assert_eq!(
                    level.holds(v),
                    shows(&w, offset, v),
                    "{w:?} {offset} at {v}"
                );
                shown += usize::from(level.holds(v));
            }
        }
        // Both answers are common.
        assert!(shown > 100_000 && shown < 1_500_000, "{shown}");
        // With roll, or a w that could leave 2⁶², each row tests itself.
        let roll = Lin {
            c: 1 << 32,
            u: 1,
            v: 0,
        };
        assert!(LevelRows::new(&roll, 1 << 32, height).is_none());
        let far = Lin {
            c: 1 << 62,
            u: 0,
            v: 0,
        };
        assert!(LevelRows::new(&far, 1 << 32, height).is_none());
    }
}
