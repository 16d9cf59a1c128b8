//! The gallery (`fixray::scenes::Gallery`): every scene drawn by the
//! default renderer, `fixray::Renderer`, at 240×240, counted like the
//! variants, one line each after everything else:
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
//! The measured function depends on the scene's sphere count `N`:
//! - `N = 3`: [`render_fast`], the very function the `fast` variant's line
//!   measures, so that adding the gallery adds no second copy of
//!   `Renderer<3>` (with fat LTO a second copy could change the inlining,
//!   and so the count, of the first); `table`'s gallery line is the
//!   `fast` line's frame measured again;
//! - every other `N` of the gallery: `render_fast_n<N>`, an
//!   `#[inline(never)]` copy of the same body, with `N`'s own out-of-line
//!   `prepare_fast::<N>` and `draw_fast::<N>`. Its name makes
//!   `flash-sizes.sh` count its flash as that of a variant `fast-n<N>`
//!   (what `Renderer<N>` adds; the bench lines do not carry it).
//!
//! A gallery scene of a sphere count that has no function here is
//! reported on stderr, and the firmware exits with status 1.

use core::any::Any;

use cortex_m_semihosting::heprintln;
use embedded_graphics_core::pixelcolor::Rgb565;
use embedded_graphics_core::prelude::*;
use fixray::scenes::{Gallery, Visit};

use crate::counter::Counter;
use crate::display::{CrcDisplay, Twin};
use crate::{
    bench_render, prepare_fast, render_fast, render_fast_in, report_line, Bench, RenderFn, HEIGHT,
    WIDTH,
};

/// The measured function of a scene of `N` spheres: [`render_fast`] for
/// 3, into the variants' display type; another sphere count's own copy,
/// into [`Twin`]'s.
enum Render<const N: usize> {
    Three(RenderFn<Rgb565, N>),
    Other(RenderFn<Rgb565, N, Twin>),
}

/// `render` as a function of type `R`, if it is one.
fn cast<F: Any + Copy, R: Any + Copy>(render: F) -> Option<R> {
    (&render as &dyn Any).downcast_ref::<R>().copied()
}

/// Defines `render_fast_n<N>` for each sphere count given (other than 3,
/// which is [`render_fast`]), and [`render_for`], which finds a scene's
/// function by its sphere count.
macro_rules! sphere_counts {
    ($($n:literal => $func:ident,)*) => {
        $(
            #[doc = concat!("The default renderer for a scene of ", stringify!($n), " spheres: ")]
            /// [`render_fast`]'s body, out of line, into a [`Twin`] display.
            #[inline(never)]
            fn $func(
                scene: &fixray::Scene<$n>,
                size: Size,
                display: &mut CrcDisplay<Rgb565, Twin>,
            ) -> Result<(), fixray::SceneError> {
                render_fast_in(scene, size, display)
            }
        )*

        /// The measured function for a scene of `N` spheres, if there is
        /// one: [`render_fast`] for 3, `render_fast_n<N>` for the others.
        fn render_for<const N: usize>() -> Option<Render<N>> {
            if let Some(render) = cast(render_fast as RenderFn<Rgb565, 3>) {
                return Some(Render::Three(render));
            }
            $(
                if let Some(render) = cast($func as RenderFn<Rgb565, $n, Twin>) {
                    return Some(Render::Other(render));
                }
            )*
            None
        }
    };
}

sphere_counts! {
    2 => render_fast_n2,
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
/// make harness code of what it calls (`prepare_fast`, which the variants
/// reach too, and whose bytes are theirs).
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
        let render = render_for::<N>().ok_or(N)?;
        let size = Size::new(WIDTH, HEIGHT);
        let fast = probe_fast(scene, size);
        let scene = (self.name, scene);
        let bench = match render {
            Render::Three(render) => bench_render(self.counter, render, scene, size, true),
            Render::Other(render) => bench_render(self.counter, render, scene, size, true),
        };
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
