//! The default renderer: scanline-coherent, one line buffer, one
//! `fill_contiguous` per row (a `fill_solid` for a row of sky alone).
//!
//! It draws the same picture as [`ExactRenderer`] without tracing every
//! pixel from scratch. Per frame it turns each sphere's silhouette and its
//! shadow on the table into a conic over the pixel grid
//! ([`conic`](crate::conic)); per row it solves those for spans, and walks
//! the table's checker lines ([`checker`](crate::checker)); so sky and table
//! pixels are runs of one colour, and only pixels inside a silhouette are
//! shaded one by one.
//!
//! A frame the fast path does not cover is traced per pixel by the exact
//! path, so every validated scene renders: see [`Renderer::is_fast`].

use crate::color::{QuickShade, Scaled255};
use crate::conic::{Conic, Lin, Overflow, RowSpan, SpanRows, Spans};
use crate::exact::ExactRenderer;
use crate::isqrt::isqrt_u128_top;
use crate::ramp::{is_rgb565, Ramp565};
use crate::row_axis::CellForm;
use crate::scanline::{coverage, fill_run, send_row};
use crate::sky::SkyRows;
use crate::sphere_row::{skip_row, PolyRows, SphereForms, SphereStep};
use crate::table_row::{LinesForm, TableForms, TableRow};
use crate::vec3::V3;
use crate::wide::{mul_i128_i32, mul_i64_wide, wide_mul_q32};
use crate::{Scene, SceneError, LINE_PIXELS};
use core::any::Any;
use core::ops::Range;
use core::slice;
use embedded_graphics_core::pixelcolor::raw::RawU16;
use embedded_graphics_core::pixelcolor::{BinaryColor, Rgb565, Rgb888};
use embedded_graphics_core::prelude::*;
use embedded_graphics_core::primitives::Rectangle;
use fixed::types::I32F32;

/// The scanline-coherent renderer of a scene for one frame size.
///
/// ```
/// # use embedded_graphics::{mock_display::MockDisplay, pixelcolor::Rgb565, prelude::*};
/// let scene = fixray::scenes::table();
/// let renderer = fixray::Renderer::new(&scene, Size::new(16, 12))?;
/// assert!(renderer.is_fast());
/// let mut display: MockDisplay<Rgb565> = MockDisplay::new();
/// renderer.draw(&mut display).unwrap();
/// // The top-left corner is blue sky; above the centre, the lit red sphere.
/// assert!(display.get_pixel(Point::new(0, 0)).unwrap().b() > 25);
/// let ball = display.get_pixel(Point::new(7, 4)).unwrap();
/// assert!(ball.r() > 20 && ball.b() < 8);
/// # Ok::<(), fixray::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Renderer<const N: usize> {
    exact: ExactRenderer<N>,
    fast: Option<Fast<N>>,
}

/// Everything the fast path needs per frame.
#[derive(Clone, Copy, Debug)]
struct Fast<const N: usize> {
    /// Sphere indices by increasing power of the eye, `|oc|² − r²`: for
    /// disjoint spheres, a ray that meets two meets the first one first.
    order: [usize; N],
    /// Each visible sphere's silhouette (`None`: entirely behind the eye).
    silhouettes: [Option<Silhouette>; N],
    /// Each sphere's shadow on the table (all `None` if the table is never
    /// lit).
    shadows: [Option<Spans>; N],
    table: Option<TableForms>,
}

/// A sphere in front of the eye, as forms over the pixel grid.
#[derive(Clone, Copy, Debug)]
struct Silhouette {
    /// The discriminant `B² − A·C` over `|uu|`.
    spans: Spans,
    /// What [`SphereStep`] needs.
    forms: SphereForms,
    colour: QuickShade,
}

impl<const N: usize> Renderer<N> {
    /// Prepares `scene` for a `size` frame (the limits are those of
    /// [`ExactRenderer::new`]).
    pub fn new(scene: &Scene<N>, size: Size) -> Result<Self, SceneError> {
        let exact = ExactRenderer::new(scene, size)?;
        Ok(Self {
            fast: Fast::new(&exact, scene),
            exact,
        })
    }

    /// Whether this frame takes the scanline-coherent path. It does unless
    /// a sphere straddles the plane of the eye, two spheres intersect, a
    /// sphere can shadow another, a sphere crosses the table plane, or a
    /// form does not fit the fast path's formats; then every pixel is traced
    /// by [`ExactRenderer`] (the same picture, slower).
    pub fn is_fast(&self) -> bool {
        self.fast.is_some()
    }

    /// The frame size this renderer was prepared for.
    pub fn size(&self) -> Size {
        self.exact.size
    }

    /// Draws the whole frame at the display's origin.
    ///
    /// Colours go through `D::Color::from(Rgb888)`, except that for an
    /// `Rgb565` display the sphere pixels are shaded straight to its bits:
    /// the same colours, tested against the conversion (the `'static`
    /// bound lets the renderer tell `Rgb565` apart, at compile time).
    pub fn draw<D>(&self, display: &mut D) -> Result<(), D::Error>
    where
        D: DrawTarget,
        D::Color: From<Rgb888> + 'static,
    {
        self.draw_rows(display, 0..self.exact.size.height)
    }

    /// Draws rows `rows` (clipped to the frame), top to bottom, each as one
    /// `fill_contiguous` per [`LINE_PIXELS`] columns, or, where a row shows
    /// only the sky (and its colour ignores the position), one `fill_solid`
    /// of the whole row.
    pub fn draw_rows<D>(&self, display: &mut D, rows: Range<u32>) -> Result<(), D::Error>
    where
        D: DrawTarget,
        D::Color: From<Rgb888> + 'static,
    {
        self.draw_rows_mapped(display, rows, true, |rgb, _, _| D::Color::from(rgb))
    }

    /// Draws the whole frame on a 1-bit display through 4×4 ordered
    /// dithering on luma ([`dither`](crate::dither::dither)).
    pub fn draw_dithered<D>(&self, display: &mut D) -> Result<(), D::Error>
    where
        D: DrawTarget<Color = BinaryColor>,
    {
        self.draw_rows_dithered(display, 0..self.exact.size.height)
    }

    /// [`Renderer::draw_rows`] for a 1-bit display, dithered.
    pub fn draw_rows_dithered<D>(&self, display: &mut D, rows: Range<u32>) -> Result<(), D::Error>
    where
        D: DrawTarget<Color = BinaryColor>,
    {
        self.draw_rows_mapped(display, rows, false, crate::dither::dither)
    }

    /// The scanline loop. `plain`: `colour` is `D::Color::from`, so it
    /// ignores the position (a run of one colour is converted once), and
    /// an `Rgb565` sphere pixel may be shaded straight to its bits.
    fn draw_rows_mapped<D, F>(
        &self,
        display: &mut D,
        rows: Range<u32>,
        plain: bool,
        colour: F,
    ) -> Result<(), D::Error>
    where
        D: DrawTarget,
        D::Color: 'static,
        F: Fn(Rgb888, u32, u32) -> D::Color,
    {
        let mut line = [colour(Rgb888::BLACK, 0, 0); LINE_PIXELS];
        let size = self.exact.size;
        let mut steppers = self
            .fast
            .as_ref()
            .and_then(|fast| fast.steppers(&self.exact, rows.start));
        // One walk for all rows, refilled in place: it is a few hundred
        // bytes, and a copy per row cost more than its set-up.
        let mut walk = RowWalk::empty(size.width);
        if let Some(fast) = self
            .fast
            .as_ref()
            .filter(|_| shades_rgb565::<D::Color>(plain))
        {
            walk.fill_ramps(fast);
        }
        // The table's four colours converted once for the draw (and the
        // sky once a row), where the colour ignores the position.
        let table_colours = self.fast.as_ref().and_then(|fast| fast.table.as_ref());
        let table_colours = table_colours.map_or([[Rgb888::BLACK; 2]; 2], |forms| forms.colours);
        let paint = Paint {
            plain,
            table: table_colours.map(|pair| pair.map(|rgb| colour(rgb, 0, 0))),
        };
        for row in rows.start..rows.end.min(size.height) {
            let fast_row = match (self.fast.as_ref(), steppers.as_mut()) {
                (Some(fast), Some(steppers)) => {
                    fast.row(&self.exact, row, steppers, &mut walk).is_some()
                }
                _ => false,
            };
            // A row of sky alone is one colour: the display fills it, and
            // the line buffer is not written (about 400 instructions a row
            // on a M0, for 54 of `table`'s 240 rows).
            if let (true, true, Some(sky)) = (fast_row, plain, walk.sky_only()) {
                let area = Rectangle::new(Point::new(0, row as i32), Size::new(size.width, 1));
                display.fill_solid(&area, colour(sky, 0, row))?;
                continue;
            }
            send_row(display, &mut line, row, size.width, |cols, buffer| {
                if fast_row {
                    walk.fill(self, cols, row, buffer, &paint, &colour)
                } else {
                    trace_cols(&self.exact, cols, row, buffer, &colour)
                }
            })?;
        }
        Ok(())
    }
}

impl<const N: usize> Fast<N> {
    /// The per-frame forms, or `None` if the frame is outside the fast path.
    fn new(exact: &ExactRenderer<N>, scene: &Scene<N>) -> Option<Self> {
        let basis = &exact.basis;
        let bits = |x: I32F32| x.to_bits();
        let dir = |f: I32F32, c: I32F32, r: I32F32| Lin {
            c: bits(f),
            u: bits(c),
            v: bits(r),
        };
        let (f, sc, sr) = (basis.forward, basis.step_col, basis.step_row);
        let d = [
            dir(f.x, sc.x, sr.x),
            dir(f.y, sc.y, sr.y),
            dir(f.z, sc.z, sr.z),
        ];
        let dot_lin = |v: V3<I32F32>| -> Option<Lin> {
            d[0].scale(bits(v.x))?
                .add(&d[1].scale(bits(v.y))?)?
                .add(&d[2].scale(bits(v.z))?)
        };
        let a = Conic::product(&d[0], &d[0])?
            .add(&Conic::product(&d[1], &d[1])?)?
            .add(&Conic::product(&d[2], &d[2])?)?;
        // The pixel loop keeps A = D·D in [1, 2) (its 1/A table), with 2⁻¹²
        // to spare: A·n·L and the chord stay under 2 in size though each is
        // within 1.1·10⁻⁴ (sphere_row.rs). A is convex, so its largest
        // value is at a corner.
        // (Checked products by the corner's coordinates, from 32-bit
        // pieces: Rust's i128 products were 72 library calls a frame on a
        // M0. |u|, |v| < 2¹³, so u·v fits an i32.)
        let (w, h) = (exact.size.width as i32, exact.size.height as i32);
        for (u, v) in [
            (1 - w, 1 - h),
            (1 - w, h - 1),
            (w - 1, 1 - h),
            (w - 1, h - 1),
        ] {
            let at = [
                mul_i128_i32(a.uu, u * u)?,
                mul_i128_i32(a.uv, u * v)?,
                mul_i128_i32(a.vv, v * v)?,
                mul_i128_i32(a.u, u)?,
                mul_i128_i32(a.v, v)?,
            ]
            .into_iter()
            .try_fold(a.c, i128::checked_add)?;
            if at >= (2 << 64) - (1 << 52) {
                return None;
            }
        }
        let light = exact.light;
        let margin = I32F32::from_bits(1 << 24);
        let table = exact.table.as_ref();

        let mut silhouettes = [None; N];
        let ambient = scene.light().ambient;
        let prepared = exact.spheres.iter().zip(scene.spheres());
        for (slot, (sphere, spec)) in silhouettes.iter_mut().zip(prepared) {
            let albedo = spec.albedo;
            let radius = sphere.radius;
            // (centre − eye)·F: where the sphere is along the view.
            let ahead = -sphere.oc.dot(f);
            if ahead < -radius - margin {
                continue; // entirely behind the eye: never seen
            }
            if ahead <= radius + margin {
                return None; // straddles the plane of the eye
            }
            if let Some(table) = table {
                let (bottom, top) = (sphere.centre.y - radius, sphere.centre.y + radius);
                let same_side = if table.offset > I32F32::ZERO {
                    bottom >= table.height
                } else {
                    top <= table.height
                };
                if !same_side {
                    return None; // the table may hide part of it
                }
            }
            let b = dot_lin(sphere.oc)?;
            let d_l = dot_lin(light)?;
            let disc = Conic::product(&b, &b)?.sub(&a.scale(bits(sphere.c))?)?;
            let spans = disc.spans()?;
            let (sigma, _) = isqrt_u128_top(spans.scale as u128);
            // g = G/r, G = A·(oc·L) − B·(D·L).
            let g = a
                .scale(bits(sphere.oc.dot(light)))?
                .sub(&Conic::product(&b, &d_l)?)?
                .scale(bits(sphere.inv_radius))?;
            if !PolyRows::fits(&g) || !PolyRows::fits(&a) {
                return None;
            }
            let sigma = i64::try_from(sigma).ok()?;
            let sigma_over_r =
                i64::try_from(mul_i64_wide(sigma, bits(sphere.inv_radius)) >> 32).ok()?;
            *slot = Some(Silhouette {
                spans,
                forms: SphereForms {
                    g,
                    a,
                    d_l,
                    sigma_over_r,
                    seconds: PolyRows::second_q30(&g).zip(PolyRows::second_q30(&a)),
                },
                colour: QuickShade::new(albedo, ambient),
            });
        }

        // Disjoint spheres (touching allowed), none able to shadow another.
        for (i, one) in exact.spheres.iter().enumerate() {
            for other in &exact.spheres[i + 1..] {
                let gap = one.centre.sub(other.centre);
                let reach = one.radius + other.radius;
                let dist_sq = wide_mul_q32(gap.x, gap.x)
                    + wide_mul_q32(gap.y, gap.y)
                    + wide_mul_q32(gap.z, gap.z);
                if dist_sq < wide_mul_q32(reach, reach) {
                    return None;
                }
                // The other's shadow cylinder (along ±L) reaching this one.
                let along = gap.dot(light);
                let perp_sq = dist_sq - wide_mul_q32(along, along);
                let reach = reach + margin;
                if perp_sq < wide_mul_q32(reach, reach) {
                    return None;
                }
            }
        }

        let mut shadows = [None; N];
        let table = match table {
            None => None,
            Some(table) => {
                let w = Lin {
                    c: -d[1].c,
                    u: -d[1].u,
                    v: -d[1].v,
                };
                let offset = bits(table.offset);
                if light.y > I32F32::ZERO {
                    for (slot, sphere) in shadows.iter_mut().zip(&exact.spheres) {
                        if sphere.centre.y - sphere.radius < table.height {
                            return None; // its line test would count rays below
                        }
                        // P − centre = q/w with q = w·oc + offset·D.
                        let oc = [sphere.oc.x, sphere.oc.y, sphere.oc.z];
                        let mut q = [Lin::default(); 3];
                        for (q, (d, oc)) in q.iter_mut().zip(d.iter().zip(oc)) {
                            *q = w.scale(bits(oc))?.add(&d.scale(offset)?)?;
                        }
                        let l_q = q[0]
                            .scale(bits(light.x))?
                            .add(&q[1].scale(bits(light.y))?)?
                            .add(&q[2].scale(bits(light.z))?)?;
                        let q_sq = Conic::product(&q[0], &q[0])?
                            .add(&Conic::product(&q[1], &q[1])?)?
                            .add(&Conic::product(&q[2], &q[2])?)?;
                        let w_r = Conic::product(&w, &w)?.scale(bits(sphere.radius_sq))?;
                        let shadow = Conic::product(&l_q, &l_q)?
                            .sub(&q_sq.sub(&w_r)?.scale(bits(exact.light_sq))?)?;
                        *slot = Some(shadow.spans()?);
                    }
                }
                let shade = |colour: &Scaled255, lit| colour.shade(exact.shade(light.y, lit));
                let (eye, half) = (
                    (bits(basis.eye.x), bits(basis.eye.z)),
                    bits(table.half_extent),
                );
                // Lines forms where they apply; one that does not fit the
                // formats sends the frame to the exact path.
                let height = exact.size.height;
                let lines = |dir: &Lin, eye: i64| match w.u == 0 && dir.u != 0 {
                    true => LinesForm::new(&w, dir, offset, eye, half, height).map(Some),
                    false => Some(None),
                };
                let cells = |dir: &Lin, eye: i64| match w.u == 0 && dir.u == 0 && offset != 0 {
                    true => CellForm::new(&w, dir, offset, eye, half, height).map(Some),
                    false => Some(None),
                };
                Some(TableForms {
                    offset,
                    eye,
                    half,
                    dir: (d[0], d[2]),
                    w,
                    lines: (lines(&d[0], eye.0)?, lines(&d[2], eye.1)?),
                    cells: (cells(&d[0], eye.0)?, cells(&d[2], eye.1)?),
                    colours: [
                        [shade(&table.even, false), shade(&table.even, true)],
                        [shade(&table.odd, false), shade(&table.odd, true)],
                    ],
                })
            }
        };

        let mut order = [0; N];
        for (index, slot) in order.iter_mut().enumerate() {
            *slot = index;
        }
        order.sort_unstable_by_key(|&index| exact.spheres[index].c);
        Some(Self {
            order,
            silhouettes,
            shadows,
            table,
        })
    }

    /// Every conic's spans, and the sky, from row `row` on.
    // Out of line: once a draw, and inlined, its temporaries (the walks'
    // i128 start values) took 330 bytes of the row loop's stack.
    #[inline(never)]
    fn steppers(&self, exact: &ExactRenderer<N>, row: u32) -> Option<Steppers<N>> {
        let v0 = exact.size.height as i32 - 2 * row as i32 - 1;
        // The walks of `g` and `A` start at column 0.
        let u0 = 1 - exact.size.width as i32;
        let mut steppers = Steppers {
            sky: SkyRows::new(exact.zenith, exact.horizon, exact.size.height, row),
            silhouettes: [Ok(SpanRows::default()); N],
            polys: [(PolyRows::default(), PolyRows::default()); N],
            shadows: [Ok(SpanRows::default()); N],
        };
        let spheres = steppers.silhouettes.iter_mut().zip(&mut steppers.polys);
        for ((slot, polys), silhouette) in spheres.zip(&self.silhouettes) {
            if let Some(silhouette) = silhouette {
                *slot = silhouette.spans.rows(v0, exact.size.height);
                *polys = (
                    PolyRows::new(&silhouette.forms.g, (u0, v0)),
                    PolyRows::new(&silhouette.forms.a, (u0, v0)),
                );
            }
        }
        for (slot, shadow) in steppers.shadows.iter_mut().zip(&self.shadows) {
            if let Some(spans) = shadow {
                *slot = spans.rows(v0, exact.size.height);
            }
        }
        Some(steppers)
    }

    /// Row `row`'s spans and table walk into `walk`, or `None` to trace
    /// it per pixel; steps `steppers` to the next row.
    fn row(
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
        let mut failed = false;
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
            // A span that could not be stepped: this row is traced per
            // pixel, but the forms still step (rows below need them).
            match stepper.next() {
                Ok(Some(span)) => {
                    sphere_row(
                        slot,
                        index,
                        &silhouette.forms,
                        polys,
                        &span,
                        (v, size.width),
                    );
                }
                Ok(None) => skip_row(polys),
                Err(_) => {
                    failed = true;
                    skip_row(polys);
                }
            }
        }
        for (cols, sphere) in walk.cols.iter_mut().zip(&walk.spheres) {
            *cols = sphere
                .as_ref()
                .map_or((0, 0), |sphere| (sphere.first, sphere.end));
        }
        // The row's shadow spans, the empty ones left out.
        walk.shadow_count = 0;
        for (shadow, stepper) in self.shadows.iter().zip(&mut steppers.shadows) {
            if shadow.is_none() {
                continue;
            }
            match stepper.as_mut().map_err(|e| *e).and_then(SpanRows::next) {
                Ok(Some(span)) => {
                    let cols = span.cols(size.width, 0);
                    if let (true, Some(slot)) =
                        (cols.0 < cols.1, walk.shadows.get_mut(walk.shadow_count))
                    {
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
}

/// A sphere's state on row `v` from its span there, into `slot` (left
/// `None` where no pixel of the row is inside); steps `polys` to the next
/// row. Out of line: inlined, its state crowded the registers of the row's
/// other set-up. (Written in place: a returned `SphereRow` was copied.)
#[inline(never)]
fn sphere_row(
    slot: &mut Option<SphereRow>,
    index: usize,
    forms: &SphereForms,
    polys: &mut (PolyRows, PolyRows),
    span: &RowSpan,
    (v, width): (i32, u32),
) {
    *slot = sphere_row_state(index, forms, polys, span, (v, width));
}

/// [`sphere_row`]'s state.
#[inline(always)]
fn sphere_row_state(
    index: usize,
    forms: &SphereForms,
    polys: &mut (PolyRows, PolyRows),
    span: &RowSpan,
    (v, width): (i32, u32),
) -> Option<SphereRow> {
    let (first, end) = span.cols(width, 1);
    if first >= end {
        skip_row(polys);
        return None;
    }
    let u0 = 2 * first as i32 + 1 - width as i32;
    let at = (v, u0, end - first);
    // The sphere's columns are those inside the silhouette, so that the
    // walk never needs the background under it; a state outside the fast
    // formats keeps the padded span, which the exact path traces.
    let padded = SphereRow {
        index,
        first,
        end,
        step: Err(Overflow),
    };
    let Ok(found) = SphereStep::new(forms, polys, span, at) else {
        return Some(padded);
    };
    let (step, lo, hi) = found?;
    Some(SphereRow {
        index,
        first: first + lo,
        end: first + hi,
        step: Ok(step),
    })
}

/// Every conic's row-to-row state during one `draw_rows` call.
#[derive(Clone, Copy, Debug)]
struct Steppers<const N: usize> {
    sky: SkyRows,
    silhouettes: [Result<SpanRows, Overflow>; N],
    /// Each silhouette's `g` and `A` along the rows.
    polys: [(PolyRows, PolyRows); N],
    shadows: [Result<SpanRows, Overflow>; N],
}

/// A sphere on one row: its columns and its stepped state.
#[derive(Clone, Copy, Debug)]
struct SphereRow {
    index: usize,
    /// The columns inside the silhouette; with `step` an `Err`, the padded
    /// span's.
    first: u32,
    end: u32,
    /// `Err`: a value outside the fast formats; the exact path traces
    /// these pixels.
    step: Result<SphereStep, Overflow>,
}

/// Which spheres' columns hold a column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Cover {
    /// None: the background shows.
    Open,
    /// The sphere in this slot of [`RowWalk::spheres`] alone.
    One(usize),
    /// Two or more.
    Many,
}

/// How a draw colours its background runs: `plain` (the colour ignores the
/// position, so a run is one colour) and then the table's four colours
/// converted (`[parity][lit]`).
struct Paint<C> {
    plain: bool,
    table: [[C; 2]; 2],
}

/// One row being walked left to right.
#[derive(Clone, Copy, Debug)]
struct RowWalk<const N: usize> {
    sky: Rgb888,
    /// In power order (`None`: not on this row).
    spheres: [Option<SphereRow>; N],
    /// Each slot's columns `[first, end)`, `(0, 0)` for `None`: apart, for
    /// [`RowWalk::coverage`], which reads nothing else of them.
    cols: [(u32, u32); N],
    /// The shadow columns `[first, end)` on this row, the first
    /// `shadow_count` of them (each a sphere's, none empty).
    shadows: [(u32, u32); N],
    shadow_count: usize,
    table: Option<TableRow>,
    width: u32,
    /// Each sphere's (by index) colours as `Rgb565` steps, made for a draw
    /// that shades straight to `Rgb565` ([`shades_rgb565`]); 772 bytes
    /// each, so they live here, for the draw, not in the [`Renderer`].
    ramps: [Ramp565; N],
    /// Each sphere's step of its ramp at the last pixel shaded through it,
    /// where the next search starts.
    ramp_at: [usize; N],
}

impl<const N: usize> RowWalk<N> {
    /// A walk with nothing on it, for [`Fast::row`] to fill.
    fn empty(width: u32) -> Self {
        Self {
            sky: Rgb888::BLACK,
            spheres: [None; N],
            cols: [(0, 0); N],
            shadows: [(0, 0); N],
            shadow_count: 0,
            table: None,
            width,
            ramps: [Ramp565::default(); N],
            ramp_at: [0; N],
        }
    }

    /// The sky's colour, if it is all this row shows: no sphere on it, and
    /// no table.
    fn sky_only(&self) -> Option<Rgb888> {
        let table = self.table.as_ref().is_some_and(TableRow::shows);
        (!table && self.spheres.iter().all(Option::is_none)).then_some(self.sky)
    }

    /// Makes each visible sphere's ramp.
    fn fill_ramps(&mut self, fast: &Fast<N>) {
        for (ramp, silhouette) in self.ramps.iter_mut().zip(&fast.silhouettes) {
            if let Some(silhouette) = silhouette {
                ramp.fill(&silhouette.colour);
            }
        }
    }

    /// Fills `buffer` with columns `cols` (which follow the last call's).
    fn fill<C, F>(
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
        let plain = paint.plain;
        let sky = colour(self.sky, cols.start, row);
        let mut col = cols.start;
        // The pixels from `col` on.
        let mut rest = buffer;
        // Each of the two is looked up again only where it may change.
        let (mut background, mut background_end) = (None, col);
        let (mut covered, mut cover_end) = (Cover::Open, col);
        let rgb565 = shades_rgb565::<C>(plain);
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
                // The common case, straight to the pixel loop: one sphere,
                // in the fast formats, shaded to Rgb565 bits.
                if let (Cover::One(slot), true) = (covered, rgb565) {
                    if self.shade_rgb565(slot, pixels) {
                        col = end;
                        continue;
                    }
                }
                self.fill_spheres(renderer, (col, row), pixels, plain, colour);
                col = end;
                continue;
            }
            if col >= background_end {
                (background, background_end) = self.background(col);
            }
            let end = background_end.min(cover_end).min(cols.end).max(col + 1);
            let Some((pixels, tail)) = rest.split_at_mut_checked((end - col) as usize) else {
                return;
            };
            rest = tail;
            if plain {
                let table = background.and_then(|(parity, lit): (usize, usize)| {
                    paint.table.get(parity).and_then(|pair| pair.get(lit))
                });
                fill_run(pixels, table.copied().unwrap_or(sky));
            } else {
                let rgb = self.background_rgb(background);
                for (pixel, c) in pixels.iter_mut().zip(col..end) {
                    *pixel = colour(rgb, c, row);
                }
            }
            col = end;
        }
    }

    /// The colour of a [`background`](Self::background).
    fn background_rgb(&self, background: Option<(usize, usize)>) -> Rgb888 {
        let table = self.table.as_ref().map(|table| table.colours);
        let colour = background.zip(table).and_then(|((parity, lit), colours)| {
            colours.get(parity).and_then(|pair| pair.get(lit)).copied()
        });
        colour.unwrap_or(self.sky)
    }

    /// What shows at `col` outside the spheres, the sky (`None`) or the
    /// table's colour `[parity][lit]` (see [`TableRow::colours`]), and the
    /// first column after it where that may change.
    fn background(&mut self, col: u32) -> (Option<(usize, usize)>, u32) {
        let Some(table) = self.table.as_mut() else {
            return (None, self.width);
        };
        let (parity, end) = table.at(col);
        let Some(parity) = parity else {
            return (None, end);
        };
        let shadows = self.shadows.get(..self.shadow_count).unwrap_or(&[]);
        let (shadowed, end) = coverage(shadows.iter().copied(), col, end);
        (Some((parity, usize::from(!shadowed))), end)
    }

    /// Which silhouettes' columns cover `col`, and the first column after
    /// it where that may change.
    fn coverage(&self, col: u32) -> (Cover, u32) {
        let (mut cover, mut end) = (Cover::Open, self.width);
        for (slot, &(first, stop)) in self.cols.iter().enumerate() {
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

    /// Pixels from `col` on, inside the columns of one or more spheres
    /// (the same ones for all of them): each pixel takes the first sphere,
    /// in power order, whose silhouette holds it. Every sphere whose
    /// columns these are steps once per pixel.
    fn fill_spheres<C, F>(
        &mut self,
        renderer: &Renderer<N>,
        (col, row): (u32, u32),
        pixels: &mut [C],
        plain: bool,
        colour: &F,
    ) where
        C: 'static,
        F: Fn(Rgb888, u32, u32) -> C,
    {
        let Some(fast) = renderer.fast.as_ref() else {
            return;
        };
        // The spheres whose columns these are, in power order.
        let mut active = [0; N];
        let mut count = 0;
        for (slot, sphere) in self.spheres.iter().enumerate() {
            let Some(sphere) = sphere else { continue };
            if sphere.first <= col && col < sphere.end {
                let fits = matches!(fast.silhouettes.get(sphere.index), Some(Some(_)));
                if sphere.step.is_err() || !fits {
                    // A value outside the fast formats: trace these exactly.
                    let cols = col..col + pixels.len() as u32;
                    trace_cols(&renderer.exact, cols, row, pixels, colour);
                    self.skip_spheres(col, pixels.len() as u32);
                    return;
                }
                if let Some(active) = active.get_mut(count) {
                    *active = slot;
                    count += 1;
                }
            }
        }
        if count == 1 {
            // The common case: one sphere, its state in locals.
            if shades_rgb565::<C>(plain) && self.shade_rgb565(active[0], pixels) {
                return;
            }
            let Some(Some(sphere)) = self.spheres.get_mut(active[0]) else {
                return;
            };
            let silhouette = fast.silhouettes.get(sphere.index);
            let (Ok(step), Some(Some(silhouette))) = (&mut sphere.step, silhouette) else {
                return;
            };
            shade_run(step, &silhouette.colour, pixels, (col, row), colour);
            return;
        }
        for (pixel, c) in pixels.iter_mut().zip(col..) {
            let mut rgb = None;
            for &slot in active.get(..count).unwrap_or(&[]) {
                let Some(Some(sphere)) = self.spheres.get_mut(slot) else {
                    continue;
                };
                let silhouette = fast.silhouettes.get(sphere.index);
                let (Ok(step), Some(Some(silhouette))) = (&mut sphere.step, silhouette) else {
                    continue;
                };
                if let Some(n_dot_l) = step.next() {
                    rgb = rgb.or_else(|| Some(silhouette.colour.rgb(n_dot_l)));
                }
            }
            match rgb {
                Some(rgb) => *pixel = colour(rgb, c, row),
                // Not reached: the columns are inside every active
                // sphere's silhouette. Were they not, the pixel is traced.
                None => trace_cols(
                    &renderer.exact,
                    c..c + 1,
                    row,
                    slice::from_mut(pixel),
                    colour,
                ),
            }
        }
    }

    /// Shades `pixels` (`Rgb565` ones: see [`shade_run_rgb565`]) through
    /// the ramp of the sphere in slot `slot`, if its state is in the fast
    /// formats; `false`, with nothing written, if not.
    fn shade_rgb565<C: 'static>(&mut self, slot: usize, pixels: &mut [C]) -> bool {
        let Some(Some(SphereRow {
            index,
            step: Ok(step),
            ..
        })) = self.spheres.get_mut(slot)
        else {
            return false;
        };
        match (self.ramps.get(*index), self.ramp_at.get_mut(*index)) {
            (Some(ramp), Some(at)) => {
                shade_run_rgb565(step, ramp, at, pixels);
                true
            }
            _ => false,
        }
    }

    /// Steps the spheres whose columns hold `col` over `count` pixels that
    /// were traced exactly.
    fn skip_spheres(&mut self, col: u32, count: u32) {
        for sphere in self.spheres.iter_mut().flatten() {
            if sphere.first <= col && col < sphere.end {
                if let Ok(step) = &mut sphere.step {
                    for _ in 0..count {
                        step.next();
                    }
                }
            }
        }
    }
}

/// [`ExactRenderer::fill_cols`] for what the fast path does not cover, out
/// of line: where LTO inlined it into the row walk (as it did when the exact
/// variant shared the binary) the walk's own code got worse by about 3
/// instructions a pixel, while the exact renderer's own loop keeps it
/// inlined (out of line there, its `f32` variants cost 20 % more on a M4F).
#[inline(never)]
fn trace_cols<const N: usize, C, F>(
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

/// Whether a draw into `C` pixels, `plain` (colours by `C::from`), shades
/// spheres straight to `Rgb565` bits: whether `C` is `Rgb565`.
fn shades_rgb565<C: 'static>(plain: bool) -> bool {
    plain && is_rgb565::<C>()
}

/// [`shade_run`] for `Rgb565` pixels and `D::Color::from`: the same
/// colours, from the sphere's [`Ramp565`] (`*at` is its step at the last
/// pixel), without the trip through `Rgb888`. (`C` is `Rgb565` here: the
/// cast below only names the type, for the compiler, which removes it.)
///
/// A loop of its own: one `shade_run` taking the pixel's colouring as a
/// closure measured 0.6 instructions per frame pixel dearer on a M0 (57.4
/// against 56.8). Four pixels a loop step: each loop-carried value that
/// does not fit the registers is then loaded and stored once for four
/// pixels, not for each (2 a frame pixel fewer than one pixel a step; 8
/// pixels a step was dearer again).
#[inline(never)]
fn shade_run_rgb565<C: 'static>(
    step: &mut SphereStep,
    ramp: &Ramp565,
    at: &mut usize,
    pixels: &mut [C],
) {
    // Away from the frame's centre A stays at least 1, and the key needs
    // no clamp: one comparison per run (0.9 instructions a frame pixel
    // fewer on a M0, the frame unchanged).
    if step.a_at_least_one() {
        shade_loop(step, at, pixels, |ratio, at| {
            ramp.bits_at_least_one(ratio, at)
        });
    } else {
        shade_loop(step, at, pixels, |ratio, at| ramp.bits(ratio, at));
    }
}

/// [`shade_run_rgb565`]'s loop, with the ramp's search `bits`.
#[inline(always)]
fn shade_loop<C: 'static>(
    step: &mut SphereStep,
    at: &mut usize,
    pixels: &mut [C],
    bits: impl Fn((i32, i32), &mut usize) -> u16,
) {
    let (mut state, mut step_at) = (*step, *at);
    let mut shade = |pixel: &mut C| {
        let bits = bits(state.next_ratio(), &mut step_at);
        if let Some(pixel) = (pixel as &mut dyn Any).downcast_mut::<Rgb565>() {
            *pixel = Rgb565::from(RawU16::new(bits));
        }
    };
    let mut fours = pixels.chunks_exact_mut(4);
    for four in &mut fours {
        four.iter_mut().for_each(&mut shade);
    }
    fours.into_remainder().iter_mut().for_each(shade);
    (*step, *at) = (state, step_at);
}

/// The pixel loop of one sphere over `pixels` (from column `col` of row
/// `row`), all inside its silhouette; out of line so that its state has
/// the registers to itself.
#[inline(never)]
fn shade_run<C, F>(
    step: &mut SphereStep,
    shade: &QuickShade,
    pixels: &mut [C],
    (col, row): (u32, u32),
    colour: &F,
) where
    F: Fn(Rgb888, u32, u32) -> C,
{
    let (mut state, shade) = (*step, *shade);
    for (pixel, c) in pixels.iter_mut().zip(col..) {
        *pixel = colour(shade.rgb(state.next_inside()), c, row);
    }
    *step = state;
}
