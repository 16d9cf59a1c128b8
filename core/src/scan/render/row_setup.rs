//! The fast path's per-row set-up: every conic stepped to the row, each
//! sphere's span solved and its pixel state made, the table's row walk.

use super::row_walk::{RowWalk, SphereRow};
use super::{Fast, Silhouette};
use crate::scan::column_a::row_part;
use crate::scan::conic::{Overflow, RowSpan, SpanRows};
use crate::scan::shadow_test::Receiver;
use crate::scan::sky::SkyRows;
use crate::scan::sphere_row::{Beside, PaddedRun, PolyRows, SphereForms, SphereRows, SphereStep};
use crate::scan::table_row::TableRow;
use crate::trace::exact::ExactRenderer;

impl<const N: usize> Fast<N> {
    /// Every conic's spans, and the sky, from row `row` on.
    // Out of line: once a draw, and inlined, its temporaries (the walks'
    // i128 start values) would add to the row loop's stack.
    #[inline(never)]
    pub(super) fn steppers(&self, exact: &ExactRenderer<N>, row: u32) -> Option<Steppers<N>> {
        let v0 = exact.size.height as i32 - 2 * row as i32 - 1;
        // The walks of `g` start at column 0.
        let u0 = 1 - exact.size.width as i32;
        let mut steppers = Steppers {
            sky: SkyRows::new(exact.zenith, exact.horizon, exact.size.height, row),
            silhouettes: [Ok(SpanRows::default()); N],
            polys: [SphereRows::default(); N],
            axis_polys: [[SphereRows::default(); 2]; N],
            a_rows: self.a_parts.rows(v0),
            shadows: [Ok(SpanRows::default()); N],
        };
        let spheres = steppers.silhouettes.iter_mut().zip(&mut steppers.polys);
        for ((slot, polys), silhouette) in spheres.zip(&self.silhouettes) {
            if let Some(silhouette) = silhouette {
                *slot = silhouette.spans.rows(v0, exact.size.height);
                *polys = SphereRows::new(&silhouette.forms, (u0, v0));
            }
        }
        if self.receivers > 0 {
            self.axis_walks(&mut steppers.axis_polys, (u0, v0));
        }
        for (slot, shadow) in steppers.shadows.iter_mut().zip(&self.shadows) {
            if let Some(spans) = shadow {
                *slot = spans.rows(v0, exact.size.height);
            }
        }
        Some(steppers)
    }

    /// Each sphere across the plane of the eye on row `v`: its columns,
    /// to be traced, into its slot of `walk`.
    #[inline(never)]
    fn straddle_rows(&self, v: i32, width: u32, walk: &mut RowWalk<N>) {
        for straddle in self.straddlers.iter().flatten() {
            if let Some(slot) = walk.spheres.get_mut(straddle.slot) {
                *slot = straddle.cols(v, width).map(|(first, end)| SphereRow {
                    index: straddle.index,
                    first,
                    end,
                    step: Err(Overflow),
                    #[cfg(feature = "materials")]
                    glint: None,
                });
            }
        }
    }

    /// The receivers' axis walks ([`Steppers::axis_polys`]) from pixel
    /// coordinate `u0` of row coordinate `v0`. (Out of line: once a draw,
    /// and unrolled into [`steppers`](Self::steppers) it took 5 KB.)
    #[inline(never)]
    fn axis_walks(&self, axis_polys: &mut [[SphereRows; 2]; N], at: (i32, i32)) {
        for (silhouette, axis_polys) in self.silhouettes.iter().zip(axis_polys) {
            let Some(Silhouette {
                receiver: Some(receiver),
                ..
            }) = silhouette
            else {
                continue;
            };
            for (rows, forms) in axis_polys.iter_mut().zip(&receiver.axes) {
                *rows = SphereRows::new(forms, at);
            }
        }
    }

    /// Row `row`'s spans and table walk into `walk`, or `None` to trace
    /// it per pixel; steps `steppers` to the next row.
    pub(super) fn row(
        &self,
        exact: &ExactRenderer<N>,
        row: u32,
        steppers: &mut Steppers<N>,
        walk: &mut RowWalk<N>,
    ) -> Option<()> {
        let size = exact.size;
        let v = size.height as i32 - 2 * row as i32 - 1;
        // The sky's colour only where a row may show it (made up then).
        steppers.sky.skip();
        // Every conic steps to the next row, whatever happens to this one
        // (each sphere index is in `order` once): a failed one sends the
        // row to the exact path only after all have stepped.
        // (A frame without shadow tests takes a loop without them.)
        let (mut failed, q_row) = match self.receivers {
            0 => self.sphere_rows::<false>(v, size.width, steppers, walk),
            _ => self.sphere_rows::<true>(v, size.width, steppers, walk),
        };
        if q_row.is_none() {
            steppers.a_rows.skip();
        }
        if self.any_straddler {
            self.straddle_rows(v, size.width, walk);
        }
        // The row's shadow spans, the empty ones left out.
        walk.shadow_count = 0;
        let shadows = self.shadows.iter().zip(&mut steppers.shadows);
        for (index, (shadow, stepper)) in shadows.enumerate() {
            if shadow.is_none() {
                continue;
            }
            match stepper.as_mut().map_err(|e| *e).and_then(SpanRows::next) {
                Ok(Some(span)) => {
                    let mut cols = span.cols(size.width, 0);
                    if let (true, Some(Some(side))) = (self.any_side, self.shadow_sides.get(index))
                    {
                        cols = side.clip(cols, v, size.width);
                    }
                    if cols.0 >= cols.1 {
                        continue;
                    }
                    if let Some(slot) = walk.shadows.get_mut(walk.shadow_count) {
                        *slot = cols;
                        walk.shadow_count += 1;
                    }
                }
                Ok(None) => {}
                Err(_) => failed = true,
            }
        }
        if failed {
            return None;
        }
        match (&self.table, &mut walk.table) {
            (Some(forms), Some(table)) => table.update(forms, v)?,
            (Some(forms), table) => *table = Some(TableRow::new(forms, v, size.width)?),
            _ => {}
        }
        // Where the table fills the row, no pixel shows the sky, and
        // `walk.sky` (the last colour taken) goes unused.
        if !walk.table.as_ref().is_some_and(TableRow::fills_row) {
            walk.sky = steppers.sky.last_skipped();
        }
        Some(())
    }
    /// [`row`](Self::row)'s spheres: each one's state on row `v` into its
    /// slot of `walk`, every walk stepped to the next row; whether the row
    /// must be traced per pixel, and `A`'s part for the row if a sphere
    /// took it. `TESTS`: whether any sphere has shadow tests.
    #[inline(always)]
    fn sphere_rows<const TESTS: bool>(
        &self,
        v: i32,
        width: u32,
        steppers: &mut Steppers<N>,
        walk: &mut RowWalk<N>,
    ) -> (bool, Option<Option<i32>>) {
        let mut failed = false;
        // A's part for the row, taken when a sphere first needs it.
        let mut q_row = None;
        for (slot, &index) in walk.spheres.iter_mut().zip(&self.order) {
            *slot = None;
            let (Some(Some(silhouette)), Some(Ok(stepper)), Some(polys)) = (
                self.silhouettes.get(index),
                steppers.silhouettes.get_mut(index),
                steppers.polys.get_mut(index),
            ) else {
                // A sphere not in view, or whose rows could not be set up
                // (then every row is traced per pixel).
                failed |= matches!(self.silhouettes.get(index), Some(Some(_)));
                continue;
            };
            if let (true, Some(receiver)) = (TESTS, &silhouette.receiver) {
                // A sphere others can shadow: its axes too, out of line.
                let (Some(axes), Some(axis_polys)) = (
                    walk.axes.get_mut(receiver.slot),
                    steppers.axis_polys.get_mut(index),
                ) else {
                    continue;
                };
                let a_rows = &mut steppers.a_rows;
                let walks = (stepper, polys, axis_polys);
                failed |= receiver_row(
                    (slot, axes),
                    index,
                    silhouette,
                    receiver,
                    walks,
                    (a_rows, &mut q_row),
                    (v, width),
                );
                continue;
            }
            // A span that could not be stepped: this row is traced per
            // pixel, but the forms still step (rows below need them).
            match stepper.next() {
                Ok(Some(span)) => {
                    let q = *q_row.get_or_insert_with(|| row_part(&mut steppers.a_rows));
                    let Some(q) = q else {
                        failed = true;
                        polys.skip();
                        continue;
                    };
                    sphere_row(slot, index, &silhouette.forms, polys, &span, (v, width, q));
                }
                Ok(None) => polys.skip(),
                Err(_) => {
                    failed = true;
                    polys.skip();
                }
            }
        }
        (failed, q_row)
    }
}

/// A sphere's state on row `v` from its span there, into `slot` (left
/// `None` where no pixel of the row is inside); steps `polys` to the next
/// row. `q` is `A`'s part for the row. Out of line: inlined, its state
/// would crowd the registers of the row's other set-up. (Written in
/// place: a returned `SphereRow` would be copied.)
#[inline(never)]
pub(super) fn sphere_row(
    slot: &mut Option<SphereRow>,
    index: usize,
    forms: &SphereForms,
    polys: &mut SphereRows,
    span: &RowSpan,
    at: (i32, u32, i32),
) {
    *slot = sphere_row_state(index, forms, polys, span, at);
}

/// [`sphere_row`]'s state.
#[inline(always)]
pub(super) fn sphere_row_state(
    index: usize,
    forms: &SphereForms,
    polys: &mut SphereRows,
    span: &RowSpan,
    (v, width, q_row): (i32, u32, i32),
) -> Option<SphereRow> {
    let (first, end) = span.cols(width, 1);
    if first >= end {
        polys.skip();
        return None;
    }
    let u0 = 2 * first as i32 + 1 - width as i32;
    let run = PaddedRun {
        v,
        u0,
        col0: first,
        pixels: end - first,
    };
    // The sphere's columns are those inside the silhouette, so that the
    // walk never needs the background under it; a state outside the fast
    // formats keeps the padded span, which the exact path traces.
    let padded = SphereRow {
        index,
        first,
        end,
        step: Err(Overflow),
        #[cfg(feature = "materials")]
        glint: None,
    };
    let Ok(found) = SphereStep::new(forms, polys, span, run, q_row) else {
        return Some(padded);
    };
    let (step, inside) = found?;
    let first_inside = first + inside.start;
    // A highlight's `κ` on the row; a row where it does not fit is traced.
    #[cfg(feature = "materials")]
    let glint = match forms.glint {
        None => None,
        Some(_) => match forms.kappa_q30(span) {
            Some(kappa) => Some(kappa),
            None => return Some(padded),
        },
    };
    Some(SphereRow {
        index,
        first: first_inside,
        end: first + inside.end,
        step: Ok(step),
        #[cfg(feature = "materials")]
        glint,
    })
}

/// [`Fast::row`]'s set-up of one sphere that others can shadow: its span,
/// its state into `slot` and its axes' into `axes` ([`axes_row`]), every
/// walk stepped to the next row; `true` if the row must be traced per
/// pixel. `q_row` is `A`'s part for the row, taken from `a_rows` if no
/// sphere has yet.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn receiver_row(
    (slot, axes): (
        &mut Option<SphereRow>,
        &mut Option<(SphereStep, [Beside; 2])>,
    ),
    index: usize,
    silhouette: &Silhouette,
    receiver: &Receiver,
    (stepper, polys, axis_polys): (&mut SpanRows, &mut SphereRows, &mut [SphereRows; 2]),
    (a_rows, q_row): (&mut PolyRows, &mut Option<Option<i32>>),
    (v, width): (i32, u32),
) -> bool {
    *axes = None;
    let skip = |polys: &mut SphereRows, axis_polys: &mut [SphereRows; 2]| {
        polys.skip();
        axis_polys.iter_mut().for_each(SphereRows::skip);
    };
    match stepper.next() {
        Ok(Some(span)) => {
            let Some(q) = *q_row.get_or_insert_with(|| row_part(a_rows)) else {
                skip(polys, axis_polys);
                return true;
            };
            sphere_row(slot, index, &silhouette.forms, polys, &span, (v, width, q));
            axes_row((slot, axes), receiver, axis_polys, &span, (v, width));
            false
        }
        Ok(None) => {
            skip(polys, axis_polys);
            false
        }
        Err(_) => {
            skip(polys, axis_polys);
            true
        }
    }
}

/// A receiver's axis states on the row ([`shadow_test`](crate::scan::shadow_test)),
/// beside its own ([`SphereStep::beside`]), all three into `axes` (the
/// slot's state left an `Err`); steps `polys` to the next row. Where
/// either cannot be made in the fast formats, the sphere's padded columns
/// are traced per pixel instead. Out of line, as [`sphere_row`] is.
#[inline(never)]
pub(super) fn axes_row(
    (slot, axes): (
        &mut Option<SphereRow>,
        &mut Option<(SphereStep, [Beside; 2])>,
    ),
    receiver: &Receiver,
    polys: &mut [SphereRows; 2],
    span: &RowSpan,
    (v, width): (i32, u32),
) {
    *axes = None;
    let Some(SphereRow {
        first,
        end,
        step: Ok(step),
        ..
    }) = *slot
    else {
        polys.iter_mut().for_each(SphereRows::skip);
        return;
    };
    let at = (v, 2 * first as i32 + 1 - width as i32, first, end - first);
    let [one, two] = polys;
    let [x1, x2] = &receiver.axes;
    // (Both made, so that both walks step.)
    let made = (
        step.beside(x1, one, span, at),
        step.beside(x2, two, span, at),
    );
    let Some(sphere) = slot else {
        return;
    };
    // The sphere's own state moves beside its axes': its slot's is an
    // `Err`, which the row walk's common paths pass by.
    sphere.step = Err(Overflow);
    match made {
        (Some(one), Some(two)) => *axes = Some((step, [one, two])),
        _ => (sphere.first, sphere.end) = span.cols(width, 1),
    }
}

/// Every conic's row-to-row state during one `draw_rows` call.
#[derive(Clone, Copy, Debug)]
pub(super) struct Steppers<const N: usize> {
    pub(super) sky: SkyRows,
    pub(super) silhouettes: [Result<SpanRows, Overflow>; N],
    /// Each silhouette's `g` and `D·L` along the rows.
    pub(super) polys: [SphereRows; N],
    /// A receiver's `g` and `D·X` for its two shadow-test axes.
    pub(super) axis_polys: [[SphereRows; 2]; N],
    /// `A`'s part for each row ([`column_a`](crate::scan::column_a)).
    pub(super) a_rows: PolyRows,
    pub(super) shadows: [Result<SpanRows, Overflow>; N],
}
