//! Rows rendered in place: a [`RowSink`] lends the buffer each row is
//! rendered into, so that a display driver with buffers of its own (a DMA
//! ring, a framebuffer) receives the pixels with no copy from the
//! renderer's line buffer. [`Renderer::draw_rows_into`] draws into one.
//!
//! [`Renderer::draw_rows_into`]: crate::Renderer::draw_rows_into

use super::scanline::{Rows, LINE_PIXELS};
use core::ops::Range;
use embedded_graphics_core::pixelcolor::PixelColor;

/// Where a renderer draws rows into buffers the sink lends, as
/// [`Renderer::draw_rows_into`] does.
///
/// The contract, for each row of the range drawn (clipped to the frame),
/// top to bottom:
///
/// - Either the row is one colour: one [`solid_row`](Self::solid_row)
///   call for all its columns, `0..width`. Nothing is lent for it.
/// - Or it is rendered in pieces, in column order from 0 to the frame's
///   width, each at most [`LINE_PIXELS`](crate::LINE_PIXELS) columns (a
///   row up to that wide is one piece). For each piece `cols`, the
///   renderer calls [`row_buffer`](Self::row_buffer), writes the first
///   `n = min(len, cols.len())` pixels of the buffer lent, each pixel
///   column `cols.start + i` (it never reads them, so what the buffer held
///   does not matter), and then calls [`row_done`](Self::row_done) with
///   the columns written, `cols.start..cols.start + n`. If `n` is short of
///   `cols`, it asks again for the rest. A buffer lent empty ends the row:
///   the rest of it is not rendered, and there is no `row_done` for it
///   (a sink that clips to its own size lends nothing past its edge).
/// - The first error a call returns ends the draw; the renderer returns
///   it as it is, and calls the sink no more.
///
/// Every `row_done` follows the `row_buffer` of the same columns, with no
/// other call in between, and the buffer is not touched after it. The
/// renderer itself neither panics nor fails: the only errors are the
/// sink's.
///
/// ```
/// # use embedded_graphics::{mock_display::MockDisplay, pixelcolor::Rgb565, prelude::*};
/// use core::ops::Range;
/// use fixray::prelude::*;
/// use fixray::RowSink;
///
/// /// A 16×12 framebuffer: each row is rendered where it is kept.
/// struct Frame([Rgb565; 16 * 12]);
///
/// /// A row or columns outside the frame.
/// #[derive(Debug)]
/// struct Outside;
///
/// impl RowSink for Frame {
///     type Color = Rgb565;
///     type Error = Outside;
///
///     fn row_buffer(&mut self, row: u32, cols: Range<u32>) -> Result<&mut [Rgb565], Outside> {
///         let start = row as usize * 16;
///         let row = self.0.get_mut(start..start + 16).ok_or(Outside)?;
///         row.get_mut(cols.start as usize..cols.end as usize).ok_or(Outside)
///     }
///
///     fn row_done(&mut self, _row: u32, _cols: Range<u32>) -> Result<(), Outside> {
///         Ok(()) // the pixels are already where they belong
///     }
/// }
///
/// let renderer = fixray::Renderer::new(&fixray::scenes::table(), Size::new(16, 12))?;
/// let mut frame = Frame([Rgb565::BLACK; 16 * 12]);
/// renderer.draw_into(&mut frame).unwrap();
///
/// // The same pixels as drawn into a `DrawTarget`.
/// let mut display: MockDisplay<Rgb565> = MockDisplay::new();
/// renderer.draw(&mut display).unwrap();
/// for (i, &pixel) in frame.0.iter().enumerate() {
///     let at = Point::new(i as i32 % 16, i as i32 / 16);
///     assert_eq!(display.get_pixel(at), Some(pixel));
/// }
///
/// // A frame taller than the framebuffer: the sink's error, no panic.
/// let tall = fixray::Renderer::new(&fixray::scenes::table(), Size::new(16, 13))?;
/// assert!(tall.draw_into(&mut frame).is_err());
/// # Ok::<(), fixray::SceneError>(())
/// ```
///
/// [`Renderer::draw_rows_into`]: crate::Renderer::draw_rows_into
pub trait RowSink {
    /// The colour the rows are rendered in (for
    /// [`Renderer`](crate::Renderer), any `From<Rgb888>`; an `Rgb565` sink
    /// gets its sphere pixels shaded straight to `Rgb565` bits, as a
    /// `DrawTarget` of `Rgb565` does).
    type Color: PixelColor;
    /// Why the sink could not take a row.
    type Error;

    /// Lends the buffer that columns `cols` of row `row` are rendered
    /// into (`cols` is not empty, and at most
    /// [`LINE_PIXELS`](crate::LINE_PIXELS) long). It may be shorter than
    /// `cols`, then the rest is asked for next, or empty, which ends the
    /// row; pixels past `cols.len()` are left as they are.
    fn row_buffer(&mut self, row: u32, cols: Range<u32>)
        -> Result<&mut [Self::Color], Self::Error>;

    /// The buffer last lent now holds columns `cols` of row `row` (the
    /// ones asked for, or as many of them as the buffer held).
    fn row_done(&mut self, row: u32, cols: Range<u32>) -> Result<(), Self::Error>;

    /// Row `row`, columns `cols` (the whole row, `0..width`), is all
    /// `colour`: a sky row with nothing in front of it. By default it is
    /// written as rendered rows are, through [`row_buffer`](Self::row_buffer)
    /// and [`row_done`](Self::row_done); a sink that can repeat one colour
    /// (a display's fill, a DMA transfer that does not increment) should
    /// do that instead.
    fn solid_row(
        &mut self,
        row: u32,
        cols: Range<u32>,
        colour: Self::Color,
    ) -> Result<(), Self::Error> {
        let mut col = cols.start;
        while col < cols.end {
            let end = cols.end.min(col.saturating_add(LINE_PIXELS as u32));
            let buffer = self.row_buffer(row, col..end)?;
            let count = buffer.len().min((end - col) as usize);
            if count == 0 {
                return Ok(());
            }
            for pixel in buffer.iter_mut().take(count) {
                *pixel = colour;
            }
            let done = col..col + count as u32;
            self.row_done(row, done)?;
            col += count as u32;
        }
        Ok(())
    }
}

/// A [`RowSink`], its rows rendered into the buffers it lends, as its
/// contract says.
pub(crate) struct Lent<'a, S>(pub(crate) &'a mut S);

impl<S: RowSink> Rows for Lent<'_, S> {
    type Color = S::Color;
    type Error = S::Error;

    #[inline(always)]
    fn solid(&mut self, row: u32, width: u32, colour: S::Color) -> Result<(), S::Error> {
        self.0.solid_row(row, 0..width, colour)
    }

    #[inline(always)]
    fn row<F>(&mut self, row: u32, width: u32, mut fill: F) -> Result<(), S::Error>
    where
        F: FnMut(Range<u32>, &mut [S::Color]),
    {
        let mut col = 0;
        while col < width {
            let end = width.min(col.saturating_add(LINE_PIXELS as u32));
            let buffer = self.0.row_buffer(row, col..end)?;
            let count = buffer.len().min((end - col) as usize);
            // (`count` is at most the buffer's length: never `None`.)
            let Some(pixels) = buffer.get_mut(..count).filter(|_| count > 0) else {
                // Lent nothing: the sink ends the row here.
                return Ok(());
            };
            let done = col..col + count as u32;
            fill(done.clone(), pixels);
            self.0.row_done(row, done)?;
            col += count as u32;
        }
        Ok(())
    }
}
