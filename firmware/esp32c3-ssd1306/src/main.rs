//! fixray on an ESP32-C3: the standard scene `table`, its camera orbiting
//! the target, traced row by row through 4×4 ordered dithering onto a
//! 128×64 SSD1306 OLED over I2C. Each frame is timed with esp-hal's
//! `Instant` (µs); its fps is drawn in the bottom-left corner and printed
//! on the serial console.
//!
//! fixray itself streams rows (one 128-pixel line buffer on the stack);
//! the 1 KiB framebuffer (128×64/8 bytes) is the ssd1306 driver's
//! `BufferedGraphicsMode`: the panel packs 8 rows into each byte and
//! cannot be read back over I2C, so a row cannot be written on its own.
//!
//! Build: `cargo build --release` in this directory. Flash: see README.md.
#![no_std]
#![no_main]

use embedded_graphics::{pixelcolor::BinaryColor, prelude::*};
use esp_backtrace as _;
use esp_hal::{
    clock::CpuClock,
    i2c::master::{Config as I2cConfig, I2c},
    main, peripherals,
    time::{Instant, Rate},
};
use esp_println::println;
use fixray::orbit::Orbit;
use fixray::prelude::*;
use fixray_demo::{label, renderer_at_step};
use ssd1306::{prelude::*, I2CDisplayInterface, Ssd1306};

// ---- Wiring --------------------------------------------------------------
// An SSD1306 128×64 I2C module (4 pins) on an ESP32-C3 board
// (ESP32-C3-DevKitM-1 / -DevKitC-02, or a "SuperMini"):
//
//   display  ESP32-C3
//   VCC      3V3
//   GND      GND
//   SDA      GPIO4
//   SCL      GPIO5
//
// Most modules have their own 4.7–10 kΩ pull-ups on SDA/SCL. GPIO4/5 are
// free on every C3 board: not strapping pins (2, 8, 9), not USB (18, 19),
// not the UART0 console (20, 21). esp-hal's pins are types: each alias
// below must match the `peripherals.GPIOn` field taken in `main`.
type OledSda = peripherals::GPIO4<'static>;
type OledScl = peripherals::GPIO5<'static>;
/// The module's I2C address: 0x3C, or 0x3D with its address jumper moved.
const OLED_ADDRESS: u8 = 0x3C;
/// I2C fast mode; a full 1 KiB frame then takes about 25 ms.
const I2C_KHZ: u32 = 400;
// ---------------------------------------------------------------------------

/// The frame, which is the whole panel.
const WIDTH: u32 = 128;
const HEIGHT: u32 = 64;
/// Frames per turn of the orbit (4° a frame): a step per frame, so the
/// animation is smooth whatever the frame rate turns out to be.
const ORBIT_STEPS: u32 = 90;

// The application descriptor that the ESP-IDF second-stage bootloader
// checks before it starts the image.
esp_bootloader_esp_idf::esp_app_desc!();

#[main]
fn main() -> ! {
    // 160 MHz, the C3's fastest.
    let peripherals = esp_hal::init(esp_hal::Config::default().with_cpu_clock(CpuClock::max()));

    let sda: OledSda = peripherals.GPIO4;
    let scl: OledScl = peripherals.GPIO5;
    let i2c = I2c::new(
        peripherals.I2C0,
        I2cConfig::default().with_frequency(Rate::from_khz(I2C_KHZ)),
    )
    .expect("I2C configuration")
    .with_sda(sda)
    .with_scl(scl);
    let interface = I2CDisplayInterface::new_custom_address(i2c, OLED_ADDRESS);
    let mut display = Ssd1306::new(interface, DisplaySize128x64, DisplayRotation::Rotate0)
        .into_buffered_graphics_mode();
    display
        .init()
        .expect("SSD1306 init (check wiring and address)");
    println!("fixray: table scene, {WIDTH}×{HEIGHT} dithered, SSD1306 at {OLED_ADDRESS:#04x}");

    let scene = fixray::scenes::table();
    let orbit = Orbit::new(*scene.camera());
    let size = Size::new(WIDTH, HEIGHT);
    let mut step = 0;
    let mut last_frame_us = None;
    loop {
        let this_step = step;
        step = (step + 1) % ORBIT_STEPS;
        let start = Instant::now();
        // An invalid camera (or renderer) skips the frame: the last one
        // stays on screen and the orbit moves on.
        let Some(renderer) = renderer_at_step(&scene, &orbit, this_step, ORBIT_STEPS, size) else {
            println!("frame {this_step}: camera out of range, skipped");
            continue;
        };
        // Into the driver's buffer (this cannot fail), then the label,
        // then one I2C transfer of the whole buffer.
        let _ = renderer.draw_dithered(&mut display);
        if let Some(frame_us) = last_frame_us {
            // The previous frame's: this one's time includes the label.
            let _ = label::draw_fps(&mut display, frame_us, BinaryColor::On, BinaryColor::Off);
        }
        if display.flush().is_err() {
            println!("frame {this_step}: I2C write failed");
        }
        let frame_us = start.elapsed().as_micros();
        last_frame_us = Some(frame_us);
        println!(
            "frame {this_step}: {frame_us} us, {}",
            label::fps_text(frame_us)
        );
    }
}
