//! An in-memory display that records how it was drawn to.

use core::convert::Infallible;

use embedded_graphics::{
    draw_target::DrawTarget,
    geometry::{Dimensions, OriginDimensions, Point, Size},
    pixelcolor::PixelColor,
    primitives::{PointsIter, Rectangle},
    Pixel,
};

/// How many times each drawing method of a [`FrameBuffer`] was called.
///
/// Every method is implemented directly (none delegates to another), so each
/// counter counts only what the caller itself called.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DrawCalls {
    /// Calls to `draw_iter`.
    pub draw_iter: usize,
    /// Calls to `fill_contiguous`.
    pub fill_contiguous: usize,
    /// Calls to `fill_solid`.
    pub fill_solid: usize,
    /// Calls to `clear`.
    pub clear: usize,
}

/// A Vec-backed [`DrawTarget`] of any colour type, clipping like a real
/// display: pixels outside it are silently dropped.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameBuffer<C> {
    width: u32,
    height: u32,
    pixels: Vec<C>,
    /// Call counts, public so a test can check how a frame was drawn.
    pub calls: DrawCalls,
    /// The `area` argument of every `fill_contiguous` call, in call order.
    pub fill_contiguous_areas: Vec<Rectangle>,
    /// The `area` argument of every `fill_contiguous` and `fill_solid`
    /// call, in call order.
    pub fill_areas: Vec<Rectangle>,
}

impl<C: PixelColor> FrameBuffer<C> {
    /// A `width` × `height` buffer filled with `background`.
    pub fn new(width: u32, height: u32, background: C) -> Self {
        Self {
            width,
            height,
            pixels: vec![background; width as usize * height as usize],
            calls: DrawCalls::default(),
            fill_contiguous_areas: Vec::new(),
            fill_areas: Vec::new(),
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The colour at (`col`, `row`), `None` outside the buffer.
    pub fn get(&self, col: u32, row: u32) -> Option<C> {
        (col < self.width && row < self.height)
            .then(|| self.pixels[row as usize * self.width as usize + col as usize])
    }

    /// All pixels, row-major from the top-left.
    pub fn pixels(&self) -> &[C] {
        &self.pixels
    }

    /// Index of `point` in `pixels`, `None` when it is outside.
    fn index_of(&self, point: Point) -> Option<usize> {
        let col = u32::try_from(point.x)
            .ok()
            .filter(|&col| col < self.width)?;
        let row = u32::try_from(point.y)
            .ok()
            .filter(|&row| row < self.height)?;
        Some(row as usize * self.width as usize + col as usize)
    }

    /// True when `area` lies entirely inside the buffer.
    fn contains_area(&self, area: &Rectangle) -> bool {
        area.intersection(&self.bounding_box()) == *area
    }
}

impl<C: PixelColor> OriginDimensions for FrameBuffer<C> {
    fn size(&self) -> Size {
        Size::new(self.width, self.height)
    }
}

impl<C: PixelColor> DrawTarget for FrameBuffer<C> {
    type Color = C;
    type Error = Infallible;

    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = Pixel<C>>,
    {
        self.calls.draw_iter += 1;
        for Pixel(point, colour) in pixels {
            if let Some(index) = self.index_of(point) {
                self.pixels[index] = colour;
            }
        }
        Ok(())
    }

    fn fill_contiguous<I>(&mut self, area: &Rectangle, colours: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = C>,
    {
        self.calls.fill_contiguous += 1;
        self.fill_contiguous_areas.push(*area);
        self.fill_areas.push(*area);
        if area.is_zero_sized() {
            return Ok(());
        }
        let mut colours = colours.into_iter();
        if self.contains_area(area) {
            // Fast path: copy row slices. The iterator may run short; the
            // trait says to stop without error then.
            let area_width = area.size.width as usize;
            for row in area.rows() {
                let start = row as usize * self.width as usize + area.top_left.x as usize;
                for (slot, colour) in self.pixels[start..start + area_width]
                    .iter_mut()
                    .zip(colours.by_ref())
                {
                    *slot = colour;
                }
            }
        } else {
            // Clipped: walk the whole area so colours stay in step with
            // positions, and keep only the visible ones.
            for (point, colour) in area.points().zip(colours) {
                if let Some(index) = self.index_of(point) {
                    self.pixels[index] = colour;
                }
            }
        }
        Ok(())
    }

    fn fill_solid(&mut self, area: &Rectangle, colour: C) -> Result<(), Self::Error> {
        self.calls.fill_solid += 1;
        self.fill_areas.push(*area);
        let visible = area.intersection(&self.bounding_box());
        for point in visible.points() {
            if let Some(index) = self.index_of(point) {
                self.pixels[index] = colour;
            }
        }
        Ok(())
    }

    fn clear(&mut self, colour: C) -> Result<(), Self::Error> {
        self.calls.clear += 1;
        self.pixels.fill(colour);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embedded_graphics::pixelcolor::Gray8;

    fn gray(luma: u8) -> Gray8 {
        Gray8::new(luma)
    }

    #[test]
    fn fill_contiguous_inside_writes_row_major() {
        let mut fb = FrameBuffer::new(4, 3, gray(0));
        let area = Rectangle::new(Point::new(1, 1), Size::new(2, 2));
        fb.fill_contiguous(&area, (1..=4).map(gray)).unwrap();
        assert_eq!(fb.get(1, 1), Some(gray(1)));
        assert_eq!(fb.get(2, 1), Some(gray(2)));
        assert_eq!(fb.get(1, 2), Some(gray(3)));
        assert_eq!(fb.get(2, 2), Some(gray(4)));
        assert_eq!(fb.get(0, 1), Some(gray(0)));
        assert_eq!(fb.get(3, 2), Some(gray(0)));
        assert_eq!(fb.calls.fill_contiguous, 1);
        assert_eq!(fb.calls.draw_iter, 0);
        assert_eq!(fb.fill_contiguous_areas, vec![area]);
    }

    #[test]
    fn fill_contiguous_clips_and_keeps_colours_in_step() {
        let mut fb = FrameBuffer::new(2, 2, gray(0));
        // A 2×2 area hanging off the top-left: only its last point is visible.
        let area = Rectangle::new(Point::new(-1, -1), Size::new(2, 2));
        fb.fill_contiguous(&area, (1..=4).map(gray)).unwrap();
        assert_eq!(fb.pixels(), &[gray(4), gray(0), gray(0), gray(0)]);
    }

    #[test]
    fn short_colour_iterator_stops_quietly() {
        let mut fb = FrameBuffer::new(3, 1, gray(0));
        let area = Rectangle::new(Point::zero(), Size::new(3, 1));
        fb.fill_contiguous(&area, [gray(7)]).unwrap();
        assert_eq!(fb.pixels(), &[gray(7), gray(0), gray(0)]);
    }

    #[test]
    fn draw_iter_ignores_out_of_bounds() {
        let mut fb = FrameBuffer::new(2, 2, gray(0));
        fb.draw_iter([
            Pixel(Point::new(1, 0), gray(5)),
            Pixel(Point::new(2, 0), gray(6)),
            Pixel(Point::new(0, -1), gray(6)),
        ])
        .unwrap();
        assert_eq!(fb.pixels(), &[gray(0), gray(5), gray(0), gray(0)]);
        assert_eq!(fb.get(2, 0), None);
        assert_eq!(fb.calls.draw_iter, 1);
    }

    #[test]
    fn fill_solid_and_clear_count_separately() {
        let mut fb = FrameBuffer::new(2, 2, gray(0));
        fb.clear(gray(1)).unwrap();
        fb.fill_solid(&Rectangle::new(Point::new(1, 1), Size::new(5, 5)), gray(2))
            .unwrap();
        assert_eq!(fb.pixels(), &[gray(1), gray(1), gray(1), gray(2)]);
        assert_eq!(
            fb.calls,
            DrawCalls {
                draw_iter: 0,
                fill_contiguous: 0,
                fill_solid: 1,
                clear: 1
            }
        );
    }
}
