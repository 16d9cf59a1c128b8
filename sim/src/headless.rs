//! One frame without a window: `--out FILE` and `--checksum`.

use std::{
    ffi::OsString,
    fs,
    io::{self, Write},
    path::{Path, PathBuf},
};

use embedded_graphics::{
    pixelcolor::{Gray8, Rgb565, Rgb888},
    prelude::*,
};
use embedded_graphics_simulator::{OutputSettingsBuilder, SimulatorDisplay};
use fixray::Scene;

use crate::{
    cli::{Cli, ColorKind},
    failure::Failure,
    frame,
};

/// Renders the frame `cli` asks for, saves and/or checksums it.
pub fn run<const N: usize>(scene: &Scene<N>, cli: &Cli) -> Result<(), Failure> {
    let size = cli.size.0;
    let render_failed = |err| Failure::runtime(format!("cannot render {}: {err}", cli.scene));
    // The Rgb565 frame, kept so that `--out --checksum` renders it once.
    let mut rgb565 = None;
    if let Some(path) = &cli.out {
        match cli.color {
            ColorKind::Rgb565 => {
                let display = frame::render::<Rgb565, N>(scene, size).map_err(render_failed)?;
                save(&display, path)?;
                rgb565 = Some(display);
            }
            ColorKind::Rgb888 => save(
                &frame::render::<Rgb888, N>(scene, size).map_err(render_failed)?,
                path,
            )?,
            ColorKind::Gray8 => save(
                &frame::render::<Gray8, N>(scene, size).map_err(render_failed)?,
                path,
            )?,
        }
    }
    if cli.checksum {
        let display = match rgb565 {
            Some(display) => display,
            None => frame::render::<Rgb565, N>(scene, size).map_err(render_failed)?,
        };
        let line = format!("checksum={:08X}", frame::checksum(&display));
        // writeln!, not println!: a closed stdout is an error, not a panic.
        writeln!(io::stdout().lock(), "{line}")
            .map_err(|err| Failure::runtime(format!("cannot print the checksum: {err}")))?;
    }
    Ok(())
}

/// Saves `display` as a PNG at scale 1, through a `.tmp` file renamed
/// into place so that a failed run never leaves half a PNG behind.
fn save<C>(display: &SimulatorDisplay<C>, path: &Path) -> Result<(), Failure>
where
    C: PixelColor + Into<Rgb888>,
{
    let cannot = |err: &dyn std::fmt::Display| {
        Failure::runtime(format!("cannot write {}: {err}", path.display()))
    };
    if path.is_dir() {
        return Err(cannot(&"it is a directory"));
    }
    let image = display.to_rgb_output_image(&OutputSettingsBuilder::new().scale(1).build());
    let tmp = tmp_path(path);
    image.save_png(&tmp).map_err(|err| cannot(&err))?;
    fs::rename(&tmp, path).map_err(|err| {
        // Best effort: the rename error is the one worth reporting.
        let _ = fs::remove_file(&tmp);
        cannot(&err)
    })
}

/// `path` with `.tmp` appended (`frame.png` → `frame.png.tmp`).
fn tmp_path(path: &Path) -> PathBuf {
    let mut tmp = OsString::from(path.as_os_str());
    tmp.push(".tmp");
    PathBuf::from(tmp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tmp_path_appends() {
        assert_eq!(
            tmp_path(Path::new("a/frame.png")),
            Path::new("a/frame.png.tmp")
        );
    }
}
