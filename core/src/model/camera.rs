//! The pinhole camera, and its per-frame basis.

use crate::arith::real::Real;
use crate::arith::trig::tan_half_fov;
use crate::model::error::{Field, SceneError};
use crate::model::vec3::{Vec3, Wide3, V3};
use crate::{COORD_MAX, FOV_DEG_MAX, FOV_DEG_MIN};
use fixed::types::{I16F16, I32F32};

/// A pinhole camera: eye, target, world up and vertical field of view.
///
/// ```
/// # use fixray::{Camera, Vec3, I16F16};
/// const CAMERA: Camera = Camera::new(
///     Vec3::lit("0", "2.2", "-7"),
///     Vec3::lit("0", "0.6", "0"),
///     Vec3::lit("0", "1", "0"),
///     I16F16::lit("40"),
/// );
/// assert!(CAMERA.validate().is_ok());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Camera {
    /// Where the rays start.
    pub eye: Vec3,
    /// The point at the centre of the picture.
    pub target: Vec3,
    /// World up; need not be unit length or orthogonal to the view.
    pub up: Vec3,
    /// The vertical field of view, in degrees, in [1, 150].
    pub fov_deg: I16F16,
}

impl Camera {
    /// A camera from its parts (checked by [`Camera::validate`], which
    /// [`Scene::new`](crate::Scene::new) calls).
    pub const fn new(eye: Vec3, target: Vec3, up: Vec3, fov_deg: I16F16) -> Self {
        Self {
            eye,
            target,
            up,
            fov_deg,
        }
    }

    /// Checks that the camera lies in the traced range and is not
    /// degenerate.
    ///
    /// - every coordinate of `eye`, `target` and `up` within ±[`COORD_MAX`];
    /// - `fov_deg` in [[`FOV_DEG_MIN`], [`FOV_DEG_MAX`]];
    /// - `target ≠ eye`, `up ≠ 0`;
    /// - `up` at least 1/256 rad (sin) away from the view direction, so that
    ///   `normalize(up × f)` keeps its precision.
    pub const fn validate(&self) -> Result<(), SceneError> {
        if let Err(e) = check_point(&self.eye, Field::CameraEye) {
            return Err(e);
        }
        if let Err(e) = check_point(&self.target, Field::CameraTarget) {
            return Err(e);
        }
        if let Err(e) = check_point(&self.up, Field::CameraUp) {
            return Err(e);
        }
        let fov = self.fov_deg.to_bits();
        if fov < FOV_DEG_MIN.to_bits() || fov > FOV_DEG_MAX.to_bits() {
            return Err(SceneError::OutOfRange {
                field: Field::CameraFovDeg,
                limit: "1 ≤ fov_deg ≤ 150",
            });
        }
        let [ex, ey, ez] = self.eye.bits();
        let [tx, ty, tz] = self.target.bits();
        // Raw Q16; each |component| ≤ 2¹⁷·2¹⁶, so squares and cross
        // products below fit i128 with room.
        let view = [(tx - ex) as i128, (ty - ey) as i128, (tz - ez) as i128];
        let up = {
            let [x, y, z] = self.up.bits();
            [x as i128, y as i128, z as i128]
        };
        let view_sq = view[0] * view[0] + view[1] * view[1] + view[2] * view[2];
        if view_sq == 0 {
            return Err(SceneError::Degenerate {
                field: Field::CameraTarget,
                why: "target equals eye",
            });
        }
        let up_sq = up[0] * up[0] + up[1] * up[1] + up[2] * up[2];
        if up_sq == 0 {
            return Err(SceneError::Degenerate {
                field: Field::CameraUp,
                why: "up is zero",
            });
        }
        let cx = up[1] * view[2] - up[2] * view[1];
        let cy = up[2] * view[0] - up[0] * view[2];
        let cz = up[0] * view[1] - up[1] * view[0];
        let cross_sq = cx * cx + cy * cy + cz * cz;
        // |up × view|² ≥ |up|²·|view|²·2⁻¹⁶  ⇔  sin(angle) ≥ 2⁻⁸.
        // In raw units |up|² < 2⁵⁴ and |view|² < 2⁵⁶, so both sides < 2¹²⁶.
        if cross_sq << 16 < up_sq * view_sq {
            return Err(SceneError::Degenerate {
                field: Field::CameraUp,
                why: "up is parallel to the view direction",
            });
        }
        Ok(())
    }
}

/// Checks every coordinate of a point against ±[`COORD_MAX`].
pub(crate) const fn check_point(p: &Vec3, field: Field) -> Result<(), SceneError> {
    let max = COORD_MAX.to_bits() as i64;
    let [x, y, z] = p.bits();
    if x < -max || x > max || y < -max || y > max || z < -max || z > max {
        return Err(SceneError::OutOfRange {
            field,
            limit: "|coordinate| ≤ 1024",
        });
    }
    Ok(())
}

/// The camera prepared for one frame size: the spec's
/// `D = f + ((i+½)/W·2 − 1)·h·a·r + (1 − (j+½)/H·2)·h·u`, rewritten as
/// `D = f + (2i+1−W)·step_col + (H−2j−1)·step_row` with
/// `step_col = h·r/H` and `step_row = h·u/H` (because `a/W = 1/H`).
///
/// Computed in `I32F32`, then converted once to the tracer's format `T`.
/// The integer multipliers are exact in fixed point, so `D` has no stepping
/// drift: its error is that of the three basis terms, each within a few
/// `DELTA` (2⁻³²) per component, times at most `W` or `H`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Basis<T> {
    pub eye: V3<T>,
    pub forward: V3<T>,
    pub step_col: V3<T>,
    pub step_row: V3<T>,
    pub width: i32,
    pub height: i32,
}

impl Basis<I32F32> {
    /// The basis of a validated camera for a `width × height` picture
    /// (each at most [`MAX_SIDE`](crate::MAX_SIDE)).
    pub fn new(camera: &Camera, width: u32, height: u32) -> Option<Self> {
        let eye = Wide3::from_scene(camera.eye);
        let forward = Wide3::from_scene(camera.target).sub(eye).normalized()?;
        // `up` is normalised first: a short `up` (down to one Q16 DELTA) would
        // otherwise make `up × f` a few hundred Q32 DELTA long, and its
        // direction only that precise (a bug found by hard case
        // `shortest_up_vector_keeps_the_camera_basis_precise`).
        let up_unit = Wide3::from_scene(camera.up).normalized()?;
        let right = up_unit.cross(forward).normalized()?;
        let up = forward.cross(right);
        let h: I32F32 = tan_half_fov(camera.fov_deg);
        Some(Self {
            eye,
            forward,
            step_col: right.scale(h).div_int(height as i64),
            step_row: up.scale(h).div_int(height as i64),
            width: width as i32,
            height: height as i32,
        })
    }
}

impl<T: Real> Basis<T> {
    /// The same basis in format `T`.
    pub fn from_wide(wide: &Basis<I32F32>) -> Self {
        Self {
            eye: V3::from_wide(wide.eye),
            forward: V3::from_wide(wide.forward),
            step_col: V3::from_wide(wide.step_col),
            step_row: V3::from_wide(wide.step_row),
            width: wide.width,
            height: wide.height,
        }
    }

    /// `f + (H−2j−1)·step_row`: the part of `D` shared by a row.
    pub fn row_base(&self, row: i32) -> V3<T> {
        self.forward
            .add(self.step_row.scale_int(self.height - 2 * row - 1))
    }

    /// The primary ray direction `D` of pixel `(col, row)`.
    pub fn direction(&self, row_base: V3<T>, col: i32) -> V3<T> {
        row_base.add(self.step_col.scale_int(2 * col + 1 - self.width))
    }
}
