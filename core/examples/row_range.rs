//! A band of rows at a time, as a firmware with a small display buffer
//! would draw: `draw_rows` in four bands gives the whole frame, pixel for
//! pixel.
//!
//! `cargo run -p fixray --example row_range`

use embedded_graphics::{mock_display::MockDisplay, pixelcolor::Rgb565, prelude::*};
use fixray::prelude::*;
use fixray::{scenes, Renderer};

fn main() -> Result<(), fixray::SceneError> {
    let size = Size::new(48, 40);
    let renderer = Renderer::new(&scenes::table(), size)?;
    let mut whole: MockDisplay<Rgb565> = MockDisplay::new();
    renderer.draw(&mut whole).expect("each pixel once");

    let mut banded: MockDisplay<Rgb565> = MockDisplay::new();
    for band in [0..10, 10..20, 20..30, 30..40] {
        renderer
            .draw_rows(&mut banded, band.clone())
            .expect("each pixel once");
        println!(
            "rows {band:?}: {} pixels so far",
            banded.affected_area().size.height * size.width
        );
    }
    // Rows past the frame are clipped, not an error.
    renderer
        .draw_rows(&mut MockDisplay::<Rgb565>::new(), 35..90)
        .expect("clipped");
    banded.assert_eq(&whole);
    println!("the four bands equal the whole frame");
    Ok(())
}
