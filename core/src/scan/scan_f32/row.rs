//! One row of [`ScanF32Renderer`](super::ScanF32Renderer): the spheres'
//! spans and stepped state, the table's depth, checker crossings and shadow
//! spans, and the walk that fills the line buffer with runs.

use super::{add, cross, dot, end_col, first_col, floor_i32, max, min, rgb888, scale};
use super::{Frame, Ramp565F32, Ramps, Shade, SqrtF32, TableForms, V};
use crate::display::scanline::coverage;
use core::any::Any;
use core::ops::Range;
use embedded_graphics_core::pixelcolor::raw::RawU16;
use embedded_graphics_core::pixelcolor::Rgb565;
use embedded_graphics_core::pixelcolor::Rgb888;
use embedded_graphics_core::prelude::*;

impl<const N: usize> Frame<N> {
    /// Row `row`'s spans and table walk (`None`: a value came out
    /// non-finite; the row is traced per pixel).
    pub(super) fn row<S: SqrtF32>(&self, row: u32, size: Size) -> Option<RowWalk<N>> {
        let width = size.width;
        let v = (size.height as i32 - 2 * row as i32 - 1) as f32;
        let span = (size.height.max(2) - 1) as f32;
        let blend = min(row as f32, span) / span;
        let sky =
            rgb888([0, 1, 2].map(|i| self.zenith[i] + (self.horizon[i] - self.zenith[i]) * blend));
        let base = add(self.forward, scale(self.step_row, v));
        let (r_sc, r_r, r_l) = (
            dot(base, self.step_col),
            dot(base, base),
            dot(base, self.light),
        );
        let m0 = cross(base, self.light);
        let mut spheres = [None; N];
        for (slot, &index) in spheres.iter_mut().zip(&self.order) {
            let Some(Some(s)) = self.spheres.get(index) else {
                continue;
            };
            let e0 = cross(base, s.oc);
            let q = s.r_sq * r_sc - dot(e0, s.eu);
            let c = s.r_sq * r_r - dot(e0, e0);
            let radicand = q * q - s.p * c;
            if radicand.is_nan() || radicand <= 0.0 {
                continue; // not on this row
            }
            let rho = -S::sqrt(radicand) * s.inv_p;
            let m = -q * s.inv_p;
            // One pixel (two units of u) of margin each side: the pixel
            // test |ξ| ≤ 1 decides.
            let (first, end) = (
                first_col(m - rho - 2.0, width),
                end_col(m + rho + 2.0, width),
            );
            if first >= end {
                continue;
            }
            let u0 = (2 * first as i32 + 1 - width as i32) as f32;
            let inv_rho = 1.0 / rho;
            let k = s.sigma_over_r * rho;
            let g = Quad::at(
                s.g_uu,
                (dot(e0, self.sc_l_cross) + dot(s.eu, m0)) * s.inv_r,
                dot(e0, m0) * s.inv_r,
                u0,
            );
            let step = Step {
                xi: (u0 - m) * inv_rho,
                d_xi: 2.0 * inv_rho,
                k: k * (r_l + u0 * self.sc_l),
                d_k: 2.0 * k * self.sc_l,
                g,
                a: Quad::at(self.sc_sc, 2.0 * r_sc, r_r, u0),
            };
            if ![rho, m, step.xi, step.k, g.value, g.first]
                .iter()
                .all(|x| x.is_finite())
            {
                return None;
            }
            *slot = Some(SphereRow {
                index,
                first,
                end,
                step,
            });
        }
        let mut shadows = [(0, 0); N];
        let table = match &self.table {
            Some(table) => self.table_row::<S>(table, base, width, &mut shadows)?,
            None => None,
        };
        Some(RowWalk {
            sky,
            spheres,
            shadows,
            table,
            width,
        })
    }

    /// The table on a row with row base `base` (`Some(None)`: not on it),
    /// and each sphere's shadow columns into `shadows`.
    fn table_row<S: SqrtF32>(
        &self,
        table: &TableForms<N>,
        base: V,
        width: u32,
        shadows: &mut [(u32, u32); N],
    ) -> Option<Option<TableRow>> {
        let w = -base[1];
        if table.offset == 0.0 || (table.offset > 0.0) != (w > 0.0) || w == 0.0 {
            return Some(None);
        }
        let t = table.offset / w;
        if t.is_nan() || t > table.t_max {
            return Some(None);
        }
        // The table point of pixel u is eye + t·base + u·(t·S_c).
        let (p0, pu) = (scale(base, t), scale(self.step_col, t));
        let ku = scale(self.sc_l_cross, t);
        let kk = dot(ku, ku);
        for (slot, shadow) in shadows.iter_mut().zip(&table.shadows) {
            let Some((oc, reach_sq)) = *shadow else {
                continue;
            };
            let k0 = cross(add(oc, p0), self.light);
            if kk == 0.0 {
                if dot(k0, k0) <= reach_sq {
                    *slot = (0, width);
                }
                continue;
            }
            let perp = cross(k0, ku);
            let radicand = kk * reach_sq - dot(perp, perp);
            if radicand >= 0.0 {
                let (centre, half) = (-dot(k0, ku) / kk, S::sqrt(radicand) / kk);
                if !(centre.is_finite() && half.is_finite()) {
                    return None;
                }
                *slot = (
                    first_col(centre - half, width),
                    end_col(centre + half, width),
                );
            }
        }
        let axis = |i: usize| Axis::new(table.eye[i] + p0[i], pu[i], table.half);
        Some(Some(TableRow {
            x: axis(0),
            z: axis(2),
            colours: table.colours,
        }))
    }
}

/// A quadratic in `u` stepped by two (one pixel): value and differences.
#[derive(Clone, Copy, Debug)]
struct Quad {
    value: f32,
    first: f32,
    second: f32,
}

impl Quad {
    /// `c2·u² + c1·u + c0` at `u0`.
    fn at(c2: f32, c1: f32, c0: f32, u0: f32) -> Self {
        Self {
            value: (c2 * u0 + c1) * u0 + c0,
            first: c2 * (4.0 * u0 + 4.0) + 2.0 * c1,
            second: 8.0 * c2,
        }
    }

    #[inline(always)]
    fn step(&mut self) -> f32 {
        let value = self.value;
        self.value += self.first;
        self.first += self.second;
        value
    }
}

/// One sphere's stepped state along a row.
#[derive(Clone, Copy, Debug)]
struct Step {
    xi: f32,
    d_xi: f32,
    k: f32,
    d_k: f32,
    g: Quad,
    a: Quad,
}

impl Step {
    /// `n·L` at the current pixel if it is inside the silhouette, then a
    /// step to the next pixel.
    #[inline(always)]
    fn next<S: SqrtF32>(&mut self) -> Option<f32> {
        let (xi, k) = (self.xi, self.k);
        let (g, a) = (self.g.step(), self.a.step());
        self.xi += self.d_xi;
        self.k += self.d_k;
        let inside = 1.0 - xi * xi;
        if inside >= 0.0 {
            Some((g - S::sqrt(inside) * k) / a)
        } else {
            None
        }
    }
}

/// A sphere on one row.
#[derive(Clone, Copy, Debug)]
struct SphereRow {
    index: usize,
    first: u32,
    end: u32,
    step: Step,
}

/// One table coordinate along a row, `x = c + slope·u`.
#[derive(Clone, Copy, Debug)]
struct Axis {
    c: f32,
    slope: f32,
    inv_slope: f32,
    half: f32,
    floor: i32,
    inside: bool,
    /// The first column where `floor` or `inside` may change.
    next_col: u32,
}

impl Axis {
    fn new(c: f32, slope: f32, half: f32) -> Self {
        Self {
            c,
            slope,
            inv_slope: 1.0 / slope,
            half,
            floor: 0,
            inside: false,
            next_col: 0,
        }
    }

    /// Takes the state at `col`, and finds the next column where it changes.
    fn at(&mut self, col: u32, width: u32) {
        let x = self.c + self.slope * ((2 * col as i32 + 1 - width as i32) as f32);
        self.floor = floor_i32(x);
        self.inside = x.abs() <= self.half;
        let (floor, half) = (self.floor as f32, self.half);
        let next = if self.slope > 0.0 {
            let edge = if x < -half {
                -half
            } else if x <= half {
                half
            } else {
                f32::INFINITY
            };
            min(floor + 1.0, edge)
        } else if self.slope < 0.0 {
            let edge = if x > half {
                half
            } else if x >= -half {
                -half
            } else {
                f32::NEG_INFINITY
            };
            max(floor, edge)
        } else {
            self.next_col = u32::MAX;
            return;
        };
        let u = (next - self.c) * self.inv_slope;
        self.next_col = if u.is_finite() {
            first_col(u, width)
        } else {
            width
        };
        self.next_col = self.next_col.max(col + 1);
    }
}

/// The table on one row.
#[derive(Clone, Copy, Debug)]
struct TableRow {
    x: Axis,
    z: Axis,
    colours: [[Rgb888; 2]; 2],
}

/// One row being walked left to right.
#[derive(Clone, Copy, Debug)]
pub(super) struct RowWalk<const N: usize> {
    sky: Rgb888,
    /// In power order.
    spheres: [Option<SphereRow>; N],
    shadows: [(u32, u32); N],
    table: Option<TableRow>,
    width: u32,
}

impl<const N: usize> RowWalk<N> {
    /// Fills `buffer` with columns `cols` (which follow the last call's).
    pub(super) fn fill<S: SqrtF32, C: From<Rgb888> + Copy + 'static>(
        &mut self,
        frame: &Frame<N>,
        cols: Range<u32>,
        buffer: &mut [C],
        ramps: &mut Ramps<N>,
    ) {
        let base = cols.start;
        let mut col = cols.start;
        while col < cols.end {
            let (background, background_end) = self.background(col);
            let (covered, cover_end) = self.coverage(col);
            let end = background_end.min(cover_end).min(cols.end).max(col + 1);
            let Some(pixels) = buffer.get_mut((col - base) as usize..(end - base) as usize) else {
                return;
            };
            if covered {
                self.fill_spheres::<S, C>(frame, col, pixels, background, ramps);
            } else {
                pixels.fill(C::from(background));
            }
            col = end;
        }
    }

    /// The sky or table colour at `col`, and the first column after it
    /// where that may change.
    fn background(&mut self, col: u32) -> (Rgb888, u32) {
        let width = self.width;
        let Some(table) = self.table.as_mut() else {
            return (self.sky, width);
        };
        for axis in [&mut table.x, &mut table.z] {
            if axis.next_col <= col {
                axis.at(col, width);
            }
        }
        let end = width.min(table.x.next_col).min(table.z.next_col);
        if !(table.x.inside && table.z.inside) {
            return (self.sky, end);
        }
        let (shadowed, end) = coverage(self.shadows.iter().copied(), col, end);
        let lit = usize::from(!shadowed);
        let parity = (table.x.floor.wrapping_add(table.z.floor) & 1) as usize;
        (table.colours[parity][lit], end)
    }

    /// Whether a sphere's columns cover `col`, and the first column after
    /// it where that may change.
    fn coverage(&self, col: u32) -> (bool, u32) {
        let spheres = self.spheres.iter().flatten();
        coverage(
            spheres.map(|sphere| (sphere.first, sphere.end)),
            col,
            self.width,
        )
    }

    /// Pixels from `col` on inside the columns of the same spheres: each
    /// takes the first sphere (in power order) whose silhouette holds it,
    /// else `background`; each of those spheres steps once per pixel.
    fn fill_spheres<S: SqrtF32, C: From<Rgb888> + 'static>(
        &mut self,
        frame: &Frame<N>,
        col: u32,
        pixels: &mut [C],
        background: Rgb888,
        ramps: &mut Ramps<N>,
    ) {
        let mut active: [Option<(&mut Step, Shade, usize)>; N] = core::array::from_fn(|_| None);
        let mut count = 0;
        for (sphere, slot) in self.spheres.iter_mut().flatten().zip(active.iter_mut()) {
            if sphere.first <= col && col < sphere.end {
                if let Some(Some(forms)) = frame.spheres.get(sphere.index) {
                    *slot = Some((&mut sphere.step, forms.shade, sphere.index));
                    count += 1;
                }
            }
        }
        if count == 1 {
            // The common case: one sphere, its state in locals.
            let Some((step, shade, index)) = active.iter_mut().flatten().next() else {
                return;
            };
            if let Some((ramp, at)) = ramps.get::<C>(*index) {
                shade_run_rgb565::<S, C>(step, ramp, at, pixels, background);
                return;
            }
            let mut state = **step;
            for pixel in pixels.iter_mut() {
                let rgb = match state.next::<S>() {
                    Some(n_dot_l) => shade.rgb(n_dot_l),
                    None => background,
                };
                *pixel = C::from(rgb);
            }
            **step = state;
            return;
        }
        for pixel in pixels.iter_mut() {
            let mut rgb = None;
            for (step, shade, _) in active.iter_mut().flatten() {
                if let Some(n_dot_l) = step.next::<S>() {
                    rgb = rgb.or_else(|| Some(shade.rgb(n_dot_l)));
                }
            }
            *pixel = C::from(rgb.unwrap_or(background));
        }
    }
}

/// The one-sphere pixel loop for `Rgb565` pixels: colours from the sphere's
/// [`Ramp565F32`] (`*at` its step at the last pixel), `background` outside
/// the silhouette. (`C` is `Rgb565` here: the cast only names the type.)
#[inline(never)]
fn shade_run_rgb565<S: SqrtF32, C: From<Rgb888> + 'static>(
    step: &mut Step,
    ramp: &Ramp565F32,
    at: &mut usize,
    pixels: &mut [C],
    background: Rgb888,
) {
    let (mut state, mut step_at) = (*step, *at);
    let outside = Rgb565::from(background);
    for pixel in pixels.iter_mut() {
        let bits = match state.next::<S>() {
            Some(n_dot_l) => Rgb565::from(RawU16::new(ramp.bits(n_dot_l, &mut step_at))),
            None => outside,
        };
        if let Some(pixel) = (pixel as &mut dyn Any).downcast_mut::<Rgb565>() {
            *pixel = bits;
        }
    }
    (*step, *at) = (state, step_at);
}
