//! The drawing front every renderer shares: a frame of a known size, sent
//! row by row into a `DrawTarget`. A renderer writes its row loop once
//! ([`DrawRows::draw_rows`], and [`DrawDithered::draw_rows_dithered`] if
//! it dithers); the whole-frame draws are provided. Bring the traits into
//! scope with `use fixray::prelude::*;`.

use core::ops::Range;
use embedded_graphics_core::pixelcolor::{BinaryColor, Rgb888};
use embedded_graphics_core::prelude::*;

/// A frame, drawn into a display by rows: as embedded-graphics'
/// `Drawable`, but by row ranges, and for any display whose colour comes
/// from `Rgb888`.
///
/// ```
/// # use embedded_graphics::{mock_display::MockDisplay, pixelcolor::Rgb565, prelude::*};
/// use fixray::prelude::*;
/// let renderer = fixray::Renderer::new(&fixray::scenes::table(), Size::new(16, 12))?;
/// let mut display: MockDisplay<Rgb565> = MockDisplay::new();
/// renderer.draw_rows(&mut display, 0..6).unwrap(); // the top half
/// renderer.draw_rows(&mut display, 6..12).unwrap(); // and the bottom
/// # Ok::<(), fixray::SceneError>(())
/// ```
pub trait DrawRows {
    /// The frame size this renderer was prepared for.
    fn size(&self) -> Size;

    /// Draws rows `rows` (clipped to the frame) at the display's origin,
    /// top to bottom, through `D::Color::from(Rgb888)`: each row as one
    /// `fill_contiguous` of a 1-pixel-high rectangle per
    /// [`LINE_PIXELS`](crate::LINE_PIXELS) columns (or, where a renderer
    /// says so, one `fill_solid`). Rows are independent, so any range can
    /// be redrawn, or split between two cores. (The `'static` bound lets a
    /// renderer tell a colour type apart at compile time, as
    /// [`Renderer`](crate::Renderer) does for `Rgb565`.)
    fn draw_rows<D>(&self, display: &mut D, rows: Range<u32>) -> Result<(), D::Error>
    where
        D: DrawTarget,
        D::Color: From<Rgb888> + 'static;

    /// Draws the whole frame at the display's origin:
    /// [`draw_rows`](Self::draw_rows) over every row.
    fn draw<D>(&self, display: &mut D) -> Result<(), D::Error>
    where
        D: DrawTarget,
        D::Color: From<Rgb888> + 'static,
    {
        self.draw_rows(display, 0..self.size().height)
    }
}

/// A frame drawn on a 1-bit display, through 4×4 ordered dithering on luma
/// ([`dither`](crate::dither::dither)).
///
/// ```
/// # use embedded_graphics::{mock_display::MockDisplay, pixelcolor::BinaryColor, prelude::*};
/// use fixray::prelude::*;
/// let renderer = fixray::ExactRenderer::new(&fixray::scenes::table(), Size::new(16, 8))?;
/// let mut display: MockDisplay<BinaryColor> = MockDisplay::new();
/// renderer.draw_dithered(&mut display).unwrap();
/// # Ok::<(), fixray::SceneError>(())
/// ```
pub trait DrawDithered: DrawRows {
    /// [`DrawRows::draw_rows`] for a 1-bit display, dithered: the row
    /// index feeds the matrix, so rows can be drawn in any order or range.
    fn draw_rows_dithered<D>(&self, display: &mut D, rows: Range<u32>) -> Result<(), D::Error>
    where
        D: DrawTarget<Color = BinaryColor>;

    /// Draws the whole frame, dithered:
    /// [`draw_rows_dithered`](Self::draw_rows_dithered) over every row.
    fn draw_dithered<D>(&self, display: &mut D) -> Result<(), D::Error>
    where
        D: DrawTarget<Color = BinaryColor>,
    {
        self.draw_rows_dithered(display, 0..self.size().height)
    }
}
