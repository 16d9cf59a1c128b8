//! From a scene's colours to what a display takes: shading to `Rgb888` and
//! `Rgb565` ([`color`]), 1-bit ordered dithering ([`dither`]), rows sent
//! through the line buffer ([`scanline`]) or rendered into buffers a
//! caller lends ([`sink`]), and the drawing front the renderers share
//! ([`draw`]). Nothing here knows about rays.
//!
//! May import: arith, model.

pub(crate) mod color;
pub mod dither;
pub(crate) mod draw;
pub(crate) mod scanline;
pub(crate) mod sink;
