//! The command line.

use std::{fmt, path::PathBuf, str::FromStr};

use clap::{Parser, ValueEnum};
use embedded_graphics::prelude::Size;

/// Desktop simulator for fixray, the fixed-point raytracer.
///
/// Without --out or --checksum it opens a window that shows the scene with
/// the camera orbiting the target. Keys: Space pauses or resumes, S or Right
/// steps one frame while paused, Q or Escape quits.
///
/// With --out and/or --checksum it renders one frame headless (no window,
/// no display needed) and exits.
#[derive(Debug, Parser)]
#[command(
    name = "fixray-sim",
    version,
    about,
    long_about,
    after_help = "Exit status: 0 done; 1 no display, or --out cannot be written; \
                  2 a bad flag or value, or a --size the core refuses."
)]
pub struct Cli {
    /// The scene to render.
    #[arg(long, value_enum, default_value_t = SceneName::Table)]
    pub scene: SceneName,

    /// Frame size in pixels, as WIDTHxHEIGHT. The core accepts sides of
    /// 1 to 4096 with neither more than 16 times the other.
    #[arg(long, value_name = "WxH", default_value = "240x240")]
    pub size: FrameSize,

    /// The colour type of the simulated display, for the window and for
    /// --out. The core yields Rgb888; embedded-graphics converts it (gray8
    /// is its luma).
    #[arg(long, value_enum, default_value_t = ColorKind::Rgb565)]
    pub color: ColorKind,

    /// Render one frame headless and save it as a PNG here (scale 1: one
    /// file pixel per display pixel), then exit.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,

    /// Render one frame headless and print `checksum=XXXXXXXX`: the CRC-32
    /// (zlib) of its pixels' raw Rgb565 values as big-endian bytes, row by
    /// row. It is always taken of an Rgb565 frame, whatever --color says,
    /// so it names the picture a real Rgb565 panel would show.
    #[arg(long)]
    pub checksum: bool,

    /// Window only: seconds per full turn of the camera orbit.
    #[arg(long, value_name = "SECONDS", default_value_t = 20.0, value_parser = parse_period_s)]
    pub period_s: f32,

    /// Window only: screen pixels per display pixel.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=8))]
    pub scale: u32,
}

impl Cli {
    /// Whether to render one frame without a window.
    pub fn headless(&self) -> bool {
        self.out.is_some() || self.checksum
    }
}

/// The standard scenes, by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SceneName {
    /// Three spheres on a checkered table (`fixray::scenes::table`).
    Table,
}

impl fmt::Display for SceneName {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneName::Table => out.write_str("table"),
        }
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
}

impl fmt::Display for ColorKind {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        out.write_str(match self {
            ColorKind::Rgb565 => "rgb565",
            ColorKind::Rgb888 => "rgb888",
            ColorKind::Gray8 => "gray8",
        })
    }
}

/// A `WIDTHxHEIGHT` size. Only its syntax is checked here; whether the
/// core can trace it is the core's call ([`fixray::Renderer::new`]).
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
    fn headless_when_out_or_checksum() {
        let parse = |args: &[&str]| Cli::try_parse_from(args).map(|cli| cli.headless());
        assert!(!parse(&["fixray-sim"]).unwrap());
        assert!(parse(&["fixray-sim", "--checksum"]).unwrap());
        assert!(parse(&["fixray-sim", "--out", "f.png"]).unwrap());
    }
}
