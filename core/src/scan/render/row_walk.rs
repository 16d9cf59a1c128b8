//! One row walked left to right: runs of sky and table filled, sphere
//! pixels handed to the pixel loops.

use super::pixel_loop::{
    shade_first_rgb565, shade_run, shade_run_rgb565, shade_tested, shade_tested_rgb565,
    shades_rgb565,
};
use super::{Fast, Renderer, Silhouette};
#[cfg(feature = "materials")]
use crate::arith::wide::wrapping_mul_i64_i32;
use crate::display::color::QuickShade;
use crate::display::scanline::{coverage, fill_run};
use crate::model::vec3::V3;
use crate::scan::column_a::{directions, AColumns, AForms};
use crate::scan::conic::Lin;
use crate::scan::conic::Overflow;
#[cfg(feature = "materials")]
use crate::scan::glint::Glint;
#[cfg(feature = "materials")]
use crate::scan::highlight::{Highlight, Stepped};
use crate::scan::ramp::{key, Ramp565};
use crate::scan::shadow_test::Receiver;
use crate::scan::sphere_row::{Beside, SphereStep};
use crate::scan::table_row::TableRow;
use crate::trace::exact::ExactRenderer;
use core::any::Any;
use core::ops::Range;
#[cfg(feature = "materials")]
use core::slice;
use embedded_graphics_core::pixelcolor::raw::RawU16;
use embedded_graphics_core::pixelcolor::{Rgb565, Rgb888};
use embedded_graphics_core::prelude::*;
use fixed::types::I32F32;

/// A sphere on one row: its columns and its stepped state.
#[derive(Clone, Copy, Debug)]
pub(super) struct SphereRow {
    pub(super) index: usize,
    /// The columns inside the silhouette; with `step` an `Err`, the padded
    /// span's (for a sphere traced per pixel, with its shadow's on the
    /// table where that is traced too).
    pub(super) first: u32,
    pub(super) end: u32,
    /// `Err`: a value outside the fast formats; the exact path traces
    /// these pixels.
    pub(super) step: Result<SphereStep, Overflow>,
    /// For a sphere with a highlight alone, `κ` on the row (Q30,
    /// [`glint`](crate::scan::glint)).
    #[cfg(feature = "materials")]
    pub(super) glint: Option<i32>,
}

/// Which spheres' columns hold a column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Cover {
    /// None: the background shows.
    Open,
    /// The sphere in this slot of [`RowWalk::spheres`] alone.
    One(usize),
    /// Two or more.
    Many,
}

/// How a draw colours its background runs: whether the colour ignores the
/// position (so that a run is one colour), and the table's four colours
/// converted (`[parity][lit]`).
pub(super) struct Paint<C> {
    pub(super) colour_ignores_position: bool,
    pub(super) table: [[C; 2]; 2],
}

/// A table cell's colour: `[parity][lit]` in [`TableRow::colours`] (each
/// 0 or 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct TableCell {
    /// The checker parity of the cell.
    pub(super) parity: usize,
    /// 1 where the light reaches it, 0 in a shadow.
    pub(super) lit: usize,
}

/// What shows outside the spheres from a column on ([`RowWalk::background`]),
/// up to the first column where that may change.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Background {
    /// The table's cell, or `None`: the sky.
    pub(super) cell: Option<TableCell>,
    /// The first column after it where that may change.
    pub(super) end: u32,
}

/// One row being walked left to right.
#[derive(Clone, Copy, Debug)]
pub(super) struct RowWalk<const N: usize> {
    pub(super) sky: Rgb888,
    /// In power order (`None`: not on this row).
    pub(super) spheres: [Option<SphereRow>; N],
    /// The shadow columns `[first, end)` on this row, the first
    /// `shadow_count` of them (each a sphere's, none empty).
    pub(super) shadows: [(u32, u32); N],
    pub(super) shadow_count: usize,
    /// Pixels traced per pixel so far in the draw.
    pub(super) traced: u32,
    pub(super) table: Option<TableRow>,
    pub(super) width: u32,
    /// Each sphere's (by index) colours as `Rgb565` steps, made for a draw
    /// that shades straight to `Rgb565` ([`shades_rgb565`]); 772 or 1,540
    /// bytes each ([`RAMP_LEN`](crate::scan::ramp::RAMP_LEN)), so they live
    /// here, for the draw, not in the [`Renderer`].
    pub(super) ramps: [Ramp565; N],
    /// Each sphere's step of its ramp at the last pixel shaded through it,
    /// where the next search starts.
    pub(super) ramp_at: [usize; N],
    /// Each sphere's step at the first pixel of its row, where the next
    /// row's first search starts: the last pixel of a row is on the
    /// other side of the sphere, often dozens of steps away, and the first
    /// pixel of the row above is near in `n·L`.
    pub(super) ramp_first: [usize; N],
    /// `A`'s part for each column of the chunk being filled.
    pub(super) a_cols: AColumns,
    /// For each slot of `spheres` whose sphere others can shadow, its own
    /// state on the row and those of its two shadow-test axes
    /// ([`shadow_test`](crate::scan::shadow_test)), stepped together (its
    /// slot's `step` is then an `Err`, and its columns those inside).
    pub(super) axes: [Option<(SphereStep, [Beside; 2])>; N],
}

impl<const N: usize> RowWalk<N> {
    /// A walk with nothing on it, for [`Fast::row`] to fill.
    pub(super) fn empty(width: u32) -> Self {
        Self {
            sky: Rgb888::BLACK,
            spheres: [None; N],
            axes: [None; N],
            shadows: [(0, 0); N],
            shadow_count: 0,
            traced: 0,
            table: None,
            width,
            ramps: [Ramp565::default(); N],
            ramp_at: [0; N],
            ramp_first: [0; N],
            a_cols: AColumns::default(),
        }
    }

    /// The sky's colour, if it is all this row shows: no sphere on it, and
    /// no table.
    pub(super) fn sky_only(&self) -> Option<Rgb888> {
        let table = self.table.as_ref().is_some_and(TableRow::shows);
        (!table && self.spheres.iter().all(Option::is_none)).then_some(self.sky)
    }

    /// Makes each visible sphere's ramp.
    pub(super) fn fill_ramps(&mut self, fast: &Fast<N>) {
        for (ramp, silhouette) in self.ramps.iter_mut().zip(&fast.silhouettes) {
            if let Some(silhouette) = silhouette {
                ramp.fill(&silhouette.colour);
            }
        }
    }

    /// Fills `buffer` with columns `cols` (which follow the last call's).
    pub(super) fn fill<C, F>(
        &mut self,
        renderer: &Renderer<N>,
        cols: Range<u32>,
        row: u32,
        buffer: &mut [C],
        paint: &Paint<C>,
        colour: &F,
    ) where
        C: Copy + 'static,
        F: Fn(Rgb888, u32, u32) -> C,
    {
        let colour_ignores_position = paint.colour_ignores_position;
        let mut col = cols.start;
        // The pixels from `col` on.
        let mut rest = buffer;
        // Each of the two is looked up again only where it may change.
        let mut background = Background {
            cell: None,
            end: col,
        };
        let (mut covered, mut cover_end) = (Cover::Open, col);
        let rgb565 = shades_rgb565::<C>(colour_ignores_position);
        while col < cols.end {
            if col >= cover_end {
                (covered, cover_end) = self.coverage(col);
            }
            if covered != Cover::Open {
                // Every pixel here is inside a silhouette: the background
                // does not show, and is looked up again only past them.
                let end = cover_end.min(cols.end).max(col + 1);
                let Some((pixels, tail)) = rest.split_at_mut_checked((end - col) as usize) else {
                    return;
                };
                rest = tail;
                // A sphere with a highlight: stepped, and traced near it.
                #[cfg(feature = "materials")]
                if let (Cover::One(slot), Some(Some(SphereRow { glint: Some(_), .. }))) =
                    (covered, self.spheres.get(slot_of(covered)))
                {
                    if !self.shade_glint(renderer, slot, (col, row), pixels, paint, colour) {
                        self.trace(renderer, (col, row), pixels, colour);
                    }
                    col = end;
                    continue;
                }
                // The common case, straight to the pixel loop: one sphere,
                // in the fast formats, shaded to Rgb565 bits.
                if let (Cover::One(slot), true, Some(fast)) = (covered, rgb565, &renderer.fast) {
                    if self.shade_rgb565(&fast.a_parts, slot, col, pixels) {
                        col = end;
                        continue;
                    }
                }
                self.fill_spheres(renderer, (col, row), pixels, paint, colour);
                col = end;
                continue;
            }
            if col >= background.end {
                background = self.background(col);
            }
            let end = background.end.min(cover_end).min(cols.end).max(col + 1);
            let Some((pixels, tail)) = rest.split_at_mut_checked((end - col) as usize) else {
                return;
            };
            rest = tail;
            if colour_ignores_position {
                // The sky's colour made where it shows (ignoring the
                // position, the same at any column), not once a row: most
                // rows show none.
                // (Parity and lit-ness are 0 or 1: masked, no bounds test.)
                let run = match background.cell {
                    Some(TableCell { parity, lit }) => paint.table[parity & 1][lit & 1],
                    None => colour(self.sky, col, row),
                };
                fill_run(pixels, run);
            } else {
                let rgb = self.background_rgb(background.cell);
                for (pixel, c) in pixels.iter_mut().zip(col..end) {
                    *pixel = colour(rgb, c, row);
                }
            }
            col = end;
        }
    }

    /// The colour of a [`background`](Self::background).
    pub(super) fn background_rgb(&self, cell: Option<TableCell>) -> Rgb888 {
        let table = self.table.as_ref().map(|table| table.colours);
        let colour = cell
            .zip(table)
            .and_then(|(TableCell { parity, lit }, colours)| {
                colours.get(parity).and_then(|pair| pair.get(lit)).copied()
            });
        colour.unwrap_or(self.sky)
    }

    /// What shows at `col` outside the spheres, the sky or a table cell,
    /// and the first column after it where that may change.
    pub(super) fn background(&mut self, col: u32) -> Background {
        let shadows = self.shadows.get(..self.shadow_count).unwrap_or(&[]);
        background_at(&mut self.table, shadows, self.width, col)
    }

    /// Which silhouettes' columns cover `col`, and the first column after
    /// it where that may change.
    pub(super) fn coverage(&self, col: u32) -> (Cover, u32) {
        let (mut cover, mut end) = (Cover::Open, self.width);
        for (slot, sphere) in self.spheres.iter().enumerate() {
            let Some(SphereRow {
                first, end: stop, ..
            }) = *sphere
            else {
                continue;
            };
            if col < first {
                end = end.min(first);
            } else if col < stop {
                end = end.min(stop);
                cover = match cover {
                    Cover::Open => Cover::One(slot),
                    _ => Cover::Many,
                };
            }
        }
        (cover, end)
    }

    /// `pixels` from `col` on traced per pixel, and every sphere whose
    /// columns hold them stepped over them.
    fn trace<C, F>(
        &mut self,
        renderer: &Renderer<N>,
        (col, row): (u32, u32),
        pixels: &mut [C],
        colour: &F,
    ) where
        F: Fn(Rgb888, u32, u32) -> C,
    {
        let count = pixels.len() as u32;
        trace_cols(&renderer.exact, col..col + count, row, pixels, colour);
        self.skip_spheres(col, count);
        self.traced = self.traced.saturating_add(count);
    }

    /// Pixels from `col` on, inside the columns of one or more spheres
    /// (the same ones for all of them): each pixel takes the first sphere,
    /// in power order, whose silhouette holds it (for an `Rgb565` draw,
    /// through its ramp, the first one's alone). Every sphere whose
    /// columns these are steps once per pixel.
    pub(super) fn fill_spheres<C, F>(
        &mut self,
        renderer: &Renderer<N>,
        (col, row): (u32, u32),
        pixels: &mut [C],
        paint: &Paint<C>,
        colour: &F,
    ) where
        C: Copy + 'static,
        F: Fn(Rgb888, u32, u32) -> C,
    {
        let rgb565 = shades_rgb565::<C>(paint.colour_ignores_position);
        let Some(fast) = renderer.fast.as_ref() else {
            return;
        };
        // The spheres whose columns these are, in power order.
        let mut active = [0; N];
        let mut count = 0;
        let mut any_tested = false;
        for (slot, sphere) in self.spheres.iter().enumerate() {
            let Some(sphere) = sphere else { continue };
            if sphere.first <= col && col < sphere.end {
                let fits = matches!(fast.silhouettes.get(sphere.index), Some(Some(_)));
                let tested =
                    sphere.step.is_err() && self.axes.get(slot).is_some_and(Option::is_some);
                any_tested |= tested;
                #[cfg(feature = "materials")]
                let fits = fits && sphere.glint.is_none();
                if (sphere.step.is_err() && !tested) || !fits {
                    // A value outside the fast formats, or a sphere the
                    // stepped forms do not decide: trace these exactly.
                    self.trace(renderer, (col, row), pixels, colour);
                    return;
                }
                if let Some(active) = active.get_mut(count) {
                    *active = slot;
                    count += 1;
                }
            }
        }
        if any_tested {
            // One shadow-tested sphere is shaded with its tests, two that
            // meet by which is in front; with others on the same pixels,
            // the run is traced.
            if let (2, [first, second, ..]) = (count, active.as_slice()) {
                let exact = &renderer.exact;
                let shading = (paint, colour);
                if self.shade_pair(
                    (exact, fast),
                    (*first, *second),
                    (col, row),
                    pixels,
                    shading,
                ) {
                    return;
                }
            }
            if let (1, Some(&slot)) = (count, active.first()) {
                if self.shade_tested(fast, slot, (col, row), pixels, paint, colour) {
                    return;
                }
            }
            self.trace(renderer, (col, row), pixels, colour);
            return;
        }
        // Spheres that neither meet nor shade one another, over the same
        // columns: the first in power order is the nearest on every pixel
        // they share (`Fast::order`: for disjoint spheres, a ray that meets
        // two meets the first one first), so it alone is shaded, and the
        // others step over the run. The common case is one sphere, shaded
        // to `Rgb565` bits through its ramp.
        let (Some(&first), others) = (active.first(), active.get(1..count).unwrap_or(&[])) else {
            return;
        };
        let a_parts = &fast.a_parts;
        // (Where the ramp's loop cannot take the run, neither can the
        // quick shading: the same state and `A`. So an `Rgb565` draw
        // carries no copy of the latter.)
        let shaded = match rgb565 {
            true => self.shade_rgb565(a_parts, first, col, pixels),
            false => self.shade_quick(fast, first, (col, row), pixels, colour),
        };
        if !shaded {
            // (Should a value not fit, these are traced exactly, and every
            // sphere steps over them.)
            self.trace(renderer, (col, row), pixels, colour);
            return;
        }
        let len = pixels.len() as u32;
        for &slot in others {
            if let Some(Some(SphereRow { step: Ok(step), .. })) = self.spheres.get_mut(slot) {
                step.skip(len);
            }
        }
    }

    /// Shades `pixels` from column `col` of row `row` through the quick
    /// shading of the sphere in slot `slot` and `colour`; `false`, with
    /// nothing written, if its state or `A` is outside the fast formats.
    fn shade_quick<C, F>(
        &mut self,
        fast: &Fast<N>,
        slot: usize,
        (col, row): (u32, u32),
        pixels: &mut [C],
        colour: &F,
    ) -> bool
    where
        F: Fn(Rgb888, u32, u32) -> C,
    {
        self.a_cols
            .cover(&fast.a_parts, (col, pixels.len()), self.width);
        let Some(Some(SphereRow {
            index,
            step: Ok(step),
            ..
        })) = self.spheres.get_mut(slot)
        else {
            return false;
        };
        let (Some(a_cols), Some(Some(silhouette))) = (
            self.a_cols.get(col, pixels.len(), step.q_row()),
            fast.silhouettes.get(*index),
        ) else {
            return false;
        };
        shade_run(
            step,
            &silhouette.colour,
            (pixels, a_cols),
            (col, row),
            colour,
        );
        true
    }

    /// Shades `pixels` from column `col` (`Rgb565` ones: see
    /// [`shade_run_rgb565`]) through the ramp of the sphere in slot
    /// `slot`, if its state is in the fast formats; `false`, with nothing
    /// written, if not.
    pub(super) fn shade_rgb565<C: 'static>(
        &mut self,
        a_parts: &AForms,
        slot: usize,
        col: u32,
        pixels: &mut [C],
    ) -> bool {
        let Some(Some(SphereRow {
            index,
            first,
            step: Ok(step),
            ..
        })) = self.spheres.get_mut(slot)
        else {
            return false;
        };
        self.a_cols.cover(a_parts, (col, pixels.len()), self.width);
        let a_cols = self.a_cols.get(col, pixels.len(), step.q_row());
        let index = *index;
        match (self.ramps.get(index), self.ramp_at.get_mut(index), a_cols) {
            (Some(ramp), Some(at), Some(a_cols)) => {
                let at_least_one = self.a_cols.at_least_one(step.q_row());
                let (mut pixels, mut a_cols) = (pixels, a_cols);
                // The row's first pixel of the sphere: its search starts
                // from the last row's first, and leaves its step for the
                // next row's.
                if let (true, Some(start), Some((&a_col, a_rest))) = (
                    col == *first,
                    self.ramp_first.get_mut(index),
                    a_cols.split_first(),
                ) {
                    // (Taken: an empty run stays empty.)
                    if let Some((pixel, rest)) = core::mem::take(&mut pixels).split_first_mut() {
                        shade_first_rgb565(step, ramp, start, (pixel, a_col), at_least_one);
                        *at = *start;
                        (pixels, a_cols) = (rest, a_rest);
                    }
                }
                shade_run_rgb565(step, ramp, at, (pixels, a_cols), at_least_one);
                true
            }
            _ => false,
        }
    }

    /// Shades `pixels` from column `col` of the sphere with a highlight in
    /// slot `slot`: each pixel its [`Glint`] bound leaves out of the
    /// highlight through the ramp (an `Rgb565` draw) or its quick shading,
    /// each other one traced. `false`, with nothing written, if its state
    /// or `A` is outside the fast formats.
    #[cfg(feature = "materials")]
    #[cold]
    #[inline(never)]
    fn shade_glint<C, F>(
        &mut self,
        renderer: &Renderer<N>,
        slot: usize,
        (col, row): (u32, u32),
        pixels: &mut [C],
        paint: &Paint<C>,
        colour: &F,
    ) -> bool
    where
        C: 'static,
        F: Fn(Rgb888, u32, u32) -> C,
    {
        let Some(fast) = renderer.fast.as_ref() else {
            return false;
        };
        let Some(Some(SphereRow {
            index,
            step: Ok(step),
            glint: Some(kappa),
            ..
        })) = self.spheres.get_mut(slot)
        else {
            return false;
        };
        let Some(Some(silhouette)) = fast.silhouettes.get(*index) else {
            return false;
        };
        let Some(bound) = silhouette.forms.glint else {
            return false;
        };
        // `D·L` at the run's first pixel and per pixel, from the camera's
        // basis (Q32 to Q30).
        let exact = &renderer.exact;
        let basis = &exact.basis;
        let row_base = basis.row_base(row as i32);
        let d_l = basis.direction(row_base, col as i32).dot(exact.light);
        let d_d_l = basis.step_col.dot(exact.light).to_bits() >> 1;
        let (Ok(d_l), Ok(d_d_l)) = (i32::try_from(d_l.to_bits() >> 2), i32::try_from(d_d_l)) else {
            return false;
        };
        let mut glint = Glint::new(*kappa, (d_l, d_d_l), bound);
        self.a_cols
            .cover(&fast.a_parts, (col, pixels.len()), self.width);
        let Some(a_cols) = self.a_cols.get(col, pixels.len(), step.q_row()) else {
            return false;
        };
        let rgb565 = shades_rgb565::<C>(paint.colour_ignores_position);
        let mut ramp = match rgb565 {
            true => self.ramps.get(*index).zip(self.ramp_at.get_mut(*index)),
            false => None,
        };
        if rgb565 && ramp.is_none() {
            return false; // (never: every sphere has a ramp)
        }
        // The highlight's shading, made at the run's first pixel that needs it.
        let mut highlight: Option<Option<Highlight>> = None;
        // The last highlight pixel's column and ray.
        let mut ray: Option<(u32, [i64; 3])> = None;
        let mut traced = 0u32;
        for ((pixel, c), &a_col) in pixels.iter_mut().zip(col..).zip(a_cols) {
            let (num, a, root) = step.next_ratio_root(i32::from(a_col));
            if glint.maybe((num, a, root)) {
                let highlight = highlight.get_or_insert_with(|| {
                    let (material, albedo) = exact.sphere_finish(*index)?;
                    Highlight::new((exact.ambient, exact.diffuse), albedo, &material)
                });
                let (s, g, k) = step.last();
                // D = row base + u·step_col, as `Basis::direction` (Q32):
                // the last one plus two steps where it was the pixel before.
                let col_step = [basis.step_col.x, basis.step_col.y, basis.step_col.z];
                let d = match ray {
                    Some((at, d)) if at + 1 == c => {
                        let step = |i: usize| col_step[i].to_bits().wrapping_mul(2);
                        [0, 1, 2].map(|i| d[i].wrapping_add(step(i)))
                    }
                    _ => {
                        let u = 2 * c as i32 + 1 - basis.width;
                        let base = [row_base.x, row_base.y, row_base.z];
                        [0, 1, 2].map(|i| {
                            let step = wrapping_mul_i64_i32(col_step[i].to_bits(), u);
                            base[i].to_bits().wrapping_add(step)
                        })
                    }
                };
                ray = Some((c, d));
                let stepped = Stepped {
                    d,
                    d_l: glint.last_d_l(),
                    s,
                    g,
                    k,
                    root,
                    kappa: *kappa,
                };
                if let Some(rgb) = highlight.as_ref().and_then(|h| h.shade(&stepped)) {
                    *pixel = colour(rgb, c, row);
                    continue;
                }
                // A mirror (no highlight alone): its bounce in the fast
                // formats.
                let mirror = match (highlight, &renderer.mirrors) {
                    (None, Some(mirrors)) => mirrors.shade(*index, &stepped),
                    _ => None,
                };
                if let Some(rgb) = mirror {
                    *pixel = colour(rgb, c, row);
                    continue;
                }
                match exact.glint_pixel(*index, (c, row)) {
                    Some(rgb) => *pixel = colour(rgb, c, row),
                    None => trace_cols(exact, c..c + 1, row, slice::from_mut(pixel), colour),
                }
                traced += 1;
                continue;
            }
            let ramp = ramp.as_mut().map(|(ramp, at)| (*ramp, &mut **at));
            shade_pixel(
                pixel,
                (ramp, &silhouette.colour),
                (num, a),
                (c, row),
                colour,
            );
        }
        self.traced = self.traced.saturating_add(traced);
        true
    }

    /// Shades `pixels` from column `col` of the shadow-tested sphere in
    /// slot `slot` (its own step and its axes'), through its ramp for an
    /// `Rgb565` draw, else through `colour`; `false`, with nothing
    /// written, if its state or `A` is outside the fast formats.
    #[cold]
    #[inline(never)]
    fn shade_tested<C, F>(
        &mut self,
        fast: &Fast<N>,
        slot: usize,
        (col, row): (u32, u32),
        pixels: &mut [C],
        paint: &Paint<C>,
        colour: &F,
    ) -> bool
    where
        C: Copy + 'static,
        F: Fn(Rgb888, u32, u32) -> C,
    {
        let colour_ignores_position = paint.colour_ignores_position;
        let (Some(Some(sphere)), Some(Some((step, axes)))) =
            (self.spheres.get_mut(slot), self.axes.get_mut(slot))
        else {
            return false;
        };
        let Some(Some(silhouette)) = fast.silhouettes.get(sphere.index) else {
            return false;
        };
        let Some(receiver) = &silhouette.receiver else {
            return false;
        };
        self.a_cols
            .cover(&fast.a_parts, (col, pixels.len()), self.width);
        let Some(a_cols) = self.a_cols.get(col, pixels.len(), step.q_row()) else {
            return false;
        };
        if let Some(plane) = &receiver.plane {
            // Where its hit is beyond the table's plane, the table shows
            // if it extends there.
            let shadows = self.shadows.get(..self.shadow_count).unwrap_or(&[]);
            let (table, width) = (&mut self.table, self.width);
            let painted = colour_ignores_position.then_some(&paint.table);
            let mut background = Background {
                cell: None,
                end: col,
            };
            // The stepped state in locals for the loop, written back after
            // it: through the references, each step would be a load and a
            // store, as the out-of-line `table_cell_at` might reach them.
            let (mut state, [mut one, mut two]) = (*step, *axes);
            // The sphere's own pixels through its ramp where the draw
            // shades straight to `Rgb565` (the same colours).
            let index = sphere.index;
            let mut ramp = match shades_rgb565::<C>(colour_ignores_position) {
                true => self.ramps.get(index).zip(self.ramp_at.get(index).copied()),
                false => None,
            };
            // With no casters, the axes serve the plane's test alone, and
            // where `e₁` lies in the plane (`e₁_y = 0`) `n·e₁` has no part
            // in it: that axis is stepped over the run at once, after it,
            // and the tests see 0 for it (the same decisions).
            let one_axis = receiver.count == 0 && plane.ignores_first_axis();
            let count = pixels.len() as u32;
            let pixels = pixels.iter_mut().zip(col..).zip(a_cols);
            for ((pixel, c), &a_col) in pixels {
                let a_col = i32::from(a_col);
                let (num, a, root) = state.next_ratio_root(a_col);
                let n = match one_axis {
                    true => (0, two.next(root)),
                    false => (one.next(root), two.next(root)),
                };
                if plane.beyond(num, n, a) {
                    let at = (&mut *table, shadows, width);
                    if let Some(shown) = table_pixel(at, &mut background, painted, (c, row), colour)
                    {
                        *pixel = shown;
                        continue;
                    }
                }
                let num = if receiver.shadowed(num, n, a) { 0 } else { num };
                let ramp = ramp.as_mut().map(|(ramp, at)| (*ramp, at));
                shade_pixel(
                    pixel,
                    (ramp, &silhouette.colour),
                    (num, a),
                    (c, row),
                    colour,
                );
            }
            if one_axis {
                one.skip(count);
            }
            (*step, *axes) = (state, [one, two]);
            if let (Some((_, at)), Some(slot)) = (ramp, self.ramp_at.get_mut(index)) {
                *slot = at;
            }
            return true;
        }
        let tests = (axes, receiver);
        let index = sphere.index;
        match (
            shades_rgb565::<C>(colour_ignores_position),
            self.ramps.get(index),
            self.ramp_at.get_mut(index),
        ) {
            (true, Some(ramp), Some(at)) => {
                let at_least_one = self.a_cols.at_least_one(step.q_row());
                let run = (pixels, a_cols);
                shade_tested_rgb565(step, tests, (ramp, at), run, at_least_one);
            }
            // (Every sphere has a ramp: an `Rgb565` draw never comes here,
            // and carries no copy of the loop below.)
            (true, ..) => return false,
            _ => shade_tested(
                step,
                tests,
                &silhouette.colour,
                (pixels, a_cols),
                (col, row),
                colour,
            ),
        }
        true
    }

    /// Shades `pixels` from column `col` of row `row` (of `height`), all
    /// inside the silhouettes of the
    /// two spheres in slots `slots`, which meet: each pixel shows the one
    /// in front, found from their stepped normals
    /// ([`Caster::inside`](crate::scan::shadow_test::Caster::inside)): if
    /// one's hit is inside the other, the other's is nearer; if neither's
    /// is, the chords are apart and the one whose middle is nearer comes
    /// first. That one is shaded with its shadow tests (its hit is outside
    /// the other). `false`, with nothing written, where either is not a
    /// receiver that tests the other, or `A` is outside the fast formats.
    #[cold]
    #[inline(never)]
    fn shade_pair<C, F>(
        &mut self,
        (exact, fast): (&ExactRenderer<N>, &Fast<N>),
        (one, two): (usize, usize),
        (col, row): (u32, u32),
        pixels: &mut [C],
        (paint, colour): (&Paint<C>, &F),
    ) -> bool
    where
        C: Copy + 'static,
        F: Fn(Rgb888, u32, u32) -> C,
    {
        let rgb565 = shades_rgb565::<C>(paint.colour_ignores_position);
        let sphere_of = |slot: usize| -> Option<(usize, &Silhouette, &Receiver)> {
            let index = self.spheres.get(slot)?.as_ref()?.index;
            let silhouette = fast.silhouettes.get(index)?.as_ref()?;
            Some((index, silhouette, silhouette.receiver.as_ref()?))
        };
        let (Some((index_a, sil_a, rec_a)), Some((index_b, sil_b, rec_b))) =
            (sphere_of(one), sphere_of(two))
        else {
            return false;
        };
        let caster = |receiver: &Receiver, index: usize| {
            let casters = receiver.casters.get(..receiver.count).unwrap_or(&[]);
            casters
                .iter()
                .find(|caster| usize::from(caster.index) == index && caster.meets)
                .copied()
        };
        // `b` from `a`'s side, `a` from `b`'s, and the order of their
        // chords' middles (`D·(c_b − c_a)`, Q32).
        let (Some(b_of_a), Some(a_of_b)) = (caster(rec_a, index_b), caster(rec_b, index_a)) else {
            return false;
        };
        // (Made here, not kept per caster: a pair's runs are a few a row.)
        let (Some(a), Some(b)) = (exact.spheres.get(index_a), exact.spheres.get(index_b)) else {
            return false;
        };
        let Some(order) = order_form(&directions(&exact.basis), b.centre.sub(a.centre)) else {
            return false;
        };
        let height = exact.size.height;
        let (Some(Some(steps_a)), Some(Some(steps_b))) = (self.axes.get(one), self.axes.get(two))
        else {
            return false;
        };
        let (mut steps_a, mut steps_b) = (*steps_a, *steps_b);
        self.a_cols
            .cover(&fast.a_parts, (col, pixels.len()), self.width);
        let Some(a_cols) = self.a_cols.get(col, pixels.len(), steps_a.0.q_row()) else {
            return false;
        };
        let (u0, v) = (
            2 * col as i32 + 1 - self.width as i32,
            height as i32 - 2 * row as i32 - 1,
        );
        // The order's form along the row, stepped by 2 in `u` a pixel:
        // |D·Δ| < 2⁴⁸ and each part's step under 2⁴⁹ in Q32 for scenes in
        // range, so the wrapping sums reach its values.
        let mut at = order
            .c
            .wrapping_add(order.u.wrapping_mul(i64::from(u0)))
            .wrapping_add(order.v.wrapping_mul(i64::from(v)));
        let step_u = order.u.wrapping_mul(2);
        let shadows = self.shadows.get(..self.shadow_count).unwrap_or(&[]);
        let (table, width) = (&mut self.table, self.width);
        let painted = paint.colour_ignores_position.then_some(&paint.table);
        let mut background = Background {
            cell: None,
            end: col,
        };
        let normal = |(main, [e1, e2]): &mut (SphereStep, [Beside; 2]), a_col: i32| {
            let (n_l, a, root) = main.next_ratio_root(a_col);
            (n_l, (e1.next(root), e2.next(root)), a)
        };
        // Each sphere's ramp and its step, in locals, for an `Rgb565` draw
        // (the same colours as its quick shading).
        let ramp_of = |index: usize| match rgb565 {
            true => self.ramps.get(index).zip(self.ramp_at.get(index).copied()),
            false => None,
        };
        let (mut ramp_a, mut ramp_b) = (ramp_of(index_a), ramp_of(index_b));
        if rgb565 && (ramp_a.is_none() || ramp_b.is_none()) {
            return false; // (never: every sphere has a ramp)
        }
        for ((pixel, c), &a_col) in pixels.iter_mut().zip(col..).zip(a_cols) {
            let a_col = i32::from(a_col);
            let (n_a, axes_a, a) = normal(&mut steps_a, a_col);
            let (n_b, axes_b, _) = normal(&mut steps_b, a_col);
            let b_first = if b_of_a.inside(n_a, axes_a, a) {
                true
            } else if a_of_b.inside(n_b, axes_b, a) {
                false
            } else {
                at < 0
            };
            at = at.wrapping_add(step_u);
            let (n_l, axes, silhouette, receiver, ramp) = match b_first {
                true => (n_b, axes_b, sil_b, rec_b, &mut ramp_b),
                false => (n_a, axes_a, sil_a, rec_a, &mut ramp_a),
            };
            // The nearer hit beyond the table's plane: the table, if it
            // extends there, is nearer still.
            if receiver
                .plane
                .is_some_and(|plane| plane.beyond(n_l, axes, a))
            {
                let at = (&mut *table, shadows, width);
                if let Some(shown) = table_pixel(at, &mut background, painted, (c, row), colour) {
                    *pixel = shown;
                    continue;
                }
            }
            let n_l = if receiver.shadowed(n_l, axes, a) {
                0
            } else {
                n_l
            };
            let ramp = ramp.as_mut().map(|(ramp, at)| (*ramp, at));
            shade_pixel(
                pixel,
                (ramp, &silhouette.colour),
                (n_l, a),
                (c, row),
                colour,
            );
        }
        for (index, ramp) in [(index_a, ramp_a), (index_b, ramp_b)] {
            if let (Some((_, at)), Some(slot)) = (ramp, self.ramp_at.get_mut(index)) {
                *slot = at;
            }
        }
        if let Some(Some(steps)) = self.axes.get_mut(one) {
            *steps = steps_a;
        }
        if let Some(Some(steps)) = self.axes.get_mut(two) {
            *steps = steps_b;
        }
        true
    }

    /// Steps the spheres whose columns hold `col` over `count` pixels that
    /// were traced exactly.
    pub(super) fn skip_spheres(&mut self, col: u32, count: u32) {
        for (sphere, axes) in self.spheres.iter_mut().zip(&mut self.axes) {
            let Some(sphere) = sphere else { continue };
            if sphere.first <= col && col < sphere.end {
                if let Ok(step) = &mut sphere.step {
                    step.skip(count);
                }
                if let Some((main, beside)) = axes {
                    main.skip(count);
                    beside.iter_mut().for_each(|step| step.skip(count));
                }
            }
        }
    }
}

/// The slot of a [`Cover::One`] (else one past any slot).
#[cfg(feature = "materials")]
fn slot_of(cover: Cover) -> usize {
    match cover {
        Cover::One(slot) => slot,
        _ => usize::MAX,
    }
}

/// One sphere pixel of `n·L = num/A`, `(num, a)` as
/// [`SphereStep::next_ratio`] gives them: through the sphere's ramp (its
/// step `at`) where the draw shades straight to `Rgb565` (`ramp` is then
/// `Some`, and `C` is `Rgb565`), else its quick shading through `colour`.
#[inline(always)]
fn shade_pixel<C: 'static, F>(
    pixel: &mut C,
    (ramp, quick): (Option<(&Ramp565, &mut usize)>, &QuickShade),
    (num, a): (i32, i32),
    (col, row): (u32, u32),
    colour: &F,
) where
    F: Fn(Rgb888, u32, u32) -> C,
{
    match (ramp, (pixel as &mut dyn Any).downcast_mut::<Rgb565>()) {
        (Some((ramp, at)), Some(pixel)) => {
            *pixel = Rgb565::from(RawU16::new(ramp.bits((num, a), at)));
        }
        _ => *pixel = colour(quick.rgb((key(num, a) << 15) as i32), col, row),
    }
}

/// [`RowWalk::background`] from the walk's parts: the table's row walk
/// (`None`: no table), the row's shadow columns and its width.
#[inline(always)]
fn background_at(
    table: &mut Option<TableRow>,
    shadows: &[(u32, u32)],
    width: u32,
    col: u32,
) -> Background {
    let Some(table) = table.as_mut() else {
        return Background {
            cell: None,
            end: width,
        };
    };
    let (parity, end) = table.at(col);
    let Some(parity) = parity else {
        return Background { cell: None, end };
    };
    let (shadowed, end) = coverage(shadows.iter().copied(), col, end);
    let lit = usize::from(!shadowed);
    Background {
        cell: Some(TableCell { parity, lit }),
        end,
    }
}

/// `D·gap` as a linear form of the pixel (Q32), from the ray direction's
/// components `d`; `None` where a part does not fit.
fn order_form(d: &[Lin; 3], gap: V3<I32F32>) -> Option<Lin> {
    let bits = |x: I32F32| x.to_bits();
    d[0].scale(bits(gap.x))?
        .add(&d[1].scale(bits(gap.y))?)?
        .add(&d[2].scale(bits(gap.z))?)
}

/// The table's cell at column `col` (`None`: the table does not extend
/// there), for a sphere pixel whose hit is beyond the table's plane;
/// `background` is the last one looked up, taken again from `col` on
/// only where it may have changed (columns rise along the row). (Out of
/// line: a few pixels a row at most, one copy for both its callers.)
#[inline(never)]
fn table_cell_at(
    table: &mut Option<TableRow>,
    shadows: &[(u32, u32)],
    width: u32,
    background: &mut Background,
    col: u32,
) -> Option<TableCell> {
    if col >= background.end {
        *background = background_at(table, shadows, width, col);
    }
    table.as_ref()?;
    background.cell
}

/// The table's pixel at column `col` of row `row` (`None`: the table
/// does not extend there) for a sphere pixel whose hit is beyond its
/// plane: [`table_cell_at`]'s cell in the draw's converted colours where
/// it has them (`painted`: its colour ignores the position), else its
/// `Rgb888` through `colour`. (Parity and lit-ness are 0 or 1: masked, no
/// bounds test.)
#[inline(always)]
fn table_pixel<C: Copy, F>(
    (table, shadows, width): (&mut Option<TableRow>, &[(u32, u32)], u32),
    background: &mut Background,
    painted: Option<&[[C; 2]; 2]>,
    (col, row): (u32, u32),
    colour: &F,
) -> Option<C>
where
    F: Fn(Rgb888, u32, u32) -> C,
{
    let TableCell { parity, lit } = table_cell_at(table, shadows, width, background, col)?;
    let (parity, lit) = (parity & 1, lit & 1);
    Some(match painted {
        Some(painted) => painted[parity][lit],
        None => colour(table.as_ref()?.colours[parity][lit], col, row),
    })
}

/// [`ExactRenderer::fill_cols`] for what the fast path does not cover, out
/// of line: inlined into the row walk (as LTO does when the exact variant
/// shares the binary) it crowds the walk's own code, while the exact
/// renderer's own loop keeps it inlined (out of line there, its `f32`
/// variants are dearer).
#[inline(never)]
pub(super) fn trace_cols<const N: usize, C, F>(
    exact: &ExactRenderer<N>,
    cols: Range<u32>,
    row: u32,
    buffer: &mut [C],
    colour: &F,
) where
    F: Fn(Rgb888, u32, u32) -> C,
{
    exact.fill_cols(cols, row, buffer, colour);
}
