//! Sending one row: the line buffer, filled [`LINE_PIXELS`] columns at a
//! time, each chunk one `fill_contiguous` of a 1-pixel-high rectangle.
//! [`Rows`] is what a renderer's row loop writes to: this, or the buffers
//! a `RowSink` lends (`sink::Lent`).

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

/// Where a renderer's row loop sends its rows: a `DrawTarget` through the
/// line buffer ([`Lined`]), or a `RowSink`'s own buffers (`sink::Lent`).
pub(crate) trait Rows {
    /// The colour of the pixels.
    type Color: Copy;
    /// The target's error.
    type Error;

    /// Row `row`, `width` pixels, all `colour`.
    fn solid(&mut self, row: u32, width: u32, colour: Self::Color) -> Result<(), Self::Error>;

    /// Row `row`, `width` pixels, in pieces of at most [`LINE_PIXELS`]
    /// columns in column order: `fill(cols, buffer)` writes each piece's
    /// colours into `buffer`, which is `cols.len()` long.
    fn row<F>(&mut self, row: u32, width: u32, fill: F) -> Result<(), Self::Error>
    where
        F: FnMut(Range<u32>, &mut [Self::Color]);
}

/// A `DrawTarget` and the line buffer its rows are filled in: a row is one
/// `fill_contiguous` per piece ([`send_row`]), a row of one colour one
/// `fill_solid`.
pub(crate) struct Lined<'a, D: DrawTarget> {
    display: &'a mut D,
    line: [D::Color; LINE_PIXELS],
}

impl<'a, D: DrawTarget> Lined<'a, D> {
    /// `display`, with a line buffer of `blank`.
    #[inline(always)]
    pub(crate) fn new(display: &'a mut D, blank: D::Color) -> Self {
        Self {
            display,
            line: [blank; LINE_PIXELS],
        }
    }
}

impl<D: DrawTarget> Rows for Lined<'_, D> {
    type Color = D::Color;
    type Error = D::Error;

    #[inline(always)]
    fn solid(&mut self, row: u32, width: u32, colour: D::Color) -> Result<(), D::Error> {
        let area = Rectangle::new(Point::new(0, row as i32), Size::new(width, 1));
        self.display.fill_solid(&area, colour)
    }

    #[inline(always)]
    fn row<F>(&mut self, row: u32, width: u32, fill: F) -> Result<(), D::Error>
    where
        F: FnMut(Range<u32>, &mut [D::Color]),
    {
        send_row(self.display, &mut self.line, row, width, fill)
    }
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
