//! Sending one row: the line buffer, filled [`LINE_PIXELS`] columns at a
//! time, each chunk one `fill_contiguous` of a 1-pixel-high rectangle.

use core::ops::Range;
use embedded_graphics_core::prelude::*;
use embedded_graphics_core::primitives::Rectangle;

/// Pixels in the line buffer. A row wider than this is sent in several
/// `fill_contiguous` calls, so any width up to [`MAX_SIDE`](crate::MAX_SIDE)
/// works; 320 covers one whole row of every common small display.
pub const LINE_PIXELS: usize = 320;

/// Sends row `row` (`width` pixels) to `display` through `line`: for each
/// chunk of at most [`LINE_PIXELS`] columns, `fill(cols, buffer)` writes the
/// chunk's colours, then one `fill_contiguous` sends them. Rows wider than
/// the buffer go in several chunks, in column order.
pub(crate) fn send_row<D, F>(
    display: &mut D,
    line: &mut [D::Color; LINE_PIXELS],
    row: u32,
    width: u32,
    mut fill: F,
) -> Result<(), D::Error>
where
    D: DrawTarget,
    F: FnMut(Range<u32>, &mut [D::Color]),
{
    let width = width as usize;
    let mut col_start = 0;
    while col_start < width {
        let count = LINE_PIXELS.min(width - col_start);
        fill(
            col_start as u32..(col_start + count) as u32,
            &mut line[..count],
        );
        let area = Rectangle::new(
            Point::new(col_start as i32, row as i32),
            Size::new(count as u32, 1),
        );
        display.fill_contiguous(&area, line[..count].iter().copied())?;
        col_start += count;
    }
    Ok(())
}

/// `pixels.fill(colour)`, four pixels per loop step: the loop's counter
/// and test are paid once for four stores (on a Cortex-M0 the plain loop
/// spends as much on them as on its stores).
#[inline(always)]
pub(crate) fn fill_run<C: Copy>(pixels: &mut [C], colour: C) {
    let mut chunks = pixels.chunks_exact_mut(4);
    for chunk in &mut chunks {
        for pixel in chunk {
            *pixel = colour;
        }
    }
    for pixel in chunks.into_remainder() {
        *pixel = colour;
    }
}

/// Whether one of the column ranges `[first, end)` holds `col`, and the
/// first column after it where that may change (at most `end`): the test
/// both renderers' row walks make for the spheres' columns and for the
/// shadows' spans.
#[inline(always)]
pub(crate) fn coverage(
    ranges: impl Iterator<Item = (u32, u32)>,
    col: u32,
    end: u32,
) -> (bool, u32) {
    let (mut covered, mut end) = (false, end);
    for (first, stop) in ranges {
        if col < first {
            end = end.min(first);
        } else if col < stop {
            covered = true;
            end = end.min(stop);
        }
    }
    (covered, end)
}
