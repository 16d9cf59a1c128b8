//! A sphere's shadow on another, decided per pixel from the stepped
//! normal: no ray is traced.
//!
//! The receiver's normal `n` at a pixel is stepped in the basis
//! `(e₁, e₂, L)`, `e₁` and `e₂` unit vectors across the light: `n·L` is the
//! pixel loop's own value, and `n·e₁`, `n·e₂` come from two more steppers
//! of the same kind ([`SphereStep`](crate::scan::sphere_row::SphereStep),
//! whose `n·X = (g_X − √(1 − ξ²)·k_X)/A` holds for any unit `X`). Each is a
//! numerator over the pixel's `A`.
//!
//! The hit point `P = c_j + r_j·n` of receiver `j` is in caster `i`'s
//! shadow iff the ray `P + s·L` meets sphere `i` at some `s > 0`: with
//! `w = c_i − P`, iff `w·L > 0` and `|w|² − (w·L)² < r_i²` (the reference's
//! `light_blocked`, for a `P` outside sphere `i`: receivers that meet a
//! caster are traced instead). Over `r_j`, with `δ = (c_i − c_j)/r_j` and
//! `ρ = r_i/r_j`, in the basis: `δ_L − n·L > 0` and
//! `(δ₁ − n·e₁)² + (δ₂ − n·e₂)² < ρ²`, times `A` (so that no numerator is
//! divided):
//!
//! `δ_L·A − N_L > 0` and `(δ₁·A − N₁)² + (δ₂·A − N₂)² < (ρ·A)²`
//!
//! (`N_X = A·(n·X)`), only where `n·L > 0` (elsewhere the pixel is unlit
//! anyway, as the reference's `facing > 0` test has it).
//!
//! # Error
//! Each term is cut to `Q(15 − s)` ([`Caster::shift`], `s` chosen per pair
//! so that the squares' sum stays under 2³¹: `2^(s − 1.5) ≥ ρ + 4`, so
//! `s ≥ 4`): each of `δ·A` and `N` within one unit of it, `2^(s − 15)`,
//! besides the stepped `n`'s own error (about `2.6·10⁻⁴` a component away
//! from the rim: [`sphere_row`](crate::scan::sphere_row)). So the test
//! decides as the exact geometry does wherever `P` is farther than about
//! `(2.6·10⁻⁴ + 2^(s − 14))·(ρ + 3)·r_j` from the shadow's edge in the
//! cylinder's cross-section (for `table`-sized pairs, `ρ ≈ 1`, `s = 4`:
//! under `3.7·10⁻³·r_j`, a small fraction of a pixel for any sphere under
//! a hundred pixels across); nearer, the pixel is on a shadow boundary,
//! which the accuracy bar's edge rule covers. [`tests`] checks the integer
//! test against the real one over random normals.

use crate::arith::div::checked_ratio_q32;
use crate::scan::conic::Lin;
use crate::scan::sphere_row::SphereForms;

/// The most casters a receiver is tested against per pixel; a sphere that
/// more can shadow is traced per pixel instead.
pub(crate) const MAX_CASTERS: usize = 4;

/// A [`Caster`]'s shift, `15 + s` for `s` in 4..=14 (the most `ρ < 2¹²`
/// takes): an enum, so that the compiler knows it is under 32 and a shift
/// by it needs no mask (Rust's `>>` masks a shift amount it does not
/// know to be in range).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(u8)]
pub(crate) enum Shift {
    #[default]
    S19 = 19,
    S20,
    S21,
    S22,
    S23,
    S24,
    S25,
    S26,
    S27,
    S28,
    S29,
}

impl Shift {
    /// `shift` as a [`Shift`], if it is one.
    fn new(shift: u32) -> Option<Self> {
        const ALL: [Shift; 11] = [
            Shift::S19,
            Shift::S20,
            Shift::S21,
            Shift::S22,
            Shift::S23,
            Shift::S24,
            Shift::S25,
            Shift::S26,
            Shift::S27,
            Shift::S28,
            Shift::S29,
        ];
        ALL.get(usize::try_from(shift.checked_sub(19)?).ok()?)
            .copied()
    }

    /// The shift amount.
    #[inline(always)]
    pub fn get(self) -> u32 {
        self as u32
    }
}

/// One caster of a shadow on one receiver, over the receiver's radius,
/// each in `Q(15 − s)` with `s = shift − 15`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Caster {
    /// `δ₁`, `δ₂`: the caster's centre across the light, at most
    /// `ρ + 1.5` in size (else it cannot shadow the receiver), so under
    /// 2¹⁴ in `Q(15 − s)`.
    pub d1: i16,
    pub d2: i16,
    /// `δ_L`, clamped to `[−2, 2]` (only its sign against `n·L`, at most
    /// 1 in size, matters) unless the two meet.
    pub d_l: i16,
    /// `ρ = r_i/r_j`.
    pub rho: i16,
    /// `15 + s`: a Q30 numerator shifted right by this is in `Q(15 − s)`.
    pub shift: Shift,
    /// The caster's sphere index.
    pub index: u8,
    /// Whether the caster meets the receiver: `δ_L` is then kept whole
    /// (at most `ρ + 1.5` in size), for [`inside`](Self::inside).
    pub meets: bool,
}

impl Caster {
    /// From the caster's centre relative to the receiver's, over its
    /// radius (`δ₁`, `δ₂`, `δ_L` in Q32), and `ρ` in Q32; `None` where it
    /// cannot shadow the receiver (`|δ₁|` or `|δ₂|` over `ρ + 1.5`) or `ρ`
    /// is over 2¹².
    pub fn new((d1, d2, d_l): (i64, i64, i64), rho: i64, meets: bool) -> Option<Self> {
        let one = 1i64 << 32;
        if !(0..one << 12).contains(&rho) {
            return None;
        }
        let reach = rho + one + one / 2;
        // (`unsigned_abs`: no overflow at `i64::MIN`; `reach` is positive.)
        let reach = reach as u64;
        let far = |x: i64| x.unsigned_abs() > reach;
        if far(d1) || far(d2) || (meets && far(d_l)) {
            return None;
        }
        // The least s with 2^(s − 1.5) ≥ ρ + 4: 2^(2s − 3) ≥ (ρ + 4)².
        let limit = (rho + 4 * one) as u128;
        let limit_sq = limit * limit; // Q64
        let mut s = 4u32;
        while (1u128 << (2 * s - 3 + 64)) < limit_sq {
            s += 1;
        }
        let to_q = |x: i64| i16::try_from(x >> (17 + s)).ok();
        let d_l = match meets {
            true => d_l,
            false => d_l.clamp(-2 * one, 2 * one),
        };
        Some(Self {
            d1: to_q(d1)?,
            d2: to_q(d2)?,
            d_l: to_q(d_l)?,
            rho: to_q(rho)?,
            shift: Shift::new(15 + s)?,
            meets,
            ..Self::default()
        })
    }

    /// For a caster that [`meets`](Self::meets) the receiver: whether the
    /// receiver's hit at this pixel is inside the caster's sphere,
    /// `(δ₁·A − N₁)² + (δ₂·A − N₂)² + (δ_L·A − N_L)² < (ρ·A)²` (each
    /// square under 2²⁹, as in [`shades`](Self::shades), so the sum
    /// fits), with the same cuts.
    #[inline(always)]
    pub fn inside(&self, n_l: i32, (n1, n2): (i32, i32), a15: i32) -> bool {
        let times_a = |x: i16| i32::from(x).wrapping_mul(a15) >> 15;
        let x1 = times_a(self.d1).wrapping_sub(n1 >> self.shift.get());
        let x2 = times_a(self.d2).wrapping_sub(n2 >> self.shift.get());
        let x_l = times_a(self.d_l).wrapping_sub(n_l >> self.shift.get());
        let r = times_a(self.rho);
        let sum = x1.wrapping_mul(x1).wrapping_add(x2.wrapping_mul(x2));
        sum.wrapping_add(x_l.wrapping_mul(x_l)) < r.wrapping_mul(r)
    }

    /// Whether the pixel whose numerators are `n_l`, `n1`, `n2` (Q30) over
    /// `a15` (`A` in Q15, in [1, 2)) is in this caster's shadow.
    #[inline(always)]
    pub fn shades(&self, n_l: i32, (n1, n2): (i32, i32), a15: i32) -> bool {
        // |δ·A| < 2^(s − 1)·2^(16 − s) = 2¹⁵ and |N| ≤ 2^(16 − s), so each
        // difference is under (ρ + 4)·2^(16 − s) ≤ 2^14.5 in size: the
        // squares' sum is under 2³¹ (wrapping only so that no overflow
        // test is compiled in). The cylinder first: of the gallery's tests
        // it is the one that fails more often, so `ahead` is mostly not
        // reached (the same decision either way).
        let times_a = |x: i16| i32::from(x).wrapping_mul(a15) >> 15;
        let x1 = times_a(self.d1).wrapping_sub(n1 >> self.shift.get());
        let x2 = times_a(self.d2).wrapping_sub(n2 >> self.shift.get());
        let r = times_a(self.rho);
        let inside = x1.wrapping_mul(x1).wrapping_add(x2.wrapping_mul(x2)) < r.wrapping_mul(r);
        inside && times_a(self.d_l) > n_l >> self.shift.get()
    }
}

/// A receiver's forms: `n·e₁` and `n·e₂` as the pixel loop steps `n·L`,
/// and the spheres that can shadow it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Receiver {
    pub axes: [SphereForms; 2],
    pub casters: [Caster; MAX_CASTERS],
    pub count: usize,
    /// The sphere's slot in the renderer's power order (where the row
    /// walk keeps its state).
    pub slot: usize,
    /// For a sphere that reaches past the table's plane, the test of
    /// which side of it a hit is on.
    pub plane: Option<Plane>,
}

/// Whether a receiver's hit `P = c + r·n` is beyond the table's plane
/// `y = h` from the eye, where the table, if it extends there, hides it:
/// `n·ŷ < η = (h − c_y)/r` for an eye above the plane (`>` below), with
/// `n·ŷ = L_y·(n·L) + e₁_y·(n·e₁) + e₂_y·(n·e₂)` in the tests' basis.
/// Times `A`, in Q29: `N_y = Σ (N_X >> 16)·X_y` with each `X_y` in Q15,
/// against `(η·A) >> 1`. Each product is within `2⁻¹⁵` of its value (the
/// cuts), so `n·ŷ` within `3·2⁻¹⁵` plus the stepped `n`'s own error: a hit
/// within about `(3·2⁻¹⁵ + 2.6·10⁻⁴·√3)·r` of the plane may be put on the
/// wrong side, where the sphere meets the table (a boundary).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Plane {
    /// `L_y`, `e₁_y`, `e₂_y`, Q15.
    y: [i32; 3],
    /// `η`, Q15, in `[−1, 1]`.
    eta: i32,
    /// Whether the eye is above the plane.
    above: bool,
}

impl Plane {
    /// From `L_y`, `e₁_y`, `e₂_y` and `η` in Q32; `None` for an `η` outside
    /// `[−1, 1]` (the sphere does not reach the plane).
    pub fn new(y: [i64; 3], eta: i64, above: bool) -> Option<Self> {
        let q15 = |x: i64| {
            i32::try_from(x >> 17)
                .ok()
                .filter(|x| x.unsigned_abs() <= 1 << 15)
        };
        Some(Self {
            y: [q15(y[0])?, q15(y[1])?, q15(y[2])?],
            eta: q15(eta)?,
            above,
        })
    }

    /// Whether `e₁_y` is 0, so that [`beyond`](Self::beyond) does not
    /// depend on `n·e₁` (the renderer's `e₁ = L × ŷ`, normalised, for any
    /// light not near the vertical).
    pub fn ignores_first_axis(&self) -> bool {
        self.y[1] == 0
    }

    /// Whether the pixel with these numerators (Q30: `n·L`, `n·e₁`,
    /// `n·e₂` times `A`) over `a15` has its hit beyond the plane.
    #[inline(always)]
    pub fn beyond(&self, n_l: i32, (n1, n2): (i32, i32), a15: i32) -> bool {
        // Each product under 2³⁰ in size (a numerator under 2 in Q14
        // times a Q15 component at most 1); their sum, `A·n_y` in Q29, is
        // under 2³⁰ too, so the wrapping sums reach it.
        let term = |n: i32, y: i32| (n >> 16).wrapping_mul(y);
        let [l, one, two] = self.y;
        let n_y = term(n_l, l)
            .wrapping_add(term(n1, one))
            .wrapping_add(term(n2, two));
        let eta_a = self.eta.wrapping_mul(a15) >> 1;
        match self.above {
            true => n_y < eta_a,
            false => n_y > eta_a,
        }
    }
}

impl Receiver {
    /// Whether a pixel with these numerators (Q30: `n·L`, `n·e₁`, `n·e₂`
    /// times `A`) over `a15` is in a shadow of another sphere.
    #[inline(always)]
    pub fn shadowed(&self, n_l: i32, n: (i32, i32), a15: i32) -> bool {
        if n_l <= 0 {
            return false; // unlit anyway
        }
        let casters = self.casters.get(..self.count).unwrap_or(&[]);
        casters.iter().any(|caster| caster.shades(n_l, n, a15))
    }
}

/// The side of a table point from which a sphere that reaches below the
/// table's plane can shadow it: the shadow conic holds every table point
/// whose line along `L` meets the sphere, and one whose light ray meets
/// it only behind (`s < 0`, through the part below the plane) is lit. The
/// point `Q` is shadowed only if `(c − Q)·L > 0`, which on the table is
/// `sign(offset)·(L·q)(u, v) < 0` (`q = w·oc + offset·D`, `Q − c = q/w`,
/// `w` of the offset's sign where the table shows): a linear form, so on
/// each row the columns on one side of `u* = α + β·v` (or, where it does
/// not depend on `u`, the whole row or none).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TableSide {
    /// Columns with `u < u*` (`before`) or `u > u*`; `α`, `β` Q32, each
    /// within one unit of its ratio, so `u*` within `2⁻³²·(1 + |v|)`:
    /// only a pixel within that of the line can take the other side.
    Cols { alpha: i64, beta: i64, before: bool },
    /// Rows where `(c + v_·v)·sign` is negative (Q32 parts).
    Rows { c: i64, v: i64, negative: bool },
}

impl TableSide {
    /// From the form `L·q` (Q32) and whether the eye is above the plane;
    /// `None` where a ratio does not fit.
    pub fn new(l_q: &Lin, above: bool) -> Option<Self> {
        let negative = above; // keep sign(offset)·(L·q) < 0
        if l_q.u == 0 {
            return Some(Self::Rows {
                c: l_q.c,
                v: l_q.v,
                negative,
            });
        }
        Some(Self::Cols {
            alpha: checked_ratio_q32(-i128::from(l_q.c), i128::from(l_q.u))?,
            beta: checked_ratio_q32(-i128::from(l_q.v), i128::from(l_q.u))?,
            // sign(offset)·(L·q) = sign(offset)·L_u·(u − u*) < 0.
            before: (l_q.u > 0) == negative,
        })
    }

    /// The columns of `first..end` (a shadow span on the row of
    /// coordinate `v`, of a `width`-pixel frame) on the shadowed side.
    pub fn clip(&self, (first, end): (u32, u32), v: i32, width: u32) -> (u32, u32) {
        match *self {
            Self::Rows { c, v: v_, negative } => {
                // |v| < 2¹³: the product fits an i128 with room.
                let at = i128::from(c) + i128::from(v_) * i128::from(v);
                match (at < 0) == negative && at != 0 {
                    true => (first, end),
                    false => (first, first),
                }
            }
            Self::Cols {
                alpha,
                beta,
                before,
            } => {
                // (Saturated far past the frame, where only the side
                // matters.) u = 2·col + 1 − W: col = (u + W − 1)/2.
                let u_star = alpha.saturating_add(beta.saturating_mul(i64::from(v)));
                let x = u_star.saturating_add((i64::from(width) - 1) << 32) >> 1;
                let col = |x: i64| x.clamp(0, i64::from(width)) as u32;
                match before {
                    // u < u*: col < ⌈x⌉.
                    true => (first, end.min(col(x.saturating_add((1 << 32) - 1) >> 32))),
                    // u > u*: col ≥ ⌊x⌋ + 1.
                    false => (first.max(col((x >> 32) + 1)), end),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Caster, Plane, Shift, TableSide};

    #[test]
    fn a_shift_is_any_amount_from_19_to_29_and_no_other() {
        for amount in 0..64 {
            let shift = Shift::new(amount);
            assert_eq!(shift.is_some(), (19..=29).contains(&amount), "{amount}");
            assert!(shift.is_none_or(|shift| shift.get() == amount), "{amount}");
        }
        // The widest caster a receiver takes (ρ just under 2¹²) needs the
        // largest.
        let one = 1i64 << 32;
        let widest = Caster::new((0, 0, 0), (one << 12) - 1, false).expect("in range");
        assert_eq!(widest.shift.get(), 29);
    }
    use crate::scan::conic::Lin;
    use crate::xorshift::xorshift64;

    /// Against the real test on random geometry: wherever the hit point
    /// is farther from the shadow's edge than the cuts' bound, the integer
    /// test agrees.
    #[test]
    fn the_integer_test_is_the_real_one_away_from_the_edge() {
        let mut random = xorshift64(21);
        let mut unit = || (random() >> 11) as f64 / (1u64 << 53) as f64;
        let (mut decided, mut near) = (0, 0);
        for _ in 0..200_000 {
            let rho = 0.05 + 4.0 * unit();
            let reach = rho + 1.5;
            let (d1, d2) = ((2.0 * unit() - 1.0) * reach, (2.0 * unit() - 1.0) * reach);
            let d_l = (2.0 * unit() - 1.0) * 6.0;
            let q32 = |x: f64| (x * (1u64 << 32) as f64) as i64;
            let caster =
                Caster::new((q32(d1), q32(d2), q32(d_l)), q32(rho), false).expect("in range");
            // A random unit normal and A in [1, 2).
            let (theta, z) = (unit() * core::f64::consts::TAU, 2.0 * unit() - 1.0);
            let across = (1.0 - z * z).sqrt();
            let n = [across * theta.cos(), across * theta.sin(), z];
            let a = 1.0 + unit() * 0.999;
            let num = |x: f64| (x * a * (1u64 << 30) as f64).round() as i32;
            let a15 = (a * (1u64 << 15) as f64) as i32;
            let got = caster.shades(num(n[2]), (num(n[0]), num(n[1])), a15);
            let (x1, x2) = (d1 - n[0], d2 - n[1]);
            let dist = (x1 * x1 + x2 * x2).sqrt();
            let ahead = d_l - n[2];
            let real = ahead > 0.0 && dist < rho;
            let s = caster.shift.get() - 15;
            let bound = 2f64.powi(s as i32 - 14) * (rho + 3.0);
            if (dist - rho).abs() > bound && ahead.abs() > bound {
                assert_eq!(got, real, "rho {rho} d {d1} {d2} {d_l} n {n:?} a {a}");
                decided += 1;
            } else {
                near += 1;
            }
        }
        // The bound leaves most cases decided: it is not so wide as to
        // test nothing.
        assert!(decided > 150_000, "{decided} decided, {near} near the edge");
    }

    #[test]
    fn far_casters_and_huge_ratios_are_refused() {
        let one = 1i64 << 32;
        assert!(Caster::new((3 * one, 0, 0), one, false).is_none());
        assert!(Caster::new((0, -3 * one, 0), one, false).is_none());
        assert!(Caster::new((0, 0, 0), one << 13, false).is_none());
        assert!(Caster::new((0, 0, 3 * one), one, true).is_none());
        assert!(Caster::new((i64::MIN, 0, 0), one, false).is_none());
        assert!(Caster::new((0, 0, i64::MIN), one, true).is_none());
        let near = Caster::new((one, one, 1000 * one), one, false).expect("in range");
        assert_eq!(near.shift.get(), 15 + 4);
        // δ_L clamped to 2: far along the light is still ahead.
        assert_eq!(near.d_l, 2 << (15 - 4));
    }

    /// `(N_L, (N₁, N₂), a15)`: a pixel's numerators over its `A` in Q15.
    type Numerators = (i32, (i32, i32), i32);

    /// A random unit normal (`(n·e₁, n·e₂, n·L)`) and an `A` in [1, 2), as
    /// the numerators the pixel loop has.
    fn random_pixel(unit: &mut impl FnMut() -> f64) -> ([f64; 3], Numerators) {
        let (theta, z) = (unit() * core::f64::consts::TAU, 2.0 * unit() - 1.0);
        let across = (1.0 - z * z).sqrt();
        // (e₁, e₂, L) components.
        let n = [across * theta.cos(), across * theta.sin(), z];
        let a = 1.0 + unit() * 0.999;
        let num = |x: f64| (x * a * (1u64 << 30) as f64).round() as i32;
        let a15 = (a * (1u64 << 15) as f64) as i32;
        (n, (num(n[2]), (num(n[0]), num(n[1])), a15))
    }

    /// `inside` against the real test, `|δ − n| < ρ` in all three
    /// components, away from the sphere's surface by the cuts' bound.
    #[test]
    fn inside_is_the_real_test_away_from_the_surface() {
        let mut random = xorshift64(23);
        let mut unit = || (random() >> 11) as f64 / (1u64 << 53) as f64;
        let (mut decided, mut near) = (0, 0);
        for _ in 0..200_000 {
            let rho = 0.05 + 4.0 * unit();
            let reach = rho + 1.0;
            let d = [0, 1, 2].map(|_| (2.0 * unit() - 1.0) * reach);
            let q32 = |x: f64| (x * (1u64 << 32) as f64) as i64;
            let caster =
                Caster::new((q32(d[0]), q32(d[1]), q32(d[2])), q32(rho), true).expect("in range");
            let (n, (n_l, axes, a15)) = random_pixel(&mut unit);
            let dist =
                ((d[0] - n[0]).powi(2) + (d[1] - n[1]).powi(2) + (d[2] - n[2]).powi(2)).sqrt();
            let s = caster.shift.get() - 15;
            let bound = 2f64.powi(s as i32 - 14) * (rho + 3.0) * 1.8;
            if (dist - rho).abs() > bound {
                assert_eq!(
                    caster.inside(n_l, axes, a15),
                    dist < rho,
                    "rho {rho} d {d:?} n {n:?}"
                );
                decided += 1;
            } else {
                near += 1;
            }
        }
        assert!(
            decided > 150_000,
            "{decided} decided, {near} near the surface"
        );
    }

    /// `beyond` against `n·ŷ < η` (eye above) or `>` (below), for random
    /// axes `(e₁, e₂, L)` given by their `y` parts, away from the plane by
    /// its stated bound.
    #[test]
    fn beyond_is_the_real_side_away_from_the_plane() {
        let mut random = xorshift64(29);
        let mut unit = || (random() >> 11) as f64 / (1u64 << 53) as f64;
        let q32 = |x: f64| (x * (1u64 << 32) as f64) as i64;
        let mut decided = 0;
        for _ in 0..200_000 {
            // A unit `ŷ` in the basis: its components are the axes' y parts.
            let (theta, z) = (unit() * core::f64::consts::TAU, 2.0 * unit() - 1.0);
            let across = (1.0 - z * z).sqrt();
            let y = [across * theta.cos(), across * theta.sin(), z];
            let eta = 2.0 * unit() - 1.0;
            let above = unit() < 0.5;
            let plane =
                Plane::new([q32(y[2]), q32(y[0]), q32(y[1])], q32(eta), above).expect("in range");
            let (n, (n_l, axes, a15)) = random_pixel(&mut unit);
            let n_y = y[0] * n[0] + y[1] * n[1] + y[2] * n[2];
            let real = if above { n_y < eta } else { n_y > eta };
            if (n_y - eta).abs() > 5.0 * 2f64.powi(-15) {
                assert_eq!(
                    plane.beyond(n_l, axes, a15),
                    real,
                    "y {y:?} eta {eta} n {n:?}"
                );
                decided += 1;
            }
        }
        assert!(decided > 190_000, "{decided}");
        // η outside [−1, 1]: the sphere does not reach the plane; one
        // that cuts to `i32::MIN` too (found by the fuzzer: no panic).
        assert!(Plane::new([0, 0, 1 << 32], 3 << 31, true).is_none());
        assert!(Plane::new([0, 0, 1 << 32], -(1 << 48), true).is_none());
        assert!(Plane::new([i64::MIN, 0, 0], 0, true).is_none());
    }

    /// `clip` keeps the columns whose `u` is on the shadowed side of the
    /// line, against the form evaluated at each column's centre (away from
    /// the line by a pixel's thousandth), and whole rows where the form has
    /// no `u` part.
    #[test]
    fn clip_keeps_the_shadowed_side() {
        let mut random = xorshift64(31);
        let mut unit = || (random() >> 11) as f64 / (1u64 << 53) as f64;
        let width = 97u32;
        for _ in 0..2_000 {
            let lin = Lin {
                c: ((2.0 * unit() - 1.0) * 2f64.powi(40)) as i64,
                u: ((2.0 * unit() - 1.0) * 2f64.powi(38)) as i64,
                v: ((2.0 * unit() - 1.0) * 2f64.powi(38)) as i64,
            };
            let above = unit() < 0.5;
            let side = TableSide::new(&lin, above).expect("fits");
            let v = (unit() * 200.0) as i32 - 100;
            let (first, end) = side.clip((0, width), v, width);
            for col in 0..width {
                let u = 2 * col as i32 + 1 - width as i32;
                let at = lin.c as f64 + lin.u as f64 * f64::from(u) + lin.v as f64 * f64::from(v);
                if at.abs() < lin.u.unsigned_abs() as f64 * 2e-3 {
                    continue;
                }
                let shadowed = if above { at < 0.0 } else { at > 0.0 };
                assert_eq!(
                    (first..end).contains(&col),
                    shadowed,
                    "{lin:?} {above} v {v} col {col}"
                );
            }
        }
        // No `u` part: all of the row or none.
        let flat = Lin {
            c: -5 << 32,
            u: 0,
            v: 1 << 32,
        };
        let side = TableSide::new(&flat, true).expect("fits");
        assert_eq!(side.clip((3, 40), 1, width), (3, 40)); // −4 < 0
        assert_eq!(side.clip((3, 40), 9, width), (3, 3)); // 4 > 0
    }
}
