//! From a scene's colours to what a display takes: shading to `Rgb888` and
//! `Rgb565` ([`color`]), 1-bit ordered dithering ([`dither`]), and rows
//! sent through the line buffer ([`scanline`]). Nothing here knows about
//! rays.
//!
//! May import: arith, model.

pub(crate) mod color;
pub mod dither;
pub(crate) mod scanline;
