//! A sphere's `Rgb565` colours as a step function of `n·L`, made once per
//! draw: the pixel loop finds its step from the last pixel's instead of
//! computing three channels. With `shade_run_rgb565`'s four pixels a loop
//! step, `table` went from 56.7 to 55.0 instructions a frame pixel on a M0,
//! the draw's set-up of its three ramps (25 k instructions) included.

use crate::color::{scale_channel, QuickShade, LAYOUT_565, LEVEL_STARTS_565};

/// Room for every step: each of red, blue (5 bits) and green (6 bits)
/// changes level at most 31, 31 and 63 times as `n·L` goes from 0 to 1, so
/// there are at most 126 steps, and one more entry holds the end marker.
const RAMP_LEN: usize = 128;

/// The end marker, above every key: a key is `n·L` in Q15,
/// `n_dot_l_q30 >> 15`, and under 2¹⁶ in size (`|n·L| < 2`, see
/// `SphereStep::next_inside`).
const END: i32 = i32::MAX;

/// A [`QuickShade`]'s `Rgb565` colours as a table of steps (the same bits
/// as `Rgb565::from(shade.rgb(n_dot_l_q30))`): step `i` holds every `n·L`
/// whose key, `n·L` in Q15 (`n_dot_l_q30 >> 15`), is in
/// `[from[i], from[i + 1])`, and one colour.
///
/// `QuickShade`'s channels depend on `n·L` only through `clamp(n·L, 0, 1)`
/// in Q15, and each channel's `Rgb565` level only rises with it: so the
/// colour is a step function, and a step starts at each Q15 value where a
/// level changes. Below 0 everything is step 0 (`from[0] = i32::MIN`);
/// above 1, the last step (its colour is that at 1); [`END`] follows it.
///
/// ```text
/// from:  i32::MIN   T₁    T₂   …   T_last   END …   (T in 1..=2¹⁵)
/// bits:  c(0)       c(T₁) c(T₂) …  c(T_last)
/// ```
///
/// 772 bytes. Starts of 16 bits would take 258 fewer but need the key
/// clamped to `[0, 2¹⁵]` first: that measured 3 instructions a frame pixel
/// dearer on a M0 (58.9 against 55.9).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ramp565 {
    /// Strictly rising from `i32::MIN` up to the end marker [`END`], which
    /// fills the rest: a walk up stops before it, as every key is under
    /// it, and a walk down stops at step 0, as no key is under that.
    from: [i32; RAMP_LEN + 1],
    bits: [u16; RAMP_LEN],
}

impl Default for Ramp565 {
    fn default() -> Self {
        Self::flat(0)
    }
}

impl Ramp565 {
    /// One colour for every `n·L`.
    const fn flat(bits: u16) -> Self {
        let mut from = [END; RAMP_LEN + 1];
        from[0] = i32::MIN;
        Self {
            from,
            bits: [bits; RAMP_LEN],
        }
    }

    /// The ramp of `shade` (for the tests; the renderer fills its own in
    /// place).
    #[cfg(test)]
    pub fn new(shade: &QuickShade) -> Self {
        let mut ramp = Self::default();
        ramp.fill(shade);
        ramp
    }

    /// Makes this the ramp of `shade`: each channel's level changes
    /// ([`Changes::of`], two divisions a channel), merged in order, each
    /// step's colour that of the one before with the changed channels'
    /// levels put in.
    pub fn fill(&mut self, shade: &QuickShade) {
        let changes = [0, 1, 2].map(|c| Changes::of(shade, c));
        // Each channel's bits at the step being made.
        let mut current = changes.each_ref().map(|change| change.start);
        *self = Self::flat(current[0] | current[1] | current[2]);
        let mut heads = [0; 3];
        for len in 1..RAMP_LEN {
            // The smallest change not yet taken, from any channel.
            let next = |(change, &head): (&Changes, &usize)| change.at.get(head).copied();
            let at = changes.iter().zip(&heads).filter_map(next).min();
            let Some(at) = at.filter(|&at| at != END_OF_CHANGES) else {
                break;
            };
            for ((change, head), bits) in changes.iter().zip(&mut heads).zip(&mut current) {
                if change.at.get(*head) == Some(&at) {
                    *bits = change.bits.get(*head).copied().unwrap_or(*bits);
                    *head += 1;
                }
            }
            if let (Some(from), Some(bits)) = (self.from.get_mut(len), self.bits.get_mut(len)) {
                *from = i32::from(at);
                *bits = current[0] | current[1] | current[2];
            }
        }
    }

    /// The colour of `n_dot_l_q30` (Q30), starting the search at step
    /// `*at` and leaving there the step found: neighbouring pixels are
    /// usually on the same step or the next.
    ///
    /// The same bits as `QuickShade::rgb565` for every `n·L` (this file's
    /// tests check every Q15 step, from every starting step). Indices are
    /// masked, so that the compiler knows them to be in bounds; with the
    /// two end markers no search ever needs the mask, and none can go on
    /// for ever, for any `i32`.
    #[inline(always)]
    pub fn bits(&self, n_dot_l_q30: i32, at: &mut usize) -> u16 {
        const MASK: usize = RAMP_LEN - 1;
        let key = n_dot_l_q30 >> 15;
        let mut i = *at & MASK;
        loop {
            if key < self.from[i] {
                i = i.wrapping_sub(1) & MASK;
            } else if key >= self.from[i + 1] {
                i = (i + 1) & MASK;
            } else {
                break;
            }
        }
        *at = i;
        self.bits[i]
    }
}

/// Marks the end of a channel's [`Changes`].
const END_OF_CHANGES: u16 = u16::MAX;

/// The Q15 values of `n·L` in (0, 1] at which one channel's `Rgb565` level
/// changes, in rising order and then [`END_OF_CHANGES`], with the
/// channel's bits from each on.
struct Changes {
    /// The channel's bits at `n·L = 0`.
    start: u16,
    /// At most 63 changes (green's 6 bits) and the end.
    at: [u16; 64 + 1],
    bits: [u16; 64],
}

impl Changes {
    /// Channel `channel`'s changes: one for each `Rgb565` level above that
    /// at `n·L = 0`, at the first Q15 `n·L` whose 8-bit value `v` is the
    /// level's first ([`LEVEL_STARTS_565`]).
    ///
    /// That `n·L` is `T_v = ⌈(v·2²³ − base)/slope⌉`, and `T_v` steps by
    /// `⌊2²³/slope⌋` or one more as `v` steps by one, which a remainder
    /// decides exactly (as Bresenham's line does): a jump of `m` values
    /// adds `m` quotients and as many ones as the remainder borrows, so
    /// two divisions serve the whole channel.
    fn of(shade: &QuickShade, channel: usize) -> Self {
        let (base, slope) = shade.terms(channel);
        let (max, shift) = LAYOUT_565.get(channel).copied().unwrap_or((0, 0));
        let starts = LEVEL_STARTS_565.get(channel).unwrap_or(&[256; 64]);
        // The 8-bit value at n·L = 0 (under 256, as every channel is) and
        // at 1 (Q15 2¹⁵).
        let (low, high) = (base >> 23, (base + (slope << 15)) >> 23);
        let mut level = scale_channel(low, max);
        let mut changes = Self {
            start: (level << shift) as u16,
            at: [END_OF_CHANGES; 64 + 1],
            bits: [0; 64],
        };
        if slope == 0 || low >= high {
            return changes;
        }
        // T for v = low + 1, and the remainder e = T·slope − (v·2²³ − base)
        // in [0, slope); each next v adds 2²³ = q·slope + r.
        let mut value = low + 1;
        let first = (value << 23) - base;
        let mut at = first.div_ceil(slope);
        let mut excess = (at * slope - first) as i32;
        let (q, r) = ((1 << 23) / slope, (1 << 23) % slope);
        for len in 0..64 {
            level += 1;
            let next = starts.get(level as usize).map_or(256, |&v| u32::from(v));
            if next > high {
                break;
            }
            // (next ≥ value: the level at `low` is below `level`.)
            let jump = next - value;
            at += jump * q;
            excess -= (jump * r) as i32;
            while excess < 0 {
                excess += slope as i32;
                at += 1;
            }
            value = next;
            if let (Some(slot), Some(bits)) = (changes.at.get_mut(len), changes.bits.get_mut(len)) {
                (*slot, *bits) = (at as u16, (level << shift) as u16);
            }
        }
        changes
    }
}

#[cfg(test)]
mod tests {
    use super::{Ramp565, END};
    use crate::color::{QuickShade, Rgb};
    use crate::xorshift::xorshift32;
    use fixed::types::U1F31;

    fn shades() -> impl Iterator<Item = QuickShade> {
        let albedos = [
            Rgb::lit("0.85", "0.20", "0.15"),
            Rgb::lit("0.20", "0.45", "0.85"),
            Rgb::lit("0.30", "0.80", "0.30"),
            Rgb::lit("1", "1", "1"),
            Rgb::lit("0", "0", "0"),
            Rgb::lit("0", "0.5", "0.999"),
            Rgb::lit("0.001", "0.999", "0.5"),
        ];
        let ambients = ["0", "0.1", "0.15", "0.35", "0.999", "1"];
        albedos.into_iter().flat_map(move |albedo| {
            ambients
                .into_iter()
                .map(move |ambient| QuickShade::new(albedo, U1F31::lit(ambient)))
        })
    }

    /// Every Q30 value at a Q15 step, one below it, and far outside.
    fn values() -> impl DoubleEndedIterator<Item = i32> {
        let steps = (-(1 << 16) + 1..1 << 16).flat_map(|key: i32| [key << 15, (key << 15) - 1]);
        steps.chain([
            i32::MIN + 1,
            -1,
            0,
            1,
            (1 << 30) - 1,
            1 << 30,
            (1 << 30) + 1,
        ])
    }

    #[test]
    fn the_ramp_is_quick_shade_rising_and_falling() {
        for shade in shades() {
            let ramp = Ramp565::new(&shade);
            let mut at = 0;
            for n in values().chain(values().rev()) {
                assert_eq!(ramp.bits(n, &mut at), shade.rgb565(n), "{shade:?} {n}");
            }
        }
    }

    #[test]
    fn the_ramp_is_quick_shade_from_any_step() {
        let mut random = xorshift32(0x2545_F491);
        for shade in shades() {
            let ramp = Ramp565::new(&shade);
            for _ in 0..20_000 {
                let n = (random() as i32) >> (random() % 3);
                let mut at = random() as usize;
                assert_eq!(ramp.bits(n, &mut at), shade.rgb565(n), "{shade:?} {n}");
            }
        }
    }

    #[test]
    fn steps_rise_strictly_and_only_where_the_colour_changes() {
        for shade in shades() {
            let ramp = Ramp565::new(&shade);
            let len = ramp.from.iter().position(|&from| from == END).unwrap();
            assert!(ramp.from[len..].iter().all(|&from| from == END));
            assert!(ramp.from[..len].windows(2).all(|pair| pair[0] < pair[1]));
            assert_eq!(ramp.from[0], i32::MIN);
            for i in 1..len {
                let at = ramp.from[i] << 15;
                assert_ne!(shade.rgb565(at), shade.rgb565(at - 1), "{shade:?} step {i}");
            }
        }
    }
}
