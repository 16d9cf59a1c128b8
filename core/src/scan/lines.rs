//! A table axis without roll along one row: the columns where its cell
//! changes.
//!
//! Without roll (`w` constant along the row) the table coordinate is
//! linear in the pixel coordinate `u`, and the row crosses `x = X` at
//! `u* = X·u_step − origin` (`LinesForm` in `table_row.rs`, stepped per
//! row), the table's edges `±half` at `±half_u − origin`. So on one row an
//! axis is two edge columns and an arithmetic progression of line columns,
//! and the walk steps from one line to the next by one addition: exact, as
//! the sum of integer steps is the product `X·u_step` itself.
//!
//! A pixel is past a breakpoint `u*` from the first column with `u ≥ u*`
//! (the coordinate rising along the row) or `u > u*` (falling): the rule
//! that puts a pixel on the side of a line its centre is on, the centre on
//! a line going to the side the row walks into. A constant coordinate (the
//! axis along the view, for a level camera) has one cell for the row.

use crate::arith::wide::checked_mul_i64_i32;

/// One table axis's lines on row `v` (made by `LinesForm` in
/// `table_row.rs`, row by row).
#[derive(Clone, Copy, Debug)]
pub(crate) struct LinesRow {
    /// The row.
    pub v: i32,
    /// `S`, `O`, `H` and `L` on this row (Q32 of `u`, each under 2⁶⁰ in
    /// size).
    pub u_step: i64,
    pub origin: i64,
    pub half_u: i64,
    pub line_u: i64,
    /// The outermost line `n`.
    pub n: u32,
}

/// One axis on one row: the columns inside the table's extent along it,
/// and the cell's parity walked across its checker lines.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct AxisRun {
    /// The columns where `|x| ≤ half`: `[enter, exit)` (clipped to the row).
    pub enter: u32,
    pub exit: u32,
    /// `⌊x⌋ & 1` at the current column (from [`enter`](Self::enter) on).
    pub parity: u32,
    /// The first column past the next line (`u32::MAX`: none left).
    pub next_col: u32,
    /// The next line's `u* + bias` (Q32): its column is `pos >> 33`, or 0
    /// below 0 (`bias` folds the row's width and the rounding rule in).
    pos: i64,
    /// `pos`'s change from one line to the next (`±u_step`, `> 0`).
    step: i64,
    /// Lines left, the next one included.
    left: u32,
}

impl AxisRun {
    /// A coordinate that does not change along the row, of cell parity
    /// `parity`, on the table or not (`inside`), for a row `width` pixels
    /// wide.
    pub fn constant(parity: u32, inside: bool, width: u32) -> Self {
        Self {
            enter: 0,
            exit: if inside { width } else { 0 },
            parity,
            next_col: u32::MAX,
            ..Self::default()
        }
    }

    /// The axis whose row crosses `x = X` at `X·u_step − origin`, the
    /// edges `±half` at `±half_u − origin` and its outermost lines `±n` at
    /// `±line_u − origin` (all Q32 of `u`, each under 2⁶⁰ in size, as
    /// `LinesForm`'s rows are; `line_u = n·u_step`, `n` the largest
    /// integer under `half`); `None` if `u_step` is 0.
    ///
    /// Its lines are the integers strictly inside `(−half, half)`, from
    /// `−n` to `n`; the cell at the entering edge is `⌊−half⌋ = −n − 1`
    /// (rising) or `⌊half − ε⌋ = n` (falling).
    ///
    /// Written into `self` (left as it was for `None`), in place: a
    /// returned run would be copied.
    #[inline(always)]
    pub fn set_lines(&mut self, row: &LinesRow, width: u32) -> Option<()> {
        let LinesRow {
            u_step,
            origin,
            half_u,
            line_u,
            n,
            ..
        } = *row;
        let rising = u_step > 0;
        if u_step == 0 {
            return None;
        }
        // (W − 1)·2³² + 2³³, less one unit where x rises: then
        // `(u* + bias) >> 33` is ⌈(u* + W − 1)/2⌉ (the first column with
        // u ≥ u*) or ⌊(u* + W − 1)/2⌋ + 1 (the first with u > u*).
        let bias = (((width as i64) - 1) << 32) + (1 << 33) - i64::from(rising);
        // Under 2⁶⁰ + 2⁶⁰ + 2⁴⁶ in size: no wrap.
        let past = |at: i64| at.wrapping_sub(origin).wrapping_add(bias);
        let (low_edge, high_edge) = (past(half_u.wrapping_neg()), past(half_u));
        // The first line met and the last; the walk's sums stay between
        // the two.
        let (low_line, high_line) = (past(line_u.wrapping_neg()), past(line_u));
        let (enter, exit, pos, parity) = if rising {
            (low_edge, high_edge, low_line, (n + 1) & 1)
        } else {
            (high_edge, low_edge, high_line, n & 1)
        };
        *self = Self {
            enter: col(enter),
            exit: col(exit),
            parity,
            next_col: col(pos),
            pos,
            step: u_step.unsigned_abs() as i64,
            left: 2 * n + 1,
        };
        Some(())
    }

    /// Walks over every line whose column is at most `at`.
    ///
    /// A line's column `col(pos)` is at most `at` exactly where `pos` is
    /// under `(at + 1)·2³³` (below 0 too: its column is 0): the walk
    /// compares positions, and takes a column only where it stops, not
    /// for each line.
    #[inline(always)]
    pub fn advance_to(&mut self, at: u32) {
        if self.next_col > at {
            return;
        }
        // Here `left ≥ 1` (else `next_col` is u32::MAX, above any column
        // of a row: `at` is under 4096) and `next_col` is `col(pos)`.
        let limit = (i64::from(at) + 1) << 33;
        let (mut pos, mut left) = (self.pos, self.left);
        loop {
            left -= 1;
            if left == 0 {
                break;
            }
            // Between the first line's and the last's, which fit.
            pos = pos.wrapping_add(self.step);
            if pos >= limit {
                break;
            }
        }
        self.parity ^= (self.left - left) & 1;
        (self.pos, self.left) = (pos, left);
        self.next_col = if left == 0 { u32::MAX } else { col(pos) };
    }

    /// [`advance_to`](Self::advance_to) for a start column `at` far along
    /// the row, by halving over the lines left instead of one line at a time.
    #[inline(always)]
    pub fn skip_to(&mut self, at: u32) {
        if self.left <= 32 {
            // A few additions cost less than the products of halving.
            self.advance_to(at);
        } else {
            self.halve_to(at);
        }
    }

    /// [`skip_to`](Self::skip_to) by halving.
    fn halve_to(&mut self, at: u32) {
        if self.next_col > at {
            return;
        }
        // The lines from the next one on whose columns are at most `at`
        // are a prefix (the columns grow line by line): find its length.
        let line_col = |k: u32| {
            let pos = checked_mul_i64_i32(self.step, k as i32).map(|d| self.pos.wrapping_add(d));
            pos.map_or(u32::MAX, col)
        };
        let (mut lo, mut hi) = (1, self.left); // at(lo - 1) ≤ col
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if line_col(mid) <= at {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        // `lo` lines are crossed; the next is line `lo`, if any.
        self.parity ^= lo & 1;
        self.left -= lo;
        if self.left == 0 {
            self.next_col = u32::MAX;
        } else {
            self.pos = self.pos.wrapping_add(self.step.wrapping_mul(lo as i64));
            self.next_col = col(self.pos);
        }
    }
}

/// `pos >> 33` as a column, 0 below 0 (not clipped to the row).
#[inline(always)]
fn col(pos: i64) -> u32 {
    if pos < 0 {
        0
    } else {
        (pos >> 33) as u32
    }
}

#[cfg(test)]
mod tests {
    use super::{AxisRun, LinesRow};
    use crate::xorshift::xorshift64;

    impl AxisRun {
        /// [`set_lines`](AxisRun::set_lines) into a new run.
        fn lines(row: &LinesRow, width: u32) -> Option<Self> {
            let mut run = Self::default();
            run.set_lines(row, width)?;
            Some(run)
        }
    }

    /// A random row of one axis: `u_step` (Q32: `2⁶⁴/slope`, the slope
    /// under 2^(bits − 3) in size, rising or falling as `case` is even or
    /// odd), `origin`, and a table's half extent (Q32, 0.5 to 12, an
    /// integer one case in five), with `half_u` rounded down as the forms
    /// round it.
    fn random_row(random: &mut impl FnMut() -> u64, case: u32) -> Option<(LinesRow, i64)> {
        let slope = (random() % (1 << 34)) as i64 * if case.is_multiple_of(2) { 1 } else { -1 } / 8;
        if slope == 0 {
            return None;
        }
        let u_step = ((1i128 << 64) / slope as i128) as i64;
        let half = (random() % (12 << 32)) as i64 + (1 << 31);
        let half = if case.is_multiple_of(5) {
            (half & !0xFFFF_FFFF).max(1 << 32)
        } else {
            half
        };
        let origin = (random() % (1 << 41)) as i64 - (1 << 40);
        let half_u = i64::try_from((half as i128 * u_step as i128) >> 32).ok()?;
        let n = (half - 1) >> 32;
        let line_u = u_step.checked_mul(n)?;
        // The rows `LinesForm` makes: every value under 2⁶⁰.
        if [u_step, origin, half_u, line_u]
            .iter()
            .any(|x| x.unsigned_abs() >= 1 << 60)
        {
            return None;
        }
        let row = LinesRow {
            v: 0,
            u_step,
            origin,
            half_u,
            line_u,
            n: n as u32,
        };
        Some((row, half))
    }

    /// Column by column, the walk's side of the table and cell parity
    /// against the exact `x = (u + origin)/u_step` of the same row,
    /// wherever `x` is not within a few units of a breakpoint.
    #[test]
    fn the_walk_gives_the_side_and_parity_of_x() {
        let mut random = xorshift64(0x2545_F491_4F6C_DD1D);
        let (width, mut checked) = (240u32, 0);
        for case in 0..4_000 {
            let Some((row, half)) = random_row(&mut random, case) else {
                continue;
            };
            let Some(mut run) = AxisRun::lines(&row, width) else {
                continue;
            };
            let (u_step, origin) = (row.u_step, row.origin);
            let start = (random() % width as u64) as u32;
            run.skip_to(start.max(run.enter));
            for col in start..width {
                if col >= run.enter {
                    run.advance_to(col);
                }
                let u = 2 * col as i128 + 1 - width as i128;
                let x = (((u << 32) + origin as i128) << 32) / u_step as i128;
                let near = |value: i128| (x - value).abs() < 1 << 8;
                let cell = x >> 32 << 32;
                if [half as i128, -half as i128, cell, cell + (1 << 32)]
                    .into_iter()
                    .any(near)
                {
                    continue;
                }
                let inside = -half as i128 <= x && x <= half as i128;
                assert_eq!(
                    run.enter <= col && col < run.exit,
                    inside,
                    "case {case} col {col}: x {x}, {run:?}"
                );
                if inside {
                    assert_eq!(
                        run.parity as i128,
                        (x >> 32) & 1,
                        "case {case} col {col}: x {x}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 50_000, "only {checked} pixels");
    }

    /// Skipping to a column by halving lands where stepping line by line
    /// does (for any number of lines: the standard table's are few enough
    /// that `skip_to` steps them).
    #[test]
    fn skip_to_is_advance_to() {
        let mut random = xorshift64(0x9E37_79B9_7F4A_7C15);
        let mut skipped = 0;
        for case in 0..20_000 {
            let Some((row, _)) = random_row(&mut random, case) else {
                continue;
            };
            let Some(start) = AxisRun::lines(&row, 240) else {
                continue;
            };
            let col = (random() % 300) as u32;
            let (mut halved, mut stepped) = (start, start);
            halved.halve_to(col);
            stepped.advance_to(col);
            // (`pos` matters only while lines are left.)
            let state = |run: AxisRun| {
                let pos = if run.left > 0 { run.pos } else { 0 };
                (run.parity, run.next_col, pos, run.left)
            };
            assert_eq!(state(halved), state(stepped), "case {case} col {col}");
            skipped += u32::from(start.left != halved.left);
        }
        assert!(skipped > 5_000, "only {skipped} skips");
    }

    /// A constant coordinate: one cell for the row, on the table or not.
    #[test]
    fn constant_is_one_cell() {
        let run = AxisRun::constant(1, true, 240);
        assert_eq!(
            (run.enter, run.exit, run.parity, run.next_col),
            (0, 240, 1, u32::MAX)
        );
        assert_eq!(AxisRun::constant(0, false, 240).exit, 0);
    }
}
