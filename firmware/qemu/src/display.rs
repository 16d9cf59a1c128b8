//! A `DrawTarget` that is only a checksum, and the time spent in it.
//!
//! The frame checksum is the one `fixray-sim --checksum` prints: CRC-32
//! (ISO-HDLC, zlib's) of each Rgb565 pixel's raw `u16`, big-endian, in
//! row-major order. The display checks that the pixels do come in that
//! order (fixray sends whole rows top to bottom with `fill_contiguous`), so
//! a checksum it reports is the frame's.
//!
//! The display's colour type is a parameter, `Rgb565` by default; any other
//! is converted to Rgb565 by embedded-graphics before it is folded. For the
//! 1-bit frame (`CrcDisplay<BinaryColor>`, drawn by `draw_dithered`) that is
//! on → `Rgb565::WHITE`, off → `Rgb565::BLACK`, the checksum
//! `fixray_sim::checksum_binary` and `fixray-sim --display ssd1306-128x64
//! --checksum` compute.
//!
//! # Keeping the display out of the count
//! The work of each `DrawTarget` call is timed with two [`counter::now`]
//! reads and added up in [`CrcDisplay::excluded_ticks`]; the benchmark
//! subtracts that sum from the render's total. SysTick keeps running, so
//! nothing is lost or gained at the edges except the rounding of each read
//! to a tick (40 instructions), which has no direction. What stays counted
//! per call is the call, a `black_box`, the call of the out-of-line
//! [`CrcDisplay::fold_row`] and the part of each counter read before/after
//! its `CVR` load: a few dozen instructions per row, which `fixray-io`
//! prints for a whole frame. (Pausing SysTick instead, by clearing
//! `SYST_CSR.ENABLE`, loses the partial tick on every stop in QEMU, whose
//! timer keeps only whole ticks when stopped: a bias of up to 40
//! instructions per row, always down.)
//!
//! The CRC itself is out of line (`#[inline(never)]`), so the render loop
//! that calls `fill_contiguous` is compiled as it would be for a display
//! driver that calls into its own code, and is the same code whether or not
//! the CRC is on ([`CrcDisplay::new`]'s `crc` flag): `fixray-io` compares
//! the two counts to show that no CRC work leaks into the count.

use crate::counter;
use core::convert::Infallible;
use core::hint::black_box;
use core::marker::PhantomData;
use crc::{Crc, Digest, CRC_32_ISO_HDLC};
use embedded_graphics_core::pixelcolor::raw::{RawData, RawU16};
use embedded_graphics_core::pixelcolor::Rgb565;
use embedded_graphics_core::prelude::*;
use embedded_graphics_core::primitives::Rectangle;

static CRC32: Crc<u32> = Crc::<u32>::new(&CRC_32_ISO_HDLC);

pub struct CrcDisplay<C = Rgb565> {
    digest: Digest<'static, u32>,
    size: Size,
    /// Fold pixels into the CRC (else drop them: the display does no work).
    crc: bool,
    /// Where the next pixel must be for the frame to be row-major.
    next: Point,
    in_order: bool,
    pixels: u32,
    excluded_ticks: u64,
    colour: PhantomData<C>,
}

impl<C: PixelColor + Into<Rgb565>> CrcDisplay<C> {
    pub fn new(size: Size, crc: bool) -> Self {
        Self {
            digest: CRC32.digest(),
            size,
            crc,
            next: Point::zero(),
            in_order: true,
            pixels: 0,
            excluded_ticks: 0,
            colour: PhantomData,
        }
    }

    /// SysTick ticks spent inside this display's `DrawTarget` methods.
    pub fn excluded_ticks(&self) -> u64 {
        self.excluded_ticks
    }

    /// The CRC-32 of the whole frame, or `None` if the pixels did not come
    /// as exactly one row-major frame (or the CRC was off).
    pub fn finish(self) -> Option<u32> {
        let complete = self.pixels == self.size.width * self.size.height;
        (self.crc && self.in_order && complete).then(|| self.digest.finalize())
    }

    /// Folds `colors`, which cover `area` row by row, into the CRC.
    #[inline(never)]
    fn fold_row(&mut self, area: &Rectangle, mut colors: impl Iterator<Item = C>) {
        if !self.crc {
            return;
        }
        'rows: for y in area.rows() {
            for x in area.columns() {
                match colors.next() {
                    Some(colour) => self.fold(Point::new(x, y), colour.into()),
                    None => {
                        self.in_order = false;
                        break 'rows;
                    }
                }
            }
        }
    }

    /// Folds single pixels (fixray does not use `draw_iter`).
    #[inline(never)]
    fn fold_pixels(&mut self, pixels: impl Iterator<Item = Pixel<C>>) {
        if !self.crc {
            return;
        }
        for Pixel(at, colour) in pixels {
            self.fold(at, colour.into());
        }
    }

    #[inline(always)]
    fn fold(&mut self, at: Point, colour: Rgb565) {
        if at != self.next {
            self.in_order = false;
        }
        self.digest
            .update(&RawU16::from(colour).into_inner().to_be_bytes());
        self.pixels += 1;
        self.next.x += 1;
        if self.next.x as u32 >= self.size.width {
            self.next = Point::new(0, self.next.y + 1);
        }
    }
}

impl<C> OriginDimensions for CrcDisplay<C> {
    fn size(&self) -> Size {
        self.size
    }
}

impl<C: PixelColor + Into<Rgb565>> DrawTarget for CrcDisplay<C> {
    type Color = C;
    type Error = Infallible;

    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = Pixel<Self::Color>>,
    {
        // See `fill_contiguous`.
        let pixels = black_box(pixels.into_iter());
        let start = counter::now();
        self.fold_pixels(pixels);
        self.excluded_ticks += counter::now() - start;
        Ok(())
    }

    fn fill_contiguous<I>(&mut self, area: &Rectangle, colors: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = Self::Color>,
    {
        // `black_box` hands the iterator (for fixray, pointers into its
        // line buffer) to an opaque asm block, so the compiler must finish
        // the row before this point: it cannot sink render work into the
        // excluded window. The counter reads are asm with a memory clobber
        // and the display's address has escaped (its owner `black_box`es
        // it), so the CRC work cannot leave the window either.
        let colors = black_box(colors.into_iter());
        let start = counter::now();
        self.fold_row(area, colors);
        self.excluded_ticks += counter::now() - start;
        Ok(())
    }
}
