//! `A = D·D` at a pixel as a column's part plus a row's, for the pixel
//! loops: a table lookup and an addition instead of a stepped quadratic.
//!
//! `A(u, v) = uu·u² + uv·u·v + vv·v² + u_·u + v_·v + c` does not depend on
//! the sphere. For a camera basis that is orthonormal (the forward vector
//! against the row and column steps, and those two against each other) the
//! cross term `uv` is 0 in exact arithmetic and rounding-level in the
//! forms; so `A` is `P(u) + Q(v)` with
//!
//! - `P(u) = A(u, 0) = uu·u² + u_·u + c`, one value per column, made once
//!   per draw (on frames wider than [`LINE_PIXELS`], a window of that many
//!   columns, made again where a sphere's run falls outside it), and
//! - `Q(v) = vv·v² + v_·v`, one value per row,
//!
//! and what is left out, `uv·u·v`, is bounded once per frame
//! ([`AForms::new`]). So `A` is not in the pixel loop's stepped state
//! (three words fewer of it), nor in each sphere's row set-up.
//!
//! # Error
//! Both parts are walked by [`PolyRows`] in Q57 (far under a Q30 unit of
//! drift, see there), rounded to the nearest Q30 unit and then to the
//! nearest Q15 unit, the format the pixel loop's key divides by: so a
//! pixel's `A` is within `1 + 2⁻¹⁴` Q15 units (2⁻¹⁵ in all, where a cut to
//! Q15 of an exact `A` is within one unit too) plus the cross term, which
//! `AForms::new` keeps under [`CROSS_LIMIT_Q64`] (2⁻¹⁴; 0 for `table`). As
//! `A ≥ 1` and `|n·L| ≤ 1`, that moves `n·L = num/A` by at most as much
//! ([`sphere_row`](crate::scan::sphere_row) has the whole budget). Adding the
//! parts in Q15, not cutting their Q30 sum, saves the pixel loop a shift.

use crate::arith::wide::checked_mul_i128_i32;
use crate::display::scanline::LINE_PIXELS;
use crate::model::camera::Basis;
use crate::scan::conic::{Conic, Lin};
use crate::scan::sphere_row::{narrow, PolyRows};
use fixed::types::I32F32;

/// The ray direction `D = F + u·step_col + v·step_row` of `basis`, per
/// component, as linear forms of the pixel coordinates (Q32).
pub(crate) fn directions(basis: &Basis<I32F32>) -> [Lin; 3] {
    let bits = |x: I32F32| x.to_bits();
    let dir = |f: I32F32, c: I32F32, r: I32F32| Lin {
        c: bits(f),
        u: bits(c),
        v: bits(r),
    };
    let (f, sc, sr) = (basis.forward, basis.step_col, basis.step_row);
    [
        dir(f.x, sc.x, sr.x),
        dir(f.y, sc.y, sr.y),
        dir(f.z, sc.z, sr.z),
    ]
}

/// `A = D·D` as a form (Q64), exact.
pub(crate) fn a_form(d: &[Lin; 3]) -> Option<Conic> {
    Conic::sum_of_squares(d)
}

/// The largest cross term `|uv·u·v|` a frame may leave out, Q64: 2⁻¹⁴.
///
/// `uv = 2·step_col·step_row` is the rounding of the basis vectors (each
/// component within 2⁻³² of an orthonormal basis scaled by `h/H`, with
/// `h = tan(fov/2)`), about `(h/H)·2⁻²⁹` at most, and `|u·v| < W·H`, so
/// the term is about `h·W·2⁻²⁹` at most: 2⁻¹⁵ for 4096 columns at 150°.
/// The tests find at most 2⁻¹⁶·⁴ over random cameras, and none for
/// `table` (its column step is the x axis exactly).
const CROSS_LIMIT_Q64: i128 = 1 << 50;

/// The pixel loops' bound on `A` in Q15: `A < 2 − 2⁻¹²` as the loops
/// need it ([`sphere_row`](crate::scan::sphere_row): `A·n·L` and the chord
/// stay under 2 in size), with 4 units to spare for the parts' rounding
/// and the cross term (each pixel's `A` is within `3 + 2⁻¹⁴` units).
pub(crate) const A_LIMIT_Q15: i32 = (1 << 16) - 8 - 4;

/// `A`'s two parts as forms.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AForms {
    /// `P(u) = A(u, 0)`.
    cols: Conic,
    /// Whether `P(u)` is under 32 on every column, so that its walk in
    /// Q57 never wraps and a column whose `P` leaves `u16` in Q15 can be
    /// kept as `u16::MAX` (past [`A_LIMIT_Q15`]: no run through it takes
    /// the pixel loops).
    saturates: bool,
    /// `Q(v) = A(0, v) − c`.
    rows: Conic,
}

impl AForms {
    /// The parts of `a` for a `width × height` frame; `None` if its cross
    /// term can exceed [`CROSS_LIMIT_Q64`] on the frame or a part does not
    /// fit [`PolyRows`] (the frame then takes the exact path).
    pub fn new(a: &Conic, (width, height): (u32, u32)) -> Option<Self> {
        // |u| ≤ W − 1 and |v| ≤ H − 1, each under 2¹³: the product fits.
        let corner = i32::try_from((width.max(1) - 1) * (height.max(1) - 1)).ok()?;
        if checked_mul_i128_i32(a.uv, corner)?.unsigned_abs() >= CROSS_LIMIT_Q64 as u128 {
            return None;
        }
        let zero = Conic {
            uu: 0,
            uv: 0,
            vv: 0,
            u: 0,
            v: 0,
            c: 0,
        };
        // P is convex: its largest value is at the first or last column.
        let edge = i32::try_from(width.max(1) - 1).ok()?;
        let p_at = |u: i32| {
            let uu = checked_mul_i128_i32(a.uu, u.checked_mul(u)?)?;
            uu.checked_add(checked_mul_i128_i32(a.u, u)?)?
                .checked_add(a.c)
        };
        let saturates = [-edge, edge]
            .into_iter()
            .all(|u| p_at(u).is_some_and(|p| p < 32 << 64));
        let forms = Self {
            saturates,
            cols: Conic {
                uu: a.uu,
                u: a.u,
                c: a.c,
                ..zero
            },
            rows: Conic {
                vv: a.vv,
                v: a.v,
                ..zero
            },
        };
        (PolyRows::fits(&forms.cols) && PolyRows::fits(&forms.rows)).then_some(forms)
    }

    /// The rows' part walked from row coordinate `v0` down
    /// ([`PolyRows::next`] gives `Q(v)` in Q57 as its value).
    pub fn rows(&self, v0: i32) -> PolyRows {
        PolyRows::new(&self.rows, (0, v0))
    }
}

/// `Q(v)` in Q15, to the nearest, from the rows' walk at this row (then
/// stepped to the next row); `None` if it does not fit an `i32`. (Out of
/// line: inlined into the row walk, it would take registers from the
/// rest.)
#[inline(never)]
pub(crate) fn row_part(rows: &mut PolyRows) -> Option<i32> {
    narrow(rows.next(0).0).map(to_q15)
}

/// Q30 to the nearest Q15 (`x` under 2³¹ − 2¹⁴ in size, so no wrap).
fn to_q15(x: i32) -> i32 {
    (x + (1 << 14)) >> 15
}

/// `to_q15(narrow(x))` (Q57 to the nearest Q30, that to the nearest Q15)
/// in one step, where it is a `u16`: `⌊(⌊(x + 2²⁶)/2²⁷⌋ + 2¹⁴)/2¹⁵⌋ =
/// ⌊(x + 2²⁶ + 2⁴¹)/2⁴²⌋`, as nested floors of integer quotients are one
/// floor. A `u16` there is a Q30 value `narrow` gives and `to_q15` takes
/// without a wrap; where the sum wraps (within 2⁴² of `i64::MAX`) it is
/// negative, and refused, as `narrow` refuses that `x`.
fn q57_to_q15(x: i64) -> Option<u16> {
    u16::try_from(x.wrapping_add((1 << 26) + (1 << 41)) >> 42).ok()
}

/// `P(u)` of one window of columns, Q15.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AColumns {
    /// Each column's `P(u)`: a `u16` (`0 ≤ P(u) ≤ A < 2` on a frame the
    /// pixel loop takes), half the stack of an `i32`'s 1,280 bytes.
    values: [u16; LINE_PIXELS],
    /// The window's first column and its length (none made: `u32::MAX`
    /// and 0, so that no column is in it).
    start: u32,
    len: u32,
    /// The least and the largest of the window's values (for the pixel
    /// loop's clamp test).
    least: i32,
    most: i32,
}

impl Default for AColumns {
    fn default() -> Self {
        Self {
            values: [0; LINE_PIXELS],
            start: u32::MAX,
            len: 0,
            least: 0,
            most: 0,
        }
    }
}

impl AColumns {
    /// Makes the table hold the `len` columns from `col` of a
    /// `width`-pixel frame, unless it already does: a window of up to
    /// [`LINE_PIXELS`] columns, from a quarter of that left of `col` (so
    /// that the next rows' runs, which start near it, find theirs), or from
    /// `col` for a longer run, and never past the frame's end. On frames up
    /// to [`LINE_PIXELS`] wide the window is the whole row, made once a
    /// draw; on wider ones, once for each run outside the last window (the
    /// table is not remade for columns no sphere needs). If a value does
    /// not fit an `i32`, none is made.
    #[inline(always)]
    pub fn cover(&mut self, forms: &AForms, (col, len): (u32, usize), width: u32) {
        let offset = col.wrapping_sub(self.start) as usize;
        if offset.saturating_add(len) > self.len as usize {
            self.cover_from(forms, (col, len), width);
        }
    }

    /// [`cover`](Self::cover) where the window misses the run: the
    /// window's start. (Out of line, as the walk's registers are busy.)
    #[inline(never)]
    fn cover_from(&mut self, forms: &AForms, (col, len): (u32, usize), width: u32) {
        let margin = LINE_PIXELS / 4;
        let from = if len + margin <= LINE_PIXELS {
            col.saturating_sub(margin as u32)
        } else {
            col
        };
        let last_start = width.saturating_sub(LINE_PIXELS as u32);
        self.make_from(forms, from.min(last_start), width);
    }

    /// The table's columns' `P(u)` from `start`, walked by its forward
    /// differences in Q57, as [`PolyRows`] walks a row; none if a value
    /// leaves `u16` in Q15 (the pixels then take the exact path).
    fn make_from(&mut self, forms: &AForms, start: u32, width: u32) {
        // None made until the walk succeeds (`get` then finds nothing).
        (self.start, self.len) = (u32::MAX, 0);
        let len = width.saturating_sub(start).min(LINE_PIXELS as u32);
        let u0 = (2 * start as i32).wrapping_add(1 - width as i32);
        let (mut value, mut du, duu) = PolyRows::new(&forms.cols, (u0, 0)).along_row();
        let (mut least, mut most) = (i32::MAX, i32::MIN);
        let Some(slots) = self.values.get_mut(..len as usize) else {
            return;
        };
        for slot in slots {
            let at = match (q57_to_q15(value), forms.saturates) {
                (Some(at), _) => at,
                (None, true) => u16::MAX,
                (None, false) => return,
            };
            *slot = at;
            let at = i32::from(at);
            (least, most) = (least.min(at), most.max(at));
            value = value.wrapping_add(du);
            du = du.wrapping_add(duu);
        }
        (self.start, self.len, self.least, self.most) = (start, len, least, most);
    }

    /// `P(u)` for the `len` columns from `col` (inside the window made),
    /// Q15, if `A = P(u) + q_row` is under [`A_LIMIT_Q15`] on all of them
    /// (`None` if not: the pixel loops need `A < 2`, which a wide lens or
    /// panel passes toward the frame's corners). `P` is convex, so its
    /// largest value on the run is at one of its ends.
    #[inline(always)]
    pub fn get(&self, col: u32, len: usize, q_row: i32) -> Option<&[u16]> {
        let offset = col.wrapping_sub(self.start) as usize;
        let end = offset.checked_add(len)?;
        if end > self.len as usize {
            return None;
        }
        let values = self.values.get(offset..end)?;
        // (`u16`s plus `|q_row| < 2¹⁶`: no wrap.)
        let below = |value: Option<&u16>| {
            value.is_none_or(|&value| i32::from(value).wrapping_add(q_row) < A_LIMIT_Q15)
        };
        (below(values.first()) && below(values.last())).then_some(values)
    }

    /// Whether `A = P(u) + q_row` (Q15) is in [1, 2) on every column of
    /// the window, so that the pixel loop's key needs no clamp.
    #[inline(always)]
    pub fn at_least_one(&self, q_row: i32) -> bool {
        // The parts are `u16`s and `|q_row| < 2¹⁶` (Q30 in an i32, to
        // Q15): the sums fit an `i32`. (Wrapping only so that no check is
        // compiled in.)
        let (least, most) = (
            self.least.wrapping_add(q_row),
            self.most.wrapping_add(q_row),
        );
        least >= 1 << 15 && most < 1 << 16
    }
}

#[cfg(test)]
mod tests {
    use super::{
        a_form, directions, q57_to_q15, row_part, to_q15, AColumns, AForms, A_LIMIT_Q15,
        CROSS_LIMIT_Q64,
    };
    use crate::display::scanline::LINE_PIXELS;
    use crate::model::camera::Basis;
    use crate::model::camera::Camera;
    use crate::model::vec3::Vec3;
    use crate::scan::conic::Conic;
    use crate::scan::sphere_row::narrow;
    use crate::xorshift::xorshift64;
    use fixed::types::I16F16;

    /// A random `A`-like form: `c` near 1, `uu` and `vv` positive, the
    /// rest small, all Q64 (for frames up to 1024 pixels a side, `A`
    /// stays under 2).
    fn random_form(random: &mut impl FnMut() -> u64) -> Conic {
        let small = |x: u64, bits: u32| (x % (1 << bits)) as i128 - (1 << (bits - 1));
        Conic {
            uu: (random() % (1 << 42)) as i128,
            uv: small(random(), 24),
            vv: (random() % (1 << 42)) as i128,
            u: small(random(), 40),
            v: small(random(), 40),
            c: (1i128 << 64) + small(random(), 50),
        }
    }

    /// The form at pixel coordinates `(u, v)`, exactly (Q64).
    fn exact(a: &Conic, (u, v): (i128, i128)) -> i128 {
        a.uu * u * u + a.uv * u * v + a.vv * v * v + a.u * u + a.v * v + a.c
    }

    /// Each column's part plus each row's is the exact form at the pixel
    /// within the stated bound (a Q15 unit, 2⁻¹⁴ of one more for the Q30
    /// steps, and the cross term, which is under its limit), checked at
    /// every pixel of random frames; each chunk's least value is its
    /// least.
    #[test]
    fn q57_to_q15_is_both_roundings() {
        // The two steps, the second in i64 (no wrap), where both give a u16.
        let two_steps = |x: i64| {
            let q30 = narrow(x)?;
            u16::try_from((i64::from(q30) + (1 << 14)) >> 15).ok()
        };
        let mut random = xorshift64(0x2545_F491_4F6C_DD1D);
        for _ in 0..200_000 {
            // Around the values a frame has (Q57 of 0 to 2) and beyond.
            let x = (random() as i64) >> (random() % 64);
            assert_eq!(q57_to_q15(x), two_steps(x), "{x}");
        }
        // Each rounding's edges, both ends of u16 and of i64.
        let edges = [
            0,
            1 << 26,
            1 << 41,
            (1 << 41) + (1 << 26),
            65_535 << 42,
            65_536 << 42,
        ];
        for edge in edges {
            for x in [edge - 1, edge, edge + 1, -edge - 1, -edge, -edge + 1] {
                assert_eq!(q57_to_q15(x), two_steps(x), "{x}");
            }
        }
        for x in [i64::MAX, i64::MAX - (1 << 41), i64::MIN, i64::MIN + 1] {
            assert_eq!(q57_to_q15(x), two_steps(x), "{x}");
        }
        // Where to_q15 applies, the same as it.
        assert_eq!(q57_to_q15(3 << 56), Some(to_q15(3 << 29) as u16));
    }

    #[test]
    fn parts_are_a_within_their_bound() {
        let mut random = xorshift64(0x2545_F491_4F6C_DD1D);
        let mut checked = 0;
        for case in 0..120 {
            let a = random_form(&mut random);
            let (width, height) = (100 + case % 600, 80 + case % 170);
            let forms = AForms::new(&a, (width, height)).expect("a small cross term");
            let mut table = AColumns::default();
            let mut rows = forms.rows(height as i32 - 1);
            for row in 0..height {
                let v = height as i128 - 2 * row as i128 - 1;
                let q_row = row_part(&mut rows).expect("a small form fits");
                for start in (0..width).step_by(LINE_PIXELS) {
                    let count = (width - start).min(LINE_PIXELS as u32) as usize;
                    table.cover(&forms, (start, count), width);
                    let values = table.get(start, count, 0).expect("made");
                    assert_eq!(
                        Some(table.least),
                        values.iter().min().map(|&x| i32::from(x))
                    );
                    let all = values.iter().all(|&x| {
                        let a15 = x as i64 + q_row as i64;
                        (1 << 15..1 << 16).contains(&a15)
                    });
                    assert_eq!(table.at_least_one(q_row), all);
                    for (col, &value) in (start..).zip(values) {
                        let u = 2 * col as i128 + 1 - width as i128;
                        let got = (value as i128 + q_row as i128) << 49;
                        let cross = (a.uv * u * v).abs();
                        assert!(cross < CROSS_LIMIT_Q64);
                        let error = (got - exact(&a, (u, v))).abs();
                        assert!(
                            error <= (1 << 49) + (1 << 35) + cross,
                            "case {case} ({col}, {row}): {error}"
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 2_000_000, "only {checked} pixels");
    }

    /// Cameras the scene type allows keep the cross term under half its
    /// limit, so that no frame is sent to the exact path by it: any field
    /// of view, roll and direction, frames up to 4096 pixels a side (the
    /// largest of 30,000 is 2⁴⁷·⁶ in Q64, at 4096 columns and 150°).
    #[test]
    fn cameras_keep_the_cross_term_small() {
        let mut random = xorshift64(0x5DEE_CE66_D1CE_4E5B);
        let mut coordinate = move || (random() % (40 << 16)) as i64 - (20 << 16);
        let mut worst = 0u128;
        for case in 0..30_000 {
            let point = |c: &mut dyn FnMut() -> i64| {
                Vec3::new(
                    I16F16::from_bits(c() as i32),
                    I16F16::from_bits(c() as i32),
                    I16F16::from_bits(c() as i32),
                )
            };
            let (eye, target, up) = (
                point(&mut coordinate),
                point(&mut coordinate),
                point(&mut coordinate),
            );
            let fov = I16F16::from_bits((1 + case % 150) << 16);
            let camera = Camera::new(eye, target, up, fov);
            if camera.validate().is_err() {
                continue;
            }
            let (width, height) =
                [(240, 240), (4096, 256), (256, 4096), (4096, 4096)][case as usize % 4];
            let Some(basis) = Basis::new(&camera, width, height) else {
                continue;
            };
            let a = a_form(&directions(&basis)).expect("fits");
            let corner = ((width - 1) * (height - 1)) as i128;
            worst = worst.max((a.uv * corner).unsigned_abs());
        }
        assert!(worst < CROSS_LIMIT_Q64 as u128 >> 1, "{worst}");
    }

    /// The standard scene's frame has no cross term at all: its camera
    /// looks along the y–z plane, so its column step is the x axis and
    /// the row step has no x component, exactly.
    #[test]
    fn the_standard_frame_has_no_cross_term() {
        let camera = *crate::model::scenes::table().camera();
        let basis = Basis::new(&camera, 240, 240).expect("valid");
        let a = a_form(&directions(&basis)).expect("fits");
        assert_eq!(a.uv, 0);
    }

    /// A cross term over the limit sends the frame to the exact path.
    #[test]
    fn a_large_cross_term_is_refused() {
        let mut random = xorshift64(7);
        let mut a = random_form(&mut random);
        a.uv = CROSS_LIMIT_Q64 / (239 * 239) + 1;
        assert!(AForms::new(&a, (240, 240)).is_none());
        a.uv = -a.uv;
        assert!(AForms::new(&a, (240, 240)).is_none());
        a.uv = CROSS_LIMIT_Q64 / (239 * 239) - 1;
        assert!(AForms::new(&a, (240, 240)).is_some());
    }

    /// A run's columns are always covered; the window is the whole row on
    /// a narrow frame, and on a wide one starts a quarter buffer left of
    /// the run (or at it, for a long run), never past the frame's end, and
    /// is not remade for a run inside it.
    #[test]
    fn windows_cover_each_run() {
        let mut random = xorshift64(11);
        let a = random_form(&mut random);
        let narrow = AForms::new(&a, (240, 100)).expect("fits");
        let mut table = AColumns::default();
        assert_eq!(table.get(0, 1, 0), None);
        table.cover(&narrow, (100, 10), 240);
        assert_eq!((table.start, table.len), (0, 240));
        let wide = AForms::new(&a, (1000, 100)).expect("fits");
        let mut table = AColumns::default();
        for (run, window) in [
            ((330, 10), (250, 320)),
            ((300, 200), (250, 320)), // inside: not remade
            ((600, 10), (520, 320)),
            ((100, 300), (100, 320)), // long: from the run
            ((950, 50), (680, 320)),  // at the end
            ((0, 5), (0, 320)),
        ] {
            table.cover(&wide, run, 1000);
            assert_eq!((table.start, table.len), window, "{run:?}");
            let values = table.get(run.0, run.1, 0).expect("covered");
            assert_eq!(values.len(), run.1);
        }
        assert_eq!(table.get(320, 1, 0), None);
        // The values are the walk's from wherever the window starts.
        let mut other = AColumns::default();
        other.cover(&wide, (5, 1), 1000);
        table.cover(&wide, (330, 10), 1000);
        assert_eq!(other.get(250, 10, 0), table.get(250, 10, 0));
        // A window that cannot be made leaves none: no stale values.
        let mut huge = wide;
        huge.cols.c = 1 << 69; // 2⁵ in value: no Q30 `i32` holds it
        table.cover(&huge, (900, 10), 1000);
        assert_eq!(table.get(900, 10, 0), None);
        assert_eq!(table.get(0, 1, 0), None);
        assert_eq!(table.get(330, 10, 0), None);
        // Nor does one with a value outside `u16` in Q15 (here below 0).
        let mut negative = wide;
        negative.cols.c = -(1 << 64);
        table.cover(&wide, (330, 10), 1000);
        assert!(table.get(330, 10, 0).is_some());
        table.cover(&negative, (900, 10), 1000);
        assert_eq!(table.get(900, 10, 0), None);
        assert_eq!(table.get(330, 10, 0), None);
    }

    /// A run is given its columns' parts only where `A = P(u) + q_row` is
    /// under the limit at both its ends; a column whose `P` leaves `u16`
    /// is kept past the limit on a frame whose `P` stays under 32.
    #[test]
    fn runs_past_the_limit_get_no_parts() {
        // A = 1 + u²/2·239⁻² + v²/2·99⁻²: 1.5 at the side edges.
        let a = Conic {
            uu: (1 << 63) / (239 * 239),
            uv: 0,
            vv: (1 << 63) / (99 * 99),
            u: 0,
            v: 0,
            c: 1 << 64,
        };
        let forms = AForms::new(&a, (240, 100)).expect("fits");
        let mut table = AColumns::default();
        table.cover(&forms, (0, 240), 240);
        let values = table.get(0, 240, 0).expect("covered").to_vec();
        for (first, len) in [(0, 240), (10, 1), (100, 37)] {
            let ends = [values[first], values[first + len - 1]];
            let most = i32::from(ends[0].max(ends[1]));
            let under = A_LIMIT_Q15 - 1 - most;
            assert!(table.get(first as u32, len, under).is_some());
            assert_eq!(table.get(first as u32, len, under + 1), None);
        }
        // P over 2 from some column on: those columns saturate.
        // Raised so that half way between its least and largest, P is 2.
        let (least, most) = (values.iter().min(), values.iter().max());
        let (least, most) = (*least.expect("made"), *most.expect("made"));
        assert!(most - least > 100, "{least} {most}");
        let middle = (i32::from(least) + i32::from(most)) / 2;
        let mut over = a;
        over.c += i128::from((1 << 16) - middle) << 49;
        let wide = AForms::new(&over, (240, 100)).expect("fits");
        assert!(wide.saturates);
        let mut table = AColumns::default();
        table.cover(&wide, (0, 240), 240);
        let saturated = (0..240)
            .filter(|&col| table.get(col, 1, 0).is_none())
            .count();
        assert!(saturated > 0 && saturated < 240, "{saturated}");
    }
}
