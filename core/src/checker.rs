//! The table along a row: where one table coordinate crosses a checker line
//! or the table's edge.
//!
//! On a row, the table point of pixel `u` has coordinate
//! `x(u) = e + offset·D(u)/w(u)` (`e` the eye's coordinate, `w = −D_y`,
//! both `D` and `w` linear in `u`), a Möbius function: monotone wherever
//! `w` keeps its sign, which it does across the row's table region. So the
//! floor of `x` and whether `|x| ≤ half_extent` change only at a few
//! *breakpoints*, the integers and `±half_extent`. [`Axis`] walks them in
//! the order the row meets them, one division per breakpoint: `x(u) = X`
//! is the linear equation `offset·D(u) + (e − X)·w(u) = 0`, solved exactly
//! in Q64 and rounded to Q32 of `u` (2⁻³³ of a pixel), so a pixel changes
//! side only if its centre is within that of the exact crossing.

use crate::conic::ratio_q32;

/// One table coordinate (x or z) along one row.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Axis {
    /// `offset·D` at `u = 0` and per unit of `u`, Q64.
    off_d: (i128, i128),
    /// `w` at `u = 0` and per unit of `u`, Q32.
    w: (i64, i64),
    /// The eye's coordinate, Q32.
    eye: i64,
    /// `half_extent`, Q32.
    half: i64,
    /// Whether the coordinate grows with the column.
    increasing: bool,
    width: u32,
    /// A value just past the last breakpoint (or the first pixel's value).
    probe: i64,
    /// `⌊probe⌋`.
    pub floor: i32,
    /// Whether `|probe| ≤ half_extent`.
    pub inside: bool,
    /// The first column past the next breakpoint (`u32::MAX`: none).
    pub next_col: u32,
    next_value: i64,
}

/// The parts of one axis on one row (all Q32 unless said otherwise).
pub(crate) struct AxisRow {
    /// `offset` (the eye's height over the table).
    pub offset: i64,
    /// `D`'s component on this row: at `u = 0`, per unit of `u`.
    pub dir: (i64, i64),
    /// `w = −D_y` on this row: at `u = 0`, per unit of `u`.
    pub w: (i64, i64),
    pub eye: i64,
    pub half: i64,
    pub width: u32,
}

impl Axis {
    /// The axis from column `first_col` on (a column of the table region).
    pub fn new(parts: &AxisRow, first_col: u32) -> Option<Self> {
        let off_d = (
            parts.offset as i128 * parts.dir.0 as i128,
            parts.offset as i128 * parts.dir.1 as i128,
        );
        // dx/du has the sign of offset·(D_u·w_0 − D_0·w_u), for every u.
        let slope =
            parts.dir.1 as i128 * parts.w.0 as i128 - parts.dir.0 as i128 * parts.w.1 as i128;
        let increasing = (slope > 0) == (parts.offset > 0) && slope != 0;
        let constant = slope == 0;
        let u = 2 * first_col as i64 + 1 - parts.width as i64;
        let num = off_d.0.checked_add(off_d.1.checked_mul(u as i128)?)?;
        let den = (parts.w.0 as i128 + parts.w.1 as i128 * u as i128).checked_mul(1 << 32)?;
        let value = ratio_q32(num, den)?.checked_add(parts.eye)?;
        let mut axis = Self {
            off_d,
            w: parts.w,
            eye: parts.eye,
            half: parts.half,
            increasing,
            width: parts.width,
            probe: value,
            floor: 0,
            inside: false,
            next_col: u32::MAX,
            next_value: 0,
        };
        axis.settle(constant)?;
        Some(axis)
    }

    /// Steps over the next breakpoint (call when `next_col` is reached).
    pub fn advance(&mut self) -> Option<()> {
        self.probe = if self.increasing {
            self.next_value.checked_add(1)?
        } else {
            self.next_value.checked_sub(1)?
        };
        self.settle(false)
    }

    /// Sets `floor`, `inside` and the next breakpoint from `probe`.
    fn settle(&mut self, constant: bool) -> Option<()> {
        let probe = self.probe;
        self.floor = (probe >> 32) as i32;
        self.inside = -self.half <= probe && probe <= self.half;
        self.next_col = u32::MAX;
        if constant {
            return Some(());
        }
        // Outside the table only its edge matters: skip the lines there.
        let next = if self.increasing {
            if probe < -self.half {
                Some(-self.half)
            } else if probe > self.half {
                None
            } else {
                let line = ((self.floor as i64) + 1) << 32;
                Some(line.min(if self.half > probe { self.half } else { line }))
            }
        } else if probe > self.half {
            Some(self.half)
        } else if probe < -self.half {
            None
        } else {
            let line = (self.floor as i64) << 32;
            Some(line.max(if -self.half < probe { -self.half } else { line }))
        };
        let Some(value) = next else {
            return Some(());
        };
        self.next_value = value;
        self.next_col = self.crossing_col(value)?;
        Some(())
    }

    /// The first column past `x(u) = value`, in the walking direction.
    fn crossing_col(&self, value: i64) -> Option<u32> {
        // offset·D(u) + (e − X)·w(u) = α + β·u, Q64.
        let gap = self.eye.checked_sub(value)? as i128;
        let alpha = self
            .off_d
            .0
            .checked_add(gap.checked_mul(self.w.0 as i128)?)?;
        let beta = self
            .off_d
            .1
            .checked_add(gap.checked_mul(self.w.1 as i128)?)?;
        let Some(u_star) = ratio_q32(alpha.checked_neg()?, beta) else {
            // β = 0: x never reaches the value on this row.
            return Some(u32::MAX);
        };
        // col = (u + W − 1)/2: the first column with u ≥ u* (x rising) or
        // u > u* (x falling).
        let shifted = u_star as i128 + (((self.width as i128) - 1) << 32);
        let col = if self.increasing {
            -((-shifted) >> 33)
        } else {
            (shifted >> 33) + 1
        };
        Some(col.clamp(0, u32::MAX as i128) as u32)
    }
}
