//! Shading a scene colour to the display's formats: `Rgb888` (exactly
//! rounded, [`Scaled255`]), the scanline loop's quick shading
//! ([`QuickShade`]) and the `Rgb565` levels.

use crate::arith::wide::mul_u32_wide;
use crate::model::rgb::Rgb;
use embedded_graphics_core::pixelcolor::Rgb888;
use fixed::types::U1F31;

/// A colour with each channel premultiplied by 255, in Q24, made once per
/// frame so that a pixel's channel costs one 32×32-bit product.
///
/// Each `u32` is `floor(channel · 255 · 2²⁴)`: at most `255 · 2²⁴ < 2³²`,
/// and within 2⁻²⁴ of the exact value on the 0–255 scale.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Scaled255 {
    channels: [u32; 3],
}

/// `x·255`, exactly, as a shift and a subtraction: a `u64` product is a
/// library call on a M0.
fn times_255(x: u64) -> u128 {
    let x = x as u128;
    (x << 8) - x
}

impl Scaled255 {
    pub fn new(rgb: Rgb) -> Self {
        // Q31 · 255 fits u64; dropping 7 bits gives Q24.
        let scale = |c: U1F31| (times_255(c.to_bits() as u64) >> 7) as u32;
        Self {
            channels: [scale(rgb.r), scale(rgb.g), scale(rgb.b)],
        }
    }

    /// Each channel's albedo in Q32, from its Q24 value on the 0–255 scale
    /// (`⌊q24·2⁸/255⌋`): within `2⁻²⁴/255 + 2⁻³²` below the albedo.
    #[cfg(feature = "materials")]
    pub fn linear_q32(&self) -> [i64; 3] {
        // ⌊256·x/255⌋ = x + ⌊x/255⌋, and ⌊x/255⌋ = (x·0x8080_8081) >> 39
        // for every 32-bit x (the reciprocal's error stays under 1/255).
        self.channels
            .map(|q24| q24 as i64 + ((q24 as u64 * 0x8080_8081) >> 39) as i64)
    }

    /// `round(channel · 255 · k)` for each channel, with `k` in Q31 in
    /// [0, 1]: the spec's `round(clamp(c, 0, 1) · 255)` with `c = albedo·k`.
    ///
    /// The product is Q55 and below 2⁶³; adding one half and shifting
    /// rounds half up. The error before rounding is under 2⁻²³ of a step.
    pub fn shade(&self, k_q31: u32) -> Rgb888 {
        let round = |scaled: u32| {
            let q55 = mul_u32_wide(scaled, k_q31);
            (((q55 + (1 << 54)) >> 55) as u32).min(255) as u8
        };
        let [r, g, b] = self.channels;
        Rgb888::new(round(r), round(g), round(b))
    }
}

/// A sphere's shading for the scanline loop: `round(255·albedo·k)` per
/// channel with `k = k_a + (1 − k_a)·clamp(n·L, 0, 1)`, as
/// `255·albedo·k_a + 255·albedo·(1 − k_a)·n·L`: one 32-bit multiply and an
/// addition per channel (a Cortex-M0 has no 32×32→64 multiply).
///
/// The constant term is kept in Q23 (within 2⁻²³ of a unit), the slope in
/// Q8 (within 2⁻⁹ of a unit at `n·L = 1`), `n·L` in Q15 (within
/// 255·2⁻¹⁵ < 0.008 of a unit); the channel before rounding is so within
/// 0.01 of a unit, and rounds as the exact value does except within that
/// of a half.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct QuickShade {
    /// `255·albedo·k_a`, Q23, plus one half (2²²) for the rounding.
    base: [u32; 3],
    /// `255·albedo·(1 − k_a)`, Q8 (≤ 65,280).
    slope: [u32; 3],
}

impl QuickShade {
    /// From the albedo and `k_a` (both Q31).
    pub fn new(rgb: Rgb, ambient: U1F31) -> Self {
        let ambient = ambient.to_bits();
        let diffuse = (1 << 31) - ambient;
        // Q31 · Q31 · 255 = Q62 of the 0–255 scale: the Q62 product exact
        // in a u64 (a `u128` product is library calls on a M0).
        let scaled = |c: U1F31, k: u32| times_255(mul_u32_wide(c.to_bits(), k));
        let base = |c: U1F31| ((scaled(c, ambient) >> 39) as u32) + (1 << 22);
        let slope = |c: U1F31| ((scaled(c, diffuse) + (1 << 53)) >> 54) as u32;
        Self {
            base: [base(rgb.r), base(rgb.g), base(rgb.b)],
            slope: [slope(rgb.r), slope(rgb.g), slope(rgb.b)],
        }
    }

    /// The lit colour for `n·L` in Q30.
    pub fn rgb(&self, n_dot_l_q30: i32) -> Rgb888 {
        let [r, g, b] = self.channels(n_dot_l_q30);
        Rgb888::new(r as u8, g as u8, b as u8)
    }

    /// The bits of `Rgb565::from(self.rgb(n_dot_l_q30))`: what a sphere's
    /// [`Ramp565`](crate::scan::ramp::Ramp565) is tested against.
    #[cfg(test)]
    pub fn rgb565(&self, n_dot_l_q30: i32) -> u16 {
        let channels = self.channels(n_dot_l_q30).into_iter().zip(LAYOUT_565);
        let level = |(value, (max, shift))| (scale_channel(value, max) << shift) as u16;
        channels.map(level).fold(0, |bits, channel| bits | channel)
    }

    /// Channel `channel`'s `(base, slope)`: its 8-bit value at `n·L` (Q15)
    /// is `(base + slope·n·L) >> 23`.
    pub fn terms(&self, channel: usize) -> (u32, u32) {
        match (self.base.get(channel), self.slope.get(channel)) {
            (Some(&base), Some(&slope)) => (base, slope),
            _ => (0, 0),
        }
    }

    /// The three channels of the lit colour, each in 0..=255.
    #[inline(always)]
    fn channels(&self, n_dot_l_q30: i32) -> [u32; 3] {
        let n_dot_l = n_dot_l_q30.clamp(0, 1 << 30) as u32 >> 15; // Q15

        // Q8 · Q15 = Q23 < 2³¹; the sum stays under 255.5·2²³ < 2³¹.
        let channel = |c: usize| (self.base[c] + self.slope[c] * n_dot_l) >> 23;
        [channel(0), channel(1), channel(2)]
    }
}

/// Each channel's largest `Rgb565` level and its place in the 16-bit word
/// (red `<< 11`, green `<< 5`, blue): the level of an 8-bit value `v` is
/// [`scale_channel`]`(v, max)`.
pub(crate) const LAYOUT_565: [(u32, u32); 3] = [(31, 11), (63, 5), (31, 0)];

/// For each channel, the first 8-bit value of each `Rgb565` level (256
/// past the largest).
pub(crate) static LEVEL_STARTS_565: [[u16; 64]; 3] = [
    level_starts(LAYOUT_565[0].0),
    level_starts(LAYOUT_565[1].0),
    level_starts(LAYOUT_565[2].0),
];

const fn level_starts(max: u32) -> [u16; 64] {
    let mut starts = [256; 64];
    let mut value = 0;
    while value < 256 {
        let level = scale_channel(value, max);
        if value == 0 || level != scale_channel(value - 1, max) {
            starts[level as usize] = value as u16;
        }
        value += 1;
    }
    starts
}

/// `convert_channel` of embedded-graphics for an 8-bit `value` to `max`
/// (31 or 63): `(v·⌊max·2²⁴/255⌋ + 2²³) >> 24`, checked against
/// `Rgb565::from` for every value in this file's tests.
pub(crate) const fn scale_channel(value: u32, max: u32) -> u32 {
    (value * ((max << 24) / 255) + (1 << 23)) >> 24
}

#[cfg(test)]
mod tests {
    #[cfg(feature = "materials")]
    use super::Scaled255;
    use super::{scale_channel, QuickShade, Rgb, LAYOUT_565, LEVEL_STARTS_565};
    use embedded_graphics_core::pixelcolor::{Rgb565, Rgb888};
    use embedded_graphics_core::prelude::*;
    use fixed::types::U1F31;

    /// The products from 32-bit pieces give `u128` arithmetic's bits.
    #[test]
    fn quick_shade_is_the_wide_formula() {
        let levels = [0, 1, 2, 0x4000_0000, 0x7FFF_FFFE, 0x7FFF_FFFF, 0x8000_0000];
        let mut random = crate::xorshift::xorshift64(0xFEED_FACE_CAFE_BEEF);
        let edges = levels
            .iter()
            .flat_map(|&c| levels.iter().map(move |&k| (c, k)));
        let drawn = (0..10_000).map(|_| {
            let word = random();
            ((word as u32) >> 1, ((word >> 32) as u32) % 0x8000_0001)
        });
        let cases = edges.chain(drawn);
        for (c, ambient) in cases {
            let (c, k) = (U1F31::from_bits(c), U1F31::from_bits(ambient));
            let shade = QuickShade::new(Rgb { r: c, g: c, b: c }, k);
            let (wide_c, wide_a) = (c.to_bits() as u128, ambient as u128);
            let diffuse = (1u128 << 31) - wide_a;
            let base = (((wide_c * wide_a * 255) >> 39) as u32) + (1 << 22);
            let slope = ((wide_c * diffuse * 255 + (1 << 53)) >> 54) as u32;
            assert_eq!(
                (shade.base, shade.slope),
                ([base; 3], [slope; 3]),
                "{c} {k}"
            );
        }
    }

    #[test]
    fn scale_channel_is_embedded_graphics_conversion() {
        for value in 0..=255u8 {
            let each = [
                Rgb888::new(value, 0, 0),
                Rgb888::new(0, value, 0),
                Rgb888::new(0, 0, value),
            ];
            for (rgb, (max, shift)) in each.into_iter().zip(LAYOUT_565) {
                let bits = Rgb565::from(rgb).into_storage();
                assert_eq!(
                    scale_channel(value.into(), max) << shift,
                    u32::from(bits),
                    "{rgb:?}"
                );
            }
        }
    }

    #[test]
    fn level_starts_are_where_levels_begin() {
        for (starts, (max, _)) in LEVEL_STARTS_565.iter().zip(LAYOUT_565) {
            for (level, &start) in starts.iter().enumerate() {
                let level = level as u32;
                let first = (0..256).find(|&value| scale_channel(value, max) == level);
                assert_eq!(
                    u32::from(start),
                    first.unwrap_or(256),
                    "level {level} of {max}"
                );
            }
        }
    }

    #[test]
    #[cfg(feature = "materials")]
    fn linear_q32_is_the_floor_of_the_quotient() {
        // The reciprocal's product against the division, at the ends, on
        // every multiple of 255 and its neighbours, and on a stride.
        let check = |x: u32| {
            let scaled = Scaled255 {
                channels: [x, x, x],
            };
            assert_eq!(scaled.linear_q32()[0], ((x as i64) << 8) / 255, "{x}");
        };
        for k in 0..=(u32::MAX / 255) {
            let x = k * 255;
            check(x);
            check(x.saturating_sub(1));
            check(x.saturating_add(1));
        }
        (0..=u32::MAX).step_by(4093).for_each(check);
        check(u32::MAX);
    }

    #[test]
    fn rgb565_is_the_conversion_of_rgb() {
        let albedos = [
            Rgb::lit("0.85", "0.20", "0.15"),
            Rgb::lit("1", "1", "1"),
            Rgb::lit("0", "0.5", "0.999"),
        ];
        for albedo in albedos {
            for ambient in ["0", "0.1", "0.35", "1"] {
                let shade = QuickShade::new(albedo, U1F31::lit(ambient));
                // Every Q15 step of n·L, and values outside [0, 1].
                let values = (-(1 << 15)..(1 << 15) + 2).map(|n: i32| n << 15);
                for n_dot_l in values.chain([i32::MIN, i32::MAX, -1, 1 << 30]) {
                    assert_eq!(
                        shade.rgb565(n_dot_l),
                        Rgb565::from(shade.rgb(n_dot_l)).into_storage(),
                        "{albedo:?} {ambient} {n_dot_l}"
                    );
                }
            }
        }
    }
}
