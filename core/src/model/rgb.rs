//! Linear colours in `U1F31`: what a scene's albedos, sky and table are
//! made of.

use fixed::types::U1F31;

/// A colour or albedo with channels in [0, 1], each a [`U1F31`].
///
/// `U1F31` has `DELTA = 2⁻³¹` and spans [0, 2); validation keeps channels
/// ≤ 1. The 31 fractional bits matter: a decimal albedo such as 0.85 is
/// stored within 2⁻³², so its output `round(c·255)` differs from the exact
/// decimal's only when `c·255` is within 10⁻⁷ of a half.
///
/// ```
/// # use fixray::Rgb;
/// const RED: Rgb = Rgb::lit("0.85", "0.20", "0.15");
/// assert_eq!(RED.g, fixray::U1F31::lit("0.2"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgb {
    /// Red.
    pub r: U1F31,
    /// Green.
    pub g: U1F31,
    /// Blue.
    pub b: U1F31,
}

impl Rgb {
    /// A colour from its channels.
    pub const fn new(r: U1F31, g: U1F31, b: U1F31) -> Self {
        Self { r, g, b }
    }

    /// A colour from three decimal literals, evaluated at compile time.
    pub const fn lit(r: &str, g: &str, b: &str) -> Self {
        Self::new(U1F31::lit(r), U1F31::lit(g), U1F31::lit(b))
    }

    /// Whether every channel is ≤ 1.
    pub(crate) const fn is_unit(&self) -> bool {
        let one = U1F31::ONE.to_bits();
        self.r.to_bits() <= one && self.g.to_bits() <= one && self.b.to_bits() <= one
    }
}
