//! The sky's colour row after row, in 32-bit steps.
//!
//! Row `j` of `H` has `⌊(num_j + den/2)/den⌋` per channel, with
//! `num_j = (zenith·(S − j) + horizon·j)·255` (both Q31), `S = H − 1` and
//! `den = S·2³¹` (`ExactRenderer::sky_row`, which divides in 64 bits). Write
//! `X_j = num_j + den/2`, linear in `j` with step `Δ`, and split both at
//! 2³¹: `X_0 = c·2³¹ + d`, `Δ = a·2³¹ + b` (`0 ≤ b, d < 2³¹`). Then
//! `X_j = Y_j·2³¹ + e_j` with `e_j = (d + j·b) mod 2³¹` and
//! `Y_j = c + j·a + ⌊(d + j·b)/2³¹⌋`, and the channel is `⌊Y_j/S⌋` (a floor
//! of a floor). So each row adds `b` to `e` (a carry where it passes 2³¹),
//! `a` plus the carry to `Y`, kept as quotient and remainder by `S`: the
//! same integers as the division, in `u32` and `i32` (`|a| ≤ 255`, and
//! `Y < 2²⁰` for `S < 4096`).

use crate::model::rgb::Rgb;
use embedded_graphics_core::pixelcolor::Rgb888;

/// One channel: `e`, and `Y` as `q·S + r`, with their steps per row.
#[derive(Clone, Copy, Debug, Default)]
struct Channel {
    e: u32,
    b: u32,
    q: i32,
    r: i32,
    /// `a = a_q·S + a_r`, `0 ≤ a_r < S`.
    a_q: i32,
    a_r: i32,
}

/// The sky colour row after row: [`ExactRenderer::sky_row`]'s exact
/// rounding of `zenith + (horizon − zenith)·j/(H − 1)`, stepped by 32-bit
/// additions.
///
/// [`ExactRenderer::sky_row`]: crate::ExactRenderer
#[derive(Clone, Copy, Debug)]
pub(crate) struct SkyRows {
    channels: [Channel; 3],
    /// `S = H − 1` (at least 1): the blend stops there.
    span: i32,
    /// The row whose colour `next` gives.
    row: i32,
    /// Rows passed over ([`skip`](SkyRows::skip)) and not yet stepped.
    pending: u32,
}

impl SkyRows {
    /// From row `row` of a frame `height` rows high (at most 4096).
    pub fn new(zenith: Rgb, horizon: Rgb, height: u32, row: u32) -> Self {
        let span = (height.min(4096) as i64 - 1).max(1);
        let den = span << 31;
        let j = (row as i64).min(span);
        let pairs = [
            (zenith.r, horizon.r),
            (zenith.g, horizon.g),
            (zenith.b, horizon.b),
        ];
        let channels = pairs.map(|(zenith, horizon)| {
            let (zenith, horizon) = (zenith.to_bits() as i64, horizon.to_bits() as i64);
            // Q31 · 4095 · 255 < 2⁵¹: no overflow.
            let x = (zenith * (span - j) + horizon * j) * 255 + den / 2;
            let step = (horizon - zenith) * 255;
            let (c, a) = (x.div_euclid(1 << 31), step.div_euclid(1 << 31));
            Channel {
                e: x.rem_euclid(1 << 31) as u32,
                b: step.rem_euclid(1 << 31) as u32,
                q: c.div_euclid(span) as i32,
                r: c.rem_euclid(span) as i32,
                a_q: a.div_euclid(span) as i32,
                a_r: a.rem_euclid(span) as i32,
            }
        });
        Self {
            channels,
            span: span as i32,
            row: j as i32,
            pending: 0,
        }
    }

    /// Passes over a row without its colour: the rows passed over are
    /// stepped when a colour is next asked for. Below the horizon, where the
    /// table fills the rows, none is, and no row's colour is made.
    pub fn skip(&mut self) {
        // Once a row, and at most 4096 rows: no wrap.
        self.pending = self.pending.wrapping_add(1);
    }

    /// The colour of the last row passed over (as if it had not been), once
    /// every row before it is stepped.
    pub fn last_skipped(&mut self) -> Rgb888 {
        self.pending = self.pending.saturating_sub(1);
        self.next()
    }

    /// The colour of the row after those passed over, then a step to the
    /// next row.
    pub fn next(&mut self) -> Rgb888 {
        for _ in 0..core::mem::take(&mut self.pending) {
            self.step();
        }
        let [r, g, b] = self.channels.map(|channel| channel.q.clamp(0, 255) as u8);
        self.step();
        Rgb888::new(r, g, b)
    }

    /// A step to the next row.
    fn step(&mut self) {
        if self.row < self.span {
            let span = self.span;
            for channel in &mut self.channels {
                // e, b < 2³¹: the sum fits a u32.
                let sum = channel.e + channel.b;
                let carry = sum >> 31;
                channel.e = sum & 0x7FFF_FFFF;
                // r, a_r < S and carry ≤ 1: under 2S.
                channel.r += channel.a_r + carry as i32;
                channel.q += channel.a_q;
                if channel.r >= span {
                    channel.r -= span;
                    channel.q += 1;
                }
            }
        }
        self.row += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::SkyRows;
    use crate::model::rgb::Rgb;
    use crate::trace::exact::sky_channel;
    use crate::xorshift::xorshift32;
    use embedded_graphics_core::pixelcolor::Rgb888;
    use fixed::types::U1F31;

    /// `ExactRenderer::sky_row`'s colour, by 64-bit division.
    fn divided(zenith: Rgb, horizon: Rgb, height: u32, row: u32) -> Rgb888 {
        let blend = |zenith, horizon| sky_channel(zenith, horizon, height, row);
        Rgb888::new(
            blend(zenith.r, horizon.r),
            blend(zenith.g, horizon.g),
            blend(zenith.b, horizon.b),
        )
    }

    #[test]
    fn steps_give_the_divided_colours() {
        let mut random = xorshift32(0x2545_F491);
        let mut colour = || {
            let mut channel = || U1F31::from_bits(random() >> (random() % 2));
            Rgb {
                r: channel(),
                g: channel(),
                b: channel(),
            }
        };
        for case in 0..300 {
            let (zenith, horizon) = (colour(), colour());
            let height = [1, 2, 3, 64, 240, 241, 4096][case % 7];
            let start = if case % 3 == 0 {
                0
            } else {
                case as u32 % height
            };
            let mut sky = SkyRows::new(zenith, horizon, height, start);
            // Past the last row too: the blend stops at the horizon. Some
            // rows are passed over (`skip`, in runs of up to two) and made
            // up when a colour is next asked for, by either call.
            for row in start..height + 3 {
                let expected = divided(zenith, horizon, height, row);
                let got = match (row as usize + case) % 5 {
                    0 | 1 => {
                        sky.skip();
                        continue;
                    }
                    2 => sky.next(),
                    _ => {
                        sky.skip();
                        sky.last_skipped()
                    }
                };
                assert_eq!(got, expected, "case {case}: row {row} of {height}");
            }
        }
    }
}
