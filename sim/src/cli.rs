//! The command line.

use std::{fmt, path::PathBuf, str::FromStr};

use clap::{builder::PossibleValue, Parser, ValueEnum};
use embedded_graphics::prelude::Size;
use fixray::{orbit::STEPS_PER_TURN, scenes::Gallery};

/// Desktop simulator for fixray, the fixed-point raytracer.
///
/// Without --out or --checksum it opens a window that shows the scene with
/// the camera orbiting the target, the frame time, the frame rate and
/// whether it is paused in the title. Keys: Space pauses or resumes, S or
/// Right steps one orbit step while paused, N shows the next gallery scene,
/// Q or Escape quits.
///
/// With --out and/or --checksum it renders one frame headless (no window,
/// no display needed) and exits.
///
/// --display picks the size and colour type of a common panel in one flag
/// (and a window scale to suit it); it cannot be combined with --size or
/// --color, which set the same two things one by one.
#[derive(Debug, Parser)]
#[command(
    name = "fixray-sim",
    version,
    about,
    long_about,
    after_help = "Exit status: 0 done; 1 no display or no window, or --out cannot be written; \
                  2 a bad flag or value, --display together with --size or --color, \
                  or a --size the core refuses."
)]
pub struct Cli {
    /// The scene to render, from the gallery (--list-scenes). In the
    /// window, N shows the next one.
    #[arg(long, value_enum, default_value_t = SceneName(Gallery::Table))]
    pub scene: SceneName,

    /// Print the gallery's scenes, a name and a line each, and exit.
    #[arg(long)]
    pub list_scenes: bool,

    /// A display profile: the panel's size and colour type, and the
    /// window scale that suits it. st7789-240x240, ili9341-320x240 and
    /// st7735-160x128 are Rgb565 at 240x240, 320x240 and 160x128 (window
    /// scale 2, 2, 3); ssd1306-128x64 is a 1-bit OLED, 128x64 binary,
    /// ordered-dithered (window scale 4, the simulator's blue OLED look).
    /// Conflicts with --size and --color.
    #[arg(long, value_enum, value_name = "PROFILE", conflicts_with_all = ["size", "color"])]
    pub display: Option<Profile>,

    /// Frame size in pixels, as WIDTHxHEIGHT. The core accepts sides of
    /// 1 to 4096 with neither more than 16 times the other.
    #[arg(long, value_name = "WxH", default_value = "240x240")]
    pub size: FrameSize,

    /// The colour type of the simulated display, for the window and for
    /// --out. The core yields Rgb888; embedded-graphics converts it (gray8
    /// is its luma); binary is 1-bit, dithered by the core
    /// (ExactRenderer::draw_dithered: 4x4 Bayer on luma).
    #[arg(long, value_enum, default_value_t = ColorKind::Rgb565)]
    pub color: ColorKind,

    /// Render one frame headless and save it as a PNG here, then exit. At
    /// scale 1 (one file pixel per display pixel) unless --scale is given.
    /// A binary frame is saved white for on, black for off.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,

    /// Render one frame headless and print `checksum=XXXXXXXX`: the CRC-32
    /// (zlib) of its pixels' raw Rgb565 values as big-endian bytes, row by
    /// row. For rgb565, rgb888 and gray8 it is always taken of the Rgb565
    /// frame, so it names the picture a real Rgb565 panel would show; for
    /// binary (and ssd1306-128x64) it is of the dithered 1-bit frame with
    /// on as Rgb565 white (FFFF) and off as black (0000).
    #[arg(long)]
    pub checksum: bool,

    /// Window only: seconds per full turn of the camera orbit.
    #[arg(long, value_name = "SECONDS", default_value_t = 20.0, value_parser = parse_period_s)]
    pub period_s: f32,

    /// The camera at this step of its orbit, 0 to 89 (4° a step, as the
    /// board firmwares draw a frame each): the headless frame, and the
    /// window's first.
    #[arg(long, value_name = "K", default_value_t = 0,
          value_parser = clap::value_parser!(u32).range(0..i64::from(STEPS_PER_TURN)))]
    pub orbit_step: u32,

    /// Window only: start paused (Space resumes).
    #[arg(long, conflicts_with = "frames")]
    pub paused: bool,

    /// Window only: draw N frames, one orbit step each from --orbit-step
    /// (so the run is the same every time), print a line per frame, then
    /// exit.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub frames: Option<u32>,

    /// Screen pixels per display pixel, 1 to 8: in the window (default:
    /// the --display profile's, else 1) and, if given, in the --out PNG
    /// (default 1). The checksum does not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=8))]
    pub scale: Option<u32>,
}

impl Cli {
    /// Whether to render one frame without a window.
    pub fn headless(&self) -> bool {
        self.out.is_some() || self.checksum
    }

    /// The frame size: the --display profile's, else --size.
    pub fn frame_size(&self) -> FrameSize {
        self.display.map_or(self.size, Profile::size)
    }

    /// The colour type: the --display profile's, else --color.
    pub fn color_kind(&self) -> ColorKind {
        self.display.map_or(self.color, Profile::color)
    }

    /// Screen pixels per display pixel in the window.
    pub fn window_scale(&self) -> u32 {
        self.scale
            .unwrap_or_else(|| self.display.map_or(1, Profile::window_scale))
    }

    /// File pixels per display pixel in the --out PNG.
    pub fn out_scale(&self) -> u32 {
        self.scale.unwrap_or(1)
    }

    /// What is shown, for the window title: `table 240x240 rgb565`, or
    /// `table ssd1306-128x64 (128x64 binary)` with a profile.
    pub fn describe(&self, scene: SceneName) -> String {
        let what = format!("{} {}", self.frame_size(), self.color_kind());
        match self.display {
            Some(profile) => format!("{scene} {profile} ({what})"),
            None => format!("{scene} {what}"),
        }
    }
}

/// The display profiles: common small panels, by controller and size.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Profile {
    /// Sitronix ST7789, 240x240 Rgb565 (1.3" and 1.54" IPS panels).
    #[value(name = "st7789-240x240")]
    St7789,
    /// Ilitek ILI9341, 320x240 Rgb565 (2.4" and 2.8" TFTs, landscape).
    #[value(name = "ili9341-320x240")]
    Ili9341,
    /// Sitronix ST7735, 160x128 Rgb565 (1.8" TFTs, landscape).
    #[value(name = "st7735-160x128")]
    St7735,
    /// Solomon SSD1306, 128x64 monochrome OLED (0.96"), dithered.
    #[value(name = "ssd1306-128x64")]
    Ssd1306,
}

impl Profile {
    /// The panel's size in pixels.
    pub fn size(self) -> FrameSize {
        let (width, height) = match self {
            Profile::St7789 => (240, 240),
            Profile::Ili9341 => (320, 240),
            Profile::St7735 => (160, 128),
            Profile::Ssd1306 => (128, 64),
        };
        FrameSize(Size::new(width, height))
    }

    /// The panel's colour type.
    pub fn color(self) -> ColorKind {
        match self {
            Profile::St7789 | Profile::Ili9341 | Profile::St7735 => ColorKind::Rgb565,
            Profile::Ssd1306 => ColorKind::Binary,
        }
    }

    /// The default window scale: about 500 to 640 screen pixels across.
    pub fn window_scale(self) -> u32 {
        match self {
            Profile::St7789 | Profile::Ili9341 => 2,
            Profile::St7735 => 3,
            Profile::Ssd1306 => 4,
        }
    }
}

impl fmt::Display for Profile {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let value = self.to_possible_value().expect("no profile is skipped");
        out.write_str(value.get_name())
    }
}

/// A scene of the gallery ([`fixray::scenes::Gallery`]), by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SceneName(pub Gallery);

/// Every gallery entry, for clap's list of values.
static SCENES: [SceneName; Gallery::ALL.len()] = {
    let mut names = [SceneName(Gallery::Table); Gallery::ALL.len()];
    let mut k = 0;
    while k < names.len() {
        names[k] = SceneName(Gallery::ALL[k]);
        k += 1;
    }
    names
};

impl SceneName {
    /// The next entry of the gallery, after the last the first.
    pub fn next(self) -> Self {
        let at = Gallery::ALL.iter().position(|&entry| entry == self.0);
        let next = at.map_or(0, |at| (at + 1) % Gallery::ALL.len());
        SceneName(Gallery::ALL[next])
    }
}

impl ValueEnum for SceneName {
    fn value_variants<'a>() -> &'a [Self] {
        &SCENES
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(PossibleValue::new(self.0.name()).help(self.0.about()))
    }
}

impl fmt::Display for SceneName {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        out.write_str(self.0.name())
    }
}

/// The colour type of the simulated display.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ColorKind {
    /// 16-bit colour, as on the usual SPI panels.
    Rgb565,
    /// 24-bit colour: the core's own output, unquantised.
    Rgb888,
    /// 8-bit grey.
    Gray8,
    /// 1-bit (on/off), as on SSD1306 OLEDs: the core dithers the luma
    /// with a 4x4 Bayer matrix (`ExactRenderer::draw_dithered`).
    Binary,
}

impl fmt::Display for ColorKind {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        out.write_str(match self {
            ColorKind::Rgb565 => "rgb565",
            ColorKind::Rgb888 => "rgb888",
            ColorKind::Gray8 => "gray8",
            ColorKind::Binary => "binary",
        })
    }
}

/// A `WIDTHxHEIGHT` size. Only its syntax is checked here; whether the
/// core can trace it is the core's call ([`fixray::ExactRenderer::new`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameSize(pub Size);

impl FromStr for FrameSize {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let syntax = || format!("expected WIDTHxHEIGHT in pixels, e.g. 240x240, not '{text}'");
        let (width, height) = text.split_once(['x', 'X']).ok_or_else(syntax)?;
        let side = |side: &str| side.parse::<u32>().map_err(|_| syntax());
        Ok(Self(Size::new(side(width)?, side(height)?)))
    }
}

impl fmt::Display for FrameSize {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(out, "{}x{}", self.0.width, self.0.height)
    }
}

fn parse_period_s(text: &str) -> Result<f32, String> {
    match text.parse::<f32>() {
        // Below a millisecond the orbit is a blur; the upper bound keeps
        // time_s / period_s meaningful in f32.
        Ok(period_s) if (0.001..=1.0e6).contains(&period_s) => Ok(period_s),
        Ok(_) => Err("must be between 0.001 and 1000000 seconds".into()),
        Err(_) => Err(format!("expected a number of seconds, not '{text}'")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn cli_is_well_formed() {
        Cli::command().debug_assert();
    }

    #[test]
    fn sizes_parse() {
        assert_eq!("240x240".parse(), Ok(FrameSize(Size::new(240, 240))));
        assert_eq!("320X200".parse(), Ok(FrameSize(Size::new(320, 200))));
        // Syntax only: the core refuses 0 later, naming the width.
        assert_eq!("0x10".parse(), Ok(FrameSize(Size::new(0, 10))));
        for bad in [
            "",
            "240",
            "240x",
            "x240",
            "-1x5",
            "2.5x3",
            "240x240x1",
            " 240x240",
        ] {
            assert!(bad.parse::<FrameSize>().is_err(), "{bad:?} parsed");
        }
    }

    #[test]
    fn periods_parse() {
        assert_eq!(parse_period_s("20"), Ok(20.0));
        for bad in ["0", "-1", "nan", "inf", "1e9", "fast"] {
            assert!(parse_period_s(bad).is_err(), "{bad:?} parsed");
        }
    }

    #[test]
    fn profiles_set_size_colour_and_window_scale() {
        let parse = |args: &[&str]| Cli::try_parse_from(args).unwrap();
        let cli = parse(&["fixray-sim", "--display", "ssd1306-128x64"]);
        assert_eq!(cli.frame_size(), FrameSize(Size::new(128, 64)));
        assert_eq!(cli.color_kind(), ColorKind::Binary);
        assert_eq!((cli.window_scale(), cli.out_scale()), (4, 1));
        assert_eq!(
            cli.describe(cli.scene),
            "table ssd1306-128x64 (128x64 binary)"
        );
        let cli = parse(&["fixray-sim", "--display", "ili9341-320x240", "--scale", "3"]);
        assert_eq!(cli.frame_size(), FrameSize(Size::new(320, 240)));
        assert_eq!(cli.color_kind(), ColorKind::Rgb565);
        assert_eq!((cli.window_scale(), cli.out_scale()), (3, 3));
        let cli = parse(&["fixray-sim"]);
        assert_eq!((cli.window_scale(), cli.out_scale()), (1, 1));
        assert_eq!(cli.describe(cli.scene), "table 240x240 rgb565");
        for &profile in Profile::value_variants() {
            let name = profile.to_string();
            let cli = parse(&["fixray-sim", "--display", &name]);
            assert_eq!(cli.display, Some(profile));
            // The name ends in the size.
            assert!(name.ends_with(&format!("-{}", profile.size())), "{name}");
        }
    }

    #[test]
    fn display_conflicts_with_size_and_colour() {
        for extra in [["--size", "240x240"], ["--color", "rgb565"]] {
            let args = [&["fixray-sim", "--display", "st7789-240x240"][..], &extra].concat();
            let err = Cli::try_parse_from(args).unwrap_err();
            assert_eq!(err.kind(), clap::error::ErrorKind::ArgumentConflict);
        }
    }

    #[test]
    fn headless_when_out_or_checksum() {
        let parse = |args: &[&str]| Cli::try_parse_from(args).map(|cli| cli.headless());
        assert!(!parse(&["fixray-sim"]).unwrap());
        assert!(parse(&["fixray-sim", "--checksum"]).unwrap());
        assert!(parse(&["fixray-sim", "--out", "f.png"]).unwrap());
    }
}
