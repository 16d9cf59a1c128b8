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
//! - Without roll (`w` constant along every row, as for any camera whose
//!   `up` is vertical) `x(u)` is linear, and the breakpoint `X` is crossed
//!   at `u* = X·u_step − origin` ([`AxisMap::Lines`]), where
//!   `u_step = 1/slope = w/(offset·D_u)` and `origin` are linear in the row
//!   (the renderer steps them by one addition a row): one multiply per
//!   breakpoint, one addition from a checker line to the next, and the first
//!   pixel's cell is found from the same crossings, so no row needs its
//!   depth. A coordinate that does not change along the row
//!   ([`AxisMap::Constant`]) takes its value from the depth `t = offset/w`.
//! - With roll, `x(u)` is a Möbius function and `u*` solves
//!   `offset·D(u) + (e − X)·w(u) = 0` exactly in Q64: one division per
//!   breakpoint.
//!
//! Either way `u*` is Q32 of `u` (a unit is 2⁻³³ of a pixel), from
//! coefficients rounded once per frame (for lines, within the bound
//! `LinesForm` in `render.rs` states, under 2⁻¹⁷ of a pixel on a 240-row
//! frame of the standard table): a pixel changes side only if its centre
//! is that close to the exact crossing.

use crate::conic::{first_col_at, last_col_at, ratio_q32};
use crate::wide::{mul_i64_i32, mul_q32};

/// How `x(u)` depends on `u` along the row.
#[derive(Clone, Copy, Debug)]
pub(crate) enum AxisMap {
    /// `x = c` along the whole row (Q32).
    Constant { c: i64 },
    /// `x` linear in `u`, given by where it crosses each value `X`:
    /// `u* = X·u_step − origin` (Q32 of `u`; `u_step` is `1/slope`), and
    /// `±half_u − origin` at the table's edges `X = ±half`
    /// (`half_u = half·u_step`, rounded once), so that every test of a
    /// pixel against a line or an edge uses the same `u*`.
    Lines {
        u_step: i64,
        origin: i64,
        half_u: i64,
    },
    /// `x = e + offset·D(u)/w(u)`: `offset·D` (Q64) and `w` (Q32) at `u = 0`
    /// and per unit of `u`.
    Mobius {
        off_d: (i128, i128),
        w: (i64, i64),
        eye: i64,
    },
}

impl AxisMap {
    /// `x` at pixel coordinate `u`, Q32.
    /// (`None` for [`AxisMap::Lines`]: its rows are set up from the
    /// crossings, by [`Axis::probe_by_crossings`].)
    fn value(&self, u: i64) -> Option<i64> {
        match *self {
            AxisMap::Constant { c } => Some(c),
            AxisMap::Lines { .. } => None,
            AxisMap::Mobius { off_d, w, eye } => {
                let num = off_d.0.checked_add(off_d.1.checked_mul(u as i128)?)?;
                let den = (w.0 as i128 + w.1 as i128 * u as i128).checked_mul(1 << 32)?;
                ratio_q32(num, den)?.checked_add(eye)
            }
        }
    }

    /// Whether `x` grows with `u`, or `None` if it is constant on the row.
    fn increasing(&self) -> Option<bool> {
        let slope = match *self {
            AxisMap::Constant { .. } => 0,
            AxisMap::Lines { u_step, .. } => u_step as i128,
            // dx/du has the sign of offset·(D_u·w_0 − D_0·w_u), for every u;
            // `off_d` already holds the offset (and its sign).
            AxisMap::Mobius { off_d, w, .. } => {
                (off_d.1 >> 32) * w.0 as i128 - (off_d.0 >> 32) * w.1 as i128
            }
        };
        (slope != 0).then_some(slope > 0)
    }

    /// The `u` (Q32) where `x(u) = value`, if the row reaches it, on the
    /// row of an axis with `offset_positive` and the table's `half`.
    fn crossing(&self, value: i64, offset_positive: bool, half: i64) -> Option<Option<i64>> {
        match *self {
            AxisMap::Constant { .. } => Some(None),
            AxisMap::Lines {
                u_step,
                origin,
                half_u,
            } => {
                let at = if value == half {
                    Some(half_u)
                } else if value == -half {
                    half_u.checked_neg()
                } else if value & 0xFFFF_FFFF == 0 {
                    // A checker line: X·u_step exactly, as the walk's steps
                    // of u_step from line to line reach it.
                    i32::try_from(value >> 32)
                        .ok()
                        .and_then(|line| mul_i64_i32(u_step, line))
                } else {
                    mul_q32(value, u_step)
                };
                Some(at.and_then(|at| at.checked_sub(origin)))
            }
            AxisMap::Mobius { off_d, w, eye } => {
                // offset·D(u) + (e − X)·w(u) = α + β·u, Q64.
                let gap = eye.checked_sub(value)? as i128;
                let alpha = off_d.0.checked_add(gap.checked_mul(w.0 as i128)?)?;
                let beta = off_d.1.checked_add(gap.checked_mul(w.1 as i128)?)?;
                let Some(u_star) = ratio_q32(alpha.checked_neg()?, beta) else {
                    return Some(None);
                };
                // The line equation also has a root on the far branch of the
                // Möbius function, past its pole (w = 0), where the table is
                // not: a root where w has the other sign is never reached.
                let w_at = (w.0 as i128)
                    .checked_mul(1 << 32)?
                    .checked_add((w.1 as i128).checked_mul(u_star as i128)?)?;
                let reached = (w_at > 0) == offset_positive && w_at != 0;
                Some(reached.then_some(u_star))
            }
        }
    }
}

/// One table coordinate (x or z) along one row.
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
    /// The last integer breakpoint and its `u*`, for stepping to the next
    /// one by `u_step` (linear map only). While `stale`, the line is not
    /// stored: see [`Axis::sync`].
    last_line: Option<(i64, i64)>,
    /// How many more breakpoints are interior checker lines whose next one
    /// is interior too (linear map only): [`Axis::advance`] steps over each
    /// by one addition, updating only `floor`, `pos` and `next_col`.
    run: u32,
    /// While `run` lasts: the next line's `u*` plus [`Axis::bias`], so that
    /// `next_col` is `pos >> 33` (below 0, column 0), and its step per line
    /// (`±u_step`, as `u` runs on).
    pos: i64,
    pos_step: i64,
    /// `probe`, `next_value` and `last_line` lag behind `floor` and `pos`
    /// after such steps; [`Axis::sync`] rebuilds them.
    stale: bool,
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
        let mut axis = Self {
            map,
            half,
            increasing: None,
            offset_positive,
            width,
            probe: 0,
            floor: 0,
            inside: false,
            next_col: u32::MAX,
            next_value: 0,
            last_line: None,
            run: 0,
            pos: 0,
            pos_step: 0,
            stale: false,
        };
        axis.reset(map, offset_positive, half, width, first_col)?;
        Some(axis)
    }

    /// [`Axis::new`] in place (for the next row).
    pub fn reset(
        &mut self,
        map: AxisMap,
        offset_positive: bool,
        half: i64,
        width: u32,
        first_col: u32,
    ) -> Option<()> {
        let u = 2 * first_col as i64 + 1 - width as i64;
        self.map = map;
        self.half = half;
        self.increasing = map.increasing();
        self.offset_positive = offset_positive;
        self.width = width;
        self.probe = match map {
            AxisMap::Lines { .. } => self.probe_by_crossings(u)?,
            _ => map.value(u)?,
        };
        self.last_line = None;
        self.stale = false;
        self.settle()
    }

    /// For a [`AxisMap::Lines`] row, a value with the floor and side that
    /// `x` has at pixel coordinate `u`, found from the crossings alone
    /// (those the walk then steps by, so the two agree): no depth and no
    /// division. The floor is tried where the last row had it, then
    /// searched by halving.
    fn probe_by_crossings(&self, u: i64) -> Option<i64> {
        let (
            increasing,
            AxisMap::Lines {
                u_step,
                origin,
                half_u,
            },
        ) = (self.increasing?, self.map)
        else {
            return None;
        };
        let half = self.half;
        // Where x(u) = X, less `origin`: compared with `at` as the crossing
        // is, `at + origin` against `X·u_step` (the same test, no
        // subtraction per line).
        let at = u.checked_mul(1 << 32)?.checked_add(origin)?;
        // Whether x(u) ≥ X, for X at `scaled` (x rises with u or falls).
        let at_least = |scaled: i64| {
            if increasing {
                at >= scaled
            } else {
                at <= scaled
            }
        };
        let beyond = |scaled: i64| if increasing { at > scaled } else { at < scaled };
        if !at_least(half_u.checked_neg()?) {
            return half.checked_neg()?.checked_sub(1); // below the table
        }
        if beyond(half_u) {
            return half.checked_add(1); // above it
        }
        // On the table: ⌊x⌋ is the largest line X with x ≥ X, in
        // [⌊−half⌋, ⌊half⌋].
        let line = |x: i32| Some(at_least(mul_i64_i32(u_step, x)?));
        let (mut lo, mut hi) = (
            i32::try_from((-half) >> 32).ok()?,
            i32::try_from(half >> 32).ok()?,
        );
        let guess = self.floor.clamp(lo, hi);
        if line(guess)? {
            if guess == hi || !line(guess + 1)? {
                (lo, hi) = (guess, guess);
            } else {
                lo = guess + 1;
            }
        } else {
            hi = guess - 1;
        }
        while lo < hi {
            let mid = lo + (hi - lo + 1) / 2;
            if line(mid)? {
                lo = mid;
            } else {
                hi = mid - 1;
            }
        }
        let floor = (lo as i64) << 32;
        // In the cell and on the table, on the side the walk goes from.
        Some(if increasing {
            floor.max(-half)
        } else {
            (floor + (1 << 32) - 1).min(half)
        })
    }

    /// Steps over the next breakpoint (call when `next_col` is reached).
    // (Out of line: inlined into the row walk, it costs the walk more in
    // registers than the call.)
    #[inline(never)]
    pub fn advance(&mut self) -> Option<()> {
        if let (true, Some(pos)) = (self.run > 0, self.pos.checked_add(self.pos_step)) {
            // From a checker line to the next, both strictly inside the
            // table: what `settle` would find, by one addition.
            self.run -= 1;
            self.floor += if self.increasing == Some(true) { 1 } else { -1 };
            self.pos = pos;
            self.next_col = if pos < 0 { 0 } else { (pos >> 33) as u32 };
            self.stale = true;
            return Some(());
        }
        self.advance_by_settle()
    }

    /// [`Axis::advance`] past the interior steps: the probe just past the
    /// breakpoint, settled.
    #[inline(never)]
    fn advance_by_settle(&mut self) -> Option<()> {
        let increasing = self.increasing?;
        self.sync(increasing);
        self.probe = if increasing {
            self.next_value.checked_add(1)?
        } else {
            self.next_value.checked_sub(1)?
        };
        self.settle()
    }

    /// After interior steps, the state they skipped: the probe just past the
    /// line crossed last (in the cell `floor`), the next line as the next
    /// breakpoint, and its `u*`, as the step-by-step walk had them.
    fn sync(&mut self, increasing: bool) {
        if !self.stale {
            return;
        }
        self.stale = false;
        let floor = (self.floor as i64) << 32;
        let (probe, next) = if increasing {
            (floor + 1, floor + (1 << 32))
        } else {
            (floor + (1 << 32) - 1, floor)
        };
        self.probe = probe;
        self.inside = true;
        self.next_value = next;
        self.last_line = Some((next, self.pos - self.bias(increasing)));
    }

    /// Sets `floor`, `inside` and the next breakpoint from `probe`.
    fn settle(&mut self) -> Option<()> {
        let probe = self.probe;
        self.floor = (probe >> 32) as i32;
        self.inside = -self.half <= probe && probe <= self.half;
        self.next_col = u32::MAX;
        self.run = 0;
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
        let u_star = self.crossing_u(value)?;
        let Some(u_star) = u_star else {
            // The row never reaches it.
            return Some(());
        };
        if value & 0xFFFF_FFFF == 0 {
            self.last_line = Some((value, u_star));
            if let AxisMap::Lines { u_step, .. } = self.map {
                let step = if increasing {
                    Some(u_step)
                } else {
                    u_step.checked_neg()
                };
                let pos = u_star.checked_add(self.bias(increasing));
                if let (Some(step), Some(pos)) = (step, pos) {
                    self.run = self.interior_run(value >> 32, increasing);
                    (self.pos, self.pos_step) = (pos, step);
                }
            }
        }
        self.next_col = self.col_past(u_star, increasing);
        Some(())
    }

    /// How many steps from checker line `line` on stay on interior lines
    /// (strictly inside `±half`, as both ends of each step must be):
    /// `n_max − line` rising, `line + n_max` falling, with `n_max` the
    /// largest integer under `half`; 0 if `line` itself is not interior.
    fn interior_run(&self, line: i64, increasing: bool) -> u32 {
        let n_max = (self.half - 1) >> 32;
        if line < -n_max || line > n_max {
            return 0;
        }
        let run = if increasing {
            n_max - line
        } else {
            line + n_max
        };
        u32::try_from(run).unwrap_or(u32::MAX)
    }

    /// `(W − 1)·2³² + 2³³`, less one where x rises: [`Axis::col_past`] of
    /// `u*` is `(u* + bias) >> 33` (`⌈(u* + W − 1)/2⌉`, or
    /// `⌊(u* + W − 1)/2⌋ + 1`) while that is not below 0.
    fn bias(&self, increasing: bool) -> i64 {
        (((self.width as i64) - 1) << 32) + (1 << 33) - i64::from(increasing)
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

    /// `u*` of breakpoint `value`: one addition from the last integer
    /// breakpoint when the map is linear, else [`AxisMap::crossing`].
    fn crossing_u(&self, value: i64) -> Option<Option<i64>> {
        if let (AxisMap::Lines { u_step, .. }, Some((line, u_line))) = (self.map, self.last_line) {
            if value == line + (1 << 32) {
                return Some(u_line.checked_add(u_step));
            }
            if value == line - (1 << 32) {
                return Some(u_line.checked_sub(u_step));
            }
        }
        self.map.crossing(value, self.offset_positive, self.half)
    }
}

#[cfg(test)]
mod tests {
    use super::{Axis, AxisMap};
    use crate::xorshift::xorshift64;

    /// A random `u_step` (Q32: `2⁶⁴/slope`, the slope under 2^(bits − 3)
    /// in size, rising or falling as `case` is even or odd) and a table's
    /// half extent (Q32, 0.5 to 12, an integer one case in five).
    fn random_axis(random: &mut impl FnMut() -> u64, case: u32, bits: u32) -> Option<(i64, i64)> {
        let slope =
            (random() % (1 << bits)) as i64 * if case.is_multiple_of(2) { 1 } else { -1 } / 8;
        if slope == 0 {
            return None;
        }
        let u_step = ((1i128 << 64) / slope as i128) as i64;
        let half = (random() % (12 << 32)) as i64 + (1 << 31);
        let half = if case.is_multiple_of(5) {
            half & !0xFFFF_FFFF
        } else {
            half
        };
        Some((u_step, half.max(1 << 31)))
    }

    /// The walk with interior steps (`run`) against the same walk made by
    /// `settle` alone at every breakpoint: the same cells, sides and
    /// columns, breakpoint after breakpoint.
    #[test]
    fn interior_steps_walk_as_settle_does() {
        let mut random = xorshift64(0x9E37_79B9_7F4A_7C15);
        let (mut steps, mut interior_steps) = (0, 0);
        for case in 0..5_000 {
            let width = 240;
            // x from −16 to 16 across the row, either way; cells of 2 to
            // 100 pixels; a table of half-size 0.5 to 12.
            let Some((u_step, half)) = random_axis(&mut random, case, 32) else {
                continue;
            };
            let c = (random() % (32 << 32)) as i64 - (16 << 32);
            let q32 = |a: i64, b: i64| i64::try_from((a as i128 * b as i128) >> 32).ok();
            let (Some(origin), Some(half_u)) = (q32(c, u_step), q32(half, u_step)) else {
                continue;
            };
            let map = AxisMap::Lines {
                u_step,
                origin,
                half_u,
            };
            let (Some(mut fast), Some(mut slow)) = (
                Axis::new(map, true, half, width, 0),
                Axis::new(map, true, half, width, 0),
            ) else {
                continue;
            };
            slow.run = 0;
            while fast.next_col < width {
                assert_eq!(
                    (fast.floor, fast.inside, fast.next_col),
                    (slow.floor, slow.inside, slow.next_col),
                    "case {case}"
                );
                let (a, b) = (fast.advance(), slow.advance());
                slow.run = 0;
                assert_eq!(a.is_some(), b.is_some());
                if a.is_none() {
                    break;
                }
                steps += 1;
                interior_steps += u32::from(fast.stale);
            }
            assert_eq!(
                (fast.floor, fast.inside, fast.next_col),
                (slow.floor, slow.inside, slow.next_col)
            );
        }
        assert!(steps > 10_000, "only {steps} breakpoints walked");
        assert!(
            interior_steps > 5_000,
            "only {interior_steps} interior steps"
        );
    }

    /// `probe_by_crossings` against the exact `x = (u + origin)/u_step`
    /// of the same map: the same floor and side of the table, wherever `x`
    /// is not within a few units of a breakpoint; from any previous floor.
    #[test]
    fn crossings_give_the_floor_and_side_of_x() {
        let mut random = xorshift64(0x2545_F491_4F6C_DD1D);
        let mut checked = 0;
        for case in 0..20_000 {
            let Some((u_step, half)) = random_axis(&mut random, case, 34) else {
                continue;
            };
            let origin = (random() % (1 << 44)) as i64 - (1 << 43);
            let half_u = ((half as i128 * u_step as i128) >> 32) as i64;
            let map = AxisMap::Lines {
                u_step,
                origin,
                half_u,
            };
            let Some(mut axis) = Axis::new(map, true, half, 240, 0) else {
                continue;
            };
            axis.floor = (random() % 41) as i32 - 20;
            let u = (random() % 480) as i64 - 240;
            let Some(probe) = axis.probe_by_crossings(u) else {
                continue;
            };
            // x in Q32 from u* = x·u_step − origin.
            let x = ((((u as i128) << 32) + origin as i128) << 32) / u_step as i128;
            let near = |value: i128| (x - value).abs() < 1 << 8;
            let lines = [
                half as i128,
                -half as i128,
                x >> 32 << 32,
                (x >> 32 << 32) + (1 << 32),
            ];
            if lines.into_iter().any(near) {
                continue;
            }
            let inside = -half as i128 <= x && x <= half as i128;
            assert_eq!(
                -half <= probe && probe <= half,
                inside,
                "case {case}: x {x}, probe {probe}"
            );
            if inside {
                assert_eq!(
                    (probe >> 32) as i128,
                    x >> 32,
                    "case {case}: x {x}, probe {probe}"
                );
            }
            checked += 1;
        }
        assert!(checked > 10_000, "only {checked} cases");
    }
}
