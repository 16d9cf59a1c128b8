//! The camera orbit that the simulator window and the board firmwares
//! animate: the eye circles the target about the vertical axis, keeping its
//! height and horizontal radius. Behind the `orbit` feature.
//!
//! The angle maths is `f32` through [`micromath`], once per frame: it never
//! touches the fixed-point pixel path. The camera it yields is plain fixed
//! point and is validated like any other.

use crate::model::camera::Camera;
use crate::model::error::{Field, SceneError};
use crate::model::vec3::Vec3;
use fixed::types::I16F16;
use micromath::F32Ext;

/// The orbit steps of one turn that the board firmwares draw, a frame each
/// (4° a step), and that the simulator's `--orbit-step` and `--frames`
/// name: step `k` is [`Orbit::camera_at_step`]`(k, STEPS_PER_TURN)`.
pub const STEPS_PER_TURN: u32 = 90;

/// An orbit through a camera's eye around its target.
///
/// ```
/// let camera = *fixray::scenes::table().camera();
/// let orbit = fixray::orbit::Orbit::new(camera);
/// assert_eq!(orbit.camera_at(0.0)?, camera);
/// let quarter = orbit.camera_at(core::f32::consts::FRAC_PI_2)?;
/// // A quarter turn from (0, 2.2, −7) around (0, 0.6, 0): now at x ≈ 7.
/// assert!((quarter.eye.x.to_num::<f32>() - 7.0).abs() < 0.02);
/// assert_eq!(quarter.eye.y, camera.eye.y);
/// # Ok::<(), fixray::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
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

    /// The camera turned by `angle_rad` about the vertical through the
    /// target (counter-clockwise seen from above, so the eye moves toward
    /// +x first from the standard view).
    ///
    /// Angle 0 gives the start camera bit for bit: micromath's sin/cos are
    /// only good to 0.002, and the first frame should be the standard one.
    /// Errors if the eye leaves the range the core traces.
    pub fn camera_at(&self, angle_rad: f32) -> Result<Camera, SceneError> {
        if angle_rad == 0.0 {
            return Ok(self.start);
        }
        let (sin, cos) = F32Ext::sin_cos(angle_rad);
        let x = self.target_x + self.offset_x * cos - self.offset_z * sin;
        let z = self.target_z + self.offset_x * sin + self.offset_z * cos;
        let eye = Vec3::new(to_fixed(x)?, self.start.eye.y, to_fixed(z)?);
        let camera = Camera { eye, ..self.start };
        camera.validate()?;
        Ok(camera)
    }

    /// The camera after `step` of `steps` equal steps of one turn, for a
    /// device that moves the orbit a step per frame (at a frame or less a
    /// second, a time-based orbit would jump). Step 0 is the start camera.
    pub fn camera_at_step(&self, step: u32, steps: u32) -> Result<Camera, SceneError> {
        let steps = steps.max(1);
        self.camera_at((step % steps) as f32 * core::f32::consts::TAU / steps as f32)
    }

    /// The angle reached after `time_s` seconds at one turn per
    /// `period_s` seconds, wrapped into [0, 2π) so that `f32` keeps its
    /// precision however long the window runs.
    pub fn angle_at(time_s: f32, period_s: f32) -> f32 {
        let turns = F32Ext::fract(time_s / period_s);
        // fract keeps the sign: −0.25 turns is 0.75 turns.
        let turns = if turns < 0.0 { turns + 1.0 } else { turns };
        turns * core::f32::consts::TAU
    }
}

/// `x` in `I16F16`, or the error a coordinate out of range gets (a NaN or
/// an infinity is out of every range).
fn to_fixed(x: f32) -> Result<I16F16, SceneError> {
    I16F16::checked_from_num(x).ok_or(SceneError::OutOfRange {
        field: Field::CameraEye,
        limit: "|coordinate| ≤ 1024",
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::{FRAC_PI_2, PI, TAU};

    fn start() -> Camera {
        *crate::model::scenes::table().camera()
    }

    fn eye_f32(camera: &Camera) -> (f32, f32, f32) {
        (
            camera.eye.x.to_num(),
            camera.eye.y.to_num(),
            camera.eye.z.to_num(),
        )
    }

    #[test]
    fn angle_zero_is_the_start_camera() {
        assert_eq!(Orbit::new(start()).camera_at(0.0), Ok(start()));
    }

    #[test]
    fn keeps_radius_height_target_and_up() {
        let orbit = Orbit::new(start());
        for step in 1..64 {
            let camera = orbit.camera_at(step as f32 * TAU / 64.0).unwrap();
            let (x, y, z) = eye_f32(&camera);
            // micromath's sin/cos are within 0.002: radius 7 within 0.03.
            let radius = (x * x + z * z).sqrt();
            assert!(
                (radius - 7.0).abs() < 0.03,
                "radius {radius} at step {step}"
            );
            assert_eq!(camera.eye.y, start().eye.y);
            assert!((y - 2.2).abs() < 1e-4);
            assert_eq!(camera.target, start().target);
            assert_eq!(camera.up, start().up);
            assert_eq!(camera.fov_deg, start().fov_deg);
        }
    }

    #[test]
    fn quarter_and_half_turns() {
        let orbit = Orbit::new(start());
        let (x, _, z) = eye_f32(&orbit.camera_at(FRAC_PI_2).unwrap());
        assert!((x - 7.0).abs() < 0.02 && z.abs() < 0.02, "({x}, {z})");
        let (x, _, z) = eye_f32(&orbit.camera_at(PI).unwrap());
        assert!(x.abs() < 0.02 && (z - 7.0).abs() < 0.02, "({x}, {z})");
    }

    #[test]
    fn angle_wraps_into_one_turn() {
        assert_eq!(Orbit::angle_at(0.0, 20.0), 0.0);
        assert!((Orbit::angle_at(5.0, 20.0) - FRAC_PI_2).abs() < 1e-5);
        assert!((Orbit::angle_at(25.0, 20.0) - FRAC_PI_2).abs() < 1e-4);
        assert!((Orbit::angle_at(-5.0, 20.0) - 3.0 * FRAC_PI_2).abs() < 1e-5);
        let late = Orbit::angle_at(1.0e6 + 5.0, 20.0);
        assert!((0.0..TAU).contains(&late));
    }

    #[test]
    fn steps_go_round_once() {
        let orbit = Orbit::new(start());
        assert_eq!(orbit.camera_at_step(0, 90), Ok(start()));
        assert_eq!(orbit.camera_at_step(90, 90), Ok(start()));
        assert_eq!(orbit.camera_at_step(45, 90), orbit.camera_at(PI));
        assert_eq!(orbit.camera_at_step(3, 0), Ok(start()));
    }

    #[test]
    fn a_non_finite_angle_is_an_error_not_a_panic() {
        let orbit = Orbit::new(start());
        assert!(orbit.camera_at(f32::NAN).is_err());
        assert!(orbit.camera_at(f32::INFINITY).is_err());
    }
}
