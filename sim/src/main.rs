//! `fixray-sim`: the fixray scenes in a desktop window, or one frame
//! headless to a PNG and/or a checksum. See `fixray-sim --help`.
#![forbid(unsafe_code)]

mod cli;
mod failure;
mod frame;
mod headless;
mod window;

use std::{
    io::{self, Write},
    process::ExitCode,
};

use clap::Parser;
use fixray::{
    orbit::STEPS_PER_TURN,
    scenes::{Gallery, Visit},
    Renderer, Scene,
};
use fixray_sim::Orbit;

use crate::{cli::Cli, failure::Failure};

fn main() -> ExitCode {
    // Usage errors exit 2 from here, --help and --version 0.
    let cli = Cli::parse();
    let result = if cli.list_scenes {
        list_scenes()
    } else {
        cli.scene.0.visit(Check(&cli)).and_then(|()| {
            if cli.headless() {
                cli.scene.0.visit(Headless(&cli))
            } else {
                window::run(&cli)
            }
        })
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("fixray-sim: {failure}");
            ExitCode::from(failure.code)
        }
    }
}

/// `--list-scenes`: a name and a line each.
fn list_scenes() -> Result<(), Failure> {
    let mut out = io::stdout().lock();
    for entry in Gallery::ALL {
        writeln!(out, "{:<12} {}", entry.name(), entry.about())
            .map_err(|err| Failure::runtime(format!("cannot print the scenes: {err}")))?;
    }
    Ok(())
}

/// Asks the core about the size before anything else, so that every mode
/// refuses it the same way (exit 2), before a window or a file exists. (A
/// --display profile's size always passes.)
struct Check<'a>(&'a Cli);

impl Visit for Check<'_> {
    type Output = Result<(), Failure>;

    fn scene<const N: usize>(self, scene: &Scene<N>) -> Self::Output {
        let size = self.0.frame_size();
        Renderer::new(scene, size.0)
            .map(|_| ())
            .map_err(|err| Failure::usage(format!("--size {size}: {err}")))
    }
}

/// One frame of the scene at `--orbit-step`, to a file and/or a checksum.
struct Headless<'a>(&'a Cli);

impl Visit for Headless<'_> {
    type Output = Result<(), Failure>;

    fn scene<const N: usize>(self, scene: &Scene<N>) -> Self::Output {
        let cli = self.0;
        let orbit = Orbit::new(*scene.camera());
        let scene = orbit
            .camera_at_step(cli.orbit_step, STEPS_PER_TURN)
            .and_then(|camera| scene.with_camera(camera))
            .map_err(|err| Failure::usage(format!("--orbit-step {}: {err}", cli.orbit_step)))?;
        headless::run(&scene, cli)
    }
}
