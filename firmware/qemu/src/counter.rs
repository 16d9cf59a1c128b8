//! Instruction counting with SysTick under `qemu-system-arm -icount shift=0`.
//!
//! With `-icount shift=0` QEMU's virtual clock advances exactly 1 ns per
//! guest instruction, and nothing else moves it (`sleep=off`: no real time
//! creeps in while the guest waits; `align=off`: no throttling to the host
//! clock). The mps2 boards clock SysTick's "processor clock" source at
//! SYSCLK = 25 MHz, so one SysTick tick is 40 ns of virtual time, that is
//! exactly 40 instructions ([`INSNS_PER_TICK`]); `calibrate` checks that
//! factor against a loop of known length on every run.
//!
//! SysTick is a 24-bit down-counter: with `SYST_RVR = 2²⁴ − 1` it counts
//! `RVR, RVR − 1, …, 1, 0, RVR, …`, a period of 2²⁴ ticks, and pends the
//! SysTick exception on each 1 → 0 step (measured on QEMU 7.2, as on
//! silicon), where [`SysTick`] counts one wrap. So `wraps` steps up *while
//! `CVR` reads 0*, and the tick count is
//!
//! ```text
//! ticks = wraps · 2²⁴ + ((2²⁴ − CVR) mod 2²⁴)
//! ```
//!
//! which is 0 at the start and +1 every tick, across wraps too. (The naive
//! `wraps · 2²⁴ + (RVR − CVR)` is one whole period ahead during the tick in
//! which `CVR` reads 0, then steps back: a read landing there would be off
//! by 671 million instructions.)
//!
//! Reads are made with interrupts masked, so the pair (`wraps`, `CVR`)
//! cannot be torn by the handler; a wrap whose exception is still pending
//! (`ICSR.PENDSTSET`) is counted by the reader, which then re-reads `CVR`
//! so that the value it uses is after that wrap.
//!
//! DWT.CYCCNT is not used: it reads 0 on QEMU.

use core::sync::atomic::{AtomicU32, Ordering};
use cortex_m::interrupt;
use cortex_m::peripheral::{syst::SystClkSource, SCB, SYST};
use cortex_m_rt::exception;

/// Instructions per SysTick tick: 25 MHz core clock = 40 ns per tick, and
/// `-icount shift=0` = 1 ns per instruction.
pub const INSNS_PER_TICK: u64 = 1_000_000_000 / SYSCLK_HZ;

/// The mps2 boards' SYSCLK, which drives SysTick's processor clock source.
const SYSCLK_HZ: u64 = 25_000_000;

/// log2 of the SysTick period used for measurements: RVR = 0xFF_FFFF.
pub const SHIFT: u32 = 24;

/// SysTick wraps (1 → 0 steps) since [`Counter::start`]; only
/// [`SysTick`] writes it (a load and a store: ARMv6-M has no atomic add).
static WRAPS: AtomicU32 = AtomicU32::new(0);

#[exception]
fn SysTick() {
    WRAPS.store(
        WRAPS.load(Ordering::Relaxed).wrapping_add(1),
        Ordering::Relaxed,
    );
}

/// Owns SysTick while measuring.
pub struct Counter {
    syst: SYST,
}

impl Counter {
    pub fn new(syst: SYST) -> Self {
        Self { syst }
    }

    /// (Re)starts counting from 0 with a period of 2^`shift` ticks. Every
    /// measurement starts here, so a short one meets no wrap at all.
    pub fn start(&mut self, shift: u32) {
        let syst = &mut self.syst;
        syst.disable_counter();
        syst.disable_interrupt();
        // TICKINT and ENABLE are off: nothing can pend a new SysTick now.
        SCB::clear_pendst();
        WRAPS.store(0, Ordering::Relaxed);
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload((1 << shift) - 1);
        // CVR = 0: the next tick loads RVR without pending the exception
        // (the formula above reads 0 now and 1 then).
        syst.clear_current();
        syst.enable_interrupt();
        syst.enable_counter();
    }
}

/// Ticks since [`Counter::start`] with the measurement period (2²⁴).
#[inline(always)]
pub fn now() -> u64 {
    read::<SHIFT>()
}

/// Ticks since [`Counter::start`]`(S)`.
#[inline(always)]
pub fn read<const S: u32>() -> u64 {
    interrupt::free(|_| {
        let mut wraps = WRAPS.load(Ordering::Relaxed);
        let mut cvr = SYST::get_current();
        if SCB::is_pendst_pending() {
            // The counter stepped 1 → 0 but the handler has not run (we
            // masked it): count that wrap here, and read CVR again, since
            // the first read may have been just before the step.
            wraps = wraps.wrapping_add(1);
            cvr = SYST::get_current();
        }
        let mask = (1u32 << S) - 1;
        (u64::from(wraps) << S) | u64::from((1u32 << S).wrapping_sub(cvr) & mask)
    })
}

/// Instructions in `ticks` ticks.
pub fn instructions(ticks: u64) -> u64 {
    ticks * INSNS_PER_TICK
}
