//! Drawing into embedded-graphics' `MockDisplay`, as a driver's unit test
//! would: every pixel of the frame is drawn exactly once.
//!
//! `cargo run -p fixray --example mock_display`

use embedded_graphics::{mock_display::MockDisplay, pixelcolor::Rgb565, prelude::*};
use fixray::prelude::*;
use fixray::{scenes, Renderer};

fn main() -> Result<(), fixray::SceneError> {
    // MockDisplay is 64×64 and refuses a pixel drawn twice.
    let size = Size::new(64, 48);
    let renderer = Renderer::new(&scenes::table(), size)?;
    let mut display: MockDisplay<Rgb565> = MockDisplay::new();
    renderer
        .draw(&mut display)
        .expect("a 64x48 frame fits a 64x64 MockDisplay, each pixel once");

    let drawn = display.affected_area();
    println!(
        "drew {}x{} pixels at {:?}",
        drawn.size.width, drawn.size.height, drawn.top_left
    );
    assert_eq!(drawn.size, size);
    // The top-left corner is sky; the red sphere is above the centre.
    let sky = display.get_pixel(Point::new(0, 0)).expect("drawn");
    let ball = display.get_pixel(Point::new(32, 18)).expect("drawn");
    println!("sky {sky:?}, ball {ball:?}");
    assert!(sky.b() > sky.r());
    assert!(ball.r() > ball.b());
    Ok(())
}
