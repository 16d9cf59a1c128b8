//! Seeded pseudo-random inputs for the unit tests: Marsaglia's xorshift
//! generators ("Xorshift RNGs", Journal of Statistical Software 8(14),
//! 2003), reproducible from run to run and without a dependency.

/// The 64-bit xorshift with shifts (13, 7, 17), from a `seed` other than 0.
pub(crate) fn xorshift64(mut seed: u64) -> impl FnMut() -> u64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    }
}

/// The 32-bit xorshift with shifts (13, 17, 5), from a `seed` other than 0.
pub(crate) fn xorshift32(mut seed: u32) -> impl FnMut() -> u32 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        seed
    }
}
