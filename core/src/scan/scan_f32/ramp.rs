//! A sphere's `Rgb565` colours as steps of `n·L` in `f32`: the `f32` twin of
//! [`Ramp565`](crate::scan::ramp::Ramp565), so that `fast-f32` walks colour steps
//! as `fast` does.

use super::{max, min, Shade};
use crate::display::color::{LAYOUT_565, LEVEL_STARTS_565};
use crate::scan::ramp::{Steps, RAMP_LEN};
use embedded_graphics_core::pixelcolor::Rgb565;
use embedded_graphics_core::prelude::*;

/// Above every key (a clamped `n·L`, at most 1).
const END: f32 = 2.0;

/// [`Shade::rgb`]'s `Rgb565` colours as steps: step `i` holds every `n·L`
/// whose key `clamp(n·L, 0, 1)` (NaN to 0, as `Shade::rgb` has it) is in
/// `[from[i], from[i + 1])`.
///
/// A channel's value `(base + slope·n) as u8` only rises with `n` (`f32`
/// products and sums are monotone), so the colour is a step function of
/// `n`, and a step starts at each `n` where a channel reaches the first
/// value of an `Rgb565` level: the smallest `f32` with
/// `base + slope·n ≥ v`, found near `(v − base)/slope` by halving with that
/// very expression, so that the steps are exact.
#[derive(Clone, Copy, Debug)]
pub(super) struct Ramp565F32 {
    /// Starts from 0, then [`END`].
    steps: Steps<f32>,
}

impl Default for Ramp565F32 {
    /// Black for every `n·L`.
    fn default() -> Self {
        Self {
            steps: Steps::flat(0.0, END, 0),
        }
    }
}

impl Ramp565F32 {
    /// The steps of `shade` (for the tests; a draw fills its own in place).
    #[cfg(test)]
    pub fn new(shade: &Shade) -> Self {
        let mut ramp = Self::default();
        ramp.fill(shade);
        ramp
    }

    /// Makes this the ramp of `shade`, in place.
    pub fn fill(&mut self, shade: &Shade) {
        let bits = |n: f32| Rgb565::from(shade.rgb(n)).into_storage();
        self.steps.reset(0.0, END, bits(0.0));
        // Each channel's starts, merged: every start of each channel is
        // taken in rising order by repeated minimum (at most 126 of them).
        let mut heads = [0usize; 3];
        let starts: [_; 3] = core::array::from_fn(|c| Starts::of(shade, c));
        for len in 1..RAMP_LEN {
            let next = |(starts, &head): (&Starts, &usize)| starts.at(head);
            let Some(at) = starts.iter().zip(&heads).filter_map(next).reduce(min) else {
                break;
            };
            for (starts, head) in starts.iter().zip(&mut heads) {
                while starts.at(*head) == Some(at) {
                    *head += 1;
                }
            }
            self.steps.set(len, at, bits(at));
        }
    }

    /// The colour of `n_dot_l`, starting at step `*at` and leaving there
    /// the step found: `Rgb565::from(shade.rgb(n_dot_l))` (this file's
    /// tests check it). The key is in [0, 1], so it reaches step 0's start
    /// and never the end marker.
    #[inline(always)]
    pub fn bits(&self, n_dot_l: f32, at: &mut usize) -> u16 {
        let key = min(max(n_dot_l, 0.0), 1.0); // NaN to 0
        self.steps.find(at, |start| key >= start)
    }
}

/// One channel's step starts in (0, 1], rising.
struct Starts {
    at: [f32; 64],
    len: usize,
}

impl Starts {
    fn at(&self, index: usize) -> Option<f32> {
        self.at.get(..self.len)?.get(index).copied()
    }

    fn of(shade: &Shade, channel: usize) -> Self {
        let mut starts = Self {
            at: [0.0; 64],
            len: 0,
        };
        let (Some(&base), Some(&slope)) = (shade.base.get(channel), shade.slope.get(channel))
        else {
            return starts;
        };
        let (Some(&(max_level, _)), Some(levels)) =
            (LAYOUT_565.get(channel), LEVEL_STARTS_565.get(channel))
        else {
            return starts;
        };
        // The channel's value, exactly as `Shade::rgb` computes it.
        let value = |n: f32| (base + slope * n) as u8;
        let reaches = |n: f32, v: f32| base + slope * n >= v;
        let (low, high) = (value(0.0), value(1.0));
        if slope <= 0.0 || low >= high {
            return starts;
        }
        for &first in levels.iter().take(max_level as usize + 1) {
            let v = f32::from(first);
            // Levels whose first value lies in (low, high].
            if first <= u16::from(low) || first > u16::from(high) {
                continue;
            }
            // The smallest f32 n in (0, 1] with base + slope·n ≥ v, by
            // halving between f32 bit patterns (positive floats order as
            // their bits), from a bracket of a few units of v's last place
            // around the quotient (widened to [0, 1] should it not hold).
            let guess = (v - base) / slope;
            let slack = (v * 5.0e-7 + 1.0e-6) / slope;
            let (mut lo, mut hi) = (max(guess - slack, 0.0), min(guess + slack, 1.0));
            if reaches(lo, v) {
                lo = 0.0; // not reached at 0: v is above the value there
            }
            if !reaches(hi, v) {
                hi = 1.0; // reached at 1: v is at most the value there
            }
            let (mut lo_bits, mut hi_bits) = (lo.to_bits(), hi.to_bits());
            while lo_bits + 1 < hi_bits {
                let mid = lo_bits + (hi_bits - lo_bits) / 2;
                if reaches(f32::from_bits(mid), v) {
                    hi_bits = mid;
                } else {
                    lo_bits = mid;
                }
            }
            let n = f32::from_bits(hi_bits);
            if let Some(slot) = starts.at.get_mut(starts.len) {
                *slot = n;
                starts.len += 1;
            }
        }
        starts
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::super::Shade;
    use super::Ramp565F32;
    use crate::xorshift::xorshift32;
    use embedded_graphics_core::pixelcolor::Rgb565;
    use embedded_graphics_core::prelude::*;

    fn shades() -> impl Iterator<Item = Shade> {
        let albedos = [
            [0.85, 0.20, 0.15],
            [0.20, 0.45, 0.85],
            [1.0, 1.0, 1.0],
            [0.0, 0.5, 0.999],
            [0.003, 0.01, 0.6],
        ];
        let shade = |a: [f32; 3], ambient: f32| Shade {
            base: [0, 1, 2].map(|i| 255.0 * a[i] * ambient + 0.5),
            slope: [0, 1, 2].map(|i| 255.0 * a[i] * (1.0 - ambient)),
        };
        albedos
            .into_iter()
            .flat_map(move |albedo| [0.0, 0.15, 0.999].map(|ambient| shade(albedo, ambient)))
    }

    fn expected(shade: &Shade, n: f32) -> u16 {
        Rgb565::from(shade.rgb(n)).into_storage()
    }

    #[test]
    fn the_ramp_is_the_shade_at_every_step_and_between() {
        let mut random = xorshift32(0x3C6E_F372);
        for shade in shades() {
            let ramp = Ramp565F32::new(&shade);
            let mut at = 0;
            // Every start, the f32 either side of it, random values, and
            // the edges (NaN, negatives, past 1).
            let starts = ramp.steps.starts().iter().copied().filter(|&n| n <= 1.0);
            let near = starts.flat_map(|n| {
                let bits = n.to_bits();
                [
                    f32::from_bits(bits.saturating_sub(1)),
                    n,
                    f32::from_bits(bits + 1),
                ]
            });
            let randoms =
                (0..20_000).map(|_| (random() >> 8) as f32 / (1 << 23) as f32 * 1.2 - 0.1);
            let edges = [
                f32::NAN,
                -1.0,
                -0.0,
                0.0,
                1.0,
                1.5,
                f32::INFINITY,
                f32::NEG_INFINITY,
            ];
            for n in near.chain(randoms).chain(edges) {
                assert_eq!(ramp.bits(n, &mut at), expected(&shade, n), "{shade:?} {n}");
            }
        }
    }
}
