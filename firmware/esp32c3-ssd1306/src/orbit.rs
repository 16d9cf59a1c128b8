//! The camera orbit: the eye circles the target about the vertical axis,
//! keeping its height and horizontal radius (the simulator's
//! `sim/src/orbit.rs`, without `std`).
//!
//! The angle maths is `f32` through [`micromath`]; the camera it yields is
//! plain fixed point (`I16F16` by `checked_from_num`) and is validated
//! like any other, so a bad angle gives `None`, never a panic.

use fixray::{Camera, Vec3, I16F16};
use micromath::F32Ext;

/// An orbit through a camera's eye around its target.
pub struct Orbit {
    start: Camera,
    /// `eye − target` in the horizontal plane, at angle 0.
    offset_x: f32,
    offset_z: f32,
    target_x: f32,
    target_z: f32,
}

impl Orbit {
    /// The orbit that passes through `start.eye` at angle 0.
    pub fn new(start: Camera) -> Self {
        let (eye, target) = (start.eye, start.target);
        Self {
            start,
            offset_x: (eye.x - target.x).to_num(),
            offset_z: (eye.z - target.z).to_num(),
            target_x: target.x.to_num(),
            target_z: target.z.to_num(),
        }
    }

    /// The camera after `step` of `steps` equal steps of one turn
    /// (counter-clockwise seen from above). Step 0 is the start camera bit
    /// for bit. `None` if the eye leaves the range the core traces.
    pub fn camera_at(&self, step: u32, steps: u32) -> Option<Camera> {
        let step = step % steps.max(1);
        if step == 0 {
            return Some(self.start);
        }
        let angle = step as f32 * core::f32::consts::TAU / steps as f32;
        let (sin, cos) = F32Ext::sin_cos(angle);
        let x = self.target_x + self.offset_x * cos - self.offset_z * sin;
        let z = self.target_z + self.offset_x * sin + self.offset_z * cos;
        let eye = Vec3::new(
            I16F16::checked_from_num(x)?,
            self.start.eye.y,
            I16F16::checked_from_num(z)?,
        );
        let camera = Camera { eye, ..self.start };
        camera.validate().ok()?;
        Some(camera)
    }
}
