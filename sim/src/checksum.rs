//! The frame checksum: CRC-32 (zlib / IEEE 802.3) of the Rgb565 raw values.
//!
//! Rgb565 is what the target displays take, so two frames with the same
//! checksum look the same on the device; big-endian is the byte order they
//! are sent over SPI in.
//!
//! A 1-bit (`BinaryColor`) frame, as drawn by `ExactRenderer::draw_dithered`,
//! is checksummed the same way after converting each pixel to Rgb565 with
//! embedded-graphics' own conversion: on is `Rgb565::WHITE` (`FFFF`), off
//! is `Rgb565::BLACK` (`0000`) ([`checksum_binary`]). So one CRC routine
//! serves both, and the firmware, the simulator (`--checksum` with
//! `--display ssd1306-128x64` or `--color binary`) and the tests agree on
//! it. (It is not the CRC of the SSD1306's packed page bytes.)

use crc::{Crc, CRC_32_ISO_HDLC};
use embedded_graphics::pixelcolor::{
    raw::{RawData, RawU16},
    BinaryColor, Rgb565,
};

/// zlib's CRC-32: the one `crc32` in zlib, PNG and gzip compute.
const CRC32: Crc<u32> = Crc::<u32>::new(&CRC_32_ISO_HDLC);

/// The CRC-32 (zlib / IEEE) of `bytes`.
///
/// ```
/// assert_eq!(fixray_sim::crc32(b"123456789"), 0xCBF4_3926);
/// ```
pub fn crc32(bytes: &[u8]) -> u32 {
    CRC32.checksum(bytes)
}

/// The checksum of a frame: [`crc32`] of each pixel's raw Rgb565 value as
/// two big-endian bytes, pixels in the order given (row-major for a frame).
///
/// ```
/// use embedded_graphics::pixelcolor::Rgb565;
/// let frame = [Rgb565::new(31, 0, 0), Rgb565::new(0, 0, 31)];
/// assert_eq!(fixray_sim::checksum_rgb565(frame), fixray_sim::crc32(&[0xF8, 0x00, 0x00, 0x1F]));
/// ```
pub fn checksum_rgb565(pixels: impl IntoIterator<Item = Rgb565>) -> u32 {
    let mut digest = CRC32.digest();
    for pixel in pixels {
        digest.update(&RawU16::from(pixel).into_inner().to_be_bytes());
    }
    digest.finalize()
}

/// The checksum of a 1-bit frame: [`checksum_rgb565`] of its pixels with
/// on as `Rgb565::WHITE` and off as `Rgb565::BLACK`, pixels in the order
/// given (row-major for a frame).
///
/// ```
/// use embedded_graphics::pixelcolor::BinaryColor;
/// let frame = [BinaryColor::On, BinaryColor::Off];
/// assert_eq!(fixray_sim::checksum_binary(frame), fixray_sim::crc32(&[0xFF, 0xFF, 0x00, 0x00]));
/// ```
pub fn checksum_binary(pixels: impl IntoIterator<Item = BinaryColor>) -> u32 {
    checksum_rgb565(pixels.into_iter().map(Rgb565::from))
}

#[cfg(test)]
mod tests {
    use super::*;
    use embedded_graphics::pixelcolor::RgbColor;

    #[test]
    fn crc32_check_value() {
        // The catalogue's check value of CRC-32/ISO-HDLC.
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn crc32_of_nothing_is_zero() {
        assert_eq!(crc32(&[]), 0);
        assert_eq!(checksum_rgb565([]), 0);
        assert_eq!(checksum_binary([]), 0);
    }

    #[test]
    fn binary_on_is_white_and_off_is_black() {
        assert_eq!(Rgb565::from(BinaryColor::On), Rgb565::WHITE);
        assert_eq!(Rgb565::from(BinaryColor::Off), Rgb565::BLACK);
        assert_eq!(
            checksum_binary([BinaryColor::Off, BinaryColor::On]),
            crc32(&[0x00, 0x00, 0xFF, 0xFF])
        );
    }

    #[test]
    fn two_pixels_are_their_four_big_endian_bytes() {
        // 0x1234 and 0xABCD as raw Rgb565 values.
        let first = Rgb565::from(RawU16::new(0x1234));
        let second = Rgb565::from(RawU16::new(0xABCD));
        assert_eq!(
            checksum_rgb565([first, second]),
            crc32(&[0x12, 0x34, 0xAB, 0xCD])
        );
        // Order matters: the checksum is of a row-major sequence.
        assert_ne!(
            checksum_rgb565([second, first]),
            checksum_rgb565([first, second])
        );
    }
}
