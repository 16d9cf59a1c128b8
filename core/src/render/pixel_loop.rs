//! The pixel loops: one sphere's stepped state shaded pixel by pixel, to
//! `Rgb565` bits through its ramp or to any colour through `Rgb888`.

use crate::color::QuickShade;
use crate::ramp::{is_rgb565, Ramp565};
use crate::sphere_row::SphereStep;
use core::any::Any;
use embedded_graphics_core::pixelcolor::raw::RawU16;
use embedded_graphics_core::pixelcolor::{Rgb565, Rgb888};

/// Whether a draw into `C` pixels, `plain` (colours by `C::from`), shades
/// spheres straight to `Rgb565` bits: whether `C` is `Rgb565`.
pub(super) fn shades_rgb565<C: 'static>(plain: bool) -> bool {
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
pub(super) fn shade_run_rgb565<C: 'static>(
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
pub(super) fn shade_loop<C: 'static>(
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
pub(super) fn shade_run<C, F>(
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
