//! The default renderer: scanline-coherent, one line buffer, one
//! `fill_contiguous` per row (a `fill_solid` for a row of sky alone).
//!
//! It draws the same picture as [`ExactRenderer`] without tracing every
//! pixel from scratch. Per frame it turns each sphere's silhouette and its
//! shadow on the table into a conic over the pixel grid
//! ([`conic`](crate::scan::conic)); per row it solves those for spans, and walks
//! the table's checker lines ([`checker`](crate::scan::checker)); so sky and table
//! pixels are runs of one colour, and only pixels inside a silhouette are
//! shaded one by one.
//!
//! A sphere that others can shadow, or that crosses the table's plane,
//! tests each pixel from its stepped normal
//! ([`shadow_test`](crate::scan::shadow_test)). Pixels the stepped forms
//! cannot decide (a sphere across the plane of the eye, three spheres on
//! one pixel, a run outside the fast formats) are traced per pixel by the
//! exact path, and a frame the fast path does not cover at all (the eye
//! inside a sphere), every pixel: see [`Renderer::is_fast`] and
//! [`Renderer::traced_pixels`].

mod pixel_loop;
mod row_setup;
mod row_walk;

use self::pixel_loop::shades_rgb565;
use self::row_walk::{trace_cols, Paint, RowWalk};
use crate::arith::root::isqrt_u128_top_fast;
use crate::arith::wide::{checked_mul_i64_i32, mul_i64_wide, mul_q32_wide};
use crate::display::color::{QuickShade, Scaled255};
use crate::display::draw::{DrawDithered, DrawRows};
use crate::display::scanline::{Lined, Rows};
use crate::display::sink::{Lent, RowSink};
use crate::model::error::SceneError;
use crate::model::scene::Scene;
use crate::model::vec3::V3;
use crate::scan::column_a::{a_form, directions, AForms};
use crate::scan::conic::{Conic, Lin, Spans};
#[cfg(feature = "materials")]
use crate::scan::glint;
#[cfg(feature = "materials")]
use crate::scan::mirror::Mirrors;
use crate::scan::row_axis::CellForm;
use crate::scan::shadow_test::{Caster, Plane, Receiver, TableSide, MAX_CASTERS};
use crate::scan::sphere_row::{PolyRows, SphereForms};
use crate::scan::straddle::Straddle;
#[cfg(feature = "materials")]
use crate::scan::table_row::TableRow;
use crate::scan::table_row::{LevelRows, LinesForm, TableForms};
use crate::trace::exact::ExactRenderer;
use crate::trace::exact::PreparedSphere;
use core::ops::Range;
use embedded_graphics_core::pixelcolor::{BinaryColor, Rgb565, Rgb888};
use embedded_graphics_core::prelude::*;
use fixed::types::{I32F32, U32F32};

/// The scanline-coherent renderer of a scene for one frame size.
///
/// ```
/// # use embedded_graphics::{mock_display::MockDisplay, pixelcolor::Rgb565, prelude::*};
/// use fixray::prelude::*;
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
    /// The mirror spheres' bounce forms ([`mirror`](crate::scan::mirror)),
    /// for the fast path's mirror pixels.
    #[cfg(feature = "materials")]
    mirrors: Option<Mirrors<N>>,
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
    /// `A = D·D` as a column's part plus a row's ([`column_a`](crate::scan::column_a)).
    a_parts: AForms,
    /// How many spheres have shadow tests (`Silhouette::receiver`).
    receivers: usize,
    /// For each sphere that reaches below the table's plane, the side of
    /// its shadow's columns that it shadows ([`TableSide`]).
    shadow_sides: [Option<TableSide>; N],
    /// Whether any of `shadow_sides` is `Some` (most frames have none).
    any_side: bool,
    /// Each sphere across the plane of the eye, whose columns are traced
    /// ([`straddle`](crate::scan::straddle)); it has no silhouette.
    straddlers: [Option<Straddle>; N],
    any_straddler: bool,
    /// Whether the table has a highlight or a mirror: the rows that show
    /// it are traced per pixel, with their bounces.
    #[cfg(feature = "materials")]
    table_traced: bool,
}

/// A sphere in front of the eye, as forms over the pixel grid.
#[derive(Clone, Copy, Debug)]
struct Silhouette {
    /// The discriminant `B² − A·C` over `|uu|`.
    spans: Spans,
    /// What [`SphereStep`](crate::scan::sphere_row::SphereStep) needs.
    forms: SphereForms,
    colour: QuickShade,
    /// Its shadow tests, if another sphere can shadow it
    /// ([`shadow_test`](crate::scan::shadow_test)).
    receiver: Option<Receiver>,
}

impl<const N: usize> Renderer<N> {
    /// Prepares `scene` for a `size` frame (the limits are those of
    /// [`ExactRenderer::new`]).
    pub fn new(scene: &Scene<N>, size: Size) -> Result<Self, SceneError> {
        let exact = ExactRenderer::new(scene, size)?;
        Ok(Self {
            fast: Fast::new(&exact, scene),
            #[cfg(feature = "materials")]
            mirrors: Mirrors::new(&exact),
            exact,
        })
    }

    /// Whether this frame takes the scanline-coherent path. It does unless
    /// the eye is inside a sphere or a frame form does not fit the fast
    /// path's formats; then every pixel is traced by [`ExactRenderer`]
    /// (the same picture, slower). On the scanline path, what the stepped
    /// forms cannot decide is traced per pixel too, and only there:
    /// [`traced_pixels`](Self::traced_pixels) counts it.
    pub fn is_fast(&self) -> bool {
        self.fast.is_some()
    }

    /// The scanline loop. `colour_ignores_position`: `colour` is
    /// `D::Color::from`, so it ignores the position (a run of one colour is
    /// converted once), and an `Rgb565` sphere pixel may be shaded straight
    /// to its bits.
    /// `parts` are drawn one after the other, each top to bottom, with one
    /// set-up for all (each sphere's ramp is made once, not per part).
    /// Returns how many pixels were traced per pixel by the exact path.
    ///
    /// Never inlined: in a caller's frame with large locals of its own (a
    /// line buffer, a display), the loop's spilled values would lie past
    /// the reach of a Cortex-M0's stack-relative loads (1,020 bytes), and
    /// each would take three instructions instead of one.
    #[inline(never)]
    fn draw_rows_mapped<D, F>(
        &self,
        display: &mut D,
        parts: &[Range<u32>],
        colour_ignores_position: bool,
        colour: F,
    ) -> Result<u32, D::Error>
    where
        D: Rows,
        D::Color: 'static,
        F: Fn(Rgb888, u32, u32) -> D::Color,
    {
        let size = self.exact.size;
        // One walk for all rows, refilled in place: it is a few hundred
        // bytes, and a copy per row would cost more than its set-up.
        let mut walk = RowWalk::empty(size.width);
        if let Some(fast) = self
            .fast
            .as_ref()
            .filter(|_| shades_rgb565::<D::Color>(colour_ignores_position))
        {
            walk.fill_ramps(fast);
        }
        // The table's four colours converted once for the draw (and the
        // sky once a row), where the colour ignores the position.
        let table_colours = self.fast.as_ref().and_then(|fast| fast.table.as_ref());
        let table_colours = table_colours.map_or([[Rgb888::BLACK; 2]; 2], |forms| forms.colours);
        let paint = Paint {
            colour_ignores_position,
            table: table_colours.map(|pair| pair.map(|rgb| colour(rgb, 0, 0))),
        };
        #[cfg(feature = "materials")]
        let table_traced = self.fast.as_ref().is_some_and(|fast| fast.table_traced);
        for rows in parts {
            // Each part's forms start at its first row. The walk goes on
            // from the part before: each row's set-up fills its state for
            // the row, and what it steps from the row before (the table's
            // walks) is kept with that row's `v`, so a part that does not
            // follow starts afresh; the ramps' search starts are hints.
            let mut steppers = self
                .fast
                .as_ref()
                .and_then(|fast| fast.steppers(&self.exact, rows.start));
            for row in rows.start..rows.end.min(size.height) {
                let fast_row = match (self.fast.as_ref(), steppers.as_mut()) {
                    (Some(fast), Some(steppers)) => {
                        fast.row(&self.exact, row, steppers, &mut walk).is_some()
                    }
                    _ => false,
                };
                // A row that shows a table with a highlight or a mirror is
                // traced, with each bounce.
                #[cfg(feature = "materials")]
                let fast_row =
                    fast_row && !(table_traced && walk.table.as_ref().is_some_and(TableRow::shows));
                // A row of sky alone is one colour: the display fills it, and
                // no buffer is written.
                if let (true, true, Some(sky)) =
                    (fast_row, colour_ignores_position, walk.sky_only())
                {
                    display.solid(row, size.width, colour(sky, 0, row))?;
                    continue;
                }
                display.row(row, size.width, |cols, buffer| {
                    if fast_row {
                        walk.fill(self, cols, row, buffer, &paint, &colour)
                    } else {
                        walk.traced = walk.traced.saturating_add(cols.len() as u32);
                        trace_cols(&self.exact, cols, row, buffer, &colour)
                    }
                })?;
            }
        }
        Ok(walk.traced)
    }

    /// How many pixels of the frame the exact path traces one by one
    /// (those the stepped forms cannot decide; every pixel where
    /// [`is_fast`](Self::is_fast) is false), counted by drawing the frame
    /// into a target that keeps nothing.
    ///
    /// ```
    /// # use embedded_graphics::prelude::*;
    /// let scene = fixray::scenes::table();
    /// let renderer = fixray::Renderer::new(&scene, Size::new(96, 96))?;
    /// assert_eq!(renderer.traced_pixels(), 0);
    /// // `beside`'s sphere across the eye's plane is out of the frame.
    /// let scene = fixray::scenes::BESIDE;
    /// let renderer = fixray::Renderer::new(&scene, Size::new(96, 96))?;
    /// assert!(renderer.is_fast() && renderer.traced_pixels() == 0);
    /// # Ok::<(), fixray::SceneError>(())
    /// ```
    pub fn traced_pixels(&self) -> u32 {
        let mut discard = Discard(self.exact.size);
        let rows = 0..self.exact.size.height;
        let colour = |rgb, _, _| Rgb565::from(rgb);
        let mut lined = Lined::new(&mut discard, Rgb565::BLACK);
        match self.draw_rows_mapped(&mut lined, &[rows], true, colour) {
            Ok(traced) => traced,
            Err(never) => match never {},
        }
    }

    /// Draws rows `rows` (clipped to the frame) into the buffers `sink`
    /// lends, top to bottom, as [`RowSink`] says: the pixels
    /// [`draw_rows`](DrawRows::draw_rows) gives a `DrawTarget` of the same
    /// colour, with no line buffer between, and a row of sky alone as one
    /// [`solid_row`](RowSink::solid_row). Fails only with the sink's
    /// first error.
    ///
    /// ```
    /// # use embedded_graphics::{pixelcolor::Rgb565, prelude::*};
    /// use core::ops::Range;
    /// use fixray::RowSink;
    ///
    /// /// Counts the frame's rows, keeping one row's pixels at a time.
    /// struct Rows {
    ///     line: [Rgb565; 40],
    ///     rendered: u32,
    ///     solid: u32,
    /// }
    ///
    /// impl RowSink for Rows {
    ///     type Color = Rgb565;
    ///     type Error = core::convert::Infallible;
    ///
    ///     fn row_buffer(&mut self, _: u32, cols: Range<u32>) -> Result<&mut [Rgb565], Self::Error> {
    ///         Ok(self.line.get_mut(cols.start as usize..).unwrap_or(&mut []))
    ///     }
    ///
    ///     fn row_done(&mut self, _: u32, cols: Range<u32>) -> Result<(), Self::Error> {
    ///         self.rendered += u32::from(cols.end == 40);
    ///         Ok(())
    ///     }
    ///
    ///     fn solid_row(&mut self, _: u32, _: Range<u32>, _: Rgb565) -> Result<(), Self::Error> {
    ///         self.solid += 1;
    ///         Ok(())
    ///     }
    /// }
    ///
    /// let renderer = fixray::Renderer::new(&fixray::scenes::table(), Size::new(40, 30))?;
    /// let mut rows = Rows { line: [Rgb565::BLACK; 40], rendered: 0, solid: 0 };
    /// let Ok(()) = renderer.draw_rows_into(&mut rows, 0..30);
    /// // The top rows are sky alone; every row is one or the other.
    /// assert!(rows.solid > 0 && rows.rendered > 0);
    /// assert_eq!(rows.solid + rows.rendered, 30);
    /// # Ok::<(), fixray::SceneError>(())
    /// ```
    pub fn draw_rows_into<S>(&self, sink: &mut S, rows: Range<u32>) -> Result<(), S::Error>
    where
        S: RowSink,
        S::Color: From<Rgb888> + 'static,
    {
        self.draw_parts_into(sink, &[rows])
    }

    /// Draws the rows of each range of `parts` (each clipped to the frame)
    /// into `sink`, range after range, each top to bottom: the calls
    /// [`draw_rows_into`](Self::draw_rows_into) makes for each range in
    /// turn, with the draw's set-up (each sphere's table of `Rgb565`
    /// colours) made once for all of them. For a driver that sends a frame
    /// in parts of its own order, such as the lower rows first. Fails only
    /// with the sink's first error.
    ///
    /// ```
    /// # use embedded_graphics::{pixelcolor::Rgb565, prelude::*};
    /// use core::ops::Range;
    /// use fixray::RowSink;
    ///
    /// /// A 16×12 framebuffer that notes the order rows arrive in.
    /// struct Frame {
    ///     pixels: [Rgb565; 16 * 12],
    ///     order: [u32; 12],
    ///     count: usize,
    /// }
    ///
    /// impl RowSink for Frame {
    ///     type Color = Rgb565;
    ///     type Error = core::convert::Infallible;
    ///
    ///     fn row_buffer(&mut self, row: u32, cols: Range<u32>) -> Result<&mut [Rgb565], Self::Error> {
    ///         let start = row as usize * 16;
    ///         Ok(&mut self.pixels[start + cols.start as usize..start + cols.end as usize])
    ///     }
    ///
    ///     fn row_done(&mut self, row: u32, cols: Range<u32>) -> Result<(), Self::Error> {
    ///         self.order[self.count] = row;
    ///         self.count += 1;
    ///         Ok(())
    ///     }
    /// }
    ///
    /// let renderer = fixray::Renderer::new(&fixray::scenes::table(), Size::new(16, 12))?;
    /// let new = || Frame { pixels: [Rgb565::BLACK; 16 * 12], order: [0; 12], count: 0 };
    /// let (mut parts, mut whole) = (new(), new());
    /// // The lower rows first, then the upper ones (the last part is clipped).
    /// let Ok(()) = renderer.draw_parts_into(&mut parts, &[6..12, 0..6, 12..20]);
    /// let Ok(()) = renderer.draw_into(&mut whole);
    /// assert_eq!(parts.order, [6, 7, 8, 9, 10, 11, 0, 1, 2, 3, 4, 5]);
    /// assert_eq!(parts.pixels, whole.pixels);
    /// # Ok::<(), fixray::SceneError>(())
    /// ```
    pub fn draw_parts_into<S>(&self, sink: &mut S, parts: &[Range<u32>]) -> Result<(), S::Error>
    where
        S: RowSink,
        S::Color: From<Rgb888> + 'static,
    {
        let colour = |rgb, _, _| S::Color::from(rgb);
        self.draw_rows_mapped(&mut Lent(sink), parts, true, colour)
            .map(|_| ())
    }

    /// Draws the whole frame into `sink`:
    /// [`draw_rows_into`](Self::draw_rows_into) over every row.
    pub fn draw_into<S>(&self, sink: &mut S) -> Result<(), S::Error>
    where
        S: RowSink,
        S::Color: From<Rgb888> + 'static,
    {
        self.draw_rows_into(sink, 0..self.exact.size.height)
    }
}

/// Colours go through `D::Color::from(Rgb888)`, except that for an
/// `Rgb565` display the sphere pixels are shaded straight to its bits: the
/// same colours, tested against the conversion (the `'static` bound lets
/// the renderer tell `Rgb565` apart, at compile time). A row that shows
/// only the sky is one `fill_solid` of the whole row.
impl<const N: usize> DrawRows for Renderer<N> {
    fn size(&self) -> Size {
        self.exact.size
    }

    fn draw_rows<D>(&self, display: &mut D, rows: Range<u32>) -> Result<(), D::Error>
    where
        D: DrawTarget,
        D::Color: From<Rgb888> + 'static,
    {
        let colour = |rgb, _, _| D::Color::from(rgb);
        let mut lined = Lined::new(display, colour(Rgb888::BLACK, 0, 0));
        self.draw_rows_mapped(&mut lined, &[rows], true, colour)
            .map(|_| ())
    }
}

impl<const N: usize> DrawDithered for Renderer<N> {
    fn draw_rows_dithered<D>(&self, display: &mut D, rows: Range<u32>) -> Result<(), D::Error>
    where
        D: DrawTarget<Color = BinaryColor>,
    {
        let colour = crate::display::dither::dither;
        let mut lined = Lined::new(display, colour(Rgb888::BLACK, 0, 0));
        self.draw_rows_mapped(&mut lined, &[rows], false, colour)
            .map(|_| ())
    }
}

/// A draw target of `Rgb565` pixels that keeps none, for
/// [`Renderer::traced_pixels`].
struct Discard(Size);

impl OriginDimensions for Discard {
    fn size(&self) -> Size {
        self.0
    }
}

impl DrawTarget for Discard {
    type Color = Rgb565;
    type Error = core::convert::Infallible;

    fn draw_iter<I>(&mut self, _: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = Pixel<Rgb565>>,
    {
        Ok(())
    }
}

impl<const N: usize> Fast<N> {
    /// The per-frame forms, or `None` if the frame is outside the fast path.
    fn new(exact: &ExactRenderer<N>, scene: &Scene<N>) -> Option<Self> {
        let basis = &exact.basis;
        let bits = |x: I32F32| x.to_bits();
        let d = directions(basis);
        let dot_lin = |v: V3<I32F32>| -> Option<Lin> {
            d[0].scale(bits(v.x))?
                .add(&d[1].scale(bits(v.y))?)?
                .add(&d[2].scale(bits(v.z))?)
        };
        let a = a_form(&d)?;
        // `A = D·D` may leave the pixel loop's [1, 2) on a wide frame:
        // each run of sphere pixels is checked where its `A` is taken
        // (`AColumns::get`).
        let w = exact.size.width as i32;
        let light = exact.light;
        let margin = I32F32::from_bits(1 << 24);
        let table = exact.table.as_ref();

        // A sphere's forms for `n·X` along a unit vector `X` (the pixel
        // loop's `n·L`, or a shadow test's axis): `g = G/r` with
        // `G = A·(oc·X) − B·(D·X)`, and `D·X` with its constant part taken
        // at column 0 (`u = 1 − W`).
        let along = |sphere: &PreparedSphere<I32F32>, b: &Lin, sigma_over_r, x: V3<I32F32>| {
            let d_x = dot_lin(x)?;
            let mut g = a.scale(bits(sphere.oc.dot(x)))?;
            g.sub_assign(&Conic::product(b, &d_x)?)?;
            g.scale_assign(bits(sphere.inv_radius))?;
            PolyRows::fits(&g).then_some(())?;
            Some(SphereForms {
                g,
                d_l: Lin {
                    c: d_x.c.checked_add(checked_mul_i64_i32(d_x.u, 1 - w)?)?,
                    ..d_x
                },
                sigma_over_r,
                second: PolyRows::second_q30(&g),
                #[cfg(feature = "materials")]
                glint: None,
            })
        };

        let mut silhouettes = [None; N];
        // Each sphere (by index) whose pixels the stepped forms cannot
        // decide: more spheres can shadow it than the tests take, or its
        // tests' forms do not fit. Its columns on each row are traced per
        // pixel (`SphereForms::second` made `None`); the rest of the frame is not.
        let mut traced = [false; N];
        // Each sphere that reaches past the table's plane (from the eye's
        // side): a receiver whose pixels test which side of the plane
        // their hit is on.
        let mut crossing = [false; N];
        let mut shadow_sides = [None; N];
        let mut straddlers: [Option<Straddle>; N] = [None; N];
        let ambient = scene.light().ambient;
        let prepared = exact.spheres.iter().zip(scene.spheres());
        for (index, (slot, (sphere, spec))) in silhouettes.iter_mut().zip(prepared).enumerate() {
            if let (Some(table), Some(crossing)) = (table, crossing.get_mut(index)) {
                // The table may hide part of it: the pixels where its hit
                // is beyond the table's plane.
                let (bottom, top) = (
                    sphere.centre.y - sphere.radius,
                    sphere.centre.y + sphere.radius,
                );
                *crossing = if table.offset > I32F32::ZERO {
                    bottom < table.height
                } else {
                    top > table.height
                };
            }
            let albedo = spec.albedo;
            let radius = sphere.radius;
            // (centre − eye)·F: where the sphere is along the view.
            let ahead = -sphere.oc.dot(basis.forward);
            if ahead < -radius - margin {
                continue; // entirely behind the eye: never seen
            }
            let b = dot_lin(sphere.oc)?;
            let mut disc = Conic::square(&b)?;
            disc.sub_assign(&a.scale(bits(sphere.c))?)?;
            if ahead <= radius + margin {
                // Across the plane of the eye: its columns are traced
                // (with the eye inside it, every pixel: the frame).
                if sphere.c <= I32F32::ZERO {
                    return None;
                }
                if let Some(slot) = straddlers.get_mut(index) {
                    *slot = Some(Straddle::new(&disc, b, index)?);
                }
                continue;
            }
            let spans = disc.spans()?;
            let (sigma, _) = isqrt_u128_top_fast(spans.scale as u128);
            let sigma = i64::try_from(sigma).ok()?;
            let sigma_over_r =
                i64::try_from(mul_i64_wide(sigma, bits(sphere.inv_radius)) >> 32).ok()?;
            *slot = Some(Silhouette {
                spans,
                forms: along(sphere, &b, sigma_over_r, light)?,
                colour: QuickShade::new(albedo, ambient),
                receiver: None,
            });
        }

        // The spheres that can shadow each sphere, or that meet it
        // (touching allowed), are its casters.
        let spheres = &exact.spheres;
        let mut casters = [[0usize; MAX_CASTERS]; N];
        let mut caster_count = [0usize; N];
        for (i, one) in spheres.iter().enumerate() {
            for (j, other) in spheres.iter().enumerate().skip(i + 1) {
                let gap = one.centre.sub(other.centre);
                let reach = one.radius + other.radius;
                let dist_sq = mul_q32_wide(gap.x, gap.x)
                    + mul_q32_wide(gap.y, gap.y)
                    + mul_q32_wide(gap.z, gap.z);
                let meet = dist_sq < mul_q32_wide(reach, reach);
                // The other's shadow cylinder (along ±L) reaching this one.
                let along = gap.dot(light);
                let perp_sq = dist_sq - mul_q32_wide(along, along);
                let reach = reach + margin;
                let cylinder = perp_sq < mul_q32_wide(reach, reach);
                // `one` is shaded by `other` only if `other` is toward the
                // light from it (`L` is a unit vector), and the other way.
                let shaded = [
                    (i, j, cylinder && along < reach),
                    (j, i, cylinder && along > -reach),
                ];
                for (receiver, caster, shaded) in shaded {
                    // Spheres that meet test each other, whichever way the
                    // light falls: so each is a receiver, and a run of
                    // pixels that both cover (where the nearer surface is
                    // to be found) is traced per pixel. On a pixel one
                    // covers alone, its hit is outside the other.
                    if meet || shaded {
                        let (Some(list), Some(count)) =
                            (casters.get_mut(receiver), caster_count.get_mut(receiver))
                        else {
                            continue;
                        };
                        match list.get_mut(*count) {
                            Some(slot) => *slot = caster,
                            // More than the pixel loop tests: traced.
                            None => {
                                if let Some(slot) = traced.get_mut(receiver) {
                                    *slot = true;
                                }
                            }
                        }
                        *count += 1;
                    }
                }
            }
        }

        // The shadow tests' axes across the light (any two unit vectors
        // square to it and to each other).
        let axis = match light.y.unsigned_abs() < U32F32::from_bits(3 << 30) {
            true => V3::new(I32F32::ZERO, I32F32::ONE, I32F32::ZERO),
            false => V3::new(I32F32::ONE, I32F32::ZERO, I32F32::ZERO),
        };
        // (Made only for a frame with shadow tests.)
        let tests = caster_count.iter().zip(&crossing);
        let (e1, e2) = match tests
            .clone()
            .any(|(&count, &crossing)| count > 0 || crossing)
        {
            true => {
                let e1 = light.cross(axis).normalized()?;
                (e1, light.cross(e1))
            }
            false => (axis, axis),
        };
        for (index, silhouette) in silhouettes.iter_mut().enumerate() {
            let Some(silhouette) = silhouette else {
                continue;
            };
            let is_traced = traced.get(index).copied().unwrap_or(true);
            let count = caster_count.get(index).copied().unwrap_or(0);
            let crosses = crossing.get(index).copied().unwrap_or(false);
            // A sphere with a material and without shadow tests is stepped
            // (`glint`): a highlight alone is shaded apart only near its
            // peak, a mirror at each pixel, with its bounce (`mirror`).
            // Any other is traced per pixel, with its bounce.
            #[cfg(feature = "materials")]
            let is_traced = match scene.spheres().get(index).map(|sphere| sphere.material) {
                Some(material) if material.is_plain() => is_traced,
                Some(material) if !is_traced && count == 0 && !crosses => {
                    silhouette.forms.glint = glint::threshold(&material);
                    silhouette.forms.glint.is_none()
                }
                _ => true,
            };
            if is_traced {
                silhouette.forms.second = None; // traced: see `SphereForms::second`
            }
            if is_traced || (count == 0 && !crosses) {
                continue;
            }
            let receiver = spheres.get(index).and_then(|sphere| {
                let b = dot_lin(sphere.oc)?;
                let sigma_over_r = silhouette.forms.sigma_over_r;
                let axes = [
                    along(sphere, &b, sigma_over_r, e1)?,
                    along(sphere, &b, sigma_over_r, e2)?,
                ];
                // Which side of the table's plane the hit is on, from
                // `n·ŷ` in the tests' basis.
                let plane = match (crosses, table) {
                    (true, Some(table)) => {
                        let over_r = table.height - sphere.centre.y;
                        let eta = over_r.checked_mul(sphere.inv_radius)?;
                        Some(Plane::new(
                            [light.y, e1.y, e2.y].map(bits),
                            bits(eta),
                            table.offset > I32F32::ZERO,
                        )?)
                    }
                    _ => None,
                };
                let mut receiver = Receiver {
                    axes,
                    casters: [Caster::default(); MAX_CASTERS],
                    count: 0,
                    slot: 0,
                    plane,
                };
                let list = casters.get(index)?.get(..count)?;
                for &caster in list {
                    let other = spheres.get(caster)?;
                    let over_r = |x: I32F32| x.checked_mul(sphere.inv_radius).map(bits);
                    let gap = other.centre.sub(sphere.centre);
                    let reach = other.radius + sphere.radius;
                    let dist_sq = mul_q32_wide(gap.x, gap.x)
                        + mul_q32_wide(gap.y, gap.y)
                        + mul_q32_wide(gap.z, gap.z);
                    let meets = dist_sq < mul_q32_wide(reach, reach);
                    let made = Caster::new(
                        (
                            over_r(gap.dot(e1))?,
                            over_r(gap.dot(e2))?,
                            over_r(gap.dot(light))?,
                        ),
                        over_r(other.radius)?,
                        meets,
                    )
                    .and_then(|made| {
                        Some(Caster {
                            index: u8::try_from(caster).ok()?,
                            ..made
                        })
                    });
                    // (`None`: it cannot reach, after all.)
                    if let (Some(made), Some(slot)) =
                        (made, receiver.casters.get_mut(receiver.count))
                    {
                        *slot = made;
                        receiver.count += 1;
                    }
                }
                Some(receiver)
            });
            match receiver {
                Some(receiver) => silhouette.receiver = Some(receiver),
                None => silhouette.forms.second = None,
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
                    let each = shadows.iter_mut().zip(&exact.spheres);
                    for ((slot, sphere), side) in each.zip(&mut shadow_sides) {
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
                        // Its line test would count rays below the table:
                        // only one side of it is shadowed.
                        if sphere.centre.y - sphere.radius < table.height {
                            *side = Some(TableSide::new(&l_q, offset > 0)?);
                        }
                        // |q|² − w²·r², times |L|², from (L·q)²; in place,
                        // as returned forms are copied.
                        let mut far = Conic::sum_of_squares(&q)?;
                        let mut w_r = Conic::square(&w)?;
                        w_r.scale_assign(bits(sphere.radius_sq))?;
                        far.sub_assign(&w_r)?;
                        far.scale_assign(bits(exact.light_sq))?;
                        let mut shadow = Conic::square(&l_q)?;
                        shadow.sub_assign(&far)?;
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
                    level: LevelRows::new(&w, offset, height),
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
        for (slot, &index) in order.iter().enumerate() {
            if let Some(Some(Silhouette {
                receiver: Some(receiver),
                ..
            })) = silhouettes.get_mut(index)
            {
                receiver.slot = slot;
            }
            if let Some(Some(straddle)) = straddlers.get_mut(index) {
                straddle.slot = slot;
            }
        }
        Some(Self {
            order,
            shadows,
            table,
            a_parts: AForms::new(&a, (exact.size.width, exact.size.height))?,
            any_side: shadow_sides.iter().any(Option::is_some),
            any_straddler: straddlers.iter().any(Option::is_some),
            #[cfg(feature = "materials")]
            table_traced: scene
                .table()
                .is_some_and(|table| !table.material.is_plain()),

            straddlers,
            shadow_sides,
            receivers: silhouettes
                .iter()
                .flatten()
                .filter(|silhouette| silhouette.receiver.is_some())
                .count(),
            silhouettes,
        })
    }
}
