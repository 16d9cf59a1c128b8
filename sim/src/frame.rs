//! One frame of a scene into a simulated display.

use embedded_graphics::{
    pixelcolor::{BinaryColor, Rgb565, Rgb888},
    prelude::*,
};
use embedded_graphics_simulator::SimulatorDisplay;
use fixray::{Renderer, Scene, SceneError};

/// A display of `size` with `scene` drawn on it.
pub fn render<C, const N: usize>(
    scene: &Scene<N>,
    size: Size,
) -> Result<SimulatorDisplay<C>, SceneError>
where
    C: PixelColor + From<BinaryColor> + From<Rgb888>,
{
    let mut display = SimulatorDisplay::new(size);
    draw(scene, &mut display)?;
    Ok(display)
}

/// Draws `scene` over the whole of `display`.
pub fn draw<C, const N: usize>(
    scene: &Scene<N>,
    display: &mut SimulatorDisplay<C>,
) -> Result<(), SceneError>
where
    C: PixelColor + From<Rgb888>,
{
    let renderer = Renderer::new(scene, display.size())?;
    // A SimulatorDisplay cannot fail to draw: its error type is Infallible.
    let Ok(()) = renderer.draw(display);
    Ok(())
}

/// The [`fixray_sim::checksum_rgb565`] of a whole frame, row by row.
pub fn checksum(display: &SimulatorDisplay<Rgb565>) -> u32 {
    let area = display.bounding_box();
    fixray_sim::checksum_rgb565(area.points().map(|point| display.get_pixel(point)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checksum_is_of_the_big_endian_rows() {
        // to_be_bytes is the display's own row-major big-endian dump: the
        // point order must agree with it.
        let display: SimulatorDisplay<Rgb565> =
            render(&fixray::scenes::table(), Size::new(7, 5)).unwrap();
        assert_eq!(
            checksum(&display),
            fixray_sim::crc32(&display.to_be_bytes())
        );
    }

    #[test]
    fn sizes_the_core_refuses_are_errors() {
        let scene = fixray::scenes::table();
        let err = render::<Rgb565, 3>(&scene, Size::new(0, 10)).unwrap_err();
        assert_eq!(err.field(), fixray::Field::Width);
    }
}
