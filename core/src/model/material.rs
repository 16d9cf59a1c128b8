//! What a surface adds to the diffuse shading: a specular highlight and a
//! one-bounce mirror. Shading with them needs the crate's `materials`
//! feature; without it, a scene that asks for them is refused (so a build
//! that never draws one carries none of their code).

use fixed::types::U1F31;

/// A surface's specular and mirror terms, on top of its albedo.
///
/// The pixel's colour, per channel, clamped to [0, 1] before it is rounded
/// to 255 levels (the README's scene spec):
///
/// `(1 − k_r)·albedo·k + h + k_r·bounce`, with
/// `k = k_a + (1 − k_a)·max(0, n·L)·s` (the diffuse shading) and the
/// highlight `h = k_s·s·max(0, R·V)^p`,
///
/// where `R = 2(n·L)·n − L` is the light reflected about the normal and
/// `V = −D/|D|` points back along the ray; `h` is zero where `n·L ≤ 0`.
/// `bounce` is `min(1, albedo·k + h)` of what the reflected ray
/// `D − 2(D·n)·n` meets first (the table or another sphere, with its own
/// highlight seen along that ray, and its hard shadow), or the sky in its
/// direction, `horizon + (zenith − horizon)·max(0, ŷ)`. One bounce: what
/// the reflection meets shows no reflection of its own.
///
/// ```
/// # use fixray::{Material, U1F31};
/// const CHROME: Material = Material::new(U1F31::lit("0.6"), 40, U1F31::lit("0.8"));
/// assert!(!CHROME.is_plain());
/// assert!(Material::PLAIN.is_plain());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Material {
    /// The highlight's strength `k_s`, in [0, 1] (0: none).
    pub specular: U1F31,
    /// The highlight's integer exponent `p`, in 1..=255 (unused where
    /// `specular` is 0).
    pub shininess: u8,
    /// The mirror's reflectance `k_r`, in [0, 1] (0: none).
    pub mirror: U1F31,
}

impl Material {
    /// Diffuse alone: no highlight, no mirror (every surface's default).
    pub const PLAIN: Self = Self::new(U1F31::ZERO, 1, U1F31::ZERO);

    /// A material from its highlight's strength and exponent and its
    /// reflectance.
    pub const fn new(specular: U1F31, shininess: u8, mirror: U1F31) -> Self {
        Self {
            specular,
            shininess,
            mirror,
        }
    }

    /// Whether it adds nothing to the diffuse shading.
    pub const fn is_plain(&self) -> bool {
        self.specular.to_bits() == 0 && self.mirror.to_bits() == 0
    }

    /// Whether it is one that fixray traces: both terms ≤ 1, the exponent
    /// ≥ 1, and (without the `materials` feature) plain. `Err` names the
    /// part out of range.
    pub(crate) const fn check(&self) -> Result<(), Part> {
        let one = U1F31::ONE.to_bits();
        if self.specular.to_bits() > one {
            return Err(Part::Specular("specular ≤ 1"));
        }
        if self.shininess == 0 {
            return Err(Part::Shininess("shininess ≥ 1"));
        }
        if self.mirror.to_bits() > one {
            return Err(Part::Mirror("mirror ≤ 1"));
        }
        if !cfg!(feature = "materials") {
            if self.specular.to_bits() != 0 {
                return Err(Part::Specular("0 (build fixray with feature `materials`)"));
            }
            if self.mirror.to_bits() != 0 {
                return Err(Part::Mirror("0 (build fixray with feature `materials`)"));
            }
        }
        Ok(())
    }
}

impl Default for Material {
    fn default() -> Self {
        Self::PLAIN
    }
}

/// The part of a [`Material`] out of range, with the limit it broke.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Part {
    Specular(&'static str),
    Shininess(&'static str),
    Mirror(&'static str),
}
