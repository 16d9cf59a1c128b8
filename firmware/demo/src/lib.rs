//! What the board firmwares share: the standard scene seen from a step of
//! the camera orbit, and the fps label. `no_std`, no allocation.
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod label;

use embedded_graphics::prelude::Size;
use fixray::orbit::Orbit;
use fixray::{Renderer, Scene};

/// The renderer for `step` of `steps` of the orbit of `scene`'s camera, or
/// `None` if that camera or the frame size is out of range (a firmware then
/// skips the frame: no panic).
pub fn renderer_at_step<const N: usize>(
    scene: &Scene<N>,
    orbit: &Orbit,
    step: u32,
    steps: u32,
    size: Size,
) -> Option<Renderer<N>> {
    let camera = orbit.camera_at_step(step, steps).ok()?;
    let scene = scene.with_camera(camera).ok()?;
    Renderer::new(&scene, size).ok()
}
