//! A sphere across the plane of the eye: the columns of each row where it
//! may show, for the exact path to trace.
//!
//! Its discriminant `B² − A·C` is still a quadratic form over the pixel
//! grid, but the cone of rays that touch the sphere has both nappes in
//! front of the eye's plane's two sides, so on the screen the form's
//! `≥ 0` set is a hyperbola's two branches (or a parabola), not an
//! ellipse: the stepped silhouette ([`conic::Spans`](crate::scan::conic))
//! does not apply. The branch of the sphere in front of the eye is the
//! one where `B = D·oc < 0` (the ray's closest approach to the centre is
//! ahead; `C = |oc|² − r² > 0`, the eye is outside, so both roots then
//! have the sign of `−B`), and the line `B = 0` separates the branches.
//!
//! So on each row, the columns where `q(u) = a₂u² + a₁u + a₀ ≥ 0` and
//! `B(u) < 0`: `m = −a₁/(2a₂)` (linear in `v`), `ρ² = m² − a₀/a₂` (`a₀/a₂`
//! quadratic in `v`) and `B`'s zero (linear in `v`), each from ratios
//! taken once a frame, and a root per row. These are bounds for tracing,
//! not pixels decided: each end is padded by two pixels, and a row whose
//! values do not fit is traced whole, so every pixel of the sphere is in
//! them (each ratio within a unit of Q32, so `m` and `B`'s zero within
//! `2⁻³²·(1 + |v|)` and `a₀/a₂` within `2⁻³²·(1 + |v| + v²)`, the root
//! within a few units: far under the padding).

use crate::arith::div::checked_ratio_q32;
use crate::arith::root::isqrt_u128_top_fast;
use crate::scan::conic::{Conic, Lin};

/// Where a `u` range is unbounded, in Q32 (far past any frame).
const FAR: i64 = 1 << 60;

/// A sphere across the plane of the eye, as forms over the pixel grid,
/// normalised once a frame (`q/a₂ = (u − m)² − (m² − k)`, all Q32): per row
/// only products and a root are left.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Straddle {
    /// The sign of `a₂ = uu` (a form with `uu = 0` is not taken).
    opens_up: bool,
    /// `m = m_v·v + m_c`.
    m: (i64, i64),
    /// `k = a₀/a₂ = k_vv·v² + k_v·v + k_c`.
    k: (i64, i64, i64),
    /// Where `B = 0` on the row, `z_v·v + z_c`, and whether `B < 0` is
    /// below it (`b.u > 0`); `None` where `B` has no `u` part (then
    /// `B`'s sign on the row is that of `b_c + b_v·v`).
    zero: Option<(i64, i64, bool)>,
    b: Lin,
    /// The sphere's index and its slot in the renderer's power order.
    pub index: usize,
    pub slot: usize,
}

impl Straddle {
    /// From the sphere's discriminant and `B` forms, for sphere `index`;
    /// `None` where a ratio does not fit (or `uu` is 0).
    pub fn new(disc: &Conic, b: Lin, index: usize) -> Option<Self> {
        let a2 = disc.uu;
        if a2 == 0 {
            return None;
        }
        let twice = a2.checked_mul(2)?;
        let zero = match b.u {
            0 => None,
            u => Some((
                checked_ratio_q32(-i128::from(b.v), i128::from(u))?,
                checked_ratio_q32(-i128::from(b.c), i128::from(u))?,
                u > 0,
            )),
        };
        Some(Self {
            opens_up: a2 > 0,
            m: (
                checked_ratio_q32(-disc.uv, twice)?,
                checked_ratio_q32(-disc.u, twice)?,
            ),
            k: (
                checked_ratio_q32(disc.vv, a2)?,
                checked_ratio_q32(disc.v, a2)?,
                checked_ratio_q32(disc.c, a2)?,
            ),
            zero,
            b,
            index,
            slot: 0,
        })
    }

    /// The columns `[first, end)` of the row of coordinate `v` (of a
    /// `width`-pixel frame) that hold every pixel of the sphere on it,
    /// padded; `None` where there is none.
    pub fn cols(&self, v: i32, width: u32) -> Option<(u32, u32)> {
        let (lo, hi) = self.range(v).unwrap_or((-FAR, FAR));
        if lo > hi {
            return None;
        }
        // u = 2·col + 1 − W: col = (u + W − 1)/2, two pixels more each way.
        let offset = (i64::from(width) - 1) << 32;
        let col = |u: i64| (u.clamp(-FAR, FAR) + offset) >> 33;
        let first = (col(lo) - 2).clamp(0, i64::from(width)) as u32;
        let end = (col(hi) + 3).clamp(0, i64::from(width)) as u32;
        (first < end).then_some((first, end))
    }

    /// The range of `u` (Q32) on row `v` where `q ≥ 0` and `B < 0`, its
    /// hull where that is two ranges; `None` where a value does not fit.
    fn range(&self, v: i32) -> Option<(i64, i64)> {
        let v64 = i64::from(v);
        let at = |(a, b): (i64, i64)| a.checked_mul(v64)?.checked_add(b);
        // Where B < 0: u below or above its zero.
        let ahead = match self.zero {
            Some((z_v, z_c, below)) => {
                let zero = at((z_v, z_c))?;
                if below {
                    (-FAR, zero)
                } else {
                    (zero, FAR)
                }
            }
            None if self.b.c.checked_add(self.b.v.checked_mul(v64)?)? < 0 => (-FAR, FAR),
            None => return Some((1, 0)),
        };
        let meet = |(lo, hi): (i64, i64)| (lo.max(ahead.0), hi.min(ahead.1));
        let m = at(self.m)?;
        let (k_vv, k_v, k_c) = self.k;
        let k = at((at((k_vv, k_v))?, k_c))?;
        // ρ² = m² − k in Q32 (i128: m² may pass 2⁶³).
        let rho_sq = ((i128::from(m) * i128::from(m)) >> 32) - i128::from(k);
        let rho = match rho_sq > 0 {
            true => {
                let (root, ulp) = isqrt_u128_top_fast(u128::try_from(rho_sq).ok()? << 32);
                i64::try_from(root.checked_add(ulp)?).ok()?
            }
            false => 0,
        };
        if !self.opens_up {
            // q ≥ 0 between the roots (none if ρ² < 0).
            if rho_sq < 0 {
                return Some((1, 0));
            }
            return Some(meet((m.saturating_sub(rho), m.saturating_add(rho))));
        }
        // q ≥ 0 outside the roots (everywhere if ρ² ≤ 0): the hull of the
        // two rays' parts ahead.
        if rho_sq <= 0 {
            return Some(ahead);
        }
        let left = meet((-FAR, m.saturating_sub(rho)));
        let right = meet((m.saturating_add(rho), FAR));
        Some(match (left.0 <= left.1, right.0 <= right.1) {
            (true, true) => (left.0, right.1),
            (true, false) => left,
            (false, true) => right,
            (false, false) => (1, 0),
        })
    }
}
