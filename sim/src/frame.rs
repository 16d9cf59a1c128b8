//! One frame of a scene into a simulated display.

use embedded_graphics::{
    pixelcolor::{BinaryColor, Gray8, Rgb565, Rgb888},
    prelude::*,
};
use embedded_graphics_simulator::SimulatorDisplay;
use fixray::prelude::*;
use fixray::{Renderer, Scene, SceneError};

/// A colour type the simulator can show, and how the core draws into it.
pub trait Paint:
    PixelColor + From<BinaryColor> + From<Rgb888> + Into<Rgb888> + Into<Rgb565>
{
    /// Draws the whole frame of `renderer` on `display`.
    fn paint<const N: usize>(renderer: &Renderer<N>, display: &mut SimulatorDisplay<Self>);
}

/// The colour types that take the core's `Rgb888` through
/// embedded-graphics' own conversion (`Renderer::draw`).
macro_rules! paint_converted {
    ($($colour:ty),*) => {$(
        impl Paint for $colour {
            fn paint<const N: usize>(renderer: &Renderer<N>, display: &mut SimulatorDisplay<Self>) {
                // A SimulatorDisplay cannot fail to draw: its error type is Infallible.
                let Ok(()) = renderer.draw(display);
            }
        }
    )*};
}

paint_converted!(Rgb565, Rgb888, Gray8);

/// 1-bit: the core's ordered dithering (`Renderer::draw_dithered`).
impl Paint for BinaryColor {
    fn paint<const N: usize>(renderer: &Renderer<N>, display: &mut SimulatorDisplay<Self>) {
        let Ok(()) = renderer.draw_dithered(display);
    }
}

/// A display of `size` with `scene` drawn on it.
pub fn render<C: Paint, const N: usize>(
    scene: &Scene<N>,
    size: Size,
) -> Result<SimulatorDisplay<C>, SceneError> {
    let mut display = SimulatorDisplay::new(size);
    draw(scene, &mut display)?;
    Ok(display)
}

/// Draws `scene` over the whole of `display`.
pub fn draw<C: Paint, const N: usize>(
    scene: &Scene<N>,
    display: &mut SimulatorDisplay<C>,
) -> Result<(), SceneError> {
    let renderer = Renderer::new(scene, display.size())?;
    C::paint(&renderer, display);
    Ok(())
}

/// The [`fixray_sim::checksum_rgb565`] of a whole frame, row by row, each
/// pixel converted to Rgb565 by embedded-graphics (for `BinaryColor`: on
/// is `Rgb565::WHITE`, off `Rgb565::BLACK`).
pub fn checksum<C: Paint>(display: &SimulatorDisplay<C>) -> u32 {
    let area = display.bounding_box();
    fixray_sim::checksum_rgb565(area.points().map(|point| display.get_pixel(point).into()))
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
    fn binary_checksum_is_of_white_for_on_and_black_for_off() {
        let display: SimulatorDisplay<BinaryColor> =
            render(&fixray::scenes::table(), Size::new(16, 8)).unwrap();
        let area = display.bounding_box();
        let on = area
            .points()
            .filter(|&point| display.get_pixel(point) == BinaryColor::On)
            .count();
        // Dithered: some pixels on, some off.
        assert!(on > 0 && on < 16 * 8, "{on} of 128 on");
        let bytes: Vec<u8> = area
            .points()
            .flat_map(|point| match display.get_pixel(point) {
                BinaryColor::On => [0xFF, 0xFF],
                BinaryColor::Off => [0x00, 0x00],
            })
            .collect();
        assert_eq!(checksum(&display), fixray_sim::crc32(&bytes));
        assert_eq!(
            checksum(&display),
            fixray_sim::checksum_binary(area.points().map(|point| display.get_pixel(point)))
        );
    }

    #[test]
    fn sizes_the_core_refuses_are_errors() {
        let scene = fixray::scenes::table();
        let err = render::<Rgb565, 3>(&scene, Size::new(0, 10)).unwrap_err();
        assert_eq!(err.field(), fixray::Field::Width);
    }
}
