//! The table along a row: where one table coordinate crosses a checker line
//! or the table's edge.
//!
//! On a row, the table point of pixel `u` has coordinate
//! `x(u) = e + offset·D(u)/w(u)` (`e` the eye's coordinate, `w = −D_y`,
//! both `D` and `w` linear in `u`), monotone wherever `w` keeps its sign,
//! which it does across the row's table region. So the floor of `x` and
//! whether `|x| ≤ half_extent` change only at a few *breakpoints*, the
//! integers and `±half_extent`, and [`Axis`] walks them in the order the row
//! meets them.
//!
//! Without roll (`w` constant along the row) `x(u)` is linear, and the row
//! is walked by [`AxisRun`](crate::scan::lines) instead. With roll, `x(u)` is a
//! Möbius function and `u*` solves `offset·D(u) + (e − X)·w(u) = 0` exactly
//! in Q64: one division per breakpoint.
//!
//! `u*` is Q32 of `u` (a unit is 2⁻³³ of a pixel), from coefficients
//! rounded once per frame: a pixel changes side only if its centre is that
//! close to the exact crossing.

use crate::arith::div::checked_ratio_q32;
use crate::scan::conic::{first_col_at, last_col_at};

/// How `x(u)` depends on `u` along a row with roll:
/// `x = e + offset·D(u)/w(u)`, with `offset·D` (Q64) and `w` (Q32) at
/// `u = 0` and per unit of `u`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AxisMap {
    pub off_d: (i128, i128),
    pub w: (i64, i64),
    pub eye: i64,
}

impl AxisMap {
    /// `x` at pixel coordinate `u`, Q32.
    fn value(&self, u: i64) -> Option<i64> {
        let (off_d, w) = (self.off_d, self.w);
        let num = off_d.0.checked_add(off_d.1.checked_mul(u as i128)?)?;
        let den = (w.0 as i128 + w.1 as i128 * u as i128).checked_mul(1 << 32)?;
        checked_ratio_q32(num, den)?.checked_add(self.eye)
    }

    /// Whether `x` grows with `u`, or `None` if it is constant on the row.
    fn increasing(&self) -> Option<bool> {
        // dx/du has the sign of offset·(D_u·w_0 − D_0·w_u), for every u;
        // `off_d` already holds the offset (and its sign).
        let (off_d, w) = (self.off_d, self.w);
        let slope = (off_d.1 >> 32) * w.0 as i128 - (off_d.0 >> 32) * w.1 as i128;
        (slope != 0).then_some(slope > 0)
    }

    /// The `u` (Q32) where `x(u) = value`, if the row reaches it, on the
    /// row of an axis with `offset_positive`.
    fn crossing(&self, value: i64, offset_positive: bool) -> Option<Option<i64>> {
        let (off_d, w) = (self.off_d, self.w);
        // offset·D(u) + (e − X)·w(u) = α + β·u, Q64.
        let gap = self.eye.checked_sub(value)? as i128;
        let alpha = off_d.0.checked_add(gap.checked_mul(w.0 as i128)?)?;
        let beta = off_d.1.checked_add(gap.checked_mul(w.1 as i128)?)?;
        let Some(u_star) = checked_ratio_q32(alpha.checked_neg()?, beta) else {
            return Some(None);
        };
        // The line equation also has a root on the far branch of the
        // Möbius function, past its pole (w = 0), where the table is not: a
        // root where w has the other sign is never reached.
        let w_at = (w.0 as i128)
            .checked_mul(1 << 32)?
            .checked_add((w.1 as i128).checked_mul(u_star as i128)?)?;
        let reached = (w_at > 0) == offset_positive && w_at != 0;
        Some(reached.then_some(u_star))
    }
}

/// One table coordinate (x or z) along one row with roll.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Axis {
    map: AxisMap,
    /// `half_extent`, Q32.
    half: i64,
    /// Whether the coordinate grows with the column (`None`: constant).
    increasing: Option<bool>,
    /// Whether the eye is above the table (`w > 0` on the table region).
    offset_positive: bool,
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

impl Axis {
    /// The axis from column `first_col` on (a column of the table region).
    pub fn new(
        map: AxisMap,
        offset_positive: bool,
        half: i64,
        width: u32,
        first_col: u32,
    ) -> Option<Self> {
        let u = 2 * first_col as i64 + 1 - width as i64;
        let mut axis = Self {
            map,
            half,
            increasing: map.increasing(),
            offset_positive,
            width,
            probe: map.value(u)?,
            floor: 0,
            inside: false,
            next_col: u32::MAX,
            next_value: 0,
        };
        axis.settle()?;
        Some(axis)
    }

    /// Steps over the next breakpoint (call when `next_col` is reached):
    /// the probe just past it, settled.
    pub fn advance(&mut self) -> Option<()> {
        self.probe = if self.increasing? {
            self.next_value.checked_add(1)?
        } else {
            self.next_value.checked_sub(1)?
        };
        self.settle()
    }

    /// Sets `floor`, `inside` and the next breakpoint from `probe`.
    fn settle(&mut self) -> Option<()> {
        let probe = self.probe;
        self.floor = (probe >> 32) as i32;
        self.inside = -self.half <= probe && probe <= self.half;
        self.next_col = u32::MAX;
        let Some(increasing) = self.increasing else {
            return Some(());
        };
        // Outside the table only its edge matters: skip the lines there.
        let next = if increasing {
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
        let Some(u_star) = self.map.crossing(value, self.offset_positive)? else {
            // The row never reaches it.
            return Some(());
        };
        self.next_col = self.col_past(u_star, increasing);
        Some(())
    }

    /// The first column past a breakpoint at `u_star`: the first with
    /// `u ≥ u*` (x rising) or `u > u*` (x falling).
    fn col_past(&self, u_star: i64, increasing: bool) -> u32 {
        let col = if increasing {
            first_col_at(u_star, self.width)
        } else {
            last_col_at(u_star, self.width) + 1
        };
        col.clamp(0, u32::MAX as i64) as u32
    }
}
