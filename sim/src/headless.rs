//! One frame without a window: `--out FILE` and `--checksum`.

use std::{
    ffi::OsString,
    fs,
    io::{self, Write},
    path::{Path, PathBuf},
};

use embedded_graphics::{
    pixelcolor::{BinaryColor, Gray8, Rgb565, Rgb888},
    prelude::*,
};
use embedded_graphics_simulator::{OutputSettingsBuilder, SimulatorDisplay};
use fixray::Scene;

use crate::{
    cli::{Cli, ColorKind},
    failure::Failure,
    frame::{self, Paint},
};

/// Renders the frame `cli` asks for, saves and/or checksums it.
pub fn run<const N: usize>(scene: &Scene<N>, cli: &Cli) -> Result<(), Failure> {
    // The checksum of the frame saved, if it is the one --checksum names,
    // so that `--out --checksum` renders once.
    let mut saved_checksum = None;
    if let Some(path) = &cli.out {
        saved_checksum = match cli.color_kind() {
            ColorKind::Rgb565 => Some(save::<Rgb565, N>(scene, cli, path)?),
            ColorKind::Rgb888 => save::<Rgb888, N>(scene, cli, path).map(|_| None)?,
            ColorKind::Gray8 => save::<Gray8, N>(scene, cli, path).map(|_| None)?,
            ColorKind::Binary => Some(save::<BinaryColor, N>(scene, cli, path)?),
        };
    }
    if cli.checksum {
        let checksum = match saved_checksum {
            Some(checksum) => checksum,
            // rgb565, rgb888 and gray8 all name the Rgb565 frame; binary
            // its own (on white, off black).
            None if cli.color_kind() == ColorKind::Binary => {
                frame::checksum(&render::<BinaryColor, N>(scene, cli)?)
            }
            None => frame::checksum(&render::<Rgb565, N>(scene, cli)?),
        };
        let line = format!("checksum={checksum:08X}");
        // writeln!, not println!: a closed stdout is an error, not a panic.
        writeln!(io::stdout().lock(), "{line}")
            .map_err(|err| Failure::runtime(format!("cannot print the checksum: {err}")))?;
    }
    Ok(())
}

/// The frame `cli` asks for, in colour type `C`.
fn render<C: Paint, const N: usize>(
    scene: &Scene<N>,
    cli: &Cli,
) -> Result<SimulatorDisplay<C>, Failure> {
    frame::render::<C, N>(scene, cli.frame_size().0)
        .map_err(|err| Failure::runtime(format!("cannot render {}: {err}", cli.scene)))
}

/// Renders the frame in colour type `C`, saves it to `path` at
/// [`Cli::out_scale`], and returns its [`frame::checksum`].
fn save<C: Paint, const N: usize>(
    scene: &Scene<N>,
    cli: &Cli,
    path: &Path,
) -> Result<u32, Failure> {
    let display = render::<C, N>(scene, cli)?;
    write_png(&display, path, cli.out_scale())?;
    Ok(frame::checksum(&display))
}

/// Saves `display` as a PNG at `scale`, through a `.tmp` file renamed
/// into place so that a failed run never leaves half a PNG behind. No
/// theme and no pixel spacing: a `BinaryColor` pixel is saved white for
/// on and black for off, the colours its checksum takes.
fn write_png<C>(display: &SimulatorDisplay<C>, path: &Path, scale: u32) -> Result<(), Failure>
where
    C: PixelColor + Into<Rgb888>,
{
    let cannot = |err: &dyn std::fmt::Display| {
        Failure::runtime(format!("cannot write {}: {err}", path.display()))
    };
    if path.is_dir() {
        return Err(cannot(&"it is a directory"));
    }
    let image = display.to_rgb_output_image(&OutputSettingsBuilder::new().scale(scale).build());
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
