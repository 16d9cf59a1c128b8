//! The pixel loops: one sphere's stepped state shaded pixel by pixel, to
//! `Rgb565` bits through its ramp or to any colour through `Rgb888`.

use crate::display::color::QuickShade;
use crate::scan::ramp::{is_rgb565, key, Ramp565};
use crate::scan::shadow_test::Receiver;
use crate::scan::sphere_row::{Beside, SphereStep};
use core::any::Any;
use embedded_graphics_core::pixelcolor::raw::RawU16;
use embedded_graphics_core::pixelcolor::{Rgb565, Rgb888};

/// Whether a draw into `C` pixels shades spheres straight to `Rgb565`
/// bits: whether `C` is `Rgb565`. Every such draw colours by `C::from`
/// (its colour ignores the position; the one draw whose colour does not,
/// the dithered one, is of `BinaryColor`), so the ramps give its colours.
/// Known at compile time, so that a draw into `Rgb565` carries none of
/// the loops through `Rgb888`.
pub(super) fn shades_rgb565<C: 'static>(colour_ignores_position: bool) -> bool {
    let rgb565 = is_rgb565::<C>();
    debug_assert!(
        colour_ignores_position || !rgb565,
        "an Rgb565 draw whose colour depends on the position"
    );
    rgb565
}

/// [`shade_run`] for `Rgb565` pixels and `D::Color::from`: the same
/// colours, from the sphere's [`Ramp565`] (`*at` is its step at the last
/// pixel), without the trip through `Rgb888`. (`C` is `Rgb565` here: the
/// cast below only names the type, for the compiler, which removes it.)
/// `a_cols` holds `A`'s part for each pixel's column
/// ([`column_a`](crate::scan::column_a)), `at_least_one` whether `A` is in [1, 2)
/// on all of them.
///
/// A loop of its own, not [`shade_run`] with the pixel's colouring as a
/// closure, which LLVM compiles less tightly. Four pixels a loop step:
/// each loop-carried value that does not fit the registers is then loaded
/// and stored once for four pixels, not for each (eight a step are dearer
/// again).
#[inline(never)]
pub(super) fn shade_run_rgb565<C: 'static>(
    step: &mut SphereStep,
    ramp: &Ramp565,
    at: &mut usize,
    (pixels, a_cols): (&mut [C], &[u16]),
    at_least_one: bool,
) {
    // Where A stays in [1, 2) (away from the frame's centre, where it is
    // 1 and rounding can leave it a unit under) the key needs no clamp:
    // one test per run, not one per pixel (the frame is the same).
    if at_least_one {
        shade_loop(step, at, (pixels, a_cols), |ratio, at| {
            ramp.bits_at_least_one(ratio, at)
        });
    } else {
        shade_loop(step, at, (pixels, a_cols), |ratio, at| ramp.bits(ratio, at));
    }
}

/// [`shade_run_rgb565`] for one pixel, a row's first of a sphere (`*at`
/// the step its search starts from, and then the step found). Apart, so
/// that the step found there is known (a pixel loop that takes its first
/// pixel apart itself makes its other pixels dearer); out of line, so that
/// the row walk's registers are not taken.
#[inline(never)]
pub(super) fn shade_first_rgb565<C: 'static>(
    step: &mut SphereStep,
    ramp: &Ramp565,
    at: &mut usize,
    (pixel, a_col): (&mut C, u16),
    at_least_one: bool,
) {
    let ratio = step.next_ratio(a_col.into());
    let bits = if at_least_one {
        ramp.bits_at_least_one(ratio, at)
    } else {
        ramp.bits(ratio, at)
    };
    if let Some(pixel) = (pixel as &mut dyn Any).downcast_mut::<Rgb565>() {
        *pixel = Rgb565::from(RawU16::new(bits));
    }
}

/// [`shade_run_rgb565`]'s loop, with the ramp's search `bits`. (Each four
/// pixels are an array and their body a function called four times: as a
/// zipped iterator LLVM does not unroll it, and as a closure does not
/// inline it.)
#[inline(always)]
pub(super) fn shade_loop<C: 'static, B>(
    step: &mut SphereStep,
    at: &mut usize,
    (pixels, a_cols): (&mut [C], &[u16]),
    bits: B,
) where
    B: Fn((i32, i32), &mut usize) -> u16,
{
    let (mut state, mut step_at) = (*step, *at);
    // Split first, so that the zip is of the chunk iterators themselves
    // (one index for both: zipped by reference they kept a count each).
    let body = pixels.len().min(a_cols.len()) / 4 * 4;
    let (Some((pixels, pixels_tail)), Some((a_cols, a_tail))) = (
        pixels.split_at_mut_checked(body),
        a_cols.split_at_checked(body),
    ) else {
        return;
    };
    for (four, a_four) in pixels.chunks_exact_mut(4).zip(a_cols.chunks_exact(4)) {
        let (Ok(four), Ok(a_four)) = (<&mut [C; 4]>::try_from(four), <&[u16; 4]>::try_from(a_four))
        else {
            continue;
        };
        let [p0, p1, p2, p3] = four;
        shade_one(&mut state, &mut step_at, p0, a_four[0].into(), &bits);
        shade_one(&mut state, &mut step_at, p1, a_four[1].into(), &bits);
        shade_one(&mut state, &mut step_at, p2, a_four[2].into(), &bits);
        shade_one(&mut state, &mut step_at, p3, a_four[3].into(), &bits);
    }
    for (pixel, &a_col) in pixels_tail.iter_mut().zip(a_tail) {
        shade_one(&mut state, &mut step_at, pixel, a_col.into(), &bits);
    }
    (*step, *at) = (state, step_at);
}

/// One pixel of [`shade_loop`].
#[inline(always)]
fn shade_one<C: 'static, B>(
    state: &mut SphereStep,
    at: &mut usize,
    pixel: &mut C,
    a_col: i32,
    bits: &B,
) where
    B: Fn((i32, i32), &mut usize) -> u16,
{
    let bits = bits(state.next_ratio(a_col), at);
    if let Some(pixel) = (pixel as &mut dyn Any).downcast_mut::<Rgb565>() {
        *pixel = Rgb565::from(RawU16::new(bits));
    }
}

/// The pixel loop of one sphere over `pixels` (from column `col` of row
/// `row`), all inside its silhouette, `a_cols` `A`'s part for each
/// column; out of line so that its state has the registers to itself.
#[inline(never)]
pub(super) fn shade_run<C, F>(
    step: &mut SphereStep,
    shade: &QuickShade,
    (pixels, a_cols): (&mut [C], &[u16]),
    (col, row): (u32, u32),
    colour: &F,
) where
    F: Fn(Rgb888, u32, u32) -> C,
{
    let (mut state, shade) = (*step, *shade);
    for ((pixel, c), &a_col) in pixels.iter_mut().zip(col..).zip(a_cols) {
        *pixel = colour(shade.rgb(state.next_inside(a_col.into())), c, row);
    }
    *step = state;
}

/// The pixel loop of a sphere others can shadow, to `Rgb565` bits through
/// its ramp (`*at` its step at the last pixel): each pixel's `n·L`, and
/// its two axes' values, decide its shadow tests
/// ([`Receiver::shadowed`]); a shadowed pixel takes the colour of
/// `n·L = 0`, the ambient term alone, as the exact path shades it.
/// `at_least_one`: whether `A` is in [1, 2) on all of the run, as for
/// [`shade_run_rgb565`] (then the key needs no clamp).
#[inline(never)]
pub(super) fn shade_tested_rgb565<C: 'static>(
    step: &mut SphereStep,
    tests: (&mut [Beside; 2], &Receiver),
    (ramp, at): (&Ramp565, &mut usize),
    run: (&mut [C], &[u16]),
    at_least_one: bool,
) {
    if at_least_one {
        tested_loop(step, tests, at, run, |ratio, at| {
            ramp.bits_at_least_one(ratio, at)
        });
    } else {
        tested_loop(step, tests, at, run, |ratio, at| ramp.bits(ratio, at));
    }
}

/// [`shade_tested_rgb565`]'s loop, with the ramp's search `bits`.
#[inline(always)]
fn tested_loop<C: 'static, B>(
    step: &mut SphereStep,
    (axes, receiver): (&mut [Beside; 2], &Receiver),
    at: &mut usize,
    (pixels, a_cols): (&mut [C], &[u16]),
    bits: B,
) where
    B: Fn((i32, i32), &mut usize) -> u16,
{
    // The stepped state in locals, written back after the loop: through
    // the references, each step was a load and a store (the pixel's store
    // through the downcast may, for all LLVM knows, reach them).
    let (mut state, [mut one, mut two], mut step_at) = (*step, *axes, *at);
    for (pixel, &a_col) in pixels.iter_mut().zip(a_cols) {
        let a_col = i32::from(a_col);
        let (num, a, root) = state.next_ratio_root(a_col);
        let (n1, n2) = (one.next(root), two.next(root));
        let num = if receiver.shadowed(num, (n1, n2), a) {
            0
        } else {
            num
        };
        let bits = bits((num, a), &mut step_at);
        if let Some(pixel) = (pixel as &mut dyn Any).downcast_mut::<Rgb565>() {
            *pixel = Rgb565::from(RawU16::new(bits));
        }
    }
    (*step, *axes, *at) = (state, [one, two], step_at);
}

/// [`shade_tested_rgb565`] for any colour, through `colour` (from column
/// `col` of row `row`), as [`shade_run`] shades.
#[inline(never)]
pub(super) fn shade_tested<C, F>(
    step: &mut SphereStep,
    (axes, receiver): (&mut [Beside; 2], &Receiver),
    shade: &QuickShade,
    (pixels, a_cols): (&mut [C], &[u16]),
    (col, row): (u32, u32),
    colour: &F,
) where
    F: Fn(Rgb888, u32, u32) -> C,
{
    // (In locals, as in `shade_tested_rgb565`.)
    let (mut state, [mut one, mut two]) = (*step, *axes);
    for ((pixel, c), &a_col) in pixels.iter_mut().zip(col..).zip(a_cols) {
        let a_col = i32::from(a_col);
        let (num, a, root) = state.next_ratio_root(a_col);
        let (n1, n2) = (one.next(root), two.next(root));
        let num = if receiver.shadowed(num, (n1, n2), a) {
            0
        } else {
            num
        };
        *pixel = colour(shade.rgb((key(num, a) << 15) as i32), c, row);
    }
    (*step, *axes) = (state, [one, two]);
}
