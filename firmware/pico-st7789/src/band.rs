//! The bottom rows of the panel in RAM, for the fps label: the label is
//! drawn here (a box, then its text a glyph's cell at a time), and only its box goes
//! to the panel, as one window. Drawn pixel by pixel on the panel itself,
//! the text would take a window (eleven bytes and six DC changes) a pixel.

use core::convert::Infallible;

use embedded_graphics::{pixelcolor::Rgb565, prelude::*, primitives::Rectangle};

/// Rows kept: FONT_6X10's label box is 11 rows high.
pub const ROWS: usize = 16;

/// The bottom rows of a `width`×`height` target, as many as `pixels` holds
/// (its size is the whole panel's, so that what is drawn lands where it
/// would on the panel). Pixels above them are dropped.
pub struct Band {
    pixels: &'static mut [Rgb565],
    width: u32,
    height: u32,
}

impl Band {
    /// `pixels` holds the rows: `width` × [`ROWS`] of them for the label.
    pub fn new(pixels: &'static mut [Rgb565], width: u16, height: u16) -> Self {
        Self {
            pixels,
            width: width.into(),
            height: height.into(),
        }
    }

    /// The rows held: the panel's bottom ones.
    fn held(&self) -> Rectangle {
        let rows = (self.pixels.len() as u32 / self.width.max(1)).min(self.height);
        Rectangle::new(
            Point::new(0, (self.height - rows) as i32),
            Size::new(self.width, rows),
        )
    }

    /// The part of `area` that is held, and its rows, each a slice.
    pub fn rows(&self, area: &Rectangle) -> (Rectangle, impl Iterator<Item = &[Rgb565]> + '_) {
        let held = self.held();
        let area = area.intersection(&held);
        let width = self.width as usize;
        let (x, count) = (area.top_left.x as usize, area.size.width as usize);
        let first = (area.top_left.y - held.top_left.y) as usize;
        let rows = self
            .pixels
            .chunks_exact(width.max(1))
            .skip(first)
            .take(area.size.height as usize)
            .map(move |row| &row[x..x + count]);
        (area, rows)
    }
}

impl OriginDimensions for Band {
    fn size(&self) -> Size {
        Size::new(self.width, self.height)
    }
}

impl DrawTarget for Band {
    type Color = Rgb565;
    type Error = Infallible;

    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = Pixel<Self::Color>>,
    {
        let held = self.held();
        let top = held.top_left.y;
        for Pixel(point, color) in pixels {
            if held.contains(point) {
                let index = (point.y - top) as usize * self.width as usize + point.x as usize;
                self.pixels[index] = color;
            }
        }
        Ok(())
    }

    /// A glyph's cell (the label's text has a background): its rows
    /// written as slices where the whole area is held, pixel by pixel
    /// otherwise.
    fn fill_contiguous<I>(&mut self, area: &Rectangle, colors: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = Self::Color>,
    {
        let held = self.held();
        if area.is_zero_sized() || held.intersection(area) != *area {
            return self.draw_iter(
                area.points()
                    .zip(colors)
                    .map(|(point, color)| Pixel(point, color)),
            );
        }
        let (width, top) = (self.width as usize, held.top_left.y);
        let (x, count) = (area.top_left.x as usize, area.size.width as usize);
        let mut colors = colors.into_iter();
        for y in area.rows() {
            let start = (y - top) as usize * width + x;
            if let Some(row) = self.pixels.get_mut(start..start + count) {
                for (pixel, color) in row.iter_mut().zip(&mut colors) {
                    *pixel = color;
                }
            }
        }
        Ok(())
    }

    fn fill_solid(&mut self, area: &Rectangle, color: Self::Color) -> Result<(), Self::Error> {
        let held = self.held();
        let area = area.intersection(&held);
        let top = held.top_left.y;
        for y in area.rows() {
            let start = (y - top) as usize * self.width as usize + area.top_left.x as usize;
            self.pixels[start..start + area.size.width as usize].fill(color);
        }
        Ok(())
    }
}
