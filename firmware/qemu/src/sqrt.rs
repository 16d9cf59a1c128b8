//! The square root of the `fast-f32` variant (`fixray::scan_f32`): the
//! FPU's `vsqrt.f32` on thumbv7em-none-eabihf, `libm::sqrtf` (software)
//! on thumbv6m.
//!
//! fixray itself cannot name the instruction: it is `#![forbid(unsafe_code)]`
//! and `no_std`, and on stable Rust (1.95) `f32::sqrt` is `std`'s,
//! `core::f32::math::sqrt` is nightly-only (`core_float_math`), and `libm`
//! 0.2.16, the latest, has no ARM path (its `sqrtf` is the software
//! routine on both targets). So the firmware, which owns the target,
//! supplies it through `fixray::scan_f32::SqrtF32`. Both roots are
//! correctly rounded IEEE square roots: the frame is the same on both
//! targets, only the cost differs.

/// `vsqrt.f32`, through an integer register.
///
/// rustc 1.95 refuses the `sreg` operand class on thumbv7em-none-eabihf
/// ("requires the `vfp2` target feature": that target has single-precision
/// VFP only, and rustc checks for the double-precision feature; fixed by
/// rust-lang/rust#159988), so the value goes in and out through a core
/// register, with `s0` declared clobbered: two `vmov`s in the asm, and
/// usually two more where the compiler moves the operands between the
/// register files.
#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
#[derive(Clone, Copy, Debug)]
pub struct TargetSqrt;

#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
impl fixray::scan_f32::SqrtF32 for TargetSqrt {
    #[inline(always)]
    fn sqrt(x: f32) -> f32 {
        let bits: u32;
        // SAFETY: registers only (an input and an output core register,
        // and `s0`, declared clobbered); no memory, stack or flags.
        unsafe {
            core::arch::asm!(
                "vmov s0, {x}",
                "vsqrt.f32 s0, s0",
                "vmov {y}, s0",
                x = in(reg) x.to_bits(),
                y = lateout(reg) bits,
                out("s0") _,
                options(pure, nomem, nostack, preserves_flags),
            );
        }
        f32::from_bits(bits)
    }
}

/// Cortex-M0 has no FPU: libm's software root, as an M0 user would have.
#[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
pub type TargetSqrt = fixray::scan_f32::LibmSqrt;
