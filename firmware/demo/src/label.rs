//! The fps label: `"N.NNN fps"` in FONT_6X10 on a filled box in the
//! bottom-left corner of any `DrawTarget` (no allocation: the text is
//! formatted into a 24-byte `heapless::String`).

use core::fmt::Write;
use embedded_graphics::{
    mono_font::{ascii::FONT_6X10, MonoTextStyleBuilder},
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
    // The glyphs' cells with their background too (the box's colour, so
    // the same pixels): each cell is then one `fill_contiguous` of its
    // pixels' colours, not a `draw_iter` of its lit pixels.
    let style = MonoTextStyleBuilder::new()
        .font(font)
        .text_color(foreground)
        .background_color(background)
        .build();
    Text::with_baseline(
        &text,
        area.top_left + Point::new(1, 1),
        style,
        Baseline::Top,
    )
    .draw(display)?;
    Ok(area)
}

#[cfg(test)]
mod tests {
    use super::{draw_fps, fps_text};
    use embedded_graphics::{
        mock_display::MockDisplay,
        mono_font::{ascii::FONT_6X10, MonoTextStyle},
        pixelcolor::Rgb565,
        prelude::*,
        primitives::{PrimitiveStyle, Rectangle},
        text::{Baseline, Text},
    };

    #[test]
    fn the_label_is_its_text_on_its_box() {
        // 41.020 fps: 10 characters, a 62×11 box at the bottom left.
        let (frame_us, white, black) = (24_378, Rgb565::WHITE, Rgb565::BLACK);
        let mut drawn: MockDisplay<Rgb565> = MockDisplay::new();
        drawn.set_allow_overdraw(true);
        let area = draw_fps(&mut drawn, frame_us, white, black).unwrap();
        assert_eq!(area, Rectangle::new(Point::new(0, 53), Size::new(62, 11)));
        // The same pixels as the box, then the text's lit pixels alone.
        let mut expected: MockDisplay<Rgb565> = MockDisplay::new();
        expected.set_allow_overdraw(true);
        area.into_styled(PrimitiveStyle::with_fill(black))
            .draw(&mut expected)
            .unwrap();
        let style = MonoTextStyle::new(&FONT_6X10, white);
        Text::with_baseline(&fps_text(frame_us), Point::new(1, 54), style, Baseline::Top)
            .draw(&mut expected)
            .unwrap();
        drawn.assert_eq(&expected);
        assert!(drawn.affected_area() == area);
    }
}
