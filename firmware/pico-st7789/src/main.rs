//! fixray on a Raspberry Pi Pico: the standard scene `table`, its camera
//! orbiting the target, traced row by row into a 240×240 ST7789 over SPI.
//! No framebuffer: each row is traced straight into a ring of line
//! buffers, which DMA sends to the panel while the next rows are traced
//! (`panel`). Each frame is timed with the RP2040's 1 MHz timer
//! and its fps drawn in the bottom-left corner. One core: the emulator the
//! firmware is measured in (tests/emulator) runs core 0 only.
//!
//! Build: `cargo build --release` in this directory. Flash: see README.md.
#![no_std]
#![no_main]

use embedded_graphics::{pixelcolor::Rgb565, prelude::*};
use embedded_hal::{digital::OutputPin, spi::MODE_3};
use embedded_hal_bus::spi::ExclusiveDevice;
use fixray::orbit::Orbit;
use fixray_demo::{label, renderer_at_step};
use fugit::RateExtU32;
use mipidsi::{interface::SpiInterface, models::ST7789, options::ColorInversion, Builder};
use panic_halt as _;
use rp2040_hal::{
    self as hal,
    clocks::Clock,
    dma::DMAExt,
    gpio::{bank0, FunctionSioOutput, FunctionSpi, Pin, PullNone},
    pac,
};

mod band;
mod panel;

use band::Band;
use panel::Panel;

// ---- Wiring --------------------------------------------------------------
// The pins of Waveshare's Pico-LCD-1.3 (a 240×240 ST7789 board that plugs
// onto the Pico); a loose ST7789 module wired the same way works too:
//
//   display  Pico
//   VCC      3V3(OUT) (pin 36)
//   GND      GND      (pin 38)
//   SCL/CLK  GP10     (pin 14)  SPI1 SCK
//   SDA/DIN  GP11     (pin 15)  SPI1 TX
//   CS       GP9      (pin 12)  (modules without CS: leave it; SPI mode 3)
//   DC       GP8      (pin 11)
//   RES/RST  GP12     (pin 16)
//   BLK/BL   GP13     (pin 17)  driven high: backlight on
//
// rp2040-hal's pins are types: each alias below must match the `pins.gpioN`
// field taken in `main`, or the build fails.
type LcdSpi = pac::SPI1;
type LcdSck = bank0::Gpio10;
type LcdMosi = bank0::Gpio11;
type LcdCs = bank0::Gpio9;
type LcdDc = bank0::Gpio8;
type LcdRst = bank0::Gpio12;
type LcdBacklight = bank0::Gpio13;

/// The SPI clock: the RP2040's fastest (clk_peri / 2 at the default
/// 125 MHz), within the ST7789's 16 ns write cycle. Lower it for long wires.
const SPI_HZ: u32 = 62_500_000;
/// SPI mode 3 (idle high, sample on the rising edge) is what CS-less
/// 240×240 modules need; modules with CS accept it too.
const SPI_MODE: embedded_hal::spi::Mode = MODE_3;
/// Most 240×240 ST7789 IPS panels show a negative without inversion; set
/// `ColorInversion::Normal` if the sky comes out orange.
const INVERSION: ColorInversion = ColorInversion::Inverted;
// ---------------------------------------------------------------------------

/// The Pico's crystal.
const XTAL_FREQ_HZ: u32 = 12_000_000;
/// The frame, which is the whole panel.
/// The scene it draws: `table`, or with feature `chrome` the gallery's
/// `chrome` (mirror balls and a highlight: fixray's feature `materials`).
#[cfg(not(feature = "chrome"))]
const SCENE: fixray::Scene<3> = fixray::scenes::TABLE;
#[cfg(feature = "chrome")]
const SCENE: fixray::Scene<3> = fixray::scenes::CHROME;

const WIDTH: u16 = 240;
const HEIGHT: u16 = 240;
/// Frames per turn of the orbit (4° a frame). A step per frame, not per
/// second: at well under one frame a second, a time-based orbit would jump.
const ORBIT_STEPS: u32 = 90;
/// The panel's origin in the controller's memory (mipidsi's
/// `display_offset`; 240×135 modules sit at 40,53 of it, say).
const OFFSET: (u16, u16) = (0, 0);
/// The ring of line buffers the rows wait in for the DMA (see `panel`):
/// this many rows of `WIDTH` pixels.
const RING_ROWS: usize = 64;
const RING_PIXELS: usize = RING_ROWS * WIDTH as usize;
/// The bottom rows kept in RAM for the fps label.
const BAND_PIXELS: usize = WIDTH as usize * band::ROWS;
/// The order a frame's rows are traced in: from `SPLIT` down to the
/// label's band, then from the top down to `SPLIT`, then the band. The
/// sky at the top is traced far faster than the wire sends it, and the
/// spheres below it far slower, while the table is traced at about the
/// wire's pace. Starting on the table keeps the wire busy from the frame's
/// start; the sky then queues up and goes out while the spheres are
/// traced, so that little is left queued when the last row is traced (top
/// to bottom, the table's rows come last and some twenty of them are
/// still queued then). The band comes last so that the fps label, drawn
/// after the frame, stays on screen until the next frame's last rows.
const ROW_ORDER: [core::ops::Range<u32>; 3] = {
    let (height, band) = (HEIGHT as u32, band::ROWS as u32);
    const SPLIT: u32 = HEIGHT as u32 * 2 / 3;
    [SPLIT..height - band, 0..SPLIT, height - band..height]
};

/// The second-stage bootloader for the Pico's W25Q16JV flash, at the start
/// of flash (`.boot2` in memory.x).
#[link_section = ".boot2"]
#[used]
pub static BOOT2_FIRMWARE: [u8; 256] = rp2040_boot2::BOOT_LOADER_W25Q080;

#[hal::entry]
// `bench-renderer` leaves `main` for `bench::run` before the panel is set
// up: the rest is then dead code, and the timer unused.
#[cfg_attr(
    feature = "bench-renderer",
    allow(unreachable_code, unused_variables, unused_mut)
)]
fn main() -> ! {
    let mut pac = pac::Peripherals::take().unwrap();
    let mut watchdog = hal::Watchdog::new(pac.WATCHDOG);
    let clocks = hal::clocks::init_clocks_and_plls(
        XTAL_FREQ_HZ,
        pac.XOSC,
        pac.CLOCKS,
        pac.PLL_SYS,
        pac.PLL_USB,
        &mut pac.RESETS,
        &mut watchdog,
    )
    .ok()
    .unwrap();
    let sio = hal::Sio::new(pac.SIO);
    let pins = hal::gpio::Pins::new(
        pac.IO_BANK0,
        pac.PADS_BANK0,
        sio.gpio_bank0,
        &mut pac.RESETS,
    );
    let mut timer = hal::Timer::new(pac.TIMER, &mut pac.RESETS, &clocks);
    #[cfg(feature = "bench-renderer")]
    bench::run(pins.gpio25.reconfigure());

    let sck: Pin<LcdSck, FunctionSpi, PullNone> = pins.gpio10.reconfigure();
    let mosi: Pin<LcdMosi, FunctionSpi, PullNone> = pins.gpio11.reconfigure();
    let mut cs: Pin<LcdCs, FunctionSioOutput, PullNone> = pins.gpio9.reconfigure();
    let mut dc: Pin<LcdDc, FunctionSioOutput, PullNone> = pins.gpio8.reconfigure();
    let rst: Pin<LcdRst, FunctionSioOutput, PullNone> = pins.gpio12.reconfigure();
    let mut backlight: Pin<LcdBacklight, FunctionSioOutput, PullNone> = pins.gpio13.reconfigure();
    let Ok(()) = backlight.set_high();

    // The panel's init through mipidsi (reset, sleep-out, address mode,
    // inversion, colour mode, display on), with 8-bit SPI frames and
    // blocking writes; mipidsi has the parts on loan only.
    let mut spi_bus = hal::Spi::<_, LcdSpi, _, 8>::new(pac.SPI1, (mosi, sck)).init(
        &mut pac.RESETS,
        clocks.peripheral_clock.freq(),
        SPI_HZ.Hz(),
        SPI_MODE,
    );
    // Kept to the end: dropping the display must not let go of reset.
    let _rst = {
        let Ok(spi) = ExclusiveDevice::new(&mut spi_bus, &mut cs, timer);
        let mut init_buffer = [0u8; 16];
        let interface = SpiInterface::new(spi, &mut dc, &mut init_buffer);
        let display = Builder::new(ST7789, interface)
            .display_size(WIDTH, HEIGHT)
            .display_offset(OFFSET.0, OFFSET.1)
            .invert_colors(INVERSION)
            .reset_pin(rst)
            .init(&mut timer)
            .unwrap();
        display.release().2
    };
    // Then 16-bit frames, for good: a row's Rgb565 halfwords go to the SPI
    // as they are, most significant byte first (see `panel`).
    let (spi1, spi_pins) = spi_bus.disable().free();
    let spi_bus = hal::Spi::<_, LcdSpi, _, 16>::new(spi1, spi_pins).init(
        &mut pac.RESETS,
        clocks.peripheral_clock.freq(),
        SPI_HZ.Hz(),
        SPI_MODE,
    );
    let dma = pac.DMA.split(&mut pac.RESETS);
    let ring =
        cortex_m::singleton!(: [Rgb565; RING_PIXELS] = [Rgb565::BLACK; RING_PIXELS]).unwrap();
    let mut panel = Panel::new(
        (dma.ch0, dma.ch1),
        spi_bus,
        dc,
        cs,
        ring,
        (WIDTH, HEIGHT),
        OFFSET,
    );
    let band_pixels =
        cortex_m::singleton!(: [Rgb565; BAND_PIXELS] = [Rgb565::BLACK; BAND_PIXELS]).unwrap();
    let mut band = Band::new(band_pixels, WIDTH, HEIGHT);

    let scene = SCENE;
    let orbit = Orbit::new(*scene.camera());
    let size = Size::new(WIDTH.into(), HEIGHT.into());
    let mut step = 0;
    let mut last_start = None;
    loop {
        let this_step = step;
        step = (step + 1) % ORBIT_STEPS;
        // The label shows frames per second from one frame's start to the
        // next (the period on screen, DMA included); for the first frame,
        // its own draw.
        let start = timer.get_counter();
        let previous = last_start.replace(start);
        // An invalid camera (or renderer) skips the frame: the last one
        // stays on screen and the orbit moves on.
        let Some(renderer) = renderer_at_step(&scene, &orbit, this_step, ORBIT_STEPS, size) else {
            continue;
        };
        // A DMA error or timeout skips the frame too (the panel opens a
        // new window for the next one). Each part of the order opens a
        // window of its own.
        if renderer.draw_parts_into(&mut panel, &ROW_ORDER).is_err() {
            continue;
        }
        let frame_us = match previous {
            Some(previous) => (start - previous).to_micros(),
            None => (timer.get_counter() - start).to_micros(),
        };
        // The label covers the bottom-left corner until the next frame's
        // last rows are traced over it, then it is redrawn. It is drawn in
        // RAM while the frame's last rows go out; then those are all handed
        // to the DMA, so that they go on while the next frame is prepared,
        // and the label's box follows them.
        let Ok(area) = label::draw_fps(&mut band, frame_us, Rgb565::WHITE, Rgb565::BLACK);
        if panel.kick().is_err() {
            continue;
        }
        let (area, rows) = band.rows(&area);
        let _ = panel.fill_rows(&area, rows);
    }
}

// Integer division on the SIO hardware divider, as in the board build.
// `disable-intrinsics` (feature `emulator`) also drops rp2040-hal's
// `__aeabi_*div*` aliases for its divider routines (src/sio.rs), which
// call no ROM; these put the same aliases back, so that the emulator runs
// the board's division, not compiler_builtins' shift-and-subtract. They
// need the routines in the same assembly, as the release profile's fat LTO
// gives; without LTO (the dev profile) they resolve to nothing and
// compiler_builtins' division is linked instead (the harness is for release
// builds).
#[cfg(all(feature = "emulator", target_arch = "arm"))]
core::arch::global_asm!(
    ".global __aeabi_uidiv",
    ".global __aeabi_uidivmod",
    ".global __aeabi_idiv",
    ".global __aeabi_idivmod",
    ".thumb_set __aeabi_uidiv, _rphal_unsigned_divmod",
    ".thumb_set __aeabi_uidivmod, _rphal_unsigned_divmod",
    ".thumb_set __aeabi_idiv, _rphal_signed_divmod",
    ".thumb_set __aeabi_idivmod, _rphal_signed_divmod",
);

/// The renderer alone (feature `bench-renderer`): the firmware's frames,
/// orbit step by orbit step, drawn into [`bench::Discard`] instead of the
/// panel. GP25 (the Pico's LED) is high from the start of a frame's
/// `renderer_at_step` to the end of its `draw`: the emulator harness
/// (`--renderer-only`) counts the cycles in between, and a scope on a real
/// board would show the same.
#[cfg(feature = "bench-renderer")]
mod bench {
    use super::{Orbit, Pin, PullNone, Rgb565, ORBIT_STEPS};
    use core::{convert::Infallible, hint::black_box};
    use embedded_graphics::{prelude::*, primitives::Rectangle};
    use embedded_hal::digital::OutputPin;
    use fixray::prelude::*;
    use fixray_demo::renderer_at_step;
    use rp2040_hal::gpio::{bank0::Gpio25, FunctionSioOutput};

    /// A 240×240 Rgb565 target that drops what it is given, as
    /// firmware/qemu's display does with its CRC off: each call hands its
    /// arguments to `black_box`, so the renderer must still finish every
    /// row (the iterator points into its line buffer), and no pixel is
    /// read.
    pub struct Discard;

    impl OriginDimensions for Discard {
        fn size(&self) -> Size {
            Size::new(super::WIDTH.into(), super::HEIGHT.into())
        }
    }

    impl DrawTarget for Discard {
        type Color = Rgb565;
        type Error = Infallible;

        fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Self::Error>
        where
            I: IntoIterator<Item = Pixel<Self::Color>>,
        {
            let _ = black_box(pixels.into_iter());
            Ok(())
        }

        fn fill_contiguous<I>(&mut self, area: &Rectangle, colors: I) -> Result<(), Self::Error>
        where
            I: IntoIterator<Item = Self::Color>,
        {
            let _ = black_box((area, colors.into_iter()));
            Ok(())
        }

        fn fill_solid(&mut self, area: &Rectangle, color: Self::Color) -> Result<(), Self::Error> {
            let _ = black_box((area, color));
            Ok(())
        }
    }

    pub fn run(mut marker: Pin<Gpio25, FunctionSioOutput, PullNone>) -> ! {
        let scene = super::SCENE;
        let orbit = Orbit::new(*scene.camera());
        let mut target = Discard;
        let size = target.size();
        let mut step = 0;
        loop {
            let this_step = step;
            step = (step + 1) % ORBIT_STEPS;
            let Ok(()) = marker.set_high();
            if let Some(renderer) = renderer_at_step(&scene, &orbit, this_step, ORBIT_STEPS, size) {
                let Ok(()) = renderer.draw(black_box(&mut target));
            }
            let Ok(()) = marker.set_low();
        }
    }
}
