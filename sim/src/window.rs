//! The window: the scene with the camera orbiting its target.

use std::{
    env,
    io::{self, Write},
    time::Instant,
};

use embedded_graphics::pixelcolor::{BinaryColor, Gray8, Rgb565, Rgb888};
use embedded_graphics_simulator::{
    sdl2::Keycode, BinaryColorTheme, OutputSettings, OutputSettingsBuilder, SimulatorDisplay,
    SimulatorEvent, Window,
};
use fixray::Scene;
use fixray_sim::Orbit;

use crate::{
    cli::{Cli, ColorKind},
    failure::Failure,
    frame::{self, Paint},
};

/// The keys, for the title bar and the start-up line.
const KEYS: &str = "Space pause/resume, S or Right step (paused), Q or Esc quit";

/// Orbit time one step (S or Right while paused) advances: one frame at
/// a nominal 20 frames per second.
const STEP_S: f32 = 1.0 / 20.0;

/// The longest real time one running frame may advance the orbit, so that
/// a stall (a window drag, a slow frame) does not jump the camera.
const MAX_FRAME_S: f32 = 0.25;

/// Opens the window and animates until the user quits.
pub fn run<const N: usize>(scene: &Scene<N>, cli: &Cli) -> Result<(), Failure> {
    // The simulator's Window unwraps SDL's init and panics without a
    // display: find out first, and say so in one line.
    probe_display().map_err(|sdl| {
        Failure::runtime(format!(
            "no display available (SDL: {sdl}); use --out FILE to render headless"
        ))
    })?;
    let settings = output_settings(cli.color_kind(), cli.window_scale());
    match cli.color_kind() {
        ColorKind::Rgb565 => animate::<Rgb565, N>(scene, cli, &settings),
        ColorKind::Rgb888 => animate::<Rgb888, N>(scene, cli, &settings),
        ColorKind::Gray8 => animate::<Gray8, N>(scene, cli, &settings),
        ColorKind::Binary => animate::<BinaryColor, N>(scene, cli, &settings),
    }
}

/// How the window shows the display: `scale` screen pixels per display
/// pixel; a 1-bit display in the simulator's blue OLED colours, with a
/// one-pixel gap between its pixels once they are big enough (scale ≥ 3)
/// for the gap to read as a pixel grid rather than as stripes.
fn output_settings(color: ColorKind, scale: u32) -> OutputSettings {
    let builder = OutputSettingsBuilder::new().scale(scale);
    match color {
        ColorKind::Binary => builder
            .theme(BinaryColorTheme::OledBlue)
            .pixel_spacing(u32::from(scale >= 3))
            .build(),
        ColorKind::Rgb565 | ColorKind::Rgb888 | ColorKind::Gray8 => builder.build(),
    }
}

/// Whether SDL can open a window here: video init (which connects to the
/// display) and a 1×1 hidden window. Everything is dropped before the
/// simulator starts SDL again.
fn probe_display() -> Result<(), String> {
    // On X11 and Wayland desktops, no display named is no display: and
    // SDL's video init would try each driver, where an SDL built with
    // Wayland support prints libwayland's own complaint (XDG_RUNTIME_DIR)
    // to stderr before falling back.
    #[cfg(all(unix, not(target_os = "macos")))]
    {
        let named = |var: &str| env::var_os(var).is_some_and(|value| !value.is_empty());
        if !named("DISPLAY") && !named("WAYLAND_DISPLAY") && !named("SDL_VIDEODRIVER") {
            return Err("neither DISPLAY nor WAYLAND_DISPLAY is set".to_owned());
        }
    }
    let sdl = sdl2::init()?;
    let video = sdl.video()?;
    // With no display SDL 2.26 quietly falls back to its offscreen driver,
    // and the window would run unseen until killed. Unless the user asked
    // for such a driver (SDL_VIDEODRIVER), that is no display.
    let driver = video.current_video_driver();
    if HEADLESS_DRIVERS.contains(&driver) && env::var_os("SDL_VIDEODRIVER").is_none() {
        let why = match env::var("DISPLAY") {
            Ok(display) if !display.is_empty() => format!("X11 could not open DISPLAY={display}"),
            _ => "DISPLAY is not set".to_owned(),
        };
        return Err(format!("{why}, only the '{driver}' video driver started"));
    }
    video
        .window("fixray-sim probe", 1, 1)
        .hidden()
        .build()
        .map_err(|err| err.to_string())?;
    Ok(())
}

/// SDL's video drivers that show nothing on a screen.
const HEADLESS_DRIVERS: [&str; 3] = ["offscreen", "dummy", "evdev"];

/// The orbit clock: running or paused, and how far round it is.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Clock {
    time_s: f32,
    period_s: f32,
    paused: bool,
}

impl Clock {
    /// Advances by `dt_s`, kept within one period so `f32` keeps its
    /// precision however long the window stays open.
    fn advance(&mut self, dt_s: f32) {
        self.time_s = (self.time_s + dt_s).rem_euclid(self.period_s);
    }

    fn angle_rad(&self) -> f32 {
        Orbit::angle_at(self.time_s, self.period_s)
    }
}

/// What a key press asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Command {
    Quit,
    TogglePause,
    Step,
}

fn command(event: SimulatorEvent) -> Option<Command> {
    match event {
        // The simulator turns Escape and closing the window into Quit.
        SimulatorEvent::Quit => Some(Command::Quit),
        SimulatorEvent::KeyDown {
            keycode, repeat, ..
        } => match keycode {
            Keycode::Q => Some(Command::Quit),
            // A held Space would flicker between the two states.
            Keycode::SPACE if !repeat => Some(Command::TogglePause),
            // A held S keeps stepping: a slow-motion orbit.
            Keycode::S | Keycode::RIGHT => Some(Command::Step),
            _ => None,
        },
        _ => None,
    }
}

fn animate<C: Paint, const N: usize>(
    scene: &Scene<N>,
    cli: &Cli,
    settings: &OutputSettings,
) -> Result<(), Failure> {
    let mut display = SimulatorDisplay::<C>::new(cli.frame_size().0);
    let what = cli.describe();
    let mut window = Window::new(&format!("fixray-sim: {what} | {KEYS}"), settings);
    // Informational only: a closed stdout is no reason to stop.
    let _ = writeln!(io::stdout(), "fixray-sim: {what}; keys: {KEYS}");

    let orbit = Orbit::new(*scene.camera());
    let mut clock = Clock {
        time_s: 0.0,
        period_s: cli.period_s,
        paused: false,
    };
    let mut stale = true;
    let mut last = Instant::now();
    loop {
        if stale {
            let camera = orbit.camera_at(clock.angle_rad());
            let draw = camera
                .and_then(|camera| scene.with_camera(camera))
                .and_then(|scene| frame::draw(&scene, &mut display));
            draw.map_err(|err| Failure::runtime(format!("cannot render the orbit: {err}")))?;
            stale = false;
        }
        // Also paces the loop: update sleeps to at most 60 per second.
        window.update(&display);
        for event in window.events() {
            match command(event) {
                Some(Command::Quit) => return Ok(()),
                Some(Command::TogglePause) => clock.paused = !clock.paused,
                Some(Command::Step) if clock.paused => {
                    clock.advance(STEP_S);
                    stale = true;
                }
                Some(Command::Step) | None => {}
            }
        }
        let now = Instant::now();
        if !clock.paused {
            clock.advance((now - last).as_secs_f32().min(MAX_FRAME_S));
            stale = true;
        }
        last = now;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embedded_graphics_simulator::sdl2::Mod;

    fn key(keycode: Keycode, repeat: bool) -> SimulatorEvent {
        SimulatorEvent::KeyDown {
            keycode,
            keymod: Mod::NOMOD,
            repeat,
        }
    }

    #[test]
    fn keys_map_to_commands() {
        assert_eq!(command(SimulatorEvent::Quit), Some(Command::Quit));
        assert_eq!(command(key(Keycode::Q, false)), Some(Command::Quit));
        assert_eq!(
            command(key(Keycode::SPACE, false)),
            Some(Command::TogglePause)
        );
        assert_eq!(command(key(Keycode::SPACE, true)), None);
        assert_eq!(command(key(Keycode::S, false)), Some(Command::Step));
        assert_eq!(command(key(Keycode::RIGHT, true)), Some(Command::Step));
        assert_eq!(command(key(Keycode::A, false)), None);
    }

    #[test]
    fn a_binary_display_looks_like_an_oled() {
        let oled = output_settings(ColorKind::Binary, 4);
        assert_eq!(oled.theme, BinaryColorTheme::OledBlue);
        assert_eq!((oled.scale, oled.pixel_spacing), (4, 1));
        assert_eq!(output_settings(ColorKind::Binary, 2).pixel_spacing, 0);
        let tft = output_settings(ColorKind::Rgb565, 2);
        assert_eq!(tft.theme, BinaryColorTheme::Default);
        assert_eq!((tft.scale, tft.pixel_spacing), (2, 0));
    }

    #[test]
    fn clock_wraps_within_one_period() {
        let mut clock = Clock {
            time_s: 19.9,
            period_s: 20.0,
            paused: false,
        };
        clock.advance(0.2);
        assert!((clock.time_s - 0.1).abs() < 1e-4);
        assert!((0.0..core::f32::consts::TAU).contains(&clock.angle_rad()));
    }
}
