//! Stack high-water mark by painting.
//!
//! [`high_water`] fills every word between the bottom of the stack region
//! (`_stack_end`, the end of .bss/.uninit from cortex-m-rt's `link.x`) and
//! its own stack pointer with [`PAINT`], runs `f`, then scans up from the
//! bottom for the first word that is no longer [`PAINT`]. Everything below
//! the caller's stack pointer is free (ARM has no red zone), so painting it
//! is safe; an interrupt taken meanwhile only uses stack that is free again
//! once it returns. The result is the deepest stack `f` used, counted from
//! `high_water`'s own stack pointer: `f`'s frames, everything they call
//! (here fixray, the display and the counter reads), and any exception
//! frame stacked on top of them.

use core::arch::asm;
use core::ptr::{addr_of, read_volatile, write_volatile};

/// cortex-m-rt's own paint value.
pub const PAINT: u32 = 0xCCCC_CCCC;

extern "C" {
    /// The lowest address the stack may use (from `link.x`).
    static _stack_end: u32;
}

/// Runs `f` and returns its result and its stack use in bytes, or `None`
/// for the bytes if the stack reached the bottom of the region.
#[inline(never)]
pub fn high_water<R>(f: impl FnOnce() -> R) -> (R, Option<u32>) {
    let bottom = addr_of!(_stack_end) as usize;
    let top: usize;
    // SAFETY: reads SP only.
    unsafe { asm!("mov {}, sp", out(reg) top, options(nomem, nostack, preserves_flags)) };
    let mut word = bottom;
    while word < top {
        // SAFETY: [bottom, top) is RAM below the live stack: unused.
        unsafe { write_volatile(word as *mut u32, PAINT) };
        word += 4;
    }
    let result = f();
    let mut lowest = bottom;
    // SAFETY: as above; f has returned, so this is plain RAM again.
    while lowest < top && unsafe { read_volatile(lowest as *const u32) } == PAINT {
        lowest += 4;
    }
    let used = (lowest > bottom).then(|| (top - lowest) as u32);
    (result, used)
}
