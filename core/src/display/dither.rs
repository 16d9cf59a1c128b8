//! Ordered dithering to 1 bit, for `BinaryColor` displays (SSD1306 and
//! the like).
//!
//! A 4×4 Bayer matrix (Bayer, "An optimum method for two-level rendition of
//! continuous-tone pictures", 1973) on Rec. 601 luma. The threshold depends
//! only on `(col mod 4, row mod 4)`, so a row is dithered as it is traced:
//! rendering stays per scanline and needs no framebuffer, unlike error
//! diffusion.

use embedded_graphics_core::pixelcolor::{BinaryColor, Rgb888};

/// The 4×4 Bayer index matrix, by `[row % 4][col % 4]`.
const BAYER_4X4: [[u8; 4]; 4] = [[0, 8, 2, 10], [12, 4, 14, 6], [3, 11, 1, 9], [15, 7, 13, 5]];

/// Rec. 601 luma of an `Rgb888` in 0..=255: `(77·R + 150·G + 29·B) / 256`
/// (the weights 0.299, 0.587, 0.114 in 8-bit fixed point; they sum to 256,
/// so white stays 255).
pub fn luma(rgb: Rgb888) -> u8 {
    use embedded_graphics_core::pixelcolor::RgbColor;
    ((77 * rgb.r() as u32 + 150 * rgb.g() as u32 + 29 * rgb.b() as u32) >> 8) as u8
}

/// The dithered pixel at `(col, row)`: on where the luma exceeds the
/// matrix threshold `(index + ½)·16`, so a flat grey of luma `Y` turns on
/// `round(Y/16)` of every 16 pixels (0 for black, 16 for white).
///
/// ```
/// # use embedded_graphics::pixelcolor::{BinaryColor, Rgb888};
/// # use fixray::dither::dither;
/// // Mid grey lights half of each 4×4 tile.
/// let grey = Rgb888::new(128, 128, 128);
/// let lit = (0..4).flat_map(|row| (0..4).map(move |col| dither(grey, col, row)))
///     .filter(|&p| p == BinaryColor::On)
///     .count();
/// assert_eq!(lit, 8);
/// ```
pub fn dither(rgb: Rgb888, col: u32, row: u32) -> BinaryColor {
    let index = BAYER_4X4[(row % 4) as usize][(col % 4) as usize] as u32;
    // luma > (index + ½)·16  ⇔  2·luma > 32·index + 16.
    BinaryColor::from(2 * luma(rgb) as u32 > 32 * index + 16)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every grey level lights `round(Y / 16)` pixels of a tile (ties up):
    /// the matrix holds each threshold once.
    #[test]
    fn flat_greys_light_their_share_of_a_tile() {
        for level in 0..=255u32 {
            let grey = Rgb888::new(level as u8, level as u8, level as u8);
            let lit = (0..4)
                .flat_map(|row| (0..4).map(move |col| dither(grey, col, row)))
                .filter(|&pixel| pixel == BinaryColor::On)
                .count() as u32;
            // Thresholds 8, 24, …, 248: lit = #{k : 16k + 8 < Y}.
            let expected = (0..16).filter(|k| 16 * k + 8 < level).count() as u32;
            assert_eq!(lit, expected, "level {level}");
        }
        assert_eq!(luma(Rgb888::new(255, 255, 255)), 255);
    }
}
