//! The directional light, the ambient term and the sky.

use crate::model::rgb::Rgb;
use crate::model::vec3::Vec3;
use fixed::types::U1F31;

/// One directional light plus an ambient term.
///
/// A surface point with unit normal `n` is lit by
/// `albedo × (ambient + (1 − ambient)·max(0, n·L)·s)`, where `L` is
/// `toward` normalised and `s` is 0 in shadow, 1 otherwise.
///
/// ```
/// # use fixray::{Light, Vec3, U1F31};
/// const SUN: Light = Light::new(Vec3::lit("-1", "2", "-1.5"), U1F31::lit("0.15"));
/// assert!(SUN.ambient < 0.151 && SUN.ambient > 0.149);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Light {
    /// The direction toward the light; any non-zero length (it is
    /// normalised once per frame).
    pub toward: Vec3,
    /// The ambient share `k_a`, in [0, 1].
    pub ambient: U1F31,
}

impl Light {
    /// A light from its direction and ambient share.
    pub const fn new(toward: Vec3, ambient: U1F31) -> Self {
        Self { toward, ambient }
    }
}

/// The background: a vertical gradient from `zenith` at the top row to
/// `horizon` at the bottom row, `zenith + (horizon − zenith)·j/(H−1)`.
///
/// ```
/// # use fixray::{Rgb, Sky};
/// const SKY: Sky = Sky::new(Rgb::lit("0.30", "0.50", "0.90"), Rgb::lit("0.85", "0.90", "1.00"));
/// assert_eq!(SKY.horizon.b, 1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sky {
    /// The colour of the top row.
    pub zenith: Rgb,
    /// The colour of the bottom row.
    pub horizon: Rgb,
}

impl Sky {
    /// A sky from its two colours.
    pub const fn new(zenith: Rgb, horizon: Rgb) -> Self {
        Self { zenith, horizon }
    }
}
