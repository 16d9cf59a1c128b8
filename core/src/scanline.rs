//! Sending one row: the line buffer, filled [`LINE_PIXELS`] columns at a
//! time, each chunk one `fill_contiguous` of a 1-pixel-high rectangle.

use crate::LINE_PIXELS;
use core::ops::Range;
use embedded_graphics_core::prelude::*;
use embedded_graphics_core::primitives::Rectangle;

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
