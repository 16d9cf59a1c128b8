//! The gallery (`fixray::scenes::Gallery`): every scene drawn by the
//! default renderer, `fixray::Renderer`, at 240×240, counted like the
//! variants, one line each:
//!
//! ```text
//! fixray-bench-gallery target=… scene=<name> size=240x240 variant=fast instructions=… per_px=… checksum=… stack_bytes=… fast=<true|false>
//! ```
//!
//! `fast` is `Renderer::is_fast()`: false when the frame falls back to
//! tracing every pixel. The line has a kind of its own, so that readers of
//! the `fixray-bench` lines, which key them by `variant=`, do not take a
//! gallery line for the `fast` variant's.
//!
//! This module is the whole of the gallery's own build (`cargo
//! qemu-m0-gallery`, `cargo qemu-m4f-gallery`: `--no-default-features
//! --features gallery`, which no variant feature may join): in the
//! variants' ELF, `Renderer<N>` for four more sphere counts changed LLVM's
//! inlining of code the variants share, and so their counts (README.md,
//! "The gallery").
//!
//! Each sphere count `N` of the gallery (2, 3, 4, 5 and 12 today) has its
//! own measured function, `render_fast_n<N>`: an `#[inline(never)]` copy
//! of the `fast` variant's body (`render_fast_in::<N>`), with `N`'s own
//! out-of-line `prepare_fast::<N>` and `draw_fast::<N>`. Its name makes
//! `flash-sizes.sh` count its flash as that of a variant `fast-n<N>` (the
//! gallery lines do not carry it). The counts of one sphere count may
//! depend on the others being in this ELF (they share
//! `sphere::intersect::<I32F32>`, for one); they do not depend on the
//! variants, nor the variants' on them.
//!
//! A gallery scene of a sphere count that has no function here is
//! reported on stderr, and the firmware exits with status 1.

use core::any::Any;

use cortex_m_semihosting::heprintln;
use embedded_graphics_core::pixelcolor::Rgb565;
use embedded_graphics_core::prelude::*;
use fixray::scenes::{Gallery, Visit};

use crate::counter::Counter;
use crate::display::CrcDisplay;
use crate::{
    bench_render, prepare_fast, render_fast_in, report_line, Bench, RenderFn, HEIGHT, WIDTH,
};

/// `render` as a function of type `R`, if it is one.
fn cast<F: Any + Copy, R: Any + Copy>(render: F) -> Option<R> {
    (&render as &dyn Any).downcast_ref::<R>().copied()
}

/// Defines `render_fast_n<N>` for each sphere count given, and
/// [`function_for`], which finds a scene's function by its sphere count.
macro_rules! sphere_counts {
    ($($n:literal => $func:ident,)*) => {
        $(
            #[doc = concat!("The default renderer for a scene of ", stringify!($n), " spheres: ")]
            /// the `fast` variant's body, out of line.
            #[inline(never)]
            fn $func(
                scene: &fixray::Scene<$n>,
                size: Size,
                display: &mut CrcDisplay,
            ) -> Result<(), fixray::SceneError> {
                render_fast_in(scene, size, display)
            }
        )*

        /// The measured function for a scene of `N` spheres,
        /// `render_fast_n<N>`, if there is one.
        fn function_for<const N: usize>() -> Option<RenderFn<Rgb565, N>> {
            $(
                if let Some(render) = cast($func as RenderFn<Rgb565, $n>) {
                    return Some(render);
                }
            )*
            None
        }
    };
}

sphere_counts! {
    2 => render_fast_n2,
    3 => render_fast_n3,
    4 => render_fast_n4,
    5 => render_fast_n5,
    12 => render_fast_n12,
}

/// `Renderer::is_fast()` for `scene` at `size`, from a renderer set up by
/// the measured code's own [`prepare_fast`] (a second `Renderer::new` of
/// its own could change how that is inlined), outside any count. (A scene
/// that does not render at `size` is not fast; its count then panics.)
///
/// Its name tells `flash-sizes.sh` that it is harness code which does not
/// make harness code of what it calls (`prepare_fast`, which the
/// `render_fast_n<N>` reach too, and whose bytes are theirs).
#[inline(never)]
fn probe_fast<const N: usize>(scene: &fixray::Scene<N>, size: Size) -> bool {
    prepare_fast(scene, size).is_ok_and(|renderer| renderer.is_fast())
}

/// Measures one gallery scene: its count and whether it took the scanline
/// path, or `Err(N)` when there is no measured function for its `N`.
struct Measure<'a> {
    counter: &'a mut Counter,
    name: &'static str,
}

impl Visit for Measure<'_> {
    type Output = Result<(Bench, bool), usize>;

    fn scene<const N: usize>(self, scene: &fixray::Scene<N>) -> Self::Output {
        let render = function_for::<N>().ok_or(N)?;
        let size = Size::new(WIDTH, HEIGHT);
        let fast = probe_fast(scene, size);
        let bench = bench_render(self.counter, render, (self.name, scene), size, true);
        Ok((bench, fast))
    }
}

/// Measures every gallery scene and prints its `fixray-bench-gallery`
/// line; false if one could not be measured.
pub fn bench_all(counter: &mut Counter) -> bool {
    let mut ok = true;
    for entry in Gallery::ALL {
        let name = entry.name();
        match entry.visit(Measure {
            counter: &mut *counter,
            name,
        }) {
            Ok((bench, fast)) => {
                let tail = if fast { " fast=true" } else { " fast=false" };
                ok &= report_line(
                    "fixray-bench-gallery",
                    name,
                    "fast",
                    "",
                    (WIDTH, HEIGHT),
                    &bench,
                    tail,
                );
            }
            Err(spheres) => {
                heprintln!(
                    "fixray-qemu: gallery scene {name} has {spheres} spheres, and src/gallery.rs has no render_fast_n{spheres} for it"
                );
                ok = false;
            }
        }
    }
    ok
}
