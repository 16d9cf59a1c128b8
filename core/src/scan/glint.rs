//! Where a sphere's highlight can show: a bound on `c = R·V` per pixel
//! from the stepped state, so that only the pixels near the highlight are
//! traced and the rest take the diffuse ramp.
//!
//! The highlight `h = k_s·cᵖ` (`Material`) is below `2⁻¹⁵`, a hundred-
//! and-twenty-eighth of an 8-bit step, wherever `c < c₀` ([`threshold`]):
//! leaving it out there moves a channel by less than that, within the
//! pixel loop's own budget (`sphere_row.rs`). The pixel loop has
//! `n·L = num/A`, and `n·D = −κ·√(1 − ξ²)` with `κ = ρσ/r` (the near hit:
//! `(oc + t·D)·D = −√disc`), so
//!
//! `A·|D|·c = A·(D·L) + 2·num·κ·√(1 − ξ²)`
//!
//! (`c = (L·D − 2(n·L)(n·D))/|D|`). [`Glint::maybe`] takes it with `num`
//! raised by 2⁻⁷ and the root by 2⁻⁸, more than their errors anywhere on
//! the sphere, the rim included (`sphere_row.rs`: `n·L` within 2.6·10⁻⁴
//! inside, the root within `√(2·e_ξ)` < 2.2·10⁻³ at the rim), so it is
//! an upper bound; and since `|D| ≥ 1`, a pixel with `A·|D|·c` under
//! `(c₀ − 2⁻¹⁰)·A` has `c < c₀`. Every other pixel is shaded from its
//! stepped state refined ([`highlight`](crate::scan::highlight)), or, out
//! of that one's formats, traced by `ExactRenderer::glint_pixel`: its own
//! sphere alone, as nothing else is nearer on a run it covers alone and
//! nothing can shadow it. A mirror without shadow tests takes every pixel
//! (its bound is `i32::MIN`): each is shaded with its bounce from the
//! stepped state ([`mirror`](crate::scan::mirror)), or, out of that one's
//! formats, traced so, its bounce in full.

use crate::model::material::Material;
use crate::scan::highlight::power;

/// `2⁻¹⁵` in Q30: the highlight left out.
const NEGLIGIBLE_Q30: i64 = 1 << 15;

/// What the bound adds to `num` (Q30): 2⁻⁷.
const NUM_UP: i32 = 1 << 23;

/// What the bound adds to the root (Q15): 2⁻⁸.
const ROOT_UP: i32 = 1 << 7;

/// What the threshold keeps below `c₀` (Q30), for the rounding of `A`,
/// `D·L` and `κ`: 2⁻¹⁰.
const MARGIN_Q30: i32 = 1 << 20;

/// `c₀ − 2⁻¹⁰` in Q30 for a highlight alone; for a mirror, `i32::MIN`:
/// every pixel is kept, and shaded with its bounce (`None`: no
/// highlight nor mirror, or a highlight that shows almost everywhere,
/// `c₀ ≤ 2⁻¹⁰`, whose sphere is traced). `c₀` is the least `c` (Q30) with `k_s·cᵖ ≥ 2⁻¹⁵`,
/// by bisection on the power in Q30 (each product rounded down, so the
/// power is at most `p` units low, and `c₀` at most `c₀·2⁻¹⁵` high, where
/// `d(k_s·cᵖ)/dc = p·2⁻¹⁵/c₀`: inside the margin).
pub(crate) fn threshold(material: &Material) -> Option<i32> {
    if material.mirror.to_bits() != 0 {
        return Some(i32::MIN);
    }
    // (None: no highlight, or one that never shows: but shade it exactly
    // all the same.)
    let bound = i32::try_from(shows_from(material)?)
        .ok()?
        .checked_sub(MARGIN_Q30)?;
    (bound > 0).then_some(bound)
}

/// `c₀`, the least `c` (Q30) with `k_s·cᵖ ≥ 2⁻¹⁵` (with the power as
/// [`power`] takes it), by bisection; `None` for no highlight, or one
/// under 2⁻¹⁵ even at `c = 1`.
pub(crate) fn shows_from(material: &Material) -> Option<i64> {
    let specular = i64::from(material.specular.to_bits() >> 1);
    if specular == 0 {
        return None;
    }
    // c in [0, 1] (Q30), so the power takes it as a u32.
    let highlight = |c: i64| (specular * i64::from(power(c as u32, material.shininess))) >> 30;
    // highlight(lo) < 2⁻¹⁵ ≤ highlight(hi), or hi = 1.
    let (mut lo, mut hi) = (0i64, 1i64 << 30);
    if highlight(hi) < NEGLIGIBLE_Q30 {
        return None;
    }
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if highlight(mid) < NEGLIGIBLE_Q30 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(hi)
}

/// A glint sphere's bound along one run of a row: `κ` and `D·L`, stepped.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Glint {
    /// `κ = ρσ/r` in Q15, raised by a unit (under 2^15.5).
    kappa_up: u32,
    /// `D·L` at the current pixel, Q30, and its step per pixel.
    d_l: i32,
    d_d_l: i32,
    /// `c₀ − 2⁻¹⁰`, Q29.
    bound: i32,
}

impl Glint {
    /// The bound on a run: `κ` of its row (`SphereForms::kappa_q30`), `D·L` at its first
    /// pixel and per pixel (Q30), and the sphere's `bound` ([`threshold`], Q30).
    pub(crate) fn new(kappa: i32, (d_l, d_d_l): (i32, i32), bound: i32) -> Self {
        Self {
            kappa_up: (kappa.max(0) >> 15) as u32 + 1,
            d_l,
            d_d_l,
            bound: bound >> 1,
        }
    }

    /// `D·L` (Q30) at the pixel [`maybe`](Self::maybe) last took: within
    /// `(n + 1)·2⁻³⁰` after `n` steps (its start cut from Q32, each step
    /// from Q32 too).
    pub(crate) fn last_d_l(&self) -> i32 {
        self.d_l.wrapping_sub(self.d_d_l)
    }

    /// Whether the highlight may show at the current pixel (`num` and `a`
    /// its `n·L` as [`SphereStep::next_ratio_root`] gives it, `root` its
    /// root in Q15), then one step.
    ///
    /// In 32-bit products, each cut rounded up, so that the sum stays an
    /// upper bound: `A·(D·L − bound)` as `A` and the difference in Q14,
    /// each rounded the way that raises the product (within `(A + 2)·2⁻¹⁴`
    /// above it), and the chord
    /// `(num + 2⁻⁷)·(root + 2⁻⁸)` (Q30, under 2^31.02) cut to Q14 and
    /// raised by a unit, times `κ` raised so (within `2⁻¹⁴·(κ + 2)` above):
    /// under 2⁻¹¹ in all, which only traces a few more pixels.
    ///
    /// [`SphereStep::next_ratio_root`]: crate::scan::sphere_row::SphereStep::next_ratio_root
    #[inline(always)]
    pub(crate) fn maybe(&mut self, (num, a, root): (i32, i32, i32)) -> bool {
        let d_l = self.d_l;
        self.d_l = d_l.wrapping_add(self.d_d_l);
        // D·L − bound in Q29 (|D·L| < √2 and the bound under 1: under
        // 2^30.3 in size), to Q14 raised: under 2^15.3 in size. A in Q14
        // (under 2¹⁵), rounded the way that raises the product: Q28,
        // under 2^30.3 in size.
        let over = (((d_l >> 1) - self.bound) >> 15) + 1;
        let a14 = if over < 0 { a >> 1 } else { (a >> 1) + 1 };
        let along = a14.wrapping_mul(over);
        // (num + 2⁻⁷)⁺ in Q15 (under 2¹⁶) times root + 2⁻⁸ (Q15, under
        // 2^15.01): Q30, under 2^31.02; to Q14 raised, times κ (Q15
        // raised, under 2^15.5): Q29, under 2^30.6.
        let num_up = (num.saturating_add(NUM_UP).max(0) >> 15) as u32;
        let chord = num_up.wrapping_mul((root + ROOT_UP) as u32);
        let chord = ((chord >> 16) + 1).wrapping_mul(self.kappa_up);
        // A·(D·L − bound) + 2·chord in Q28.
        along as i64 + chord as i64 >= 0
    }
}

#[cfg(test)]
mod tests {
    use super::{threshold, Glint, MARGIN_Q30};
    use crate::model::material::Material;
    use crate::xorshift::xorshift64;
    use fixed::types::U1F31;

    /// [`Glint::maybe`] is an upper bound: on random rays, lights and
    /// normals (half of them near the highlight's peak, a third of the
    /// rays near the frame's centre), with `num`, `A`
    /// and the root off by up to the pixel loop's errors (`sphere_row.rs`:
    /// `n·L` within 2.6·10⁻⁴, so `num` within 5.2·10⁻⁴; `A` within 2⁻¹⁴;
    /// the root within 2.2·10⁻³ at the rim), every pixel whose exact `c`
    /// reaches `c₀` is one it keeps.
    #[test]
    fn maybe_keeps_every_pixel_whose_highlight_shows() {
        let mut next = xorshift64(0x5DEE_CE66_D1CE_4E5B);
        let mut unit = move || (next() >> 11) as f64 / (1u64 << 53) as f64;
        let material = Material::new(U1F31::lit("0.8"), 80, U1F31::ZERO);
        let bound = threshold(&material).expect("a highlight");
        let c0 = f64::from(bound + MARGIN_Q30) / 2f64.powi(30);
        let normal = |v: [f64; 3]| {
            let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            v.map(|x| x / len)
        };
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let (mut shows, mut kept_far) = (0, 0);
        for case in 0..400_000 {
            // |D| in [1, √2), and for a third of them within 10⁻³ of 1
            // (the frame's centre), where `|D| ≥ 1` leaves no slack.
            let side = [unit() - 0.5, unit() - 0.5];
            let spread = if case % 3 == 0 { 1e-3 } else { 0.99 };
            let scale = (unit() * spread / (side[0] * side[0] + side[1] * side[1])).sqrt();
            let d = [1.0, side[0] * scale, side[1] * scale];
            let a = dot(d, d);
            let v = normal(d.map(|x| -x));
            let l = normal([unit() - 0.5, unit() - 0.5, unit() - 0.5]);
            let wobble = if case % 2 == 0 { 0.2 } else { 2.0 };
            let h = normal([0, 1, 2].map(|i| l[i] + v[i]));
            let n = normal([0, 1, 2].map(|i| h[i] + (unit() - 0.5) * wobble));
            let n_d = dot(n, d);
            if n_d >= 0.0 {
                continue; // the near hit faces the eye
            }
            // κ·root = |n·D|, with the root in (|n·D|/√2, 1].
            let root = (n_d.abs() / 2f64.sqrt()).max(0.05) + unit() * 0.5;
            let root = root.min(1.0);
            let kappa = n_d.abs() / root;
            let n_l = dot(n, l);
            let d_l = dot(d, l);
            let c = (d_l - 2.0 * n_l * n_d) / a.sqrt();
            // The stepped values, off by up to their errors.
            let mut off = |x: f64, by: f64| x + (unit() * 2.0 - 1.0) * by;
            let num = (off(n_l * a, 5.2e-4) * 2f64.powi(30)) as i32;
            let a15 = (off(a, 2f64.powi(-14)) * 2f64.powi(15)) as i32;
            let root15 = (off(root, 2.2e-3).max(0.0) * 2f64.powi(15)) as i32;
            let q30 = |x: f64| (x * 2f64.powi(30)) as i32;
            let mut glint = Glint::new(q30(kappa), (q30(d_l), 0), bound);
            let kept = glint.maybe((num, a15, root15));
            if c >= c0 {
                shows += 1;
                assert!(kept, "c = {c} at {:?}", (n, d, l));
            } else if c < c0 - 0.05 && kept {
                kept_far += 1;
            }
        }
        // Enough pixels near the peak to mean something, and a bound that
        // leaves out most of those well below it.
        assert!(shows > 10_000, "{shows}");
        assert!(kept_far < 40_000, "{kept_far}");
    }

    /// `c₀` is where `k_s·cᵖ` reaches 2⁻¹⁵ in f64, within `c₀·2⁻¹⁵` and
    /// the bisection's unit.
    #[test]
    fn the_threshold_is_where_the_highlight_reaches_its_bound() {
        for (k_s, p) in [("0.5", 30), ("0.8", 80), ("0.3", 12), ("1", 2), ("1", 255)] {
            let material = Material::new(U1F31::lit(k_s), p, U1F31::ZERO);
            let bound = threshold(&material).expect("a highlight");
            let c0 = (2f64.powi(-15) / material.specular.to_num::<f64>()).powf(1.0 / f64::from(p));
            let got = f64::from(bound + MARGIN_Q30) / 2f64.powi(30);
            let within = c0 * 2f64.powi(-15) + 2f64.powi(-29);
            assert!((got - c0).abs() <= within, "{k_s} {p}: {got} {c0}");
        }
        // A highlight that shows almost everywhere (c₀ = 2⁻¹⁵), or none:
        // none; a mirror: every pixel.
        assert_eq!(threshold(&Material::new(U1F31::ONE, 1, U1F31::ZERO)), None);
        assert_eq!(threshold(&Material::PLAIN), None);
        let mirror = Material::new(U1F31::ONE, 8, U1F31::lit("0.5"));
        assert_eq!(threshold(&mirror), Some(i32::MIN));
    }
}
