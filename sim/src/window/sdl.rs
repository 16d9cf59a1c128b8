//! The screen with the `sdl` feature: embedded-graphics-simulator's own
//! SDL window, linked to the system's SDL2. Its title is set once: the
//! simulator's `Window` cannot change it.

use std::env;

use embedded_graphics_simulator::{
    sdl2::Keycode, OutputSettings, SimulatorDisplay, SimulatorEvent, Window,
};

use super::Command;
use crate::{failure::Failure, frame::Paint};

/// SDL's video drivers that show nothing on a screen.
const HEADLESS_DRIVERS: [&str; 3] = ["offscreen", "dummy", "evdev"];

/// The simulator's SDL window.
pub struct Screen {
    window: Window,
}

impl super::Screen for Screen {
    fn open<C: Paint>(
        title: &str,
        _display: &SimulatorDisplay<C>,
        settings: &OutputSettings,
    ) -> Result<Self, Failure> {
        // The simulator's Window unwraps SDL's init and panics without a
        // display: find out first, and say so in one line.
        probe_display().map_err(|sdl| {
            Failure::runtime(format!(
                "no display available (SDL: {sdl}); use --out FILE to render headless"
            ))
        })?;
        Ok(Self {
            window: Window::new(title, settings),
        })
    }

    fn show<C: Paint>(
        &mut self,
        display: &SimulatorDisplay<C>,
        _settings: &OutputSettings,
    ) -> Result<Vec<Command>, Failure> {
        // Also paces the loop: update sleeps to at most 60 per second.
        self.window.update(display);
        Ok(self.window.events().filter_map(command).collect())
    }

    fn set_title(&mut self, _title: &str) {}

    fn id(&self) -> Option<u64> {
        None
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
            Keycode::N if !repeat => Some(Command::NextScene),
            // A held S keeps stepping: a slow-motion orbit.
            Keycode::S | Keycode::RIGHT => Some(Command::Step),
            _ => None,
        },
        _ => None,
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
}
