//! `fixray-sim`: the fixray scenes in a desktop window, or one frame
//! headless to a PNG and/or a checksum. See `fixray-sim --help`.
#![forbid(unsafe_code)]

mod cli;
mod failure;
mod frame;
mod headless;
mod window;

use std::process::ExitCode;

use clap::Parser;
use fixray::{orbit::STEPS_PER_TURN, Renderer, Scene};
use fixray_sim::Orbit;

use crate::{
    cli::{Cli, SceneName},
    failure::Failure,
};

fn main() -> ExitCode {
    // Usage errors exit 2 from here, --help and --version 0.
    let cli = Cli::parse();
    let result = match cli.scene {
        SceneName::Table => run(&fixray::scenes::table(), &cli),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("fixray-sim: {failure}");
            ExitCode::from(failure.code)
        }
    }
}

fn run<const N: usize>(scene: &Scene<N>, cli: &Cli) -> Result<(), Failure> {
    // Ask the core about the size before anything else, so that every mode
    // refuses it the same way (exit 2), before a window or a file exists.
    // (A --display profile's size always passes.)
    let size = cli.frame_size();
    Renderer::new(scene, size.0).map_err(|err| Failure::usage(format!("--size {size}: {err}")))?;
    if cli.headless() {
        let orbit = Orbit::new(*scene.camera());
        let scene = orbit
            .camera_at_step(cli.orbit_step, STEPS_PER_TURN)
            .and_then(|camera| scene.with_camera(camera))
            .map_err(|err| Failure::usage(format!("--orbit-step {}: {err}", cli.orbit_step)))?;
        headless::run(&scene, cli)
    } else {
        window::run(scene, cli)
    }
}
