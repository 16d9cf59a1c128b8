//! A sphere's `Rgb565` colours as a step function of `n·L`, made once per
//! draw: the pixel loop finds its step from the last pixel's instead of
//! computing three channels.

use crate::arith::lut::recip_near;
use crate::display::color::{scale_channel, QuickShade, LAYOUT_565, LEVEL_STARTS_565};
use embedded_graphics_core::pixelcolor::Rgb565;

/// Room for every step: each of red, blue (5 bits) and green (6 bits)
/// changes level at most 31, 31 and 63 times as `n·L` goes from 0 to 1, so
/// there are at most 126 steps, and one more entry holds the end marker.
/// On a M0 (no long multiply, `fixray_mul32`) twice that: the search's
/// index mask is then a `uxtb`, where 127 takes a register or a stack slot
/// in the crowded pixel loop, for twice the ramps' stack. Where masks are
/// immediates (a M4F's) the smaller ramps are the cheaper.
#[cfg(fixray_mul32)]
pub(crate) const RAMP_LEN: usize = 256;
/// (See above: the size where masks are immediates.)
#[cfg(not(fixray_mul32))]
pub(crate) const RAMP_LEN: usize = 128;

/// Whether `C` is `Rgb565`, the colour type the ramps are for (both
/// renderers' draws ask; the answer is known at compile time).
pub(crate) fn is_rgb565<C: 'static>() -> bool {
    core::any::TypeId::of::<C>() == core::any::TypeId::of::<Rgb565>()
}

/// Colours as steps of a rising key, the search both ramps share (this
/// one's [`Ramp565`] and `fast-f32`'s `Ramp565F32`): step `i` holds every
/// key that reaches `from[i]` and not `from[i + 1]`. `from[0]` is reached
/// by every key and the end marker (which fills the rest) by none, so a
/// search from any step ends, within bounds.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Steps<T> {
    /// Strictly rising from `from[0]` up to the end marker.
    from: [T; RAMP_LEN + 1],
    bits: [u16; RAMP_LEN],
}

impl<T: Copy> Steps<T> {
    /// One colour, `bits`, from `first` on; `end` after it.
    pub fn flat(first: T, end: T, bits: u16) -> Self {
        let mut steps = Self {
            from: [end; RAMP_LEN + 1],
            bits: [bits; RAMP_LEN],
        };
        steps.from[0] = first;
        steps
    }

    /// Makes this [`flat`](Self::flat), in place (a ramp is 772 bytes at
    /// 128 steps, 1,540 at 256: [`RAMP_LEN`]).
    pub fn reset(&mut self, first: T, end: T, bits: u16) {
        self.from = [end; RAMP_LEN + 1];
        self.from[0] = first;
        self.bits = [bits; RAMP_LEN];
    }

    /// Sets step `index` (1 and on, in rising order; past the room,
    /// nothing).
    pub fn set(&mut self, index: usize, from: T, bits: u16) {
        if let (Some(slot), Some(bits_at)) = (self.from.get_mut(index), self.bits.get_mut(index)) {
            (*slot, *bits_at) = (from, bits);
        }
    }

    /// The colour of the step holding the key that `reaches` each start it
    /// is at least, searching from step `*at` and leaving there the step
    /// found: neighbouring pixels are usually on the same step or the
    /// next. Indices are masked only so that the compiler knows them to be
    /// in bounds.
    ///
    /// Each step up or down tests one start (the one it moves past), so a
    /// change of colour costs one comparison more than none: over a third
    /// of `table`'s sphere pixels change step.
    #[inline(always)]
    pub fn find(&self, at: &mut usize, reaches: impl Fn(T) -> bool) -> u16 {
        const MASK: usize = RAMP_LEN - 1;
        let mut i = *at & MASK;
        if reaches(self.from[i]) {
            // Up while the next start is reached: the end marker never is.
            while reaches(self.from[i + 1]) {
                i = (i + 1) & MASK;
            }
        } else {
            // Down until a start is reached: `from[0]` always is.
            loop {
                i = i.wrapping_sub(1) & MASK;
                if reaches(self.from[i]) {
                    break;
                }
            }
        }
        *at = i;
        self.bits[i]
    }

    /// The starts, end markers included (for the tests).
    #[cfg(test)]
    pub fn starts(&self) -> &[T; RAMP_LEN + 1] {
        &self.from
    }
}

/// The end marker: times any `A` in Q15 (at least 2¹⁵), at least 2³¹,
/// above every numerator (see [`Ramp565::bits`]).
const END: u32 = 1 << 16;

/// A [`QuickShade`]'s `Rgb565` colours as a table of steps (the same bits
/// as `Rgb565::from(shade.rgb(n_dot_l_q30))`): step `i` holds every `n·L`
/// whose key, `n·L` in Q15 (see [`bits`](Self::bits)), is in
/// `[from[i], from[i + 1])`, and one colour.
///
/// `QuickShade`'s channels depend on `n·L` only through `clamp(n·L, 0, 1)`
/// in Q15, and each channel's `Rgb565` level only rises with it: so the
/// colour is a step function, and a step starts at each Q15 value where a
/// level changes. At 0 and below everything is step 0 (`from[0] = 0`);
/// above 1, the last step (its colour is that at 1); [`END`] follows it.
///
/// ```text
/// from:  0     T₁    T₂   …   T_last   END …   (T in 1..=2¹⁵)
/// bits:  c(0)  c(T₁) c(T₂) …  c(T_last)
/// ```
///
/// 772 bytes at 128 steps, 1,540 at 256 ([`RAMP_LEN`]; starts of 32 bits:
/// they are multiplied by `A` in place).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ramp565 {
    /// Starts from 0, then [`END`].
    steps: Steps<u32>,
}

impl Default for Ramp565 {
    fn default() -> Self {
        Self {
            steps: Steps::flat(0, END, 0),
        }
    }
}

impl Ramp565 {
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
        self.steps
            .reset(0, END, current[0] | current[1] | current[2]);
        // Each channel's next change (the end marker once none is left:
        // a head stops there, as no change equals it). Written out for the
        // three channels, which LLVM did not unroll as loops over them.
        let [red, green, blue] = &changes;
        let next =
            |change: &Changes, head: usize| change.at.get(head).copied().unwrap_or(END_OF_CHANGES);
        let (mut heads, mut ats) = ([0; 3], [red.at[0], green.at[0], blue.at[0]]);
        for len in 1..RAMP_LEN {
            // The smallest change not yet taken, from any channel.
            let at = ats[0].min(ats[1]).min(ats[2]);
            if at == END_OF_CHANGES {
                break;
            }
            for (((change, head), next_at), bits) in [red, green, blue]
                .into_iter()
                .zip(&mut heads)
                .zip(&mut ats)
                .zip(&mut current)
            {
                if *next_at == at {
                    *bits = change.bits.get(*head).copied().unwrap_or(*bits);
                    *head += 1;
                    *next_at = next(change, *head);
                }
            }
            self.steps
                .set(len, u32::from(at), current[0] | current[1] | current[2]);
        }
    }

    /// The colour of `n·L = num/A` (`num` in Q30, `A` as `a15`, in Q15,
    /// from [`SphereStep::next_ratio`](crate::scan::sphere_row::SphereStep::next_ratio)),
    /// starting the search at step `*at` and leaving there the step found:
    /// neighbouring pixels are usually on the same step or the next.
    ///
    /// No division: with `a15` clamped to [2¹⁵, 2¹⁶) ([`clamp_a15`]), the
    /// key `⌊max(num, 0)/a15⌋` is at least `T` exactly when
    /// `max(num, 0) ≥ T·a15`, a 32-bit product; so the colour is
    /// `QuickShade::rgb565` of that key (this file's tests check it). The
    /// key is `n·L` in Q15 within 2⁻¹⁵ of `n·L` for `A`'s rounding to Q15
    /// (at most one unit), as `(num >> 15)·(1/A)` was.
    ///
    /// Safe for any input: the clamped `a15` is in [2¹⁵, 2¹⁶), so that
    /// `END·a15` is at least 2³¹, above every `max(num, 0)`, and under 2³²;
    /// every `max(num, 0)` reaches `0·a15`.
    #[inline(always)]
    pub fn bits(&self, (num, a15): (i32, i32), at: &mut usize) -> u16 {
        let num = num.max(0) as u32;
        let a15 = clamp_a15(a15);
        self.steps.find(at, |start| num >= start * a15)
    }

    /// [`bits`](Self::bits) where `a15` is known to be in [2¹⁵, 2¹⁶) (`A`
    /// at least 1 and under 2: the row walk checks it per row), without the
    /// clamp.
    #[inline(always)]
    pub fn bits_at_least_one(&self, (num, a15): (i32, i32), at: &mut usize) -> u16 {
        let num = num.max(0) as u32;
        let a15 = a15 as u32;
        self.steps.find(at, |start| num >= start * a15)
    }
}

/// `A` in Q15 clamped to [2¹⁵, 2¹⁶) (1 to 2, as [`recip_near`] clamps it):
/// `A` is at least 1 in exact arithmetic, a unit under it after rounding at
/// the middle of a frame, and under 2 on a frame the fast path takes. The
/// divisor of [`key`].
#[inline(always)]
fn clamp_a15(a15: i32) -> u32 {
    a15.clamp(1 << 15, (1 << 16) - 1) as u32
}

/// `n·L = num/A` (`num` in Q30, `A` in Q15) as the fast path keys it,
/// `⌊max(num, 0)/a15⌋` with `a15` clamped ([`clamp_a15`]): `n·L` in Q15,
/// clamped below at 0, under 2¹⁶. Every colour of a sphere pixel is that
/// of this key, through a [`Ramp565`] (which compares products and never
/// divides) or through this quotient itself (for other colour types), so
/// that both give the same picture.
///
/// The quotient from `1/A` ([`recip_near`]: within a few units of it),
/// then made exact by a step or two each way (32-bit products: `key·a15`
/// stays under 2³² for any key under 2¹⁶).
#[inline(always)]
pub(crate) fn key(num: i32, a15: i32) -> u32 {
    let (num, a15) = (num.max(0) as u32, clamp_a15(a15));
    // (num >> 15) < 2¹⁶ times 1/A in Q15 (≤ 2¹⁵): under 2³¹, Q30.
    let mut key = ((num >> 15) * (recip_near((a15 << 15) as i32) >> 16)) >> 15;
    while key > 0 && key * a15 > num {
        key -= 1;
    }
    // (num < 2³¹ ≤ 2¹⁶·a15: this stops by key 2¹⁶ − 1.)
    while (key + 1) * a15 <= num {
        key += 1;
    }
    key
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
    use super::{clamp_a15, key, Ramp565, END};
    use crate::display::color::QuickShade;
    use crate::model::rgb::Rgb;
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

    /// What [`Ramp565::bits`] promises: `QuickShade::rgb565` of the key
    /// `⌊max(num, 0)/a15⌋` (in Q30, where `rgb565` clamps it).
    fn expected(shade: &QuickShade, (num, a15): (i32, i32)) -> u16 {
        let key = num.max(0) as u32 / clamp_a15(a15); // under 2¹⁶
        shade.rgb565((key << 15) as i32)
    }

    #[test]
    fn key_is_n_dot_l_in_q15_within_its_bound() {
        // Cutting A to Q15 moves num/A by under 2⁻¹⁵ of it (and clamping an
        // A a little under 1 by as little): with the floor, the key is within
        // 3 units of n·L·2¹⁵ for keys under 2¹⁶.
        let mut random = xorshift32(0x85EB_CA6B);
        for _ in 0..1_000_000 {
            let num = (random() >> 1) as i32 >> (random() % 4);
            let a = match random() % 4 {
                0 => (1 << 30) - (random() % 1024) as i32,
                _ => ((random() >> 2) | (1 << 30)) as i32,
            };
            let exact = num as f64 * (1u64 << 45) as f64 / a as f64 / (1u64 << 30) as f64;
            let got = key(num, a >> 15) as f64;
            assert!((got - exact).abs() <= 3.0, "{num}/{a}: {got} vs {exact}");
        }
    }

    #[test]
    fn key_is_the_quotient() {
        let mut random = xorshift32(0x9E37_79B9);
        let edges = [
            i32::MIN,
            -1,
            0,
            1,
            (1 << 30) - 1,
            1 << 30,
            i32::MAX - 1,
            i32::MAX,
        ];
        for _ in 0..1_000_000 {
            let num = (random() as i32) >> (random() % 4);
            let a = match random() % 8 {
                0 => random() as i32,
                _ => ((random() >> 2) | (1 << 30)) as i32,
            };
            assert_eq!(
                key(num, a >> 15),
                num.max(0) as u32 / clamp_a15(a >> 15),
                "{num}/{a}"
            );
        }
        for num in edges {
            for a in edges
                .into_iter()
                .chain([(1 << 30) + 1, i32::MAX - (1 << 15)])
            {
                assert_eq!(
                    key(num, a >> 15),
                    num.max(0) as u32 / clamp_a15(a >> 15),
                    "{num}/{a}"
                );
                // Any `a15`, beyond 2¹⁶ too, is clamped.
                assert_eq!(key(num, a), num.max(0) as u32 / clamp_a15(a), "{num}/{a}");
            }
        }
    }

    /// For `A` (Q30): numerators at every Q15 key's threshold and one
    /// below it, over [0, 1] and a little past, and far outside.
    fn numerators(a: i32) -> impl DoubleEndedIterator<Item = i32> {
        let a15 = clamp_a15(a >> 15);
        let at = move |key: u32| (key * a15) as i32;
        let steps = (0..(1 << 15) + 3).flat_map(move |key| [at(key), at(key) - 1]);
        steps.chain([i32::MIN, -1, 0, 1, i32::MAX - 1, i32::MAX])
    }

    #[test]
    fn the_ramp_is_quick_shade_rising_and_falling() {
        // A just under 1 (as stepping leaves it at a frame's middle), at 1,
        // in [1, 2) and just under 2 (Q30).
        let denominators = [(1 << 30) - 1, 1 << 30, (1 << 30) + 0x1234_5678, i32::MAX];
        for shade in shades() {
            let ramp = Ramp565::new(&shade);
            let mut at = 0;
            for a in denominators {
                for num in numerators(a).chain(numerators(a).rev()) {
                    let got = ramp.bits((num, a >> 15), &mut at);
                    assert_eq!(got, expected(&shade, (num, a >> 15)), "{shade:?} {num}/{a}");
                }
            }
        }
    }

    #[test]
    fn the_ramp_is_quick_shade_from_any_step_for_any_input() {
        let mut random = xorshift32(0x2545_F491);
        for shade in shades() {
            let ramp = Ramp565::new(&shade);
            for _ in 0..20_000 {
                let num = (random() as i32) >> (random() % 3);
                // Mostly A in [1, 2) (Q15); any i32 one time in eight.
                let a15 = match random() % 8 {
                    0 => random() as i32,
                    _ => (((random() >> 2) | (1 << 30)) >> 15) as i32,
                };
                let mut at = random() as usize;
                let got = ramp.bits((num, a15), &mut at);
                assert_eq!(got, expected(&shade, (num, a15)), "{shade:?} {num}/{a15}");
            }
        }
    }

    #[test]
    fn steps_rise_strictly_and_only_where_the_colour_changes() {
        for shade in shades() {
            let ramp = Ramp565::new(&shade);
            let from = ramp.steps.starts();
            let len = from.iter().position(|&from| from == END).unwrap();
            assert!(from[len..].iter().all(|&from| from == END));
            assert!(from[..len].windows(2).all(|pair| pair[0] < pair[1]));
            assert_eq!(from[0], 0);
            for (i, &start) in from.iter().enumerate().take(len).skip(1) {
                let at = (start << 15) as i32;
                assert_ne!(shade.rgb565(at), shade.rgb565(at - 1), "{shade:?} step {i}");
            }
        }
    }
}
