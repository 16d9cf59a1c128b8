//! The fps label: `"N.NNN fps"` in FONT_6X10 on a filled box in the
//! bottom-left corner of any `DrawTarget` (no allocation: the text is
//! formatted into a 24-byte `heapless::String`).

use core::fmt::Write;
use embedded_graphics::{
    mono_font::{ascii::FONT_6X10, MonoTextStyle},
    prelude::*,
    primitives::{PrimitiveStyle, Rectangle},
    text::{Baseline, Text},
};

/// The label's text for a frame of `frame_us` microseconds (0 counts as 1).
pub fn fps_text(frame_us: u64) -> heapless::String<24> {
    let milli_fps = 1_000_000_000 / frame_us.max(1);
    let mut text = heapless::String::new();
    // At most 13 digits, a point, 3 digits and " fps": it always fits.
    let _ = write!(text, "{}.{:03} fps", milli_fps / 1000, milli_fps % 1000);
    text
}

/// Draws [`fps_text`] in `foreground` on a `background` box whose
/// bottom-left corner is the display's; returns the box.
pub fn draw_fps<D>(
    display: &mut D,
    frame_us: u64,
    foreground: D::Color,
    background: D::Color,
) -> Result<Rectangle, D::Error>
where
    D: DrawTarget,
{
    let text = fps_text(frame_us);
    let font = &FONT_6X10;
    let size = Size::new(
        font.character_size.width * text.len() as u32 + 2,
        font.character_size.height + 1,
    );
    let bottom = display.bounding_box().bottom_right().map_or(0, |p| p.y + 1);
    let area = Rectangle::new(Point::new(0, bottom - size.height as i32), size);
    area.into_styled(PrimitiveStyle::with_fill(background))
        .draw(display)?;
    Text::with_baseline(
        &text,
        area.top_left + Point::new(1, 1),
        MonoTextStyle::new(font, foreground),
        Baseline::Top,
    )
    .draw(display)?;
    Ok(area)
}
