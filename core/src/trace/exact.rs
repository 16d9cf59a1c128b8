//! The per-pixel tracer: each pixel's primary ray traced from scratch
//! against the table and the spheres, with a shadow ray to the light, in
//! any [`Real`] format. Its rows go through one line buffer, one
//! `fill_contiguous` per row. It is the reference the scanline renderer
//! ([`Renderer`](crate::Renderer)) is held to, and that renderer's fallback
//! for what its fast path does not cover.

use crate::arith::div::wrapping_div_q32;
use crate::arith::real::Real;
use crate::display::color::Scaled255;
use crate::display::dither::dither;
use crate::display::draw::{DrawDithered, DrawRows};
use crate::display::scanline::{send_row, LINE_PIXELS};
use crate::model::camera::Basis;
use crate::model::error::{Field, SceneError};
use crate::model::rgb::Rgb;
use crate::model::scene::Scene;
use crate::model::vec3::{widen, Wide3, V3};
use crate::trace::interval::Interval;
use crate::trace::{plane, sphere};
use crate::{MAX_ASPECT, MAX_SIDE};
use core::ops::Range;
use embedded_graphics_core::pixelcolor::{BinaryColor, Rgb888};
use embedded_graphics_core::prelude::*;
use fixed::types::{I32F32, U1F31};

#[cfg(feature = "materials")]
mod material;

/// A sphere with everything that does not change during a frame.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct PreparedSphere<T> {
    pub(crate) centre: V3<T>,
    /// `eye − centre`.
    pub(crate) oc: V3<T>,
    /// `|oc|² − r²` (exact in `I32F32`).
    pub(crate) c: T,
    /// `r` (exact: a Q16 value).
    pub(crate) radius: T,
    /// `r²` (exact in `I32F32`).
    pub(crate) radius_sq: T,
    /// `1/r` (within one `DELTA` in `I32F32`).
    pub(crate) inv_radius: T,
    pub(crate) colour: Scaled255,
}

/// The table with its per-frame terms.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PreparedTable<T> {
    /// The seed's `N·Po − D` for the eye: `eye.y − height`.
    pub(crate) offset: T,
    pub(crate) height: T,
    pub(crate) half_extent: T,
    pub(crate) even: Scaled255,
    pub(crate) odd: Scaled255,
}

/// What a primary ray hit first, and where along the ray.
#[derive(Clone, Copy, Debug)]
enum Hit<T> {
    Sphere { index: usize, t: T },
    Table { t: T, x: T, z: T, colour: Scaled255 },
}

/// A scene prepared for one frame size: everything that depends only on
/// the scene and the camera is computed here, once.
///
/// ```
/// # use embedded_graphics::{mock_display::MockDisplay, pixelcolor::Rgb565, prelude::*};
/// use fixray::prelude::*;
/// let scene = fixray::scenes::table();
/// let renderer = fixray::ExactRenderer::new(&scene, Size::new(16, 12))?;
/// let mut display: MockDisplay<Rgb565> = MockDisplay::new();
/// renderer.draw(&mut display).unwrap();
/// // The top-left corner is blue sky; above the centre, the lit red sphere.
/// assert!(display.get_pixel(Point::new(0, 0)).unwrap().b() > 25);
/// let ball = display.get_pixel(Point::new(7, 4)).unwrap();
/// assert!(ball.r() > 20 && ball.b() < 8);
/// # Ok::<(), fixray::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct ExactRenderer<const N: usize, T = I32F32> {
    pub(crate) basis: Basis<T>,
    pub(crate) spheres: [PreparedSphere<T>; N],
    pub(crate) table: Option<PreparedTable<T>>,
    /// `L`, the unit vector toward the light.
    pub(crate) light: V3<T>,
    /// `L·L`, the `A` of every shadow ray (1 within a few `DELTA`).
    pub(crate) light_sq: T,
    /// `k_a`.
    pub(crate) ambient: T,
    /// `1 − k_a`.
    pub(crate) diffuse: T,
    pub(crate) zenith: Rgb,
    pub(crate) horizon: Rgb,
    pub(crate) size: Size,
    /// The surfaces' highlights and mirrors, if any is not plain.
    #[cfg(feature = "materials")]
    materials: Option<material::Materials<N>>,
}

impl<const N: usize> ExactRenderer<N> {
    /// Prepares `scene` for a `size` frame, tracing in the default format
    /// `I32F32`.
    ///
    /// Width and height must each be in 1..=[`MAX_SIDE`], and neither more
    /// than [`MAX_ASPECT`] times the other: that bounds `|D|` (see the range
    /// analysis in [`crate::scene`]).
    pub fn new(scene: &Scene<N>, size: Size) -> Result<Self, SceneError> {
        Self::in_format(scene, size)
    }
}

impl<const N: usize, T: Real + Default> ExactRenderer<N, T> {
    /// Prepares `scene` for a `size` frame, tracing in format `T` (see
    /// [`crate::variants`]). The set-up runs in `I32F32` whatever `T` is.
    pub fn in_format(scene: &Scene<N>, size: Size) -> Result<Self, SceneError> {
        let side_ok = |side: u32| (1..=MAX_SIDE).contains(&side);
        if !side_ok(size.width) {
            return Err(SceneError::OutOfRange {
                field: Field::Width,
                limit: "1 ≤ width ≤ 4096",
            });
        }
        if !side_ok(size.height) {
            return Err(SceneError::OutOfRange {
                field: Field::Height,
                limit: "1 ≤ height ≤ 4096",
            });
        }
        if size.width > MAX_ASPECT * size.height {
            return Err(SceneError::OutOfRange {
                field: Field::Width,
                limit: "width ≤ 16 × height",
            });
        }
        if size.height > MAX_ASPECT * size.width {
            return Err(SceneError::OutOfRange {
                field: Field::Height,
                limit: "height ≤ 16 × width",
            });
        }
        let camera = scene.camera();
        let wide = Basis::new(camera, size.width, size.height).ok_or(SceneError::Degenerate {
            field: Field::CameraUp,
            why: "the camera basis could not be normalised",
        })?;
        let mut spheres = [PreparedSphere::default(); N];
        for (prepared, sphere) in spheres.iter_mut().zip(scene.spheres()) {
            let centre = Wide3::from_scene(sphere.centre);
            let oc = wide.eye.sub(centre);
            let radius = widen(sphere.radius);
            // Q16 inputs: their squares are exact in Q32.
            let radius_sq = radius * radius;
            *prepared = PreparedSphere {
                centre: V3::from_wide(centre),
                oc: V3::from_wide(oc),
                c: T::from_i32f32(oc.dot(oc) - radius_sq),
                radius: T::from_i32f32(radius),
                radius_sq: T::from_i32f32(radius_sq),
                // (`I32F32::ONE / radius`, by a cheaper route on a M0.)
                inv_radius: T::from_i32f32(I32F32::from_bits(wrapping_div_q32(
                    1 << 32,
                    radius.to_bits(),
                ))),
                colour: Scaled255::new(sphere.albedo),
            };
        }
        let table = scene.table().map(|table| {
            let height = widen(table.height);
            PreparedTable {
                offset: T::from_i32f32(wide.eye.y - height),
                height: T::from_i32f32(height),
                half_extent: T::from_i32f32(widen(table.half_extent)),
                even: Scaled255::new(table.even),
                odd: Scaled255::new(table.odd),
            }
        });
        let light =
            Wide3::from_scene(scene.light().toward)
                .normalized()
                .ok_or(SceneError::Degenerate {
                    field: Field::LightToward,
                    why: "the light direction is zero",
                })?;
        let ambient = q31_to_q32(scene.light().ambient);
        Ok(Self {
            basis: Basis::from_wide(&wide),
            spheres,
            table,
            light: V3::from_wide(light),
            light_sq: T::from_i32f32(light.dot(light)),
            ambient: T::from_i32f32(ambient),
            diffuse: T::from_i32f32(I32F32::ONE - ambient),
            zenith: scene.sky().zenith,
            horizon: scene.sky().horizon,
            size,
            #[cfg(feature = "materials")]
            materials: material::Materials::new(scene),
        })
    }

    /// The scanline loop: each pixel's `Rgb888` (hit or sky) goes through
    /// `colour(rgb, col, row)` into the line buffer, then one
    /// `fill_contiguous` per [`LINE_PIXELS`] columns.
    fn draw_rows_mapped<D, F>(
        &self,
        display: &mut D,
        rows: Range<u32>,
        colour: F,
    ) -> Result<(), D::Error>
    where
        D: DrawTarget,
        F: Fn(Rgb888, u32, u32) -> D::Color,
    {
        let mut line = [colour(Rgb888::BLACK, 0, 0); LINE_PIXELS];
        for row in rows.start..rows.end.min(self.size.height) {
            send_row(display, &mut line, row, self.size.width, |cols, buffer| {
                self.fill_cols(cols, row, buffer, &colour)
            })?;
        }
        Ok(())
    }

    /// Pixels `cols` of `row`, each traced from scratch, through
    /// `colour(rgb, col, row)` into `buffer` (also the default renderer's
    /// path for what its fast path does not cover, through
    /// `render::trace_cols`).
    pub(crate) fn fill_cols<C, F>(&self, cols: Range<u32>, row: u32, buffer: &mut [C], colour: &F)
    where
        F: Fn(Rgb888, u32, u32) -> C,
    {
        let sky = self.sky_row(row);
        let row_base = self.basis.row_base(row as i32);
        for (pixel, col) in buffer.iter_mut().zip(cols) {
            let dir = self.basis.direction(row_base, col as i32);
            *pixel = colour(self.trace(dir).unwrap_or(sky), col, row);
        }
    }

    /// The direction `D` of pixel `(col, row)`'s primary ray, as traced
    /// (for tests and reports: compare it with the spec's exact `D`).
    pub fn primary_dir(&self, col: u32, row: u32) -> [T; 3] {
        let row_base = self.basis.row_base(row as i32);
        let dir = self.basis.direction(row_base, col as i32);
        [dir.x, dir.y, dir.z]
    }

    /// The `t` of the nearest hit of pixel `(col, row)`'s primary ray, or
    /// `None` for sky (for accuracy reports: the ray is `eye + t·D` with
    /// the spec's unnormalised `D`).
    pub fn hit_t(&self, col: u32, row: u32) -> Option<T> {
        let row_base = self.basis.row_base(row as i32);
        let hit = self.nearest(self.basis.direction(row_base, col as i32))?;
        Some(match hit {
            Hit::Sphere { t, .. } | Hit::Table { t, .. } => t,
        })
    }

    /// The nearest hit along `dir`, if any.
    fn nearest(&self, dir: V3<T>) -> Option<Hit<T>> {
        let a = dir.dot(dir);
        let mut range = Interval::primary();
        let mut hit = None;
        for (index, sphere) in self.spheres.iter().enumerate() {
            if let Some(t) = sphere::intersect(a, dir.dot(sphere.oc), sphere.c, range) {
                range.max = t;
                hit = Some(Hit::Sphere { index, t });
            }
        }
        if let Some(table) = &self.table {
            if let Some(t) = plane::intersect(table.offset, dir.y, range) {
                let x = self.basis.eye.x + t * dir.x;
                let z = self.basis.eye.z + t * dir.z;
                if x.abs() <= table.half_extent && z.abs() <= table.half_extent {
                    let even = (x.floor_i32() + z.floor_i32()) & 1 == 0;
                    let colour = if even { table.even } else { table.odd };
                    hit = Some(Hit::Table { t, x, z, colour });
                }
            }
        }
        hit
    }

    /// The shaded colour of the nearest hit along `dir`, or `None` for sky.
    fn trace(&self, dir: V3<T>) -> Option<Rgb888> {
        #[cfg(feature = "materials")]
        if let Some(materials) = &self.materials {
            return self.trace_materials(materials, dir);
        }
        self.shade_hit(dir, self.nearest(dir)?)
    }

    /// The diffuse colour of `hit`, the nearest hit along `dir`.
    #[inline(always)]
    fn shade_hit(&self, dir: V3<T>, hit: Hit<T>) -> Option<Rgb888> {
        match hit {
            Hit::Sphere { index, t } => {
                let sphere = &self.spheres[index];
                let step = dir.scale(t);
                // P − centre = oc + t·D, without forming the (larger) P first.
                let n_dot_l = sphere.oc.add(step).dot(self.light) * sphere.inv_radius;
                let point = self.basis.eye.add(step);
                let lit = !self.shadowed(point, Some(index));
                Some(sphere.colour.shade(self.shade(n_dot_l, lit)))
            }
            Hit::Table { x, z, colour, .. } => {
                let height = self.table.as_ref()?.height;
                let lit = !self.shadowed(V3::new(x, height, z), None);
                // The table's normal is (0, 1, 0), so n·L = L.y.
                Some(colour.shade(self.shade(self.light.y, lit)))
            }
        }
    }

    /// Whether the ray from `point` toward the light meets a sphere other
    /// than `except`, decided on squares alone ([`sphere::occludes`]).
    fn shadowed(&self, point: V3<T>, except: Option<usize>) -> bool {
        self.spheres.iter().enumerate().any(|(index, sphere)| {
            if Some(index) == except {
                return false;
            }
            let oc = point.sub(sphere.centre);
            let b = self.light.dot(oc);
            let c = oc.dot(oc) - sphere.radius_sq;
            sphere::occludes(self.light_sq, b, c)
        })
    }

    /// The spec's `k_a + (1 − k_a)·max(0, n·L)·s` as Q31 in [0, 1].
    pub(crate) fn shade(&self, n_dot_l: T, lit: bool) -> u32 {
        let diffuse = if lit && n_dot_l > T::ZERO {
            let n_dot_l = if n_dot_l > T::ONE { T::ONE } else { n_dot_l };
            self.diffuse * n_dot_l
        } else {
            T::ZERO
        };
        (self.ambient + diffuse).to_unit_q31()
    }

    /// The sky colour of `row`: `zenith + (horizon − zenith)·j/(H−1)`,
    /// rounded exactly (integer arithmetic on the Q31 channels). A
    /// one-row frame shows the zenith.
    fn sky_row(&self, row: u32) -> Rgb888 {
        let height = self.size.height;
        let blend = |zenith, horizon| sky_channel(zenith, horizon, height, row);
        Rgb888::new(
            blend(self.zenith.r, self.horizon.r),
            blend(self.zenith.g, self.horizon.g),
            blend(self.zenith.b, self.horizon.b),
        )
    }
}

impl<const N: usize, T: Real + Default> DrawRows for ExactRenderer<N, T> {
    fn size(&self) -> Size {
        self.size
    }

    fn draw_rows<D>(&self, display: &mut D, rows: Range<u32>) -> Result<(), D::Error>
    where
        D: DrawTarget,
        D::Color: From<Rgb888> + 'static,
    {
        self.draw_rows_mapped(display, rows, |rgb, _, _| D::Color::from(rgb))
    }
}

impl<const N: usize, T: Real + Default> DrawDithered for ExactRenderer<N, T> {
    fn draw_rows_dithered<D>(&self, display: &mut D, rows: Range<u32>) -> Result<(), D::Error>
    where
        D: DrawTarget<Color = BinaryColor>,
    {
        self.draw_rows_mapped(display, rows, dither)
    }
}

/// One channel of the sky on row `row` of `height` (at most 4096): the
/// blend from `zenith` to `horizon`, rounded to the nearest of 255 levels,
/// by one 64-bit division (what the default renderer steps: `sky.rs`).
pub(crate) fn sky_channel(zenith: U1F31, horizon: U1F31, height: u32, row: u32) -> u8 {
    let span = (height as i64 - 1).max(1);
    let j = (row as i64).min(span);
    let (zenith, horizon) = (zenith.to_bits() as i64, horizon.to_bits() as i64);
    // Q31 · 4095 · 255 < 2⁵¹: no overflow.
    let num = (zenith * (span - j) + horizon * j) * 255;
    let den = span << 31;
    ((num + den / 2) / den).clamp(0, 255) as u8
}

fn q31_to_q32(x: U1F31) -> I32F32 {
    I32F32::from_bits((x.to_bits() as i64) << 1)
}
