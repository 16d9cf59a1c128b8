//! The default renderer's scanline algorithm in IEEE `f32`: a comparison
//! variant only (issue E), to weigh [`Renderer`](crate::Renderer)'s fixed
//! point against the same algorithm on a hardware FPU. Needs the `f32`
//! feature; nothing else in the crate uses it.
//!
//! Per frame, each sphere's silhouette, its shading terms and its shadow on
//! the table become forms over the pixel grid (`u = 2·col + 1 − W`,
//! `v = H − 2·row − 1`, `D = F + u·S_c + v·S_r`). Two identities keep
//! `f32` away from the large cancelling terms of the textbook formulas:
//!
//! - the discriminant `B² − A·C = r²·A − |D × oc|²`, with `D × oc` linear
//!   in the pixel: on row `v` it is `p·u² + 2q·u + c` with
//!   `p = r²·S_c·S_c − |S_c × oc|²` (per frame, `< 0`), so the silhouette
//!   is `|u − m| ≤ ρ` with `m = −q/p` and `ρ = √(q² − p·c)/|p|` (one root
//!   per sphere and row);
//! - `G = A·(oc·L) − B·(D·L) = (D × oc)·(D × L)`, so `g = G/r` is a product
//!   of two linear forms, quadratic in `u` along a row.
//!
//! Inside a row's span, with `ξ = (u − m)/ρ`, `k = √|p|·ρ·(D·L)/r` and
//! `A = D·D`, the near hit's `n·L = (g − √(1 − ξ²)·k)/A`, exactly as in
//! `sphere_row.rs` (which now takes `A` from a column table instead): `ξ`
//! and `k` step linearly, `g` and `A` by second differences (`f32`
//! additions), and a pixel costs one square root and one
//! division. The table is one depth per row (no roll), so its checker
//! lines and edges are crossing columns (one multiply each) and its
//! shadows spans of the line test `|(P − c) × L|² ≤ r²·L·L` (one root per
//! sphere and row): sky and table pixels are runs of one colour.
//!
//! The square root is a type parameter, [`SqrtF32`]. A `no_std` crate on
//! stable Rust has no safe way to name the FPU's `vsqrt.f32` (`f32::sqrt`
//! is `std`'s; `core::f32::math::sqrt` is nightly-only; `libm` 0.2.16 has
//! no ARM path, so [`LibmSqrt`] is its software routine there), so a
//! firmware that wants the instruction supplies it (`firmware/qemu` does).
//! Every IEEE square root is correctly rounded, so the choice changes the
//! cost, never the picture.
//!
//! Frames outside the scanline path (a sphere straddling the plane of the
//! eye, intersecting spheres, a sphere that can shadow another or crosses
//! the table plane, a rolled camera over a table, a material) are traced per pixel by
//! [`ExactRenderer`] in [`F32Libm`](crate::variants::F32Libm)'s arithmetic (a twin type of it, so
//! that the `f32-libm` benchmark's tracer keeps one caller):
//! [`ScanF32Renderer::is_fast`].
//!
//! # A frozen comparison copy
//! The row walk's types in `row.rs` (`RowWalk`, `SphereRow`, `TableRow`,
//! `Quad`, `Axis`) are this module's own `f32` copies, not shared with the
//! fixed-point walk (`render/row_walk.rs`, `table_row.rs`, `lines.rs`):
//! they mirror it as of commit 9ecdf73 (2026-12-14), the last that changed
//! both walks together. The fixed-point walk has moved on since (`A` from
//! a column table, a row's first sphere pixel shaded apart) and this copy
//! does not follow it: a change there need not be made here. Making the
//! walk generic over both formats would put the fixed-point pixel loop's
//! code, and so its instruction counts, at stake for a comparison variant.
//! What the two do share stays shared: `coverage` (`display/scanline.rs`)
//! for column ranges, and the ramps' `Steps<T>` and `is_rgb565`
//! (`scan/ramp.rs`).
//!
//! ```
//! # use embedded_graphics::{mock_display::MockDisplay, pixelcolor::Rgb565, prelude::*};
//! use fixray::{prelude::*, scan_f32::ScanF32Renderer};
//! let renderer = ScanF32Renderer::new(&fixray::scenes::table(), Size::new(16, 12))?;
//! assert!(renderer.is_fast());
//! let mut display: MockDisplay<Rgb565> = MockDisplay::new();
//! renderer.draw(&mut display).unwrap();
//! let ball = display.get_pixel(Point::new(7, 4)).unwrap();
//! assert!(ball.r() > 20 && ball.b() < 8);
//! # Ok::<(), fixray::SceneError>(())
//! ```

use crate::display::draw::DrawRows;
use crate::display::scanline::send_row;
use crate::display::scanline::LINE_PIXELS;
use crate::model::error::SceneError;
use crate::model::rgb::Rgb;
use crate::model::scene::Scene;
use crate::model::vec3::V3;
use crate::trace::exact::ExactRenderer;
use crate::trace::variants::F32LibmTwin;
use core::marker::PhantomData;
use core::ops::Range;
use embedded_graphics_core::pixelcolor::Rgb888;
use embedded_graphics_core::prelude::*;

mod ramp;
mod row;

use crate::scan::ramp::is_rgb565;
use ramp::Ramp565F32;

/// The square root the pixel loop calls (once per sphere pixel).
pub trait SqrtF32 {
    /// `√x` for `x ≥ 0`.
    fn sqrt(x: f32) -> f32;
}

/// `libm::sqrtf`: correctly rounded; `sqrtss` on x86-64, a software routine
/// on Cortex-M (M4F included).
#[derive(Clone, Copy, Debug, Default)]
pub struct LibmSqrt;

impl SqrtF32 for LibmSqrt {
    #[inline(always)]
    fn sqrt(x: f32) -> f32 {
        libm::sqrtf(x)
    }
}

/// The scanline renderer in `f32`, for comparison with [`Renderer`](crate::Renderer).
#[derive(Clone, Copy, Debug)]
pub struct ScanF32Renderer<const N: usize, S = LibmSqrt> {
    exact: ExactRenderer<N, F32LibmTwin>,
    fast: Option<Frame<N>>,
    sqrt: PhantomData<S>,
}

type V = [f32; 3];

fn v3(v: V3<F32LibmTwin>) -> V {
    [v.x.0, v.y.0, v.z.0]
}
fn dot(a: V, b: V) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V, b: V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn add(a: V, b: V) -> V {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: V, k: f32) -> V {
    [a[0] * k, a[1] * k, a[2] * k]
}
/// `round(255·c)` per channel of `c` in [0, 1].
fn rgb888(c: V) -> Rgb888 {
    let q = |x: f32| (x * 255.0 + 0.5) as u8; // saturating
    Rgb888::new(q(c[0]), q(c[1]), q(c[2]))
}
fn albedo(c: Rgb) -> V {
    [c.r.to_num(), c.g.to_num(), c.b.to_num()]
}
/// `min` and `max` by comparisons: `f32::min`/`max` are IEEE `minNum`/
/// `maxNum`, which the M4F (no `vminnm`) would call `fminf`/`fmaxf` for.
fn min(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}
fn max(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}
/// `⌊x⌋`, saturating well inside `i32`.
fn floor_i32(x: f32) -> i32 {
    let x = min(max(x, -1.0e9), 1.0e9); // NaN to −10⁹
    let t = x as i32;
    t - ((t as f32) > x) as i32
}
/// The first column whose `u = 2·col + 1 − W` is at least `u`, clipped.
fn first_col(u: f32, width: u32) -> u32 {
    let half = (u + (width as f32 - 1.0)) * 0.5;
    (-floor_i32(-half)).max(0).min(width as i32) as u32
}
/// One past the last column whose `u` is at most `u`, clipped.
fn end_col(u: f32, width: u32) -> u32 {
    (floor_i32((u + (width as f32 - 1.0)) * 0.5) + 1)
        .max(0)
        .min(width as i32) as u32
}

/// What the scanline path computes once per frame.
#[derive(Clone, Copy, Debug)]
struct Frame<const N: usize> {
    /// Sphere indices by increasing power of the eye, `|oc|² − r²`.
    order: [usize; N],
    /// Each visible sphere's forms (`None`: entirely behind the eye).
    spheres: [Option<Silhouette>; N],
    table: Option<TableForms<N>>,
    forward: V,
    step_col: V,
    step_row: V,
    light: V,
    /// `S_c × L`, `S_c·L`, `S_c·S_c`.
    sc_l_cross: V,
    sc_l: f32,
    sc_sc: f32,
    zenith: V,
    horizon: V,
}

/// A sphere's per-frame forms.
#[derive(Clone, Copy, Debug)]
struct Silhouette {
    oc: V,
    r_sq: f32,
    inv_r: f32,
    /// `S_c × oc`.
    eu: V,
    /// `p`, `1/p` and `√|p|/r`.
    p: f32,
    inv_p: f32,
    sigma_over_r: f32,
    /// `(S_c × oc)·(S_c × L)/r`: `g`'s `u²` coefficient.
    g_uu: f32,
    shade: Shade,
}

/// `round(255·albedo·(k_a + (1 − k_a)·n·L))` as `base + slope·n·L`, with
/// the rounding's half in `base`.
#[derive(Clone, Copy, Debug)]
struct Shade {
    base: V,
    slope: V,
}

impl Shade {
    #[inline(always)]
    fn rgb(&self, n_dot_l: f32) -> Rgb888 {
        let n = min(max(n_dot_l, 0.0), 1.0); // NaN to 0
        let c = |i: usize| (self.base[i] + self.slope[i] * n) as u8;
        Rgb888::new(c(0), c(1), c(2))
    }
}

/// The table's per-frame terms.
#[derive(Clone, Copy, Debug)]
struct TableForms<const N: usize> {
    eye: V,
    offset: f32,
    half: f32,
    t_max: f32,
    /// `[even, odd][shadowed, lit]`.
    colours: [[Rgb888; 2]; 2],
    /// Per sphere: `eye − centre` and `r²·L·L`, if shadows are cast.
    shadows: [Option<(V, f32)>; N],
}

impl<const N: usize> ScanF32Renderer<N> {
    /// Prepares `scene` for a `size` frame (limits of [`ExactRenderer::new`]),
    /// with [`LibmSqrt`].
    pub fn new(scene: &Scene<N>, size: Size) -> Result<Self, SceneError> {
        Self::with_sqrt(scene, size)
    }
}

impl<const N: usize, S: SqrtF32> ScanF32Renderer<N, S> {
    /// [`ScanF32Renderer::new`] with the square root `S`.
    pub fn with_sqrt(scene: &Scene<N>, size: Size) -> Result<Self, SceneError> {
        let exact = ExactRenderer::<N, F32LibmTwin>::in_format(scene, size)?;
        Ok(Self {
            fast: Frame::new::<S>(&exact, scene),
            exact,
            sqrt: PhantomData,
        })
    }

    /// Whether this frame takes the scanline path (else every pixel is
    /// traced by [`ExactRenderer`] in [`F32Libm`](crate::variants::F32Libm)).
    pub fn is_fast(&self) -> bool {
        self.fast.is_some()
    }

    /// Pixels `cols` of `row` traced one by one (the fallback), out of line
    /// so that the scanline loop is compiled as if it were not there.
    #[inline(never)]
    fn traced<C: From<Rgb888>>(&self, cols: Range<u32>, row: u32, buffer: &mut [C]) {
        let colour = |rgb: Rgb888, _: u32, _: u32| C::from(rgb);
        self.exact.fill_cols(cols, row, buffer, &colour);
    }
}

/// Each row is one `fill_contiguous` per [`LINE_PIXELS`] columns. (No
/// [`DrawDithered`](crate::DrawDithered): this variant is measured on colour
/// displays only.)
impl<const N: usize, S: SqrtF32> DrawRows for ScanF32Renderer<N, S> {
    fn size(&self) -> Size {
        self.exact.size
    }

    fn draw_rows<D>(&self, display: &mut D, rows: Range<u32>) -> Result<(), D::Error>
    where
        D: DrawTarget,
        D::Color: From<Rgb888> + 'static,
    {
        let mut line = [D::Color::from(Rgb888::BLACK); LINE_PIXELS];
        let size = self.exact.size;
        // Each sphere's colour steps, for an Rgb565 display, as `fast` has
        // them (`ramp.rs`), and where each search starts.
        let mut ramps = Ramps::empty();
        if let Some(frame) = self.fast.as_ref().filter(|_| is_rgb565::<D::Color>()) {
            ramps.fill(frame);
        }
        for row in rows.start..rows.end.min(size.height) {
            let mut walk = self.fast.as_ref().and_then(|f| f.row::<S>(row, size));
            send_row(display, &mut line, row, size.width, |cols, buffer| {
                match (walk.as_mut(), self.fast.as_ref()) {
                    (Some(walk), Some(frame)) => walk.fill::<S, _>(frame, cols, buffer, &mut ramps),
                    _ => self.traced(cols, row, buffer),
                }
            })?;
        }
        Ok(())
    }
}

/// Each sphere's [`Ramp565F32`] for one draw (made for an `Rgb565` display,
/// for each sphere in view), and its last step.
struct Ramps<const N: usize> {
    steps: [Ramp565F32; N],
    at: [usize; N],
}

impl<const N: usize> Ramps<N> {
    /// None made yet.
    fn empty() -> Self {
        Self {
            steps: [Ramp565F32::default(); N],
            at: [0; N],
        }
    }

    /// Makes each visible sphere's ramp, in place (moved about, a ramp's
    /// 772 or 1,540 bytes would take as much stack again).
    fn fill(&mut self, frame: &Frame<N>) {
        for (ramp, forms) in self.steps.iter_mut().zip(&frame.spheres) {
            if let Some(forms) = forms {
                ramp.fill(&forms.shade);
            }
        }
    }

    /// Sphere `index`'s ramp and last step, for `C` pixels: made if `C` is
    /// `Rgb565` (and the sphere in view, as every sphere drawn is).
    fn get<C: 'static>(&mut self, index: usize) -> Option<(&Ramp565F32, &mut usize)> {
        let ramp = self.steps.get(index).filter(|_| is_rgb565::<C>())?;
        Some((ramp, self.at.get_mut(index)?))
    }
}

impl<const N: usize> Frame<N> {
    /// The per-frame forms, or `None` if the frame is outside the path.
    fn new<S: SqrtF32>(exact: &ExactRenderer<N, F32LibmTwin>, scene: &Scene<N>) -> Option<Self> {
        let basis = &exact.basis;
        let (forward, step_col) = (v3(basis.forward), v3(basis.step_col));
        let light = v3(exact.light);
        let table = exact.table.as_ref();
        if table.is_some() && step_col[1] != 0.0 {
            return None; // roll: the table's depth varies along a row
        }
        #[cfg(feature = "materials")]
        if !scene.is_plain() {
            return None; // a highlight or a mirror: traced, with its bounce
        }
        let margin = 1.0 / 256.0;
        let ambient: f32 = scene.light().ambient.to_num();
        let sc_l_cross = cross(step_col, light);
        let mut spheres = [None; N];
        for ((slot, sphere), spec) in spheres.iter_mut().zip(&exact.spheres).zip(scene.spheres()) {
            let (oc, r) = (v3(sphere.oc), sphere.radius.0);
            let ahead = -dot(oc, forward);
            if ahead < -r - margin {
                continue; // entirely behind the eye
            }
            if ahead <= r + margin {
                return None; // straddles the plane of the eye
            }
            if let Some(table) = table {
                let (bottom, top) = (sphere.centre.y.0 - r, sphere.centre.y.0 + r);
                let h = table.height.0;
                if (table.offset.0 > 0.0 && bottom < h) || (table.offset.0 <= 0.0 && top > h) {
                    return None; // the table may hide part of it
                }
            }
            let r_sq = sphere.radius_sq.0;
            let eu = cross(step_col, oc);
            let p = r_sq * dot(step_col, step_col) - dot(eu, eu);
            if p.is_nan() || p >= 0.0 {
                return None;
            }
            let a = albedo(spec.albedo);
            *slot = Some(Silhouette {
                oc,
                r_sq,
                inv_r: 1.0 / r,
                eu,
                p,
                inv_p: 1.0 / p,
                sigma_over_r: S::sqrt(-p) / r,
                g_uu: dot(eu, sc_l_cross) / r,
                shade: Shade {
                    base: [0, 1, 2].map(|i| 255.0 * a[i] * ambient + 0.5),
                    slope: [0, 1, 2].map(|i| 255.0 * a[i] * (1.0 - ambient)),
                },
            });
        }
        // Disjoint spheres (touching allowed), none able to shadow another.
        for (i, one) in exact.spheres.iter().enumerate() {
            for other in exact.spheres.iter().skip(i + 1) {
                let gap = v3(one.centre.sub(other.centre));
                let reach = one.radius.0 + other.radius.0;
                let dist_sq = dot(gap, gap);
                if dist_sq < reach * reach {
                    return None;
                }
                let along = dot(gap, light);
                let reach = reach + margin;
                if dist_sq - along * along < reach * reach {
                    return None;
                }
            }
        }
        let table = match table {
            None => None,
            Some(table) => {
                let spec = scene.table()?;
                let mut shadows = [None; N];
                if light[1] > 0.0 {
                    for (slot, sphere) in shadows.iter_mut().zip(&exact.spheres) {
                        if sphere.centre.y.0 - sphere.radius.0 < table.height.0 {
                            return None; // its line test would count rays below
                        }
                        *slot = Some((v3(sphere.oc), sphere.radius_sq.0 * exact.light_sq.0));
                    }
                }
                let k_lit = ambient + (1.0 - ambient) * min(max(light[1], 0.0), 1.0);
                let colour = |c: Rgb, lit: bool| {
                    let k = if lit { k_lit } else { ambient };
                    rgb888(scale(albedo(c), k))
                };
                Some(TableForms {
                    eye: v3(basis.eye),
                    offset: table.offset.0,
                    half: table.half_extent.0,
                    t_max: crate::T_MAX.to_num(),
                    colours: [
                        [colour(spec.even, false), colour(spec.even, true)],
                        [colour(spec.odd, false), colour(spec.odd, true)],
                    ],
                    shadows,
                })
            }
        };
        let mut order = [0; N];
        for (index, slot) in order.iter_mut().enumerate() {
            *slot = index;
        }
        let power = |index: usize| exact.spheres.get(index).map_or(0.0, |s| s.c.0);
        order.sort_unstable_by(|&a, &b| power(a).total_cmp(&power(b)));
        Some(Self {
            order,
            spheres,
            table,
            forward,
            step_col,
            step_row: v3(basis.step_row),
            light,
            sc_l_cross,
            sc_l: dot(step_col, light),
            sc_sc: dot(step_col, step_col),
            zenith: albedo(exact.zenith),
            horizon: albedo(exact.horizon),
        })
    }
}
