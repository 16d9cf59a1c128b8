//! The integer square roots' contracts, checked exhaustively where the
//! input space allows and at every root boundary elsewhere.
//!
//! - `isqrt_u32`, `isqrt_u64`: `r² ≤ n < (r+1)²`.
//! - `isqrt_u128_top`: `r ≤ √n < r + ulp`, `ulp = 1` below 2⁶⁴, else
//!   `ulp ≤ r / 2³⁰`.

use fixray::isqrt::{isqrt_u128_top, isqrt_u32, isqrt_u64};
use proptest::prelude::*;

/// `r² ≤ n < (r+1)²` in u128, where neither side can overflow for r < 2⁶⁴.
fn floor_root_holds(n: u128, root: u128) -> bool {
    root * root <= n && n < (root + 1) * (root + 1)
}

/// `r ≤ √n < r + ulp`, i.e. `r² ≤ n < (r + ulp)²`, with `(r + ulp)²`
/// allowed to pass u128::MAX (then it is > n).
fn top_root_holds(n: u128, root: u64, ulp: u64) -> bool {
    let (root, ulp) = (root as u128, ulp as u128);
    let upper = root + ulp;
    root * root <= n && upper.checked_mul(upper).is_none_or(|sq| sq > n)
}

#[test]
fn every_u16_input() {
    for n in 0..=u16::MAX as u32 {
        assert!(floor_root_holds(n as u128, isqrt_u32(n) as u128), "u32 {n}");
        assert!(
            floor_root_holds(n as u128, isqrt_u64(n as u64) as u128),
            "u64 {n}"
        );
        assert_eq!(
            isqrt_u128_top(n as u128),
            (isqrt_u32(n) as u64, 1),
            "u128 {n}"
        );
    }
}

/// Every root of the u32 range at both ends of its run of inputs:
/// `r²`, `r² − 1` and `(r+1)² − 1` for each r < 2¹⁶, up to `u32::MAX`.
#[test]
fn every_u32_root_boundary() {
    for root in 0..=u16::MAX as u64 {
        let lo = root * root;
        let hi = (root + 1) * (root + 1) - 1; // ≤ u32::MAX
        for n in [lo.saturating_sub(1), lo, hi] {
            let n = n as u32;
            assert!(floor_root_holds(n as u128, isqrt_u32(n) as u128), "u32 {n}");
            assert!(
                floor_root_holds(n as u128, isqrt_u64(n as u64) as u128),
                "u64 {n}"
            );
        }
    }
    assert_eq!(isqrt_u32(u32::MAX), u16::MAX);
}

/// The u64 root at the boundaries of the largest roots, at every power of
/// two and at `u64::MAX`.
#[test]
fn u64_edges_up_to_max() {
    let mut inputs = vec![u64::MAX, u64::MAX - 1];
    for root in (u32::MAX as u64 - 4096)..=u32::MAX as u64 {
        let sq = root * root;
        inputs.extend([sq - 1, sq, sq + 1]);
    }
    for bit in 0..64 {
        let p = 1u64 << bit;
        inputs.extend([p - 1, p, p + 1]);
    }
    for n in inputs {
        assert!(floor_root_holds(n as u128, isqrt_u64(n) as u128), "{n}");
    }
    assert_eq!(isqrt_u64(u64::MAX), u32::MAX);
}

/// The u128 root keeps its bound at every bit length, at both ends of
/// each, and at `u128::MAX`.
#[test]
fn u128_top_edges_up_to_max() {
    let mut inputs = vec![u128::MAX, u128::MAX - 1];
    for bit in 0..128 {
        let p = 1u128 << bit;
        inputs.extend([p - 1, p, p + 1, p | (p >> 1)]);
    }
    for n in inputs {
        let (root, ulp) = isqrt_u128_top(n);
        assert!(top_root_holds(n, root, ulp), "{n}");
        if n > u64::MAX as u128 {
            assert!(
                (ulp as u128) << 30 <= root as u128,
                "{n}: ulp {ulp} vs root {root}"
            );
            assert!(ulp.is_power_of_two());
        } else {
            assert_eq!(ulp, 1, "{n}");
        }
    }
}

proptest! {
    #[test]
    fn u64_random(n: u64) {
        prop_assert!(floor_root_holds(n as u128, isqrt_u64(n) as u128));
    }

    #[test]
    fn u128_top_random(n: u128) {
        let (root, ulp) = isqrt_u128_top(n);
        prop_assert!(top_root_holds(n, root, ulp));
        prop_assert!(n <= u64::MAX as u128 || (ulp as u128) << 30 <= root as u128);
    }
}
