//! Why a scene or a frame size was refused.

use core::fmt;

/// A part of a scene (or frame), named in a [`SceneError`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    /// `camera.eye`.
    CameraEye,
    /// `camera.target`.
    CameraTarget,
    /// `camera.up`.
    CameraUp,
    /// `camera.fov_deg`.
    CameraFovDeg,
    /// `table.height`.
    TableHeight,
    /// `table.half_extent`.
    TableHalfExtent,
    /// `table.even` or `table.odd`.
    TableAlbedo,
    /// `table.material.specular`.
    TableSpecular,
    /// `table.material.shininess`.
    TableShininess,
    /// `table.material.mirror`.
    TableMirror,
    /// `spheres[i].centre`.
    SphereCentre(usize),
    /// `spheres[i].radius`.
    SphereRadius(usize),
    /// `spheres[i].albedo`.
    SphereAlbedo(usize),
    /// `spheres[i].material.specular`.
    SphereSpecular(usize),
    /// `spheres[i].material.shininess`.
    SphereShininess(usize),
    /// `spheres[i].material.mirror`.
    SphereMirror(usize),
    /// `light.toward`.
    LightToward,
    /// `light.ambient`.
    LightAmbient,
    /// `sky.zenith` or `sky.horizon`.
    Sky,
    /// The frame's width.
    Width,
    /// The frame's height.
    Height,
}

impl fmt::Display for Field {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Field::CameraEye => out.write_str("camera.eye"),
            Field::CameraTarget => out.write_str("camera.target"),
            Field::CameraUp => out.write_str("camera.up"),
            Field::CameraFovDeg => out.write_str("camera.fov_deg"),
            Field::TableHeight => out.write_str("table.height"),
            Field::TableHalfExtent => out.write_str("table.half_extent"),
            Field::TableAlbedo => out.write_str("table albedo"),
            Field::TableSpecular => out.write_str("table.material.specular"),
            Field::TableShininess => out.write_str("table.material.shininess"),
            Field::TableMirror => out.write_str("table.material.mirror"),
            Field::SphereCentre(i) => write!(out, "spheres[{i}].centre"),
            Field::SphereRadius(i) => write!(out, "spheres[{i}].radius"),
            Field::SphereAlbedo(i) => write!(out, "spheres[{i}].albedo"),
            Field::SphereSpecular(i) => write!(out, "spheres[{i}].material.specular"),
            Field::SphereShininess(i) => write!(out, "spheres[{i}].material.shininess"),
            Field::SphereMirror(i) => write!(out, "spheres[{i}].material.mirror"),
            Field::LightToward => out.write_str("light.toward"),
            Field::LightAmbient => out.write_str("light.ambient"),
            Field::Sky => out.write_str("sky"),
            Field::Width => out.write_str("width"),
            Field::Height => out.write_str("height"),
        }
    }
}

/// A scene or frame that fixray refuses to trace, naming the field.
///
/// ```
/// # use fixray::{scenes, Camera, Field, SceneError, Vec3, I16F16};
/// let scene = scenes::table();
/// let mut camera = *scene.camera();
/// camera.eye = Vec3::lit("2000", "1", "1");
/// let err = scene.with_camera(camera).unwrap_err();
/// assert_eq!(err.field(), Field::CameraEye);
/// assert_eq!(format!("{err}"), "camera.eye out of range: must be |coordinate| ≤ 1024");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SceneError {
    /// A value lies outside the range the format traces correctly.
    OutOfRange {
        /// The offending field.
        field: Field,
        /// The limit it broke, as a person would write it.
        limit: &'static str,
    },
    /// A direction is zero, or two that must differ are parallel.
    Degenerate {
        /// The offending field.
        field: Field,
        /// What is wrong with it.
        why: &'static str,
    },
}

impl SceneError {
    /// The field the error is about.
    pub const fn field(&self) -> Field {
        match self {
            SceneError::OutOfRange { field, .. } | SceneError::Degenerate { field, .. } => *field,
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneError::OutOfRange { field, limit } => {
                write!(out, "{field} out of range: must be {limit}")
            }
            SceneError::Degenerate { field, why } => write!(out, "{field} is degenerate: {why}"),
        }
    }
}

impl core::error::Error for SceneError {}
