//! The frame checksum: CRC-32 (zlib / IEEE 802.3) of the Rgb565 raw values.
//!
//! Rgb565 is what the target displays take, so two frames with the same
//! checksum look the same on the device; big-endian is the byte order they
//! are sent over SPI in.

use crc::{Crc, CRC_32_ISO_HDLC};
use embedded_graphics::pixelcolor::{
    raw::{RawData, RawU16},
    Rgb565,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_check_value() {
        // The catalogue's check value of CRC-32/ISO-HDLC.
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn crc32_of_nothing_is_zero() {
        assert_eq!(crc32(&[]), 0);
        assert_eq!(checksum_rgb565([]), 0);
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
