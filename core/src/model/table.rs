//! The checkered table: a bounded horizontal plane.

use crate::model::material::Material;
use crate::model::rgb::Rgb;
use crate::model::vec3::Vec3;
use fixed::types::I16F16;

/// A checkered table: the plane `y = height` with normal `(0, 1, 0)`,
/// drawn where `|x| ≤ half_extent` and `|z| ≤ half_extent`, in unit squares
/// coloured `even` where `floor(x) + floor(z)` is even and `odd` elsewhere.
///
/// ```
/// # use fixray::{Rgb, Table, I16F16};
/// const TABLE: Table = Table::new(
///     I16F16::ZERO,
///     I16F16::lit("10"),
///     Rgb::lit("0.9", "0.9", "0.9"),
///     Rgb::lit("0.2", "0.2", "0.2"),
/// );
/// assert_eq!(TABLE.half_extent, 10);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Table {
    /// The plane's height `y`.
    pub height: I16F16,
    /// Half the side of the square table, centred on `x = z = 0`.
    pub half_extent: I16F16,
    /// The albedo of squares where `floor(x) + floor(z)` is even.
    pub even: Rgb,
    /// The albedo of the other squares.
    pub odd: Rgb,
    /// Its highlight and mirror ([`Material::PLAIN`]: none).
    pub material: Material,
}

impl Table {
    /// A plain table from its height, half side and two albedos.
    pub const fn new(height: I16F16, half_extent: I16F16, even: Rgb, odd: Rgb) -> Self {
        Self {
            height,
            half_extent,
            even,
            odd,
            material: Material::PLAIN,
        }
    }

    /// The same table with `material`.
    pub const fn with_material(self, material: Material) -> Self {
        Self { material, ..self }
    }

    /// The table's normal, `(0, 1, 0)`.
    pub const NORMAL: Vec3 = Vec3::new(I16F16::ZERO, I16F16::ONE, I16F16::ZERO);
}
