//! The default screen: a minifb window on X11. minifb loads libX11 (and
//! libXcursor) when the window opens, so the build links no X or SDL
//! library and needs no cmake.

use std::env;

use embedded_graphics_simulator::{OutputSettings, SimulatorDisplay};
use minifb::{Key, KeyRepeat, Window, WindowOptions};

use super::Command;
use crate::{failure::Failure, frame::Paint};

/// A minifb window and the `0RGB` buffer it shows.
pub struct Screen {
    window: Window,
    buffer: Vec<u32>,
}

impl super::Screen for Screen {
    fn open<C: Paint>(
        title: &str,
        display: &SimulatorDisplay<C>,
        settings: &OutputSettings,
    ) -> Result<Self, Failure> {
        // Without DISPLAY, Xlib has nothing to connect to: say so plainly.
        let named = env::var("DISPLAY").ok().filter(|name| !name.is_empty());
        let Some(name) = named else {
            return Err(Failure::runtime(
                "no display available (DISPLAY is not set); use --out FILE to render headless",
            ));
        };
        let size = display.output_size(settings);
        let (width, height) = (size.width as usize, size.height as usize);
        let mut window =
            Window::new(title, width, height, WindowOptions::default()).map_err(|err| {
                Failure::runtime(format!(
                    "no display available (cannot open a window on DISPLAY={name}: {err}); \
                     use --out FILE to render headless"
                ))
            })?;
        window.set_target_fps(60);
        Ok(Self {
            window,
            buffer: vec![0; width * height],
        })
    }

    fn show<C: Paint>(
        &mut self,
        display: &SimulatorDisplay<C>,
        settings: &OutputSettings,
    ) -> Result<Vec<Command>, Failure> {
        let image = display.to_rgb_output_image(settings);
        let size = display.output_size(settings);
        let rgb = image.as_image_buffer();
        for (pixel, rgb) in self.buffer.iter_mut().zip(rgb.chunks_exact(3)) {
            *pixel = u32::from_be_bytes([0, rgb[0], rgb[1], rgb[2]]);
        }
        self.window
            .update_with_buffer(&self.buffer, size.width as usize, size.height as usize)
            .map_err(|err| Failure::runtime(format!("cannot update the window: {err}")))?;
        Ok(self.commands())
    }

    fn set_title(&mut self, title: &str) {
        self.window.set_title(title);
    }

    fn id(&self) -> Option<u64> {
        // On X11 minifb's handle is the XID itself, not a pointer.
        Some(self.window.get_window_handle() as usize as u64)
    }
}

impl Screen {
    /// The keys pressed since the last update, as commands; closing the
    /// window is Quit.
    fn commands(&self) -> Vec<Command> {
        if !self.window.is_open() {
            return vec![Command::Quit];
        }
        // A held Space would flicker between the two states; a held S
        // keeps stepping, a slow-motion orbit.
        let once = self.window.get_keys_pressed(KeyRepeat::No);
        let repeated = self.window.get_keys_pressed(KeyRepeat::Yes);
        let mut commands: Vec<Command> =
            once.iter().filter_map(|&key| command(key, false)).collect();
        commands.extend(repeated.iter().filter_map(|&key| command(key, true)));
        commands
    }
}

/// The command for `key`, from the list of presses with (`repeat`) or
/// without key repeat: each key is taken from one list only.
fn command(key: Key, repeat: bool) -> Option<Command> {
    match (key, repeat) {
        (Key::Q | Key::Escape, false) => Some(Command::Quit),
        (Key::Space, false) => Some(Command::TogglePause),
        (Key::N, false) => Some(Command::NextScene),
        (Key::S | Key::Right, true) => Some(Command::Step),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_map_to_commands() {
        assert_eq!(command(Key::Q, false), Some(Command::Quit));
        assert_eq!(command(Key::Escape, false), Some(Command::Quit));
        assert_eq!(command(Key::Space, false), Some(Command::TogglePause));
        // Each key counts from one list: Space never from the repeating one.
        assert_eq!(command(Key::Space, true), None);
        assert_eq!(command(Key::S, true), Some(Command::Step));
        assert_eq!(command(Key::Right, true), Some(Command::Step));
        assert_eq!(command(Key::S, false), None);
        assert_eq!(command(Key::N, false), Some(Command::NextScene));
        assert_eq!(command(Key::N, true), None);
        assert_eq!(command(Key::A, false), None);
        assert_eq!(command(Key::A, true), None);
    }
}
